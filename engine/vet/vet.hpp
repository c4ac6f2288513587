#pragma once
// Vetting a program before download (vetting.md): the continuous collision and clearance
// check along the whole path, joint ranges along the spline, reachability of the points,
// grasps, and the report.

#include <functional>
#include <string>

#include "engine/cell/cell.hpp"
#include "engine/collision/world.hpp"
#include "engine/path/program.hpp"
#include "engine/physics/physics.hpp"
#include "engine/report/report.hpp"

namespace olp::vet {

struct VetSettings {
  CheckSettings checks;  ///< the cell's CHECKS, with any command-line overrides applied
  /// Pairs farther apart than clearance + horizon are not measured; a segment whose pairs are
  /// all that far reports no min_clearance (mm).
  double horizon = 20.0;
  /// Fraction of `tolerance` used as the sweep's accuracy (see sweep.hpp).
  double accuracy_fraction = 0.25;
  /// The broadphase that proposes pairs (Bullet's; FCL's to compare).
  collision::BroadphaseKind broadphase = collision::BroadphaseKind::Bullet;

  /// Settling after release (checks.physics turns it on or off).
  physics::PhysicsSettings physics;

  /// Called as the work goes on: the stage ("physics", "sweep"), the path time it has
  /// reached and the cycle time (s). Empty: no progress.
  std::function<void(const char* stage, double t, double cycle)> progress;

  /// Throws InputError for a setting out of its range.
  void validate() const;
};

/// Vets `program` in `cell` (robot 1 runs it). `cell_name` and `program_name` are what the
/// report calls the files.
Report vetProgram(const Cell& cell, const Program& program, const VetSettings& settings,
                  const std::string& cell_name, const std::string& program_name);

/// Whether `name` matches `pattern`, where `*` stands for any run of characters.
bool wildcardMatch(const std::string& pattern, const std::string& name);

}  // namespace olp::vet
