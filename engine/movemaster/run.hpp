#pragma once
// Running a Movemaster program as the controller runs it (docs/movemaster.md, "Running a
// program"): one command at a time with the controller's state, each motion a point of a
// Program, so that the path and every check of vetting run on the trace unchanged.

#include <string>

#include "engine/cell/cell.hpp"
#include "engine/movemaster/io.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"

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

/// Gives each finding of a report on a run its program line and command (by the point it
/// concerns, else the end of its segment) and adds the run's stop as a finding
/// (`controller_error` or `runaway`, fail) at the end of the trace. No change for a `.pts`.
void annotateReport(Report& r, const Program& p);

}  // namespace olp::movemaster
