// The Movie.BYU polygon format (docs/formats.md): a header `nparts nvertices npolygons nedges`,
// one `first_polygon last_polygon` line per part, the vertices as x y z triples (any number
// per line), then the connectivity list of 1-based indices with each polygon's last index
// negative.

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/core/lines.hpp"
#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"

namespace olp {
namespace {

struct Token {
  std::string_view text;
  int line = 0;
};

struct Lines {
  std::vector<std::vector<Token>> lines;  ///< non-blank lines, in order
};

Lines tokenize(std::string_view text) {
  Lines out;
  for (const TextLine& text_line : TextLines(text)) {
    const std::string_view line = text_line.text;
    const int line_no = text_line.number;
    std::vector<Token> tokens;
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) tokens.push_back({line.substr(i, j - i), line_no});
      i = j;
    }
    if (!tokens.empty()) out.lines.push_back(std::move(tokens));
  }
  return out;
}

class ByuReader {
 public:
  ByuReader(std::string_view text, const std::string& name) : name_(name) {
    // A NUL or a byte that is not UTF-8 is an error on its line, before any token quotes it.
    for (const TextLine& line : TextLines(text))
      if (std::string problem = lineProblem(line.text); !problem.empty()) fail(line.number, problem);
    lines_ = tokenize(text);
  }

  MeshParts read() {
    readHeader();
    readParts();
    readVertices();
    readConnectivity();
    return build();
  }

 private:
  [[noreturn]] void fail(int line, std::string_view message) const {
    throw InputError(name_, line, std::string(message));
  }
  int lastLine() const { return lines_.lines.empty() ? 1 : lines_.lines.back().back().line; }

  long count(const Token& t, std::string_view what, long lo) const {
    auto v = parseInt(t.text);
    if (!v) fail(t.line, fmt::format("header: {}: expected an integer, got '{}'", what, clipped(t.text)));
    if (*v < lo) fail(t.line, fmt::format("header: {} must be at least {}, got {}", what, lo, *v));
    return *v;
  }

  void readHeader() {
    if (lines_.lines.empty())
      fail(1, "expected the header (nparts nvertices npolygons nedges), the file is empty");
    const auto& h = lines_.lines[0];
    if (h.size() != 4)
      fail(h[0].line, fmt::format("header: expected 4 numbers (nparts nvertices npolygons "
                                  "nedges), got {}",
                                  h.size()));
    nparts_ = count(h[0], "nparts", 1);
    nvertices_ = count(h[1], "nvertices", 3);
    npolygons_ = count(h[2], "npolygons", 1);
    nedges_ = count(h[3], "nedges", 3);
    if (npolygons_ < nparts_)
      fail(h[0].line, fmt::format("header: {} parts need at least as many polygons, got {}",
                                  nparts_, npolygons_));
  }

  void readParts() {
    long next_first = 1;
    for (long p = 1; p <= nparts_; ++p) {
      if (static_cast<size_t>(p) >= lines_.lines.size())
        fail(lastLine(), fmt::format("expected {} part lines (first_polygon last_polygon) after "
                                     "the header, the file ends after {}",
                                     nparts_, p - 1));
      const auto& l = lines_.lines[p];
      if (l.size() != 2)
        fail(l[0].line, fmt::format("part {}: expected 2 numbers (first_polygon last_polygon), "
                                    "got {}",
                                    p, l.size()));
      long range[2];
      for (int k = 0; k < 2; ++k) {
        auto v = parseInt(l[k].text);
        if (!v)
          fail(l[k].line,
               fmt::format("part {}: expected a polygon number, got '{}'", p, clipped(l[k].text)));
        range[k] = *v;
      }
      const int line = l[0].line;
      if (range[0] != next_first)
        fail(line,
             fmt::format("part {}: expected its polygons to start at {}{}, got {}", p, next_first,
                         p == 1 ? "" : fmt::format(" (after part {})", p - 1), range[0]));
      if (range[1] < range[0])
        fail(line,
             fmt::format("part {}: polygon range {}..{} is out of order", p, range[0], range[1]));
      if (range[1] > npolygons_)
        fail(line, fmt::format("part {}: polygon {} is beyond the header's {} polygons", p,
                               range[1], npolygons_));
      if (p == nparts_ && range[1] != npolygons_)
        fail(line, fmt::format("the parts cover polygons 1..{}, the header says {} polygons",
                               range[1], npolygons_));
      part_last_.push_back(range[1]);
      part_lines_.push_back(line);
      if (p < nparts_) next_first = range[1] + 1;  // range[1] < npolygons_: no overflow
    }
    // The remaining lines hold the vertices and the connectivity.
    for (size_t i = static_cast<size_t>(nparts_) + 1; i < lines_.lines.size(); ++i)
      for (const Token& t : lines_.lines[i]) rest_.push_back(t);
  }

  void readVertices() {
    // Compared before multiplying: a count near 2^63 would wrap.
    if (static_cast<size_t>(nvertices_) > rest_.size() / 3)
      fail(lastLine(), fmt::format("expected {} vertices (3 numbers each), the file ends after {} "
                                   "numbers",
                                   nvertices_, rest_.size()));
    const size_t need = static_cast<size_t>(nvertices_) * 3;
    vertices_.reserve(static_cast<size_t>(nvertices_));
    for (size_t v = 0; v < static_cast<size_t>(nvertices_); ++v) {
      double c[3];
      for (size_t k = 0; k < 3; ++k) {
        const Token& t = rest_[3 * v + k];
        auto x = parseDouble(t.text);
        if (!x) fail(t.line, fmt::format("vertex {}: expected a number, got '{}'", v + 1, clipped(t.text)));
        if (const double most = ranges::kShapeSize.hi; std::abs(*x) > most)
          fail(t.line, fmt::format("vertex {}: expected a coordinate within -{}..{} mm, got {}",
                                   v + 1, formatNumber(most), formatNumber(most), clipped(t.text)));
        c[k] = *x;
      }
      vertices_.emplace_back(c[0], c[1], c[2]);
    }
    next_ = need;
  }

  void readConnectivity() {
    std::vector<int> polygon;
    int polygon_line = 0;
    long entries = 0;
    for (; next_ < rest_.size(); ++next_) {
      const Token& t = rest_[next_];
      const long number = static_cast<long>(polygons_.size()) + 1;
      if (number > npolygons_)
        fail(t.line,
             fmt::format("polygon {} is beyond the header's {} polygons", number, npolygons_));
      auto v = parseInt(t.text);
      if (!v)
        fail(t.line, fmt::format("polygon {}: expected a vertex index, got '{}'", number, clipped(t.text)));
      if (*v == 0)
        fail(t.line, fmt::format("polygon {}: vertex index 0 (indices are 1-based)", number));
      // Compared before negating: -(-2^63) is out of range.
      if (*v < -nvertices_ || *v > nvertices_)
        fail(t.line, fmt::format("polygon {}: vertex index {} out of range 1..{}", number,
                                 t.text.front() == '-' ? t.text.substr(1) : t.text, nvertices_));
      const long index = *v < 0 ? -*v : *v;
      ++entries;
      polygon.push_back(static_cast<int>(index - 1));
      polygon_line = t.line;
      if (*v < 0) {
        if (polygon.size() < 3)
          fail(t.line, fmt::format("polygon {}: expected at least 3 vertices, got {}", number,
                                   polygon.size()));
        polygons_.push_back(std::move(polygon));
        polygon.clear();
      }
    }
    if (!polygon.empty())
      fail(polygon_line,
           fmt::format("polygon {} is never closed by a negative index", polygons_.size() + 1));
    if (static_cast<long>(polygons_.size()) != npolygons_)
      fail(lastLine(),
           fmt::format("expected {} polygons (header), got {}", npolygons_, polygons_.size()));
    if (entries != nedges_)
      fail(lastLine(), fmt::format("the connectivity list has {} entries, the header says {} "
                                   "edges",
                                   entries, nedges_));
  }

  MeshParts build() const {
    MeshParts out;
    size_t first = 0;
    // One map for all the parts, reset where a part used it: many parts cost no more than one.
    std::vector<int> map(vertices_.size(), -1);
    for (size_t part = 0; part < part_last_.size(); ++part) {
      const long last = part_last_[part];
      // Each part gets the vertices it uses, in the file's order.
      std::vector<int> used;
      for (size_t p = first; p < static_cast<size_t>(last); ++p)
        for (int i : polygons_[p])
          if (map[i] < 0) {
            map[i] = 0;
            used.push_back(i);
          }
      std::sort(used.begin(), used.end());
      TriangleMesh m;
      for (int i : used) {
        map[i] = static_cast<int>(m.vertices.size());
        m.vertices.push_back(vertices_[i]);
      }
      for (size_t p = first; p < static_cast<size_t>(last); ++p) {
        const auto& poly = polygons_[p];
        for (size_t k = 1; k + 1 < poly.size(); ++k)
          m.triangles.emplace_back(map[poly[0]], map[poly[k]], map[poly[k + 1]]);
      }
      // A part without area has no surface to measure or to settle (and the writer could
      // not write its repeated vertices back as a file of at least 3).
      const bool area = std::any_of(m.triangles.begin(), m.triangles.end(), [&](const auto& t) {
        return (m.vertices[t[1]] - m.vertices[t[0]])
                   .cross(m.vertices[t[2]] - m.vertices[t[0]])
                   .squaredNorm() > 0;
      });
      if (!area)
        fail(part_lines_[part],
             fmt::format("part {}: its polygons have no area (each is degenerate)", part + 1));
      out.parts.push_back(std::move(m));
      out.names.emplace_back();
      for (int i : used) map[i] = -1;
      first = static_cast<size_t>(last);
    }
    return out;
  }

  std::string name_;
  Lines lines_;
  long nparts_ = 0, nvertices_ = 0, npolygons_ = 0, nedges_ = 0;
  std::vector<long> part_last_;
  std::vector<int> part_lines_;
  std::vector<Token> rest_;
  size_t next_ = 0;
  std::vector<Vec3> vertices_;
  std::vector<std::vector<int>> polygons_;
};

}  // namespace

MeshParts parseByu(std::string_view text, const std::string& display_name) {
  return ByuReader(text, display_name).read();
}

MeshParts readByu(const std::string& path) {
  const std::string text = readTextFile(path);
  return parseByu(text, path);
}

std::string writeByu(const MeshParts& mesh) {
  if (mesh.parts.empty()) throw std::invalid_argument("writeByu: no parts");
  size_t nvertices = 0, ntriangles = 0;
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    if (mesh.parts[p].triangles.empty())
      throw std::invalid_argument(fmt::format("writeByu: part {} has no triangles", p + 1));
    nvertices += mesh.parts[p].vertices.size();
    ntriangles += mesh.parts[p].triangles.size();
  }
  std::string out =
      fmt::format("{} {} {} {}\n", mesh.parts.size(), nvertices, ntriangles, 3 * ntriangles);
  size_t first = 1;
  for (const TriangleMesh& m : mesh.parts) {
    out += fmt::format("{} {}\n", first, first + m.triangles.size() - 1);
    first += m.triangles.size();
  }
  for (const TriangleMesh& m : mesh.parts)
    for (const Vec3& v : m.vertices)
      out +=
          fmt::format("{} {} {}\n", formatNumber(v.x()), formatNumber(v.y()), formatNumber(v.z()));
  int offset = 1;
  for (const TriangleMesh& m : mesh.parts) {
    for (const Eigen::Vector3i& t : m.triangles)
      out += fmt::format("{} {} {}\n", t[0] + offset, t[1] + offset, -(t[2] + offset));
    offset += static_cast<int>(m.vertices.size());
  }
  return out;
}

}  // namespace olp
