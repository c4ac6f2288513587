#include "engine/physics/physics.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include "engine/core/error.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/vet/expected.hpp"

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

// A body: its shape, with the frame of the Bullet body at the shape's bounding-box centre
// (the centre of mass of a primitive) offset c (mm) from the shape's own frame.
struct Item {
  std::unique_ptr<btTriangleMesh> triangles;
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btDefaultMotionState> state;
  std::unique_ptr<btRigidBody> body;
  Vec3 c = Vec3::Zero();
  double volume = 0;  // mm^3
  double mass = 0;
  btVector3 inertia{0, 0, 0};
  bool in_world = false;
};

void makeShape(Item& it, const Shape& s, bool concave) {
  switch (s.kind) {
    case Shape::Kind::Box:
      it.shape = std::make_unique<btBoxShape>(btVector3(s.box.x(), s.box.y(), s.box.z()) * (0.5 * kM));
      it.c = Vec3(0, 0, s.box.z() / 2);
      break;
    case Shape::Kind::Cylinder:
      it.shape = std::make_unique<btCylinderShapeZ>(
          btVector3(s.radius * kM, s.radius * kM, s.height * 0.5 * kM));
      it.c = Vec3(0, 0, s.height / 2);
      break;
    case Shape::Kind::Sphere:
      it.shape = std::make_unique<btSphereShape>(s.radius * kM);
      it.c = shapeBounds(s).center();
      break;
    case Shape::Kind::Mesh: {
      // Static meshes may be concave (trays, fixtures); moving ones are their convex hull.
      const TriangleMesh m = shapeMesh(s);
      if (m.empty()) throw InputError("mesh " + s.describe() + " has no triangles");
      it.c = meshBounds(m).center();
      it.volume = std::abs(shapeVolume(s, &m));
      auto v = [&](int i) {
        const Vec3 p = (m.vertices[static_cast<size_t>(i)] - it.c) * kM;
        return btVector3(p.x(), p.y(), p.z());
      };
      if (concave) {
        it.triangles = std::make_unique<btTriangleMesh>();
        for (const auto& t : m.triangles) it.triangles->addTriangle(v(t[0]), v(t[1]), v(t[2]));
        it.shape = std::make_unique<btBvhTriangleMeshShape>(it.triangles.get(), true);
      } else {
        auto hull = std::make_unique<btConvexHullShape>();
        for (size_t i = 0; i < m.vertices.size(); ++i) hull->addPoint(v(static_cast<int>(i)), false);
        hull->recalcLocalAabb();
        it.shape = std::move(hull);
      }
      break;
    }
  }
  if (s.kind != Shape::Kind::Mesh) it.volume = shapeVolume(s);
  if (s.kind != Shape::Kind::Sphere) it.shape->setMargin(kMargin);
}

class World {
 public:
  World(const Cell& cell, const PhysicsSettings& s, bool with_robot)
      : dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    world_.setGravity(btVector3(0, 0, -9.81));
    world_.getSolverInfo().m_numIterations = 30;
    world_.getSolverInfo().m_solverMode |=
        SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
    (void)s;
    for (const Object& o : cell.objects) {
      auto it = std::make_unique<Item>();
      makeShape(*it, o.shape, o.physics.fixed);
      // Bullet multiplies the two bodies' coefficients; the square roots make two parts of
      // one friction combine to it (different ones to their geometric mean).
      const double mu = std::sqrt(o.physics.friction.value_or(ObjectPhysics::kDefaultFriction));
      if (!o.physics.fixed) {
        it->mass = o.physics.mass.value_or(it->volume * ObjectPhysics::kDefaultDensity);
        it->shape->calculateLocalInertia(it->mass, it->inertia);
      }
      it->state = std::make_unique<btDefaultMotionState>(toBt(o.X_SO * Eigen::Translation3d(it->c)));
      btRigidBody::btRigidBodyConstructionInfo info(0, it->state.get(), it->shape.get());
      info.m_friction = mu;
      info.m_restitution = 0;
      it->body = std::make_unique<btRigidBody>(info);
      it->body->setUserIndex(o.physics.fixed ? kStaticTag : o.index - 1);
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
  bool isDynamic(int i) const {
    const Item& it = *objects_[static_cast<size_t>(i)];
    return it.in_world && !it.body->isStaticOrKinematicObject();
  }

  Pose pose(int i) const {
    const Item& it = *objects_[static_cast<size_t>(i)];
    return fromBt(it.body->getWorldTransform()) * Eigen::Translation3d(-it.c);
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

  // Where a kinematic object is at the end of the next step.
  void moveObject(int i, const Pose& X_SO) {
    Item& it = *objects_[static_cast<size_t>(i)];
    it.state->setWorldTransform(toBt(X_SO * Eigen::Translation3d(it.c)));
  }

  // Robot 1's links at the end of the next step; other robots stand where they stand.
  void moveRobot(const Cell& cell, const State& st) {
    size_t k = 0;
    for (size_t r = 0; r < cell.robots.size(); ++r) {
      const RobotModel& m = cell.robots[r].model;
      for (size_t l = 0; l < m.links.size(); ++l, ++k) {
        Item& it = *robot_items_[k];
        const Pose X = geometryPose(m.links[l], st.robots[r].frames, st.robots[r].grip) *
                       Eigen::Translation3d(it.c);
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

  // Puts every dynamic object to sleep: it stays put until something moving touches it.
  // (A stack left awake creeps under the solver's small errors; asleep it stands.)
  void sleepAll() {
    for (auto& it : objects_) {
      if (!it->in_world || it->body->isStaticOrKinematicObject()) continue;
      it->body->setLinearVelocity(btVector3(0, 0, 0));
      it->body->setAngularVelocity(btVector3(0, 0, 0));
      it->body->setActivationState(ISLAND_SLEEPING);
    }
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
    const btTransform T = toBt(X_SO * Eigen::Translation3d(it.c));
    it.body->setWorldTransform(T);
    it.body->setInterpolationWorldTransform(T);
    it.state->setWorldTransform(T);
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

  const State st0 = motion.stateAt(0);
  std::vector<Pose> ref(static_cast<size_t>(n));
  std::vector<bool> held(static_cast<size_t>(n), false), flagged(static_cast<size_t>(n), false),
      ignoring(static_cast<size_t>(n), false);
  std::vector<std::set<int>> touched(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    ref[static_cast<size_t>(i)] = st0.X_SO[static_cast<size_t>(i)];
    if (cell.objects[static_cast<size_t>(i)].physics.fixed) continue;
    w.makeDynamic(i, st0.X_SO[static_cast<size_t>(i)]);
  }
  if (s.robot) w.moveRobot(cell, st0);

  struct Active {
    Settled r;
    double quiet = 0;
  };
  std::vector<Active> active;
  auto finish = [&](Active& a, double t, bool rested) {
    Settled& r = a.r;
    r.t_rest = t;
    r.rested = rested;
    r.X_rest = w.pose(r.object);
    r.drift = (r.X_rest.translation() - r.X_release.translation()).norm();
    r.tilt = tiltBetween(r.X_release, r.X_rest);
    r.drop = r.X_release.translation().z() - r.X_rest.translation().z();
    motion.setRestPose(r.hold, r.X_rest);
    ref[static_cast<size_t>(r.object)] = r.X_rest;
    flagged[static_cast<size_t>(r.object)] = false;
    touched[static_cast<size_t>(r.object)].clear();
    out.settled.push_back(r);
  };

  size_t e = 0;
  double quiet_all = 0;
  for (long k = 0;; ++k) {
    const double t_next = static_cast<double>(k + 1) * dt;
    if (t_next > T && e == events.size() && active.empty()) break;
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
        w.makeKinematic(hd.object);
        held[i] = true;
      } else {
        Active a;
        a.r.hold = ev.hold;
        a.r.object = hd.object;
        a.r.t_release = ev.t;
        a.r.X_release = motion.objectPose(hd.object, ev.t);
        w.makeDynamic(hd.object, a.r.X_release);
        ignoring[i] = false;
        held[i] = false;
        active.push_back(a);
      }
    }
    const double tc = std::min(t_next, T);
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      bool on = false;
      for (const HandSpans& sp : ignore) on = on || (sp.object == i && sp.spans.handOnFreePart(tc));
      if (s.robot && on != ignoring[u]) w.ignoreHand(i, on), ignoring[u] = on;
      if (held[u]) w.moveObject(i, motion.objectPose(i, tc));
    }
    if (s.robot) w.moveRobot(cell, motion.stateAt(tc));
    w.step(dt);
    ++out.steps;
    if (s.progress && out.steps % 480 == 0) s.progress(tc, T);
    w.touching(touched);

    const bool still = w.quiet(v_rest, w_rest);
    quiet_all = still ? quiet_all + dt : 0;
    if (quiet_all >= s.rest_time - 1e-12) w.sleepAll(), quiet_all = 0;
    for (size_t a = 0; a < active.size();) {
      active[a].quiet = still ? active[a].quiet + dt : 0;
      const bool rested = active[a].quiet >= s.rest_time - 1e-12;
      if (rested || t_next - active[a].r.t_release >= s.max_settle - 1e-12) {
        finish(active[a], t_next, rested);
        active.erase(active.begin() + static_cast<long>(a));
      } else {
        ++a;
      }
    }
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      if (held[u] || flagged[u] || !w.isDynamic(i)) continue;
      bool settling = false;
      for (const Active& a : active) settling = settling || a.r.object == i;
      if (settling) continue;
      const Pose X = w.pose(i);
      const double drift = (X.translation() - ref[u].translation()).norm();
      const double tilt = tiltBetween(ref[u], X);
      if (drift > settle_mm || tilt > settle_deg) {
        flagged[u] = true;
        Disturbance d;
        d.object = i;
        d.t = t_next;
        d.drift = drift;
        d.tilt = tilt;
        d.by.assign(touched[u].begin(), touched[u].end());
        out.disturbances.push_back(d);
      }
    }
    for (int i = 0; i < n; ++i)
      if (held[static_cast<size_t>(i)]) touched[static_cast<size_t>(i)].clear();
  }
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
  for (long k = 0; static_cast<double>(k) * s.step < s.max_settle - 1e-12; ++k) {
    w.step(s.step);
    quiet = w.quiet(v_rest, w_rest) ? quiet + s.step : 0;
    if (quiet >= s.rest_time - 1e-12) break;
  }
  std::vector<Pose> out(X_SO);
  for (int i = 0; i < n; ++i)
    if (!cell.objects[static_cast<size_t>(i)].physics.fixed) out[static_cast<size_t>(i)] = w.pose(i);
  return out;
}

}  // namespace olp::physics
