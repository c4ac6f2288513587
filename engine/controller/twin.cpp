#include "engine/controller/twin.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

#include "engine/core/error.hpp"
#include "engine/movemaster/reader.hpp"

namespace olp::controller {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// One decimal with its sign, never "-0.0".
std::string signedFixed(double v) {
  double r = std::round(v * 10) / 10;
  if (r == 0) r = 0;
  return fmt::format("{:+.1f}", r);
}

// What stands on the line that is not text: noise, a wrong baud rate or parity.
bool isNoise(std::string_view s) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u == '\t') continue;
    if (u < 0x20 || u >= 0x7f) return true;
  }
  return false;
}

// Noise in place of an answer: bytes a controller never sends, no line end among them.
constexpr std::string_view kNoise = "\x7f#\x15~?\x01";

}  // namespace

std::string formatPosition(const robots::ControllerPosition& p) {
  return fmt::format("{},{},{},{},{}", signedFixed(p.x), signedFixed(p.y), signedFixed(p.z),
                     signedFixed(p.pitch), signedFixed(p.roll));
}

Twin::Twin(const Cell& cell, const TwinFaults& faults, long max_steps)
    // A twin runs for as long as it is left running: no bound on its robot time.
    : interp_(cell, movemaster::RunSettings{max_steps, 1e300}), faults_(faults) {}

void Twin::answer(LineResult& r, std::string text) {
  ++answers_;
  if (answers_ == faults_.drop_answer) {
    r.note += fmt::format("{}answer {} dropped (--drop-answer)", r.note.empty() ? "" : "; ",
                          answers_);
    return;
  }
  if (answers_ == faults_.garble_answer) {
    r.note += fmt::format("{}answer {} sent as noise (--garble-answer)",
                          r.note.empty() ? "" : "; ", answers_);
    text = kNoise;
  }
  r.answers.push_back(std::move(text));
}

void Twin::raise(LineResult& r, ErrorMode m, const std::string& why) {
  mode_ = m;
  r.note = fmt::format("error mode {}: {}", m == ErrorMode::I ? "I" : "II", why);
}

LineResult Twin::receive(std::string_view raw) {
  LineResult r;
  ++lines_;
  const std::string_view line = trim(raw);
  if (line.empty()) return r;
  if (isNoise(line)) {
    raise(r, ErrorMode::I, "noise on the line (bytes that are not text)");
    return r;
  }
  std::string upper(line);
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper == "RS") {
    r.note = mode_ == ErrorMode::None ? "RS" : "RS: error reset";
    mode_ = ErrorMode::None;
    return r;
  }
  movemaster::MovemasterProgram p;
  try {
    p = movemaster::parseMovemaster(line, "line");
  } catch (const InputError& e) {
    raise(r, ErrorMode::I, e.message());
    return r;
  }
  if (p.form == movemaster::Form::Basic || p.direct.size() + p.stored.size() != 1) {
    raise(r, ErrorMode::I, "expected one Movemaster command");
    return r;
  }
  movemaster::Statement st = p.direct.empty() ? std::move(p.stored[0]) : std::move(p.direct[0]);
  st.file_line = static_cast<int>(lines_);
  const std::string_view name = st.spec->name;

  if (st.spec->group == movemaster::Group::Query && st.number == 0) {
    const robots::ControllerPosition zero{};
    if (name == "WH") {
      answer(r, formatPosition(interp_.where().value_or(zero)));
    } else if (name == "ER") {
      answer(r, std::to_string(static_cast<int>(mode_)));
    } else if (name == "PR") {
      answer(r, formatPosition(interp_.position(st.integer(0)).value_or(zero)));
    } else if (name == "CR") {
      answer(r, std::to_string(interp_.counter(st.integer(0))));
    } else if (name == "DR") {
      answer(r, std::to_string(interp_.internalRegister()));
    } else if (name == "LR") {
      const movemaster::Statement* s = interp_.storedLine(st.integer(0));
      answer(r, s ? fmt::format("{} {}", s->number, s->text) : std::string());
    }
    return r;
  }
  if (mode_ != ErrorMode::None) {
    r.note = fmt::format("ignored: error mode {} until RS", mode_ == ErrorMode::I ? "I" : "II");
    return r;
  }
  ++commands_;
  if (commands_ == faults_.fail_at) {
    raise(r, ErrorMode::II, fmt::format("command {} fails (--fail-at)", commands_));
    return r;
  }
  r.ran = true;
  if (st.number > 0) {
    r.note = fmt::format("line {} stored", st.number);
    interp_.store(std::move(st));
    return r;
  }
  if (name == "NW") {
    interp_.clearProgram();
    return r;
  }
  const double t0 = interp_.robotTime();
  const size_t n0 = interp_.trace().points.size();
  const auto stop = interp_.execute(st);
  r.robot_time = interp_.robotTime() - t0;
  r.moved = interp_.trace().points.size() > n0;
  if (stop) {
    r.ran = false;
    raise(r, ErrorMode::II,
          stop->command == st.text || stop->command.empty()
              ? stop->message
              : fmt::format("{} (line {}: {})", stop->message, stop->line, stop->command));
  }
  return r;
}

}  // namespace olp::controller
