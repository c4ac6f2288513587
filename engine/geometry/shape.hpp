#pragma once
// Shapes as the file formats name them. Primitives have their frame at the centre of their
// bottom face, z up (docs/formats.md); a mesh is a reference to a file and optionally one part.

#include <string>

#include "engine/core/pose.hpp"

namespace olp {

struct Shape {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Vec3 box = Vec3::Zero();  ///< box: LX LY LZ (mm)
  double radius = 0;        ///< cylinder, sphere (mm)
  double height = 0;        ///< cylinder (mm)
  std::string mesh_path;    ///< mesh: the file, resolved against the naming file's folder
  std::string mesh_part;    ///< mesh: one part (BYU part number or mesh name); empty = all

  static Shape makeBox(double lx, double ly, double lz);
  static Shape makeCylinder(double r, double h);
  static Shape makeSphere(double r);
  static Shape makeMesh(std::string path, std::string part = {});

  /// "box 30 60 30", "cylinder 20 50", "sphere 10", "mesh geom/blocks.byu 2".
  std::string describe() const;

  /// A primitive's centred frame F in its own frame G (the centre of its bottom face, z up;
  /// docs/frames.md): F lies at the primitive's centre with G's axes, where FCL, Bullet and the
  /// 3D view (web/src/frames.js, tested against this) centre a box, a cylinder (axis z) and a
  /// sphere. Throws std::logic_error for a mesh, whose vertices are in G already.
  Pose X_GF() const;
};

}  // namespace olp
