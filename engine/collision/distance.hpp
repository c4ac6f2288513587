#pragma once
// Exact distances between pieces of geometry: convex primitives (box, cylinder, sphere),
// triangle meshes and the floor half-space. FCL computes them; no FCL type shows here.
// Lengths in mm; a primitive's frame is at the centre of its bottom face, z up (shape.hpp).

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>

#include "engine/core/pose.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/geometry/shape.hpp"

namespace olp::collision {

/// A piece of geometry prepared for distance queries. Immutable and cheap to copy (the
/// prepared data is shared).
class Geometry {
 public:
  enum class Kind { Box, Cylinder, Sphere, Mesh, HalfSpace };

  /// A primitive, or for a mesh shape the surface of its file's part (shapeMesh; throws
  /// InputError naming the file when it cannot be read); a part that is a box or a cylinder
  /// (fitPrimitive) is that primitive placed where the part lies. Throws InputError for a primitive
  /// with a non-positive size and for an empty mesh.
  static Geometry fromShape(const Shape& shape);
  /// A triangle mesh in its own frame, as a bounding-volume hierarchy (concave allowed).
  static Geometry fromMesh(const TriangleMesh& mesh);
  /// The half-space z <= 0 of its frame (the floor).
  static Geometry halfSpace();

  /// Box, cylinder, sphere: exact signed distances and penetration depths. (A mesh that is the
  /// closed surface of a convex solid gets exact depths too, from its hull, against another
  /// convex body; it is still not `convex()`.)
  bool convex() const;
  /// The axis-aligned box in {S} that holds the geometry placed at X_SG (exact for
  /// primitives, the placed local box for meshes, a very large slab for the half-space).
  Eigen::AlignedBox3d bounds(const Pose& X_SG) const;
  /// The axis-aligned box that holds the geometry in its own frame (meshes included: computed
  /// once, when the geometry is made; the half-space's very large slab).
  const Eigen::AlignedBox3d& localBounds() const;
  /// The surface in its own frame, for pictures: a mesh's own triangles, a primitive
  /// triangulated with `segments` facets around (primitiveMesh); empty for the half-space.
  TriangleMesh surface(int segments = 16) const;
  /// "box 30 60 30", "mesh (120 triangles)", "half-space".
  std::string describe() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit Geometry(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

struct DistanceResult {
  /// mm. Positive: the gap between the two. Negative: they interpenetrate, by -distance
  /// (the penetration depth, exact for two convex pieces and for anything against the
  /// floor; for a mesh pair the deepest local contact, see penetration_exact). Zero: touching.
  double distance = 0;
  /// The nearest points on A and on B in {S}; when interpenetrating, the deepest points
  /// (for a mesh pair, both are the contact point).
  Vec3 p_A = Vec3::Zero(), p_B = Vec3::Zero();
  /// False for a pair with a mesh: there `distance` <= 0 means the surfaces cross, and its
  /// depth is only FCL's contact estimate (it may be 0). True again where both are convex
  /// solids (a primitive or a closed convex mesh): their depth is measured on the hulls. A primitive wholly inside a closed
  /// mesh, crossing no triangle, reads as a positive distance to the surface.
  bool penetration_exact = true;
};

/// mm: the farthest a pose given to distance() may lie from the origin (a workcell's
/// coordinates lie within 1e6; physics can carry a falling part beyond them, not this far).
constexpr double kMaxPoseMagnitude = 1e9;

/// The distance between geometry A placed at X_SA and B placed at X_SB, both in {S}.
/// With `signed_distance` false a penetrating pair reports distance 0 and skips the
/// depth computation. Throws std::logic_error for a pair it cannot measure (two half-spaces, a
/// pose that is not finite or lies beyond kMaxPoseMagnitude), never a silently huge distance
/// nor an abort in the collision library.
DistanceResult distance(const Geometry& a, const Pose& X_SA, const Geometry& b, const Pose& X_SB,
                        bool signed_distance = true);

/// mm: boxes closer than this are measured by the general route (touching and penetrating
/// pairs need a depth and a contact normal the closed form does not give).
constexpr double kBoxBoxContact = 1e-6;

/// Two boxes of sizes size_a and size_b (frames at the centre of the bottom face, as
/// shape.hpp places them) at X_SA and X_SB: their exact distance and nearest points in {S} in
/// closed form when they lie more than kBoxBoxContact apart, else nullopt. distance() uses it
/// for every box pair; it is faster than FCL's GJK and exact to rounding.
std::optional<DistanceResult> boxBoxDistance(const Vec3& size_a, const Pose& X_SA,
                                             const Vec3& size_b, const Pose& X_SB);

}  // namespace olp::collision
