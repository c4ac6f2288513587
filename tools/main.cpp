// olp: off-line programming and path vetting for robot workcells.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string_view>
#include <system_error>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "tools/common.hpp"

int main(int argc, char** argv) {
  using namespace olp::cli;
  CLI::App app{"olp: off-line programming and path vetting for robot workcells (RV-M1)"};
  app.set_version_flag("--version", std::string("olp ") + OLP_VERSION);
  app.require_subcommand(1);
  std::vector<Command> commands = {addFk(app),   addIk(app),    addInfo(app),
                                   addPath(app), addExport(app), addVet(app),
                                   addRegress(app), addStudio(app),
                                   addSend(app), addController(app)};
  // CLI11 takes a word that names no subcommand for a stray argument and then says only that
  // a subcommand is required: name the word and the nearest subcommand instead.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string_view> names;
    for (const Command& c : commands) names.push_back(c.app->get_name());
    if (std::find(names.begin(), names.end(), std::string_view(argv[1])) == names.end()) {
      fmt::print(stderr, "olp: unknown subcommand '{}' (the nearest is {}; subcommands: {})\n",
                 argv[1], olp::nearestName(argv[1], names), fmt::join(names, ", "));
      fmt::print(stderr, "Run 'olp --help' for usage.\n");
      return kBadInput;
    }
  }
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
      if (c.app->parsed()) {
        const int status = c.run();
        // What was printed and lost (`> /dev/full`) is a failed command.
        return flushStandardOutput() ? status : kBadInput;
      }
  } catch (const olp::InputError& e) {
    flushStandardOutput();
    fmt::print(stderr, "olp: {}\n", e.what());
    return kBadInput;
  } catch (const std::system_error& e) {
    // fmt::print throws when standard output cannot take what it prints.
    if (!flushStandardOutput() || std::ferror(stdout)) return kBadInput;
    fmt::print(stderr, "olp: internal error: {}\n", e.what());
    return kInternal;
  } catch (const std::exception& e) {
    fmt::print(stderr, "olp: internal error: {}\n", e.what());
    return kInternal;
  }
  return kInternal;
}
