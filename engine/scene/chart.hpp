#pragma once
// The clearance chart's axes (docs/report.md, "The clearance chart"), computed once: the
// report's SVG chart draws them, and the 3D view's scrubber draws the scene document's copy
// (its `chart`), so the two never disagree on ranges or ticks.

#include <vector>

#include "engine/report/report.hpp"
#include "engine/vet/trace.hpp"

namespace olp::scene {

struct ChartAxes {
  double t_end = 0;                ///< s: the time axis runs 0..t_end (never shorter than 1e-9)
  std::vector<double> time_ticks;  ///< s: the labelled times (labels rounded to 1e-6)
  /// mm: the distance axis, ylo at the bottom, yhi at the top (distances beyond it run along
  /// the top), and its labelled values, rounded to 1e-6. Only for a vet report.
  double ylo = 0, yhi = 0;
  std::vector<double> value_ticks;
  /// Whether the curve has a largest distance: false for no samples (no pair came within
  /// reach) or one at infinity.
  bool measured = false;
};

/// The axes of a chart over 0..cycle_time. With a report: the distance axis from 0 (or the
/// deepest penetration, with a margin) up to a few times the clearance, lowered to just above
/// the curve's largest distance. Without one (`report` null): the time axis only.
ChartAxes clearanceAxes(double cycle_time, const Report* report,
                        const std::vector<vet::CurveSample>& curve);

/// A tick step of 1, 2 or 5 times a power of ten giving about `count` ticks over `span`.
double tickStep(double span, int count);

}  // namespace olp::scene
