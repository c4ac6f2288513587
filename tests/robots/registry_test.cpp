// robots/registry: each model's code registered once, found by its IK name, and what the
// library answers is what the model's own code answers.

#include "robots/registry.hpp"

#include <gtest/gtest.h>

#include "robots/rvm1/rvm1.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

TEST(Registry, HoldsEachModelsCodeOnceUnderItsIkName) {
  EXPECT_EQ(robots::registeredModelCodes(), (std::vector<std::string_view>{"rvm1"}));
  const robots::ModelCode* code = robots::findModelCode("rvm1");
  ASSERT_NE(code, nullptr);
  EXPECT_EQ(code, &rvm1::modelCode());
  EXPECT_EQ(code->ik, "rvm1");
  // The name as .robot files write it, nothing else.
  EXPECT_EQ(robots::findModelCode("RVM1"), nullptr);
  EXPECT_EQ(robots::findModelCode(""), nullptr);
  EXPECT_EQ(robots::findModelCode("rvm"), nullptr);
  EXPECT_NE(code->check_structure, nullptr);
  EXPECT_NE(code->cartesian, nullptr);
  EXPECT_NE(code->solve_ik, nullptr);
  EXPECT_NE(code->controller_position, nullptr);
  EXPECT_NE(code->tool_pose_from_controller, nullptr);
  EXPECT_NE(code->write_dialect, nullptr);
}

TEST(Registry, EveryBuiltInModelNamesRegisteredCode) {
  for (const std::string& name : robots::builtinModelNames()) {
    SCOPED_TRACE(name);
    const RobotModel m = robots::loadModel(name);
    EXPECT_NE(robots::findModelCode(m.ik), nullptr);
    EXPECT_NE(m.cartesian, nullptr);
  }
}

TEST(Registry, TheLibraryAnswersWithTheModelsOwnCode) {
  const RobotModel m = robots::loadModel("rvm1");
  const JointVector q = test::joints(10, 20, -30, 40, 50);
  const robots::ControllerPosition c = robots::controllerPosition(m, q, m.X_WT);
  const robots::ControllerPosition own = rvm1::controllerPosition(m, q, m.X_WT);
  EXPECT_EQ(c.x, own.x);
  EXPECT_EQ(c.y, own.y);
  EXPECT_EQ(c.z, own.z);
  EXPECT_EQ(c.pitch, own.pitch);
  EXPECT_EQ(c.roll, own.roll);
  const Pose X_0T = robots::toolPoseFromController(m, c, m.X_WT);
  EXPECT_TRUE(test::posesNear(X_0T, rvm1::toolPoseFromController(m, own, m.X_WT), 0, 0));
  // The hint's waist reaches the model's solver.
  const robots::IkResult r = robots::solveIk(m, X_0T, m.X_WT, &q);
  const robots::IkResult mine = rvm1::solveIk(m, X_0T, m.X_WT, q[0]);
  ASSERT_EQ(r.solutions.size(), mine.solutions.size());
  ASSERT_FALSE(r.solutions.empty());
  for (size_t i = 0; i < r.solutions.size(); ++i) {
    EXPECT_EQ(r.solutions[i].q, mine.solutions[i].q) << i;
    EXPECT_EQ(r.solutions[i].branch, mine.solutions[i].branch) << i;
    EXPECT_EQ(r.solutions[i].in_range, mine.solutions[i].in_range) << i;
  }
  // One of them is q itself.
  const robots::IkSolution* near = r.nearestInRange(q);
  ASSERT_NE(near, nullptr);
  EXPECT_LT((near->q - q).norm(), 1e-9);
}

}  // namespace
}  // namespace olp
