#pragma once
// FCL's own broadphase (DynamicAABBTreeCollisionManager) over a collision model, kept to
// compare with the Bullet tree the engine uses. The same contract as
// CollisionWorld::candidatePairs: the sorted pairs whose boxes come within the margin.

#include <memory>
#include <vector>

#include "engine/collision/model.hpp"

namespace olp::bench {

class FclBroadphase {
 public:
  explicit FclBroadphase(const collision::CollisionModel& model);
  ~FclBroadphase();
  std::vector<collision::BodyPair> candidatePairs(const collision::BodyPoses& X_SG, double margin);

 private:
  struct Impl;
  const collision::CollisionModel* model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace olp::bench
