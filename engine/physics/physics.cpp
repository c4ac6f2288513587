#include "engine/physics/physics.hpp"

#include <algorithm>
#include <cmath>

#include "engine/physics/settler.hpp"
#include "engine/physics/world.hpp"

namespace olp::physics {

double tiltBetween(const Pose& a, const Pose& b) {
  const double c = std::clamp(a.linear().col(2).dot(b.linear().col(2)), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

Outcome simulate(const Motion& motion, double settle_mm, double settle_deg, const PhysicsSettings& s) {
  Settler settler(motion, settle_mm, settle_deg, s);
  while (settler.running()) settler.advance();
  return settler.outcome();
}

void applyRestPoses(const Outcome& o, Motion& motion) {
  for (const Settled& st : o.settled) motion.setRestPose(st.hold, st.X_rest);
  for (const Disturbance& d : o.disturbances) motion.setMovedPose(d.object, d.t_rest, d.X_rest);
}

void applyTracks(const Outcome& o, Motion& motion) {
  for (const Settled& st : o.settled)
    if (st.track.size() >= 2) motion.addTrack(st.object, st.track);
  for (const Disturbance& d : o.disturbances)
    if (d.track.size() >= 2) motion.addTrack(d.object, d.track);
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
