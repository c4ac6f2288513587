// olp export: the program as the robot's device code.

#include <fmt/format.h>

#include <memory>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "robots/robots.hpp"
#include "tools/common.hpp"

namespace olp::cli {

namespace {

// The robot runs the PD values rounded to 0.1: the exported code is read back, run and vetted,
// and each place where it comes closer to something than the program did, by more than the
// cell's tolerance, is a warning on standard error (docs/movemaster.md, "Round trip").
template <typename Opts>
void warnRounding(const Cell& cell, const Report& original, const std::string& code,
                  const Opts& o) {
  const std::string name = o.out.empty() || o.out == "-" ? std::string("the exported code") : o.out;
  Program rounded;
  try {
    rounded = movemaster::runProgram(movemaster::parseMovemaster(code, name), cell,
                                     o.vet.run.settings);
  } catch (const InputError& e) {
    fmt::print(stderr, "olp: warning: the exported code does not read back: {}\n", e.what());
    return;
  }
  if (rounded.stop) {
    fmt::print(stderr, "olp: warning: the exported code, rounded to 0.1, stops the controller: {}\n",
               rounded.stop->message);
    return;
  }
  const double tolerance = cell.checks.tolerance;
  const Report r = runVet(cell, rounded, o.cell, name, o.vet).report;
  for (const std::string& w : movemaster::roundingCloser(original, r, tolerance))
    fmt::print(stderr, "olp: warning: the exported code as the robot runs it (PD values rounded "
                       "to 0.1) comes closer than the program, by more than the tolerance {} mm: "
                       "{}\n",
               formatNumber(tolerance), w);
}

}  // namespace

Command addExport(CLI::App& parent) {
  struct Opts {
    std::string cell, program, dialect, out;
    bool vias_as_stops = false;
    bool force = false;
    VetOptions vet;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "export", "Vet the program, then write it as device code in dialect D (rvm1-basic, "
                "movemaster); a program whose verdict is fail is refused unless --force; the file "
                "is written whole or not at all; the code is read back and vetted as the robot runs "
                "it (PD values rounded to 0.1), with a warning wherever it comes closer to "
                "something than the program by more than the tolerance");
  app->add_option("CELL", o->cell, "the workcell (.olp)")->required();
  app->add_option("PROGRAM", o->program, "the program (.pts, or a Movemaster program: .mvm, .bas)")->required();
  app->add_option("--dialect", o->dialect, "rvm1-basic or movemaster")->required();
  app->add_option("-o,--output", o->out, "output file ('-' or none: standard output)");
  app->add_flag("--force", o->force, "write the code even when vetting fails");
  addVetOptions(*app, o->vet);
  app->add_flag("--vias-as-stops", o->vias_as_stops,
                "export via points as ordinary stops (instead of one MC through a segment's via points)");
  return {app, [o]() {
            const Cell cell = loadCellFile(o->cell);
            requireRobot(cell);
            const Program prog = loadProgramFor(o->program, cell, o->vet.run);
            const Report r = runVet(cell, prog, o->cell, o->program, o->vet).report;
            const int verdict = vetExit(r, o->vet.strict);
            if (verdict != kOk) {
              for (const Finding& f : r.findings)
                fmt::print(stderr, "olp: {} {}: {}\n", label(f.severity), name(f.kind), f.message);
              if (!o->force) {
                fmt::print(stderr, "olp: vetting says {}: nothing written (--force writes anyway)\n",
                           r.verdict());
                return kNegative;
              }
            }
            robots::ExportOptions eo;
            eo.vias_as_stops = o->vias_as_stops;
            const std::string code = robots::exportProgram(cell.robots.front(), prog, o->dialect, eo);
            warnRounding(cell, r, code, *o);
            writeOutput(o->out, code);
            return kOk;
          }};
}

}  // namespace olp::cli
