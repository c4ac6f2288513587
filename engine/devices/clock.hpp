#pragma once
// The devices of a cell on the program's clock (docs/devices.md, "On the program's clock"):
// output bits drive the belts, feeders and turntables at once; input bits read the sensors at
// the moment they are asked. Parts at rest on a running belt ride with it kinematically (no
// solver steps); a part whose centre passes the belt's end is dropped there.

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/cell/cell.hpp"

namespace olp {

/// A part the devices move or make: a feeder's copy (`OBJECT#k`) or a free object of the
/// cell that starts at rest on a belt.
struct DevicePart {
  enum class State {
    Riding,   ///< on a belt: moves while it runs, held back by a stop or the part ahead
    Still,    ///< put where no belt carries it
    Dropped,  ///< its centre passed the end of its belt
    Taken,    ///< the robot took it (DeviceClock::take)
  };
  std::string name;                ///< "box_1#3", or the object's own name
  int object = 0;                  ///< the object (1-based) whose shape and physics it has
  int copy = -1;                   ///< the k-th copy (from 0) the feeders made; -1: the object
  int belt = 0;                    ///< the conveyor (device number) it rides; 0: none
  double t_in = 0;                 ///< s: when it appeared
  Pose X_S_in = Pose::Identity();  ///< its pose then
  State state = State::Still;
  double t_out = std::numeric_limits<double>::infinity();  ///< s: when it was dropped or taken
  /// (t, s): mm travelled along the belt's x by time t, a knot wherever the motion changes;
  /// s is linear between knots and constant after the last.
  std::vector<std::pair<double, double>> travel;

  /// mm travelled along the belt by time t (t >= t_in).
  double travelAt(double t) const;
};

/// The moment an input bit turned on and the moment it turned off (infinity: still on).
struct BitSpan {
  double on = 0, off = 0;
};

class DeviceClock {
 public:
  /// The cell's devices at t = 0: its outputs all off, a timed feeder's first copy made.
  explicit DeviceClock(const Cell& cell);

  double now() const { return t_; }
  /// Runs the devices on to time t (t >= now(); an earlier t is a broken invariant).
  void advanceTo(double t);
  /// Sets output bit `bit` at time t: runs to t, then drives the bit's devices at once.
  void setOutput(double t, int bit, bool on);
  bool output(int bit) const;
  /// Input bit `bit` at time t, as its device sets it then (0 for a bit no device sets).
  bool input(double t, int bit);
  /// The robot takes part `name` at time t: from then on no belt carries it. False when no
  /// part of that name is on a belt or still.
  bool take(double t, const std::string& name);

  const std::vector<DevicePart>& parts() const { return parts_; }
  /// The bounds of free object `object` (1-based) in its own frame (empty for a fixed one).
  const Eigen::AlignedBox3d& objectBounds(int object) const {
    return bounds_[static_cast<size_t>(object - 1)];
  }
  /// The pose of a part at time t (t_in <= t; after it was taken or dropped, where it was
  /// then).
  Pose poseAt(const DevicePart& part, double t) const;
  /// deg: how far turntable `device` (its number) has turned by time t <= now().
  double turntableAngle(int device, double t) const;
  /// The spans in [0, now()] in which input bit `bit` was on.
  std::vector<BitSpan> inputSpans(int bit) const;
  /// The changes of output bit `bit` (time, new value), in time order.
  std::vector<std::pair<double, bool>> outputChanges(int bit) const;

 private:
  struct FeederState {
    int device = 0;
    int made = 0;
    int belt = 0;      ///< the conveyor its copies land on; 0: none
    double clock = 0;  ///< s of feeding time run since the last copy
  };
  struct TurntableState {
    int device = 0;
    std::vector<double> starts;  ///< when each turn began
  };

  const Device& device(int n) const { return cell_.devices[static_cast<size_t>(n - 1)]; }
  bool running(int belt) const;
  /// Every feeder whose trigger has come makes a copy, within its count: a timed one whose
  /// clock has run its period (its first copy at t = 0), one on `rising_bit` at its edge.
  void feed(std::optional<int> rising_bit);
  void step(double t);
  double nextEvent() const;
  /// The part's bounds in belt `belt`'s frame after travelling s along it.
  Eigen::AlignedBox3d extentOn(const DevicePart& p, int belt, double s) const;
  /// The stretch of the part's travel in which the sensor sees it (empty: lo > hi).
  std::pair<double, double> seenAt(const Device& sensor, const DevicePart& p) const;
  /// The conveyor whose top the part rests on at its start pose; 0: none.
  int beltUnder(const DevicePart& p) const;

  const Cell& cell_;
  double t_ = 0;
  unsigned outputs_ = 0;
  std::vector<std::pair<double, std::pair<int, bool>>> output_log_;
  std::vector<Eigen::AlignedBox3d> bounds_;  ///< each object's bounds in its own frame
  std::vector<DevicePart> parts_;
  std::vector<FeederState> feeders_;
  std::map<std::string, int> copies_;  ///< copies made of each object so far
  int copies_made_ = 0;                ///< copies made of all objects so far
  std::vector<TurntableState> turntables_;
};

}  // namespace olp
