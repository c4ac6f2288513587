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

// A track: positions linear, rotations by slerp between samples; worked by hand below.
TEST(Motion, ATrackInterpolatesPositionsLinearlyAndRotationsBySlerp) {
  const Cell cell = oneBlockCell();
  Program p;
  p.points = {pt(1, {0, 0, -90, 90, 0, 0}, 60), pt(2, {-40, 0, -90, 90, 0, 0}, 60)};
  p.held = {{false}, {false}};
  Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  ASSERT_GT(motion.path().cycleTime(), 0.5);
  // From (0, 250, 0) unturned at 0.1 s to (10, 270, -4) turned 90 deg about z at 0.3 s, then
  // on to (10, 270, -10) turned 90 deg about z and 90 deg about y at 0.4 s.
  motion.addTrack(0, {{0.1, poseFromXyzRzyx(0, 250, 0, {0, 0, 0})},
                      {0.3, poseFromXyzRzyx(10, 270, -4, {90, 0, 0})},
                      {0.4, poseFromXyzRzyx(10, 270, -10, {90, 90, 0})}});
  // Before the track it stands where the cell puts it.
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.05), cell.objects[0].X_SO, 0, 0));
  // At a sample, that sample exactly.
  EXPECT_TRUE(
      test::posesNear(motion.objectPose(0, 0.1), poseFromXyzRzyx(0, 250, 0, {0, 0, 0}), 0, 0));
  // A quarter of the way: a quarter of the offset and 22.5 deg about z.
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.15),
                              poseFromXyzRzyx(2.5, 255, -1, {22.5, 0, 0}), 1e-12, 1e-12));
  EXPECT_TRUE(test::posesNear(motion.stateAt(0.2).X_SO[0], poseFromXyzRzyx(5, 260, -2, {45, 0, 0}),
                              1e-12, 1e-12));
  // Halfway through the second span: 45 deg of the 90 about the turned y axis.
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.35), poseFromXyzRzyx(10, 270, -7, {90, 45, 0}),
                              1e-12, 1e-12));
  // From the last sample on, the last pose.
  const Pose last = poseFromXyzRzyx(10, 270, -10, {90, 90, 0});
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.4), last, 0, 0));
  EXPECT_TRUE(test::posesNear(motion.stateAt(motion.path().cycleTime()).X_SO[0], last, 0, 0));
}

TEST(Motion, ATrackIsRefusedWithFewerThanTwoSamplesOrOutOfTimeOrder) {
  const Cell cell = oneBlockCell();
  Program p;
  p.points = {pt(1, {0, 0, -90, 90, 0, 0}, 60), pt(2, {-40, 0, -90, 90, 0, 0}, 60)};
  p.held = {{false}, {false}};
  Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  const Pose X = cell.objects[0].X_SO;
  auto message = [&](int object, std::vector<TrackSample> s) {
    try {
      motion.addTrack(object, std::move(s));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(0, {{0.1, X}}), "Motion::addTrack: a track needs at least two samples, got 1");
  EXPECT_EQ(message(0, {{0.2, X}, {0.3, X}, {0.25, X}}),
            "Motion::addTrack: sample 2 is earlier than the one before");
  EXPECT_EQ(message(1, {{0.1, X}, {0.2, X}}), "Motion::addTrack: no object 1");
  // Nothing refused was kept.
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 1), X, 0, 0));
}

// Carried out, let go, moved by a track, grasped again: the grasp takes it from the track's
// end, and a track that starts while the object is held does not count.
TEST(Motion, TheGraspAfterATrackTakesTheObjectFromTheTracksEnd) {
  const Cell cell = oneBlockCell();
  Program p;
  p.points = {pt(1, {0, 0, -90, 90, 0, 0}, 30),   pt(2, {-40, 0, -90, 90, 0, 0}, 30),
              pt(3, {-40, 0, -90, 90, 0, 0}, 60), pt(4, {-40, 0, -90, 90, 0, 0}, 60),
              pt(5, {-40, 0, -90, 90, 0, 0}, 30), pt(6, {0, 0, -90, 90, 0, 0}, 30)};
  p.held = {{true}, {true}, {false}, {false}, {true}, {true}};
  Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  ASSERT_EQ(motion.holds().size(), 2u);
  const Hold first = motion.holds()[0];
  const double t_grasp = motion.holds()[1].t_grasp;
  const double T = motion.path().cycleTime();
  const Pose let_go = motion.objectPose(0, first.t_release);
  Pose end = let_go;
  end.translation() += Vec3(6, -8, 0);
  const double t0 = first.t_release + 0.25 * (t_grasp - first.t_release);
  const double t1 = first.t_release + 0.5 * (t_grasp - first.t_release);
  motion.addTrack(0, {{t0, let_go}, {t1, end}});
  // A track while it is held is not followed.
  motion.addTrack(0, {{0.5 * first.t_release, cell.objects[0].X_SO}, {first.t_release, end}});
  Pose halfway = let_go;
  halfway.translation() += Vec3(3, -4, 0);
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.5 * (t0 + t1)), halfway, 1e-9, 1e-12));
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, t_grasp), end, 1e-9, 1e-12));
  const Hold& second = motion.holds()[1];
  EXPECT_TRUE(test::posesNear(second.X_TO, motion.toolPose(t_grasp).inverse() * end, 1e-12, 1e-12));
  // Carried back by the same joint motion: 10 mm from where it started, as the track moved it.
  EXPECT_NEAR((motion.objectPose(0, T).translation() - cell.objects[0].X_SO.translation()).norm(),
              10, 1e-9);
}

// Two tracks of one object: it lies at the first's end between them; where they overlap the
// later one takes over from its start.
TEST(Motion, TwoTracksOfOneObjectFollowEachOther) {
  const Cell cell = oneBlockCell();
  Program p;
  p.points = {pt(1, {0, 0, -90, 90, 0, 0}, 60), pt(2, {-40, 0, -90, 90, 0, 0}, 60)};
  p.held = {{false}, {false}};
  Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  const auto at = [](double x) { return poseFromXyzRzyx(x, 250, 0, {0, 0, 0}); };
  motion.addTrack(0, {{0.3, at(100)}, {0.4, at(110)}});
  motion.addTrack(0, {{0.1, at(0)}, {0.2, at(10)}});  // added later, starts earlier
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.15), at(5), 1e-12, 0));
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.25), at(10), 0, 0));
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.35), at(105), 1e-12, 0));
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.5), at(110), 0, 0));
  motion.addTrack(0, {{0.35, at(200)}, {0.45, at(300)}});  // starts within the second
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.34), at(104), 1e-9, 0));
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.4), at(250), 1e-9, 0));
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, 0.5), at(300), 0, 0));
}

// A track whose span runs into a grasp: the hand takes the object where the track has it at the
// grasp; after the release the rest of that track is not followed.
TEST(Motion, ATrackEndsInAHold) {
  const Cell cell = oneBlockCell();
  Program p;
  p.points = {pt(1, {0, 0, -90, 90, 0, 0}, 60), pt(2, {0, 0, -90, 90, 0, 0}, 30),
              pt(3, {-40, 0, -90, 90, 0, 0}, 30), pt(4, {-40, 0, -90, 90, 0, 0}, 60)};
  p.held = {{false}, {true}, {true}, {false}};
  Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  ASSERT_EQ(motion.holds().size(), 1u);
  const Hold h0 = motion.holds()[0];
  const Pose X0 = cell.objects[0].X_SO;
  Pose far = X0;
  far.translation().z() -= 40;
  // From 0 to twice the grasp's time: at the grasp it is halfway, 20 mm lower.
  motion.addTrack(0, {{0, X0}, {2 * h0.t_grasp, far}});
  Pose half = X0;
  half.translation().z() -= 20;
  EXPECT_TRUE(test::posesNear(motion.objectPose(0, h0.t_grasp), half, 1e-9, 1e-12));
  const Hold& h = motion.holds()[0];
  EXPECT_TRUE(test::posesNear(h.X_TO, motion.toolPose(h.t_grasp).inverse() * half, 1e-12, 1e-12));
  const State held = motion.stateAt(0.5 * (h.t_grasp + h.t_release));
  EXPECT_TRUE(held.held[0]);
  EXPECT_TRUE(test::posesNear(held.X_SO[0], held.robots[0].frames.X_ST * h.X_TO, 1e-9, 1e-12));
  // Let go: it stays where the hand left it.
  const Pose let_go = motion.toolPose(h.t_release) * h.X_TO;
  EXPECT_TRUE(
      test::posesNear(motion.objectPose(0, motion.path().cycleTime()), let_go, 1e-9, 1e-12));
}

}  // namespace
}  // namespace olp
