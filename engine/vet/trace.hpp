#pragma once
// What a vet run computed besides its verdict, for the pictures drawn of it (the HTML
// report, the 3D view, the studio): the motion as it really ran, with the rest poses physics
// found, and the smallest clearance over time exactly as the check counted it. Pictures are
// drawn from this; nothing re-simulates or measures again.

#include <array>
#include <string>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/path/motion.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"
#include "engine/vet/settings.hpp"

namespace olp::vet {

/// One moment of the clearance curve: the smallest distance (mm, negative: penetration) among
/// the pairs the check counts at time t, and the pair that has it.
struct CurveSample {
  double t = 0;
  double distance = 0;
  std::array<std::string, 2> bodies;
};

struct Trace {
  /// The program's Motion after physics: rest poses set, so that motion.stateAt(t) is where
  /// things really are at t. It refers to the Cell and Program that were vetted, which must
  /// outlive it.
  Motion motion;
  /// The smallest clearance over time that the check counts (expected contact left out
  /// exactly as the check does), sorted by t. Empty where no pair came within clearance +
  /// horizon; a gap in time between two samples more than a window apart means no pair was
  /// within reach between them.
  std::vector<CurveSample> curve;
};

struct VetResult {
  Report report;
  Trace trace;
};

/// Vets `program` in `cell` (robot 1 runs it) and keeps what the pictures need. `cell_name`
/// and `program_name` are what the report calls the files. Throws InputError for settings out
/// of range, a cell without a robot and geometry that cannot be used.
VetResult vetProgramTraced(const Cell& cell, const Program& program, const VetSettings& settings,
                           const std::string& cell_name, const std::string& program_name);

}  // namespace olp::vet
