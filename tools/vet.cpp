// olp vet: will this path hit anything, come too close, miss a grasp? (docs/vetting.md)

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <cstdio>
#include <memory>
#include <optional>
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
                      const std::string& program_path, const VetOptions& o,
                      const vet::DeviceMotion* devices) {
  requireRobot(cell);
  vet::VetSettings s;
  if (devices) s.devices = *devices;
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

// olp vet --branches all: each outcome of the open input tests run and vetted.
template <typename Opts>
int vetBranches(const Opts& o) {
  const Cell cell = loadCellFile(o.cell);
  requireRobot(cell);
  const movemaster::Branches b = loadBranchesFor(o.program, cell, o.vet.run, o.max_branches);
  const size_t n = b.runs.size();
  std::string text, worst = "pass";
  nlohmann::json runs = nlohmann::json::array();
  std::optional<vet::VetResult> shown;  // the first run with the worst verdict, for --html
  size_t counts[3] = {0, 0, 0};
  for (size_t k = 0; k < n; ++k) {
    const movemaster::BranchRun& run = b.runs[k];
    vet::VetResult v = runVet(cell, run.trace, o.cell, o.program, o.vet);
    const std::string verdict = v.report.verdict();
    ++counts[verdict == "fail" ? 2 : verdict == "warn" ? 1 : 0];
    std::string outcomes;
    for (const std::string& s : run.outcomes) outcomes += "\n  " + s;
    text += fmt::format("run {} of {}: {}{}\n", k + 1, n,
                        run.outcomes.empty() ? "no open input test" : "outcomes:", outcomes);
    text += reportText(v.report) + "\n";
    runs.push_back({{"run", k + 1},
                    {"outcomes", run.outcomes},
                    {"verdict", verdict},
                    {"report", nlohmann::json::parse(reportJson(v.report))}});
    if (!shown || worseVerdict(worst, verdict) != worst) shown = std::move(v);
    worst = worseVerdict(worst, verdict);
  }
  // Outcomes not run leave the program's verdict unproven: a warning.
  const std::string program_verdict = b.left ? worseVerdict(worst, "warn") : worst;
  text += fmt::format("runs: {} ({} pass, {} warn, {} fail)\n", n, counts[0], counts[1], counts[2]);
  if (b.left)
    text += fmt::format("WARN {} outcome{} of open input tests not run: past --max-branches {}\n",
                        b.left, b.left == 1 ? "" : "s", o.max_branches);
  text += fmt::format("program verdict: {}\n", program_verdict);
  nlohmann::json j = {{"format", "olp-vet-branches"},
                      {"cell", o.cell},
                      {"program", o.program},
                      {"verdict", program_verdict},
                      {"runs", runs},
                      {"not_run", b.left}};
  writeOutputs(
      {{o.json, o.json.empty() ? std::string() : jsonText(j, 2) + "\n"},
       {o.html, o.html.empty() ? std::string() : pageHtml(cell, *shown, o.cell, o.program)}});
  if (o.json != "-" && o.html != "-") std::cout << text;
  if (program_verdict == "fail" || (o.vet.strict && program_verdict == "warn")) return kNegative;
  return kOk;
}

Command addVet(CLI::App& parent) {
  struct Opts {
    std::string cell, program, json, html, branches;
    int max_branches = 64;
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
  app->add_option("--branches", o->branches,
                  "a Movemaster program: 'all' runs and vets each outcome of every input test "
                  "that no input source decides (docs/movemaster.md): one verdict per run with "
                  "the outcomes that led to it; the program's verdict is the worst; --html shows "
                  "the first run with that verdict")
      ->check(CLI::IsMember({"all"}));
  app->add_option("--max-branches", o->max_branches,
                  "with --branches all: the most runs made (default 64); outcomes left over are "
                  "a warning")
      ->check(CLI::Range(1, 4096));
  return {app, [o]() {
            if (o->json == "-" && o->html == "-")
              throw InputError("--json - and --html - cannot both write to standard output");
            if (!o->branches.empty()) return vetBranches(*o);
            const Cell cell = loadCellFile(o->cell);
            std::optional<DeviceRun> devices;
            const Program prog = loadProgramFor(o->program, cell, o->vet.run, &devices);
            // A cell with devices is vetted as the world they make (docs/devices.md).
            const Cell& vetted = devices ? devices->world.cell : cell;
            vet::VetResult v = runVet(vetted, prog, o->cell, o->program, o->vet,
                                      devices ? &devices->world.devices : nullptr);
            if (devices) addDeviceRun(v.report, *devices);
            const Report& r = v.report;
            // All the outputs or none of them.
            writeOutputs({{o->json, o->json.empty() ? std::string() : reportJson(r)},
                          {o->html, o->html.empty() ? std::string() : pageHtml(vetted, v, o->cell, o->program)}});
            if (o->json != "-" && o->html != "-") std::cout << reportText(r);
            return vetExit(r, o->vet.strict);
          }};
}

}  // namespace olp::cli
