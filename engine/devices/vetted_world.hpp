#pragma once
// The world a cell's devices make for the vetter (docs/devices.md, "The vetted world"): the
// cell with a feeder's copies as objects of their own, the devices' boxes as fixed objects,
// and the track of every part the devices carried in a run.

#include "engine/cell/cell.hpp"
#include "engine/devices/clock.hpp"
#include "engine/vet/settings.hpp"

namespace olp {

struct VettedWorld {
  /// The cell's objects; then the copies the feeders made, copy k (from 0) as object n + k,
  /// as the run numbers them (DeviceIo::parts); then one fixed object for each belt, stop and
  /// turntable, named as the device.
  Cell cell;
  /// Each part the devices carried or made, with its track from when it appeared to the end
  /// of the run; the device objects.
  vet::DeviceMotion devices;
};

/// mm: where the parts that are not in the cell stand: a feeder's pattern all through, a copy
/// until it is made, a dropped part from its drop on. Each stands upright on its own spot of
/// the floor, in rows of kParkingRow spots kParkingSpacing apart from (kParkingDistance,
/// kParkingDistance), beyond the reach of anything that moves (a cell lies within +-1e4 mm of
/// the robot).
inline constexpr double kParkingDistance = 1e5;
inline constexpr double kParkingSpacing = 1e4;
inline constexpr int kParkingRow = 100;

/// The vetted world of `cell` after a run whose devices are `clock`.
VettedWorld vettedWorld(const Cell& cell, const DeviceClock& clock);

}  // namespace olp
