// The vet trace: the curve is the check's own clearance (its minimum over each segment is the
// segment's reported minimum, and it dips where the check found the collision), and the
// motion is the one physics settled (a part let go above its support is drawn where it came
// to rest, not where the hand opened).

#include "engine/vet/trace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/vet/vet.hpp"
#include "support/fixture_scene.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

struct TraceFixture {
  Cell cell;
  Program program;
  std::optional<vet::VetResult> result;
};

const TraceFixture& fixture() {
  static TraceFixture x = [] {
    TraceFixture x;
    x.cell = parseCell(test::kFixtureCell, "fixture.olp", "",
                       [](const std::string&, const std::string&) { return test::rvm1(); });
    x.program = parseProgram(test::kFixtureProgram, "fixture.pts");
    checkProgramForCell(x.program, x.cell);
    return x;
  }();
  // Vetted in place: the trace's motion refers to this cell and program.
  if (!x.result) {
    vet::VetSettings vs;
    vs.checks = x.cell.checks;
    x.result.emplace(vet::vetProgramTraced(x.cell, x.program, vs, "fixture.olp", "fixture.pts"));
  }
  return x;
}

TEST(VetTrace, CurveIsSortedAndMatchesEachSegmentsMinimum) {
  const TraceFixture& f = fixture();
  const Report& r = f.result->report;
  const auto& curve = f.result->trace.curve;
  ASSERT_GT(curve.size(), 10u);
  for (size_t i = 1; i < curve.size(); ++i) EXPECT_GT(curve[i].t, curve[i - 1].t);
  int compared = 0;
  for (const SegmentSummary& s : r.segments) {
    double lo = INFINITY;
    for (const auto& c : curve)
      if (c.t >= s.t_start && c.t <= s.t_end) lo = std::min(lo, c.distance);
    if (!s.min_clearance) continue;
    // Expected contact that penetrates is a collision, on the curve but not in the
    // segment's minimum; elsewhere the two are the same numbers.
    if (lo < -r.tolerance)
      EXPECT_LE(lo, *s.min_clearance) << "segment " << s.index;
    else
      EXPECT_DOUBLE_EQ(lo, *s.min_clearance) << "segment " << s.index;
    ++compared;
  }
  EXPECT_GT(compared, 3);
}

TEST(VetTrace, CurveDipsToTheCollisionTheCheckFound) {
  const TraceFixture& f = fixture();
  const Finding* hit = nullptr;
  for (const Finding& x : f.result->report.findings)
    if (x.kind == FindingKind::Collision) hit = &x;
  ASSERT_NE(hit, nullptr);
  const auto& curve = f.result->trace.curve;
  const auto at = std::find_if(curve.begin(), curve.end(),
                               [&](const vet::CurveSample& c) { return c.t == hit->t_worst; });
  ASSERT_NE(at, curve.end());
  EXPECT_DOUBLE_EQ(at->distance, *hit->distance);
  EXPECT_EQ(std::vector<std::string>(at->bodies.begin(), at->bodies.end()), hit->bodies);
}

TEST(VetTrace, MotionHasTheRestPosesPhysicsFound) {
  const TraceFixture& f = fixture();
  const Motion& m = f.result->trace.motion;
  ASSERT_EQ(m.holds().size(), 1u);
  const Hold& h = m.holds().front();
  ASSERT_TRUE(std::isfinite(h.t_release));
  // Let go on top of the pin, the block does not stay tilted on it in the air: where the
  // trace has it at the end is where physics left it, below where the hand opened.
  const Pose let_go = m.toolPose(h.t_release) * h.X_TO;
  const Pose end = m.objectPose(h.object, m.path().cycleTime());
  ASSERT_FALSE(f.result->report.placements.empty());
  ASSERT_GT(f.result->report.placements.front().drift, 1.0);
  const double drift = (end.translation() - let_go.translation()).norm();
  EXPECT_NEAR(drift, f.result->report.placements.front().drift, 1e-6);
}

}  // namespace
}  // namespace olp
