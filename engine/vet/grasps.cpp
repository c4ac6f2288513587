// The grasps stage: at each grasp, the fingers against the part; along each hold, the gripper.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/text.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/vet/stages.hpp"

namespace olp::vet {

namespace {

/// mm: how finely the grasp check resolves a finger's depth in a mesh part.
constexpr double kGraspDepthResolution = 1e-3;
/// mm: the least stroke the depth search opens a finger over (a gripper given no stroke).
constexpr double kLeastDepthStroke = 1.0;

// The finger's gap to the part at the grasp (mm; negative: its depth in the part).
double fingerGap(const VetContext& ctx, int finger, int part, const State& st,
                 const collision::BodyPoses& X) {
  const collision::BodyPair pair{std::min(finger, part), std::max(finger, part)};
  const collision::DistanceResult d = ctx.bodies.distance(pair, X);
  if (d.distance > 0 || d.penetration_exact) return d.distance;
  // A mesh pair that touches or crosses gives no exact depth: the finger's depth in the part
  // is how far it must open to clear it, found by bisection on its slide.
  const LinkGeometry& g = ctx.bodies.link(finger);
  const double stroke = std::max(ctx.model.gripper.stroke, kLeastDepthStroke);
  collision::BodyPoses Xs = X;
  auto clearAt = [&](double s) {
    Xs[static_cast<size_t>(finger)] = geometryPose(g, st.robots[0].frames, st.robots[0].grip + 2 * s);
    return ctx.bodies.distance(pair, Xs, false).distance > 0;
  };
  double lo = 0, hi = stroke;
  if (!clearAt(hi)) return -hi;
  while (hi - lo > kGraspDepthResolution) {
    const double mid = 0.5 * (lo + hi);
    (clearAt(mid) ? hi : lo) = mid;
  }
  return -lo;
}

}  // namespace

GraspStage checkGrasps(const VetContext& ctx) {
  GraspStage out;
  const Program& program = ctx.program;
  for (size_t hi = 0; hi < ctx.motion.holds().size(); ++hi) {
    const Hold& h = ctx.motion.holds()[hi];
    const Object& ob = ctx.cell.objects[static_cast<size_t>(h.object)];
    const int point = ctx.pointNumber(h.grasp_point);
    const double grip = ctx.path.grip(h.t_grasp);
    GraspOutcome g;
    g.point = point;
    g.object = ob.name;
    Finding f;
    f.point = point;
    f.t_start = f.t_end = f.t_worst = h.t_grasp;
    f.segment = ctx.segmentAt(h.t_grasp);
    f.bodies = {ob.name};
    if (ctx.finger_left < 0 || ctx.finger_right < 0) {
      f.kind = FindingKind::MissedGrasp;
      f.message = fmt::format("{} is grasped at point {} but robot {} has no fingers", ob.name,
                              point, ctx.model.name);
      out.findings.push_back(f);
      out.grasps.push_back(g);
      continue;
    }
    const State st = ctx.motion.stateAt(h.t_grasp);
    const collision::BodyPoses X = ctx.bodies.poses(st);
    const int obody = ctx.bodies.objectBody(h.object);
    g.finger_gaps = {fingerGap(ctx, ctx.finger_left, obody, st, X),
                     fingerGap(ctx, ctx.finger_right, obody, st, X)};
    // Opposite sides: the part's centre lies between the fingers' inner faces.
    const Vec3 c_T = h.X_TO * ctx.bodies.body(obody).geometry.localBounds().center();
    const bool between = std::abs(c_T.x()) < grip / 2;
    const double gt = ctx.checks.grasp_tolerance;
    const bool missed = !between || g.finger_gaps[0] > gt || g.finger_gaps[1] > gt;
    const bool crush = g.finger_gaps[0] < -gt || g.finger_gaps[1] < -gt;
    g.ok = !missed && !crush;
    out.grasps.push_back(g);
    const std::string gaps = fmt::format("finger gaps {} / {} mm", formatFixed(g.finger_gaps[0], 1),
                                         formatFixed(g.finger_gaps[1], 1));
    const std::vector<std::string> hand_and_part = {ob.name, ctx.bodies.body(ctx.finger_left).name,
                                                    ctx.bodies.body(ctx.finger_right).name};
    if (missed) {
      f.kind = FindingKind::MissedGrasp;
      f.bodies = hand_and_part;
      f.message = between ? fmt::format("missed grasp of {} at point {}: {} (grasp tolerance {} mm)",
                                        ob.name, point, gaps, formatNumber(gt))
                          : fmt::format("missed grasp of {} at point {}: it is not between the "
                                        "fingers ({})",
                                        ob.name, point, gaps);
      out.findings.push_back(f);
    }
    if (crush) {
      f.kind = FindingKind::GraspCrush;
      f.bodies = hand_and_part;
      f.message = fmt::format("the fingers crush {} at point {}: {} (grasp tolerance {} mm; the "
                              "opening {} mm is narrower than the part)",
                              ob.name, point, gaps, formatNumber(gt), formatFixed(grip, 1));
      out.findings.push_back(f);
    }
    // Held with the hand fully open, at any point of the hold.
    const int last = h.release_point >= 0 ? h.release_point : ctx.path.pointCount();
    for (int k = h.grasp_point; k < last; ++k) {
      const double o = program.points[static_cast<size_t>(k)].grip;
      if (o >= ctx.model.gripper.open_at) {
        Finding fo;
        fo.kind = FindingKind::OpenGrasp;
        fo.point = ctx.pointNumber(k);
        fo.t_start = fo.t_end = fo.t_worst = ctx.path.arrivalTime(k);
        fo.segment = ctx.segmentAt(fo.t_worst);
        fo.bodies = {ob.name};
        fo.message = fmt::format("{} is held at point {} with the gripper fully open ({} mm)",
                                 ob.name, fo.point, formatFixed(o, 1));
        out.findings.push_back(fo);
        break;
      }
    }
    if (h.release_point > 0) {
      const double before = program.points[static_cast<size_t>(h.release_point - 1)].grip;
      const double at = program.points[static_cast<size_t>(h.release_point)].grip;
      if (at <= before) {
        Finding fr;
        fr.kind = FindingKind::ReleaseClosed;
        fr.severity = Severity::Warn;
        fr.point = ctx.pointNumber(h.release_point);
        fr.t_start = fr.t_end = fr.t_worst = h.t_release;
        fr.segment = ctx.segmentAt(h.t_release);
        fr.bodies = {ob.name};
        fr.message = fmt::format("{} is released at point {} but the gripper does not open",
                                 ob.name, fr.point);
        out.findings.push_back(fr);
      }
    }
  }
  return out;
}

}  // namespace olp::vet
