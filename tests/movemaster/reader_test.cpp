// The Movemaster reader (docs/movemaster.md): the three forms told apart by content, and every
// broken program an input error with its whole message.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/movemaster/commands.hpp"
#include "engine/movemaster/reader.hpp"
#include "geometry/temp_dir.hpp"

namespace olp::movemaster {
namespace {

using test::inputErrorOf;

TEST(MovemasterReader, ACommandStreamAsTheMovemasterDialectWritesIt) {
  const auto p = parseMovemaster(
      "TL 107.0\r\nPD 1, 0.0, 350.0, 100.0, -90.0, 0.0\r\nSP 7, H\r\nMO 1, O\r\nMS 1, 12, C\r\n",
      "a.mvm");
  EXPECT_EQ(p.form, Form::Stream);
  ASSERT_EQ(p.direct.size(), 5u);
  EXPECT_TRUE(p.stored.empty());
  EXPECT_EQ(p.direct[1].spec->name, "PD");
  EXPECT_EQ(p.direct[1].args.size(), 6u);
  EXPECT_DOUBLE_EQ(p.direct[1].args[2].value, 350.0);
  EXPECT_EQ(p.direct[3].args[1].letter, 'O');
  EXPECT_EQ(p.direct[4].integer(1), 12);
  EXPECT_EQ(p.direct[4].file_line, 5);
  EXPECT_EQ(p.direct[4].text, "MS 1, 12, C");
}

TEST(MovemasterReader, AStoredProgramRunsInNumberOrder) {
  const auto p = parseMovemaster("NW\n' a comment\n30 ED\n10 SP 4\n20 GC\nRN\n", "s.mvm");
  EXPECT_EQ(p.form, Form::Stored);
  ASSERT_EQ(p.stored.size(), 3u);
  EXPECT_EQ(p.stored[0].number, 10);
  EXPECT_EQ(p.stored[0].file_line, 4);
  EXPECT_EQ(p.stored[2].spec->name, "ED");
  ASSERT_EQ(p.direct.size(), 2u);
  EXPECT_EQ(p.direct[1].spec->name, "RN");
}

TEST(MovemasterReader, TheGwBasicSenderAsRvm1BasicWritesIt) {
  const auto p = parseMovemaster(
      "OPEN \"COM1:9600,E,7,2,CS5000,DS5000\" FOR RANDOM AS #1\n"
      "PRINT #1, \"PD 3, 349.9, 0.0, 29.9, -90.0, 0.0\"\n"
      "100 PRINT #1, \"10 MO 3, C\"\n"
      "FOR I = 1 TO 10\n"
      "END\n",
      "b.bas");
  EXPECT_EQ(p.form, Form::Basic);
  ASSERT_EQ(p.direct.size(), 1u);
  ASSERT_EQ(p.stored.size(), 1u);
  EXPECT_EQ(p.stored[0].number, 10);
  EXPECT_EQ(p.stored[0].file_line, 3);
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_EQ(p.notes[0], "b.bas:4: BASIC line sends nothing, passed over: 'FOR I = 1 TO 10'");
}

TEST(MovemasterReader, ThePointsFileIsToldFromAProgram) {
  EXPECT_FALSE(isMovemasterFile("a.pts", "MO 1"));
  EXPECT_TRUE(isMovemasterFile("a.bas", "JOINT ANGLES"));
  EXPECT_TRUE(isMovemasterFile("a.mvm", ""));
  EXPECT_FALSE(isMovemasterFile("a.txt", "# points\nJOINT ANGLES\n"));
  EXPECT_TRUE(isMovemasterFile("a.txt", "' a program\nMO 1\n"));
}

struct Broken {
  const char* name;
  std::string text;
  std::string message;
};

std::string longLine() {
  return "PD 1, 0" + std::string(300, '0') + ", 0, 0, 0, 0";
}

// Each broken program and the whole message it gets, before anything runs.
const Broken kBroken[] = {
    {"unknown_command", "MO 1\nXY 3\n",
     "p.mvm:2: expected a Movemaster command (two letters: MO, MS, PD, ...), got 'XY'"},
    {"not_a_command", "MO 1\n12.5\n",
     "p.mvm:2: expected a Movemaster command (two letters: MO, MS, PD, ...), got '.'"},
    {"three_letters", "MOV 1\n",
     "p.mvm:1: expected a Movemaster command (two letters: MO, MS, PD, ...), got 'MOV'"},
    {"dl_stored", "10 MO 1\n20 DL 10\n",
     "p.mvm:2: DL is a direct command: expected it without a line number"},
    {"ea_direct", "EA +1, 10\n",
     "p.mvm:1: EA is for a stored program: expected it in a numbered line (10 EA ...)"},
    {"ea_without_sign", "10 EA 1, 20\n",
     "p.mvm:1: EA operand +-b: expected a bit number with its sign, +b (on) or -b (off), b in "
     "0..7, got '1'"},
    {"da_bit_out_of_range", "DA 8\n",
     "p.mvm:1: DA operand b: expected a whole number in 0..7, got '8'"},
    {"gf_two", "GF 2\n", "p.mvm:1: GF operand f: expected a whole number in 0..1, got '2'"},
    {"gp_missing_time", "GP 10, 5\n",
     "p.mvm:1: GP: expected 3 operands (GP s, r, t), got 2"},
    {"mc_one_position", "MC 1\n", "p.mvm:1: MC: expected 2 operands (MC a, b), got 1"},
    {"nt_operand", "NT 1\n", "p.mvm:1: NT: expected 0 operands (NT), got 1"},
    {"missing_operand", "MS 1\n", "p.mvm:1: MS: expected 2 to 3 operands (MS a, n[, O|C]), got 1"},
    {"extra_operand", "GC 1\n", "p.mvm:1: GC: expected 0 operands (GC), got 1"},
    {"trailing_comma", "MO 1,\n",
     "p.mvm:1: MO operand O|C: expected O (open) or C (closed), got ''"},
    {"position_out_of_range", "MO 630\n",
     "p.mvm:1: MO operand a: expected a whole number in 1..629, got '630'"},
    {"position_zero", "MO 0\n",
     "p.mvm:1: MO operand a: expected a whole number in 1..629, got '0'"},
    {"fraction_for_integer", "MO 1.5\n",
     "p.mvm:1: MO operand a: expected a whole number in 1..629, got '1.5'"},
    {"huge_number", "PD 1, 1e300, 0, 0, 0, 0\n",
     "p.mvm:1: PD operand x: expected a number in -9999.9..9999.9, got '1e300'"},
    {"huge_integer", "SC 1, 99999999999999999999\n",
     "p.mvm:1: SC operand v: expected a whole number in -32768..32767, got '99999999999999999999'"},
    {"not_a_number", "PD 1, x, 0, 0, 0, 0\n",
     "p.mvm:1: PD operand x: expected a number in -9999.9..9999.9, got 'x'"},
    {"nan", "PD 1, nan, 0, 0, 0, 0\n",
     "p.mvm:1: PD operand x: expected a number in -9999.9..9999.9, got 'nan'"},
    {"bad_hand", "MO 1, X\n", "p.mvm:1: MO operand O|C: expected O (open) or C (closed), got 'X'"},
    {"bad_accel", "SP 3, M\n",
     "p.mvm:1: SP operand H|L: expected H (high acceleration) or L (low), got 'M'"},
    {"bit_without_sign", "10 TB 3, 20\n",
     "p.mvm:1: TB operand +-b: expected a bit number with its sign, +b (on) or -b (off), b in "
     "0..7, got '3'"},
    {"bit_out_of_range", "OB +8\n",
     "p.mvm:1: OB operand +-b: expected a bit number with its sign, +b (on) or -b (off), b in "
     "0..7, got '+8'"},
    {"nul_byte", std::string("MO 1\nMO\0 2\n", 11), "p.mvm:2: expected text, got a NUL byte"},
    {"very_long_line", "MO 1\n" + longLine() + "\n",
     "p.mvm:2: expected a line of at most 255 characters, got 319"},
    {"line_number_zero", "0 MO 1\n", "p.mvm:1: expected a line number in 1..2048, got 0"},
    {"line_number_too_large", "10 MO 1\n2049 ED\n",
     "p.mvm:2: expected a line number in 1..2048, got 2049"},
    {"line_number_huge", "99999999999999999999 ED\n",
     "p.mvm:1: expected a line number in 1..2048, got 99999999999999999999"},
    {"line_number_twice", "10 MO 1\n20 MO 2\n10 ED\n",
     "p.mvm:3: expected each line number once, got 10 again (first on line 1)"},
    {"line_number_alone", "10\n", "p.mvm:1: expected a command after line number 10"},
    {"jump_target_out_of_range", "10 GT 3000\n",
     "p.mvm:1: GT operand a: expected a whole number in 1..2048, got '3000'"},
    {"jump_in_a_stream", "MO 1\nGT 10\n",
     "p.mvm:2: GT is for a stored program: expected it in a numbered line (10 GT ...)"},
    {"loop_in_a_stream", "RC 3\n",
     "p.mvm:1: RC is for a stored program: expected it in a numbered line (10 RC ...)"},
    {"run_in_a_line", "10 RN\n",
     "p.mvm:1: RN is a direct command: expected it without a line number"},
    {"new_after_lines", "10 MO 1\nNW\n",
     "p.mvm:2: expected NW before the numbered lines (here it would clear the lines stored above "
     "it)"},
    {"basic_unquoted", "PRINT #1, MO 1\n", "p.mvm:1: expected PRINT #1, \"COMMAND\""},
    {"basic_unterminated", "PRINT #1, \"MO 1\n",
     "p.mvm:1: expected the closing quote of PRINT #1, \"COMMAND\""},
    {"basic_trailing", "PRINT #1, \"MO 1\" + A$\n",
     "p.mvm:1: expected the line to end after the quoted command, got '+ A$'"},
    {"basic_bad_command", "PRINT #1, \"MO 700\"\n",
     "p.mvm:1: MO operand a: expected a whole number in 1..629, got '700'"},
};

class BrokenProgram : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenProgram, IsAnInputErrorAtItsLine) {
  EXPECT_EQ(inputErrorOf([] { parseMovemaster(GetParam().text, "p.mvm"); }), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(Rows, BrokenProgram, ::testing::ValuesIn(kBroken),
                         [](const auto& info) { return std::string(info.param.name); });

// Every command of the table is in docs/movemaster.md's list, with its synopsis and its help.
TEST(MovemasterCommands, TheDocsListEveryCommandOfTheTable) {
  const std::string docs = readTextFile(std::string(OLP_SOURCE_DIR) + "/docs/movemaster.md");
  for (const CommandSpec& c : commandTable()) {
    // A bar inside a table cell is written \| (O\|C).
    std::string syn;
    for (char ch : synopsis(c)) syn += ch == '|' ? std::string("\\|") : std::string(1, ch);
    const std::string row = fmt::format("| `{}` | {} |", syn, c.help);
    EXPECT_NE(docs.find(row), std::string::npos) << "docs/movemaster.md lacks the row\n" << row;
  }
}

TEST(MovemasterReader, ADirectDlDeletesTheLinesStoredAboveIt) {
  const MovemasterProgram p =
      parseMovemaster("10 MO 1\n20 MO 2\n30 MO 1\nDL 20, 30\n30 MO 2\n", "p.mvm");
  ASSERT_EQ(p.stored.size(), 2u);
  EXPECT_EQ(p.stored[0].number, 10);
  EXPECT_EQ(p.stored[1].number, 30);
  EXPECT_EQ(p.stored[1].text, "MO 2");
  EXPECT_EQ(p.stored[1].file_line, 5);
  ASSERT_EQ(p.direct.size(), 1u);
  EXPECT_EQ(p.direct[0].text, "DL 20, 30");
}

TEST(MovemasterCommands, EachNameOnceTwoCapitals) {
  for (const CommandSpec& c : commandTable()) {
    EXPECT_EQ(findCommand(c.name), &c) << c.name;
    EXPECT_EQ(c.name.size(), 2u);
  }
  EXPECT_EQ(synopsis(*findCommand("MO")), "MO a[, O|C]");
  EXPECT_EQ(synopsis(*findCommand("RN")), "RN[ a[, b]]");
  EXPECT_EQ(findCommand("XX"), nullptr);
}

}  // namespace
}  // namespace olp::movemaster
