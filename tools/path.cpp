// olp path: the timed path of a program.

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/path/path.hpp"
#include "engine/scene/scene.hpp"
#include "engine/scene/viewer_assets.hpp"
#include "tools/common.hpp"
#include "tools/view.hpp"

namespace olp::cli {

Command addPath(CLI::App& parent) {
  struct Opts {
    std::string cell, program, csv, html;
    double fps = 30;
    bool json = false;
    RunOptions run;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "path", "The timed path: per segment its points, duration, move (J, or L with its k "
              "intermediate positions), the tool's largest distance from the straight line "
              "between the segment's ends, and the limiting joint; the cycle time; --csv writes "
              "one row per frame: t,j1..j6,grip");
  app->add_option("CELL", o->cell, "the workcell (.olp)")->required();
  app->add_option("PROGRAM", o->program, "the program (.pts, or a Movemaster program: .mvm, .bas)")
      ->required();
  app->add_option("--fps", o->fps, "frames per second of the --csv output (default 30)");
  app->add_option("--csv", o->csv, "write the sampled path to FILE ('-': standard output)");
  app->add_flag("--json", o->json, "machine-readable output on standard output");
  app->add_option("--html", o->html,
                  "write a self-contained HTML page with a 3D view that plays the path (WebGL) "
                  "to FILE ('-': standard output); the path is not vetted");
  addRunOptions(*app, o->run);
  return {app, [o]() {
            if (o->csv == "-" && o->html == "-")
              throw InputError("--csv - and --html - cannot both write to standard output");
            if (!(o->fps > 0 && o->fps <= 10000))
              throw InputError(fmt::format("--fps: expected a rate in (0, 10000], got {}", o->fps));
            const Cell cell = loadCellFile(o->cell);
            requireRobot(cell);
            const Program prog = loadProgramFor(o->program, cell, o->run);
            const RobotModel& m = cell.robots.front().model;
            const Path path = Path::build(cell.robots.front(), prog);

            // The outputs are made first and written all or none.
            std::string csv;
            if (!o->csv.empty()) {
              csv = "t,j1,j2,j3,j4,j5,j6,grip\n";
              // The rows are bounded, not the joint values: a million frames is over nine
              // hours at 30 fps.
              constexpr double kMaxFrames = 1e6;
              if (path.cycleTime() * o->fps > kMaxFrames)
                throw InputError(fmt::format(
                    "--csv: the path's {} s at {} fps are more than {:.0f} frames",
                    formatFixed(path.cycleTime(), 1), formatNumber(o->fps), kMaxFrames));
              auto row = [&](double t) {
                const JointVector q = path.q(t);
                csv += formatFixed(t, 4);
                for (int j = 0; j < 6; ++j) csv += "," + formatFixed(j < q.size() ? q[j] : 0.0, 4);
                csv += "," + formatFixed(path.grip(t), 4) + "\n";
              };
              // The frames of the 3D view's timeline (one rule for both).
              for (double t : scene::frameTimes(path.cycleTime(), o->fps, {})) row(t);
            }
            std::string html;
            if (!o->html.empty())
              html = scene::pathPage(sceneFor(cell, prog, o->cell, o->program),
                                     "olp path: " + o->program + " in " + o->cell);
            writeOutputs({{o->csv, csv}, {o->html, html}});
            if (o->csv == "-" || o->html == "-") return kOk;

            if (o->json) {
              nlohmann::json j = pathJson(path, prog, m, o->cell, o->program);
              if (prog.stop)
                j["stop"] = {{"kind", prog.stop->runaway ? "runaway" : "controller_error"},
                             {"line", prog.stop->line},
                             {"command", prog.stop->command},
                             {"message", prog.stop->message}};
              std::cout << jsonText(j, 2) << "\n";
              return kOk;
            }
            fmt::print("cell: {}\nprogram: {} ({} points, {} segments)\nrobot: {}\n", o->cell,
                       o->program, prog.points.size(), path.segments().size(), m.name);
            fmt::print("{:>7}  {:<12} {:>9} {:>9}  {:<7} {:>11}  {}\n", "segment", "points",
                       "start s", "length s", "move", "off line mm", "limited by");
            for (const auto& s : path.segments()) {
              std::string pts = fmt::format("{} -> {}", s.from_point, s.to_point);
              if (!s.via_points.empty()) pts += fmt::format(" ({} via)", s.via_points.size());
              const std::string lim = limitName(s, m);
              const std::string move = s.line ? fmt::format("L k {}", s.line_steps) : "J";
              fmt::print("{:>7}  {:<12} {:>9} {:>9}  {:<7} {:>11}  {}\n", s.index, pts,
                         formatFixed(s.t_start, 3), formatFixed(s.duration, 3), move,
                         formatFixed(s.tool_deviation, 2),
                         lim.empty() ? std::string("(no motion)")
                         : s.limited_by == SegmentLimit::Gripper
                             ? lim
                             : fmt::format("{} ({})", lim, name(s.limited_by)));
            }
            fmt::print("cycle time: {} s\n", formatFixed(path.cycleTime(), 3));
            // A Movemaster run that stopped early: the path is what ran before the stop.
            if (prog.stop)
              fmt::print("stopped: {}:{}: {}: {}: {}\n", o->program, prog.stop->line,
                         prog.stop->command,
                         prog.stop->runaway ? "the run does not end" : "the controller stops",
                         prog.stop->message);
            return kOk;
          }};
}

}  // namespace olp::cli
