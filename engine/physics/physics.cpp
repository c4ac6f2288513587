#include "engine/physics/physics.hpp"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>

#include "engine/core/error.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/geometry/primitive_fit.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/contact/expected.hpp"

namespace olp::physics {

double tiltBetween(const Pose& a, const Pose& b) {
  const double c = std::clamp(a.linear().col(2).dot(b.linear().col(2)), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

namespace {

// Bullet simulates in metres: its contact tolerances and margins are tuned for bodies of
// 0.05 - 10 units, and the cell's parts are 10 - 500 mm, so lengths are scaled by 1e-3 at
// this boundary (masses stay in kg, gravity is 9.81 m/s^2).
constexpr double kM = 1e-3;
constexpr double kMargin = 0.0002;  // m: collision margin; boxes and cylinders keep their size
/// A mesh hull shrinks by the margin, by at most this fraction of its inner radius (Bullet).
constexpr double kHullShrinkClamp = 0.25;
constexpr double kGravity = 9.81;  // m/s^2, along -z
/// Iterations of Bullet's constraint solver per step, at most ...
constexpr int kSolverIterations = 30;
/// ... and fewer once an iteration corrects the impulses by less than this (the sum of their
/// squares, (N s)^2: a correction of 1e-8 N s, a hundred-thousandth of the impulse that holds
/// a 40 g part against gravity over a step), as resting contacts do after a few. Larger ones
/// let a tall stack creep (Physics.TallStackOfPlatesStands: 0.9 mm in 30 s at 1e-12).
constexpr double kSolverResidual = 1e-16;
/// Contact manifolds and collision algorithms Bullet keeps ready (it allocates more when a
/// cell needs them); its default of 4096 each costs milliseconds to set up per run.
constexpr int kPoolSize = 256;
/// s: two times closer than this are one moment (a sum of steps reaching a duration).
constexpr double kTimeSlack = 1e-12;
/// m (1e-7 mm): a correction shorter than this ends moving a part out of its support.
constexpr double kLeastCorrection = 1e-10;
/// m (0.01 mm): how deep the robot or a held part may reach into a part at rest, and how far it
/// may slide along it or draw away from beneath it, without waking it.
constexpr double kWakeDepth = 1e-5;
/// m (0.05 mm): a kinematic body nearer than this to a part touches it (it may drag it along or
/// hold it up).
constexpr double kTouchGap = 5e-5;
/// Steps between two progress reports (one simulated second at the default step).
constexpr long kProgressSteps = 480;

enum Group : int { kStatic = 1, kDynamic = 2, kKinematic = 4 };
constexpr int kStaticMask = kDynamic, kDynamicMask = kStatic | kDynamic | kKinematic,
              kKinematicMask = kDynamic;
constexpr int kRobotTag = -1, kStaticTag = -2;

btTransform toBt(const Pose& X) {
  const Eigen::Matrix3d R = X.linear();
  const Vec3 p = X.translation() * kM;
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                 R(2, 1), R(2, 2)),
                     btVector3(p.x(), p.y(), p.z()));
}

Pose fromBt(const btTransform& T) {
  Pose X = Pose::Identity();
  const btMatrix3x3& B = T.getBasis();
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = B[i][j];
  X.linear() = R;
  X.translation() = Vec3(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z()) / kM;
  return X;
}

// A body: its shape, with the frame of the Bullet body (the centre of a primitive, the centre
// of a hull's bounding box) at X_OC (mm) in the shape's own frame.
struct Item {
  std::unique_ptr<btTriangleMesh> triangles;
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btDefaultMotionState> state;
  std::unique_ptr<btRigidBody> body;
  Pose X_OC = Pose::Identity();
  /// Where its motion is measured (drift, tilt, drop), in the shape's frame: a primitive's own
  /// frame; a mesh's fitted primitive's frame, or the centre of its bounding box's bottom face
  /// (the frame the same shape in primitives has, wherever the mesh's own frame lies).
  Pose X_OP = Pose::Identity();
  double volume = 0;  // mm^3
  double mass = 0;
  btVector3 inertia{0, 0, 0};
  bool in_world = false;
};

void makeShape(Item& it, const Shape& s, bool concave) {
  switch (s.kind) {
    case Shape::Kind::Box:
      it.shape = std::make_unique<btBoxShape>(btVector3(s.box.x(), s.box.y(), s.box.z()) * (0.5 * kM));
      it.X_OC = Eigen::Translation3d(0, 0, s.box.z() / 2);
      break;
    case Shape::Kind::Cylinder:
      it.shape = std::make_unique<btCylinderShapeZ>(
          btVector3(s.radius * kM, s.radius * kM, s.height * 0.5 * kM));
      it.X_OC = Eigen::Translation3d(0, 0, s.height / 2);
      break;
    case Shape::Kind::Sphere:
      it.shape = std::make_unique<btSphereShape>(s.radius * kM);
      it.X_OC = Eigen::Translation3d(shapeBounds(s).center());
      break;
    case Shape::Kind::Mesh: {
      const TriangleMesh m = shapeMesh(s);
      if (m.empty()) throw InputError("mesh " + s.describe() + " has no triangles");
      // A mesh that is a box or a cylinder is that primitive (the sweep measures it so too).
      if (const std::optional<FittedPrimitive> f = fitPrimitive(m)) {
        makeShape(it, f->shape, concave);
        it.X_OC = f->X_MP * it.X_OC;
        it.X_OP = f->X_MP;
        return;
      }
      // Static meshes may be concave (trays, fixtures); moving ones are their convex hull.
      const Eigen::AlignedBox3d bounds = meshBounds(m);
      const Vec3 c = bounds.center();
      it.X_OC = Eigen::Translation3d(c);
      it.X_OP = Eigen::Translation3d(c.x(), c.y(), bounds.min().z());
      it.volume = std::abs(shapeVolume(s, &m));
      auto v = [&](int i) {
        const Vec3 p = (m.vertices[static_cast<size_t>(i)] - c) * kM;
        return btVector3(p.x(), p.y(), p.z());
      };
      if (concave) {
        it.triangles = std::make_unique<btTriangleMesh>();
        for (const auto& t : m.triangles) it.triangles->addTriangle(v(t[0]), v(t[1]), v(t[2]));
        it.shape = std::make_unique<btBvhTriangleMeshShape>(it.triangles.get(), true);
      } else {
        // Bullet puts a hull's margin outside its points (a box's inside its size): the hull
        // is shrunk by the margin first, so that the part keeps its size and rests on its
        // faces, not a margin above them.
        std::vector<double> coords;
        coords.reserve(3 * m.vertices.size());
        for (size_t i = 0; i < m.vertices.size(); ++i) {
          const btVector3 p = v(static_cast<int>(i));
          coords.insert(coords.end(), {p.x(), p.y(), p.z()});
        }
        btConvexHullComputer shrunk;
        const double by =
            shrunk.compute(coords.data(), 3 * sizeof(double), static_cast<int>(m.vertices.size()),
                           kMargin, kHullShrinkClamp);
        auto hull = std::make_unique<btConvexHullShape>();
        if (by > 0 && shrunk.vertices.size() >= 4) {
          for (int i = 0; i < shrunk.vertices.size(); ++i) hull->addPoint(shrunk.vertices[i], false);
        } else {  // too thin to shrink: the points as they are
          for (size_t i = 0; i < m.vertices.size(); ++i) hull->addPoint(v(static_cast<int>(i)), false);
        }
        hull->recalcLocalAabb();
        it.shape = std::move(hull);
      }
      break;
    }
  }
  if (s.kind != Shape::Kind::Mesh) it.volume = shapeVolume(s);
  if (s.kind != Shape::Kind::Sphere) it.shape->setMargin(kMargin);
}

// The nearest points of a part at rest and a kinematic body: their distance (m, negative: how
// deep they overlap), the normal from the body towards the part, the body's point.
struct Gap {
  double distance;
  btVector3 normal, point;
};

class World {
 public:
  World(const Cell& cell, const PhysicsSettings& s, bool with_robot)
      : config_(poolInfo()), dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    world_.setGravity(btVector3(0, 0, -kGravity));
    world_.getSolverInfo().m_numIterations = kSolverIterations;
    world_.getSolverInfo().m_leastSquaresResidualThreshold = kSolverResidual;
    world_.getSolverInfo().m_solverMode |=
        SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
    (void)s;
    for (const Object& o : cell.objects) {
      auto it = std::make_unique<Item>();
      makeShape(*it, o.shape, o.physics.fixed);
      // Bullet multiplies the two bodies' coefficients; the square roots make two parts of
      // one friction combine to it (different ones to their geometric mean).
      const double mu = std::sqrt(o.physics.frictionOrDefault());
      if (!o.physics.fixed) {
        it->mass = o.physics.massFor(it->volume);
        it->shape->calculateLocalInertia(it->mass, it->inertia);
      }
      it->state = std::make_unique<btDefaultMotionState>(toBt(o.X_SO * it->X_OC));
      btRigidBody::btRigidBodyConstructionInfo info(0, it->state.get(), it->shape.get());
      info.m_friction = mu;
      info.m_restitution = 0;
      it->body = std::make_unique<btRigidBody>(info);
      // Tagged by its position in the cell, as every other part of the engine counts objects.
      it->body->setUserIndex(o.physics.fixed ? kStaticTag : static_cast<int>(objects_.size()));
      if (o.physics.fixed) add(*it, kStatic, kStaticMask);
      objects_.push_back(std::move(it));
    }
    if (cell.floor_z) {
      floor_ = std::make_unique<Item>();
      floor_->shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), *cell.floor_z * kM);
      floor_->state = std::make_unique<btDefaultMotionState>();
      btRigidBody::btRigidBodyConstructionInfo info(0, floor_->state.get(), floor_->shape.get());
      info.m_friction = std::sqrt(ObjectPhysics::kDefaultFriction);
      floor_->body = std::make_unique<btRigidBody>(info);
      floor_->body->setUserIndex(kStaticTag);
      add(*floor_, kStatic, kStaticMask);
    }
    if (!with_robot) return;
    for (size_t r = 0; r < cell.robots.size(); ++r) {
      const RobotModel& m = cell.robots[r].model;
      for (size_t l = 0; l < m.links.size(); ++l) {
        auto it = std::make_unique<Item>();
        makeShape(*it, m.links[l].shape, false);
        it->state = std::make_unique<btDefaultMotionState>();
        btRigidBody::btRigidBodyConstructionInfo info(0, it->state.get(), it->shape.get());
        info.m_friction = std::sqrt(ObjectPhysics::kDefaultFriction);
        it->body = std::make_unique<btRigidBody>(info);
        it->body->setUserIndex(kRobotTag);
        it->body->setCollisionFlags(it->body->getCollisionFlags() |
                                    btCollisionObject::CF_KINEMATIC_OBJECT);
        it->body->setActivationState(DISABLE_DEACTIVATION);
        if (r == 0) {
          links_.push_back({static_cast<int>(l), it.get()});
          if (m.links[l].frame == LinkGeometry::kToolFrame) hand_.push_back(it.get());
        }
        add(*it, kKinematic, kKinematicMask);
        robot_items_.push_back(std::move(it));
      }
    }
  }

  ~World() {
    for (auto& it : objects_) remove(*it);
    for (auto& it : robot_items_) remove(*it);
    if (floor_) remove(*floor_);
  }

  int objectCount() const { return static_cast<int>(objects_.size()); }
  /// Object i's frame where its motion is measured (Item::X_OP), for its pose X_SO.
  Pose measured(int i, const Pose& X_SO) const { return X_SO * objects_[static_cast<size_t>(i)]->X_OP; }
  Pose pose(int i) const {
    const Item& it = *objects_[static_cast<size_t>(i)];
    return fromBt(it.body->getWorldTransform()) * it.X_OC.inverse();
  }

  void makeDynamic(int i, const Pose& X_SO) {
    Item& it = *objects_[static_cast<size_t>(i)];
    remove(it);
    it.body->setCollisionFlags(it.body->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
    it.body->setMassProps(it.mass, it.inertia);
    it.body->updateInertiaTensor();
    place(it, X_SO);
    it.body->setLinearVelocity(btVector3(0, 0, 0));
    it.body->setAngularVelocity(btVector3(0, 0, 0));
    it.body->clearForces();
    it.body->forceActivationState(ACTIVE_TAG);
    it.body->setDeactivationTime(0);
    add(it, kDynamic, kDynamicMask);
  }

  void makeKinematic(int i) {
    Item& it = *objects_[static_cast<size_t>(i)];
    remove(it);
    it.body->setMassProps(0, btVector3(0, 0, 0));
    it.body->setCollisionFlags(it.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    it.body->setLinearVelocity(btVector3(0, 0, 0));
    it.body->setAngularVelocity(btVector3(0, 0, 0));
    it.body->forceActivationState(DISABLE_DEACTIVATION);
    add(it, kKinematic, kKinematicMask);
  }

  // Frozen: a static body where it lies, `X_SO`; it takes no part in the dynamics (it does not
  // creep, it costs nothing) until it is made dynamic again.
  void makeStatic(int i, const Pose& X_SO) {
    Item& it = *objects_[static_cast<size_t>(i)];
    remove(it);
    it.body->setCollisionFlags(it.body->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
    it.body->setMassProps(0, btVector3(0, 0, 0));
    it.body->setLinearVelocity(btVector3(0, 0, 0));
    it.body->setAngularVelocity(btVector3(0, 0, 0));
    place(it, X_SO);
    add(it, kStatic, kStaticMask);
  }

  // Object i's bounding box in {S} (Bullet's units).
  void objectBox(int i, btVector3& lo, btVector3& hi) const {
    const Item& it = *objects_[static_cast<size_t>(i)];
    it.shape->getAabb(it.body->getWorldTransform(), lo, hi);
  }
  // Object i's bounding box, were it at X_SO.
  void objectBoxAt(int i, const Pose& X_SO, btVector3& lo, btVector3& hi) const {
    const Item& it = *objects_[static_cast<size_t>(i)];
    it.shape->getAabb(toBt(X_SO * it.X_OC), lo, hi);
  }
  // The boxes of robot 1's links in state st, appended, and whether each is the hand's.
  void robotBoxes(const Cell& cell, const State& st, std::vector<std::pair<btVector3, btVector3>>& out,
                  std::vector<bool>* is_hand = nullptr) const {
    const RobotModel& m = cell.robots.front().model;
    for (const auto& [l, it] : links_) {
      btVector3 lo, hi;
      const Pose X = geometryPose(m.links[static_cast<size_t>(l)], st.robots[0].frames, st.robots[0].grip) *
                     it->X_OC;
      it->shape->getAabb(toBt(X), lo, hi);
      out.emplace_back(lo, hi);
      if (is_hand) is_hand->push_back(std::find(hand_.begin(), hand_.end(), it) != hand_.end());
    }
  }
  bool hasRobot() const { return !links_.empty(); }

  // A kinematic body that may move a part at rest: robot 1's k-th link (in the order of
  // robotBoxes), or a held object.
  struct Kinematic {
    int link = -1, object = -1;
  };
  // Where that body is (Bullet's frame of its shape) in state st.
  btTransform where(const Cell& cell, const State& st, Kinematic b) const {
    if (b.link >= 0) {
      const auto& [l, it] = links_[static_cast<size_t>(b.link)];
      return toBt(geometryPose(cell.robots.front().model.links[static_cast<size_t>(l)], st.robots[0].frames,
                               st.robots[0].grip) *
                  it->X_OC);
    }
    const Item& it = *objects_[static_cast<size_t>(b.object)];
    return toBt(st.X_SO[static_cast<size_t>(b.object)] * it.X_OC);
  }
  // The nearest points of object i where it lies and body b at T_b (Bullet's GJK, and its EPA
  // for a depth, margins included: the shapes the dynamics collide). Nothing where a shape is
  // not convex or GJK finds nothing.
  std::optional<Gap> gap(int i, Kinematic b, const btTransform& T_b) const {
    return gapAt(i, objects_[static_cast<size_t>(i)]->body->getWorldTransform(), b, T_b);
  }
  // The same with object i at X_SO.
  std::optional<Gap> gap(int i, const Pose& X_SO, Kinematic b, const btTransform& T_b) const {
    return gapAt(i, toBt(X_SO * objects_[static_cast<size_t>(i)]->X_OC), b, T_b);
  }
  std::optional<Gap> gapAt(int i, const btTransform& T_a, Kinematic b, const btTransform& T_b) const {
    const Item& a = *objects_[static_cast<size_t>(i)];
    const Item& m = b.link >= 0 ? *links_[static_cast<size_t>(b.link)].second : *objects_[static_cast<size_t>(b.object)];
    const auto* sa = dynamic_cast<const btConvexShape*>(a.shape.get());
    const auto* sb = dynamic_cast<const btConvexShape*>(m.shape.get());
    if (!sa || !sb) return std::nullopt;
    btVoronoiSimplexSolver simplex;
    btGjkEpaPenetrationDepthSolver epa;
    btGjkPairDetector gjk(sa, sb, &simplex, &epa);
    btDiscreteCollisionDetectorInterface::ClosestPointInput in;
    in.m_transformA = T_a;
    in.m_transformB = T_b;
    btPointCollector r;
    gjk.getClosestPoints(in, r, nullptr);
    if (!r.m_hasResult) return std::nullopt;
    return Gap{r.m_distance, r.m_normalOnBInWorld, r.m_pointInWorld};
  }
  btVector3 velocity(int i) const { return objects_[static_cast<size_t>(i)]->body->getLinearVelocity(); }
  bool moving(int i, double v, double w) const {
    const btRigidBody& b = *objects_[static_cast<size_t>(i)]->body;
    return b.getLinearVelocity().length() >= v || b.getAngularVelocity().length() >= w;
  }

  // Moves dynamic object i out of what it penetrates among the static bodies (the floor, the
  // fixed objects, frozen parts), along the contact normals: a body at rest sinks into its
  // support by the solver's slop, and a rest pose that is taken as a grasp must not.
  // Only a correction of at least `least` (m) is made, and none where the part lies deeper
  // than `most` in what it penetrates.
  void projectOut(int i, double least = kLeastCorrection,
                  double most = std::numeric_limits<double>::infinity()) {
    Item& it = *objects_[static_cast<size_t>(i)];
    const btCollisionObject* self = it.body.get();
    it.body->activate(true);  // a sleeping body's contacts with static ones are not refreshed
    for (int iter = 0; iter < 8; ++iter) {
      world_.performDiscreteCollisionDetection();
      btVector3 c(0, 0, 0);
      double deepest = 0;
      const int n = dispatcher_.getNumManifolds();
      for (int k = 0; k < n; ++k) {
        const btPersistentManifold* pm = dispatcher_.getManifoldByIndexInternal(k);
        const btCollisionObject* a = pm->getBody0();
        const btCollisionObject* b = pm->getBody1();
        if (a != self && b != self) continue;
        const btCollisionObject* other = a == self ? b : a;
        if (!other->getBroadphaseHandle() ||
            other->getBroadphaseHandle()->m_collisionFilterGroup != kStatic)
          continue;
        for (int p = 0; p < pm->getNumContacts(); ++p) {
          const btManifoldPoint& cp = pm->getContactPoint(p);
          if (cp.getDistance() >= 0) continue;
          deepest = std::max(deepest, -static_cast<double>(cp.getDistance()));
          // The normal points from body 1 towards body 0.
          const btVector3 dir = a == self ? cp.m_normalWorldOnB : -cp.m_normalWorldOnB;
          const btScalar need = -cp.getDistance() - c.dot(dir);
          if (need > 0) c += dir * need;
        }
      }
      if (c.length() < kLeastCorrection) break;
      if (iter == 0 && (c.length() < least || deepest > most)) break;
      btTransform T = it.body->getWorldTransform();
      T.setOrigin(T.getOrigin() + c);
      it.body->setWorldTransform(T);
      it.body->setInterpolationWorldTransform(T);
      it.state->setWorldTransform(T);
    }
  }

  // Where a kinematic object is at the end of the next step; `jump`: put it there now (after a
  // span not simulated).
  void moveObject(int i, const Pose& X_SO, bool jump = false) {
    Item& it = *objects_[static_cast<size_t>(i)];
    if (jump) place(it, X_SO);
    it.state->setWorldTransform(toBt(X_SO * it.X_OC));
  }

  // Robot 1's links at the end of the next step; other robots stand where they stand.
  // `jump`: put them there now (after a span not simulated).
  void moveRobot(const Cell& cell, const State& st, bool jump = false) {
    if (jump) placed_ = false;
    size_t k = 0;
    for (size_t r = 0; r < cell.robots.size(); ++r) {
      const RobotModel& m = cell.robots[r].model;
      for (size_t l = 0; l < m.links.size(); ++l, ++k) {
        Item& it = *robot_items_[k];
        const Pose X = geometryPose(m.links[l], st.robots[r].frames, st.robots[r].grip) *
                       it.X_OC;
        if (r == 0 || !placed_) {
          it.state->setWorldTransform(toBt(X));
          if (!placed_) it.body->setWorldTransform(toBt(X)), it.body->setInterpolationWorldTransform(toBt(X));
        }
      }
    }
    placed_ = true;
  }

  // The hand and fingers pass through object i while `on` (grasp approach, release retreat).
  void ignoreHand(int i, bool on) {
    Item& it = *objects_[static_cast<size_t>(i)];
    for (Item* h : hand_) h->body->setIgnoreCollisionCheck(it.body.get(), on);
    if (on && it.in_world) {
      // Drops contacts the pair may already have.
      const int g = it.body->getBroadphaseHandle()->m_collisionFilterGroup;
      const int m = it.body->getBroadphaseHandle()->m_collisionFilterMask;
      remove(it);
      add(it, g, m);
    }
  }

  void step(double dt) { world_.stepSimulation(dt, 0, dt); }

  // Whether every dynamic object moves slower than the thresholds (m/s, rad/s).
  bool quiet(double v, double w) const {
    for (const auto& it : objects_) {
      if (!it->in_world || it->body->isStaticOrKinematicObject()) continue;
      if (it->body->getLinearVelocity().length() >= v || it->body->getAngularVelocity().length() >= w)
        return false;
    }
    return true;
  }

  // For each object, what moving bodies touch it now: object indexes, kRobotTag for the robot.
  void touching(std::vector<std::set<int>>& out) {
    const int n = dispatcher_.getNumManifolds();
    for (int k = 0; k < n; ++k) {
      const btPersistentManifold* pm = dispatcher_.getManifoldByIndexInternal(k);
      if (pm->getNumContacts() == 0) continue;
      const int a = pm->getBody0()->getUserIndex(), b = pm->getBody1()->getUserIndex();
      if (a >= 0 && b != kStaticTag) out[static_cast<size_t>(a)].insert(b);
      if (b >= 0 && a != kStaticTag) out[static_cast<size_t>(b)].insert(a);
    }
  }

 private:
  void add(Item& it, int group, int mask) {
    world_.addRigidBody(it.body.get(), group, mask);
    it.in_world = true;
  }
  void remove(Item& it) {
    if (it.in_world) world_.removeRigidBody(it.body.get());
    it.in_world = false;
  }
  static void place(Item& it, const Pose& X_SO) {
    const btTransform T = toBt(X_SO * it.X_OC);
    it.body->setWorldTransform(T);
    it.body->setInterpolationWorldTransform(T);
    it.state->setWorldTransform(T);
  }

  static btDefaultCollisionConstructionInfo poolInfo() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = kPoolSize;
    info.m_defaultMaxCollisionAlgorithmPoolSize = kPoolSize;
    return info;
  }

  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::vector<std::unique_ptr<Item>> objects_;
  std::vector<std::unique_ptr<Item>> robot_items_;
  std::vector<std::pair<int, Item*>> links_;
  std::vector<Item*> hand_;
  std::unique_ptr<Item> floor_;
  bool placed_ = false;
};

}  // namespace

Outcome simulate(Motion& motion, double settle_mm, double settle_deg, const PhysicsSettings& s) {
  const Cell& cell = motion.cell();
  const Path& path = motion.path();
  const double T = path.cycleTime();
  const double dt = s.step;
  const double v_rest = s.rest_speed * kM, w_rest = s.rest_spin * M_PI / 180;
  World w(cell, s, s.robot);
  const int n = w.objectCount();
  Outcome out;

  // Grasps and releases in time order (a grasp before a release at the same moment).
  struct Event {
    double t;
    int kind;  // 0 grasp, 1 release
    int hold;
  };
  std::vector<Event> events;
  // The hand passes through a free part it approaches or leaves (expected contact, one rule).
  struct HandSpans {
    vet::HoldSpans spans;
    int object;
  };
  std::vector<HandSpans> ignore;
  for (size_t h = 0; h < motion.holds().size(); ++h) {
    const Hold& hd = motion.holds()[h];
    if (cell.objects[static_cast<size_t>(hd.object)].physics.fixed) continue;
    events.push_back({hd.t_grasp, 0, static_cast<int>(h)});
    ignore.push_back({vet::holdSpans(path, hd), hd.object});
    if (hd.release_point >= 0) events.push_back({hd.t_release, 1, static_cast<int>(h)});
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t != b.t ? a.t < b.t : a.kind < b.kind;
  });

  // Each free object is frozen (a static body where it lies: at rest, nothing moving near),
  // awake (dynamic), or held (kinematic, carried by the hand). The world is stepped only while
  // something is awake. A frozen part wakes when a falling or pushed part's box, grown by how
  // far it can go within the next tick, comes near it; and at the step in which the robot or
  // a held part would press into it, drag it or be drawn from under it (`moves`, below: a
  // kinematic body that only passes near it, or rests on it, cannot move it).
  enum class Mode { Fixed, Frozen, Awake, Held };
  const State st0 = motion.stateAt(0);
  std::vector<Pose> ref(static_cast<size_t>(n));
  std::vector<Mode> mode(static_cast<size_t>(n), Mode::Fixed);
  std::vector<bool> flagged(static_cast<size_t>(n), false), ignoring(static_cast<size_t>(n), false);
  std::vector<std::set<int>> touched(static_cast<size_t>(n));
  // Per part: its disturbance (index into out.disturbances) until it has come to rest.
  std::vector<int> restless(static_cast<size_t>(n), -1);
  // A disturbed part comes to rest at X_SO at time t: the finding says where, and the motion
  // has it there from then on.
  auto rests = [&](int i, const Pose& X_SO, double t, bool rested) {
    const size_t u = static_cast<size_t>(i);
    if (restless[u] < 0) return;
    Disturbance& d = out.disturbances[static_cast<size_t>(restless[u])];
    d.X_rest = X_SO;
    d.t_rest = t;
    d.rested = rested;
    restless[u] = -1;
    motion.setMovedPose(i, t, X_SO);
  };
  std::vector<std::pair<btVector3, btVector3>> frozen_box(static_cast<size_t>(n));
  int awake = 0;
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    ref[u] = st0.X_SO[u];
    if (cell.objects[u].physics.fixed) continue;
    // At the start every free part settles where the cell puts it (a part put in the air falls).
    w.makeDynamic(i, st0.X_SO[u]);
    mode[u] = Mode::Awake;
    ++awake;
  }
  if (s.robot) w.moveRobot(cell, st0);

  std::function<void(int)> watchFor;  // (below) what of the tick's movers may move a frozen part
  auto freeze = [&](int i, const Pose& X) {
    const size_t u = static_cast<size_t>(i);
    w.makeStatic(i, X);
    w.objectBox(i, frozen_box[u].first, frozen_box[u].second);
    mode[u] = Mode::Frozen;
    --awake;
    watchFor(i);
  };
  auto wake = [&](int i) {
    const size_t u = static_cast<size_t>(i);
    w.makeDynamic(i, w.pose(i));
    mode[u] = Mode::Awake;
    ++awake;
  };

  struct Active {
    Settled r;
    double quiet = 0;
  };
  std::vector<Active> active;
  auto settling = [&](int i) {
    for (const Active& a : active)
      if (a.r.object == i) return true;
    return false;
  };
  auto finish = [&](Active& a, double t, bool rested) {
    Settled& r = a.r;
    if (rested) w.projectOut(r.object);
    r.t_rest = t;
    r.rested = rested;
    r.X_rest = w.pose(r.object);
    const Pose P_release = w.measured(r.object, r.X_release), P_rest = w.measured(r.object, r.X_rest);
    r.drift = (P_rest.translation() - P_release.translation()).norm();
    r.tilt = tiltBetween(P_release, P_rest);
    r.drop = P_release.translation().z() - P_rest.translation().z();
    motion.setRestPose(r.hold, r.X_rest);
    ref[static_cast<size_t>(r.object)] = r.X_rest;
    flagged[static_cast<size_t>(r.object)] = false;
    touched[static_cast<size_t>(r.object)].clear();
    out.settled.push_back(r);
  };

  // What moves in [t0, t1]: robot 1's links and the held parts (their boxes at both ends,
  // grown by the margin), and the awake parts that still move (grown by how far they can go
  // in the tick). A frozen part that an awake part's box comes near is woken. One that the
  // robot's or a held part's box comes near (a kinematic body: it moves the part only through
  // their contact) is watched: each step measures their nearest points where the body is at
  // the step's end (`moves`, below). A held part does not count for itself.
  const int tick_steps = std::max(1, static_cast<int>(std::lround(s.tick / dt)));
  const double margin = s.wake_margin * kM;
  struct Mover {
    btVector3 lo, hi;
    int object;  // the part it is, or -1 for a robot link
    int link;    // robot 1's link (in robotBoxes' order), or -1 for a part
    bool hand;
    bool robot;  // the robot or what it holds
  };
  std::vector<Mover> movers;
  struct Watch {
    int part;  // the frozen part
    World::Kinematic body;
    bool hand;
  };
  std::vector<Watch> watch;
  // How far (m) each kinematic body has slid along or drawn away from a frozen part it
  // touches, since it first touched it: (part, link, object) -> m.
  std::map<std::tuple<int, int, int>, std::pair<double, double>> slid;  // (along, away)
  State st_a = st0;
  // Robot 1's link boxes at the start of the tick (those at the end of the one before).
  std::vector<std::pair<btVector3, btVector3>> boxes_a, boxes_b;
  std::vector<bool> hand;
  if (s.robot && w.hasRobot()) w.robotBoxes(cell, st_a, boxes_a, &hand);
  // Whether a mover's box stays farther than the margin from the box lo-hi.
  auto apart = [&](const Mover& m, const btVector3& lo, const btVector3& hi) {
    for (int d = 0; d < 3; ++d)
      if (m.lo[d] - margin > hi[d] || m.hi[d] + margin < lo[d]) return true;
    return false;
  };
  // The kinematic body a mover of the robot is: a link, or a held part.
  auto kinematic = [](const Mover& m) { return World::Kinematic{m.link, m.link >= 0 ? -1 : m.object}; };
  // Frozen part i watched (afresh: nothing slid yet) for the tick's links and held parts near it.
  watchFor = [&](int i) {
    watch.erase(std::remove_if(watch.begin(), watch.end(), [&](const Watch& wt) { return wt.part == i; }),
                watch.end());
    std::erase_if(slid, [&](const auto& kv) { return std::get<0>(kv.first) == i; });
    const size_t u = static_cast<size_t>(i);
    for (const Mover& m : movers)
      if (m.robot && m.object != i && !apart(m, frozen_box[u].first, frozen_box[u].second))
        watch.push_back({i, kinematic(m), m.hand});
  };
  auto wakeNear = [&](double t0, double t1) {
    const State st_b = motion.stateAt(t1);
    movers.clear();
    if (s.robot && w.hasRobot()) {
      boxes_b.clear();
      w.robotBoxes(cell, st_b, boxes_b);
      for (size_t k = 0; k < boxes_a.size(); ++k) {
        Mover m{boxes_a[k].first, boxes_a[k].second, -1, static_cast<int>(k), hand[k], true};
        m.lo.setMin(boxes_b[k].first);
        m.hi.setMax(boxes_b[k].second);
        movers.push_back(m);
      }
      boxes_a.swap(boxes_b);
    }
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      if (!st_a.held[u] && !st_b.held[u] && mode[u] != Mode::Held) continue;
      Mover m{{}, {}, i, -1, false, true};
      btVector3 lo2, hi2;
      w.objectBoxAt(i, st_a.X_SO[u], m.lo, m.hi);
      w.objectBoxAt(i, st_b.X_SO[u], lo2, hi2);
      m.lo.setMin(lo2);
      m.hi.setMax(hi2);
      movers.push_back(m);
    }
    const double tick = t1 - t0;
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      if (mode[u] != Mode::Awake || (!settling(i) && !w.moving(i, v_rest, w_rest))) continue;
      Mover m{{}, {}, i, -1, false, false};
      w.objectBox(i, m.lo, m.hi);
      const double reach = w.velocity(i).length() * tick + 0.5 * kGravity * tick * tick;
      m.lo -= btVector3(reach, reach, reach);
      m.hi += btVector3(reach, reach, reach);
      movers.push_back(m);
    }
    watch.clear();
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      if (mode[u] != Mode::Frozen) continue;
      for (const Mover& m : movers) {
        if (m.robot || m.object == i || apart(m, frozen_box[u].first, frozen_box[u].second)) continue;
        wake(i);
        break;
      }
      if (mode[u] == Mode::Frozen) watchFor(i);
    }
    st_a = st_b;
  };

  // Whether the hand passes through part i at time t (grasp approach, release retreat).
  auto handOn = [&](int i, double t) {
    for (const HandSpans& sp : ignore)
      if (sp.object == i && sp.spans.handOnFreePart(t)) return true;
    return false;
  };
  // How deep kinematic body b may press into a part at rest without moving it: a held part up
  // to the tolerance (interference within it is contact, as in the sweep), a link kWakeDepth.
  const double held_depth = std::max(kWakeDepth, s.tolerance * kM);
  auto pressDepth = [&](World::Kinematic b) { return b.object >= 0 ? held_depth : kWakeDepth; };
  // Whether the watched body would move its frozen part in the step from state s0 to s1: it
  // presses into it, deeper than pressDepth at the step's end or by the next step's end at
  // the step's pace (as Bullet pushes an awake part, one step ahead); or, since it first
  // touched it, it has slid along it in contact (dragging it) or drawn away beneath it (a
  // support taken away) by more than kWakeDepth in all; a held part sliding along it, by more
  // than the tolerance (set into it within the tolerance, it is in contact, and moves
  // along it as a program's rounding leaves it). Drawing away from above, or sliding while
  // drawing away, moves nothing.
  auto moves = [&](const Watch& wt, const State& s0, const State& s1) {
    const btTransform T0 = w.where(cell, s0, wt.body), T1 = w.where(cell, s1, wt.body);
    const std::optional<Gap> g = w.gap(wt.part, wt.body, T1);
    if (!g) return true;
    const btVector3 step = g->point - T0 * (T1.inverse() * g->point);  // its nearest point's
    const double towards = step.dot(g->normal);
    if (g->distance - std::max(towards, 0.0) < -pressDepth(wt.body)) return true;
    const auto key = std::make_tuple(wt.part, wt.body.link, wt.body.object);
    if (g->distance >= kTouchGap) {
      slid.erase(key);
      return false;
    }
    auto& [along, away] = slid[key];
    if (towards >= 0 && g->distance < kWakeDepth) along += (step - towards * g->normal).length();
    if (towards < 0 && g->normal.z() > 0) away -= towards;  // the part lies on it
    if (wt.body.object >= 0) return along > held_depth || away > kWakeDepth;
    return along + away > kWakeDepth;
  };
  // Whether a kinematic body of the tick (in state st) would press into part i put at X_SO:
  // a part the robot pushed less than `settle` is not put back at its reference pose into the
  // finger that pushed it.
  auto pressedAt = [&](int i, const Pose& X_SO, const State& st) {
    btVector3 lo, hi;
    w.objectBoxAt(i, X_SO, lo, hi);
    for (const Mover& m : movers) {
      if (!m.robot || m.object == i || (m.hand && handOn(i, st.t)) || apart(m, lo, hi)) continue;
      const World::Kinematic b = kinematic(m);
      const std::optional<Gap> g = w.gap(i, X_SO, b, w.where(cell, st, b));
      if (!g || g->distance < -pressDepth(b)) return true;
    }
    return false;
  };
  // The state at the end of the last step measured (the start of the next).
  std::optional<State> st_prev;
  double t_prev = -1;

  size_t e = 0;
  double quiet_all = 0;
  bool stale = true;  // the kinematic bodies lag behind: the last step simulated was not the last
  for (long k = 0;; ++k) {
    const double t_now = static_cast<double>(k) * dt;
    const double t_next = static_cast<double>(k + 1) * dt;
    // Past the cycle's end: on while a disturbed part still moves, up to max_settle.
    const bool moving_on = std::any_of(restless.begin(), restless.end(), [](int d) { return d >= 0; });
    if (t_next > T && e == events.size() && active.empty() &&
        (!moving_on || t_next > T + s.max_settle + kTimeSlack))
      break;
    if (s.progress && k % kProgressSteps == 0) s.progress(std::min(t_now, T), T);
    if (k % tick_steps == 0)
      wakeNear(std::min(t_now, T), std::min(static_cast<double>(k + tick_steps) * dt, T));
    while (e < events.size() && events[e].t <= t_next) {
      const Event& ev = events[e++];
      const Hold& hd = motion.holds()[static_cast<size_t>(ev.hold)];
      const size_t i = static_cast<size_t>(hd.object);
      if (ev.kind == 0) {
        for (size_t a = 0; a < active.size(); ++a)
          if (active[a].r.object == hd.object) {
            finish(active[a], ev.t, false);
            active.erase(active.begin() + static_cast<long>(a));
            break;
          }
        if (mode[i] == Mode::Awake) --awake;
        rests(hd.object, w.pose(hd.object), ev.t, false);  // grasped where it lies
        w.makeKinematic(hd.object);
        mode[i] = Mode::Held;
      } else {
        Active a;
        a.r.hold = ev.hold;
        a.r.object = hd.object;
        a.r.t_release = ev.t;
        a.r.X_release = motion.objectPose(hd.object, ev.t);
        w.makeDynamic(hd.object, a.r.X_release);
        // Set into its supports within the tolerance: lifted out along their normals, never
        // the supports pushed away (shallower interference is the solver's to resolve).
        if (s.tolerance > 0) w.projectOut(hd.object, kWakeDepth, held_depth);
        ignoring[i] = false;
        mode[i] = Mode::Awake;
        ++awake;
        active.push_back(a);
      }
    }
    const double tc = std::min(t_next, T);
    const double t0 = std::min(t_now, T);
    // Where the robot and what it holds are at the end of the step: one kinematics.
    std::optional<State> st_c;
    for (const Watch& wt : watch) {
      if (mode[static_cast<size_t>(wt.part)] != Mode::Frozen || (wt.hand && handOn(wt.part, tc))) continue;
      if (!st_c) st_c = motion.stateAt(tc);
      if (!st_prev || t_prev != t0) st_prev = motion.stateAt(t0);
      t_prev = t0;
      if (moves(wt, *st_prev, *st_c)) wake(wt.part);
    }
    if (st_c) st_prev = st_c, t_prev = tc;
    if (awake == 0) {
      // Nothing can move: no step. The robot and what it holds are put where they are when
      // stepping starts again.
      stale = true;
      continue;
    }
    if (!st_c) st_c = motion.stateAt(tc), st_prev = st_c, t_prev = tc;
    // And, after a span not stepped, at its start.
    const State st_0 = stale ? motion.stateAt(t0) : State{};
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      const bool on = handOn(i, tc);
      if (s.robot && on != ignoring[u]) w.ignoreHand(i, on), ignoring[u] = on;
      if (mode[u] == Mode::Held) {
        if (stale) w.moveObject(i, st_0.X_SO[u], true);
        w.moveObject(i, st_c->X_SO[u]);
      }
    }
    if (s.robot) {
      if (stale) w.moveRobot(cell, st_0, true);
      w.moveRobot(cell, *st_c);
    }
    stale = false;
    w.step(dt);
    ++out.steps;
    w.touching(touched);

    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      if (mode[u] != Mode::Awake || flagged[u] || settling(i)) continue;
      const Pose X = w.pose(i);
      const Pose P = w.measured(i, X), P_ref = w.measured(i, ref[u]);
      const double drift = (P.translation() - P_ref.translation()).norm();
      const double tilt = tiltBetween(P_ref, P);
      if (drift > settle_mm || tilt > settle_deg) {
        flagged[u] = true;
        Disturbance d;
        d.object = i;
        d.t = t_next;
        d.drift = drift;
        d.tilt = tilt;
        d.by.assign(touched[u].begin(), touched[u].end());
        restless[u] = static_cast<int>(out.disturbances.size());
        out.disturbances.push_back(d);
      }
    }
    for (int i = 0; i < n; ++i)
      if (mode[static_cast<size_t>(i)] == Mode::Held) touched[static_cast<size_t>(i)].clear();

    const bool still = w.quiet(v_rest, w_rest);
    quiet_all = still ? quiet_all + dt : 0;
    std::vector<Active> done;
    for (size_t a = 0; a < active.size();) {
      active[a].quiet = still ? active[a].quiet + dt : 0;
      const bool rested = active[a].quiet >= s.rest_time - kTimeSlack;
      if (rested || t_next - active[a].r.t_release >= s.max_settle - kTimeSlack) {
        done.push_back(active[a]);
        active.erase(active.begin() + static_cast<long>(a));
      } else {
        ++a;
      }
    }
    const bool at_rest = quiet_all >= s.rest_time - kTimeSlack && active.empty();
    if (at_rest) {
      // Everything at rest: each part freezes where it lies, one that was not disturbed back at
      // its reference pose (where the motion has it) unless the robot would press into it
      // there; the robot wakes it again where it would move it.
      quiet_all = 0;
      for (int i = 0; i < n; ++i) {
        const size_t u = static_cast<size_t>(i);
        if (mode[u] == Mode::Awake && !std::any_of(done.begin(), done.end(), [&](const Active& a) {
              return a.r.object == i;
            })) {
          if (flagged[u]) rests(i, w.pose(i), t_next, true);
          freeze(i, flagged[u] || pressedAt(i, ref[u], *st_c) ? w.pose(i) : ref[u]);
        }
      }
    }
    // The parts that came to rest, lowest first: each is moved out of what it rests on (frozen
    // by now) and frozen in turn.
    std::stable_sort(done.begin(), done.end(), [&](const Active& a, const Active& b) {
      return w.pose(a.r.object).translation().z() < w.pose(b.r.object).translation().z();
    });
    for (Active& a : done) {
      const bool rested = a.quiet >= s.rest_time - kTimeSlack;
      finish(a, t_next, rested);
      if (rested && at_rest) freeze(a.r.object, a.r.X_rest);
    }
  }
  // Disturbed parts that still moved when the settle ran out: where they were then.
  for (int i = 0; i < n; ++i)
    if (restless[static_cast<size_t>(i)] >= 0) rests(i, w.pose(i), std::max(T, out.disturbances[static_cast<size_t>(restless[static_cast<size_t>(i)])].t), false);
  return out;
}

std::vector<Pose> settleObjects(const Cell& cell, const std::vector<Pose>& X_SO,
                                const PhysicsSettings& s) {
  World w(cell, s, false);
  const int n = w.objectCount();
  for (int i = 0; i < n; ++i)
    if (!cell.objects[static_cast<size_t>(i)].physics.fixed) w.makeDynamic(i, X_SO.at(static_cast<size_t>(i)));
  const double v_rest = s.rest_speed * kM, w_rest = s.rest_spin * M_PI / 180;
  double quiet = 0;
  for (long k = 0; static_cast<double>(k) * s.step < s.max_settle - kTimeSlack; ++k) {
    w.step(s.step);
    quiet = w.quiet(v_rest, w_rest) ? quiet + s.step : 0;
    if (quiet >= s.rest_time - kTimeSlack) break;
  }
  std::vector<Pose> out(X_SO);
  for (int i = 0; i < n; ++i)
    if (!cell.objects[static_cast<size_t>(i)].physics.fixed) out[static_cast<size_t>(i)] = w.pose(i);
  return out;
}

}  // namespace olp::physics
