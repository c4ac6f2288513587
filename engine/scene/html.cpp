#include "engine/scene/html.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

#include "engine/collision/model.hpp"
#include "engine/core/error.hpp"
#include "engine/core/html_escape.hpp"
#include "engine/core/text.hpp"
#include "engine/path/motion.hpp"
#include "engine/path/path.hpp"
#include "engine/scene/chart.hpp"

namespace olp {
namespace {

using collision::BodyKind;
using collision::CollisionModel;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// s: sample times of the tool's path closer than this are one.
constexpr double kSameMoment = 1e-9;

std::string esc(std::string_view s) {
  return htmlEscape(s);
}
std::string num(double v, int decimals) {
  return formatFixed(v, decimals);
}
std::string px(double v) {
  return formatFixed(v, 1);
}

std::string joinBodies(const std::vector<std::string>& bodies) {
  std::string out;
  for (const auto& b : bodies) out += (out.empty() ? "" : ", ") + b;
  return out;
}

// --- sampling ------------------------------------------------------------------------------

// The tool's path, sampled for the views' line.
struct ToolPath {
  std::vector<Vec3> tool;  ///< tool point in {S}
};

std::vector<double> sampleTimes(const Report& r, const Path& path, int n) {
  const double T = path.cycleTime();
  std::vector<double> ts;
  const int count = std::max(2, n);
  for (int i = 0; i < count; ++i) ts.push_back(T * i / (count - 1));
  for (const auto& f : r.findings)
    for (double t : {f.t_start, f.t_worst, f.t_end}) ts.push_back(std::clamp(t, 0.0, T));
  for (const auto& s : path.segments()) ts.push_back(std::clamp(s.t_start, 0.0, T));
  std::sort(ts.begin(), ts.end());
  ts.erase(
      std::unique(ts.begin(), ts.end(), [](double a, double b) { return b - a < kSameMoment; }),
      ts.end());
  return ts;
}

ToolPath toolPath(const Report& r, const Motion& motion, int n) {
  ToolPath s;
  for (double t : sampleTimes(r, motion.path(), n)) s.tool.push_back(motion.toolPose(t).translation());
  return s;
}

// --- the clearance chart -------------------------------------------------------------------

// The curve: one polyline per run of samples, at chart coordinates X(t), Y(distance). The
// check samples each window between two breakpoints of the path from end to end where some
// pair is within reach, so a breakpoint strictly between two samples means no pair was within
// reach there.
template <class ToX, class ToY>
std::string curvePolylines(const Path& path, const std::vector<vet::CurveSample>& curve, ToX X,
                           ToY Y) {
  const std::vector<double> bps = path.breakpoints();
  std::string o, pts;
  auto flush = [&]() {
    if (!pts.empty()) o += "<polyline class=\"clearance\" points=\"" + pts + "\"/>\n";
    pts.clear();
  };
  for (size_t i = 0; i < curve.size(); ++i) {
    if (i > 0) {
      const auto gap = std::upper_bound(bps.begin(), bps.end(), curve[i - 1].t);
      if (gap != bps.end() && *gap < curve[i].t) flush();
    }
    pts += (pts.empty() ? "" : " ") + px(X(curve[i].t)) + "," + px(Y(curve[i].distance));
  }
  flush();
  return o;
}

std::string clearanceChart(const Report& r, const Path& path,
                           const std::vector<vet::CurveSample>& curve) {
  const double W = 960, H = 300, ml = 56, mr = 16, mt = 26, mb = 40;
  const double pw = W - ml - mr, ph = H - mt - mb;
  const scene::ChartAxes axes = scene::clearanceAxes(path.cycleTime(), &r, curve);
  const double T = axes.t_end, ylo = axes.ylo, yhi = axes.yhi, c = r.clearance;
  const bool any = axes.measured;
  auto X = [&](double t) { return ml + pw * std::clamp(t, 0.0, T) / T; };
  auto Y = [&](double d) { return mt + ph * (yhi - std::clamp(d, ylo, yhi)) / (yhi - ylo); };

  std::string o;
  o += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"clearance\" class=\"chart\" "
      "viewBox=\"0 0 {0} {1}\" width=\"{0}\" height=\"{1}\" role=\"img\">\n",
      W, H);
  o += fmt::format("<title>Minimum clearance over time, {} s</title>\n", num(path.cycleTime(), 2));
  o += fmt::format("<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>\n", ml, mt,
                   pw, ph);
  // Finding spans under everything else.
  for (size_t i = 0; i < r.findings.size(); ++i) {
    const Finding& f = r.findings[i];
    const double x0 = X(f.t_start), x1 = std::max(X(f.t_end), x0 + 2);
    o += fmt::format(
        "<rect class=\"span {}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"><title>{}</title>"
        "</rect>\n",
        name(f.severity), px(x0), mt, px(x1 - x0), ph, esc(f.message));
  }
  // Value ticks.
  for (double v : axes.value_ticks) {
    o += fmt::format("<line class=\"grid\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>", ml, px(Y(v)),
                     ml + pw, px(Y(v)));
    o += fmt::format("<text class=\"tick\" x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n",
                     ml - 4, px(Y(v) + 4), formatNumber(std::round(v * 1e6) / 1e6));
  }
  o += fmt::format(
      "<text class=\"axis\" x=\"14\" y=\"{}\" transform=\"rotate(-90 14 {})\" "
      "text-anchor=\"middle\">distance (mm)</text>\n",
      px(mt + ph / 2), px(mt + ph / 2));
  // Time ticks.
  for (double t : axes.time_ticks)
    o += fmt::format("<text class=\"tick\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                     px(X(t)), px(mt + ph + 14), formatNumber(std::round(t * 1e6) / 1e6));
  o +=
      fmt::format("<text class=\"axis\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">time (s)</text>\n",
                  px(ml + pw / 2), px(H - 6));
  // Segments: a line where each begins, its number where there is room.
  double last_label = -kInf;
  for (const PathSegment& seg : path.segments()) {
    const double x = X(seg.t_start);
    o += fmt::format(
        "<line class=\"seg\" data-segment=\"{}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>",
        seg.index, px(x), mt, px(x), mt + ph);
    const double xm = (x + X(seg.t_end())) / 2;
    if (xm - last_label >= 16) {
      o += fmt::format("<text class=\"segno\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                       px(xm), mt - 6, seg.index);
      last_label = xm;
    }
    o += "\n";
  }
  // The threshold, and zero where the chart goes below it.
  o += fmt::format(
      "<line class=\"threshold\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"><title>clearance {} mm"
      "</title></line>\n",
      ml, px(Y(c)), ml + pw, px(Y(c)), formatNumber(c));
  o += fmt::format(
      "<text class=\"thlabel\" x=\"{}\" y=\"{}\" text-anchor=\"end\">clearance {} mm"
      "</text>\n",
      ml + pw - 4, px(Y(c) - 4), formatNumber(c));
  if (ylo < 0)
    o += fmt::format("<line class=\"zero\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n", ml,
                     px(Y(0)), ml + pw, px(Y(0)));
  o += curvePolylines(path, curve, X, Y);
  // Findings where they happen.
  for (size_t i = 0; i < r.findings.size(); ++i) {
    const Finding& f = r.findings[i];
    const double d = f.distance ? *f.distance : 0.0;
    const double x = X(f.t_worst), y = Y(d);
    o += fmt::format(
        "<a href=\"#finding-{0}\"><circle class=\"marker {1}\" data-finding=\"{0}\" cx=\"{2}\" "
        "cy=\"{3}\" r=\"5\"><title>{4}</title></circle><text class=\"mlabel\" x=\"{2}\" y=\"{5}\" "
        "text-anchor=\"middle\">{0}</text></a>\n",
        i + 1, name(f.severity), px(x), px(y), esc(f.message), px(y - 9));
  }
  if (!any)
    o += fmt::format(
        "<text class=\"note\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">no pair came within "
        "clearance + horizon of another</text>\n",
        px(ml + pw / 2), px(mt + ph / 2));
  o += "</svg>\n";
  return o;
}

// --- the views -----------------------------------------------------------------------------

struct Point2 {
  double x, y;
};

// Andrew's monotone chain: the convex hull, counter-clockwise.
std::vector<Point2> hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(),
            [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(
      std::unique(p.begin(), p.end(), [](Point2 a, Point2 b) { return a.x == b.x && a.y == b.y; }),
      p.end());
  if (p.size() < 3) return p;
  auto cross = [](Point2 o, Point2 a, Point2 b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<Point2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Each drawn body's vertices in its own frame (the floor is drawn as a line).
std::vector<std::vector<Vec3>> bodyVertices(const CollisionModel& model) {
  std::vector<std::vector<Vec3>> out(static_cast<size_t>(model.size()));
  for (int i = 0; i < model.size(); ++i)
    if (model.body(i).kind != BodyKind::Floor)
      out[static_cast<size_t>(i)] = model.body(i).geometry.surface(16).vertices;
  return out;
}

enum class Plane { Top, Side };

Point2 project(const Vec3& p, Plane plane) {
  return plane == Plane::Top ? Point2{p.x(), p.y()} : Point2{p.x(), p.z()};
}

struct ViewScene {
  double t = 0;
  std::vector<std::vector<Vec3>> world_vertices;  ///< per body, in {S}
  std::vector<bool> held;                         ///< per body
  std::set<int> highlight;
  std::vector<Vec3> points;  ///< the finding's nearest or deepest points
  Vec3 tool = Vec3::Zero();
};

// A body's class in the views: robot, held, fixed or free, and "hl" where highlighted.
std::string bodyClass(const Cell& cell, const collision::Body& b, const ViewScene& v, int i) {
  std::string cls = "body";
  if (b.kind == BodyKind::RobotLink)
    cls += " robot";
  else if (v.held[static_cast<size_t>(i)])
    cls += " held";
  else if (cell.objects[static_cast<size_t>(b.object)].physics.fixed)
    cls += " fixed";
  else
    cls += " free";
  if (v.highlight.count(i)) cls += " hl";
  return cls;
}

std::string viewSvg(const Cell& cell, const CollisionModel& world, const ViewScene& v,
                    const ToolPath& s, Plane plane) {
  // Extent: every body and the tool path.
  double x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
  auto grow = [&](Point2 p) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  };
  for (const auto& vs : v.world_vertices)
    for (const Vec3& p : vs) grow(project(p, plane));
  for (const Vec3& p : s.tool) grow(project(p, plane));
  if (plane == Plane::Side && cell.floor_z) grow({x0, *cell.floor_z});
  if (!std::isfinite(x0)) x0 = -100, x1 = 100, y0 = -100, y1 = 100;
  const double pad = 0.04 * std::max({x1 - x0, y1 - y0, 1.0});
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  const double maxw = 460, maxh = 400;
  const double k = std::min(maxw / (x1 - x0), maxh / (y1 - y0));
  const double W = std::ceil((x1 - x0) * k), H = std::ceil((y1 - y0) * k) + 18;
  auto X = [&](double x) { return (x - x0) * k; };
  auto Y = [&](double y) { return 18 + (y1 - y) * k; };
  auto P = [&](Point2 p) { return px(X(p.x)) + "," + px(Y(p.y)); };

  std::string o;
  const char* name = plane == Plane::Top ? "top" : "side";
  o += fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"view {0}\" viewBox=\"0 0 {1} {2}\" "
      "width=\"{1}\" height=\"{2}\" role=\"img\">\n",
      name, W, H);
  o += fmt::format("<title>{} view at t = {} s</title>\n",
                   plane == Plane::Top ? "Top (x-y)" : "Side (x-z)", num(v.t, 3));
  o += fmt::format(
      "<text class=\"vlabel\" x=\"4\" y=\"13\">{} at t = {} s</text>\n",
      plane == Plane::Top ? "top view: x right, y up" : "side view from -y: x right, z up",
      num(v.t, 3));
  if (plane == Plane::Side && cell.floor_z)
    o += fmt::format("<line class=\"floor\" x1=\"0\" y1=\"{0}\" x2=\"{1}\" y2=\"{0}\"/>\n",
                     px(Y(*cell.floor_z)), W);

  // Painter's order: from below (top view) or from behind (side view) to the viewer; the
  // highlighted bodies last so that nothing hides them.
  std::vector<std::pair<double, int>> order;
  for (int i = 0; i < world.size(); ++i) {
    const auto& vs = v.world_vertices[static_cast<size_t>(i)];
    if (vs.empty()) continue;
    double key = -kInf;
    for (const Vec3& p : vs) key = std::max(key, plane == Plane::Top ? p.z() : -p.y());
    if (v.highlight.count(i)) key = kInf;
    order.emplace_back(key, i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [key, i] : order) {
    const collision::Body& b = world.body(i);
    std::vector<Point2> p2;
    for (const Vec3& p : v.world_vertices[static_cast<size_t>(i)]) p2.push_back(project(p, plane));
    const std::vector<Point2> h = hull(std::move(p2));
    const std::string cls = bodyClass(cell, b, v, i);
    std::string pts;
    for (const Point2& q : h) pts += (pts.empty() ? "" : " ") + P(q);
    o += fmt::format(
        "<polygon class=\"{}\" data-body=\"{}\" points=\"{}\"><title>{}</title>"
        "</polygon>\n",
        cls, esc(b.name), pts, esc(b.name));
  }

  // The tool's path over the whole program, and where the tool is now.
  std::string path;
  for (const Vec3& p : s.tool) path += (path.empty() ? "" : " ") + P(project(p, plane));
  if (!path.empty()) o += "<polyline class=\"toolpath\" points=\"" + path + "\"/>\n";
  const Point2 tp = project(v.tool, plane);
  o += fmt::format(
      "<circle class=\"tool\" cx=\"{}\" cy=\"{}\" r=\"4\"><title>tool</title>"
      "</circle>\n",
      px(X(tp.x)), px(Y(tp.y)));
  // The finding's points: nearest points joined, or the deepest.
  if (v.points.size() == 2) {
    const Point2 a = project(v.points[0], plane), b = project(v.points[1], plane);
    o += fmt::format("<line class=\"gap\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>\n", px(X(a.x)),
                     px(Y(a.y)), px(X(b.x)), px(Y(b.y)));
  }
  for (const Vec3& p : v.points) {
    const Point2 q = project(p, plane);
    o +=
        fmt::format("<circle class=\"pt\" cx=\"{}\" cy=\"{}\" r=\"3\"/>\n", px(X(q.x)), px(Y(q.y)));
  }
  // A scale bar.
  const double bar = scene::tickStep((x1 - x0) / 2, 2);
  o += fmt::format(
      "<line class=\"scale\" x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\"/><text class=\"vlabel\" "
      "x=\"{0}\" y=\"{3}\">{4} mm</text>\n",
      px(W - 8 - bar * k), px(H - 6), px(W - 8), px(H - 10), formatNumber(bar));
  o += "</svg>\n";
  return o;
}

// The cell at time t as the vet saw it: the motion's state, released parts where physics let
// them come to rest.
ViewScene sceneAt(const Motion& motion, const CollisionModel& world,
                  const std::vector<std::vector<Vec3>>& local, double t) {
  ViewScene v;
  v.t = t;
  const State st = motion.stateAt(t);
  const collision::BodyPoses X = world.poses(st);
  v.world_vertices.resize(local.size());
  for (size_t i = 0; i < local.size(); ++i)
    for (const Vec3& p : local[i]) v.world_vertices[i].push_back(X[i] * p);
  v.tool = motion.toolPose(t).translation();
  v.held.assign(static_cast<size_t>(world.size()), false);
  for (int i = 0; i < world.size(); ++i) {
    const collision::Body& b = world.body(i);
    if (b.kind == BodyKind::Object && static_cast<size_t>(b.object) < st.held.size())
      v.held[static_cast<size_t>(i)] = st.held[static_cast<size_t>(b.object)];
  }
  return v;
}

std::string views(const Report& r, const Motion& motion, const CollisionModel& world,
                  const ToolPath& s, int max_views) {
  const Cell& cell = motion.cell();
  const auto local = bodyVertices(world);
  auto figure = [&](const ViewScene& v, const std::string& caption, const std::string& id) {
    std::string o = "<figure class=\"views\"" + (id.empty() ? "" : " id=\"" + id + "\"") + ">\n";
    o += "<figcaption>" + caption + "</figcaption>\n<div class=\"pair\">\n";
    o += viewSvg(cell, world, v, s, Plane::Top);
    o += viewSvg(cell, world, v, s, Plane::Side);
    o += "</div>\n</figure>\n";
    return o;
  };

  std::string o;
  if (r.findings.empty()) {
    ViewScene v = sceneAt(motion, world, local, 0.0);
    o += figure(v, "The cell at the start (t = 0 s), with the tool's path over the whole program.",
                "view-start");
    return o;
  }
  const int n = std::min(static_cast<int>(r.findings.size()), std::max(0, max_views));
  for (int i = 0; i < n; ++i) {
    const Finding& f = r.findings[static_cast<size_t>(i)];
    ViewScene v =
        sceneAt(motion, world, local, std::clamp(f.t_worst, 0.0, motion.path().cycleTime()));
    for (const auto& b : f.bodies)
      if (const int k = world.find(b); k >= 0) v.highlight.insert(k);
    v.points = f.points;
    const std::string caption = fmt::format(
        "<a href=\"#finding-{0}\">Finding {0}</a>: <span class=\"sev-{1}\">{2}</span> of "
        "<span class=\"hlname\">{3}</span> at its worst moment, t = {4} s{5}.",
        i + 1, name(f.severity), esc(name(f.kind)), esc(joinBodies(f.bodies)),
        num(f.t_worst, 3),
        f.distance ? esc(fmt::format(", distance {} mm", num(*f.distance, 2))) : "");
    o += figure(v, caption, fmt::format("view-{}", i + 1));
  }
  if (static_cast<int>(r.findings.size()) > n)
    o += fmt::format("<p class=\"note\">Views for the first {} of {} findings.</p>\n", n,
                     r.findings.size());
  return o;
}

// --- tables --------------------------------------------------------------------------------

std::string findingsTable(const Report& r) {
  if (r.findings.empty()) return "<p id=\"no-findings\">No findings.</p>\n";
  std::string o =
      "<table id=\"findings\">\n<thead><tr><th>#</th><th>kind</th><th>severity</th>"
      "<th>bodies</th><th>segment</th><th>start (s)</th><th>worst (s)</th><th>end (s)</th>"
      "<th>distance (mm)</th><th>message</th></tr></thead>\n<tbody>\n";
  for (size_t i = 0; i < r.findings.size(); ++i) {
    const Finding& f = r.findings[i];
    o += fmt::format(
        "<tr id=\"finding-{0}\" class=\"{1}\"><td>{0}</td><td class=\"kind\">{2}</td>"
        "<td class=\"sev\">{1}</td><td class=\"bodies\">{3}</td><td>{4}</td><td>{5}</td>"
        "<td>{6}</td><td>{7}</td><td>{8}</td><td class=\"msg\">{9}</td></tr>\n",
        i + 1, name(f.severity), esc(name(f.kind)), esc(joinBodies(f.bodies)), f.segment,
        num(f.t_start, 3), num(f.t_worst, 3), num(f.t_end, 3),
        f.distance ? num(*f.distance, 2) : "", esc(f.message));
  }
  o += "</tbody>\n</table>\n";
  return o;
}

std::string graspsTable(const Report& r) {
  if (r.grasps.empty()) return "<p>No grasps.</p>\n";
  std::string o =
      "<table id=\"grasps\">\n<thead><tr><th>point</th><th>object</th><th>ok</th>"
      "<th>left finger gap (mm)</th><th>right finger gap (mm)</th></tr></thead>\n<tbody>\n";
  for (const auto& g : r.grasps)
    o += fmt::format(
        "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        g.ok ? "ok" : "fail", g.point, esc(g.object), g.ok ? "yes" : "no", num(g.finger_gaps[0], 2),
        num(g.finger_gaps[1], 2));
  o += "</tbody>\n</table>\n";
  return o;
}

std::string placementsTable(const Report& r) {
  if (r.placements.empty())
    return r.physics ? "<p>No placements.</p>\n"
                     : "<p>No placements: settling after release was not simulated.</p>\n";
  std::string o =
      "<table id=\"placements\">\n<thead><tr><th>point</th><th>object</th><th>ok</th>"
      "<th>drift (mm)</th><th>tilt (deg)</th></tr></thead>\n<tbody>\n";
  for (const auto& p : r.placements)
    o += fmt::format(
        "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        p.ok ? "ok" : "fail", p.point, esc(p.object), p.ok ? "yes" : "no", num(p.drift, 2),
        num(p.tilt, 2));
  o += "</tbody>\n</table>\n";
  return o;
}

std::string segmentsTable(const Report& r) {
  std::string o = fmt::format(
      "<details>\n<summary>{} segments</summary>\n<table id=\"segments\">\n<thead><tr>"
      "<th>segment</th><th>points</th><th>start (s)</th><th>end (s)</th>"
      "<th>min clearance (mm)</th><th>closest</th><th>limited by</th></tr></thead>\n<tbody>\n",
      r.segments.size());
  for (const auto& s : r.segments) {
    const bool close = s.min_clearance && *s.min_clearance < r.clearance;
    o += fmt::format(
        "<tr{}><td>{}</td><td>{} &#8594; {}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td></tr>\n",
        close ? " class=\"warn\"" : "", s.index, s.from_point, s.to_point, num(s.t_start, 3),
        num(s.t_end, 3), s.min_clearance ? num(*s.min_clearance, 2) : "",
        s.min_clearance ? esc(s.closest[0] + ", " + s.closest[1]) : "", esc(s.limiting_joint));
  }
  o += "</tbody>\n</table>\n</details>\n";
  return o;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 1.5em; color: #222; background: #fff; max-width: 1100px; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.15em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
.files { color: #555; margin-top: 0; }
.verdict { display: inline-block; font-size: 1.3em; font-weight: bold; padding: 0.2em 0.8em;
  border-radius: 4px; color: #fff; }
.verdict.pass { background: #1e7a3c; } .verdict.warn { background: #8a5a00; }
.verdict.fail { background: #b0243a; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
tr.fail td.sev, td.kind { font-weight: bold; }
tr.fail td.sev { color: #c0283c; } tr.warn td.sev { color: #a87200; }
tr.warn { background: #fff8e6; } tr.fail { background: #fdecee; }
svg { background: #fff; border: 1px solid #ddd; margin: 0.3em 0.3em 0.3em 0; }
svg text { font-family: sans-serif; }
.frame { fill: #fbfbfb; stroke: #999; }
.grid { stroke: #e4e4e4; }
.tick { font-size: 10px; fill: #555; }
.axis { font-size: 11px; fill: #333; }
.seg { stroke: #b8c4d6; stroke-width: 1; }
.segno { font-size: 9px; fill: #5a6f90; }
.threshold { stroke: #d17a00; stroke-width: 1.5; stroke-dasharray: 6 3; }
.thlabel { font-size: 10px; fill: #a85f00; }
.zero { stroke: #888; }
.clearance { fill: none; stroke: #1f5fbf; stroke-width: 1.6; stroke-linejoin: round; }
.span.fail { fill: #c0283c; fill-opacity: 0.15; } .span.warn { fill: #e0a000; fill-opacity: 0.18; }
.marker { stroke: #fff; stroke-width: 1.5; } .marker.fail { fill: #c0283c; }
.marker.warn { fill: #d08c00; }
.mlabel { font-size: 10px; font-weight: bold; fill: #333; }
.note { font-size: 12px; fill: #777; color: #777; }
figure.views { margin: 1em 0; } figcaption { margin-bottom: 0.3em; }
.pair { display: flex; flex-wrap: wrap; align-items: flex-start; }
.body { stroke: #444; stroke-width: 0.7; fill-opacity: 0.85; }
.body.robot { fill: #9fb3c8; } .body.fixed { fill: #d9d2c5; } .body.free { fill: #e8c27a; }
.body.held { fill: #f0a040; }
.body.hl { fill: #e0245e; stroke: #7a0020; stroke-width: 1.5; fill-opacity: 0.9; }
.hlname { color: #e0245e; font-weight: bold; }
.sev-fail { color: #c0283c; font-weight: bold; } .sev-warn { color: #8a5a00; font-weight: bold; }
.floor { stroke: #8a7a60; stroke-width: 2; }
.toolpath { fill: none; stroke: #1f5fbf; stroke-width: 1.2; stroke-opacity: 0.8; }
.tool { fill: #1f5fbf; stroke: #fff; stroke-width: 1; }
.gap { stroke: #000; stroke-width: 1.5; }
.pt { fill: #000; }
.scale { stroke: #333; stroke-width: 2; }
.vlabel { font-size: 11px; fill: #333; }
footer { margin-top: 2em; color: #777; font-size: 0.85em; }
)";

}  // namespace

std::string reportHtml(const Report& r, const vet::Trace& trace, const HtmlSettings& settings) {
  const Motion& motion = trace.motion;
  const CollisionModel world(motion.cell());
  const ToolPath s = toolPath(r, motion, settings.samples);

  const std::string verdict = r.verdict();
  std::string o;
  o += "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n";
  o += "<meta charset=\"utf-8\"/>\n";
  o += "<title>" + esc(fmt::format("olp vet: {} in {}: {}", r.program, r.cell, verdict)) +
       "</title>\n";
  o += std::string("<style>") + kStyle + "</style>\n</head>\n<body>\n";
  o += "<h1>Vet report</h1>\n";
  o += fmt::format(
      "<p class=\"files\">program <b>{}</b> in cell <b>{}</b>, robot {}; cycle time {} s; "
      "clearance {} mm, tolerance {} mm, grasp tolerance {} mm, physics {}</p>\n",
      esc(r.program), esc(r.cell), esc(r.robot), num(r.cycle_time, 2), formatNumber(r.clearance),
      formatNumber(r.tolerance), formatNumber(r.grasp_tolerance), r.physics ? "on" : "off");
  if (r.devices)
    o += "<p id=\"parts\">" + esc(deviceTallyText(*r.devices, r.cycle_time)) + "</p>\n";
  size_t fails = 0;
  for (const auto& f : r.findings) fails += f.severity == Severity::Fail;
  o += fmt::format(
      "<p><span id=\"verdict\" class=\"verdict {0}\">{0}</span> &#160; {1} finding{2} "
      "({3} fail, {4} warn)</p>\n",
      esc(verdict), r.findings.size(), r.findings.size() == 1 ? "" : "s", fails,
      r.findings.size() - fails);
  o += settings.view;

  o += "<h2>Findings</h2>\n" + findingsTable(r);
  o += "<h2>Minimum clearance over time</h2>\n";
  o += "<p class=\"note\">The smallest distance among the pairs of bodies the check counts, "
       "at each of the " + std::to_string(trace.curve.size()) +
       " moments it measured (expected contact left out as the check leaves it out); vertical "
       "lines begin the numbered segments, the dashed line is the clearance, shaded spans and "
       "dots are the findings.</p>\n";
  o += clearanceChart(r, motion.path(), trace.curve);
  o += "<h2>Views</h2>\n";
  o += "<p class=\"note\">Outlines of every body projected on the x-y and x-z planes of the "
       "cell ({S}, mm): robot links blue-grey, fixed objects grey, free objects yellow, held "
       "objects orange, a finding's two bodies red; the line is the tool's path, the dot "
       "where the tool is.</p>\n";
  o += views(r, motion, world, s, settings.max_views);
  o += "<h2>Grasps</h2>\n" + graspsTable(r);
  o += "<h2>Placements</h2>\n" + placementsTable(r);
  o += "<h2>Segments</h2>\n" + segmentsTable(r);
  o += fmt::format("<footer>{} distance queries, {} ms.</footer>\n", r.distance_queries,
                   num(r.elapsed_ms, 1));
  o += "</body>\n</html>\n";
  return o;
}

}  // namespace olp
