// engine/robot/robot_model: ranges and body names.

#include "engine/robot/robot_model.hpp"

#include <gtest/gtest.h>

#include "support/support.hpp"

namespace olp {
namespace {

JointVector joints(std::initializer_list<double> v) {
  JointVector q(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) q[i++] = x;
  return q;
}

TEST(RobotModel, InRangeAndFirstOutOfRange) {
  const RobotModel& m = test::rvm1();
  EXPECT_TRUE(m.inRange(joints({0, 0, 0, 90, 0})));
  // The ends of the ranges belong to them.
  EXPECT_TRUE(m.inRange(joints({-150, -30, -110, 0, -180})));
  EXPECT_TRUE(m.inRange(joints({150, 100, 0, 180, 180})));
  EXPECT_EQ(m.firstOutOfRange(joints({150, 100, 0, 180, 180})), -1);
  EXPECT_FALSE(m.inRange(joints({150.001, 0, 0, 90, 0})));
  EXPECT_EQ(m.firstOutOfRange(joints({150.001, 0, 0, 90, 0})), 0);
  EXPECT_EQ(m.firstOutOfRange(joints({0, -31, 1, 90, 0})), 1);
  EXPECT_EQ(m.firstOutOfRange(joints({0, 0, 0.5, 90, 0})), 2);
  EXPECT_EQ(m.firstOutOfRange(joints({0, 0, 0, -0.1, 0})), 3);
  EXPECT_EQ(m.firstOutOfRange(joints({0, 0, 0, 90, 181})), 4);
  // Slack: 1e-9 by default, more on request.
  EXPECT_TRUE(m.inRange(joints({150 + 1e-10, 0, 0, 90, 0})));
  EXPECT_TRUE(m.inRange(joints({150.5, 0, 0, 90, 0}), 1.0));
  // A vector of the wrong size is never in range.
  EXPECT_FALSE(m.inRange(joints({0, 0, 0, 90})));
}

// The one rule for a robot nothing moves (a cell's other robots in Motion, the studio's start).
TEST(RobotModel, ZeroInRangeClampsZeroIntoEachRange) {
  RobotModel m = test::rvm1();
  EXPECT_EQ(m.zeroInRange(), joints({0, 0, 0, 0, 0}));
  m.joints[1].min = 10;   // a range above zero: its low end
  m.joints[2].max = -5;   // below zero: its high end
  m.joints[3].min = -0.0;
  EXPECT_EQ(m.zeroInRange(), joints({0, 10, -5, 0, 0}));
  EXPECT_TRUE(m.inRange(m.zeroInRange()));
}

TEST(RobotModel, BodyName) {
  const RobotModel& m = test::rvm1();
  ASSERT_FALSE(m.links.empty());
  EXPECT_EQ(m.bodyName(m.links.front()), "rvm1.base");
  LinkGeometry g;
  g.name = "Finger_Left";
  EXPECT_EQ(m.bodyName(g), "rvm1.finger_left");
}

}  // namespace
}  // namespace olp
