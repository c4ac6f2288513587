#include "fcl_broadphase.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>

#include "engine/collision/world.hpp"

namespace olp::bench {

namespace {
// A collision object whose bounding box is set from outside (FCL computes it from the
// geometry otherwise).
struct Proxy : fcl::CollisionObjectd {
  explicit Proxy(const std::shared_ptr<fcl::CollisionGeometryd>& g) : fcl::CollisionObjectd(g) {}
  void setBox(const Eigen::AlignedBox3d& b) { aabb = fcl::AABBd(b.min(), b.max()); }
};
}  // namespace

struct FclBroadphase::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> unit = std::make_shared<fcl::Boxd>(1, 1, 1);
  std::vector<std::unique_ptr<Proxy>> proxies;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  bool registered = false;
};

FclBroadphase::FclBroadphase(const collision::CollisionModel& model)
    : model_(&model), impl_(std::make_unique<Impl>()) {}
FclBroadphase::~FclBroadphase() = default;

std::vector<collision::BodyPair> FclBroadphase::candidatePairs(const collision::BodyPoses& X_SG,
                                                               double margin) {
  const double grow = margin / 2 + 1e-9 * (1 + margin);
  std::vector<Eigen::AlignedBox3d> grown(X_SG.size());
  for (size_t i = 0; i < X_SG.size(); ++i) {
    Eigen::AlignedBox3d box = collision::bodyBounds(model_->body(static_cast<int>(i)), X_SG[i]);
    box.min().array() -= grow;
    box.max().array() += grow;
    grown[i] = box;
  }
  Impl& f = *impl_;
  if (!f.registered) {
    std::vector<fcl::CollisionObjectd*> all;
    for (size_t i = 0; i < grown.size(); ++i) {
      f.proxies.push_back(std::make_unique<Proxy>(f.unit));
      f.proxies.back()->setUserData(reinterpret_cast<void*>(i));
      f.proxies.back()->setBox(grown[i]);
      all.push_back(f.proxies.back().get());
    }
    f.manager.registerObjects(all);
    f.manager.setup();
    f.registered = true;
  } else {
    for (size_t i = 0; i < grown.size(); ++i) f.proxies[i]->setBox(grown[i]);
    f.manager.update();
  }
  std::vector<collision::BodyPair> pairs;
  auto keep = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    if (model_->body(a).is_static && model_->body(b).is_static) return;
    if (!grown[static_cast<size_t>(a)].intersects(grown[static_cast<size_t>(b)])) return;
    pairs.push_back({a, b});
  };
  using Keep = decltype(keep);
  f.manager.collide(&keep, [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* d) {
    (*static_cast<Keep*>(d))(static_cast<int>(reinterpret_cast<size_t>(o1->getUserData())),
                             static_cast<int>(reinterpret_cast<size_t>(o2->getUserData())));
    return false;  // keep going
  });
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace olp::bench
