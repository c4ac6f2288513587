#pragma once
// The dynamics world the settler steps (docs/vetting.md, Physics): the cell's objects, the floor
// and robot 1's links as Bullet bodies, in metres. Internal to engine/physics: its Bullet types
// go no further.

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/cell/state.hpp"
#include "engine/physics/physics.hpp"
#include "engine/robot/kinematics.hpp"

namespace olp::physics {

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
/// Statics (restOnSupports): a face tilted at most this much (rad, 1 deg) from its support may be
/// set flat on it; ...
constexpr double kStaticsTilt = M_PI / 180;
/// ... its samples a side (a grid over a box's face, a polar one over a cylinder's end) ...
constexpr int kStaticsSamples = 5;
/// ... spread over this fraction of it ...
constexpr double kStaticsInset = 0.999;
/// ... those that lie this near (m, 0.01 mm) to the highest support beneath it support it ...
constexpr double kStaticsBand = 1e-5;
/// ... and its centre of mass lies within their hull by this fraction of the face's least width,
constexpr double kStaticsMarginFraction = 0.1;
/// at least this much (m, 1 mm).
constexpr double kStaticsMargin = 1e-3;
/// Steps between two progress reports (one simulated second at the default step).
constexpr long kProgressSteps = 480;

enum Group : int { kStatic = 1, kDynamic = 2, kKinematic = 4 };
constexpr int kStaticMask = kDynamic, kDynamicMask = kStatic | kDynamic | kKinematic,
              kKinematicMask = kDynamic;
constexpr int kRobotTag = -1, kStaticTag = -2;

/// A pose in {S} (mm) as Bullet's transform (m), and back.
btTransform toBt(const Pose& X);
Pose fromBt(const btTransform& T);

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

/// Whether point p lies inside the convex hull of `points` (in the plane) by at least `margin`.
bool insideBy(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p, double margin);

/// Fills `it` with the Bullet shape of `s` (a mesh that is a box or a cylinder as that
/// primitive; a moving mesh as its convex hull, a `concave` one as its triangles).
void makeShape(Item& it, const Shape& s, bool concave);

// The nearest points of a part at rest and a kinematic body: their distance (m, negative: how
// deep they overlap), the normal from the body towards the part, the body's point.
struct Gap {
  double distance;
  btVector3 normal, point;
};

class World {
 public:
  World(const Cell& cell, const PhysicsSettings& s, bool with_robot)
      : config_(poolInfo()),
        dispatcher_(&config_),
        world_(&dispatcher_, &broadphase_, &solver_, &config_) {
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
  Pose measured(int i, const Pose& X_SO) const {
    return X_SO * objects_[static_cast<size_t>(i)]->X_OP;
  }
  Pose pose(int i) const {
    const Item& it = *objects_[static_cast<size_t>(i)];
    return fromBt(it.body->getWorldTransform()) * it.X_OC.inverse();
  }

  void makeDynamic(int i, const Pose& X_SO) {
    Item& it = *objects_[static_cast<size_t>(i)];
    remove(it);
    it.body->setCollisionFlags(it.body->getCollisionFlags() &
                               ~btCollisionObject::CF_KINEMATIC_OBJECT);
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
    it.body->setCollisionFlags(it.body->getCollisionFlags() |
                               btCollisionObject::CF_KINEMATIC_OBJECT);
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
    it.body->setCollisionFlags(it.body->getCollisionFlags() &
                               ~btCollisionObject::CF_KINEMATIC_OBJECT);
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
  void robotBoxes(const Cell& cell, const State& st,
                  std::vector<std::pair<btVector3, btVector3>>& out,
                  std::vector<bool>* is_hand = nullptr) const {
    const RobotModel& m = cell.robots.front().model;
    for (const auto& [l, it] : links_) {
      btVector3 lo, hi;
      const Pose X =
          geometryPose(m.links[static_cast<size_t>(l)], st.robots[0].frames, st.robots[0].grip) *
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
      return toBt(geometryPose(cell.robots.front().model.links[static_cast<size_t>(l)],
                               st.robots[0].frames, st.robots[0].grip) *
                  it->X_OC);
    }
    const Item& it = *objects_[static_cast<size_t>(b.object)];
    return toBt(st.X_SO[static_cast<size_t>(b.object)] * it.X_OC);
  }
  // Kinematic body b's bounding box at T_b (margins included), and the radius about its frame's
  // origin of a sphere that holds it.
  void kinematicBox(Kinematic b, const btTransform& T_b, btVector3& lo, btVector3& hi,
                    double& radius) const {
    const Item& m = b.link >= 0 ? *links_[static_cast<size_t>(b.link)].second
                                : *objects_[static_cast<size_t>(b.object)];
    m.shape->getAabb(T_b, lo, hi);
    btVector3 c;
    btScalar r;
    m.shape->getBoundingSphere(c, r);
    radius = c.length() + r;
  }
  // The nearest points of object i where it lies and body b at T_b (Bullet's GJK, and its EPA
  // for a depth, margins included: the shapes the dynamics collide). Nothing where a shape is
  // not convex or GJK finds nothing.
  std::optional<Gap> gap(int i, Kinematic b, const btTransform& T_b) const {
    return gapAt(i, objects_[static_cast<size_t>(i)]->body->getWorldTransform(), b, T_b);
  }
  // Where object i's collision shape lies (the transform gap() measures it at).
  const btTransform& shapeTransform(int i) const {
    return objects_[static_cast<size_t>(i)]->body->getWorldTransform();
  }
  // The same with object i at X_SO.
  std::optional<Gap> gap(int i, const Pose& X_SO, Kinematic b, const btTransform& T_b) const {
    return gapAt(i, toBt(X_SO * objects_[static_cast<size_t>(i)]->X_OC), b, T_b);
  }
  std::optional<Gap> gapAt(int i, const btTransform& T_a, Kinematic b,
                           const btTransform& T_b) const {
    const Item& a = *objects_[static_cast<size_t>(i)];
    const Item& m = b.link >= 0 ? *links_[static_cast<size_t>(b.link)].second
                                : *objects_[static_cast<size_t>(b.object)];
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
  btVector3 velocity(int i) const {
    return objects_[static_cast<size_t>(i)]->body->getLinearVelocity();
  }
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

  // Statics (docs/vetting.md, Physics): object i, a box or a cylinder at X_SO with a face
  // within kStaticsTilt of lying flat, set on the static bodies beneath that face (the floor,
  // the fixed objects, frozen parts) within `gap` (m) above or below it: turned to lie flat and
  // lowered or lifted onto the highest of them. Its support points are the face's samples
  // (kStaticsSamples a side) that rest on a level surface there; the centre of mass must lie
  // inside their convex hull by `margin_fraction` of the face's least width (at least
  // kStaticsMargin). Nothing static may reach into the part above `gap`. And set there, it must
  // reach no deeper than kStaticsBand into any body but the robot's and come no nearer than `clear`
  // (m) to a dynamic one. The pose where it rests; nothing (and the part left where it was) where
  // statics do not decide.
  std::optional<Pose> restOnSupports(int i, const Pose& X_SO, double gap, double clear,
                                     double margin_fraction = kStaticsMarginFraction) {
    Item& it = *objects_[static_cast<size_t>(i)];
    const Pose X_SC = X_SO * it.X_OC;
    const Eigen::Matrix3d R = X_SC.linear();
    const Vec3 p_C = X_SC.translation() * kM;
    // The face nearest to lying flat: its axis, outward normal and half thickness; the face's
    // two in-plane axes with their half extents (a cylinder: its radius on both).
    int axis = 2;
    bool round = false;
    btVector3 half;
    if (const auto* box = dynamic_cast<const btBoxShape*>(it.shape.get())) {
      half = box->getHalfExtentsWithMargin();
    } else if (const auto* cyl = dynamic_cast<const btCylinderShapeZ*>(it.shape.get())) {
      half = cyl->getHalfExtentsWithMargin();
      round = true;
    } else {
      return std::nullopt;
    }
    double best = 0;
    Vec3 n = Vec3::UnitZ();
    for (int a = 0; a < 3; ++a) {
      if (round && a != 2) continue;
      for (double sign : {-1.0, 1.0}) {
        const Vec3 na = sign * R.col(a);
        if (na.z() < best) best = na.z(), axis = a, n = na;
      }
    }
    if (best > -std::cos(kStaticsTilt)) return std::nullopt;
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(n, -Vec3::UnitZ());
    const Eigen::Matrix3d R_flat = q.toRotationMatrix() * R;
    const Vec3 c_face = p_C + n * half[axis];
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    const double hb = half[b], hc = half[c];
    // The face's samples in {S} once it lies flat at the height of its centre.
    std::vector<Vec3> samples;
    const int k = kStaticsSamples;
    for (int u = 0; u < k; ++u)
      for (int v = 0; v < k; ++v) {
        // (just inside the face's edges: a ray down a support's edge finds no level face)
        const double su = kStaticsInset * (2.0 * u / (k - 1) - 1),
                     sv = kStaticsInset * (2.0 * v / (k - 1) - 1);
        if (round) {  // the disc: a polar grid, rings at the radius's steps
          const double r = std::max(std::abs(su), std::abs(sv));
          const double phi = std::atan2(sv, su);
          samples.push_back(
              c_face + r * hb * (std::cos(phi) * R_flat.col(0) + std::sin(phi) * R_flat.col(1)));
        } else {
          samples.push_back(c_face + su * hb * R_flat.col(b) + sv * hc * R_flat.col(c));
        }
      }
    // What lies beneath each sample, from the part's far face to `gap` below the face: static
    // bodies only.
    std::vector<std::pair<double, double>> hits;  // (z, normal z), NaN z: nothing
    double top = -std::numeric_limits<double>::infinity();
    for (const Vec3& p : samples) {
      // From the part's far face down: a static body reaching into the part is found too.
      const btVector3 from(p.x(), p.y(), p.z() + 2 * half[axis] + kStaticsBand),
          to(p.x(), p.y(), p.z() - gap - kStaticsBand);
      btCollisionWorld::ClosestRayResultCallback ray(from, to);
      ray.m_collisionFilterGroup = kDynamic;
      ray.m_collisionFilterMask = kStatic;
      world_.rayTest(from, to, ray);
      if (!ray.hasHit() || ray.m_collisionObject == it.body.get()) {
        hits.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0);
        continue;
      }
      hits.emplace_back(ray.m_hitPointWorld.z(), ray.m_hitNormalWorld.z());
      top = std::max(top, static_cast<double>(ray.m_hitPointWorld.z()));
    }
    if (!(top > -std::numeric_limits<double>::infinity()) || top > c_face.z() + gap)
      return std::nullopt;
    // The support points: samples over a level surface at the top height.
    std::vector<Eigen::Vector2d> support;
    for (size_t j = 0; j < samples.size(); ++j) {
      const auto [z, nz] = hits[j];
      if (!(z >= top - kStaticsBand)) continue;
      // An edge or a slope it touches there holds nothing up (a level support elsewhere does).
      if (nz < std::cos(kStaticsTilt)) continue;
      support.emplace_back(samples[j].x(), samples[j].y());
    }
    const Vec3 p_C_rest = c_face + Vec3(0, 0, half[axis] + top - c_face.z());
    const double margin = std::max(kStaticsMargin, margin_fraction * 2 * std::min(hb, hc));
    if (!insideBy(support, Eigen::Vector2d(p_C_rest.x(), p_C_rest.y()), margin))
      return std::nullopt;
    Pose X_SC_rest = Pose::Identity();
    X_SC_rest.linear() = R_flat;
    X_SC_rest.translation() = p_C_rest / kM;
    const Pose X_rest = X_SC_rest * it.X_OC.inverse();
    // Set there, it touches what it rests on and reaches into nothing.
    const btTransform T_was = it.body->getWorldTransform();
    place(it, X_rest);
    struct Contacts : btCollisionWorld::ContactResultCallback {
      double deepest = 0;
      bool moving_near = false;
      btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                               const btCollisionObjectWrapper* b, int, int) override {
        const btCollisionObject* o =
            self == a->getCollisionObject() ? b->getCollisionObject() : a->getCollisionObject();
        if (o->getUserIndex() == kRobotTag) return 0;
        if (!o->getBroadphaseHandle() ||
            o->getBroadphaseHandle()->m_collisionFilterGroup != kStatic)
          moving_near = true;
        deepest = std::max(deepest, -static_cast<double>(cp.getDistance()));
        return 0;
      }
      const btCollisionObject* self = nullptr;
    } contacts;
    contacts.self = it.body.get();
    contacts.m_collisionFilterGroup = kDynamic;
    contacts.m_collisionFilterMask = kStatic | kDynamic | kKinematic;
    contacts.m_closestDistanceThreshold = clear;
    world_.contactTest(it.body.get(), contacts);
    if (contacts.moving_near || contacts.deepest > kStaticsBand) {
      it.body->setWorldTransform(T_was);
      it.body->setInterpolationWorldTransform(T_was);
      it.state->setWorldTransform(T_was);
      return std::nullopt;
    }
    return X_rest;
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
        const Pose X = geometryPose(m.links[l], st.robots[r].frames, st.robots[r].grip) * it.X_OC;
        if (r == 0 || !placed_) {
          it.state->setWorldTransform(toBt(X));
          if (!placed_)
            it.body->setWorldTransform(toBt(X)), it.body->setInterpolationWorldTransform(toBt(X));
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
      if (it->body->getLinearVelocity().length() >= v ||
          it->body->getAngularVelocity().length() >= w)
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

}  // namespace olp::physics
