#pragma once
// The collision model of a cell (docs/vetting.md): every robot link piece, every object and the
// floor as bodies with their geometry, prepared once per shape (a mesh file is read and built
// once, its local bounds with it). The model holds no poses: where the bodies are comes from
// a State passed in (poses()), so that any number of queries, in any order or at once, read
// the same model.

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/cell/state.hpp"
#include "engine/collision/distance.hpp"

namespace olp::collision {

enum class BodyKind { RobotLink, Object, Floor };

struct Body {
  std::string name;  ///< `<model>.<link>` lower case, the object's name, or `floor`
  BodyKind kind = BodyKind::Object;
  int robot = -1;   ///< robot links: index into Cell::robots
  int link = -1;    ///< robot links: index into RobotModel::links
  int object = -1;  ///< objects: index into Cell::objects
  /// Never moves whatever the state: fixed objects, the floor, links on a robot's base frame.
  bool is_static = false;
  Geometry geometry;  ///< its shape, local bounds and (for meshes) its surface
};

/// Two bodies by index, a < b.
struct BodyPair {
  int a = 0, b = 0;
  friend bool operator==(const BodyPair&, const BodyPair&) = default;
  friend auto operator<=>(const BodyPair&, const BodyPair&) = default;
};

/// One pose per body, in body order: each body's geometry frame in {S}.
using BodyPoses = std::vector<Pose>;

class CollisionModel {
 public:
  /// Bodies in this order: each robot's link pieces (robot by robot, in RobotModel::links
  /// order), the objects, then the floor when Cell::floor_z is set. Throws InputError for
  /// geometry it cannot use (a mesh file that does not read, a primitive of size zero).
  explicit CollisionModel(const Cell& cell);

  int size() const { return static_cast<int>(bodies_.size()); }
  const Body& body(int i) const { return bodies_.at(static_cast<size_t>(i)); }
  const std::vector<Body>& bodies() const { return bodies_; }
  /// The body named `name`, or -1.
  int find(std::string_view name) const;
  /// The body of object `object` (0-based), or -1.
  int objectBody(int object) const;
  /// A robot link body's link piece (std::out_of_range for other bodies).
  const LinkGeometry& link(int i) const;

  /// Where every body is in `state`: robot links from State::robots[i].frames and the gripper
  /// opening (geometryPose), objects from State::X_SO, the floor where the cell has it.
  /// Throws std::invalid_argument for a state that lacks a robot or an object.
  BodyPoses poses(const State& state) const;
  /// Body i's pose in `state` alone.
  Pose pose(int i, const State& state) const;

  /// The exact distance of a pair at the given poses, with its nearest points in {S}
  /// (distance.hpp): p_A on body pair.a, p_B on body pair.b.
  DistanceResult distance(const BodyPair& pair, const BodyPoses& X_SG,
                          bool signed_distance = true) const;

 private:
  std::vector<Body> bodies_;
  std::vector<LinkGeometry> links_;  ///< per body: its link piece (robot links only)
  std::vector<int> object_body_;     ///< per object: its body
  double floor_z_ = 0;
};

}  // namespace olp::collision
