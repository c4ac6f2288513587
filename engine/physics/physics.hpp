#pragma once
// Settling after release (docs/vetting.md, Physics): the cell in Bullet's dynamics world under
// gravity. Fixed objects and the floor are static bodies, free objects dynamic (mass and
// friction from OBJECT PHYSICS), robot 1's links kinematic bodies driven along the path, so
// that they push what they meet. Fixed time step, no wall time: a run repeats bit for bit.
// A part let go at rest on static supports, its centre of mass well within them and nothing
// moving near, is set on them by statics with no solver step (World::restOnSupports); so is a
// part the cell puts at rest. Only what can move is simulated: a part at rest is frozen where
// it lies (a static body: it neither creeps nor costs a step) until a falling or pushed part
// comes near it, or the robot or a held part presses into it, drags it or is drawn from under
// it; spans in which nothing is awake are not stepped at all.
// Lengths in mm and poses in {S} at this interface.

#include <functional>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/path/motion.hpp"

namespace olp::physics {

struct PhysicsSettings {
  double step = 1.0 / 480;   ///< s, the fixed time step
  double max_settle = 2.0;   ///< s: a settle ends here even when something still moves
  double rest_speed = 2.0;   ///< mm/s: slower than this (every free object) is at rest ...
  double rest_spin = 2.0;    ///< deg/s: ... turning slower than this ...
  double rest_time = 0.1;    ///< s: ... for this long
  bool robot = true;         ///< robot 1's links take part as kinematic bodies
  /// s: what moves near a part at rest is looked for a tick of this length ahead
  double tick = 1.0 / 30;
  /// mm: how near a moving part's box wakes a part at rest (and how near the robot's or a held
  /// part's box has the part watched, step by step, for the moment it is pressed into)
  double wake_margin = 2.0;
  /// mm: interference within this is contact (CHECKS tolerance; the vetter sets it): a held
  /// part pressed this deep into a part at rest does not move it, and a part released this
  /// deep in its supports is lifted out of them along their normals.
  double tolerance = 0;
  /// Called now and then with the simulated time and the cycle time (s), for progress.
  std::function<void(double t, double cycle)> progress;
};

/// s: a part that moves on its own (a fall, a tip, a push) is recorded this often for the view
/// (Settled::track, Disturbance::track); a sample between two that lie at its own pose within
/// kTrackStill mm (and 1e-6 in each rotation entry) is left out.
constexpr double kTrackPeriod = 1.0 / 60;
constexpr double kTrackStill = 1e-3;

/// One release and where its object came to rest.
struct Settled {
  int hold = 0;             ///< index into Motion::holds()
  int object = 0;           ///< 0-based object index
  double t_release = 0;     ///< s
  double t_rest = 0;        ///< s: when it came to rest (or the settle time ran out)
  bool rested = false;      ///< false: it still moved when max_settle ran out
  Pose X_release = Pose::Identity(), X_rest = Pose::Identity();
  double drift = 0;         ///< mm: how far its origin moved
  double tilt = 0;          ///< deg: the angle between its z axes at release and at rest
  double drop = 0;          ///< mm: how much lower its origin ended (negative: higher)
  /// Where it moved beyond the thresholds (a drop, a tip): its poses from the release to the
  /// rest (every kTrackPeriod of motion, stills thinned), for the view; else empty.
  std::vector<TrackSample> track;
};

/// A free object that is not held and not settling after its own release, moved from where
/// it lay by more than the thresholds: pushed by the robot or by another object.
struct Disturbance {
  int object = 0;
  double t = 0;             ///< s: when it first moved beyond the thresholds
  double drift = 0, tilt = 0;  ///< mm, deg at that moment
  std::vector<int> by;      ///< what touched it then: object indexes, or -1 for the robot
  /// Where it came to rest (simulated on until everything was at rest again), at t_rest; or,
  /// with `rested` false, where it still moved when the settle ran out after the cycle.
  Pose X_rest = Pose::Identity();
  double t_rest = 0;
  bool rested = false;
  /// Its poses from where it lay when it woke to X_rest at t_rest (every kTrackPeriod of
  /// motion, stills thinned), for the view.
  std::vector<TrackSample> track;
};

struct Outcome {
  std::vector<Settled> settled;  ///< in release order
  std::vector<Disturbance> disturbances;
  long steps = 0;  ///< the steps simulated (spans where nothing can move take none)
};

/// Runs the whole cycle (and up to max_settle beyond it) through the Settler (settler.hpp) and
/// gives where each release and each disturbed part came to rest, as data: `motion` is read,
/// not written (applyRestPoses puts the rest poses into a Motion). The settler itself reads
/// the motion with the rest poses found so far, so that later grasps take a part from where
/// it came to rest. A rest pose is moved out of what the part rests on along the contact
/// normals (the solver leaves resting bodies a little inside their support). A part woken at
/// rest that was not disturbed is frozen again at its reference pose (its rest pose, or where
/// the cell put it), where the motion has it. An object moves beyond `settle_mm` /
/// `settle_deg` to count as disturbed; it is simulated on until it rests (up to max_settle
/// past the cycle's end). Throws InputError for geometry it cannot use.
Outcome simulate(const Motion& motion, double settle_mm, double settle_deg,
                 const PhysicsSettings& settings = {});

/// Puts an outcome's rest poses into `motion`: each release's (Motion::setRestPose) and each
/// disturbed part's from when it came to rest (Motion::setMovedPose).
void applyRestPoses(const Outcome& outcome, Motion& motion);
/// Puts an outcome's falls into `motion`, rest poses applied: each track of a release that
/// moved beyond the thresholds and of each disturbed part (Motion::addTrack), so that the
/// motion shows them moving to where they came to rest.
void applyTracks(const Outcome& outcome, Motion& motion);

/// Lets the cell's free objects, placed at `X_SO` (one pose per object), settle without
/// the robot until every one rests or max_settle passes; gives their final poses.
std::vector<Pose> settleObjects(const Cell& cell, const std::vector<Pose>& X_SO,
                                const PhysicsSettings& settings = {});

/// The angle between the z axes of two poses (deg).
double tiltBetween(const Pose& a, const Pose& b);

}  // namespace olp::physics
