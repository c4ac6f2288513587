// Meshes in every role the vet gives a body: a fixed table, a free block that is grasped,
// carried, set down and settled by physics, and the robot's own links (ROBOT GEOMETRY). The
// same scene drawn with primitives is the reference: the mesh scene vets without error to the
// same findings, grasps and placements, its clearances within the facets' error of the round
// links. (It used to stop with "shapeBounds: a mesh shape needs its mesh".)

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/vet/vet.hpp"
#include "geometry/temp_dir.hpp"
#include "support/fixture_scene.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

Cell load(const std::string& text, const std::filesystem::path& dir) {
  return parseCell(text, (dir / "cell.olp").string(), dir.string(),
                   [](const std::string&, const std::string&) { return test::rvm1(); });
}

// The fixture scene's text with the table and the block from a BYU file and the robot's links
// from another, each part the primitive it replaces, triangulated.
std::string meshCellText(const std::filesystem::path& dir, const Cell& prim) {
  MeshParts parts;
  for (size_t i = 0; i < 2; ++i) {
    parts.parts.push_back(primitiveMesh(prim.objects[i].shape, 48));
    parts.names.emplace_back();
  }
  writeFileAtomically(dir / "parts.byu", writeByu(parts));
  MeshParts links;
  for (const LinkGeometry& g : prim.robots[0].model.links) {
    TriangleMesh m = primitiveMesh(g.shape, 48);
    for (Vec3& v : m.vertices) v = g.X_FG * v;  // the parts are in the link frames
    links.parts.push_back(m);
    links.names.emplace_back();
  }
  writeFileAtomically(dir / "rvm1.byu", writeByu(links));
  std::string text = test::kFixtureCell;
  auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("1 box 600 500 20\n2 box 30 30 30\n", "1 parts.byu 1\n2 parts.byu 2\n");
  replace("ROBOT POSITIONS\n", "ROBOT GEOMETRY\n1 rvm1.byu\nROBOT POSITIONS\n");
  return text;
}

TEST(VetMeshes, MeshesInEveryRoleVetLikeTheirPrimitives) {
  test::TempDir dir;
  const Cell prim = load(test::kFixtureCell, dir.path());
  const Cell mesh = load(meshCellText(dir.path(), prim), dir.path());
  ASSERT_EQ(mesh.objects[1].shape.kind, Shape::Kind::Mesh);
  ASSERT_EQ(mesh.robots[0].model.links[0].shape.kind, Shape::Kind::Mesh);
  ASSERT_FALSE(mesh.objects[1].physics.fixed);
  Program prog = parseProgram(test::kFixtureProgram, "fixture.pts");
  checkProgramForCell(prog, prim);

  vet::VetSettings vs;
  vs.checks = prim.checks;
  const Report a = vet::vetProgram(prim, prog, vs, "prim.olp", "fixture.pts");
  Report b;
  ASSERT_NO_THROW(b = vet::vetProgram(mesh, prog, vs, "mesh.olp", "fixture.pts"));

  auto kinds = [](const Report& r) {
    std::vector<std::string> out;
    for (const Finding& f : r.findings) {
      std::string k(name(f.kind));
      for (const auto& x : f.bodies) k += " " + x;
      out.push_back(k);
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(kinds(b), kinds(a)) << reportText(b);
  ASSERT_EQ(b.grasps.size(), a.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(b.grasps[i].ok, a.grasps[i].ok);
    for (int k : {0, 1})
      EXPECT_NEAR(b.grasps[i].finger_gaps[k], a.grasps[i].finger_gaps[k], 2e-3);
  }
  ASSERT_EQ(b.placements.size(), a.placements.size());
  ASSERT_FALSE(b.placements.empty());
  ASSERT_EQ(b.segments.size(), a.segments.size());
  int compared = 0;
  for (size_t s = 0; s < a.segments.size(); ++s) {
    // Where parts cross, a mesh gives only an estimate of the depth (distance.hpp).
    if (!a.segments[s].min_clearance || !b.segments[s].min_clearance ||
        *a.segments[s].min_clearance <= 0)
      continue;
    // 48 facets around: a round link's mesh lies within r (1 - cos(pi / 48)) < 0.2 mm of it.
    EXPECT_NEAR(*b.segments[s].min_clearance, *a.segments[s].min_clearance, 0.2)
        << "segment " << a.segments[s].index;
    ++compared;
  }
  EXPECT_GT(compared, 3);
}

}  // namespace
}  // namespace olp
