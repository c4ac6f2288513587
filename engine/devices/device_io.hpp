#pragma once
// The cell's devices as the source of a Movemaster run's input bits and the sink of its output
// bits (engine/movemaster/io.hpp): each run starts a fresh DeviceClock; the bits a device sets
// come from the clock at the moment the command reads them, the others from `fallback` (an
// inputs file) or are open; every output change drives the devices at once.

#include <optional>

#include "engine/cell/cell.hpp"
#include "engine/devices/clock.hpp"
#include "engine/movemaster/io.hpp"
#include "engine/report/report.hpp"

namespace olp {

class DeviceIo final : public movemaster::IoSource {
 public:
  /// `cell` and `fallback` (may be null) outlive this object.
  explicit DeviceIo(const Cell& cell, movemaster::IoSource* fallback = nullptr);

  void start() override;
  movemaster::InputPort inputs(double t, const Program& trace) override;
  void outputs(double t, movemaster::PortBits bits, movemaster::PortBits changed,
               const Program& trace) override;
  /// The parts on the devices at t, less those taken; a copy is object (cell objects) + its
  /// DevicePart::copy.
  std::vector<movemaster::LoosePart> parts(double t) override;
  void take(double t, int object) override;

  /// The devices of the run last started.
  const DeviceClock& clock() const { return *clock_; }
  /// The parts' tally of the run last started, `trace` its program: the parts the devices
  /// carried or made, those the hand took and let go by the trace's end, those dropped.
  DeviceTally tally(const Program& trace) const;
  /// A `dropped` finding for each part of the run last started that went off a belt's end, at
  /// that moment (segment 0: the report's segments give it).
  std::vector<Finding> droppedFindings() const;
  /// The input bits some device of the cell sets.
  movemaster::PortBits deviceBits() const { return device_bits_; }

 private:
  /// The 0-based object a part is in a run (movemaster::LoosePart::object).
  int objectOf(const DevicePart& p) const;

  const Cell& cell_;
  movemaster::IoSource* fallback_;
  movemaster::PortBits device_bits_ = 0;
  std::optional<DeviceClock> clock_;
};

}  // namespace olp
