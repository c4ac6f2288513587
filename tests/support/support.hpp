#pragma once
// What several test files share: the bundled RV-M1 model, seeded joint samples, pose
// comparisons. Random tests use fixed seeds so that a failure reproduces.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "engine/core/pose.hpp"
#include "engine/cell/cell.hpp"
#include "engine/robot/robot_model.hpp"
#include "robots/robots.hpp"

namespace olp::test {

/// The bundled RV-M1 model, loaded once.
inline const RobotModel& rvm1() {
  static const RobotModel m = robots::loadModel("rvm1");
  return m;
}

/// The bundled RV-M1 as robot 1 of a cell, its base at X_SB (default: turned 90 degrees about
/// z, as in the thesis' cells, so that {S} is the controller's frame), with its own tool.
inline RobotInstance rvm1Robot(const Pose& X_SB = poseFromXyzRzyx(0, 0, 0, {90, 0, 0})) {
  RobotInstance r;
  r.index = 1;
  r.model_name = "RVM1";
  r.model = rvm1();
  r.X_SB = X_SB;
  r.X_WT = r.model.X_WT;
  return r;
}

/// The RV-M1's five joint values J1..J5 (degrees).
inline JointVector joints(double j1, double j2, double j3, double j4, double j5) {
  JointVector q(5);
  q << j1, j2, j3, j4, j5;
  return q;
}

/// Joint values drawn uniformly in each joint's range.
inline JointVector randomInRange(const RobotModel& m, std::mt19937& rng) {
  JointVector q(m.dof());
  for (int i = 0; i < m.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(m.joints[static_cast<size_t>(i)].min,
                                                  m.joints[static_cast<size_t>(i)].max)(rng);
  return q;
}

/// The largest joint difference, angles compared modulo 360 degrees.
inline double jointDistanceDeg(const JointVector& a, const JointVector& b) {
  double d = 0;
  for (int i = 0; i < a.size(); ++i) d = std::max(d, std::abs(wrapDeg(a[i] - b[i])));
  return d;
}

inline std::string str(const JointVector& q) {
  std::string s;
  for (int i = 0; i < q.size(); ++i) s += (i ? ", " : "") + std::to_string(q[i]);
  return "(" + s + ")";
}

/// Position within `pos_tol` mm and every rotation entry within `rot_tol`.
inline ::testing::AssertionResult posesNear(const Pose& a, const Pose& b, double pos_tol,
                                            double rot_tol) {
  const double dp = (a.translation() - b.translation()).norm();
  const double dr = (a.linear() - b.linear()).cwiseAbs().maxCoeff();
  if (dp <= pos_tol && dr <= rot_tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "position differs by " << dp << " mm, rotation by " << dr << "\n"
         << a.matrix() << "\nvs\n"
         << b.matrix();
}

}  // namespace olp::test
