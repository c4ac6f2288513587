// The vetter's stages (engine/vet/stages.hpp), each on its own, on the fixture scene (a block
// picked at point 4 and set down onto a pin at point 8) with physics left out unless a test
// hands the placement stage what physics would have found.

#include "engine/vet/stages.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <optional>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/vet/vet.hpp"
#include "support/fixture_scene.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using vet::Contact;

// A cell, a program, and a context over them, rebuilt whenever the program changes.
struct Staged {
  Cell cell;
  Program program;
  vet::VetSettings settings;
  std::optional<Motion> motion;
  std::optional<collision::CollisionModel> bodies;
  std::optional<vet::ExpectedContact> expected;
  std::optional<vet::VetContext> ctx;

  Staged() {
    cell = parseCell(test::kFixtureCell, "fixture.olp", "",
                     [](const std::string&, const std::string&) { return test::rvm1(); });
    program = parseProgram(test::kFixtureProgram, "fixture.pts");
    build();
  }
  void build() {
    ctx.reset();
    expected.reset();
    settings.checks = cell.checks;
    settings.checks.physics = false;
    motion.emplace(cell, program, Path::build(cell.robots.front(), program));
    bodies.emplace(cell);
    expected.emplace(*motion, *bodies, settings.checks);
    ctx.emplace(cell, program, settings, *motion, *bodies, *expected);
  }
  const Path& path() const { return motion->path(); }
  /// Segment from point k to k + 1 (point numbers as the file has them).
  const PathSegment& from(int k) const { return path().segments()[static_cast<size_t>(k - 1)]; }
  collision::BodyPair pair(const std::string& a, const std::string& b) const {
    const int i = bodies->find(a), j = bodies->find(b);
    return {std::min(i, j), std::max(i, j)};
  }
};

std::vector<std::string> kinds(const std::vector<Finding>& fs) {
  std::vector<std::string> out;
  for (const Finding& f : fs) out.emplace_back(name(f.kind));
  return out;
}

// --- points ------------------------------------------------------------------------------

TEST(VetStages, PointsOutsideTheirRangesAreUnreachable) {
  Staged s;
  EXPECT_TRUE(vet::checkPoints(*s.ctx).empty());
  s.program.points[4].joints[1] = 120;  // shoulder: -30..100
  s.build();
  EXPECT_EQ(vet::unreachablePoints(*s.ctx), std::vector<int>{4});
  const std::vector<Finding> f = vet::checkPoints(*s.ctx);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].kind, FindingKind::Unreachable);
  EXPECT_EQ(f[0].point, 5);
  EXPECT_EQ(f[0].t_worst, s.path().arrivalTime(4));
  EXPECT_EQ(f[0].message, "point 5: joint 2 (shoulder) = 120 is outside its range -30..100");
}

// A via spline that overshoots the waist's range (-150..150) between points inside it.
Program overshooting() {
  Program p;
  p.path = "overshoot.pts";
  auto pt = [](int n, int seg, int via, double waist) {
    ProgramPoint q;
    q.number = n;
    q.segment = seg;
    q.via = via;
    q.speed = 9;
    q.joints = {waist, 20, -60, 40, 0, 0};
    q.grip = 30;
    return q;
  };
  p.points = {pt(1, 1, 0, 0), pt(2, 1, 1, 100), pt(3, 1, 2, 148), pt(4, 1, 3, 20), pt(5, 2, 0, -120),
              pt(6, 2, 1, -149), pt(7, 2, 2, -60), pt(8, 3, 0, 0)};
  p.held.assign(p.points.size(), std::vector<bool>(3, false));
  return p;
}

double reachedValue(const Finding& f) {
  double v = 0;
  const size_t at = f.message.find("reaches ");
  EXPECT_NE(at, std::string::npos) << f.message;
  EXPECT_EQ(std::sscanf(f.message.c_str() + at, "reaches %lf", &v), 1) << f.message;
  return v;
}

TEST(VetStages, JointRangesAlongTheSplineMatchDenseSampling) {
  Staged s;
  s.program = overshooting();
  s.build();
  const std::vector<Finding> found = vet::checkJointRanges(*s.ctx);
  // The reference: the waist sampled every 10 us, runs outside its range within one piece.
  struct Run {
    double t0, t1, worst, t_worst;
  };
  std::vector<Run> dense;
  const double step = 1e-5;
  const Joint& waist = s.ctx->model.joints[0];
  for (const PathSegment& seg : s.path().segments()) {
    bool in = false;
    for (size_t k = 0; k < seg.pieces.size(); ++k) {
      const double p0 = seg.t_start + seg.piece_time * static_cast<double>(k);
      for (double t = p0; t <= p0 + seg.piece_time; t += step) {
        const double v = s.path().q(t)[0];
        const bool out = v > waist.max + 1e-9 || v < waist.min - 1e-9;
        if (out && !in) dense.push_back({t, t, v, t});
        if (out) {
          Run& r = dense.back();
          r.t1 = t;
          if (std::abs(v) > std::abs(r.worst)) r.worst = v, r.t_worst = t;
        }
        in = out;
      }
    }
  }
  ASSERT_EQ(dense.size(), 2u) << "the program overshoots twice";
  ASSERT_EQ(kinds(found), (std::vector<std::string>{"joint_limit", "joint_limit"}));
  for (size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE(found[i].message);
    // The stretch's ends are the crossings: within a sample step outside the dense run.
    EXPECT_LE(found[i].t_start, dense[i].t0);
    EXPECT_GT(found[i].t_start, dense[i].t0 - step);
    EXPECT_GE(found[i].t_end, dense[i].t1);
    EXPECT_LT(found[i].t_end, dense[i].t1 + step);
    EXPECT_NEAR(found[i].t_worst, dense[i].t_worst, step);
    EXPECT_NEAR(reachedValue(found[i]), dense[i].worst, 0.006);
    EXPECT_GE(std::abs(reachedValue(found[i])), std::abs(dense[i].worst) - 0.005);
    EXPECT_EQ(found[i].segment, i == 0 ? 1 : 2);
  }
  EXPECT_GT(reachedValue(found[0]), 150);
  EXPECT_LT(reachedValue(found[1]), -150);
  EXPECT_TRUE(found[0].message.starts_with("joint 1 (waist) reaches ")) << found[0].message;
  EXPECT_TRUE(found[0].message.ends_with(" beyond its range -150..150, segment 1 (points 1 -> 5)"))
      << found[0].message;
}

// --- sweep ------------------------------------------------------------------------------

TEST(VetStages, TheSweepTracksEachPairUnderItsContactAtThatMoment) {
  const Staged s;
  const vet::SweepStage sw = vet::sweepPath(*s.ctx);
  ASSERT_FALSE(sw.tracks.empty());
  EXPECT_GT(sw.queries, 0);
  const std::vector<double> bps = s.path().breakpoints();
  int expected_samples = 0;
  for (const auto& [pair, tr] : sw.tracks) {
    ASSERT_EQ(tr.samples.size(), tr.thresholds.size());
    ASSERT_EQ(tr.samples.size(), tr.expected.size());
    for (size_t i = 0; i < tr.samples.size(); ++i) {
      if (i > 0) {
        ASSERT_GT(tr.samples[i].t, tr.samples[i - 1].t);
      }
      const double t = tr.samples[i].t;
      if (std::binary_search(bps.begin(), bps.end(), t)) continue;  // a window's end
      const Contact c = s.expected->at(pair, t);
      ASSERT_NE(c, Contact::Skip) << s.bodies->body(pair.a).name << " / " << s.bodies->body(pair.b).name;
      EXPECT_EQ(tr.expected[i], c == Contact::Expected);
      EXPECT_EQ(tr.thresholds[i], c == Contact::Expected ? 0.0 : s.settings.checks.clearance);
      expected_samples += tr.expected[i];
    }
  }
  EXPECT_GT(expected_samples, 0) << "the hand on its block";
  EXPECT_FALSE(sw.tracks.count(s.pair("rvm1.base", "rvm1.waist"))) << "adjacent links are skipped";
  for (size_t i = 1; i < sw.curve.size(); ++i) ASSERT_GT(sw.curve[i].t, sw.curve[i - 1].t);
}

TEST(VetStages, SegmentsOfAnUnreachablePointAreNotSweptWithItsJointValues) {
  Staged s;
  const long plain = vet::sweepPath(*s.ctx).queries;
  // Point 5 (lifting the block) with the waist 100000 deg around: hundreds of turns.
  s.program.points[4].joints[0] = 100000;
  s.build();
  ASSERT_EQ(vet::unreachablePoints(*s.ctx), std::vector<int>{4});
  const vet::SweepStage sw = vet::sweepPath(*s.ctx);
  const PathSegment &in = s.from(4), &out = s.from(5);
  ASSERT_GT(out.t_end() - in.t_start, 100) << "the waist takes minutes to turn there";
  for (const auto& [pair, tr] : sw.tracks)
    for (const vet::PairSample& p : tr.samples)
      ASSERT_FALSE(p.t > in.t_start && p.t < out.t_end())
          << s.bodies->body(pair.a).name << " / " << s.bodies->body(pair.b).name << " at " << p.t;
  EXPECT_LT(sw.queries, plain) << "the rest of the path costs what it cost before";
  EXPECT_GT(sw.queries, 0);
  // The vet as a whole: the point fails, and nothing is claimed about the segments to it.
  const Report r = vet::vetProgram(s.cell, s.program, s.settings, "fixture.olp", "fixture.pts");
  ASSERT_FALSE(r.findings.empty());
  EXPECT_EQ(r.verdict(), "fail");
  bool unreachable = false;
  for (const Finding& f : r.findings) {
    unreachable = unreachable || (f.kind == FindingKind::Unreachable && f.point == 5);
    EXPECT_FALSE(f.t_worst > in.t_start && f.t_worst < out.t_end() &&
                 f.kind != FindingKind::Unreachable)
        << f.message;
  }
  EXPECT_TRUE(unreachable);
}

// --- events ------------------------------------------------------------------------------

vet::Track track(std::vector<double> d, double t0, double threshold, bool expected) {
  vet::Track tr;
  for (size_t i = 0; i < d.size(); ++i) {
    vet::PairSample p;
    p.t = t0 + 0.01 * static_cast<double>(i);
    p.d = d[i];
    p.p_A = Vec3(static_cast<double>(i), 0, 0);
    p.p_B = Vec3(static_cast<double>(i), 0, p.d);
    tr.samples.push_back(p);
    tr.thresholds.push_back(threshold);
    tr.expected.push_back(expected);
  }
  return tr;
}

TEST(VetStages, EventsAreOneFindingPerRunBelowTheThreshold) {
  const Staged s;
  const double t0 = s.from(1).t_start + 0.05;  // within segment 1 (points 1 -> 2)
  vet::Tracks tracks;
  tracks[s.pair("rvm1.forearm", "pin")] = track({10, 4, 3, 4.5, 10, 4.9, 10}, t0, 5, false);
  tracks[s.pair("rvm1.hand", "table")] = track({10, -0.2, -0.05, 10}, t0, 5, false);
  tracks[s.pair("rvm1.hand", "block")] = track({1, -0.05, 1}, t0, 0, true);  // within tolerance
  tracks[s.pair("rvm1.finger_left", "block")] = track({1, -0.5, 1}, t0, 0, true);
  tracks[s.pair("rvm1.base", "rvm1.forearm")] = track({1, -3, 1}, t0, 5, false);
  const std::vector<Finding> f = vet::eventFindings(*s.ctx, tracks);
  // Tracks in body order: links first, then the objects.
  ASSERT_EQ(kinds(f), (std::vector<std::string>{"self_collision", "near_miss", "near_miss",
                                                "collision", "collision"}));
  const Finding& self = f[0];
  EXPECT_EQ(self.bodies, (std::vector<std::string>{"rvm1.base", "rvm1.forearm"}));
  // The moving link is named first.
  EXPECT_EQ(self.message, "rvm1.forearm collides with rvm1.base, 3.0 mm deep, segment 1 (points 1 -> 2)");
  const Finding& near = f[1];
  EXPECT_EQ(near.severity, Severity::Warn);
  EXPECT_DOUBLE_EQ(near.t_start, t0 + 0.01);
  EXPECT_DOUBLE_EQ(near.t_end, t0 + 0.03);
  EXPECT_DOUBLE_EQ(near.t_worst, t0 + 0.02);
  EXPECT_EQ(*near.distance, 3);
  EXPECT_EQ(near.points.at(1), Vec3(2, 0, 3));
  EXPECT_EQ(near.message, "rvm1.forearm comes within 3.0 mm of pin (clearance 5 mm), segment 1 (points 1 -> 2)");
  EXPECT_DOUBLE_EQ(f[2].t_worst, t0 + 0.05) << "a second run is a second finding";
  EXPECT_EQ(f[3].bodies, (std::vector<std::string>{"rvm1.hand", "table"}));
  EXPECT_DOUBLE_EQ(f[3].t_start, t0 + 0.01);
  EXPECT_DOUBLE_EQ(f[3].t_end, t0 + 0.02) << "the run lasts while below the threshold";
  EXPECT_EQ(f[4].bodies, (std::vector<std::string>{"rvm1.finger_left", "block"}));
  EXPECT_EQ(f[4].message, "rvm1.finger_left collides with block, 0.5 mm deep, segment 1 (points 1 -> 2)");

  // A segment's clearance leaves the expected pairs out; a pair's minimum keeps them.
  const std::vector<SegmentSummary> seg = vet::segmentSummaries(*s.ctx, tracks);
  ASSERT_EQ(seg.size(), s.path().segments().size());
  ASSERT_TRUE(seg[0].min_clearance.has_value());
  EXPECT_EQ(*seg[0].min_clearance, -3);
  EXPECT_EQ(seg[0].closest, (std::array<std::string, 2>{"rvm1.base", "rvm1.forearm"}));
  EXPECT_FALSE(seg[5].min_clearance.has_value());
  EXPECT_EQ(seg[0].limiting_joint, s.ctx->model.joints[static_cast<size_t>(s.from(1).limiting_joint)].name);
  const std::vector<PairMinimum> pm = vet::pairMinima(*s.ctx, tracks);
  ASSERT_EQ(pm.size(), 5u);
  for (const PairMinimum& m : pm)
    if (m.bodies[1] == "block" && m.bodies[0] == "rvm1.finger_left") {
      EXPECT_EQ(m.distance, -0.5);
      EXPECT_TRUE(m.expected);
    }
}

// --- grasps ------------------------------------------------------------------------------

TEST(VetStages, GraspsByTheFingersGap) {
  Staged s;
  vet::GraspStage g = vet::checkGrasps(*s.ctx);
  ASSERT_EQ(g.grasps.size(), 1u);
  EXPECT_TRUE(g.grasps[0].ok);
  EXPECT_EQ(g.grasps[0].point, 4);
  EXPECT_EQ(g.grasps[0].object, "block");
  EXPECT_NEAR(g.grasps[0].finger_gaps[0], 0, 1.0);
  EXPECT_NEAR(g.grasps[0].finger_gaps[1], 0, 1.0);
  EXPECT_TRUE(g.findings.empty());

  // The block is 30 mm wide: closing to 20 crushes it, closing to 40 leaves 5 mm a side.
  for (size_t k = 3; k <= 6; ++k) s.program.points[k].grip = 20;
  s.build();
  g = vet::checkGrasps(*s.ctx);
  ASSERT_EQ(kinds(g.findings), std::vector<std::string>{"grasp_crush"});
  EXPECT_FALSE(g.grasps[0].ok);
  EXPECT_NEAR(g.grasps[0].finger_gaps[0], -5, 0.05);
  EXPECT_EQ(g.findings[0].bodies, (std::vector<std::string>{"block", "rvm1.finger_left", "rvm1.finger_right"}));
  EXPECT_TRUE(g.findings[0].message.starts_with("the fingers crush block at point 4: finger gaps -5.0 / -5.0 mm"))
      << g.findings[0].message;

  for (size_t k = 3; k <= 6; ++k) s.program.points[k].grip = 40;
  s.build();
  g = vet::checkGrasps(*s.ctx);
  ASSERT_EQ(kinds(g.findings), std::vector<std::string>{"missed_grasp"});
  EXPECT_EQ(g.findings[0].message,
            "missed grasp of block at point 4: finger gaps 5.0 / 5.0 mm (grasp tolerance 1 mm)");
}

TEST(VetStages, AHeldPartWithTheGripperOpenAndAReleaseThatDoesNotOpen) {
  Staged s;
  s.program.points[5].grip = 60;  // point 6, held: the gripper opens fully (open_at 60)
  s.program.points[7].grip = 30;  // point 8, the release: it stays closed
  s.build();
  const vet::GraspStage g = vet::checkGrasps(*s.ctx);
  ASSERT_EQ(kinds(g.findings), (std::vector<std::string>{"open_grasp", "release_closed"}));
  EXPECT_EQ(g.findings[0].point, 6);
  EXPECT_EQ(g.findings[0].message, "block is held at point 6 with the gripper fully open (60.0 mm)");
  EXPECT_EQ(g.findings[1].point, 8);
  EXPECT_EQ(g.findings[1].severity, Severity::Warn);
  EXPECT_EQ(g.findings[1].message, "block is released at point 8 but the gripper does not open");
}

// --- placements --------------------------------------------------------------------------

physics::Settled settled(const Staged& s, double drift, double tilt, double drop, double z = 0) {
  physics::Settled st;
  st.hold = 0;
  st.object = 1;  // block
  st.t_release = s.motion->holds()[0].t_release;
  st.t_rest = st.t_release + 0.5;
  st.rested = true;
  st.X_release = poseFromXyzRzyx(120, 280, 0, {0, 0, 0});
  st.X_rest = poseFromXyzRzyx(120, 280, z, {0, 0, 0});
  st.drift = drift;
  st.tilt = tilt;
  st.drop = drop;
  return st;
}

TEST(VetStages, PlacementsAgainstTheirSupportAndTheSettleThresholds) {
  const Staged s;
  physics::Outcome o;
  o.settled = {settled(s, 0.3, 0.2, 0.1), settled(s, 3, 0.2, 0.1), settled(s, 1, 6, 0),
               settled(s, 20, 1, 20), settled(s, 10, 60, 5), settled(s, 30, 1, 14, -30)};
  const vet::PlacementStage p = vet::judgePlacements(*s.ctx, o);
  ASSERT_EQ(p.placements.size(), 6u);
  EXPECT_TRUE(p.placements[0].ok);
  EXPECT_EQ(p.placements[0].point, 8);
  EXPECT_EQ(p.placements[0].object, "block");
  for (size_t i = 1; i < 6; ++i) EXPECT_FALSE(p.placements[i].ok) << i;
  ASSERT_EQ(kinds(p.findings), (std::vector<std::string>{"placement_drift", "placement_drift",
                                                         "dropped", "dropped", "dropped"}));
  EXPECT_EQ(p.findings[0].severity, Severity::Warn);
  EXPECT_EQ(p.findings[0].message, "block released at point 8 settles drift 3.0 mm, tilt 0.2 deg "
                                   "from where it was let go (settle 2 mm, 5 deg)");
  EXPECT_EQ(p.findings[1].message, "block released at point 8 settles drift 1.0 mm, tilt 6.0 deg "
                                   "from where it was let go (settle 2 mm, 5 deg)");
  // Half its 30 mm height down is off its support; 14 mm down is not, but below the floor is.
  EXPECT_EQ(p.findings[2].message,
            "block released at point 8 falls off its support, 20.0 mm down (drift 20.0 mm, tilt 1.0 deg)");
  EXPECT_EQ(p.findings[3].message,
            "block released at point 8 tips over, beyond tip 15 deg (drift 10.0 mm, tilt 60.0 deg)");
  EXPECT_EQ(p.findings[4].message,
            "block released at point 8 ends below the floor (drift 30.0 mm, tilt 1.0 deg)");
  EXPECT_EQ(p.findings[2].severity, Severity::Fail);
  EXPECT_EQ(p.findings[2].points.at(1), Vec3(120, 280, 0));
}

TEST(VetStages, APartPushedWhileNobodyHoldsItIsDisturbed) {
  const Staged s;
  physics::Outcome o;
  physics::Disturbance d;
  d.object = 1;
  d.t = s.from(2).t_start + 0.1;
  d.drift = 4.3;
  d.tilt = 0;
  d.by = {-1, 2};
  o.disturbances = {d};
  const vet::PlacementStage p = vet::judgePlacements(*s.ctx, o);
  ASSERT_EQ(kinds(p.findings), std::vector<std::string>{"disturbed"});
  const std::string robot = s.ctx->model.name;
  EXPECT_EQ(p.findings[0].bodies, (std::vector<std::string>{"block", robot, "pin"}));
  EXPECT_EQ(p.findings[0].message, "block is moved 4.3 mm, tilted 0.0 deg while nobody holds it "
                                   "(touching " + robot + " (robot), pin), segment 2 (points 2 -> 3)");
  EXPECT_EQ(p.findings[0].segment, 2);
}

}  // namespace
}  // namespace olp
