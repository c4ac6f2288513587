#include "engine/collision/world.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btEmptyShape.h>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <stdexcept>

#include "engine/robot/kinematics.hpp"

namespace olp::collision {

namespace {

btVector3 bt(const Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}

// Where a robot stands before the first update(): zero joints clamped into their ranges.
JointVector restJoints(const RobotModel& m) {
  JointVector q(m.dof());
  for (int j = 0; j < m.dof(); ++j) {
    const Joint& jt = m.joints[static_cast<size_t>(j)];
    q[j] = std::clamp(0.0, jt.min, jt.max);
  }
  return q;
}

}  // namespace

// Bullet's collision world serves only as the container of the broadphase: each body is a
// collision object without a shape whose bounding box we set ourselves (bounds() grown by
// the margin), so that the dynamic tree proposes the pairs and FCL measures them.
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

// FCL's dynamic AABB tree over proxies whose boxes we set ourselves, as for Bullet.
struct CollisionWorld::FclBroadphase {
  // A collision object whose bounding box is set from outside (FCL computes it from the
  // geometry otherwise).
  struct Proxy : fcl::CollisionObjectd {
    explicit Proxy(const std::shared_ptr<fcl::CollisionGeometryd>& g) : fcl::CollisionObjectd(g) {}
    void setBox(const Eigen::AlignedBox3d& b) {
      aabb = fcl::AABBd(b.min(), b.max());
    }
  };
  std::shared_ptr<fcl::CollisionGeometryd> unit = std::make_shared<fcl::Boxd>(1, 1, 1);
  std::vector<std::unique_ptr<Proxy>> proxies;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  bool registered = false;
};

CollisionWorld::CollisionWorld(const Cell& cell, BroadphaseKind kind)
    : broadphase_(std::make_unique<Broadphase>()) {
  if (kind == BroadphaseKind::Fcl) fcl_broadphase_ = std::make_unique<FclBroadphase>();
  for (size_t r = 0; r < cell.robots.size(); ++r) {
    const RobotInstance& robot = cell.robots[r];
    const FkFrames frames =
        forwardKinematics(robot.model, restJoints(robot.model), robot.X_SB, robot.X_WT);
    for (size_t l = 0; l < robot.model.links.size(); ++l) {
      const LinkGeometry& g = robot.model.links[l];
      bodies_.push_back(Body{.name = robot.model.bodyName(g),
                             .kind = BodyKind::RobotLink,
                             .robot = static_cast<int>(r),
                             .link = static_cast<int>(l),
                             .object = -1,
                             .is_static = g.frame == 0,
                             .geometry = Geometry::fromShape(g.shape),
                             .X_SG = geometryPose(g, frames, 0.0)});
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
                           .geometry = Geometry::fromShape(o.shape),
                           .X_SG = o.X_SO});
    links_.emplace_back();
  }
  if (cell.floor_z) {
    bodies_.push_back(Body{.name = "floor",
                           .kind = BodyKind::Floor,
                           .robot = -1,
                           .link = -1,
                           .object = -1,
                           .is_static = true,
                           .geometry = Geometry::halfSpace(),
                           .X_SG = Pose(Eigen::Translation3d(0, 0, *cell.floor_z))});
    links_.emplace_back();
  }

  // Static bodies are in the static group and do not look at each other.
  for (size_t i = 0; i < bodies_.size(); ++i) {
    auto o = std::make_unique<btCollisionObject>();
    o->setCollisionShape(&broadphase_->empty);
    o->setUserIndex(static_cast<int>(i));
    const bool st = bodies_[i].is_static;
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

int CollisionWorld::find(std::string_view name) const {
  for (size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].name == name) return static_cast<int>(i);
  return -1;
}

void CollisionWorld::update(const State& state) {
  for (Body& b : bodies_) {
    switch (b.kind) {
      case BodyKind::RobotLink: {
        if (static_cast<size_t>(b.robot) >= state.robots.size())
          throw std::invalid_argument("collision: the state has no robot " +
                                      std::to_string(b.robot));
        const RobotState& rs = state.robots[static_cast<size_t>(b.robot)];
        b.X_SG = geometryPose(links_[static_cast<size_t>(&b - bodies_.data())], rs.frames, rs.grip);
        break;
      }
      case BodyKind::Object:
        if (static_cast<size_t>(b.object) >= state.X_SO.size())
          throw std::invalid_argument("collision: the state has no object " +
                                      std::to_string(b.object));
        b.X_SG = state.X_SO[static_cast<size_t>(b.object)];
        break;
      case BodyKind::Floor:
        break;
    }
  }
}

Eigen::AlignedBox3d CollisionWorld::bounds(int i) const {
  const Body& b = body(i);
  return b.geometry.bounds(b.X_SG);
}

std::vector<BodyPair> CollisionWorld::candidatePairs(double margin) {
  if (!(margin >= 0)) throw std::invalid_argument("collision: a negative broadphase margin");
  // Each box grows by half the margin (and a hair, so that a gap of exactly `margin` is
  // kept): two boxes then overlap when their gap is below the margin.
  const double grow = margin / 2 + 1e-9 * (1 + margin);
  std::vector<Eigen::AlignedBox3d> grown(bodies_.size());
  for (size_t i = 0; i < bodies_.size(); ++i) {
    Eigen::AlignedBox3d box = bounds(static_cast<int>(i));
    box.min().array() -= grow;
    box.max().array() += grow;
    grown[i] = box;
  }
  std::vector<BodyPair> pairs = overlapping(grown);
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

std::vector<BodyPair> CollisionWorld::overlapping(const std::vector<Eigen::AlignedBox3d>& grown) {
  std::vector<BodyPair> pairs;
  auto keep = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    if (bodies_[static_cast<size_t>(a)].is_static && bodies_[static_cast<size_t>(b)].is_static)
      return;
    if (!grown[static_cast<size_t>(a)].intersects(grown[static_cast<size_t>(b)])) return;
    pairs.push_back({a, b});
  };
  if (fcl_broadphase_) {
    FclBroadphase& f = *fcl_broadphase_;
    if (!f.registered) {
      std::vector<fcl::CollisionObjectd*> all;
      for (size_t i = 0; i < bodies_.size(); ++i) {
        f.proxies.push_back(std::make_unique<FclBroadphase::Proxy>(f.unit));
        f.proxies.back()->setUserData(reinterpret_cast<void*>(i));
        f.proxies.back()->setBox(grown[i]);
        all.push_back(f.proxies.back().get());
      }
      f.manager.registerObjects(all);
      f.manager.setup();
      f.registered = true;
    } else {
      for (size_t i = 0; i < bodies_.size(); ++i) f.proxies[i]->setBox(grown[i]);
      f.manager.update();
    }
    using Keep = decltype(keep);
    f.manager.collide(&keep, [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* d) {
      auto* k = static_cast<Keep*>(d);
      (*k)(static_cast<int>(reinterpret_cast<size_t>(o1->getUserData())),
           static_cast<int>(reinterpret_cast<size_t>(o2->getUserData())));
      return false;  // keep going
    });
    return pairs;
  }
  btBroadphaseInterface* tree = &broadphase_->tree;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const Eigen::AlignedBox3d& box = grown[i];
    tree->setAabb(broadphase_->objects[i]->getBroadphaseHandle(), bt(box.min()), bt(box.max()),
                  &broadphase_->dispatcher);
  }
  tree->calculateOverlappingPairs(&broadphase_->dispatcher);

  // The tree keeps pairs of fattened boxes and drops stale ones gradually; keep only the
  // pairs whose grown boxes overlap now.
  const btBroadphasePairArray& found = tree->getOverlappingPairCache()->getOverlappingPairArray();
  for (int k = 0; k < found.size(); ++k) {
    const auto* o0 = static_cast<const btCollisionObject*>(found[k].m_pProxy0->m_clientObject);
    const auto* o1 = static_cast<const btCollisionObject*>(found[k].m_pProxy1->m_clientObject);
    keep(o0->getUserIndex(), o1->getUserIndex());
  }
  return pairs;
}

DistanceResult CollisionWorld::distance(const DistanceRequest& request) const {
  const Body& a = body(request.pair.a);
  const Body& b = body(request.pair.b);
  return collision::distance(a.geometry, a.X_SG, b.geometry, b.X_SG, request.signed_distance);
}

}  // namespace olp::collision
