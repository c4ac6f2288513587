#pragma once
// Forward kinematics of any modified-D-H model (thesis Eqs. 3.1, 3.2, 3.9).

#include <vector>

#include "engine/robot/robot_model.hpp"

namespace olp {

/// Link frame i in frame i-1 for joint value q_i (deg or mm).
Pose linkTransform(const Joint& j, double q);

struct FkFrames {
  std::vector<Pose> X_SL;  ///< link frames {0}..{n} in {S}; X_SL[0] = X_SB
  Pose X_ST;               ///< the tool frame in {S}
};

/// Every link frame and the tool: X_ST = X_SB * X_0n(q) * X_nT (Eq. 3.9).
FkFrames forwardKinematics(const RobotModel& m, const JointVector& q, const Pose& X_SB,
                           const Pose& X_WT);
/// The same into `out`, reusing its storage: no allocation once `out` has held this model's
/// frames (the sweep evaluates the kinematics at every sample).
void forwardKinematics(const RobotModel& m, const JointVector& q, const Pose& X_SB,
                       const Pose& X_WT, FkFrames& out);

/// The tool in the base frame with the model's own tool.
Pose toolPose(const RobotModel& m, const JointVector& q);

/// The pose of a link geometry piece in {S}, the fingers placed for `opening` (mm).
Pose geometryPose(const LinkGeometry& g, const FkFrames& frames, double opening);

}  // namespace olp
