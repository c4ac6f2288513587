// olp controller: the RV-M1 controller twin on a pseudo-terminal (docs/send.md).

#include <fmt/format.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "engine/controller/twin.hpp"
#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/serial/pty.hpp"
#include "robots/robots.hpp"
#include "tools/common.hpp"

namespace olp::cli {

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onStopSignal(int) { g_stop = 1; }

// The cell of a twin started without one: the RV-M1 alone, its base as the thesis' sample
// stands it.
Cell bareCell() {
  return parseCell("ROBOT MODELS\n1 RVM1\nROBOT POSITIONS\n1 BS 0.0 0.0 0.0 90.0 0.0 0.0\n",
                   "(no cell)", "", [](const std::string& name, const std::string&) {
                     return robots::loadModel(name);
                   });
}

std::string where(const movemaster::Interpreter& in) {
  const auto p = in.where();
  return p ? controller::formatPosition(*p) : std::string("(no move yet)");
}

}  // namespace

// over 100 lines: the subcommand's options, each with its help text, then its run; one list
// read in the order the help prints it.
Command addController(CLI::App& parent) {
  struct Opts {
    std::string cell, link;
    bool pty = false, realtime = false;
    controller::TwinFaults faults;
    int delay_ms = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "controller",
      "Play the RV-M1's controller on a pseudo-terminal for a sender (olp send, a serial "
      "library): its path is the first line printed. Commands run with the Movemaster "
      "interpreter; WH ER PR CR DR LR are answered as the controller answers them; an error "
      "holds (ER non-zero) until RS. One line is printed per command run. Ctrl-C stops it");
  app->add_option("CELL", o->cell, "the workcell (.olp) whose robot it drives (default: the RV-M1 alone)");
  app->add_flag("--pty", o->pty, "serve on a new pseudo-terminal (the one way it serves)")->required();
  app->add_option("--link", o->link,
                  "also make PATH a symbolic link to the pseudo-terminal (removed on exit)");
  app->add_flag("--realtime", o->realtime,
                "take the robot's time: answer only once each move would have ended");
  app->add_option("--fail-at", o->faults.fail_at,
                  "raise error mode II at the N-th command (queries and RS not counted)")
      ->check(CLI::Range(1L, 100000000L));
  app->add_option("--drop-answer", o->faults.drop_answer, "never send the N-th answer")
      ->check(CLI::Range(1L, 100000000L));
  app->add_option("--garble-answer", o->faults.garble_answer, "send the N-th answer as noise")
      ->check(CLI::Range(1L, 100000000L));
  app->add_option("--delay", o->delay_ms, "send every answer MS milliseconds late")
      ->check(CLI::Range(0, 600000));
  return {app, [o]() {
            const Cell cell = o->cell.empty() ? bareCell() : loadCellFile(o->cell);
            requireRobot(cell);
            controller::Twin twin(cell, o->faults);
            serial::PseudoTerminal pty;
            if (!o->link.empty()) {
              std::error_code ec;
              if (std::filesystem::is_symlink(o->link, ec)) std::filesystem::remove(o->link, ec);
              std::filesystem::create_symlink(pty.path(), o->link, ec);
              if (ec) throw InputError(o->link, 0, fmt::format("cannot link to {} ({})", pty.path(), ec.message()));
            }
            struct sigaction sa {};
            sa.sa_handler = onStopSignal;
            sigaction(SIGINT, &sa, nullptr);
            sigaction(SIGTERM, &sa, nullptr);
            fmt::print("{}\n", pty.path());
            std::fflush(stdout);

            std::string pending;
            while (!g_stop) {
              pollfd p{pty.master(), POLLIN, 0};
              if (::poll(&p, 1, 200) <= 0) continue;
              char buf[512];
              const ssize_t n = ::read(pty.master(), buf, sizeof buf);
              if (n <= 0) {
                // Nobody has the slave open (the twin keeps it): wait for the next sender.
                if (n < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) break;
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
                continue;
              }
              pending.append(buf, static_cast<size_t>(n));
              for (;;) {
                size_t end = pending.find_first_of("\r\n");
                // A line without its end past the controller's length: noise, as one line.
                if (end == std::string::npos && pending.size() > 1024) end = pending.size();
                if (end == std::string::npos) break;
                const std::string line = pending.substr(0, end);
                pending.erase(0, std::min(pending.size(), end + 1));
                const controller::LineResult r = twin.receive(line);
                if (r.ran || !r.note.empty()) {
                  std::string text = line.size() > 60 ? line.substr(0, 60) + "..." : line;
                  for (char& c : text)
                    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
                  fmt::print("{:>5}  {}{}{}\n", twin.linesReceived(), text,
                             r.moved ? "  -> " + where(twin.interpreter()) : std::string(),
                             r.note.empty() ? std::string() : "  (" + r.note + ")");
                  std::fflush(stdout);
                }
                if (o->realtime && r.robot_time > 0) {
                  // The robot's time, in slices so that Ctrl-C stops a long run at once.
                  const auto until =
                      std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(r.robot_time));
                  while (!g_stop && std::chrono::steady_clock::now() < until)
                    std::this_thread::sleep_until(std::min<std::chrono::steady_clock::time_point>(
                        until, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
                }
                for (const std::string& a : r.answers) {
                  if (o->delay_ms > 0)
                    std::this_thread::sleep_for(std::chrono::milliseconds(o->delay_ms));
                  const std::string bytes = a + "\r\n";
                  if (::write(pty.master(), bytes.data(), bytes.size()) < 0) break;
                }
              }
            }
            if (!o->link.empty()) {
              std::error_code ec;
              std::filesystem::remove(o->link, ec);
            }
            fmt::print("stopped: {} lines received, {} commands run, {} s of robot time, at {}{}\n",
                       twin.linesReceived(), twin.commandsRun(),
                       formatFixed(twin.interpreter().robotTime(), 2), where(twin.interpreter()),
                       twin.errorMode() == controller::ErrorMode::None
                           ? std::string()
                           : fmt::format(", in error mode {}",
                                         twin.errorMode() == controller::ErrorMode::I ? "I" : "II"));
            return kOk;
          }};
}

}  // namespace olp::cli
