// Straight-line moves against references: the frames of the path checked against the line by
// forward kinematics (not by the IK that made them), k against dense sampling (k - 1 would
// stray too far), the refusals by their messages, total variation and the vet's motion bound
// over the sub-pieces against dense sampling, and every segment's deviation from its chord.

#include "engine/path/line.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/core/error.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/vet/bounds.hpp"
#include "geometry/temp_dir.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using test::rvm1;

// Joints for a controller position X Y Z P R: the in-range solution nearest `near`.
JointVector solve(const std::array<double, 5>& c, const JointVector* near = nullptr) {
  const RobotModel& m = rvm1();
  const robots::ControllerPosition cp{c[0], c[1], c[2], c[3], c[4]};
  const robots::IkResult ik =
      robots::solveIk(m, robots::toolPoseFromController(m, cp, m.X_WT), m.X_WT, near);
  JointVector zero = JointVector::Zero(m.dof());
  const robots::IkSolution* s = ik.nearestInRange(near ? *near : zero);
  if (!s) ADD_FAILURE() << "no in-range solution for the test's position";
  return s ? s->q : zero;
}

ProgramPoint point(int n, const JointVector& q, char interp = 'J', int k = 0, int speed = 7) {
  ProgramPoint p;
  p.number = n;
  p.segment = n;
  p.speed = speed;
  for (int j = 0; j < q.size(); ++j) p.joints[static_cast<size_t>(j)] = q[j];
  p.grip = 30;
  p.interp = interp;
  p.line_steps = k;
  return p;
}

// One straight-line move from a to b (controller positions), with the point's own k or 0.
Program lineProgram(const JointVector& a, const JointVector& b, int k = 0) {
  Program p;
  p.path = "line.pts";
  p.points = {point(1, a), point(2, b, 'L', k)};
  p.lines = {2, 3};
  return p;
}

struct TestLine {
  const char* name;
  std::array<double, 5> from, to;
};
// A drop into a place, a sweep that turns the waist, a reach that turns pitch and roll.
const TestLine kLines[] = {
    {"drop", {150, 300, 100, -90, 0}, {150, 300, 30, -90, 0}},
    {"sweep", {-150, 300, 30, -90, 0}, {150, 300, 30, -90, 0}},
    {"reach", {0, 400, 300, -30, 0}, {-150, 300, 60, -90, 45}},
};

Vec3 toolPoint(const JointVector& q) { return toolPose(rvm1(), q).translation(); }

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double f = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + f * ab)).norm();
}

// The tool point's largest distance from the chord of segment `s`, by forward kinematics at
// `n` moments of its motion.
double denseDeviation(const Path& path, const PathSegment& s, int n) {
  const Vec3 a = toolPoint(path.q(s.t_start)), b = toolPoint(path.q(s.t_start + s.motion_time));
  double worst = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = s.t_start + s.motion_time * i / n;
    worst = std::max(worst, distanceToSegment(toolPoint(path.q(t)), a, b));
  }
  return worst;
}

TEST(LineMove, FramesLieOnTheLineByForwardKinematics) {
  const RobotModel& m = rvm1();
  for (const TestLine& l : kLines) {
    SCOPED_TRACE(l.name);
    const JointVector a = solve(l.from), b = solve(l.to, &a);
    const Path path = Path::build(m, lineProgram(a, b));
    ASSERT_EQ(path.segments().size(), 1u);
    const PathSegment& s = path.segments()[0];
    EXPECT_TRUE(s.line);
    const int k = s.line_steps;
    ASSERT_GE(k, 1);
    ASSERT_EQ(static_cast<int>(s.pieces.size()), k + 1);
    const Vec3 p_a = toolPoint(a), p_b = toolPoint(b);
    // The intermediate positions lie on the line at i / (k + 1), pitch and roll interpolated.
    const auto ca = robots::controllerPosition(m, a, m.X_WT);
    const auto cb = robots::controllerPosition(m, b, m.X_WT);
    for (int i = 0; i <= k + 1; ++i) {
      const double f = static_cast<double>(i) / (k + 1);
      const JointVector q = path.q(s.t_start + s.piece_time * i);
      EXPECT_LT((toolPoint(q) - (p_a + f * (p_b - p_a))).norm(), 1e-6) << "position " << i;
      const double pitch = q[1] + q[2] + q[3] - 90, roll = -q[4];
      EXPECT_NEAR(pitch, ca.pitch + f * (cb.pitch - ca.pitch), 1e-6) << "position " << i;
      EXPECT_NEAR(roll, ca.roll + f * (cb.roll - ca.roll), 1e-6) << "position " << i;
      // The via rule: the velocity is continuous through each intermediate position.
      if (i > 0 && i <= k) {
        const double t = s.t_start + s.piece_time * i;
        EXPECT_LT((path.qd(t - 1e-9) - path.qd(t + 1e-9)).norm(), 1e-4) << "position " << i;
      }
    }
    EXPECT_LT(path.qd(s.t_start + s.motion_time).norm(), 1e-12);  // at rest at the end
    EXPECT_LT((path.q(path.cycleTime()) - b).norm(), 1e-9);
    // Between them the tool stays within half a millimetre of the line, as the path reports.
    const double dense = denseDeviation(path, s, 20000);
    EXPECT_LE(dense, ProgramPoint::kLineTolerance);
    EXPECT_LE(dense, s.tool_deviation + 1e-9);
    EXPECT_NEAR(s.tool_deviation, dense, 1e-4);
  }
}

TEST(LineMove, KIsTheSmallestWithinHalfAMillimetre) {
  const RobotModel& m = rvm1();
  int checked_below = 0;
  for (const TestLine& l : kLines) {
    SCOPED_TRACE(l.name);
    const JointVector a = solve(l.from), b = solve(l.to, &a);
    const Path chosen = Path::build(m, lineProgram(a, b));
    const int k = chosen.segments()[0].line_steps;
    EXPECT_LE(denseDeviation(chosen, chosen.segments()[0], 20000), ProgramPoint::kLineTolerance);
    // The same line told its k runs the same path.
    const Path given = Path::build(m, lineProgram(a, b, k));
    EXPECT_EQ(given.segments()[0].line_steps, k);
    EXPECT_EQ(given.cycleTime(), chosen.cycleTime());
    if (k > 1) {
      ++checked_below;
      const Path fewer = Path::build(m, lineProgram(a, b, k - 1));
      EXPECT_EQ(fewer.segments()[0].line_steps, k - 1);
      EXPECT_GT(denseDeviation(fewer, fewer.segments()[0], 20000), ProgramPoint::kLineTolerance)
          << "k = " << k << " but " << k - 1 << " would do";
    }
  }
  EXPECT_GE(checked_below, 2);
}

TEST(LineMove, KeepsThePointsOwnK) {
  const JointVector a = solve(kLines[0].from), b = solve(kLines[0].to, &a);
  const Path path = Path::build(rvm1(), lineProgram(a, b, 20));
  EXPECT_EQ(path.segments()[0].line_steps, 20);
  EXPECT_EQ(path.segments()[0].pieces.size(), 21u);
  // What a program is saved with: the k the path chose.
  const Program chosen = lineProgram(a, b);
  const Program saved = withLineSteps(chosen, Path::build(rvm1(), chosen));
  EXPECT_EQ(saved.points[1].line_steps, Path::build(rvm1(), chosen).segments()[0].line_steps);
  EXPECT_EQ(saved.points[0].line_steps, 0);
}

TEST(LineMove, AJointMoveReportsHowFarItStraysFromTheLine) {
  // The same drop as a joint move: the tool bows away from the straight line by more than a
  // line is allowed to; every segment reports it, measured as dense sampling measures it.
  const RobotModel& m = rvm1();
  for (const TestLine& l : kLines) {
    SCOPED_TRACE(l.name);
    const JointVector a = solve(l.from), b = solve(l.to, &a);
    Program p = lineProgram(a, b);
    p.points[1].interp = 'J';
    const Path path = Path::build(m, p);
    const PathSegment& s = path.segments()[0];
    EXPECT_FALSE(s.line);
    EXPECT_EQ(s.line_steps, 0);
    const double dense = denseDeviation(path, s, 20000);
    EXPECT_NEAR(s.tool_deviation, dense, 1e-4);
    EXPECT_GT(s.tool_deviation, ProgramPoint::kLineTolerance);
  }
}

TEST(LineMove, TotalVariationAndTheMotionBoundCoverTheSubPieces) {
  // The continuous check bounds how far a body moves over a window by the joints' total
  // variation (docs/vetting.md, "1. A bound on how far a body moves"); over the sub-pieces of a
  // line it must hold as over any piece: never below what dense sampling sees, and tight.
  const RobotModel& m = rvm1();
  const JointVector a = solve(kLines[1].from), b = solve(kLines[1].to, &a);
  const Path path = Path::build(m, lineProgram(a, b));
  const PathSegment& s = path.segments()[0];
  ASSERT_GE(s.pieces.size(), 3u);
  // Every sub-piece boundary is a breakpoint.
  const std::vector<double> bps = path.breakpoints();
  for (size_t i = 1; i < s.pieces.size(); ++i) {
    const double t = s.t_start + s.piece_time * static_cast<double>(i);
    EXPECT_TRUE(std::any_of(bps.begin(), bps.end(), [&](double x) { return std::abs(x - t) < 1e-12; }))
        << "sub-piece boundary " << i;
  }
  const vet::MotionBounds bounds(m);
  const vet::Attachment tool = bounds.attach(LinkGeometry::kToolFrame, 0.0);
  const vet::Attachment world;
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(0.0, path.cycleTime());
  for (int trial = 0; trial < 40; ++trial) {
    double t0 = u(rng), t1 = u(rng);
    if (t1 < t0) std::swap(t0, t1);
    const int n = 4000;
    double moved = 0;
    std::vector<double> tv(static_cast<size_t>(m.dof()), 0.0);
    JointVector prev = path.q(t0);
    for (int i = 1; i <= n; ++i) {
      const JointVector q = path.q(t0 + (t1 - t0) * i / n);
      for (int j = 0; j < m.dof(); ++j) tv[static_cast<size_t>(j)] += std::abs(q[j] - prev[j]);
      moved = std::max(moved, (toolPoint(q) - toolPoint(path.q(t0))).norm());
      prev = q;
    }
    for (int j = 0; j < m.dof(); ++j) {
      const double exact = path.totalVariation(j, t0, t1);
      EXPECT_GE(exact, tv[static_cast<size_t>(j)] - 1e-9) << "joint " << j + 1;
      EXPECT_NEAR(exact, tv[static_cast<size_t>(j)], 1e-3) << "joint " << j + 1;
    }
    EXPECT_GE(bounds.pairBound(path, tool, world, t0, t1), moved - 1e-9);
  }
}

// The refusals: each names the point and the fraction of the line where it first fails.
struct Refusal {
  const char* name;
  JointVector from, to;
  std::string message;
};

JointVector q5(double a, double b, double c, double d, double e) {
  JointVector q(5);
  q << a, b, c, d, e;
  return q;
}

std::string refusalOf(const JointVector& a, const JointVector& b) {
  Program p = lineProgram(a, b);
  return test::inputErrorOf([&] { Path::build(rvm1(), p); });
}

TEST(LineMove, RefusesWhatTheControllerCannotRun) {
  const std::vector<Refusal> cases = {
      // The arm stretched up, the tool pointing up: the tool point crosses the waist axis.
      {"waist_axis", solve({-20, 0.5, 884, 90, 0}), solve({20, 0.5, 884, 90, 0}),
       "line.pts:3: point 2: the straight line from point 1 passes within 1 mm of the waist axis "
       "at 47.8 % of its length (0.50 mm at its closest)"},
      // Elsewhere, what fails first is what is reported: here the elbow, before the axis.
      {"elbow_before_axis", solve({200, 200, 100, -90, 0}), solve({-200, -200, 100, -90, 0}),
       "line.pts:3: point 2: the straight line from point 1 leaves the range of joint 3 (elbow) "
       "at 6.6 % of its length (range -110..0)"},
      {"elbow_range", solve({-300, 350, 300, 0, 0}), solve({300, 350, 300, 0, 0}),
       "line.pts:3: point 2: the straight line from point 1 leaves the range of joint 3 (elbow) "
       "at 9.7 % of its length (range -110..0)"},
      {"branch", solve({0, 199, 705, 0, 0}), solve({0, 159, 705, 0, 0}),
       "line.pts:3: point 2: the straight line from point 1 needs the IK branch to change at "
       "50.6 % of its length (front, elbow up to back, elbow down)"},
      // Folded over the top, the tool behind the waist: the wrist's path bulges out of reach.
      {"workspace", q5(-129.3, 97.3, -57.2, 164.3, 153.9), q5(140.9, 76.0, -8.2, 166.0, 108.5),
       "line.pts:3: point 2: the straight line from point 1 leaves the workspace at 81.0 % of "
       "its length (the wrist is out of reach of the arm)"},
  };
  for (const Refusal& r : cases) EXPECT_EQ(refusalOf(r.from, r.to), r.message) << r.name;
}

TEST(LineMove, RefusesALineThatNeedsMoreThan255Positions) {
  const JointVector a = solve(kLines[1].from), b = solve(kLines[1].to, &a);
  const LinePlan plan = planLine(rvm1(), rvm1().X_WT, a, b, 0, 1e-6);
  ASSERT_TRUE(plan.refusal.has_value());
  EXPECT_EQ(plan.refusal->reason, "needs more than 255 intermediate positions to stay within "
                                  "1e-06 mm");
  EXPECT_GT(plan.refusal->fraction, 0.0);
  EXPECT_LT(plan.refusal->fraction, 1.0);
}

TEST(LineMove, NeedsTheModelsInverseKinematics) {
  RobotModel m = rvm1();
  m.cartesian = nullptr;
  const JointVector a = solve(kLines[0].from), b = solve(kLines[0].to, &a);
  EXPECT_EQ(test::inputErrorOf([&] { Path::build(m, lineProgram(a, b)); }),
            "line.pts:3: point 2: a straight-line move needs the inverse kinematics of robot "
            "RVM1, which olp does not have (IK 'rvm1')");
}

TEST(LineMove, ProgramsBuiltInCodeKeepTheRulesOfTheFile) {
  const JointVector a = solve(kLines[0].from), b = solve(kLines[0].to, &a);
  Program p = lineProgram(a, b);
  p.points[0].interp = 'L';
  EXPECT_EQ(test::inputErrorOf([&] { Path::build(rvm1(), p); }),
            "line.pts:2: point 1: a straight-line move (L) needs a point before it to start from");
  p = lineProgram(a, b, 300);
  EXPECT_EQ(test::inputErrorOf([&] { Path::build(rvm1(), p); }),
            "line.pts:3: point 2: k (intermediate positions of a line) must be 1..255, got 300");
}

TEST(LineMove, ReadFromAPointsFile) {
  const JointVector a = solve(kLines[0].from), b = solve(kLines[0].to, &a);
  Program p = lineProgram(a, b, 3);
  const Program back = parseProgram(writeProgram(p), "line.pts");
  EXPECT_EQ(back.points[1].interp, 'L');
  EXPECT_EQ(back.points[1].line_steps, 3);
  EXPECT_EQ(Path::build(rvm1(), back).segments()[0].line_steps, 3);
}

}  // namespace
}  // namespace olp
