#include "engine/devices/device_io.hpp"

namespace olp {

using movemaster::InputPort;
using movemaster::PortBits;

DeviceIo::DeviceIo(const Cell& cell, movemaster::IoSource* fallback)
    : cell_(cell), fallback_(fallback) {
  for (const Device& d : cell.devices)
    if (d.in_bit) device_bits_ |= PortBits{1} << *d.in_bit;
  clock_.emplace(cell_);
}

void DeviceIo::start() {
  clock_.emplace(cell_);
  if (fallback_) fallback_->start();
}

InputPort DeviceIo::inputs(double t, const Program& trace) {
  InputPort in;
  if (fallback_) {
    in = fallback_->inputs(t, trace);
    in.known &= ~device_bits_;
    in.value &= in.known;
  }
  for (int b = 0; b < movemaster::kPortBits; ++b) {
    const PortBits bit = PortBits{1} << b;
    if (!(device_bits_ & bit)) continue;
    in.known |= bit;
    if (clock_->input(t, b)) in.value |= bit;
  }
  return in;
}

void DeviceIo::outputs(double t, PortBits bits, PortBits changed, const Program& trace) {
  for (int b = 0; b < movemaster::kPortBits; ++b)
    if (changed >> b & 1u) clock_->setOutput(t, b, bits >> b & 1u);
  if (fallback_) fallback_->outputs(t, bits, changed, trace);
}

}  // namespace olp
