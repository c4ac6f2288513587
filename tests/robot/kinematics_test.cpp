// engine/robot/kinematics: forward kinematics of the RV-M1 against the thesis' closed-form wrist
// matrix (Eq. 3.12), poses worked by hand from docs/rvm1.md ("The model"), the robot base pose
// (Eq. 3.9) and the placement of link geometry.

#include "engine/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/support.hpp"

namespace olp {
namespace {

using test::posesNear;
using test::rvm1;

// The RV-M1's link lengths as docs/rvm1.md ("The model") gives them (not read from the model).
constexpr double L1 = 300, L2 = 250, L3 = 160, kToolZ = 179;

// Thesis Eq. 3.12: the wrist frame {5} in the base frame {0}, written out.
Pose eq312(const JointVector& q) {
  const double t1 = deg2rad(q[0]), t2 = deg2rad(q[1]), t3 = deg2rad(q[2]), t4 = deg2rad(q[3]),
               t5 = deg2rad(q[4]);
  const double c1 = std::cos(t1), s1 = std::sin(t1), c2 = std::cos(t2), s2 = std::sin(t2);
  const double c5 = std::cos(t5), s5 = std::sin(t5);
  const double c23 = std::cos(t2 + t3), s23 = std::sin(t2 + t3);
  const double c234 = std::cos(t2 + t3 + t4), s234 = std::sin(t2 + t3 + t4);
  const double r11 = c1 * c234 * c5 + s1 * s5, r12 = -c1 * c234 * s5 + s1 * c5, r13 = c1 * s234;
  const double r21 = s1 * c234 * c5 - c1 * s5, r22 = -s1 * c234 * s5 - c1 * c5, r23 = s1 * s234;
  const double r31 = s234 * c5, r32 = -s234 * s5, r33 = -c234;
  const double px = c1 * (c23 * L3 + c2 * L2), py = s1 * (c23 * L3 + c2 * L2),
               pz = L1 + s2 * L2 + s23 * L3;
  Eigen::Matrix4d T;
  T << r11, r12, r13, px,  //
      r21, r22, r23, py,   //
      r31, r32, r33, pz,   //
      0, 0, 0, 1;
  return Pose(T);
}

// The tool frame of docs/rvm1.md ("The model"): translate (0, 0, 179), then turn 180 degrees
// about x.
Pose toolFrame() {
  Eigen::Matrix4d T;
  T << 1, 0, 0, 0,       //
      0, -1, 0, 0,       //
      0, 0, -1, kToolZ,  //
      0, 0, 0, 1;
  return Pose(T);
}

Pose fromRows(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  int r = 0;
  for (const auto& row : rows) {
    int c = 0;
    for (double v : row) T(r, c++) = v;
    ++r;
  }
  return Pose(T);
}

using test::joints;

TEST(Kinematics, WristAndToolAgainstEq312) {
  const RobotModel& m = rvm1();
  ASSERT_TRUE(posesNear(m.X_WT, toolFrame(), 1e-12, 1e-15));
  std::mt19937 rng(312);
  std::uniform_real_distribution<double> any(-180.0, 180.0);
  for (int k = 0; k < 4000; ++k) {
    // Half the samples anywhere in joint space, half within the ranges.
    JointVector q = k % 2 ? test::randomInRange(m, rng)
                          : joints(any(rng), any(rng), any(rng), any(rng), any(rng));
    const FkFrames f = forwardKinematics(m, q, Pose::Identity(), toolFrame());
    ASSERT_EQ(f.X_SL.size(), 6u);
    ASSERT_TRUE(posesNear(f.X_SL[5], eq312(q), 1e-9, 1e-12)) << test::str(q);
    ASSERT_TRUE(posesNear(f.X_ST, eq312(q) * toolFrame(), 1e-9, 1e-12)) << test::str(q);
    ASSERT_TRUE(posesNear(toolPose(m, q), eq312(q) * toolFrame(), 1e-9, 1e-12)) << test::str(q);
  }
}

TEST(Kinematics, LinkFramesAreTheDhChain) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(20, 30, -40, 50, 60);
  const Pose X_SB = poseFromXyzRzyx(100, 200, 10, {90, 0, 0});
  const FkFrames f = forwardKinematics(m, q, X_SB, m.X_WT);
  EXPECT_TRUE(posesNear(f.X_SL[0], X_SB, 0, 0));
  for (int i = 0; i < 5; ++i) {
    const Joint& j = m.joints[static_cast<size_t>(i)];
    EXPECT_TRUE(posesNear(f.X_SL[static_cast<size_t>(i) + 1],
                          f.X_SL[static_cast<size_t>(i)] * modifiedDh(j.alpha, j.a, q[i], j.d),
                          1e-12, 1e-15));
  }
  // The shoulder sits on the waist axis at L1; the elbow L2 out along the upper arm.
  EXPECT_NEAR((f.X_SL[2].translation() - X_SB * Vec3(0, 0, L1)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.X_SL[3].translation() - f.X_SL[2].translation()).norm(), L2, 1e-12);
  EXPECT_NEAR((f.X_SL[4].translation() - f.X_SL[3].translation()).norm(), L3, 1e-12);
}

TEST(Kinematics, StraightOut) {
  // theta2 = theta3 = 0, theta4 = 90: the arm points along x, the tool horizontal at 589 mm
  // reach and 300 mm high; the approach axis z5 = +x, the tool's z (flipped) points back.
  const Pose X = toolPose(rvm1(), joints(0, 0, 0, 90, 0));
  EXPECT_TRUE(
      posesNear(X, fromRows({{0, 0, -1, 589}, {0, 1, 0, 0}, {1, 0, 0, 300}}), 1e-12, 1e-15));
}

TEST(Kinematics, ToolDownWorkedByHand) {
  // q = (0, 0, -90, 90, 0): upper arm out along x (elbow at x = 250, z = 300), forearm straight
  // down 160 mm (wrist at x = 250, z = 140), theta2 + theta3 + theta4 = 0: the tool points down,
  // its point 179 mm below the wrist; the flipped tool frame has its z axis up.
  const FkFrames f =
      forwardKinematics(rvm1(), joints(0, 0, -90, 90, 0), Pose::Identity(), rvm1().X_WT);
  EXPECT_NEAR((f.X_SL[3].translation() - Vec3(250, 0, 300)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.X_SL[5].translation() - Vec3(250, 0, 140)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.X_SL[5].linear().col(2) - Vec3(0, 0, -1)).norm(), 0, 1e-15);  // approach down
  EXPECT_TRUE(
      posesNear(f.X_ST, fromRows({{1, 0, 0, 250}, {0, 1, 0, 0}, {0, 0, 1, -39}}), 1e-12, 1e-15));
}

TEST(Kinematics, WaistTurnedWorkedByHand) {
  // The same arm with the waist at -90: everything turns -90 degrees about z, so the wrist is
  // at (0, -250, 140), the tool point at (0, -250, -39) and the tool's x axis along -y.
  const FkFrames f =
      forwardKinematics(rvm1(), joints(-90, 0, -90, 90, 0), Pose::Identity(), rvm1().X_WT);
  EXPECT_NEAR((f.X_SL[5].translation() - Vec3(0, -250, 140)).norm(), 0, 1e-12);
  EXPECT_TRUE(
      posesNear(f.X_ST, fromRows({{0, 1, 0, 0}, {-1, 0, 0, -250}, {0, 0, 1, -39}}), 1e-12, 1e-15));
  // With the roll at 30 the tool's x axis (the fingers' axis) turns to heading -90 - 30 deg.
  const Pose R = toolPose(rvm1(), joints(-90, 0, -90, 90, 30));
  const double h = deg2rad(-120);
  EXPECT_NEAR((R.linear().col(0) - Vec3(std::cos(h), std::sin(h), 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((R.linear().col(2) - Vec3(0, 0, 1)).norm(), 0, 1e-12);
  EXPECT_NEAR((R.translation() - Vec3(0, -250, -39)).norm(), 0, 1e-12);
}

TEST(Kinematics, StraightUpWorkedByHand) {
  // theta2 = 90, theta3 = 0, theta4 = 90: the arm and the tool straight up,
  // 300 + 250 + 160 + 179 = 889 mm above the floor on the waist axis.
  const Pose X = toolPose(rvm1(), joints(0, 90, 0, 90, 0));
  EXPECT_NEAR((X.translation() - Vec3(0, 0, 889)).norm(), 0, 1e-12);
  EXPECT_NEAR((X.linear().col(2) - Vec3(0, 0, -1)).norm(), 0, 1e-15);
}

TEST(Kinematics, RobotBasePoseEq39) {
  // X_ST = X_SB * X_05(q) * X_5T, with the robot standing at (1000, 500, 20) turned 90 degrees.
  const RobotModel& m = rvm1();
  const Pose X_SB = poseFromXyzRzyx(1000, 500, 20, {90, 0, 0});
  const FkFrames f = forwardKinematics(m, joints(0, 0, 0, 90, 0), X_SB, m.X_WT);
  // The base-frame tool point (589, 0, 300) turned onto +y and shifted.
  EXPECT_NEAR((f.X_ST.translation() - Vec3(1000, 1089, 320)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.X_ST.linear().col(2) - Vec3(0, -1, 0)).norm(), 0, 1e-15);

  std::mt19937 rng(39);
  const Pose X_SB2 = poseFromXyzRzyx(-300, 120, 750, {-35, 12, 170});  // hung from a gantry
  for (int k = 0; k < 500; ++k) {
    const JointVector q = test::randomInRange(m, rng);
    const FkFrames g = forwardKinematics(m, q, X_SB2, m.X_WT);
    ASSERT_TRUE(posesNear(g.X_ST, X_SB2 * eq312(q) * toolFrame(), 1e-9, 1e-12));
    for (size_t i = 0; i < g.X_SL.size(); ++i)
      ASSERT_TRUE(posesNear(g.X_SL[i],
                            X_SB2 * forwardKinematics(m, q, Pose::Identity(), m.X_WT).X_SL[i], 1e-9,
                            1e-12));
  }
}

TEST(Kinematics, OtherToolFrame) {
  // A longer tool, not flipped: X_ST = X_S5 * X_WT whatever tool is passed.
  const RobotModel& m = rvm1();
  const Pose X_WT = poseFromXyzRzyx(0, 0, 250, {0, 0, 0});
  const JointVector q = joints(0, 0, -90, 90, 0);
  const FkFrames f = forwardKinematics(m, q, Pose::Identity(), X_WT);
  EXPECT_NEAR((f.X_ST.translation() - Vec3(250, 0, 140 - 250)).norm(), 0, 1e-12);
  EXPECT_NEAR((f.X_ST.linear().col(2) - Vec3(0, 0, -1)).norm(), 0, 1e-15);
}

TEST(Kinematics, PrismaticAndOffsetJoints) {
  const RobotModel m = parseRobotModel(
      "ROBOT NAME\nSLIDER2\nJOINTS\n"
      "1 0 0 100 30 R -180 180 90 turn\n"
      "2 -90 50 20 0 P 0 400 100 ram\n"
      "ACCELERATION\nhigh 0.2\nlow 0.4\n",
      "slider.robot", "");
  JointVector q(2);
  q << 15, 120;
  // Revolute: theta = q + offset; prismatic: d = d + q.
  EXPECT_TRUE(posesNear(linkTransform(m.joints[0], 15), modifiedDh(0, 0, 45, 100), 0, 0));
  EXPECT_TRUE(posesNear(linkTransform(m.joints[1], 120), modifiedDh(-90, 50, 0, 140), 0, 0));
  const Pose X = toolPose(m, q);
  EXPECT_TRUE(posesNear(X, modifiedDh(0, 0, 45, 100) * modifiedDh(-90, 50, 0, 140), 1e-12, 1e-15));
  // alpha = -90 turns the ram's axis z2 onto +y1 of the turned base: the ram's end is
  // 140 mm along it from the end of the 50 mm link.
  const double h = deg2rad(45);
  EXPECT_NEAR((X.translation() - Vec3(50 * std::cos(h) - 140 * std::sin(h),
                                      50 * std::sin(h) + 140 * std::cos(h), 100))
                  .norm(),
              0, 1e-12);
}

TEST(Kinematics, GeometryFollowsItsLinkAndTheFingersSlide) {
  const RobotModel& m = rvm1();
  const JointVector q = joints(10, 20, -30, 40, 50);
  const Pose X_SB = poseFromXyzRzyx(0, 0, 0, {90, 0, 0});
  const FkFrames f = forwardKinematics(m, q, X_SB, m.X_WT);
  for (const LinkGeometry& g : m.links) {
    for (double opening : {0.0, 25.0, 60.0}) {
      const Pose X = geometryPose(g, f, opening);
      if (g.frame == LinkGeometry::kToolFrame) {
        // Fixed to the tool, moved along its x axis by half the opening, each finger its way.
        const Pose X_TG = f.X_ST.inverse() * X;
        EXPECT_NEAR(X_TG.translation().x(), g.X_FG.translation().x() + g.slide * opening / 2, 1e-9)
            << g.name;
        EXPECT_NEAR(X_TG.translation().y(), g.X_FG.translation().y(), 1e-9);
        EXPECT_NEAR(X_TG.translation().z(), g.X_FG.translation().z(), 1e-9);
      } else {
        EXPECT_TRUE(posesNear(X, f.X_SL[static_cast<size_t>(g.frame)] * g.X_FG, 1e-12, 1e-15))
            << g.name;
      }
    }
  }
  // The fingers' inner faces (4 mm half thickness) are `opening` apart.
  const LinkGeometry* left = nullptr;
  const LinkGeometry* right = nullptr;
  for (const LinkGeometry& g : m.links) {
    if (g.name == "finger_left") left = &g;
    if (g.name == "finger_right") right = &g;
  }
  ASSERT_TRUE(left && right);
  const double gap = (f.X_ST.inverse() * geometryPose(*left, f, 30)).translation().x() -
                     (f.X_ST.inverse() * geometryPose(*right, f, 30)).translation().x();
  EXPECT_NEAR(gap - left->shape.box.x(), 30, 1e-9);
}

}  // namespace
}  // namespace olp
