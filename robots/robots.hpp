#pragma once
// The robot library: finding a model by name and the code each model brings (its closed-form
// inverse kinematics, its controller coordinates, its device code). Each call asks the
// registry (registry.hpp) for the code of the model's `IK` name, so that adding a model means
// adding its folder and its line in registry.cpp.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/path/program.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp::robots {

/// Loads a model by name ("RVM1", any case) or by the path of a `.robot` file. A name is
/// looked up as `<name>.robot` (lower case) in each of `search_dirs`, then among the models
/// built in from the project's `robots/` folder.
RobotModel loadModel(std::string_view name_or_path,
                     const std::vector<std::filesystem::path>& search_dirs = {});

/// The names of the built-in models, lower case.
std::vector<std::string> builtinModelNames();

/// One inverse-kinematics solution.
struct IkSolution {
  JointVector q;
  bool in_range = false;
  std::string branch;  ///< e.g. "front, elbow up"
};

struct IkResult {
  std::vector<IkSolution> solutions;  ///< every solution, in range or not
  std::string unreachable;            ///< why there is none, when there is none
  bool anyInRange() const;
  /// The in-range solution nearest to `q` (joint-space distance), or nullptr.
  const IkSolution* nearestInRange(const JointVector& q) const;
};

/// Every solution for the tool pose X_0T (in the base frame {0}) with tool X_WT.
/// `q_hint` settles what the pose leaves free (the waist on a singular pose).
IkResult solveIk(const RobotModel& m, const Pose& X_0T, const Pose& X_WT,
                 const JointVector* q_hint = nullptr);

/// A position in the controller's own coordinates: the tool point in the controller frame
/// (mm) and the controller's orientation angles (deg). For the RV-M1 these are the `PD`
/// values X Y Z P R.
struct ControllerPosition {
  double x = 0, y = 0, z = 0, pitch = 0, roll = 0;
};

/// The controller position of joints q with tool X_WT.
ControllerPosition controllerPosition(const RobotModel& m, const JointVector& q, const Pose& X_WT);
/// The tool pose X_0T that a controller position names (inverse of controllerPosition up to
/// the choice among IK solutions).
Pose toolPoseFromController(const RobotModel& m, const ControllerPosition& p, const Pose& X_WT);

struct ExportOptions {
  bool vias_as_stops = false;  ///< export via points as ordinary stops instead of refusing
};

/// The program as device code in `dialect`, which must be one of the model's DIALECTS.
/// Throws InputError for a program the dialect cannot express.
std::string exportProgram(const RobotInstance& robot, const Program& p, const std::string& dialect,
                          const ExportOptions& o = {});

}  // namespace olp::robots
