#include "engine/path/line.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/text.hpp"
#include "engine/robot/cartesian.hpp"
#include "engine/robot/kinematics.hpp"

namespace olp {
namespace {

constexpr double kAxisClearance = 1.0;  // mm: a line this near the waist axis is refused
constexpr double kWalkStep = 0.5;       // mm of the tool point, deg of pitch or roll
constexpr double kJump = 5.0;           // deg (mm): more in one walk step is looked at closer
constexpr double kMinStep = 1e-7;       // of the line: a jump over less is a change of branch
constexpr double kSameJoints = 1e-6;    // deg (mm): joints this close are the same configuration
constexpr int kGoldenSteps = 40;        // golden-section steps: 0.618^40, 4e-9 of the bracket
constexpr int kBisectionSteps = 40;     // bisection steps: 2^-40, 1e-12 of the walk step

double maxAbs(const JointVector& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// q with each revolute joint turned by whole turns to lie nearest `near`.
JointVector unwrapNear(const RobotModel& m, JointVector q, const JointVector& near) {
  for (int j = 0; j < m.dof(); ++j)
    if (m.joints[static_cast<size_t>(j)].type == JointType::Revolute)
      q[j] += 360.0 * std::round((near[j] - q[j]) / 360.0);
  return q;
}

// Branch names are comma-separated parts ("front, elbow up"); a part that says "straight" (a
// fully stretched elbow) lies between the two sides and matches either.
std::vector<std::string> branchParts(const std::string& b) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i <= b.size()) {
    const size_t j = std::min(b.find(',', i), b.size());
    std::string part = b.substr(i, j - i);
    while (!part.empty() && part.front() == ' ') part.erase(part.begin());
    out.push_back(part);
    i = j + 1;
  }
  return out;
}

bool definite(const std::string& part) { return part.find("straight") == std::string::npos; }

// The branch `ref` continued by `next`, or nullopt when `next` lies on another branch.
std::optional<std::string> continueBranch(const std::string& ref, const std::string& next) {
  std::vector<std::string> a = branchParts(ref);
  const std::vector<std::string> b = branchParts(next);
  if (a.size() != b.size()) return ref == next ? std::optional<std::string>(ref) : std::nullopt;
  std::string out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (definite(a[i]) && definite(b[i]) && a[i] != b[i]) return std::nullopt;
    if (!definite(a[i])) a[i] = b[i];
    out += (i ? ", " : "") + a[i];
  }
  return out;
}

}  // namespace

LineDeviation toolDeviation(const RobotModel& m, const Pose& X_WT,
                            const std::vector<std::vector<Cubic>>& pieces, const Vec3& p_a,
                            const Vec3& p_b, double enough) {
  const Pose X_fix = m.X_WT.inverse() * X_WT;
  const Vec3 ab = p_b - p_a;
  const double ab2 = ab.squaredNorm();
  LineDeviation out;
  auto measure = [&](const std::vector<Cubic>& piece, double tau) {
    JointVector q(m.dof());
    for (int j = 0; j < m.dof(); ++j) q[j] = piece[static_cast<size_t>(j)].value(tau);
    const Vec3 p = (toolPose(m, q) * X_fix).translation();
    const double f = ab2 > 0 ? std::clamp((p - p_a).dot(ab) / ab2, 0.0, 1.0) : 0.0;
    return LineDeviation{(p - (p_a + f * ab)).norm(), f};
  };
  constexpr int kSamples = 32;
  for (const std::vector<Cubic>& piece : pieces) {
    int worst = 0;
    LineDeviation w{-1, 0};
    for (int i = 0; i <= kSamples; ++i) {
      const LineDeviation d = measure(piece, static_cast<double>(i) / kSamples);
      if (d.distance > w.distance) w = d, worst = i;
    }
    // Golden-section search for the maximum about the worst sample.
    double lo = std::max(0, worst - 1) / static_cast<double>(kSamples);
    double hi = std::min(kSamples, worst + 1) / static_cast<double>(kSamples);
    const double g = (std::sqrt(5.0) - 1) / 2;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    LineDeviation d1 = measure(piece, x1), d2 = measure(piece, x2);
    for (int it = 0; it < kGoldenSteps; ++it) {
      if (d1.distance > d2.distance) {
        hi = x2, x2 = x1, d2 = d1, x1 = hi - g * (hi - lo), d1 = measure(piece, x1);
      } else {
        lo = x1, x1 = x2, d1 = d2, x2 = lo + g * (hi - lo), d2 = measure(piece, x2);
      }
    }
    for (const LineDeviation& d : {w, d1, d2})
      if (d.distance > out.distance) out = d;
    if (out.distance > enough) break;
  }
  return out;
}

namespace {

// The straight line between two tool positions and the configurations along it: at(s) the
// position at fraction s, follow(s, near) the inverse kinematics' solution there nearest `near`.
struct Line {
  const RobotModel& m;
  const Pose& X_WT;
  const CartesianKinematics& ck;
  ToolPosition c_a, c_b;

  ToolPosition at(double s) const {
    ToolPosition c;
    c.p_0T = c_a.p_0T + s * (c_b.p_0T - c_a.p_0T);
    c.pitch = c_a.pitch + s * (c_b.pitch - c_a.pitch);
    c.roll = c_a.roll + s * (c_b.roll - c_a.roll);
    return c;
  }

  struct Follow {
    std::optional<JointVector> q;
    std::string branch, unreachable;
  };
  Follow follow(double s, const JointVector& near) const {
    const BranchSolutions r = ck.solve(m, at(s), X_WT, near);
    Follow out;
    out.unreachable = r.unreachable;
    double best = std::numeric_limits<double>::infinity();
    for (const BranchSolution& b : r.solutions) {
      const JointVector q = unwrapNear(m, b.q, near);
      const double d = (q - near).norm();
      if (d < best) best = d, out.q = q, out.branch = b.branch;
    }
    return out;
  }
};

// The waist axis: where the tool point's line first comes within kAxisClearance of it. The walk
// stops there, so that what fails first is what is reported.
std::optional<LineRefusal> waistAxisRefusal(const Line& line) {
  const RobotModel& m = line.m;
  if (m.dof() == 0 || m.joints[0].type != JointType::Revolute) return std::nullopt;
  const Pose X_01 = linkTransform(m.joints[0], 0.0);
  const Vec3 o = X_01.translation(), z = X_01.linear().col(2);
  auto across = [&](const Vec3& v) -> Vec3 { return v - z * z.dot(v); };
  const Vec3 u = across(line.c_a.p_0T - o), v = across(line.c_b.p_0T - line.c_a.p_0T);
  const double vv = v.squaredNorm();
  const double s_near = vv > 0 ? std::clamp(-u.dot(v) / vv, 0.0, 1.0) : 0.0;
  const double d_near = (u + s_near * v).norm();
  if (d_near > kAxisClearance) return std::nullopt;
  double s_first = 0;
  if (u.norm() > kAxisClearance) {
    const double b = u.dot(v), c = u.squaredNorm() - kAxisClearance * kAxisClearance;
    s_first = (-b - std::sqrt(std::max(0.0, b * b - vv * c))) / vv;
  }
  return LineRefusal{s_first, "passes within 1 mm of the waist axis",
                     fmt::format("{} mm at its closest", formatFixed(d_near, 2))};
}

struct WalkSample {
  double s;
  JointVector q;
};
struct Walk {
  std::vector<WalkSample> samples;  ///< from s = 0 (q_a) on
  std::string branch;               ///< the branch it arrives on
  std::optional<LineRefusal> refusal;
};

// Follows the line from q_a up to s_stop in small steps, each configuration the solution
// nearest the one before, and refuses where it leaves the workspace or a range, jumps, or
// changes branch.
Walk walkLine(const Line& line, const JointVector& q_a, double s_stop) {
  const RobotModel& m = line.m;
  Walk w;
  auto refuse = [&](double fraction, std::string reason, std::string detail) {
    w.refusal = LineRefusal{fraction, std::move(reason), std::move(detail)};
    return w;
  };
  const Line::Follow start = line.follow(0.0, q_a);
  if (!start.q || maxAbs(*start.q - q_a) > kSameJoints)
    return refuse(0.0, "cannot start from the point's joints",
                  start.q ? "the inverse kinematics does not give them back" : start.unreachable);
  w.branch = start.branch;
  const ToolPosition &c_a = line.c_a, &c_b = line.c_b;
  const double n0 =
      std::max({(c_b.p_0T - c_a.p_0T).norm(), std::abs(c_b.pitch - c_a.pitch),
                std::abs(c_b.roll - c_a.roll)}) / kWalkStep;
  const double ds0 = 1.0 / std::max(1.0, std::ceil(n0));
  w.samples = {{0.0, q_a}};
  double s = 0, ds = ds0;
  JointVector q = q_a;
  auto outOfRange = [&](const JointVector& v, int j) {
    const Joint& jt = m.joints[static_cast<size_t>(j)];
    return v[j] < jt.min - kJointRangeSlack || v[j] > jt.max + kJointRangeSlack;
  };
  while (s < s_stop) {
    const double sn = std::min(s_stop, s + ds);
    const Line::Follow f = line.follow(sn, q);
    // Bisects [s, sn] for the first fraction at which `bad` holds.
    auto boundary = [&](auto bad) {
      double lo = s, hi = sn;
      JointVector q_lo = q;
      for (int it = 0; it < kBisectionSteps; ++it) {
        const double mid = 0.5 * (lo + hi);
        const Line::Follow fm = line.follow(mid, q_lo);
        if (bad(fm)) {
          hi = mid;
        } else {
          lo = mid, q_lo = *fm.q;
        }
      }
      return hi;
    };
    if (!f.q)
      return refuse(boundary([](const Line::Follow& x) { return !x.q; }), "leaves the workspace",
                    f.unreachable);
    const double jump = maxAbs(*f.q - q);
    if (jump > kJump) {
      if (ds > kMinStep) {
        ds /= 2;
        continue;
      }
      return refuse(sn, "needs the IK branch to change",
                    fmt::format("the joints jump {} deg from {} to {}", formatFixed(jump, 1),
                                w.branch, f.branch));
    }
    for (int j = 0; j < m.dof(); ++j) {
      if (outOfRange(q, j) || !outOfRange(*f.q, j)) continue;
      const Joint& jt = m.joints[static_cast<size_t>(j)];
      return refuse(
          boundary([&](const Line::Follow& x) { return !x.q || outOfRange(*x.q, j); }),
          fmt::format("leaves the range of joint {} ({})", j + 1, jt.name),
          fmt::format("range {}..{}", formatNumber(jt.min), formatNumber(jt.max)));
    }
    const std::optional<std::string> next = continueBranch(w.branch, f.branch);
    if (!next)
      return refuse(sn, "needs the IK branch to change", fmt::format("{} to {}", w.branch, f.branch));
    w.branch = *next;
    q = *f.q;
    s = sn;
    w.samples.push_back({s, q});
    ds = std::min(2 * ds, ds0);
  }
  return w;
}

// The line's k intermediate positions at fractions i / (k + 1), each continued from the walk;
// nullopt where one is out of reach. The deviation is measured up to `enough`.
std::optional<LineMove> moveWith(const Line& line, const std::vector<WalkSample>& walk,
                                 const JointVector& q_a, const JointVector& q_b, int k,
                                 double enough) {
  LineMove mv;
  mv.steps = k;
  mv.q.push_back(q_a);
  for (int i = 1; i <= k; ++i) {
    const double si = static_cast<double>(i) / (k + 1);
    const auto it = std::upper_bound(walk.begin(), walk.end(), si,
                                     [](double v, const WalkSample& w) { return v < w.s; });
    const Line::Follow f = line.follow(si, std::prev(it)->q);
    if (!f.q) return std::nullopt;
    mv.q.push_back(*f.q);
  }
  mv.q.push_back(q_b);
  mv.deviation =
      toolDeviation(line.m, line.X_WT, viaSpline(mv.q), line.c_a.p_0T, line.c_b.p_0T, enough);
  return mv;
}

}  // namespace

LinePlan planLine(const RobotModel& m, const Pose& X_WT, const JointVector& q_a,
                  const JointVector& q_b, int steps, double tolerance) {
  const CartesianKinematics& ck = *m.cartesian;
  const Line line{m, X_WT, ck, ck.position(m, q_a, X_WT), ck.position(m, q_b, X_WT)};
  LinePlan plan;
  auto refuse = [&](double fraction, std::string reason, std::string detail) {
    plan.refusal = LineRefusal{fraction, std::move(reason), std::move(detail)};
    return plan;
  };
  const std::optional<LineRefusal> axis = waistAxisRefusal(line);
  const Walk walk = walkLine(line, q_a, axis ? axis->fraction : 1.0);
  if (walk.refusal) {
    plan.refusal = walk.refusal;
    return plan;
  }
  if (axis) {
    plan.refusal = axis;
    return plan;
  }
  if (maxAbs(walk.samples.back().q - q_b) > kSameJoints)
    return refuse(1.0, "needs the IK branch to change",
                  fmt::format("the line arrives {}, the point's joints are another configuration",
                              walk.branch));

  const int k_lo = steps > 0 ? steps : 1;
  const int k_hi = steps > 0 ? steps : ProgramPoint::kMaxLineSteps;
  for (int k = k_lo; k <= k_hi; ++k) {
    // Short of the last k to try, how far beyond the tolerance does not matter.
    const bool last = k == k_hi;
    std::optional<LineMove> mv = moveWith(line, walk.samples, q_a, q_b, k,
                                          last ? std::numeric_limits<double>::infinity() : tolerance);
    if (!mv) return refuse(0.0, "leaves the workspace", "between the walk's samples");
    if (steps > 0 || mv->deviation.distance <= tolerance) {
      plan.move = std::move(*mv);
      return plan;
    }
    if (last)
      return refuse(mv->deviation.fraction,
                    fmt::format("needs more than {} intermediate positions to stay within {} mm",
                                k_hi, formatNumber(tolerance)),
                    fmt::format("{} mm off the line with {}",
                                formatFixed(mv->deviation.distance, 2), k_hi));
  }
  return plan;  // not reached: the loop returns
}

}  // namespace olp
