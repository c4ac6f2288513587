#pragma once
// What is drawn against what is checked: a link's VISUAL pieces must lie inside the link's
// geometry (LINKS), so that a picture never shows a contact that vetting did not measure.

#include <string>
#include <vector>

#include "engine/robot/robot_model.hpp"

namespace olp {

/// How far `p` (in a primitive's own frame: the centre of its bottom face, z up) lies outside
/// the primitive: the distance to its surface outside, minus the depth inside (<= 0).
/// Throws std::invalid_argument for a mesh shape.
double outsideDistance(const Shape& shape, const Vec3& p);

/// The vertex of one link's visual pieces that lies farthest outside the link's geometry.
struct VisualExcess {
  int link = -1;               ///< index into RobotModel::links
  int piece = -1;              ///< index into RobotModel::visuals
  Vec3 vertex = Vec3::Zero();  ///< in the link's geometry frame
  double distance = 0;         ///< outsideDistance of `vertex` (mm)
};

/// For each link with visual pieces, in link order, its farthest vertex. A primitive piece
/// counts by its triangulated surface. Throws std::invalid_argument for a link whose
/// geometry is a mesh.
std::vector<VisualExcess> visualExcess(const RobotModel& m);

/// "" when every link's visual pieces lie inside its geometry or within `tolerance` mm of it;
/// otherwise, for each link beyond it, a line naming the link and its farthest vertex.
std::string visualContainmentProblems(const RobotModel& m, double tolerance);

}  // namespace olp
