#include "engine/robot/kinematics.hpp"

#include <cassert>

namespace olp {

Pose linkTransform(const Joint& j, double q) {
  if (j.type == JointType::Revolute) return modifiedDh(j.alpha, j.a, q + j.theta_offset, j.d);
  return modifiedDh(j.alpha, j.a, j.theta_offset, j.d + q);
}

FkFrames forwardKinematics(const RobotModel& m, const JointVector& q, const Pose& X_SB,
                           const Pose& X_WT) {
  assert(q.size() == m.dof());
  FkFrames out;
  out.X_SL.reserve(m.joints.size() + 1);
  out.X_SL.push_back(X_SB);
  for (int i = 0; i < m.dof(); ++i) out.X_SL.push_back(out.X_SL.back() * linkTransform(m.joints[i], q[i]));
  out.X_ST = out.X_SL.back() * X_WT;
  return out;
}

Pose toolPose(const RobotModel& m, const JointVector& q) {
  Pose X = Pose::Identity();
  for (int i = 0; i < m.dof(); ++i) X = X * linkTransform(m.joints[i], q[i]);
  return X * m.X_WT;
}

Pose geometryPose(const LinkGeometry& g, const FkFrames& frames, double opening) {
  if (g.frame == LinkGeometry::kToolFrame) {
    Pose X_TF = Pose::Identity();
    X_TF.translation().x() = g.slide * opening / 2.0;
    return frames.X_ST * X_TF * g.X_FG;
  }
  return frames.X_SL[static_cast<size_t>(g.frame)] * g.X_FG;
}

}  // namespace olp
