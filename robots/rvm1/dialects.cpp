// The RV-M1's device-code dialects (docs/rvm1.md): rvm1-basic (the thesis' GW-BASIC program that
// drives the controller over RS-232) and movemaster (the bare command stream).

#include <fmt/format.h>

#include <algorithm>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/path/path.hpp"
#include "robots/rvm1/rvm1.hpp"

namespace olp::rvm1 {

namespace {
constexpr int kMaxPositions = 629;

std::vector<std::string> commands(const RobotInstance& robot, const Program& p,
                                  const robots::ExportOptions& o) {
  const RobotModel& m = robot.model;
  // The line of a point where the program has one (0 for a program built in code).
  auto lineOf = [&p](size_t k) { return k < p.lines.size() ? p.lines[k] : 0; };
  if (p.points.size() > kMaxPositions)
    throw InputError(p.path, lineOf(kMaxPositions),
                     fmt::format("the program has {} points; the RV-M1 holds positions 1..{}",
                                 p.points.size(), kMaxPositions));
  // The hand as the controller's O or C at point k.
  auto hand = [&](size_t k) { return p.points[k].grip >= m.gripper.open_at ? "O" : "C"; };
  // A segment's via points go as one `MC first_via, end` (docs/movemaster.md): the controller
  // passes through them at the speed and acceleration of the MC, the hand as it is (MC has no
  // O or C). mcEnd: the S/E point that ends the segment of via point `first_via`.
  auto mcEnd = [&](size_t first_via) {
    size_t e = first_via;
    while (e < p.points.size() && !p.points[e].isStop()) ++e;
    return e;
  };
  auto runsAsMc = [&](size_t first_via, size_t e) {
    for (size_t k = first_via; k < e; ++k)
      if (p.points[k].speed != p.points[e].speed ||
          p.points[k].accel_high != p.points[e].accel_high)
        return false;
    return std::string_view(hand(first_via - 1)) == hand(e);
  };
  if (!o.vias_as_stops) {
    std::string vias;
    int first_line = 0;
    for (size_t k = 1; k < p.points.size(); ++k) {
      if (p.points[k].isStop() || !p.points[k - 1].isStop()) continue;
      const size_t e = mcEnd(k);
      if (e >= p.points.size() || runsAsMc(k, e)) continue;
      if (vias.empty()) first_line = lineOf(k);
      for (size_t v = k; v < e; ++v)
        vias += (vias.empty() ? "" : ", ") + std::to_string(p.points[v].number);
    }
    if (!vias.empty())
      throw InputError(p.path, first_line,
                       fmt::format("via points {}: the RV-M1 controller passes through via points "
                                   "only as one MC, at the speed of the segment's end and with "
                                   "the hand as it is, and their segment changes one of them "
                                   "(export them as ordinary stops with --vias-as-stops)",
                                   vias));
  }
  std::vector<std::string> out;
  for (const ProgramPoint& pt : p.points) {
    JointVector q(m.dof());
    for (int j = 0; j < m.dof(); ++j) q[j] = pt.joints[static_cast<size_t>(j)];
    const auto c = controllerPosition(m, q, robot.X_WT);
    out.push_back(fmt::format("PD {}, {}, {}, {}, {}, {}", pt.number, formatFixed(c.x, 1),
                              formatFixed(c.y, 1), formatFixed(c.z, 1), formatFixed(c.pitch, 1),
                              formatFixed(c.roll, 1)));
  }
  // A straight-line point is told the k that its path, the one vetted, runs through (the one
  // rule of withLineSteps, which a saved program keeps too).
  const bool lines =
      std::any_of(p.points.begin(), p.points.end(), [](const ProgramPoint& pt) { return pt.isLine(); });
  const Program told = lines ? withLineSteps(p, Path::build(robot, p)) : p;
  int speed = -1;
  bool high = false;
  for (size_t k = 0; k < told.points.size(); ++k) {
    const ProgramPoint& pt = told.points[k];
    if (pt.speed != speed || pt.accel_high != high) {
      speed = pt.speed, high = pt.accel_high;
      out.push_back(fmt::format("SP {}, {}", speed, high ? "H" : "L"));
    }
    if (!pt.isStop() && !o.vias_as_stops && k > 0) {
      const size_t e = mcEnd(k);
      out.push_back(fmt::format("MC {}, {}", pt.number, told.points[e].number));
      k = e;
    } else if (pt.isLine()) {
      out.push_back(fmt::format("MS {}, {}, {}", pt.number, pt.line_steps, hand(k)));
    } else {
      out.push_back(fmt::format("MO {}, {}", pt.number, hand(k)));
    }
  }
  return out;
}

}  // namespace

std::string writeDialect(const RobotInstance& robot, const Program& p, const std::string& dialect,
                         const robots::ExportOptions& o) {
  const std::vector<std::string> cmds = commands(robot, p, o);
  std::string text;
  if (dialect == "rvm1-basic") {
    text += "OPEN \"COM1:9600,E,7,2,CS5000,DS5000\" FOR RANDOM AS #1\n";
    for (const std::string& c : cmds) text += fmt::format("PRINT #1, \"{}\"\n", c);
    text += "END\n";
  } else {
    // movemaster: the hand length the positions assume, then the commands, CR LF.
    text += fmt::format("TL {}\r\n", formatFixed(robot.X_WT.translation().z() - kFlangeLength, 1));
    for (const std::string& c : cmds) text += c + "\r\n";
  }
  return text;
}

}  // namespace olp::rvm1
