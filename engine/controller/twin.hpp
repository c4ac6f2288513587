#pragma once
// The RV-M1 controller's side of the line (docs/send.md, "The controller twin"): a line in, the
// controller's answers out. Each command line is read by the Movemaster reader and run by the
// Movemaster interpreter, whose state persists from line to line; the queries are answered in
// the controller's formats; an error puts the controller in its error state until RS.

#include <string>
#include <string_view>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/movemaster/run.hpp"

namespace olp::controller {

/// Faults a twin plays on purpose, for testing senders. Counts start at 1; 0 is never.
struct TwinFaults {
  long fail_at = 0;        ///< the N-th command run (not a query, not RS) raises error mode II
  long drop_answer = 0;    ///< the N-th answer is never sent
  long garble_answer = 0;  ///< the N-th answer is sent as noise
};

/// The controller's error state, as ER answers it.
enum class ErrorMode : int {
  None = 0,
  I = 1,   ///< a line the controller cannot read: an unknown command, a bad operand, noise
  II = 2,  ///< a command that cannot run: an undefined position, one out of reach, ...
};

/// What one line did.
struct LineResult {
  std::vector<std::string> answers;  ///< lines to send back, without their CR LF
  bool ran = false;                  ///< a command that was run or stored (not a query, RS)
  bool moved = false;                ///< the arm moved
  double robot_time = 0;             ///< s of robot time the command took
  std::string note;                  ///< for the twin's log: what happened, errors included
};

class Twin {
 public:
  /// A twin of the cell's first robot's controller; each command (an RN included) stops as a
  /// runaway after `max_steps` commands. Throws InputError without a robot.
  explicit Twin(const Cell& cell, const TwinFaults& faults = {}, long max_steps = 100000);

  /// One line as received, its CR or LF taken off. Never throws for what is on the line.
  LineResult receive(std::string_view line);

  ErrorMode errorMode() const { return mode_; }
  const movemaster::Interpreter& interpreter() const { return interp_; }
  long commandsRun() const { return commands_; }
  long linesReceived() const { return lines_; }

 private:
  void answer(LineResult& r, std::string text);
  void raise(LineResult& r, ErrorMode m, const std::string& why);

  movemaster::Interpreter interp_;
  TwinFaults faults_;
  ErrorMode mode_ = ErrorMode::None;
  long lines_ = 0, commands_ = 0, answers_ = 0;
};

/// "+250.0,+0.0,+300.0,-90.0,+0.0": a position as WH and PR write it.
std::string formatPosition(const robots::ControllerPosition& p);

}  // namespace olp::controller
