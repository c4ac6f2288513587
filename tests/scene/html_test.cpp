// The HTML report of a fault scene (a held block set down onto a fixture pin): the page parses
// as well-formed markup, its findings table has one row per finding with the finding's kind
// and bodies, the clearance chart has its curve, threshold and markers, and the views draw
// the finding's two bodies highlighted. The page is parsed, not searched for words.

#include "engine/scene/html.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/html_escape.hpp"
#include "engine/core/text.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/vet/vet.hpp"
#include "geometry/temp_dir.hpp"
#include "support/fixture_scene.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

// --- a small strict parser for XML-compatible markup --------------------------------------

struct Node {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<std::unique_ptr<Node>> children;
  std::string text;  ///< this element's own text, references decoded

  std::string attr(const std::string& a) const {
    auto it = attrs.find(a);
    return it == attrs.end() ? "" : it->second;
  }
  bool hasClass(const std::string& c) const {
    std::istringstream in(attr("class"));
    for (std::string w; in >> w;)
      if (w == c) return true;
    return false;
  }
  std::string textContent() const {
    std::string s = text;
    for (const auto& c : children) s += c->textContent();
    return s;
  }
};

class Parser {
 public:
  explicit Parser(std::string s) : s_(std::move(s)) {}

  // The document's root element; throws std::runtime_error saying where the markup breaks.
  std::unique_ptr<Node> parse() {
    skipSpace();
    if (s_.compare(i_, 9, "<!DOCTYPE") == 0) i_ = need(s_.find('>', i_)) + 1;
    skipMisc();
    auto root = std::make_unique<Node>();
    std::vector<Node*> stack{root.get()};
    while (i_ < s_.size()) {
      if (s_.compare(i_, 4, "<!--") == 0) {
        i_ = need(s_.find("-->", i_)) + 3;
      } else if (s_.compare(i_, 2, "</") == 0) {
        const size_t end = need(s_.find('>', i_));
        const std::string name = s_.substr(i_ + 2, end - i_ - 2);
        if (stack.size() < 2 || stack.back()->name != name)
          fail("</" + name + "> closes <" + stack.back()->name + ">");
        stack.pop_back();
        i_ = end + 1;
      } else if (s_[i_] == '<') {
        auto node = std::make_unique<Node>();
        Node* n = node.get();
        const bool closed = readTag(*n);
        stack.back()->children.push_back(std::move(node));
        if (!closed) stack.push_back(n);
      } else {
        const size_t end = std::min(s_.find('<', i_), s_.size());
        stack.back()->text += decode(s_.substr(i_, end - i_));
        i_ = end;
      }
    }
    if (stack.size() != 1) fail("<" + stack.back()->name + "> is never closed");
    if (root->children.size() != 1) fail("expected one root element");
    return std::move(root->children.front());
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("at offset " + std::to_string(i_) + ": " + what);
  }
  size_t need(size_t pos) const {
    if (pos == std::string::npos) fail("unterminated markup");
    return pos;
  }
  void skipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void skipMisc() { skipSpace(); }
  static bool nameChar(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':';
  }
  std::string readName() {
    const size_t b = i_;
    while (i_ < s_.size() && nameChar(s_[i_])) ++i_;
    if (b == i_) fail("expected a name");
    return s_.substr(b, i_ - b);
  }
  // Reads <name a="v" ...> or <name .../>; true when it closes itself.
  bool readTag(Node& n) {
    ++i_;
    n.name = readName();
    for (;;) {
      skipSpace();
      if (i_ >= s_.size()) fail("unterminated tag <" + n.name + ">");
      if (s_.compare(i_, 2, "/>") == 0) return i_ += 2, true;
      if (s_[i_] == '>') return ++i_, false;
      const std::string a = readName();
      skipSpace();
      if (i_ >= s_.size() || s_[i_] != '=') fail("attribute " + a + " without a value");
      ++i_;
      skipSpace();
      if (i_ >= s_.size() || s_[i_] != '"') fail("attribute " + a + " not in double quotes");
      const size_t end = need(s_.find('"', i_ + 1));
      const std::string raw = s_.substr(i_ + 1, end - i_ - 1);
      if (raw.find('<') != std::string::npos) fail("'<' in attribute " + a);
      if (!n.attrs.emplace(a, decode(raw)).second) fail("attribute " + a + " twice");
      i_ = end + 1;
    }
  }
  // Character references: the five named ones of XML and numeric ones; a bare '&' or '>'
  // outside markup is an error here (the report escapes them all).
  std::string decode(const std::string& raw) const {
    std::string out;
    for (size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '>') fail("unescaped '>' in text");
      if (raw[k] != '&') {
        out += raw[k];
        continue;
      }
      const size_t semi = raw.find(';', k);
      if (semi == std::string::npos) fail("bare '&'");
      const std::string ref = raw.substr(k + 1, semi - k - 1);
      static const std::map<std::string, std::string> named = {
          {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}};
      if (auto it = named.find(ref); it != named.end()) {
        out += it->second;
      } else if (ref.size() > 1 && ref[0] == '#' &&
                 ref.find_first_not_of("0123456789", 1) == std::string::npos) {
        const long c = std::strtol(ref.c_str() + 1, nullptr, 10);
        if (c < 128)
          out += static_cast<char>(c);
        else
          out += "?";  // any non-ASCII character; the tests only compare ASCII text
      } else {
        fail("unknown reference &" + ref + ";");
      }
      k = semi;
    }
    return out;
  }

  std::string s_;
  size_t i_ = 0;
};

void collect(const Node& n, const std::function<bool(const Node&)>& pred,
             std::vector<const Node*>& out) {
  if (pred(n)) out.push_back(&n);
  for (const auto& c : n.children) collect(*c, pred, out);
}
std::vector<const Node*> all(const Node& n, const std::function<bool(const Node&)>& pred) {
  std::vector<const Node*> out;
  collect(n, pred, out);
  return out;
}
std::vector<const Node*> byName(const Node& n, const std::string& name) {
  return all(n, [&](const Node& x) { return x.name == name; });
}
const Node* byId(const Node& n, const std::string& id) {
  auto v = all(n, [&](const Node& x) { return x.attr("id") == id; });
  return v.size() == 1 ? v.front() : nullptr;
}

// --- the fault scene -----------------------------------------------------------------------

struct Scene {
  Cell cell;
  Program program;
  Report report;
  std::optional<vet::VetResult> vetted;  ///< the run's trace refers to cell and program
};

const Scene& faultScene() {
  static Scene s = [] {
    Scene sc;
    sc.cell = parseCell(test::kFixtureCell, "fixture.olp", "",
                        [](const std::string&, const std::string&) { return test::rvm1(); });
    sc.program = parseProgram(test::kFixtureProgram, "fixture.pts");
    checkProgramForCell(sc.program, sc.cell);
    return sc;
  }();
  if (!s.vetted) {
    vet::VetSettings vs;
    vs.checks = s.cell.checks;
    s.vetted.emplace(vet::vetProgramTraced(s.cell, s.program, vs, "fixture.olp", "fixture.pts"));
    s.report = s.vetted->report;
  }
  return s;
}

// Writes the page to a file as `olp vet --html` does, reads it back and parses it.
std::unique_ptr<Node> writeAndParse(const Report& r) {
  const Scene& sc = faultScene();
  test::TempDir dir;
  const auto file = dir.path() / "report.html";
  writeFileAtomically(file, reportHtml(r, sc.vetted->trace));
  return Parser(readTextFile(file)).parse();
}

std::vector<std::pair<double, double>> polylinePoints(const Node& n) {
  std::vector<std::pair<double, double>> out;
  std::istringstream in(n.attr("points"));
  for (std::string xy; in >> xy;) {
    const size_t comma = xy.find(',');
    EXPECT_NE(comma, std::string::npos) << xy;
    const auto x = parseDouble(xy.substr(0, comma)), y = parseDouble(xy.substr(comma + 1));
    EXPECT_TRUE(x && y) << xy;
    if (x && y) out.emplace_back(*x, *y);
  }
  return out;
}

TEST(ReportHtml, FaultSceneHasItsFindingAndPictures) {
  const Scene& sc = faultScene();
  const Report& r = sc.report;
  ASSERT_EQ(r.verdict(), "fail");
  ASSERT_FALSE(r.findings.empty());

  std::unique_ptr<Node> root;
  ASSERT_NO_THROW(root = writeAndParse(r));
  EXPECT_EQ(root->name, "html");
  EXPECT_EQ(root->attr("xmlns"), "http://www.w3.org/1999/xhtml");
  ASSERT_NE(byId(*root, "verdict"), nullptr);
  EXPECT_EQ(byId(*root, "verdict")->textContent(), "fail");

  // One row per finding, its kind and bodies in their cells.
  const Node* table = byId(*root, "findings");
  ASSERT_NE(table, nullptr);
  const auto bodies = byName(*table, "tbody");
  ASSERT_EQ(bodies.size(), 1u);
  const auto rows = byName(*bodies.front(), "tr");
  ASSERT_EQ(rows.size(), r.findings.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const Finding& f = r.findings[i];
    const auto cells = byName(*rows[i], "td");
    ASSERT_EQ(cells.size(), 10u);
    EXPECT_EQ(cells[1]->textContent(), name(f.kind));
    EXPECT_EQ(cells[2]->textContent(), f.severity == Severity::Fail ? "fail" : "warn");
    for (const auto& b : f.bodies)
      EXPECT_NE(cells[3]->textContent().find(b), std::string::npos) << b;
    EXPECT_EQ(cells[4]->textContent(), std::to_string(f.segment));
    EXPECT_EQ(cells[9]->textContent(), f.message);
  }
  bool block_on_pin = false;
  for (const auto& f : r.findings)
    block_on_pin |=
        f.kind == FindingKind::Collision && f.bodies == std::vector<std::string>{"block", "pin"};
  EXPECT_TRUE(block_on_pin);

  // The clearance chart: a curve of many samples inside the chart, the threshold, a marker
  // per finding, a line per segment.
  const Node* chart = byId(*root, "clearance");
  ASSERT_NE(chart, nullptr);
  EXPECT_EQ(chart->name, "svg");
  EXPECT_EQ(chart->attr("xmlns"), "http://www.w3.org/2000/svg");
  const auto curves =
      all(*chart, [](const Node& n) { return n.name == "polyline" && n.hasClass("clearance"); });
  ASSERT_FALSE(curves.empty());
  size_t points = 0;
  for (const Node* c : curves) {
    const auto p = polylinePoints(*c);
    points += p.size();
    for (size_t k = 1; k < p.size(); ++k) EXPECT_GE(p[k].first, p[k - 1].first);  // in time order
  }
  EXPECT_GT(points, 10u);
  const auto threshold = all(*chart, [](const Node& n) { return n.hasClass("threshold"); });
  ASSERT_EQ(threshold.size(), 1u);
  EXPECT_EQ(threshold.front()->name, "line");
  EXPECT_EQ(threshold.front()->attr("y1"), threshold.front()->attr("y2"));
  EXPECT_EQ(all(*chart, [](const Node& n) { return n.hasClass("marker"); }).size(),
            r.findings.size());
  EXPECT_EQ(all(*chart, [](const Node& n) { return n.hasClass("seg"); }).size(), r.segments.size());

  // A pair of views per finding (up to four), the finding's two bodies highlighted, and
  // nothing else.
  const auto figures =
      all(*root, [](const Node& n) { return n.name == "figure" && n.hasClass("views"); });
  ASSERT_EQ(figures.size(), std::min<size_t>(r.findings.size(), 4));
  for (size_t i = 0; i < figures.size(); ++i) {
    const Finding& f = r.findings[i];
    const auto svgs = byName(*figures[i], "svg");
    ASSERT_EQ(svgs.size(), 2u);
    EXPECT_TRUE(svgs[0]->hasClass("view") && svgs[0]->hasClass("top"));
    EXPECT_TRUE(svgs[1]->hasClass("view") && svgs[1]->hasClass("side"));
    for (const Node* svg : svgs) {
      std::map<std::string, bool> highlighted;
      for (const Node* p : byName(*svg, "polygon"))
        if (p->hasClass("body")) highlighted[p->attr("data-body")] = p->hasClass("hl");
      EXPECT_TRUE(highlighted.count("rvm1.finger_left")) << "the robot is drawn";
      EXPECT_TRUE(highlighted.count("table"));
      for (const auto& [name, hl] : highlighted) {
        const bool of_finding = std::find(f.bodies.begin(), f.bodies.end(), name) != f.bodies.end();
        EXPECT_EQ(hl, of_finding) << name;
      }
      for (const auto& b : f.bodies) EXPECT_TRUE(highlighted[b]) << b;
      const auto path = all(*svg, [](const Node& n) { return n.hasClass("toolpath"); });
      ASSERT_EQ(path.size(), 1u);
      EXPECT_GT(polylinePoints(*path.front()).size(), 10u);
    }
  }

  // Self-contained: no scripts, no fetched resources, links only within the page.
  EXPECT_TRUE(byName(*root, "script").empty());
  EXPECT_TRUE(byName(*root, "link").empty());
  EXPECT_TRUE(byName(*root, "img").empty());
  for (const Node* n : all(*root, [](const Node&) { return true; })) {
    EXPECT_EQ(n->attrs.count("src"), 0u) << n->name;
    if (n->attrs.count("href")) {
      EXPECT_EQ(n->attr("href").rfind('#', 0), 0u) << n->attr("href");
    }
  }
}

TEST(ReportHtml, TextIsEscaped) {
  EXPECT_EQ(htmlEscape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  Report r = faultScene().report;
  ASSERT_FALSE(r.findings.empty());
  const std::string nasty = "<script>alert('x & y')</script> \"quoted\"";
  r.findings[0].message = nasty;
  r.program = "a<b>&c.pts";
  std::unique_ptr<Node> root;
  ASSERT_NO_THROW(root = writeAndParse(r));
  EXPECT_TRUE(byName(*root, "script").empty());
  const auto rows = byName(*byId(*root, "findings"), "tr");
  ASSERT_GE(rows.size(), 2u);  // the header and the first finding
  EXPECT_EQ(byName(*rows[1], "td")[9]->textContent(), nasty);
  EXPECT_NE(byName(*root, "title").front()->textContent().find("a<b>&c.pts"), std::string::npos);
}

TEST(ReportHtml, PassShowsOneUnhighlightedPairOfViewsAtTheStart) {
  Report r = faultScene().report;
  r.findings.clear();
  ASSERT_EQ(r.verdict(), "pass");
  std::unique_ptr<Node> root;
  ASSERT_NO_THROW(root = writeAndParse(r));
  EXPECT_EQ(byId(*root, "findings"), nullptr);
  EXPECT_NE(byId(*root, "no-findings"), nullptr);
  EXPECT_NE(byId(*root, "clearance"), nullptr);
  const Node* start = byId(*root, "view-start");
  ASSERT_NE(start, nullptr);
  EXPECT_EQ(byName(*start, "svg").size(), 2u);
  EXPECT_TRUE(all(*root, [](const Node& n) { return n.hasClass("hl"); }).empty());
}

// --- the verdict's colours, by the page's own style sheet ------------------------------------

struct CssRule {
  std::string selector;
  std::map<std::string, std::string> decl;
  size_t order = 0;
};

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \n\t"), e = s.find_last_not_of(" \n\t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<CssRule> parseCss(const std::string& css) {
  std::vector<CssRule> out;
  size_t i = 0;
  for (size_t open; (open = css.find('{', i)) != std::string::npos;) {
    const size_t close = css.find('}', open);
    const std::string sels = css.substr(i, open - i), body = css.substr(open + 1, close - open - 1);
    std::map<std::string, std::string> decl;
    std::istringstream d(body);
    for (std::string item; std::getline(d, item, ';');) {
      const size_t colon = item.find(':');
      if (colon != std::string::npos) decl[trim(item.substr(0, colon))] = trim(item.substr(colon + 1));
    }
    std::istringstream sl(sels);
    for (std::string sel; std::getline(sl, sel, ',');) out.push_back({trim(sel), decl, out.size()});
    i = close + 1;
  }
  return out;
}

// The specificity (ids, classes, tags) with which a selector's last compound (tag, #id,
// .classes) matches the element, or nothing. Ancestor parts are taken as matching, which only
// ever adds rules: the check is the stricter for it.
std::optional<std::array<int, 3>> specificity(const std::string& selector, const std::string& tag,
                                              const std::string& id,
                                              const std::vector<std::string>& classes) {
  const size_t cut = selector.find_last_of(" >");
  const std::string last = cut == std::string::npos ? selector : selector.substr(cut + 1);
  std::array<int, 3> sp{0, 0, 0};
  size_t i = 0;
  auto word = [&]() {
    const size_t b = i;
    while (i < last.size() && last[i] != '.' && last[i] != '#') ++i;
    return last.substr(b, i - b);
  };
  const std::string t = word();
  if (!t.empty()) {
    if (t != tag) return std::nullopt;
    ++sp[2];
  }
  while (i < last.size()) {
    const char kind = last[i++];
    const std::string w = word();
    if (kind == '#') {
      if (w != id) return std::nullopt;
      ++sp[0];
    } else {
      if (std::find(classes.begin(), classes.end(), w) == classes.end()) return std::nullopt;
      ++sp[1];
    }
  }
  return sp;
}

// The value the cascade gives `property` on the element, or "" when no rule sets it.
std::string cascade(const std::vector<CssRule>& rules, const std::string& property,
                    const std::string& tag, const std::string& id,
                    const std::vector<std::string>& classes) {
  std::optional<std::pair<std::array<int, 3>, size_t>> best;
  std::string value;
  for (const CssRule& r : rules) {
    auto it = r.decl.find(property);
    if (it == r.decl.end()) continue;
    const auto sp = specificity(r.selector, tag, id, classes);
    if (!sp) continue;
    const std::pair<std::array<int, 3>, size_t> key{*sp, r.order};
    if (!best || key > *best) best = key, value = it->second;
  }
  return value;
}

// WCAG's relative luminance of "#rrggbb".
double luminance(const std::string& hex) {
  EXPECT_EQ(hex.size(), 7u) << hex;
  auto channel = [&](int k) {
    const double c = std::stoi(hex.substr(static_cast<size_t>(1 + 2 * k), 2), nullptr, 16) / 255.0;
    return c <= 0.03928 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * channel(0) + 0.7152 * channel(1) + 0.0722 * channel(2);
}

double contrast(const std::string& a, const std::string& b) {
  const double la = luminance(a), lb = luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

// The verdict badge of every verdict is readable: its text colour against its background,
// as the page's style sheet resolves them, has a contrast of at least 4.5 (WCAG AA). A
// failing report used to draw "fail" red on its red badge.
TEST(ReportHtml, VerdictIsReadableOnItsBadge) {
  Report fail = faultScene().report;
  ASSERT_EQ(fail.verdict(), "fail");
  Report warn = fail;
  for (Finding& f : warn.findings) f.severity = Severity::Warn;
  Report pass = fail;
  pass.findings.clear();
  for (const Report* r : {&fail, &warn, &pass}) {
    const auto root = writeAndParse(*r);
    const Node* badge = byId(*root, "verdict");
    ASSERT_NE(badge, nullptr);
    const std::string verdict = r->verdict();
    EXPECT_EQ(badge->textContent(), verdict);
    std::vector<std::string> classes;
    std::istringstream in(badge->attr("class"));
    for (std::string w; in >> w;) classes.push_back(w);
    const auto styles = byName(*root, "style");
    ASSERT_EQ(styles.size(), 1u);
    const auto rules = parseCss(styles.front()->textContent());
    const std::string color = cascade(rules, "color", badge->name, "verdict", classes);
    const std::string background = cascade(rules, "background", badge->name, "verdict", classes);
    ASSERT_FALSE(color.empty()) << verdict;
    ASSERT_FALSE(background.empty()) << verdict;
    auto full = [](std::string c) {
      return c.size() == 4 ? std::string{'#', c[1], c[1], c[2], c[2], c[3], c[3]} : c;
    };
    EXPECT_GE(contrast(full(color), full(background)), 4.5)
        << verdict << ": " << color << " on " << background;
  }
}

}  // namespace
}  // namespace olp
