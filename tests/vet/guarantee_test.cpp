// The guarantee of docs/vetting.md ("The continuous check and its guarantee") against a
// reference: on seeded random programs in a cluttered cell, the continuous check never reports
// a pair's minimum larger than dense sampling finds by more than the tolerance, and finds every
// collision and near miss that dense sampling finds; a thin plate crossed between two 30
// frames-per-second samples is found.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "engine/collision/model.hpp"
#include "engine/path/motion.hpp"
#include "engine/contact/expected.hpp"
#include "engine/vet/vet.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

Object box(int index, const std::string& name, Vec3 size, Vec3 at, double rz = 0) {
  Object o;
  o.index = index;
  o.name = name;
  o.shape = Shape::makeBox(size.x(), size.y(), size.z());
  o.X_SO = poseFromXyzRzyx(at.x(), at.y(), at.z(), {rz, 0, 0});
  o.physics.fixed = true;
  return o;
}

Cell clutteredCell() {
  Cell c;
  c.robots.push_back(test::rvm1Robot());
  c.objects.push_back(box(1, "post", {60, 60, 250}, {220, 260, 0}, 20));
  c.objects.push_back(box(2, "wall", {300, 20, 180}, {-50, 430, 0}));
  c.objects.push_back(box(3, "shelf", {200, 150, 10}, {-250, 150, 220}, -30));
  Object cyl;
  cyl.index = 4;
  cyl.name = "pillar";
  cyl.shape = Shape::makeCylinder(30, 320);
  cyl.X_SO = poseFromXyzRzyx(-260, -180, 0, {0, 0, 0});
  cyl.physics.fixed = true;
  c.objects.push_back(cyl);
  Object ball;
  ball.index = 5;
  ball.name = "ball";
  ball.shape = Shape::makeSphere(40);
  ball.X_SO = poseFromXyzRzyx(250, -150, 320, {0, 0, 0});
  ball.physics.fixed = true;
  c.objects.push_back(ball);
  c.objects.push_back(box(6, "plate", {250, 250, 2}, {100, 300, 420}, 10));
  c.floor_z = 0.0;
  return c;
}

ProgramPoint point(int n, int seg, int via, const JointVector& q, int speed) {
  ProgramPoint p;
  p.number = n;
  p.segment = seg;
  p.via = via;
  p.speed = speed;
  for (int j = 0; j < q.size(); ++j) p.joints[static_cast<size_t>(j)] = q[j];
  p.grip = 20;
  return p;
}

// S/E, S/E with two via points between, S/E, S/E: random in-range joints.
Program randomProgram(std::mt19937& rng) {
  Program p;
  p.path = "random.pts";
  const RobotModel& m = test::rvm1();
  auto q = [&]() { return test::randomInRange(m, rng); };
  int n = 0;
  p.points.push_back(point(++n, 1, 0, q(), 9));
  p.points.push_back(point(++n, 1, 1, q(), 9));
  p.points.push_back(point(++n, 1, 2, q(), 9));
  p.points.push_back(point(++n, 2, 0, q(), 9));
  p.points.push_back(point(++n, 3, 0, q(), 6));
  p.points.push_back(point(++n, 4, 0, q(), 9));
  p.held.assign(p.points.size(), std::vector<bool>(6, false));
  return p;
}

struct Dense {
  double min = std::numeric_limits<double>::infinity();
  double t = 0;
  std::vector<double> t_collide, t_near;  ///< sample times below -tolerance / clearance - tol
};

// Every pair with a moving body, sampled at a fixed step, skipping the pairs expected contact
// skips (for a program without grasps: adjacent links, the base on what it stands on).
std::map<std::pair<std::string, std::string>, Dense> denseSample(const Cell& cell,
                                                                  const Program& prog,
                                                                  double step, double clearance,
                                                                  double tol,
                                                                  std::vector<double>* seg_min) {
  const Motion motion(cell, prog, Path::build(cell.robots[0].model, prog));
  const collision::CollisionModel world(cell);
  const vet::ExpectedContact expected(motion, world, cell.checks);
  const RobotModel& m = cell.robots[0].model;
  auto moving = [&](int i) {
    const collision::Body& b = world.body(i);
    return b.kind == collision::BodyKind::RobotLink && m.links[static_cast<size_t>(b.link)].frame != 0;
  };
  std::map<std::pair<std::string, std::string>, Dense> out;
  const double T = motion.path().cycleTime();
  const int n = static_cast<int>(std::ceil(T / step));
  const auto& segs = motion.path().segments();
  seg_min->assign(segs.size(), std::numeric_limits<double>::infinity());
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(T, k * step);
    const collision::BodyPoses X = world.poses(motion.stateAt(t));
    for (int a = 0; a < world.size(); ++a) {
      for (int b = a + 1; b < world.size(); ++b) {
        if (!moving(a) && !moving(b)) continue;
        if (expected.at(collision::BodyPair{a, b}, t) == vet::Contact::Skip) continue;
        const double d = world.distance(collision::BodyPair{a, b}, X).distance;
        Dense& e = out[{world.body(a).name, world.body(b).name}];
        if (d < e.min) e.min = d, e.t = t;
        for (size_t s = 0; s < segs.size(); ++s)
          if (t >= segs[s].t_start && t <= segs[s].t_end())
            (*seg_min)[s] = std::min((*seg_min)[s], d);
        if (d < -tol) e.t_collide.push_back(t);
        if (d < clearance - tol) e.t_near.push_back(t);
      }
    }
  }
  return out;
}

TEST(VetGuarantee, NeverAboveDenseSamplingAndFindsEveryCollision) {
  const Cell cell = clutteredCell();
  std::mt19937 rng(2024);
  int collisions_checked = 0, near_checked = 0, pairs_checked = 0, segments_checked = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const Program prog = randomProgram(rng);
    vet::VetSettings s;
    s.checks = cell.checks;
    const Report r = vet::vetProgram(cell, prog, s, "cluttered.olp", "random.pts");
    std::map<std::pair<std::string, std::string>, const PairMinimum*> vetted;
    for (const PairMinimum& pm : r.pair_minima) vetted[{pm.bodies[0], pm.bodies[1]}] = &pm;
    const double tol = s.checks.tolerance, clearance = s.checks.clearance;
    std::vector<double> seg_dense;
    const auto dense = denseSample(cell, prog, 1e-3, clearance, tol, &seg_dense);
    // Each segment's smallest clearance: never above what dense sampling finds in it by more
    // than the report's accuracy (the tolerance, growing above the clearance; docs/vetting.md,
    // "3. When an interval needs no more samples").
    for (const SegmentSummary& ss : r.segments) {
      const double dm = seg_dense[static_cast<size_t>(ss.index - 1)];
      if (!(dm < clearance + s.horizon)) continue;
      ++segments_checked;
      SCOPED_TRACE("segment " + std::to_string(ss.index) + " trial " + std::to_string(trial));
      ASSERT_TRUE(ss.min_clearance.has_value()) << "dense sampling finds " << dm << " mm";
      EXPECT_LE(*ss.min_clearance, dm + tol + 0.1 * std::max(0.0, dm - clearance));
    }
    for (const auto& [names, d] : dense) {
      SCOPED_TRACE(names.first + " / " + names.second + " trial " + std::to_string(trial));
      if (d.min >= clearance + s.horizon) continue;  // beyond the check's reach
      ++pairs_checked;
      ASSERT_TRUE(vetted.count(names)) << "a pair " << d.min << " mm apart was never measured";
      // Below the clearance a pair's minimum is traced to the sweep accuracy.
      if (d.min < clearance) {
        EXPECT_LE(vetted[names]->distance, d.min + tol) << "dense sampling found less at t = " << d.t;
      }
      // Every collision and near miss that dense sampling sees is a finding of the pair at
      // that time.
      auto covered = [&](double t, bool collision) {
        for (const Finding& f : r.findings) {
          const bool same = (f.bodies.size() == 2 && ((f.bodies[0] == names.first && f.bodies[1] == names.second) ||
                                                      (f.bodies[1] == names.first && f.bodies[0] == names.second)));
          const bool kind_ok =
              collision ? (f.kind == FindingKind::Collision || f.kind == FindingKind::SelfCollision)
                        : (f.kind == FindingKind::NearMiss || f.kind == FindingKind::Collision ||
                           f.kind == FindingKind::SelfCollision);
          if (same && kind_ok && t >= f.t_start - 1e-3 && t <= f.t_end + 1e-3) return true;
        }
        return false;
      };
      for (double t : d.t_collide) {
        ++collisions_checked;
        EXPECT_TRUE(covered(t, true)) << "collision at t = " << t << " not reported";
      }
      for (double t : d.t_near) {
        ++near_checked;
        EXPECT_TRUE(covered(t, false)) << "near miss at t = " << t << " not reported";
      }
    }
  }
  // The random programs must actually exercise the check.
  EXPECT_GT(segments_checked, 5);
  EXPECT_GT(pairs_checked, 30);
  EXPECT_GT(collisions_checked, 50);
  EXPECT_GT(near_checked, collisions_checked);
}

TEST(VetGuarantee, FindsAThinPlateCrossedBetweenTwoFrames) {
  // A 2 mm plate that only the fingertips reach, crossed in a fast waist turn with the arm
  // straight out: the turn's midpoint (waist 0, the plate's plane) falls halfway between two
  // frames at 30 per second, where the fingers are 20 mm to either side of it.
  Cell cell = clutteredCell();
  cell.objects = {box(1, "plate", {2, 60, 100}, {0, 590, 250}, 0)};
  Program p;
  p.path = "thin.pts";
  JointVector a(5), b(5);
  a << -60, 0, 0, 90, 0;
  b << 60, 0, 0, 90, 0;
  p.points = {point(1, 1, 0, a, 9), point(2, 2, 0, b, 9)};
  p.held.assign(2, std::vector<bool>(1, false));
  const Motion motion(cell, p, Path::build(cell.robots[0].model, p));
  const collision::CollisionModel world(cell);
  const int plate = world.find("plate");
  // No frame at 30 per second has any part of the robot touching the plate.
  const double T = motion.path().cycleTime();
  int frames = 0;
  for (double t = 0; t <= T; t += 1.0 / 30, ++frames) {
    const collision::BodyPoses X = world.poses(motion.stateAt(t));
    for (int i = 0; i < world.size(); ++i) {
      if (i == plate || world.body(i).kind != collision::BodyKind::RobotLink) continue;
      const collision::BodyPair pair{std::min(i, plate), std::max(i, plate)};
      ASSERT_GT(world.distance(pair, X).distance, 0.0)
          << world.body(i).name << " touches the plate in the frame at t = " << t;
    }
  }
  ASSERT_GE(frames, 2);
  vet::VetSettings s;
  const Report r = vet::vetProgram(cell, p, s, "thin.olp", "thin.pts");
  bool found = false;
  for (const Finding& f : r.findings)
    found = found || (f.kind == FindingKind::Collision &&
                      std::find(f.bodies.begin(), f.bodies.end(), "plate") != f.bodies.end());
  EXPECT_TRUE(found) << reportText(r);
  EXPECT_EQ(r.verdict(), "fail");
}


TEST(VetGuarantee, APartTheDevicesCarryIsSweptAsItRides) {
  // A 10 mm plate, 80 x 80 mm across, that a belt carries at 6000 mm/s straight through the hand of an arm that
  // barely moves (docs/devices.md, "The vetted world"): the arm alone travels too little for
  // the sweep to look closely; the part's own speed in the bound makes it. Against dense
  // sampling at 10 us (the part moves 0.06 mm a sample): every collision dense sampling finds
  // is a finding of the pair at that time, and no pair's minimum is reported above it.
  Cell cell = clutteredCell();
  Object part = box(1, "parcel", {10, 80, 80}, {1e5, 1e5, 0});
  part.physics.fixed = false;
  cell.objects = {part};
  Program p;
  p.path = "still.pts";
  JointVector a(5), b(5);
  a << 0, 0, 0, 90, 0;
  b << 2, 0, 0, 90, 0;
  p.points = {point(1, 1, 0, a, 1), point(2, 2, 0, b, 1)};
  p.held.assign(2, std::vector<bool>(1, false));
  const Path path = Path::build(cell.robots[0].model, p);
  const double t0 = 0.02, t1 = 0.12;
  ASSERT_GT(path.cycleTime(), t1);
  Motion probe(cell, p, path);
  const Vec3 tool = probe.toolPose(0.07).translation();
  vet::CarriedPart carried;
  carried.object = 0;
  carried.track = {{t0, poseFromXyzRzyx(tool.x() - 300, tool.y(), tool.z() - 40, {0, 0, 0})},
                   {t1, poseFromXyzRzyx(tool.x() + 300, tool.y(), tool.z() - 40, {0, 0, 0})}};
  vet::VetSettings s;
  s.checks = cell.checks;
  s.checks.physics = false;
  s.devices.carried = {carried};
  const Report r = vet::vetProgram(cell, p, s, "belt.olp", "still.pts");

  Motion motion(cell, p, path);
  motion.addTrack(0, carried.track);
  const collision::CollisionModel world(cell);
  const int parcel = world.find("parcel");
  std::map<std::string, double> dense_min;
  std::vector<std::pair<double, std::string>> collide;
  for (double t = t0; t <= t1; t += 1e-5) {
    const collision::BodyPoses X = world.poses(motion.stateAt(t));
    for (int i = 0; i < world.size(); ++i) {
      if (world.body(i).kind != collision::BodyKind::RobotLink) continue;
      const double d = world.distance({std::min(i, parcel), std::max(i, parcel)}, X).distance;
      auto [it, fresh] = dense_min.try_emplace(world.body(i).name, d);
      if (!fresh) it->second = std::min(it->second, d);
      if (d < -s.checks.tolerance) collide.push_back({t, world.body(i).name});
    }
  }
  ASSERT_GT(collide.size(), 10u);  // the plate does pass through the hand
  for (const auto& [t, link] : collide) {
    bool covered = false;
    for (const Finding& f : r.findings)
      covered = covered || (f.kind == FindingKind::Collision && t >= f.t_start - 1e-3 &&
                            t <= f.t_end + 1e-3 &&
                            std::find(f.bodies.begin(), f.bodies.end(), "parcel") != f.bodies.end() &&
                            std::find(f.bodies.begin(), f.bodies.end(), link) != f.bodies.end());
    ASSERT_TRUE(covered) << link << " in the parcel at t = " << t << " not reported\n" << reportText(r);
  }
  int pairs = 0;
  for (const PairMinimum& pm : r.pair_minima) {
    const std::string link = pm.bodies[0] == "parcel" ? pm.bodies[1] : pm.bodies[0];
    if (!dense_min.count(link) || dense_min[link] >= s.checks.clearance) continue;
    ++pairs;
    EXPECT_LE(pm.distance, dense_min[link] + s.checks.tolerance) << link;
  }
  EXPECT_GE(pairs, 1);
}

}  // namespace
}  // namespace olp
