// robots/rvm1/ik: the closed-form inverse kinematics against forward kinematics, and the
// controller's X Y Z P R coordinates against docs/rvm1.md ("Controller coordinates and PD
// values").

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/robot/kinematics.hpp"
#include "robots/robots.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using robots::ControllerPosition;
using robots::IkResult;
using test::jointDistanceDeg;
using test::posesNear;
using test::rvm1;

using test::joints;

// Every solution reproduces the target; the in-range flags are the model's; the original
// configuration is among the solutions. Returns the solutions' count.
size_t checkSolutions(const RobotModel& m, const IkResult& ik, const Pose& X_0T,
                      const JointVector& q_original) {
  EXPECT_FALSE(ik.solutions.empty()) << test::str(q_original) << ": " << ik.unreachable;
  EXPECT_TRUE(ik.unreachable.empty());
  bool found = false;
  for (const robots::IkSolution& s : ik.solutions) {
    EXPECT_TRUE(posesNear(toolPose(m, s.q), X_0T, 1e-9, 1e-9))
        << test::str(q_original) << " -> " << test::str(s.q) << " " << s.branch;
    EXPECT_EQ(s.in_range, m.inRange(s.q)) << test::str(s.q);
    for (int i = 0; i < 5; ++i) {
      EXPECT_GT(s.q[i], -180.0);
      EXPECT_LE(s.q[i], 180.0);
    }
    if (jointDistanceDeg(s.q, q_original) < 1e-7) found = true;
  }
  EXPECT_TRUE(found) << "original " << test::str(q_original) << " not among " << ik.solutions.size()
                     << " solutions";
  return ik.solutions.size();
}

TEST(Rvm1Ik, InverseOfForwardForRandomInRangeConfigurations) {
  const RobotModel& m = rvm1();
  std::mt19937 rng(20240601);
  size_t total = 0;
  for (int k = 0; k < 4000; ++k) {
    const JointVector q = test::randomInRange(m, rng);
    const Pose X_0T = toolPose(m, q);
    const IkResult ik = robots::solveIk(m, X_0T, m.X_WT);
    total += checkSolutions(m, ik, X_0T, q);
    EXPECT_TRUE(ik.anyInRange());
    if (::testing::Test::HasFailure()) FAIL() << "stopped at sample " << k;
  }
  // Front and back, elbow up and down: four solutions in general.
  EXPECT_EQ(total, 4u * 4000u);
}

TEST(Rvm1Ik, InverseOfForwardAnywhereInJointSpace) {
  // Outside the ranges too: the solver knows nothing of them but the flags.
  const RobotModel& m = rvm1();
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> any(-179.9, 179.9);
  int out_of_range = 0;
  for (int k = 0; k < 2000; ++k) {
    const JointVector q = joints(any(rng), any(rng), any(rng), any(rng), any(rng));
    const Pose X_0T = toolPose(m, q);
    checkSolutions(m, robots::solveIk(m, X_0T, m.X_WT), X_0T, q);
    if (!m.inRange(q)) ++out_of_range;
    if (::testing::Test::HasFailure()) FAIL() << "stopped at sample " << k;
  }
  EXPECT_GT(out_of_range, 1000);
}

TEST(Rvm1Ik, ThroughControllerCoordinates) {
  // controllerPosition -> toolPoseFromController -> solveIk gives the configuration back.
  const RobotModel& m = rvm1();
  std::mt19937 rng(5150);
  int behind = 0;
  for (int k = 0; k < 4000; ++k) {
    const JointVector q = test::randomInRange(m, rng);
    const Pose X_0T = toolPose(m, q);
    const ControllerPosition c = robots::controllerPosition(m, q, m.X_WT);
    const Pose X = robots::toolPoseFromController(m, c, m.X_WT);
    // The controller's position names the waist by the tool point's direction: a tool point
    // behind the waist axis (the shoulder over the top) reads as the waist turned round.
    const Vec3 p = X_0T.translation();
    const double reach = std::cos(deg2rad(q[0])) * p.x() + std::sin(deg2rad(q[0])) * p.y();
    if (reach < 1e-6) {
      // PD values alone cannot tell this arm from the one turned round toward its tool point;
      // the tool point itself is the same.
      ++behind;
      ASSERT_NEAR((X.translation() - X_0T.translation()).norm(), 0, 1e-9);
      continue;
    }
    ASSERT_TRUE(posesNear(X, X_0T, 1e-9, 1e-9)) << test::str(q);
    checkSolutions(m, robots::solveIk(m, X, m.X_WT), X_0T, q);
    if (::testing::Test::HasFailure()) FAIL() << "stopped at sample " << k;
  }
  // About 2.5 % of the ranges' volume reaches behind the waist axis (106 of these samples).
  EXPECT_GT(behind, 0);
  EXPECT_LT(behind, 200);
}

TEST(Rvm1Ik, ControllerPositionOfTheStraightOutPose) {
  const ControllerPosition c =
      robots::controllerPosition(rvm1(), joints(0, 0, 0, 90, 0), rvm1().X_WT);
  EXPECT_NEAR(c.x, 0.0, 1e-9);
  EXPECT_NEAR(c.y, 589.0, 1e-9);
  EXPECT_NEAR(c.z, 300.0, 1e-9);
  EXPECT_NEAR(c.pitch, 0.0, 1e-9);
  EXPECT_NEAR(c.roll, 0.0, 1e-9);
}

TEST(Rvm1Ik, ControllerPositionsWorkedByHand) {
  struct Case {
    JointVector q;
    double x, y, z, pitch, roll;
  };
  // Controller frame = base turned +90 about z: X_C = -y_0, Y_C = x_0.
  const Case cases[] = {
      // Tool down over x_0 = 250 (docs/rvm1.md: P = -90 is a tool pointing straight down).
      {joints(0, 0, -90, 90, 0), 0, 250, -39, -90, 0},
      // The same with the waist at -90: the tool point at y_0 = -250.
      {joints(-90, 0, -90, 90, 0), 250, 0, -39, -90, 0},
      // ... and the roll at 30: roll = -theta5.
      {joints(-90, 0, -90, 90, 30), 250, 0, -39, -90, -30},
      // Straight up: 300 + 250 + 160 + 179 above the base, pitch +90.
      {joints(0, 90, 0, 90, 0), 0, 0, 889, 90, 0},
      // Waist at 90, arm out and level: the tool point on -X_C.
      {joints(90, 0, 0, 90, -45), -589, 0, 300, 0, 45},
      // Upper arm up, forearm level, tool down: wrist at (160, 0, 550), tool 179 below.
      {joints(0, 90, -90, 0, 0), 0, 160, 371, -90, 0},
  };
  for (const Case& c : cases) {
    const ControllerPosition p = robots::controllerPosition(rvm1(), c.q, rvm1().X_WT);
    EXPECT_NEAR(p.x, c.x, 1e-9) << test::str(c.q);
    EXPECT_NEAR(p.y, c.y, 1e-9) << test::str(c.q);
    EXPECT_NEAR(p.z, c.z, 1e-9) << test::str(c.q);
    EXPECT_NEAR(p.pitch, c.pitch, 1e-9) << test::str(c.q);
    EXPECT_NEAR(p.roll, c.roll, 1e-9) << test::str(c.q);
    // And back: the pose of these PD values has the configuration among its solutions.
    const Pose X = robots::toolPoseFromController(rvm1(), p, rvm1().X_WT);
    EXPECT_TRUE(posesNear(X, toolPose(rvm1(), c.q), 1e-9, 1e-12)) << test::str(c.q);
  }
}

TEST(Rvm1Ik, ControllerCoordinatesAreStationaryCoordinatesForBaseTurned90) {
  // The controller's coordinates are the base frame turned +90 degrees about z (docs/rvm1.md,
  // "Controller coordinates and PD values"): for a robot whose BS is 0 0 0 90 0 0 the PD values
  // equal the stationary frame's coordinates.
  const RobotModel& m = rvm1();
  const Pose X_SB = poseFromXyzRzyx(0, 0, 0, {90, 0, 0});
  std::mt19937 rng(90);
  for (int k = 0; k < 500; ++k) {
    const JointVector q = test::randomInRange(m, rng);
    const Vec3 p_S = forwardKinematics(m, q, X_SB, m.X_WT).X_ST.translation();
    const ControllerPosition c = robots::controllerPosition(m, q, m.X_WT);
    ASSERT_NEAR((Vec3(c.x, c.y, c.z) - p_S).norm(), 0, 1e-9);
    ASSERT_NEAR(c.pitch, wrapDeg(q[1] + q[2] + q[3] - 90), 1e-12);
    ASSERT_NEAR(c.roll, wrapDeg(-q[4]), 1e-12);
  }
}

TEST(Rvm1Ik, UnreachableTargetsHaveNoSolutionAndAReason) {
  const RobotModel& m = rvm1();
  for (const ControllerPosition& c :
       {ControllerPosition{0, 900, 300, 0, 0}, ControllerPosition{0, 0, 1200, 90, 0},
        ControllerPosition{600, 600, 0, -90, 0}, ControllerPosition{0, 10, -700, -90, 0}}) {
    const IkResult ik = robots::solveIk(m, robots::toolPoseFromController(m, c, m.X_WT), m.X_WT);
    EXPECT_TRUE(ik.solutions.empty()) << c.x << " " << c.y << " " << c.z;
    EXPECT_FALSE(ik.anyInRange());
    EXPECT_EQ(ik.unreachable, "the wrist is out of reach of the arm");
  }
}

// The pose turned about the vertical through its wrist: the wrist stays where it was.
Pose turnedAboutTheWrist(const Pose& X_0T, double deg) {
  const Pose X_05 = X_0T * rvm1().X_WT.inverse();
  const Vec3 p_w = X_05.translation();
  const Mat3 Rz = Eigen::AngleAxisd(deg2rad(deg), Vec3::UnitZ()).toRotationMatrix();
  Pose X = X_0T;
  X.linear() = Rz * X_0T.linear();
  X.translation() = p_w + Rz * (X_0T.translation() - p_w);
  return X;
}

TEST(Rvm1Ik, ApproachAxisOutsideTheArmPlaneHasNoSolution) {
  const RobotModel& m = rvm1();
  for (const JointVector& q :
       {joints(0, 20, -60, 100, 0), joints(30, 20, -60, 70, 10), joints(-100, 60, -30, 10, 0)}) {
    const IkResult ik = robots::solveIk(m, turnedAboutTheWrist(toolPose(m, q), 20), m.X_WT);
    EXPECT_TRUE(ik.solutions.empty()) << test::str(q);
    EXPECT_EQ(ik.unreachable,
              "the tool's approach axis is not in the vertical plane through the waist axis (a "
              "5-axis arm cannot take that orientation)");
  }
  // A vertical approach stays in every vertical plane: turned, it needs only another roll
  // (pointing down, the hand's heading is theta1 - theta5).
  const JointVector down = joints(30, 10, -60, 50, 10);
  const IkResult ik = robots::solveIk(m, turnedAboutTheWrist(toolPose(m, down), 20), m.X_WT);
  checkSolutions(m, ik, turnedAboutTheWrist(toolPose(m, down), 20), joints(30, 10, -60, 50, -10));
}

TEST(Rvm1Ik, TheStraightOutPoseHasAnOutOfRangeBackSolution) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(0, 0, 0, 90, 0);
  const IkResult ik = robots::solveIk(m, toolPose(m, q), m.X_WT);
  // Elbow straight: up and down coincide, so one solution each way.
  ASSERT_EQ(ik.solutions.size(), 2u);
  const robots::IkSolution& front = ik.solutions[0];
  const robots::IkSolution& back = ik.solutions[1];
  EXPECT_LT(jointDistanceDeg(front.q, q), 1e-9);
  EXPECT_TRUE(front.in_range);
  EXPECT_EQ(front.branch, "front, elbow straight");
  // Back: waist at -180 (= 180), over the top with the shoulder at 180, roll turned round.
  EXPECT_LT(jointDistanceDeg(back.q, joints(180, 180, 0, 90, 180)), 1e-9) << test::str(back.q);
  EXPECT_FALSE(back.in_range);
  EXPECT_EQ(m.firstOutOfRange(back.q), 0);
  EXPECT_EQ(back.branch, "back, elbow straight");
  EXPECT_EQ(ik.nearestInRange(joints(100, 0, 0, 0, 0)), &front);
}

TEST(Rvm1Ik, ElbowUpAndDownAreBothReported) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(-30, 40, -80, 120, 15);  // elbow up, in range
  const IkResult ik = robots::solveIk(m, toolPose(m, q), m.X_WT);
  ASSERT_EQ(ik.solutions.size(), 4u);
  int in_range = 0;
  for (const auto& s : ik.solutions) in_range += s.in_range;
  EXPECT_GE(in_range, 1);
  EXPECT_EQ(ik.solutions[0].branch, "front, elbow up");
  EXPECT_LT(jointDistanceDeg(ik.solutions[0].q, q), 1e-9);
  // The other front solution mirrors the elbow about the shoulder-wrist line.
  EXPECT_EQ(ik.solutions[1].branch, "front, elbow down");
  EXPECT_NEAR(ik.solutions[1].q[2], 80, 1e-9);
  EXPECT_NEAR(ik.solutions[1].q[1] + ik.solutions[1].q[2] + ik.solutions[1].q[3], 40 - 80 + 120,
              1e-9);
}

TEST(Rvm1Ik, WristOnTheWaistAxis) {
  const RobotModel& m = rvm1();
  // Approach tilted: the waist follows the approach axis.
  {
    const JointVector q = joints(30, 90, 0, 60, 10);
    const Pose X = toolPose(m, q);
    checkSolutions(m, robots::solveIk(m, X, m.X_WT), X, q);
  }
  // Straight up: waist and roll are one; the hint settles the waist.
  for (double waist : {-120.0, 0.0, 35.0}) {
    const JointVector q = joints(waist, 90, 0, 90, 20);
    const Pose X = toolPose(m, q);
    const IkResult ik = robots::solveIk(m, X, m.X_WT, &q);
    checkSolutions(m, ik, X, q);
    EXPECT_NEAR(ik.solutions.front().q[0], waist, 1e-9);
    // Without a hint the waist is 0 and the roll takes the turn (pointing up, only
    // waist + roll shows).
    const IkResult free = robots::solveIk(m, X, m.X_WT);
    ASSERT_FALSE(free.solutions.empty());
    EXPECT_NEAR(free.solutions.front().q[0], 0, 1e-9);
    EXPECT_NEAR(wrapDeg(free.solutions.front().q[4] - (20 + waist)), 0, 1e-9);
    EXPECT_TRUE(posesNear(toolPose(m, free.solutions.front().q), X, 1e-9, 1e-9));
  }
}

TEST(Rvm1Ik, AnotherTool) {
  // Any tool: the solver removes it before solving for the wrist.
  const RobotModel& m = rvm1();
  const Pose X_WT = poseFromXyzRzyx(0, 30, 120, {0, 0, 180});
  std::mt19937 rng(120);
  for (int k = 0; k < 300; ++k) {
    const JointVector q = test::randomInRange(m, rng);
    const Pose X_0T = forwardKinematics(m, q, Pose::Identity(), X_WT).X_ST;
    const IkResult ik = robots::solveIk(m, X_0T, X_WT);
    bool found = false;
    for (const auto& s : ik.solutions) {
      ASSERT_TRUE(
          posesNear(forwardKinematics(m, s.q, Pose::Identity(), X_WT).X_ST, X_0T, 1e-9, 1e-9));
      found = found || jointDistanceDeg(s.q, q) < 1e-7;
    }
    ASSERT_TRUE(found) << test::str(q);
  }
}

}  // namespace
}  // namespace olp
