#pragma once
// Running a Movemaster program as the controller runs it (docs/movemaster.md, "Running a
// program"): one command at a time with the controller's state, each motion a point of a
// Program, so that the path and every check of vetting run on the trace unchanged.

#include <memory>
#include <optional>
#include <string>

#include "engine/cell/cell.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"
#include "robots/robots.hpp"

namespace olp::movemaster {

struct RunSettings {
  long max_steps = 100000;  ///< commands run before the run is a runaway
  double max_time = 3600;   ///< s of robot time before the run is a runaway
};

/// The trace of a run of `prog` by the cell's first robot: one point per motion (a joint move,
/// a straight line with its k, the hand opening or closing in place, a dwell), each tagged
/// with its line and command (Program::lines, Program::commands), OBJECT STATUS flags from the
/// grasps the hand makes (docs/movemaster.md, "The hand"), and Program::stop where the
/// controller would stop or the run passes its bounds. Throws InputError for a cell without a
/// robot.
Program runProgram(const MovemasterProgram& prog, const Cell& cell, const RunSettings& s = {});

/// Reads and runs a Movemaster program file in the cell (parseMovemaster, runProgram).
Program loadAndRun(const std::string& path, const Cell& cell, const RunSettings& s = {});

/// The controller taking commands one at a time as they come, its state kept between them
/// (the controller twin, docs/send.md): the same controller as runProgram's. Commands that
/// start a stored line are store()d; every other is execute()d.
class Interpreter {
 public:
  /// Throws InputError for a cell without a robot.
  explicit Interpreter(const Cell& cell, const RunSettings& s = {});
  ~Interpreter();
  Interpreter(const Interpreter&) = delete;
  Interpreter& operator=(const Interpreter&) = delete;

  /// Stores a numbered line (Statement::number > 0), replacing a line of the same number.
  void store(Statement st);
  /// NW: clears the stored program.
  void clearProgram();
  /// Runs one direct command (RN runs the stored lines; queries change nothing); where the
  /// controller stops, what runProgram would record as Program::stop. `st` need not outlive
  /// the call.
  std::optional<ProgramStop> execute(const Statement& st);

  /// The stored line `number`, or nullptr.
  const Statement* storedLine(int number) const;
  /// Where the arm is, in the controller's coordinates; nullopt before its first absolute move.
  std::optional<robots::ControllerPosition> where() const;
  /// Position a (1..629), or nullopt where it is not defined.
  std::optional<robots::ControllerPosition> position(int a) const;
  int counter(int c) const;  ///< counter c, 1..99
  int internalRegister() const;
  bool handClosed() const;
  /// Seconds of robot time run so far.
  double robotTime() const;
  /// The motion so far, one point per motion as runProgram traces it.
  const Program& trace() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Gives each finding of a report on a run its program line and command (by the point it
/// concerns, else the end of its segment) and adds the run's stop as a finding
/// (`controller_error` or `runaway`, fail) at the end of the trace. No change for a `.pts`.
void annotateReport(Report& r, const Program& p);

}  // namespace olp::movemaster
