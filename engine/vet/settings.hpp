#pragma once
// What a vet run is asked to check and how finely (docs/vetting.md).

#include <functional>

#include "engine/cell/cell.hpp"
#include "engine/physics/physics.hpp"

namespace olp::vet {

struct VetSettings {
  CheckSettings checks;  ///< the cell's CHECKS, with any command-line overrides applied
  /// Pairs farther apart than clearance + horizon are not measured; a segment whose pairs are
  /// all that far reports no min_clearance (mm).
  double horizon = 20.0;
  /// Fraction of `tolerance` used as the sweep's accuracy (see sweep.hpp).
  double accuracy_fraction = 0.25;

  /// Threads that sweep runs of the path's windows at once (1: the calling thread alone).
  /// The report does not depend on it.
  int jobs = 1;

  /// Settling after release (checks.physics turns it on or off).
  physics::PhysicsSettings physics;

  /// Called as the work goes on: the stage ("physics", "sweep"), the path time it has
  /// reached and the cycle time (s). Empty: no progress.
  std::function<void(const char* stage, double t, double cycle)> progress;

  /// Throws InputError for a setting out of its range.
  void validate() const;
};

}  // namespace olp::vet
