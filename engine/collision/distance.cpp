#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include "engine/collision/distance.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/geometry/primitive_fit.hpp"

namespace olp::collision {

struct Geometry::Impl {
  Geometry::Kind kind = Geometry::Kind::Box;
  Shape shape;                                   ///< primitives
  TriangleMesh mesh;                             ///< meshes
  Eigen::AlignedBox3d local_bounds;              ///< in the geometry frame
  std::shared_ptr<fcl::CollisionGeometryd> fcl;  ///< empty for the half-space
  Pose X_GF = Pose::Identity();                  ///< FCL's centred frame in the geometry frame
  /// A mesh that is the closed surface of a convex solid (a BYU block, an STL hexagon): its
  /// penetration depth is measured as for a convex primitive, on its hull.
  bool convex_mesh = false;
  /// A mesh that is a box or a cylinder (fitPrimitive): measured as that primitive, whose frame
  /// lies at X_GP in the geometry (the mesh's) frame; `mesh` keeps its surface for pictures.
  bool fitted = false;
  Pose X_GP = Pose::Identity();
};

namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

// The half-extent slab that stands in for the floor's unbounded box (mm).
constexpr double kFloorReach = 1e7;
constexpr double kFloorDepth = 1e4;

/// A cylinder axis whose horizontal part is shorter than this (of a unit vector) is vertical.
constexpr double kVerticalAxis = 1e-12;
/// mm: FCL's GJK distance tolerance (its default, 1e-6, leaves micrometre errors); a distance
/// within it of 0 is contact.
constexpr double kFclTolerance = 1e-9;
/// A normal from EPA whose length is farther than this from 1 is no answer.
constexpr double kUnitNormalSlack = 1e-6;
/// mm: beyond EPA's depth, the hair by which A is moved out to certify the depth.
constexpr double kCertifyMargin = 1e-6;
/// Relative to |d1|^2 |d2|^2: two segments whose cross product squared is smaller are parallel.
constexpr double kParallelSegments = 1e-12;
/// Added to |R| in the separating-axis test against edges that are almost parallel (Gottschalk).
constexpr double kSatEpsilon = 1e-12;
/// The most triangle contacts FCL reports for a mesh pair whose depth is asked.
constexpr int kMaxMeshContacts = 100000;

std::shared_ptr<const Geometry::Impl> makeMesh(const TriangleMesh& mesh) {
  if (mesh.empty()) throw InputError("collision: an empty mesh has no surface to measure");
  auto impl = std::make_shared<Geometry::Impl>();
  impl->kind = Geometry::Kind::Mesh;
  impl->mesh = mesh;
  impl->local_bounds = meshBounds(mesh);
  impl->convex_mesh = closedConvex(mesh);
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    tris.emplace_back(static_cast<size_t>(t[0]), static_cast<size_t>(t[1]),
                      static_cast<size_t>(t[2]));
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(points.size()));
  bvh->addSubModel(points, tris);
  bvh->endModel();
  bvh->computeLocalAABB();
  impl->fcl = bvh;
  return impl;
}

// The lowest point in {S} of the geometry placed at X_SG (the support point along -z).
Vec3 lowestPoint(const Geometry::Impl& g, const Pose& X_SG) {
  const Vec3 down(0, 0, -1);
  switch (g.kind) {
    case Geometry::Kind::Box: {
      const Vec3 h = g.shape.box / 2;
      const Vec3 d = X_SG.linear().transpose() * down;  // -z in the geometry frame
      const Vec3 c(d.x() >= 0 ? h.x() : -h.x(), d.y() >= 0 ? h.y() : -h.y(),
                   d.z() >= 0 ? g.shape.box.z() : 0.0);
      return X_SG * c;
    }
    case Geometry::Kind::Cylinder: {
      const Vec3 axis = X_SG.linear().col(2);
      Vec3 radial = down - down.dot(axis) * axis;
      const double n = radial.norm();
      radial = n > kVerticalAxis ? Vec3(radial / n * g.shape.radius) : Vec3::Zero();
      const Vec3 c0 = X_SG.translation();
      const Vec3 c1 = c0 + axis * g.shape.height;
      const Vec3 p0 = c0 + radial, p1 = c1 + radial;
      return p0.z() <= p1.z() ? p0 : p1;
    }
    case Geometry::Kind::Sphere:
      return X_SG * g.shape.X_GF().translation() + down * g.shape.radius;
    case Geometry::Kind::Mesh: {
      Vec3 best = X_SG * g.mesh.vertices.front();
      for (const Vec3& v : g.mesh.vertices) {
        const Vec3 p = X_SG * v;
        if (p.z() < best.z()) best = p;
      }
      return best;
    }
    case Geometry::Kind::HalfSpace:
      break;
  }
  throw std::logic_error("collision: a half-space has no lowest point");
}

// Anything against a half-space: the lowest point decides, exactly, for convex pieces and
// meshes alike (a linear function over a polytope is least at a vertex).
DistanceResult halfSpaceDistance(const Geometry::Impl& g, const Pose& X_SG, const Pose& X_SH,
                                 bool signed_distance) {
  const Pose X_HS = X_SH.inverse();
  const Pose X_HG = X_HS * X_SG;
  const Vec3 p_H = lowestPoint(g, X_HG);
  DistanceResult r;
  r.distance = p_H.z();
  if (!signed_distance) r.distance = std::max(r.distance, 0.0);
  r.p_A = X_SH * p_H;
  r.p_B = X_SH * Vec3(p_H.x(), p_H.y(), 0);
  return r;
}

[[noreturn]] void unsupported(const Geometry& a, const Geometry& b) {
  throw std::logic_error("collision: no distance between " + a.describe() + " and " + b.describe());
}

}  // namespace

Geometry Geometry::fromShape(const Shape& shape) {
  if (shape.kind == Shape::Kind::Mesh) {
    TriangleMesh m = shapeMesh(shape);
    if (!m.empty())
      if (const std::optional<FittedPrimitive> f = fitPrimitive(m)) {
        auto impl = std::make_shared<Impl>(fromShape(f->shape).impl());
        impl->fitted = true;
        impl->X_GP = f->X_MP;
        impl->local_bounds = meshBounds(m);
        impl->mesh = std::move(m);
        return Geometry(impl);
      }
    return Geometry(makeMesh(m));
  }
  auto impl = std::make_shared<Impl>();
  impl->shape = shape;
  impl->local_bounds = shapeBounds(shape);
  switch (shape.kind) {
    case Shape::Kind::Box:
      if (!(shape.box.minCoeff() > 0))
        throw InputError("collision: a box needs positive sizes, not " + shape.describe());
      impl->kind = Kind::Box;
      impl->fcl = std::make_shared<fcl::Boxd>(shape.box.x(), shape.box.y(), shape.box.z());
      impl->X_GF = shape.X_GF();
      break;
    case Shape::Kind::Cylinder:
      if (!(shape.radius > 0 && shape.height > 0))
        throw InputError("collision: a cylinder needs a positive radius and height, not " +
                         shape.describe());
      impl->kind = Kind::Cylinder;
      impl->fcl = std::make_shared<fcl::Cylinderd>(shape.radius, shape.height);
      impl->X_GF = shape.X_GF();
      break;
    case Shape::Kind::Sphere:
      if (!(shape.radius > 0))
        throw InputError("collision: a sphere needs a positive radius, not " + shape.describe());
      impl->kind = Kind::Sphere;
      impl->fcl = std::make_shared<fcl::Sphered>(shape.radius);
      impl->X_GF = shape.X_GF();
      break;
    case Shape::Kind::Mesh:
      break;
  }
  return Geometry(impl);
}

Geometry Geometry::fromMesh(const TriangleMesh& mesh) {
  return Geometry(makeMesh(mesh));
}

Geometry Geometry::halfSpace() {
  auto impl = std::make_shared<Impl>();
  impl->kind = Kind::HalfSpace;
  impl->local_bounds = Eigen::AlignedBox3d(Vec3(-kFloorReach, -kFloorReach, -kFloorDepth),
                                           Vec3(kFloorReach, kFloorReach, 0));
  return Geometry(impl);
}

const Eigen::AlignedBox3d& Geometry::localBounds() const {
  return impl_->local_bounds;
}

TriangleMesh Geometry::surface(int segments) const {
  if (impl_->fitted) return impl_->mesh;
  switch (impl_->kind) {
    case Kind::Mesh:
      return impl_->mesh;
    case Kind::HalfSpace:
      return {};
    default:
      return primitiveMesh(impl_->shape, segments);
  }
}

bool Geometry::convex() const {
  return impl_->kind == Kind::Box || impl_->kind == Kind::Cylinder || impl_->kind == Kind::Sphere;
}

Eigen::AlignedBox3d Geometry::bounds(const Pose& X_SG_given) const {
  const Impl& g = *impl_;
  const Pose X_SG = g.fitted ? Pose(X_SG_given * g.X_GP) : X_SG_given;
  const Mat3 R = X_SG.linear();
  switch (g.kind) {
    case Kind::Box: {
      const Vec3 h = g.shape.box / 2;
      const Vec3 c = X_SG * g.shape.X_GF().translation();
      const Vec3 e = R.cwiseAbs() * h;
      return Eigen::AlignedBox3d(c - e, c + e);
    }
    case Kind::Cylinder: {
      const Vec3 axis = R.col(2);
      const Vec3 c0 = X_SG.translation(), c1 = c0 + axis * g.shape.height;
      Vec3 e;
      for (int i = 0; i < 3; ++i)
        e[i] = g.shape.radius * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
      return Eigen::AlignedBox3d(c0.cwiseMin(c1) - e, c0.cwiseMax(c1) + e);
    }
    case Kind::Sphere: {
      const Vec3 c = X_SG * g.shape.X_GF().translation();
      const Vec3 e = Vec3::Constant(g.shape.radius);
      return Eigen::AlignedBox3d(c - e, c + e);
    }
    case Kind::Mesh: {
      const Vec3 c = X_SG * g.local_bounds.center();
      const Vec3 e = R.cwiseAbs() * (g.local_bounds.sizes() / 2);
      return Eigen::AlignedBox3d(c - e, c + e);
    }
    case Kind::HalfSpace: {
      // Only a level floor is bounded this way; a tilted one would need the whole space.
      const Vec3 o = X_SG.translation();
      return Eigen::AlignedBox3d(Vec3(-kFloorReach, -kFloorReach, o.z() - kFloorDepth),
                                 Vec3(kFloorReach, kFloorReach, o.z()));
    }
  }
  return {};
}

std::string Geometry::describe() const {
  switch (impl_->kind) {
    case Kind::Box:
    case Kind::Cylinder:
    case Kind::Sphere:
      return impl_->fitted ? impl_->shape.describe() + " (a mesh)" : impl_->shape.describe();
    case Kind::Mesh:
      return "mesh (" + std::to_string(impl_->mesh.triangles.size()) + " triangles)";
    case Kind::HalfSpace:
      return "half-space";
  }
  return {};
}

namespace {

std::unique_ptr<btConvexShape> bulletShape(const Shape& s) {
  std::unique_ptr<btConvexShape> shape;
  switch (s.kind) {
    case Shape::Kind::Box:
      shape = std::make_unique<btBoxShape>(btVector3(s.box.x() / 2, s.box.y() / 2, s.box.z() / 2));
      break;
    case Shape::Kind::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, s.height / 2));
      break;
    case Shape::Kind::Sphere:
      return std::make_unique<btSphereShape>(s.radius);  // its margin is its radius
    case Shape::Kind::Mesh:
      throw std::logic_error("penetration: a mesh is not a convex primitive");
  }
  shape->setMargin(0);
  return shape;
}

btTransform bulletTransform(const Pose& X) {
  const Mat3& R = X.linear();
  const Vec3& p = X.translation();
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                 R(2, 1), R(2, 2)),
                     btVector3(p.x(), p.y(), p.z()));
}

double unsignedDistance(const Geometry::Impl& ga, const fcl::Transform3d& tf_a,
                        const Geometry::Impl& gb, const fcl::Transform3d& tf_b) {
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = kFclTolerance;
  fcl::DistanceResultd result;
  fcl::distance(ga.fcl.get(), tf_a, gb.fcl.get(), tf_b, request, result);
  return result.min_distance;
}

// A convex body for Bullet's GJK/EPA: a primitive, or a convex mesh's hull (margin 0).
std::unique_ptr<btConvexShape> bulletConvex(const Geometry::Impl& g) {
  if (g.kind != Geometry::Kind::Mesh) return bulletShape(g.shape);
  auto hull = std::make_unique<btConvexHullShape>();
  for (const Vec3& v : g.mesh.vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
  hull->recalcLocalAabb();
  hull->setMargin(0);
  return hull;
}

bool collides(const Geometry::Impl& ga, const fcl::Transform3d& tf_a, const Geometry::Impl& gb,
              const fcl::Transform3d& tf_b) {
  fcl::CollisionRequestd creq(1, false);
  creq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd cres;
  fcl::collide(ga.fcl.get(), tf_a, gb.fcl.get(), tf_b, creq, cres);
  return cres.isCollision();
}

// The depth and deepest points of two convex bodies (primitives, or closed convex meshes on
// their hulls) that touch or interpenetrate, from Bullet's GJK/EPA, certified: A moved out along
// the normal by the depth (and a hair) no longer meets B (for a mesh, FCL's collision test says
// so; its distance is not defined while surfaces cross). Empty where EPA gives no such answer.
std::optional<DistanceResult> certifiedEpaDepth(const Geometry::Impl& ga, const fcl::Transform3d& tf_a,
                                                const Geometry::Impl& gb,
                                                const fcl::Transform3d& tf_b) {
  auto sa = bulletConvex(ga), sb = bulletConvex(gb);
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(sa.get(), sb.get(), &simplex, &epa);
  btDiscreteCollisionDetectorInterface::ClosestPointInput in;
  in.m_transformA = bulletTransform(tf_a);
  in.m_transformB = bulletTransform(tf_b);
  btPointCollector out;
  gjk.getClosestPoints(in, out, nullptr);
  if (!out.m_hasResult) return std::nullopt;
  const Vec3 n(out.m_normalOnBInWorld.x(), out.m_normalOnBInWorld.y(), out.m_normalOnBInWorld.z());
  if (!n.allFinite() || std::abs(n.norm() - 1) >= kUnitNormalSlack) return std::nullopt;
  const Vec3 p_B(out.m_pointInWorld.x(), out.m_pointInWorld.y(), out.m_pointInWorld.z());
  const double depth = std::max(0.0, -static_cast<double>(out.m_distance));
  fcl::Transform3d moved = tf_a;
  moved.translation() += (depth + kCertifyMargin) * n;
  const bool mesh = ga.kind == Geometry::Kind::Mesh || gb.kind == Geometry::Kind::Mesh;
  if (mesh ? collides(ga, moved, gb, tf_b) : !(unsignedDistance(ga, moved, gb, tf_b) > 0))
    return std::nullopt;
  DistanceResult r;
  r.distance = -depth;
  r.p_B = p_B;
  r.p_A = p_B - depth * n;
  return r;
}

// The depth and deepest points of two convex primitives that touch or interpenetrate.
DistanceResult penetration(const Geometry::Impl& ga, const fcl::Transform3d& tf_a,
                           const Geometry::Impl& gb, const fcl::Transform3d& tf_b) {
  if (std::optional<DistanceResult> r = certifiedEpaDepth(ga, tf_a, gb, tf_b)) return *r;
  DistanceResult r;
  // EPA did not converge to a depth that separates: FCL's collision test (MPR) gives an
  // upper bound.
  fcl::CollisionRequestd creq(8, true);
  creq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd cres;
  fcl::collide(ga.fcl.get(), tf_a, gb.fcl.get(), tf_b, creq, cres);
  double depth = 0;
  for (size_t i = 0; i < cres.numContacts(); ++i) {
    const auto& ct = cres.getContact(i);
    if (i == 0 || ct.penetration_depth > depth) {
      depth = std::max(0.0, ct.penetration_depth);
      r.p_A = ct.pos + 0.5 * depth * ct.normal;
      r.p_B = ct.pos - 0.5 * depth * ct.normal;
    }
  }
  r.distance = -depth;
  return r;
}

}  // namespace

namespace {

// The closest points of segments [p0, p1] and [q0, q1] (Ericson, Real-Time Collision
// Detection, 5.1.9), as the squared distance.
double segmentSegment(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, Vec3& cp,
                      Vec3& cq) {
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2);
  const double denom = a * e - b * b;
  double s =
      denom > kParallelSegments * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  cp = p0 + d1 * s;
  cq = q0 + d2 * t;
  return (cp - cq).squaredNorm();
}

// Whether two boxes (half extents ha, hb; B's centre frame in A's is R, T) are apart: some of
// the 15 axes of the separating-axis test separates them (Gottschalk's OBB test).
bool boxesApart(const Vec3& ha, const Vec3& hb, const Mat3& R, const Vec3& T) {
  const Mat3 AR = R.cwiseAbs().array() + kSatEpsilon;
  for (int i = 0; i < 3; ++i)
    if (std::abs(T[i]) > ha[i] + AR.row(i).dot(hb)) return true;
  for (int j = 0; j < 3; ++j)
    if (std::abs(T.dot(R.col(j))) > AR.col(j).dot(ha) + hb[j]) return true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ha[i1] * AR(i2, j) + ha[i2] * AR(i1, j);
      const double rb = hb[j1] * AR(i, j2) + hb[j2] * AR(i, j1);
      if (std::abs(T[i2] * R(i1, j) - T[i1] * R(i2, j)) > ra + rb) return true;
    }
  return false;
}

// The corners of a box of half extents h about its centre, corner k at (+-x, +-y, +-z) by
// k's bits; its 12 edges as corner pairs, edges 4i to 4i + 3 parallel to axis i.
std::array<Vec3, 8> corners(const Vec3& h, const Mat3& R = Mat3::Identity(),
                            const Vec3& T = Vec3::Zero()) {
  std::array<Vec3, 8> c;
  for (int k = 0; k < 8; ++k)
    c[static_cast<size_t>(k)] =
        R * Vec3(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z()) + T;
  return c;
}
constexpr std::array<std::array<int, 2>, 12> kBoxEdges = {{{0, 1}, {2, 3}, {4, 5}, {6, 7},
                                                           {0, 2}, {1, 3}, {4, 6}, {5, 7},
                                                           {0, 4}, {1, 5}, {2, 6}, {3, 7}}};
/// mm: an edge pair is skipped only when it lies this much beyond the closest pair found, so
/// that rounding in the bound never skips a pair that would tie.
constexpr double kEdgeCull = 1e-9;

// Per edge of a box of half extents h (kBoxEdges' order): whether the points `other` reach
// in front of the planes of both faces the edge joins (within kEdgeCull).
std::array<bool, 12> edgesFacing(const Vec3& h, const std::array<Vec3, 8>& other) {
  Vec3 lo = other[0], hi = other[0];
  for (const Vec3& v : other) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  std::array<bool, 12> out{};
  for (size_t e = 0; e < kBoxEdges.size(); ++e) {
    const int axis = static_cast<int>(e / 4), corner = kBoxEdges[e][0];
    bool facing = true;
    for (int k = 0; k < 3; ++k) {
      if (k == axis) continue;
      // The edge's face across axis k: +h[k] if the corner's bit k is set, else -h[k].
      facing = facing && ((corner >> k) & 1 ? hi[k] >= h[k] - kEdgeCull : lo[k] <= -h[k] + kEdgeCull);
    }
    out[e] = facing;
  }
  return out;
}

}  // namespace

std::optional<DistanceResult> boxBoxDistance(const Vec3& size_a, const Pose& X_SA,
                                             const Vec3& size_b, const Pose& X_SB) {
  // In A's centre frame: B's centre frame is (R, T).
  const Vec3 ha = size_a / 2, hb = size_b / 2;
  const Pose C_A = X_SA * Eigen::Translation3d(0, 0, ha.z());
  const Pose C_B = X_SB * Eigen::Translation3d(0, 0, hb.z());
  const Mat3 R = C_A.linear().transpose() * C_B.linear();
  const Vec3 T = C_A.linear().transpose() * (C_B.translation() - C_A.translation());
  if (!boxesApart(ha, hb, R, T)) return std::nullopt;
  // Two convex polyhedra apart: their closest points lie on a vertex of one and a face of the
  // other, or on an edge of each. A vertex against the other box is exact by clamping.
  const std::array<Vec3, 8> a = corners(ha), b = corners(hb, R, T);
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_a, best_b;  // in A's centre frame
  for (const Vec3& v : b) {
    const Vec3 q = v.cwiseMax(-ha).cwiseMin(ha);
    const double d2 = (v - q).squaredNorm();
    if (d2 < best) best = d2, best_a = q, best_b = v;
  }
  const Mat3 Rt = R.transpose();
  std::array<Vec3, 8> a_in_b;  // A's corners in B's centre frame
  for (size_t k = 0; k < a.size(); ++k) {
    const Vec3& v = a[k];
    const Vec3 v_B = a_in_b[k] = Rt * (v - T);
    const Vec3 q = R * v_B.cwiseMax(-hb).cwiseMin(hb) + T;
    const double d2 = (v - q).squaredNorm();
    if (d2 < best) best = d2, best_a = v, best_b = q;
  }
  // Edge against edge. Where two edges hold the closest points inside them, the line from
  // one to the other leaves each edge between the normals of its two faces, so that the other
  // box reaches in front of both faces' planes: only the edges both of whose faces the other
  // box reaches past are tried. Of those, a pair is skipped when it cannot beat the closest
  // found so far: no point of an edge lies farther from its midpoint than half its length.
  const std::array<bool, 12> try_a = edgesFacing(ha, b), try_b = edgesFacing(hb, a_in_b);
  std::array<Vec3, 12> mid_a, mid_b;
  std::array<double, 12> half_a, half_b;
  for (size_t e = 0; e < kBoxEdges.size(); ++e) {
    const auto [i, j] = kBoxEdges[e];
    mid_a[e] = 0.5 * (a[static_cast<size_t>(i)] + a[static_cast<size_t>(j)]);
    mid_b[e] = 0.5 * (b[static_cast<size_t>(i)] + b[static_cast<size_t>(j)]);
    half_a[e] = ha[static_cast<int>(e / 4)];
    half_b[e] = hb[static_cast<int>(e / 4)];
  }
  double best_d = std::sqrt(best);
  for (size_t i = 0; i < kBoxEdges.size(); ++i)
    for (size_t j = 0; j < kBoxEdges.size(); ++j) {
      if (!try_a[i] || !try_b[j]) continue;
      const double reach = best_d + half_a[i] + half_b[j] + kEdgeCull;
      if ((mid_a[i] - mid_b[j]).squaredNorm() > reach * reach) continue;
      Vec3 p, q;
      const auto& ea = kBoxEdges[i];
      const auto& eb = kBoxEdges[j];
      const double d2 = segmentSegment(a[static_cast<size_t>(ea[0])], a[static_cast<size_t>(ea[1])],
                                       b[static_cast<size_t>(eb[0])], b[static_cast<size_t>(eb[1])], p, q);
      if (d2 < best) best = d2, best_a = p, best_b = q, best_d = std::sqrt(best);
    }
  DistanceResult r;
  r.distance = std::sqrt(best);
  if (!(r.distance > kBoxBoxContact)) return std::nullopt;
  r.p_A = C_A * best_a;
  r.p_B = C_A * best_b;
  return r;
}

namespace {

// distance() with each fitted mesh already placed as its primitive.
DistanceResult placedDistance(const Geometry& a, const Pose& X_SA, const Geometry& b,
                              const Pose& X_SB, bool signed_distance) {
  const Geometry::Impl& ga = a.impl();
  const Geometry::Impl& gb = b.impl();
  if (ga.kind == Geometry::Kind::HalfSpace && gb.kind == Geometry::Kind::HalfSpace)
    unsupported(a, b);
  // libccd asserts (and aborts the program) on a simplex of NaN or of points far beyond any
  // workcell: such a pose is a broken invariant upstream, reported as one, never an abort.
  for (const Pose* X : {&X_SA, &X_SB})
    if (!X->matrix().allFinite() || X->translation().cwiseAbs().maxCoeff() > kMaxPoseMagnitude)
      throw std::logic_error("collision: a pose that is not finite or lies beyond 1e9 mm, between " +
                             a.describe() + " and " + b.describe());
  if (gb.kind == Geometry::Kind::HalfSpace)
    return halfSpaceDistance(ga, X_SA, X_SB, signed_distance);
  if (ga.kind == Geometry::Kind::HalfSpace) {
    DistanceResult r = halfSpaceDistance(gb, X_SB, X_SA, signed_distance);
    std::swap(r.p_A, r.p_B);
    return r;
  }

  // Two boxes apart (most pairs of a workcell): in closed form.
  if (ga.kind == Geometry::Kind::Box && gb.kind == Geometry::Kind::Box)
    if (std::optional<DistanceResult> r = boxBoxDistance(ga.shape.box, X_SA, gb.shape.box, X_SB))
      return *r;

  const bool both_convex = a.convex() && b.convex();
  const fcl::Transform3d tf_a = X_SA * ga.X_GF, tf_b = X_SB * gb.X_GF;
  DistanceResult r;
  if (!both_convex) {
    // A pair with a mesh: FCL's distance is not defined once the surfaces cross (FCL 0.7
    // returns whatever it last held), so a collision test comes first, and the depth is the
    // deepest of the triangle contacts.
    r.penetration_exact = false;
    fcl::CollisionRequestd creq(signed_distance ? kMaxMeshContacts : 1, signed_distance);
    creq.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::CollisionResultd cres;
    fcl::collide(ga.fcl.get(), tf_a, gb.fcl.get(), tf_b, creq, cres);
    if (cres.isCollision()) {
      // Two convex solids, one of them a convex mesh (blocks stacked face to face): the depth
      // of their hulls, exact, where the triangle contacts give a meaningless one.
      const bool a_hull = a.convex() || ga.convex_mesh, b_hull = b.convex() || gb.convex_mesh;
      if (a_hull && b_hull) {
        if (std::optional<DistanceResult> h = certifiedEpaDepth(ga, tf_a, gb, tf_b)) {
          if (!signed_distance) h->distance = 0;
          return *h;
        }
      }
      r.distance = 0;
      double depth = 0;
      // FCL 0.7's triangle contacts carry a depth of either sign (negative against a sphere)
      // or none at all (0 against a box): an estimate at best.
      for (size_t i = 0; i < cres.numContacts(); ++i) {
        const auto& c = cres.getContact(i);
        if (i == 0 || std::abs(c.penetration_depth) > depth) {
          depth = std::abs(c.penetration_depth);
          r.p_A = r.p_B = c.pos;
        }
      }
      if (signed_distance) r.distance = -depth;
      return r;
    }
  }

  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = kFclTolerance;
  fcl::DistanceResultd result;
  fcl::distance(ga.fcl.get(), tf_a, gb.fcl.get(), tf_b, request, result);
  if (!(result.min_distance < std::numeric_limits<double>::max() / 2)) unsupported(a, b);
  // In contact, FCL 0.7's signed distance (libccd's EPA) aborts on touching faces (a block
  // standing on a table), and its collision test's depth (MPR) overestimates for cylinders.
  // The depth comes from Bullet's GJK/EPA, checked: pushing A out along EPA's normal by its
  // depth must separate the pair; where it does not, FCL's MPR depth (an upper bound) stands.
  if (signed_distance && both_convex && result.min_distance <= kFclTolerance)
    return penetration(ga, tf_a, gb, tf_b);

  r.distance = result.min_distance;
  r.p_A = result.nearest_points[0];
  r.p_B = result.nearest_points[1];
  // FCL 0.7 puts the mesh first in a mesh-primitive pair whatever the order asked, and gives
  // the points in {S}, except against a sphere (its own closed form), where each point is in
  // its own object's frame. Mesh-mesh and primitive pairs are in {S}.
  const bool a_mesh = ga.kind == Geometry::Kind::Mesh, b_mesh = gb.kind == Geometry::Kind::Mesh;
  if (a_mesh != b_mesh) {
    const int ia = a_mesh ? 0 : 1;
    r.p_A = result.nearest_points[ia];
    r.p_B = result.nearest_points[1 - ia];
    if (ga.kind == Geometry::Kind::Sphere || gb.kind == Geometry::Kind::Sphere) {
      r.p_A = tf_a * r.p_A;
      r.p_B = tf_b * r.p_B;
    }
  }
  if (!signed_distance) r.distance = std::max(r.distance, 0.0);
  return r;
}

}  // namespace

DistanceResult distance(const Geometry& a, const Pose& X_SA, const Geometry& b, const Pose& X_SB,
                        bool signed_distance) {
  const Geometry::Impl& ga = a.impl();
  const Geometry::Impl& gb = b.impl();
  if (!ga.fitted && !gb.fitted) return placedDistance(a, X_SA, b, X_SB, signed_distance);
  return placedDistance(a, ga.fitted ? Pose(X_SA * ga.X_GP) : X_SA, b,
                        gb.fitted ? Pose(X_SB * gb.X_GP) : X_SB, signed_distance);
}

}  // namespace olp::collision
