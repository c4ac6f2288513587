#pragma once
// What a vet run is asked to check and how finely (docs/vetting.md).

#include <functional>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/path/motion.hpp"
#include "engine/physics/physics.hpp"

namespace olp::vet {

/// A part a cell's devices move (docs/devices.md, "The vetted world"): object `object` follows
/// `track` (time order, at least two samples) from the track's first sample on; before it, the
/// object lies where the cell puts it.
struct CarriedPart {
  int object = 0;  ///< 0-based
  std::vector<TrackSample> track;
};

/// What a cell's devices add to the vetted world: the parts they carry, and the objects that
/// stand for the devices themselves (a belt's box, a stop, a turntable). While a carried part
/// is on its track and nobody holds it, the devices' clock keeps it on its belt's top and
/// against a stop: its pairs with the devices are not checked; with another such part it may
/// touch (they queue): only a penetration beyond the tolerance is a finding.
struct DeviceMotion {
  std::vector<CarriedPart> carried;
  std::vector<int> device_objects;  ///< 0-based
};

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

  /// The devices' part of the world (empty for a cell without devices).
  DeviceMotion devices;

  /// Settling after release (checks.physics turns it on or off).
  physics::PhysicsSettings physics;

  /// Called as the work goes on: the stage ("physics", "sweep"), the path time it has
  /// reached and the cycle time (s). Empty: no progress.
  std::function<void(const char* stage, double t, double cycle)> progress;

  /// Throws InputError for a setting out of its range.
  void validate() const;
};

}  // namespace olp::vet
