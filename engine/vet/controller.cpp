#include "engine/vet/controller.hpp"

#include <fmt/format.h>

#include "engine/robot/cartesian.hpp"

namespace olp::vet {

std::vector<Finding> controllerFindings(const RobotInstance& robot, const Program& program,
                                        const Path& path) {
  std::vector<Finding> out;
  const RobotModel& m = robot.model;
  if (!m.cartesian) return out;
  for (int k = 0; k < path.pointCount(); ++k) {
    const std::string why = m.cartesian->controllerAmbiguity(m, path.pointJoints(k), robot.X_WT);
    if (why.empty()) continue;
    Finding f;
    f.kind = FindingKind::PdAmbiguous;
    f.point = program.points[static_cast<size_t>(k)].number;
    f.t_start = f.t_end = f.t_worst = path.arrivalTime(k);
    const PathSegment* s = path.segmentAt(f.t_worst);
    f.segment = s ? s->index : 0;
    f.message = fmt::format("point {}: {}", f.point, why);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace olp::vet
