// The `.robot` format of docs/formats.md.

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp {
namespace {

constexpr std::string_view kPoseLayout = "x y z rz ry rx";
/// A material's colour components and roughness.
constexpr Range kUnit{0, 1, ""};

Pose readPose(const Record& r, size_t first) {
  return poseFromXyzRzyx(r.bounded(first, "x"), r.bounded(first + 1, "y"),
                         r.bounded(first + 2, "z"),
                         Rzyx{r.bounded(first + 3, "rz"), r.bounded(first + 4, "ry"),
                              r.bounded(first + 5, "rx")});
}

const Record& single(const Section& s, const SectionFile& f) {
  if (s.records.size() != 1)
    f.fail(s.line, fmt::format("{}: expected one record, got {}", clipped(s.header), s.records.size()));
  return s.records.front();
}

// A shape from fields [i, end): "box LX LY LZ", "cylinder R H", "sphere R" or "PATH [PART]".
// Returns the index after the shape's fields.
size_t readShape(const Record& r, size_t i, size_t end, const std::string& base_dir, Shape& out) {
  if (i >= end) r.fail("expected a shape (box LX LY LZ, cylinder R H, sphere R or a mesh file)");
  const std::string& kind = r[i];
  auto need = [&](size_t n, std::string_view layout) {
    if (i + 1 + n > end)
      r.fail(fmt::format("{}: expected {} numbers ({})", clipped(kind), n, layout));
  };
  if (kind == "box") {
    need(3, "LX LY LZ");
    // One at a time, so that the first bad size is the one named.
    const double lx = r.shapeSize(i + 1, "LX"), ly = r.shapeSize(i + 2, "LY"),
                 lz = r.shapeSize(i + 3, "LZ");
    out = Shape::makeBox(lx, ly, lz);
    return i + 4;
  }
  if (kind == "cylinder") {
    need(2, "R H");
    const double radius = r.shapeSize(i + 1, "R"), height = r.shapeSize(i + 2, "H");
    out = Shape::makeCylinder(radius, height);
    return i + 3;
  }
  if (kind == "sphere") {
    need(1, "R");
    out = Shape::makeSphere(r.shapeSize(i + 1, "R"));
    return i + 2;
  }
  std::filesystem::path p(kind);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  out = Shape::makeMesh(p.lexically_normal().string(), i + 1 < end ? r[i + 1] : std::string());
  return i + 1 < end ? i + 2 : i + 1;
}

void readJoints(const Section& s, const SectionFile& f, RobotModel& m) {
  if (s.records.empty()) f.fail(s.line, "JOINTS: expected at least one joint");
  for (const Record& r : s.records) {
    r.expectFields(10, "n alpha a d theta_offset R|P min max vmax name");
    const long n = r.integer(0, "joint number", 1, 6);
    if (n != static_cast<long>(m.joints.size()) + 1)
      r.fail(fmt::format("expected joint {} next, got {}", m.joints.size() + 1, n));
    Joint j;
    j.alpha = r.bounded(1, "alpha");
    j.a = r.bounded(2, "a");
    j.d = r.bounded(3, "d");
    j.theta_offset = r.bounded(4, "theta_offset");
    if (r[5] == "R")
      j.type = JointType::Revolute;
    else if (r[5] == "P")
      j.type = JointType::Prismatic;
    else
      r.fail(fmt::format("joint type: expected R or P, got '{}'", clipped(r[5])));
    j.min = r.bounded(6, "min");
    j.max = r.bounded(7, "max");
    if (!(j.min < j.max)) r.fail(fmt::format("joint {}: min {} is not below max {}", n, clipped(r[6]), clipped(r[7])));
    j.vmax = r.inRange(8, "vmax", ranges::kJointSpeed);
    j.name = r[9];
    j.line = r.line;
    m.joints.push_back(j);
  }
}

void readGripper(const Section& s, RobotModel& m) {
  std::set<std::string> seen;
  const Record* open_at = nullptr;
  for (const Record& r : s.records) {
    r.expectFields(2, "stroke MM, time S or open_at MM");
    if (!seen.insert(r[0]).second) r.fail(fmt::format("duplicate '{}'", clipped(r[0])));
    if (r[0] == "stroke")
      m.gripper.stroke = r.bounded(1, "stroke");
    else if (r[0] == "time")
      m.gripper.time = r.inRange(1, "time", ranges::kGripperTime);
    else if (r[0] == "open_at") {
      m.gripper.open_at = r.bounded(1, "open_at");
      open_at = &r;  // a bad open_at is reported on its own line
    } else
      r.fail(fmt::format("expected stroke, time or open_at, got '{}'", clipped(r[0])));
    if (m.gripper.stroke < 0) r.fail("stroke must not be negative");
  }
  if (open_at && (m.gripper.open_at < 0 || m.gripper.open_at > m.gripper.stroke))
    open_at->fail(fmt::format("open_at {} must lie within the stroke 0..{}",
                              formatNumber(m.gripper.open_at), formatNumber(m.gripper.stroke)));
}

void readAcceleration(const Section& s, const SectionFile& f, RobotModel& m) {
  for (const Record& r : s.records) {
    r.expectFields(2, "high S or low S");
    if (r[0] == "high")
      m.accel_time_high = r.inRange(1, "high", ranges::kAccelTime);
    else if (r[0] == "low")
      m.accel_time_low = r.inRange(1, "low", ranges::kAccelTime);
    else
      r.fail(fmt::format("expected high or low, got '{}'", clipped(r[0])));
  }
  if (m.accel_time_high <= 0 || m.accel_time_low <= 0)
    f.fail(s.line, "ACCELERATION: expected both 'high S' and 'low S'");
}

void readLinks(const Section& s, const std::string& base_dir, RobotModel& m) {
  std::set<std::string> names;
  for (const Record& r : s.records) {
    constexpr std::string_view layout = "name frame x y z rz ry rx shape... [slide S]";
    if (r.size() < 9) r.fail(fmt::format("expected at least 9 fields ({}), got {}", layout, r.size()));
    LinkGeometry g;
    g.name = r[0];
    if (!names.insert(g.name).second) r.fail(fmt::format("duplicate link '{}'", clipped(g.name)));
    if (r[1] == "T")
      g.frame = LinkGeometry::kToolFrame;
    else
      g.frame = static_cast<int>(r.integer(1, "frame (0..n or T)", 0, m.dof()));
    g.X_FG = readPose(r, 2);
    size_t end = r.size();
    if (end >= 2 && r[end - 2] == "slide") {
      g.slide = r.bounded(end - 1, "slide");
      if (g.frame != LinkGeometry::kToolFrame) r.fail("slide needs the tool frame T");
      end -= 2;
    }
    const size_t after = readShape(r, 8, end, base_dir, g.shape);
    if (after != end) r.fail(fmt::format("unexpected field '{}' after the shape", clipped(r[after])));
    m.links.push_back(std::move(g));
  }
}

// The text of `path` from `files`, or from disk.
std::string fileText(const std::string& path, const ModelFileSource& files) {
  if (files)
    if (std::optional<std::string> text = files(path)) return *std::move(text);
  return readTextFile(path);
}

// A materials table (assets/materials.txt): one section MATERIALS of `name r g b roughness`.
std::vector<VisualMaterial> readMaterials(const std::string& path, const ModelFileSource& files) {
  const SectionFile f = parseSectionText(fileText(path, files), path, {"MATERIALS"}, {});
  std::vector<VisualMaterial> out;
  std::set<std::string> names;
  for (const Section& s : f.sections) {
    if (s.index || s.name != "MATERIALS")
      f.fail(s.line, fmt::format("unknown section '{}'", clipped(s.header)));
    for (const Record& r : s.records) {
      r.expectFields(5, "name r g b roughness");
      if (!names.insert(r[0]).second) r.fail(fmt::format("duplicate material '{}'", clipped(r[0])));
      VisualMaterial m;
      m.name = r[0];
      m.color = Vec3(r.inRange(1, "r", kUnit), r.inRange(2, "g", kUnit), r.inRange(3, "b", kUnit));
      m.roughness = r.inRange(4, "roughness", kUnit);
      out.push_back(m);
    }
  }
  return out;
}

// VISUAL: `materials PATH` (the table the pieces name their materials from) and one record
// per piece, `link x y z rz ry rx shape... material`, in the link's frame. Read after LINKS.
void readVisual(const Section& s, const std::string& base_dir, const ModelFileSource& files,
                RobotModel& m) {
  auto resolved = [&](const std::string& name) {
    std::filesystem::path p(name);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    return p.lexically_normal().string();
  };
  const Record* table = nullptr;
  for (const Record& r : s.records) {
    if (r[0] != "materials") continue;
    r.expectFields(2, "materials PATH");
    if (table) r.fail("duplicate 'materials'");
    table = &r;
    try {
      m.materials = readMaterials(resolved(r[1]), files);
    } catch (const InputError& e) {
      if (e.line() > 0) throw;
      r.fail(fmt::format("materials '{}': {}", clipped(r[1]), e.message()));
    }
  }
  std::map<std::string, std::shared_ptr<const TriangleMesh>> meshes;
  for (const Record& r : s.records) {
    if (&r == table || r[0] == "materials") continue;
    constexpr std::string_view layout = "link x y z rz ry rx shape... material";
    if (r.size() < 9) r.fail(fmt::format("expected at least 9 fields ({}), got {}", layout, r.size()));
    VisualPiece v;
    const auto link = std::find_if(m.links.begin(), m.links.end(),
                                   [&](const LinkGeometry& g) { return g.name == r[0]; });
    if (link == m.links.end()) r.fail(fmt::format("unknown link '{}' (not in LINKS)", clipped(r[0])));
    v.link = static_cast<int>(link - m.links.begin());
    v.X_FV = readPose(r, 1);
    const size_t end = r.size() - 1;
    const size_t after = readShape(r, 7, end, base_dir, v.shape);
    if (after != end) r.fail(fmt::format("unexpected field '{}' after the shape", clipped(r[after])));
    const std::string& material = r[end];
    if (!table) r.fail(fmt::format("material '{}': no table named (materials PATH)", clipped(material)));
    const auto mat = std::find_if(m.materials.begin(), m.materials.end(),
                                  [&](const VisualMaterial& x) { return x.name == material; });
    if (mat == m.materials.end())
      r.fail(fmt::format("unknown material '{}' (not in {})", clipped(material), clipped((*table)[1])));
    v.material = static_cast<int>(mat - m.materials.begin());
    if (v.shape.kind == Shape::Kind::Mesh) {
      const std::string key = v.shape.mesh_path + "\n" + v.shape.mesh_part;
      std::shared_ptr<const TriangleMesh>& mesh = meshes[key];
      if (!mesh) {
        const std::string& path = v.shape.mesh_path;
        TriangleMesh tm;
        try {
          const MeshParts parts =
              path.ends_with(".byu") ? parseByu(fileText(path, files), path) : loadMeshFile(path);
          tm = selectPart(parts, v.shape.mesh_part, path);
        } catch (const InputError& e) {
          if (e.line() > 0) throw;  // a fault inside the mesh file, at its own line
          r.fail(fmt::format("mesh '{}': {}", clipped(r[7]), e.message()));
        }
        if (tm.empty()) r.fail(fmt::format("mesh '{}' has no triangles", clipped(r[7])));
        mesh = std::make_shared<const TriangleMesh>(std::move(tm));
      }
      v.mesh = mesh;
    }
    v.line = r.line;
    m.visuals.push_back(std::move(v));
  }
}

// CONTROLLER POSITIONS: `nest j1..jn` and `origin j1..jn`, each joint within its range.
void readControllerPositions(const Section& s, RobotModel& m) {
  std::set<std::string> seen;
  const size_t n = m.joints.size();
  for (const Record& r : s.records) {
    r.expectFields(n + 1, fmt::format("nest or origin and the {} joint values", n));
    if (!seen.insert(r[0]).second) r.fail(fmt::format("duplicate '{}'", clipped(r[0])));
    if (r[0] != "nest" && r[0] != "origin")
      r.fail(fmt::format("expected nest or origin, got '{}'", clipped(r[0])));
    JointVector q(static_cast<int>(n));
    for (size_t j = 0; j < n; ++j) {
      const Joint& jt = m.joints[j];
      q[static_cast<int>(j)] = r.bounded(j + 1, jt.name);
      if (q[static_cast<int>(j)] < jt.min || q[static_cast<int>(j)] > jt.max)
        r.fail(fmt::format("{}: {} {} is outside its range {}..{}", r[0], jt.name,
                           clipped(r[j + 1]), formatNumber(jt.min), formatNumber(jt.max)));
    }
    (r[0] == "nest" ? m.nest : m.origin) = q;
  }
}

}  // namespace

RobotModel parseRobotModel(std::string_view text, const std::string& display_name,
                           const std::string& base_dir, const ModelFileSource& files) {
  const SectionFile f = parseSectionText(
      text, display_name,
      {"ROBOT NAME", "JOINTS", "TOOL", "GRIPPER", "ACCELERATION", "CONTROLLER FRAME",
       "CONTROLLER POSITIONS", "IK", "DIALECTS", "LINKS", "VISUAL"},
      {"ROBOT NAME", "IK", "DIALECTS"});
  RobotModel m;
  m.source = display_name;
  std::set<std::string> seen;
  const Section* links = nullptr;
  const Section* visual = nullptr;
  const Section* positions = nullptr;
  for (const Section& s : f.sections) {
    if (s.index) f.fail(s.line, fmt::format("unknown section '{}'", clipped(s.header)));
    if (!seen.insert(s.name).second) f.fail(s.line, fmt::format("duplicate section {}", s.name));
    if (s.name == "ROBOT NAME") {
      const Record& r = single(s, f);
      r.expectFields(1, "the model's name");
      m.name = r[0];
    } else if (s.name == "JOINTS") {
      readJoints(s, f, m);
    } else if (s.name == "TOOL") {
      const Record& r = single(s, f);
      r.expectFields(6, kPoseLayout);
      m.X_WT = readPose(r, 0);
    } else if (s.name == "GRIPPER") {
      readGripper(s, m);
    } else if (s.name == "ACCELERATION") {
      readAcceleration(s, f, m);
    } else if (s.name == "CONTROLLER FRAME") {
      const Record& r = single(s, f);
      r.expectFields(6, kPoseLayout);
      m.X_C0 = readPose(r, 0);
    } else if (s.name == "CONTROLLER POSITIONS") {
      positions = &s;  // read after JOINTS, whatever the order, so the ranges can be checked
    } else if (s.name == "IK") {
      const Record& r = single(s, f);
      r.expectFields(1, "the inverse kinematics' name");
      m.ik = r[0];
      m.ik_line = r.line;
    } else if (s.name == "DIALECTS") {
      m.dialects_line = s.line;
      for (const Record& r : s.records)
        m.dialects.insert(m.dialects.end(), r.fields.begin(), r.fields.end());
    } else if (s.name == "LINKS") {
      links = &s;  // read after JOINTS, whatever the order, so frames can be checked
    } else if (s.name == "VISUAL") {
      visual = &s;  // after LINKS, whose links it names
    } else {
      f.fail(s.line, fmt::format("unknown section '{}'", clipped(s.header)));
    }
  }
  // A missing section is missed where the reader stopped: the file's last line.
  const int end = std::max(f.last_line, 1);
  if (m.name.empty()) f.fail(end, "missing section ROBOT NAME");
  if (m.joints.empty()) f.fail(end, "missing section JOINTS");
  if (!seen.count("ACCELERATION")) f.fail(end, "missing section ACCELERATION");
  if (m.dialects_line == 0) m.dialects_line = end;
  if (links) readLinks(*links, base_dir, m);
  if (visual) readVisual(*visual, base_dir, files, m);
  if (positions) readControllerPositions(*positions, m);
  return m;
}

RobotModel loadRobotModel(const std::string& path) {
  const std::string text = readTextFile(path);
  return parseRobotModel(text, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace olp
