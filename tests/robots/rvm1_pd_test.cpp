// robots/rvm1/pd.cpp: whether the controller reads a point's PD values back as the point's
// configuration. The references are the arm's geometry worked by hand: with the shoulder at
// 90 and the elbow at 0 the wrist's pitch axis stands on the waist axis, 710 mm up, and the
// tool point lies 179 cos(theta4) mm in front of the axis (behind it where that is negative).

#include <gtest/gtest.h>

#include <cmath>

#include "robots/rvm1/rvm1.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using test::joints;

std::string ambiguity(const JointVector& q) {
  const RobotModel& m = test::rvm1();
  return rvm1::pdAmbiguity(m, q, m.X_WT);
}

TEST(Rvm1Pd, HandTiltedBackOverTheWaistAxisIsReadWithTheWaistTurnedHalfATurn) {
  // theta4 = 150: 179 cos(150 deg) = -155.02 mm, behind the axis; pitch 90 + 150 - 90 = 150.
  // With the waist at 30 the PD values are written X 77.5, Y -134.3: 155.07 mm from the axis.
  const std::string why = ambiguity(joints(30, 90, 0, 150, 0));
  EXPECT_NE(why.find("the tool point lies 155.1 mm behind the waist axis"), std::string::npos)
      << why;
  EXPECT_NE(why.find("reads the PD values 77.5, -134.3, 799.5, 150.0, 0.0"), std::string::npos)
      << why;
  EXPECT_NE(why.find(", 150.0, 0.0 as waist -150.0 deg, not the point's 30.0 deg"),
            std::string::npos)
      << why;
}

TEST(Rvm1Pd, ToolPointWithinOneMillimetreOfTheAxisLeavesTheWaistUndetermined) {
  // theta4 = 89.8: 179 cos(89.8 deg) = 0.62 mm in front of the axis, written as 0.6.
  const std::string why = ambiguity(joints(0, 90, 0, 89.8, 0));
  EXPECT_NE(why.find("the tool point lies 0.6 mm from the waist axis"), std::string::npos) << why;
  EXPECT_NE(why.find("leave the controller's waist undetermined"), std::string::npos) << why;
  // On the axis itself (the tool straight up over it).
  EXPECT_NE(ambiguity(joints(-45, 90, 0, 90, 0)).find("0.0 mm from the waist axis"),
            std::string::npos);
}

TEST(Rvm1Pd, PointsTheControllerReadsAsTheyAreAreNotFlagged) {
  // theta4 = 89.5: 1.56 mm in front of the axis, beyond the 1 mm.
  EXPECT_EQ(ambiguity(joints(0, 90, 0, 89.5, 0)), "");
  // The arm straight out, 589 mm in front; a tool pointing down over a table at 300 mm.
  EXPECT_EQ(ambiguity(joints(0, 0, 0, 90, 0)), "");
  EXPECT_EQ(ambiguity(joints(-120, 37.563866, -88.036519, 50.472653, 10)), "");
  // The hand tilted back beyond the vertical (pitch 115), the tool point still in front of
  // the axis: the forearm rises at 60 deg (shoulder 90, elbow -30), the wrist 160 cos(60 deg)
  // = 80 mm in front, the tool point 179 sin(205 deg) = -75.6 mm from it: 4.4 mm in front.
  EXPECT_EQ(ambiguity(joints(0, 90, -30, 145, 0)), "");
}

TEST(Rvm1Pd, TheModelsControllerCheckIsThisOne) {
  // The vetter reaches the check through the model's kinematics, as the robot library
  // attaches them.
  const RobotModel& m = test::rvm1();
  ASSERT_TRUE(m.cartesian);
  const JointVector q = joints(30, 90, 0, 150, 0);
  EXPECT_EQ(m.cartesian->controllerAmbiguity(m, q, m.X_WT), rvm1::pdAmbiguity(m, q, m.X_WT));
  EXPECT_EQ(m.cartesian->controllerAmbiguity(m, joints(0, 0, 0, 90, 0), m.X_WT), "");
}

}  // namespace
}  // namespace olp
