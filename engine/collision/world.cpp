#include "engine/collision/world.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btEmptyShape.h>

#include <algorithm>
#include <stdexcept>

namespace olp::collision {

namespace {

btVector3 bt(const Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}

}  // namespace

// Bullet's collision world serves only as the container of the broadphase: each body is a
// collision object without a shape whose bounding box we set ourselves (bounds grown by the
// margin), so that the dynamic tree proposes the pairs and FCL measures them.
struct CollisionWorld::Broadphase {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase tree;
  btCollisionWorld world{&dispatcher, &tree, &config};
  btEmptyShape empty;
  std::vector<std::unique_ptr<btCollisionObject>> objects;

  ~Broadphase() {
    for (auto& o : objects) world.removeCollisionObject(o.get());
  }
};

CollisionWorld::CollisionWorld(const CollisionModel& model)
    : model_(&model), broadphase_(std::make_unique<Broadphase>()) {
  // Static bodies are in the static group and do not look at each other.
  for (int i = 0; i < model.size(); ++i) {
    auto o = std::make_unique<btCollisionObject>();
    o->setCollisionShape(&broadphase_->empty);
    o->setUserIndex(i);
    const bool st = model.body(i).is_static;
    if (st) o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    const int group = st ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter;
    const int mask = st ? (btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter)
                        : btBroadphaseProxy::AllFilter;
    broadphase_->world.addCollisionObject(o.get(), group, mask);
    broadphase_->objects.push_back(std::move(o));
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

std::vector<BodyPair> CollisionWorld::candidatePairs(const BodyPoses& X_SG, double margin) {
  if (!(margin >= 0)) throw std::invalid_argument("collision: a negative broadphase margin");
  if (X_SG.size() != static_cast<size_t>(model_->size()))
    throw std::invalid_argument("collision: one pose per body expected");
  // Each box grows by half the margin (and a hair, so that a gap of exactly `margin` is
  // kept): two boxes then overlap when their gap is below the margin.
  const double grow = margin / 2 + 1e-9 * (1 + margin);
  std::vector<Eigen::AlignedBox3d> grown(X_SG.size());
  for (size_t i = 0; i < X_SG.size(); ++i) {
    Eigen::AlignedBox3d box = bodyBounds(model_->body(static_cast<int>(i)), X_SG[i]);
    box.min().array() -= grow;
    box.max().array() += grow;
    grown[i] = box;
  }
  btBroadphaseInterface* tree = &broadphase_->tree;
  for (size_t i = 0; i < grown.size(); ++i)
    tree->setAabb(broadphase_->objects[i]->getBroadphaseHandle(), bt(grown[i].min()),
                  bt(grown[i].max()), &broadphase_->dispatcher);
  tree->calculateOverlappingPairs(&broadphase_->dispatcher);

  // The tree keeps pairs of fattened boxes and drops stale ones gradually; keep only the
  // pairs whose grown boxes overlap now.
  std::vector<BodyPair> pairs;
  const btBroadphasePairArray& found = tree->getOverlappingPairCache()->getOverlappingPairArray();
  for (int k = 0; k < found.size(); ++k) {
    const auto* o0 = static_cast<const btCollisionObject*>(found[k].m_pProxy0->m_clientObject);
    const auto* o1 = static_cast<const btCollisionObject*>(found[k].m_pProxy1->m_clientObject);
    int a = o0->getUserIndex(), b = o1->getUserIndex();
    if (a > b) std::swap(a, b);
    if (model_->body(a).is_static && model_->body(b).is_static) continue;
    if (!grown[static_cast<size_t>(a)].intersects(grown[static_cast<size_t>(b)])) continue;
    pairs.push_back({a, b});
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace olp::collision
