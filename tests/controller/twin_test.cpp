// The controller twin (docs/send.md, "The controller twin"): lines in, the controller's answers
// out, its error state until RS, the faults it plays for testing senders, and the interpreter
// taking commands one at a time against the whole program's run.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/controller/twin.hpp"
#include "engine/core/text.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/movemaster/run.hpp"
#include "robots/robots.hpp"

namespace olp::controller {
namespace {

const std::string kScenes = std::string(OLP_SOURCE_DIR) + "/scenes/";

Cell cellAt(const std::string& path) {
  return loadCell(path, [](const std::string& model, const std::string& d) {
    return robots::loadModel(model, {std::filesystem::path(d)});
  });
}

const Cell& pickPlaceCell() {
  static const Cell c = cellAt(kScenes + "pick-place/pick-place.olp");
  return c;
}

// The answers to a list of lines, one string per answer.
std::vector<std::string> answers(Twin& t, const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  for (const std::string& l : lines)
    for (std::string& a : t.receive(l).answers) out.push_back(std::move(a));
  return out;
}

TEST(Twin, AnswersTheQueriesInTheControllersFormats) {
  Twin t(pickPlaceCell());
  EXPECT_EQ(answers(t, {"PD 1, 0, 300, 150, -90, 0", "PD 2, -120.25, 310, 80.04, -90, 15",
                        "SP 5", "MO 1, O", "WH", "PR 2", "PR 9", "SC 7, -12", "CR 7", "CP 7",
                        "DR", "10 MO 2", "LR 10", "LR 20", "ER"}),
            (std::vector<std::string>{"+0.0,+300.0,+150.0,-90.0,+0.0",
                                      "-120.3,+310.0,+80.0,-90.0,+15.0",
                                      "+0.0,+0.0,+0.0,+0.0,+0.0", "-12", "-12", "10 MO 2", "",
                                      "0"}));
}

TEST(Twin, WhereIsThePositionMovedToAsPdGaveIt) {
  // After a move the twin is at the PD values it moved to, the hand's closing in place too.
  Twin t(pickPlaceCell());
  const std::vector<std::string> lines = {"PD 4, -160.0, 220.0, 60.0, -90.0, 0.0",
                                          "PD 5, -160.0, 220.0, 15.0, -90.0, 0.0", "MO 4, O",
                                          "WH", "MS 5, 3, O", "WH", "GC", "WH"};
  EXPECT_EQ(answers(t, lines),
            (std::vector<std::string>{"-160.0,+220.0,+60.0,-90.0,+0.0",
                                      "-160.0,+220.0,+15.0,-90.0,+0.0",
                                      "-160.0,+220.0,+15.0,-90.0,+0.0"}));
  EXPECT_TRUE(t.interpreter().handClosed());
}

TEST(Twin, AnErrorHoldsUntilRs) {
  Twin t(pickPlaceCell());
  // An undefined position: error mode II; commands are ignored until RS; queries answer.
  LineResult r = t.receive("MO 7");
  EXPECT_EQ(r.note, "error mode II: position 7 is not defined");
  EXPECT_EQ(answers(t, {"ER", "PD 7, 0, 300, 150, -90, 0", "ER", "PR 7"}),
            (std::vector<std::string>{"2", "2", "+0.0,+0.0,+0.0,+0.0,+0.0"}));
  EXPECT_EQ(t.receive("MO 7").note, "ignored: error mode II until RS");
  EXPECT_EQ(t.receive("rs").note, "RS: error reset");
  EXPECT_EQ(answers(t, {"ER", "PD 7, 0, 300, 150, -90, 0", "MO 7", "ER", "WH"}),
            (std::vector<std::string>{"0", "0", "+0.0,+300.0,+150.0,-90.0,+0.0"}));
  // A line the controller cannot read: error mode I, with the reader's reason.
  EXPECT_EQ(t.receive("MO 700").note,
            "error mode I: MO operand a: expected a whole number in 1..629, got '700'");
  EXPECT_EQ(answers(t, {"ER"}), std::vector<std::string>{"1"});
  t.receive("RS");
  EXPECT_EQ(t.receive("XY 1").note,
            "error mode I: expected a Movemaster command (two letters: MO, MS, PD, ...), got 'XY'");
  t.receive("RS");
  EXPECT_EQ(t.receive("GT 10").note,
            "error mode I: GT is for a stored program: expected it in a numbered line (10 GT ...)");
  t.receive("RS");
  EXPECT_EQ(t.receive(std::string("M\x8fO 1")).note,
            "error mode I: noise on the line (bytes that are not text)");
  t.receive("RS");
  EXPECT_EQ(t.receive("' a comment").note, "error mode I: expected one Movemaster command");
  t.receive("RS");
  EXPECT_EQ(t.receive("RN").note, "error mode II: RN: no program is stored");
  t.receive("RS");
  // A move the arm cannot make.
  t.receive("PD 8, 0, 900, 150, -90, 0");
  EXPECT_EQ(t.receive("MO 8").note.substr(0, 41), "error mode II: position 8 (0.0, 900.0, 15");
  EXPECT_EQ(t.errorMode(), ErrorMode::II);
}

TEST(Twin, PlaysItsFaults) {
  TwinFaults f;
  f.fail_at = 3;
  f.drop_answer = 2;
  f.garble_answer = 4;
  Twin t(pickPlaceCell(), f);
  LineResult r = t.receive("PD 1, 0, 300, 150, -90, 0");  // command 1
  EXPECT_TRUE(r.ran);
  EXPECT_EQ(t.receive("ER").answers, std::vector<std::string>{"0"});  // answer 1
  r = t.receive("ER");                                                  // answer 2: dropped
  EXPECT_TRUE(r.answers.empty());
  EXPECT_EQ(r.note, "answer 2 dropped (--drop-answer)");
  EXPECT_TRUE(t.receive("SP 5").ran);  // command 2
  r = t.receive("MO 1");               // command 3 fails
  EXPECT_FALSE(r.ran);
  EXPECT_EQ(r.note, "error mode II: command 3 fails (--fail-at)");
  EXPECT_EQ(t.receive("ER").answers, std::vector<std::string>{"2"});  // answer 3
  r = t.receive("ER");                                                  // answer 4: noise
  ASSERT_EQ(r.answers.size(), 1u);
  EXPECT_EQ(r.answers[0], "\x7f#\x15~?\x01");
  // Queries and RS are not counted as commands.
  EXPECT_EQ(t.commandsRun(), 3);
}

TEST(Twin, OneCommandAtATimeRunsAsTheWholeProgram) {
  // The stacking program line by line, as `olp send` sends it, against runProgram's run of the
  // whole file: the same trace, point for point, and the same end.
  const Cell cell = cellAt(kScenes + "movemaster/stack/stack.olp");
  const std::string path = kScenes + "movemaster/stack/stack.mvm";
  const movemaster::MovemasterProgram mm = movemaster::loadMovemaster(path);
  const Program whole = movemaster::runProgram(mm, cell);
  Twin t(cell);
  for (const movemaster::Statement& s : mm.direct)
    if (s.spec->name != "RN") {
      ASSERT_TRUE(t.receive(s.text).ran) << s.text;
    }
  for (const movemaster::Statement& s : mm.stored)
    ASSERT_TRUE(t.receive(std::to_string(s.number) + " " + s.text).ran);
  const LineResult rn = t.receive("RN");
  ASSERT_TRUE(rn.ran) << rn.note;
  EXPECT_TRUE(rn.moved);
  const Program& p = t.interpreter().trace();
  ASSERT_EQ(p.points.size(), whole.points.size());
  for (size_t k = 0; k < p.points.size(); ++k)
    for (size_t j = 0; j < 5; ++j)
      EXPECT_NEAR(p.points[k].joints[j], whole.points[k].joints[j], 1e-9) << k;
  EXPECT_NEAR(rn.robot_time, t.interpreter().robotTime(), 1e-12);
  EXPECT_GT(rn.robot_time, 10.0);
  EXPECT_EQ(answers(t, {"WH"}), std::vector<std::string>{"+0.0,+300.0,+150.0,-90.0,+0.0"});
}

TEST(Twin, APalletLoopLineByLineEndsAtThePalletsLastCorner) {
  // A 3 x 2 pallet walked by two counters (PA, PT, SM loops), stored line by line and run with
  // RN: the same trace as the whole program's run (six grid points), the last one the corner
  // opposite the first, the counters past the grid.
  const std::string text =
      "PD 11, -100, 250, 50, -90, 0\nPD 12, 100, 250, 50, -90, 0\n"
      "PD 13, -100, 350, 50, -90, 0\nPD 14, 100, 350, 50, -90, 0\n"
      "10 PA 1, 3, 2\n20 SC 12, 1\n30 SC 11, 1\n40 PT 1\n50 MO 10, O\n60 IC 11\n70 CP 11\n"
      "80 SM 4, 40\n90 IC 12\n100 CP 12\n110 SM 3, 30\n120 ED\nRN\n";
  const movemaster::MovemasterProgram mm = movemaster::parseMovemaster(text, "pallet.mvm");
  const Program whole = movemaster::runProgram(mm, pickPlaceCell());
  ASSERT_FALSE(whole.stop);
  Twin t(pickPlaceCell());
  for (const movemaster::Statement& s : mm.direct)
    if (s.spec->name != "RN") t.receive(s.text);
  for (const movemaster::Statement& s : mm.stored)
    t.receive(std::to_string(s.number) + " " + s.text);
  ASSERT_TRUE(t.receive("RN").ran);
  const Program& p = t.interpreter().trace();
  ASSERT_EQ(p.points.size(), 6u);
  ASSERT_EQ(whole.points.size(), 6u);
  for (size_t k = 0; k < 6; ++k)
    for (size_t j = 0; j < 5; ++j) EXPECT_NEAR(p.points[k].joints[j], whole.points[k].joints[j], 1e-9);
  EXPECT_EQ(answers(t, {"WH", "PR 10", "CR 11", "CR 12"}),
            (std::vector<std::string>{"+100.0,+350.0,+50.0,-90.0,+0.0",
                                      "+100.0,+350.0,+50.0,-90.0,+0.0", "4", "3"}));
}

TEST(Twin, LastLineReplacesAndNwClears) {
  Twin t(pickPlaceCell());
  answers(t, {"10 MO 1", "10 MO 2", "20 ED"});
  EXPECT_EQ(answers(t, {"LR 10"}), std::vector<std::string>{"10 MO 2"});
  t.receive("NW");
  EXPECT_EQ(answers(t, {"LR 10"}), std::vector<std::string>{""});
}

TEST(Twin, TakesTheNineCommandsAsTheRunDoes) {
  // MC HO OG NT GF GP DL EA DA on the line, with no error; where they leave the arm.
  Twin t(pickPlaceCell());
  EXPECT_EQ(answers(t, {"PD 1, 0, 300, 150, -90, 0", "PD 2, 100, 300, 150, -90, 0",
                        "PD 3, 50, 320, 180, -90, 0", "MO 1", "HO", "MC 2, 3", "WH", "OG", "WH",
                        "GF 1", "PD 4, 0, 300, 100, -90, 0", "GP 5, 3, 10", "10 EA -0, 20",
                        "20 MO 2", "DA 0", "DL 20", "LR 20", "LR 10", "NT", "ER"}),
            (std::vector<std::string>{"+50.0,+320.0,+180.0,-90.0,+0.0",
                                      "+0.0,+300.0,+150.0,-90.0,+0.0", "", "10 EA -0, 20",
                                      "0"}));
  const movemaster::Interpreter& in = t.interpreter();
  EXPECT_EQ(in.positionFlag(4), 1);
  EXPECT_EQ(in.gripPressure(), (std::array<int, 3>{5, 3, 10}));
  const Program& trace = in.trace();
  JointVector q(5);
  for (int j = 0; j < 5; ++j) q[j] = trace.points.back().joints[static_cast<size_t>(j)];
  EXPECT_EQ(q, pickPlaceCell().robots.front().model.nest);
  EXPECT_EQ(trace.points[1].via, 1);  // MC 2, 3: position 2 passed through
}

TEST(TwinFormat, PositionsWithSignAndOneDecimal) {
  EXPECT_EQ(formatPosition({-0.04, 0.05, 1234.56, -90, 359.96}),
            "+0.0,+0.1,+1234.6,-90.0,+360.0");
}

}  // namespace
}  // namespace olp::controller
