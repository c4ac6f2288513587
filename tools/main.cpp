// olp: off-line programming and path vetting for robot workcells.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <vector>

#include "engine/core/error.hpp"
#include "tools/common.hpp"

int main(int argc, char** argv) {
  using namespace olp::cli;
  CLI::App app{"olp: off-line programming and path vetting for robot workcells (RV-M1)"};
  app.set_version_flag("--version", std::string("olp ") + OLP_VERSION);
  app.require_subcommand(1);
  std::vector<Command> commands = {addFk(app),   addIk(app),    addInfo(app),
                                   addPath(app), addExport(app), addVet(app),
                                   addRegress(app), addStudio(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "olp: {}\n", e.what());
    fmt::print(stderr, "Run 'olp --help' or 'olp COMMAND --help' for usage.\n");
    return kBadInput;
  }
  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const olp::InputError& e) {
    fmt::print(stderr, "olp: {}\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "olp: internal error: {}\n", e.what());
    return kInternal;
  }
  return kInternal;
}
