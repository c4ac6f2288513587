#include "engine/geometry/primitive_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace olp {
namespace {

// Past this many vertex-plane tests a mesh is not examined for convexity; CAD parts of that
// size are seldom convex.
constexpr double kMaxConvexityTests = 4e6;
/// A vertex this far beyond a face's plane, times the mesh's diagonal (mm, at least 1), is on it.
constexpr double kConvexitySlack = 1e-6;
/// mm^2: a triangle whose edges' cross product is shorter is degenerate.
constexpr double kDegenerateTriangle = 1e-12;
/// Two facet normals whose |cos| exceeds this point one way (1.4e-3 rad apart at most). They
/// only propose the primitive's axes; the fit itself is checked on the vertices.
constexpr double kSameDirection = 1 - 1e-6;
/// Below this |cos| a facet direction is across the first one (a box's second axis).
constexpr double kAcross = 1e-3;

// The mesh's facet directions (up to sign), each with the area of its facets, largest first.
struct Direction {
  Vec3 u;
  double area;
};
std::vector<Direction> facetDirections(const TriangleMesh& m) {
  std::vector<Direction> out;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Vec3& a = m.vertices[static_cast<size_t>(t[0])];
    const Vec3 n = (m.vertices[static_cast<size_t>(t[1])] - a)
                       .cross(m.vertices[static_cast<size_t>(t[2])] - a);
    const double len = n.norm();
    if (len < kDegenerateTriangle) continue;
    const Vec3 u = n / len;
    auto it = std::find_if(out.begin(), out.end(), [&](const Direction& d) {
      return std::abs(d.u.dot(u)) > kSameDirection;
    });
    if (it == out.end())
      out.push_back({u, len / 2});
    else
      it->area += len / 2;
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Direction& a, const Direction& b) { return a.area > b.area; });
  return out;
}

// u or -u, whichever points along the mesh frame's axis k (its first nonzero component of
// k, k+1, k+2 positive), so that a primitive lying as the mesh's axes do gets their frame.
Vec3 signedAlong(const Vec3& u, int k) {
  for (int j = 0; j < 3; ++j) {
    const double c = u[(k + j) % 3];
    if (c != 0) return c > 0 ? u : Vec3(-u);
  }
  return u;
}

std::optional<FittedPrimitive> fitBox(const TriangleMesh& m, const std::vector<Direction>& dirs,
                                      double tol) {
  if (dirs.size() < 2) return std::nullopt;
  const Vec3 u1 = dirs[0].u;
  const Direction* across = nullptr;
  for (size_t k = 1; k < dirs.size() && !across; ++k)
    if (std::abs(dirs[k].u.dot(u1)) < kAcross) across = &dirs[k];
  if (!across) return std::nullopt;
  const Vec3 u2 = (across->u - across->u.dot(u1) * u1).normalized();
  std::array<Vec3, 3> axes{u1, u2, u1.cross(u2)};
  // The box's z: the axis nearest the mesh's z; its x: the nearer of the others to the mesh's x.
  auto nearest = [&](int k, int skip) {
    int best = -1;
    for (int i = 0; i < 3; ++i)
      if (i != skip && (best < 0 || std::abs(axes[static_cast<size_t>(i)][k]) >
                                        std::abs(axes[static_cast<size_t>(best)][k])))
        best = i;
    return best;
  };
  const int iz = nearest(2, -1), ix = nearest(0, iz);
  Mat3 R;
  R.col(2) = signedAlong(axes[static_cast<size_t>(iz)], 2);
  R.col(0) = signedAlong(axes[static_cast<size_t>(ix)], 0);
  R.col(1) = R.col(2).cross(R.col(0));
  const Mat3 Rt = R.transpose();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& v : m.vertices) {
    const Vec3 p = Rt * v;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 size = hi - lo;
  if (!(size.minCoeff() > tol)) return std::nullopt;
  // Every vertex lies in the box; the box lies within tol of the hull where each corner does
  // (the box is the hull of its corners).
  for (int k = 0; k < 8; ++k) {
    const Vec3 c(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    const bool near = std::any_of(m.vertices.begin(), m.vertices.end(),
                                  [&](const Vec3& v) { return (Rt * v - c).norm() <= tol; });
    if (!near) return std::nullopt;
  }
  FittedPrimitive f;
  f.shape = Shape::makeBox(size.x(), size.y(), size.z());
  f.X_MP.linear() = R;
  f.X_MP.translation() = R * Vec3((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2, lo.z());
  return f;
}

std::optional<FittedPrimitive> fitCylinder(const TriangleMesh& m,
                                           const std::vector<Direction>& dirs, double tol) {
  if (dirs.empty()) return std::nullopt;
  // The caps are the largest facets of a fine cylinder: their normal is its axis.
  const Vec3 a = signedAlong(dirs[0].u, 2);
  Vec3 x = Vec3::UnitX() - a.x() * a;
  if (x.norm() < 0.5) x = Vec3::UnitY() - a.y() * a;
  x.normalize();
  const Vec3 y = a.cross(x);
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(t0), hi = -lo;
  for (const Vec3& v : m.vertices) {
    t0 = std::min(t0, v.dot(a));
    t1 = std::max(t1, v.dot(a));
    const Eigen::Vector2d p(v.dot(x), v.dot(y));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d c = (lo + hi) / 2;
  double r = 0;
  for (const Vec3& v : m.vertices)
    r = std::max(r, (Eigen::Vector2d(v.dot(x), v.dot(y)) - c).norm());
  if (!(r > tol && t1 - t0 > tol)) return std::nullopt;
  // Every vertex lies in the cylinder. Each cap's circle lies within tol of the hull where,
  // between each two neighbouring vertices on it (by angle, less than half a turn apart), the
  // chord is that near every point of the arc: the arc's points are within r - min(r1, r2)
  // cos(gap / 2) of the chord radially, and within the vertices' offset from the cap's plane.
  for (const double cap : {t0, t1}) {
    std::vector<std::pair<double, double>> ring;  // (angle, radius)
    double off = 0;
    for (const Vec3& v : m.vertices) {
      const double dt = std::abs(v.dot(a) - cap);
      const Eigen::Vector2d p = Eigen::Vector2d(v.dot(x), v.dot(y)) - c;
      if (dt > tol || p.norm() < r - tol) continue;
      ring.emplace_back(std::atan2(p.y(), p.x()), p.norm());
      off = std::max(off, dt);
    }
    if (ring.size() < 3) return std::nullopt;
    std::sort(ring.begin(), ring.end());
    for (size_t k = 0; k < ring.size(); ++k) {
      const auto& [ang1, r1] = ring[k];
      const auto& [ang2, r2] = ring[(k + 1) % ring.size()];
      const double gap = k + 1 < ring.size() ? ang2 - ang1 : ang2 + 2 * kPi - ang1;
      if (gap >= kPi) return std::nullopt;
      if (std::hypot(r - std::min(r1, r2) * std::cos(gap / 2), off) > tol) return std::nullopt;
    }
  }
  FittedPrimitive f;
  f.shape = Shape::makeCylinder(r, t1 - t0);
  f.X_MP.linear().col(0) = x;
  f.X_MP.linear().col(1) = y;
  f.X_MP.linear().col(2) = a;
  f.X_MP.translation() = c.x() * x + c.y() * y + t0 * a;
  return f;
}

}  // namespace

bool closedConvex(const TriangleMesh& mesh) {
  const double n_tests =
      static_cast<double>(mesh.triangles.size()) * static_cast<double>(mesh.vertices.size());
  if (mesh.triangles.size() < 4 || n_tests > kMaxConvexityTests) return false;
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, n] : edges)
    if (n != 2) return false;
  const double eps = kConvexitySlack * std::max(1.0, meshBounds(mesh).diagonal().norm());  // mm
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<size_t>(t[0])];
    const Vec3 n = (mesh.vertices[static_cast<size_t>(t[1])] - a)
                       .cross(mesh.vertices[static_cast<size_t>(t[2])] - a);
    if (n.norm() < kDegenerateTriangle) return false;  // leave it to the general case
    const Vec3 u = n.normalized();
    bool above = false, below = false;
    for (const Vec3& v : mesh.vertices) {
      const double d = u.dot(v - a);
      above = above || d > eps;
      below = below || d < -eps;
    }
    if (above && below) return false;
  }
  return true;
}

std::optional<FittedPrimitive> fitPrimitive(const TriangleMesh& mesh, double tolerance) {
  if (!closedConvex(mesh)) return std::nullopt;
  const std::vector<Direction> dirs = facetDirections(mesh);
  if (auto box = fitBox(mesh, dirs, tolerance)) return box;
  return fitCylinder(mesh, dirs, tolerance);
}

}  // namespace olp
