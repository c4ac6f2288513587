#pragma once
// The tool position a straight-line move interpolates, and the model's own inverse kinematics
// in those terms. The robot library (robots/) supplies it for each model whose IK it knows and
// attaches it to the model when it loads it; the engine reaches a model's IK only through it.

#include <memory>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp {

/// A tool position as a controller moves it along a line: the tool point in the base frame
/// {0} (mm) and the tool's pitch and roll (deg, the controller's angles). The angles are taken
/// from the joints without wrapping, so that a line from one configuration to another turns
/// them the way the joints turn.
struct ToolPosition {
  Vec3 p_0T = Vec3::Zero();
  double pitch = 0, roll = 0;
};

/// One inverse-kinematics solution of a tool position, in range or not.
struct BranchSolution {
  JointVector q;
  std::string branch;  ///< the solution's branch, e.g. "front, elbow up"; "straight" in place
                       ///< of up/down where the elbow is fully stretched
};

struct BranchSolutions {
  std::vector<BranchSolution> solutions;
  std::string unreachable;  ///< why there is none, when there is none
};

class CartesianKinematics {
 public:
  virtual ~CartesianKinematics() = default;
  /// The tool position of joints q with tool X_WT (the tool in the last link frame).
  virtual ToolPosition position(const RobotModel& m, const JointVector& q,
                                const Pose& X_WT) const = 0;
  /// Every solution for a tool position. `near` is the configuration the motion comes from:
  /// it settles what the position leaves open (the waist on its axis, a tool point behind it).
  virtual BranchSolutions solve(const RobotModel& m, const ToolPosition& c, const Pose& X_WT,
                                const JointVector& near) const = 0;
  /// Why the controller, turning the position it is given for joints q (its own coordinates,
  /// as the device code writes them) back into joints, would take another configuration than
  /// q; "" when it takes q's. A model whose controller reads its positions unambiguously keeps
  /// the default.
  virtual std::string controllerAmbiguity(const RobotModel& m, const JointVector& q,
                                          const Pose& X_WT) const {
    (void)m, (void)q, (void)X_WT;
    return {};
  }
};

}  // namespace olp
