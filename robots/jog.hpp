#pragma once
// The thesis' interactive positioning functions as library calls (its path subsystem's
// sliders): jog in world coordinates, in tool coordinates, with wrist-roll compensation, or
// one joint at a time. A jog that would leave the workspace or the ranges is refused and the
// configuration kept.

#include <string>

#include "robots/robots.hpp"

namespace olp::robots {

enum class JogMode {
  World,           ///< move the tool point along {S}; pitch and roll stay
  Tool,            ///< move the tool point along the tool's own axes; pitch and roll stay
  RollCompensated  ///< as World, and a vertical tool keeps its heading in {S} as the waist turns
};

struct JogResult {
  bool ok = false;
  JointVector q;        ///< the new configuration, or the old one when refused
  std::string refused;  ///< why, when refused
};

/// Moves the tool point by `d` (mm; in {S} or in the tool frame, as `mode` says). Picks the
/// in-range IK solution nearest to q.
JogResult jogCartesian(const RobotModel& m, const JointVector& q, const Pose& X_SB,
                       const Pose& X_WT, const Vec3& d, JogMode mode);

/// Moves one joint by `delta` (deg or mm).
JogResult jogJoint(const RobotModel& m, const JointVector& q, int joint, double delta);

}  // namespace olp::robots
