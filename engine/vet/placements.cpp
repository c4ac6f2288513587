// The placement stage: where physics left each released part, and what it pushed.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/core/text.hpp"
#include "engine/vet/stages.hpp"

namespace olp::vet {

namespace {

/// Off its support: a part that ends lower than where it was let go by more than this
/// fraction of its own height fell (one let go a few mm above its support drops only those).
constexpr double kFallFraction = 0.5;

}  // namespace

PlacementStage judgePlacements(const VetContext& ctx, const physics::Outcome& o) {
  PlacementStage out;
  const CheckSettings& c = ctx.checks;
  for (const physics::Settled& st : o.settled) {
    const Hold& h = ctx.motion.holds()[static_cast<size_t>(st.hold)];
    const Object& ob = ctx.cell.objects[static_cast<size_t>(st.object)];
    PlacementOutcome p;
    p.point = ctx.pointNumber(h.release_point);
    p.object = ob.name;
    p.drift = st.drift;
    p.tilt = st.tilt;
    const Eigen::AlignedBox3d& b =
        ctx.bodies.body(ctx.bodies.objectBody(st.object)).geometry.localBounds();
    const double height = b.sizes().z();
    const bool below_floor =
        ctx.cell.floor_z && st.X_rest.translation().z() < *ctx.cell.floor_z - c.settle_mm;
    const bool fell = st.drop > kFallFraction * height;
    // Tipped over: it ends tilted beyond CHECKS tip from its pose at release (a brick leaning
    // from an edge to the floor).
    const bool tipped = st.tilt > c.tip_deg;
    const bool drifted = st.drift > c.settle_mm || st.tilt > c.settle_deg;
    p.ok = !(below_floor || fell || tipped || drifted);
    out.placements.push_back(p);
    Finding f;
    f.point = p.point;
    f.t_start = st.t_release;
    f.t_end = f.t_worst = st.t_rest;
    f.segment = ctx.segmentAt(st.t_release);
    f.bodies = {ob.name};
    f.points = {st.X_release.translation(), st.X_rest.translation()};
    f.rest_pose = st.X_rest;
    const std::string moved = fmt::format("drift {} mm, tilt {} deg", formatFixed(st.drift, 1),
                                          formatFixed(st.tilt, 1));
    if (below_floor || fell || tipped) {
      f.kind = FindingKind::Dropped;
      f.message = fmt::format("{} released at point {} {} ({})", ob.name, p.point,
                              below_floor ? "ends below the floor"
                              : tipped    ? fmt::format("tips over, beyond tip {} deg",
                                                        formatNumber(c.tip_deg))
                                          : fmt::format("falls off its support, {} mm down",
                                                        formatFixed(st.drop, 1)),
                              moved);
      out.findings.push_back(std::move(f));
    } else if (drifted) {
      f.kind = FindingKind::PlacementDrift;
      f.severity = Severity::Warn;
      f.message = fmt::format("{} released at point {} settles {} from where it was let go "
                              "(settle {} mm, {} deg)",
                              ob.name, p.point, moved, formatNumber(c.settle_mm),
                              formatNumber(c.settle_deg));
      out.findings.push_back(std::move(f));
    }
  }
  for (const physics::Disturbance& d : o.disturbances) {
    const Object& ob = ctx.cell.objects[static_cast<size_t>(d.object)];
    Finding f;
    f.kind = FindingKind::Disturbed;
    f.t_start = f.t_end = f.t_worst = d.t;
    f.rest_pose = d.X_rest;
    f.segment = ctx.segmentAt(d.t);
    f.bodies = {ob.name};
    std::vector<std::string> by;
    for (int b : d.by) {
      const std::string name =
          b < 0 ? ctx.model.name + " (robot)" : ctx.cell.objects[static_cast<size_t>(b)].name;
      f.bodies.push_back(b < 0 ? ctx.model.name : name);
      by.push_back(name);
    }
    f.message = fmt::format("{} is moved {} mm, tilted {} deg while nobody holds it{}, {}", ob.name,
                            formatFixed(d.drift, 1), formatFixed(d.tilt, 1),
                            by.empty() ? "" : fmt::format(" (touching {})", fmt::join(by, ", ")),
                            ctx.segmentText(f.segment));
    out.findings.push_back(std::move(f));
  }
  return out;
}

}  // namespace olp::vet
