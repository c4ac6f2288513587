#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/core/error.hpp"
#include "engine/robot/cartesian.hpp"
#include "engine/robot/kinematics.hpp"
#include "robots/rvm1/rvm1.hpp"

namespace olp::rvm1 {
namespace {

/// mm: a point this close to the waist axis is on it (the waist angle is then free).
constexpr double kOnWaistAxis = 1e-9;
/// Of a unit vector: an approach axis whose horizontal part is shorter than this is vertical.
constexpr double kVerticalAxis = 1e-9;
/// The law of cosines' |D| may pass 1 by this much (rounding) and still be reached.
constexpr double kReachSlack = 1e-12;
/// mm and (matrix norm) rad: what a solution's forward kinematics may miss the target by.
constexpr double kConfirmPosition = 1e-6, kConfirmRotation = 1e-9;
/// deg: two solutions closer than this in every joint are one.
constexpr double kSameSolution = 1e-9;
/// Relative to L2 L3: an elbow this close to the shoulder-wrist line is straight.
constexpr double kStraightElbow = 1e-9;

}  // namespace

void checkStructure(const RobotModel& m) {
  if (m.dof() != 5)
    throw InputError(
        m.source, m.ik_line,
        fmt::format("IK: rvm1 needs 5 revolute joints, model {} has {} joints", m.name, m.dof()));
  for (size_t i = 0; i < m.joints.size(); ++i)
    if (m.joints[i].type != JointType::Revolute)
      throw InputError(m.source, m.joints[i].line,
                       fmt::format("JOINTS: joint {} ({}) is prismatic; IK rvm1 needs 5 revolute "
                                   "joints",
                                   i + 1, m.joints[i].name));
}

namespace {

// Rotation of the wrist frame {5} for waist t1, summed pitch t234 and roll t5 (deg; the
// rotation depends on the three pitch joints only through their sum).
Mat3 wristRotation(const RobotModel& m, double t1, double t234, double t5) {
  const double th[5] = {t1, t234, 0, 0, t5};
  Pose X = Pose::Identity();
  for (int i = 0; i < 5; ++i) X = X * modifiedDh(m.joints[i].alpha, m.joints[i].a, th[i], m.joints[i].d);
  return X.linear();
}

}  // namespace

robots::IkResult solveIk(const RobotModel& m, const Pose& X_0T, const Pose& X_WT,
                         double theta1_hint) {
  checkStructure(m);
  const double L1 = m.joints[0].d, L2 = m.joints[2].a, L3 = m.joints[3].a;
  const Pose X_05 = X_0T * X_WT.inverse();
  const Vec3 p = X_05.translation();
  const Vec3 z5 = X_05.linear().col(2);

  // Eq. 3.15: the waist points at the wrist; on the waist axis the approach axis decides, and
  // where that is vertical too, the hint does.
  double t1;
  if (std::hypot(p.x(), p.y()) > kOnWaistAxis)
    t1 = std::atan2(p.y(), p.x());
  else if (std::hypot(z5.x(), z5.y()) > kVerticalAxis)
    t1 = std::atan2(z5.y(), z5.x());
  else
    t1 = deg2rad(theta1_hint + m.joints[0].theta_offset);

  // The model's tool to this tool, for the forward-kinematics check of every solution.
  const Pose X_TT = m.X_WT.inverse() * X_WT;
  robots::IkResult out;
  bool reached = false;
  for (int back = 0; back < 2; ++back) {
    const double w1 = t1 + back * kPi;
    const double c1 = std::cos(w1), s1 = std::sin(w1);
    const double r = c1 * p.x() + s1 * p.y(), h = p.z() - L1;
    // Eq. 3.17, law of cosines in the arm plane.
    double D = (r * r + h * h - L2 * L2 - L3 * L3) / (2 * L2 * L3);
    if (std::abs(D) > 1 + kReachSlack) continue;
    reached = true;
    D = std::clamp(D, -1.0, 1.0);
    // Eq. 3.18: the summed pitch from the approach axis.
    const double t234 = std::atan2(c1 * z5.x() + s1 * z5.y(), -z5.z());
    // Eq. 3.19 in matrix form: R_05(theta5 = 0)^T R_05 = Rz(theta5). Both elbows share it.
    const Mat3 Rz5 = wristRotation(m, rad2deg(w1), rad2deg(t234), 0.0).transpose() * X_05.linear();
    const double t5 = std::atan2(Rz5(1, 0), Rz5(0, 0));
    for (double sign : {-1.0, 1.0}) {
      const double t3 = sign * std::acos(D);
      // Eq. 3.16 (phi -+ psi), written with atan2 for every quadrant.
      const double t2 = std::atan2(h, r) - std::atan2(L3 * std::sin(t3), L2 + L3 * std::cos(t3));
      const double t4 = t234 - t2 - t3;
      const double th[5] = {w1, t2, t3, t4, t5};
      JointVector q(5);
      for (int i = 0; i < 5; ++i) q[i] = wrapDeg(rad2deg(th[i]) - m.joints[i].theta_offset);

      // Keep only what forward kinematics confirms.
      const Pose X = toolPose(m, q) * X_TT;
      if ((X.translation() - X_0T.translation()).norm() > kConfirmPosition ||
          (X.linear() - X_0T.linear()).norm() > kConfirmRotation)
        continue;
      const bool dup = std::any_of(out.solutions.begin(), out.solutions.end(),
                                   [&](const robots::IkSolution& s) {
                                     return (s.q - q).cwiseAbs().maxCoeff() < kSameSolution;
                                   });
      if (dup) continue;
      // The elbow is "up" when it lies above the line from the shoulder to the wrist.
      const double ex = L2 * std::cos(t2), ey = L2 * std::sin(t2);
      const double side = (ey * r - ex * h) * (r < 0 ? -1.0 : 1.0);
      const char* elbow =
          std::abs(side) < kStraightElbow * L2 * L3 ? "straight" : side > 0 ? "up" : "down";
      robots::IkSolution s;
      s.q = q;
      s.in_range = m.inRange(q);
      s.branch = std::string(back ? "back" : "front") + ", elbow " + elbow;
      out.solutions.push_back(std::move(s));
    }
  }
  if (out.solutions.empty())
    out.unreachable = reached ? "the tool's approach axis is not in the vertical plane through "
                                "the waist axis (a 5-axis arm cannot take that orientation)"
                              : "the wrist is out of reach of the arm";
  return out;
}

robots::ControllerPosition controllerPosition(const RobotModel& m, const JointVector& q,
                                              const Pose& X_WT) {
  checkStructure(m);
  const Pose X_0T = toolPose(m, q) * (m.X_WT.inverse() * X_WT);
  const Vec3 p = m.X_C0 * X_0T.translation();
  double th[5];
  for (int i = 0; i < 5; ++i) th[i] = q[i] + m.joints[i].theta_offset;
  return {p.x(), p.y(), p.z(), wrapDeg(th[1] + th[2] + th[3] - 90.0), wrapDeg(-th[4])};
}

Pose toolPoseFromController(const RobotModel& m, const robots::ControllerPosition& c,
                            const Pose& X_WT) {
  checkStructure(m);
  const Vec3 p = m.X_C0.inverse() * Vec3(c.x, c.y, c.z);
  const double t1 = std::hypot(p.x(), p.y()) > kOnWaistAxis ? rad2deg(std::atan2(p.y(), p.x())) : 0.0;
  Pose X = Pose::Identity();
  X.linear() = wristRotation(m, t1, c.pitch + 90.0, -c.roll) * X_WT.linear();
  X.translation() = p;
  return X;
}

namespace {

// The tool position of a straight-line move: pitch = theta2 + theta3 + theta4 - 90 and
// roll = -theta5 as controllerPosition has them, but in {0} and not wrapped.
class Rvm1Cartesian final : public CartesianKinematics {
 public:
  ToolPosition position(const RobotModel& m, const JointVector& q, const Pose& X_WT) const override {
    checkStructure(m);
    double th[5];
    for (int i = 0; i < 5; ++i) th[i] = q[i] + m.joints[i].theta_offset;
    ToolPosition c;
    c.p_0T = (toolPose(m, q) * (m.X_WT.inverse() * X_WT)).translation();
    c.pitch = th[1] + th[2] + th[3] - 90.0;
    c.roll = -th[4];
    return c;
  }

  BranchSolutions solve(const RobotModel& m, const ToolPosition& c, const Pose& X_WT,
                        const JointVector& near) const override {
    checkStructure(m);
    // The arm's plane holds the waist axis and the tool point: the waist points toward the
    // tool point or away from it (the tool folded back over the waist), whichever is nearer
    // the waist the motion comes from; on the axis it stays where it was.
    const Vec3& p = c.p_0T;
    const double w_near = near[0] + m.joints[0].theta_offset;
    double w = w_near;
    if (std::hypot(p.x(), p.y()) > kOnWaistAxis) {
      const double a = rad2deg(std::atan2(p.y(), p.x()));
      w = std::abs(wrapDeg(a - w_near)) <= 90.0 ? a : a + 180.0;
    }
    Pose X_0T = Pose::Identity();
    X_0T.linear() = wristRotation(m, w, c.pitch + 90.0, -c.roll) * X_WT.linear();
    X_0T.translation() = p;
    const robots::IkResult ik = solveIk(m, X_0T, X_WT, near[0]);
    BranchSolutions out;
    out.unreachable = ik.unreachable;
    for (const robots::IkSolution& s : ik.solutions) out.solutions.push_back({s.q, s.branch});
    return out;
  }

  std::string controllerAmbiguity(const RobotModel& m, const JointVector& q,
                                  const Pose& X_WT) const override {
    return pdAmbiguity(m, q, X_WT);
  }
};

}  // namespace

std::shared_ptr<const CartesianKinematics> cartesianKinematics() {
  static const auto k = std::make_shared<const Rvm1Cartesian>();
  return k;
}

}  // namespace olp::rvm1
