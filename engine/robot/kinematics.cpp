#include "engine/robot/kinematics.hpp"

#include <cassert>

namespace olp {

Pose linkTransform(const Joint& j, double q) {
  if (j.type == JointType::Revolute) return modifiedDh(j.alpha, j.a, q + j.theta_offset, j.d);
  return modifiedDh(j.alpha, j.a, j.theta_offset, j.d + q);
}

FkFrames forwardKinematics(const RobotModel& m, const JointVector& q, const Pose& X_SB,
                           const Pose& X_WT) {
  FkFrames out;
  forwardKinematics(m, q, X_SB, X_WT, out);
  return out;
}

void forwardKinematics(const RobotModel& m, const JointVector& q, const Pose& X_SB,
                       const Pose& X_WT, FkFrames& out) {
  assert(q.size() == m.dof());
  out.X_SL.resize(static_cast<size_t>(m.dof()) + 1);
  out.X_SL[0] = X_SB;
  for (int i = 0; i < m.dof(); ++i)
    out.X_SL[static_cast<size_t>(i) + 1] = out.X_SL[static_cast<size_t>(i)] * linkTransform(m.joints[i], q[i]);
  out.X_ST = out.X_SL.back() * X_WT;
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
