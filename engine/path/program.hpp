#pragma once
// The program (docs/formats.md, `.pts`): the robot's points and which objects the hand holds.

#include <array>
#include <optional>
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
  char interp = 'J';  ///< J: joint interpolation; L: a straight line of the tool point from
                      ///< the point before (docs/paths.md)
  /// For an L point, the number k of intermediate positions the controller is told
  /// (1 .. kMaxLineSteps); 0: olp chooses the smallest that keeps the tool within
  /// kLineTolerance of the line.
  int line_steps = 0;
  /// s the robot waits at this point after arriving, before the next move (the controller's
  /// TI; 0 in a `.pts`): the segment to it lasts at least this long.
  double dwell = 0;

  static constexpr int kMaxLineSteps = 255;
  static constexpr double kLineTolerance = 0.5;  ///< mm

  bool isStop() const { return via == 0; }
  bool isLine() const { return interp == 'L'; }
};

/// Where a run of robot code stopped before its end (docs/movemaster.md): an error the
/// controller would stop on, or a run past its bounds.
struct ProgramStop {
  bool runaway = false;  ///< past --max-steps or --max-time; else a controller error
  int line = 0;          ///< the line of the program file
  std::string command;   ///< its text
  std::string message;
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
  /// A program run from robot code (docs/movemaster.md): the command of each point, parallel
  /// to `lines` (empty for a `.pts`), and where the run stopped early, if it did.
  std::vector<std::string> commands;
  std::optional<ProgramStop> stop;
};

/// Why the point at `index` (0-based) cannot be reached by a straight-line move, or "" when
/// it can: a line runs from one start/end point to the next, with no via point on either end.
/// The points file's reader and the path both hold programs to it; a program editor marks a
/// point as a line by setting its `interp` to 'L' (and `line_steps` to 0 or its own k) where
/// this is empty.
inline std::string lineMoveProblem(const Program& p, size_t index) {
  const ProgramPoint& pt = p.points[index];
  const std::string name = "point " + std::to_string(pt.number);
  if (pt.line_steps < 0 || pt.line_steps > ProgramPoint::kMaxLineSteps)
    return name + ": k (intermediate positions of a line) must be 1.." +
           std::to_string(ProgramPoint::kMaxLineSteps) + ", got " + std::to_string(pt.line_steps);
  if (!pt.isLine()) {
    if (pt.line_steps != 0)
      return name + ": k (intermediate positions) is for straight-line (L) points only";
    return "";
  }
  if (index == 0) return name + ": a straight-line move (L) needs a point before it to start from";
  if (!pt.isStop())
    return name + ": a straight-line move (L) must end at a start/end point (via 0), got via " +
           std::to_string(pt.via);
  if (!p.points[index - 1].isStop())
    return name + ": a straight-line move (L) must start at a start/end point, but point " +
           std::to_string(p.points[index - 1].number) + " before it is a via point";
  return "";
}

}  // namespace olp
