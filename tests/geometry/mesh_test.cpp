// BYU reading and writing, meshes through assimp, primitives against their closed-form volumes.

#include "engine/geometry/mesh.hpp"
#include "engine/geometry/primitive_fit.hpp"

#include <gtest/gtest.h>

#include <ostream>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "geometry/temp_dir.hpp"

namespace olp {
namespace {

namespace fs = std::filesystem;

using test::TempDir;

std::string message(const std::function<void()>& f) {
  return test::inputErrorOf(f);
}

// Every edge of a closed, consistently oriented surface is used once in each direction.
::testing::AssertionResult closedAndOriented(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    if (n != 1) return ::testing::AssertionFailure() << "edge used " << n << " times";
    auto back = edges.find({e.second, e.first});
    if (back == edges.end() || back->second != 1)
      return ::testing::AssertionFailure()
             << "edge " << e.first << "-" << e.second << " has no opposite";
  }
  return ::testing::AssertionSuccess();
}

// A tetrahedron with outward faces: volume 1/6.
constexpr const char* kTetra =
    "1 4 4 12\n"
    "1 4\n"
    "0 0 0  1 0 0  0 1 0  0 0 1\n"
    "1 3 -2\n"
    "1 2 -4\n"
    "2 3 -4\n"
    "3 1 -4\n";

TEST(Byu, ReadsATetrahedron) {
  const MeshParts m = parseByu(kTetra, "tetra.byu");
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].vertices.size(), 4u);
  EXPECT_EQ(m.parts[0].triangles.size(), 4u);
  EXPECT_EQ(m.parts[0].triangles[0], Eigen::Vector3i(0, 2, 1));
  EXPECT_NEAR(meshVolume(m.parts[0]), 1.0 / 6.0, 1e-12);
  EXPECT_TRUE(closedAndOriented(m.parts[0]));
}

TEST(Byu, SeveralPartsAndAQuadFannedIntoTwoTriangles) {
  // Part 1: a unit square as one quad; part 2: a triangle; vertices shared in one list,
  // several numbers a line and split across lines as the format allows.
  const std::string text =
      "2 6 2 7\n"
      "1 1\n"
      "2 2\n"
      "0 0 0 1 0 0 1 1 0 0 1\n"
      "0\n"
      "5 5 5  6 5 5  5 6 5\n"
      "1 2 3 -4\n"
      "5 6\n"
      "-7\n";
  // Header says 6 vertices, the list holds 7: the 7th closes part 2.
  EXPECT_EQ(message([&] { parseByu(text, "parts.byu"); }),
            "parts.byu:9: polygon 2: vertex index 7 out of range 1..6");
  const std::string good =
      "2 7 2 7\n"
      "1 1\n"
      "2 2\n"
      "0 0 0 1 0 0 1 1 0 0 1\n"
      "0\n"
      "5 5 5  6 5 5  5 6 5\n"
      "1 2 3 -4\n"
      "5 6\n"
      "-7\n";
  const MeshParts m = parseByu(good, "parts.byu");
  ASSERT_EQ(m.parts.size(), 2u);
  const TriangleMesh& quad = m.parts[0];
  ASSERT_EQ(quad.vertices.size(), 4u);
  ASSERT_EQ(quad.triangles.size(), 2u);
  EXPECT_EQ(quad.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(quad.triangles[1], Eigen::Vector3i(0, 2, 3));
  const TriangleMesh& tri = m.parts[1];
  ASSERT_EQ(tri.vertices.size(), 3u);  // only the vertices the part uses
  EXPECT_EQ(tri.vertices[0], Vec3(5, 5, 5));
  EXPECT_EQ(tri.triangles[0], Eigen::Vector3i(0, 1, 2));

  EXPECT_EQ(selectPart(m, "2", "parts.byu").vertices.size(), 3u);
  const TriangleMesh all = selectPart(m, "", "parts.byu");
  EXPECT_EQ(all.vertices.size(), 7u);
  EXPECT_EQ(all.triangles.size(), 3u);
  EXPECT_EQ(all.triangles[2], Eigen::Vector3i(4, 5, 6));
  EXPECT_EQ(message([&] { selectPart(m, "3", "parts.byu"); }),
            "parts.byu: no part 3 (the file has 2 parts)");
  EXPECT_EQ(message([&] { selectPart(m, "lid", "parts.byu"); }),
            "parts.byu: no part 'lid' (parts 1..2)");
}

TEST(Byu, CubeOfQuadsHasItsVolume) {
  const std::string cube =
      "1 8 6 24\n"
      "1 6\n"
      "0 0 0  2 0 0  2 3 0  0 3 0  0 0 4  2 0 4  2 3 4  0 3 4\n"
      "1 4 3 -2\n"
      "5 6 7 -8\n"
      "1 2 6 -5\n"
      "2 3 7 -6\n"
      "3 4 8 -7\n"
      "4 1 5 -8\n";
  const MeshParts m = parseByu(cube, "cube.byu");
  ASSERT_EQ(m.parts[0].triangles.size(), 12u);
  EXPECT_TRUE(closedAndOriented(m.parts[0]));
  EXPECT_NEAR(meshVolume(m.parts[0]), 24.0, 1e-12);
  const Eigen::AlignedBox3d b = meshBounds(m.parts[0]);
  EXPECT_EQ(b.min(), Vec3(0, 0, 0));
  EXPECT_EQ(b.max(), Vec3(2, 3, 4));
}

TEST(Byu, WriteReadsBackToTheSameParts) {
  MeshParts m;
  m.parts.push_back(primitiveMesh(Shape::makeBox(10, 20, 30)));
  m.parts.push_back(primitiveMesh(Shape::makeCylinder(0.1, 1.0 / 3.0), 7));
  m.names = {"", ""};
  const std::string text = writeByu(m);
  const MeshParts back = parseByu(text, "round.byu");
  ASSERT_EQ(back.parts.size(), 2u);
  for (size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(back.parts[p].vertices, m.parts[p].vertices) << "part " << p + 1;
    EXPECT_EQ(back.parts[p].triangles, m.parts[p].triangles) << "part " << p + 1;
  }
  EXPECT_EQ(writeByu(back), text);
  EXPECT_THROW(writeByu(MeshParts{}), std::invalid_argument);
}

TEST(Byu, ReadsAFile) {
  TempDir dir;
  const std::string path = dir.write("tetra.BYU", kTetra);
  const MeshParts m = loadMeshFile(path);  // by its ending, in any case
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].triangles.size(), 4u);
  const std::string missing = (dir.path() / "none.byu").string();
  EXPECT_EQ(message([&] { loadMeshFile(missing); }), missing + ": cannot read the file");
}

struct BrokenFile {
  const char* what;
  std::string text;
  std::string error;
};
// Test names carry the case's name; this keeps ctest's listing to it too.
[[maybe_unused]] void PrintTo(const BrokenFile& c, std::ostream* os) { *os << c.what; }

class BrokenByu : public ::testing::TestWithParam<BrokenFile> {};

TEST_P(BrokenByu, IsAnInputErrorWithFileAndLine) {
  EXPECT_EQ(message([&] { parseByu(GetParam().text, "bad.byu"); }), GetParam().error);
}

// The tetrahedron's lines after the header and part line.
const std::string kVerts = "0 0 0  1 0 0  0 1 0  0 0 1\n";
const std::string kPolys = "1 3 -2\n1 2 -4\n2 3 -4\n3 1 -4\n";

INSTANTIATE_TEST_SUITE_P(
    Table, BrokenByu,
    ::testing::Values(
        BrokenFile{"empty", "\n\n",
                   "bad.byu:1: expected the header (nparts nvertices npolygons "
                   "nedges), the file is empty"},
        BrokenFile{"header_count", "1 4 4\n1 4\n" + kVerts + kPolys,
                   "bad.byu:1: header: expected 4 numbers (nparts nvertices npolygons nedges), "
                   "got 3"},
        BrokenFile{"header_not_integer", "1 4 4 x\n1 4\n" + kVerts + kPolys,
                   "bad.byu:1: header: nedges: expected an integer, got 'x'"},
        BrokenFile{"no_parts", "0 4 4 12\n" + kVerts + kPolys,
                   "bad.byu:1: header: nparts must be at least 1, got 0"},
        BrokenFile{"part_line_fields", "1 4 4 12\n1\n" + kVerts + kPolys,
                   "bad.byu:2: part 1: expected 2 numbers (first_polygon last_polygon), got 1"},
        BrokenFile{"part_out_of_order", "2 4 4 12\n1 2\n3 2\n" + kVerts + kPolys,
                   "bad.byu:3: part 2: polygon range 3..2 is out of order"},
        BrokenFile{"part_gap", "2 4 4 12\n1 2\n4 4\n" + kVerts + kPolys,
                   "bad.byu:3: part 2: expected its polygons to start at 3 (after part 1), got 4"},
        BrokenFile{"part_beyond_npolygons", "1 4 4 12\n1 5\n" + kVerts + kPolys,
                   "bad.byu:2: part 1: polygon 5 is beyond the header's 4 polygons"},
        BrokenFile{"parts_short_of_npolygons", "1 4 4 12\n1 3\n" + kVerts + kPolys,
                   "bad.byu:2: the parts cover polygons 1..3, the header says 4 polygons"},
        BrokenFile{"too_few_vertices", "1 4 4 12\n1 4\n0 0 0  1 0 0  0 1\n",
                   "bad.byu:3: expected 4 vertices (3 numbers each), the file ends after 8 numbers"},
        BrokenFile{"vertex_not_number", "1 4 4 12\n1 4\n0 0 zero  1 0 0  0 1 0  0 0 1\n" + kPolys,
                   "bad.byu:3: vertex 1: expected a number, got 'zero'"},
        BrokenFile{"index_out_of_range",
                   "1 4 4 12\n1 4\n" + kVerts + "1 3 -5\n1 2 -4\n2 3 -4\n3 1 -4\n",
                   "bad.byu:4: polygon 1: vertex index 5 out of range 1..4"},
        BrokenFile{"index_zero", "1 4 4 12\n1 4\n" + kVerts + "0 3 -2\n1 2 -4\n2 3 -4\n3 1 -4\n",
                   "bad.byu:4: polygon 1: vertex index 0 (indices are 1-based)"},
        BrokenFile{"index_not_integer", "1 4 4 12\n1 4\n" + kVerts + "1.5 3 -2\n",
                   "bad.byu:4: polygon 1: expected a vertex index, got '1.5'"},
        BrokenFile{"polygon_of_two", "1 4 4 12\n1 4\n" + kVerts + "1 -3\n",
                   "bad.byu:4: polygon 1: expected at least 3 vertices, got 2"},
        BrokenFile{"never_closed", "1 4 4 12\n1 4\n" + kVerts + "1 3 -2\n1 2 -4\n2 3 -4\n3 1 4\n",
                   "bad.byu:7: polygon 4 is never closed by a negative index"},
        BrokenFile{"fewer_polygons", "1 4 5 15\n1 5\n" + kVerts + kPolys,
                   "bad.byu:7: expected 5 polygons (header), got 4"},
        BrokenFile{"more_polygons", "1 4 3 9\n1 3\n" + kVerts + kPolys,
                   "bad.byu:7: polygon 4 is beyond the header's 3 polygons"},
        // Counts and indices at the edges of 64 bits (an ASan heap-buffer-overflow and a
        // wrapped reserve before), coordinates beyond the workcell.
        BrokenFile{"index_most_negative",
                   "1 4 4 12\n1 4\n" + kVerts + "1 3 -9223372036854775808\n",
                   "bad.byu:4: polygon 1: vertex index 9223372036854775808 out of range 1..4"},
        BrokenFile{"index_most_positive", "1 4 4 12\n1 4\n" + kVerts + "9223372036854775807\n",
                   "bad.byu:4: polygon 1: vertex index 9223372036854775807 out of range 1..4"},
        BrokenFile{"vertex_count_near_2_63", "1 9223372036854775807 4 12\n1 4\n" + kVerts + kPolys,
                   "bad.byu:7: expected 9223372036854775807 vertices (3 numbers each), the file "
                   "ends after 24 numbers"},
        BrokenFile{"vertex_count_times_3_wraps", "1 6148914691236517206 4 12\n1 4\n" + kVerts,
                   "bad.byu:3: expected 6148914691236517206 vertices (3 numbers each), the file "
                   "ends after 12 numbers"},
        BrokenFile{"polygon_count_near_2_63",
                   "1 4 9223372036854775807 12\n1 9223372036854775807\n" + kVerts + kPolys,
                   "bad.byu:7: expected 9223372036854775807 polygons (header), got 4"},
        BrokenFile{"part_count_near_2_63", "9223372036854775807 4 9223372036854775807 12\n1 4\n",
                   "bad.byu:2: expected 9223372036854775807 part lines (first_polygon "
                   "last_polygon) after the header, the file ends after 1"},
        BrokenFile{"far_vertex", "1 4 4 12\n1 4\n0 0 0  1 0 0  0 1e200 0  0 0 1\n" + kPolys,
                   "bad.byu:3: vertex 3: expected a coordinate within -2000..2000 mm, got 1e200"},
        BrokenFile{"vertex_past_the_sweep", "1 4 4 12\n1 4\n0 0 0  1 0 0  0 1 0  0 0 -2001\n" + kPolys,
                   "bad.byu:3: vertex 4: expected a coordinate within -2000..2000 mm, got -2001"},
        // Found by the fuzzer: a part of repeated vertices read, and its own text did not.
        BrokenFile{"part_without_area",
                   "2 6 2 6\n1 1\n2 2\n0 0 0 1 0 0 0 1 0\n5 5 5 6 5 5 5 6 5\n2 2 -2\n5 5 -5\n",
                   "bad.byu:2: part 1: its polygons have no area (each is degenerate)"},
        BrokenFile{"collinear_part", "1 3 1 3\n1 1\n0 0 0 1 0 0 2 0 0\n1 2 -3\n",
                   "bad.byu:2: part 1: its polygons have no area (each is degenerate)"},
        BrokenFile{"edges_disagree", "1 4 4 10\n1 4\n" + kVerts + kPolys,
                   "bad.byu:7: the connectivity list has 12 entries, the header says 10 edges"}),
    [](const ::testing::TestParamInfo<BrokenFile>& info) { return std::string(info.param.what); });

TEST(Assimp, ReadsAnAsciiStlWeldingItsCorners) {
  TempDir dir;
  // The tetrahedron of kTetra scaled by 10: each facet repeats its corners.
  const std::string stl =
      "solid tetra\n"
      "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0 10 0\nvertex 10 0 "
      "0\nendloop\nendfacet\n"
      "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 10 0 0\nvertex 0 0 "
      "10\nendloop\nendfacet\n"
      "facet normal 1 1 1\nouter loop\nvertex 10 0 0\nvertex 0 10 0\nvertex 0 0 "
      "10\nendloop\nendfacet\n"
      "facet normal -1 0 0\nouter loop\nvertex 0 10 0\nvertex 0 0 0\nvertex 0 0 "
      "10\nendloop\nendfacet\n"
      "endsolid tetra\n";
  const MeshParts m = loadMeshFile(dir.write("tetra.stl", stl));
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].vertices.size(), 4u);
  EXPECT_EQ(m.parts[0].triangles.size(), 4u);
  EXPECT_TRUE(closedAndOriented(m.parts[0]));
  EXPECT_NEAR(meshVolume(m.parts[0]), 1000.0 / 6.0, 1e-9);
  const Shape s = Shape::makeMesh((dir.path() / "tetra.stl").string());
  const TriangleMesh mesh = shapeMesh(s);
  EXPECT_NEAR(shapeVolume(s, &mesh), 1000.0 / 6.0, 1e-9);
  EXPECT_EQ(shapeBounds(s, &mesh).max(), Vec3(10, 10, 10));
}

TEST(Assimp, ObjWithNamedPartsTriangulated) {
  TempDir dir;
  const std::string obj =
      "o plate\n"
      "v 0 0 0\nv 4 0 0\nv 4 2 0\nv 0 2 0\n"
      "f 1 2 3 4\n"
      "o peg\n"
      "v 1 1 1\nv 2 1 1\nv 1 2 1\n"
      "f 5 6 7\n";
  const std::string path = dir.write("two.obj", obj);
  const MeshParts m = loadMeshFile(path);
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_EQ(m.names[0], "plate");
  EXPECT_EQ(m.names[1], "peg");
  EXPECT_EQ(m.parts[0].triangles.size(), 2u);  // the quad, triangulated
  EXPECT_EQ(selectPart(m, "peg", path).vertices.size(), 3u);
  EXPECT_EQ(selectPart(m, "1", path).triangles.size(), 2u);
  EXPECT_EQ(message([&] { selectPart(m, "lid", path); }),
            path + ": no part 'lid' (parts 1..2; named plate, peg)");
}

TEST(Assimp, UnreadableFilesAreInputErrorsNamingThem) {
  TempDir dir;
  const std::string missing = (dir.path() / "missing.stl").string();
  EXPECT_EQ(message([&] { loadMeshFile(missing); }), missing + ": cannot read the file");
  const std::string junk = dir.write("junk.ply", "this is not a mesh\n");
  const std::string msg = message([&] { loadMeshFile(junk); });
  EXPECT_EQ(msg.rfind(junk + ": ", 0), 0u) << msg;
}

TEST(Primitives, BoxMeshHasTheBoxVolumeAndBounds) {
  const Shape box = Shape::makeBox(30, 60, 20);
  const TriangleMesh m = primitiveMesh(box);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(closedAndOriented(m));
  EXPECT_NEAR(meshVolume(m), 30.0 * 60 * 20, 1e-9);
  EXPECT_DOUBLE_EQ(shapeVolume(box), 36000.0);
  const Eigen::AlignedBox3d b = shapeBounds(box);
  EXPECT_EQ(b.min(), Vec3(-15, -30, 0));  // frame at the centre of the bottom face
  EXPECT_EQ(b.max(), Vec3(15, 30, 20));
  EXPECT_TRUE(meshBounds(m).isApprox(b));
}

TEST(Primitives, CylinderMeshWithinItsPolygonError) {
  const double r = 15, h = 40;
  const Shape cyl = Shape::makeCylinder(r, h);
  EXPECT_DOUBLE_EQ(shapeVolume(cyl), kPi * r * r * h);
  for (int n : {3, 8, 24, 96}) {
    const TriangleMesh m = primitiveMesh(cyl, n);
    EXPECT_TRUE(closedAndOriented(m)) << n;
    EXPECT_EQ(m.triangles.size(), static_cast<size_t>(4 * n));
    // The inscribed n-gon prism exactly, and short of the cylinder by the polygon's error.
    const double prism = n / 2.0 * r * r * std::sin(2 * kPi / n) * h;
    EXPECT_NEAR(meshVolume(m), prism, 1e-9 * prism) << n;
    const double polygon_error = 1 - n * std::sin(2 * kPi / n) / (2 * kPi);
    EXPECT_LE(shapeVolume(cyl) - meshVolume(m), polygon_error * shapeVolume(cyl) + 1e-9);
    EXPECT_GE(shapeVolume(cyl) - meshVolume(m), 0.0);
    const Eigen::AlignedBox3d b = shapeBounds(cyl);
    for (const Vec3& v : m.vertices) EXPECT_TRUE(b.contains(v));
  }
  EXPECT_EQ(shapeBounds(cyl).min(), Vec3(-r, -r, 0));
  EXPECT_EQ(shapeBounds(cyl).max(), Vec3(r, r, h));
}

TEST(Primitives, SphereMeshConvergesToTheSphere) {
  const double r = 12.5;
  const Shape ball = Shape::makeSphere(r);
  EXPECT_DOUBLE_EQ(shapeVolume(ball), 4.0 / 3.0 * kPi * r * r * r);
  double previous_error = 1;
  for (int n : {6, 24, 96}) {
    const TriangleMesh m = primitiveMesh(ball, n);
    EXPECT_TRUE(closedAndOriented(m)) << n;
    const double error = 1 - meshVolume(m) / shapeVolume(ball);
    EXPECT_GT(error, 0.0) << n;  // inscribed
    EXPECT_LT(error, previous_error) << n;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 2e-3);
  const TriangleMesh m = primitiveMesh(ball);
  EXPECT_EQ(shapeBounds(ball).min(), Vec3(-r, -r, 0));
  EXPECT_EQ(shapeBounds(ball).max(), Vec3(r, r, 2 * r));
  EXPECT_NEAR(meshBounds(m).min().z(), 0, 1e-12);
  EXPECT_NEAR(meshBounds(m).max().z(), 2 * r, 1e-12);
}

TEST(Primitives, MeshShapesNeedTheirMesh) {
  const Shape s = Shape::makeMesh("part.stl");
  EXPECT_THROW(primitiveMesh(s), std::invalid_argument);
  EXPECT_THROW(shapeVolume(s), std::invalid_argument);
  EXPECT_THROW(shapeBounds(s), std::invalid_argument);
  EXPECT_THROW(primitiveMesh(Shape::makeBox(1, 1, 1), 2), std::invalid_argument);
  const TriangleMesh empty;
  EXPECT_TRUE(shapeBounds(s, &empty).isEmpty());
  EXPECT_EQ(shapeVolume(s, &empty), 0.0);
}

}  // namespace
}  // namespace olp

namespace olp {
namespace {

TriangleMesh placed(TriangleMesh m, const Pose& X) {
  for (Vec3& v : m.vertices) v = X * v;
  return m;
}

// The fitted primitive's surface placed by X_MP: every one of its vertices is one of the
// mesh's (a box's corners) or within `tol` of the mesh's hull.
void expectCorners(const TriangleMesh& mesh, const FittedPrimitive& f, double tol) {
  for (const Vec3& c : primitiveMesh(f.shape, 8).vertices) {
    double best = 1e9;
    for (const Vec3& v : mesh.vertices) best = std::min(best, (f.X_MP * c - v).norm());
    EXPECT_LT(best, tol);
  }
}

TEST(PrimitiveFit, ABoxMeshAnywhereIsThatBox) {
  const Shape box = Shape::makeBox(40, 79, 40);
  // As the mesh lies (its frame where the box's is): the box itself, its frame unmoved.
  const TriangleMesh straight = placed(primitiveMesh(box), poseFromXyzRzyx(350, 80, 0, {0, 0, 0}));
  const std::optional<FittedPrimitive> s = fitPrimitive(straight);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->shape.kind, Shape::Kind::Box);
  EXPECT_EQ(s->shape.box, Vec3(40, 79, 40));
  EXPECT_TRUE(s->X_MP.isApprox(Pose(poseFromXyzRzyx(350, 80, 0, {0, 0, 0})), 1e-12));
  // Turned any way: the same sizes in some order, its corners on the mesh's.
  const Pose X = poseFromXyzRzyx(-20, 35, 12, {37, -61, 123});
  const TriangleMesh turned = placed(primitiveMesh(box), X);
  const std::optional<FittedPrimitive> t = fitPrimitive(turned);
  ASSERT_TRUE(t);
  ASSERT_EQ(t->shape.kind, Shape::Kind::Box);
  std::vector<double> sizes{t->shape.box.x(), t->shape.box.y(), t->shape.box.z()};
  std::sort(sizes.begin(), sizes.end());
  EXPECT_NEAR(sizes[0], 40, 1e-9);
  EXPECT_NEAR(sizes[1], 40, 1e-9);
  EXPECT_NEAR(sizes[2], 79, 1e-9);
  expectCorners(turned, *t, 1e-9);
}

TEST(PrimitiveFit, AFineCylinderIsACylinderACoarseOneIsNot) {
  const Pose X = poseFromXyzRzyx(10, -5, 3, {23, 17, -11});
  // 256 facets around: the polygon lies within 20 (1 - cos(pi / 256)) = 0.0015 mm of the circle.
  const TriangleMesh fine = placed(primitiveMesh(Shape::makeCylinder(20, 50), 256), X);
  const std::optional<FittedPrimitive> f = fitPrimitive(fine);
  ASSERT_TRUE(f);
  ASSERT_EQ(f->shape.kind, Shape::Kind::Cylinder);
  EXPECT_NEAR(f->shape.radius, 20, 1e-9);
  EXPECT_NEAR(f->shape.height, 50, 1e-9);
  EXPECT_NEAR(f->X_MP.linear().col(2).dot(X.linear().col(2)), 1, 1e-12);
  EXPECT_LT((f->X_MP.translation() - X.translation()).norm(), 1e-9);
  // 24 facets: 0.17 mm inside the circle between vertices; a prism, not a cylinder.
  EXPECT_FALSE(fitPrimitive(placed(primitiveMesh(Shape::makeCylinder(20, 50), 24), X)));
}

TEST(PrimitiveFit, NearlyABoxOrNotConvexIsNoPrimitive) {
  // One corner pulled out by 0.03 mm along its diagonal: still convex, no box within 0.01 mm.
  TriangleMesh m = primitiveMesh(Shape::makeBox(30, 30, 30));
  for (Vec3& v : m.vertices)
    if (v.x() > 0 && v.y() > 0 && v.z() > 15) v += Vec3(1, 1, 1).normalized() * 0.03;
  EXPECT_FALSE(fitPrimitive(m));
  // Pulled out by 0.005 mm it is the box, to 0.01 mm.
  TriangleMesh near = primitiveMesh(Shape::makeBox(30, 30, 30));
  for (Vec3& v : near.vertices)
    if (v.x() > 0 && v.y() > 0 && v.z() > 15) v += Vec3(1, 1, 1).normalized() * 0.005;
  EXPECT_TRUE(fitPrimitive(near));
  // Two cubes as one mesh: closed, not convex, though their hull is a box.
  TriangleMesh two = primitiveMesh(Shape::makeBox(40, 40, 40));
  const TriangleMesh one = two;
  const int n = static_cast<int>(two.vertices.size());
  for (const Vec3& v : one.vertices) two.vertices.push_back(v + Vec3(100, 0, 0));
  for (const auto& t : one.triangles) two.triangles.push_back(t + Eigen::Vector3i(n, n, n));
  EXPECT_FALSE(closedConvex(two));
  EXPECT_FALSE(fitPrimitive(two));
  EXPECT_FALSE(fitPrimitive(primitiveMesh(Shape::makeSphere(20), 64)));
}

}  // namespace
}  // namespace olp
