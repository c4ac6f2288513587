#pragma once
// Motion bounds for the continuous check (docs/vetting.md, "The continuous check and its
// guarantee"): over a time interval, no point of a body moves, relative to another body,
// farther than the sum over the joints between them of (total variation of the joint) x (the
// largest distance from that joint's axis to any point of the moving body), plus the fingers'
// slide.

#include <Eigen/Geometry>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/path/path.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp::vet {

/// How a body hangs on the moving robot's chain.
struct Attachment {
  /// 0: does not move with the robot (the world, a fixed or resting object, the base, another
  /// robot); 1..n: link frame n; n + 1: the tool frame (hand, fingers, held objects).
  int frame = 0;
  /// reach[j] (j = 0..n-1): bound on the distance from joint j+1's axis to any point of the
  /// body (mm), for the joints that move it (j + 1 <= frame).
  std::vector<double> reach;
  double slide = 0;  ///< |slide| of a finger: it moves by slide * (change of opening) / 2
};

/// How far the robot's joints and fingers travel over one interval: what pairBound reads of the
/// path, worked out once and shared by every pair swept over that interval.
struct PathTravel {
  std::vector<double> joint;  ///< joint[j]: total variation of joint j+1 (deg or mm)
  double grip = 0;            ///< total variation of the gripper opening (mm)
};

class MotionBounds {
 public:
  explicit MotionBounds(const RobotModel& m);

  /// The attachment of a body on `frame` (0..n+1; LinkGeometry::kToolFrame = the tool) whose
  /// points lie within `rho` mm of that frame's origin.
  Attachment attach(int frame, double rho, double slide = 0) const;
  /// rho for a link piece whose geometry has the local bounds `local`: the box's corners
  /// placed in the link frame, plus the slide.
  double linkRadius(const LinkGeometry& g, const Eigen::AlignedBox3d& local) const;
  /// rho for an object whose geometry has the local bounds `local`, held at X_TO in the tool
  /// frame.
  static double heldRadius(const Eigen::AlignedBox3d& local, const Pose& X_TO);

  /// Bound on how far any point of B moves relative to A (or A relative to B) over [t0, t1].
  double pairBound(const Path& path, const Attachment& a, const Attachment& b, double t0,
                   double t1) const;
  /// The same from the path's travel over the interval (the same value, to the bit).
  double pairBound(const PathTravel& travel, const Attachment& a, const Attachment& b) const;
  /// The path's travel over [t0, t1] (all zero for an empty interval).
  PathTravel travel(const Path& path, double t0, double t1) const;

 private:
  const RobotModel* model_;
  /// link_length_[i]: bound on |origin of frame i+1 - origin of frame i| (i = 0 .. n-1 for
  /// the links, n - 1 + 1 = n for the tool).
  std::vector<double> link_length_;
};

}  // namespace olp::vet
