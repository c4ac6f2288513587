#pragma once
// The reference the continuous check is measured against: sampling the path at one uniform
// step per segment, the step at which sampling gives the same guarantee (no body moves more
// than twice the sweep accuracy between two samples). Only the benchmark uses it.

#include <array>
#include <string>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/path/program.hpp"
#include "engine/vet/vet.hpp"

namespace olp::vet {

struct DenseResult {
  long samples = 0;           ///< moments sampled
  long distance_queries = 0;  ///< pair distances computed
  double min_distance = 0;    ///< the smallest distance of any pair with a moving body (mm)
};

/// Samples the program's path densely enough for the guarantee and measures every pair the
/// broadphase proposes within clearance + horizon, skipping pairs of two resting bodies.
DenseResult denseCheck(const Cell& cell, const Program& program, const VetSettings& settings);

}  // namespace olp::vet
