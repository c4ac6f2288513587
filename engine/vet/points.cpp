// The points stage: each point's joint values against the ranges, and the joint ranges
// along the spline between the points.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/text.hpp"
#include "engine/path/turning_points.hpp"
#include "engine/vet/stages.hpp"

namespace olp::vet {

namespace {

/// Bisection steps for where a monotone stretch of a cubic crosses a limit: halves [0, 1] down
/// to below 1e-18, finer than a double resolves a moment inside a piece.
constexpr int kCrossingSteps = 64;

/// Where the cubic crosses `level` within [u, v], on which it is monotone and crosses it.
double crossing(const Cubic& c, double u, double v, double level) {
  const bool rising = c.value(v) > c.value(u);
  for (int i = 0; i < kCrossingSteps; ++i) {
    const double m = 0.5 * (u + v);
    ((c.value(m) < level) == rising ? u : v) = m;
  }
  return 0.5 * (u + v);
}

/// How far a value lies outside [lo, hi] (0 inside).
double beyond(double v, double lo, double hi) { return std::abs(v - std::clamp(v, lo, hi)); }

}  // namespace

std::vector<int> unreachablePoints(const VetContext& ctx) {
  std::vector<int> out;
  for (int k = 0; k < ctx.path.pointCount(); ++k)
    if (ctx.model.firstOutOfRange(ctx.path.pointJoints(k)) >= 0) out.push_back(k);
  return out;
}

std::vector<Finding> checkPoints(const VetContext& ctx) {
  std::vector<Finding> out;
  for (int k : unreachablePoints(ctx)) {
    const JointVector& q = ctx.path.pointJoints(k);
    const int j = ctx.model.firstOutOfRange(q);
    const Joint& jt = ctx.model.joints[static_cast<size_t>(j)];
    Finding f;
    f.kind = FindingKind::Unreachable;
    f.point = ctx.pointNumber(k);
    f.t_start = f.t_end = f.t_worst = ctx.path.arrivalTime(k);
    f.segment = ctx.segmentAt(f.t_worst);
    f.message = fmt::format("point {}: joint {} ({}) = {} is outside its range {}..{}", f.point,
                            j + 1, jt.name, formatNumber(q[j]), formatNumber(jt.min),
                            formatNumber(jt.max));
    out.push_back(std::move(f));
  }
  return out;
}

std::vector<Finding> checkJointRanges(const VetContext& ctx) {
  // Splines through via points can overshoot: find where each piece leaves the range while
  // both its ends lie inside it.
  std::vector<Finding> out;
  for (const PathSegment& s : ctx.path.segments()) {
    if (s.motion_time <= 0) continue;
    for (int j = 0; j < ctx.model.dof(); ++j) {
      const Joint& jt = ctx.model.joints[static_cast<size_t>(j)];
      const double lo = jt.min - kJointRangeSlack, hi = jt.max + kJointRangeSlack;
      auto outside = [&](double v) { return v < lo || v > hi; };
      for (size_t k = 0; k < s.pieces.size(); ++k) {
        const Cubic& c = s.pieces[k].joints[static_cast<size_t>(j)];
        if (outside(c.value(0)) || outside(c.value(1))) continue;  // a point's own business
        const TurningPoints turns = stationaryPoints(c);
        if (std::none_of(turns.begin(), turns.end(), [&](double r) { return outside(c.value(r)); }))
          continue;
        // The piece in monotone stretches, cut again where it crosses a limit.
        std::vector<double> cuts = {0.0};
        cuts.insert(cuts.end(), turns.begin(), turns.end());
        cuts.push_back(1.0);
        const size_t monotone = cuts.size();
        for (size_t i = 1; i < monotone; ++i)
          for (double level : {lo, hi}) {
            const double a = c.value(cuts[i - 1]) - level, b = c.value(cuts[i]) - level;
            if ((a < 0) != (b < 0)) cuts.push_back(crossing(c, cuts[i - 1], cuts[i], level));
          }
        std::sort(cuts.begin(), cuts.end());
        auto timeAt = [&](double tau) {
          return s.t_start + s.piece_time * (static_cast<double>(k) + tau);
        };
        // Runs of consecutive cut intervals outside the range, each a finding at its worst
        // turning point.
        for (size_t i = 1; i < cuts.size(); ++i) {
          if (!outside(c.value(0.5 * (cuts[i - 1] + cuts[i])))) continue;
          const double from = cuts[i - 1];
          double worst = c.value(from), tau_worst = from;
          for (; i < cuts.size() && outside(c.value(0.5 * (cuts[i - 1] + cuts[i]))); ++i) {
            const double v = c.value(cuts[i]);
            if (beyond(v, jt.min, jt.max) > beyond(worst, jt.min, jt.max)) worst = v, tau_worst = cuts[i];
          }
          Finding f;
          f.kind = FindingKind::JointLimit;
          f.t_start = timeAt(from);
          f.t_end = timeAt(cuts[i - 1]);
          f.t_worst = timeAt(tau_worst);
          f.segment = s.index;
          f.message = fmt::format("joint {} ({}) reaches {} beyond its range {}..{}, {}", j + 1,
                                  jt.name, formatFixed(worst, 2), formatNumber(jt.min),
                                  formatNumber(jt.max), ctx.segmentText(s.index));
          out.push_back(std::move(f));
        }
      }
    }
  }
  return out;
}

}  // namespace olp::vet
