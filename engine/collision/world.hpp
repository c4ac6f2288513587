#pragma once
// The collision world of a cell (vetting.md): every robot link piece, every object and the
// floor as bodies; Bullet's broadphase proposes the pairs that may be close, FCL measures them
// (distance.hpp). The Cell is the immutable model; update() moves the bodies to a State.

#include <Eigen/Geometry>
#include <memory>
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
  Geometry geometry;
  Pose X_SG = Pose::Identity();  ///< the geometry's frame in {S}, as of the last update()
};

/// Two bodies by index, a < b.
struct BodyPair {
  int a = 0, b = 0;
  friend bool operator==(const BodyPair&, const BodyPair&) = default;
  friend auto operator<=>(const BodyPair&, const BodyPair&) = default;
};

struct DistanceRequest {
  BodyPair pair;
  bool signed_distance = true;  ///< false: a penetrating pair gives 0 without its depth
};

/// Which broadphase proposes the pairs: Bullet's dynamic tree (the default), or FCL's own
/// (DynamicAABBTreeCollisionManager), kept to compare the two.
enum class BroadphaseKind { Bullet, Fcl };

class CollisionWorld {
 public:
  /// Bodies in this order: each robot's link pieces (robot by robot, in RobotModel::links
  /// order), the objects, then the floor when Cell::floor_z is set. Robots stand at their zero
  /// joints clamped into range with the gripper closed, objects at their initial poses, until
  /// the first update(). Throws InputError for geometry it cannot use (a mesh file that does
  /// not read, a primitive of size zero).
  explicit CollisionWorld(const Cell& cell, BroadphaseKind broadphase = BroadphaseKind::Bullet);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  int size() const { return static_cast<int>(bodies_.size()); }
  const Body& body(int i) const { return bodies_.at(static_cast<size_t>(i)); }
  const std::vector<Body>& bodies() const { return bodies_; }
  /// The body named `name`, or -1.
  int find(std::string_view name) const;

  /// Moves every body to the state: robot links from State::robots[i].frames and the
  /// gripper opening `grip` (geometryPose), objects from State::X_SO.
  void update(const State& state);

  /// Body i's axis-aligned bounding box in {S} at its current pose.
  Eigen::AlignedBox3d bounds(int i) const;

  /// The pairs, sorted, whose bounding boxes come within `margin` mm of each other (Bullet's
  /// dynamic-tree broadphase): a superset of the pairs closer than `margin`. Pairs of two
  /// static bodies are never proposed.
  std::vector<BodyPair> candidatePairs(double margin);

  /// The exact distance of a pair with its nearest points in {S} (distance.hpp): p_A on
  /// body pair.a, p_B on body pair.b.
  DistanceResult distance(const DistanceRequest& request) const;

 private:
  struct Broadphase;
  struct FclBroadphase;
  std::vector<BodyPair> overlapping(const std::vector<Eigen::AlignedBox3d>& grown);
  std::vector<Body> bodies_;
  std::vector<LinkGeometry> links_;  ///< per body: its link piece (robot links only)
  std::unique_ptr<Broadphase> broadphase_;
  std::unique_ptr<FclBroadphase> fcl_broadphase_;
};

}  // namespace olp::collision
