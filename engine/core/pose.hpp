#pragma once
// Poses and the project's orientation convention. Lengths in mm, angles in degrees at every
// interface; radians only inside the math.

#include <Eigen/Geometry>

namespace olp {

using Pose = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle in degrees into (-180, 180].
double wrapDeg(double deg);

/// The `rz ry rx` triple of docs/formats.md: R = Rz(rz) * Ry(ry) * Rx(rx), degrees.
struct Rzyx {
  double rz = 0, ry = 0, rx = 0;
};

/// R = Rz(rz) Ry(ry) Rx(rx) (thesis Eq. 3.14 with alpha = rz, beta = ry, gamma = rx).
Mat3 rotationFromRzyx(const Rzyx& a);

/// The inverse of rotationFromRzyx with ry in [-90, 90]; at ry = +-90 (gimbal lock) rx is 0
/// and rz carries the whole turn about the vertical.
Rzyx rzyxFromRotation(const Mat3& R);

/// The pose `x y z rz ry rx` of the file formats.
Pose poseFromXyzRzyx(double x, double y, double z, const Rzyx& a);

/// A pose as six numbers x y z rz ry rx.
struct XyzRzyx {
  double x = 0, y = 0, z = 0;
  Rzyx r;
};
XyzRzyx xyzRzyxFromPose(const Pose& X);

/// Craig's modified Denavit-Hartenberg link transform of thesis Eq. 3.1, frame i-1 -> i.
/// alpha and theta in degrees, a and d in mm.
Pose modifiedDh(double alpha_deg, double a, double theta_deg, double d);

}  // namespace olp
