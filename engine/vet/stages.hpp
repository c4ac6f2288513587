#pragma once
// The vetter's stages (docs/vetting.md, "The vetter's stages"), each a function over one
// read-only context, one file a stage, in the order vet.cpp runs them:
//
//   physics (engine/physics)     settles released parts, moving their rest poses into the Motion
//   placements.cpp               judges each settled part and each disturbed one
//   points.cpp                   the points' joint values and the joint ranges along the spline
//   controller.cpp               the points as the controller reads them (controller.hpp)
//   sweep_path.cpp               the continuous sweep of every pair that can come near
//   events.cpp                   findings, segment summaries and pair minima from the tracks
//   grasps.cpp                   each grasp's fingers, a part held open, a release kept closed
//
// Every stage reads the context and returns what it found; none changes the context, so each
// can be run and tested alone.

#include <map>
#include <string>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/collision/model.hpp"
#include "engine/path/motion.hpp"
#include "engine/physics/physics.hpp"
#include "engine/report/report.hpp"
#include "engine/vet/bounds.hpp"
#include "engine/contact/expected.hpp"
#include "engine/vet/settings.hpp"
#include "engine/vet/sweep.hpp"
#include "engine/vet/trace.hpp"

namespace olp::vet {

/// What every stage reads: the cell and program, the settings, the motion as it runs (after
/// physics), the collision model, the motion bounds, expected contact and the roles of the
/// moving robot's bodies. Built once physics is done; read-only from then on.
class VetContext {
 public:
  /// All referenced objects must outlive the context.
  VetContext(const Cell& cell, const Program& program, const VetSettings& settings,
             const Motion& motion, const collision::CollisionModel& bodies,
             const ExpectedContact& expected);

  const Cell& cell;
  const Program& program;
  const VetSettings& settings;
  const CheckSettings& checks;
  const RobotInstance& robot;  ///< robot 1, which runs the program
  const RobotModel& model;
  const Motion& motion;
  const Path& path;
  const collision::CollisionModel& bodies;
  const ExpectedContact& expected;
  const MotionBounds bounds;
  /// mm: the sweep's accuracy (tolerance x accuracy_fraction), and the depth beyond which a
  /// sampled penetration is a collision (tolerance - accuracy: within the tolerance of it).
  const double accuracy, collision_depth;
  int finger_left = -1, finger_right = -1;  ///< bodies of the moving robot's fingers, or -1

  bool isRobotLink(int body) const;
  /// A link of robot 1 that moves with its joints (not on its base frame).
  bool isMovingLink(int body) const;
  /// The motion bound attachment of a moving link (bounds.hpp); a still body's otherwise.
  const Attachment& linkAttachment(int body) const;
  /// The segment running at t (0 before any).
  int segmentAt(double t) const;
  /// "segment 3 (points 3 -> 4)", or "at the start" for segment 0.
  std::string segmentText(int segment) const;
  /// The body's name, with " (held)" for an object the hand holds at t.
  std::string label(int body, double t) const;
  /// The point number (1-based, as the file has it) of point `index` (0-based).
  int pointNumber(int index) const;

 private:
  std::vector<Attachment> link_attach_;  ///< per body
};

// --- placements.cpp -------------------------------------------------------------------------

struct PlacementStage {
  std::vector<PlacementOutcome> placements;
  std::vector<Finding> findings;  ///< dropped, placement_drift, disturbed
};
/// Judges what physics found (`settled`, from physics::simulate on ctx.motion): each released
/// part against its support and the settle thresholds, each disturbed part.
PlacementStage judgePlacements(const VetContext& ctx, const physics::Outcome& settled);

// --- points.cpp -----------------------------------------------------------------------------

/// `unreachable`: each point whose joint values lie outside their ranges.
std::vector<Finding> checkPoints(const VetContext& ctx);
/// The points whose joint values lie outside their ranges (0-based), sorted.
std::vector<int> unreachablePoints(const VetContext& ctx);
/// `joint_limit`: each stretch of the spline where a joint leaves its range although the
/// piece's ends lie inside it (a via spline's overshoot). Exact: each cubic piece is split at
/// its turning points (stationaryPoints, turning_points.hpp), where its extremes lie, and the stretch's
/// ends are the crossings of the limit.
std::vector<Finding> checkJointRanges(const VetContext& ctx);

// --- sweep_path.cpp -------------------------------------------------------------------------

/// One pair's samples over the whole path, with the threshold each sample was taken under and
/// whether its contact was expected then.
struct Track {
  std::vector<PairSample> samples;
  std::vector<double> thresholds;
  std::vector<bool> expected;
};
using Tracks = std::map<collision::BodyPair, Track>;

struct SweepStage {
  Tracks tracks;
  std::vector<CurveSample> curve;  ///< the clearance curve (trace.hpp)
  long queries = 0;                ///< distance queries
  long pairs_swept = 0;            ///< pairs swept, once per window
};
/// Sweeps the path window by window (between Path::breakpoints(), halved while a body may
/// travel more than 50 mm), runs of windows on settings.jobs threads: every pair that can come
/// within clearance + horizon in a window and is not skipped is swept on its own clock
/// (sweep.hpp). Segments that start or end at an unreachable point are not swept: their joint
/// values are no configuration the robot can take.
SweepStage sweepPath(const VetContext& ctx);

// --- events.cpp -----------------------------------------------------------------------------

/// collision, self_collision, near_miss: one finding per run of samples below their
/// threshold, from its start to its end, at its deepest sample.
std::vector<Finding> eventFindings(const VetContext& ctx, const Tracks& tracks);
/// Per segment: its times, its limit and its smallest clearance of a pair not expected.
std::vector<SegmentSummary> segmentSummaries(const VetContext& ctx, const Tracks& tracks);
/// Per pair swept: its smallest sample.
std::vector<PairMinimum> pairMinima(const VetContext& ctx, const Tracks& tracks);

// --- grasps.cpp -----------------------------------------------------------------------------

struct GraspStage {
  std::vector<GraspOutcome> grasps;
  std::vector<Finding> findings;  ///< missed_grasp, grasp_crush, open_grasp, release_closed
};
GraspStage checkGrasps(const VetContext& ctx);

}  // namespace olp::vet
