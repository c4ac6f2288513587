// What a link looks like apart from what is checked: the `.robot` file's VISUAL section
// (docs/formats.md), the RV-M1's visual model in assets/, and the rule that what is drawn lies
// inside what is checked. Broken VISUAL records give one error, asserted by its whole message.

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "engine/core/error.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/report/report.hpp"
#include "engine/robot/robot_model.hpp"
#include "engine/robot/visual.hpp"
#include "engine/vet/vet.hpp"
#include "geometry/temp_dir.hpp"
#include "support/fixture_scene.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

const std::string kModel =
    "ROBOT NAME\nTEST1\n"                         // lines 1-2
    "JOINTS\n1 0 0 300 0 R -150 150 120 waist\n"  // lines 3-4
    "ACCELERATION\nhigh 0.2\nlow 0.4\n"           // lines 5-7
    "LINKS\n"                                     // line 8
    "base 0 0 0 0 0 0 0 cylinder 90 100\n"        // line 9
    "arm 1 0 0 0 0 0 0 box 40 40 200\n"           // line 10
    "VISUAL\n";                                   // line 11, records from line 12

// A tetrahedron 10 mm high on the origin, and the materials table, as files a model names.
const std::string kTetra =
    "1 4 4 12\n1 4\n-5 -5 0 5 -5 0 0 5 0 0 0 10\n1 3 -2\n1 2 -4\n2 3 -4\n3 1 -4\n";
const std::string kMaterials = "MATERIALS\nivory 0.9 0.9 0.85 0.5\ndark 0.1 0.1 0.1 0.7\n";

ModelFileSource files(std::map<std::string, std::string> extra = {}) {
  extra.emplace("m/tetra.byu", kTetra);
  extra.emplace("m/materials.txt", kMaterials);
  return [extra](const std::string& path) -> std::optional<std::string> {
    const auto it = extra.find(path);
    if (it == extra.end()) return std::nullopt;
    return it->second;
  };
}

RobotModel parse(const std::string& visual, const ModelFileSource& f = files()) {
  return parseRobotModel(kModel + visual, "m/test.robot", "m", f);
}

std::string errorOf(const std::string& visual, const ModelFileSource& f = files()) {
  try {
    parse(visual, f);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotVisual, PiecesWithTheirFramesMeshesAndMaterials) {
  const RobotModel m = parse(
      "materials materials.txt\n"
      "arm 0 0 10 90 0 0 tetra.byu dark\n"
      "arm 0 0 100 0 0 0 tetra.byu 1 ivory\n"
      "base 0 0 0 0 0 0 cylinder 80 90 ivory\n");
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_EQ(m.materials[1].name, "dark");
  EXPECT_EQ(m.materials[1].color, Vec3(0.1, 0.1, 0.1));
  EXPECT_EQ(m.materials[1].roughness, 0.7);
  ASSERT_EQ(m.visuals.size(), 3u);
  const VisualPiece& a = m.visuals[0];
  EXPECT_EQ(a.link, 1);
  EXPECT_EQ(a.material, 1);
  EXPECT_EQ(a.line, 13);
  EXPECT_EQ(a.shape.describe(), "m/tetra.byu");
  ASSERT_TRUE(a.mesh);
  EXPECT_EQ(a.mesh->triangles.size(), 4u);
  EXPECT_TRUE(a.X_FV.isApprox(poseFromXyzRzyx(0, 0, 10, {90, 0, 0})));
  EXPECT_EQ(m.visuals[1].shape.describe(), "m/tetra.byu 1");
  EXPECT_EQ(m.visuals[2].link, 0);
  EXPECT_EQ(m.visuals[2].shape.describe(), "cylinder 80 90");
  EXPECT_FALSE(m.visuals[2].mesh);
  // Without VISUAL a model has no pieces: its links are drawn as their shapes.
  EXPECT_TRUE(parseRobotModel(kModel.substr(0, kModel.size() - 7), "t.robot", "").visuals.empty());
}

TEST(RobotVisual, BrokenRecordsAreReportedByFileAndLine) {
  const std::string t = "materials materials.txt\n";  // line 12
  const std::map<std::string, std::string> cases = {
      {"arm 0 0 0 0 0 0 tetra.byu dark\n",
       "m/test.robot:12: VISUAL: material 'dark': no table named (materials PATH)"},
      {t + "hand 0 0 0 0 0 0 tetra.byu dark\n",
       "m/test.robot:13: VISUAL: unknown link 'hand' (not in LINKS)"},
      {t + "arm 0 0 0 0 0 0 tetra.byu\n",
       "m/test.robot:13: VISUAL: expected at least 9 fields (link x y z rz ry rx shape... "
       "material), got 8"},
      {t + "arm 0 0 0 0 0 0 tetra.byu red\n",
       "m/test.robot:13: VISUAL: unknown material 'red' (not in materials.txt)"},
      {t + "arm 0 0 0 0 0 x tetra.byu dark\n",
       "m/test.robot:13: VISUAL: rx: expected a number, got 'x'"},
      {t + "arm 0 0 0 0 0 0 box 1 2 dark\n",
       "m/test.robot:13: VISUAL: box: expected 3 numbers (LX LY LZ)"},
      {t + "arm 0 0 0 0 0 0 box 1 2 3 4 dark\n",
       "m/test.robot:13: VISUAL: unexpected field '4' after the shape"},
      {t + "arm 0 0 0 0 0 0 tetra.byu 2 dark\n",
       "m/test.robot:13: VISUAL: mesh 'tetra.byu': no part 2 (the file has 1 part)"},
      {t + "arm 0 0 0 0 0 0 gone.byu dark\n",
       "m/test.robot:13: VISUAL: mesh 'gone.byu': cannot read the file"},
      {t + "materials materials.txt\n", "m/test.robot:13: VISUAL: duplicate 'materials'"},
      {"materials gone.txt\n",
       "m/test.robot:12: VISUAL: materials 'gone.txt': cannot read the file"},
      {"materials bad.txt\n", "m/bad.txt:3: MATERIALS: r: expected a value in 0..1, got 1.5"},
      {"materials twice.txt\n", "m/twice.txt:3: MATERIALS: duplicate material 'a'"},
      {"materials short.txt\n",
       "m/short.txt:2: MATERIALS: expected 5 fields (name r g b roughness), got 4"},
      {"materials broken.byu\n", "m/broken.byu:1: expected a section header before '1'"},
      {t + "arm 0 0 0 0 0 0 broken.byu dark\n",
       "m/broken.byu:2: part 1: expected 2 numbers (first_polygon last_polygon), got 1"},
  };
  const ModelFileSource f = files({{"m/bad.txt", "MATERIALS\na 0 0 0 0\nb 1.5 0 0 0\n"},
                                   {"m/twice.txt", "MATERIALS\na 0 0 0 0\na 1 0 0 0\n"},
                                   {"m/short.txt", "MATERIALS\na 0 0 0\n"},
                                   {"m/broken.byu", "1 4 4 12\n1\n"}});
  for (const auto& [visual, message] : cases) EXPECT_EQ(errorOf(visual, f), message) << visual;
}

// The bundled RV-M1 as assets/ draws it: every link has its pieces, each mesh read from the
// files compiled in with the model.
TEST(RobotVisual, TheRvm1IsDrawnFromItsAssets) {
  const RobotModel& m = test::rvm1();
  ASSERT_EQ(m.links.size(), 9u);
  std::vector<int> pieces(m.links.size(), 0);
  for (const VisualPiece& v : m.visuals) {
    ++pieces[static_cast<size_t>(v.link)];
    ASSERT_TRUE(v.mesh) << v.line;
    EXPECT_GE(v.mesh->triangles.size(), 10u) << v.shape.describe();
    EXPECT_LE(v.mesh->triangles.size(), 400u) << v.shape.describe();
  }
  for (size_t k = 0; k < m.links.size(); ++k) EXPECT_GE(pieces[k], 1) << m.links[k].name;
  EXPECT_EQ(m.visuals.front().shape.describe(), "assets/rvm1/base.byu");
  // The same model read from the tree, its files from disk, has the same pieces.
  const RobotModel disk = loadRobotModel(std::string(OLP_SOURCE_DIR) + "/robots/rvm1/rvm1.robot");
  ASSERT_EQ(disk.visuals.size(), m.visuals.size());
  for (size_t i = 0; i < m.visuals.size(); ++i) {
    EXPECT_EQ(disk.visuals[i].mesh->vertices, m.visuals[i].mesh->vertices);
    EXPECT_TRUE(disk.visuals[i].X_FV.isApprox(m.visuals[i].X_FV));
  }
}

// What is drawn never pokes out of what is checked: every vertex of every link's pieces lies
// inside the link's shape or within 1 mm of it.
TEST(RobotVisual, EveryPieceOfTheRvm1LiesInsideItsLink) {
  const RobotModel& m = test::rvm1();
  EXPECT_EQ(visualContainmentProblems(m, 1.0), "");
  const std::vector<VisualExcess> e = visualExcess(m);
  EXPECT_EQ(e.size(), m.links.size());
  for (const VisualExcess& x : e)
    EXPECT_LE(x.distance, 1.0) << m.links[static_cast<size_t>(x.link)].name;
}

TEST(RobotVisual, APieceOutsideItsLinkIsNamedWithItsFarthestVertex) {
  // The tetrahedron's apex 10 mm up, at z = 195 on the arm: 5 mm above the 200 mm box; on the
  // base, turned over at z = 0, it hangs 10 mm below it.
  const RobotModel m = parse(
      "materials materials.txt\n"
      "arm 0 0 195 0 0 0 tetra.byu dark\n"
      "base 0 0 0 0 0 0 tetra.byu ivory\n"
      "base 0 0 0 0 0 180 tetra.byu ivory\n");
  EXPECT_EQ(visualContainmentProblems(m, 1.0),
            "test1.base: vertex (0.00, 0.00, -10.00) of m/tetra.byu (m/test.robot:15) lies "
            "10.00 mm outside its cylinder 90 100 (more than 1 mm)\n"
            "test1.arm: vertex (0.00, 0.00, 205.00) of m/tetra.byu (m/test.robot:13) lies "
            "5.00 mm outside its box 40 40 200 (more than 1 mm)\n");
  EXPECT_EQ(visualContainmentProblems(m, 6.0),
            "test1.base: vertex (0.00, 0.00, -10.00) of m/tetra.byu (m/test.robot:15) lies "
            "10.00 mm outside its cylinder 90 100 (more than 6 mm)\n");
  EXPECT_EQ(visualContainmentProblems(m, 10.0), "");
}

TEST(RobotVisual, OutsideDistanceOfThePrimitives) {
  const Shape box = Shape::makeBox(20, 40, 60), cyl = Shape::makeCylinder(10, 50),
              ball = Shape::makeSphere(5);
  EXPECT_DOUBLE_EQ(outsideDistance(box, Vec3(0, 0, 30)), -10);
  EXPECT_DOUBLE_EQ(outsideDistance(box, Vec3(13, 0, 30)), 3);
  EXPECT_DOUBLE_EQ(outsideDistance(box, Vec3(13, 24, 64)), std::sqrt(9.0 + 16 + 16));
  EXPECT_DOUBLE_EQ(outsideDistance(cyl, Vec3(6, 8, 25)), 0);
  EXPECT_DOUBLE_EQ(outsideDistance(cyl, Vec3(0, 0, -2)), 2);
  EXPECT_DOUBLE_EQ(outsideDistance(cyl, Vec3(0, 0, 20)), -10);  // the side is nearer than the ends
  EXPECT_DOUBLE_EQ(outsideDistance(ball, Vec3(0, 0, 12)), 2);
  EXPECT_THROW(outsideDistance(Shape::makeMesh("a.byu"), Vec3::Zero()), std::invalid_argument);
}

// A cell's ROBOT GEOMETRY replaces the links' shapes and what is drawn: the model's pieces go.
TEST(RobotVisual, RobotGeometryReplacesWhatIsDrawnToo) {
  test::TempDir dir;
  MeshParts parts;
  for (size_t k = 0; k < test::rvm1().links.size(); ++k) {
    parts.parts.push_back(primitiveMesh(Shape::makeBox(10, 10, 10)));
    parts.names.emplace_back();
  }
  dir.write("links.byu", writeByu(parts));
  std::string text = test::kFixtureCell;
  const size_t at = text.find("ROBOT POSITIONS\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "ROBOT GEOMETRY\n1 links.byu\n");
  const Cell cell = parseCell(text, (dir.path() / "cell.olp").string(), dir.path().string(),
                              [](const std::string&, const std::string&) { return test::rvm1(); });
  EXPECT_EQ(cell.robots[0].model.links[0].shape.kind, Shape::Kind::Mesh);
  EXPECT_TRUE(cell.robots[0].model.visuals.empty());
}

// Vetting, physics and clearance use the links' shapes only: the fixture scene vets to the
// same report, byte for byte, with the RV-M1's visual pieces and without them.
TEST(RobotVisual, VettingIsTheSameWithAndWithoutVisual) {
  RobotModel bare = test::rvm1();
  bare.visuals.clear();
  bare.materials.clear();
  auto vetWith = [](const RobotModel& model) {
    const Cell cell = parseCell(test::kFixtureCell, "fixture.olp", "",
                                [&](const std::string&, const std::string&) { return model; });
    Program prog = parseProgram(test::kFixtureProgram, "fixture.pts");
    checkProgramForCell(prog, cell);
    vet::VetSettings vs;
    vs.checks = cell.checks;
    Report r = vet::vetProgram(cell, prog, vs, "fixture.olp", "fixture.pts");
    r.elapsed_ms = 0;
    return reportJson(r);
  };
  ASSERT_FALSE(test::rvm1().visuals.empty());
  EXPECT_EQ(vetWith(test::rvm1()), vetWith(bare));
}

}  // namespace
}  // namespace olp
