#pragma once
// Running a Movemaster program as the controller runs it (docs/movemaster.md, "Running a
// program"): one command at a time with the controller's state, each motion a point of a
// Program, so that the path and every check of vetting run on the trace unchanged.

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "engine/cell/cell.hpp"
#include "engine/movemaster/io.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"
#include "robots/robots.hpp"

namespace olp::movemaster {

struct RunSettings {
  long max_steps = 100000;  ///< commands run before the run is a runaway
  double max_time = 3600;   ///< s of robot time before the run is a runaway
  /// Where the input bits come from and the output bits go (engine/movemaster/io.hpp); none:
  /// every input bit is open and reads 0. Not owned; it outlives the run.
  IoSource* io = nullptr;
};

/// The trace of a run of `prog` by the cell's first robot: one point per motion (a joint move,
/// a straight line with its k, the hand opening or closing in place, a dwell), each tagged
/// with its line and command (Program::lines, Program::commands), OBJECT STATUS flags from the
/// grasps the hand makes (docs/movemaster.md, "The hand"), and Program::stop where the
/// controller would stop or the run passes its bounds. Throws InputError for a cell without a
/// robot.
Program runProgram(const MovemasterProgram& prog, const Cell& cell, const RunSettings& s = {});

/// One run of `--branches all`: its trace and the outcome of each open input test (one that
/// tests input bits no source gives: TB, or EQ NE LG SM on the port ID or IN read) that led to
/// it, in the order the run met them: "p.mvm:7: TB +1, 100: input bit 1 on".
struct BranchRun {
  Program trace;
  std::vector<std::string> outcomes;
};

struct Branches {
  std::vector<BranchRun> runs;
  size_t left = 0;  ///< outcomes met and not run: past `max_branches`
};

/// Runs `prog` once for each outcome of its open input tests, up to `max_branches` runs
/// (docs/movemaster.md, "Branches"): an open input bit holds one value for a whole run, and
/// each test that its values can make come out either way gives two runs. The first run is
/// runProgram's (every open bit 0). Throws as runProgram does.
Branches runBranches(const MovemasterProgram& prog, const Cell& cell, const RunSettings& s,
                     int max_branches);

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
  /// The grip flag GF set (0 open, 1 closed), which PD stores with a position.
  int gripFlag() const;
  /// The flag stored with position a (PD: the grip flag; HE: the hand's state), or -1 where
  /// the position is not defined.
  int positionFlag(int a) const;
  /// GP's grip pressure: the starting and the retained force (0..15) and the time the
  /// starting force holds (0..99, in 0.1 s).
  std::array<int, 3> gripPressure() const;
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

/// Where the run of exported device code (its PD values rounded to 0.1 mm and 0.1 deg) comes
/// closer to something than the program it was exported from, by more than `tolerance` mm
/// (docs/movemaster.md, "Round trip"): one line each, "segment 2 (points 2 -> 3):
/// rvm1.finger_left / block_b, 5.08 mm -> 4.78 mm". The segments are compared one to one where
/// both reports have as many, else the closest approach of the whole run; a segment with
/// nothing within reach counts as infinitely clear.
std::vector<std::string> roundingCloser(const Report& original, const Report& rounded,
                                        double tolerance);

}  // namespace olp::movemaster
