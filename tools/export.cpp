// olp export: the program as the robot's device code.

#include <fmt/format.h>

#include <memory>

#include "engine/core/error.hpp"
#include "robots/robots.hpp"
#include "tools/common.hpp"

namespace olp::cli {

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
                "is written whole or not at all");
  app->add_option("CELL", o->cell, "the workcell (.olp)")->required();
  app->add_option("PROGRAM", o->program, "the program (.pts, or a Movemaster program: .mvm, .bas)")->required();
  app->add_option("--dialect", o->dialect, "rvm1-basic or movemaster")->required();
  app->add_option("-o,--output", o->out, "output file ('-' or none: standard output)");
  app->add_flag("--force", o->force, "write the code even when vetting fails");
  addVetOptions(*app, o->vet);
  app->add_flag("--vias-as-stops", o->vias_as_stops,
                "export via points as ordinary stops (the RV-M1 cannot pass through via points)");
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
            writeOutput(o->out, robots::exportProgram(cell.robots.front(), prog, o->dialect, eo));
            return kOk;
          }};
}

}  // namespace olp::cli
