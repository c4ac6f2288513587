#pragma once
// Meshes that are primitives (docs/vetting.md, Physics): a closed convex mesh whose hull is a
// box or a cylinder to within kPrimitiveFit is that primitive, in the sweep's distances and in
// the dynamics alike. This is the one place that decides; collision::Geometry and physics
// both ask it. Lengths in mm.

#include <optional>

#include "engine/core/pose.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/geometry/shape.hpp"

namespace olp {

/// mm: how far a mesh's hull may lie from a primitive (in either direction: the Hausdorff
/// distance between the two solids) for the mesh to be that primitive.
constexpr double kPrimitiveFit = 0.01;

/// A primitive a mesh is: its shape (a box or a cylinder) and where the primitive's frame
/// (the centre of its bottom face, z along its height) lies in the mesh's frame.
struct FittedPrimitive {
  Shape shape;
  Pose X_MP = Pose::Identity();
};

/// Whether `mesh` is the closed surface of a convex solid: every edge shared by exactly two
/// triangles, and every vertex on one side of (or on) every triangle's plane. Meshes too large
/// to examine cheaply (more than 4e6 vertex-plane tests) are not.
bool closedConvex(const TriangleMesh& mesh);

/// The box or cylinder that a closed convex mesh is, to within `tolerance` (every vertex
/// inside the primitive, and every point of the primitive within `tolerance` of the hull);
/// nothing for any other mesh.
std::optional<FittedPrimitive> fitPrimitive(const TriangleMesh& mesh,
                                            double tolerance = kPrimitiveFit);

}  // namespace olp
