// The `.olp` format of docs/formats.md.

#include "engine/io/olp_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"

namespace olp {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxCameras = 6;
constexpr int kMaxLights = 8;
constexpr std::string_view kDrawModes[] = {"flat", "smooth", "wire", "box"};

// The sections of a cell (docs/formats.md); CAMERA and LIGHT take an index.
const std::vector<std::string_view> kSections = {
    "CAMERA",          "LIGHT",           "MATERIALS",         "BGCOLOR",
    "ROBOT MODELS",    "ROBOT GEOMETRY",  "OBJECT GEOMETRY",   "ROBOT POSITIONS",
    "OBJECT POSITIONS", "ROBOT ATTRIBUTES", "OBJECT ATTRIBUTES", "OBJECT NAMES",
    "OBJECT PHYSICS",  "FLOOR",           "CHECKS",            "DEVICES",
    "DEVICE POSITIONS"};

std::string plural(size_t n, std::string_view word) {
  return fmt::format("{} {}{}", n, word, n == 1 ? "" : "s");
}

// "1..3", or "none" for an empty range.
std::string range(size_t n) {
  return n == 0 ? std::string("none") : fmt::format("1..{}", n);
}

double positive(const Record& r, size_t i, std::string_view what) {
  const double v = r.bounded(i, what);
  if (v <= 0) r.fail(fmt::format("{} must be positive, got {}", what, clipped(r[i])));
  return v;
}

double nonNegative(const Record& r, size_t i, std::string_view what) {
  const double v = r.bounded(i, what);
  if (v < 0) r.fail(fmt::format("{} must not be negative, got {}", what, clipped(r[i])));
  return v;
}

// A colour component, 0..1.
double unit(const Record& r, size_t i, std::string_view what) {
  const double v = r.number(i, what);
  if (v < 0 || v > 1) r.fail(fmt::format("{}: expected a value in 0..1, got {}", what, clipped(r[i])));
  return v;
}

Vec3 colour(const Record& r, size_t first, std::string_view a, std::string_view b,
            std::string_view c) {
  return Vec3(unit(r, first, a), unit(r, first + 1, b), unit(r, first + 2, c));
}

// An index field: an integer of at least 1.
long indexField(const Record& r, size_t i, std::string_view what) {
  const long v = r.integer(i, what, LONG_MIN, LONG_MAX);
  if (v < 1) r.fail(fmt::format("{} must be at least 1, got {}", what, v));
  return v;
}

Pose readPose(const Record& r, size_t first) {
  return poseFromXyzRzyx(
      r.bounded(first, "x"), r.bounded(first + 1, "y"), r.bounded(first + 2, "z"),
      Rzyx{r.bounded(first + 3, "rz"), r.bounded(first + 4, "ry"), r.bounded(first + 5, "rx")});
}

// Remembers which keys a section has seen, and where, to report duplicates.
template <class Key>
class Seen {
 public:
  void add(const Record& r, const Key& key, std::string_view what) {
    auto [it, fresh] = lines_.emplace(key, r.line);
    if (!fresh) r.fail(fmt::format("duplicate {} (first on line {})", what, it->second));
  }

 private:
  std::map<Key, int> lines_;
};

class CellReader {
 public:
  CellReader(std::string_view text, const std::string& name, const std::string& base_dir,
             const ModelLoader& load_model)
      : f_(parseSectionText(text, name, kSections)), base_dir_(base_dir), load_model_(load_model) {
    cell_.path = name;
    cell_.base_dir = base_dir;
    cell_.last_line = std::max(f_.last_line, 1);
  }

  Cell read() {
    // Sections that define things first, those that refer to robots, objects or materials
    // after, so that sections may come in any order; each pass goes in file order.
    std::vector<const Section*> later;
    std::map<std::string, int> seen;
    for (const Section& s : f_.sections) {
      if (auto [it, fresh] = seen.emplace(s.header, s.line); !fresh)
        f_.fail(s.line,
                fmt::format("duplicate section {} (first on line {})", clipped(s.header), it->second));
      if (s.name == "CAMERA" || s.name == "LIGHT") {
        indexedSection(s);
        continue;
      }
      if (s.index) unknown(s);
      if (s.name == "MATERIALS")
        readMaterials(s);
      else if (s.name == "BGCOLOR")
        readBgcolor(s);
      else if (s.name == "ROBOT MODELS")
        readRobotModels(s);
      else if (s.name == "OBJECT GEOMETRY")
        readObjectGeometry(s);
      else if (s.name == "FLOOR")
        readFloor(s);
      else if (s.name == "CHECKS")
        readChecks(s);
      else if (s.name == "ROBOT GEOMETRY" || s.name == "ROBOT POSITIONS" ||
               s.name == "OBJECT POSITIONS" || s.name == "ROBOT ATTRIBUTES" ||
               s.name == "OBJECT ATTRIBUTES" || s.name == "OBJECT NAMES" ||
               s.name == "OBJECT PHYSICS")
        later.push_back(&s);
      else if (s.name == "DEVICES")
        devices_section_ = &s;
      else if (s.name == "DEVICE POSITIONS")
        device_positions_section_ = &s;
      else
        unknown(s);
    }
    finishRobots();
    finishObjects();
    for (const Section* s : later) {
      if (s->name == "ROBOT GEOMETRY")
        readRobotGeometry(*s);
      else if (s->name == "ROBOT POSITIONS")
        readRobotPositions(*s);
      else if (s->name == "OBJECT POSITIONS")
        readObjectPositions(*s);
      else if (s->name == "ROBOT ATTRIBUTES")
        readRobotAttributes(*s);
      else if (s->name == "OBJECT ATTRIBUTES")
        readObjectAttributes(*s);
      else if (s->name == "OBJECT NAMES")
        readObjectNames(*s);
      else
        readObjectPhysics(*s);
    }
    defaultNames();
    // Devices name objects (a feeder's part) and must not take their names: read after them.
    if (devices_section_) readDevices(*devices_section_);
    if (device_positions_section_) readDevicePositions(*device_positions_section_);
    std::sort(cell_.cameras.begin(), cell_.cameras.end(),
              [](const Camera& a, const Camera& b) { return a.index < b.index; });
    std::sort(cell_.lights.begin(), cell_.lights.end(),
              [](const Light& a, const Light& b) { return a.index < b.index; });
    std::sort(cell_.materials.begin(), cell_.materials.end(),
              [](const Material& a, const Material& b) { return a.index < b.index; });
    return std::move(cell_);
  }

 private:
  [[noreturn]] void unknown(const Section& s) const {
    f_.fail(s.line, fmt::format("unknown section '{}'", clipped(s.header)));
  }

  std::string resolve(const std::string& p) const {
    fs::path path(p);
    if (path.is_relative() && !base_dir_.empty()) path = fs::path(base_dir_) / path;
    return path.lexically_normal().string();
  }

  // The parts of the mesh file a record names (read once per file).
  const MeshParts& mesh(const Record& r, const std::string& field, const std::string& resolved) {
    auto it = meshes_.find(resolved);
    if (it != meshes_.end()) return it->second;
    try {
      return meshes_.emplace(resolved, loadMeshFile(resolved)).first->second;
    } catch (const InputError& e) {
      r.fail(fmt::format("mesh file '{}': {}", clipped(field), e.what()));
    }
  }

  // ---- CAMERA n, LIGHT n ----

  void indexedSection(const Section& s) {
    const bool camera = s.name == "CAMERA";
    const int max = camera ? kMaxCameras : kMaxLights;
    const char* what = camera ? "camera" : "light";
    if (!s.index)
      f_.fail(s.line, fmt::format("{0}: expected a {1} number ({0} 1..{2})", s.name, what, max));
    if (*s.index < 1 || *s.index > max)
      f_.fail(s.line,
              fmt::format("{}: {} number {} out of range 1..{}", clipped(s.header), what, *s.index, max));
    if (camera)
      readCamera(s);
    else
      readLight(s);
  }

  void readCamera(const Section& s) {
    Camera c;
    c.index = static_cast<int>(*s.index);
    Seen<std::string> seen;
    for (const Record& r : s.records) {
      const std::string& key = r[0];
      if (key == "fovy") {
        r.expectFields(2, "fovy F, in tenths of a degree");
        const double tenths = r.number(1, "fovy");
        if (tenths <= 0 || tenths >= 1800)
          r.fail(fmt::format("fovy: expected 0 < F < 1800 (tenths of a degree), got {}", clipped(r[1])));
        c.fovy = tenths / 10;
      } else if (key == "aspect") {
        r.expectFields(2, "aspect A");
        c.aspect = positive(r, 1, "aspect");
      } else if (key == "clip") {
        r.expectFields(3, "clip NEAR FAR");
        c.clip_near = positive(r, 1, "NEAR");
        c.clip_far = r.bounded(2, "FAR");
        if (c.clip_far <= c.clip_near)
          r.fail(fmt::format("clip: FAR {} must lie beyond NEAR {}", clipped(r[2]), clipped(r[1])));
      } else if (key == "polar") {
        r.expectFields(5, "polar DIST AZIM INC TWIST, angles in tenths of a degree");
        c.distance = positive(r, 1, "DIST");
        c.azimuth = r.bounded(2, "AZIM") / 10;
        c.incidence = r.bounded(3, "INC") / 10;
        c.twist = r.bounded(4, "TWIST") / 10;
      } else if (key == "lookat") {
        r.expectFields(4, "lookat X Y Z");
        c.lookat = Vec3(r.bounded(1, "X"), r.bounded(2, "Y"), r.bounded(3, "Z"));
      } else {
        r.fail(fmt::format("expected fovy, aspect, clip, polar or lookat, got '{}'", clipped(key)));
      }
      seen.add(r, key, fmt::format("'{}'", clipped(key)));
    }
    cell_.cameras.push_back(c);
  }

  void readLight(const Section& s) {
    Light l;
    l.index = static_cast<int>(*s.index);
    if (s.records.size() < 2)
      f_.fail(s.records.empty() ? s.line : s.records[0].line,
              fmt::format("{}: expected 'on' or 'off', then a line of 10 numbers "
                          "(r g b ar ag ab x y z w)",
                          s.header));
    const Record& state = s.records[0];
    state.expectFields(1, "on or off");
    if (state[0] != "on" && state[0] != "off")
      state.fail(fmt::format("expected 'on' or 'off', got '{}'", clipped(state[0])));
    l.on = state[0] == "on";
    const Record& r = s.records[1];
    r.expectFields(10, "r g b ar ag ab x y z w");
    l.color = colour(r, 0, "r", "g", "b");
    l.ambient = colour(r, 3, "ar", "ag", "ab");
    l.position =
        Eigen::Vector4d(r.bounded(6, "x"), r.bounded(7, "y"), r.bounded(8, "z"), r.bounded(9, "w"));
    if (s.records.size() > 2) s.records[2].fail("unexpected record after the light's 10 numbers");
    cell_.lights.push_back(l);
  }

  // ---- MATERIALS, BGCOLOR ----

  void readMaterials(const Section& s) {
    Seen<long> seen;
    for (const Record& r : s.records) {
      r.expectFields(11, "n ar ag ab dr dg db sr sg sb shininess");
      Material m;
      const long n = indexField(r, 0, "material number");
      seen.add(r, n, fmt::format("material {}", n));
      m.index = static_cast<int>(std::min<long>(n, INT_MAX));
      m.ambient = colour(r, 1, "ar", "ag", "ab");
      m.diffuse = colour(r, 4, "dr", "dg", "db");
      m.specular = colour(r, 7, "sr", "sg", "sb");
      m.shininess = nonNegative(r, 10, "shininess");
      cell_.materials.push_back(m);
    }
  }

  void readBgcolor(const Section& s) {
    cell_.has_bgcolor = true;
    if (s.records.empty()) return;
    const Record& r = s.records[0];
    r.expectFields(3, "r g b");
    cell_.bgcolor = colour(r, 0, "r", "g", "b");
    if (s.records.size() > 1) s.records[1].fail("expected at most one record (r g b)");
  }

  int material(const Record& r, size_t i) const {
    const long n = indexField(r, i, "material");
    for (const Material& m : cell_.materials)
      if (m.index == n) return m.index;
    r.fail(fmt::format("material {} is not in MATERIALS", n));
  }

  DrawAttributes drawAttributes(const Record& r) const {
    DrawAttributes d;
    if (std::find(std::begin(kDrawModes), std::end(kDrawModes), r[1]) == std::end(kDrawModes))
      r.fail(fmt::format("expected flat, smooth, wire or box, got '{}'", clipped(r[1])));
    d.mode = r[1];
    if (r.size() == 3) d.material = material(r, 2);
    return d;
  }

  // ---- robots ----

  void readRobotModels(const Section& s) {
    for (const Record& r : s.records) {
      r.expectFields(2, "n MODEL");
      const long n = indexField(r, 0, "robot number");
      if (robots_.count(n))
        r.fail(fmt::format("duplicate robot {} (first on line {})", n, robot_lines_[n]));
      RobotInstance inst;
      inst.index = static_cast<int>(std::min<long>(n, INT_MAX));
      inst.model_name = r[1];
      try {
        inst.model = load_model_(r[1], base_dir_);
      } catch (const InputError& e) {
        r.fail(fmt::format("robot model '{}': {}", clipped(r[1]), e.what()));
      }
      inst.X_WT = inst.model.X_WT;
      robots_.emplace(n, std::move(inst));
      robot_lines_[n] = r.line;
      robot_section_line_ = s.line;
    }
  }

  void finishRobots() {
    long expected = 1;
    for (auto& [n, inst] : robots_) {
      if (n != expected)
        f_.fail(robot_section_line_,
                fmt::format("ROBOT MODELS: robot {} is missing (robots are numbered 1..{} "
                            "without gaps)",
                            expected, robots_.rbegin()->first));
      cell_.robots.push_back(std::move(inst));
      ++expected;
    }
  }

  RobotInstance& robotAt(const Record& r, size_t i) {
    const long n = indexField(r, i, "robot number");
    if (n > static_cast<long>(cell_.robots.size()))
      r.fail(fmt::format("robot {} is not in ROBOT MODELS (robots: {})", n,
                         range(cell_.robots.size())));
    return cell_.robots[static_cast<size_t>(n - 1)];
  }

  void readRobotGeometry(const Section& s) {
    Seen<long> seen;
    for (const Record& r : s.records) {
      r.expectFields(2, "n PATH");
      RobotInstance& inst = robotAt(r, 0);
      seen.add(r, inst.index, fmt::format("robot {}", inst.index));
      const std::string path = resolve(r[1]);
      const MeshParts& parts = mesh(r, r[1], path);
      if (parts.parts.size() != inst.model.links.size())
        r.fail(
            fmt::format("'{}' has {}, model {} has {} (one part per link, in the model's "
                        "link order)",
                        clipped(r[1]), plural(parts.parts.size(), "part"), inst.model.name,
                        plural(inst.model.links.size(), "link")));
      inst.geometry = path;
      // The parts are in the link frames, and they are what is drawn: the model's VISUAL
      // pieces belong to the geometry they replace.
      inst.model.visuals.clear();
      for (size_t k = 0; k < inst.model.links.size(); ++k) {
        inst.model.links[k].shape = Shape::makeMesh(path, std::to_string(k + 1));
        inst.model.links[k].X_FG = Pose::Identity();
      }
    }
  }

  void readRobotPositions(const Section& s) {
    Seen<std::pair<int, std::string>> seen;
    for (const Record& r : s.records) {
      r.expectFields(8, "n BS|TW x y z rz ry rx");
      RobotInstance& inst = robotAt(r, 0);
      if (r[1] != "BS" && r[1] != "TW") r.fail(fmt::format("expected BS or TW, got '{}'", clipped(r[1])));
      seen.add(r, {inst.index, r[1]}, fmt::format("{} of robot {}", clipped(r[1]), inst.index));
      const Pose X = readPose(r, 2);
      if (r[1] == "BS") {
        inst.X_SB = X;
      } else {
        inst.X_WT = X;
        inst.tool_given = true;
      }
    }
  }

  void readRobotAttributes(const Section& s) {
    size_t parts = 0;
    for (const RobotInstance& inst : cell_.robots) parts += inst.model.links.size();
    Seen<long> seen;
    for (const Record& r : s.records) {
      r.expectFields(2, 3, "part flat|smooth|wire|box [material]");
      const long part = indexField(r, 0, "part");
      if (part > static_cast<long>(parts))
        r.fail(fmt::format("part {} out of range (the robots have parts {})", part, range(parts)));
      seen.add(r, part, fmt::format("part {}", part));
      const auto k = static_cast<size_t>(part - 1);
      if (cell_.robot_draw.size() <= k) cell_.robot_draw.resize(k + 1);
      cell_.robot_draw[k] = drawAttributes(r);
    }
  }

  // ---- objects ----

  void addObject(const Record& r, long n, Shape shape) {
    if (auto it = objects_.find(n); it != objects_.end())
      r.fail(fmt::format("duplicate object {} (first on line {})", n, object_lines_[n]));
    Object o;
    o.index = static_cast<int>(std::min<long>(n, INT_MAX));
    o.shape = std::move(shape);
    objects_.emplace(n, std::move(o));
    object_lines_[n] = r.line;
  }

  void readObjectGeometry(const Section& s) {
    object_section_line_ = s.line;
    constexpr std::string_view kShapes = "box LX LY LZ, cylinder R H, sphere R or PATH [PART]";
    for (const Record& r : s.records) {
      if (r.size() == 1) {
        if (auto n = parseInt(r[0]))
          r.fail(fmt::format("object {}: expected a shape after the number ({})", *n, kShapes));
        // The RS form: every part of the file, numbered on from the objects defined so far.
        const std::string path = resolve(r[0]);
        const MeshParts& parts = mesh(r, r[0], path);
        for (size_t k = 0; k < parts.parts.size(); ++k) {
          const long next = objects_.empty() ? 1 : objects_.rbegin()->first + 1;
          addObject(r, next, Shape::makeMesh(path, std::to_string(k + 1)));
        }
        continue;
      }
      const long n = indexField(r, 0, "object number");
      const std::string& kind = r[1];
      Shape shape;
      if (kind == "box") {
        r.expectFields(5, "n box LX LY LZ");
        // One at a time, so that the first bad size is the one named.
        const double lx = r.shapeSize(2, "LX"), ly = r.shapeSize(3, "LY"), lz = r.shapeSize(4, "LZ");
        shape = Shape::makeBox(lx, ly, lz);
      } else if (kind == "cylinder") {
        r.expectFields(4, "n cylinder R H");
        const double radius = r.shapeSize(2, "R"), height = r.shapeSize(3, "H");
        shape = Shape::makeCylinder(radius, height);
      } else if (kind == "sphere") {
        r.expectFields(3, "n sphere R");
        shape = Shape::makeSphere(r.shapeSize(2, "R"));
      } else {
        r.expectFields(2, 3, "n PATH [PART]");
        const std::string path = resolve(kind);
        const std::string part = r.size() == 3 ? r[2] : std::string();
        const MeshParts& parts = mesh(r, kind, path);
        try {
          (void)selectPart(parts, part, kind);
        } catch (const InputError& e) {
          r.fail(e.what());
        }
        shape = Shape::makeMesh(path, part);
      }
      addObject(r, n, std::move(shape));
    }
  }

  void finishObjects() {
    long expected = 1;
    for (auto& [n, o] : objects_) {
      if (n != expected)
        f_.fail(object_section_line_,
                fmt::format("OBJECT GEOMETRY: object {} has no geometry (objects are numbered "
                            "1..{} without gaps)",
                            expected, objects_.rbegin()->first));
      cell_.objects.push_back(std::move(o));
      ++expected;
    }
  }

  Object& objectAt(const Record& r, size_t i) {
    const long n = indexField(r, i, "object number");
    if (n > static_cast<long>(cell_.objects.size()))
      r.fail(fmt::format("object {} has no geometry (OBJECT GEOMETRY defines objects: {})", n,
                         range(cell_.objects.size())));
    return cell_.objects[static_cast<size_t>(n - 1)];
  }

  void readObjectPositions(const Section& s) {
    Seen<int> seen;
    for (const Record& r : s.records) {
      r.expectFields(7, "n x y z rz ry rx");
      Object& o = objectAt(r, 0);
      seen.add(r, o.index, fmt::format("object {}", o.index));
      o.X_SO = readPose(r, 1);
    }
  }

  void readObjectAttributes(const Section& s) {
    Seen<int> seen;
    for (const Record& r : s.records) {
      r.expectFields(2, 3, "n flat|smooth|wire|box [material]");
      Object& o = objectAt(r, 0);
      seen.add(r, o.index, fmt::format("object {}", o.index));
      o.draw = drawAttributes(r);
    }
  }

  void readObjectNames(const Section& s) {
    Seen<int> seen;
    for (const Record& r : s.records) {
      r.expectFields(2, "n NAME");
      Object& o = objectAt(r, 0);
      seen.add(r, o.index, fmt::format("object {}", o.index));
      const std::string& name = r[1];
      if (const std::string why = objectNameProblem(name); !why.empty()) r.fail(why);
      if (auto it = names_.find(name); it != names_.end())
        r.fail(fmt::format("duplicate name '{}' (object {} on line {})", clipped(name), it->second.first,
                           it->second.second));
      names_[name] = {o.index, r.line};
      o.name = name;
    }
  }

  void defaultNames() {
    for (Object& o : cell_.objects) {
      if (!o.name.empty()) continue;
      o.name = fmt::format("object{}", o.index);
      if (auto it = names_.find(o.name); it != names_.end())
        f_.fail(it->second.second,
                fmt::format("OBJECT NAMES: name '{}' is the default name of object {}, which "
                            "has no name of its own",
                            o.name, o.index));
    }
  }

  void readObjectPhysics(const Section& s) {
    Seen<int> seen;
    for (const Record& r : s.records) {
      r.expectFields(2, 6, "n fixed|free [mass KG] [friction MU]");
      Object& o = objectAt(r, 0);
      seen.add(r, o.index, fmt::format("object {}", o.index));
      if (r[1] != "fixed" && r[1] != "free")
        r.fail(fmt::format("expected fixed or free, got '{}'", clipped(r[1])));
      o.physics.fixed = r[1] == "fixed";
      std::set<std::string> given;
      for (size_t i = 2; i < r.size(); i += 2) {
        const std::string& key = r[i];
        if (key != "mass" && key != "friction")
          r.fail(fmt::format("expected mass KG or friction MU, got '{}'", clipped(key)));
        if (!given.insert(key).second) r.fail(fmt::format("duplicate '{}'", clipped(key)));
        if (i + 1 >= r.size()) r.fail(fmt::format("{}: expected a value after it", clipped(key)));
        if (key == "mass")
          o.physics.mass = r.inRange(i + 1, "mass", ranges::kMass);
        else
          o.physics.friction = r.inRange(i + 1, "friction", ranges::kFriction);
      }
    }
  }

  // ---- DEVICES, DEVICE POSITIONS (docs/devices.md) ----

  static std::string_view deviceLayout(DeviceKind k) {
    switch (k) {
      case DeviceKind::Conveyor: return "n conveyor NAME LENGTH WIDTH HEIGHT SPEED [run out N]";
      case DeviceKind::Feeder: return "n feeder NAME OBJECT every SECONDS|on out N [count K]";
      case DeviceKind::Photoeye: return "n photoeye NAME X1 Y1 Z1 X2 Y2 Z2 [in N]";
      case DeviceKind::Presence: return "n presence NAME box LX LY LZ [in N]";
      case DeviceKind::Turntable: return "n turntable NAME RADIUS HEIGHT DEGREES SECONDS [out N]";
      case DeviceKind::Stop: return "n stop NAME box LX LY LZ";
    }
    return "";
  }

  // The fields of a kind's record before its keywords (n TYPE NAME included).
  static size_t deviceFixedFields(DeviceKind k) {
    switch (k) {
      case DeviceKind::Conveyor: return 7;
      case DeviceKind::Feeder: return 4;
      case DeviceKind::Photoeye: return 9;
      case DeviceKind::Presence: return 7;
      case DeviceKind::Turntable: return 7;
      case DeviceKind::Stop: return 7;
    }
    return 0;
  }

  static Vec3 boxFields(const Record& r) {
    if (r[3] != "box") r.fail(fmt::format("{}: expected 'box', got '{}'", r[1], clipped(r[3])));
    const double lx = r.shapeSize(4, "LX"), ly = r.shapeSize(5, "LY"), lz = r.shapeSize(6, "LZ");
    return Vec3(lx, ly, lz);
  }

  // The keywords after a device's fixed fields: its wiring, and a feeder's trigger and count.
  void deviceKeywords(const Record& r, size_t first, Device& d) {
    const DeviceKind k = d.kind();
    const bool takes_in = k == DeviceKind::Photoeye || k == DeviceKind::Presence;
    const bool takes_out =
        k == DeviceKind::Conveyor || k == DeviceKind::Feeder || k == DeviceKind::Turntable;
    const bool feeder = k == DeviceKind::Feeder;
    const std::string expected =
        takes_in ? "in N"
        : feeder ? "every SECONDS, on out N or count K"
        : k == DeviceKind::Conveyor ? "run out N"
        : k == DeviceKind::Turntable ? "out N"
                                     : "nothing";
    std::set<std::string> given;
    for (size_t i = first; i < r.size();) {
      std::string key = r[i];
      // `run out N` and `on out N` are `out N` in other words.
      if ((key == "run" || key == "on") && takes_out && i + 1 < r.size() && r[i + 1] == "out")
        ++i, key = "out";
      const bool known = (key == "in" && takes_in) || (key == "out" && takes_out) ||
                         ((key == "every" || key == "count") && feeder);
      if (!known)
        r.fail(fmt::format("{}: expected {} after its {} fields, got '{}'", d.kindName(), expected,
                           first, clipped(r[i])));
      if (!given.insert(key).second) r.fail(fmt::format("{}: duplicate '{}'", d.kindName(), key));
      if (i + 1 >= r.size()) r.fail(fmt::format("{}: expected a value after it", key));
      const size_t v = i + 1;
      if (key == "in") {
        d.in_bit = static_cast<int>(r.integer(v, "input bit", 0, kDeviceBits - 1));
      } else if (key == "out") {
        d.out_bit = static_cast<int>(r.integer(v, "output bit", 0, kDeviceBits - 1));
      } else if (key == "every") {
        std::get<Feeder>(d.spec).every = r.inRange(v, "every", ranges::kFeedPeriod);
      } else {
        std::get<Feeder>(d.spec).count = r.integer(v, "count", 1, ranges::kMaxFeedCount);
      }
      i = v + 1;
    }
    if (feeder) {
      const Feeder& f = std::get<Feeder>(d.spec);
      if (f.every && d.out_bit)
        r.fail("feeder: every SECONDS and on out N are two triggers; give one");
      if (!f.every && !d.out_bit) r.fail("feeder: expected every SECONDS or on out N");
    }
  }

  void readDevices(const Section& s) {
    std::map<long, Device> devices;
    std::map<long, int> lines;
    std::map<std::string, int> names;  // name -> line
    std::map<int, std::pair<long, int>> inputs;  // bit -> device, line
    for (const Record& r : s.records) {
      if (r.size() < 3)
        r.fail(fmt::format("expected a device, n TYPE NAME fields... (TYPE conveyor, feeder, "
                           "photoeye, presence, turntable or stop), got {}",
                           plural(r.size(), "field")));
      const long n = indexField(r, 0, "device number");
      if (auto it = lines.find(n); it != lines.end())
        r.fail(fmt::format("duplicate device {} (first on line {})", n, it->second));
      const std::optional<DeviceKind> kind = valueIn(kDeviceKindNames, r[1]);
      if (!kind)
        r.fail(fmt::format(
            "expected conveyor, feeder, photoeye, presence, turntable or stop, got '{}'",
            clipped(r[1])));
      const size_t fixed = deviceFixedFields(*kind);
      if (r.size() < fixed)
        r.fail(fmt::format("expected at least {} fields ({}), got {}", fixed, deviceLayout(*kind),
                           r.size()));
      Device d;
      d.index = static_cast<int>(std::min<long>(n, INT_MAX));
      d.name = r[2];
      if (const std::string why = objectNameProblem(d.name); !why.empty()) r.fail(why);
      if (auto it = names.find(d.name); it != names.end())
        r.fail(fmt::format("duplicate device name '{}' (first on line {})", d.name, it->second));
      if (const Object* o = cell_.findObject(d.name))
        r.fail(fmt::format("name '{}' is object {}'s; a device needs a name of its own", d.name,
                           o->index));
      switch (*kind) {
        case DeviceKind::Conveyor: {
          Conveyor c;
          c.length = r.shapeSize(3, "LENGTH");
          c.width = r.shapeSize(4, "WIDTH");
          c.height = r.shapeSize(5, "HEIGHT");
          c.speed = r.inRange(6, "SPEED", ranges::kBeltSpeed);
          d.spec = c;
          break;
        }
        case DeviceKind::Feeder: {
          const Object* o = cell_.findObject(r[3]);
          if (!o) r.fail(fmt::format("feeder: no object is named '{}'", clipped(r[3])));
          if (o->physics.fixed)
            r.fail(fmt::format("feeder: object '{}' is fixed; a feeder copies a free part", o->name));
          d.spec = Feeder{o->name, std::nullopt, 0};
          break;
        }
        case DeviceKind::Photoeye: {
          Photoeye p;
          p.p1_D = Vec3(r.bounded(3, "X1"), r.bounded(4, "Y1"), r.bounded(5, "Z1"));
          p.p2_D = Vec3(r.bounded(6, "X2"), r.bounded(7, "Y2"), r.bounded(8, "Z2"));
          if ((p.p2_D - p.p1_D).norm() < 1e-6)
            r.fail("photoeye: the beam's two points are one point");
          d.spec = p;
          break;
        }
        case DeviceKind::Presence:
          d.spec = Presence{boxFields(r)};
          break;
        case DeviceKind::Turntable: {
          Turntable t;
          t.radius = r.shapeSize(3, "RADIUS");
          t.height = r.shapeSize(4, "HEIGHT");
          t.degrees = r.inRange(5, "DEGREES", ranges::kTurnAngle);
          if (t.degrees == 0) r.fail("DEGREES: a turntable must turn; got 0");
          t.seconds = r.inRange(6, "SECONDS", ranges::kTurnTime);
          d.spec = t;
          break;
        }
        case DeviceKind::Stop:
          d.spec = EndStop{boxFields(r)};
          break;
      }
      deviceKeywords(r, fixed, d);
      if (d.in_bit) {
        auto [it, fresh] = inputs.emplace(*d.in_bit, std::make_pair(n, r.line));
        if (!fresh)
          r.fail(fmt::format("input bit {} is already device {}'s (line {}); one device sets a bit",
                             *d.in_bit, it->second.first, it->second.second));
      }
      names[d.name] = r.line;
      lines[n] = r.line;
      devices.emplace(n, std::move(d));
    }
    long expected = 1;
    for (auto& [n, d] : devices) {
      if (n != expected)
        f_.fail(s.line, fmt::format("DEVICES: device {} is missing (devices are numbered 1..{} "
                                    "without gaps)",
                                    expected, devices.rbegin()->first));
      cell_.devices.push_back(std::move(d));
      ++expected;
    }
  }

  void readDevicePositions(const Section& s) {
    Seen<long> seen;
    for (const Record& r : s.records) {
      r.expectFields(7, "n x y z rz ry rx");
      const long n = indexField(r, 0, "device number");
      if (n > static_cast<long>(cell_.devices.size()))
        r.fail(fmt::format("device {} is not in DEVICES (devices: {})", n,
                           range(cell_.devices.size())));
      seen.add(r, n, fmt::format("device {}", n));
      cell_.devices[static_cast<size_t>(n - 1)].X_SD = readPose(r, 1);
    }
  }

  // ---- FLOOR, CHECKS ----

  void readFloor(const Section& s) {
    if (s.records.empty()) f_.fail(s.line, "FLOOR: expected a height Z or 'off'");
    const Record& r = s.records[0];
    r.expectFields(1, "Z or off");
    if (r[0] == "off")
      cell_.floor_z.reset();
    else
      cell_.floor_z = r.bounded(0, "Z");
    if (s.records.size() > 1) s.records[1].fail("expected one record (Z or off)");
  }

  void readChecks(const Section& s) {
    CheckSettings& c = cell_.checks;
    Seen<std::string> seen;
    for (const Record& r : s.records) {
      const std::string& key = r[0];
      if (key == "clearance") {
        r.expectFields(2, "clearance MM");
        c.clearance = r.inRange(1, "clearance", ranges::kClearance);
      } else if (key == "tolerance") {
        r.expectFields(2, "tolerance MM");
        c.tolerance = r.inRange(1, "tolerance", ranges::kTolerance);
      } else if (key == "grasp_tolerance") {
        r.expectFields(2, "grasp_tolerance MM");
        c.grasp_tolerance = r.inRange(1, "grasp_tolerance", ranges::kGraspTolerance);
      } else if (key == "settle") {
        r.expectFields(3, "settle MM DEG");
        c.settle_mm = r.inRange(1, "settle MM", ranges::kSettleDistance);
        c.settle_deg = r.inRange(2, "settle DEG", ranges::kSettleAngle);
      } else if (key == "tip") {
        r.expectFields(2, "tip DEG");
        c.tip_deg = r.bounded(1, "tip");
        if (!(c.tip_deg > 0 && c.tip_deg <= 180))
          r.fail(fmt::format("tip: expected degrees in (0, 180], got {}", clipped(r[1])));
      } else if (key == "physics") {
        r.expectFields(2, "physics on|off");
        if (r[1] != "on" && r[1] != "off")
          r.fail(fmt::format("physics: expected on or off, got '{}'", clipped(r[1])));
        c.physics = r[1] == "on";
      } else if (key == "allow") {
        r.expectFields(3, "allow A B");
        c.allow.emplace_back(r[1], r[2]);
        continue;  // any number of pairs
      } else {
        r.fail(
            fmt::format("expected clearance, tolerance, grasp_tolerance, settle, tip, physics "
                        "or allow, got '{}'",
                        clipped(key)));
      }
      seen.add(r, key, fmt::format("'{}'", clipped(key)));
    }
  }

  SectionFile f_;
  std::string base_dir_;
  const ModelLoader& load_model_;
  Cell cell_;
  std::map<std::string, MeshParts> meshes_;
  std::map<long, RobotInstance> robots_;
  std::map<long, int> robot_lines_;
  int robot_section_line_ = 0;
  std::map<long, Object> objects_;
  std::map<long, int> object_lines_;
  int object_section_line_ = 0;
  std::map<std::string, std::pair<int, int>> names_;  ///< name -> object, line
  const Section* devices_section_ = nullptr;
  const Section* device_positions_section_ = nullptr;
};

// ---- writing ----

// An angle computed from a rotation matrix, snapped to 1e-9 degree so that reading the file
// and writing it again gives the same text (90, not 89.99999999999999).
std::string angle(double deg) {
  return formatNumber(std::round(deg * 1e9) / 1e9);
}

// A value in degrees written in tenths of a degree, with digits enough that reading it back
// (and dividing by ten) gives the same value.
std::string tenths(double deg) {
  double t = deg * 10;
  for (int step = 0; step < 4; ++step) {
    const std::string s = formatNumber(t);
    if (*parseDouble(s) / 10 == deg) return s;
    t = std::nextafter(t, *parseDouble(s) / 10 < deg ? HUGE_VAL : -HUGE_VAL);
  }
  return formatNumber(deg * 10);
}

std::string poseText(const Pose& X) {
  const XyzRzyx p = xyzRzyxFromPose(X);
  return fmt::format("{} {} {} {} {} {}", formatNumber(p.x), formatNumber(p.y), formatNumber(p.z),
                     angle(p.r.rz), angle(p.r.ry), angle(p.r.rx));
}

std::string num(double v) {
  return formatNumber(v);
}

std::string vec(const Vec3& v) {
  return fmt::format("{} {} {}", num(v.x()), num(v.y()), num(v.z()));
}

// A word a record can carry: no white space, no comment sign.
const std::string& word(const std::string& s, std::string_view what) {
  if (s.empty() || std::any_of(s.begin(), s.end(), [](char c) {
        return std::isspace(static_cast<unsigned char>(c)) || c == '#';
      }))
    throw std::invalid_argument(
        fmt::format("writeCell: {} '{}' cannot be written as one field", what, s));
  return s;
}

class CellWriter {
 public:
  explicit CellWriter(const Cell& cell) : cell_(cell) {}

  std::string write() {
    writeView();
    writeRobotModels();
    writeRobotGeometry();
    writeObjectGeometry();
    writeRobotPositions();
    writeObjectPositions();
    writeRobotAttributes();
    writeObjectAttributes();
    writeObjectNames();
    writeObjectPhysics();
    writeDevices();
    section("FLOOR");
    line(cell_.floor_z ? num(*cell_.floor_z) : "off");
    writeChecks();
    return out_;
  }

 private:
  void section(const std::string& header) {
    if (!out_.empty()) out_ += "\n";
    out_ += header + "\n";
  }
  void line(const std::string& text) { out_ += text + "\n"; }

  // A path as the file writes it: relative to the cell's folder where it can be.
  std::string relative(const std::string& path) const {
    std::string out = path;
    if (!cell_.base_dir.empty()) {
      const fs::path p(path), base(cell_.base_dir);
      if (p.is_absolute() == base.is_absolute()) {
        const fs::path rel = p.lexically_relative(base);
        if (!rel.empty()) out = rel.string();
      }
    }
    return word(out, "path");
  }

  static std::string draw(const DrawAttributes& d) {
    return d.material > 0 ? fmt::format("{} {}", d.mode, d.material) : d.mode;
  }

  void writeView() {
    for (const Camera& c : cell_.cameras) {
      section(fmt::format("CAMERA {}", c.index));
      line(fmt::format("fovy {}", tenths(c.fovy)));
      line(fmt::format("aspect {}", num(c.aspect)));
      line(fmt::format("clip {} {}", num(c.clip_near), num(c.clip_far)));
      line(fmt::format("polar {} {} {} {}", num(c.distance), tenths(c.azimuth), tenths(c.incidence),
                       tenths(c.twist)));
      line(fmt::format("lookat {}", vec(c.lookat)));
    }
    for (const Light& l : cell_.lights) {
      section(fmt::format("LIGHT {}", l.index));
      line(l.on ? "on" : "off");
      line(fmt::format("{}  {}  {} {} {} {}", vec(l.color), vec(l.ambient), num(l.position.x()),
                       num(l.position.y()), num(l.position.z()), num(l.position.w())));
    }
    if (!cell_.materials.empty()) {
      section("MATERIALS");
      for (const Material& m : cell_.materials)
        line(fmt::format("{} {}  {}  {}  {}", m.index, vec(m.ambient), vec(m.diffuse),
                         vec(m.specular), num(m.shininess)));
    }
    if (cell_.has_bgcolor) {
      section("BGCOLOR");
      if (cell_.bgcolor) line(vec(*cell_.bgcolor));
    }
  }

  void writeRobotModels() {
    if (cell_.robots.empty()) return;
    section("ROBOT MODELS");
    for (size_t i = 0; i < cell_.robots.size(); ++i)
      line(fmt::format("{} {}", i + 1, word(cell_.robots[i].model_name, "model name")));
  }

  void writeRobotGeometry() {
    const auto& robots = cell_.robots;
    if (std::none_of(robots.begin(), robots.end(),
                     [](const RobotInstance& r) { return !r.geometry.empty(); }))
      return;
    section("ROBOT GEOMETRY");
    for (size_t i = 0; i < robots.size(); ++i)
      if (!robots[i].geometry.empty())
        line(fmt::format("{} {}", i + 1, relative(robots[i].geometry)));
  }

  void writeObjectGeometry() {
    if (cell_.objects.empty()) return;
    section("OBJECT GEOMETRY");
    for (size_t i = 0; i < cell_.objects.size(); ++i) {
      const Shape& s = cell_.objects[i].shape;
      if (s.kind != Shape::Kind::Mesh)
        line(fmt::format("{} {}", i + 1, s.describe()));
      else if (s.mesh_part.empty())
        line(fmt::format("{} {}", i + 1, relative(s.mesh_path)));
      else
        line(fmt::format("{} {} {}", i + 1, relative(s.mesh_path), word(s.mesh_part, "part")));
    }
  }

  void writeRobotPositions() {
    if (cell_.robots.empty()) return;
    section("ROBOT POSITIONS");
    for (size_t i = 0; i < cell_.robots.size(); ++i) {
      const RobotInstance& r = cell_.robots[i];
      line(fmt::format("{} BS {}", i + 1, poseText(r.X_SB)));
      if (r.tool_given) line(fmt::format("{} TW {}", i + 1, poseText(r.X_WT)));
    }
  }

  void writeObjectPositions() {
    if (cell_.objects.empty()) return;
    section("OBJECT POSITIONS");
    for (size_t i = 0; i < cell_.objects.size(); ++i)
      line(fmt::format("{} {}", i + 1, poseText(cell_.objects[i].X_SO)));
  }

  void writeRobotAttributes() {
    if (cell_.robot_draw.empty()) return;
    section("ROBOT ATTRIBUTES");
    for (size_t k = 0; k < cell_.robot_draw.size(); ++k)
      line(fmt::format("{} {}", k + 1, draw(cell_.robot_draw[k])));
  }

  void writeObjectAttributes() {
    const auto& objects = cell_.objects;
    if (std::none_of(objects.begin(), objects.end(), [](const Object& o) { return o.draw; }))
      return;
    section("OBJECT ATTRIBUTES");
    for (size_t i = 0; i < objects.size(); ++i)
      if (objects[i].draw) line(fmt::format("{} {}", i + 1, draw(*objects[i].draw)));
  }

  void writeObjectNames() {
    std::vector<std::string> names;  // only those that differ from the default
    for (size_t i = 0; i < cell_.objects.size(); ++i)
      if (cell_.objects[i].name != fmt::format("object{}", i + 1)) {
        if (!validObjectName(cell_.objects[i].name))
          throw std::invalid_argument(
              fmt::format("writeCell: {}", objectNameProblem(cell_.objects[i].name)));
        names.push_back(fmt::format("{} {}", i + 1, cell_.objects[i].name));
      }
    if (names.empty()) return;
    section("OBJECT NAMES");
    for (const std::string& n : names) line(n);
  }

  void writeObjectPhysics() {
    std::vector<std::string> records;  // only those that differ from the default
    for (size_t i = 0; i < cell_.objects.size(); ++i) {
      const ObjectPhysics& p = cell_.objects[i].physics;
      if (!p.fixed && !p.mass && !p.friction) continue;
      std::string rec = fmt::format("{} {}", i + 1, p.fixed ? "fixed" : "free");
      if (p.mass) rec += " mass " + num(*p.mass);
      if (p.friction) rec += " friction " + num(*p.friction);
      records.push_back(rec);
    }
    if (records.empty()) return;
    section("OBJECT PHYSICS");
    for (const std::string& r : records) line(r);
  }

  void writeDevices() {
    if (cell_.devices.empty()) return;
    section("DEVICES");
    for (size_t i = 0; i < cell_.devices.size(); ++i) {
      const Device& d = cell_.devices[i];
      if (!validObjectName(d.name))
        throw std::invalid_argument(fmt::format("writeCell: {}", objectNameProblem(d.name)));
      if (const auto* f = std::get_if<Feeder>(&d.spec)) (void)word(f->object, "feeder object");
      line(fmt::format("{} {} {} {}", i + 1, d.kindName(), d.name, deviceFieldsText(d)));
    }
    section("DEVICE POSITIONS");
    for (size_t i = 0; i < cell_.devices.size(); ++i)
      line(fmt::format("{} {}", i + 1, poseText(cell_.devices[i].X_SD)));
  }

  void writeChecks() {
    const CheckSettings& c = cell_.checks;
    section("CHECKS");
    line(fmt::format("clearance {}", num(c.clearance)));
    line(fmt::format("tolerance {}", num(c.tolerance)));
    line(fmt::format("grasp_tolerance {}", num(c.grasp_tolerance)));
    line(fmt::format("settle {} {}", num(c.settle_mm), num(c.settle_deg)));
    line(fmt::format("tip {}", num(c.tip_deg)));
    line(fmt::format("physics {}", c.physics ? "on" : "off"));
    for (const auto& [a, b] : c.allow)
      line(fmt::format("allow {} {}", word(a, "allow pattern"), word(b, "allow pattern")));
  }

  const Cell& cell_;
  std::string out_;
};

}  // namespace

Cell parseCell(std::string_view text, const std::string& display_name, const std::string& base_dir,
               const ModelLoader& load_model) {
  return CellReader(text, display_name, base_dir, load_model).read();
}

Cell loadCell(const std::string& path, const ModelLoader& load_model) {
  const std::string text = readTextFile(path);
  return parseCell(text, path, fs::path(path).parent_path().string(), load_model);
}

std::string writeCell(const Cell& cell) {
  return CellWriter(cell).write();
}

}  // namespace olp
