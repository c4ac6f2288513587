#include "engine/physics/world.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/geometry/primitive_fit.hpp"

namespace olp::physics {

btTransform toBt(const Pose& X) {
  const Eigen::Matrix3d R = X.linear();
  const Vec3 p = X.translation() * kM;
  return btTransform(
      btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
      btVector3(p.x(), p.y(), p.z()));
}

Pose fromBt(const btTransform& T) {
  Pose X = Pose::Identity();
  const btMatrix3x3& B = T.getBasis();
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = B[i][j];
  X.linear() = R;
  X.translation() = Vec3(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z()) / kM;
  return X;
}

void makeShape(Item& it, const Shape& s, bool concave) {
  switch (s.kind) {
    case Shape::Kind::Box:
      it.shape =
          std::make_unique<btBoxShape>(btVector3(s.box.x(), s.box.y(), s.box.z()) * (0.5 * kM));
      it.X_OC = s.X_GF();
      break;
    case Shape::Kind::Cylinder:
      it.shape = std::make_unique<btCylinderShapeZ>(
          btVector3(s.radius * kM, s.radius * kM, s.height * 0.5 * kM));
      it.X_OC = s.X_GF();
      break;
    case Shape::Kind::Sphere:
      it.shape = std::make_unique<btSphereShape>(s.radius * kM);
      it.X_OC = s.X_GF();
      break;
    case Shape::Kind::Mesh: {
      const TriangleMesh m = shapeMesh(s);
      if (m.empty()) throw InputError("mesh " + s.describe() + " has no triangles");
      // A mesh that is a box or a cylinder is that primitive (the sweep measures it so too).
      if (const std::optional<FittedPrimitive> f = fitPrimitive(m)) {
        makeShape(it, f->shape, concave);
        it.X_OC = f->X_MP * it.X_OC;
        it.X_OP = f->X_MP;
        return;
      }
      // Static meshes may be concave (trays, fixtures); moving ones are their convex hull.
      const Eigen::AlignedBox3d bounds = meshBounds(m);
      const Vec3 c = bounds.center();
      it.X_OC = Eigen::Translation3d(c);
      it.X_OP = Eigen::Translation3d(c.x(), c.y(), bounds.min().z());
      it.volume = std::abs(shapeVolume(s, &m));
      auto v = [&](int i) {
        const Vec3 p = (m.vertices[static_cast<size_t>(i)] - c) * kM;
        return btVector3(p.x(), p.y(), p.z());
      };
      if (concave) {
        it.triangles = std::make_unique<btTriangleMesh>();
        for (const auto& t : m.triangles) it.triangles->addTriangle(v(t[0]), v(t[1]), v(t[2]));
        it.shape = std::make_unique<btBvhTriangleMeshShape>(it.triangles.get(), true);
      } else {
        // Bullet puts a hull's margin outside its points (a box's inside its size): the hull
        // is shrunk by the margin first, so that the part keeps its size and rests on its
        // faces, not a margin above them.
        std::vector<double> coords;
        coords.reserve(3 * m.vertices.size());
        for (size_t i = 0; i < m.vertices.size(); ++i) {
          const btVector3 p = v(static_cast<int>(i));
          coords.insert(coords.end(), {p.x(), p.y(), p.z()});
        }
        btConvexHullComputer shrunk;
        const double by =
            shrunk.compute(coords.data(), 3 * sizeof(double), static_cast<int>(m.vertices.size()),
                           kMargin, kHullShrinkClamp);
        auto hull = std::make_unique<btConvexHullShape>();
        if (by > 0 && shrunk.vertices.size() >= 4) {
          for (int i = 0; i < shrunk.vertices.size(); ++i)
            hull->addPoint(shrunk.vertices[i], false);
        } else {  // too thin to shrink: the points as they are
          for (size_t i = 0; i < m.vertices.size(); ++i)
            hull->addPoint(v(static_cast<int>(i)), false);
        }
        hull->recalcLocalAabb();
        it.shape = std::move(hull);
      }
      break;
    }
  }
  if (s.kind != Shape::Kind::Mesh) it.volume = shapeVolume(s);
  if (s.kind != Shape::Kind::Sphere) it.shape->setMargin(kMargin);
}

bool insideBy(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p, double margin) {
  if (points.size() < 3) return false;
  // The hull by Andrew's monotone chain, counter-clockwise.
  std::vector<Eigen::Vector2d> pts(points);
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return false;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d e = b - a;
    // The signed distance of p to the left of edge a -> b.
    if (cross(a, b, p) / e.norm() < margin) return false;
  }
  return true;
}

}  // namespace olp::physics
