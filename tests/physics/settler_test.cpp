// The settler's stages one at a time (engine/physics/settler.hpp), and placements by statics
// (docs/vetting.md, "Physics"): a part at rest on static supports, its centre well within
// them, is set there with no solver step; one over an edge goes to the dynamics and tips.

#include "engine/physics/settler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "support/support.hpp"

namespace olp::physics::settler_test {
namespace {

Pose at(double x, double y, double z) {
  return poseFromXyzRzyx(x, y, z, {0, 0, 0});
}

Object box(const std::string& name, double lx, double ly, double lz, const Pose& X, bool fixed) {
  Object o;
  o.name = name;
  o.shape = Shape::makeBox(lx, ly, lz);
  o.X_SO = X;
  o.physics.fixed = fixed;
  return o;
}

// The RV-M1 turning its waist by 10 deg, its arm up and away from the table behind it (its
// top at z = 0, centred 400 mm behind the robot), on which the test puts its boxes.
struct Bench {
  explicit Bench(std::vector<Object> parts) {
    cell.robots.push_back(test::rvm1Robot());
    cell.objects.push_back(box("table", 400, 300, 20, at(0, -400, -20), true));
    for (Object& o : parts) cell.objects.push_back(std::move(o));
    for (size_t i = 0; i < cell.objects.size(); ++i)
      cell.objects[i].index = static_cast<int>(i) + 1;
    cell.floor_z = -20;
    for (double j1 : {0.0, 10.0}) {
      ProgramPoint p;
      p.number = static_cast<int>(program.points.size()) + 1;
      p.segment = p.number;
      p.joints = {j1, 0, 0, 90, 0, 0};
      program.points.push_back(p);
    }
    motion.emplace(cell, program, Path::build(cell.robots[0].model, program));
  }
  Cell cell;
  Program program;
  std::optional<Motion> motion;
};

constexpr double kStep = 1.0 / 480;  // PhysicsSettings' default step

TEST(Settler, APartTheCellPutsAtRestIsFrozenAtTheStartAndCostsNoStep) {
  Bench b({box("block", 40, 40, 20, at(0, -400, 0), false)});
  Settler s(*b.motion, 2, 5);
  EXPECT_EQ(s.mode(0), PartMode::Fixed);
  EXPECT_EQ(s.mode(1), PartMode::Frozen);
  EXPECT_FALSE(s.step(0, kStep));  // nothing awake: no step
  EXPECT_EQ(s.steps(), 0);
  EXPECT_TRUE(s.pose(1).isApprox(at(0, -400, 0), 1e-12));
}

TEST(Settler, APartOverTheEdgeAtTheStartGoesToTheDynamicsAndTips) {
  // The table's edge is at x = 200; 70 % of the block's 40 mm hang beyond it: awake, and it
  // falls. At 20 % it is frozen where it lies, its centre 12 mm within the edge (its support
  // points are a grid of five a side: 30 % puts the centre on the grid's last row, which
  // statics leave to the dynamics, where it stays, Physics.BoxOverhangingBy30PercentStays).
  Bench over({box("block", 40, 40, 20, at(200 + 8, -400, 0), false)});
  Settler s(*over.motion, 2, 5);
  EXPECT_EQ(s.mode(1), PartMode::Awake);
  while (s.running()) s.advance();
  const Outcome o = s.outcome();
  ASSERT_EQ(o.disturbances.size(), 1u);
  // Off the table, leaning from its edge to the floor (z = -20), turned on its side.
  EXPECT_LT(o.disturbances[0].X_rest.translation().z(), -5);
  EXPECT_GT(tiltBetween(o.disturbances[0].X_rest, at(0, 0, 0)), 15);
  EXPECT_GT(o.steps, 0);

  Bench within({box("block", 40, 40, 20, at(200 - 12, -400, 0), false)});
  EXPECT_EQ(Settler(*within.motion, 2, 5).mode(1), PartMode::Frozen);
}

TEST(Settler, StepSimulatesAnAwakePartUnderGravity) {
  Bench b({box("block", 40, 40, 20, at(0, -400, 30), false)});  // 30 mm in the air
  Settler s(*b.motion, 2, 5);
  ASSERT_EQ(s.mode(1), PartMode::Awake);
  for (int k = 0; k < 48; ++k) ASSERT_TRUE(s.step(k * kStep, (k + 1) * kStep));
  EXPECT_EQ(s.steps(), 48);
  // 0.1 s of free fall: g t^2 / 2 = 49 mm would be more than the 30 mm to the table.
  EXPECT_LT(s.pose(1).translation().z(), 30 - 20);
}

TEST(Settler, WatchFindsAPartMovedBeyondTheThresholds) {
  Bench b({box("block", 40, 40, 20, at(0, -400, 30), false)});
  Settler s(*b.motion, 2, 5);
  int k = 0;
  for (; s.pose(1).translation().z() > 30 - 2.5; ++k)
    ASSERT_TRUE(s.step(k * kStep, (k + 1) * kStep));
  EXPECT_TRUE(s.outcome().disturbances.empty());  // the step does not judge ...
  s.watch(k * kStep);                             // ... the watch does
  const Outcome o = s.outcome();
  ASSERT_EQ(o.disturbances.size(), 1u);
  EXPECT_EQ(o.disturbances[0].object, 1);
  EXPECT_GT(o.disturbances[0].drift, 2);
  EXPECT_DOUBLE_EQ(o.disturbances[0].t, k * kStep);
}

TEST(Settler, WakeNearWakesAFrozenPartThatAFallingPartComesNear) {
  // A block at rest, another falling onto it from 5 mm above, a third at rest far away.
  Bench b({box("below", 40, 40, 20, at(0, -400, 0), false),
           box("falling", 40, 40, 20, at(0, -400, 25), false),
           box("far", 40, 40, 20, at(150, -400, 0), false)});
  Settler s(*b.motion, 2, 5);
  ASSERT_EQ(s.mode(1), PartMode::Frozen);
  ASSERT_EQ(s.mode(2), PartMode::Awake);
  ASSERT_EQ(s.mode(3), PartMode::Frozen);
  // Not yet moving, the falling block wakes nothing; a few steps on, it does.
  s.wakeNear(0, 1.0 / 30);
  EXPECT_EQ(s.mode(1), PartMode::Frozen);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(s.step(k * kStep, (k + 1) * kStep));
  s.wakeNear(10 * kStep, 10 * kStep + 1.0 / 30);
  EXPECT_EQ(s.mode(1), PartMode::Awake);
  EXPECT_EQ(s.mode(3), PartMode::Frozen);
}

TEST(Settler, FinishAndFreezeFreezesPartsAtRestWhereTheMotionHasThem) {
  // A block let fall 1 mm (less than the 2 mm that disturbs) freezes, once everything has been
  // at rest for the rest time, back where the cell puts it.
  Bench b({box("block", 40, 40, 20, at(0, -400, 1), false)});
  Settler s(*b.motion, 2, 5);
  ASSERT_EQ(s.mode(1), PartMode::Awake);
  int k = 0;
  for (; k < 480 && s.mode(1) == PartMode::Awake; ++k) {
    ASSERT_TRUE(s.step(k * kStep, (k + 1) * kStep));
    s.watch((k + 1) * kStep);
    s.finishAndFreeze((k + 1) * kStep);
  }
  EXPECT_EQ(s.mode(1), PartMode::Frozen);
  EXPECT_LT(k, 480);
  EXPECT_TRUE(s.pose(1).isApprox(at(0, -400, 1), 1e-9));
  EXPECT_TRUE(s.outcome().disturbances.empty());
}

std::string sceneFile(const std::string& scene, const std::string& ext) {
  const std::string base = scene.substr(scene.find_last_of('/') + 1);
  return std::string(OLP_SOURCE_DIR) + "/scenes/" + scene + "/" + base + ext;
}

struct Scene {
  explicit Scene(const std::string& name)
      : cell(loadCell(sceneFile(name, ".olp"),
                      [](const std::string& model, const std::string& dir) {
                        return robots::loadModel(model, {std::filesystem::path(dir)});
                      })),
        program(loadProgram(sceneFile(name, ".pts"))),
        motion(cell, program, Path::build(cell.robots[0].model, program)) {}
  const Cell cell;
  const Program program;
  Motion motion;
};

TEST(Settler, EventsSetAPartLetGoOnItsSupportsByStatics) {
  // The blocks task: each block is let go on the table or on the block below, its centre over
  // it: set there at its release, frozen at once, with no step all through the cycle.
  const Scene sc("pick-place");
  PhysicsSettings ps;
  ps.tolerance = sc.cell.checks.tolerance;
  Settler s(sc.motion, 2, 5, ps);
  const Hold& first = sc.motion.holds()[0];
  while (s.running() && s.outcome().settled.empty()) s.advance();
  const Outcome o = s.outcome();
  ASSERT_EQ(o.settled.size(), 1u);
  EXPECT_EQ(o.settled[0].t_rest, first.t_release);
  EXPECT_TRUE(o.settled[0].rested);
  EXPECT_EQ(s.mode(first.object), PartMode::Frozen);
  while (s.running()) s.advance();
  EXPECT_EQ(s.outcome().settled.size(), 3u);
  EXPECT_EQ(s.steps(), 0);
}

TEST(Settler, APartLetGoOverAnEdgeGoesToTheDynamicsAndTips) {
  // scenes/physics/tip: a brick set down with its centre beyond its support's edge.
  const Scene sc("physics/tip");
  const Outcome o = simulate(sc.motion, sc.cell.checks.settle_mm, sc.cell.checks.settle_deg);
  ASSERT_EQ(o.settled.size(), 1u);
  EXPECT_GT(o.settled[0].t_rest, o.settled[0].t_release);
  EXPECT_GT(o.settled[0].tilt, 15);
  EXPECT_GT(o.steps, 0);
}

TEST(Settler, SimulateLeavesTheCallersMotionAndApplyRestPosesMovesIt) {
  const Scene sc("physics/drop");
  Motion motion = sc.motion;
  const Hold& h = motion.holds()[0];
  const double after = h.t_release + 0.5;
  const Pose before = motion.objectPose(h.object, after);
  const Outcome o = simulate(motion, 2, 5);
  ASSERT_EQ(o.settled.size(), 1u);
  EXPECT_TRUE(motion.objectPose(h.object, after).isApprox(before, 0));
  applyRestPoses(o, motion);
  EXPECT_TRUE(motion.objectPose(h.object, after).isApprox(o.settled[0].X_rest, 1e-12));
  EXPECT_FALSE(o.settled[0].X_rest.isApprox(before, 1e-6));
}

// The record stage keeps a part that moves on its own every kTrackPeriod of motion, from where
// it lay to where it came to rest; a release that settles where it was let go keeps none.
TEST(Settler, RecordKeepsAFallingPartsPosesFromWhereItLayToItsRest) {
  Bench over({box("block", 40, 40, 20, at(200 + 8, -400, 0), false)});
  Settler s(*over.motion, 2, 5);
  while (s.running()) s.advance();
  const Outcome o = s.outcome();
  ASSERT_EQ(o.disturbances.size(), 1u);
  const Disturbance& d = o.disturbances[0];
  ASSERT_GE(d.track.size(), 10u);
  EXPECT_EQ(d.track.front().t, 0);
  EXPECT_TRUE(d.track.front().X_SO.isApprox(at(208, -400, 0), 1e-12));
  EXPECT_EQ(d.track.back().t, d.t_rest);
  EXPECT_TRUE(d.track.back().X_SO.isApprox(d.X_rest, 0));
  double fell = 0;
  for (size_t k = 1; k < d.track.size(); ++k) {
    if (k + 1 < d.track.size()) {  // the last is the moment it came to rest
      EXPECT_GE(d.track[k].t - d.track[k - 1].t, kTrackPeriod - 1e-9) << k;
    }
    fell = std::max(fell, d.track[0].X_SO.translation().z() - d.track[k].X_SO.translation().z());
  }
  // It tips off the edge: its origin drops by more than 5 mm.
  EXPECT_GT(fell, 5);

  const Scene sc("pick-place");
  const Outcome placed = simulate(sc.motion, 2, 5);
  ASSERT_EQ(placed.settled.size(), 3u);
  for (const Settled& st : placed.settled) EXPECT_TRUE(st.track.empty()) << st.hold;
}

// A step is one loop over kStages: stage by stage, with the times of the step due, it does
// what advance does (the same poses after the first step, in which the part over the edge
// starts to fall).
TEST(Settler, AStepIsItsStagesInTheOrderOfTheList) {
  Bench over({box("block", 40, 40, 20, at(200 + 8, -400, 0), false)});
  Settler a(*over.motion, 2, 5), b(*over.motion, 2, 5);
  a.advance();
  for (Stage which : kStages)
    if (!b.stage(which)) break;
  EXPECT_EQ(a.steps(), 1);
  EXPECT_EQ(b.steps(), 1);
  EXPECT_TRUE(a.pose(1).isApprox(b.pose(1), 0));
  EXPECT_FALSE(a.pose(1).isApprox(at(208, -400, 0), 1e-9));
  // With nothing awake the step stage says so, and no stage after it is due.
  Bench rest({box("block", 40, 40, 20, at(0, -400, 0), false)});
  Settler c(*rest.motion, 2, 5);
  EXPECT_TRUE(c.stage(Stage::Wake));
  EXPECT_FALSE(c.stage(Stage::Step));
  EXPECT_EQ(c.steps(), 0);
}

}  // namespace
}  // namespace olp::physics::settler_test
