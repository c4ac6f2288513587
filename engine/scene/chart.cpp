#include "engine/scene/chart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace olp::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// s: the time axis is never shorter (a program that does not move).
constexpr double kShortestAxis = 1e-9;
/// A tick this close past the end of its axis (in the axis' units) is still drawn.
constexpr double kTickSlack = 1e-9;
/// About this many ticks along each axis.
constexpr int kTimeTicks = 12, kValueTicks = 5;

}  // namespace

double tickStep(double span, int count) {
  if (!(span > 0)) return 1;
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

ChartAxes clearanceAxes(double cycle_time, const Report* report,
                        const std::vector<vet::CurveSample>& curve) {
  ChartAxes a;
  a.t_end = std::max(cycle_time, kShortestAxis);
  const double tstep = tickStep(a.t_end, kTimeTicks);
  for (double t = 0; t <= a.t_end + kTickSlack; t += tstep) a.time_ticks.push_back(t);
  if (!report) return a;

  double dmin = kInf, dmax = -kInf;
  for (const vet::CurveSample& c : curve)
    dmin = std::min(dmin, c.distance), dmax = std::max(dmax, c.distance);
  for (const auto& f : report->findings)
    if (f.distance) dmin = std::min(dmin, *f.distance);
  const bool any = std::isfinite(dmax);
  a.measured = any;
  // Detail near the threshold matters more than how far apart things are elsewhere: the top
  // of the chart stops at a few times the clearance, farther distances run along it.
  const double c = report->clearance;
  a.yhi = std::max({8 * c, 50.0});
  if (any) a.yhi = std::min(a.yhi, std::max(dmax * 1.05, 2 * c + 1));
  a.ylo = std::min(0.0, any ? dmin : 0.0);
  if (a.ylo < 0) a.ylo -= 0.08 * (a.yhi - a.ylo);
  const double ystep = tickStep(a.yhi - a.ylo, kValueTicks);
  for (double v = std::ceil(a.ylo / ystep) * ystep; v <= a.yhi + kTickSlack; v += ystep)
    a.value_ticks.push_back(v);
  return a;
}

}  // namespace olp::scene
