#include "engine/core/pose.hpp"

#include <cmath>

namespace olp {

namespace {
/// cos(ry) at or below this is gimbal lock (ry = +-90 deg), where only rz -+ rx is defined.
constexpr double kGimbalLock = 1e-12;
}  // namespace

double wrapDeg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w <= -180.0) w += 360.0;
  if (w > 180.0) w -= 360.0;
  return w;
}

Mat3 rotationFromRzyx(const Rzyx& a) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(deg2rad(a.rz), Vec3::UnitZ()) * AngleAxisd(deg2rad(a.ry), Vec3::UnitY()) *
          AngleAxisd(deg2rad(a.rx), Vec3::UnitX()))
      .toRotationMatrix();
}

Rzyx rzyxFromRotation(const Mat3& R) {
  // R(2,0) = -sin(ry); R(1,0)/R(0,0) = tan(rz); R(2,1)/R(2,2) = tan(rx).
  const double cy = std::hypot(R(0, 0), R(1, 0));
  Rzyx a;
  if (cy > kGimbalLock) {
    a.rz = rad2deg(std::atan2(R(1, 0), R(0, 0)));
    a.ry = rad2deg(std::atan2(-R(2, 0), cy));
    a.rx = rad2deg(std::atan2(R(2, 1), R(2, 2)));
  } else {
    // Gimbal lock: only rz -+ rx is defined; put it all in rz.
    a.ry = R(2, 0) < 0 ? 90.0 : -90.0;
    a.rx = 0.0;
    a.rz = rad2deg(std::atan2(-R(0, 1), R(1, 1)));
  }
  return a;
}

Pose poseFromXyzRzyx(double x, double y, double z, const Rzyx& a) {
  Pose X = Pose::Identity();
  X.linear() = rotationFromRzyx(a);
  X.translation() = Vec3(x, y, z);
  return X;
}

XyzRzyx xyzRzyxFromPose(const Pose& X) {
  XyzRzyx p;
  p.x = X.translation().x();
  p.y = X.translation().y();
  p.z = X.translation().z();
  p.r = rzyxFromRotation(X.linear());
  return p;
}

Pose modifiedDh(double alpha_deg, double a, double theta_deg, double d) {
  const double ca = std::cos(deg2rad(alpha_deg)), sa = std::sin(deg2rad(alpha_deg));
  const double ct = std::cos(deg2rad(theta_deg)), st = std::sin(deg2rad(theta_deg));
  Eigen::Matrix4d m;
  m << ct, -st, 0, a,            //
      st * ca, ct * ca, -sa, -sa * d,  //
      st * sa, ct * sa, ca, ca * d,    //
      0, 0, 0, 1;
  return Pose(m);
}

}  // namespace olp
