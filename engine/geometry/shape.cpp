#include "engine/geometry/shape.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "engine/core/text.hpp"

namespace olp {

Shape Shape::makeBox(double lx, double ly, double lz) {
  Shape s;
  s.kind = Kind::Box;
  s.box = Vec3(lx, ly, lz);
  return s;
}
Shape Shape::makeCylinder(double r, double h) {
  Shape s;
  s.kind = Kind::Cylinder;
  s.radius = r;
  s.height = h;
  return s;
}
Shape Shape::makeSphere(double r) {
  Shape s;
  s.kind = Kind::Sphere;
  s.radius = r;
  return s;
}
Shape Shape::makeMesh(std::string path, std::string part) {
  Shape s;
  s.kind = Kind::Mesh;
  s.mesh_path = std::move(path);
  s.mesh_part = std::move(part);
  return s;
}

Pose Shape::X_GF() const {
  Pose X = Pose::Identity();
  switch (kind) {
    case Kind::Box:
      X.translation() = Vec3(0, 0, box.z() / 2);
      return X;
    case Kind::Cylinder:
      X.translation() = Vec3(0, 0, height / 2);
      return X;
    case Kind::Sphere:
      X.translation() = Vec3(0, 0, radius);
      return X;
    case Kind::Mesh:
      break;
  }
  throw std::logic_error("X_GF: " + describe() + " is a mesh, not a primitive");
}

std::string Shape::describe() const {
  switch (kind) {
    case Kind::Box:
      return fmt::format("box {} {} {}", formatNumber(box.x()), formatNumber(box.y()),
                         formatNumber(box.z()));
    case Kind::Cylinder:
      return fmt::format("cylinder {} {}", formatNumber(radius), formatNumber(height));
    case Kind::Sphere:
      return fmt::format("sphere {}", formatNumber(radius));
    case Kind::Mesh:
      return mesh_part.empty() ? mesh_path : fmt::format("{} {}", mesh_path, mesh_part);
  }
  return {};
}

}  // namespace olp
