#pragma once
// The points as the robot's controller will read them: a point whose position in the
// controller's own coordinates (the PD values of the device code) names another configuration
// than the point's joints is a `pd_ambiguous` finding (docs/vetting.md). The check of a
// position is the model's own (CartesianKinematics::controllerAmbiguity, robots/).

#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/path/path.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"

namespace olp::vet {

/// One `pd_ambiguous` finding (fail) per point of `program` that the controller of `robot`
/// would read as another configuration, at the point's arrival on `path`. None for a model
/// without controller code.
std::vector<Finding> controllerFindings(const RobotInstance& robot, const Program& program,
                                        const Path& path);

}  // namespace olp::vet
