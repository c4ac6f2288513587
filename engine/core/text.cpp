#include "engine/core/text.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/core/error.hpp"
#include "engine/core/lines.hpp"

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

void TextLines::iterator::load() {
  if (pos_ >= text_.size()) {
    pos_ = std::string_view::npos;
    return;
  }
  size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line_.text = text_.substr(pos_, end - pos_);
  if (!line_.text.empty() && line_.text.back() == '\r') line_.text.remove_suffix(1);
  ++line_.number;
  next_ = end + 1;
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
    // Read back with from_chars: std::stod throws on subnormal values (1e-310).
    double back = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), back);
    if (ec == std::errc() && ptr == s.data() + s.size() && back == v) return s;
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

std::string clipped(std::string_view token) {
  if (token.size() <= kQuoteLength) return std::string(token);
  size_t n = kQuoteLength;
  // Back up to the start of a UTF-8 character (at most three continuation bytes).
  for (int k = 0; k < 3 && n > 0 && (static_cast<unsigned char>(token[n]) & 0xC0) == 0x80; ++k) --n;
  return std::string(token.substr(0, n)) + "...";
}

std::optional<size_t> invalidUtf8At(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the second byte's range (RFC 3629, table 3-7)
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) len = 3, lo = 0xA0;
    else if (c == 0xED) len = 3, hi = 0x9F;  // no surrogates
    else if (c >= 0xE1 && c <= 0xEF) len = 3;
    else if (c == 0xF0) len = 4, lo = 0x90;
    else if (c == 0xF4) len = 4, hi = 0x8F;
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else return i;
    if (i + len > n || s[i + 1] < lo || s[i + 1] > hi) return i;
    for (size_t k = 2; k < len; ++k)
      if ((s[i + k] & 0xC0) != 0x80) return i;
    i += len;
  }
  return std::nullopt;
}

std::string lineProblem(std::string_view line) {
  if (const size_t nul = line.find('\0'); nul != std::string_view::npos)
    return fmt::format("a NUL byte at column {}", nul + 1);
  if (const auto bad = invalidUtf8At(line))
    return fmt::format("a byte that is not UTF-8 text (0x{:02x}) at column {}",
                       static_cast<unsigned char>(line[*bad]), *bad + 1);
  return {};
}

std::string describe(const Range& range) {
  return fmt::format("expected a value in {}..{}{}{}", formatNumber(range.lo),
                     formatNumber(range.hi), range.unit.empty() ? "" : " ", range.unit);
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
  if (!v)
    fail(fmt::format("{}: expected a number, got '{}'", what,
                     i < fields.size() ? clipped(fields[i]) : ""));
  return *v;
}

double Record::bounded(size_t i, std::string_view what) const {
  const double v = number(i, what);
  if (std::abs(v) > kMaxMagnitude)
    fail(fmt::format("{}: expected a value within -1e6..1e6, got {}", what, clipped(fields[i])));
  return v;
}

double Record::inRange(size_t i, std::string_view what, const Range& range) const {
  const double v = number(i, what);
  if (!range.contains(v)) fail(fmt::format("{}: {}, got {}", what, describe(range), clipped(fields[i])));
  return v;
}

double Record::shapeSize(size_t i, std::string_view what) const {
  const double v = number(i, what);
  if (v <= 0) fail(fmt::format("{} must be positive, got {}", what, clipped(fields[i])));
  if (!ranges::kShapeSize.contains(v))
    fail(fmt::format("{}: {}, got {}", what, describe(ranges::kShapeSize), clipped(fields[i])));
  return v;
}

long Record::integer(size_t i, std::string_view what, long lo, long hi) const {
  auto v = i < fields.size() ? parseInt(fields[i]) : std::nullopt;
  if (!v)
    fail(fmt::format("{}: expected an integer, got '{}'", what,
                     i < fields.size() ? clipped(fields[i]) : ""));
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

std::string nearestName(std::string_view word, const std::vector<std::string_view>& candidates) {
  // Levenshtein distance, one row at a time.
  auto distance = [](std::string_view a, std::string_view b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diagonal = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  size_t best_d = 0;
  for (std::string_view c : candidates) {
    const size_t d = distance(word, c);
    if (best.empty() || d < best_d) best = std::string(c), best_d = d;
  }
  return best;
}

SectionFile parseSectionText(std::string_view text, std::string display_name,
                             const std::vector<std::string_view>& known,
                             const std::vector<std::string_view>& word_sections) {
  SectionFile out;
  out.path = std::move(display_name);
  for (const TextLine& text_line : TextLines(text)) {
    const int line_no = text_line.number;
    std::string_view line = text_line.text;
    out.last_line = line_no;
    if (std::string problem = lineProblem(line); !problem.empty()) out.fail(line_no, problem);
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    auto fields = splitFields(line);
    if (fields.empty()) continue;
    // Shaped like a header: upper-case words, optionally followed by one index ("CAMERA 3").
    bool header = isHeaderWord(fields[0]);
    size_t words = 0;
    while (header && words < fields.size() && isHeaderWord(fields[words])) ++words;
    if (header && words < fields.size())
      header = (words + 1 == fields.size()) && isIndex(fields.back());
    std::string name;
    if (header) {
      for (size_t i = 0; i < words; ++i) name += (i ? " " : "") + fields[i];
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        // One upper-case word alone in a section that takes words is a record (a model named
        // TINY); anything else shaped like a header is a section this file does not have.
        if (words == 1 && fields.size() == 1 && !out.sections.empty() &&
            std::find(word_sections.begin(), word_sections.end(), out.sections.back().name) !=
                word_sections.end()) {
          header = false;
        } else {
          std::string header_text = name;
          if (words < fields.size()) header_text += " " + fields.back();
          const std::string nearest = nearestName(name, known);
          out.fail(line_no, fmt::format("unknown section '{}'{}", clipped(header_text),
                                        nearest.empty()
                                            ? std::string()
                                            : fmt::format(" (the nearest known one is {})",
                                                          nearest)));
        }
      }
    }
    if (header) {
      Section s;
      s.line = line_no;
      s.name = name;
      s.header = s.name;
      if (words < fields.size()) {
        s.index = parseInt(fields.back());
        s.header += " " + fields.back();
      }
      out.sections.push_back(std::move(s));
    } else {
      if (out.sections.empty())
        out.fail(line_no, fmt::format("expected a section header before '{}'", clipped(fields[0])));
      Record r;
      r.path = out.path;
      r.section = out.sections.back().header;
      r.line = line_no;
      r.fields = std::move(fields);
      out.sections.back().records.push_back(std::move(r));
    }
  }
  return out;
}

std::string readTextFile(const std::filesystem::path& path) {
  // Opened without blocking (a FIFO with no writer would wait forever), then taken only if it
  // is a regular file, as meshes are.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      throw InputError(path.string(), 0, "is a folder, not a file");
    throw InputError(path.string(), 0, "cannot read the file");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path.string(), 0, "cannot read the file");
  if (S_ISDIR(st.st_mode)) throw InputError(path.string(), 0, "is a folder, not a file");
  if (!S_ISREG(st.st_mode))
    throw InputError(path.string(), 0, "cannot read the file: not a regular file");
  constexpr size_t kLimit = size_t(256) << 20;
  if (static_cast<unsigned long long>(st.st_size) > kLimit)
    throw InputError(path.string(), 0, "the file is larger than 256 MiB");
  // A regular file never blocks; clear O_NONBLOCK all the same.
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string out;
  char block[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, block, sizeof block);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path.string(), 0, "error while reading the file");
    if (n == 0) break;
    out.append(block, static_cast<size_t>(n));
    if (out.size() > kLimit) throw InputError(path.string(), 0, "the file is larger than 256 MiB");
  }
  return out;
}

namespace {

namespace fs = std::filesystem;

std::string why(int err) { return std::strerror(err); }

// Where writing `path` lands: the final target of a chain of symbolic links (relative links
// resolved against the folder of the link), or the path itself.
fs::path linkTarget(fs::path path) {
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(path, ec))) return path;
    const fs::path next = fs::read_symlink(path, ec);
    if (ec) return path;
    path = next.is_absolute() ? next : path.parent_path() / next;
  }
  throw InputError(path.string(), 0, "cannot write the file (too many symbolic links)");
}

bool writeAll(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    content.remove_prefix(static_cast<size_t>(n));
  }
  return true;
}

struct Pending {
  std::string name;  ///< as the user gave it, for messages
  fs::path target;   ///< where it lands
  fs::path tmp;      ///< the temporary file beside it; empty for a device or pipe
  int fd = -1;       ///< the open device or pipe
  bool truncate = false;  ///< it is a regular file after all (/dev/stdout > file)
  std::string_view content;
};

}  // namespace

void writeFilesAtomically(const std::vector<OutputFile>& outputs) {
  static std::atomic<unsigned> counter{0};
  std::vector<Pending> pending;
  auto discard = [&pending] {
    for (Pending& p : pending) {
      if (p.fd >= 0) ::close(p.fd);
      if (!p.tmp.empty()) ::unlink(p.tmp.c_str());
      p.fd = -1;
      p.tmp.clear();
    }
  };
  try {
    // Everything that can fail before anything is replaced: temporary files written whole,
    // devices and pipes opened.
    for (const OutputFile& o : outputs) {
      Pending p;
      p.name = o.path.string();
      p.content = o.content;
      struct stat st {};
      const bool exists = ::stat(o.path.c_str(), &st) == 0;  // through links
      if (exists && S_ISDIR(st.st_mode))
        throw InputError(p.name, 0, "cannot write the file: it is a folder");
      // Devices and pipes, and what /dev/stdout or /proc/self/fd/N stand for, are written
      // straight into: they cannot be replaced.
      if (exists && (!S_ISREG(st.st_mode) || p.name.starts_with("/dev/") ||
                     p.name.starts_with("/proc/"))) {
        p.fd = ::open(o.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
        p.truncate = S_ISREG(st.st_mode);  // emptied when written, not before
        if (p.fd < 0) throw InputError(p.name, 0, fmt::format("cannot write the file ({})", why(errno)));
        pending.push_back(std::move(p));
        continue;
      }
      if (exists) {
        // A regular file, perhaps through links: replaced where it really is.
        std::error_code ec;
        p.target = fs::canonical(o.path, ec);
        if (ec) p.target = linkTarget(o.path);
      } else {
        p.target = linkTarget(o.path);  // a new file, or where a dangling link points
      }
      const fs::path dir = p.target.has_parent_path() ? p.target.parent_path() : fs::path(".");
      p.tmp = dir / fmt::format(".{}.tmp{}.{}", p.target.filename().string(), ::getpid(),
                                counter++);
      const int fd = ::open(p.tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd < 0) {
        const int err = errno;
        p.tmp.clear();
        throw InputError(p.name, 0, fmt::format("cannot write the file ({})", why(err)));
      }
      pending.push_back(std::move(p));
      Pending& q = pending.back();
      // A file that is replaced keeps its permissions; a new one gets those of the umask.
      const bool ok = writeAll(fd, q.content) && (!exists || ::fchmod(fd, st.st_mode & 07777) == 0);
      const int err = errno;
      if (::close(fd) != 0 || !ok)
        throw InputError(q.name, 0, fmt::format("error while writing the file ({})", why(err)));
    }
    // Devices and pipes first (they can still fail: /dev/full), then the renames.
    for (Pending& p : pending) {
      if (p.fd < 0) continue;
      const bool ok = (!p.truncate || ::ftruncate(p.fd, 0) == 0) && writeAll(p.fd, p.content);
      const int err = errno;
      const int fd = p.fd;
      p.fd = -1;
      if (::close(fd) != 0 || !ok)
        throw InputError(p.name, 0, fmt::format("error while writing the file ({})", why(err)));
    }
    for (Pending& p : pending) {
      if (p.tmp.empty()) continue;
      if (::rename(p.tmp.c_str(), p.target.c_str()) != 0)
        throw InputError(p.name, 0,
                         fmt::format("cannot move the written file into place ({})", why(errno)));
      p.tmp.clear();
    }
  } catch (...) {
    discard();
    throw;
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
  writeFilesAtomically({OutputFile{path, std::string(content)}});
}

}  // namespace olp
