// The collision model and world of a cell: bodies where forward kinematics puts them, the
// fingers `opening` apart, a mesh file shared by several bodies built once, and a broadphase
// that misses no pair closer than its margin (against brute-force all-pairs distances).

#include "engine/collision/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <stdexcept>

#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/robot/kinematics.hpp"
#include "geometry/temp_dir.hpp"
#include "support/support.hpp"

namespace olp::collision {
namespace {

Cell robotCell() {
  Cell c;
  RobotInstance r;
  r.index = 1;
  r.model_name = "RVM1";
  r.model = test::rvm1();
  r.X_WT = r.model.X_WT;
  c.robots.push_back(r);
  return c;
}

Object object(int index, std::string name, Shape shape, const Vec3& p, bool fixed,
              double rz_deg = 0) {
  Object o;
  o.index = index;
  o.name = std::move(name);
  o.shape = std::move(shape);
  o.X_SO = poseFromXyzRzyx(p.x(), p.y(), p.z(), {rz_deg, 0, 0});
  o.physics.fixed = fixed;
  return o;
}

// A small cluttered cell in reach of the arm: a table, parts on it and beside it, a post.
Cell clutteredCell() {
  Cell c = robotCell();
  c.objects.push_back(object(1, "table", Shape::makeBox(300, 400, 20), {300, 0, 0}, true));
  c.objects.push_back(object(2, "part_a", Shape::makeBox(30, 30, 40), {250, 40, 20}, false, 20));
  c.objects.push_back(object(3, "part_b", Shape::makeCylinder(15, 50), {320, -60, 20}, false));
  c.objects.push_back(object(4, "ball", Shape::makeSphere(20), {200, -150, 20}, false));
  c.objects.push_back(object(5, "post", Shape::makeCylinder(20, 400), {120, 250, 0}, true));
  c.objects.push_back(object(6, "fence", Shape::makeBox(10, 600, 300), {-250, 0, 0}, true));
  Object mesh = object(7, "block", Shape::makeBox(40, 40, 40), {350, 120, 20}, false, 45);
  c.objects.push_back(mesh);
  return c;
}

State stateOf(const Cell& c, const JointVector& q, double grip) {
  State s;
  const RobotInstance& r = c.robots[0];
  s.robots.push_back({q, grip, forwardKinematics(r.model, q, r.X_SB, r.X_WT)});
  for (const Object& o : c.objects) s.X_SO.push_back(o.X_SO);
  s.held.assign(c.objects.size(), false);
  return s;
}

TEST(CollisionWorld, HoldsEveryLinkEveryObjectAndTheFloor) {
  const Cell c = clutteredCell();
  const CollisionModel w(c);
  const RobotModel& m = test::rvm1();
  ASSERT_EQ(w.size(), static_cast<int>(m.links.size() + c.objects.size() + 1));
  for (size_t l = 0; l < m.links.size(); ++l) {
    const Body& b = w.body(static_cast<int>(l));
    EXPECT_EQ(b.name, m.bodyName(m.links[l]));
    EXPECT_EQ(b.kind, BodyKind::RobotLink);
    EXPECT_EQ(b.robot, 0);
    EXPECT_EQ(b.link, static_cast<int>(l));
    EXPECT_EQ(b.is_static, m.links[l].frame == 0);
    EXPECT_TRUE(b.geometry.convex());
  }
  EXPECT_EQ(w.find("rvm1.base"), 0);
  EXPECT_TRUE(w.body(w.find("rvm1.base")).is_static);
  EXPECT_FALSE(w.body(w.find("rvm1.forearm")).is_static);
  EXPECT_GE(w.find("rvm1.finger_left"), 0);
  EXPECT_GE(w.find("rvm1.finger_right"), 0);
  const Body& table = w.body(w.find("table"));
  EXPECT_EQ(table.kind, BodyKind::Object);
  EXPECT_EQ(table.object, 0);
  EXPECT_TRUE(table.is_static);
  EXPECT_FALSE(w.body(w.find("part_a")).is_static);
  const Body& floor = w.body(w.size() - 1);
  EXPECT_EQ(floor.name, "floor");
  EXPECT_EQ(floor.kind, BodyKind::Floor);
  EXPECT_TRUE(floor.is_static);
  EXPECT_EQ(w.find("nothing"), -1);

  Cell no_floor = robotCell();
  no_floor.floor_z.reset();
  EXPECT_EQ(CollisionModel(no_floor).find("floor"), -1);
}

TEST(CollisionWorld, BodiesStandWhereForwardKinematicsPutsThem) {
  Cell c = robotCell();
  c.robots[0].X_SB = poseFromXyzRzyx(100, -50, 30, {30, 0, 0});
  const CollisionModel w(c);
  const RobotModel& m = test::rvm1();
  std::mt19937 rng(11);
  for (int i = 0; i < 20; ++i) {
    const JointVector q = test::randomInRange(m, rng);
    const double grip = std::uniform_real_distribution<double>(0, m.gripper.stroke)(rng);
    const State s = stateOf(c, q, grip);
    const BodyPoses X = w.poses(s);
    for (size_t l = 0; l < m.links.size(); ++l) {
      const Pose expected = geometryPose(m.links[l], s.robots[0].frames, grip);
      EXPECT_TRUE(test::posesNear(X[l], expected, 1e-12, 1e-12))
          << m.links[l].name << " at " << test::str(q);
    }
  }
}

TEST(CollisionWorld, FingersAreTheOpeningApart) {
  const Cell c = robotCell();
  const CollisionModel w(c);
  const RobotModel& m = test::rvm1();
  const int left = w.find("rvm1.finger_left"), right = w.find("rvm1.finger_right");
  JointVector q(m.dof());
  q << 10, 20, -60, -40, 30;
  for (double opening : {2.0, 5.0, 12.5, 30.0, m.gripper.stroke}) {
    const DistanceResult r = w.distance({left, right}, w.poses(stateOf(c, q, opening)));
    EXPECT_NEAR(r.distance, opening, 1e-6) << "opening " << opening;
  }
}

TEST(CollisionWorld, ObjectsFollowTheState) {
  const Cell c = clutteredCell();
  const CollisionModel w(c);
  State s = stateOf(c, JointVector::Zero(test::rvm1().dof()), 0);
  const int ball = w.find("ball");
  s.X_SO[static_cast<size_t>(w.body(ball).object)] = Pose(Eigen::Translation3d(0, 0, 500));
  const BodyPoses X = w.poses(s);
  EXPECT_TRUE(test::posesNear(X[static_cast<size_t>(ball)], Pose(Eigen::Translation3d(0, 0, 500)), 0, 0));
  const DistanceResult r = w.distance({ball, w.find("floor")}, X);
  EXPECT_NEAR(r.distance, 500, 1e-9);

  s.X_SO.pop_back();
  EXPECT_THROW(w.poses(s), std::invalid_argument);
}

TEST(CollisionWorld, BroadphaseProposesEveryPairCloserThanTheMargin) {
  const Cell c = clutteredCell();
  const CollisionModel w(c);
  CollisionWorld world(w);
  const RobotModel& m = test::rvm1();
  std::mt19937 rng(5);
  int close_pairs = 0;
  for (int i = 0; i < 40; ++i) {
    // Joints over the front half, so that the arm reaches into the clutter.
    JointVector q = test::randomInRange(m, rng);
    q[0] = std::uniform_real_distribution<double>(-60, 60)(rng);
    State s = stateOf(c, q, std::uniform_real_distribution<double>(0, m.gripper.stroke)(rng));
    // The free parts move too.
    for (size_t o = 0; o < c.objects.size(); ++o)
      if (!c.objects[o].physics.fixed)
        s.X_SO[o] = s.X_SO[o] *
                    Eigen::Translation3d(std::uniform_real_distribution<double>(-60, 60)(rng),
                                         std::uniform_real_distribution<double>(-60, 60)(rng), 0);
    const BodyPoses X = w.poses(s);
    for (double margin : {0.0, 5.0, 40.0}) {
      const std::vector<BodyPair> pairs = world.candidatePairs(X, margin);
      ASSERT_TRUE(std::is_sorted(pairs.begin(), pairs.end()));
      const std::set<BodyPair> proposed(pairs.begin(), pairs.end());
      for (const BodyPair& p : pairs) {
        EXPECT_LT(p.a, p.b);
        EXPECT_FALSE(w.body(p.a).is_static && w.body(p.b).is_static)
            << w.body(p.a).name << " / " << w.body(p.b).name;
      }
      for (int a = 0; a < w.size(); ++a)
        for (int b = a + 1; b < w.size(); ++b) {
          if (w.body(a).is_static && w.body(b).is_static) continue;
          const double d = w.distance({a, b}, X, false).distance;
          if (d >= margin && !(margin == 0 && d <= 0)) continue;
          ++close_pairs;
          EXPECT_TRUE(proposed.count({a, b}))
              << w.body(a).name << " / " << w.body(b).name << " at " << d << " mm, margin "
              << margin << ", joints " << test::str(q);
        }
    }
  }
  EXPECT_GT(close_pairs, 200);  // the check had something to check
}

TEST(CollisionWorld, BroadphaseLeavesFarPairsOut) {
  Cell c = robotCell();
  c.objects.push_back(object(1, "far", Shape::makeBox(10, 10, 10), {2000, 0, 500}, false));
  const CollisionModel w(c);
  CollisionWorld world(w);
  const BodyPoses X = w.poses(stateOf(c, JointVector::Zero(test::rvm1().dof()), 0));
  const int far = w.find("far");
  for (const BodyPair& p : world.candidatePairs(X, 10)) EXPECT_NE(p.b, far) << w.body(p.a).name;
  EXPECT_THROW(world.candidatePairs(X, -1), std::invalid_argument);
  EXPECT_THROW(world.candidatePairs({}, 10), std::invalid_argument);
}

// Bricks cut from one BYU file: the file is read once and every brick shares its prepared
// geometry; the local bounds come with it (no caller needs the mesh to get them).
TEST(CollisionModel, MeshesArePreparedOncePerShapeWithTheirBounds) {
  test::TempDir dir;
  const auto file = dir.path() / "bricks.byu";
  MeshParts parts;
  for (int k = 0; k < 2; ++k) {
    TriangleMesh m = primitiveMesh(Shape::makeBox(20, 10, 10 + 10 * k));
    parts.parts.push_back(m);
    parts.names.emplace_back();
  }
  writeFileAtomically(file, writeByu(parts));
  Cell c = robotCell();
  for (int i = 0; i < 3; ++i)
    c.objects.push_back(object(i + 1, "brick" + std::to_string(i), Shape::makeMesh(file.string(), i == 2 ? "2" : "1"),
                               {200.0 + 40 * i, 0, 0}, false));
  c.objects.push_back(object(4, "all", Shape::makeMesh(file.string()), {0, 300, 0}, true));
  const CollisionModel w(c);
  const Geometry& g0 = w.body(w.find("brick0")).geometry;
  const Geometry& g1 = w.body(w.find("brick1")).geometry;
  EXPECT_EQ(&g0.impl(), &g1.impl()) << "the same part, prepared once";
  EXPECT_NE(&g0.impl(), &w.body(w.find("brick2")).geometry.impl());
  EXPECT_EQ(g0.localBounds().min(), Vec3(-10, -5, 0));
  EXPECT_EQ(g0.localBounds().max(), Vec3(10, 5, 10));
  EXPECT_EQ(w.body(w.find("brick2")).geometry.localBounds().max(), Vec3(10, 5, 20));
  EXPECT_EQ(w.body(w.find("all")).geometry.localBounds().max(), Vec3(10, 5, 20));
  EXPECT_EQ(g0.surface().triangles.size(), 12u);
}

}  // namespace
}  // namespace olp::collision
