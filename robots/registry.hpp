#pragma once
// The registry of robot models' own code. A model's folder under robots/ describes what its
// code brings (inverse kinematics, controller coordinates, device-code writers) once, as one
// ModelCode under the IK name its .robot files give; registry.cpp lists each once, and the rest
// of the library asks the registry, never a model's name. The next model is its folder and its
// line in that list.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/robot/cartesian.hpp"
#include "robots/robots.hpp"

namespace olp::robots {

/// What a model's code provides; every member is set.
struct ModelCode {
  /// The name a `.robot` file's `IK` line gives.
  std::string_view ik;
  /// Throws InputError at the model's IK line (or a joint's) unless the model has the
  /// structure this code takes for granted.
  void (*check_structure)(const RobotModel& m);
  /// The model's kinematics for straight-line moves, attached to the model when it loads.
  std::shared_ptr<const CartesianKinematics> (*cartesian)();
  /// Every solution for the tool pose X_0T; `q_hint` (or nullptr) settles what the pose
  /// leaves free.
  IkResult (*solve_ik)(const RobotModel& m, const Pose& X_0T, const Pose& X_WT,
                       const JointVector* q_hint);
  /// The controller's own coordinates of joints q, and back.
  ControllerPosition (*controller_position)(const RobotModel& m, const JointVector& q,
                                            const Pose& X_WT);
  Pose (*tool_pose_from_controller)(const RobotModel& m, const ControllerPosition& p,
                                    const Pose& X_WT);
  /// The program as device code in one of the model's DIALECTS.
  std::string (*write_dialect)(const RobotInstance& robot, const Program& p,
                               const std::string& dialect, const ExportOptions& o);
};

/// The code registered under IK name `ik`, or nullptr.
const ModelCode* findModelCode(std::string_view ik);

/// Every registered IK name, in the order registered.
std::vector<std::string_view> registeredModelCodes();

}  // namespace olp::robots
