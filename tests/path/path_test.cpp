// Paths against references: the rest-to-rest closed form of thesis Eqs. 3.31 - 3.33, finite
// differences for derivatives, dense sampling for the limits.

#include "engine/path/path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string_view>
#include <vector>

#include "engine/core/error.hpp"
#include "engine/path/turning_points.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using test::rvm1;

ProgramPoint point(int number, int segment, int via, std::array<double, 6> j, double grip = 0,
                   int speed = 9, bool high = true) {
  ProgramPoint p;
  p.number = number;
  p.segment = segment;
  p.via = via;
  p.speed = speed;
  p.accel_high = high;
  p.joints = j;
  p.grip = grip;
  return p;
}

// S/E, three vias, S/E, then a plain segment: a program with random joints in range.
Program randomProgram(std::mt19937& rng) {
  Program p;
  p.path = "random.pts";
  auto q = [&]() {
    const JointVector v = test::randomInRange(rvm1(), rng);
    return std::array<double, 6>{v[0], v[1], v[2], v[3], v[4], 0};
  };
  p.points.push_back(point(1, 1, 0, q()));
  for (int v = 1; v <= 3; ++v) p.points.push_back(point(1 + v, 1, v, q()));
  p.points.push_back(point(5, 2, 0, q(), 0, 5, false));
  p.points.push_back(point(6, 3, 0, q(), 0, 2, true));
  return p;
}

// Every limit's name ("" for none) reads back as its limit (that the table lists each limit
// once under a name of its own is checked where it is defined, distinctNames).
TEST(SegmentLimits, EachHasItsOwnNameThatReadsBack) {
  static_assert(distinctNames(kSegmentLimits));
  for (const auto& [limit, limit_name] : kSegmentLimits) {
    EXPECT_EQ(name(limit), limit_name);
    EXPECT_EQ(valueIn(kSegmentLimits, limit_name), limit) << limit_name;
  }
  EXPECT_EQ(name(SegmentLimit::None), "");
  EXPECT_EQ(name(SegmentLimit::Acceleration), "acceleration");
  EXPECT_EQ(valueIn(kSegmentLimits, "Speed"), std::nullopt);
}

TEST(Path, RestToRestPieceMatchesClosedForm) {
  // One joint from rest to rest: |qd| peaks at 1.5 D / T and |qdd| at 6 D / T^2, so T is the
  // larger of 1.5 D / vmax and sqrt(6 D / amax).
  const RobotModel& m = rvm1();
  for (double delta : {1.0, 10.0, 60.0, 150.0}) {
    Program p;
    p.points = {point(1, 1, 0, {0, 0, 0, 90, 0, 0}, 0, 4, false),
                point(2, 2, 0, {delta, 0, 0, 90, 0, 0}, 0, 4, false)};
    const Path path = Path::build(m, p);
    const double vmax = 120.0 * 5 / 10, amax = 120.0 / 0.4;
    const double expect = std::max(1.5 * delta / vmax, std::sqrt(6 * delta / amax));
    ASSERT_EQ(path.segments().size(), 1u);
    EXPECT_NEAR(path.cycleTime(), expect, 1e-12) << "delta " << delta;
    EXPECT_EQ(path.segments()[0].limiting_joint, 0);
    EXPECT_EQ(path.segments()[0].limited_by, 1.5 * delta / vmax > std::sqrt(6 * delta / amax)
                                                 ? SegmentLimit::Speed
                                                 : SegmentLimit::Acceleration);
  }
}

TEST(Path, PositionAndVelocityContinuousAtViaPoints) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Program p = randomProgram(rng);
    const Path path = Path::build(rvm1(), p);
    for (int k = 1; k <= 3; ++k) {
      const double t = path.arrivalTime(k);
      const double e = 1e-7;
      EXPECT_LT((path.q(t) - path.pointJoints(k)).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((path.q(t - e) - path.q(t + e)).cwiseAbs().maxCoeff(), 1e-3);
      EXPECT_LT((path.qd(t - e) - path.qd(t + e)).cwiseAbs().maxCoeff(), 1e-3)
          << "velocity jumps at via point " << k + 1;
    }
    // The robot rests at the S/E points.
    for (int k : {0, 4, 5}) EXPECT_LT(path.qd(path.arrivalTime(k)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Path, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const Program p = randomProgram(rng);
    const Path path = Path::build(rvm1(), p);
    std::uniform_real_distribution<double> u(0, path.cycleTime());
    for (int s = 0; s < 50; ++s) {
      const double t = u(rng), e = 1e-6;
      // Skip points next to a piece boundary, where the second derivative jumps.
      bool near_boundary = false;
      for (int k = 0; k < path.pointCount(); ++k)
        near_boundary = near_boundary || std::abs(t - path.arrivalTime(k)) < 1e-4;
      if (near_boundary) continue;
      const JointVector fd1 = (path.q(t + e) - path.q(t - e)) / (2 * e);
      const JointVector fd2 = (path.qd(t + e) - path.qd(t - e)) / (2 * e);
      EXPECT_LT((fd1 - path.qd(t)).cwiseAbs().maxCoeff(), 1e-4 * (1 + path.qd(t).norm()));
      EXPECT_LT((fd2 - path.qdd(t)).cwiseAbs().maxCoeff(), 1e-3 * (1 + path.qdd(t).norm()));
    }
  }
}

TEST(Path, TimingKeepsEveryJointWithinItsLimitsAndOneAtALimit) {
  const RobotModel& m = rvm1();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const Program p = randomProgram(rng);
    const Path path = Path::build(m, p);
    for (const PathSegment& s : path.segments()) {
      if (s.motion_time <= 0) continue;
      double worst = 0;  // the largest use of a limit, 1 = at the limit
      const int samples = 4000;
      for (int i = 0; i <= samples; ++i) {
        const double t = s.t_start + s.motion_time * i / samples;
        const double tq = std::min(t, s.t_start + s.motion_time * (1 - 1e-12));
        // The limits of the piece running at t come from the point it moves to.
        const size_t piece = std::min(static_cast<size_t>((tq - s.t_start) / s.piece_time),
                                      s.pieces.size() - 1);
        const ProgramPoint& target = p.points[static_cast<size_t>(s.pieces[piece].to_point)];
        const double t_acc = target.accel_high ? m.accel_time_high : m.accel_time_low;
        const JointVector v = path.qd(tq), a = path.qdd(tq);
        for (int j = 0; j < m.dof(); ++j) {
          const double vmax = m.joints[static_cast<size_t>(j)].vmax * (target.speed + 1) / 10.0;
          const double amax = m.joints[static_cast<size_t>(j)].vmax / t_acc;
          EXPECT_LE(std::abs(v[j]), vmax * (1 + 1e-9)) << "joint " << j << " segment " << s.index;
          EXPECT_LE(std::abs(a[j]), amax * (1 + 1e-9)) << "joint " << j << " segment " << s.index;
          worst = std::max({worst, std::abs(v[j]) / vmax, std::abs(a[j]) / amax});
        }
      }
      EXPECT_GT(worst, 1 - 2e-3) << "segment " << s.index << " is slower than its limits allow";
    }
  }
}

TEST(Path, SpeedLevelsScaleASpeedLimitedSegment) {
  // A long slow-acceleration-free move is speed limited: its time scales as 1 / (level + 1).
  Program p;
  p.points = {point(1, 1, 0, {-120, 0, 0, 90, 0, 0}), point(2, 2, 0, {120, 0, 0, 90, 0, 0}, 0, 9),
              point(3, 3, 0, {-120, 0, 0, 90, 0, 0}, 0, 4)};
  const Path path = Path::build(rvm1(), p);
  ASSERT_EQ(path.segments().size(), 2u);
  EXPECT_EQ(path.segments()[0].limited_by, SegmentLimit::Speed);
  EXPECT_EQ(path.segments()[1].limited_by, SegmentLimit::Speed);
  EXPECT_NEAR(path.segments()[1].duration / path.segments()[0].duration, 10.0 / 5.0, 1e-12);
  EXPECT_NEAR(path.segments()[0].duration, 1.5 * 240 / 120, 1e-12);
}

TEST(Path, GripperTimeAndFingersMoveLinearly) {
  const RobotModel& m = rvm1();
  Program p;
  p.points = {point(1, 1, 0, {0, 0, -90, 90, 0, 0}, 60), point(2, 2, 0, {0, 0, -90, 90, 0, 0}, 30),
              point(3, 3, 0, {0, 0, -90, 90, 0, 0}, 30), point(4, 4, 0, {1, 0, -90, 90, 0, 0}, 0)};
  const Path path = Path::build(m, p);
  const auto& s = path.segments();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].duration, m.gripper.time);  // close in place
  EXPECT_EQ(s[0].limited_by, SegmentLimit::Gripper);
  EXPECT_DOUBLE_EQ(s[1].duration, 0.0);             // nothing changes
  EXPECT_EQ(s[1].limited_by, SegmentLimit::None);
  EXPECT_DOUBLE_EQ(s[2].duration, m.gripper.time);  // a 1 degree move is quicker than the hand
  EXPECT_LT(s[2].motion_time, m.gripper.time);
  EXPECT_NEAR(path.grip(0.25 * m.gripper.time), 60 - 0.25 * 30, 1e-12);
  EXPECT_NEAR(path.grip(s[2].t_start + 0.5 * m.gripper.time), 15, 1e-12);
  EXPECT_NEAR(path.cycleTime(), 2 * m.gripper.time, 1e-12);
  // The joints have finished their short move before the hand has.
  EXPECT_NEAR(path.q(s[2].t_start + s[2].motion_time + 0.01)[0], 1.0, 1e-12);
}

TEST(Path, RejectsWhatTheRobotCannotTake) {
  Program p;
  p.path = "bad.pts";
  p.points = {point(1, 1, 0, {0, 0, 0, 90, 0, 0}), point(2, 2, 0, {0, 0, 0, 90, 0, 5})};
  p.lines = {3, 4};
  try {
    Path::build(rvm1(), p);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "bad.pts:4: point 2: j6 is 5 but robot RVM1 has 5 joints (write 0)");
  }
  p.points = {point(1, 1, 0, {0, 0, 0, 90, 0, 0}, 60), point(2, 1, 1, {10, 0, 0, 90, 0, 0}, 30),
              point(3, 2, 0, {20, 0, 0, 90, 0, 0}, 30)};
  p.lines = {3, 4, 5};
  try {
    Path::build(rvm1(), p);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "bad.pts:4: via point 2 changes the gripper opening (30 mm; the segment starts "
                 "with 60 mm): the opening can change only at S/E points");
  }
}

TEST(Path, ArrivalTimesAndPointLookup) {
  std::mt19937 rng(5);
  const Program p = randomProgram(rng);
  const Path path = Path::build(rvm1(), p);
  const PathSegment& s = path.segments()[0];
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(path.arrivalTime(k), s.t_start + k * s.piece_time, 1e-12);
  EXPECT_DOUBLE_EQ(path.arrivalTime(4), s.t_end());
  EXPECT_EQ(path.pointAt(0.0), 0);
  EXPECT_EQ(path.pointAt(path.arrivalTime(2)), 2);
  EXPECT_EQ(path.pointAt(path.cycleTime()), 5);
  EXPECT_EQ(path.segmentAt(path.cycleTime())->index, 2);
  EXPECT_DOUBLE_EQ(path.cycleTime(), path.segments()[0].duration + path.segments()[1].duration);
}

}  // namespace
}  // namespace olp

namespace olp {
namespace {

TEST(Path, CubicTurningPointsAreWhereDenseSamplingTurns) {
  // Seeded random cubics: each sign change of the sampled slope lies within a step of one
  // turning point, and there is one per sign change.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 50);
  const int n = 20000;
  int turns = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Cubic c{u(rng), u(rng), u(rng), u(rng)};
    std::vector<double> sampled;
    for (int i = 1; i <= n; ++i) {
      const double a = (i - 1.0) / n, b = static_cast<double>(i) / n;
      if ((c.slope(a) < 0) != (c.slope(b) < 0)) sampled.push_back(0.5 * (a + b));
    }
    const TurningPoints tp = stationaryPoints(c);
    ASSERT_EQ(tp.count, static_cast<int>(sampled.size())) << c.c0 << " " << c.c1 << " " << c.c2 << " " << c.c3;
    for (int k = 0; k < tp.count; ++k) {
      EXPECT_NEAR(tp.tau[static_cast<size_t>(k)], sampled[static_cast<size_t>(k)], 1.0 / n);
      EXPECT_NEAR(c.slope(tp.tau[static_cast<size_t>(k)]), 0, 1e-9);
    }
    turns += tp.count;
  }
  EXPECT_GT(turns, 50);
  EXPECT_EQ(stationaryPoints(Cubic{1, 2, 0, 0}).count, 0) << "a line never turns";
  EXPECT_EQ(stationaryPoints(Cubic{1, 1, -1, 0}).count, 1) << "a parabola turns at 0.5";
  EXPECT_DOUBLE_EQ(stationaryPoints(Cubic{1, 1, -1, 0}).tau[0], 0.5);
}

TEST(Path, TotalVariationMatchesDenseSampling) {
  // The motion bound of docs/vetting.md ("1. A bound on how far a body moves") rests on this:
  // the summed |change| of a joint over an interval, including the turn-back of a via-point
  // overshoot.
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    const Program p = randomProgram(rng);
    const Path path = Path::build(test::rvm1(), p);
    std::uniform_real_distribution<double> u(0, path.cycleTime());
    for (int s = 0; s < 8; ++s) {
      double t0 = u(rng), t1 = u(rng);
      if (t1 < t0) std::swap(t0, t1);
      for (int j = 0; j < path.dof(); ++j) {
        const int n = 4000;
        double dense = 0;
        double prev = path.q(t0)[j];
        for (int i = 1; i <= n; ++i) {
          const double v = path.q(t0 + (t1 - t0) * i / n)[j];
          dense += std::abs(v - prev);
          prev = v;
        }
        const double tv = path.totalVariation(j, t0, t1);
        // Sampling can only miss turning points: it never finds more variation than there is.
        EXPECT_GE(tv, dense - 1e-9);
        EXPECT_LT(tv - dense, 1e-3);
        EXPECT_GE(tv, std::abs(path.q(t1)[j] - path.q(t0)[j]) - 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace olp
