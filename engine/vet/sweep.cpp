#include "engine/vet/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace olp::vet {
namespace {

double lowerBound(const PairSample& a, const PairSample& b, double B) {
  return std::min({a.d, b.d, (a.d + b.d - B) / 2});
}

// Whether [a, b] needs no more samples for a target minimum `target` (the smallest distance
// that an interval must not hide by more than the accuracy).
bool settled(const PairSample& a, const PairSample& b, double B, double target,
             const SweepRequest& req) {
  const double lb = lowerBound(a, b, B);
  // 1. No hidden dip below the threshold: both ends already below it, or none possible.
  const bool below = a.d < req.threshold && b.d < req.threshold;
  if (!below && lb < req.threshold - req.accuracy) return false;
  // 2. Nothing inside lower than the minimum found so far (of the stretch) by more than the
  //    accuracy, which grows with the minimum's excess over the threshold.
  const double slack = req.accuracy + req.excess_fraction * std::max(0.0, target - req.threshold);
  return lb >= target - slack;
}

}  // namespace

SweepResult sweepPair(const SweepRequest& req, const DistanceAt& distance, const BoundOver& bound) {
  SweepResult res;
  auto sample = [&](double t) {
    ++res.queries;
    PairSample s = distance(t);
    s.t = t;
    return s;
  };
  std::vector<PairSample>& out = res.samples;
  out.push_back(sample(req.t0));
  if (req.t1 <= req.t0) return res;

  // Depth-first refinement; `target` is the smallest distance seen so far, so a later, lower
  // sample can invalidate an interval settled earlier: those are revisited below.
  struct Interval {
    PairSample a, b;
  };
  double best = out.front().d;
  auto refine = [&](const PairSample& a0, const PairSample& b0, std::vector<PairSample>& into) {
    std::vector<Interval> stack = {{a0, b0}};
    while (!stack.empty()) {
      Interval iv = stack.back();
      stack.pop_back();
      const double B = bound(iv.a.t, iv.b.t);
      if (settled(iv.a, iv.b, B, best, req) || iv.b.t - iv.a.t <= req.min_step) {
        into.push_back(iv.b);
        continue;
      }
      const PairSample m = sample(0.5 * (iv.a.t + iv.b.t));
      best = std::min(best, m.d);
      stack.push_back({m, iv.b});  // the later half after the earlier one
      stack.push_back({iv.a, m});
    }
  };
  const PairSample end = sample(req.t1);
  best = std::min(best, end.d);
  {
    std::vector<PairSample> more;
    refine(out.front(), end, more);
    out.insert(out.end(), more.begin(), more.end());
  }
  // Revisit with the final minimum until every interval is settled against it.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<PairSample> next = {out.front()};
    for (size_t i = 1; i < out.size(); ++i) {
      const double B = bound(out[i - 1].t, out[i].t);
      if (settled(out[i - 1], out[i], B, best, req) || out[i].t - out[i - 1].t <= req.min_step) {
        next.push_back(out[i]);
        continue;
      }
      changed = true;
      std::vector<PairSample> more;
      refine(out[i - 1], out[i], more);
      next.insert(next.end(), more.begin(), more.end());
    }
    out.swap(next);
  }
  // Each stretch below the threshold: its own minimum within the accuracy, not only the
  // overall one.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<PairSample> next = {out.front()};
    size_t i = 1;
    while (i < out.size()) {
      // A stretch: a maximal run of samples below the threshold, with its neighbours.
      if (!(out[i].d < req.threshold || out[i - 1].d < req.threshold)) {
        next.push_back(out[i++]);
        continue;
      }
      size_t j = i;
      double local = std::min(out[i - 1].d, out[i].d);
      while (j + 1 < out.size() && out[j].d < req.threshold) local = std::min(local, out[++j].d);
      for (size_t k = i; k <= j; ++k) {
        const double B = bound(out[k - 1].t, out[k].t);
        const double lb = lowerBound(out[k - 1], out[k], B);
        if (lb >= local - req.accuracy || out[k].t - out[k - 1].t <= req.min_step) {
          next.push_back(out[k]);
          continue;
        }
        changed = true;
        const double saved = best;
        best = local;
        std::vector<PairSample> more;
        refine(out[k - 1], out[k], more);
        best = std::min(saved, best);
        next.insert(next.end(), more.begin(), more.end());
      }
      i = j + 1;
    }
    out.swap(next);
  }
  return res;
}

}  // namespace olp::vet
