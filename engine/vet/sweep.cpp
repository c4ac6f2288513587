#include "engine/vet/sweep.hpp"

#include <algorithm>
#include <cmath>

namespace olp::vet {
namespace {

double lowerBound(const PairSample& a, const PairSample& b, double B) {
  return std::min({a.d, b.d, (a.d + b.d - B) / 2});
}

// An acceptance rule for an interval: given its ends, their lower bound and the smallest
// distance sampled so far in this refinement, does it need a sample?
using Settled =
    std::function<bool(const PairSample& a, const PairSample& b, double lb, double best)>;

class Refiner {
 public:
  Refiner(SweepResult& res, const SweepRequest& req, const DistanceAt& distance,
          const BoundOver& bound)
      : res_(res), req_(req), distance_(distance), bound_(bound) {}

  PairSample sample(double t) {
    ++res_.queries;
    PairSample s = distance_(t);
    s.t = t;
    return s;
  }

  // Splits [samples[i-1], samples[i]] for every i in [first, last] until `ok` holds for every
  // interval (or it is min_step short); returns whether anything was added. `best` starts at
  // `best0` and follows every new sample, so that a minimum found deeper than expected is
  // traced to its bottom, not split endlessly against a stale value.
  bool refine(size_t first, size_t last, double best0, const Settled& ok) {
    double best = best0;
    std::vector<PairSample>& out = res_.samples;
    std::vector<PairSample> next(out.begin(), out.begin() + static_cast<long>(first));
    bool added = false;
    for (size_t i = first; i <= last && i < out.size(); ++i) {
      if (i == 0) {
        next.push_back(out[0]);
        continue;
      }
      // Depth first, earlier half first, so `next` stays sorted.
      std::vector<std::pair<PairSample, PairSample>> stack = {{out[i - 1], out[i]}};
      while (!stack.empty()) {
        auto [a, b] = stack.back();
        stack.pop_back();
        if (b.t - a.t <= req_.min_step || ok(a, b, lowerBound(a, b, bound_(a.t, b.t)), best)) {
          next.push_back(b);
          continue;
        }
        added = true;
        const PairSample m = sample(0.5 * (a.t + b.t));
        best = std::min(best, m.d);
        stack.push_back({m, b});
        stack.push_back({a, m});
      }
    }
    next.insert(next.end(), out.begin() + static_cast<long>(std::min(last + 1, out.size())), out.end());
    out.swap(next);
    return added;
  }

 private:
  SweepResult& res_;
  const SweepRequest& req_;
  const DistanceAt& distance_;
  const BoundOver& bound_;
};

}  // namespace

SweepResult sweepPair(const SweepRequest& req, const DistanceAt& distance, const BoundOver& bound) {
  SweepResult res;
  Refiner r(res, req, distance, bound);
  res.samples.push_back(req.start && req.start->t == req.t0 ? *req.start : r.sample(req.t0));
  if (req.t1 <= req.t0) return res;
  res.samples.push_back(r.sample(req.t1));

  // 1. No hidden dip below the threshold: each interval has both ends below it already, or
  //    cannot reach below threshold - accuracy.
  const double c = req.threshold, e = req.accuracy;
  r.refine(1, 1, 0.0, [&](const PairSample& a, const PairSample& b, double lb, double) {
    return (a.d < c && b.d < c) || lb >= c - e;
  });

  // 2. Each stretch below the threshold (with the intervals entering and leaving it): its
  //    smallest sample within the accuracy of the true minimum inside it. Refining lowers a
  //    stretch's minimum, so repeat until nothing is added.
  for (bool again = true; again;) {
    again = false;
    std::vector<PairSample>& s = res.samples;
    for (size_t i = 0; i < s.size(); ++i) {
      if (!(s[i].d < c)) continue;
      size_t j = i;
      while (j + 1 < s.size() && s[j + 1].d < c) ++j;
      const size_t first = i > 0 ? i : 1, last = std::min(j + 1, s.size() - 1);
      double local = s[i].d;
      for (size_t k = i; k <= j; ++k) local = std::min(local, s[k].d);
      const size_t before = s.size();
      if (r.refine(first, last, local, [&](const PairSample& a, const PairSample& b, double lb,
                                           double best) {
            return lb >= best - e && ((a.d < c && b.d < c) || lb >= c - e);
          })) {
        again = true;
        break;  // indices moved: start over
      }
      i = last + (s.size() - before);
    }
  }
  return res;
}

void refineToTarget(SweepResult& res, const SweepRequest& req, const DistanceAt& distance,
                    const BoundOver& bound, double target, double slack) {
  if (res.samples.size() < 2) return;
  Refiner r(res, req, distance, bound);
  const double c = req.threshold, e = req.accuracy;
  r.refine(1, res.samples.size() - 1, target,
           [&](const PairSample& a, const PairSample& b, double lb, double best) {
             return lb >= best - slack && ((a.d < c && b.d < c) || lb >= c - e);
           });
}

}  // namespace olp::vet
