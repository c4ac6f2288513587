#include "engine/movemaster/io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/error.hpp"
#include "engine/core/lines.hpp"
#include "engine/core/text.hpp"

namespace olp::movemaster {

InputSchedule::InputSchedule(std::vector<Change> changes) : changes_(std::move(changes)) {
  std::stable_sort(changes_.begin(), changes_.end(),
                   [](const Change& a, const Change& b) { return a.t < b.t; });
  for (const Change& c : changes_) known_ |= c.mask;
}

InputPort InputSchedule::inputs(double t, const Program&) {
  return at(t);
}

InputPort InputSchedule::at(double t) const {
  PortBits value = 0;
  for (const Change& c : changes_) {
    if (c.t > t) break;
    value = (value & ~c.mask) | (c.value & c.mask);
  }
  return {value, known_};
}

namespace {

// The longest line an inputs file may have (characters, line end excluded).
constexpr size_t kMaxInputsLine = 1000;
constexpr double kMaxInputsTime = 1e6;  // s

}  // namespace

InputSchedule parseInputs(std::string_view text, const std::string& display_name) {
  std::vector<InputSchedule::Change> changes;
  for (const TextLine& text_line : TextLines(text)) {
    const int line = text_line.number;
    const std::string_view raw = text_line.text;
    if (const std::string p = lineProblem(raw); !p.empty())
      throw InputError(display_name, line, "expected text, got " + p);
    if (raw.size() > kMaxInputsLine)
      throw InputError(display_name, line,
                       fmt::format("expected a line of at most {} characters, got {}",
                                   kMaxInputsLine, raw.size()));
    const std::vector<std::string> f = splitFields(raw);
    if (f.empty() || f[0][0] == ';' || f[0][0] == '\'' || f[0][0] == '#') continue;
    InputSchedule::Change c;
    c.line = line;
    const auto t = parseDouble(f[0]);
    if (!t || !std::isfinite(*t) || *t < 0 || *t > kMaxInputsTime)
      throw InputError(
          display_name, line,
          fmt::format("expected a time in s within 0..1e6 first, got '{}'", clipped(f[0])));
    if (!changes.empty() && *t < changes.back().t)
      throw InputError(
          display_name, line,
          fmt::format("expected times in order: {} s comes after {} s (line {})", formatNumber(*t),
                      formatNumber(changes.back().t), changes.back().line));
    c.t = *t;
    if (f.size() == 1)
      throw InputError(display_name, line,
                       "expected the bits after the time: BIT=0 or BIT=1, e.g. '1.5 0=1 3=0'");
    for (size_t i = 1; i < f.size(); ++i) {
      if (f[i][0] == ';' || f[i][0] == '\'' || f[i][0] == '#') break;  // a comment to the end
      const size_t eq = f[i].find('=');
      const auto b = eq == std::string::npos ? std::nullopt : parseInt(f[i].substr(0, eq));
      const std::string v = eq == std::string::npos ? std::string() : f[i].substr(eq + 1);
      if (!b || *b < 0 || *b >= kPortBits || (v != "0" && v != "1"))
        throw InputError(display_name, line,
                         fmt::format("expected BIT=0 or BIT=1 with BIT in 0..{}, got '{}'",
                                     kPortBits - 1, clipped(f[i])));
      const PortBits m = PortBits{1} << *b;
      if (c.mask & m)
        throw InputError(display_name, line,
                         fmt::format("expected each bit once a line, got bit {} again", *b));
      c.mask |= m;
      if (v == "1") c.value |= m;
    }
    changes.push_back(c);
  }
  return InputSchedule(std::move(changes));
}

InputSchedule loadInputs(const std::string& path) {
  return parseInputs(readTextFile(path), path);
}

}  // namespace olp::movemaster
