#pragma once
// The program (formats.md, `.pts`): the robot's points and which objects the hand holds.

#include <array>
#include <string>
#include <vector>

namespace olp {

struct ProgramPoint {
  int number = 0;   ///< 1, 2, 3 ... in order
  int segment = 0;  ///< S/E point k carries k; a via point the number of the segment it lies in
  int via = 0;      ///< 0: start/end point (the robot rests); 1, 2 ...: via points
  int speed = 9;    ///< speed level 0..9 of the move to this point
  bool accel_high = true;  ///< acceleration flag 1 (H) or 0 (L) of the move to this point
  std::array<double, 6> joints{};  ///< j1..j6 (joints a robot lacks are 0)
  double grip = 0;  ///< gripper opening, mm
  char interp = 'J';  ///< J: joint interpolation; L: straight line (reserved)

  bool isStop() const { return via == 0; }
};

struct Program {
  std::string path;  ///< the file it was read from
  std::vector<ProgramPoint> points;
  /// OBJECT STATUS: held[k][i] is object i+1's flag at point k+1 (empty when the section is
  /// absent: nothing is ever held).
  std::vector<std::vector<bool>> held;
  /// The line each point's JOINT ANGLES record stood on (for messages), 0 when built in code.
  std::vector<int> lines;
  /// The line each OBJECT STATUS record stood on, parallel to `held` (0 when built in code).
  std::vector<int> held_lines;
};

}  // namespace olp
