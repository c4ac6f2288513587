#include "tools/common.hpp"

#include <fmt/format.h>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/devices/device_io.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "robots/robots.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>

namespace olp::cli {

std::vector<double> parseList(const std::string& s, const std::string& what, size_t n) {
  auto v = parseNumberList(s);
  if (!v) throw InputError(fmt::format("{}: expected comma-separated numbers, got '{}'", what, s));
  if (n && v->size() != n)
    throw InputError(fmt::format("{}: expected {} values, got {}", what, n, v->size()));
  for (double x : *v)
    if (std::abs(x) > kMaxMagnitude)
      throw InputError(
          fmt::format("{}: expected values within -1e6..1e6, got {}", what, formatNumber(x)));
  return *v;
}

JointVector parseJoints(const std::string& s, const RobotModel& m) {
  auto v = parseList(s, "--joints", static_cast<size_t>(m.dof()));
  JointVector q(m.dof());
  for (int i = 0; i < m.dof(); ++i) q[i] = v[static_cast<size_t>(i)];
  return q;
}

std::string joinFixed(const std::vector<double>& v, int decimals) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + formatFixed(v[i], decimals);
  return out;
}

std::string joinFixed(const JointVector& v, int decimals) {
  return joinFixed(std::vector<double>(v.data(), v.data() + v.size()), decimals);
}

nlohmann::json poseJson(const Pose& X) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(X.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json pathJson(const Path& path, const Program& prog, const RobotModel& m,
                        const std::string& cell_name, const std::string& program_name) {
  nlohmann::json j;
  j["cell"] = cell_name;
  j["program"] = program_name;
  j["robot"] = m.name;
  j["cycle_time"] = path.cycleTime();
  j["segments"] = nlohmann::json::array();
  for (const auto& s : path.segments()) {
    const std::string lim = limitName(s, m);
    j["segments"].push_back(
        {{"index", s.index},
         {"from_point", s.from_point},
         {"to_point", s.to_point},
         {"via_points", s.via_points},
         {"t_start", s.t_start},
         {"t_end", s.t_end()},
         {"duration", s.duration},
         {"move", s.line ? "L" : "J"},
         {"line_steps", s.line ? nlohmann::json(s.line_steps) : nlohmann::json()},
         {"tool_deviation", s.tool_deviation},
         {"limiting_joint", lim.empty() ? nlohmann::json() : nlohmann::json(lim)},
         {"limited_by", s.limited_by == SegmentLimit::None ? nlohmann::json()
                                                           : nlohmann::json(name(s.limited_by))}});
  }
  j["points"] = nlohmann::json::array();
  for (int k = 0; k < path.pointCount(); ++k) {
    nlohmann::json pt = {{"point", prog.points[static_cast<size_t>(k)].number},
                         {"t_arrive", path.arrivalTime(k)}};
    // A Movemaster program's point names the line and command of its motion.
    if (static_cast<size_t>(k) < prog.commands.size())
      pt["line"] = prog.lines[static_cast<size_t>(k)], pt["command"] = prog.commands[static_cast<size_t>(k)];
    j["points"].push_back(pt);
  }
  return j;
}

Cell loadCellFile(const std::string& path) {
  return loadCell(path, [](const std::string& name, const std::string& cell_dir) {
    namespace fs = std::filesystem;
    // A relative .robot path is the cell's, as its mesh paths are; a model name is looked up
    // in the cell's folder, then among the built-in models.
    if (name.ends_with(".robot") && fs::path(name).is_relative() && !cell_dir.empty())
      return robots::loadModel((fs::path(cell_dir) / name).lexically_normal().string());
    return robots::loadModel(name, {fs::path(cell_dir)});
  });
}

const RobotInstance& requireRobot(const Cell& cell) {
  if (cell.robots.empty())
    throw InputError(cell.path, cell.last_line, "the cell has no robot (no ROBOT MODELS section)");
  return cell.robots.front();
}

Program loadProgramFor(const std::string& path, const Cell& cell, const RunOptions& run,
                       std::optional<DeviceRun>* device_run) {
  const std::string text = readTextFile(path);
  if (movemaster::isMovemasterFile(path, text)) {
    const movemaster::MovemasterProgram mm = movemaster::parseMovemaster(text, path);
    movemaster::InputSchedule inputs;
    movemaster::RunSettings s = run.settings;
    if (!run.inputs.empty()) {
      inputs = movemaster::loadInputs(run.inputs);
      s.io = &inputs;
    }
    // The cell's devices set the bits they are wired to (docs/devices.md); the inputs file
    // the others.
    std::optional<DeviceIo> devices;
    if (!cell.devices.empty()) {
      devices.emplace(cell, s.io);
      s.io = &*devices;
    }
    for (const std::string& n : mm.notes) fmt::print(stderr, "olp: note: {}\n", n);
    Program p = movemaster::runProgram(mm, cell, s);
    if (devices && device_run)
      *device_run = DeviceRun{devices->tally(p), devices->droppedFindings(),
                              vettedWorld(cell, devices->clock())};
    return p;
  }
  if (!run.inputs.empty())
    throw InputError(fmt::format("--inputs {}: input bits are for a Movemaster program (.mvm, "
                                 ".bas), and {} is a points file",
                                 run.inputs, path));
  Program p = parseProgram(text, path);
  checkProgramForCell(p, cell);
  return p;
}

void addDeviceRun(Report& r, const DeviceRun& d) {
  r.devices = d.tally;
  for (Finding f : d.findings) {
    for (const SegmentSummary& s : r.segments)
      if (f.t_worst >= s.t_start) f.segment = s.index;
    r.findings.push_back(std::move(f));
  }
  std::stable_sort(r.findings.begin(), r.findings.end(), [](const Finding& a, const Finding& b) {
    return a.t_start != b.t_start ? a.t_start < b.t_start : a.t_worst < b.t_worst;
  });
}

movemaster::Branches loadBranchesFor(const std::string& path, const Cell& cell,
                                     const RunOptions& run, int max_branches) {
  const std::string text = readTextFile(path);
  if (!movemaster::isMovemasterFile(path, text))
    throw InputError(fmt::format("--branches: {} is a points file, which has no input tests (a "
                                 "Movemaster program has: .mvm, .bas)",
                                 path));
  const movemaster::MovemasterProgram mm = movemaster::parseMovemaster(text, path);
  movemaster::InputSchedule inputs;
  movemaster::RunSettings s = run.settings;
  if (!run.inputs.empty()) {
    inputs = movemaster::loadInputs(run.inputs);
    s.io = &inputs;
  }
  for (const std::string& n : mm.notes) fmt::print(stderr, "olp: note: {}\n", n);
  return movemaster::runBranches(mm, cell, s, max_branches);
}

std::string worseVerdict(const std::string& a, const std::string& b) {
  auto rank = [](const std::string& v) { return v == "fail" ? 2 : v == "warn" ? 1 : 0; };
  return rank(b) > rank(a) ? b : a;
}

void addRunOptions(CLI::App& app, RunOptions& o) {
  movemaster::RunSettings& s = o.settings;
  app.add_option("--max-steps", s.max_steps,
                 "a Movemaster program: commands run before the run is a runaway (default 100000)")
      ->check(CLI::Range(1L, 100000000L));
  app.add_option("--max-time", s.max_time,
                 "a Movemaster program: seconds of robot time before the run is a runaway "
                 "(default 3600)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--inputs", o.inputs,
                 "a Movemaster program: input bits over time from FILE (lines 'TIME BIT=0|1 ...', "
                 "docs/movemaster.md); bits it does not give read 0");
}

void writeOutput(const std::string& out, const std::string& text) {
  writeOutputs({{out.empty() ? std::string("-") : out, text}});
}

void writeOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<OutputFile> files;
  for (const auto& [name, text] : outputs)
    if (!name.empty() && name != "-") files.push_back({name, text});
  writeFilesAtomically(files);
  for (const auto& [name, text] : outputs)
    if (name == "-") std::cout << text << std::flush;
}

bool flushStandardOutput() {
  std::cout.flush();
  const bool lost = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (lost) {
    const int err = errno;
    fmt::print(stderr, "olp: error while writing standard output{}\n",
               err ? fmt::format(" ({})", std::strerror(err)) : std::string());
  }
  return !lost;
}

}  // namespace olp::cli
