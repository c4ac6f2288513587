// Exported device code against values worked out by hand from docs/rvm1.md ("Device code").

#include <gtest/gtest.h>

#include <fmt/format.h>

#include "engine/core/error.hpp"
#include "engine/path/path.hpp"
#include "robots/robots.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

RobotInstance robot() {
  // PD values must not depend on where the robot stands.
  return test::rvm1Robot(poseFromXyzRzyx(100, -50, 0, {30, 0, 0}));
}

ProgramPoint pt(int n, std::array<double, 6> j, double grip, int speed, bool high, int via = 0,
                int seg = 0) {
  ProgramPoint p;
  p.number = n;
  p.segment = seg ? seg : n;
  p.via = via;
  p.joints = j;
  p.grip = grip;
  p.speed = speed;
  p.accel_high = high;
  return p;
}

Program handWorked() {
  Program p;
  p.path = "hand.pts";
  p.points = {
      // Straight out: tool at 589 mm reach, 300 mm high, horizontal.
      pt(1, {0, 0, 0, 90, 0, 0}, 60, 5, true),
      // Tool down: wrist at reach 250, height 300 - 160 = 140; tool point 179 below: -39.
      pt(2, {0, 0, -90, 90, 0, 0}, 60, 5, true),
      // Same with the waist at -90: the arm along the controller's +X; roll = -theta5.
      pt(3, {-90, 0, -90, 90, 30, 0}, 30, 2, false),
      // Shoulder 30, elbow -30, pitch 60: wrist at reach 250 cos 30 + 160 = 376.506, height
      // 300 + 250 sin 30 = 425; the tool 179 along (sin 60, 0, -cos 60): reach 531.525, height
      // 335.5; pitch 30 - 30 + 60 - 90 = -30.
      pt(4, {0, 30, -30, 60, 0, 0}, 0, 2, false),
  };
  return p;
}

TEST(Rvm1Dialects, PdValuesWorkedByHand) {
  const std::string text = robots::exportProgram(robot(), handWorked(), "movemaster");
  const std::string expected =
      "TL 107.0\r\n"
      "PD 1, 0.0, 589.0, 300.0, 0.0, 0.0\r\n"
      "PD 2, 0.0, 250.0, -39.0, -90.0, 0.0\r\n"
      "PD 3, 250.0, 0.0, -39.0, -90.0, -30.0\r\n"
      "PD 4, 0.0, 531.5, 335.5, -30.0, 0.0\r\n"
      "SP 5, H\r\n"
      "MO 1, O\r\n"
      "MO 2, O\r\n"
      "SP 2, L\r\n"
      "MO 3, C\r\n"
      "MO 4, C\r\n";
  EXPECT_EQ(text, expected);
}

TEST(Rvm1Dialects, BasicProgramWrapsTheSameCommands) {
  const std::string text = robots::exportProgram(robot(), handWorked(), "rvm1-basic");
  const std::string expected =
      "OPEN \"COM1:9600,E,7,2,CS5000,DS5000\" FOR RANDOM AS #1\n"
      "PRINT #1, \"PD 1, 0.0, 589.0, 300.0, 0.0, 0.0\"\n"
      "PRINT #1, \"PD 2, 0.0, 250.0, -39.0, -90.0, 0.0\"\n"
      "PRINT #1, \"PD 3, 250.0, 0.0, -39.0, -90.0, -30.0\"\n"
      "PRINT #1, \"PD 4, 0.0, 531.5, 335.5, -30.0, 0.0\"\n"
      "PRINT #1, \"SP 5, H\"\n"
      "PRINT #1, \"MO 1, O\"\n"
      "PRINT #1, \"MO 2, O\"\n"
      "PRINT #1, \"SP 2, L\"\n"
      "PRINT #1, \"MO 3, C\"\n"
      "PRINT #1, \"MO 4, C\"\n"
      "END\n";
  EXPECT_EQ(text, expected);
}

TEST(Rvm1Dialects, StraightLinePointsAreMovedWithMsAndTheirK) {
  // Point 5: 60 mm straight down from point 4, pitch and roll kept, k chosen by olp; point 6
  // straight back up with its own k.
  const RobotInstance r = robot();
  Program p = handWorked();
  JointVector q4(5);
  q4 << 0, 30, -30, 60, 0;
  const Pose target = robots::toolPoseFromController(r.model, {0, 531.5, 275.5, -30, 0}, r.X_WT);
  const robots::IkResult ik = robots::solveIk(r.model, target, r.X_WT, &q4);
  const robots::IkSolution* s = ik.nearestInRange(q4);
  ASSERT_NE(s, nullptr);
  p.points.push_back(pt(5, {s->q[0], s->q[1], s->q[2], s->q[3], s->q[4], 0}, 0, 2, false));
  p.points.back().interp = 'L';
  p.points.push_back(pt(6, {0, 30, -30, 60, 0, 0}, 0, 2, false));
  p.points.back().interp = 'L';
  p.points.back().line_steps = 5;
  const Path path = Path::build(r, p);
  const int k = path.segments()[3].line_steps;
  ASSERT_GE(k, 1);
  EXPECT_EQ(path.segments()[4].line_steps, 5);
  const std::string mm = robots::exportProgram(r, p, "movemaster");
  EXPECT_NE(mm.find("PD 5, 0.0, 531.5, 275.5, -30.0, 0.0\r\n"), std::string::npos) << mm;
  EXPECT_NE(mm.find(fmt::format("MO 4, C\r\nMS 5, {}, C\r\nMS 6, 5, C\r\n", k)),
            std::string::npos)
      << mm;
  const std::string basic = robots::exportProgram(r, p, "rvm1-basic");
  EXPECT_NE(basic.find(fmt::format("PRINT #1, \"MO 4, C\"\nPRINT #1, \"MS 5, {}, C\"\n"
                                   "PRINT #1, \"MS 6, 5, C\"\nEND\n",
                                   k)),
            std::string::npos)
      << basic;
  // One rule for a line's k: the code tells the k a saved program keeps (withLineSteps), and
  // the saved program exports to the same code.
  const Program saved = withLineSteps(p, path);
  EXPECT_EQ(saved.points[4].line_steps, k);
  EXPECT_EQ(saved.points[5].line_steps, 5);
  EXPECT_EQ(robots::exportProgram(r, saved, "movemaster"), mm);
  EXPECT_EQ(robots::exportProgram(r, saved, "rvm1-basic"), basic);
}

TEST(Rvm1Dialects, AProgramOf630PointsIsRefused) {
  Program p;
  p.path = "long.pts";
  for (int i = 1; i <= 630; ++i) {
    p.points.push_back(pt(i, {0, 0, 0, 90, 0, 0}, 0, 5, true));
    p.lines.push_back(i + 3);  // as read from a file: the error names point 630's line
  }
  try {
    robots::exportProgram(robot(), p, "movemaster");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "long.pts:633: the program has 630 points; the RV-M1 holds positions 1..629");
  }
  p.points.pop_back();
  p.lines.pop_back();
  EXPECT_NO_THROW(robots::exportProgram(robot(), p, "movemaster"));
}

TEST(Rvm1Dialects, ViaPointsGoAsOneMcOrAsStops) {
  Program p;
  p.path = "via.pts";
  p.points = {pt(1, {0, 0, 0, 90, 0, 0}, 0, 5, true, 0, 1),
              pt(2, {10, 0, 0, 90, 0, 0}, 0, 5, true, 1, 1),
              pt(3, {20, 0, 0, 90, 0, 0}, 0, 5, true, 2, 1),
              pt(4, {30, 0, 0, 90, 0, 0}, 0, 5, true, 0, 2)};
  p.lines = {5, 6, 7, 8};
  // Through points 2 and 3 without stopping to 4: one MC.
  const std::string mc = robots::exportProgram(robot(), p, "movemaster");
  EXPECT_NE(mc.find("SP 5, H\r\nMO 1, C\r\nMC 2, 4\r\n"), std::string::npos) << mc;
  robots::ExportOptions o;
  o.vias_as_stops = true;
  const std::string text = robots::exportProgram(robot(), p, "movemaster", o);
  EXPECT_NE(text.find("MO 2, C\r\nMO 3, C\r\nMO 4, C\r\n"), std::string::npos);
  // A via point at another speed than the segment's end cannot be one MC: refused.
  p.points[2].speed = 7;
  try {
    robots::exportProgram(robot(), p, "rvm1-basic");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "via.pts:6: via points 2, 3: the RV-M1 controller passes through via points "
                 "only as one MC, at the speed of the segment's end and with the hand as it is, "
                 "and their segment changes one of them (export them as ordinary stops with "
                 "--vias-as-stops)");
  }
  EXPECT_NO_THROW(robots::exportProgram(robot(), p, "movemaster", o));
}

TEST(Rvm1Dialects, UnknownDialectNamesTheKnownOnes) {
  try {
    robots::exportProgram(robot(), handWorked(), "val2");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robots/rvm1/rvm1.robot:40: model RVM1 has no dialect 'val2' (it has: rvm1-basic, movemaster)");
  }
}

}  // namespace
}  // namespace olp
