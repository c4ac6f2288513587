// Running Movemaster programs (docs/movemaster.md): the controller's state, its errors, the
// bounds, and the round trip of the exported device code.

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/movemaster/io.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/path.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/vet/vet.hpp"
#include "robots/robots.hpp"

namespace olp::movemaster {
namespace {

const std::string kPickPlaceDir = std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/";

const Cell& pickPlaceCell() {
  static const Cell c = loadCell(kPickPlaceDir + "pick-place.olp",
                                 [](const std::string& model, const std::string& d) {
                                   return robots::loadModel(model, {std::filesystem::path(d)});
                                 });
  return c;
}

Program runText(const std::string& text, const RunSettings& s = {}) {
  return runProgram(parseMovemaster(text, "p.mvm"), pickPlaceCell(), s);
}

// Two positions over the table and one beside them.
const std::string kPositions =
    "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\n"
    "PD 2, 100.0, 300.0, 150.0, -90.0, 0.0\n"
    "PD 3, 0.0, 0.0, 0.0, 0.0, 0.0\n";

TEST(MovemasterRun, EachMoveIsAPointTaggedWithItsLine) {
  const Program p = runText(kPositions + "SP 5, L\nMO 1, O\nMS 2, 10, O\nTI 15\nGC\n");
  ASSERT_FALSE(p.stop);
  ASSERT_EQ(p.points.size(), 4u);
  EXPECT_EQ(p.lines, (std::vector<int>{5, 6, 7, 8}));
  EXPECT_EQ(p.commands[1], "MS 2, 10, O");
  EXPECT_EQ(p.points[1].interp, 'L');
  EXPECT_EQ(p.points[1].line_steps, 10);
  EXPECT_EQ(p.points[0].speed, 5);
  EXPECT_FALSE(p.points[0].accel_high);
  EXPECT_DOUBLE_EQ(p.points[2].dwell, 1.5);
  EXPECT_DOUBLE_EQ(p.points[3].grip, 0.0);  // closed on nothing
  // The tool point is where PD 2 put it (the controller frame is {S} in this cell).
  const RobotInstance& r = pickPlaceCell().robots.front();
  JointVector q(5);
  for (int j = 0; j < 5; ++j) q[j] = p.points[1].joints[static_cast<size_t>(j)];
  const Vec3 t = forwardKinematics(r.model, q, r.X_SB, r.X_WT).X_ST.translation();
  EXPECT_NEAR(t.x(), 100.0, 1e-6);
  EXPECT_NEAR(t.y(), 300.0, 1e-6);
  EXPECT_NEAR(t.z(), 150.0, 1e-6);
  // The dwell is robot time: the segment to the TI point lasts 1.5 s.
  const Path path = Path::build(r, p);
  EXPECT_DOUBLE_EQ(path.segments()[1].duration, 1.5);
}

TEST(MovemasterRun, AnRcLoopWithSfShiftsStepsThePosition) {
  const Program p = runText(kPositions +
                            "PD 4, 0.0, 0.0, 20.0, 0.0, 0.0\n"
                            "10 RC 3\n20 MO 1\n30 SF 1, 4\n40 NX\n50 ED\n60 MO 2\n");
  ASSERT_FALSE(p.stop);
  ASSERT_EQ(p.points.size(), 3u);  // ED stops before line 60
  const RobotInstance& r = pickPlaceCell().robots.front();
  for (size_t k = 0; k < 3; ++k) {
    JointVector q(5);
    for (int j = 0; j < 5; ++j) q[j] = p.points[k].joints[static_cast<size_t>(j)];
    EXPECT_NEAR(forwardKinematics(r.model, q, r.X_SB, r.X_WT).X_ST.translation().z(),
                150.0 + 20.0 * static_cast<double>(k), 1e-6);
  }
}

TEST(MovemasterRun, CountersRegisterAndJumps) {
  // Counter 1 counts 1..3; the register compares it; GS/RT call the move.
  const Program p = runText(kPositions +
                            "10 SC 1, 0\n20 IC 1\n30 GS 100\n40 CP 1\n50 SM 3, 20\n60 ED\n"
                            "100 MO 1\n110 MO 2\n120 RT\n");
  ASSERT_FALSE(p.stop);
  EXPECT_EQ(p.points.size(), 6u);
}

TEST(MovemasterRun, RsHasNoErrorToResetAndTheRunGoesOn) {
  const Program p = runText(kPositions + "MO 1\nRS\nMO 2\n");
  ASSERT_FALSE(p.stop);
  EXPECT_EQ(p.lines, (std::vector<int>{4, 6}));
}

TEST(MovemasterRun, InputsAreZeroSoTbTakesTheOffBranch) {
  const Program p = runText(kPositions + "10 TB -0, 40\n20 MO 1\n30 ED\n40 MO 2\n");
  ASSERT_FALSE(p.stop);
  ASSERT_EQ(p.points.size(), 1u);
  EXPECT_EQ(p.lines[0], 7);
}

struct Stopped {
  const char* name;
  std::string program;
  bool runaway;
  int line;
  std::string message;
};

const Stopped kStopped[] = {
    {"undefined_position", "MO 1\n10 MO 9\n", false, 5, "position 9 is not defined"},
    {"unreachable", "MO 1\nMO 3\n", false, 5,
     "position 3 (0.0, 0.0, 0.0, 0.0, 0.0) cannot be reached within the joint ranges"},
    {"nx_without_rc", "10 MO 1\n20 NX\n", false, 5, "NX without RC"},
    {"rt_without_gs", "10 MO 1\n20 RT\n", false, 5, "RT without GS"},
    {"missing_line", "10 MO 1\n20 GT 15\n", false, 5, "line 15 does not exist"},
    {"counter_overflow", "10 SC 5, 32767\n20 IC 5\n", false, 5,
     "counter 5 out of -32768..32767 (32768)"},
    {"gs_too_deep", "10 GS 10\n", false, 4, "GS nested deeper than 9 calls"},
    {"rc_too_deep", "10 RC 2\n20 GT 10\n", false, 4, "RC nested deeper than 9 loops"},
    {"relative_first", "DW 0, 0, 10\n", false, 4,
     "DW needs the arm's position, and no absolute move has set it yet"},
    {"line_out_of_range",
     "PD 5, -200.0, -150.0, 150.0, -90.0, 0.0\nPD 6, 200.0, 200.0, 150.0, -90.0, 0.0\nMO 1\nMO "
     "6\nMS 5, 5\n",
     false, 8,
     "point 3: the straight line from point 2 leaves the range of joint 3 (elbow) at 7.2 % of its "
     "length (range -110..0)"},
    {"ho_first", "HO\n", false, 4,
     "HO needs the arm's position, and no absolute move has set it yet"},
    {"mc_through_an_undefined_position", "MO 1\nPC 2\nMC 1, 2\n", false, 6,
     "position 2 is not defined"},
    {"ea_to_a_missing_line", "10 EA -0, 99\n20 MO 1\n", false, 4, "line 99 does not exist"},
    {"pallet_unassigned", "10 MO 1\n20 PT 1\n", false, 5, "pallet 1 is not assigned (PA 1, j, k)"},
    {"jump_into_itself", "10 MO 1\n20 GT 20\n", true, 5,
     "more than 100000 commands run: the loop of lines 5..5 (stored lines 20..20) does not end"},
    {"waits_forever", "10 MO 1\n20 ID\n30 EQ 1, 50\n40 GT 20\n50 ED\n", true, 5,
     "more than 100000 commands run: the loop of lines 5..7 (stored lines 20..40) does not end"},
};

class StoppedRun : public ::testing::TestWithParam<Stopped> {};

TEST_P(StoppedRun, StopsWhereTheControllerWouldWithItsLine) {
  const Program p = runText(kPositions + GetParam().program);
  ASSERT_TRUE(p.stop);
  EXPECT_EQ(p.stop->runaway, GetParam().runaway);
  EXPECT_EQ(p.stop->line, GetParam().line);
  EXPECT_EQ(p.stop->message, GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(Rows, StoppedRun, ::testing::ValuesIn(kStopped),
                         [](const auto& info) { return std::string(info.param.name); });

// Three positions for MC: 4 and 6 over the table, 5 between them and higher.
const std::string kThrough =
    "PD 4, 0.0, 300.0, 150.0, -90.0, 0.0\n"
    "PD 5, 50.0, 320.0, 180.0, -90.0, 0.0\n"
    "PD 6, 100.0, 300.0, 150.0, -90.0, 0.0\n";

Vec3 toolPoint(const Program& p, size_t k) {
  const RobotInstance& r = pickPlaceCell().robots.front();
  JointVector q(5);
  for (int j = 0; j < 5; ++j) q[j] = p.points[k].joints[static_cast<size_t>(j)];
  return forwardKinematics(r.model, q, r.X_SB, r.X_WT).X_ST.translation();
}

JointVector jointsOf(const Program& p, size_t k) {
  JointVector q(5);
  for (int j = 0; j < 5; ++j) q[j] = p.points[k].joints[static_cast<size_t>(j)];
  return q;
}

TEST(MovemasterRun, McPassesThroughThePositionsBetweenAsViaPoints) {
  const Program p = runText(kPositions + kThrough + "MO 1\nMC 4, 6\nMO 2\n");
  ASSERT_FALSE(p.stop);
  ASSERT_EQ(p.points.size(), 5u);
  std::vector<int> via, segment;
  for (const ProgramPoint& pt : p.points) via.push_back(pt.via), segment.push_back(pt.segment);
  // From position 1 through 4 and 5 without stopping to 6, then a move to 2.
  EXPECT_EQ(via, (std::vector<int>{0, 1, 2, 0, 0}));
  EXPECT_EQ(segment, (std::vector<int>{1, 1, 1, 2, 3}));
  EXPECT_EQ(p.lines, (std::vector<int>{7, 8, 8, 8, 9}));
  const double want[3][3] = {{0, 300, 150}, {50, 320, 180}, {100, 300, 150}};
  for (size_t k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(toolPoint(p, k + 1)[i], want[k][i], 1e-6);
  // The clock is the path's: the MC is one segment through its via points.
  Interpreter in(pickPlaceCell());
  for (const Statement& st : parseMovemaster(kPositions + kThrough + "MO 1\nMC 4, 6\nMO 2\n",
                                             "p.mvm")
                                 .direct)
    ASSERT_FALSE(in.execute(st));
  const Path path = Path::build(pickPlaceCell().robots.front(), p);
  ASSERT_EQ(path.segments().size(), 2u);
  EXPECT_EQ(path.segments()[0].via_points, (std::vector<int>{2, 3}));
  EXPECT_DOUBLE_EQ(in.robotTime(), path.cycleTime());
  // A finding in the segment after the MC names the MO that ends it.
  Report r;
  Finding f;
  f.kind = FindingKind::NearMiss;
  f.severity = Severity::Warn;
  f.segment = 2;
  r.findings.push_back(f);
  annotateReport(r, p);
  EXPECT_EQ(r.findings[0].line, 9);
  EXPECT_EQ(r.findings[0].command, "MO 2");
}

TEST(MovemasterRun, NtAndOgGoToTheModelsNestAndOriginAndHoSetsTheOrigin) {
  const RobotModel& m = pickPlaceCell().robots.front().model;
  ASSERT_EQ(m.nest.size(), 5);
  ASSERT_EQ(m.origin.size(), 5);
  const Program p = runText(kPositions + "NT\nOG\nMO 1\nHO\nMO 2\nOG\n");
  ASSERT_FALSE(p.stop);
  ASSERT_EQ(p.points.size(), 5u);
  EXPECT_EQ(jointsOf(p, 0), m.nest);
  EXPECT_EQ(jointsOf(p, 1), m.origin);
  EXPECT_EQ(jointsOf(p, 4), jointsOf(p, 2));  // HO at position 1: OG goes back there
  EXPECT_NE(jointsOf(p, 4), m.origin);
  EXPECT_EQ(p.lines, (std::vector<int>{4, 5, 6, 8, 9}));
}

TEST(MovemasterRun, NtAndOgStopTheControllerWhereTheModelGivesNoPosition) {
  Cell cell = pickPlaceCell();
  cell.robots.front().model.nest.resize(0);
  cell.robots.front().model.origin.resize(0);
  auto run = [&](const std::string& text) {
    return runProgram(parseMovemaster(kPositions + text, "p.mvm"), cell);
  };
  const Program nt = run("MO 1\nNT\n");
  ASSERT_TRUE(nt.stop);
  EXPECT_EQ(nt.stop->line, 5);
  EXPECT_EQ(nt.stop->message, "robot RVM1 has no nest (CONTROLLER POSITIONS nest in its .robot)");
  const Program og = run("MO 1\nOG\n");
  ASSERT_TRUE(og.stop);
  EXPECT_EQ(og.stop->message,
            "robot RVM1 has no origin (CONTROLLER POSITIONS origin in its .robot) and no HO has "
            "set one");
  const Program ho = run("MO 1\nHO\nMO 2\nOG\n");
  ASSERT_FALSE(ho.stop);
  EXPECT_EQ(jointsOf(ho, 2), jointsOf(ho, 0));
}

TEST(MovemasterRun, GfIsTheFlagPdStoresAndGpTheGripPressure) {
  Interpreter in(pickPlaceCell());
  for (const Statement& st :
       parseMovemaster(kPositions + "GF 1\nPD 4, 0, 300, 100, -90, 0\nGF 0\nPD 5, 0, 300, 90, "
                                    "-90, 0\nMO 1, C\nHE 6\nPL 7, 4\nGP 5, 3, 10\n",
                       "p.mvm")
           .direct)
    ASSERT_FALSE(in.execute(st));
  EXPECT_EQ(in.gripFlag(), 0);
  EXPECT_EQ(in.positionFlag(4), 1);
  EXPECT_EQ(in.positionFlag(5), 0);
  EXPECT_EQ(in.positionFlag(6), 1);  // HE stores the hand, closed
  EXPECT_EQ(in.positionFlag(7), 1);  // PL copies the flag with the position
  EXPECT_EQ(in.positionFlag(8), -1);
  EXPECT_EQ(in.gripPressure(), (std::array<int, 3>{5, 3, 10}));
}

TEST(MovemasterRun, DlDeletesStoredLinesForTheRunAndForTheInterpreter) {
  // The reader applies a program's DL: line 20 is gone before RN runs.
  const Program p = runText(kPositions + "10 MO 1\n20 MO 2\n30 MO 1\nDL 20, 30\n30 MO 2\nRN\n");
  ASSERT_FALSE(p.stop);
  EXPECT_EQ(p.lines, (std::vector<int>{4, 8}));
  Interpreter in(pickPlaceCell());
  for (const Statement& st : parseMovemaster("10 MO 1\n20 MO 2\n30 ED\n", "p.mvm").stored)
    in.store(st);
  ASSERT_FALSE(in.execute(parseMovemaster("DL 15, 25\n", "p.mvm").direct[0]));
  EXPECT_NE(in.storedLine(10), nullptr);
  EXPECT_EQ(in.storedLine(20), nullptr);
  EXPECT_NE(in.storedLine(30), nullptr);
}

TEST(MovemasterRun, EaJumpsBeforeTheNextCommandWhereItsBitIsAlreadyAsItWaits) {
  // Bit 0 is open and reads 0: EA -0 fires before line 20 runs.
  const Program p =
      runText(kPositions + "10 EA -0, 40\n20 MO 1\n30 ED\n40 MO 2\n50 ED\n");
  ASSERT_FALSE(p.stop);
  EXPECT_EQ(p.lines, (std::vector<int>{7}));
}

TEST(MovemasterRun, DaDisarmsTheInterrupt) {
  // Bit 0 comes on after DA has disarmed the interrupt that waits for it.
  InputSchedule io = parseInputs("0.1 0=1\n", "in.txt");
  RunSettings s;
  s.io = &io;
  const Program p = runText(
      kPositions + "10 MO 1\n20 EA +0, 60\n30 DA 0\n40 MO 2\n50 ED\n60 MO 1\n70 ED\n", s);
  ASSERT_FALSE(p.stop);
  EXPECT_EQ(p.lines, (std::vector<int>{4, 7}));
}

TEST(MovemasterRun, EaDuringAMoveStopsTheArmWhereThePathIsWhenTheBitComesOn) {
  // Bit 0 comes on 0.2 s into the move from position 1 to 2: the arm stops where the move's
  // path is then, and the run goes on at line 60.
  InputSchedule io = parseInputs("0 0=0\n0.2 0=1\n", "in.txt");
  RunSettings s;
  s.io = &io;
  const Program p = runText(
      kPositions + "10 MO 1\n20 EA +0, 60\n30 MO 2\n40 ED\n60 DW 0, 0, 20\n70 ED\n", s);
  ASSERT_FALSE(p.stop);
  EXPECT_EQ(p.lines, (std::vector<int>{4, 6, 8}));
  // The reference: the uncut move's path at 0.2 s, within one look at the bit (10 ms).
  const Program whole = runText(kPositions + "MO 1\nMO 2\n");
  const Path path = Path::build(pickPlaceCell().robots.front(), whole);
  ASSERT_GT(path.cycleTime(), 0.3);
  const JointVector cut = jointsOf(p, 1);
  double speed = 0;
  for (int j = 0; j < 5; ++j) speed = std::max(speed, std::abs(path.qd(0.2)[j]));
  EXPECT_LE((cut - path.q(0.2)).cwiseAbs().maxCoeff(), speed * 0.0101);
  EXPECT_GT((cut - jointsOf(whole, 1)).cwiseAbs().maxCoeff(), 1.0);  // short of position 2
  // DW moves 20 mm up from where the arm stopped.
  EXPECT_NEAR(toolPoint(p, 2).z() - toolPoint(p, 1).z(), 20.0, 1e-6);
}

TEST(MovemasterRun, RobotTimePastTheBoundIsARunaway) {
  RunSettings s;
  s.max_time = 10;
  const Program p = runText(kPositions + "10 MO 1\n20 MO 2\n30 GT 10\n", s);
  ASSERT_TRUE(p.stop);
  EXPECT_TRUE(p.stop->runaway);
  EXPECT_EQ(
      p.stop->message,
      "more than 10 s of robot time: the loop of lines 4..6 (stored lines 10..30) does not end");
  const Path path = Path::build(pickPlaceCell().robots.front(), p);
  EXPECT_GT(path.cycleTime(), 10.0);
  // One move past the bound, not more.
  EXPECT_LT(path.cycleTime() - path.segments().back().duration, 10.0);
}

TEST(MovemasterRun, ReportFindingsNameTheirLineAndTheStopIsAFinding) {
  Program p = runText(kPositions + "MO 1\nMO 2\n10 MO 7\n");
  ASSERT_TRUE(p.stop);
  Report r;
  r.program = "p.mvm";
  r.cycle_time = 2.0;
  Finding f;
  f.kind = FindingKind::NearMiss;
  f.severity = Severity::Warn;
  f.segment = 1;  // from point 1 to 2: the move of line 5
  f.message = "close";
  r.findings.push_back(f);
  annotateReport(r, p);
  ASSERT_EQ(r.findings.size(), 2u);
  EXPECT_EQ(r.findings[0].line, 5);
  EXPECT_EQ(r.findings[0].command, "MO 2");
  EXPECT_EQ(r.findings[1].kind, FindingKind::ControllerError);
  EXPECT_EQ(r.findings[1].line, 6);
  EXPECT_EQ(r.findings[1].message, "the controller stops: position 7 is not defined");
  EXPECT_EQ(r.verdict(), "fail");
  const std::string text = reportText(r);
  EXPECT_NE(text.find("FAIL controller_error: p.mvm:6: MO 7: the controller stops: position 7 is "
                      "not defined\n"),
            std::string::npos)
      << text;
  const std::string json = reportJson(r);
  EXPECT_NE(json.find("\"line\": 6"), std::string::npos);
  EXPECT_NE(json.find("\"command\": \"MO 7\""), std::string::npos);
}

// The largest distance (mm) between the tool points and the largest angle (deg) between the
// tool frames of two programs' points.
std::pair<double, double> frameDifference(const Program& a, const Program& b) {
  const RobotInstance& r = pickPlaceCell().robots.front();
  double dp = 0, da = 0;
  for (size_t k = 0; k < a.points.size(); ++k) {
    JointVector qa(5), qb(5);
    for (int j = 0; j < 5; ++j) {
      qa[j] = a.points[k].joints[static_cast<size_t>(j)];
      qb[j] = b.points[k].joints[static_cast<size_t>(j)];
    }
    const Pose Xa = forwardKinematics(r.model, qa, r.X_SB, r.X_WT).X_ST;
    const Pose Xb = forwardKinematics(r.model, qb, r.X_SB, r.X_WT).X_ST;
    dp = std::max(dp, (Xa.translation() - Xb.translation()).norm());
    const Eigen::AngleAxisd d(Xa.linear().transpose() * Xb.linear());
    da = std::max(da, std::abs(d.angle()) * 180.0 / M_PI);
  }
  return {dp, da};
}

// The controller's clock times a move with timeSegment, the path with Path::build: on every
// segment of every bundled scene's program (a `.pts` as read, a Movemaster program as run) the
// two give the same timing.
TEST(MovemasterRun, TheClockAndThePathTimeEverySegmentOfEveryBundledSceneAlike) {
  namespace fs = std::filesystem;
  int scenes = 0, segments = 0;
  for (const auto& e : fs::recursive_directory_iterator(std::string(OLP_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".olp") continue;
    fs::path program;
    for (const auto& f : fs::directory_iterator(e.path().parent_path()))
      if (f.path().extension() == ".pts" || hasMovemasterExtension(f.path())) program = f.path();
    if (program.empty()) continue;
    const Cell cell = loadCell(e.path().string(), [](const std::string& m, const std::string& d) {
      return robots::loadModel(m, {fs::path(d)});
    });
    const Program p = program.extension() == ".pts" ? loadProgram(program.string())
                                                    : loadAndRun(program.string(), cell);
    const RobotInstance& r = cell.robots.front();
    const Path path = Path::build(r, p);
    ++scenes;
    for (const PathSegment& s : path.segments()) {
      const PathSegment t = timeSegment(r.model, r.X_WT, p, static_cast<size_t>(s.from_point - 1),
                                        static_cast<size_t>(s.to_point - 1));
      const std::string where = fmt::format("{} segment {}", program.string(), s.index);
      EXPECT_EQ(t.duration, s.duration) << where;
      EXPECT_EQ(t.motion_time, s.motion_time) << where;
      EXPECT_EQ(t.piece_time, s.piece_time) << where;
      EXPECT_EQ(t.grip_time, s.grip_time) << where;
      EXPECT_EQ(t.limiting_joint, s.limiting_joint) << where;
      EXPECT_EQ(t.limited_by, s.limited_by) << where;
      EXPECT_EQ(t.line_steps, s.line_steps) << where;
      EXPECT_EQ(t.via_points, s.via_points) << where;
      EXPECT_EQ(t.pieces.size(), s.pieces.size()) << where;
      ++segments;
    }
  }
  EXPECT_GE(scenes, 31);
  EXPECT_GT(segments, 500);
}

class RoundTrip : public ::testing::TestWithParam<const char*> {};

// The exported device code, read back and run, is the `.pts` path within the PD values'
// rounding, holds the same objects at the same points, and vets to the same findings.
TEST_P(RoundTrip, ThePickPlaceSceneReadBackIsItsPath) {
  const Cell& cell = pickPlaceCell();
  const Program pts = loadProgram(kPickPlaceDir + "pick-place.pts");
  const std::string code = robots::exportProgram(cell.robots.front(), pts, GetParam());
  const Program back = runProgram(parseMovemaster(code, "pick-place.out"), cell);
  ASSERT_FALSE(back.stop) << back.stop->message;
  ASSERT_EQ(back.points.size(), pts.points.size());
  const auto [dp, da] = frameDifference(pts, back);
  EXPECT_LE(dp, 0.1);
  EXPECT_LE(da, 0.1);
  for (size_t k = 0; k < pts.points.size(); ++k) {
    // The hand closes on the block as the rounded position turns it: a few hundredths of a
    // millimetre wider than the `.pts` opening.
    EXPECT_NEAR(back.points[k].grip, pts.points[k].grip, 0.05) << "point " << k + 1;
    EXPECT_EQ(back.held[k], pts.held[k]) << "point " << k + 1;
    EXPECT_EQ(back.points[k].speed, pts.points[k].speed);
    EXPECT_EQ(back.points[k].accel_high, pts.points[k].accel_high);
  }
  vet::VetSettings s;
  s.checks = cell.checks;
  const Report a = vet::vetProgram(cell, pts, s, "pick-place.olp", "pick-place.pts");
  const Report b = vet::vetProgram(cell, back, s, "pick-place.olp", "pick-place.out");
  EXPECT_EQ(a.verdict(), b.verdict());
  ASSERT_EQ(a.findings.size(), b.findings.size());
  for (size_t i = 0; i < a.findings.size(); ++i) EXPECT_EQ(a.findings[i].kind, b.findings[i].kind);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].point, b.grasps[i].point);
    EXPECT_EQ(a.grasps[i].object, b.grasps[i].object);
    EXPECT_EQ(a.grasps[i].ok, b.grasps[i].ok);
  }
  EXPECT_NEAR(a.cycle_time, b.cycle_time, 0.05 * a.cycle_time);
}

// The first way findings `b` are not findings `a` (kind, bodies, segment, point, the times of
// each within dt s), or "" when they are the same findings.
std::string findingsDiffer(const Report& a, const Report& b, double dt) {
  if (a.findings.size() != b.findings.size())
    return fmt::format("{} findings against {}", b.findings.size(), a.findings.size());
  for (size_t i = 0; i < a.findings.size(); ++i) {
    const Finding &f = a.findings[i], &g = b.findings[i];
    const std::string what = fmt::format("finding {} ({} {})", i + 1, name(f.kind),
                                         fmt::join(f.bodies, " / "));
    if (f.kind != g.kind || f.bodies != g.bodies)
      return fmt::format("{} is {} {}", what, name(g.kind), fmt::join(g.bodies, " / "));
    if (f.segment != g.segment || f.point != g.point)
      return fmt::format("{} at segment {} point {}, not {} {}", what, g.segment, g.point,
                         f.segment, f.point);
    for (const auto& [x, y] : {std::pair{f.t_start, g.t_start}, {f.t_end, g.t_end},
                               {f.t_worst, g.t_worst}})
      if (std::abs(x - y) > dt) return fmt::format("{} at {} s, not {} s", what, y, x);
  }
  return "";
}

// Every bundled scene's `.pts`, exported as device code (via points as MC) and read back,
// is its path within the PD values' rounding (tool frames within 0.1 mm and 0.1 deg) and holds
// what the `.pts` holds at every point, except where the device code cannot say what the `.pts`
// says (docs/movemaster.md, "Round trip"): those scenes and what their code does instead.
TEST(MovemasterRoundTrip, EveryBundledSceneReadsBackAsItsPathOrAsItsDocumentedDifference) {
  namespace fs = std::filesystem;
  // The `.pts` closes the hand narrower than the part (grip), claims a part the closing hand
  // does not reach (held), or has a point the controller resolves otherwise and stops at.
  const std::map<std::string, std::string> differs = {
      {"faults/crush", "grip"},
      {"faults/missed-grasp", "held"},
      {"faults/pd-ambiguous",
       "position 2 (77.5, -134.3, 799.5, 150.0, 0.0) cannot be reached: the wrist is out of reach "
       "of the arm"},
      {"faults/self-collision",
       "position 2 (0.0, 78.0, 249.1, -160.0, 0.0) cannot be reached within the joint ranges"},
  };
  // The scenes whose code vets otherwise (docs/movemaster.md, "Round trip"): crush and
  // missed-grasp's one finding is the `.pts`'s claimed grasp, which the code does not make;
  // via-overshoot's elbow grazes its limit, so that the rounding moves the times it passes it.
  const std::map<std::string, std::string> findings_differ = {
      {"faults/crush", "grasp_crush"},
      {"faults/missed-grasp", "missed_grasp"},
      {"faults/via-overshoot", "times"},
  };
  // s: how far the rounding to 0.1 may move a finding's times. The largest of the other
  // scenes is near-miss's 6.8 ms: its window ends where the clearance, changing slowly, crosses
  // the near-miss distance (via-overshoot's is 46 ms).
  constexpr double kRoundingTime = 0.01;
  int scenes = 0;
  for (const auto& e : fs::recursive_directory_iterator(std::string(OLP_SOURCE_DIR) + "/scenes")) {
    if (e.path().extension() != ".pts") continue;
    const std::string dir = e.path().parent_path().string();
    const std::string name = fs::relative(e.path().parent_path(),
                                          std::string(OLP_SOURCE_DIR) + "/scenes").generic_string();
    fs::path olp;
    for (const auto& f : fs::directory_iterator(dir))
      if (f.path().extension() == ".olp") olp = f.path();
    const Cell cell = loadCell(olp.string(), [](const std::string& m, const std::string& d) {
      return robots::loadModel(m, {fs::path(d)});
    });
    const Program pts = loadProgram(e.path().string());
    const std::string code = robots::exportProgram(cell.robots.front(), pts, "movemaster");
    const Program back = runProgram(parseMovemaster(code, name + ".mvm"), cell);
    ++scenes;
    const auto it = differs.find(name);
    const std::string kind = it == differs.end() ? "" : it->second;
    if (kind.starts_with("position")) {
      EXPECT_TRUE(back.stop) << name;
      if (back.stop) {
        EXPECT_EQ(back.stop->message, it->second) << name;
      }
      continue;
    }
    EXPECT_FALSE(back.stop) << name << ": " << (back.stop ? back.stop->message : "");
    if (back.stop) continue;
    ASSERT_EQ(back.points.size(), pts.points.size()) << name;
    const RobotInstance& r = cell.robots.front();
    double dp = 0, da = 0;
    bool held_same = true;
    double grip = 0;
    for (size_t k = 0; k < pts.points.size(); ++k) {
      JointVector qa(5), qb(5);
      for (int j = 0; j < 5; ++j) {
        qa[j] = pts.points[k].joints[static_cast<size_t>(j)];
        qb[j] = back.points[k].joints[static_cast<size_t>(j)];
      }
      const Pose Xa = forwardKinematics(r.model, qa, r.X_SB, r.X_WT).X_ST;
      const Pose Xb = forwardKinematics(r.model, qb, r.X_SB, r.X_WT).X_ST;
      dp = std::max(dp, (Xa.translation() - Xb.translation()).norm());
      const Eigen::AngleAxisd d(Xa.linear().transpose() * Xb.linear());
      da = std::max(da, std::abs(d.angle()) * 180.0 / M_PI);
      const std::vector<bool> none(cell.objects.size(), false);
      const std::vector<bool>& ha = pts.held.empty() ? none : pts.held[k];
      held_same = held_same && ha == back.held[k];
      grip = std::max(grip, std::abs(back.points[k].grip - pts.points[k].grip));
      EXPECT_EQ(back.points[k].via, pts.points[k].via) << name << " point " << k + 1;
    }
    EXPECT_LE(dp, 0.1) << name;
    EXPECT_LE(da, 0.1) << name;
    EXPECT_EQ(held_same, kind != "held") << name;
    // The hand closes on the part's own width, not on a crush's narrower opening.
    if (kind == "grip") {
      EXPECT_GT(grip, 1.0) << name;
    }
    // Vetted without physics (the settling of released parts is not what the rounding moves),
    // the code read back has the `.pts`'s findings, at times within kRoundingTime.
    vet::VetSettings v;
    v.checks = cell.checks;
    v.checks.physics = false;
    const Report ra = vet::vetProgram(cell, pts, v, name + ".olp", name + ".pts");
    const Report rb = vet::vetProgram(cell, back, v, name + ".olp", name + ".mvm");
    const auto f = findings_differ.find(name);
    const std::string differs_in = f == findings_differ.end() ? "" : f->second;
    if (differs_in == "times") {
      // Kinds, bodies, segments and points alike; the times within the path's own second.
      EXPECT_EQ(findingsDiffer(ra, rb, 1.0), "") << name;
      EXPECT_NE(findingsDiffer(ra, rb, kRoundingTime), "") << name;
    } else if (!differs_in.empty()) {
      ASSERT_EQ(ra.findings.size(), 1u) << name;
      EXPECT_EQ(olp::name(ra.findings[0].kind), differs_in) << name;
      EXPECT_EQ(rb.findings.size(), 0u) << name;
    } else {
      EXPECT_EQ(findingsDiffer(ra, rb, kRoundingTime), "") << name;
    }
  }
  EXPECT_GE(scenes, 26);
}

INSTANTIATE_TEST_SUITE_P(Dialects, RoundTrip, ::testing::Values("movemaster", "rvm1-basic"),
                         [](const auto& info) {
                           return std::string(info.param) == "movemaster" ? "movemaster"
                                                                          : "rvm1_basic";
                         });

}  // namespace
}  // namespace olp::movemaster

namespace olp::movemaster {
namespace {

// The pallet scene's program puts each plate where scenes/pallet/generate.py's places are
// (its reference: pitch 64 mm about the pallet's centre (0, 308), row by row along X), in that
// order, and picks each from one plate lower in the magazine: PT's numbering and the GS/RT pick.
TEST(MovemasterRun, ThePalletSceneFillsThePlacesOfTheGeneratedTaskInItsOrder) {
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/movemaster/pallet/";
  const Cell cell = loadCell(dir + "pallet.olp", [](const std::string& m, const std::string& d) {
    return robots::loadModel(m, {std::filesystem::path(d)});
  });
  const Program p = loadAndRun(dir + "pallet.mvm", cell);
  ASSERT_FALSE(p.stop);
  ASSERT_EQ(p.points.size(), 98u);
  const RobotInstance& r = cell.robots.front();
  auto tool = [&](size_t k) {
    JointVector q(5);
    for (int j = 0; j < 5; ++j) q[j] = p.points[k].joints[static_cast<size_t>(j)];
    return Vec3(forwardKinematics(r.model, q, r.X_SB, r.X_WT).X_ST.translation());
  };
  for (int j = 0; j < 12; ++j) {
    const size_t pick = static_cast<size_t>(8 * j + 2), place = static_cast<size_t>(8 * j + 6);
    EXPECT_EQ(p.commands[pick], "MO 2, O");
    EXPECT_EQ(p.commands[place], "MO 10, C");
    const Vec3 want_place((j % 4 - 1.5) * 64.0, 308.0 + (j / 4 - 1) * 64.0, 15.5);
    EXPECT_LT((tool(place) - want_place).norm(), 1e-6) << "plate " << j + 1;
    const Vec3 want_pick(-200.0, 250.0, 125.5 - 10.0 * j);
    EXPECT_LT((tool(pick) - want_pick).norm(), 1e-6) << "plate " << j + 1;
  }
}

}  // namespace
}  // namespace olp::movemaster

namespace olp::movemaster {
namespace {

SegmentSummary segment(int k, std::optional<double> clearance) {
  SegmentSummary s;
  s.index = k, s.from_point = k, s.to_point = k + 1;
  s.min_clearance = clearance;
  s.closest = {"rvm1.hand", "block"};
  return s;
}

TEST(MovemasterRoundTrip, RoundingCloserThanTheToleranceIsNamedBySegment) {
  Report a, b;
  a.segments = {segment(1, 5.0), segment(2, 5.0), segment(3, std::nullopt), segment(4, 8.0)};
  b.segments = {segment(1, 4.95), segment(2, 4.85), segment(3, 30.0), segment(4, 9.0)};
  EXPECT_EQ(roundingCloser(a, b, 0.1),
            (std::vector<std::string>{
                "segment 2 (points 2 -> 3): rvm1.hand / block, 5.00 mm -> 4.85 mm",
                "segment 3 (points 3 -> 4): rvm1.hand / block, nothing within reach -> 30.00 mm"}));
  // Runs of different segments (vias exported as stops): the closest approach of each.
  b.segments.push_back(segment(5, 4.0));
  EXPECT_EQ(roundingCloser(a, b, 0.1),
            (std::vector<std::string>{"segment 5 (points 5 -> 6): rvm1.hand / block, 5.00 mm (the "
                                      "closest before) -> 4.00 mm"}));
  b.segments.back().min_clearance = 4.95;
  b.segments[1].min_clearance = 4.95;
  EXPECT_TRUE(roundingCloser(a, b, 0.1).empty());
}

}  // namespace
}  // namespace olp::movemaster
