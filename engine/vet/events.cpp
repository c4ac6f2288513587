// The events stage: what the sweep's tracks say, as findings, segment summaries and pair minima.

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "engine/core/text.hpp"
#include "engine/vet/stages.hpp"

namespace olp::vet {

// One finding per event: a run of samples closer than the pair's threshold, from the moment it
// comes within the clearance until it is clear again; a collision when its deepest moment
// penetrates beyond the collision depth, else a near miss unless expected.
std::vector<Finding> eventFindings(const VetContext& ctx, const Tracks& tracks) {
  std::vector<Finding> out;
  for (const auto& [pair, tr] : tracks) {
    size_t i = 0;
    const size_t n = tr.samples.size();
    while (i < n) {
      if (!(tr.samples[i].d < tr.thresholds[i])) {
        ++i;
        continue;
      }
      size_t j = i, worst = i;
      while (j + 1 < n && tr.samples[j + 1].d < tr.thresholds[j + 1]) {
        ++j;
        if (tr.samples[j].d < tr.samples[worst].d) worst = j;
      }
      const PairSample& w = tr.samples[worst];
      const bool penetrates = w.d < -ctx.collision_depth;
      if (penetrates || !tr.expected[worst]) {
        Finding f;
        const bool self = ctx.isRobotLink(pair.a) && ctx.isRobotLink(pair.b);
        f.kind = penetrates ? (self ? FindingKind::SelfCollision : FindingKind::Collision)
                            : FindingKind::NearMiss;
        f.severity = penetrates ? Severity::Fail : Severity::Warn;
        f.t_start = tr.samples[i].t;
        f.t_end = tr.samples[j].t;
        f.t_worst = w.t;
        f.segment = ctx.segmentAt(w.t);
        f.bodies = {ctx.bodies.body(pair.a).name, ctx.bodies.body(pair.b).name};
        f.distance = w.d;
        f.points = {w.p_A, w.p_B};
        const std::string la = ctx.label(pair.a, w.t), lb = ctx.label(pair.b, w.t);
        // Name the moving body first.
        const bool a_first =
            ctx.isMovingLink(pair.a) || la.ends_with("(held)") || !ctx.isMovingLink(pair.b);
        const std::string& first = a_first ? la : lb;
        const std::string& second = a_first ? lb : la;
        f.message = penetrates ? fmt::format("{} collides with {}, {} mm deep, {}", first, second,
                                             formatFixed(-w.d, 1), ctx.segmentText(f.segment))
                               : fmt::format("{} comes within {} mm of {} (clearance {} mm), {}",
                                             first, formatFixed(w.d, 1), second,
                                             formatNumber(ctx.checks.clearance),
                                             ctx.segmentText(f.segment));
        out.push_back(std::move(f));
      }
      i = j + 1;
    }
  }
  return out;
}

std::vector<SegmentSummary> segmentSummaries(const VetContext& ctx, const Tracks& tracks) {
  std::vector<SegmentSummary> out;
  for (const PathSegment& s : ctx.path.segments()) {
    SegmentSummary ss;
    ss.index = s.index;
    ss.from_point = s.from_point;
    ss.to_point = s.to_point;
    ss.t_start = s.t_start;
    ss.t_end = s.t_end();
    ss.tool_deviation = s.tool_deviation;
    ss.limiting_joint = limitName(s, ctx.model);
    for (const auto& [pair, tr] : tracks) {
      // The track is sorted by time: only its samples within the segment.
      const auto first = std::lower_bound(tr.samples.begin(), tr.samples.end(), s.t_start,
                                          [](const PairSample& a, double t) { return a.t < t; });
      for (size_t i = static_cast<size_t>(first - tr.samples.begin());
           i < tr.samples.size() && tr.samples[i].t <= s.t_end(); ++i) {
        const PairSample& smp = tr.samples[i];
        if (tr.expected[i]) continue;
        if (!ss.min_clearance || smp.d < *ss.min_clearance) {
          ss.min_clearance = smp.d;
          ss.closest = {ctx.bodies.body(pair.a).name, ctx.bodies.body(pair.b).name};
        }
      }
    }
    out.push_back(std::move(ss));
  }
  return out;
}

std::vector<PairMinimum> pairMinima(const VetContext& ctx, const Tracks& tracks) {
  std::vector<PairMinimum> out;
  for (const auto& [pair, tr] : tracks) {
    PairMinimum pm;
    pm.bodies = {ctx.bodies.body(pair.a).name, ctx.bodies.body(pair.b).name};
    pm.distance = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < tr.samples.size(); ++i)
      if (tr.samples[i].d < pm.distance)
        pm.distance = tr.samples[i].d, pm.t = tr.samples[i].t, pm.expected = tr.expected[i];
    out.push_back(pm);
  }
  return out;
}

}  // namespace olp::vet
