#include "engine/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "engine/core/text.hpp"

namespace olp {

bool Report::hasFailures() const {
  return std::any_of(findings.begin(), findings.end(),
                     [](const Finding& f) { return f.severity == Severity::Fail; });
}

bool Report::passes(bool strict) const {
  return !hasFailures() && !(strict && hasWarnings());
}

bool Report::hasWarnings() const {
  return std::any_of(findings.begin(), findings.end(),
                     [](const Finding& f) { return f.severity == Severity::Warn; });
}

std::string Report::verdict() const {
  if (hasFailures()) return "fail";
  if (hasWarnings()) return "warn";
  return "pass";
}

namespace {
// Rounded for people and diffs: 1e-6 s, 1e-4 mm.
double r6(double v) { return std::round(v * 1e6) / 1e6; }
double r4(double v) { return std::round(v * 1e4) / 1e4; }
}  // namespace

nlohmann::json findingJson(const Finding& f) {
  using nlohmann::json;
  json jf = {{"kind", name(f.kind)},
             {"severity", name(f.severity)},
             {"segment", f.segment},
             {"bodies", f.bodies},
             {"t_start", r6(f.t_start)},
             {"t_end", r6(f.t_end)},
             {"t_worst", r6(f.t_worst)}};
  if (f.point) jf["point"] = f.point;
  // A finding of a program run from robot code: its line and command (docs/movemaster.md).
  if (f.line) jf["line"] = f.line, jf["command"] = f.command;
  jf["distance"] = f.distance ? json(r4(*f.distance)) : json();
  jf["points"] = json::array();
  for (const Vec3& p : f.points) jf["points"].push_back({r4(p.x()), r4(p.y()), r4(p.z())});
  if (f.rest_pose) {
    const XyzRzyx X = xyzRzyxFromPose(*f.rest_pose);
    jf["rest_pose"] = {r4(X.x), r4(X.y), r4(X.z), r4(X.r.rz), r4(X.r.ry), r4(X.r.rx)};
  }
  jf["message"] = f.message;
  return jf;
}

std::string reportJson(const Report& r) {
  using nlohmann::json;
  json j;
  j["format"] = "olp-vet-report";
  j["version"] = 1;
  j["cell"] = r.cell;
  j["program"] = r.program;
  j["robot"] = r.robot;
  j["settings"] = {{"clearance", r.clearance},
                   {"tolerance", r.tolerance},
                   {"grasp_tolerance", r.grasp_tolerance},
                   {"physics", r.physics}};
  j["verdict"] = r.verdict();
  j["cycle_time"] = r6(r.cycle_time);
  if (r.devices) {
    const DeviceTally& d = *r.devices;
    const auto per_part = d.perPart(r.cycle_time), per_hour = d.perHour(r.cycle_time);
    j["devices"] = {{"parts_in", d.parts_in},
                    {"placed", d.placed},
                    {"dropped", d.dropped},
                    {"cycle_time_per_part", per_part ? json(r6(*per_part)) : json()},
                    {"parts_per_hour", per_hour ? json(r4(*per_hour)) : json()}};
  }
  j["segments"] = json::array();
  for (const auto& s : r.segments) {
    json js = {{"index", s.index},         {"from_point", s.from_point}, {"to_point", s.to_point},
               {"t_start", r6(s.t_start)}, {"t_end", r6(s.t_end)}};
    js["min_clearance"] = s.min_clearance ? json(r4(*s.min_clearance)) : json();
    js["closest"] = s.min_clearance ? json(s.closest) : json::array();
    js["limiting_joint"] = s.limiting_joint.empty() ? json() : json(s.limiting_joint);
    js["tool_deviation"] = r4(s.tool_deviation);
    j["segments"].push_back(js);
  }
  j["findings"] = json::array();
  for (const auto& f : r.findings) j["findings"].push_back(findingJson(f));
  j["grasps"] = json::array();
  for (const auto& g : r.grasps)
    j["grasps"].push_back({{"point", g.point},
                           {"object", g.object},
                           {"ok", g.ok},
                           {"finger_gaps", {r4(g.finger_gaps[0]), r4(g.finger_gaps[1])}}});
  j["placements"] = json::array();
  for (const auto& p : r.placements)
    j["placements"].push_back({{"point", p.point},
                               {"object", p.object},
                               {"ok", p.ok},
                               {"drift", r4(p.drift)},
                               {"tilt", r4(p.tilt)}});
  j["stats"] = {{"distance_queries", r.distance_queries},
                {"pairs_swept", r.pairs_swept},
                {"elapsed_ms", std::round(r.elapsed_ms * 10) / 10}};
  return jsonText(j, 2) + "\n";
}

std::optional<double> DeviceTally::perPart(double cycle_time) const {
  if (placed == 0) return std::nullopt;
  return cycle_time / placed;
}

std::optional<double> DeviceTally::perHour(double cycle_time) const {
  if (placed == 0 || cycle_time <= 0) return std::nullopt;
  return placed * 3600.0 / cycle_time;
}

std::string deviceTallyText(const DeviceTally& d, double cycle_time) {
  const auto per_part = d.perPart(cycle_time), per_hour = d.perHour(cycle_time);
  return fmt::format("parts: {} in, {} placed, {} dropped; {}", d.parts_in, d.placed, d.dropped,
                     per_part ? fmt::format("{} s a part, {} parts an hour",
                                            formatFixed(*per_part, 3), formatFixed(*per_hour, 1))
                              : std::string("none placed"));
}

std::string jsonText(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string reportText(const Report& r) {
  std::string out;
  out += fmt::format("cell: {}\nprogram: {}\nrobot: {}\n", r.cell, r.program, r.robot);
  out += fmt::format("checks: clearance {} mm, tolerance {} mm, grasp_tolerance {} mm, physics {}\n",
                     formatNumber(r.clearance), formatNumber(r.tolerance),
                     formatNumber(r.grasp_tolerance), r.physics ? "on" : "off");
  out += fmt::format("cycle time: {} s, {} segments\n", formatFixed(r.cycle_time, 3),
                     r.segments.size());
  if (r.devices) out += deviceTallyText(*r.devices, r.cycle_time) + "\n";
  out += fmt::format("{:>7}  {:<10} {:>9} {:>9}  {:>11}  {:>13}  {}\n", "segment", "points",
                     "start s", "end s", "off line mm", "clearance mm", "closest");
  for (const auto& s : r.segments) {
    out += fmt::format("{:>7}  {:<10} {:>9} {:>9}  {:>11}  {:>13}  {}\n", s.index,
                       fmt::format("{} -> {}", s.from_point, s.to_point), formatFixed(s.t_start, 3),
                       formatFixed(s.t_end, 3), formatFixed(s.tool_deviation, 2),
                       s.min_clearance ? formatFixed(*s.min_clearance, 2) : std::string("-"),
                       s.min_clearance ? s.closest[0] + " / " + s.closest[1] : std::string());
  }
  for (const auto& g : r.grasps)
    out += fmt::format("grasp at point {}: {} {} (finger gaps {} / {} mm)\n", g.point, g.object,
                       g.ok ? "ok" : "FAILED", formatFixed(g.finger_gaps[0], 2),
                       formatFixed(g.finger_gaps[1], 2));
  for (const auto& p : r.placements) {
    // A placement that is not ok is a warning (it drifted) unless a failing finding (it
    // dropped) concerns the same object at the same point.
    const bool failed = std::any_of(r.findings.begin(), r.findings.end(), [&](const Finding& f) {
      return f.severity == Severity::Fail && f.point == p.point &&
             std::find(f.bodies.begin(), f.bodies.end(), p.object) != f.bodies.end();
    });
    out += fmt::format("placement at point {}: {} {} (drift {} mm, tilt {} deg)\n", p.point,
                       p.object, p.ok ? "ok" : failed ? "FAILED" : "moved", formatFixed(p.drift, 2),
                       formatFixed(p.tilt, 2));
  }
  if (r.findings.empty()) out += "findings: none\n";
  for (const auto& f : r.findings)
    out += fmt::format("{} {}: {}{}\n", label(f.severity), name(f.kind),
                       f.line ? fmt::format("{}:{}: {}: ", r.program, f.line, f.command) : "",
                       f.message);
  out += fmt::format("verdict: {} ({} distance queries, {} ms)\n", r.verdict(), r.distance_queries,
                     formatFixed(r.elapsed_ms, 1));
  return out;
}

}  // namespace olp
