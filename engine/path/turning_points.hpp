#pragma once
// Where a cubic piece of the path turns (path.hpp, Cubic): the moments inside the piece at
// which its slope changes sign. Its extremes on [0, 1] lie there or at the ends, which makes
// a joint's range along the spline, and its total variation, exact.

#include <array>

#include "engine/path/path.hpp"

namespace olp {

/// Up to two moments tau in (0, 1), ascending; iterable.
struct TurningPoints {
  std::array<double, 2> tau{};
  int count = 0;
  const double* begin() const { return tau.data(); }
  const double* end() const { return tau.data() + count; }
};

/// The turning points of `c`: the tau in (0, 1) where its slope c1 + 2 c2 tau + 3 c3 tau^2
/// changes sign.
TurningPoints stationaryPoints(const Cubic& c);

}  // namespace olp
