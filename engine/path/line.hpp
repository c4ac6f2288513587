#pragma once
// Straight-line moves as the controller runs them (docs/paths.md): k intermediate positions on the
// line of the tool point (position, pitch and roll interpolated linearly), the joints at each
// by the model's inverse kinematics, joint-space cubic pieces through them. Also the measure
// every segment reports: how far the tool point strays from the straight line between the
// segment's ends.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/path/path.hpp"

namespace olp {

/// The tool point's largest distance from a straight line, and where along it that is.
struct LineDeviation {
  double distance = 0;  ///< mm
  double fraction = 0;  ///< 0..1: the nearest point of the line to the worst tool point
};

/// How far the tool point (tool X_WT) strays from the segment from p_a to p_b (both in {0})
/// along joint-space pieces on the unit interval: sampled, then refined about each piece's
/// worst sample. Stops at the first piece found farther than `enough` mm.
LineDeviation toolDeviation(const RobotModel& m, const Pose& X_WT,
                            const std::vector<std::vector<Cubic>>& pieces, const Vec3& p_a,
                            const Vec3& p_b,
                            double enough = std::numeric_limits<double>::infinity());

/// The joints of a straight-line move from q_a to q_b.
struct LineMove {
  std::vector<JointVector> q;  ///< k + 2 configurations: q_a, the k intermediate positions, q_b
  int steps = 0;               ///< k
  LineDeviation deviation;     ///< of the tool point along the pieces through q
};

/// Why a line cannot be run, and the fraction (0..1) of its length where it first fails.
struct LineRefusal {
  double fraction = 0;
  std::string reason;  ///< e.g. "leaves the workspace"
  std::string detail;  ///< e.g. "the wrist is out of reach of the arm"
};

/// Plans the straight-line move from q_a to q_b with tool X_WT: k = `steps` when it is
/// 1..255, else the smallest k that keeps the tool point within `tolerance` mm of the line.
/// Refused (`refusal` set, the move empty) when the line leaves the workspace or the joint
/// ranges, comes within 1 mm of the waist axis, needs the IK branch to change, or needs more
/// than 255 intermediate positions. The model must carry its CartesianKinematics.
struct LinePlan {
  LineMove move;
  std::optional<LineRefusal> refusal;
};
LinePlan planLine(const RobotModel& m, const Pose& X_WT, const JointVector& q_a,
                  const JointVector& q_b, int steps,
                  double tolerance = ProgramPoint::kLineTolerance);

}  // namespace olp
