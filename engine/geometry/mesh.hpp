#pragma once
// Triangle meshes: the BYU polygon format of docs/formats.md, the formats assimp reads, the
// triangulated primitives, and the volume and bounds of a shape. Lengths in mm; a shape's
// frame is at the centre of its bottom face, z up.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/geometry/shape.hpp"

namespace olp {

/// Vertices and triangles with 0-based indices, counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;

  bool empty() const { return triangles.empty(); }
};

/// The parts of a mesh file, each with its own vertices. `names[i]` names part i+1 (empty
/// where the file gives no name, as in BYU).
struct MeshParts {
  std::vector<TriangleMesh> parts;
  std::vector<std::string> names;
};

/// Parses Movie.BYU text; polygons of more than three vertices become triangle fans.
/// `display_name` is the file name messages use. Throws InputError with file and line.
MeshParts parseByu(std::string_view text, const std::string& display_name);
/// Reads and parses a BYU file.
MeshParts readByu(const std::string& path);
/// BYU text of the parts, one triangle per polygon; parseByu reads it back to the same parts.
std::string writeByu(const MeshParts& mesh);

/// Reads a mesh file: BYU by the `.byu` ending, anything else through assimp, one part per
/// assimp mesh (placed by the node transforms, named after the mesh or its node), with
/// vertices at the same position welded. Throws InputError naming the file.
MeshParts loadMeshFile(const std::string& path);

/// One part by its 1-based number ("2") or its name, or every part merged when `part` is
/// empty. Throws InputError naming `display_name` when there is no such part.
TriangleMesh selectPart(const MeshParts& mesh, const std::string& part,
                        const std::string& display_name);

/// The triangulated surface of a box, cylinder or sphere in its own frame; round surfaces
/// with `segments` facets around (at least 3; a sphere has segments / 2 bands).
/// Throws std::invalid_argument for a mesh shape.
TriangleMesh primitiveMesh(const Shape& shape, int segments = 24);

/// The surface of any shape: primitiveMesh for primitives, the file's part for a mesh
/// (loadMeshFile + selectPart).
TriangleMesh shapeMesh(const Shape& shape, int segments = 24);

/// The divergence-theorem signed volume of a closed mesh (mm^3; negative when its
/// triangles face inward).
double meshVolume(const TriangleMesh& mesh);

/// Volume in mm^3: exact for primitives; for a mesh shape, meshVolume of `mesh`, which must
/// then be given (std::invalid_argument otherwise).
double shapeVolume(const Shape& shape, const TriangleMesh* mesh = nullptr);

/// Axis-aligned bounds of a shape in its own frame; a mesh shape needs `mesh` (as above).
/// An empty mesh gives an empty box.
Eigen::AlignedBox3d shapeBounds(const Shape& shape, const TriangleMesh* mesh = nullptr);

/// Bounds of a mesh's vertices (empty for no vertices).
Eigen::AlignedBox3d meshBounds(const TriangleMesh& mesh);

}  // namespace olp
