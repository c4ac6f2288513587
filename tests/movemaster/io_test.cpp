// The controller's input and output ports in a run (docs/movemaster.md, "Inputs and outputs"):
// the inputs file, the source a run reads its input bits from on the program clock and tells
// its output bits to.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/movemaster/io.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/path.hpp"
#include "robots/robots.hpp"

namespace olp::movemaster::iotest {
namespace {

const Cell& cell() {
  static const Cell c = loadCell(std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/pick-place.olp",
                                 [](const std::string& model, const std::string& d) {
                                   return robots::loadModel(model, {std::filesystem::path(d)});
                                 });
  return c;
}

const std::string kPositions =
    "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\n"
    "PD 2, 100.0, 300.0, 150.0, -90.0, 0.0\n";

Program run(const std::string& text, IoSource* io) {
  RunSettings s;
  s.io = io;
  return runProgram(parseMovemaster(kPositions + text, "p.mvm"), cell(), s);
}

TEST(MovemasterInputs, TheFileGivesBitsFromEachChangeOn) {
  const InputSchedule in =
      parseInputs("; time  bits\n0 0=1 3=0\n\n2.5 3=1 ; the part arrives\n4 0=0\n", "in.txt");
  ASSERT_EQ(in.changes().size(), 3u);
  EXPECT_EQ(in.changes()[1].line, 4);
  EXPECT_EQ(in.at(0).known, 0b1001u);
  EXPECT_EQ(in.at(0).value, 0b0001u);
  EXPECT_EQ(in.at(2.49).value, 0b0001u);
  EXPECT_EQ(in.at(2.5).value, 0b1001u);
  EXPECT_EQ(in.at(100).value, 0b1000u);
  // A bit named only later is known (0) before its first change.
  const InputSchedule late = parseInputs("3 5=1\n", "in.txt");
  EXPECT_EQ(late.at(1).known, 0b100000u);
  EXPECT_EQ(late.at(1).value, 0u);
  EXPECT_EQ(late.at(3).value, 0b100000u);
}

struct BadInputs {
  const char* name;
  std::string text;
  std::string message;
};

const BadInputs kBadInputs[] = {
    {"time_not_a_number", "soon 1=1\n",
     "in.txt:1: expected a time in s within 0..1e6 first, got 'soon'"},
    {"negative_time", "-1 1=1\n", "in.txt:1: expected a time in s within 0..1e6 first, got '-1'"},
    {"huge_time", "1e300 1=1\n",
     "in.txt:1: expected a time in s within 0..1e6 first, got '1e300'"},
    {"not_finite", "nan 1=1\n", "in.txt:1: expected a time in s within 0..1e6 first, got 'nan'"},
    {"out_of_order", "2 1=1\n1 1=0\n",
     "in.txt:2: expected times in order: 1 s comes after 2 s (line 1)"},
    {"no_bits", "1\n",
     "in.txt:1: expected the bits after the time: BIT=0 or BIT=1, e.g. '1.5 0=1 3=0'"},
    {"bit_out_of_range", "0 8=1\n", "in.txt:1: expected BIT=0 or BIT=1 with BIT in 0..7, got '8=1'"},
    {"value_not_a_bit", "0 1=2\n", "in.txt:1: expected BIT=0 or BIT=1 with BIT in 0..7, got '1=2'"},
    {"no_equals", "0 +1\n", "in.txt:1: expected BIT=0 or BIT=1 with BIT in 0..7, got '+1'"},
    {"bit_twice", "0 1=1 1=0\n", "in.txt:1: expected each bit once a line, got bit 1 again"},
    {"nul", std::string("0 1=1\n0 2", 9) + std::string(1, '\0') + "=1\n",
     "in.txt:2: expected text, got a NUL byte at column 4"},
    {"long_line", "0" + std::string(1000, ' ') + "1=1\n",
     "in.txt:1: expected a line of at most 1000 characters, got 1004"},
};

class BadInputsFile : public ::testing::TestWithParam<BadInputs> {};

TEST_P(BadInputsFile, IsAnInputErrorAtItsLine) {
  try {
    parseInputs(GetParam().text, "in.txt");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), GetParam().message);
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, BadInputsFile, ::testing::ValuesIn(kBadInputs),
                         [](const auto& info) { return std::string(info.param.name); });

// A source that records what the run asks and tells it, and gives bit 0 on from t_on.
struct Recorder final : IoSource {
  double t_on = 0;
  int starts = 0;
  std::vector<double> reads;
  std::vector<std::pair<double, PortBits>> writes;
  std::vector<PortBits> changes;
  std::vector<size_t> points_at_write;
  void start() override { ++starts, reads.clear(), writes.clear(), changes.clear(); }
  InputPort inputs(double t, const Program&) override {
    reads.push_back(t);
    return {t >= t_on ? 1u : 0u, 1u};
  }
  void outputs(double t, PortBits bits, PortBits changed, const Program& trace) override {
    writes.emplace_back(t, bits);
    changes.push_back(changed);
    points_at_write.push_back(trace.points.size());
  }
};

TEST(MovemasterIo, ARunReadsItsSourceOnTheProgramClockAndTellsItTheOutputs) {
  // Wait for bit 0 between moves, then set outputs by bit and by port.
  Recorder io;
  io.t_on = 2.0;
  const Program p = run("10 MO 1\n20 OB +1\n30 TI 10\n40 TB -0, 30\n50 MO 2\n60 OD 5\n70 OT 0\n"
                        "80 ED\n",
                        &io);
  ASSERT_FALSE(p.stop) << p.stop->message;
  EXPECT_EQ(io.starts, 1);
  // TI 10 waits 1 s a pass: the bit is read at 1 s and 2 s.
  EXPECT_EQ(io.reads, (std::vector<double>{1.0, 2.0}));
  ASSERT_EQ(io.writes.size(), 3u);
  EXPECT_EQ(io.writes[0], (std::pair<double, PortBits>{0.0, 0b10u}));
  EXPECT_EQ(io.changes[0], 0b10u);
  const double t_move = Path::build(cell().robots.front(), p).cycleTime();
  EXPECT_DOUBLE_EQ(io.writes[1].first, t_move);
  EXPECT_EQ(io.writes[1].second, 5u);
  EXPECT_EQ(io.changes[1], 0b111u);  // 010 -> 101
  EXPECT_EQ(io.writes[2].second, 0u);
  // The trace so far: the arm at its first point, then at its fourth (after two dwells).
  EXPECT_EQ(io.points_at_write, (std::vector<size_t>{1, 4, 4}));
}

TEST(MovemasterIo, IdAndInLoadTheKnownBitsAndOpenBitsReadZero) {
  // Bits 0 and 2 known on, the rest open: the register is 5.
  const InputSchedule in = parseInputs("0 0=1 2=1\n", "in.txt");
  InputSchedule copy = in;
  const Program id = run("10 ID\n20 EQ 5, 50\n30 MO 1\n40 ED\n50 MO 2\n", &copy);
  ASSERT_EQ(id.points.size(), 1u);
  EXPECT_EQ(id.lines[0], 7);
  const Program in_cmd = run("10 IN\n20 EQ 5, 50\n30 MO 1\n40 ED\n50 MO 2\n", &copy);
  ASSERT_EQ(in_cmd.points.size(), 1u);
  EXPECT_EQ(in_cmd.lines[0], 7);
  // Without a source every bit reads 0.
  const Program none = run("10 ID\n20 EQ 0, 50\n30 MO 1\n40 ED\n50 MO 2\n", nullptr);
  EXPECT_EQ(none.lines[0], 7);
}

}  // namespace
}  // namespace olp::movemaster::iotest

namespace olp::movemaster::iotest {
namespace {

Branches branches(const std::string& text, IoSource* io = nullptr, int max = 64) {
  RunSettings s;
  s.io = io;
  return runBranches(parseMovemaster(kPositions + text, "p.mvm"), cell(), s, max);
}

TEST(MovemasterBranches, EachOutcomeOfAnOpenTbIsARun) {
  // Line 5 tests bit 1: off goes on to MO 1, on jumps to MO 2.
  const Branches b = branches("10 TB +1, 40\n20 MO 1\n30 ED\n40 MO 2\n");
  ASSERT_EQ(b.runs.size(), 2u);
  EXPECT_EQ(b.left, 0u);
  EXPECT_EQ(b.runs[0].outcomes, (std::vector<std::string>{"p.mvm:3: TB +1, 40: input bit 1 off"}));
  EXPECT_EQ(b.runs[0].trace.lines, (std::vector<int>{4}));
  EXPECT_EQ(b.runs[1].outcomes, (std::vector<std::string>{"p.mvm:3: TB +1, 40: input bit 1 on"}));
  EXPECT_EQ(b.runs[1].trace.lines, (std::vector<int>{6}));
  // The first run is the run without branches.
  const Program plain = runProgram(
      parseMovemaster(kPositions + "10 TB +1, 40\n20 MO 1\n30 ED\n40 MO 2\n", "p.mvm"), cell());
  EXPECT_EQ(plain.lines, b.runs[0].trace.lines);
}

TEST(MovemasterBranches, AnOpenBitKeepsItsValueForTheRun) {
  // Two tests of bit 0 and one of bit 1: the second test of bit 0 never branches again.
  const Branches b = branches(
      "10 TB +0, 40\n20 MO 1\n30 GT 50\n40 MO 2\n50 TB +0, 60\n60 TB +1, 80\n70 MO 1\n80 ED\n");
  ASSERT_EQ(b.runs.size(), 4u);
  std::vector<std::vector<std::string>> seen;
  for (const BranchRun& r : b.runs) seen.push_back(r.outcomes);
  EXPECT_EQ(seen, (std::vector<std::vector<std::string>>{
                      {"p.mvm:3: TB +0, 40: input bit 0 off", "p.mvm:8: TB +1, 80: input bit 1 off"},
                      {"p.mvm:3: TB +0, 40: input bit 0 on", "p.mvm:8: TB +1, 80: input bit 1 off"},
                      {"p.mvm:3: TB +0, 40: input bit 0 off", "p.mvm:8: TB +1, 80: input bit 1 on"},
                      {"p.mvm:3: TB +0, 40: input bit 0 on", "p.mvm:8: TB +1, 80: input bit 1 on"},
                  }));
  EXPECT_EQ(b.runs[0].trace.lines, (std::vector<int>{4, 9}));
  EXPECT_EQ(b.runs[3].trace.lines, (std::vector<int>{6}));
}

TEST(MovemasterBranches, RegisterTestsOnThePortNarrowTheValues) {
  // ID then EQ 3 and EQ 5: the port reads 3, 5 or neither; EQ 5 after "reads 3" cannot hold.
  const Branches b =
      branches("10 ID\n20 EQ 3, 60\n30 EQ 5, 80\n40 MO 1\n50 ED\n60 MO 2\n70 EQ 5, 40\n"
               "75 ED\n80 MO 1\n90 MO 2\n");
  ASSERT_EQ(b.runs.size(), 3u);
  EXPECT_EQ(b.runs[0].outcomes,
            (std::vector<std::string>{"p.mvm:4: EQ 3, 60: the input port does not read 3",
                                      "p.mvm:5: EQ 5, 80: the input port does not read 5"}));
  EXPECT_EQ(b.runs[1].outcomes,
            (std::vector<std::string>{"p.mvm:4: EQ 3, 60: the input port reads 3"}));
  EXPECT_EQ(b.runs[1].trace.lines, (std::vector<int>{8}));
  EXPECT_EQ(b.runs[2].trace.lines, (std::vector<int>{11, 12}));
  // A counter in the register is no input: CP makes the test plain again.
  EXPECT_EQ(branches("10 ID\n20 CP 1\n30 EQ 3, 50\n40 MO 1\n50 MO 2\n").runs.size(), 1u);
}

TEST(MovemasterBranches, BitsASourceGivesDoNotBranchAndTheCountIsBounded) {
  InputSchedule in = parseInputs("0 1=1\n", "in.txt");
  const Branches known = branches("10 TB +1, 40\n20 MO 1\n30 ED\n40 MO 2\n", &in);
  ASSERT_EQ(known.runs.size(), 1u);
  EXPECT_TRUE(known.runs[0].outcomes.empty());
  EXPECT_EQ(known.runs[0].trace.lines, (std::vector<int>{6}));
  // Eight open bits tested one after another: 256 outcomes, 5 runs asked for.
  std::string prog;
  for (int b = 0; b < 8; ++b) prog += fmt::format("{} TB +{}, {}\n", 10 * (b + 1), b, 10 * (b + 2));
  const Branches bounded = branches(prog + "90 MO 1\n", nullptr, 5);
  EXPECT_EQ(bounded.runs.size(), 5u);
  EXPECT_GT(bounded.left, 0u);
}

}  // namespace
}  // namespace olp::movemaster::iotest
