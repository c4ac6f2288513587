// olp vet: will this path hit anything, come too close, miss a grasp? (docs/vetting.md)

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <cstdio>
#include <memory>
#include <thread>
#include <unistd.h>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/scene/html.hpp"
#include "engine/viewer/viewer_assets.hpp"
#include "engine/vet/vet.hpp"
#include "tools/common.hpp"
#include "tools/view.hpp"

namespace olp::cli {

void addVetOptions(CLI::App& app, VetOptions& o) {
  app.add_option("--clearance", o.clearance,
                 "near-miss distance in mm (default: the cell's CHECKS clearance, else 5)");
  app.add_flag("--strict", o.strict, "exit 1 on warnings too");
  app.add_flag("--no-physics", o.no_physics,
               "skip settling released parts under gravity (no placement_drift, dropped or "
               "disturbed checks; same as CHECKS physics off)");
  app.add_option("--jobs", o.jobs,
                 "threads that sweep stretches of the path at once (default: the number of "
                 "cores); the report is the same for any number")
      ->check(CLI::Range(1u, 256u));
  addRunOptions(app, o.run);
}

vet::VetResult runVet(const Cell& cell, const Program& prog, const std::string& cell_path,
                      const std::string& program_path, const VetOptions& o) {
  requireRobot(cell);
  vet::VetSettings s;
  s.checks = cell.checks;
  if (o.clearance) vet::overrideClearance(s, *o.clearance, "--clearance");
  if (o.no_physics) s.checks.physics = false;
  s.jobs = static_cast<int>(o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency()));
  // Progress on a terminal only: "physics 12.3 / 60.8 s", rewritten in place.
  const bool tty = isatty(STDERR_FILENO);
  if (tty)
    s.progress = [last = std::string(), shown = -1.0](const char* stage, double t,
                                                        double T) mutable {
      if (last == stage && t < shown + 1.0) return;  // a line a simulated second at most
      last = stage, shown = t;
      fmt::print(stderr, "\r\033[Kvetting: {} {:.1f} / {:.1f} s", stage, t, T);
      std::fflush(stderr);
    };
  vet::VetResult r = vet::vetProgramTraced(cell, prog, s, cell_path, program_path);
  if (tty) fmt::print(stderr, "\r\033[K");
  movemaster::annotateReport(r.report, prog);  // a Movemaster program's lines and stop
  return r;
}

int vetExit(const Report& r, bool strict) {
  return r.passes(strict) ? kOk : kNegative;
}

namespace {

// The page: the report with the 3D view of the same run at its top.
std::string pageHtml(const Cell& cell, const vet::VetResult& v, const std::string& cell_name,
                 const std::string& program_name) {
  HtmlSettings hs;
  hs.view = scene::viewerSection(sceneFor(cell, v, cell_name, program_name));
  return reportHtml(v.report, v.trace, hs);
}

}  // namespace

Command addVet(CLI::App& parent) {
  struct Opts {
    std::string cell, program, json, html;
    VetOptions vet;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "vet", "Vet a program before download: collisions, near misses, self-collisions, joint "
             "ranges along the spline, unreachable points and grasps, along the continuous path, "
             "and how released parts settle under gravity. "
             "Exit 0 pass, 1 findings (fail, or warn with --strict)");
  app->add_option("CELL", o->cell, "the workcell (.olp)")->required();
  app->add_option("PROGRAM", o->program, "the program (.pts, or a Movemaster program: .mvm, .bas)")->required();
  addVetOptions(*app, o->vet);
  app->add_option("--json", o->json, "write the JSON report to FILE ('-': standard output)");
  app->add_option("--html", o->html,
                  "write the report to FILE as one self-contained HTML page: a 3D view that "
                  "plays the program (WebGL), the clearance chart and flat views of the cell "
                  "('-': standard output)");
  return {app, [o]() {
            if (o->json == "-" && o->html == "-")
              throw InputError("--json - and --html - cannot both write to standard output");
            const Cell cell = loadCellFile(o->cell);
            const Program prog = loadProgramFor(o->program, cell, o->vet.run);
            const vet::VetResult v = runVet(cell, prog, o->cell, o->program, o->vet);
            const Report& r = v.report;
            // All the outputs or none of them.
            writeOutputs({{o->json, o->json.empty() ? std::string() : reportJson(r)},
                          {o->html, o->html.empty() ? std::string() : pageHtml(cell, v, o->cell, o->program)}});
            if (o->json != "-" && o->html != "-") std::cout << reportText(r);
            return vetExit(r, o->vet.strict);
          }};
}

}  // namespace olp::cli
