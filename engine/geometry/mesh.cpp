#include "engine/geometry/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"

namespace olp {
namespace {

bool hasByuEnding(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".byu";
}

// Appends the triangles of one assimp mesh instance, placed by `X`, welding vertices that
// land on the same position (STL files repeat every corner once per facet).
TriangleMesh convert(const aiMesh& mesh, const aiMatrix4x4& X) {
  TriangleMesh out;
  std::map<std::array<double, 3>, int> index_of;
  std::vector<int> map(mesh.mNumVertices, -1);
  for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
    const aiVector3D p = X * mesh.mVertices[i];
    const std::array<double, 3> key{p.x, p.y, p.z};
    auto [it, fresh] = index_of.emplace(key, static_cast<int>(out.vertices.size()));
    if (fresh) out.vertices.emplace_back(p.x, p.y, p.z);
    map[i] = it->second;
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines carry no surface
    out.triangles.emplace_back(map[face.mIndices[0]], map[face.mIndices[1]], map[face.mIndices[2]]);
  }
  // Drop vertices that only points or lines used.
  std::vector<int> keep(out.vertices.size(), -1);
  TriangleMesh compact;
  for (Eigen::Vector3i& t : out.triangles) {
    for (int k = 0; k < 3; ++k) {
      int& slot = keep[t[k]];
      if (slot < 0) {
        slot = static_cast<int>(compact.vertices.size());
        compact.vertices.push_back(out.vertices[t[k]]);
      }
      t[k] = slot;
    }
  }
  compact.triangles = std::move(out.triangles);
  return compact;
}

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, MeshParts& out) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    TriangleMesh m = convert(mesh, X);
    if (m.triangles.empty()) continue;
    out.parts.push_back(std::move(m));
    out.names.emplace_back(mesh.mName.length > 0 ? mesh.mName.C_Str() : node.mName.C_Str());
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], X, out);
}

TriangleMesh merged(const MeshParts& mesh) {
  TriangleMesh out;
  for (const TriangleMesh& m : mesh.parts) {
    const int offset = static_cast<int>(out.vertices.size());
    out.vertices.insert(out.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const Eigen::Vector3i& t : m.triangles)
      out.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  }
  return out;
}

// Orients every triangle of a convex surface outward, away from the interior point `c`.
void orientOutward(TriangleMesh& m, const Vec3& c) {
  for (Eigen::Vector3i& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3& b = m.vertices[t[1]];
    const Vec3& d = m.vertices[t[2]];
    const Vec3 n = (b - a).cross(d - a);
    if (n.dot((a + b + d) / 3.0 - c) < 0) std::swap(t[1], t[2]);
  }
}

void requireMesh(const Shape& shape, const TriangleMesh* mesh, const char* what) {
  if (shape.kind == Shape::Kind::Mesh && mesh == nullptr)
    throw std::invalid_argument(
        fmt::format("{}: a mesh shape ({}) needs its mesh", what, shape.describe()));
}

}  // namespace

MeshParts loadMeshFile(const std::string& path) {
  if (hasByuEnding(path)) return readByu(path);
  {
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
      throw InputError(path, 0, "cannot read the mesh: not a regular file");
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path, 0, "cannot read the file");
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    std::string why = importer.GetErrorString();
    throw InputError(path, 0, fmt::format("cannot read the mesh{}", why.empty() ? "" : ": " + why));
  }
  MeshParts out;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), out);
  if (out.parts.empty()) throw InputError(path, 0, "the file holds no triangles");
  // A shape's size bounds its vertices' coordinates, as in BYU files (assimp's files have no
  // lines to name).
  const double most = ranges::kShapeSize.hi;
  for (size_t p = 0; p < out.parts.size(); ++p)
    for (size_t v = 0; v < out.parts[p].vertices.size(); ++v)
      if (!out.parts[p].vertices[v].allFinite() ||
          out.parts[p].vertices[v].cwiseAbs().maxCoeff() > most)
        throw InputError(path, 0,
                         fmt::format("part {}, vertex {}: expected coordinates within -{}..{} mm",
                                     p + 1, v + 1, formatNumber(most), formatNumber(most)));
  return out;
}

TriangleMesh selectPart(const MeshParts& mesh, const std::string& part,
                        const std::string& display_name) {
  if (part.empty()) return merged(mesh);
  const size_t n = mesh.parts.size();
  if (auto k = parseInt(part)) {
    if (*k < 1 || static_cast<size_t>(*k) > n)
      throw InputError(
          display_name, 0,
          fmt::format("no part {} (the file has {} part{})", *k, n, n == 1 ? "" : "s"));
    return mesh.parts[static_cast<size_t>(*k - 1)];
  }
  std::vector<size_t> hits;
  for (size_t i = 0; i < mesh.names.size() && i < n; ++i)
    if (mesh.names[i] == part) hits.push_back(i);
  if (hits.size() == 1) return mesh.parts[hits[0]];
  if (hits.size() > 1)
    throw InputError(display_name, 0,
                     fmt::format("part name '{}' is ambiguous (parts {} and {}); give its number",
                                 clipped(part), hits[0] + 1, hits[1] + 1));
  std::string names;
  for (size_t i = 0; i < mesh.names.size(); ++i)
    if (!mesh.names[i].empty()) names += (names.empty() ? "" : ", ") + mesh.names[i];
  throw InputError(display_name, 0,
                   fmt::format("no part '{}' (parts 1..{}{})", clipped(part), n,
                               names.empty() ? std::string() : "; named " + names));
}

TriangleMesh primitiveMesh(const Shape& shape, int segments) {
  if (segments < 3)
    throw std::invalid_argument(fmt::format("primitiveMesh: segments {} < 3", segments));
  TriangleMesh m;
  switch (shape.kind) {
    case Shape::Kind::Box: {
      const Vec3 h = shape.box / 2;
      for (int i = 0; i < 8; ++i)
        m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                (i & 4) ? shape.box.z() : 0.0);
      // Each face as two triangles; orientOutward fixes their winding.
      const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                               {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
      for (const auto& f : faces) {
        m.triangles.emplace_back(f[0], f[1], f[2]);
        m.triangles.emplace_back(f[0], f[2], f[3]);
      }
      break;
    }
    case Shape::Kind::Cylinder: {
      const int n = segments;
      m.vertices.emplace_back(0, 0, 0);
      m.vertices.emplace_back(0, 0, shape.height);
      for (int k = 0; k < n; ++k) {
        const double a = 2 * kPi * k / n;
        const double x = shape.radius * std::cos(a), y = shape.radius * std::sin(a);
        m.vertices.emplace_back(x, y, 0);             // 2 + 2k
        m.vertices.emplace_back(x, y, shape.height);  // 3 + 2k
      }
      for (int k = 0; k < n; ++k) {
        const int b0 = 2 + 2 * k, t0 = b0 + 1;
        const int b1 = 2 + 2 * ((k + 1) % n), t1 = b1 + 1;
        m.triangles.emplace_back(0, b0, b1);
        m.triangles.emplace_back(1, t0, t1);
        m.triangles.emplace_back(b0, b1, t1);
        m.triangles.emplace_back(b0, t1, t0);
      }
      break;
    }
    case Shape::Kind::Sphere: {
      const int n = segments;
      const int bands = std::max(2, segments / 2);
      const double r = shape.radius;
      m.vertices.emplace_back(0, 0, 0);      // south pole
      m.vertices.emplace_back(0, 0, 2 * r);  // north pole
      for (int i = 1; i < bands; ++i) {
        const double phi = kPi * i / bands;  // from the south pole
        for (int k = 0; k < n; ++k) {
          const double a = 2 * kPi * k / n;
          m.vertices.emplace_back(r * std::sin(phi) * std::cos(a), r * std::sin(phi) * std::sin(a),
                                  r - r * std::cos(phi));
        }
      }
      auto ring = [&](int i, int k) { return 2 + (i - 1) * n + (k % n); };
      for (int k = 0; k < n; ++k) {
        m.triangles.emplace_back(0, ring(1, k), ring(1, k + 1));
        m.triangles.emplace_back(1, ring(bands - 1, k), ring(bands - 1, k + 1));
        for (int i = 1; i + 1 < bands; ++i) {
          m.triangles.emplace_back(ring(i, k), ring(i, k + 1), ring(i + 1, k + 1));
          m.triangles.emplace_back(ring(i, k), ring(i + 1, k + 1), ring(i + 1, k));
        }
      }
      break;
    }
    case Shape::Kind::Mesh:
      throw std::invalid_argument(
          fmt::format("primitiveMesh: {} is a mesh file, not a primitive", shape.describe()));
  }
  orientOutward(m, shape.X_GF().translation());
  return m;
}

TriangleMesh shapeMesh(const Shape& shape, int segments) {
  if (shape.kind != Shape::Kind::Mesh) return primitiveMesh(shape, segments);
  return selectPart(loadMeshFile(shape.mesh_path), shape.mesh_part, shape.mesh_path);
}

double meshVolume(const TriangleMesh& mesh) {
  double six_v = 0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return six_v / 6.0;
}

double shapeVolume(const Shape& shape, const TriangleMesh* mesh) {
  requireMesh(shape, mesh, "shapeVolume");
  switch (shape.kind) {
    case Shape::Kind::Box:
      return shape.box.x() * shape.box.y() * shape.box.z();
    case Shape::Kind::Cylinder:
      return kPi * shape.radius * shape.radius * shape.height;
    case Shape::Kind::Sphere:
      return 4.0 / 3.0 * kPi * shape.radius * shape.radius * shape.radius;
    case Shape::Kind::Mesh:
      return meshVolume(*mesh);
  }
  return 0;
}

Eigen::AlignedBox3d meshBounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;  // empty
  for (const Vec3& v : mesh.vertices) box.extend(v);
  return box;
}

Eigen::AlignedBox3d shapeBounds(const Shape& shape, const TriangleMesh* mesh) {
  requireMesh(shape, mesh, "shapeBounds");
  switch (shape.kind) {
    case Shape::Kind::Box:
      return Eigen::AlignedBox3d(Vec3(-shape.box.x() / 2, -shape.box.y() / 2, 0),
                                 Vec3(shape.box.x() / 2, shape.box.y() / 2, shape.box.z()));
    case Shape::Kind::Cylinder:
      return Eigen::AlignedBox3d(Vec3(-shape.radius, -shape.radius, 0),
                                 Vec3(shape.radius, shape.radius, shape.height));
    case Shape::Kind::Sphere:
      return Eigen::AlignedBox3d(Vec3(-shape.radius, -shape.radius, 0),
                                 Vec3(shape.radius, shape.radius, 2 * shape.radius));
    case Shape::Kind::Mesh:
      return meshBounds(*mesh);
  }
  return {};
}

}  // namespace olp
