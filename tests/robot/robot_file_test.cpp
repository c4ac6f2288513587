// engine/robot/robot_file: the `.robot` reader of docs/formats.md ("The robot model: `.robot`").
// A good file gives the model it describes; a broken one gives one error, asserted by its whole
// message "FILE:LINE: ...".

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "engine/core/error.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp {
namespace {

const std::string kName = "ROBOT NAME\nTEST1\n";  // lines 1-2
const std::string kJoints =
    "JOINTS\n"                                                   // line 3
    "1 0 0 300 0 R -150 150 120 waist\n"                         // line 4
    "2 90 0 0 0 R -30 100 72 shoulder\n";                        // line 5
const std::string kAccel = "ACCELERATION\nhigh 0.2\nlow 0.4\n";  // lines 6-8
const std::string kGood = kName + kJoints + kAccel;              // extras from line 9

std::string errorOf(const std::string& text) {
  try {
    parseRobotModel(text, "test.robot", "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotFile, AModelNamedInOneUpperCaseWord) {
  // TINY reads like a section header; under ROBOT NAME (and IK) it is the record.
  const RobotModel m =
      parseRobotModel("ROBOT NAME\nTINY\nIK\nRVM\n" + kJoints + kAccel, "test.robot", "");
  EXPECT_EQ(m.name, "TINY");
  EXPECT_EQ(m.ik, "RVM");
  EXPECT_EQ(m.dof(), 2);
}

TEST(RobotFile, MinimalModel) {
  const RobotModel m = parseRobotModel(kGood, "test.robot", "");
  EXPECT_EQ(m.name, "TEST1");
  EXPECT_EQ(m.source, "test.robot");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints[1].alpha, 90);
  EXPECT_EQ(m.joints[0].d, 300);
  EXPECT_EQ(m.joints[1].min, -30);
  EXPECT_EQ(m.joints[1].vmax, 72);
  EXPECT_EQ(m.joints[1].name, "shoulder");
  EXPECT_EQ(m.accel_time_high, 0.2);
  EXPECT_EQ(m.accel_time_low, 0.4);
  // What the file leaves out has its default.
  EXPECT_TRUE(m.X_WT.isApprox(Pose::Identity()));
  EXPECT_TRUE(m.X_C0.isApprox(Pose::Identity()));
  EXPECT_EQ(m.gripper.stroke, 0);
  EXPECT_TRUE(m.ik.empty());
  EXPECT_TRUE(m.links.empty());
  EXPECT_TRUE(m.dialects.empty());
}

TEST(RobotFile, EverySection) {
  const std::string text = kGood +
                           "TOOL\n0 0 100 0 0 180\n"
                           "GRIPPER\nopen_at 30\nstroke 40\ntime 0.25\n"
                           "CONTROLLER FRAME\n10 0 0 90 0 0\n"
                           "IK\nrvm1\n"
                           "DIALECTS\nrvm1-basic\nmovemaster other\n"
                           "LINKS\n"
                           "base 0 0 0 0 0 0 0 cylinder 90 100\n"
                           "arm 2 -30 0 0 0 90 0 box 60 70 290\n"
                           "ball 1 0 0 5 0 0 0 sphere 12.5\n"
                           "shell 1 0 0 0 0 0 0 meshes/shell.byu 2\n"
                           "cover 2 0 0 0 0 0 0 /abs/cover.stl\n"
                           "finger T 4 0 0 0 0 0 box 8 20 35 slide -1\n";
  const RobotModel m = parseRobotModel(text, "models/t.robot", "models");
  EXPECT_TRUE(m.X_WT.translation().isApprox(Vec3(0, 0, 100)));
  EXPECT_NEAR(m.X_WT.linear()(2, 2), -1, 1e-15);
  EXPECT_EQ(m.gripper.stroke, 40);
  EXPECT_EQ(m.gripper.open_at, 30);
  EXPECT_EQ(m.gripper.time, 0.25);
  EXPECT_TRUE(m.X_C0.translation().isApprox(Vec3(10, 0, 0)));
  EXPECT_NEAR((m.X_C0.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 0, 1e-15);
  EXPECT_EQ(m.ik, "rvm1");
  EXPECT_EQ(m.dialects, (std::vector<std::string>{"rvm1-basic", "movemaster", "other"}));
  ASSERT_EQ(m.links.size(), 6u);
  EXPECT_EQ(m.links[0].shape.describe(), "cylinder 90 100");
  EXPECT_EQ(m.links[1].frame, 2);
  EXPECT_TRUE(m.links[1].X_FG.translation().isApprox(Vec3(-30, 0, 0)));
  EXPECT_EQ(m.links[1].shape.describe(), "box 60 70 290");
  EXPECT_EQ(m.links[2].shape.describe(), "sphere 12.5");
  // Mesh paths are relative to the model's folder; absolute ones stay.
  EXPECT_EQ(m.links[3].shape.kind, Shape::Kind::Mesh);
  EXPECT_EQ(m.links[3].shape.mesh_path, "models/meshes/shell.byu");
  EXPECT_EQ(m.links[3].shape.mesh_part, "2");
  EXPECT_EQ(m.links[4].shape.mesh_path, "/abs/cover.stl");
  EXPECT_EQ(m.links[4].shape.mesh_part, "");
  EXPECT_EQ(m.links[5].frame, LinkGeometry::kToolFrame);
  EXPECT_EQ(m.links[5].slide, -1);
  EXPECT_EQ(m.links[5].shape.describe(), "box 8 20 35");
}

TEST(RobotFile, SectionsInAnyOrderAndLinksBeforeJoints) {
  const std::string text = "LINKS\nbase 2 0 0 0 0 0 0 sphere 1\n" + kAccel + kJoints + kName;
  const RobotModel m = parseRobotModel(text, "test.robot", "");
  EXPECT_EQ(m.dof(), 2);
  ASSERT_EQ(m.links.size(), 1u);
  EXPECT_EQ(m.links[0].frame, 2);
}

struct BrokenCase {
  const char* what;
  std::string text;
  std::string message;
};

std::vector<BrokenCase> brokenCases() {
  const std::string j1 = "JOINTS\n1 0 0 300 0 R -150 150 120 waist\n";  // lines 3-4
  return {
      {"wrong field count", kName + "JOINTS\n1 0 0 300 0 R -150 150 120\n" + kAccel,
       "test.robot:4: JOINTS: expected 10 fields (n alpha a d theta_offset R|P min max vmax "
       "name), got 9"},
      {"number that does not parse", kName + "JOINTS\n1 0 0 3OO 0 R -150 150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: d: expected a number, got '3OO'"},
      {"decimal comma", kName + "JOINTS\n1 0 0 300 0 R -150 150 120,5 waist\n" + kAccel,
       "test.robot:4: JOINTS: vmax: expected a number, got '120,5'"},
      {"joint skipped", kName + j1 + "3 90 0 0 0 R -30 100 72 shoulder\n" + kAccel,
       "test.robot:5: JOINTS: expected joint 2 next, got 3"},
      {"joints not from 1", kName + "JOINTS\n2 0 0 300 0 R -150 150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: expected joint 1 next, got 2"},
      {"joint number not an integer",
       kName + "JOINTS\n1.0 0 0 300 0 R -150 150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: joint number: expected an integer, got '1.0'"},
      {"seventh joint",
       kName + j1 +
           "2 0 0 0 0 R -1 1 1 a\n3 0 0 0 0 R -1 1 1 b\n4 0 0 0 0 R -1 1 1 c\n"
           "5 0 0 0 0 R -1 1 1 d\n6 0 0 0 0 R -1 1 1 e\n7 0 0 0 0 R -1 1 1 f\n" +
           kAccel,
       "test.robot:10: JOINTS: joint number 7 out of range 1..6"},
      {"min above max", kName + "JOINTS\n1 0 0 300 0 R 150 -150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: joint 1: min 150 is not below max -150"},
      {"min equal to max", kName + j1 + "2 90 0 0 0 R 10 10 72 shoulder\n" + kAccel,
       "test.robot:5: JOINTS: joint 2: min 10 is not below max 10"},
      {"bad joint type", kName + "JOINTS\n1 0 0 300 0 X -150 150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: joint type: expected R or P, got 'X'"},
      {"lower-case joint type", kName + "JOINTS\n1 0 0 300 0 r -150 150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: joint type: expected R or P, got 'r'"},
      {"speed not positive", kName + "JOINTS\n1 0 0 300 0 R -150 150 0 waist\n" + kAccel,
       "test.robot:4: JOINTS: vmax: expected a value in 0.1..10000 deg/s or mm/s, got 0"},
      {"speed far too low", kName + "JOINTS\n1 0 0 300 0 R -150 150 1e-9 waist\n" + kAccel,
       "test.robot:4: JOINTS: vmax: expected a value in 0.1..10000 deg/s or mm/s, got 1e-9"},
      {"speed subnormal", kName + "JOINTS\n1 0 0 300 0 R -150 150 1e-310 waist\n" + kAccel,
       "test.robot:4: JOINTS: vmax: expected a value in 0.1..10000 deg/s or mm/s, got 1e-310"},
      {"speed far too high", kName + "JOINTS\n1 0 0 300 0 R -150 150 1e300 waist\n" + kAccel,
       "test.robot:4: JOINTS: vmax: expected a value in 0.1..10000 deg/s or mm/s, got 1e300"},
      {"NUL in a dialect", kGood + "DIALECTS\nrv" + std::string(1, '\0') + "m1-basic\n",
       "test.robot:10: a NUL byte at column 3"},
      {"robot name not UTF-8", "ROBOT NAME\nRV\xffM1\n" + kJoints + kAccel,
       "test.robot:2: a byte that is not UTF-8 text (0xff) at column 3"},
      {"link name not UTF-8", kGood + "LINKS\nb\xc3se 0 0 0 0 0 0 0 box 1 1 1\n",
       "test.robot:10: a byte that is not UTF-8 text (0xc3) at column 2"},
      {"long joint type", kName + "JOINTS\n1 0 0 300 0 " + std::string(5000, 'R') + " -150 150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: joint type: expected R or P, got '" + std::string(80, 'R') + "...'"},
      {"empty JOINTS", kName + "JOINTS\n" + kAccel,
       "test.robot:3: JOINTS: expected at least one joint"},
      {"unknown section", kGood + "CAMERA\n",
       "test.robot:9: unknown section 'CAMERA' (the nearest known one is JOINTS)"},
      {"section with an index", kGood + "JOINTS 2\n", "test.robot:9: unknown section 'JOINTS 2'"},
      {"misspelt section", kGood + "CONTROLER FRAME\n0 0 0 90 0 0\n",
       "test.robot:9: unknown section 'CONTROLER FRAME' (the nearest known one is CONTROLLER "
       "FRAME)"},
      {"duplicate section", kGood + j1, "test.robot:9: duplicate section JOINTS"},
      // A missing section is missed at the file's last line.
      {"missing JOINTS", kName + kAccel, "test.robot:5: missing section JOINTS"},
      {"missing ACCELERATION", kName + kJoints, "test.robot:5: missing section ACCELERATION"},
      {"missing ROBOT NAME", kJoints + kAccel, "test.robot:6: missing section ROBOT NAME"},
      {"empty file", "", "test.robot:1: missing section ROBOT NAME"},
      {"far link", kGood + "LINKS\nbase 0 0 0 1e200 0 0 0 box 1 1 1\n",
       "test.robot:10: LINKS: z: expected a value within -1e6..1e6, got 1e200"},
      {"huge link box", kGood + "LINKS\nbase 0 0 0 0 0 0 0 box 1 1e308 1\n",
       "test.robot:10: LINKS: LY: expected a value in 0..2000 mm, got 1e308"},
      {"huge joint offset", kName + "JOINTS\n1 0 1e160 300 0 R -150 150 120 waist\n" + kAccel,
       "test.robot:4: JOINTS: a: expected a value within -1e6..1e6, got 1e160"},
      {"empty ROBOT NAME", "ROBOT NAME\n" + kJoints + kAccel,
       "test.robot:1: ROBOT NAME: expected one record, got 0"},
      {"name of two words", "ROBOT NAME\nTEST1 TEST2\n" + kJoints + kAccel,
       "test.robot:2: ROBOT NAME: expected 1 field (the model's name), got 2"},
      {"ACCELERATION without low", kName + kJoints + "ACCELERATION\nhigh 0.2\n",
       "test.robot:6: ACCELERATION: expected both 'high S' and 'low S'"},
      {"unknown ACCELERATION key", kName + kJoints + "ACCELERATION\nhigh 0.2\nmedium 0.3\n",
       "test.robot:8: ACCELERATION: expected high or low, got 'medium'"},
      {"acceleration time zero", kName + kJoints + "ACCELERATION\nhigh 0\nlow 0.4\n",
       "test.robot:7: ACCELERATION: high: expected a value in 0.001..60 s, got 0"},
      {"acceleration time tiny", kName + kJoints + "ACCELERATION\nhigh 0.2\nlow 1e-300\n",
       "test.robot:8: ACCELERATION: low: expected a value in 0.001..60 s, got 1e-300"},
      {"gripper time huge", kGood + "GRIPPER\nstroke 60\ntime 1e9\n",
       "test.robot:11: GRIPPER: time: expected a value in 0.001..60 s, got 1e9"},
      {"LINKS frame beyond the joints", kGood + "LINKS\nbase 3 0 0 0 0 0 0 cylinder 90 100\n",
       "test.robot:10: LINKS: frame (0..n or T) 3 out of range 0..2"},
      {"LINKS frame not a number", kGood + "LINKS\nbase X 0 0 0 0 0 0 cylinder 90 100\n",
       "test.robot:10: LINKS: frame (0..n or T): expected an integer, got 'X'"},
      {"LINKS frame negative", kGood + "LINKS\nbase -1 0 0 0 0 0 0 cylinder 90 100\n",
       "test.robot:10: LINKS: frame (0..n or T) -1 out of range 0..2"},
      {"LINKS pose short of a number", kGood + "LINKS\nbase 0 0 0 0 0 0 cylinder 90 100\n",
       "test.robot:10: LINKS: rx: expected a number, got 'cylinder'"},
      {"LINKS too few fields", kGood + "LINKS\nbase 0 0 0 0 0 0 0\n",
       "test.robot:10: LINKS: expected at least 9 fields (name frame x y z rz ry rx shape... "
       "[slide S]), got 8"},
      {"LINKS shape size not positive", kGood + "LINKS\nbase 0 0 0 0 0 0 0 cylinder 90 -100\n",
       "test.robot:10: LINKS: H must be positive, got -100"},
      {"LINKS shape short of a size", kGood + "LINKS\nbase 0 0 0 0 0 0 0 cylinder 90\n",
       "test.robot:10: LINKS: cylinder: expected 2 numbers (R H)"},
      {"LINKS field after the shape", kGood + "LINKS\nbase 0 0 0 0 0 0 0 box 1 2 3 4\n",
       "test.robot:10: LINKS: unexpected field '4' after the shape"},
      {"LINKS slide off the tool", kGood + "LINKS\nf 2 0 0 0 0 0 0 box 1 2 3 slide 1\n",
       "test.robot:10: LINKS: slide needs the tool frame T"},
      {"LINKS duplicate name",
       kGood + "LINKS\nf 1 0 0 0 0 0 0 box 1 2 3\nf 2 0 0 0 0 0 0 box 1 2 3\n",
       "test.robot:11: LINKS: duplicate link 'f'"},
      {"unknown GRIPPER key", kGood + "GRIPPER\nstroke 60\nwidth 3\n",
       "test.robot:11: GRIPPER: expected stroke, time or open_at, got 'width'"},
      {"open_at above the stroke", kGood + "GRIPPER\nstroke 60\nopen_at 70\ntime 0.5\n",
       "test.robot:11: GRIPPER: open_at 70 must lie within the stroke 0..60"},
      {"open_at below zero", kGood + "GRIPPER\nopen_at -1\nstroke 60\n",
       "test.robot:10: GRIPPER: open_at -1 must lie within the stroke 0..60"},
      {"GRIPPER duplicate key", kGood + "GRIPPER\nstroke 60\nstroke 50\n",
       "test.robot:11: GRIPPER: duplicate 'stroke'"},
      {"GRIPPER negative stroke", kGood + "GRIPPER\nstroke -60\n",
       "test.robot:10: GRIPPER: stroke must not be negative"},
      {"GRIPPER unit after the value", kGood + "GRIPPER\nstroke 60 mm\n",
       "test.robot:10: GRIPPER: expected 2 fields (stroke MM, time S or open_at MM), got 3"},
      {"TOOL short of a number", kGood + "TOOL\n0 0 179 0 0\n",
       "test.robot:10: TOOL: expected 6 fields (x y z rz ry rx), got 5"},
      {"TOOL angle not a number", kGood + "TOOL\n0 0 179 0 0 x\n",
       "test.robot:10: TOOL: rx: expected a number, got 'x'"},
      {"TOOL twice", kGood + "TOOL\n0 0 179 0 0 180\n0 0 0 0 0 0\n",
       "test.robot:9: TOOL: expected one record, got 2"},
      {"CONTROLLER FRAME short", kGood + "CONTROLLER FRAME\n0 0 0 90 0\n",
       "test.robot:10: CONTROLLER FRAME: expected 6 fields (x y z rz ry rx), got 5"},
      {"empty IK", kGood + "IK\n", "test.robot:9: IK: expected one record, got 0"},
      {"CONTROLLER POSITIONS short", kGood + "CONTROLLER POSITIONS\nnest 0\n",
       "test.robot:10: CONTROLLER POSITIONS: expected 3 fields (nest or origin and the 2 joint "
       "values), got 2"},
      {"CONTROLLER POSITIONS out of range", kGood + "CONTROLLER POSITIONS\nnest 0 120\n",
       "test.robot:10: CONTROLLER POSITIONS: nest: shoulder 120 is outside its range -30..100"},
      {"CONTROLLER POSITIONS unknown", kGood + "CONTROLLER POSITIONS\nhome 0 0\n",
       "test.robot:10: CONTROLLER POSITIONS: expected nest or origin, got 'home'"},
      {"CONTROLLER POSITIONS twice", kGood + "CONTROLLER POSITIONS\nnest 0 0\nnest 1 1\n",
       "test.robot:11: CONTROLLER POSITIONS: duplicate 'nest'"},
      {"CONTROLLER POSITIONS not a number", kGood + "CONTROLLER POSITIONS\norigin 0 x\n",
       "test.robot:10: CONTROLLER POSITIONS: shoulder: expected a number, got 'x'"},
      {"record before any header", "# a model\nwaist 1 2\n" + kGood,
       "test.robot:2: expected a section header before 'waist'"},
  };
}

TEST(RobotFile, ControllerPositionsGiveTheNestAndTheOrigin) {
  const RobotModel m =
      parseRobotModel(kGood + "CONTROLLER POSITIONS\norigin 10 20\nnest 0 -30\n", "t.robot", "");
  EXPECT_EQ(m.nest, (JointVector(Eigen::Vector2d(0, -30))));
  EXPECT_EQ(m.origin, (JointVector(Eigen::Vector2d(10, 20))));
  const RobotModel none = parseRobotModel(kGood, "t.robot", "");
  EXPECT_EQ(none.nest.size(), 0);
  EXPECT_EQ(none.origin.size(), 0);
}

TEST(RobotFile, BrokenFilesAreReportedByFileAndLine) {
  for (const BrokenCase& c : brokenCases()) EXPECT_EQ(errorOf(c.text), c.message) << c.what;
}

TEST(RobotFile, ErrorCarriesFileAndLine) {
  try {
    parseRobotModel(kName + "JOINTS\n1 0 0 300 0 X -150 150 120 waist\n" + kAccel, "m/x.robot",
                    "m");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "m/x.robot");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.message(), "JOINTS: joint type: expected R or P, got 'X'");
  }
}

TEST(RobotFile, LoadFromDisk) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "olp_robot_file_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path p = dir / "t.robot";
  {
    std::ofstream out(p);
    out << kGood << "LINKS\nshell 1 0 0 0 0 0 0 shell.byu\n";
  }
  const RobotModel m = loadRobotModel(p.string());
  EXPECT_EQ(m.source, p.string());
  ASSERT_EQ(m.links.size(), 1u);
  EXPECT_EQ(m.links[0].shape.mesh_path, (dir / "shell.byu").string());
  {
    std::ofstream out(p);
    out << kName << kJoints;
  }
  try {
    loadRobotModel(p.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ":5: missing section ACCELERATION");
  }
  fs::remove_all(dir);
  try {
    loadRobotModel(p.string());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": cannot read the file");
  }
}

}  // namespace
}  // namespace olp
