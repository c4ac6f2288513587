#include "engine/core/text.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "engine/core/error.hpp"

namespace olp {

std::optional<double> parseDouble(std::string_view s) {
  // from_chars takes no '+'; strip one, and take no sign after it ("+-2").
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) return std::nullopt;
  }
  if (s.empty()) return std::nullopt;
  double v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long> parseInt(std::string_view s) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return std::nullopt;
  }
  long v = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::vector<std::string> splitFields(std::string_view line) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.emplace_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string formatNumber(double v) {
  if (v == 0.0) return "0";  // also folds -0
  for (int prec = 6; prec <= 17; ++prec) {
    std::string s = fmt::format("{:.{}g}", v, prec);
    if (std::stod(s) == v) return s;
  }
  return fmt::format("{:.17g}", v);
}

std::string formatFixed(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::optional<std::vector<double>> parseNumberList(std::string_view s) {
  std::vector<double> out;
  size_t i = 0;
  while (true) {
    size_t j = s.find(',', i);
    std::string_view item = s.substr(i, j == std::string_view::npos ? s.npos : j - i);
    while (!item.empty() && std::isspace(static_cast<unsigned char>(item.front()))) item.remove_prefix(1);
    while (!item.empty() && std::isspace(static_cast<unsigned char>(item.back()))) item.remove_suffix(1);
    auto v = parseDouble(item);
    if (!v) return std::nullopt;
    out.push_back(*v);
    if (j == std::string_view::npos) break;
    i = j + 1;
  }
  return out;
}

void Record::fail(std::string_view message) const {
  throw InputError(path, line, fmt::format("{}: {}", section, message));
}

void Record::expectFields(size_t n, std::string_view layout) const {
  if (fields.size() != n)
    fail(fmt::format("expected {} field{} ({}), got {}", n, n == 1 ? "" : "s", layout,
                     fields.size()));
}

void Record::expectFields(size_t lo, size_t hi, std::string_view layout) const {
  if (fields.size() < lo || fields.size() > hi)
    fail(fmt::format("expected {} to {} fields ({}), got {}", lo, hi, layout, fields.size()));
}

double Record::number(size_t i, std::string_view what) const {
  auto v = i < fields.size() ? parseDouble(fields[i]) : std::nullopt;
  if (!v) fail(fmt::format("{}: expected a number, got '{}'", what, i < fields.size() ? fields[i] : ""));
  return *v;
}

long Record::integer(size_t i, std::string_view what, long lo, long hi) const {
  auto v = i < fields.size() ? parseInt(fields[i]) : std::nullopt;
  if (!v) fail(fmt::format("{}: expected an integer, got '{}'", what, i < fields.size() ? fields[i] : ""));
  if (*v < lo || *v > hi) fail(fmt::format("{} {} out of range {}..{}", what, *v, lo, hi));
  return *v;
}

void SectionFile::fail(int line, std::string_view message) const {
  throw InputError(path, line, std::string(message));
}

namespace {
bool isHeaderWord(const std::string& w) {
  if (w.empty()) return false;
  for (char c : w)
    if (!(std::isupper(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}
bool isIndex(const std::string& w) {
  for (char c : w)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return !w.empty();
}
}  // namespace

SectionFile parseSectionText(std::string_view text, std::string display_name) {
  SectionFile out;
  out.path = std::move(display_name);
  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    auto fields = splitFields(line);
    if (fields.empty()) {
      if (end == text.size()) break;
      continue;
    }
    // A header: upper-case words, optionally followed by one index ("CAMERA 3").
    bool header = isHeaderWord(fields[0]);
    size_t words = 0;
    while (header && words < fields.size() && isHeaderWord(fields[words])) ++words;
    if (header && words < fields.size())
      header = (words + 1 == fields.size()) && isIndex(fields.back());
    if (header) {
      Section s;
      s.line = line_no;
      for (size_t i = 0; i < words; ++i) s.name += (i ? " " : "") + fields[i];
      s.header = s.name;
      if (words < fields.size()) {
        s.index = parseInt(fields.back());
        s.header += " " + fields.back();
      }
      out.sections.push_back(std::move(s));
    } else {
      if (out.sections.empty())
        out.fail(line_no, fmt::format("expected a section header before '{}'", fields[0]));
      Record r;
      r.path = out.path;
      r.section = out.sections.back().header;
      r.line = line_no;
      r.fields = std::move(fields);
      out.sections.back().records.push_back(std::move(r));
    }
    if (end == text.size()) break;
  }
  return out;
}

std::string readTextFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), 0, "error while reading the file");
  return ss.str();
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const fs::path tmp = dir / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string(), 0, "cannot write the file");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path.string(), 0, "error while writing the file");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path.string(), 0, "cannot move the written file into place");
  }
}

}  // namespace olp
