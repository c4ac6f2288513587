// The RV-M1's entry in the registry of models' code (robots/registry.hpp).

#include "robots/registry.hpp"
#include "robots/rvm1/rvm1.hpp"

namespace olp::rvm1 {
namespace {

robots::IkResult solve(const RobotModel& m, const Pose& X_0T, const Pose& X_WT,
                       const JointVector* q_hint) {
  // The pose leaves only the waist free (a tool point on its axis).
  return solveIk(m, X_0T, X_WT, q_hint ? (*q_hint)[0] : 0.0);
}

}  // namespace

const robots::ModelCode& modelCode() {
  static const robots::ModelCode code{
      .ik = "rvm1",
      .check_structure = checkStructure,
      .cartesian = cartesianKinematics,
      .solve_ik = solve,
      .controller_position = controllerPosition,
      .tool_pose_from_controller = toolPoseFromController,
      .write_dialect = writeDialect,
  };
  return code;
}

}  // namespace olp::rvm1
