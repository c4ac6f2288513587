#include "engine/movemaster/reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "engine/core/error.hpp"
#include "engine/core/lines.hpp"
#include "engine/core/text.hpp"

namespace olp::movemaster {

std::string_view name(Form f) {
  switch (f) {
    case Form::Stream:
      return "command stream";
    case Form::Stored:
      return "stored program";
    case Form::Basic:
      return "GW-BASIC sender";
  }
  return "";
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

bool isComment(std::string_view s) {
  return s.empty() || s.front() == '\'' || s.front() == ';';
}

// A leading decimal number and the rest; no number: -1 and the whole.
std::pair<long, std::string_view> leadingNumber(std::string_view s) {
  size_t n = 0;
  while (n < s.size() && std::isdigit(static_cast<unsigned char>(s[n]))) ++n;
  if (n == 0) return {-1, s};
  const auto v = n <= 9 ? parseInt(s.substr(0, n)) : std::nullopt;
  return {v ? *v : 99999999999L, trim(s.substr(n))};
}

std::string quoted(std::string_view s) {
  return "'" + std::string(s.size() > 40 ? s.substr(0, 40) : s) + (s.size() > 40 ? "...'" : "'");
}

std::string rangeText(const Operand& o) {
  return fmt::format("{}..{}", formatNumber(o.min), formatNumber(o.max));
}

// One operand of `c`, or an InputError.
Arg readOperand(const CommandSpec& c, const Operand& o, std::string_view text,
                const std::string& file, int line) {
  auto fail = [&](const std::string& what) {
    throw InputError(
        file, line,
        fmt::format("{} operand {}: expected {}, got {}", c.name, o.name, what, quoted(text)));
  };
  const std::string u = upper(text);
  Arg a;
  switch (o.field) {
    case Field::Hand:
      if (u != "O" && u != "C") fail("O (open) or C (closed)");
      a.letter = u[0];
      return a;
    case Field::Accel:
      if (u != "H" && u != "L") fail("H (high acceleration) or L (low)");
      a.letter = u[0];
      return a;
    case Field::Bit: {
      if (u.empty() || (u[0] != '+' && u[0] != '-'))
        fail(fmt::format("a bit number with its sign, +b (on) or -b (off), b in {}", rangeText(o)));
      const auto v = parseInt(std::string_view(u).substr(1));
      if (!v || *v < o.min || *v > o.max)
        fail(fmt::format("a bit number with its sign, +b (on) or -b (off), b in {}", rangeText(o)));
      a.letter = u[0];
      a.value = static_cast<double>(*v);
      return a;
    }
    case Field::Integer: {
      const auto v = parseInt(u);
      if (!v || *v < o.min || *v > o.max) fail(fmt::format("a whole number in {}", rangeText(o)));
      a.value = static_cast<double>(*v);
      return a;
    }
    case Field::Real: {
      const auto v = parseDouble(u);
      if (!v || !std::isfinite(*v) || *v < o.min || *v > o.max)
        fail(fmt::format("a number in {}", rangeText(o)));
      a.value = *v;
      return a;
    }
  }
  return a;
}

// Flow commands jump to or loop over stored lines: they are only in numbered lines.
bool storedOnly(std::string_view n) {
  static constexpr std::string_view kStored[] = {"GT", "GS", "RT", "RC", "NX", "ED",
                                                 "EQ", "NE", "LG", "SM", "TB", "EA"};
  return std::find(std::begin(kStored), std::end(kStored), n) != std::end(kStored);
}

Statement readCommand(std::string_view text, int number, const std::string& file, int line) {
  text = trim(text);
  if (text.empty())
    throw InputError(file, line, fmt::format("expected a command after line number {}", number));
  size_t n = 0;
  while (n < text.size() && std::isalpha(static_cast<unsigned char>(text[n]))) ++n;
  const std::string word = upper(text.substr(0, n));
  const CommandSpec* c = word.size() == 2 ? findCommand(word) : nullptr;
  if (!c)
    throw InputError(file, line,
                     fmt::format("expected a Movemaster command (two letters: MO, MS, PD, ...), "
                                 "got {}",
                                 quoted(text.substr(0, std::max<size_t>(n, 1)))));
  if (number == 0 && storedOnly(c->name))
    throw InputError(file, line,
                     fmt::format("{} is for a stored program: expected it in a numbered line "
                                 "(10 {} ...)",
                                 c->name, c->name));
  if (number != 0 && (c->name == "RN" || c->name == "NW" || c->name == "DL"))
    throw InputError(
        file, line,
        fmt::format("{} is a direct command: expected it without a line number", c->name));
  Statement s;
  s.file_line = line;
  s.number = number;
  s.spec = c;
  s.text = std::string(text);
  std::string_view rest = trim(text.substr(n));
  std::vector<std::string_view> fields;
  while (!rest.empty()) {
    const size_t comma = rest.find(',');
    fields.push_back(trim(rest.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
    if (trim(rest).empty()) fields.push_back({});  // a trailing comma: an empty operand
  }
  const size_t most = c->operands.size();
  const size_t least = static_cast<size_t>(std::count_if(
      c->operands.begin(), c->operands.end(), [](const Operand& o) { return !o.optional; }));
  if (fields.size() < least || fields.size() > most) {
    const std::string count =
        least == most ? std::to_string(least) : fmt::format("{} to {}", least, most);
    throw InputError(
        file, line,
        fmt::format("{}: expected {} operand{} ({}), got {}", c->name, count,
                    most == 1 && least == most ? "" : "s", synopsis(*c), fields.size()));
  }
  for (size_t i = 0; i < fields.size(); ++i)
    s.args.push_back(readOperand(*c, c->operands[i], fields[i], file, line));
  return s;
}

// The string literal of `PRINT #n, "..."`, or nullopt when the line is not one.
std::optional<std::string_view> basicPrint(std::string_view s, const std::string& file, int line) {
  if (upper(s.substr(0, std::min<size_t>(s.size(), 7))) != "PRINT #") return std::nullopt;
  const size_t comma = s.find(',');
  const size_t open = s.find('"');
  if (comma == std::string_view::npos || open == std::string_view::npos || open < comma)
    throw InputError(file, line, "expected PRINT #1, \"COMMAND\"");
  const size_t close = s.find('"', open + 1);
  if (close == std::string_view::npos)
    throw InputError(file, line, "expected the closing quote of PRINT #1, \"COMMAND\"");
  const std::string_view after = trim(s.substr(close + 1));
  if (!after.empty() && after != ";")
    throw InputError(file, line,
                     fmt::format("expected the line to end after the quoted command, "
                                 "got {}",
                                 quoted(after)));
  return s.substr(open + 1, close - open - 1);
}

}  // namespace

Form detectForm(std::string_view text) {
  bool numbered = false;
  for (const TextLine& line : TextLines(text)) {
    const std::string_view l = trim(line.text);
    if (isComment(l)) continue;
    const std::string_view rest = leadingNumber(l).second;
    const std::string u = upper(rest.substr(0, std::min<size_t>(rest.size(), 7)));
    if (u == "PRINT #" || u.starts_with("OPEN ") || u.starts_with("OPEN\"")) return Form::Basic;
    if (!l.empty() && std::isdigit(static_cast<unsigned char>(l.front()))) numbered = true;
  }
  return numbered ? Form::Stored : Form::Stream;
}

MovemasterProgram parseMovemaster(std::string_view text, const std::string& display_name) {
  MovemasterProgram p;
  p.path = display_name;
  p.form = detectForm(text);
  std::map<int, int> first_line;  // stored line number -> the file line that stored it
  std::map<int, Statement> stored;
  for (const TextLine& text_line : TextLines(text)) {
    const int line = text_line.number;
    const std::string_view raw = text_line.text;
    if (raw.find('\0') != std::string_view::npos)
      throw InputError(display_name, line, "expected text, got a NUL byte");
    if (raw.size() > kMaxLineLength)
      throw InputError(display_name, line,
                       fmt::format("expected a line of at most {} characters, got {}",
                                   kMaxLineLength, raw.size()));
    std::string_view l = trim(raw);
    if (isComment(l)) continue;
    if (p.form == Form::Basic) {
      const auto [basic_number, body] = leadingNumber(l);
      (void)basic_number;
      const std::string u = upper(body);
      if (u.starts_with("REM") || body.starts_with('\'')) continue;
      const auto literal = basicPrint(body, display_name, line);
      if (!literal) {
        if (!u.starts_with("OPEN") && u != "END" && !u.starts_with("CLOSE"))
          p.notes.push_back(fmt::format("{}:{}: BASIC line sends nothing, passed over: {}",
                                        display_name, line, quoted(body)));
        continue;
      }
      l = trim(*literal);
      if (l.empty()) continue;
    }
    const auto [number, body] = leadingNumber(l);
    if (number < 0) {
      p.direct.push_back(readCommand(l, 0, display_name, line));
      const Statement& st = p.direct.back();
      if (st.spec->name == "NW" && !stored.empty())
        throw InputError(display_name, line,
                         "expected NW before the numbered lines (here it would clear the lines "
                         "stored above it)");
      if (st.spec->name == "DL") {
        // DL deletes the lines stored above it: they may be stored again below it.
        const int a = st.integer(0), b = st.has(1) ? st.integer(1) : a;
        for (int k = std::min(a, b); k <= std::max(a, b); ++k) stored.erase(k), first_line.erase(k);
      }
      continue;
    }
    if (number < 1 || number > kMaxLine)
      throw InputError(display_name, line,
                       fmt::format("expected a line number in 1..{}, got {}", kMaxLine,
                                   number > kMaxLine * 1000L
                                       ? std::string(l.substr(0, l.find_first_not_of("0123456789")))
                                       : std::to_string(number)));
    const int n = static_cast<int>(number);
    if (const auto it = first_line.find(n); it != first_line.end())
      throw InputError(
          display_name, line,
          fmt::format("expected each line number once, got {} again (first on line {})", n,
                      it->second));
    first_line[n] = line;
    stored[n] = readCommand(body, n, display_name, line);
  }
  if (p.form == Form::Stream && !stored.empty()) p.form = Form::Stored;
  for (auto& [n, s] : stored) p.stored.push_back(std::move(s));
  return p;
}

MovemasterProgram loadMovemaster(const std::string& path) {
  return parseMovemaster(readTextFile(path), path);
}

bool hasMovemasterExtension(const std::filesystem::path& path) {
  const std::string e = upper(path.extension().string());
  return e == ".MVM" || e == ".BAS";
}

bool isMovemasterFile(const std::filesystem::path& path, std::string_view text) {
  if (upper(path.extension().string()) == ".PTS") return false;
  if (hasMovemasterExtension(path)) return true;
  // A `.pts` under another name: its first section header.
  for (const TextLine& line : TextLines(text)) {
    const std::string_view l = trim(line.text);
    if (l.empty() || l.front() == '#') continue;
    return l != "JOINT ANGLES";
  }
  return false;
}

}  // namespace olp::movemaster
