// engine/core/pose: the rz ry rx convention against the thesis' Eq. 3.14 written out, the
// modified D-H link transform against Eq. 3.1, angle wrapping.

#include "engine/core/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace olp {
namespace {

// Thesis Eq. 3.14, the yaw-pitch-roll matrix with alpha = rz, beta = ry, gamma = rx.
Mat3 eq314(double rz_deg, double ry_deg, double rx_deg) {
  const double ca = std::cos(deg2rad(rz_deg)), sa = std::sin(deg2rad(rz_deg));
  const double cb = std::cos(deg2rad(ry_deg)), sb = std::sin(deg2rad(ry_deg));
  const double cg = std::cos(deg2rad(rx_deg)), sg = std::sin(deg2rad(rx_deg));
  Mat3 R;
  R << ca * cb, ca * sb * sg - sa * cg, ca * sb * cg + sa * sg,  //
      sa * cb, sa * sb * sg + ca * cg, sa * sb * cg - ca * sg,   //
      -sb, cb * sg, cb * cg;
  return R;
}

// Thesis Eq. 3.1, Craig's modified D-H transform from frame i-1 to frame i.
Eigen::Matrix4d eq31(double alpha_deg, double a, double theta_deg, double d) {
  const double ca = std::cos(deg2rad(alpha_deg)), sa = std::sin(deg2rad(alpha_deg));
  const double ct = std::cos(deg2rad(theta_deg)), st = std::sin(deg2rad(theta_deg));
  Eigen::Matrix4d T;
  T << ct, -st, 0, a,                  //
      st * ca, ct * ca, -sa, -sa * d,  //
      st * sa, ct * sa, ca, ca * d,    //
      0, 0, 0, 1;
  return T;
}

template <class A, class B>
double maxDiff(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(Pose, RotationFromRzyxIsEq314) {
  std::mt19937 rng(314);
  std::uniform_real_distribution<double> angle(-360.0, 360.0);
  for (int k = 0; k < 2000; ++k) {
    const double rz = angle(rng), ry = angle(rng), rx = angle(rng);
    const Mat3 R = rotationFromRzyx({rz, ry, rx});
    const Mat3 E = eq314(rz, ry, rx);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        ASSERT_NEAR(R(i, j), E(i, j), 1e-14)
            << "element " << i << j << " at " << rz << " " << ry << " " << rx;
  }
}

TEST(Pose, RotationFromRzyxSingleAxes) {
  // Each angle alone turns about its own axis, counter-clockwise seen from the axis' tip.
  EXPECT_LT(maxDiff(rotationFromRzyx({90, 0, 0}) * Vec3::UnitX(), Vec3::UnitY()), 1e-15);
  EXPECT_LT(maxDiff(rotationFromRzyx({0, 90, 0}) * Vec3::UnitZ(), Vec3::UnitX()), 1e-15);
  EXPECT_LT(maxDiff(rotationFromRzyx({0, 0, 90}) * Vec3::UnitY(), Vec3::UnitZ()), 1e-15);
  // The order: rx first, then ry, then rz (in fixed axes).
  const Mat3 R = rotationFromRzyx({90, 90, 0});
  EXPECT_LT(maxDiff(R * Vec3::UnitZ(), Vec3::UnitY()), 1e-15);
}

TEST(Pose, RzyxRoundTrips) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> full(-179.999, 180.0), half(-89.999, 89.999);
  for (int k = 0; k < 2000; ++k) {
    const Rzyx a{full(rng), half(rng), full(rng)};
    const Rzyx b = rzyxFromRotation(rotationFromRzyx(a));
    ASSERT_NEAR(b.rz, a.rz, 1e-9);
    ASSERT_NEAR(b.ry, a.ry, 1e-9);
    ASSERT_NEAR(b.rx, a.rx, 1e-9);
  }
}

TEST(Pose, RzyxAtGimbalLock) {
  // At ry = +-90 only rz - rx (ry = 90) or rz + rx (ry = -90) is defined: rx comes back 0 and
  // rz carries the turn, and the rotation is the same.
  for (double rz : {-150.0, -30.0, 0.0, 45.0, 170.0}) {
    for (double rx : {-120.0, 0.0, 10.0, 80.0}) {
      for (double ry : {90.0, -90.0}) {
        const Mat3 R = rotationFromRzyx({rz, ry, rx});
        const Rzyx b = rzyxFromRotation(R);
        EXPECT_EQ(b.ry, ry);
        EXPECT_EQ(b.rx, 0.0);
        EXPECT_NEAR(wrapDeg(b.rz - (ry > 0 ? rz - rx : rz + rx)), 0.0, 1e-9)
            << rz << " " << ry << " " << rx << " -> " << b.rz;
        EXPECT_LT(maxDiff(rotationFromRzyx(b), R), 1e-12);
      }
    }
  }
  // Just off the lock the matrix still round-trips, to what the conditioning allows: rz and
  // rx each come from entries of size cos(ry), so rounding grows as 1e-16 / cos(ry).
  for (double off : {1e-2, 1e-4, 1e-7}) {
    for (double ry : {90.0 - off, -90.0 + off}) {
      const Mat3 R = rotationFromRzyx({33, ry, -47});
      EXPECT_LT(maxDiff(rotationFromRzyx(rzyxFromRotation(R)), R),
                std::max(1e-12, 1e-15 / std::cos(deg2rad(ry))))
          << ry;
    }
  }
}

TEST(Pose, PoseFromXyzRzyxRoundTrips) {
  const Pose X = poseFromXyzRzyx(1000, -250.5, 30, {90, 10, -20});
  EXPECT_EQ(X.translation(), Vec3(1000, -250.5, 30));
  EXPECT_LT(maxDiff(X.linear(), eq314(90, 10, -20)), 1e-15);
  const XyzRzyx p = xyzRzyxFromPose(X);
  EXPECT_EQ(p.x, 1000);
  EXPECT_EQ(p.y, -250.5);
  EXPECT_EQ(p.z, 30);
  EXPECT_NEAR(p.r.rz, 90, 1e-12);
  EXPECT_NEAR(p.r.ry, 10, 1e-12);
  EXPECT_NEAR(p.r.rx, -20, 1e-12);
}

TEST(Pose, ModifiedDhIsEq31) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> angle(-360.0, 360.0), length(-500.0, 500.0);
  for (int k = 0; k < 2000; ++k) {
    const double alpha = angle(rng), a = length(rng), theta = angle(rng), d = length(rng);
    const Eigen::Matrix4d T = modifiedDh(alpha, a, theta, d).matrix();
    const Eigen::Matrix4d E = eq31(alpha, a, theta, d);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) ASSERT_NEAR(T(i, j), E(i, j), 1e-12) << "element " << i << j;
  }
}

TEST(Pose, ModifiedDhIsCraigsScrewProduct) {
  // Craig: T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
  const double alpha = 90, a = 250, theta = -37, d = 120;
  Pose E = Pose::Identity();
  E.rotate(Eigen::AngleAxisd(deg2rad(alpha), Vec3::UnitX()));
  E.translate(Vec3(a, 0, 0));
  E.rotate(Eigen::AngleAxisd(deg2rad(theta), Vec3::UnitZ()));
  E.translate(Vec3(0, 0, d));
  EXPECT_LT((modifiedDh(alpha, a, theta, d).matrix() - E.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Pose, WrapDeg) {
  EXPECT_EQ(wrapDeg(0), 0);
  EXPECT_EQ(wrapDeg(180), 180);
  EXPECT_EQ(wrapDeg(-180), 180);
  EXPECT_EQ(wrapDeg(540), 180);
  EXPECT_EQ(wrapDeg(-540), 180);
  EXPECT_EQ(wrapDeg(360), 0);
  EXPECT_EQ(wrapDeg(-360), 0);
  EXPECT_EQ(wrapDeg(190), -170);
  EXPECT_EQ(wrapDeg(-190), 170);
  EXPECT_EQ(wrapDeg(179.5), 179.5);
  EXPECT_EQ(wrapDeg(-179.5), -179.5);
  EXPECT_EQ(wrapDeg(720.5), 0.5);
  EXPECT_EQ(wrapDeg(-725), -5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-5000, 5000);
  for (int k = 0; k < 1000; ++k) {
    const double a = any(rng), w = wrapDeg(a);
    ASSERT_GT(w, -180.0);
    ASSERT_LE(w, 180.0);
    ASSERT_NEAR(std::remainder(a - w, 360.0), 0.0, 1e-9);
  }
}

TEST(Pose, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(deg2rad(180), kPi);
  EXPECT_DOUBLE_EQ(rad2deg(kPi / 2), 90);
  static_assert(deg2rad(0) == 0);
}

}  // namespace
}  // namespace olp
