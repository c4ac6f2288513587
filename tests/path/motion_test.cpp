// Held objects follow the tool (thesis Eqs. 4.1 - 4.2) from their grasp to their release.

#include "engine/path/motion.hpp"

#include <gtest/gtest.h>

#include "support/support.hpp"

namespace olp {
namespace {

Cell oneBlockCell() {
  Cell c;
  c.robots.push_back(test::rvm1Robot());
  Object o;
  o.index = 1;
  o.name = "block";
  o.shape = Shape::makeBox(30, 30, 30);
  // Under the tool of the configuration (0, 0, -90, 90, 0): tool point (0, 250, -39) in {S}.
  o.X_SO = poseFromXyzRzyx(3, 250, -54, {10, 0, 0});
  c.objects.push_back(o);
  return c;
}

ProgramPoint pt(int n, std::array<double, 6> j, double grip) {
  ProgramPoint p;
  p.number = n;
  p.segment = n;
  p.joints = j;
  p.grip = grip;
  return p;
}

TEST(Motion, HeldObjectKeepsItsPoseRelativeToTheTool) {
  const Cell cell = oneBlockCell();
  Program p;
  p.points = {pt(1, {0, 0, -90, 90, 0, 0}, 60), pt(2, {0, 0, -90, 90, 0, 0}, 30),
              pt(3, {-60, 20, -70, 60, 30, 0}, 30), pt(4, {-60, 20, -70, 60, 30, 0}, 60),
              pt(5, {-30, 10, -80, 80, 0, 0}, 60)};
  p.held = {{false}, {true}, {true}, {false}, {false}};
  const Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  ASSERT_EQ(motion.holds().size(), 1u);
  const Hold& h = motion.holds()[0];
  EXPECT_EQ(h.grasp_point, 1);
  EXPECT_EQ(h.release_point, 3);
  const Path& path = motion.path();
  EXPECT_DOUBLE_EQ(h.t_grasp, path.arrivalTime(1));
  EXPECT_DOUBLE_EQ(h.t_release, path.arrivalTime(3));

  // Before the grasp the block stands where the cell puts it.
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.3 * h.t_grasp), cell.objects[0].X_SO, 0, 0));
  // X_TO is fixed at the grasp (Eq. 4.1) ...
  const Pose X_TO = motion.toolPose(h.t_grasp).inverse() * cell.objects[0].X_SO;
  EXPECT_TRUE(test::posesNear(h.X_TO, X_TO, 1e-12, 1e-12));
  // ... and kept while held (Eq. 4.2), however the tool moves.
  for (int i = 0; i <= 20; ++i) {
    const double t = h.t_grasp + (h.t_release - h.t_grasp) * i / 20.0 * 0.999;
    const State s = motion.stateAt(t);
    EXPECT_TRUE(s.held[0]);
    const Pose rel = s.robots[0].frames.X_ST.inverse() * s.X_SO[0];
    EXPECT_TRUE(test::posesNear(rel, X_TO, 1e-9, 1e-12)) << "t = " << t;
  }
  // After the release it stays where the hand let it go.
  const Pose at_release = motion.toolPose(h.t_release) * X_TO;
  const State end = motion.stateAt(path.cycleTime());
  EXPECT_FALSE(end.held[0]);
  EXPECT_TRUE(test::posesNear(end.X_SO[0], at_release, 1e-9, 1e-12));
  EXPECT_GT((at_release.translation() - cell.objects[0].X_SO.translation()).norm(), 50);
}

TEST(Motion, RegraspStartsFromTheRestPose) {
  const Cell cell = oneBlockCell();
  Program p;
  p.points = {pt(1, {0, 0, -90, 90, 0, 0}, 30), pt(2, {-40, 0, -90, 90, 0, 0}, 30),
              pt(3, {-40, 0, -90, 90, 0, 0}, 60), pt(4, {-40, 0, -90, 90, 0, 0}, 30),
              pt(5, {0, 0, -90, 90, 0, 0}, 30)};
  p.held = {{true}, {true}, {false}, {true}, {true}};
  Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  ASSERT_EQ(motion.holds().size(), 2u);
  const double T = motion.path().cycleTime();
  // Carried out and back: the block returns to where it started.
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, T), cell.objects[0].X_SO, 1e-9, 1e-12));
  // Physics says it slid 2 mm after the release: the second grasp takes it from there.
  Pose rest = motion.objectPose(0, motion.holds()[0].t_release);
  rest.translation().x() += 2;
  motion.setRestPose(0, rest);
  const Pose moved = motion.objectPose(0, T);
  EXPECT_NEAR((moved.translation() - cell.objects[0].X_SO.translation()).norm(), 2, 1e-9);
}

}  // namespace
}  // namespace olp
