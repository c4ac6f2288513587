#pragma once
// What the subcommands share: exit codes, argument parsing, output helpers.

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/devices/vetted_world.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/path.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"
#include "engine/robot/robot_model.hpp"
#include "engine/vet/trace.hpp"

namespace olp::cli {

enum Exit : int { kOk = 0, kNegative = 1, kBadInput = 2, kInternal = 3 };

/// A subcommand's action; it returns the exit status. Errors are thrown (InputError -> 2).
using Action = std::function<int()>;

/// Registers a subcommand: `setup` adds its options, returns the action to run.
struct Command {
  CLI::App* app = nullptr;
  Action run;
};

Command addFk(CLI::App& app);
Command addIk(CLI::App& app);
Command addInfo(CLI::App& app);
Command addPath(CLI::App& app);
Command addExport(CLI::App& app);
Command addVet(CLI::App& app);
Command addRegress(CLI::App& app);
Command addStudio(CLI::App& app);
Command addSend(CLI::App& app);
Command addController(CLI::App& app);

/// How a Movemaster program runs: its bounds and where its input bits come from.
struct RunOptions {
  movemaster::RunSettings settings;  ///< --max-steps, --max-time
  std::string inputs;                ///< --inputs FILE: input bits over time ("" none)
};

/// The vetting options `vet` and `export` share.
struct VetOptions {
  std::optional<double> clearance;
  bool strict = false;
  bool no_physics = false;  ///< --no-physics: no settling after release
  unsigned jobs = 0;        ///< --jobs: threads that sweep a window's pairs (0: the cores)
  RunOptions run;  ///< a Movemaster program's bounds and inputs
};
void addVetOptions(CLI::App& app, VetOptions& o);
/// Vets a program read from `program_path` in the cell read from `cell_path` (the names
/// the report gives them), with the options applied to the cell's CHECKS.
/// `devices`: what the cell's devices add to the world (DeviceRun::world), or null.
vet::VetResult runVet(const Cell& cell, const Program& prog, const std::string& cell_path,
                      const std::string& program_path, const VetOptions& o,
                      const vet::DeviceMotion* devices = nullptr);
/// 0 for a pass (or warnings without strict), 1 otherwise.
int vetExit(const Report& r, bool strict);

/// Reads a cell, its robots' models looked up in the cell's folder and then among the built-in
/// models (a relative .robot path is taken from the cell's folder, as mesh paths are).
Cell loadCellFile(const std::string& path);
/// The cell's first robot; an input error at the cell's last line when it has none.
const RobotInstance& requireRobot(const Cell& cell);
/// What a cell's devices did in a Movemaster run (docs/devices.md): the parts' tally and a
/// `dropped` finding for each part that went off a belt's end.
struct DeviceRun {
  DeviceTally tally;
  std::vector<Finding> findings;
  /// The cell as vetted: the feeders' copies and the devices' boxes its objects, the parts'
  /// tracks (docs/devices.md, "The vetted world").
  VettedWorld world;
};
/// Adds a device run to a program's report: the tally, and the findings, each in the segment
/// of its moment, all in time order.
void addDeviceRun(Report& r, const DeviceRun& d);
/// Reads a program and checks it against the cell (one OBJECT STATUS flag per object): a
/// `.pts`, or a Movemaster program (docs/movemaster.md), told by its extension or content,
/// run in the cell within `run`'s bounds, its input bits from `run.inputs`, into the trace
/// the path and vetting take. `--inputs` with a `.pts` is an input error. For a Movemaster
/// program on a cell with devices, `devices` (when given) gets what they did in the run.
Program loadProgramFor(const std::string& path, const Cell& cell, const RunOptions& run = {},
                       std::optional<DeviceRun>* devices = nullptr);
/// Each outcome of a Movemaster program's open input tests run, up to `max_branches` runs
/// (movemaster::runBranches), its inputs from `run.inputs`. A `.pts` is an input error.
movemaster::Branches loadBranchesFor(const std::string& path, const Cell& cell,
                                     const RunOptions& run, int max_branches);
/// "pass" < "warn" < "fail": the worse of two verdicts.
std::string worseVerdict(const std::string& a, const std::string& b);
/// --max-steps, --max-time and --inputs (a Movemaster program's bounds and inputs).
void addRunOptions(CLI::App& app, RunOptions& o);

/// Writes `text` to `out` ("-" or "" = standard output), whole or not at all.
void writeOutput(const std::string& out, const std::string& text);
/// Writes a command's outputs all or none (writeFilesAtomically); those named "-" go to
/// standard output, after the files, in order. Outputs named "" are skipped.
void writeOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

/// Flushes standard output; false (with a message on standard error) if anything written to it
/// was lost (`> /dev/full`, a closed pipe).
bool flushStandardOutput();

/// Parses "a,b,c" into n numbers (n = 0: any count), each within +-kMaxMagnitude; `what` names
/// the option in errors.
std::vector<double> parseList(const std::string& s, const std::string& what, size_t n = 0);

/// Joint values for a model from "J1,J2,...": exactly dof values.
JointVector parseJoints(const std::string& s, const RobotModel& m);

/// "0.0, 589.0, 300.0" with `decimals` decimals.
std::string joinFixed(const std::vector<double>& v, int decimals);
std::string joinFixed(const JointVector& v, int decimals);

nlohmann::json poseJson(const Pose& X);

/// The timed path as `olp path --json` writes it.
nlohmann::json pathJson(const Path& path, const Program& prog, const RobotModel& m,
                        const std::string& cell_name, const std::string& program_name);

}  // namespace olp::cli
