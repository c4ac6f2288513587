#include "robots/jog.hpp"

#include <fmt/format.h>

#include <cmath>

#include "engine/robot/kinematics.hpp"

namespace olp::robots {

namespace {

/// Of a unit vector: an approach axis whose z part is this close to +-1 is vertical.
constexpr double kVerticalApproach = 1e-9;

}  // namespace

JogResult jogCartesian(const RobotModel& m, const JointVector& q, const Pose& X_SB,
                       const Pose& X_WT, const Vec3& d, JogMode mode) {
  JogResult res;
  res.q = q;
  const Pose X_0T = toolPose(m, q) * (m.X_WT.inverse() * X_WT);
  const Vec3 d_0 = mode == JogMode::Tool ? Vec3(X_0T.linear() * d) : Vec3(X_SB.linear().transpose() * d);

  ControllerPosition c = controllerPosition(m, q, X_WT);
  const Vec3 p_C = m.X_C0 * (X_0T.translation() + d_0);
  c.x = p_C.x(), c.y = p_C.y(), c.z = p_C.z();
  Pose target = toolPoseFromController(m, c, X_WT);
  if (mode == JogMode::RollCompensated) {
    // A tool whose approach axis is vertical keeps its whole orientation in {S}.
    const Vec3 approach = (X_SB.linear() * X_0T.linear() * X_WT.linear().transpose()).col(2);
    if (std::abs(std::abs(approach.z()) - 1.0) < kVerticalApproach) target.linear() = X_0T.linear();
  }
  const IkResult ik = solveIk(m, target, X_WT, &q);
  if (ik.solutions.empty()) {
    res.refused = "out of the workspace: " + ik.unreachable;
    return res;
  }
  const IkSolution* best = ik.nearestInRange(q);
  if (!best) {
    const IkSolution& s = ik.solutions.front();
    const int j = m.firstOutOfRange(s.q);
    res.refused = fmt::format("joint {} ({}) would leave its range {}..{}", j + 1,
                              m.joints[j].name, m.joints[j].min, m.joints[j].max);
    return res;
  }
  res.ok = true;
  res.q = best->q;
  return res;
}

JogResult jogJoint(const RobotModel& m, const JointVector& q, int joint, double delta) {
  JogResult res;
  res.q = q;
  if (joint < 0 || joint >= m.dof()) {
    res.refused = fmt::format("no joint {} (the model has {})", joint + 1, m.dof());
    return res;
  }
  JointVector next = q;
  next[joint] += delta;
  const Joint& j = m.joints[joint];
  if (next[joint] < j.min || next[joint] > j.max) {
    res.refused = fmt::format("joint {} ({}) would leave its range {}..{}", joint + 1, j.name,
                              j.min, j.max);
    return res;
  }
  res.ok = true;
  res.q = next;
  return res;
}

}  // namespace olp::robots
