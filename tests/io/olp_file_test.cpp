// The `.olp` workcell file: every section read, the round trip, and one broken file per error.

#include "engine/io/olp_file.hpp"

#include <gtest/gtest.h>

#include <ostream>

#include <cctype>
#include <string>

#include "engine/core/error.hpp"
#include "engine/geometry/mesh.hpp"
#include "geometry/temp_dir.hpp"

namespace olp {
namespace {

using test::inputErrorOf;
using test::TempDir;

// A two-joint robot with two links, enough for the cell's robot sections. (Its name is not
// all upper case, which would read as a section header.)
constexpr const char* kTinyRobot = R"(ROBOT NAME
Tiny
JOINTS
1  0 0 100 0 R -90 90 100 j1
2 90 0   0 0 R -90 90 100 j2
TOOL
0 0 50 0 0 0
ACCELERATION
high 0.2
low 0.4
LINKS
base 0 0 0 0 0 0 0 cylinder 50 100
arm  1 0 0 0 0 0 0 box 20 20 100
)";

RobotModel loadTiny(const std::string& name, const std::string&) {
  std::string upper = name;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (upper != "TINY") throw InputError(fmt::format("unknown robot model '{}'", name));
  return parseRobotModel(kTinyRobot, "tiny.robot", "");
}

// Two tetrahedra (two parts), and three (three parts).
constexpr const char* kTwoParts =
    "2 8 8 24\n1 4\n5 8\n"
    "0 0 0  10 0 0  0 10 0  0 0 10\n"
    "0 0 20  10 0 20  0 10 20  0 0 30\n"
    "1 3 -2\n1 2 -4\n2 3 -4\n3 1 -4\n"
    "5 7 -6\n5 6 -8\n6 7 -8\n7 5 -8\n";
constexpr const char* kThreeParts =
    "3 12 12 36\n1 4\n5 8\n9 12\n"
    "0 0 0  1 0 0  0 1 0  0 0 1\n"
    "0 0 2  1 0 2  0 1 2  0 0 3\n"
    "0 0 4  1 0 4  0 1 4  0 0 5\n"
    "1 3 -2\n1 2 -4\n2 3 -4\n3 1 -4\n"
    "5 7 -6\n5 6 -8\n6 7 -8\n7 5 -8\n"
    "9 11 -10\n9 10 -12\n10 11 -12\n11 9 -12\n";

// A cell with every section of docs/formats.md ("Sections from RS", then "Sections of olp").
constexpr const char* kEverySection = R"(# FILE: every.olp
CAMERA 1
fovy 350
aspect 1.5
clip 100.0 3000.0
polar 1500.0 450 600 0
lookat 250.0 0.0 100.0
CAMERA 3
fovy 333
polar 2000 -900 1 12.5
LIGHT 1
on
.8 .8 .8  .1 .1 .1  1. 1. 1. 0.
LIGHT 2
off
1 1 1  0 0 0  0 0 1000 1
MATERIALS
2 .2 .2 .2  .1 .7 .1  .3 .3 .3  32
1 .1 .1 .1  .6 .4 .2  .5 .5 .5  10
BGCOLOR
.2 .3 .4
ROBOT MODELS
1 TINY
2 tiny
ROBOT GEOMETRY
2 meshes/two.byu
OBJECT GEOMETRY
1 box 600 400 20
2 cylinder 15 40
3 sphere 12.5
4 meshes/three.byu 2
meshes/two.byu
7 meshes/three.byu
ROBOT POSITIONS
1 BS 0.0 0.0 0.0 90.0 0.0 0.0
2 BS 800 0 0 -90 0 0
2 TW 0 0 60 0 0 180
OBJECT POSITIONS
1 300.0 0.0 -20.0 0.0 0.0 0.0
2 300 -60 0 30 0 0
3 300 60 0 10 15 -20
ROBOT ATTRIBUTES
1 smooth 2
3 wire
OBJECT ATTRIBUTES
1 flat 1
4 box
OBJECT NAMES
1 table
2 can-1
3 ball_3
OBJECT PHYSICS
1 fixed
2 free mass 0.25 friction 0.4
3 free friction 0.8
FLOOR
-20
CHECKS
clearance 3
tolerance 0.05
grasp_tolerance 2
settle 1 4
tip 20
physics off
allow tiny.base floor
allow can* table
)";

class CellFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(dir_.path() / "meshes");
    dir_.write("meshes/two.byu", kTwoParts);
    dir_.write("meshes/three.byu", kThreeParts);
  }
  Cell parse(const std::string& text) const {
    return parseCell(text, "every.olp", dir_.str(), loadTiny);
  }
  std::string in(const std::string& rel) const { return (dir_.path() / rel).string(); }

  TempDir dir_;
};

void expectNear(const Pose& a, const Pose& b, const std::string& what) {
  EXPECT_TRUE(a.isApprox(b, 1e-12) || (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-9)
      << what << "\n"
      << a.matrix() << "\nvs\n"
      << b.matrix();
}

// Field by field: the model a file reads to, against the model its written text reads to.
void expectSameCell(const Cell& a, const Cell& b) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (size_t i = 0; i < a.cameras.size(); ++i) {
    const Camera &x = a.cameras[i], &y = b.cameras[i];
    SCOPED_TRACE(fmt::format("camera {}", x.index));
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.fovy, y.fovy);
    EXPECT_EQ(x.aspect, y.aspect);
    EXPECT_EQ(x.clip_near, y.clip_near);
    EXPECT_EQ(x.clip_far, y.clip_far);
    EXPECT_EQ(x.distance, y.distance);
    EXPECT_EQ(x.azimuth, y.azimuth);
    EXPECT_EQ(x.incidence, y.incidence);
    EXPECT_EQ(x.twist, y.twist);
    EXPECT_EQ(x.lookat, y.lookat);
  }
  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (size_t i = 0; i < a.lights.size(); ++i) {
    const Light &x = a.lights[i], &y = b.lights[i];
    SCOPED_TRACE(fmt::format("light {}", x.index));
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.on, y.on);
    EXPECT_EQ(x.color, y.color);
    EXPECT_EQ(x.ambient, y.ambient);
    EXPECT_EQ(x.position, y.position);
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    const Material &x = a.materials[i], &y = b.materials[i];
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.ambient, y.ambient);
    EXPECT_EQ(x.diffuse, y.diffuse);
    EXPECT_EQ(x.specular, y.specular);
    EXPECT_EQ(x.shininess, y.shininess);
  }
  EXPECT_EQ(a.has_bgcolor, b.has_bgcolor);
  EXPECT_EQ(a.bgcolor.has_value(), b.bgcolor.has_value());
  if (a.bgcolor && b.bgcolor) {
    EXPECT_EQ(*a.bgcolor, *b.bgcolor);
  }
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (size_t i = 0; i < a.robots.size(); ++i) {
    const RobotInstance &x = a.robots[i], &y = b.robots[i];
    SCOPED_TRACE(fmt::format("robot {}", x.index));
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.model_name, y.model_name);
    EXPECT_EQ(x.model.name, y.model.name);
    ASSERT_EQ(x.model.links.size(), y.model.links.size());
    for (size_t k = 0; k < x.model.links.size(); ++k) {
      EXPECT_EQ(x.model.links[k].shape.describe(), y.model.links[k].shape.describe());
      expectNear(x.model.links[k].X_FG, y.model.links[k].X_FG, "X_FG");
    }
    expectNear(x.X_SB, y.X_SB, "X_SB");
    expectNear(x.X_WT, y.X_WT, "X_WT");
    EXPECT_EQ(x.tool_given, y.tool_given);
    EXPECT_EQ(x.geometry, y.geometry);
  }
  ASSERT_EQ(a.robot_draw.size(), b.robot_draw.size());
  for (size_t k = 0; k < a.robot_draw.size(); ++k) {
    EXPECT_EQ(a.robot_draw[k].mode, b.robot_draw[k].mode);
    EXPECT_EQ(a.robot_draw[k].material, b.robot_draw[k].material);
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const Object &x = a.objects[i], &y = b.objects[i];
    SCOPED_TRACE(fmt::format("object {}", x.index));
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.shape.kind, y.shape.kind);
    EXPECT_EQ(x.shape.box, y.shape.box);
    EXPECT_EQ(x.shape.radius, y.shape.radius);
    EXPECT_EQ(x.shape.height, y.shape.height);
    EXPECT_EQ(x.shape.mesh_path, y.shape.mesh_path);
    EXPECT_EQ(x.shape.mesh_part, y.shape.mesh_part);
    expectNear(x.X_SO, y.X_SO, "X_SO");
    EXPECT_EQ(x.physics.fixed, y.physics.fixed);
    EXPECT_EQ(x.physics.mass, y.physics.mass);
    EXPECT_EQ(x.physics.friction, y.physics.friction);
    ASSERT_EQ(x.draw.has_value(), y.draw.has_value());
    if (x.draw) {
      EXPECT_EQ(x.draw->mode, y.draw->mode);
      EXPECT_EQ(x.draw->material, y.draw->material);
    }
  }
  EXPECT_EQ(a.floor_z, b.floor_z);
  EXPECT_EQ(a.checks.clearance, b.checks.clearance);
  EXPECT_EQ(a.checks.tolerance, b.checks.tolerance);
  EXPECT_EQ(a.checks.grasp_tolerance, b.checks.grasp_tolerance);
  EXPECT_EQ(a.checks.settle_mm, b.checks.settle_mm);
  EXPECT_EQ(a.checks.settle_deg, b.checks.settle_deg);
  EXPECT_EQ(a.checks.tip_deg, b.checks.tip_deg);
  EXPECT_EQ(a.checks.physics, b.checks.physics);
  EXPECT_EQ(a.checks.allow, b.checks.allow);
}

TEST_F(CellFile, ReadsEverySection) {
  const Cell c = parse(kEverySection);
  EXPECT_EQ(c.path, "every.olp");
  EXPECT_EQ(c.base_dir, dir_.str());

  ASSERT_EQ(c.cameras.size(), 2u);
  EXPECT_EQ(c.cameras[0].index, 1);
  EXPECT_DOUBLE_EQ(c.cameras[0].fovy, 35.0);  // tenths of a degree in the file
  EXPECT_DOUBLE_EQ(c.cameras[0].aspect, 1.5);
  EXPECT_DOUBLE_EQ(c.cameras[0].clip_near, 100);
  EXPECT_DOUBLE_EQ(c.cameras[0].clip_far, 3000);
  EXPECT_DOUBLE_EQ(c.cameras[0].distance, 1500);
  EXPECT_DOUBLE_EQ(c.cameras[0].azimuth, 45);
  EXPECT_DOUBLE_EQ(c.cameras[0].incidence, 60);
  EXPECT_DOUBLE_EQ(c.cameras[0].twist, 0);
  EXPECT_EQ(c.cameras[0].lookat, Vec3(250, 0, 100));
  EXPECT_EQ(c.cameras[1].index, 3);
  EXPECT_DOUBLE_EQ(c.cameras[1].fovy, 33.3);
  EXPECT_DOUBLE_EQ(c.cameras[1].azimuth, -90);
  EXPECT_DOUBLE_EQ(c.cameras[1].twist, 1.25);
  EXPECT_DOUBLE_EQ(c.cameras[1].aspect, Camera{}.aspect);  // not given: the default

  ASSERT_EQ(c.lights.size(), 2u);
  EXPECT_TRUE(c.lights[0].on);
  EXPECT_EQ(c.lights[0].color, Vec3(.8, .8, .8));
  EXPECT_EQ(c.lights[0].ambient, Vec3(.1, .1, .1));
  EXPECT_EQ(c.lights[0].position, Eigen::Vector4d(1, 1, 1, 0));
  EXPECT_FALSE(c.lights[1].on);
  EXPECT_EQ(c.lights[1].position, Eigen::Vector4d(0, 0, 1000, 1));

  ASSERT_EQ(c.materials.size(), 2u);
  EXPECT_EQ(c.materials[0].index, 1);  // in index order
  EXPECT_EQ(c.materials[0].diffuse, Vec3(.6, .4, .2));
  EXPECT_EQ(c.materials[1].shininess, 32);
  EXPECT_TRUE(c.has_bgcolor);
  ASSERT_TRUE(c.bgcolor);
  EXPECT_EQ(*c.bgcolor, Vec3(.2, .3, .4));

  ASSERT_EQ(c.robots.size(), 2u);
  const RobotInstance& r1 = c.robots[0];
  EXPECT_EQ(r1.model_name, "TINY");
  EXPECT_EQ(r1.model.name, "Tiny");
  EXPECT_FALSE(r1.tool_given);
  EXPECT_TRUE(r1.X_WT.isApprox(r1.model.X_WT));  // the model's TOOL
  EXPECT_TRUE(r1.X_SB.isApprox(poseFromXyzRzyx(0, 0, 0, {90, 0, 0})));
  EXPECT_EQ(r1.model.links[0].shape.describe(), "cylinder 50 100");
  const RobotInstance& r2 = c.robots[1];
  EXPECT_EQ(r2.model_name, "tiny");
  EXPECT_TRUE(r2.tool_given);
  EXPECT_TRUE(r2.X_WT.isApprox(poseFromXyzRzyx(0, 0, 60, {0, 0, 180})));
  EXPECT_EQ(r2.geometry, in("meshes/two.byu"));
  EXPECT_EQ(r2.model.links[1].shape.kind, Shape::Kind::Mesh);
  EXPECT_EQ(r2.model.links[1].shape.mesh_path, in("meshes/two.byu"));
  EXPECT_EQ(r2.model.links[1].shape.mesh_part, "2");

  ASSERT_EQ(c.robot_draw.size(), 3u);
  EXPECT_EQ(c.robot_draw[0].mode, "smooth");
  EXPECT_EQ(c.robot_draw[0].material, 2);
  EXPECT_EQ(c.robot_draw[1].mode, "flat");  // not given
  EXPECT_EQ(c.robot_draw[2].mode, "wire");

  ASSERT_EQ(c.objects.size(), 7u);
  for (size_t i = 0; i < c.objects.size(); ++i) EXPECT_EQ(c.objects[i].index, int(i) + 1);
  EXPECT_EQ(c.objects[0].name, "table");
  EXPECT_EQ(c.objects[0].shape.describe(), "box 600 400 20");
  EXPECT_TRUE(c.objects[0].physics.fixed);
  EXPECT_TRUE(c.objects[0].draw);
  EXPECT_EQ(c.objects[0].draw->material, 1);
  EXPECT_EQ(c.objects[1].name, "can-1");
  EXPECT_EQ(c.objects[1].shape.describe(), "cylinder 15 40");
  EXPECT_FALSE(c.objects[1].physics.fixed);
  EXPECT_EQ(c.objects[1].physics.mass, 0.25);
  EXPECT_EQ(c.objects[1].physics.friction, 0.4);
  EXPECT_TRUE(c.objects[1].X_SO.isApprox(poseFromXyzRzyx(300, -60, 0, {30, 0, 0})));
  EXPECT_EQ(c.objects[2].shape.describe(), "sphere 12.5");
  EXPECT_FALSE(c.objects[2].physics.mass);
  EXPECT_EQ(c.objects[2].physics.friction, 0.8);
  EXPECT_EQ(c.objects[3].name, "object4");  // the default name
  EXPECT_EQ(c.objects[3].shape.mesh_path, in("meshes/three.byu"));
  EXPECT_EQ(c.objects[3].shape.mesh_part, "2");
  EXPECT_EQ(c.objects[3].draw->mode, "box");
  EXPECT_TRUE(c.objects[3].X_SO.isApprox(Pose::Identity()));  // no OBJECT POSITIONS record
  // The bare PATH: every part of the file, numbered on from object 4.
  EXPECT_EQ(c.objects[4].shape.mesh_path, in("meshes/two.byu"));
  EXPECT_EQ(c.objects[4].shape.mesh_part, "1");
  EXPECT_EQ(c.objects[5].shape.mesh_part, "2");
  EXPECT_EQ(c.objects[6].shape.mesh_part, "");  // all parts merged
  EXPECT_FALSE(c.objects[6].draw);

  ASSERT_TRUE(c.floor_z);
  EXPECT_EQ(*c.floor_z, -20);
  EXPECT_EQ(c.checks.clearance, 3);
  EXPECT_EQ(c.checks.tolerance, 0.05);
  EXPECT_EQ(c.checks.grasp_tolerance, 2);
  EXPECT_EQ(c.checks.settle_mm, 1);
  EXPECT_EQ(c.checks.settle_deg, 4);
  EXPECT_EQ(c.checks.tip_deg, 20);
  EXPECT_FALSE(c.checks.physics);
  ASSERT_EQ(c.checks.allow.size(), 2u);
  EXPECT_EQ(c.checks.allow[1], std::make_pair(std::string("can*"), std::string("table")));

  ASSERT_NE(c.findObject("ball_3"), nullptr);
  EXPECT_EQ(c.findObject("ball_3")->index, 3);
  EXPECT_EQ(c.findObject("object5")->index, 5);
  EXPECT_EQ(c.findObject("nothing"), nullptr);
}

TEST_F(CellFile, DefaultsOfAnEmptyCell) {
  const Cell c = parse("# nothing but a comment\n");
  EXPECT_TRUE(c.cameras.empty());
  EXPECT_TRUE(c.robots.empty());
  EXPECT_TRUE(c.objects.empty());
  EXPECT_FALSE(c.has_bgcolor);
  ASSERT_TRUE(c.floor_z);
  EXPECT_EQ(*c.floor_z, 0.0);
  EXPECT_EQ(c.checks.clearance, 5.0);
  EXPECT_EQ(c.checks.tolerance, 0.1);
  EXPECT_EQ(c.checks.grasp_tolerance, 1.0);
  EXPECT_EQ(c.checks.settle_mm, 2.0);
  EXPECT_EQ(c.checks.settle_deg, 5.0);
  EXPECT_EQ(c.checks.tip_deg, 15.0);
  EXPECT_TRUE(c.checks.physics);
  const Cell off = parse("FLOOR\noff\nBGCOLOR\n");
  EXPECT_FALSE(off.floor_z);
  EXPECT_TRUE(off.has_bgcolor);
  EXPECT_FALSE(off.bgcolor);
  expectSameCell(off, parse(writeCell(off)));
}

TEST_F(CellFile, SectionsInAnyOrder) {
  // Positions and names before the geometry they refer to.
  const Cell c = parse(
      "OBJECT NAMES\n2 lid\nOBJECT POSITIONS\n2 1 2 3 0 0 0\nROBOT POSITIONS\n1 BS 5 0 0 0 0 0\n"
      "OBJECT GEOMETRY\n1 box 1 1 1\n2 sphere 1\nROBOT MODELS\n1 TINY\n");
  EXPECT_EQ(c.objects[1].name, "lid");
  EXPECT_EQ(c.objects[1].X_SO.translation(), Vec3(1, 2, 3));
  EXPECT_EQ(c.robots[0].X_SB.translation(), Vec3(5, 0, 0));
}

TEST_F(CellFile, WriteReadsBackToTheSameCellAndIsIdempotent) {
  const Cell c1 = parse(kEverySection);
  const std::string t1 = writeCell(c1);
  const Cell c2 = parse(t1);
  expectSameCell(c1, c2);
  const std::string t2 = writeCell(c2);
  EXPECT_EQ(t1, t2);
  // Paths relative to the cell's folder, tenths of a degree, and the section order of
  // docs/formats.md ("Sections of olp": the order of its two tables).
  EXPECT_NE(t1.find("\n4 meshes/three.byu 2\n"), std::string::npos) << t1;
  EXPECT_NE(t1.find("\n2 meshes/two.byu\n"), std::string::npos) << t1;
  EXPECT_NE(t1.find("fovy 333\n"), std::string::npos) << t1;
  EXPECT_NE(t1.find("polar 2000 -900 1 12.5\n"), std::string::npos) << t1;
  EXPECT_NE(t1.find("1 BS 0 0 0 90 0 0\n"), std::string::npos) << t1;
  const std::vector<std::string> order = {"CAMERA 1",
                                          "CAMERA 3",
                                          "LIGHT 1",
                                          "LIGHT 2",
                                          "MATERIALS",
                                          "BGCOLOR",
                                          "ROBOT MODELS",
                                          "ROBOT GEOMETRY",
                                          "OBJECT GEOMETRY",
                                          "ROBOT POSITIONS",
                                          "OBJECT POSITIONS",
                                          "ROBOT ATTRIBUTES",
                                          "OBJECT ATTRIBUTES",
                                          "OBJECT NAMES",
                                          "OBJECT PHYSICS",
                                          "FLOOR",
                                          "CHECKS"};
  size_t previous = 0;
  for (const std::string& header : order) {
    const size_t at = ("\n" + t1).find("\n" + header + "\n");
    ASSERT_NE(at, std::string::npos) << header << " missing\n" << t1;
    EXPECT_GE(at, previous) << header << " out of order\n" << t1;
    previous = at;
  }
}

TEST_F(CellFile, RoundTripOfPosesInEveryOrientation) {
  // Poses read back within round-off from their written text, gimbal lock included.
  std::string text = "OBJECT GEOMETRY\n";
  const double angles[][3] = {{0, 0, 0},    {90, 0, 0},      {-179.5, 33, 12}, {45, 90, 0},
                              {10, -90, 0}, {0.1, 0.2, 0.3}, {180, 0, 180},    {-30, 60, -150}};
  const size_t n = std::size(angles);
  for (size_t i = 0; i < n; ++i) text += fmt::format("{} box 1 1 1\n", i + 1);
  text += "OBJECT POSITIONS\n";
  for (size_t i = 0; i < n; ++i)
    text += fmt::format("{} 1.25 -3e2 0.001 {} {} {}\n", i + 1, angles[i][0], angles[i][1],
                        angles[i][2]);
  const Cell c1 = parse(text);
  const Cell c2 = parse(writeCell(c1));
  expectSameCell(c1, c2);
  EXPECT_EQ(writeCell(c2), writeCell(c1));
}

TEST_F(CellFile, LoadsAFileWithPathsRelativeToItsFolder) {
  const std::string path =
      dir_.write("cell.olp", "OBJECT GEOMETRY\n1 meshes/two.byu 1\n2 box 10 10 10\n");
  const Cell c = loadCell(path, loadTiny);
  EXPECT_EQ(c.path, path);
  EXPECT_EQ(c.base_dir, dir_.str());
  EXPECT_EQ(c.objects[0].shape.mesh_path, in("meshes/two.byu"));
  EXPECT_NE(writeCell(c).find("\n1 meshes/two.byu 1\n"), std::string::npos);
  // The part's mesh, through the shape.
  const TriangleMesh m = shapeMesh(c.objects[0].shape);
  EXPECT_NEAR(shapeVolume(c.objects[0].shape, &m), 1000.0 / 6.0, 1e-9);
  const std::string missing = in("none.olp");
  EXPECT_EQ(inputErrorOf([&] { loadCell(missing, loadTiny); }), missing + ": cannot read the file");
}

TEST_F(CellFile, SubnormalNumbersReadAndWriteBack) {
  // Writing them went through std::stod, which throws on subnormal values.
  const Cell c = parse("FLOOR\n1e-310\nCHECKS\nclearance 1e-320\n");
  EXPECT_EQ(*c.floor_z, 1e-310);
  EXPECT_EQ(c.checks.clearance, 1e-320);
  const Cell back = parse(writeCell(c));
  EXPECT_EQ(*back.floor_z, 1e-310);
  EXPECT_EQ(back.checks.clearance, 1e-320);
}

TEST_F(CellFile, ShapesAtTheSizeLimitAreRead) {
  const Cell c = parse("OBJECT GEOMETRY\n1 box 2000 2000 2000\n2 cylinder 2000 2000\nCHECKS\n"
                       "clearance 50\n");
  EXPECT_EQ(c.objects[0].shape.describe(), "box 2000 2000 2000");
  EXPECT_EQ(c.objects[1].shape.describe(), "cylinder 2000 2000");
  EXPECT_EQ(c.checks.clearance, 50);
}

TEST_F(CellFile, LastLineIsKept) {
  EXPECT_EQ(parse("FLOOR\n0\n\n# end\n").last_line, 4);
}

TEST_F(CellFile, WriterRefusesWhatNoFileCanHold) {
  Cell c;
  Object o;
  o.index = 1;
  o.name = "two words";
  c.objects.push_back(o);
  EXPECT_THROW(writeCell(c), std::invalid_argument);
}

using namespace std::string_literals;

struct BrokenCell {
  const char* what;
  std::string text;
  std::string error;  ///< "{dir}" stands for the cell's folder
};
// Test names carry the case's name; this keeps ctest's listing to it too.
[[maybe_unused]] void PrintTo(const BrokenCell& c, std::ostream* os) { *os << c.what; }

class BrokenCellFile : public ::testing::TestWithParam<BrokenCell> {};

TEST_P(BrokenCellFile, IsAnInputErrorWithFileAndLine) {
  TempDir dir;
  dir.write("three.byu", kThreeParts);
  dir.write("broken.byu", "1 4 4\n");
  dir.write("minint.byu", "1 3 1 3\n1 1\n0 0 0 1 0 0 0 1 0\n1 2 -9223372036854775808\n");
  std::filesystem::create_directories(dir.str() + "/sub");
  std::string expected = GetParam().error;
  if (auto at = expected.find("{dir}"); at != std::string::npos) expected.replace(at, 5, dir.str());
  EXPECT_EQ(inputErrorOf([&] { parseCell(GetParam().text, "bad.olp", dir.str(), loadTiny); }),
            expected);
}

const std::string kBox = "OBJECT GEOMETRY\n1 box 1 1 1\n";  // lines 1-2
const std::string kTwoBoxes = kBox + "2 box 1 1 1\n";       // lines 1-3
const std::string kRobot = "ROBOT MODELS\n1 TINY\n";        // lines 1-2

INSTANTIATE_TEST_SUITE_P(
    Table, BrokenCellFile,
    ::testing::Values(
        // The grammar and the sections.
        BrokenCell{"record_before_header", "1 box 1 1 1\n",
                   "bad.olp:1: expected a section header before '1'"},
        BrokenCell{"unknown_section", "# a comment\nGRAVITY\n9.81\n",
                   "bad.olp:2: unknown section 'GRAVITY' (the nearest known one is CAMERA)"},
        BrokenCell{"unknown_indexed_section", "MATERIALS 2\n",
                   "bad.olp:1: unknown section 'MATERIALS 2'"},
        // Only the known names are headers; the nearest is named.
        BrokenCell{"misspelt_section", kBox + "OBJECT POSITION\n1 0 0 0 0 0 0\n",
                   "bad.olp:3: unknown section 'OBJECT POSITION' (the nearest known one is "
                   "OBJECT POSITIONS)"},
        BrokenCell{"upper_case_word_in_a_section", "FLOOR\nOFF\n",
                   "bad.olp:2: unknown section 'OFF' (the nearest known one is FLOOR)"},
        // Numbers far beyond a workcell (FCL asserted on 1e200, distances failed at 1e160).
        BrokenCell{"far_position", kBox + "OBJECT POSITIONS\n1 1e160 0 0 0 0 0\n",
                   "bad.olp:4: OBJECT POSITIONS: x: expected a value within -1e6..1e6, got "
                   "1e160"},
        BrokenCell{"far_angle", kBox + "OBJECT POSITIONS\n1 0 0 0 0 0 -2e200\n",
                   "bad.olp:4: OBJECT POSITIONS: rx: expected a value within -1e6..1e6, got "
                   "-2e200"},
        BrokenCell{"huge_box", "OBJECT GEOMETRY\n1 box 1 1e308 1\n",
                   "bad.olp:2: OBJECT GEOMETRY: LY: expected a value in 0..2000 mm, got "
                   "1e308"},
        BrokenCell{"box_past_the_sweep", "OBJECT GEOMETRY\n1 box 30 30 2001\n",
                   "bad.olp:2: OBJECT GEOMETRY: LZ: expected a value in 0..2000 mm, got 2001"},
        BrokenCell{"first_bad_size_named", "OBJECT GEOMETRY\n1 box 1e6 1e6 1e6\n",
                   "bad.olp:2: OBJECT GEOMETRY: LX: expected a value in 0..2000 mm, got 1e6"},
        BrokenCell{"cylinder_past_the_sweep", "OBJECT GEOMETRY\n1 cylinder 10 2001\n",
                   "bad.olp:2: OBJECT GEOMETRY: H: expected a value in 0..2000 mm, got 2001"},
        BrokenCell{"huge_sphere", "OBJECT GEOMETRY\n1 sphere 1000001\n",
                   "bad.olp:2: OBJECT GEOMETRY: R: expected a value in 0..2000 mm, got "
                   "1000001"},
        BrokenCell{"far_floor", "FLOOR\n-1e200\n",
                   "bad.olp:2: FLOOR: Z: expected a value within -1e6..1e6, got -1e200"},
        BrokenCell{"far_robot", kRobot + "ROBOT POSITIONS\n1 BS 0 0 1e7 0 0 0\n",
                   "bad.olp:4: ROBOT POSITIONS: z: expected a value within -1e6..1e6, got 1e7"},
        BrokenCell{"huge_clearance", "CHECKS\nclearance 1e300\n",
                   "bad.olp:2: CHECKS: clearance: expected a value in 0..50 mm, got 1e300"},
        BrokenCell{"clearance_past_the_sweep", "CHECKS\nclearance 51\n",
                   "bad.olp:2: CHECKS: clearance: expected a value in 0..50 mm, got 51"},
        BrokenCell{"byu_index_most_negative", "OBJECT GEOMETRY\n1 minint.byu\n",
                   "bad.olp:2: OBJECT GEOMETRY: mesh file 'minint.byu': {dir}/minint.byu:4: "
                   "polygon 1: vertex index 9223372036854775808 out of range 1..3"},
        BrokenCell{"mesh_is_a_folder", "OBJECT GEOMETRY\n1 sub\n",
                   "bad.olp:2: OBJECT GEOMETRY: mesh file 'sub': {dir}/sub: cannot read the "
                   "mesh: not a regular file"},
        BrokenCell{"duplicate_section", "FLOOR\n0\nFLOOR\n1\n",
                   "bad.olp:3: duplicate section FLOOR (first on line 1)"},
        BrokenCell{"duplicate_camera", "CAMERA 1\nfovy 350\nCAMERA 1\nfovy 300\n",
                   "bad.olp:3: duplicate section CAMERA 1 (first on line 1)"},
        // CAMERA n
        BrokenCell{"camera_out_of_range", "CAMERA 7\nfovy 350\n",
                   "bad.olp:1: CAMERA 7: camera number 7 out of range 1..6"},
        BrokenCell{"camera_without_number", "CAMERA\nfovy 350\n",
                   "bad.olp:1: CAMERA: expected a camera number (CAMERA 1..6)"},
        BrokenCell{"camera_keyword", "CAMERA 1\nzoom 2\n",
                   "bad.olp:2: CAMERA 1: expected fovy, aspect, clip, polar or lookat, got 'zoom'"},
        BrokenCell{"camera_polar_fields", "CAMERA 1\npolar 1500 450 600\n",
                   "bad.olp:2: CAMERA 1: expected 5 fields (polar DIST AZIM INC TWIST, angles in "
                   "tenths of a degree), got 4"},
        BrokenCell{"camera_fovy_not_number", "CAMERA 2\nfovy wide\n",
                   "bad.olp:2: CAMERA 2: fovy: expected a number, got 'wide'"},
        BrokenCell{"camera_fovy_range", "CAMERA 2\nfovy 1800\n",
                   "bad.olp:2: CAMERA 2: fovy: expected 0 < F < 1800 (tenths of a degree), got "
                   "1800"},
        BrokenCell{"camera_duplicate_keyword", "CAMERA 1\nfovy 350\nfovy 400\n",
                   "bad.olp:3: CAMERA 1: duplicate 'fovy' (first on line 2)"},
        BrokenCell{"camera_clip", "CAMERA 1\nclip 100 50\n",
                   "bad.olp:2: CAMERA 1: clip: FAR 50 must lie beyond NEAR 100"},
        // LIGHT n
        BrokenCell{"light_out_of_range", "LIGHT 9\non\n1 1 1 0 0 0 0 0 1 0\n",
                   "bad.olp:1: LIGHT 9: light number 9 out of range 1..8"},
        BrokenCell{"light_state", "LIGHT 1\nbright\n1 1 1 0 0 0 0 0 1 0\n",
                   "bad.olp:2: LIGHT 1: expected 'on' or 'off', got 'bright'"},
        BrokenCell{"light_numbers", "LIGHT 1\non\n1 1 1 0 0 0 0 0 1\n",
                   "bad.olp:3: LIGHT 1: expected 10 fields (r g b ar ag ab x y z w), got 9"},
        BrokenCell{"light_missing_numbers", "LIGHT 1\non\n",
                   "bad.olp:2: LIGHT 1: expected 'on' or 'off', then a line of 10 numbers (r g b "
                   "ar ag ab x y z w)"},
        BrokenCell{"light_extra_record", "LIGHT 1\non\n1 1 1 0 0 0 0 0 1 0\noff\n",
                   "bad.olp:4: LIGHT 1: unexpected record after the light's 10 numbers"},
        // MATERIALS, BGCOLOR
        BrokenCell{"material_fields", "MATERIALS\n1 .1 .1 .1 .6 .4 .2 .5 .5 .5\n",
                   "bad.olp:2: MATERIALS: expected 11 fields (n ar ag ab dr dg db sr sg sb "
                   "shininess), got 10"},
        BrokenCell{"material_colour", "MATERIALS\n1 .1 .1 .1 .6 .4 1.2 .5 .5 .5 10\n",
                   "bad.olp:2: MATERIALS: db: expected a value in 0..1, got 1.2"},
        BrokenCell{"material_duplicate",
                   "MATERIALS\n1 0 0 0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 0 0 0 1\n",
                   "bad.olp:3: MATERIALS: duplicate material 1 (first on line 2)"},
        BrokenCell{"bgcolor_fields", "BGCOLOR\n.1 .2\n",
                   "bad.olp:2: BGCOLOR: expected 3 fields (r g b), got 2"},
        // ROBOT MODELS, ROBOT GEOMETRY, ROBOT POSITIONS, ROBOT ATTRIBUTES
        BrokenCell{"robot_model_unknown", "ROBOT MODELS\n1 PUMA\n",
                   "bad.olp:2: ROBOT MODELS: robot model 'PUMA': unknown robot model 'PUMA'"},
        BrokenCell{"robot_model_fields", "ROBOT MODELS\n1\n",
                   "bad.olp:2: ROBOT MODELS: expected 2 fields (n MODEL), got 1"},
        BrokenCell{"robot_duplicate", kRobot + "1 TINY\n",
                   "bad.olp:3: ROBOT MODELS: duplicate robot 1 (first on line 2)"},
        BrokenCell{"robot_gap", "ROBOT MODELS\n2 TINY\n",
                   "bad.olp:1: ROBOT MODELS: robot 1 is missing (robots are numbered 1..2 "
                   "without gaps)"},
        BrokenCell{"robot_not_in_models", kRobot + "ROBOT POSITIONS\n2 BS 0 0 0 0 0 0\n",
                   "bad.olp:4: ROBOT POSITIONS: robot 2 is not in ROBOT MODELS (robots: 1..1)"},
        BrokenCell{"robot_positions_without_models", "ROBOT POSITIONS\n1 BS 0 0 0 0 0 0\n",
                   "bad.olp:2: ROBOT POSITIONS: robot 1 is not in ROBOT MODELS (robots: none)"},
        BrokenCell{"robot_positions_fields", kRobot + "ROBOT POSITIONS\n1 BS 0 0 0 0 0\n",
                   "bad.olp:4: ROBOT POSITIONS: expected 8 fields (n BS|TW x y z rz ry rx), got 7"},
        BrokenCell{"robot_positions_kind", kRobot + "ROBOT POSITIONS\n1 XX 0 0 0 0 0 0\n",
                   "bad.olp:4: ROBOT POSITIONS: expected BS or TW, got 'XX'"},
        BrokenCell{"robot_positions_duplicate",
                   kRobot + "ROBOT POSITIONS\n1 BS 0 0 0 0 0 0\n1 BS 1 0 0 0 0 0\n",
                   "bad.olp:5: ROBOT POSITIONS: duplicate BS of robot 1 (first on line 4)"},
        BrokenCell{"robot_geometry_parts", kRobot + "ROBOT GEOMETRY\n1 three.byu\n",
                   "bad.olp:4: ROBOT GEOMETRY: 'three.byu' has 3 parts, model Tiny has 2 links "
                   "(one part per link, in the model's link order)"},
        BrokenCell{"robot_geometry_missing", kRobot + "ROBOT GEOMETRY\n1 links.byu\n",
                   "bad.olp:4: ROBOT GEOMETRY: mesh file 'links.byu': {dir}/links.byu: cannot "
                   "read the file"},
        BrokenCell{"robot_attributes_part", kRobot + "ROBOT ATTRIBUTES\n3 flat\n",
                   "bad.olp:4: ROBOT ATTRIBUTES: part 3 out of range (the robots have parts "
                   "1..2)"},
        BrokenCell{"robot_attributes_mode", kRobot + "ROBOT ATTRIBUTES\n1 glossy\n",
                   "bad.olp:4: ROBOT ATTRIBUTES: expected flat, smooth, wire or box, got "
                   "'glossy'"},
        // OBJECT GEOMETRY
        BrokenCell{"mesh_file_missing", "OBJECT GEOMETRY\n1 missing.stl\n",
                   "bad.olp:2: OBJECT GEOMETRY: mesh file 'missing.stl': {dir}/missing.stl: "
                   "cannot read the file"},
        BrokenCell{"mesh_file_broken", "OBJECT GEOMETRY\nbroken.byu\n",
                   "bad.olp:2: OBJECT GEOMETRY: mesh file 'broken.byu': {dir}/broken.byu:1: "
                   "header: expected 4 numbers (nparts nvertices npolygons nedges), got 3"},
        BrokenCell{"mesh_part_number", "OBJECT GEOMETRY\n1 three.byu 4\n",
                   "bad.olp:2: OBJECT GEOMETRY: three.byu: no part 4 (the file has 3 parts)"},
        BrokenCell{"mesh_part_name", "OBJECT GEOMETRY\n1 three.byu lid\n",
                   "bad.olp:2: OBJECT GEOMETRY: three.byu: no part 'lid' (parts 1..3)"},
        BrokenCell{"mesh_fields", "OBJECT GEOMETRY\n1 three.byu 1 2\n",
                   "bad.olp:2: OBJECT GEOMETRY: expected 2 to 3 fields (n PATH [PART]), got 4"},
        BrokenCell{"box_fields", "OBJECT GEOMETRY\n1 box 10 20\n",
                   "bad.olp:2: OBJECT GEOMETRY: expected 5 fields (n box LX LY LZ), got 4"},
        BrokenCell{"cylinder_fields", "OBJECT GEOMETRY\n1 cylinder 10\n",
                   "bad.olp:2: OBJECT GEOMETRY: expected 4 fields (n cylinder R H), got 3"},
        BrokenCell{"sphere_negative", "OBJECT GEOMETRY\n1 sphere -3\n",
                   "bad.olp:2: OBJECT GEOMETRY: R must be positive, got -3"},
        BrokenCell{"box_not_number", "OBJECT GEOMETRY\n1 box 10 x 20\n",
                   "bad.olp:2: OBJECT GEOMETRY: LY: expected a number, got 'x'"},
        BrokenCell{"object_number_alone", "OBJECT GEOMETRY\n3\n",
                   "bad.olp:2: OBJECT GEOMETRY: object 3: expected a shape after the number (box "
                   "LX LY LZ, cylinder R H, sphere R or PATH [PART])"},
        BrokenCell{"object_number_zero", "OBJECT GEOMETRY\n0 box 1 1 1\n",
                   "bad.olp:2: OBJECT GEOMETRY: object number must be at least 1, got 0"},
        BrokenCell{"object_number_not_integer", "OBJECT GEOMETRY\nx box 1 1 1\n",
                   "bad.olp:2: OBJECT GEOMETRY: object number: expected an integer, got 'x'"},
        BrokenCell{"object_duplicate", kBox + "1 sphere 2\n",
                   "bad.olp:3: OBJECT GEOMETRY: duplicate object 1 (first on line 2)"},
        BrokenCell{"object_duplicate_after_bare_path", kBox + "three.byu\n3 sphere 2\n",
                   "bad.olp:4: OBJECT GEOMETRY: duplicate object 3 (first on line 3)"},
        BrokenCell{"object_gap", kBox + "3 sphere 2\n",
                   "bad.olp:1: OBJECT GEOMETRY: object 2 has no geometry (objects are numbered "
                   "1..3 without gaps)"},
        // OBJECT POSITIONS, ATTRIBUTES, NAMES, PHYSICS
        BrokenCell{"positions_fields", kBox + "OBJECT POSITIONS\n1 0 0 0 0 0\n",
                   "bad.olp:4: OBJECT POSITIONS: expected 7 fields (n x y z rz ry rx), got 6"},
        BrokenCell{"positions_not_number", kBox + "OBJECT POSITIONS\n1 0 0 0 0 ten 0\n",
                   "bad.olp:4: OBJECT POSITIONS: ry: expected a number, got 'ten'"},
        BrokenCell{"positions_without_geometry", kBox + "OBJECT POSITIONS\n2 0 0 0 0 0 0\n",
                   "bad.olp:4: OBJECT POSITIONS: object 2 has no geometry (OBJECT GEOMETRY "
                   "defines objects: 1..1)"},
        BrokenCell{"positions_no_geometry_section", "OBJECT POSITIONS\n1 0 0 0 0 0 0\n",
                   "bad.olp:2: OBJECT POSITIONS: object 1 has no geometry (OBJECT GEOMETRY "
                   "defines objects: none)"},
        BrokenCell{"positions_duplicate", kBox + "OBJECT POSITIONS\n1 0 0 0 0 0 0\n1 1 0 0 0 0 0\n",
                   "bad.olp:5: OBJECT POSITIONS: duplicate object 1 (first on line 4)"},
        BrokenCell{"attributes_mode", kBox + "OBJECT ATTRIBUTES\n1 shiny\n",
                   "bad.olp:4: OBJECT ATTRIBUTES: expected flat, smooth, wire or box, got "
                   "'shiny'"},
        BrokenCell{"attributes_material", kBox + "OBJECT ATTRIBUTES\n1 flat 3\n",
                   "bad.olp:4: OBJECT ATTRIBUTES: material 3 is not in MATERIALS"},
        BrokenCell{"attributes_without_geometry", kBox + "OBJECT ATTRIBUTES\n5 flat\n",
                   "bad.olp:4: OBJECT ATTRIBUTES: object 5 has no geometry (OBJECT GEOMETRY "
                   "defines objects: 1..1)"},
        BrokenCell{"name_characters", kBox + "OBJECT NAMES\n1 my.block\n",
                   "bad.olp:4: OBJECT NAMES: name 'my.block' may hold only letters, digits, '_' "
                   "and '-'"},
        BrokenCell{"name_duplicate", kTwoBoxes + "OBJECT NAMES\n1 block\n2 block\n",
                   "bad.olp:6: OBJECT NAMES: duplicate name 'block' (object 1 on line 5)"},
        BrokenCell{"name_is_another_default", kTwoBoxes + "OBJECT NAMES\n2 object1\n",
                   "bad.olp:5: OBJECT NAMES: name 'object1' is the default name of object 1, "
                   "which has no name of its own"},
        BrokenCell{"name_floor", kBox + "OBJECT NAMES\n1 floor\n",
                   "bad.olp:4: OBJECT NAMES: the name 'floor' is the floor plane's"},
        BrokenCell{"name_index_duplicate", kBox + "OBJECT NAMES\n1 a\n1 b\n",
                   "bad.olp:5: OBJECT NAMES: duplicate object 1 (first on line 4)"},
        BrokenCell{"physics_kind", kBox + "OBJECT PHYSICS\n1 loose\n",
                   "bad.olp:4: OBJECT PHYSICS: expected fixed or free, got 'loose'"},
        BrokenCell{"physics_mass", kBox + "OBJECT PHYSICS\n1 free mass 0\n",
                   "bad.olp:4: OBJECT PHYSICS: mass: expected a value in 0.0001..10000 kg, got 0"},
        BrokenCell{"physics_mass_subnormal", kBox + "OBJECT PHYSICS\n1 free mass 1e-310 friction 0.5\n",
                   "bad.olp:4: OBJECT PHYSICS: mass: expected a value in 0.0001..10000 kg, got 1e-310"},
        BrokenCell{"physics_mass_huge", kBox + "OBJECT PHYSICS\n1 free mass 1e300\n",
                   "bad.olp:4: OBJECT PHYSICS: mass: expected a value in 0.0001..10000 kg, got 1e300"},
        BrokenCell{"physics_friction", kBox + "OBJECT PHYSICS\n1 free friction -1\n",
                   "bad.olp:4: OBJECT PHYSICS: friction: expected a value in 0..10, got -1"},
        BrokenCell{"physics_friction_huge", kBox + "OBJECT PHYSICS\n1 free friction 1e300\n",
                   "bad.olp:4: OBJECT PHYSICS: friction: expected a value in 0..10, got 1e300"},
        BrokenCell{"physics_keyword", kBox + "OBJECT PHYSICS\n1 free weight 2\n",
                   "bad.olp:4: OBJECT PHYSICS: expected mass KG or friction MU, got 'weight'"},
        BrokenCell{"physics_missing_value", kBox + "OBJECT PHYSICS\n1 free mass\n",
                   "bad.olp:4: OBJECT PHYSICS: mass: expected a value after it"},
        BrokenCell{"physics_duplicate_keyword", kBox + "OBJECT PHYSICS\n1 free mass 1 mass 2\n",
                   "bad.olp:4: OBJECT PHYSICS: duplicate 'mass'"},
        // FLOOR, CHECKS
        BrokenCell{"floor_not_number", "FLOOR\nlow\n",
                   "bad.olp:2: FLOOR: Z: expected a number, got 'low'"},
        BrokenCell{"floor_empty", "FLOOR\n", "bad.olp:1: FLOOR: expected a height Z or 'off'"},
        BrokenCell{"floor_two_records", "FLOOR\n0\n1\n",
                   "bad.olp:3: FLOOR: expected one record (Z or off)"},
        BrokenCell{"checks_keyword", "CHECKS\nmargin 3\n",
                   "bad.olp:2: CHECKS: expected clearance, tolerance, grasp_tolerance, settle, "
                   "tip, physics or allow, got 'margin'"},
        BrokenCell{"checks_tip_fields", "CHECKS\ntip\n",
                   "bad.olp:2: CHECKS: expected 2 fields (tip DEG), got 1"},
        BrokenCell{"checks_tip_not_number", "CHECKS\nclearance 5\ntip steep\n",
                   "bad.olp:3: CHECKS: tip: expected a number, got 'steep'"},
        BrokenCell{"checks_tip_zero", "CHECKS\ntip 0\n",
                   "bad.olp:2: CHECKS: tip: expected degrees in (0, 180], got 0"},
        BrokenCell{"checks_tip_negative", "CHECKS\ntip -5\n",
                   "bad.olp:2: CHECKS: tip: expected degrees in (0, 180], got -5"},
        BrokenCell{"checks_tip_beyond_half_turn", "CHECKS\ntip 200\n",
                   "bad.olp:2: CHECKS: tip: expected degrees in (0, 180], got 200"},
        BrokenCell{"checks_tip_duplicate", "CHECKS\ntip 10\ntip 20\n",
                   "bad.olp:3: CHECKS: duplicate 'tip' (first on line 2)"},
        BrokenCell{"checks_settle_fields", "CHECKS\nsettle 2\n",
                   "bad.olp:2: CHECKS: expected 3 fields (settle MM DEG), got 2"},
        BrokenCell{"checks_physics", "CHECKS\nphysics maybe\n",
                   "bad.olp:2: CHECKS: physics: expected on or off, got 'maybe'"},
        BrokenCell{"checks_duplicate", "CHECKS\nclearance 3\nclearance 4\n",
                   "bad.olp:3: CHECKS: duplicate 'clearance' (first on line 2)"},
        BrokenCell{"checks_tolerance", "CHECKS\ntolerance 0\n",
                   "bad.olp:2: CHECKS: tolerance: expected a value in 0.001..100 mm, got 0"},
        BrokenCell{"checks_tolerance_tiny", "CHECKS\ntolerance 1e-300\n",
                   "bad.olp:2: CHECKS: tolerance: expected a value in 0.001..100 mm, got 1e-300"},
        BrokenCell{"checks_clearance_beyond_range", "CHECKS\nclearance 1e6\n",
                   "bad.olp:2: CHECKS: clearance: expected a value in 0..50 mm, got 1e6"},
        BrokenCell{"checks_grasp_tolerance_huge", "CHECKS\ngrasp_tolerance 1e5\n",
                   "bad.olp:2: CHECKS: grasp_tolerance: expected a value in 0..100 mm, got 1e5"},
        BrokenCell{"checks_settle_angle", "CHECKS\nsettle 2 720\n",
                   "bad.olp:2: CHECKS: settle DEG: expected a value in 0..180 deg, got 720"},
        BrokenCell{"nul_in_a_word", "OBJECT GEOMETRY\n1 box 1 1 1\nOBJECT NAMES\n1 blo\0ck\n"s,
                   "bad.olp:4: a NUL byte at column 6"},
        BrokenCell{"name_not_utf8", "OBJECT GEOMETRY\n1 box 1 1 1\nOBJECT NAMES\n1 bl\xe9" "ck\n",
                   "bad.olp:4: a byte that is not UTF-8 text (0xe9) at column 5"},
        BrokenCell{"long_token", "OBJECT GEOMETRY\n1 box 1 1 1\nOBJECT ATTRIBUTES\n1 " +
                                      std::string(100000, 'w') + "\n",
                   "bad.olp:4: OBJECT ATTRIBUTES: expected flat, smooth, wire or box, got '" +
                       std::string(80, 'w') + "...'"},
        BrokenCell{"checks_allow_fields", "CHECKS\nallow a\n",
                   "bad.olp:2: CHECKS: expected 3 fields (allow A B), got 2"}),
    [](const ::testing::TestParamInfo<BrokenCell>& info) { return std::string(info.param.what); });

}  // namespace
}  // namespace olp
