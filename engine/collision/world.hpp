#pragma once
// The broadphase over a collision model (model.hpp): Bullet's dynamic tree proposes the pairs
// that may be close at given poses; the model measures them exactly (distance.hpp). The
// world keeps no poses between calls: each query is told where the bodies are.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "engine/collision/model.hpp"

namespace olp::collision {

class CollisionWorld {
 public:
  /// A broadphase over `model`, which must outlive the world.
  explicit CollisionWorld(const CollisionModel& model);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  const CollisionModel& model() const { return *model_; }

  /// The pairs, sorted, whose bounding boxes at poses `X_SG` come within `margin` mm of each
  /// other: a superset of the pairs closer than `margin`. Pairs of two static bodies are never
  /// proposed. (The tree is kept between calls to make the next query cheap; it is not
  /// thread-safe: one world per thread.)
  std::vector<BodyPair> candidatePairs(const BodyPoses& X_SG, double margin);

 private:
  struct Broadphase;
  const CollisionModel* model_;
  std::unique_ptr<Broadphase> broadphase_;
};

/// Body i's axis-aligned bounding box in {S} at pose X_SG.
inline Eigen::AlignedBox3d bodyBounds(const Body& b, const Pose& X_SG) {
  return b.geometry.bounds(X_SG);
}

}  // namespace olp::collision
