// robots/robots: finding models, the bundled RV-M1 against docs/rvm1.md ("The model"), and the
// dispatch to a model's own code.

#include "robots/robots.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/core/error.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Robots, BundledRvm1HasTheValuesOfTheSpec) {
  for (const char* name : {"rvm1", "RVM1", "Rvm1"}) {
    SCOPED_TRACE(name);
    const RobotModel m = robots::loadModel(name);
    EXPECT_EQ(m.name, "RVM1");
    EXPECT_EQ(m.source, "robots/rvm1/rvm1.robot");
    ASSERT_EQ(m.dof(), 5);
    // The table of docs/rvm1.md ("The model"): alpha(i-1), a(i-1), d(i), range, top speed, name.
    struct Row {
      double alpha, a, d, min, max, vmax;
      const char* name;
    };
    const Row rows[5] = {{0, 0, 300, -150, 150, 120, "waist"},
                         {90, 0, 0, -30, 100, 72, "shoulder"},
                         {0, 250, 0, -110, 0, 109, "elbow"},
                         {0, 160, 0, 0, 180, 100, "wrist_pitch"},
                         {90, 0, 0, -180, 180, 163, "wrist_roll"}};
    for (size_t i = 0; i < 5; ++i) {
      const Joint& j = m.joints[i];
      EXPECT_EQ(j.type, JointType::Revolute) << i;
      EXPECT_EQ(j.alpha, rows[i].alpha) << i;
      EXPECT_EQ(j.a, rows[i].a) << i;
      EXPECT_EQ(j.d, rows[i].d) << i;
      EXPECT_EQ(j.theta_offset, 0) << i;
      EXPECT_EQ(j.min, rows[i].min) << i;
      EXPECT_EQ(j.max, rows[i].max) << i;
      EXPECT_EQ(j.vmax, rows[i].vmax) << i;
      EXPECT_EQ(j.name, rows[i].name) << i;
    }
    // TOOL 0 0 179 0 0 180: 179 mm out along z5, then flipped about x.
    Eigen::Matrix4d T;
    T << 1, 0, 0, 0,    //
        0, -1, 0, 0,    //
        0, 0, -1, 179,  //
        0, 0, 0, 1;
    EXPECT_TRUE(test::posesNear(m.X_WT, Pose(T), 1e-12, 1e-15));
    EXPECT_EQ(m.gripper.stroke, 60);
    EXPECT_EQ(m.gripper.time, 0.5);
    EXPECT_EQ(m.gripper.open_at, 60);
    EXPECT_EQ(m.accel_time_high, 0.2);
    EXPECT_EQ(m.accel_time_low, 0.4);
    // CONTROLLER FRAME 0 0 0 90 0 0: Rz(90), base x onto controller y.
    Eigen::Matrix4d C;
    C << 0, -1, 0, 0,  //
        1, 0, 0, 0,    //
        0, 0, 1, 0,    //
        0, 0, 0, 1;
    EXPECT_TRUE(test::posesNear(m.X_C0, Pose(C), 0, 1e-15));
    EXPECT_EQ(m.ik, "rvm1");
    EXPECT_EQ(m.dialects, (std::vector<std::string>{"rvm1-basic", "movemaster"}));
    // Nine links; the two fingers ride on the tool, sliding +1 and -1.
    ASSERT_EQ(m.links.size(), 9u);
    int fingers = 0;
    double slides = 0;
    for (const LinkGeometry& g : m.links) {
      EXPECT_GE(g.frame, LinkGeometry::kToolFrame);
      EXPECT_LE(g.frame, 5);
      if (g.slide != 0) {
        ++fingers;
        slides += g.slide;
        EXPECT_EQ(g.frame, LinkGeometry::kToolFrame) << g.name;
        EXPECT_EQ(std::abs(g.slide), 1) << g.name;
        // Each finger's inner face is 20 mm wide and reaches 35 mm back from the tool point.
        EXPECT_EQ(g.shape.box.y(), 20) << g.name;
        EXPECT_EQ(g.shape.box.z(), 35) << g.name;
      }
    }
    EXPECT_EQ(fingers, 2);
    EXPECT_EQ(slides, 0);
    EXPECT_EQ(m.links[7].name, "finger_left");
    EXPECT_EQ(m.links[7].slide, 1);
    EXPECT_EQ(m.links[8].name, "finger_right");
    EXPECT_EQ(m.links[8].slide, -1);
  }
}

TEST(Robots, BuiltinNames) {
  EXPECT_EQ(robots::builtinModelNames(), (std::vector<std::string>{"rvm1"}));
}

TEST(Robots, UnknownModel) {
  EXPECT_EQ(errorOf([] { robots::loadModel("puma560"); }),
            "unknown robot model 'puma560' (known: rvm1; or give a .robot file)");
}

class RobotFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("olp_robots_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void write(const std::string& file, const std::string& name) {
    std::ofstream out(dir_ / file);
    out << "ROBOT NAME\n"
        << name << "\nJOINTS\n1 0 0 300 0 R -150 150 120 waist\n"
        << "ACCELERATION\nhigh 0.2\nlow 0.4\n";
  }
  std::filesystem::path dir_;
};

TEST_F(RobotFiles, ByPathAndFromSearchFolders) {
  write("mine.robot", "MINE1");
  const auto path = (dir_ / "mine.robot").string();
  EXPECT_EQ(robots::loadModel(path).name, "MINE1");
  EXPECT_EQ(robots::loadModel(path).source, path);
  // A name is looked up in the search folders, lower case, before the built-in models.
  EXPECT_EQ(robots::loadModel("MINE", {dir_}).name, "MINE1");
  write("rvm1.robot", "MYRVM1");
  EXPECT_EQ(robots::loadModel("RVM1", {dir_}).name, "MYRVM1");
  EXPECT_EQ(robots::loadModel("RVM1", {dir_ / "nothing"}).name, "RVM1");
  EXPECT_EQ(errorOf([&] { robots::loadModel((dir_ / "none.robot").string()); }),
            (dir_ / "none.robot").string() + ": cannot read the file");
}

TEST_F(RobotFiles, AModelWithoutCodeSaysSo) {
  write("plain.robot", "PLAIN1");
  const RobotModel m = robots::loadModel((dir_ / "plain.robot").string());
  JointVector q(1);
  q << 0;
  const std::string where = (dir_ / "plain.robot").string();
  EXPECT_EQ(errorOf([&] { robots::solveIk(m, Pose::Identity(), m.X_WT); }),
            where + ": model PLAIN1 has no inverse kinematics (it names no IK)");
  EXPECT_EQ(errorOf([&] { robots::controllerPosition(m, q, m.X_WT); }),
            where + ": model PLAIN1 has no controller coordinates (it names no IK)");
}

// A model whose IK the library lacks, or whose joints that IK cannot drive, is refused when
// it is loaded, at the line that says so; each row by its whole message.
TEST_F(RobotFiles, ModelsTheirIkCannotDriveAreReportedByFileAndLine) {
  const std::string head = "ROBOT NAME\nRV5\nJOINTS\n";  // lines 1-3
  const std::string j1 = "1 0 0 300 0 R -150 150 120 waist\n";  // line 4
  const std::string j2to4 =
      "2 90 0 0 0 R -30 100 72 shoulder\n3 0 250 0 0 R -110 0 109 elbow\n"
      "4 0 160 0 0 R 0 180 100 wrist_pitch\n";  // lines 5-7
  const std::string j5 = "5 90 0 0 0 R -180 180 163 wrist_roll\n";  // line 8
  const std::string accel = "ACCELERATION\nhigh 0.2\nlow 0.4\n";
  const std::string file = (dir_ / "m.robot").string();
  struct Row {
    const char* what;
    std::string text, message;
  };
  const Row rows[] = {
      {"the RV-M1's structure", head + j1 + j2to4 + j5 + accel + "IK\nrvm1\n", "(no error)"},
      {"an IK olp does not know", head + j1 + j2to4 + j5 + accel + "IK\nfoo\n",
       file + ":13: IK: 'foo' is not an inverse kinematics olp knows (rvm1)"},
      {"a prismatic joint 1",
       head + "1 0 0 300 0 P -150 150 120 waist\n" + j2to4 + j5 + accel + "IK\nrvm1\n",
       file + ":4: JOINTS: joint 1 (waist) is prismatic; IK rvm1 needs 5 revolute joints"},
      {"four joints", head + j1 + j2to4 + accel + "IK\nrvm1\n",
       file + ":12: IK: rvm1 needs 5 revolute joints, model RV5 has 4 joints"},
  };
  for (const Row& r : rows) {
    std::ofstream(file) << r.text;
    EXPECT_EQ(errorOf([&] { robots::loadModel(file); }), r.message) << r.what;
  }
}

using test::joints;

TEST(Robots, IkResultHelpers) {
  robots::IkResult r;
  EXPECT_FALSE(r.anyInRange());
  EXPECT_EQ(r.nearestInRange(joints(0, 0, 0, 0, 0)), nullptr);
  r.solutions.push_back({joints(10, 0, 0, 90, 0), true, "a"});
  r.solutions.push_back({joints(0, 0, 0, 90, 0), false, "b"});
  r.solutions.push_back({joints(-20, 0, 0, 90, 0), true, "c"});
  EXPECT_TRUE(r.anyInRange());
  // The nearest in range, never an out-of-range one however near.
  EXPECT_EQ(r.nearestInRange(joints(0, 0, 0, 90, 0))->branch, "a");
  EXPECT_EQ(r.nearestInRange(joints(-11, 0, 0, 90, 0))->branch, "c");
  JointVector q4(4);
  q4 << 0, 0, 0, 90;
  EXPECT_EQ(r.nearestInRange(q4), nullptr);  // a vector of another size
}

}  // namespace
}  // namespace olp
