// engine/studio: teaching by hand. Every call does all it says or, refused, leaves the state
// as it was with the reason; the live clearance is the minimum over every pair of the robot
// (and what it holds) with the rest, checked against measuring every pair.

#include "engine/studio/studio.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <random>

#include "engine/collision/world.hpp"
#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/report/report.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/studio/commands.hpp"
#include "geometry/temp_dir.hpp"
#include "support/support.hpp"

namespace olp::studio {
namespace {

std::string scene(const std::string& name, const std::string& ext) {
  return std::string(OLP_SOURCE_DIR) + "/scenes/" + name + "/" + name + ext;
}

Cell loadSceneCell(const std::string& name) {
  return loadCell(scene(name, ".olp"), [](const std::string& model, const std::string& dir) {
    return robots::loadModel(model, {std::filesystem::path(dir)});
  });
}

JointVector jointsOf(const ProgramPoint& p, int dof) {
  JointVector q(dof);
  for (int j = 0; j < dof; ++j) q[j] = p.joints[static_cast<size_t>(j)];
  return q;
}

// Everything a refused call must leave as it was.
void expectSameState(const Studio& s, const StudioState& before, const Clearance& c) {
  EXPECT_EQ(s.state().q, before.q);
  EXPECT_EQ(s.state().grip, before.grip);
  EXPECT_EQ(s.state().held, before.held);
  EXPECT_EQ(s.state().current, before.current);
  ASSERT_EQ(s.state().X_SO.size(), before.X_SO.size());
  for (size_t i = 0; i < before.X_SO.size(); ++i)
    EXPECT_TRUE(s.state().X_SO[i].isApprox(before.X_SO[i]));
  EXPECT_EQ(s.clearance().distance, c.distance);
  EXPECT_EQ(s.clearance().bodies, c.bodies);
}

TEST(Studio, OpensAtTheProgramsFirstPoint) {
  const Program prog = loadProgram(scene("pick-place", ".pts"));
  Studio s(loadSceneCell("pick-place"), prog);
  EXPECT_EQ(s.state().q, jointsOf(prog.points[0], 5));
  EXPECT_EQ(s.state().grip, 60.0);
  EXPECT_EQ(s.label().point, 1);
  EXPECT_EQ(s.label().segment, 1);
  EXPECT_FALSE(s.dirty());
  EXPECT_TRUE(s.clearance().valid);
}

TEST(Studio, AnEmptyProgramStartsAtZeroWithTheGripperOpen) {
  Studio s(loadSceneCell("pick-place"), Program{});
  EXPECT_EQ(s.state().current, -1);
  EXPECT_EQ(s.label().point, 0);
  EXPECT_EQ(s.state().grip, s.robot().model.gripper.stroke);
  EXPECT_TRUE(s.robot().model.inRange(s.state().q));
}

TEST(Studio, RefusedMovesChangeNothingAndSayWhy) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  const StudioState before = s.state();
  const Clearance c = s.clearance();
  JointVector q = before.q;
  q[1] = 200;
  Result r = s.setJoints(q, 30);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message.rfind("joint 2 (", 0), 0u) << r.message;
  EXPECT_NE(r.message.find("would leave its range"), std::string::npos) << r.message;
  expectSameState(s, before, c);

  r = s.setJoints(JointVector::Zero(4), 30);
  EXPECT_EQ(r.message, "expected 5 joint values, got 4");
  expectSameState(s, before, c);

  r = s.setGripper(500);
  EXPECT_EQ(r.message, "the gripper opens 0..60 mm (asked 500)");
  r = s.setGripper(std::nan(""));
  EXPECT_FALSE(r.ok);
  r = s.jog(Frame::World, Axis::X, 5000, false);
  EXPECT_EQ(r.message.rfind("out of the workspace", 0), 0u) << r.message;
  r = s.gotoController({2000, 0, 0, -90, 0});
  EXPECT_EQ(r.message.rfind("out of the workspace", 0), 0u) << r.message;
  r = s.setJoint(7, 0);
  EXPECT_EQ(r.message, "no joint 8 (the robot has 5)");
  expectSameState(s, before, c);
  EXPECT_FALSE(s.dirty());
}

TEST(Studio, JogsMoveTheToolByWhatWasAsked) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  const Pose before = s.toolPose();
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, -10, false)) << "";
  EXPECT_NEAR((s.toolPose().translation() - before.translation() - Vec3(0, 0, -10)).norm(), 0, 1e-9);
  const Pose mid = s.toolPose();
  ASSERT_TRUE(s.jog(Frame::Tool, Axis::Z, 5, false));
  const Vec3 along = mid.linear().col(2) * 5;
  EXPECT_NEAR((s.toolPose().translation() - mid.translation() - along).norm(), 0, 1e-9);
  const auto c0 = s.controller();
  ASSERT_TRUE(s.jog(Frame::World, Axis::Pitch, -5, false));
  EXPECT_NEAR(s.controller().pitch, c0.pitch - 5, 1e-9);
  EXPECT_NEAR(s.controller().x, c0.x, 1e-9);
  EXPECT_NEAR(s.controller().z, c0.z, 1e-9);
  ASSERT_TRUE(s.jogJoint(0, 10));
  ASSERT_TRUE(s.gotoController(c0));
  EXPECT_NEAR(s.controller().y, c0.y, 1e-9);
  EXPECT_NEAR(s.controller().pitch, c0.pitch, 1e-9);
}

// The reference: every pair of a robot link or held object with any other body, measured.
Clearance everyPair(const Studio& s) {
  const collision::CollisionModel w(s.cell());
  const collision::BodyPoses X = w.poses(s.cellState());
  Clearance best;
  for (int a = 0; a < w.size(); ++a)
    for (int b = 0; b < w.size(); ++b) {
      auto mover = [&](int i) {
        const auto& body = w.body(i);
        return (body.kind == collision::BodyKind::RobotLink && body.robot == 0 && !body.is_static) ||
               (body.kind == collision::BodyKind::Object && s.state().held[static_cast<size_t>(body.object)]);
      };
      const auto& bb = w.body(b);
      if (!mover(a) || mover(b)) continue;
      if (bb.kind == collision::BodyKind::RobotLink && bb.robot == 0) continue;  // its base
      const double d = w.distance({std::min(a, b), std::max(a, b)}, X).distance;
      if (!best.valid || d < best.distance) {
        best.valid = true;
        best.distance = d;
        best.bodies = {w.body(a).name, w.body(b).name};
      }
    }
  return best;
}

TEST(Studio, LiveClearanceIsTheSmallestOverEveryPair) {
  Studio s(loadSceneCell("pallet"), loadProgram(scene("pallet", ".pts")));
  std::mt19937 rng(1234);
  int checked = 0;
  for (int k = 0; k < 60; ++k) {
    const JointVector q = test::randomInRange(s.robot().model, rng);
    if (!s.setJoints(q, 10)) continue;
    const Clearance ref = everyPair(s);
    ASSERT_TRUE(s.clearance().valid);
    EXPECT_NEAR(s.clearance().distance, ref.distance, 1e-9) << test::str(q);
    if (std::abs(s.clearance().distance - ref.distance) < 1e-9 && ref.distance > 1e-6) {
      EXPECT_NEAR((s.clearance().p_A - s.clearance().p_B).norm(), ref.distance, 1e-6);
    }
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(Studio, HeldObjectsMoveWithTheToolAndCountAsTheRobots) {
  const Program prog = loadProgram(scene("pick-place", ".pts"));
  Studio s(loadSceneCell("pick-place"), prog);
  ASSERT_TRUE(s.selectPoint(3));  // the grasp of block_a
  const int a = s.findObject("block_a");
  ASSERT_GE(a, 0);
  EXPECT_TRUE(s.state().held[static_cast<size_t>(a)]);
  const Pose X_SO = s.state().X_SO[static_cast<size_t>(a)];
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, 40, false));
  EXPECT_NEAR((s.state().X_SO[static_cast<size_t>(a)].translation() - X_SO.translation() -
               Vec3(0, 0, 40)).norm(), 0, 1e-9);
  // No pair of the hand with what it holds.
  for (const auto& b : s.clearance().bodies) EXPECT_NE(b, "rvm1.finger_left");
  const Clearance ref = everyPair(s);
  EXPECT_NEAR(s.clearance().distance, ref.distance, 1e-9);
  // Let go: it stays where the hand left it.
  ASSERT_TRUE(s.setHeld(a, false));
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, 10, false));
  EXPECT_NEAR((s.state().X_SO[static_cast<size_t>(a)].translation() - X_SO.translation() -
               Vec3(0, 0, 40)).norm(), 0, 1e-9);
  EXPECT_EQ(s.setHeld(s.findObject("table"), true).message, "table is fixed: the hand cannot take it");
}

// Teaching the bundled pick-and-place point by point gives back its .pts.
TEST(Studio, TeachingThePickAndPlaceGivesItsProgram) {
  const Program ref = loadProgram(scene("pick-place", ".pts"));
  Studio s(loadSceneCell("pick-place"), Program{});
  for (size_t k = 0; k < ref.points.size(); ++k) {
    const ProgramPoint& p = ref.points[k];
    ASSERT_TRUE(s.setJoints(jointsOf(p, 5), p.grip)) << k;
    for (size_t i = 0; i < s.cell().objects.size(); ++i)
      if (s.state().held[i] != ref.held[k][i]) {
        ASSERT_TRUE(s.setHeld(static_cast<int>(i), ref.held[k][i]));
      }
    ASSERT_TRUE(s.addPoint(false));
    ASSERT_TRUE(s.setPointSpeed(static_cast<int>(k), p.speed));
    ASSERT_TRUE(s.setPointAccel(static_cast<int>(k), p.accel_high));
  }
  EXPECT_TRUE(s.dirty());
  EXPECT_EQ(writeProgram(s.program()), writeProgram(ref));
  test::TempDir dir;
  const std::string out = (dir.path() / "taught.pts").string();
  ASSERT_TRUE(s.saveProgram(out));
  EXPECT_FALSE(s.dirty());
  EXPECT_EQ(writeProgram(loadProgram(out)), writeProgram(ref));
  const Path path = s.computePath();
  EXPECT_EQ(path.pointCount(), 26);
}

TEST(Studio, PointsAreNumberedAsTheFormatRequires) {
  Studio s(loadSceneCell("pick-place"), Program{});
  ASSERT_TRUE(s.setJoints(jointsOf(loadProgram(scene("pick-place", ".pts")).points[0], 5), 60));
  EXPECT_EQ(s.addPoint(true).message, "the first point must be a start/end point, not a via point");
  ASSERT_TRUE(s.addPoint(false));
  ASSERT_TRUE(s.jog(Frame::World, Axis::X, 10, false));
  ASSERT_TRUE(s.addPoint(true));
  ASSERT_TRUE(s.jog(Frame::World, Axis::X, 10, false));
  ASSERT_TRUE(s.addPoint(true));
  EXPECT_EQ(s.label().point, 3);
  EXPECT_EQ(s.label().segment, 1);
  EXPECT_EQ(s.label().via, 2);
  // A program cannot end at a via point: computing and saving say so, and write nothing.
  EXPECT_THROW(
      {
        try {
          (void)s.computePath();
        } catch (const InputError& e) {
          EXPECT_EQ(std::string(e.what()),
                    "program: the last point 3 is a via point; a program ends at a start/end point");
          throw;
        }
      },
      InputError);
  test::TempDir dir;
  const auto out = dir.path() / "p.pts";
  const Result r = s.saveProgram(out.string());
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.message.rfind("nothing written: ", 0), 0u) << r.message;
  EXPECT_FALSE(std::filesystem::exists(out));
  ASSERT_TRUE(s.jog(Frame::World, Axis::X, 10, false));
  ASSERT_TRUE(s.addPoint(false));
  ASSERT_TRUE(s.addPoint(false));
  const auto& pts = s.program().points;
  ASSERT_EQ(pts.size(), 5u);
  const std::vector<std::array<int, 3>> want = {{1, 1, 0}, {2, 1, 1}, {3, 1, 2}, {4, 2, 0}, {5, 3, 0}};
  for (size_t i = 0; i < pts.size(); ++i)
    EXPECT_EQ((std::array<int, 3>{pts[i].number, pts[i].segment, pts[i].via}), want[i]) << i;
  // Deleting a via point renumbers the rest; a via point cannot become the first.
  ASSERT_TRUE(s.deletePoint(1));
  EXPECT_EQ(s.program().points[1].via, 1);
  EXPECT_EQ(s.program().points[2].segment, 2);
  EXPECT_EQ(s.movePoint(1, -1).message, "a via point cannot become the first point");
  EXPECT_EQ(s.deletePoint(0).message,
            "point 2 is a via point and cannot become the first point; delete it first");
  EXPECT_EQ(s.deletePoint(9).message, "no point 10 (the program has 4: 1..4)");
  ASSERT_TRUE(s.movePoint(2, 1));
  EXPECT_EQ(s.state().current, 3);
  // A via point keeps its segment's gripper opening.
  ASSERT_TRUE(s.setGripper(20));
  EXPECT_EQ(s.insertPoint(1, true).message,
            "a via point keeps its segment's gripper opening (60 mm); the gripper is at 20 mm");
  EXPECT_EQ(s.setPointSpeed(0, 12).message, "speed: expected a level 0..9, got 12");
  EXPECT_EQ(s.setPointHold(0, {"nothing"}).message, "no object named 'nothing'");
  ASSERT_TRUE(s.computePath().cycleTime() > 0);
}

TEST(Studio, SelectingAPointPutsTheObjectsWhereTheProgramHasThem) {
  const Program prog = loadProgram(scene("pick-place", ".pts"));
  Studio s(loadSceneCell("pick-place"), prog);
  ASSERT_TRUE(s.selectPoint(7));  // block_a set down on the tower
  const Path path = s.computePath();
  const int a = s.findObject("block_a");
  const Pose X_ST7 = s.toolPose();
  EXPECT_FALSE(s.state().held[static_cast<size_t>(a)]);
  // Where the hand left it at point 7, not where it started.
  ASSERT_TRUE(s.selectPoint(6));
  EXPECT_TRUE(s.state().held[static_cast<size_t>(a)]);
  EXPECT_LT((s.state().X_SO[static_cast<size_t>(a)].translation() - X_ST7.translation()).norm(), 50);
  EXPECT_GT((s.state().X_SO[static_cast<size_t>(a)].translation() -
             s.cell().objects[static_cast<size_t>(a)].X_SO.translation()).norm(), 50);
  EXPECT_EQ(s.selectPoint(40).message, "no point 41 (the program has 26: 1..26)");
}

TEST(Studio, ObjectsSubsystem) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  const int b = s.findObject("block_b");
  EXPECT_EQ(s.setObjectName(b, "block_a").message, "object 2 is already named 'block_a'");
  EXPECT_EQ(s.setObjectName(b, "two words").message,
            "name 'two words' may hold only letters, digits, '_' and '-'");
  ASSERT_TRUE(s.setObjectName(b, "brick"));
  EXPECT_EQ(s.findObject("brick"), b);
  EXPECT_TRUE(s.dirty());
  const Pose X = poseFromXyzRzyx(100, 200, 20, {30, 0, 0});
  ASSERT_TRUE(s.setObjectPose(b, X));
  EXPECT_TRUE(s.cell().objects[static_cast<size_t>(b)].X_SO.isApprox(X));
  ASSERT_TRUE(s.setObjectFixed(b, true));
  EXPECT_EQ(s.setHeld(b, true).message, "brick is fixed: the hand cannot take it");
  test::TempDir dir;
  const std::string out = (dir.path() / "cell.olp").string();
  ASSERT_TRUE(s.saveCell(out));
  EXPECT_FALSE(s.dirty());
  const Cell back = loadCell(out, [](const std::string& m, const std::string& d) {
    return robots::loadModel(m, {std::filesystem::path(d)});
  });
  EXPECT_EQ(back.objects[static_cast<size_t>(b)].name, "brick");
  EXPECT_TRUE(back.objects[static_cast<size_t>(b)].physics.fixed);
  EXPECT_TRUE(back.objects[static_cast<size_t>(b)].X_SO.isApprox(X, 1e-6));
}

// The names and poses the studio takes are those the .olp reader takes back: a cell the studio
// saves is one it can open.
TEST(Studio, ObjectNamesAndPosesAreTheReadersOwn) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  const int b = s.findObject("block_b");
  const StudioState before = s.state();
  for (const char* bad : {"a.b", "a*b", "#x", "", "na\xefve"})
    EXPECT_EQ(s.setObjectName(b, bad).message,
              fmt::format("name '{}' may hold only letters, digits, '_' and '-'", bad));
  EXPECT_EQ(s.setObjectName(b, "floor").message, "the name 'floor' is the floor plane's");
  // The reader and the writer refuse the same names with the same words (objectNameProblem).
  for (const char* bad : {"a.b", "a*b", "x/y", "floor"}) {
    const std::string why = s.setObjectName(b, bad).message;
    std::string read, written;
    try {
      parseCell(std::string("OBJECT GEOMETRY\n1 box 1 1 1\nOBJECT NAMES\n1 ") + bad + "\n",
                "bad.olp", ".", {});
    } catch (const InputError& e) {
      read = e.what();
    }
    EXPECT_EQ(read, "bad.olp:4: OBJECT NAMES: " + why);
    Cell named = s.cell();
    named.objects[static_cast<size_t>(b)].name = bad;
    try {
      writeCell(named);
    } catch (const std::invalid_argument& e) {
      written = e.what();
    }
    EXPECT_EQ(written, "writeCell: " + why);
  }
  EXPECT_EQ(parseCell("OBJECT GEOMETRY\n1 box 1 1 1\nOBJECT NAMES\n1 brick-2_b\n", "ok.olp", ".", {})
                .objects.at(0)
                .name,
            "brick-2_b");
  EXPECT_EQ(s.setObjectPose(b, poseFromXyzRzyx(1e300, 0, 20, {0, 0, 0})).message,
            "pose: x, y and z must be within -1e6..1e6 mm, got 1e+300 0 20");
  EXPECT_EQ(s.setObjectPose(b, poseFromXyzRzyx(0, -1000001, 0, {0, 0, 0})).message,
            "pose: x, y and z must be within -1e6..1e6 mm, got 0 -1000001 0");
  EXPECT_EQ(s.cell().objects[static_cast<size_t>(b)].name, "block_b");
  EXPECT_TRUE(s.state().X_SO[static_cast<size_t>(b)].isApprox(before.X_SO[static_cast<size_t>(b)]));
  EXPECT_FALSE(s.dirty());
  ASSERT_TRUE(s.setObjectPose(b, poseFromXyzRzyx(1e6, -1e6, 20, {0, 0, 0})));
}

// A save writes regular files (or new ones) only: a FIFO would block until someone reads it.
// A NUL would cut the file name short. Two files are written both or neither, and a cell is
// read back by the reader's rules before it replaces the file.
TEST(Studio, SavesRegularFilesOnlyBothOrNoneEachReadBackFirst) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  test::TempDir dir;
  const std::string fifo = (dir.path() / "pipe.pts").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(s.saveProgram(fifo).message,
            fmt::format("nothing written: {} is not a regular file (the studio writes only those)", fifo));
  EXPECT_EQ(s.saveCell(dir.path().string()).message,
            fmt::format("nothing written: {} is not a regular file (the studio writes only those)",
                        dir.path().string()));
  const std::string nul = (dir.path() / "nul").string() + std::string("\0tail.pts", 9);
  EXPECT_EQ(s.saveProgram(nul).message, "save: the program's file name holds a NUL character");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "nul"));

  // The cell cannot go where it is asked: the program is not written either.
  const std::string pts = (dir.path() / "taught.pts").string();
  const std::string olp = (dir.path() / "no-such-folder" / "cell.olp").string();
  const Result both = s.save(pts, olp);
  EXPECT_FALSE(both.ok);
  EXPECT_EQ(both.message.rfind("nothing written: ", 0), 0u) << both.message;
  EXPECT_FALSE(std::filesystem::exists(pts));
  const std::string good = (dir.path() / "cell.olp").string();
  ASSERT_TRUE(s.save(pts, good)) << s.save(pts, good).message;
  EXPECT_TRUE(std::filesystem::exists(pts));
  EXPECT_EQ(s.program().path, pts);
  EXPECT_EQ(s.cell().path, good);

  // A cell the reader would refuse is not written over the good one.
  Cell odd = loadSceneCell("pick-place");
  odd.checks.clearance = -1;
  Studio t(std::move(odd), Program{});
  std::ifstream in(good);
  std::stringstream was;
  was << in.rdbuf();
  const Result r = t.saveCell(good);
  EXPECT_EQ(r.message,
            fmt::format("nothing written: {}:70: CHECKS: clearance: expected a value in 0..50 mm, got -1", good));
  std::ifstream again(good);
  std::stringstream now;
  now << again.rdbuf();
  EXPECT_EQ(now.str(), was.str());
}

TEST(Studio, ExportRefusesAFailingProgramUnlessForced) {
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/faults/floor/";
  Cell cell = loadCell(dir + "floor.olp", [](const std::string& m, const std::string& d) {
    return robots::loadModel(m, {std::filesystem::path(d)});
  });
  Studio s(std::move(cell), loadProgram(dir + "floor.pts"));
  EXPECT_EQ(s.exportCode("basic", false).message.rfind("dialect: expected one of ", 0), 0u);
  const auto refused = s.exportCode("rvm1-basic", false);
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(refused.message, "vetting says fail: no device code (force writes it anyway)");
  EXPECT_TRUE(refused.code.empty());
  EXPECT_TRUE(refused.report.hasFailures());
  const auto forced = s.exportCode("rvm1-basic", true);
  EXPECT_TRUE(forced.ok) << forced.message;
  EXPECT_FALSE(forced.code.empty());
  // A passing program exports without force.
  Studio pass(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  const auto ok = pass.exportCode("rvm1-basic", false);
  EXPECT_TRUE(ok.ok) << ok.message;
  EXPECT_EQ(ok.report.verdict(), "pass");
}

// The workspace map against the studio's own GO TO: inside every annulus the tool reaches the
// current height and pitch, just outside an edge it does not, at the current waist angle and
// at others within the waist's range.
TEST(Studio, TheWorkspaceMapIsWhereGoToReaches) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, 40, false));
  const StudioState before = s.state();
  const Clearance clearance = s.clearance();
  const WorkspaceMap map = s.workspaceMap();
  expectSameState(s, before, clearance);  // asking changes nothing
  ASSERT_TRUE(map.valid);
  ASSERT_FALSE(map.intervals.empty());
  const robots::ControllerPosition here = s.controller();
  EXPECT_DOUBLE_EQ(map.pitch, here.pitch);
  EXPECT_NEAR(map.z, s.toolPose().translation().z(), 1e-6);
  const double r_here = std::hypot(here.x, here.y);
  bool covers_here = false;
  for (const auto& [r0, r1] : map.intervals) {
    EXPECT_LT(r0, r1);
    covers_here = covers_here || (r0 <= r_here && r_here <= r1);
  }
  EXPECT_TRUE(covers_here) << "the tool's own radius " << r_here;
  const double waist = std::atan2(here.y, here.x);
  const RobotModel& m = s.robot().model;
  // Whether GO TO reaches is whether an in-range solution exists, wherever the robot stands.
  Studio probe(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  for (double turn : {0.0, deg2rad(m.joints[0].min + 10) - waist, deg2rad(m.joints[0].max - 10) - waist}) {
    auto reaches = [&](double r) {
      robots::ControllerPosition c = here;
      c.x = r * std::cos(waist + turn);
      c.y = r * std::sin(waist + turn);
      return probe.gotoController(c).ok;
    };
    for (const auto& [r0, r1] : map.intervals) {
      EXPECT_TRUE(reaches(0.5 * (r0 + r1))) << "inside " << r0 << ".." << r1 << ", turned " << turn;
      EXPECT_TRUE(reaches(r1 - 0.05)) << "just inside " << r1;
      EXPECT_FALSE(reaches(r1 + 0.05)) << "just beyond " << r1;
      if (r0 > 0.05) {
        EXPECT_FALSE(reaches(r0 - 0.05)) << "just inside the hole " << r0;
      }
    }
  }
  // The waist's range, in {S}: the base's heading plus the joint's limits.
  EXPECT_NEAR(map.theta_to - map.theta_from, m.joints[0].max - m.joints[0].min, 1e-9);
}

// Moves of the robot leave the model's revision; edits of the program or the cell count.
TEST(Studio, TheRevisionCountsChangesToTheModelOnly) {
  Studio s(loadSceneCell("pick-place"), Program{});
  const auto r0 = s.revision();
  ASSERT_TRUE(s.setJoint(1, 20));
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, -10, false));
  s.setGuard(false);  // the hand is nowhere near it
  ASSERT_TRUE(s.setHeld(s.findObject("block_a"), true));
  ASSERT_TRUE(s.setHeld(s.findObject("block_a"), false));
  EXPECT_EQ(s.revision(), r0);
  ASSERT_TRUE(s.addPoint(false));
  EXPECT_GT(s.revision(), r0);
  const auto r1 = s.revision();
  ASSERT_TRUE(s.setPointSpeed(0, 3));
  EXPECT_GT(s.revision(), r1);
  const auto r2 = s.revision();
  ASSERT_TRUE(s.setObjectName(s.findObject("block_a"), "block_z"));
  EXPECT_GT(s.revision(), r2);
}

// Every change of the program and the cell is taken back by undo and made again by redo; the
// robot and the objects go back to where they stood before the change.
TEST(Studio, UndoAndRedoEveryChangeOfTheProgramAndTheCell) {
  const Program original = loadProgram(scene("pick-place", ".pts"));
  Studio s(loadSceneCell("pick-place"), original);
  EXPECT_EQ(s.undo().message, "undo: nothing to undo");
  EXPECT_EQ(s.redo().message, "redo: nothing to redo");
  const int b = s.findObject("block_b");
  const Pose X_b = s.cell().objects[static_cast<size_t>(b)].X_SO;
  const JointVector q0 = s.state().q;
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, 20, false));
  ASSERT_TRUE(s.addPoint(false));                         // 1
  ASSERT_TRUE(s.setPointSpeed(0, 3));                     // 2
  ASSERT_TRUE(s.setPointAccel(1, false));                 // 3
  ASSERT_TRUE(s.setPointMove(9, 'L', 12));                // 4
  ASSERT_TRUE(s.movePoint(2, 1));                         // 5
  ASSERT_TRUE(s.deletePoint(4));                          // 6
  ASSERT_TRUE(s.setPointHold(2, {"block_a"}));            // 7
  ASSERT_TRUE(s.setObjectPose(b, poseFromXyzRzyx(100, 200, 20, {30, 0, 0})));  // 8
  ASSERT_TRUE(s.setObjectName(b, "brick"));               // 9
  ASSERT_TRUE(s.setObjectFixed(b, true));                 // 10
  EXPECT_EQ(s.undoSteps(), 10u);
  const Program taught = s.program();
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(s.undo()) << k;
  EXPECT_EQ(s.undo().message, "undo: nothing to undo");
  EXPECT_EQ(writeProgram(s.program()), writeProgram(original));
  EXPECT_EQ(s.cell().objects[static_cast<size_t>(b)].name, "block_b");
  EXPECT_FALSE(s.cell().objects[static_cast<size_t>(b)].physics.fixed);
  EXPECT_TRUE(s.cell().objects[static_cast<size_t>(b)].X_SO.isApprox(X_b));
  EXPECT_EQ(s.findObject("brick"), -1);
  EXPECT_EQ(s.clearance().bodies[1] == "brick" || s.clearance().bodies[0] == "brick", false);
  // Before the first change the robot stood 20 mm above where the program starts.
  EXPECT_NE(s.state().q, q0);
  EXPECT_TRUE(s.dirty());  // what undo changed differs from the file as far as the studio knows
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(s.redo()) << k;
  EXPECT_EQ(s.redo().message, "redo: nothing to redo");
  EXPECT_EQ(writeProgram(s.program()), writeProgram(taught));
  EXPECT_EQ(s.cell().objects[static_cast<size_t>(b)].name, "brick");
  EXPECT_TRUE(s.cell().objects[static_cast<size_t>(b)].physics.fixed);
  EXPECT_EQ(s.setHeld(b, true).message, "brick is fixed: the hand cannot take it");
  // A new change after an undo drops what redo would have made again.
  ASSERT_TRUE(s.undo());
  ASSERT_TRUE(s.setPointSpeed(0, 5));
  EXPECT_EQ(s.redoSteps(), 0u);
  // A move of the robot is no change of the model.
  const std::size_t steps = s.undoSteps();
  ASSERT_TRUE(s.jog(Frame::World, Axis::X, 5, false));
  EXPECT_EQ(s.undoSteps(), steps);
}

TEST(Studio, UndoKeepsItsLastStepsAndTheFilesNames) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  const int n = static_cast<int>(Studio::kUndoSteps) + 20;
  for (int k = 0; k < n; ++k) ASSERT_TRUE(s.setPointSpeed(0, k % 10));
  EXPECT_EQ(s.undoSteps(), Studio::kUndoSteps);
  test::TempDir dir;
  const std::string out = (dir.path() / "p.pts").string();
  ASSERT_TRUE(s.saveProgram(out));
  EXPECT_FALSE(s.dirty());
  for (std::size_t k = 0; k < Studio::kUndoSteps; ++k) ASSERT_TRUE(s.undo());
  EXPECT_EQ(s.program().points[0].speed, 9);  // as after the 20 steps dropped
  EXPECT_EQ(s.program().path, out);
  EXPECT_TRUE(s.state().program_dirty);
  EXPECT_FALSE(s.state().cell_dirty);
}

// RESET OBJECT POSITION undoes SET OBJECT POSITION: the object back where the file has it.
TEST(Studio, ResetPutsAnObjectBackWhereTheFileHasIt) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  const int a = s.findObject("block_a"), b = s.findObject("block_b");
  const Pose A = s.cell().objects[static_cast<size_t>(a)].X_SO, B = s.cell().objects[static_cast<size_t>(b)].X_SO;
  ASSERT_TRUE(s.setObjectPose(a, poseFromXyzRzyx(100, 200, 20, {30, 0, 0})));
  ASSERT_TRUE(s.setObjectPose(b, poseFromXyzRzyx(150, 250, 20, {0, 0, 0})));
  ASSERT_TRUE(s.resetObjects(b));
  EXPECT_TRUE(s.cell().objects[static_cast<size_t>(b)].X_SO.isApprox(B));
  EXPECT_TRUE(s.state().X_SO[static_cast<size_t>(b)].isApprox(B));
  EXPECT_FALSE(s.cell().objects[static_cast<size_t>(a)].X_SO.isApprox(A));
  ASSERT_TRUE(s.resetObjects());
  EXPECT_TRUE(s.cell().objects[static_cast<size_t>(a)].X_SO.isApprox(A));
  ASSERT_TRUE(s.undo());  // the reset of all
  EXPECT_FALSE(s.cell().objects[static_cast<size_t>(a)].X_SO.isApprox(A));
  EXPECT_EQ(s.resetObjects(7).message, "no object 8 (the cell has 4)");
}

TEST(Studio, TheMoveOfAPointIsJointsOrALineAsTheReaderAllows) {
  Studio s(loadSceneCell("pick-place"), loadProgram(scene("pick-place", ".pts")));
  EXPECT_EQ(s.setPointMove(0, 'L', 0).message,
            "point 1: a straight-line move (L) needs a point before it to start from");
  EXPECT_EQ(s.setPointMove(1, 'X', 0).message, "move: expected J or L, got 'X'");
  EXPECT_EQ(s.setPointMove(1, 'L', 300).message,
            "point 2: k (intermediate positions of a line) must be 1..255, got 300");
  EXPECT_FALSE(s.dirty());
  ASSERT_TRUE(s.setPointMove(9, 'L', 12));
  EXPECT_EQ(s.program().points[9].interp, 'L');
  EXPECT_EQ(s.program().points[9].line_steps, 12);
  ASSERT_TRUE(s.setPointMove(9, 'J', 12));
  EXPECT_EQ(s.program().points[9].line_steps, 0);
}

// SAVE CELL writes back only the records that changed: the file's comments, its layout and its
// numbers as written stay where nothing changed.
TEST(Studio, SavingTheCellKeepsTheFilesCommentsAndLayout) {
  test::TempDir dir;
  const std::string path = (dir.path() / "pick-place.olp").string();
  const std::string original = readTextFile(scene("pick-place", ".olp"));
  {
    std::ofstream f(path);
    f << original;
  }
  Cell cell = loadCell(path, [](const std::string& model, const std::string& d) {
    return robots::loadModel(model, {std::filesystem::path(d)});
  });
  Studio s(std::move(cell), loadProgram(scene("pick-place", ".pts")));
  // Unchanged, the file is written back as it was.
  ASSERT_TRUE(s.saveCell(path));
  EXPECT_EQ(readTextFile(path), original);
  ASSERT_TRUE(s.setObjectPose(s.findObject("block_b"), poseFromXyzRzyx(-70, 280, 0, {15, 0, 0})));
  ASSERT_TRUE(s.setObjectName(s.findObject("block_c"), "brick"));
  ASSERT_TRUE(s.saveCell(path));
  const std::string got = readTextFile(path);
  std::vector<std::string> a, b;
  for (std::istringstream in(original); std::getline(in, a.emplace_back());) {}
  for (std::istringstream in(got); std::getline(in, b.emplace_back());) {}
  ASSERT_EQ(a.size(), b.size()) << got;
  std::vector<std::string> changed;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) changed.push_back(a[i] + " -> " + b[i]);
  EXPECT_EQ(changed, (std::vector<std::string>{"4 block_c -> 4 brick", "3 -60.0 290.0 0.0 0.0 0.0 0.0 -> 3 -70 280 0 15 0 0"}))
      << got;
  // What was written reads back as the studio's cell.
  const Cell back = loadCell(path, [](const std::string& model, const std::string& d) {
    return robots::loadModel(model, {std::filesystem::path(d)});
  });
  EXPECT_EQ(writeCell(back), writeCell(s.cell()));
}

// PICK and PLACE teach the bundled pick-and-place from its parts: the .pts its generator
// wrote (scenes/pick-place/generate.py, from the IK at 6 decimals), point by point.
TEST(Studio, PickAndPlaceTeachTheBundledProgramFromItsParts) {
  const Program ref = loadProgram(scene("pick-place", ".pts"));
  Studio s(loadSceneCell("pick-place"), Program{});
  ASSERT_TRUE(s.gotoController({0, 300, 150, -90, 0}));
  ASSERT_TRUE(s.addPoint(false));
  ASSERT_TRUE(s.setPointSpeed(0, 7));
  for (const char* block : {"block_a", "block_b", "block_c"}) {
    const Result picked = s.pick(s.findObject(block));
    ASSERT_TRUE(picked) << picked.message;
    const Result placed = s.place(150, 250);
    ASSERT_TRUE(placed) << placed.message;
  }
  // The tower stands where the blocks were put down: 30 mm a block over (150, 250).
  for (const auto& [block, z] : {std::pair{"block_a", 0.0}, {"block_b", 30.0}, {"block_c", 60.0}})
    EXPECT_NEAR((s.state().X_SO[static_cast<size_t>(s.findObject(block))].translation() - Vec3(150, 250, z)).norm(), 0, 1e-6)
        << block;
  ASSERT_TRUE(s.selectPoint(0));
  ASSERT_TRUE(s.addPoint(false));
  ASSERT_TRUE(s.setPointSpeed(25, 7));
  ASSERT_EQ(s.program().points.size(), ref.points.size());
  for (size_t k = 0; k < ref.points.size(); ++k) {
    const ProgramPoint &a = s.program().points[k], &b = ref.points[k];
    for (size_t j = 0; j < 5; ++j) EXPECT_NEAR(a.joints[j], b.joints[j], 2e-6) << "point " << k + 1 << " j" << j + 1;
    EXPECT_NEAR(a.grip, b.grip, 1e-9) << "point " << k + 1;
    EXPECT_EQ(a.speed, b.speed) << "point " << k + 1;
    EXPECT_EQ(a.accel_high, b.accel_high) << "point " << k + 1;
    EXPECT_EQ(s.program().held[k], ref.held[k]) << "point " << k + 1;
  }
  // A PICK or a PLACE is one change: undo takes its four points back at once.
  ASSERT_TRUE(s.undo());  // the last point's speed
  ASSERT_TRUE(s.undo());  // the last point
  ASSERT_TRUE(s.undo());  // block_c's PLACE
  EXPECT_EQ(s.program().points.size(), 21u);
  ASSERT_TRUE(s.redo());
  EXPECT_EQ(s.program().points.size(), 25u);
}

TEST(Studio, PickAndPlaceRefuseWhatTheyCannotDoAndChangeNothing) {
  Studio s(loadSceneCell("pick-place"), Program{});
  ASSERT_TRUE(s.gotoController({0, 300, 150, -90, 0}));
  ASSERT_TRUE(s.setObjectPose(s.findObject("block_a"), poseFromXyzRzyx(-160, 900, 0, {0, 0, 0})));
  const StudioState before = s.state();
  const Clearance c = s.clearance();
  EXPECT_EQ(s.pick(s.findObject("table")).message, "pick: table is fixed: the hand cannot take it");
  EXPECT_EQ(s.place(150, 250).message, "place: the hand holds nothing");
  // Out of reach: the point over it is refused by the IK, nothing is added.
  const Result far = s.pick(s.findObject("block_a"));
  EXPECT_EQ(far.message.rfind("pick block_a: over it: out of the workspace: ", 0), 0u) << far.message;
  EXPECT_TRUE(s.program().points.empty());
  expectSameState(s, before, c);
  ASSERT_TRUE(s.pick(s.findObject("block_b")));
  EXPECT_EQ(s.place(1000, 1000).message.rfind("place block_b: over it: out of the workspace: ", 0), 0u);
  EXPECT_EQ(s.program().points.size(), 4u);
}

// The teaching guard: a move into something deeper than the tolerance is refused with the
// bodies named, and so is a grasp with the fingers farther than grasp_tolerance; `guard off`
// lets both.
TEST(Studio, TheGuardRefusesMovesIntoThingsAndGraspsFromAfar) {
  Studio s(loadSceneCell("pick-place"), Program{});
  const int a = s.findObject("block_a");
  // PICK's second point: at block_a's centre, the hand open (60 mm) on a 30 mm block, each
  // finger 15 mm from it.
  ASSERT_TRUE(s.pick(a));
  ASSERT_TRUE(s.selectPoint(1));
  ASSERT_FALSE(s.state().held[static_cast<size_t>(a)]);
  StudioState before = s.state();
  Clearance c = s.clearance();
  EXPECT_EQ(s.setHeld(a, true).message,
            "block_a: the fingers are 15.00 mm from it; a grasp needs them within 1 mm (grasp_tolerance; guard off lets it)");
  expectSameState(s, before, c);
  ASSERT_TRUE(s.setGripper(30));
  ASSERT_TRUE(s.setHeld(a, true));
  // Held, its bottom on the table (z 0): 5 mm down puts it 5 mm into the table.
  before = s.state();
  c = s.clearance();
  EXPECT_EQ(s.jog(Frame::World, Axis::Z, -5, false).message,
            "block_a would go 5.00 mm into table (more than the tolerance, 0.1 mm; guard off lets it)");
  expectSameState(s, before, c);
  robots::ControllerPosition lower = s.controller();
  lower.z -= 5;
  EXPECT_EQ(s.gotoController(lower).message,
            "block_a would go 5.00 mm into table (more than the tolerance, 0.1 mm; guard off lets it)");
  // Within the tolerance it goes.
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, -0.05, false));
  s.setGuard(false);
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, -5, false));
  EXPECT_NEAR(s.clearance().distance, -5.05, 1e-6);
  s.setGuard(true);
  // Out of it again goes with the guard on.
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, 3, false));
  ASSERT_TRUE(s.setHeld(a, false));
  ASSERT_TRUE(s.setGripper(60));
  s.setGuard(false);
  ASSERT_TRUE(s.jog(Frame::World, Axis::Z, 20, false));
  EXPECT_TRUE(s.setHeld(a, true));  // far from it, unguarded
  // An object moved 5 mm into the table: refused with the guard on, its pose as it was.
  s.setGuard(true);
  const int b = s.findObject("block_b");
  const Pose X_SO = s.state().X_SO[static_cast<size_t>(b)];
  EXPECT_EQ(s.setObjectPose(b, poseFromXyzRzyx(-60, 290, -5, {0, 0, 0})).message,
            "block_b would go 5.00 mm into table (more than the tolerance, 0.1 mm; guard off lets it)");
  EXPECT_TRUE(s.state().X_SO[static_cast<size_t>(b)].isApprox(X_SO));
  EXPECT_TRUE(s.setObjectPose(b, poseFromXyzRzyx(-60, 290, -0.05, {0, 0, 0})));
  s.setGuard(false);
  EXPECT_TRUE(s.setObjectPose(b, poseFromXyzRzyx(-60, 290, -5, {0, 0, 0})));
}

// A Movemaster program opens as its run (docs/studio.md, "A Movemaster program"): the points
// `olp path` gives, vetted to what `olp vet` says of it (the references below are its output
// on the scene), and a save never writes over the program.
TEST(Studio, OpensAMovemasterProgramAsItsRunAndNeverSavesOverIt) {
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/movemaster/undefined-position/";
  const std::string mvm = dir + "undefined-position.mvm";
  const auto cell = [&dir]() {
    return loadCell(dir + "undefined-position.olp", [](const std::string& model, const std::string& d) {
      return robots::loadModel(model, {std::filesystem::path(d)});
    });
  };
  const Program run = movemaster::runProgram(movemaster::parseMovemaster(readTextFile(mvm), mvm), cell());
  Studio s(cell(), run, mvm);
  EXPECT_EQ(s.robotCode(), mvm);
  // `olp path --json`'s points: the line and command of each motion.
  const std::vector<int> lines = {10, 11, 13, 14, 15, 17};
  const std::vector<std::string> commands = {"MO 1, O", "MO 2, O", "MO 3, O", "GC", "MO 2, C", "MO 4, C"};
  EXPECT_EQ(s.program().lines, lines);
  EXPECT_EQ(s.program().commands, commands);
  ASSERT_EQ(s.program().points.size(), run.points.size());
  for (size_t k = 0; k < run.points.size(); ++k) {
    EXPECT_EQ(s.program().points[k].joints, run.points[k].joints) << k;
    EXPECT_EQ(s.program().points[k].grip, run.points[k].grip) << k;
    EXPECT_EQ(s.program().points[k].speed, run.points[k].speed) << k;
  }
  // The first point is PD 1 of the file, in the controller's coordinates.
  const robots::ControllerPosition c = s.controller();
  EXPECT_NEAR(c.x, 0.0, 0.05);
  EXPECT_NEAR(c.y, 300.0, 0.05);
  EXPECT_NEAR(c.z, 150.0, 0.05);
  EXPECT_NEAR(c.pitch, -90.0, 0.05);
  // The window says what it opened and what a save does.
  CommandWindow w(s);
  ASSERT_EQ(w.log().size(), 1u);
  EXPECT_EQ(w.log()[0].line, "open " + mvm);
  EXPECT_EQ(w.log()[0].text,
            "a Movemaster program, opened as its run: 6 points; edits change the points, and a "
            "save writes them as a .pts under another name, never over the program");
  // Vetted as `olp vet` vets it: the controller's stop at its line, the grasp, the verdict.
  const Report r = s.vet();
  EXPECT_EQ(r.verdict(), "fail");
  EXPECT_EQ(r.segments.size(), 5u);
  const std::string text = reportText(r);
  EXPECT_NE(text.find("cycle time: 3.499 s, 5 segments\n"), std::string::npos) << text;
  EXPECT_NE(text.find("grasp at point 4: block_a ok (finger gaps 0.00 / 0.00 mm)\n"), std::string::npos) << text;
  ASSERT_EQ(r.findings.size(), 1u) << text;
  EXPECT_NE(text.find("FAIL controller_error: " + mvm +
                      ":18: MO 5, C: the controller stops: position 5 is not defined\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(r.findings[0].line, 18);
  EXPECT_EQ(r.findings[0].command, "MO 5, C");
  EXPECT_EQ(r.findings[0].segment, 5);
  // A save over the program, as opened or named, is refused and writes nothing.
  const std::string before = readTextFile(mvm);
  const std::string refusal =
      "save: " + mvm + " is a Movemaster program; the studio saves points as a .pts and never "
      "writes over robot code: name another file, or export";
  EXPECT_EQ(s.saveProgram(s.program().path).message, refusal);
  EXPECT_EQ(s.save(mvm, std::nullopt).message, refusal);
  const Reply e = w.run("export movemaster " + mvm + " force");
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.text, "export: " + mvm +
                        " is the Movemaster program the studio opened, which it never writes over: "
                        "name another file");
  EXPECT_EQ(readTextFile(mvm), before);
  test::TempDir tmp;
  const std::string other = (tmp.path() / "new.bas").string();  // named as robot code
  EXPECT_EQ(s.saveProgram(other).message,
            "save: " + other + " is a Movemaster program; the studio saves points as a .pts and "
            "never writes over robot code: name another file, or export");
  EXPECT_FALSE(std::filesystem::exists(other));
  const std::string txt = (tmp.path() / "robot.txt").string();  // robot code by its content
  { std::ofstream(txt) << before; }
  EXPECT_EQ(s.saveProgram(txt).message,
            "save: " + txt + " is a Movemaster program; the studio saves points as a .pts and "
            "never writes over robot code: name another file, or export");
  EXPECT_EQ(readTextFile(txt), before);
  // As a .pts the points read back as they are.
  const std::string pts = (tmp.path() / "run.pts").string();
  ASSERT_TRUE(s.saveProgram(pts)) << s.saveProgram(pts).message;
  const Program back = loadProgram(pts);
  ASSERT_EQ(back.points.size(), run.points.size());
  for (size_t k = 0; k < run.points.size(); ++k)
    for (size_t j = 0; j < 6; ++j) EXPECT_NEAR(back.points[k].joints[j], run.points[k].joints[j], 0.01);
  // A wait (TI) is not a .pts's: its save is refused.
  const std::string waits = "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\nPD 2, 0.0, 260.0, 95.0, -90.0, 0.0\n"
                            "MO 1\nTI 5\nMO 2\n";
  Studio t(cell(), movemaster::runProgram(movemaster::parseMovemaster(waits, "waits.mvm"), cell()), "waits.mvm");
  const std::string waits_pts = (tmp.path() / "waits.pts").string();
  EXPECT_EQ(t.saveProgram(waits_pts).message,
            "save: point 2 waits 0.5 s there (the controller's TI), which a .pts cannot hold: nothing written");
  EXPECT_FALSE(std::filesystem::exists(waits_pts));
  // An edit makes the points the studio's own: no line, no command, no stop; undo gives the run back.
  ASSERT_TRUE(s.setPointSpeed(1, 5));
  EXPECT_TRUE(s.program().commands.empty());
  EXPECT_FALSE(s.program().stop);
  EXPECT_EQ(s.program().lines, std::vector<int>(6, 0));
  EXPECT_EQ(s.vet().verdict(), "pass");
  ASSERT_TRUE(s.undo());
  EXPECT_EQ(s.program().commands, commands);
  EXPECT_EQ(s.vet().findings.size(), 1u);
}

}  // namespace
}  // namespace olp::studio
