#pragma once
// The controller's input and output ports in a run (docs/movemaster.md, "Inputs and outputs"):
// where the input bits come from and where the output bits go. A run asks an IoSource for the
// input port when a command reads it (ID IN TB EA) and tells it each time a command sets the
// output port (OB OD OT), on the program clock: seconds of robot time since the run began,
// the moves before the command done. The cell's devices (docs: devices) and `--inputs FILE`
// are sources; with none, every input bit is open and reads 0.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/movemaster/commands.hpp"

namespace olp {
struct Program;
}

namespace olp::movemaster {

/// A port's bits: bit b is (1 << b), b in 0..kPortBits-1.
using PortBits = std::uint32_t;
inline constexpr PortBits kAllBits = (PortBits{1} << kPortBits) - 1;

/// The input port at a moment: the bits a source gives (`known`) and their values (`value`,
/// 0 outside `known`). A bit the source does not give is open: it reads 0, or each of its
/// outcomes in a run of `--branches all`.
struct InputPort {
  PortBits value = 0;
  PortBits known = 0;
};

/// A part a source's devices carry or make (docs/devices.md), where it is at a moment.
struct LoosePart {
  /// 0-based: the cell's object that rides, or (cell objects) + k for the k-th copy (from 0)
  /// the cell's feeders made, in the order they made them.
  int object = 0;
  int pattern = 0;  ///< 0-based: the cell's object whose shape and physics it has
  Pose X_SO = Pose::Identity();
  bool present = true;  ///< false: the devices lost it (it dropped off a belt's end)
};

/// Where a run's input bits come from and where its output bits go. One object serves one run
/// at a time, called from the run's thread, with t never decreasing between start() calls.
class IoSource {
 public:
  virtual ~IoSource() = default;
  /// A run begins: the clock is at 0 and every output bit is 0. Called before each run (a
  /// program run more than once, each outcome of `--branches all`, starts afresh).
  virtual void start() {}
  /// The input port at time t (s), read as the command that reads it runs. `trace` is the
  /// run's motion so far: its last point is where the arm stands.
  virtual InputPort inputs(double t, const Program& trace) = 0;
  /// The output port at time t (s) after a command set it: all its bits, `changed` those
  /// that changed.
  virtual void outputs(double t, PortBits bits, PortBits changed, const Program& trace) {
    (void)t, (void)bits, (void)changed, (void)trace;
  }
  /// The parts the source's devices carry or made by time t, less those the run took: where
  /// the hand may close on them. None for a source without devices.
  virtual std::vector<LoosePart> parts(double t) {
    (void)t;
    return {};
  }
  /// The hand closed on part `object` (a LoosePart's) at time t: no device moves it from then
  /// on.
  virtual void take(double t, int object) { (void)t, (void)object; }
};

/// Input bits over time, as `--inputs FILE` gives them (docs/movemaster.md, "The inputs
/// file"): from each change's time on, its bits hold their values; a bit the file names is
/// known at every time (0 before its first change), the others are open. Outputs are ignored.
class InputSchedule final : public IoSource {
 public:
  struct Change {
    double t = 0;        ///< s from the run's start
    PortBits value = 0;  ///< the bits' values from t on, within `mask`
    PortBits mask = 0;   ///< the bits this change sets
    int line = 0;        ///< its line in the file
  };

  InputSchedule() = default;
  explicit InputSchedule(std::vector<Change> changes);

  InputPort inputs(double t, const Program& trace) override;
  /// The port at time t, with no run around it.
  InputPort at(double t) const;
  const std::vector<Change>& changes() const { return changes_; }

 private:
  std::vector<Change> changes_;  // by time, ascending
  PortBits known_ = 0;           // every bit any change names
};

/// Reads an inputs file's text; `display_name` names it in messages. Throws InputError
/// `FILE:LINE: what was expected` for a time that is not a number within 0..1e6 s or that
/// comes before the line above it, a bit outside 0..kPortBits-1, a value other than 0 or 1, a
/// bit given twice on one line, a line without bits, a NUL byte or an over-long line.
InputSchedule parseInputs(std::string_view text, const std::string& display_name);
InputSchedule loadInputs(const std::string& path);

}  // namespace olp::movemaster
