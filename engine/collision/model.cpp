#include "engine/collision/model.hpp"

#include <map>
#include <stdexcept>
#include <utility>

#include "engine/robot/kinematics.hpp"

namespace olp::collision {

namespace {

// Each distinct shape prepared once: a mesh file part shared by several bodies (the bricks
// of one BYU file) is read and built into its hierarchy one time.
class ShapeCache {
 public:
  Geometry get(const Shape& s) {
    if (s.kind != Shape::Kind::Mesh) return Geometry::fromShape(s);
    const auto key = std::make_pair(s.mesh_path, s.mesh_part);
    auto it = meshes_.find(key);
    if (it == meshes_.end()) it = meshes_.emplace(key, Geometry::fromShape(s)).first;
    return it->second;
  }

 private:
  std::map<std::pair<std::string, std::string>, Geometry> meshes_;
};

}  // namespace

CollisionModel::CollisionModel(const Cell& cell) {
  ShapeCache cache;
  for (size_t r = 0; r < cell.robots.size(); ++r) {
    const RobotInstance& robot = cell.robots[r];
    for (size_t l = 0; l < robot.model.links.size(); ++l) {
      const LinkGeometry& g = robot.model.links[l];
      bodies_.push_back(Body{.name = robot.model.bodyName(g),
                             .kind = BodyKind::RobotLink,
                             .robot = static_cast<int>(r),
                             .link = static_cast<int>(l),
                             .object = -1,
                             .is_static = g.frame == 0,
                             .geometry = cache.get(g.shape)});
      links_.push_back(g);
    }
  }
  for (size_t i = 0; i < cell.objects.size(); ++i) {
    const Object& o = cell.objects[i];
    bodies_.push_back(Body{.name = o.name,
                           .kind = BodyKind::Object,
                           .robot = -1,
                           .link = -1,
                           .object = static_cast<int>(i),
                           .is_static = o.physics.fixed,
                           .geometry = cache.get(o.shape)});
    object_body_.push_back(static_cast<int>(bodies_.size()) - 1);
    links_.emplace_back();
  }
  if (cell.floor_z) {
    floor_z_ = *cell.floor_z;
    bodies_.push_back(Body{.name = "floor",
                           .kind = BodyKind::Floor,
                           .robot = -1,
                           .link = -1,
                           .object = -1,
                           .is_static = true,
                           .geometry = Geometry::halfSpace()});
    links_.emplace_back();
  }
}

int CollisionModel::find(std::string_view name) const {
  for (size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].name == name) return static_cast<int>(i);
  return -1;
}

int CollisionModel::objectBody(int object) const {
  return object >= 0 && static_cast<size_t>(object) < object_body_.size()
             ? object_body_[static_cast<size_t>(object)]
             : -1;
}

const LinkGeometry& CollisionModel::link(int i) const {
  if (body(i).kind != BodyKind::RobotLink)
    throw std::out_of_range("collision: body " + body(i).name + " is no robot link");
  return links_[static_cast<size_t>(i)];
}

Pose CollisionModel::pose(int i, const State& state) const {
  const Body& b = body(i);
  switch (b.kind) {
    case BodyKind::RobotLink: {
      if (static_cast<size_t>(b.robot) >= state.robots.size())
        throw std::invalid_argument("collision: the state has no robot " +
                                    std::to_string(b.robot));
      const RobotState& rs = state.robots[static_cast<size_t>(b.robot)];
      return geometryPose(links_[static_cast<size_t>(i)], rs.frames, rs.grip);
    }
    case BodyKind::Object:
      if (static_cast<size_t>(b.object) >= state.X_SO.size())
        throw std::invalid_argument("collision: the state has no object " +
                                    std::to_string(b.object));
      return state.X_SO[static_cast<size_t>(b.object)];
    case BodyKind::Floor:
      break;
  }
  return Pose(Eigen::Translation3d(0, 0, floor_z_));
}

BodyPoses CollisionModel::poses(const State& state) const {
  BodyPoses out(bodies_.size());
  for (int i = 0; i < size(); ++i) out[static_cast<size_t>(i)] = pose(i, state);
  return out;
}

DistanceResult CollisionModel::distance(const BodyPair& pair, const BodyPoses& X_SG,
                                        bool signed_distance) const {
  return collision::distance(body(pair.a).geometry, X_SG.at(static_cast<size_t>(pair.a)),
                             body(pair.b).geometry, X_SG.at(static_cast<size_t>(pair.b)),
                             signed_distance);
}

}  // namespace olp::collision
