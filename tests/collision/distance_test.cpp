// FCL's distances checked against Bullet's own GJK/EPA (btGjkPairDetector) on seeded random
// convex pairs, the floor against closed forms, meshes against the primitives they mesh.

#include "engine/collision/distance.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/geometry/mesh.hpp"
#include "geometry/temp_dir.hpp"

namespace olp::collision {
namespace {

// A Bullet shape for a primitive, without collision margin where Bullet allows it (the
// sphere is a point whose margin is its radius, which GJK handles exactly).
std::unique_ptr<btConvexShape> bulletShape(const Shape& s) {
  std::unique_ptr<btConvexShape> shape;
  switch (s.kind) {
    case Shape::Kind::Box:
      shape = std::make_unique<btBoxShape>(btVector3(s.box.x() / 2, s.box.y() / 2, s.box.z() / 2));
      shape->setMargin(0);  // keeps the outer size, moves the margin into the box
      break;
    case Shape::Kind::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, s.height / 2));
      shape->setMargin(0);
      break;
    case Shape::Kind::Sphere:
      shape = std::make_unique<btSphereShape>(s.radius);
      break;
    case Shape::Kind::Mesh:
      break;
  }
  return shape;
}

// Bullet's shapes are centred; ours stand on their bottom face.
btTransform bulletPose(const Shape& s, const Pose& X_SG) {
  const double up = s.kind == Shape::Kind::Box        ? s.box.z() / 2
                    : s.kind == Shape::Kind::Cylinder ? s.height / 2
                                                      : s.radius;
  const Pose X = X_SG * Eigen::Translation3d(0, 0, up);
  const Mat3 R = X.linear();
  btTransform t;
  t.setBasis(
      btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)));
  t.setOrigin(btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
  return t;
}

struct BulletResult {
  double distance = 0;
  Vec3 p_B = Vec3::Zero();  ///< Bullet's point, on B
};

BulletResult bulletDistance(const Shape& a, const Pose& X_SA, const Shape& b, const Pose& X_SB) {
  auto sa = bulletShape(a), sb = bulletShape(b);
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(sa.get(), sb.get(), &simplex, &epa);
  btDiscreteCollisionDetectorInterface::ClosestPointInput in;
  in.m_transformA = bulletPose(a, X_SA);
  in.m_transformB = bulletPose(b, X_SB);
  btPointCollector out;
  gjk.getClosestPoints(in, out, nullptr);
  EXPECT_TRUE(out.m_hasResult);
  return {out.m_distance,
          Vec3(out.m_pointInWorld.x(), out.m_pointInWorld.y(), out.m_pointInWorld.z())};
}

// The support function max over the shape of p . n, for a primitive placed at X_SG.
double support(const Shape& s, const Pose& X_SG, const Vec3& n) {
  switch (s.kind) {
    case Shape::Kind::Box: {
      const Vec3 c = X_SG * Vec3(0, 0, s.box.z() / 2);
      return c.dot(n) + (X_SG.linear().transpose() * n).cwiseAbs().dot(s.box / 2);
    }
    case Shape::Kind::Cylinder: {
      const Vec3 c = X_SG * Vec3(0, 0, s.height / 2);
      const double an = X_SG.linear().col(2).dot(n);
      return c.dot(n) + s.height / 2 * std::abs(an) +
             s.radius * std::sqrt(std::max(0.0, 1 - an * an));
    }
    default:
      return (X_SG * Vec3(0, 0, s.radius)).dot(n) + s.radius;
  }
}

// A third referee for penetration depth: min over directions n of hA(n) + hB(-n), by dense
// sampling of the sphere of directions and local refinement.
double supportDepth(const Shape& a, const Pose& X_SA, const Shape& b, const Pose& X_SB) {
  auto f = [&](const Vec3& n) { return support(a, X_SA, n) + support(b, X_SB, -n); };
  // Refine from the best few samples: the function has several local minima.
  std::vector<std::pair<double, Vec3>> starts;
  const int N = 5000;
  for (int i = 0; i < N; ++i) {
    const double z = 1 - 2 * (i + 0.5) / N, r = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
    const Vec3 n(r * std::cos(phi), r * std::sin(phi), z);
    starts.emplace_back(f(n), n);
  }
  std::partial_sort(starts.begin(), starts.begin() + 20, starts.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  double fbest = starts.front().first;
  for (int s = 0; s < 20; ++s) {
    auto [fs, best] = starts[static_cast<size_t>(s)];
    for (double step = 0.05; step > 1e-8; step *= 0.8)
      for (int k = 0; k < 40; ++k) {
        const Vec3 n = (best + step * Vec3(g(rng), g(rng), g(rng))).normalized();
        if (const double v = f(n); v < fs) fs = v, best = n;
      }
    fbest = std::min(fbest, fs);
  }
  return fbest;
}

Shape randomConvex(std::mt19937& rng) {
  std::uniform_real_distribution<double> size(10, 120);
  switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
    case 0:
      return Shape::makeBox(size(rng), size(rng), size(rng));
    case 1:
      return Shape::makeCylinder(size(rng) / 2, size(rng));
    default:
      return Shape::makeSphere(size(rng) / 2);
  }
}

Pose randomPose(std::mt19937& rng, double reach) {
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(-reach, reach);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Vec3(u(rng), u(rng), u(rng));
  return X;
}

TEST(CollisionDistance, MatchesBulletGjkOnRandomSeparatedConvexPairs) {
  std::mt19937 rng(20240611);
  int separated = 0;
  for (int i = 0; i < 1000 && separated < 300; ++i) {
    const Shape a = randomConvex(rng), b = randomConvex(rng);
    const Pose X_SA = randomPose(rng, 150), X_SB = randomPose(rng, 150);
    const BulletResult ref = bulletDistance(a, X_SA, b, X_SB);
    if (ref.distance < 0.01) continue;  // touching or penetrating: the next test
    ++separated;
    const DistanceResult r = distance(Geometry::fromShape(a), X_SA, Geometry::fromShape(b), X_SB);
    SCOPED_TRACE(a.describe() + " / " + b.describe() + " pair " + std::to_string(i));
    EXPECT_NEAR(r.distance, ref.distance, 1e-3);
    EXPECT_NEAR((r.p_A - r.p_B).norm(), r.distance, 1e-3);
    // The nearest points are as good as sqrt(radius * distance error) on a curved surface.
    EXPECT_NEAR((r.p_B - ref.p_B).norm(), 0.0, 0.1);
    EXPECT_TRUE(r.penetration_exact);
  }
  EXPECT_EQ(separated, 300);
}

// FCL's GJK (libccd, as distance() calls it for other primitives) on two boxes standing on
// their bottom faces: the distance, or 0 when they touch or overlap.
double fclBoxBox(const Vec3& a, const Pose& X_SA, const Vec3& b, const Pose& X_SB) {
  const fcl::Boxd ba(a.x(), a.y(), a.z()), bb(b.x(), b.y(), b.z());
  const fcl::Transform3d ta = X_SA * Eigen::Translation3d(0, 0, a.z() / 2);
  const fcl::Transform3d tb = X_SB * Eigen::Translation3d(0, 0, b.z() / 2);
  fcl::CollisionRequestd creq;
  creq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd cres;
  fcl::collide(&ba, ta, &bb, tb, creq, cres);
  if (cres.isCollision()) return 0;
  fcl::DistanceRequestd req;
  req.gjk_solver_type = fcl::GST_LIBCCD;
  req.distance_tolerance = 1e-9;
  fcl::DistanceResultd res;
  fcl::distance(&ba, ta, &bb, tb, req, res);
  return res.min_distance;
}

// How far p lies outside the box of `size` at X_SG (0 inside or on it).
double outside(const Vec3& size, const Pose& X_SG, const Vec3& p) {
  const Vec3 q = X_SG.inverse() * p - Vec3(0, 0, size.z() / 2);
  return (q - q.cwiseMax(-size / 2).cwiseMin(size / 2)).norm();
}

TEST(CollisionDistance, BoxBoxClosedFormMatchesFclOnRandomPairs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> size(2, 120);
  int apart = 0, touching = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 a(size(rng), size(rng), size(rng)), b(size(rng), size(rng), size(rng));
    const Pose X_SA = randomPose(rng, 120), X_SB = randomPose(rng, 120);
    SCOPED_TRACE("pair " + std::to_string(i));
    const double ref = fclBoxBox(a, X_SA, b, X_SB);
    const std::optional<DistanceResult> r = boxBoxDistance(a, X_SA, b, X_SB);
    if (!r) {
      ++touching;
      EXPECT_LE(ref, kBoxBoxContact);
      continue;
    }
    ++apart;
    EXPECT_NEAR(r->distance, ref, 1e-6 * (1 + ref));
    EXPECT_NEAR((r->p_A - r->p_B).norm(), r->distance, 1e-9 * (1 + r->distance));
    EXPECT_LT(outside(a, X_SA, r->p_A), 1e-9 * (1 + r->distance));
    EXPECT_LT(outside(b, X_SB, r->p_B), 1e-9 * (1 + r->distance));
    // distance() takes the closed form for a box pair apart.
    const DistanceResult d = distance(Geometry::fromShape(Shape::makeBox(a.x(), a.y(), a.z())), X_SA,
                                      Geometry::fromShape(Shape::makeBox(b.x(), b.y(), b.z())), X_SB);
    EXPECT_EQ(d.distance, r->distance);
  }
  EXPECT_GT(apart, 1000);
  EXPECT_GT(touching, 200);  // both branches well covered: 288 of the 3000 pairs touch
}

TEST(CollisionDistance, BoxBoxClosedFormIsExactFaceToFaceAndEdgeToEdge) {
  // A plate 0.5 mm above another, faces parallel (every edge pair degenerate), then turned
  // 90 degrees about z, then a box standing on an edge over a face, and crossed edges.
  const Vec3 plate(40, 40, 10);
  Pose up = Pose::Identity();
  up.translation() = Vec3(3, -2, 10.5);
  std::optional<DistanceResult> r = boxBoxDistance(plate, Pose::Identity(), plate, up);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->distance, 0.5, 1e-12);
  up.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  r = boxBoxDistance(plate, Pose::Identity(), plate, up);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->distance, 0.5, 1e-12);
  // A 10 mm cube turned 45 degrees about x: its lowest edge hangs 5 sqrt(2) below its centre.
  Pose edge = Pose::Identity();
  edge.linear() = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitX()).toRotationMatrix();
  edge.translation() = Vec3(0, 0, 10 + 2 + 5 * std::sqrt(2.0)) - edge.linear() * Vec3(0, 0, 5);
  r = boxBoxDistance(plate, Pose::Identity(), Vec3(10, 10, 10), edge);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->distance, 2.0, 1e-9);
  // Touching: left to the general route, which reads 0.
  up.translation().z() = 10;
  EXPECT_FALSE(boxBoxDistance(plate, Pose::Identity(), plate, up));
  EXPECT_NEAR(distance(Geometry::fromShape(Shape::makeBox(40, 40, 10)), Pose::Identity(),
                       Geometry::fromShape(Shape::makeBox(40, 40, 10)), up).distance, 0.0, 1e-6);
}

TEST(CollisionDistance, AgreesWithBulletEpaOnPenetratingConvexPairs) {
  std::mt19937 rng(7);
  int penetrating = 0, disagreements = 0;
  for (int i = 0; i < 2000 && penetrating < 200; ++i) {
    const Shape a = randomConvex(rng), b = randomConvex(rng);
    const Pose X_SA = randomPose(rng, 40), X_SB = randomPose(rng, 40);
    const BulletResult ref = bulletDistance(a, X_SA, b, X_SB);
    if (ref.distance > -0.01) continue;
    ++penetrating;
    const DistanceResult r = distance(Geometry::fromShape(a), X_SA, Geometry::fromShape(b), X_SB);
    SCOPED_TRACE(a.describe() + " / " + b.describe() + " pair " + std::to_string(i));
    EXPECT_LT(r.distance, 0);
    const double truth = supportDepth(a, X_SA, b, X_SB);
    // Never shallower than the truth; exact but where EPA settles on a wrong face, which the
    // separation check catches, and then a bounded overestimate (MPR).
    EXPECT_GE(-r.distance, truth - 1e-3 * (1 + truth));
    EXPECT_LE(-r.distance, truth + 0.02 * truth + 0.05);
    if (std::abs(-r.distance - truth) > 1e-3 * (1 + truth)) {
      ++disagreements;
      EXPECT_GT(std::abs(-ref.distance - truth), 1e-3 * (1 + truth)) << "exact EPA was not used";
    }
    // Without the depth, a penetrating pair reads as touching.
    EXPECT_EQ(distance(Geometry::fromShape(a), X_SA, Geometry::fromShape(b), X_SB, false).distance,
              0.0);
  }
  EXPECT_EQ(penetrating, 200);
  EXPECT_LE(disagreements, 4);  // exact on at least 98% of them
}

TEST(CollisionDistance, PrimitivesStandOnTheirBottomFace) {
  // Two spheres of radius 10 side by side on the same plane: centres 30 apart.
  const Geometry s = Geometry::fromShape(Shape::makeSphere(10));
  const Pose X1 = Pose::Identity();
  const Pose X2(Eigen::Translation3d(30, 0, 0));
  DistanceResult r = distance(s, X1, s, X2);
  EXPECT_NEAR(r.distance, 10, 1e-9);
  EXPECT_NEAR((r.p_A - Vec3(10, 0, 10)).norm(), 0, 1e-6);
  EXPECT_NEAR((r.p_B - Vec3(20, 0, 10)).norm(), 0, 1e-6);

  // A box 20 high under a cylinder standing 25 up: 5 mm gap.
  const Geometry box = Geometry::fromShape(Shape::makeBox(40, 40, 20));
  const Geometry cyl = Geometry::fromShape(Shape::makeCylinder(10, 30));
  r = distance(box, Pose::Identity(), cyl, Pose(Eigen::Translation3d(0, 0, 25)));
  EXPECT_NEAR(r.distance, 5, 1e-6);
  EXPECT_NEAR(r.p_A.z(), 20, 1e-6);
  EXPECT_NEAR(r.p_B.z(), 25, 1e-6);
}

TEST(CollisionDistance, FloorIsExactForPrimitivesAndMeshes) {
  const Geometry floor = Geometry::halfSpace();
  const Pose X_SF(Eigen::Translation3d(0, 0, -5));
  // A box 10 x 20 x 30 turned 90 degrees about x lies on its side: lowest face at z - 10.
  Pose X = Pose::Identity();
  X.translation() = Vec3(100, 50, 20);
  X.linear() = Eigen::AngleAxisd(kPi / 2, Vec3::UnitX()).toRotationMatrix();
  const Shape box = Shape::makeBox(10, 20, 30);
  DistanceResult r = distance(Geometry::fromShape(box), X, floor, X_SF);
  EXPECT_NEAR(r.distance, 20 - 10 + 5, 1e-9);
  EXPECT_NEAR(r.p_B.z(), -5, 1e-12);
  EXPECT_NEAR(r.p_A.z(), 10, 1e-9);
  // The same box as a mesh, and the floor as the first of the pair.
  r = distance(floor, X_SF, Geometry::fromMesh(primitiveMesh(box)), X);
  EXPECT_NEAR(r.distance, 15, 1e-9);
  EXPECT_NEAR(r.p_A.z(), -5, 1e-12);
  EXPECT_NEAR(r.p_B.z(), 10, 1e-9);
  // A cylinder tilted 30 degrees: its rim's lowest point, r sin 30 below its bottom centre.
  X.linear() = Eigen::AngleAxisd(kPi / 6, Vec3::UnitY()).toRotationMatrix();
  X.translation() = Vec3(0, 0, 2);
  r = distance(Geometry::fromShape(Shape::makeCylinder(10, 40)), X, floor, X_SF);
  EXPECT_NEAR(r.distance, 2 - 10 * 0.5 + 5, 1e-9);
  // A sphere sunk 3 mm into the floor: a negative, exact depth.
  r = distance(Geometry::fromShape(Shape::makeSphere(8)), Pose(Eigen::Translation3d(1, 2, -8)),
               floor, X_SF);
  EXPECT_NEAR(r.distance, -3, 1e-12);
  EXPECT_TRUE(r.penetration_exact);
  EXPECT_THROW(distance(floor, X_SF, floor, Pose::Identity()), std::logic_error);
}

TEST(CollisionDistance, APoseThatIsNotFiniteIsAnErrorNotAnAbort) {
  // libccd asserted "A is not in region 1" (SIGABRT) on such poses, from physics gone wrong.
  const Geometry box = Geometry::fromShape(Shape::makeBox(30, 30, 30));
  const Geometry cyl = Geometry::fromShape(Shape::makeCylinder(10, 40));
  Pose nan = Pose::Identity();
  nan.translation() = Vec3(std::nan(""), 0, 0);
  Pose far = Pose::Identity();
  far.translation() = Vec3(0, 0, 1e300);
  EXPECT_THROW(distance(box, nan, cyl, Pose::Identity()), std::logic_error);
  EXPECT_THROW(distance(box, Pose::Identity(), cyl, far), std::logic_error);
  EXPECT_THROW(distance(box, far, box, Pose::Identity()), std::logic_error);
}

TEST(CollisionDistance, BoxMeshMeasuresLikeTheBoxPrimitive) {
  std::mt19937 rng(99);
  int checked = 0;
  for (int i = 0; i < 200 && checked < 60; ++i) {
    const Shape box = Shape::makeBox(30, 50, 20);
    const Geometry prim = Geometry::fromShape(box);
    const Geometry mesh = Geometry::fromMesh(primitiveMesh(box));
    EXPECT_FALSE(mesh.convex());
    const Shape other = randomConvex(rng);
    const Geometry g = Geometry::fromShape(other);
    const Pose X_SA = randomPose(rng, 120), X_SB = randomPose(rng, 120);
    const DistanceResult ref = distance(prim, X_SA, g, X_SB);
    if (ref.distance < 0.01) continue;
    ++checked;
    SCOPED_TRACE(other.describe() + " pair " + std::to_string(i));
    const DistanceResult r = distance(mesh, X_SA, g, X_SB);
    EXPECT_NEAR(r.distance, ref.distance, 1e-6);
    EXPECT_NEAR((r.p_A - r.p_B).norm(), r.distance, 1e-6);  // nearest points in {S}
    // Points on curved surfaces are as good as sqrt(radius * distance error).
    EXPECT_LT((r.p_A - ref.p_A).norm(), 0.02);
    EXPECT_LT((r.p_B - ref.p_B).norm(), 0.02);
    const DistanceResult swapped = distance(g, X_SB, mesh, X_SA);
    EXPECT_NEAR(swapped.distance, ref.distance, 1e-6);
    EXPECT_LT((swapped.p_A - ref.p_B).norm(), 0.02);
    // Mesh against mesh (both as bounding-volume hierarchies).
    if (other.kind == Shape::Kind::Box) {
      const DistanceResult mm =
          distance(mesh, X_SA, Geometry::fromMesh(primitiveMesh(other)), X_SB);
      EXPECT_NEAR(mm.distance, ref.distance, 1e-6);
      EXPECT_NEAR((mm.p_A - mm.p_B).norm(), mm.distance, 1e-6);
      EXPECT_LT((mm.p_A - r.p_A).norm(), 0.02);
    }
  }
  EXPECT_EQ(checked, 60);
}

// Mesh parts that are a box and a cylinder (a BYU file, each part placed off its own frame)
// are those primitives: on random poses, apart and in contact, they measure as the primitive
// placed where the part lies, and, while apart, as the mesh itself does.
TEST(CollisionDistance, MeshPartsThatAreBoxesOrCylindersMeasureAsThosePrimitives) {
  test::TempDir dir;
  const Shape box = Shape::makeBox(40, 79, 40), cyl = Shape::makeCylinder(20, 50);
  const Pose X_MB = poseFromXyzRzyx(350, 80, 0, {0, 0, 0});
  const Pose X_MC = poseFromXyzRzyx(-30, 12, 5, {20, 35, -10});
  MeshParts file;
  TriangleMesh b = primitiveMesh(box), c = primitiveMesh(cyl, 256);
  for (Vec3& v : b.vertices) v = X_MB * v;
  for (Vec3& v : c.vertices) v = X_MC * v;
  file.parts = {b, c};
  file.names = {"", ""};
  const std::string path = dir.write("parts.byu", writeByu(file));
  const Geometry mesh_box = Geometry::fromShape(Shape::makeMesh(path, "1"));
  const Geometry mesh_cyl = Geometry::fromShape(Shape::makeMesh(path, "2"));
  EXPECT_EQ(mesh_box.describe(), "box 40 79 40 (a mesh)");
  EXPECT_TRUE(mesh_box.convex());
  EXPECT_TRUE(mesh_cyl.convex());
  EXPECT_EQ(mesh_box.surface().triangles.size(), b.triangles.size());  // pictures: the mesh
  const Geometry prim_box = Geometry::fromShape(box), prim_cyl = Geometry::fromShape(cyl);
  const Geometry raw_box = Geometry::fromMesh(b);
  std::mt19937 rng(2024);
  int apart = 0, contact = 0;
  for (int i = 0; i < 600; ++i) {
    const Shape other = randomConvex(rng);
    const Geometry g = Geometry::fromShape(other);
    // The part's frame anywhere; the other body near the part.
    const Pose X_SM = randomPose(rng, 200);
    const bool use_box = i % 2 == 0;
    const Pose X_SP = X_SM * (use_box ? X_MB : X_MC);
    const Pose X_SB = X_SP * randomPose(rng, 70);
    SCOPED_TRACE(other.describe() + (use_box ? " / box part " : " / cylinder part ") +
                 std::to_string(i));
    const DistanceResult ref = distance(use_box ? prim_box : prim_cyl, X_SP, g, X_SB);
    const DistanceResult r = distance(use_box ? mesh_box : mesh_cyl, X_SM, g, X_SB);
    EXPECT_NEAR(r.distance, ref.distance, 1e-6);
    EXPECT_EQ(r.penetration_exact, ref.penetration_exact);
    if (ref.distance > 0) {
      EXPECT_NEAR((r.p_A - r.p_B).norm(), r.distance, 1e-6);
    }
    const DistanceResult swapped = distance(g, X_SB, use_box ? mesh_box : mesh_cyl, X_SM);
    EXPECT_NEAR(swapped.distance, ref.distance, 1e-6);
    (ref.distance > 0 ? apart : contact)++;
    if (use_box && ref.distance > 0.01) {
      EXPECT_NEAR(distance(raw_box, X_SM, g, X_SB).distance, ref.distance, 1e-6);
    }
    // Bounds: the primitive's, where the part lies.
    const Eigen::AlignedBox3d bb = (use_box ? mesh_box : mesh_cyl).bounds(X_SM);
    const Eigen::AlignedBox3d pb = (use_box ? prim_box : prim_cyl).bounds(X_SP);
    EXPECT_LT((bb.min() - pb.min()).norm() + (bb.max() - pb.max()).norm(), 1e-6);
  }
  EXPECT_GT(apart, 100);
  EXPECT_GT(contact, 100);
}

// Two 40 mm cubes 100 mm apart as one mesh: a closed surface, but not of a convex solid.
TriangleMesh twoCubes() {
  TriangleMesh m = primitiveMesh(Shape::makeBox(40, 40, 40));
  const TriangleMesh other = m;
  const int n = static_cast<int>(m.vertices.size());
  for (const Vec3& v : other.vertices) m.vertices.push_back(v + Vec3(100, 0, 0));
  for (const auto& t : other.triangles) m.triangles.push_back(t + Eigen::Vector3i(n, n, n));
  return m;
}

TEST(CollisionDistance, MeshPenetrationIsNegativeButNotExact) {
  const Geometry mesh = Geometry::fromMesh(twoCubes());
  const Geometry sphere = Geometry::fromShape(Shape::makeSphere(10));
  // The sphere's centre 5 mm inside the box's top face.
  const DistanceResult r =
      distance(mesh, Pose::Identity(), sphere, Pose(Eigen::Translation3d(0, 0, 25)));
  EXPECT_NEAR(r.distance, -5, 1e-6);  // against a sphere FCL's contact depth is right
  EXPECT_FALSE(r.penetration_exact);
  // Against a box the surfaces cross but FCL gives no depth: zero, not a gap.
  const DistanceResult rb =
      distance(mesh, Pose::Identity(), Geometry::fromShape(Shape::makeBox(10, 10, 10)),
               Pose(Eigen::Translation3d(0, 0, 35)));
  EXPECT_LE(rb.distance, 0);
  EXPECT_FALSE(rb.penetration_exact);
  EXPECT_EQ(distance(mesh, Pose::Identity(), sphere, Pose(Eigen::Translation3d(0, 0, 25)), false)
                .distance,
            0.0);
}

// A closed convex mesh (a BYU block) in contact with another convex body is measured on its
// hull, as the primitive is: blocks stacked face to face touch, they do not read as one block
// deep inside the other.
TEST(CollisionDistance, ConvexMeshesInContactMeasureLikeTheirPrimitives) {
  const Shape cube = Shape::makeBox(30, 30, 30);
  const Geometry prim = Geometry::fromShape(cube);
  const Geometry mesh = Geometry::fromMesh(primitiveMesh(cube));
  const auto at = [](double x, double y, double z) { return Pose(Eigen::Translation3d(x, y, z)); };
  for (const double z : {30.0, 29.0, 25.5}) {
    SCOPED_TRACE("the upper block's bottom at z = " + std::to_string(z));
    const DistanceResult mm = distance(mesh, Pose::Identity(), mesh, at(3, -4, z));
    const DistanceResult ref = distance(prim, Pose::Identity(), prim, at(3, -4, z));
    EXPECT_NEAR(ref.distance, z - 30, 1e-6);
    EXPECT_NEAR(mm.distance, z - 30, 1e-6);
    EXPECT_TRUE(mm.penetration_exact);
    EXPECT_NEAR(distance(mesh, Pose::Identity(), prim, at(3, -4, z)).distance, z - 30, 1e-6);
    EXPECT_NEAR(distance(prim, Pose::Identity(), mesh, at(3, -4, z)).distance, z - 30, 1e-6);
  }
  // Random poses in contact: the mesh's depth is the primitive's, against boxes, cylinders,
  // spheres and the other block as a mesh.
  std::mt19937 rng(41);
  int checked = 0;
  for (int i = 0; i < 2000 && checked < 60; ++i) {
    const Shape other = randomConvex(rng);
    const Geometry g = Geometry::fromShape(other);
    const Pose X_SA = randomPose(rng, 25), X_SB = randomPose(rng, 25);
    const DistanceResult ref = distance(prim, X_SA, g, X_SB);
    if (ref.distance >= 0 || !ref.penetration_exact) continue;
    ++checked;
    SCOPED_TRACE(other.describe() + " pair " + std::to_string(i));
    const DistanceResult r = distance(mesh, X_SA, g, X_SB);
    EXPECT_NEAR(r.distance, ref.distance, 1e-4);
    EXPECT_TRUE(r.penetration_exact);
    if (other.kind == Shape::Kind::Box) {
      EXPECT_NEAR(distance(mesh, X_SA, Geometry::fromMesh(primitiveMesh(other)), X_SB).distance,
                  ref.distance, 1e-4);
    }
  }
  EXPECT_EQ(checked, 60);
}

TEST(CollisionDistance, BoundsHoldTheSurfaceTightly) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const Shape s = randomConvex(rng);
    const Pose X = randomPose(rng, 100);
    const Eigen::AlignedBox3d box = Geometry::fromShape(s).bounds(X);
    Eigen::AlignedBox3d hull;
    for (const Vec3& v : primitiveMesh(s, 256).vertices) {
      const Vec3 p = X * v;
      EXPECT_TRUE(box.exteriorDistance(p) < 1e-9) << s.describe();
      hull.extend(p);
    }
    // The facetted surface reaches to within the facets' sag of each face of the box.
    const double sag = s.kind == Shape::Kind::Box ? 1e-9 : 0.01 * s.radius + 1e-9;
    EXPECT_LT((hull.min() - box.min()).cwiseAbs().maxCoeff(), sag) << s.describe();
    EXPECT_LT((hull.max() - box.max()).cwiseAbs().maxCoeff(), sag) << s.describe();
  }
}

TEST(CollisionDistance, RejectsPrimitivesOfNoSize) {
  EXPECT_THROW(Geometry::fromShape(Shape::makeBox(10, 0, 10)), InputError);
  EXPECT_THROW(Geometry::fromShape(Shape::makeCylinder(0, 10)), InputError);
  EXPECT_THROW(Geometry::fromShape(Shape::makeSphere(-1)), InputError);
  EXPECT_THROW(Geometry::fromMesh(TriangleMesh{}), InputError);
}

}  // namespace
}  // namespace olp::collision
