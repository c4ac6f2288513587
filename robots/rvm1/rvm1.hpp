#pragma once
// The RV-M1's own code: closed-form inverse kinematics (thesis Eqs. 3.15 - 3.19) and the
// controller's X Y Z P R coordinates (docs/rvm1.md).

#include <memory>

#include "engine/robot/cartesian.hpp"
#include "robots/robots.hpp"

namespace olp::robots {
struct ModelCode;
}  // namespace olp::robots

namespace olp::rvm1 {

/// The RV-M1's code as the registry holds it (model.cpp), under IK name "rvm1".
const robots::ModelCode& modelCode();

/// Every solution for tool pose X_0T: waist toward the wrist or turned 180 degrees (shoulder
/// over the top), elbow up or down. Each is checked by forward kinematics; a pose outside the
/// workspace, or whose approach axis leaves the vertical plane through the waist axis, has
/// none. `theta1_hint` (deg) is the waist on a pose that leaves it free.
robots::IkResult solveIk(const RobotModel& m, const Pose& X_0T, const Pose& X_WT,
                         double theta1_hint);

/// Throws InputError at the model's IK line (or the joint's) unless the model has the RV-M1's
/// structure, 5 revolute joints, that the rest of this code takes for granted.
void checkStructure(const RobotModel& m);

/// The RV-M1's kinematics for straight-line moves (engine/robot/cartesian.hpp).
std::shared_ptr<const CartesianKinematics> cartesianKinematics();

/// PD values: tool point in the controller frame, pitch = theta2 + theta3 + theta4 - 90,
/// roll = -theta5 (deg, wrapped into (-180, 180]).
robots::ControllerPosition controllerPosition(const RobotModel& m, const JointVector& q,
                                              const Pose& X_WT);

/// mm from the pitch axis to the flange: the controller's tool length (`TL`) is the tool's
/// z offset less this.
constexpr double kFlangeLength = 72.0;

/// How far (mm) the controller stands from the waist axis when it reads the PD values
/// of q: the tool point closer than this leaves its waist undetermined.
constexpr double kPdAxisDistance = 1.0;

/// Why the controller would read the PD values of q (one decimal, as the dialects write them)
/// as another configuration than q, or "" when it reads them as q: it turns the waist toward
/// the tool point, so a tool point behind the waist axis (the arm raised and the hand tilted
/// back over it) turns it 180 degrees from q's, and one within kPdAxisDistance of the axis
/// leaves it undetermined (docs/rvm1.md).
std::string pdAmbiguity(const RobotModel& m, const JointVector& q, const Pose& X_WT);

/// The tool pose of PD values; the waist points at the tool point.
Pose toolPoseFromController(const RobotModel& m, const robots::ControllerPosition& p,
                            const Pose& X_WT);

/// Device code in `dialect` ("rvm1-basic" or "movemaster"): one PD per point, then SP where
/// speed or acceleration changes and one MO per point (MS n, k for a straight-line point, with
/// the k its path runs through). Refuses (InputError) more than 629
/// points, and via points unless `o.vias_as_stops`.
std::string writeDialect(const RobotInstance& robot, const Program& p, const std::string& dialect,
                         const robots::ExportOptions& o);

}  // namespace olp::rvm1
