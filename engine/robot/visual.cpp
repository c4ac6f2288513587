#include "engine/robot/visual.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"

namespace olp {
namespace {

// The signed distance of a point from an axis-aligned box of half sizes `h`, given the
// point's offsets from the box's centre.
double boxDistance(const Eigen::ArrayXd& offset, const Eigen::ArrayXd& h) {
  const Eigen::ArrayXd q = offset.abs() - h;
  const double outside = q.max(0.0).matrix().norm();
  return outside > 0 ? outside : q.maxCoeff();
}

}  // namespace

double outsideDistance(const Shape& s, const Vec3& p) {
  switch (s.kind) {
    case Shape::Kind::Box: {
      Eigen::ArrayXd offset(3), h(3);
      offset << p.x(), p.y(), p.z() - s.box.z() / 2;
      h << s.box.x() / 2, s.box.y() / 2, s.box.z() / 2;
      return boxDistance(offset, h);
    }
    case Shape::Kind::Cylinder: {
      Eigen::ArrayXd offset(2), h(2);
      offset << std::hypot(p.x(), p.y()), p.z() - s.height / 2;
      h << s.radius, s.height / 2;
      // The radial offset is never negative: the box in (r, z) is the cylinder.
      return boxDistance(offset, h);
    }
    case Shape::Kind::Sphere:
      return (p - Vec3(0, 0, s.radius)).norm() - s.radius;
    case Shape::Kind::Mesh:
      break;
  }
  throw std::invalid_argument("outsideDistance: a mesh is not a primitive");
}

std::vector<VisualExcess> visualExcess(const RobotModel& m) {
  std::vector<VisualExcess> out;
  for (size_t k = 0; k < m.links.size(); ++k) {
    const LinkGeometry& g = m.links[k];
    VisualExcess worst;
    for (size_t i = 0; i < m.visuals.size(); ++i) {
      const VisualPiece& v = m.visuals[i];
      if (v.link != static_cast<int>(k)) continue;
      if (g.shape.kind == Shape::Kind::Mesh)
        throw std::invalid_argument(
            fmt::format("{}: its geometry is a mesh; only a primitive's containment is measured",
                        m.bodyName(g)));
      const TriangleMesh surface = v.mesh ? *v.mesh : primitiveMesh(v.shape);
      const Pose X_GV = g.X_FG.inverse() * v.X_FV;
      for (const Vec3& p : surface.vertices) {
        const Vec3 q = X_GV * p;
        const double d = outsideDistance(g.shape, q);
        if (worst.link < 0 || d > worst.distance)
          worst = {static_cast<int>(k), static_cast<int>(i), q, d};
      }
    }
    if (worst.link >= 0) out.push_back(worst);
  }
  return out;
}

std::string visualContainmentProblems(const RobotModel& m, double tolerance) {
  std::string out;
  for (const VisualExcess& e : visualExcess(m)) {
    if (e.distance <= tolerance) continue;
    const LinkGeometry& g = m.links[static_cast<size_t>(e.link)];
    const VisualPiece& v = m.visuals[static_cast<size_t>(e.piece)];
    out += fmt::format(
        "{}: vertex ({}, {}, {}) of {} ({}:{}) lies {} mm outside its {} (more than {} mm)\n",
        m.bodyName(g), formatFixed(e.vertex.x(), 2), formatFixed(e.vertex.y(), 2),
        formatFixed(e.vertex.z(), 2), v.shape.describe(), m.source, v.line,
        formatFixed(e.distance, 2), g.shape.describe(), formatNumber(tolerance));
  }
  return out;
}

}  // namespace olp
