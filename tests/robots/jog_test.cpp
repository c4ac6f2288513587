// robots/jog: the interactive positioning functions. A jog moves the tool point by exactly
// what was asked, in the frame the mode names, and keeps what the mode keeps; a jog that
// would leave the workspace or the ranges is refused and changes nothing.

#include "robots/jog.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/robot/kinematics.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using robots::JogMode;
using robots::JogResult;
using test::jointDistanceDeg;
using test::rvm1;

using test::joints;

Pose toolInS(const JointVector& q, const Pose& X_SB) {
  return forwardKinematics(rvm1(), q, X_SB, rvm1().X_WT).X_ST;
}

// Heading in {S} of the tool's x axis (the axis the fingers open along), degrees.
double headingDeg(const JointVector& q, const Pose& X_SB) {
  const Vec3 x = toolInS(q, X_SB).linear().col(0);
  return rad2deg(std::atan2(x.y(), x.x()));
}

const Pose kBase = poseFromXyzRzyx(800, -200, 50, {90, 0, 0});

TEST(Jog, WorldMovesTheToolPointByTheVectorAndKeepsPitchAndRoll) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(20, 30, -70, 100, 25);
  const Pose before = toolInS(q, kBase);
  const auto c0 = robots::controllerPosition(m, q, m.X_WT);
  for (const Vec3& d : {Vec3(10, -5, 8), Vec3(0, 0, -30), Vec3(-40, 0, 0), Vec3(0, 25, 0)}) {
    const JogResult r = robots::jogCartesian(m, q, kBase, m.X_WT, d, JogMode::World);
    ASSERT_TRUE(r.ok) << r.refused;
    EXPECT_TRUE(r.refused.empty());
    const Pose after = toolInS(r.q, kBase);
    EXPECT_NEAR((after.translation() - before.translation() - d).norm(), 0, 1e-9) << d.transpose();
    const auto c = robots::controllerPosition(m, r.q, m.X_WT);
    EXPECT_NEAR(c.pitch, c0.pitch, 1e-9);
    EXPECT_NEAR(c.roll, c0.roll, 1e-9);
    // The in-range solution nearest to where the arm was.
    EXPECT_TRUE(m.inRange(r.q));
    const robots::IkResult ik = robots::solveIk(m, toolPose(m, r.q), m.X_WT);
    for (const auto& s : ik.solutions) {
      if (!s.in_range) continue;
      EXPECT_LE((r.q - q).norm(), (s.q - q).norm() + 1e-9) << s.branch;
    }
  }
}

TEST(Jog, WorldJogsAtRandom) {
  const RobotModel& m = rvm1();
  std::mt19937 rng(2718);
  std::uniform_real_distribution<double> step(-5, 5);
  int done = 0;
  for (int k = 0; k < 500; ++k) {
    const JointVector q = test::randomInRange(m, rng);
    const Vec3 d(step(rng), step(rng), step(rng));
    const JogResult r = robots::jogCartesian(m, q, kBase, m.X_WT, d, JogMode::World);
    if (!r.ok) {
      EXPECT_EQ(r.q, q);
      EXPECT_FALSE(r.refused.empty());
      continue;
    }
    ++done;
    ASSERT_NEAR((toolInS(r.q, kBase).translation() - toolInS(q, kBase).translation() - d).norm(), 0,
                1e-9)
        << test::str(q);
    const auto c0 = robots::controllerPosition(m, q, m.X_WT);
    const auto c = robots::controllerPosition(m, r.q, m.X_WT);
    ASSERT_NEAR(c.pitch, c0.pitch, 1e-9);
    ASSERT_NEAR(c.roll, c0.roll, 1e-9);
    ASSERT_TRUE(m.inRange(r.q));
  }
  EXPECT_GT(done, 400);
}

TEST(Jog, ToolMovesAlongTheToolAxes) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(-40, 20, -60, 110, -30);
  const Pose before = toolInS(q, kBase);
  const auto c0 = robots::controllerPosition(m, q, m.X_WT);
  for (const Vec3& d :
       {Vec3(0, 0, -15), Vec3(0, 0, 20), Vec3(5, 0, 0), Vec3(0, 6, 0), Vec3(3, -4, 5)}) {
    const JogResult r = robots::jogCartesian(m, q, kBase, m.X_WT, d, JogMode::Tool);
    ASSERT_TRUE(r.ok) << r.refused;
    const Pose after = toolInS(r.q, kBase);
    EXPECT_NEAR((after.translation() - before.translation() - before.linear() * d).norm(), 0, 1e-9)
        << d.transpose();
    const auto c = robots::controllerPosition(m, r.q, m.X_WT);
    EXPECT_NEAR(c.pitch, c0.pitch, 1e-9);
    EXPECT_NEAR(c.roll, c0.roll, 1e-9);
  }
  // Along the approach axis (the flipped tool's -z) the orientation does not change at all.
  const JogResult r = robots::jogCartesian(m, q, kBase, m.X_WT, Vec3(0, 0, -15), JogMode::Tool);
  EXPECT_TRUE(test::posesNear(
      toolInS(r.q, kBase), Pose(Eigen::Translation3d(before.linear() * Vec3(0, 0, -15)) * before),
      1e-9, 1e-12));
}

TEST(Jog, RollCompensationKeepsAVerticalToolsHeading) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(10, 0, -90, 90, 15);  // tool pointing down
  ASSERT_NEAR(robots::controllerPosition(m, q, m.X_WT).pitch, -90, 1e-12);
  const Vec3 d = kBase.linear() * Vec3(0, 100, 0);  // sideways to the arm: the waist turns
  const JogResult plain = robots::jogCartesian(m, q, kBase, m.X_WT, d, JogMode::World);
  const JogResult kept = robots::jogCartesian(m, q, kBase, m.X_WT, d, JogMode::RollCompensated);
  ASSERT_TRUE(plain.ok) << plain.refused;
  ASSERT_TRUE(kept.ok) << kept.refused;
  const double waist_turn = wrapDeg(kept.q[0] - q[0]);
  EXPECT_GT(std::abs(waist_turn), 5.0);
  EXPECT_NEAR(wrapDeg(plain.q[0] - q[0]), waist_turn, 1e-9);
  // Both move the tool point by d.
  EXPECT_NEAR((toolInS(kept.q, kBase).translation() - toolInS(q, kBase).translation() - d).norm(),
              0, 1e-9);
  EXPECT_NEAR((toolInS(plain.q, kBase).translation() - toolInS(q, kBase).translation() - d).norm(),
              0, 1e-9);
  // Plain world jog: the roll stays, so the hand's heading turns with the waist.
  EXPECT_NEAR(plain.q[4], q[4], 1e-9);
  EXPECT_NEAR(wrapDeg(headingDeg(plain.q, kBase) - headingDeg(q, kBase)), waist_turn, 1e-9);
  // Compensated: the roll takes up the waist's turn; heading and whole orientation stay.
  EXPECT_NEAR(wrapDeg(kept.q[4] - q[4]), waist_turn, 1e-9);
  EXPECT_NEAR(wrapDeg(headingDeg(kept.q, kBase) - headingDeg(q, kBase)), 0, 1e-9);
  EXPECT_LT((toolInS(kept.q, kBase).linear() - toolInS(q, kBase).linear()).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(Jog, RollCompensationOfATiltedToolIsAWorldJog) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(10, 20, -60, 100, 15);  // tilted tool
  const Vec3 d(0, 50, 0);
  const JogResult plain = robots::jogCartesian(m, q, kBase, m.X_WT, d, JogMode::World);
  const JogResult kept = robots::jogCartesian(m, q, kBase, m.X_WT, d, JogMode::RollCompensated);
  ASSERT_TRUE(plain.ok && kept.ok);
  EXPECT_LT(jointDistanceDeg(plain.q, kept.q), 1e-9);
}

TEST(Jog, OutOfTheWorkspaceIsRefused) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(0, 0, -90, 90, 0);
  for (JogMode mode : {JogMode::World, JogMode::Tool, JogMode::RollCompensated}) {
    const JogResult r = robots::jogCartesian(m, q, kBase, m.X_WT, Vec3(0, 0, 1000), mode);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.q, q);
    EXPECT_EQ(r.refused, "out of the workspace: the wrist is out of reach of the arm");
  }
}

TEST(Jog, OutOfTheRangesIsRefused) {
  const RobotModel& m = rvm1();
  // The tool point 250 mm out at waist 148 (base frame = {S}); swing it on to 152 degrees.
  const JointVector q = joints(148, 0, -90, 90, 0);
  const Vec3 p = toolInS(q, Pose::Identity()).translation();
  const double to = deg2rad(152);
  const Vec3 d = Vec3(250 * std::cos(to), 250 * std::sin(to), p.z()) - p;
  const JogResult r = robots::jogCartesian(m, q, Pose::Identity(), m.X_WT, d, JogMode::World);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.q, q);
  EXPECT_EQ(r.refused, "joint 1 (waist) would leave its range -150..150");
  // Up to 150 it goes.
  const double to150 = deg2rad(150);
  const Vec3 d150 = Vec3(250 * std::cos(to150), 250 * std::sin(to150), p.z()) - p;
  const JogResult ok = robots::jogCartesian(m, q, Pose::Identity(), m.X_WT, d150, JogMode::World);
  EXPECT_TRUE(ok.ok) << ok.refused;
  EXPECT_NEAR(ok.q[0], 150, 1e-9);
}

TEST(Jog, ZeroJogKeepsTheConfiguration) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(-100, 60, -20, 30, 170);
  const JogResult r = robots::jogCartesian(m, q, kBase, m.X_WT, Vec3::Zero(), JogMode::Tool);
  ASSERT_TRUE(r.ok) << r.refused;
  EXPECT_LT(jointDistanceDeg(r.q, q), 1e-9);
}

TEST(Jog, JointJog) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(0, 0, 0, 90, 0);
  JogResult r = robots::jogJoint(m, q, 3, 90);
  ASSERT_TRUE(r.ok) << r.refused;
  EXPECT_EQ(r.q, joints(0, 0, 0, 180, 0));
  r = robots::jogJoint(m, q, 0, -150);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.q[0], -150);
  r = robots::jogJoint(m, q, 3, 90.5);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.q, q);
  EXPECT_EQ(r.refused, "joint 4 (wrist_pitch) would leave its range 0..180");
  r = robots::jogJoint(m, q, 2, 0.1);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.q, q);
  EXPECT_EQ(r.refused, "joint 3 (elbow) would leave its range -110..0");
  r = robots::jogJoint(m, q, 0, -150.5);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.refused, "joint 1 (waist) would leave its range -150..150");
  r = robots::jogJoint(m, q, 5, 1);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.q, q);
  EXPECT_EQ(r.refused, "no joint 6 (the model has 5)");
  r = robots::jogJoint(m, q, -1, 1);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.refused, "no joint 0 (the model has 5)");
}

}  // namespace
}  // namespace olp
