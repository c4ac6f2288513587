// The collision world of a cell: bodies where forward kinematics puts them, the fingers
// `opening` apart, and a broadphase that misses no pair closer than its margin (against
// brute-force all-pairs distances).

#include "engine/collision/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <stdexcept>

#include "engine/robot/kinematics.hpp"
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
  const CollisionWorld w(c);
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
  EXPECT_EQ(CollisionWorld(no_floor).find("floor"), -1);
}

TEST(CollisionWorld, BodiesStandWhereForwardKinematicsPutsThem) {
  Cell c = robotCell();
  c.robots[0].X_SB = poseFromXyzRzyx(100, -50, 30, {30, 0, 0});
  CollisionWorld w(c);
  const RobotModel& m = test::rvm1();
  std::mt19937 rng(11);
  for (int i = 0; i < 20; ++i) {
    const JointVector q = test::randomInRange(m, rng);
    const double grip = std::uniform_real_distribution<double>(0, m.gripper.stroke)(rng);
    const State s = stateOf(c, q, grip);
    w.update(s);
    for (size_t l = 0; l < m.links.size(); ++l) {
      const Pose expected = geometryPose(m.links[l], s.robots[0].frames, grip);
      EXPECT_TRUE(test::posesNear(w.body(static_cast<int>(l)).X_SG, expected, 1e-12, 1e-12))
          << m.links[l].name << " at " << test::str(q);
    }
  }
}

TEST(CollisionWorld, FingersAreTheOpeningApart) {
  const Cell c = robotCell();
  CollisionWorld w(c);
  const RobotModel& m = test::rvm1();
  const int left = w.find("rvm1.finger_left"), right = w.find("rvm1.finger_right");
  JointVector q(m.dof());
  q << 10, 20, -60, -40, 30;
  for (double opening : {2.0, 5.0, 12.5, 30.0, m.gripper.stroke}) {
    w.update(stateOf(c, q, opening));
    const DistanceResult r = w.distance({{left, right}});
    EXPECT_NEAR(r.distance, opening, 1e-6) << "opening " << opening;
  }
}

TEST(CollisionWorld, ObjectsFollowTheState) {
  const Cell c = clutteredCell();
  CollisionWorld w(c);
  State s = stateOf(c, JointVector::Zero(test::rvm1().dof()), 0);
  const int ball = w.find("ball");
  s.X_SO[static_cast<size_t>(w.body(ball).object)] = Pose(Eigen::Translation3d(0, 0, 500));
  w.update(s);
  EXPECT_TRUE(test::posesNear(w.body(ball).X_SG, Pose(Eigen::Translation3d(0, 0, 500)), 0, 0));
  const DistanceResult r = w.distance({{ball, w.find("floor")}});
  EXPECT_NEAR(r.distance, 500, 1e-9);

  s.X_SO.pop_back();
  EXPECT_THROW(w.update(s), std::invalid_argument);
}

TEST(CollisionWorld, BroadphaseProposesEveryPairCloserThanTheMargin) {
  const Cell c = clutteredCell();
  CollisionWorld w(c);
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
    w.update(s);
    for (double margin : {0.0, 5.0, 40.0}) {
      const std::vector<BodyPair> pairs = w.candidatePairs(margin);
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
          const double d = w.distance({{a, b}, false}).distance;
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
  CollisionWorld w(c);
  const int far = w.find("far");
  for (const BodyPair& p : w.candidatePairs(10)) EXPECT_NE(p.b, far) << w.body(p.a).name;
  EXPECT_THROW(w.candidatePairs(-1), std::invalid_argument);
}

}  // namespace
}  // namespace olp::collision
