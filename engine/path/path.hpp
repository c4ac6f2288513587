#pragma once
// Joint-space cubic-spline paths and their timing (docs/paths.md; thesis Eqs. 3.20 - 3.33).
//
// A segment k runs from S/E point k to S/E point k+1 through its m via points as m + 1 cubic
// pieces of equal duration h. Each piece is stored on the unit interval (tau in [0, 1]) so that
// velocities scale as 1/h and accelerations as 1/h^2, which gives h in closed form. A
// straight-line move (an L point, line.hpp) is a segment whose pieces run through the line's
// k intermediate positions as through via points.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/core/names.hpp"
#include "engine/path/program.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp {

/// theta(tau) = c0 + c1 tau + c2 tau^2 + c3 tau^3 on tau in [0, 1] (Eqs. 3.27 - 3.30, h = 1).
struct Cubic {
  double c0 = 0, c1 = 0, c2 = 0, c3 = 0;
  double value(double tau) const { return c0 + tau * (c1 + tau * (c2 + tau * c3)); }
  double slope(double tau) const { return c1 + tau * (2 * c2 + tau * 3 * c3); }
  double curvature(double tau) const { return 2 * c2 + 6 * c3 * tau; }
  /// Total variation of the value over [a, b] within [0, 1].
  double variation(double a, double b) const;
  /// Largest |slope| and |curvature| on [0, 1].
  double maxSlope() const;
  double maxCurvature() const;
};

struct PathPiece {
  int to_point = 0;  ///< index (0-based) of the point this piece ends at or, within a line,
                     ///< runs toward (its speed and acceleration time the piece)
  int line_step = 0;  ///< within a line: i = 1..k when the piece ends at the i-th intermediate
                      ///< position; 0 when it ends at `to_point`
  std::vector<Cubic> joints;  ///< one per joint
};

/// The pieces on the unit interval through configurations q[0..n] (n pieces): at rest at
/// both ends, and at q[i] inside the velocity (q[i+1] - q[i-1]) / 2 per piece, the average of
/// the two adjacent pieces' mean velocities (the via rule).
std::vector<std::vector<Cubic>> viaSpline(const std::vector<JointVector>& q);

/// What sets a segment's duration: a joint's speed or acceleration limit, the gripper's time,
/// or nothing (nothing moves).
enum class SegmentLimit { None, Speed, Acceleration, Gripper };

/// Each limit's name, as `olp path` writes it ("" for None).
inline constexpr NameTable<SegmentLimit, 4> kSegmentLimits = {{
    {SegmentLimit::None, ""},
    {SegmentLimit::Speed, "speed"},
    {SegmentLimit::Acceleration, "acceleration"},
    {SegmentLimit::Gripper, "gripper"},
}};
static_assert(distinctNames(kSegmentLimits));

/// "speed", "acceleration", "gripper" or "".
constexpr std::string_view name(SegmentLimit limit) {
  return nameIn(kSegmentLimits, limit);
}

struct PathSegment {
  int index = 0;       ///< k: from S/E point k to S/E point k + 1 (the k-th S/E point)
  int from_point = 0;  ///< point numbers (1-based) of its S/E ends
  int to_point = 0;
  std::vector<int> via_points;  ///< point numbers of its via points
  double t_start = 0;
  double duration = 0;     ///< s: the longer of the motion and the gripper
  double motion_time = 0;  ///< s: (m + 1) h, 0 when no joint moves
  double piece_time = 0;   ///< h
  double grip_time = 0;    ///< s: the gripper time when the opening changes, else 0
  double grip_from = 0, grip_to = 0;
  int limiting_joint = -1;  ///< the joint that sets h (-1: none moves)
  SegmentLimit limited_by = SegmentLimit::None;  ///< what sets h, or the gripper's time
  bool line = false;        ///< a straight-line move (its end point is an L point)
  int line_steps = 0;       ///< a line's k: its intermediate positions (k + 1 pieces)
  /// mm: the tool point's largest distance from the straight line between the tool points at
  /// the segment's ends (for a line, the deviation k was chosen by).
  double tool_deviation = 0;
  std::vector<PathPiece> pieces;

  double t_end() const { return t_start + duration; }
};

/// The segment of `p` from its S/E point `start` through its via points to the next S/E point
/// `end` (0-based indices), timed with tool X_WT: its pieces, h, what limits it, the gripper's
/// time and the end point's dwell, from t = 0, without its index and its tool deviation.
/// Path::build times every segment with it, so a clock that needs only durations (the
/// Movemaster controller's) and the path cannot disagree. Throws InputError as Path::build
/// does for a via point that changes the opening and a straight line that cannot be run.
PathSegment timeSegment(const RobotModel& m, const Pose& X_WT, const Program& p, size_t start,
                        size_t end);

/// The timed path of one robot through a program.
class Path {
 public:
  /// Builds and times the path of robot `r` (its model and its tool). Throws InputError
  /// (naming the program file and line) for values the robot cannot take: a non-zero value
  /// for a joint it lacks, a via point that changes the gripper opening, a straight line that
  /// cannot be run (line.hpp; the message names the point and the fraction of the line).
  static Path build(const RobotInstance& r, const Program& p);
  /// The same for a model with tool X_WT (default: the model's own).
  static Path build(const RobotModel& m, const Program& p, const Pose& X_WT);
  static Path build(const RobotModel& m, const Program& p) { return build(m, p, m.X_WT); }

  int dof() const { return dof_; }
  double cycleTime() const { return cycle_time_; }
  const std::vector<PathSegment>& segments() const { return segments_; }
  int pointCount() const { return static_cast<int>(arrival_.size()); }

  /// Joint values (deg or mm), velocities (per s), accelerations (per s^2) at time t, clamped
  /// to [0, cycle time].
  JointVector q(double t) const;
  JointVector qd(double t) const;
  JointVector qdd(double t) const;
  /// Gripper opening (mm) at time t.
  double grip(double t) const;

  /// Total variation of joint j over [t0, t1] (deg or mm): the sum of |change| between the
  /// moments its velocity changes sign. Bounds how far the joint turns within the interval.
  double totalVariation(int joint, double t0, double t1) const;
  /// Total variation of the gripper opening over [t0, t1] (mm).
  double gripVariation(double t0, double t1) const;
  /// The moments where a piece of the path begins or ends (every point's arrival, every
  /// segment's start, the ends of its pieces, the end of its motion), sorted, from 0 to the
  /// cycle time.
  std::vector<double> breakpoints() const;

  /// When the robot arrives at point `index` (0-based).
  double arrivalTime(int index) const { return arrival_[static_cast<size_t>(index)]; }
  /// The last point (0-based) the robot has arrived at by time t.
  int pointAt(double t) const;
  /// The segment running at time t (the last one at the cycle time); nullptr if there is none.
  const PathSegment* segmentAt(double t) const;
  /// Joint values of point `index` (0-based).
  const JointVector& pointJoints(int index) const { return point_q_[static_cast<size_t>(index)]; }

 private:
  enum class Derivative { Value, First, Second };
  std::vector<PathSegment>::const_iterator firstRunningAt(double t) const;
  JointVector eval(double t, Derivative d) const;

  int dof_ = 0;
  double cycle_time_ = 0;
  std::vector<PathSegment> segments_;
  std::vector<double> arrival_;
  std::vector<JointVector> point_q_;
  std::vector<double> point_grip_;
};

/// What limits segment `s` of a path of model `m`, for people: its limiting joint's name,
/// "gripper", or "" (nothing moves).
std::string limitName(const PathSegment& s, const RobotModel& m);

/// The program with each straight-line point's k as the path chose it: the one rule for the k a
/// saved program keeps and the device code tells the controller (robots/rvm1/dialects.cpp),
/// so that both carry the k that was vetted.
Program withLineSteps(Program p, const Path& path);

}  // namespace olp
