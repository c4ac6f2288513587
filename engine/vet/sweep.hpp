#pragma once
// The continuous check of one pair of bodies over a time interval, on the pair's own clock.
//
// Given the pair's distance at the ends of an interval [a, b] and a bound B(a, b) on how far
// the bodies move relative to each other within it, no distance inside can be below
//     LB = min(d(a), d(b), (d(a) + d(b) - B(a, b)) / 2)
// (d(t) >= d(a) - B(a, t) and d(t) >= d(b) - B(t, b), and B is additive over sub-intervals).
// An interval is split at its midpoint until its LB proves what the report needs;
// docs/vetting.md ("The continuous check and its guarantee") derives the guarantee.

#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "engine/core/pose.hpp"

namespace olp::vet {

struct PairSample {
  double t = 0;
  double d = 0;  ///< signed distance, mm
  Vec3 p_A = Vec3::Zero(), p_B = Vec3::Zero();
};

struct SweepRequest {
  double t0 = 0, t1 = 0;
  /// The distance that matters: closer than it is a finding (the clearance; 0 for pairs whose
  /// proximity is expected, where only penetration matters).
  double threshold = 0;
  /// Accuracy (mm): a dip below threshold - accuracy is never missed, and the smallest sample
  /// of each stretch below the threshold is within `accuracy` of the true minimum there.
  double accuracy = 0.025;
  /// The shortest interval ever split (s): a floor against endless splitting of a pair in
  /// grazing contact; reached only where the bound no longer shrinks.
  double min_step = 1e-6;
  /// The sample at t0 when it is known already (the end of the previous interval).
  std::optional<PairSample> start;
};

struct SweepResult {
  std::vector<PairSample> samples;  ///< sorted by time, t0 and t1 included
  long queries = 0;
};

using DistanceAt = std::function<PairSample(double t)>;
using BoundOver = std::function<double(double t0, double t1)>;

/// Samples the pair densely enough that no stretch below the threshold is missed and each
/// stretch's minimum is accurate.
SweepResult sweepPair(const SweepRequest& req, const DistanceAt& distance, const BoundOver& bound);

/// Adds samples until no interval can hide a distance below `target - slack`: then the
/// smallest sample of all the pairs refined to one common target (the smallest distance of a
/// window) is within `slack` of the true minimum of them all.
void refineToTarget(SweepResult& res, const SweepRequest& req, const DistanceAt& distance,
                    const BoundOver& bound, double target, double slack);

}  // namespace olp::vet
