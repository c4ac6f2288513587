// The `.pts` format of docs/formats.md.

#include "engine/io/pts_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"

namespace olp {
namespace {

constexpr std::string_view kPointLayout =
    "pt seg via speed accel j1 j2 j3 j4 j5 j6 grip [J|L [k]]";

long anyInteger(const Record& r, size_t i, std::string_view what) {
  return r.integer(i, what, LONG_MIN, LONG_MAX);
}

// A number that must be a whole value in [lo, hi]; the RS files write levels as "9.0".
int level(const Record& r, size_t i, std::string_view what, int lo, int hi,
          std::string_view expected) {
  const double v = r.number(i, what);
  if (v != std::floor(v) || v < lo || v > hi)
    r.fail(fmt::format("{}: expected {}, got '{}'", what, expected, clipped(r[i])));
  return static_cast<int>(v);
}

ProgramPoint readPoint(const Record& r, int expected_number, const ProgramPoint* previous,
                       int last_stop_segment) {
  r.expectFields(12, 14, kPointLayout);
  ProgramPoint p;
  const long number = anyInteger(r, 0, "point number");
  if (number != expected_number)
    r.fail(fmt::format("expected point {} next, got {}", expected_number, number));
  p.number = expected_number;
  const long seg = anyInteger(r, 1, "segment");
  const long via = anyInteger(r, 2, "via");
  if (via < 0)
    r.fail(fmt::format("point {}: via number must not be negative, got {}", number, via));
  if (previous == nullptr) {
    if (seg != 1 || via != 0)
      r.fail(
          fmt::format("point 1 must be the start point (segment 1, via 0), got segment {}, "
                      "via {}",
                      seg, via));
  } else if (via == 0) {
    if (seg != last_stop_segment + 1)
      r.fail(
          fmt::format("start/end point {}: expected segment {} (start/end points count the "
                      "segments), got {}",
                      number, last_stop_segment + 1, seg));
  } else {
    if (seg != last_stop_segment)
      r.fail(
          fmt::format("via point {}: expected segment {} (that of the start/end point before "
                      "it), got {}",
                      number, last_stop_segment, seg));
    if (via != previous->via + 1)
      r.fail(fmt::format("via point {}: expected via number {}, got {}", number, previous->via + 1,
                         via));
  }
  p.segment = static_cast<int>(seg);
  p.via = static_cast<int>(via);
  p.speed = level(r, 3, "speed", 0, 9, "a level 0..9");
  p.accel_high = level(r, 4, "accel", 0, 1, "0 (low) or 1 (high)") == 1;
  static constexpr std::string_view kJoint[6] = {"j1", "j2", "j3", "j4", "j5", "j6"};
  for (size_t j = 0; j < 6; ++j) p.joints[j] = r.bounded(5 + j, kJoint[j]);
  p.grip = r.bounded(11, "grip");
  if (p.grip < 0) r.fail(fmt::format("grip: the opening must not be negative, got {}", clipped(r[11])));
  if (r.size() >= 13) {
    if (r[12] != "J" && r[12] != "L")
      r.fail(fmt::format("interpolation: expected J or L, got '{}'", clipped(r[12])));
    p.interp = r[12][0];
  }
  if (r.size() == 14) {
    if (!p.isLine())
      r.fail(fmt::format("k: intermediate positions are for straight-line (L) points only, got "
                         "'{}' after J",
                         clipped(r[13])));
    p.line_steps = level(r, 13, "k", 1, ProgramPoint::kMaxLineSteps,
                         fmt::format("the number of intermediate positions 1..{}",
                                     ProgramPoint::kMaxLineSteps));
  }
  return p;
}

void readPoints(const Section& s, const SectionFile& f, Program& prog) {
  if (s.records.empty()) f.fail(s.line, "JOINT ANGLES: expected at least one point");
  int last_stop_segment = 0;
  for (const Record& r : s.records) {
    const ProgramPoint* previous = prog.points.empty() ? nullptr : &prog.points.back();
    ProgramPoint p =
        readPoint(r, static_cast<int>(prog.points.size()) + 1, previous, last_stop_segment);
    if (p.isStop()) last_stop_segment = p.segment;
    prog.points.push_back(p);
    prog.lines.push_back(r.line);
    if (const std::string why = lineMoveProblem(prog, prog.points.size() - 1); !why.empty())
      r.fail(why);
  }
  if (!prog.points.back().isStop())
    s.records.back().fail(
        fmt::format("the last point {} is a via point; a program ends at a "
                    "start/end point",
                    prog.points.back().number));
}

void readStatus(const Section& s, const SectionFile& f, Program& prog) {
  const size_t n = prog.points.size();
  int flags_line = 0;
  size_t flags = 0;
  for (const Record& r : s.records) {
    if (r.size() < 3)
      r.fail(fmt::format("expected at least 3 fields (pt seg via flag...), got {}", r.size()));
    const long number = anyInteger(r, 0, "point number");
    if (number >= 1 && static_cast<size_t>(number) > n)
      r.fail(fmt::format("point {} is not in JOINT ANGLES ({} point{})", number, n,
                         n == 1 ? "" : "s"));
    const size_t k = prog.held.size();
    if (number != static_cast<long>(k) + 1)
      r.fail(fmt::format("expected point {} next, got {}", k + 1, number));
    const ProgramPoint& p = prog.points[k];
    const long seg = anyInteger(r, 1, "segment");
    const long via = anyInteger(r, 2, "via");
    if (seg != p.segment || via != p.via)
      r.fail(
          fmt::format("point {}: segment {}, via {} disagree with JOINT ANGLES (line {}: "
                      "segment {}, via {})",
                      number, seg, via, prog.lines[k], p.segment, p.via));
    if (k == 0) {
      flags = r.size() - 3;
      flags_line = r.line;
    } else if (r.size() - 3 != flags) {
      r.fail(fmt::format("expected {} flag{} (as on line {}), got {}", flags, flags == 1 ? "" : "s",
                         flags_line, r.size() - 3));
    }
    std::vector<bool> held;
    for (size_t i = 3; i < r.size(); ++i) {
      if (r[i] != "0" && r[i] != "1")
        r.fail(fmt::format("flag for object {}: expected 0 or 1, got '{}'", i - 2, clipped(r[i])));
      held.push_back(r[i] == "1");
    }
    prog.held.push_back(std::move(held));
    prog.held_lines.push_back(r.line);
  }
  if (prog.held.size() != n)
    f.fail(s.line, fmt::format("OBJECT STATUS: expected {} records (one per point), got {}", n,
                               prog.held.size()));
}

// "0.0" in the RS files' one-decimal style where that is exact, all the digits otherwise.
std::string value(double v) {
  std::string s = formatFixed(v, 1);
  if (parseDouble(s) == v) return s;
  return formatNumber(v);
}

// Right-aligned columns (the last one left-aligned when `left_last`); the first row, the
// column names, is a comment.
std::string table(const std::vector<std::vector<std::string>>& rows, bool left_last = false) {
  std::vector<size_t> width;
  for (const auto& row : rows)
    for (size_t c = 0; c < row.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], row[c].size());
    }
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) {
    std::string line;
    for (size_t c = 0; c < rows[i].size(); ++c) {
      if (left_last && c + 1 == rows[i].size())
        line += "   " + rows[i][c];
      else
        line += fmt::format("{:>{}}", rows[i][c], width[c] + (c == 0 ? 0 : 2));
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

}  // namespace

Program parseProgram(std::string_view text, const std::string& display_name) {
  const SectionFile f = parseSectionText(text, display_name, {"JOINT ANGLES", "OBJECT STATUS"});
  Program prog;
  prog.path = display_name;
  const Section* points = nullptr;
  const Section* status = nullptr;
  for (const Section& s : f.sections) {
    const Section** slot = nullptr;
    if (!s.index && s.name == "JOINT ANGLES") slot = &points;
    if (!s.index && s.name == "OBJECT STATUS") slot = &status;
    if (slot == nullptr)
      f.fail(s.line, fmt::format("unknown section '{}' (expected JOINT ANGLES or OBJECT STATUS)",
                                 clipped(s.header)));
    if (*slot != nullptr) f.fail(s.line, fmt::format("duplicate section {}", s.name));
    *slot = &s;
  }
  if (points == nullptr)
    f.fail(std::max(f.last_line, 1), "missing section JOINT ANGLES");
  readPoints(*points, f, prog);
  if (status != nullptr) readStatus(*status, f, prog);
  return prog;
}

Program loadProgram(const std::string& path) {
  const std::string text = readTextFile(path);
  return parseProgram(text, path);
}

std::string writeProgram(const Program& program) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back(
      {"# pt", "seg", "via", "speed", "accel", "j1", "j2", "j3", "j4", "j5", "j6", "grip"});
  const bool lines = std::any_of(program.points.begin(), program.points.end(),
                                 [](const ProgramPoint& p) { return p.isLine(); });
  if (lines) rows.front().insert(rows.front().end(), {"J|L", "k"});
  for (const ProgramPoint& p : program.points) {
    std::vector<std::string> row = {std::to_string(p.number), std::to_string(p.segment),
                                    std::to_string(p.via), value(p.speed),
                                    value(p.accel_high ? 1 : 0)};
    for (double q : p.joints) row.push_back(value(q));
    row.push_back(value(p.grip));
    if (p.interp != 'J') row.emplace_back(1, p.interp);
    if (p.isLine() && p.line_steps > 0) row.push_back(std::to_string(p.line_steps));
    rows.push_back(std::move(row));
  }
  std::string out = "JOINT ANGLES\n" + table(rows);
  if (!program.held.empty()) {
    if (program.held.size() != program.points.size())
      throw std::invalid_argument(fmt::format("writeProgram: {} OBJECT STATUS rows for {} points",
                                              program.held.size(), program.points.size()));
    rows.clear();
    rows.push_back({"# pt", "seg", "via", "flag per object (1 = held from this point on)"});
    for (size_t k = 0; k < program.held.size(); ++k) {
      const ProgramPoint& p = program.points[k];
      std::string flags;
      for (bool h : program.held[k])
        flags += (flags.empty() ? "" : " ") + std::string(h ? "1" : "0");
      rows.push_back(
          {std::to_string(p.number), std::to_string(p.segment), std::to_string(p.via), flags});
    }
    out += "OBJECT STATUS\n" + table(rows, /*left_last=*/true);
  }
  return out;
}

void checkProgramForCell(const Program& program, const Cell& cell) {
  const size_t n = cell.objects.size();
  for (size_t k = 0; k < program.held.size(); ++k) {
    if (program.held[k].size() == n) continue;
    const int line = k < program.held_lines.size() ? program.held_lines[k] : 0;
    throw InputError(
        program.path, line,
        fmt::format("OBJECT STATUS: expected {} flag{} (one per object of {}), "
                    "got {}",
                    n, n == 1 ? "" : "s", cell.path.empty() ? std::string("the cell") : cell.path,
                    program.held[k].size()));
  }
}

}  // namespace olp
