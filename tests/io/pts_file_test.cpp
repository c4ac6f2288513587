// The `.pts` points file: reading, the round trip, the numbering rules, one broken file per
// error, and the check against a cell.

#include "engine/io/pts_file.hpp"

#include <gtest/gtest.h>

#include <ostream>

#include <string>

#include "engine/core/error.hpp"
#include "geometry/temp_dir.hpp"

namespace olp {
namespace {

using test::inputErrorOf;
using test::TempDir;

// Two points in the layout of docs/formats.md ("The program: `.pts`"), with RS's comments and
// its one-decimal speed and acceleration fields.
constexpr const char* kTwoBlocks = R"(# POINTS FILE: two-blocks.pts
JOINT ANGLES
# pt seg via  speed accel   j1    j2    j3    j4   j5   j6  grip
  1   1   0   9.0   1.0    0.0   0.0   0.0  90.0  0.0  0.0  0.0
  2   2   0   9.0   1.0  -60.0  20.0 -60.0  40.0  0.0  0.0 60.0
OBJECT STATUS
# pt seg via  flag per object (1 = held by the hand once the robot is at this point)
  1   1   0   0 0 0
  2   2   0   0 0 0
)";

// S/E points 1, 4, 6, 7, 8 with via points between: segment k runs from S/E point k to k+1;
// points 7 and 8 are straight-line moves, 8 with its own k.
constexpr const char* kWithVias = R"(JOINT ANGLES
1 1 0 9 1   0 0 0 90 0 0  0
2 1 1 5 0  10.25 1 2 3 4 5  12.5
3 1 2 5 0  20 1 2 3 4 5  12.5
4 2 0 3 1  30 -1.125 2 3 4 5  60 J
5 2 1 0 1  40 0 0 0 0 0.1  0
6 3 0 9 1  50 0 0 0 0 0  0
7 4 0 9 1  50 10 0 0 0 0  0 L
8 5 0 9 1  50 10 -10 0 0 0  0 L 12
OBJECT STATUS
1 1 0  0 1
2 1 1  0 1
3 1 2  1 1
4 2 0  1 0
5 2 1  1 0
6 3 0  0 0
7 4 0  0 0
8 5 0  0 0
)";

TEST(PointsFile, ReadsTheExampleOfTheFormat) {
  const Program p = parseProgram(kTwoBlocks, "two-blocks.pts");
  EXPECT_EQ(p.path, "two-blocks.pts");
  ASSERT_EQ(p.points.size(), 2u);
  EXPECT_EQ(p.lines, (std::vector<int>{4, 5}));
  const ProgramPoint& b = p.points[1];
  EXPECT_EQ(b.number, 2);
  EXPECT_EQ(b.segment, 2);
  EXPECT_EQ(b.via, 0);
  EXPECT_TRUE(b.isStop());
  EXPECT_EQ(b.speed, 9);
  EXPECT_TRUE(b.accel_high);
  EXPECT_EQ(b.joints, (std::array<double, 6>{-60, 20, -60, 40, 0, 0}));
  EXPECT_EQ(b.grip, 60);
  EXPECT_EQ(b.interp, 'J');
  ASSERT_EQ(p.held.size(), 2u);
  EXPECT_EQ(p.held[0], (std::vector<bool>{false, false, false}));
  EXPECT_EQ(p.held_lines, (std::vector<int>{8, 9}));
}

TEST(PointsFile, ViaPointsCarryTheirSegment) {
  const Program p = parseProgram(kWithVias, "vias.pts");
  ASSERT_EQ(p.points.size(), 8u);
  EXPECT_EQ(p.points[1].segment, 1);
  EXPECT_EQ(p.points[1].via, 1);
  EXPECT_FALSE(p.points[1].accel_high);
  EXPECT_EQ(p.points[2].via, 2);
  EXPECT_EQ(p.points[2].interp, 'J');
  EXPECT_EQ(p.points[3].interp, 'J');
  EXPECT_EQ(p.points[6].interp, 'L');
  EXPECT_TRUE(p.points[6].isLine());
  EXPECT_EQ(p.points[6].line_steps, 0);  // olp chooses
  EXPECT_EQ(p.points[7].line_steps, 12);
  EXPECT_EQ(p.points[3].segment, 2);
  EXPECT_TRUE(p.points[3].isStop());
  EXPECT_EQ(p.points[4].speed, 0);
  EXPECT_EQ(p.points[4].segment, 2);
  EXPECT_EQ(p.held[2], (std::vector<bool>{true, true}));
  EXPECT_EQ(p.held[3], (std::vector<bool>{true, false}));
}

void expectSameProgram(const Program& a, const Program& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t k = 0; k < a.points.size(); ++k) {
    const ProgramPoint &x = a.points[k], &y = b.points[k];
    SCOPED_TRACE(fmt::format("point {}", x.number));
    EXPECT_EQ(x.number, y.number);
    EXPECT_EQ(x.segment, y.segment);
    EXPECT_EQ(x.via, y.via);
    EXPECT_EQ(x.speed, y.speed);
    EXPECT_EQ(x.accel_high, y.accel_high);
    EXPECT_EQ(x.joints, y.joints);
    EXPECT_EQ(x.grip, y.grip);
    EXPECT_EQ(x.interp, y.interp);
    EXPECT_EQ(x.line_steps, y.line_steps);
  }
  EXPECT_EQ(a.held, b.held);
}

TEST(PointsFile, WriteReadsBackToTheSameProgramAndIsIdempotent) {
  for (const char* text : {kTwoBlocks, kWithVias}) {
    const Program p1 = parseProgram(text, "p.pts");
    const std::string t1 = writeProgram(p1);
    const Program p2 = parseProgram(t1, "p.pts");
    expectSameProgram(p1, p2);
    EXPECT_EQ(writeProgram(p2), t1);
  }
  // Values that one decimal cannot hold keep all their digits.
  Program p = parseProgram(kWithVias, "p.pts");
  p.points[0].joints[0] = 1.0 / 3.0;
  p.points[5].grip = 0.1 + 0.2;
  const Program back = parseProgram(writeProgram(p), "p.pts");
  expectSameProgram(p, back);
  // Without OBJECT STATUS nothing is held, and none is written.
  p.held.clear();
  const std::string t = writeProgram(p);
  EXPECT_EQ(t.find("OBJECT STATUS"), std::string::npos);
  EXPECT_TRUE(parseProgram(t, "p.pts").held.empty());
}

TEST(PointsFile, WritesTheColumnsOfTheFormat) {
  const std::string t = writeProgram(parseProgram(kTwoBlocks, "p.pts"));
  EXPECT_EQ(t,
            "JOINT ANGLES\n"
            "# pt  seg  via  speed  accel     j1    j2     j3    j4   j5   j6  grip\n"
            "   1    1    0    9.0    1.0    0.0   0.0    0.0  90.0  0.0  0.0   0.0\n"
            "   2    2    0    9.0    1.0  -60.0  20.0  -60.0  40.0  0.0  0.0  60.0\n"
            "OBJECT STATUS\n"
            "# pt  seg  via   flag per object (1 = held from this point on)\n"
            "   1    1    0   0 0 0\n"
            "   2    2    0   0 0 0\n");
}

TEST(PointsFile, WritesStraightLinesWithTheirK) {
  Program p = parseProgram(kTwoBlocks, "p.pts");
  p.points[1].interp = 'L';
  const std::string head =
            "JOINT ANGLES\n"
            "# pt  seg  via  speed  accel     j1    j2     j3    j4   j5   j6  grip  J|L  k\n"
            "   1    1    0    9.0    1.0    0.0   0.0    0.0  90.0  0.0  0.0   0.0\n"
            "   2    2    0    9.0    1.0  -60.0  20.0  -60.0  40.0  0.0  0.0  60.0    L\n";
  EXPECT_EQ(writeProgram(p).substr(0, head.size()), head);
  p.points[1].line_steps = 7;
  const std::string t = writeProgram(p);
  EXPECT_NE(t.find("60.0    L  7\n"), std::string::npos) << t;
  EXPECT_EQ(parseProgram(t, "p.pts").points[1].line_steps, 7);
}

TEST(PointsFile, LoadsAFile) {
  TempDir dir;
  const std::string path = dir.write("two.pts", kTwoBlocks);
  const Program p = loadProgram(path);
  EXPECT_EQ(p.path, path);
  EXPECT_EQ(p.points.size(), 2u);
  const std::string missing = (dir.path() / "none.pts").string();
  EXPECT_EQ(inputErrorOf([&] { loadProgram(missing); }), missing + ": cannot read the file");
}

TEST(PointsFile, CheckedAgainstTheCellsObjects) {
  Cell cell;
  cell.path = "two-blocks.olp";
  cell.objects.resize(3);
  const Program p = parseProgram(kTwoBlocks, "two-blocks.pts");
  EXPECT_NO_THROW(checkProgramForCell(p, cell));
  cell.objects.resize(2);
  EXPECT_EQ(inputErrorOf([&] { checkProgramForCell(p, cell); }),
            "two-blocks.pts:8: OBJECT STATUS: expected 2 flags (one per object of "
            "two-blocks.olp), got 3");
  cell.objects.resize(1);
  cell.path.clear();
  EXPECT_EQ(inputErrorOf([&] { checkProgramForCell(p, cell); }),
            "two-blocks.pts:8: OBJECT STATUS: expected 1 flag (one per object of the cell), "
            "got 3");
  // A program without OBJECT STATUS holds nothing and fits any cell.
  Program none = p;
  none.held.clear();
  none.held_lines.clear();
  EXPECT_NO_THROW(checkProgramForCell(none, cell));
}

struct BrokenProgram {
  const char* what;
  std::string text;
  std::string error;
};
// Test names carry the case's name; this keeps ctest's listing to it too.
[[maybe_unused]] void PrintTo(const BrokenProgram& c, std::ostream* os) { *os << c.what; }

class BrokenPointsFile : public ::testing::TestWithParam<BrokenProgram> {};

TEST_P(BrokenPointsFile, IsAnInputErrorWithFileAndLine) {
  EXPECT_EQ(inputErrorOf([&] { parseProgram(GetParam().text, "bad.pts"); }), GetParam().error);
}

// A JOINT ANGLES record with the given numbering, at speed 9, high acceleration.
std::string pt(int n, int seg, int via) {
  return fmt::format("{} {} {} 9 1 0 0 0 0 0 0 0\n", n, seg, via);
}
const std::string kJa = "JOINT ANGLES\n";
const std::string kOs = "OBJECT STATUS\n";
const std::string kTwo = kJa + pt(1, 1, 0) + pt(2, 2, 0);  // lines 1-3

INSTANTIATE_TEST_SUITE_P(
    Table, BrokenPointsFile,
    ::testing::Values(
        BrokenProgram{"unknown_section", "POINTS\n1 1 0\n",
                      "bad.pts:1: unknown section 'POINTS' (the nearest known one is JOINT "
                      "ANGLES)"},
        BrokenProgram{"misspelt_section", kTwo + "OBJECT STATE\n",
                      "bad.pts:4: unknown section 'OBJECT STATE' (the nearest known one is "
                      "OBJECT STATUS)"},
        BrokenProgram{"missing_joint_angles", kOs + "1 1 0 0\n",
                      "bad.pts:2: missing section JOINT ANGLES"},
        BrokenProgram{"nul_in_a_field", kJa + std::string("1 1 0 9 1 0 0\0 0 0 0 0 0\n", 25),
                      "bad.pts:2: a NUL byte at column 14"},
        BrokenProgram{"not_utf8", kJa + "1 1 0 9 1 0 0 0 0 0 0 0 # caf\xe9\n",
                      "bad.pts:2: a byte that is not UTF-8 text (0xe9) at column 30"},
        BrokenProgram{"long_token", kJa + "1 1 0 9 1 " + std::string(200000, '7') + "x 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: j1: expected a number, got '" +
                          std::string(80, '7') + "...'"},
        // Joint values far beyond any joint's travel: `olp path` reported no motion at 1e308
        // and ran out of memory at 1e15.
        BrokenProgram{"huge_joint", kJa + "1 1 0 9 1 1e308 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: j1: expected a value within -1e6..1e6, got "
                      "1e308"},
        BrokenProgram{"large_joint", kJa + pt(1, 1, 0) + "2 2 0 9 1 0 0 1e15 0 0 0 0\n",
                      "bad.pts:3: JOINT ANGLES: j3: expected a value within -1e6..1e6, got "
                      "1e15"},
        BrokenProgram{"huge_grip", kJa + "1 1 0 9 1 0 0 0 0 0 0 1e300\n",
                      "bad.pts:2: JOINT ANGLES: grip: expected a value within -1e6..1e6, got "
                      "1e300"},
        BrokenProgram{"no_points", kJa, "bad.pts:1: JOINT ANGLES: expected at least one point"},
        BrokenProgram{"duplicate_section", kTwo + kJa + pt(1, 1, 0),
                      "bad.pts:4: duplicate section JOINT ANGLES"},
        BrokenProgram{"too_few_fields", kJa + "1 1 0 9 1 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: expected 12 to 14 fields (pt seg via speed accel "
                      "j1 j2 j3 j4 j5 j6 grip [J|L [k]]), got 11"},
        BrokenProgram{"too_many_fields", kJa + "1 1 0 9 1 0 0 0 0 0 0 0 L 4 x\n",
                      "bad.pts:2: JOINT ANGLES: expected 12 to 14 fields (pt seg via speed accel "
                      "j1 j2 j3 j4 j5 j6 grip [J|L [k]]), got 15"},
        BrokenProgram{"line_k_zero", kJa + pt(1, 1, 0) + "2 2 0 9 1 0 0 0 0 0 0 0 L 0\n",
                      "bad.pts:3: JOINT ANGLES: k: expected the number of intermediate positions "
                      "1..255, got '0'"},
        BrokenProgram{"line_k_256", kJa + pt(1, 1, 0) + "2 2 0 9 1 0 0 0 0 0 0 0 L 256\n",
                      "bad.pts:3: JOINT ANGLES: k: expected the number of intermediate positions "
                      "1..255, got '256'"},
        BrokenProgram{"line_k_fraction", kJa + pt(1, 1, 0) + "2 2 0 9 1 0 0 0 0 0 0 0 L 2.5\n",
                      "bad.pts:3: JOINT ANGLES: k: expected the number of intermediate positions "
                      "1..255, got '2.5'"},
        BrokenProgram{"line_k_after_j", kJa + pt(1, 1, 0) + "2 2 0 9 1 0 0 0 0 0 0 0 J 4\n",
                      "bad.pts:3: JOINT ANGLES: k: intermediate positions are for straight-line "
                      "(L) points only, got '4' after J"},
        BrokenProgram{"line_first_point", kJa + "1 1 0 9 1 0 0 0 0 0 0 0 L\n",
                      "bad.pts:2: JOINT ANGLES: point 1: a straight-line move (L) needs a point "
                      "before it to start from"},
        BrokenProgram{"line_to_via", kJa + pt(1, 1, 0) + "2 1 1 9 1 0 0 0 0 0 0 0 L\n" + pt(3, 2, 0),
                      "bad.pts:3: JOINT ANGLES: point 2: a straight-line move (L) must end at a "
                      "start/end point (via 0), got via 1"},
        BrokenProgram{"line_from_via",
                      kJa + pt(1, 1, 0) + pt(2, 1, 1) + "3 2 0 9 1 0 0 0 0 0 0 0 L\n",
                      "bad.pts:4: JOINT ANGLES: point 3: a straight-line move (L) must start at a "
                      "start/end point, but point 2 before it is a via point"},
        BrokenProgram{"point_numbers_skip", kJa + pt(1, 1, 0) + pt(3, 2, 0),
                      "bad.pts:3: JOINT ANGLES: expected point 2 next, got 3"},
        BrokenProgram{"point_numbers_start", kJa + pt(0, 1, 0),
                      "bad.pts:2: JOINT ANGLES: expected point 1 next, got 0"},
        BrokenProgram{"point_number_not_integer", kJa + "one 1 0 9 1 0 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: point number: expected an integer, got 'one'"},
        BrokenProgram{"speed_above_9", kJa + "1 1 0 10 1 0 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: speed: expected a level 0..9, got '10'"},
        BrokenProgram{"speed_negative", kJa + "1 1 0 -1 1 0 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: speed: expected a level 0..9, got '-1'"},
        BrokenProgram{"speed_fraction", kJa + "1 1 0 4.5 1 0 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: speed: expected a level 0..9, got '4.5'"},
        BrokenProgram{"accel_2", kJa + "1 1 0 9 2 0 0 0 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: accel: expected 0 (low) or 1 (high), got '2'"},
        BrokenProgram{"joint_not_number", kJa + "1 1 0 9 1 0 0 abc 0 0 0 0\n",
                      "bad.pts:2: JOINT ANGLES: j3: expected a number, got 'abc'"},
        BrokenProgram{"grip_negative", kJa + "1 1 0 9 1 0 0 0 0 0 0 -5\n",
                      "bad.pts:2: JOINT ANGLES: grip: the opening must not be negative, got -5"},
        BrokenProgram{"interpolation", kJa + "1 1 0 9 1 0 0 0 0 0 0 0 X\n",
                      "bad.pts:2: JOINT ANGLES: interpolation: expected J or L, got 'X'"},
        BrokenProgram{"first_point_via", kJa + pt(1, 1, 1) + pt(2, 2, 0),
                      "bad.pts:2: JOINT ANGLES: point 1 must be the start point (segment 1, via "
                      "0), got segment 1, via 1"},
        BrokenProgram{"first_point_segment", kJa + pt(1, 2, 0),
                      "bad.pts:2: JOINT ANGLES: point 1 must be the start point (segment 1, via "
                      "0), got segment 2, via 0"},
        BrokenProgram{"stop_segments_skip", kJa + pt(1, 1, 0) + pt(2, 3, 0),
                      "bad.pts:3: JOINT ANGLES: start/end point 2: expected segment 2 (start/end "
                      "points count the segments), got 3"},
        BrokenProgram{"stop_segments_repeat", kJa + pt(1, 1, 0) + pt(2, 1, 1) + pt(3, 1, 0),
                      "bad.pts:4: JOINT ANGLES: start/end point 3: expected segment 2 (start/end "
                      "points count the segments), got 1"},
        BrokenProgram{"via_segment", kJa + pt(1, 1, 0) + pt(2, 2, 1) + pt(3, 2, 0),
                      "bad.pts:3: JOINT ANGLES: via point 2: expected segment 1 (that of the "
                      "start/end point before it), got 2"},
        BrokenProgram{"via_numbers_skip",
                      kJa + pt(1, 1, 0) + pt(2, 1, 1) + pt(3, 1, 3) + pt(4, 2, 0),
                      "bad.pts:4: JOINT ANGLES: via point 3: expected via number 2, got 3"},
        BrokenProgram{"via_numbers_start", kJa + pt(1, 1, 0) + pt(2, 1, 2) + pt(3, 2, 0),
                      "bad.pts:3: JOINT ANGLES: via point 2: expected via number 1, got 2"},
        BrokenProgram{"via_negative", kJa + pt(1, 1, 0) + pt(2, 1, -1),
                      "bad.pts:3: JOINT ANGLES: point 2: via number must not be negative, got -1"},
        BrokenProgram{"last_point_via", kJa + pt(1, 1, 0) + pt(2, 1, 1),
                      "bad.pts:3: JOINT ANGLES: the last point 2 is a via point; a program ends "
                      "at a start/end point"},
        BrokenProgram{"status_fields", kTwo + kOs + "1 1\n",
                      "bad.pts:5: OBJECT STATUS: expected at least 3 fields (pt seg via flag...), "
                      "got 2"},
        BrokenProgram{"status_disagrees", kTwo + kOs + "1 1 0 0\n2 1 0 0\n",
                      "bad.pts:6: OBJECT STATUS: point 2: segment 1, via 0 disagree with JOINT "
                      "ANGLES (line 3: segment 2, via 0)"},
        BrokenProgram{"status_missing_record", kTwo + kOs + "1 1 0 0\n",
                      "bad.pts:4: OBJECT STATUS: expected 2 records (one per point), got 1"},
        BrokenProgram{"status_skips_a_point", kTwo + kOs + "2 2 0 0\n",
                      "bad.pts:5: OBJECT STATUS: expected point 1 next, got 2"},
        BrokenProgram{"status_extra_record", kTwo + kOs + "1 1 0 0\n2 2 0 0\n3 3 0 0\n",
                      "bad.pts:7: OBJECT STATUS: point 3 is not in JOINT ANGLES (2 points)"},
        BrokenProgram{"status_repeated_record", kTwo + kOs + "1 1 0 0\n1 1 0 0\n",
                      "bad.pts:6: OBJECT STATUS: expected point 2 next, got 1"},
        BrokenProgram{"status_flag", kTwo + kOs + "1 1 0 0 2\n2 2 0 0 0\n",
                      "bad.pts:5: OBJECT STATUS: flag for object 2: expected 0 or 1, got '2'"},
        BrokenProgram{"status_flag_count", kTwo + kOs + "1 1 0 0 0\n2 2 0 0\n",
                      "bad.pts:6: OBJECT STATUS: expected 2 flags (as on line 5), got 1"}),
    [](const ::testing::TestParamInfo<BrokenProgram>& info) {
      return std::string(info.param.what);
    });

}  // namespace
}  // namespace olp
