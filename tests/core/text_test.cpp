// engine/core/text: numbers in the C locale, fixed-decimal output, the section grammar of
// docs/formats.md ("The section grammar") and its error messages.

#include "engine/core/text.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/lines.hpp"

namespace olp {
namespace {

// The section names of the made-up file kind these tests read.
const std::vector<std::string_view> kKnown = {"OBJECT POSITIONS", "CAMERA", "ROBOT", "JOINTS",
                                              "TOOL", "ROBOT NAME"};

SectionFile parse(std::string_view text, const std::string& name = "x") {
  return parseSectionText(text, name, kKnown, {"ROBOT NAME"});
}

std::string errorOf(std::string_view text, const std::string& name = "test.olp") {
  try {
    parse(text, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ParseDouble, Accepts) {
  EXPECT_EQ(parseDouble("-12.5"), -12.5);
  EXPECT_EQ(parseDouble(".5"), 0.5);
  EXPECT_EQ(parseDouble("1e3"), 1000.0);
  EXPECT_EQ(parseDouble("+2"), 2.0);
  EXPECT_EQ(parseDouble("0"), 0.0);
  EXPECT_EQ(parseDouble("-0.25e-2"), -0.0025);
  EXPECT_EQ(parseDouble("589"), 589.0);
  EXPECT_EQ(parseDouble("1E3"), 1000.0);
}

TEST(ParseDouble, Rejects) {
  for (const char* s :
       {"1,5", "abc", "",    "1.2.3", "nan",  "inf", "-inf", "NaN",   "infinity", "+",
        "-",   "++2", "+-2", "1e",    "0x10", " 1",  "1 ",   "1e999", "12mm",     "."})
    EXPECT_FALSE(parseDouble(s).has_value()) << "'" << s << "'";
}

TEST(ParseInt, AcceptsAndRejects) {
  EXPECT_EQ(parseInt("42"), 42);
  EXPECT_EQ(parseInt("+7"), 7);
  EXPECT_EQ(parseInt("-3"), -3);
  for (const char* s : {"", "4.0", "1e2", "x", "+", "+-1", "--1", " 1"})
    EXPECT_FALSE(parseInt(s).has_value()) << "'" << s << "'";
}

// The numbered lines of a text as (number, text) pairs.
std::vector<std::pair<int, std::string>> linesOf(std::string_view text) {
  std::vector<std::pair<int, std::string>> out;
  for (const TextLine& l : TextLines(text)) out.emplace_back(l.number, std::string(l.text));
  return out;
}

TEST(TextLines, NumberTheLinesAndDropTheLineBreaks) {
  using L = std::vector<std::pair<int, std::string>>;
  EXPECT_EQ(linesOf(""), L{});
  EXPECT_EQ(linesOf("\n"), (L{{1, ""}}));
  EXPECT_EQ(linesOf("a"), (L{{1, "a"}}));
  EXPECT_EQ(linesOf("a\n"), (L{{1, "a"}}));
  EXPECT_EQ(linesOf("a\n\nb"), (L{{1, "a"}, {2, ""}, {3, "b"}}));
  // CR LF reads as LF; a CR elsewhere is a character of its line.
  EXPECT_EQ(linesOf("a\r\nb\r\n"), (L{{1, "a"}, {2, "b"}}));
  EXPECT_EQ(linesOf("a\rb\r\r\nc\r"), (L{{1, "a\rb\r"}, {2, "c"}}));
  EXPECT_EQ(linesOf(std::string_view("x\0y\n", 4)), (L{{1, std::string("x\0y", 3)}}));
}

TEST(SplitFields, OnAnyWhiteSpace) {
  EXPECT_EQ(splitFields("  a \tb  c\r"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(splitFields(" \t ").empty());
}

TEST(FormatFixed, NeverNegativeZero) {
  EXPECT_EQ(formatFixed(-0.04, 1), "0.0");
  EXPECT_EQ(formatFixed(-0.0, 1), "0.0");
  EXPECT_EQ(formatFixed(-1e-20, 1), "0.0");
  EXPECT_EQ(formatFixed(-0.004, 2), "0.00");
  EXPECT_EQ(formatFixed(-0.4, 0), "0");
  EXPECT_EQ(formatFixed(-1e-12, 4), "0.0000");
  EXPECT_EQ(formatFixed(0.0, 1), "0.0");
}

TEST(FormatFixed, Values) {
  EXPECT_EQ(formatFixed(589, 1), "589.0");
  EXPECT_EQ(formatFixed(-90, 1), "-90.0");
  EXPECT_EQ(formatFixed(-0.06, 1), "-0.1");
  EXPECT_EQ(formatFixed(349.94, 1), "349.9");
  EXPECT_EQ(formatFixed(-64.46, 1), "-64.5");
  EXPECT_EQ(formatFixed(2.5, 3), "2.500");
  EXPECT_EQ(formatFixed(-10.04, 1), "-10.0");
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(589), "589");
  EXPECT_EQ(formatNumber(-0.0), "0");
  EXPECT_EQ(formatNumber(-12.5), "-12.5");
  for (double v : {1.0 / 3.0, 2.0 / 7.0 * 1e5, 123456.789, -1e-7, 6.02214076e23})
    EXPECT_EQ(std::stod(formatNumber(v)), v) << formatNumber(v);
}

TEST(ParseNumberList, CommaSeparated) {
  EXPECT_EQ(parseNumberList("-90,24.4,-64.5,40.2,0"),
            (std::vector<double>{-90, 24.4, -64.5, 40.2, 0}));
  EXPECT_EQ(parseNumberList(" 1 , 2 "), (std::vector<double>{1, 2}));
  EXPECT_EQ(parseNumberList("7"), (std::vector<double>{7}));
  for (const char* s : {"", "1,,2", "1,2,", ",1", "1;2", "1 2", "a,b"})
    EXPECT_FALSE(parseNumberList(s).has_value()) << "'" << s << "'";
}

TEST(SectionGrammar, HeadersRecordsAndComments) {
  const std::string text =
      "# a comment before anything\n"
      "\n"
      "OBJECT POSITIONS\n"
      "1 0 0 0 0 0 0   # a comment after a record\n"
      "   # an indented comment\n"
      "2 10 -5 .5 90 0 0\n"
      "CAMERA 3\n"
      "from 1 2 3\n"
      "ROBOT\n";
  const SectionFile f = parse(text, "cells/x.olp");
  EXPECT_EQ(f.path, "cells/x.olp");
  ASSERT_EQ(f.sections.size(), 3u);

  const Section& s0 = f.sections[0];
  EXPECT_EQ(s0.name, "OBJECT POSITIONS");
  EXPECT_EQ(s0.header, "OBJECT POSITIONS");
  EXPECT_FALSE(s0.index.has_value());
  EXPECT_EQ(s0.line, 3);
  ASSERT_EQ(s0.records.size(), 2u);
  EXPECT_EQ(s0.records[0].line, 4);
  EXPECT_EQ(s0.records[0].fields, (std::vector<std::string>{"1", "0", "0", "0", "0", "0", "0"}));
  EXPECT_EQ(s0.records[1].line, 6);
  EXPECT_EQ(s0.records[1][3], ".5");
  EXPECT_EQ(s0.records[1].section, "OBJECT POSITIONS");
  EXPECT_EQ(s0.records[1].path, "cells/x.olp");

  const Section& s1 = f.sections[1];
  EXPECT_EQ(s1.name, "CAMERA");
  EXPECT_EQ(s1.header, "CAMERA 3");
  EXPECT_EQ(s1.index, 3);
  EXPECT_EQ(s1.line, 7);
  ASSERT_EQ(s1.records.size(), 1u);
  EXPECT_EQ(s1.records[0].section, "CAMERA 3");

  EXPECT_EQ(f.sections[2].name, "ROBOT");
  EXPECT_TRUE(f.sections[2].records.empty());
  EXPECT_EQ(f.sections[2].line, 9);
}

TEST(SectionGrammar, HeaderSpacingIsNormalised) {
  const SectionFile f = parse("  OBJECT\t  POSITIONS  \nCAMERA   12\n");
  ASSERT_EQ(f.sections.size(), 2u);
  EXPECT_EQ(f.sections[0].header, "OBJECT POSITIONS");
  EXPECT_EQ(f.sections[1].header, "CAMERA 12");
  EXPECT_EQ(f.sections[1].index, 12);
}

TEST(SectionGrammar, WhatIsNotAHeader) {
  // Lower case, a mixed word, two indices or a word after the index make a record.
  const SectionFile f =
      parse("JOINTS\nwaist 1\nCAMERA 3 4\nCAMERA 3 x\nRvm1\nR 2.5\n");
  ASSERT_EQ(f.sections.size(), 1u);
  EXPECT_EQ(f.sections[0].records.size(), 5u);
}

TEST(SectionGrammar, CrLfLineEndsAndNoFinalNewline) {
  const SectionFile f = parse("JOINTS\r\n1 2\r\n\r\nTOOL\r\n0 0 179");
  ASSERT_EQ(f.sections.size(), 2u);
  EXPECT_EQ(f.sections[0].name, "JOINTS");
  EXPECT_EQ(f.sections[0].records[0].fields, (std::vector<std::string>{"1", "2"}));
  ASSERT_EQ(f.sections[1].records.size(), 1u);
  EXPECT_EQ(f.sections[1].records[0].line, 5);
  EXPECT_EQ(f.sections[1].records[0][2], "179");
}

TEST(SectionGrammar, EmptyText) {
  EXPECT_TRUE(parse("").sections.empty());
  EXPECT_TRUE(parse("# only a comment\n\n").sections.empty());
}

TEST(SectionGrammar, RecordBeforeAnyHeaderIsAnError) {
  EXPECT_EQ(errorOf("1 2 3\nJOINTS\n"), "test.olp:1: expected a section header before '1'");
  EXPECT_EQ(errorOf("# comment\n\n  waist 1 2\n"),
            "test.olp:3: expected a section header before 'waist'");
  EXPECT_EQ(errorOf("CAMERA 3 4\n"), "test.olp:1: expected a section header before 'CAMERA'");
}

TEST(SectionGrammar, NulAndBytesThatAreNotUtf8AreErrorsWhereTheyStand) {
  using namespace std::string_literals;
  EXPECT_EQ(errorOf("ROBOT NAME\nrv\0m1\n"s), "test.olp:2: a NUL byte at column 3");
  EXPECT_EQ(errorOf("JOINTS\n# \0 in a comment\n"s), "test.olp:2: a NUL byte at column 3");
  EXPECT_EQ(errorOf("ROBOT NAME\nR\xffM1\n"), "test.olp:2: a byte that is not UTF-8 text (0xff) at column 2");
  EXPECT_EQ(errorOf("JOINTS\nwaist\xc3\n"), "test.olp:2: a byte that is not UTF-8 text (0xc3) at column 6");
  // Well-formed UTF-8 is taken.
  EXPECT_EQ(errorOf("ROBOT NAME\nR\xc3\xa9M1 # \xe2\x82\xac\n"), "(no error)");
}

TEST(Utf8, InvalidAt) {
  EXPECT_EQ(invalidUtf8At("plain"), std::nullopt);
  EXPECT_EQ(invalidUtf8At("\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80"), std::nullopt);
  EXPECT_EQ(invalidUtf8At("ab\x80"), 2u);          // a stray continuation byte
  EXPECT_EQ(invalidUtf8At("a\xc0\xaf"), 1u);      // overlong
  EXPECT_EQ(invalidUtf8At("\xed\xa0\x80"), 0u);  // a surrogate
  EXPECT_EQ(invalidUtf8At("\xf4\x90\x80\x80"), 0u);  // beyond U+10FFFF
  EXPECT_EQ(invalidUtf8At("x\xe2\x82"), 1u);      // cut short
}

TEST(Clipped, AtMostEightyCharactersThenDots) {
  EXPECT_EQ(clipped("short"), "short");
  EXPECT_EQ(clipped(std::string(80, 'a')), std::string(80, 'a'));
  EXPECT_EQ(clipped(std::string(1 << 20, 'a')), std::string(80, 'a') + "...");
  // Never half a character: the cut backs up to the start of the one it would split.
  EXPECT_EQ(clipped(std::string(79, 'a') + "\xc3\xa9" + "zz"), std::string(79, 'a') + "...");
}

TEST(SectionGrammar, OnlyKnownNamesAreHeaders) {
  // A one-word record of upper-case letters (a model named TINY) in a section that takes one.
  const SectionFile f = parse("ROBOT NAME\nTINY\nJOINTS\n1 2\n");
  ASSERT_EQ(f.sections.size(), 2u);
  ASSERT_EQ(f.sections[0].records.size(), 1u);
  EXPECT_EQ(f.sections[0].records[0][0], "TINY");
  EXPECT_EQ(f.sections[1].name, "JOINTS");
  // Anything else shaped like a header and not known is an error naming the nearest name.
  EXPECT_EQ(errorOf("OBJECT POSITION\n1 0 0 0 0 0 0\n"),
            "test.olp:1: unknown section 'OBJECT POSITION' (the nearest known one is OBJECT "
            "POSITIONS)");
  EXPECT_EQ(errorOf("JOINTS\n1 2\nTOLL\n0 0 179 0 0 0\n"),
            "test.olp:3: unknown section 'TOLL' (the nearest known one is TOOL)");
  EXPECT_EQ(errorOf("CAMERAS 2\n"),
            "test.olp:1: unknown section 'CAMERAS 2' (the nearest known one is CAMERA)");
  EXPECT_EQ(errorOf("TINY\n"), "test.olp:1: unknown section 'TINY' (the nearest known one is TOOL)");
  EXPECT_EQ(errorOf("ROBOT NAME\nTINY TOO\n"),
            "test.olp:2: unknown section 'TINY TOO' (the nearest known one is JOINTS)");
}

TEST(SectionGrammar, LastLine) {
  EXPECT_EQ(parse("JOINTS\n1 2\n\n# end\n").last_line, 4);
  EXPECT_EQ(parse("JOINTS\n1 2").last_line, 2);
}

TEST(NearestName, ByEditDistance) {
  EXPECT_EQ(nearestName("FLOR", {"FLOOR", "CHECKS"}), "FLOOR");
  EXPECT_EQ(nearestName("vte", {"fk", "vet", "path"}), "vet");
  EXPECT_EQ(nearestName("x", {}), "");
}

TEST(FormatNumber, SubnormalValues) {
  // std::stod throws on these; formatting must not.
  EXPECT_EQ(formatNumber(1e-310), "1e-310");
  EXPECT_EQ(formatNumber(-4.9406564584124654e-324), "-4.94066e-324");
  EXPECT_EQ(parseDouble(formatNumber(1e-320)), 1e-320);
}

TEST(Record, Bounded) {
  const Record r = parse("JOINTS\n1e6 -1e6 1000001 -1e200 1e-310\n").sections[0].records[0];
  EXPECT_EQ(r.bounded(0, "x"), 1e6);
  EXPECT_EQ(r.bounded(1, "x"), -1e6);
  EXPECT_EQ(r.bounded(4, "x"), 1e-310);
  try {
    r.bounded(3, "z");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x:2: JOINTS: z: expected a value within -1e6..1e6, got -1e200");
  }
  EXPECT_THROW(r.bounded(2, "y"), InputError);
}

Record recordOf(std::string_view text) {
  return parse(text, "cells/pallet.olp").sections.at(0).records.at(0);
}

std::string failureOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Record, InRangeAndLongTokens) {
  const Record r = recordOf("JOINTS\n1e-9 0.5 x" + std::string(1 << 20, '9') + "\n");
  EXPECT_EQ(r.inRange(1, "vmax", ranges::kJointSpeed), 0.5);
  EXPECT_EQ(failureOf([&] { r.inRange(0, "vmax", ranges::kJointSpeed); }),
            "cells/pallet.olp:2: JOINTS: vmax: expected a value in 0.1..10000 deg/s or mm/s, got 1e-9");
  // A megabyte-long token is quoted by its first 80 characters.
  EXPECT_EQ(failureOf([&] { r.number(2, "vmax"); }),
            "cells/pallet.olp:2: JOINTS: vmax: expected a number, got 'x" + std::string(79, '9') +
                "...'");
}

TEST(Record, ExpectFieldsMessage) {
  // The message of docs/formats.md ("The section grammar"), word for word after the file and
  // line.
  const Record r = recordOf("OBJECT POSITIONS\n\n1 0 0 0 0 0\n");
  EXPECT_EQ(failureOf([&] { r.expectFields(7, "n x y z rz ry rx"); }),
            "cells/pallet.olp:3: OBJECT POSITIONS: expected 7 fields (n x y z rz ry rx), got 6");
  EXPECT_EQ(failureOf([&] { r.expectFields(1, "name"); }),
            "cells/pallet.olp:3: OBJECT POSITIONS: expected 1 field (name), got 6");
  EXPECT_EQ(failureOf([&] { r.expectFields(2, 4, "a b [c d]"); }),
            "cells/pallet.olp:3: OBJECT POSITIONS: expected 2 to 4 fields (a b [c d]), got 6");
  EXPECT_EQ(failureOf([&] { r.expectFields(6, "x y z rz ry rx"); }), "(no error)");
  EXPECT_EQ(failureOf([&] { r.expectFields(5, 7, "x"); }), "(no error)");
}

TEST(Record, NumberAndInteger) {
  const Record r = recordOf("CAMERA 2\n7 1,5 -3 x\n");
  EXPECT_EQ(r.number(0, "n"), 7.0);
  EXPECT_EQ(r.number(2, "z"), -3.0);
  EXPECT_EQ(failureOf([&] { r.number(1, "y"); }),
            "cells/pallet.olp:2: CAMERA 2: y: expected a number, got '1,5'");
  EXPECT_EQ(failureOf([&] { r.number(9, "w"); }),
            "cells/pallet.olp:2: CAMERA 2: w: expected a number, got ''");
  EXPECT_EQ(r.integer(0, "n", 1, 10), 7);
  EXPECT_EQ(failureOf([&] { r.integer(0, "n", 1, 5); }),
            "cells/pallet.olp:2: CAMERA 2: n 7 out of range 1..5");
  EXPECT_EQ(failureOf([&] { r.integer(3, "n", 1, 5); }),
            "cells/pallet.olp:2: CAMERA 2: n: expected an integer, got 'x'");
  EXPECT_EQ(failureOf([&] { r.fail("something else"); }),
            "cells/pallet.olp:2: CAMERA 2: something else");
}

TEST(SectionFile, Fail) {
  const SectionFile f = parse("JOINTS\n", "a.robot");
  EXPECT_EQ(failureOf([&] { f.fail(1, "JOINTS: expected at least one joint"); }),
            "a.robot:1: JOINTS: expected at least one joint");
}

class TextFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("olp_text_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(TextFiles, WriteAtomicallyThenRead) {
  const auto p = dir_ / "out.txt";
  writeFileAtomically(p, "first\n");
  writeFileAtomically(p, "PD 1, 0.0\r\nEND\r\n");
  EXPECT_EQ(readTextFile(p), "PD 1, 0.0\r\nEND\r\n");
  // Nothing but the file is left beside it.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST_F(TextFiles, ReadMissingFileNamesIt) {
  const auto p = dir_ / "missing.olp";
  EXPECT_EQ(failureOf([&] { readTextFile(p); }), p.string() + ": cannot read the file");
}

TEST_F(TextFiles, WriteIntoMissingFolderFails) {
  const auto p = dir_ / "no" / "such" / "out.txt";
  EXPECT_EQ(failureOf([&] { writeFileAtomically(p, "x"); }),
            p.string() + ": cannot write the file (No such file or directory)");
  EXPECT_FALSE(std::filesystem::exists(p));
}

TEST_F(TextFiles, ReadsOnlyRegularFilesAndNeverWaitsOnAFifo) {
  const auto fifo = dir_ / "cell.olp";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO that no one writes would block: it is refused before anything is read.
  EXPECT_EQ(failureOf([&] { readTextFile(fifo); }),
            fifo.string() + ": cannot read the file: not a regular file");
  EXPECT_EQ(failureOf([&] { readTextFile("/dev/zero"); }),
            "/dev/zero: cannot read the file: not a regular file");
}

TEST_F(TextFiles, ReadAFolderIsAnError) {
  EXPECT_EQ(failureOf([&] { readTextFile(dir_); }), dir_.string() + ": is a folder, not a file");
}

TEST_F(TextFiles, ReplacedFileKeepsItsMode) {
  namespace fs = std::filesystem;
  const auto p = dir_ / "secret.txt";
  writeFileAtomically(p, "old\n");
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
  writeFileAtomically(p, "new\n");
  EXPECT_EQ(readTextFile(p), "new\n");
  EXPECT_EQ(fs::status(p).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
}

TEST_F(TextFiles, WritesThroughASymbolicLink) {
  namespace fs = std::filesystem;
  fs::create_directories(dir_ / "real");
  writeFileAtomically(dir_ / "real" / "target.txt", "old\n");
  fs::create_symlink("real/target.txt", dir_ / "link.txt");
  writeFileAtomically(dir_ / "link.txt", "new\n");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir_ / "link.txt")));
  EXPECT_EQ(readTextFile(dir_ / "real" / "target.txt"), "new\n");
  // A dangling link creates its target.
  fs::create_symlink("real/later.txt", dir_ / "dangling.txt");
  writeFileAtomically(dir_ / "dangling.txt", "x");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir_ / "dangling.txt")));
  EXPECT_EQ(readTextFile(dir_ / "real" / "later.txt"), "x");
}

// A device to write into: as root our own node of it (a broken writer would replace the
// system's /dev/null), else the system's.
std::filesystem::path device(const std::filesystem::path& dir, const char* name, int minor) {
  const auto own = dir / name;
  if (::geteuid() == 0 && ::mknod(own.c_str(), S_IFCHR | 0666, makedev(1, minor)) == 0) return own;
  return std::filesystem::path("/dev") / name;
}

TEST_F(TextFiles, WritesStraightIntoDevicesAndPipes) {
  namespace fs = std::filesystem;
  const auto null = device(dir_, "null", 3);
  const auto full = device(dir_, "full", 7);
  writeFileAtomically(null, "nothing\n");
  EXPECT_TRUE(fs::is_character_file(null));
  const auto fifo = dir_ / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  writeFileAtomically(fifo, "through the pipe");
  char buffer[64] = {};
  const ssize_t n = ::read(reader, buffer, sizeof buffer);
  ::close(reader);
  EXPECT_EQ(std::string(buffer, n > 0 ? static_cast<size_t>(n) : 0), "through the pipe");
  EXPECT_TRUE(fs::is_fifo(fifo));
  // A device that fails on writing is an error naming it.
  EXPECT_EQ(failureOf([&] { writeFileAtomically(full, "x"); }),
            full.string() + ": error while writing the file (No space left on device)");
}

TEST_F(TextFiles, OutputsAreAllWrittenOrNone) {
  const auto ok = dir_ / "ok.json";
  const auto fresh = dir_ / "fresh.json";
  writeFileAtomically(ok, "before\n");
  const auto missing = dir_ / "missing" / "r.html";
  EXPECT_EQ(failureOf([&] {
              writeFilesAtomically({{ok, "after\n"}, {fresh, "new\n"}, {missing, "<html>"}});
            }),
            missing.string() + ": cannot write the file (No such file or directory)");
  EXPECT_EQ(readTextFile(ok), "before\n");
  EXPECT_FALSE(std::filesystem::exists(fresh));
  // A device that fails leaves the files as they were too.
  const auto full = device(dir_, "full", 7);
  EXPECT_THROW(writeFilesAtomically({{ok, "after\n"}, {full, "x"}}), InputError);
  EXPECT_EQ(readTextFile(ok), "before\n");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_))
    if (e.path() != full) ++entries;
  EXPECT_EQ(entries, 1);  // no temporary file left
  writeFilesAtomically({{ok, "after\n"}, {fresh, "new\n"}});
  EXPECT_EQ(readTextFile(ok), "after\n");
  EXPECT_EQ(readTextFile(fresh), "new\n");
}

}  // namespace
}  // namespace olp
