#include "dense.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/collision/model.hpp"
#include "engine/collision/world.hpp"
#include "engine/path/motion.hpp"
#include "engine/vet/bounds.hpp"

namespace olp::vet {

namespace {

// Every pair the broadphase proposes within clearance + horizon at time t, skipping pairs of
// two resting bodies.
void measureMoment(const collision::CollisionModel& model, collision::CollisionWorld& world,
                   const Motion& motion, const VetSettings& s, double t, DenseResult& out) {
  const State st = motion.stateAt(t);
  const collision::BodyPoses X = model.poses(st);
  ++out.samples;
  for (const collision::BodyPair& p : world.candidatePairs(X, s.checks.clearance + s.horizon)) {
    const collision::Body& A = model.body(p.a);
    const collision::Body& B = model.body(p.b);
    const bool moving_a = (A.kind == collision::BodyKind::RobotLink && !A.is_static) ||
                          (A.kind == collision::BodyKind::Object && st.held[static_cast<size_t>(A.object)]);
    const bool moving_b = (B.kind == collision::BodyKind::RobotLink && !B.is_static) ||
                          (B.kind == collision::BodyKind::Object && st.held[static_cast<size_t>(B.object)]);
    if (!moving_a && !moving_b) continue;
    ++out.pairs;
    ++out.distance_queries;
    out.min_distance = std::min(out.min_distance, model.distance(p, X).distance);
  }
}

}  // namespace

DenseResult denseCheck(const Cell& cell, const Program& program, const VetSettings& s) {
  s.validate();
  const RobotInstance& robot = cell.robots.front();
  const RobotModel& m = robot.model;
  const Motion motion(cell, program, Path::build(robot, program));
  const Path& path = motion.path();
  const collision::CollisionModel model(cell);
  collision::CollisionWorld world(model);
  const MotionBounds mb(m);
  const double accuracy = s.checks.tolerance * s.accuracy_fraction;

  // The farthest any body reaches from each joint's axis: the tool frame with the largest
  // link or held part.
  double rho = 0;
  for (int i = 0; i < model.size(); ++i)
    if (model.body(i).kind == collision::BodyKind::RobotLink && model.body(i).robot == 0)
      rho = std::max(rho, mb.linkRadius(model.link(i), model.body(i).geometry.localBounds()));
  for (const Hold& h : motion.holds())
    rho = std::max(rho, MotionBounds::heldRadius(
                            model.body(model.objectBody(h.object)).geometry.localBounds(), h.X_TO));
  const Attachment far = mb.attach(LinkGeometry::kToolFrame, rho, 1);

  DenseResult out;
  out.min_distance = std::numeric_limits<double>::infinity();
  auto measureAt = [&](double t) { measureMoment(model, world, motion, s, t, out); };
  for (const PathSegment& seg : path.segments()) {
    if (seg.duration <= 0) continue;
    // The fastest a point can move in this segment (mm/s), from each joint's top speed in it.
    double rate = 0;
    for (int j = 0; j < m.dof(); ++j) {
      double v = 0;
      for (const PathPiece& p : seg.pieces)
        v = std::max(v, p.joints[static_cast<size_t>(j)].maxSlope() / std::max(seg.piece_time, 1e-12));
      if (seg.motion_time <= 0) v = 0;
      rate += (m.joints[static_cast<size_t>(j)].type == JointType::Revolute ? deg2rad(v) : v) *
              far.reach[static_cast<size_t>(j)];
    }
    if (seg.grip_time > 0) rate += std::abs(seg.grip_to - seg.grip_from) / seg.grip_time;
    const double step = rate > 0 ? 2 * accuracy / rate : seg.duration;
    const long n = std::max(1L, static_cast<long>(std::ceil(seg.duration / step)));
    for (long k = 0; k <= n; ++k)
      measureAt(seg.t_start + seg.duration * static_cast<double>(k) / static_cast<double>(n));
  }
  return out;
}

DenseResult frameCheck(const Cell& cell, const Program& program, const VetSettings& s, double fps) {
  s.validate();
  const Motion motion(cell, program, Path::build(cell.robots.front().model, program));
  const collision::CollisionModel model(cell);
  collision::CollisionWorld world(model);
  DenseResult out;
  out.min_distance = std::numeric_limits<double>::infinity();
  const double T = motion.path().cycleTime();
  const long n = static_cast<long>(std::floor(T * fps));
  for (long k = 0; k <= n; ++k) measureMoment(model, world, motion, s, static_cast<double>(k) / fps, out);
  return out;
}

}  // namespace olp::vet
