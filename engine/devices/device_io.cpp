#include "engine/devices/device_io.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "engine/core/text.hpp"
#include "engine/path/program.hpp"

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
    if (clock_->input(std::max(t, clock_->now()), b)) in.value |= bit;
  }
  return in;
}

void DeviceIo::outputs(double t, PortBits bits, PortBits changed, const Program& trace) {
  for (int b = 0; b < movemaster::kPortBits; ++b)
    if (changed >> b & 1u) clock_->setOutput(std::max(t, clock_->now()), b, bits >> b & 1u);
  if (fallback_) fallback_->outputs(t, bits, changed, trace);
}

std::vector<movemaster::LoosePart> DeviceIo::parts(double t) {
  // A move with C is asked at its arrival with the hand closing; where it closes on a part no
  // narrower than the open hand the arrival comes sooner, and the devices are already there.
  t = std::max(t, clock_->now());
  clock_->advanceTo(t);
  std::vector<movemaster::LoosePart> out;
  for (const DevicePart& p : clock_->parts()) {
    if (p.state == DevicePart::State::Taken) continue;
    movemaster::LoosePart l;
    l.object = objectOf(p);
    l.pattern = p.object - 1;
    l.X_SO = clock_->poseAt(p, t);
    l.present = p.state != DevicePart::State::Dropped;
    out.push_back(l);
  }
  return out;
}

void DeviceIo::take(double t, int object) {
  t = std::max(t, clock_->now());
  for (const DevicePart& p : clock_->parts())
    if (objectOf(p) == object) {
      clock_->take(t, p.name);
      return;
    }
}

DeviceTally DeviceIo::tally(const Program& trace) const {
  DeviceTally d;
  for (const DevicePart& p : clock_->parts()) {
    ++d.parts_in;
    if (p.state == DevicePart::State::Dropped) ++d.dropped;
    if (p.state != DevicePart::State::Taken) continue;
    // Let go: held at some point of the trace, and not at its last.
    const size_t i = static_cast<size_t>(objectOf(p));
    const auto held = [&](const std::vector<bool>& row) { return i < row.size() && row[i]; };
    if (!trace.held.empty() && !held(trace.held.back()) &&
        std::any_of(trace.held.begin(), trace.held.end(), held))
      ++d.placed;
  }
  return d;
}

std::vector<Finding> DeviceIo::droppedFindings() const {
  std::vector<Finding> out;
  for (const DevicePart& p : clock_->parts()) {
    if (p.state != DevicePart::State::Dropped) continue;
    const Device& belt = cell_.devices[static_cast<size_t>(p.belt - 1)];
    Finding f;
    f.kind = FindingKind::Dropped;
    f.bodies = {p.name, belt.name};
    f.t_start = f.t_end = f.t_worst = p.t_out;
    f.points = {clock_->poseAt(p, p.t_out).translation()};
    f.message = fmt::format("{} rides off the end of {} at {} s, not taken", p.name, belt.name,
                            formatFixed(p.t_out, 3));
    out.push_back(std::move(f));
  }
  return out;
}

int DeviceIo::objectOf(const DevicePart& p) const {
  return p.copy >= 0 ? static_cast<int>(cell_.objects.size()) + p.copy : p.object - 1;
}

}  // namespace olp
