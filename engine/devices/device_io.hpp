#pragma once
// The cell's devices as the source of a Movemaster run's input bits and the sink of its output
// bits (engine/movemaster/io.hpp): each run starts a fresh DeviceClock; the bits a device sets
// come from the clock at the moment the command reads them, the others from `fallback` (an
// inputs file) or are open; every output change drives the devices at once.

#include <optional>

#include "engine/cell/cell.hpp"
#include "engine/devices/clock.hpp"
#include "engine/movemaster/io.hpp"

namespace olp {

class DeviceIo final : public movemaster::IoSource {
 public:
  /// `cell` and `fallback` (may be null) outlive this object.
  explicit DeviceIo(const Cell& cell, movemaster::IoSource* fallback = nullptr);

  void start() override;
  movemaster::InputPort inputs(double t, const Program& trace) override;
  void outputs(double t, movemaster::PortBits bits, movemaster::PortBits changed,
               const Program& trace) override;

  /// The devices of the run last started.
  const DeviceClock& clock() const { return *clock_; }
  /// The input bits some device of the cell sets.
  movemaster::PortBits deviceBits() const { return device_bits_; }

 private:
  const Cell& cell_;
  movemaster::IoSource* fallback_;
  movemaster::PortBits device_bits_ = 0;
  std::optional<DeviceClock> clock_;
};

}  // namespace olp
