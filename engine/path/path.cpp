#include "engine/path/path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/path/line.hpp"
#include "engine/path/turning_points.hpp"
#include "engine/robot/kinematics.hpp"

namespace olp {

double Cubic::maxSlope() const {
  double v = std::max(std::abs(slope(0)), std::abs(slope(1)));
  if (c3 != 0) {
    const double tau = -c2 / (3 * c3);  // the slope's extremum
    if (tau > 0 && tau < 1) v = std::max(v, std::abs(slope(tau)));
  }
  return v;
}

TurningPoints stationaryPoints(const Cubic& c) {
  TurningPoints out;
  const double A = 3 * c.c3, B = 2 * c.c2, C = c.c1;
  auto add = [&](double r) {
    if (r > 0 && r < 1) out.tau[static_cast<size_t>(out.count++)] = r;
  };
  if (A != 0) {
    const double disc = B * B - 4 * A * C;
    if (disc > 0) {
      const double s = std::sqrt(disc);
      const double r1 = (-B - s) / (2 * A), r2 = (-B + s) / (2 * A);
      add(std::min(r1, r2));
      add(std::max(r1, r2));
    }
  } else if (B != 0) {
    add(-C / B);
  }
  return out;
}

double Cubic::variation(double a, double b) const {
  // Split [a, b] at the turning points inside it.
  double v = 0, from = a;
  for (double r : stationaryPoints(*this)) {
    if (!(r > a && r < b)) continue;
    v += std::abs(value(r) - value(from));
    from = r;
  }
  return v + std::abs(value(b) - value(from));
}

double Cubic::maxCurvature() const {
  return std::max(std::abs(curvature(0)), std::abs(curvature(1)));  // linear in tau
}

namespace {

// The piece from theta0 to thetaf with end velocities v0, vf on the unit interval (Eqs. 3.27 -
// 3.30 with tf = 1; velocities in units per piece). Eq. 3.30 as printed (and docs/paths.md after
// it) has (vf - v0) in a3; the cubic that meets its four conditions has (vf + v0), as in
// Craig: with (vf - v0) a piece that starts moving misses its end point by 2 v0.
Cubic unitCubic(double theta0, double thetaf, double v0, double vf) {
  Cubic c;
  c.c0 = theta0;
  c.c1 = v0;
  c.c2 = 3 * (thetaf - theta0) - (2 * v0 + vf);
  c.c3 = -2 * (thetaf - theta0) + (vf + v0);
  return c;
}

[[noreturn]] void fail(const Program& p, size_t point, const std::string& message) {
  const int line = point < p.lines.size() ? p.lines[point] : 0;
  throw InputError(p.path, line, message);
}

}  // namespace

std::vector<std::vector<Cubic>> viaSpline(const std::vector<JointVector>& q) {
  std::vector<std::vector<Cubic>> out;
  const size_t n = q.size();
  for (size_t k = 0; k + 1 < n; ++k) {
    std::vector<Cubic> piece;
    for (int j = 0; j < q[k].size(); ++j) {
      auto vel = [&](size_t i) -> double {
        if (i == 0 || i + 1 == n) return 0.0;
        return (q[i + 1][j] - q[i - 1][j]) / 2.0;
      };
      piece.push_back(unitCubic(q[k][j], q[k + 1][j], vel(k), vel(k + 1)));
    }
    out.push_back(std::move(piece));
  }
  return out;
}

PathSegment timeSegment(const RobotModel& m, const Pose& X_WT, const Program& p, size_t start,
                        size_t end) {
  auto joints = [&](size_t i) {
    JointVector q(m.dof());
    for (int j = 0; j < m.dof(); ++j) q[j] = p.points[i].joints[static_cast<size_t>(j)];
    return q;
  };
  PathSegment s;
  s.from_point = p.points[start].number;
  s.to_point = p.points[end].number;
  s.grip_from = p.points[start].grip;
  s.grip_to = p.points[end].grip;
  for (size_t v = start + 1; v < end; ++v) {
    s.via_points.push_back(p.points[v].number);
    if (p.points[v].grip != s.grip_from)
      fail(p, v, fmt::format("via point {} changes the gripper opening ({} mm; the segment "
                             "starts with {} mm): the opening can change only at S/E points",
                             p.points[v].number, p.points[v].grip, s.grip_from));
  }

  // The configurations the pieces run through: the segment's points, or for a straight
  // line its start, its k intermediate positions and its end.
  std::vector<JointVector> through;
  for (size_t i = start; i <= end; ++i) through.push_back(joints(i));
  const ProgramPoint& last = p.points[end];
  if (last.isLine()) {
    if (!m.cartesian)
      fail(p, end, fmt::format("point {}: a straight-line move needs the inverse kinematics "
                               "of robot {}, which olp does not have (IK '{}')",
                               last.number, m.name, m.ik));
    const LinePlan plan = planLine(m, X_WT, through.front(), through.back(), last.line_steps);
    if (plan.refusal)
      fail(p, end, fmt::format("point {}: the straight line from point {} {} at {} % of its "
                               "length ({})",
                               last.number, s.from_point, plan.refusal->reason,
                               formatFixed(100.0 * plan.refusal->fraction, 1),
                               plan.refusal->detail));
    through = plan.move.q;
    s.line = true;
    s.line_steps = plan.move.steps;
  }

  // Pieces on the unit interval: zero velocity at the S/E ends, the average of the two
  // adjacent pieces' mean velocities at via points and intermediate positions.
  std::vector<std::vector<Cubic>> cubics = viaSpline(through);
  const size_t pieces = cubics.size();
  bool moves = false;
  for (size_t k = 0; k + 1 < through.size(); ++k) moves = moves || through[k + 1] != through[k];
  for (size_t k = 0; k < pieces; ++k) {
    PathPiece piece;
    piece.to_point = static_cast<int>(s.line ? end : start + k + 1);
    piece.line_step = s.line && k + 1 < pieces ? static_cast<int>(k + 1) : 0;
    piece.joints = std::move(cubics[k]);
    s.pieces.push_back(std::move(piece));
  }

  // The smallest h that keeps every joint within its speed and acceleration limits; the
  // limits of the move to point k come from point k's speed level and acceleration flag.
  double h = 0;
  if (moves) {
    for (const PathPiece& piece : s.pieces) {
      const ProgramPoint& target = p.points[static_cast<size_t>(piece.to_point)];
      const double t_acc = target.accel_high ? m.accel_time_high : m.accel_time_low;
      for (int j = 0; j < m.dof(); ++j) {
        const double vmax = m.joints[static_cast<size_t>(j)].vmax * (target.speed + 1) / 10.0;
        const double amax = m.joints[static_cast<size_t>(j)].vmax / t_acc;
        const Cubic& c = piece.joints[static_cast<size_t>(j)];
        const double hv = c.maxSlope() / vmax;
        const double ha = std::sqrt(c.maxCurvature() / amax);
        if (hv > h) h = hv, s.limiting_joint = j, s.limited_by = SegmentLimit::Speed;
        if (ha > h) h = ha, s.limiting_joint = j, s.limited_by = SegmentLimit::Acceleration;
      }
    }
  }
  s.piece_time = h;
  s.motion_time = h * static_cast<double>(pieces);
  s.grip_time = s.grip_from != s.grip_to ? m.gripper.time : 0.0;
  s.duration = std::max({s.motion_time, s.grip_time, last.dwell});
  if (s.grip_time > s.motion_time) s.limited_by = SegmentLimit::Gripper, s.limiting_joint = -1;
  return s;
}

Path Path::build(const RobotInstance& r, const Program& p) { return build(r.model, p, r.X_WT); }

Path Path::build(const RobotModel& m, const Program& p, const Pose& X_WT) {
  Path path;
  path.dof_ = m.dof();
  const size_t n = p.points.size();
  for (size_t i = 0; i < n; ++i) {
    const ProgramPoint& pt = p.points[i];
    if (const std::string why = lineMoveProblem(p, i); !why.empty()) fail(p, i, why);
    JointVector q(m.dof());
    for (int j = 0; j < 6; ++j) {
      if (j < m.dof())
        q[j] = pt.joints[static_cast<size_t>(j)];
      else if (pt.joints[static_cast<size_t>(j)] != 0)
        fail(p, i, fmt::format("point {}: j{} is {} but robot {} has {} joints (write 0)",
                               pt.number, j + 1, pt.joints[static_cast<size_t>(j)], m.name,
                               m.dof()));
    }
    path.point_q_.push_back(q);
    path.point_grip_.push_back(pt.grip);
  }
  path.arrival_.assign(n, 0.0);
  if (n == 0) return path;
  const Pose X_fix = m.X_WT.inverse() * X_WT;
  auto toolPoint = [&](const JointVector& q) -> Vec3 {
    return (toolPose(m, q) * X_fix).translation();
  };

  double t = 0;
  size_t start = 0;  // index of the segment's S/E start point
  int seg_index = 1;
  while (start + 1 < n) {
    size_t end = start + 1;
    while (end < n && !p.points[end].isStop()) ++end;
    assert(end < n);  // the reader guarantees the last point is an S/E point
    PathSegment s = timeSegment(m, X_WT, p, start, end);
    s.index = seg_index++;
    s.t_start = t;
    std::vector<std::vector<Cubic>> cubics;
    cubics.reserve(s.pieces.size());
    for (const PathPiece& piece : s.pieces) cubics.push_back(piece.joints);
    s.tool_deviation =
        toolDeviation(m, X_WT, cubics, toolPoint(path.point_q_[start]), toolPoint(path.point_q_[end]))
            .distance;
    const size_t pieces = s.pieces.size();
    for (size_t k = 0; k < pieces; ++k) {
      const PathPiece& piece = s.pieces[k];
      if (piece.line_step != 0) continue;
      path.arrival_[static_cast<size_t>(piece.to_point)] =
          t + (k + 1 == pieces ? s.duration : s.piece_time * static_cast<double>(k + 1));
    }
    t += s.duration;
    path.segments_.push_back(std::move(s));
    start = end;
  }
  path.cycle_time_ = t;
  return path;
}

std::vector<PathSegment>::const_iterator Path::firstRunningAt(double t) const {
  // The segments are in time order: the first one that has not ended by t.
  return std::upper_bound(segments_.begin(), segments_.end(), t,
                          [](double v, const PathSegment& s) { return v < s.t_end(); });
}

const PathSegment* Path::segmentAt(double t) const {
  if (segments_.empty()) return nullptr;
  auto it = firstRunningAt(t);
  if (it == segments_.end()) return &segments_.back();
  return &*it;
}

int Path::pointAt(double t) const {
  int k = 0;
  for (int i = 0; i < pointCount(); ++i)
    if (arrival_[static_cast<size_t>(i)] <= t) k = i;
  return k;
}

JointVector Path::eval(double t, Derivative d) const {
  JointVector out = JointVector::Zero(dof_);
  if (point_q_.empty()) return out;
  const PathSegment* s = segmentAt(t);
  if (!s) return d == Derivative::Value ? point_q_.front() : out;
  const double local = std::clamp(t - s->t_start, 0.0, s->duration);
  if (s->motion_time <= 0 || local >= s->motion_time) {
    // At rest at the segment's end point: its motion is over, or it has none.
    if (d == Derivative::Value) out = point_q_[static_cast<size_t>(s->pieces.back().to_point)];
    return out;
  }
  const double h = s->piece_time;
  const size_t k = std::min(static_cast<size_t>(local / h), s->pieces.size() - 1);
  const double tau = std::clamp((local - static_cast<double>(k) * h) / h, 0.0, 1.0);
  const PathPiece& piece = s->pieces[k];
  for (int j = 0; j < dof_; ++j) {
    const Cubic& c = piece.joints[static_cast<size_t>(j)];
    switch (d) {
      case Derivative::Value: out[j] = c.value(tau); break;
      case Derivative::First: out[j] = c.slope(tau) / h; break;
      case Derivative::Second: out[j] = c.curvature(tau) / (h * h); break;
    }
  }
  return out;
}

double Path::totalVariation(int joint, double t0, double t1) const {
  if (t1 <= t0) return 0;
  double v = 0;
  for (auto it = firstRunningAt(t0); it != segments_.end() && it->t_start < t1; ++it) {
    const PathSegment& s = *it;
    if (s.motion_time <= 0) continue;
    const double m_end = s.t_start + s.motion_time;
    if (m_end <= t0) continue;
    const double a = std::max(t0, s.t_start) - s.t_start, b = std::min(t1, m_end) - s.t_start;
    const double h = s.piece_time;
    for (size_t k = 0; k < s.pieces.size(); ++k) {
      const double p0 = h * static_cast<double>(k), p1 = p0 + h;
      if (p1 <= a || p0 >= b) continue;
      const double ta = std::clamp((std::max(a, p0) - p0) / h, 0.0, 1.0);
      const double tb = std::clamp((std::min(b, p1) - p0) / h, 0.0, 1.0);
      v += s.pieces[k].joints[static_cast<size_t>(joint)].variation(ta, tb);
    }
  }
  return v;
}

double Path::gripVariation(double t0, double t1) const {
  if (t1 <= t0) return 0;
  double v = 0;
  for (auto it = firstRunningAt(t0); it != segments_.end() && it->t_start < t1; ++it) {
    const PathSegment& s = *it;
    if (s.grip_time <= 0) continue;
    const double a = std::max(t0, s.t_start), b = std::min(t1, s.t_start + s.grip_time);
    if (b > a) v += std::abs(s.grip_to - s.grip_from) * (b - a) / s.grip_time;
  }
  return v;
}

std::vector<double> Path::breakpoints() const {
  std::vector<double> t = {0.0, cycle_time_};
  for (double a : arrival_) t.push_back(a);
  for (const PathSegment& s : segments_) {
    t.push_back(s.t_start);
    if (s.motion_time > 0)
      for (size_t k = 1; k < s.pieces.size(); ++k)
        t.push_back(s.t_start + s.piece_time * static_cast<double>(k));
    t.push_back(s.t_start + s.motion_time);
    if (s.grip_time > 0) t.push_back(s.t_start + s.grip_time);
  }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

JointVector Path::q(double t) const { return eval(t, Derivative::Value); }
JointVector Path::qd(double t) const { return eval(t, Derivative::First); }
JointVector Path::qdd(double t) const { return eval(t, Derivative::Second); }

double Path::grip(double t) const {
  if (point_grip_.empty()) return 0;
  const PathSegment* s = segmentAt(t);
  if (!s) return point_grip_.front();
  const double local = std::clamp(t - s->t_start, 0.0, s->duration);
  if (s->grip_time <= 0) return s->grip_to;
  const double f = std::min(local / s->grip_time, 1.0);
  return s->grip_from + f * (s->grip_to - s->grip_from);
}

std::string limitName(const PathSegment& s, const RobotModel& m) {
  if (s.limiting_joint >= 0) return m.joints[static_cast<size_t>(s.limiting_joint)].name;
  return s.limited_by == SegmentLimit::Gripper ? std::string(name(SegmentLimit::Gripper)) : "";
}

Program withLineSteps(Program p, const Path& path) {
  for (const PathSegment& s : path.segments())
    if (s.line) p.points[static_cast<size_t>(s.to_point - 1)].line_steps = s.line_steps;
  return p;
}

}  // namespace olp
