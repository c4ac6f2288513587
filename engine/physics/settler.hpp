#pragma once
// The settler (docs/vetting.md, Physics): the cycle in Bullet's dynamics world, one fixed time
// step after another, each step a short list of named stages over the run's data, as MuJoCo's
// mj_step is a list of stages over (mjModel, mjData):
//
//   wake    at each tick, what moves in it; a frozen part an awake part comes near wakes
//   events  the grasps and releases due: a grasped part is carried; a released part is set on
//           its supports by statics where statics decide, else it wakes to settle
//   press   a frozen part the robot or a held part would move in this step wakes
//   step    the robot and what it holds where they are at the step's end; one solver step
//           (none while nothing is awake: the stages after it are not run)
//   watch   an awake part moved from where it lay beyond the thresholds is disturbed
//   record  each awake part's pose, every kTrackPeriod, for the view of its fall
//   finish  each release that came to rest (or ran out of time) is measured; when everything
//           is at rest, each awake part freezes where it lies (a static body: it neither
//           creeps nor costs a step)
//
// `kStages` is that list; `advance` is one loop over it (`stage` runs one stage of the step
// due), and each stage is public with its own times so that a test can run it alone. The
// settler reads a copy of the motion, to which it applies each rest pose as it finds it (a
// later grasp takes a part from where it came to rest); the caller's Motion is never written.

#include <array>
#include <memory>

#include "engine/path/motion.hpp"
#include "engine/physics/physics.hpp"

namespace olp::physics {

/// What a cell object is to the settler.
enum class PartMode {
  Fixed,   ///< a fixed object: a static body throughout
  Frozen,  ///< a free part at rest: a static body where it lies, until something wakes it
  Awake,   ///< a free part simulated under gravity
  Held,    ///< carried by the hand: a kinematic body
};

/// The stages of a step, in the order of the list above.
enum class Stage { Wake, Events, Press, Step, Watch, Record, Finish };
inline constexpr std::array<Stage, 7> kStages = {Stage::Wake,  Stage::Events, Stage::Press,
                                                 Stage::Step,  Stage::Watch,  Stage::Record,
                                                 Stage::Finish};

class Settler {
 public:
  /// Builds the world with every part where the cell puts it: a part the cell puts at rest on
  /// static supports (statics decide, as at a release) is frozen at once; the others wake.
  Settler(const Motion& motion, double settle_mm, double settle_deg,
          const PhysicsSettings& settings = {});
  ~Settler();
  Settler(const Settler&) = delete;
  Settler& operator=(const Settler&) = delete;

  /// Whether another step is due: the cycle is not over, a release still settles, or a
  /// disturbed part still moves (up to max_settle past the cycle's end).
  bool running() const;
  /// The next step: each stage of kStages in turn (up to one that says the rest is not due).
  void advance();
  /// Stage `which` of the step due, with that step's times; false where the stages after it
  /// are not due (Step, with nothing awake). `advance` is these in kStages' order, then the
  /// next step due.
  bool stage(Stage which);
  /// The run so far; disturbed parts that still move are given where they are now.
  Outcome outcome() const;

  // The stages of step k, from t0 = k dt to t1 = (k + 1) dt (both clamped to the cycle), each
  // with the times `stage` gives it.
  /// wake, at the start of a tick [t0, t1]: gathers what moves in it (robot 1's links and the
  /// held parts, the awake parts that still move), wakes the frozen parts an awake mover comes
  /// near, and watches the others for the robot's and held parts' bodies near them.
  void wakeNear(double t0, double t1);
  /// events: the grasps and releases due by t.
  void events(double t);
  /// wake: each watched frozen part that its kinematic body would move from t0 to t1.
  void wakePressed(double t0, double t1);
  /// step: the kinematic bodies to where they are at t1 (and, after a span not stepped, first
  /// at t0), one solver step. False, and nothing done, while nothing is awake.
  bool step(double t0, double t1);
  /// watch: each awake part, neither settling nor disturbed yet, moved from its reference
  /// pose beyond the thresholds at time t, is disturbed (with what touched it).
  void watch(double t);
  /// record, at time t after a step: each awake part's pose, where kTrackPeriod has passed
  /// since its last sample.
  void record(double t);
  /// finish and freeze, at time t after a step: the releases that rested (or whose settle ran
  /// out) are measured; when everything is at rest every awake part freezes.
  void finishAndFreeze(double t);

  /// The part's mode, where the world has it, how many steps were simulated.
  PartMode mode(int object) const;
  Pose pose(int object) const;
  long steps() const;
  /// The motion as the settler reads it (the rest poses found so far applied).
  const Motion& motion() const;

 private:
  struct Run;
  std::unique_ptr<Run> run_;
};

}  // namespace olp::physics
