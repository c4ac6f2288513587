// olp send: download a vetted program to the robot over RS-232, with the controller's
// handshake (docs/send.md).

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>

#include "engine/controller/twin.hpp"
#include "engine/core/error.hpp"
#include "engine/core/lines.hpp"
#include "engine/core/text.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/serial/serial_port.hpp"
#include "robots/robots.hpp"
#include "tools/common.hpp"

namespace olp::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }

// How close WH must be to the vetted position (docs/movemaster.md, "Sending").
constexpr double kMatchMm = 0.5, kMatchDeg = 0.5;

// One line to send, and the program line it stands for.
struct Outgoing {
  std::string text;
  int line = 0;       // the program's line (0: one send adds, NW or RN)
  bool check = false;  // a move (or RN): WH after it
  bool query = false;  // the program's own query: one answer to read
};

// Bytes as the log writes them: printable as they are, the rest escaped.
std::string escaped(std::string_view s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\r') out += "\\r";
    else if (c == '\n') out += "\\n";
    else if (c == '\\') out += "\\\\";
    else if (u < 0x20 || u >= 0x7f) out += fmt::format("\\x{:02x}", u);
    else out += c;
  }
  return out;
}

std::optional<robots::ControllerPosition> parsePosition(std::string_view s) {
  const auto v = parseNumberList(std::string(s));
  if (!v || v->size() != 5) return std::nullopt;
  for (double x : *v)
    if (!std::isfinite(x)) return std::nullopt;
  return robots::ControllerPosition{(*v)[0], (*v)[1], (*v)[2], (*v)[3], (*v)[4]};
}

std::string show(const robots::ControllerPosition& p) {
  return fmt::format("{}, {}, {}, {}, {}", formatFixed(p.x, 1), formatFixed(p.y, 1),
                     formatFixed(p.z, 1), formatFixed(p.pitch, 1), formatFixed(p.roll, 1));
}

bool near(const robots::ControllerPosition& a, const robots::ControllerPosition& b) {
  return std::abs(a.x - b.x) <= kMatchMm && std::abs(a.y - b.y) <= kMatchMm &&
         std::abs(a.z - b.z) <= kMatchMm && std::abs(a.pitch - b.pitch) <= kMatchDeg &&
         std::abs(a.roll - b.roll) <= kMatchDeg;
}

// "7E2" -> data bits, parity, stop bits.
void parseFrame(const std::string& s, serial::PortSettings& ps) {
  if (s.size() != 3 || s[0] < '5' || s[0] > '8' || (s[2] != '1' && s[2] != '2') ||
      std::string("NEOneo").find(s[1]) == std::string::npos)
    throw InputError(fmt::format("--frame: expected data bits, parity and stop bits as 7E2 (5..8, "
                                 "N E or O, 1 or 2), got '{}'",
                                 s));
  ps.data_bits = s[0] - '0';
  const char p = static_cast<char>(std::toupper(static_cast<unsigned char>(s[1])));
  ps.parity = p == 'N' ? serial::Parity::None : p == 'E' ? serial::Parity::Even : serial::Parity::Odd;
  ps.stop_bits = s[2] - '0';
}

std::string_view trim(std::string_view s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

// The baud rate and frame ("7E2") of a GW-BASIC sender's `OPEN "COM1:9600,E,7,2,..."` line
// (docs/send.md, "The line"), GW-BASIC's default for a field left empty or out (300 baud, E,
// 7, 1); nullopt for a program without an OPEN line.
std::optional<std::pair<int, std::string>> basicOpenSettings(std::string_view text,
                                                             const std::string& file) {
  for (const TextLine& text_line : TextLines(text)) {
    const int line = text_line.number;
    std::string_view l = trim(text_line.text);
    while (!l.empty() && std::isdigit(static_cast<unsigned char>(l.front()))) l.remove_prefix(1);
    l = trim(l);
    if (upper(l.substr(0, std::min<size_t>(l.size(), 4))) != "OPEN") continue;
    const size_t q0 = l.find('"'), q1 = q0 == std::string_view::npos ? q0 : l.find('"', q0 + 1);
    const std::string spec =
        q1 == std::string_view::npos ? std::string() : upper(l.substr(q0 + 1, q1 - q0 - 1));
    auto fail = [&](std::string_view what) {
      throw InputError(file, line,
                       fmt::format("OPEN: expected \"COMn:speed,parity,data,stop\" ({}), got {}",
                                   what, l.substr(0, std::min<size_t>(l.size(), 60))));
    };
    const size_t colon = spec.find(':');
    if (!spec.starts_with("COM") || colon == std::string::npos) fail("a COM port");
    std::vector<std::string> f;
    for (size_t a = colon + 1;;) {
      const size_t comma = spec.find(',', a);
      f.push_back(std::string(trim(std::string_view(spec).substr(a, comma - a))));
      if (comma == std::string::npos) break;
      a = comma + 1;
    }
    f.resize(std::max<size_t>(f.size(), 4));
    const auto baud = f[0].empty() ? std::optional<long>(300) : parseInt(f[0]);
    if (!baud || *baud < 1 || *baud > 115200) fail("the speed, a baud rate");
    const std::string parity = f[1].empty() ? "E" : f[1];
    if (parity != "N" && parity != "E" && parity != "O") fail("the parity, N, E or O");
    const std::string data = f[2].empty() ? "7" : f[2];
    if (data.size() != 1 || data[0] < '5' || data[0] > '8') fail("the data bits, 5..8");
    const std::string stop = f[3].empty() ? "1" : f[3];
    if (stop != "1" && stop != "2") fail("the stop bits, 1 or 2");
    return std::pair{static_cast<int>(*baud), data + parity + stop};
  }
  return std::nullopt;
}

// What goes down the line, in order (docs/send.md, "What is sent").
std::vector<Outgoing> outgoing(const movemaster::MovemasterProgram& mm, bool store) {
  using movemaster::Group;
  auto of = [](const movemaster::Statement& s, std::string text) {
    Outgoing o{std::move(text), s.file_line, false, s.spec->group == Group::Query};
    o.check = s.spec->group == Group::Motion && s.spec->name != "TI";
    return o;
  };
  std::vector<Outgoing> out;
  if (store && mm.stored.empty()) {
    // A command stream stored as numbered lines (by tens where they fit), then run.
    std::vector<const movemaster::Statement*> body;
    for (const auto& s : mm.direct)
      if (s.spec->name != "NW") body.push_back(&s);
    if (body.size() > static_cast<size_t>(movemaster::kMaxLine))
      throw InputError(mm.path, 0,
                       fmt::format("{} commands do not fit the controller's {} lines (--store)",
                                   body.size(), movemaster::kMaxLine));
    const int step = body.size() * 10 <= static_cast<size_t>(movemaster::kMaxLine) ? 10 : 1;
    out.push_back({"NW"});
    int n = 0;
    for (const auto* s : body) {
      if (s->spec->group == Group::Query) continue;  // nobody to read its answer while it runs
      n += step;
      out.push_back({fmt::format("{} {}", n, s->text), s->file_line});
    }
    out.push_back({"RN", 0, true});
    return out;
  }
  // As written: the direct commands in order, the numbered lines stored before the first RN.
  bool stored = false, ran = false;
  auto storeLines = [&] {
    if (stored) return;
    stored = true;
    for (const auto& s : mm.stored) out.push_back({fmt::format("{} {}", s.number, s.text), s.file_line});
  };
  const bool has_nw = !mm.direct.empty() && mm.direct.front().spec->name == "NW";
  if (store && !has_nw) out.push_back({"NW"});
  for (const auto& s : mm.direct) {
    if (s.spec->name == "RN") {
      storeLines();
      ran = true;
      Outgoing o = of(s, s.text);
      o.check = true;
      out.push_back(o);
      continue;
    }
    out.push_back(of(s, s.text));
  }
  if (!mm.stored.empty() && !ran) {
    storeLines();
    out.push_back({"RN", 0, true});
  }
  return out;
}

}  // namespace

// over 100 lines: the subcommand's options, each with its help text, then its run; one list
// read in the order the help prints it.
Command addSend(CLI::App& parent) {
  struct Opts {
    std::string cell, program, port, log, frame = "7E2";
    int baud = 9600;
    bool no_handshake = false, store = false, dry_run = false, force = false;
    bool vias_as_stops = false;
    double timeout = 10;
    VetOptions vet;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "send",
      "Vet the program, then download it to the robot's controller over a serial port "
      "(9600 baud, 7E2, RTS/CTS): one command at a time, ER after each, WH after each move "
      "compared with the vetted position. Exit 0 sent, 1 refused by vetting, stopped by the "
      "controller's error (RS sent), the robot elsewhere or Ctrl-C; 2 bad input, no answer "
      "in time or one that is not the controller's");
  app->add_option("CELL", o->cell, "the workcell (.olp)")->required();
  app->add_option("PROGRAM", o->program, "the program (.pts, or a Movemaster program: .mvm, .bas)")->required();
  app->add_option("--port", o->port, "the serial device (/dev/ttyUSB0, or the twin's pseudo-terminal)");
  app->add_option("--baud", o->baud, "baud rate (default 9600)");
  app->add_option("--frame", o->frame, "data bits, parity and stop bits (default 7E2)");
  app->add_flag("--no-handshake", o->no_handshake, "no RTS/CTS handshake");
  app->add_flag("--store", o->store,
                "send the program as numbered lines after NW and run it with RN");
  app->add_flag("--dry-run", o->dry_run, "vet and print what would be sent; open no port");
  app->add_flag("--force", o->force, "send even when vetting fails");
  app->add_option("--timeout", o->timeout,
                  "seconds to wait for an answer, a move's own time added (default 10)")
      ->check(CLI::Range(0.01, 3600.0));
  app->add_option("--log", o->log, "write every byte sent and received to FILE as it goes");
  app->add_flag("--vias-as-stops", o->vias_as_stops,
                "a .pts: send via points as ordinary stops (instead of one MC through a "
                "segment's via points)");
  addVetOptions(*app, o->vet);
  return {app, [o, app]() {
            if (o->port.empty() && !o->dry_run)
              throw InputError("--port DEVICE: expected the serial port to send to (or --dry-run)");
            // What is sent is a Movemaster program: the file itself, or a .pts's device code.
            const std::string text = readTextFile(o->program);
            const bool is_mm = movemaster::isMovemasterFile(o->program, text);
            // A GW-BASIC sender's OPEN line gives the line's settings; the flags win.
            if (is_mm && movemaster::detectForm(text) == movemaster::Form::Basic)
              if (const auto open = basicOpenSettings(text, o->program)) {
                if (app->count("--baud") == 0) o->baud = open->first;
                if (app->count("--frame") == 0) o->frame = open->second;
              }
            serial::PortSettings ps;
            ps.baud = o->baud;
            parseFrame(o->frame, ps);
            ps.rts_cts = !o->no_handshake;
            {
              termios t{};
              serial::applySettings(t, ps);  // bad settings before anything runs
            }
            const Cell cell = loadCellFile(o->cell);
            requireRobot(cell);
            const Program prog = loadProgramFor(o->program, cell, o->vet.run);
            const Report r = runVet(cell, prog, o->cell, o->program, o->vet).report;
            if (vetExit(r, o->vet.strict) != kOk) {
              for (const Finding& f : r.findings)
                fmt::print(stderr, "olp: {} {}: {}\n", label(f.severity), name(f.kind), f.message);
              if (!o->force) {
                fmt::print(stderr, "olp: vetting says {}: nothing sent (--force sends anyway)\n",
                           r.verdict());
                return kNegative;
              }
            }
            std::string code_name = o->program;
            movemaster::MovemasterProgram mm;
            if (is_mm) {
              mm = movemaster::parseMovemaster(text, o->program);
            } else {
              robots::ExportOptions eo;
              eo.vias_as_stops = o->vias_as_stops;
              code_name = o->program + " (as device code)";
              mm = movemaster::parseMovemaster(
                  robots::exportProgram(cell.robots.front(), prog, "movemaster", eo), code_name);
            }
            const std::vector<Outgoing> out = outgoing(mm, o->store);
            auto label = [&](const Outgoing& g) {
              return g.line ? fmt::format("{}:{}: {}", code_name, g.line, g.text)
                            : fmt::format("{}: {}", code_name, g.text);
            };
            // The vetted controller, command by command: where each move must end.
            controller::Twin vetted(cell);
            std::vector<controller::LineResult> expect;
            std::vector<std::optional<robots::ControllerPosition>> expect_at;
            double total = 0;
            size_t moves = 0;
            for (const Outgoing& g : out) {
              expect.push_back(vetted.receive(g.text));
              expect_at.push_back(vetted.interpreter().where());
              total += expect.back().robot_time;
              moves += g.check;
            }
            if (o->dry_run) {
              for (const Outgoing& g : out) fmt::print("{}\n", g.text);
              fmt::print("{} commands, {} moves, {} s of robot time: not sent (--dry-run)\n",
                         out.size(), moves, formatFixed(total, 2));
              return kOk;
            }

            std::unique_ptr<std::ofstream> log;
            if (!o->log.empty()) {
              log = std::make_unique<std::ofstream>(o->log, std::ios::trunc);
              if (!*log) throw InputError(o->log, 0, "cannot write the log");
            }
            const auto t0 = std::chrono::steady_clock::now();
            auto note = [&](char dir, std::string_view bytes) {
              if (!log) return;
              const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
              *log << formatFixed(t, 3) << ' ' << dir << ' ' << escaped(bytes) << '\n' << std::flush;
            };
            serial::SerialPort port = serial::SerialPort::open(o->port, ps);
            if (!(port.kept() == ps))
              fmt::print(stderr, "olp: note: {} keeps {} (asked {})\n", o->port,
                         serial::describe(port.kept()), serial::describe(ps));
            struct sigaction sa {};
            sa.sa_handler = onInterrupt;
            sigaction(SIGINT, &sa, nullptr);
            sigaction(SIGTERM, &sa, nullptr);
            const bool tty = isatty(STDERR_FILENO);
            auto clearProgress = [&] {
              if (tty) fmt::print(stderr, "\r\033[K");
            };
            auto sendLine = [&](const std::string& s, size_t k) {
              const std::string bytes = s + "\r";
              note('>', bytes);
              if (!port.write(bytes)) {
                clearProgress();
                throw InputError(fmt::format("{}: the port closed while sending command {} of {} ({}): "
                                             "nothing more sent",
                                             o->port, k + 1, out.size(), label(out[k])));
              }
            };
            // The answer to `what`; exit 2 (by InputError) when none comes in time.
            auto answer = [&](const std::string& what, size_t k, double extra) {
              const auto wait = std::chrono::milliseconds(
                  static_cast<long long>(std::ceil((o->timeout + extra) * 1000)));
              const serial::ReadResult a = port.readLine(wait);
              if (!a.raw.empty()) note('<', a.raw);
              if (a.status == serial::ReadStatus::Line) return a.line;
              clearProgress();
              throw InputError(fmt::format(
                  "{}: {} while waiting for the answer to {} after command {} of {} ({}): nothing "
                  "more sent",
                  o->port,
                  a.status == serial::ReadStatus::Closed
                      ? std::string("the port closed")
                      : fmt::format("no answer in {} s", formatNumber(o->timeout + extra)),
                  what, k + 1, out.size(), label(out[k])));
            };
            double done = 0;
            std::optional<robots::ControllerPosition> last;
            for (size_t k = 0; k < out.size(); ++k) {
              const Outgoing& g = out[k];
              if (tty) {
                fmt::print(stderr, "\r\033[Ksending: command {} of {}, {}, robot time {} / {} s", k + 1,
                           out.size(), label(g), formatFixed(done, 1), formatFixed(total, 1));
                std::fflush(stderr);
              }
              sendLine(g.text, k);
              if (g.query) answer(g.text, k, expect[k].robot_time);
              sendLine("ER", k);
              const std::string er = answer("ER", k, expect[k].robot_time);
              const auto mode = parseInt(er);
              if (!mode || *mode < 0) {
                clearProgress();
                throw InputError(fmt::format("{}: unexpected answer to ER after command {} of {} ({}): "
                                             "'{}': nothing more sent",
                                             o->port, k + 1, out.size(), label(g), escaped(er)));
              }
              if (*mode != 0) {
                sendLine("RS", k);
                clearProgress();
                fmt::print(stderr,
                           "olp: {}: the controller stopped in error mode {} (ER answered {}) at "
                           "command {} of {}: RS sent, nothing more\n",
                           label(g), *mode == 1 ? "I" : *mode == 2 ? "II" : er, er, k + 1, out.size());
                return kNegative;
              }
              done += expect[k].robot_time;
              if (g.check) {
                sendLine("WH", k);
                const std::string wh = answer("WH", k, 0);
                const auto at = parsePosition(wh);
                if (!at) {
                  clearProgress();
                  throw InputError(fmt::format("{}: unexpected answer to WH after command {} of {} "
                                               "({}): '{}': nothing more sent",
                                               o->port, k + 1, out.size(), label(g), escaped(wh)));
                }
                if (expect_at[k] && !near(*at, *expect_at[k])) {
                  clearProgress();
                  fmt::print(stderr,
                             "olp: {}: the robot is at {} (WH), the vetted path has it at {}: "
                             "stopped after command {} of {}, nothing more sent\n",
                             label(g), show(*at), show(*expect_at[k]), k + 1, out.size());
                  return kNegative;
                }
                last = at;
              }
              if (g_interrupted && k + 1 < out.size()) {
                clearProgress();
                fmt::print(stderr,
                           "olp: interrupted after command {} of {} ({}): nothing more sent\n",
                           k + 1, out.size(), label(g));
                return kNegative;
              }
            }
            clearProgress();
            fmt::print("sent {} commands to {} ({}): {} moves, each where the vetted path has it"
                       "{}\n",
                       out.size(), o->port, serial::describe(ps), moves,
                       last ? fmt::format("; the robot is at {} after {} s of robot time",
                                          show(*last), formatFixed(total, 2))
                            : std::string());
            return kOk;
          }};
}

}  // namespace olp::cli
