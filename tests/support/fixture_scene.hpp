#pragma once
// A small failing scene several tests share: a held block set down onto a fixture pin
// (a collision of block and pin), in the cell and program files' own text.

namespace olp::test {

inline constexpr const char* kFixtureCell = R"(# a held block set down onto a fixture pin
ROBOT MODELS
1 RVM1
ROBOT POSITIONS
1 BS 0.0 0.0 0.0 90.0 0.0 0.0
OBJECT GEOMETRY
1 box 600 500 20
2 box 30 30 30
3 cylinder 4 8
OBJECT NAMES
1 table
2 block
3 pin
OBJECT PHYSICS
1 fixed
2 free friction 0.5
3 fixed
OBJECT POSITIONS
1 0 250 -20 0 0 0
2 -120 280 0 0 0 0
3 120 280 0 0 0 0
FLOOR
-20
CHECKS
clearance 5
tolerance 0.1
grasp_tolerance 1
)";

inline constexpr const char* kFixtureProgram = R"(JOINT ANGLES
   1   1   0     7     1    0.000000   37.563866  -88.036519   50.472653    0.000000    0.000000   60.0
   2   2   0     7     1   23.198591   26.597594  -86.146820   59.549226   23.198591    0.000000   60.0
   3   3   0     3     0   23.198591    9.899371  -78.509819   68.610447   23.198591    0.000000   60.0
   4   4   0     3     0   23.198591    9.899371  -78.509819   68.610447   23.198591    0.000000   30.0
   5   5   0     3     0   23.198591   26.597594  -86.146820   59.549226   23.198591    0.000000   30.0
   6   6   0     7     1  -23.198591   26.597594  -86.146820   59.549226  -23.198591    0.000000   30.0
   7   7   0     3     0  -23.198591    9.899371  -78.509819   68.610447  -23.198591    0.000000   30.0
   8   8   0     3     0  -23.198591    9.899371  -78.509819   68.610447  -23.198591    0.000000   60.0
   9   9   0     3     0  -23.198591   26.597594  -86.146820   59.549226  -23.198591    0.000000   60.0
  10  10   0     7     1    0.000000   37.563866  -88.036519   50.472653    0.000000    0.000000   60.0
OBJECT STATUS
   1   1   0   0 0 0
   2   2   0   0 0 0
   3   3   0   0 0 0
   4   4   0   0 1 0
   5   5   0   0 1 0
   6   6   0   0 1 0
   7   7   0   0 1 0
   8   8   0   0 0 0
   9   9   0   0 0 0
  10  10   0   0 0 0
)";

}  // namespace olp::test
