#include "engine/vet/bounds.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>


namespace olp::vet {
namespace {
double cornerRadius(const Eigen::AlignedBox3d& box, const Pose& X) {
  double r = 0;
  for (int c = 0; c < 8; ++c) {
    const Vec3 p = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c));
    r = std::max(r, (X * p).norm());
  }
  return r;
}
}  // namespace

MotionBounds::MotionBounds(const RobotModel& m) : model_(&m) {
  // The origin of frame i lies on joint i's axis; consecutive origins are at most
  // sqrt(a^2 + d^2) apart (d at its largest for a sliding joint).
  for (const Joint& j : m.joints) {
    double d = std::abs(j.d);
    if (j.type == JointType::Prismatic) d = std::max(std::abs(j.d + j.min), std::abs(j.d + j.max));
    link_length_.push_back(std::hypot(j.a, d));
  }
  // link_length_[0] is the base-to-frame-1 offset, which no joint's motion spans; the tool.
  link_length_.push_back(m.X_WT.translation().norm());
}

double MotionBounds::linkRadius(const LinkGeometry& g, const Eigen::AlignedBox3d& local) const {
  double r = cornerRadius(local, g.X_FG);
  return r + std::abs(g.slide) * model_->gripper.stroke / 2;
}

double MotionBounds::heldRadius(const Eigen::AlignedBox3d& local, const Pose& X_TO) {
  return cornerRadius(local, X_TO);
}

Attachment MotionBounds::attach(int frame, double rho, double slide) const {
  const int n = model_->dof();
  Attachment a;
  a.frame = frame == LinkGeometry::kToolFrame ? n + 1 : frame;
  a.slide = std::abs(slide);
  a.reach.assign(static_cast<size_t>(n), 0.0);
  // Distance from joint j's axis (through origin j) to the body: the origins from j up to the
  // body's frame, then rho.
  for (int j = 1; j <= std::min(a.frame, n); ++j) {
    double r = rho;
    for (int i = j + 1; i <= a.frame; ++i) r += link_length_[static_cast<size_t>(i - 1)];
    a.reach[static_cast<size_t>(j - 1)] = r;
  }
  return a;
}

double MotionBounds::pairBound(const Path& path, const Attachment& a, const Attachment& b,
                               double t0, double t1) const {
  if (t1 <= t0) return 0;
  return pairBound(travel(path, t0, t1), a, b);
}

PathTravel MotionBounds::travel(const Path& path, double t0, double t1) const {
  PathTravel out;
  out.joint.assign(static_cast<size_t>(model_->dof()), 0.0);
  if (t1 <= t0) return out;
  for (int j = 0; j < model_->dof(); ++j) out.joint[static_cast<size_t>(j)] = path.totalVariation(j, t0, t1);
  out.grip = path.gripVariation(t0, t1);
  return out;
}

double MotionBounds::pairBound(const PathTravel& travel, const Attachment& a,
                               const Attachment& b) const {
  const Attachment& lo = a.frame <= b.frame ? a : b;
  const Attachment& hi = a.frame <= b.frame ? b : a;
  const int n = model_->dof();
  double bound = 0;
  // Joints at or below the lower body's frame move both bodies rigidly together.
  for (int j = lo.frame + 1; j <= std::min(hi.frame, n); ++j) {
    const Joint& jt = model_->joints[static_cast<size_t>(j - 1)];
    double v = travel.joint[static_cast<size_t>(j - 1)];
    if (jt.type == JointType::Revolute) v = deg2rad(v) * hi.reach[static_cast<size_t>(j - 1)];
    bound += v;
  }
  if (a.slide > 0 || b.slide > 0) bound += (a.slide + b.slide) * travel.grip / 2;
  return bound;
}

}  // namespace olp::vet
