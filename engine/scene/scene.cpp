#include "engine/scene/scene.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

#include "engine/geometry/mesh.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/scene/chart.hpp"

namespace olp::scene {
namespace {

using nlohmann::json;

/// Frames: a cycle time this close below a whole number of frames still ends on that frame.
constexpr double kFrameSlack = 1e-9;
/// s: frame times closer than this are one frame.
constexpr double kSameFrame = 1e-6;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// A pose as the 7 numbers the timeline holds: x y z (mm), then the unit quaternion
// qx qy qz qw of its rotation.
std::array<double, 7> poseNumbers(const Pose& X) {
  const Eigen::Quaterniond q(X.rotation());
  const Vec3 p = X.translation();
  return {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
}

// A mesh as base64 float32 vertices and uint32 triangles.
json meshJson(const TriangleMesh& m) {
  std::vector<float> v;
  v.reserve(m.vertices.size() * 3);
  for (const Vec3& p : m.vertices)
    for (int k = 0; k < 3; ++k) v.push_back(static_cast<float>(p[k]));
  std::vector<uint32_t> tri;
  tri.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) tri.push_back(static_cast<uint32_t>(t[k]));
  return {{"type", "mesh"},
          {"vertex_count", m.vertices.size()},
          {"triangle_count", m.triangles.size()},
          {"vertices", base64(v.data(), v.size() * sizeof(float))},
          {"triangles", base64(tri.data(), tri.size() * sizeof(uint32_t))}};
}

// The shape of a body in its own frame (a primitive's frame is the centre of its bottom face,
// z up): primitives by their parameters, meshes as base64 float32 vertices and uint32
// triangles.
json shapeJson(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::Box:
      return {{"type", "box"}, {"size", vec(s.box)}};
    case Shape::Kind::Cylinder:
      return {{"type", "cylinder"}, {"radius", s.radius}, {"height", s.height}};
    case Shape::Kind::Sphere:
      return {{"type", "sphere"}, {"radius", s.radius}};
    case Shape::Kind::Mesh:
      break;
  }
  return meshJson(shapeMesh(s));
}

json drawJson(const std::optional<DrawAttributes>& d) {
  if (!d) return {{"mode", "flat"}, {"material", nullptr}};
  return {{"mode", d->mode}, {"material", d->material > 0 ? json(d->material) : json(nullptr)}};
}

// Where every body is at one moment: robot link pieces by forward kinematics with the
// gripper's opening, objects where the motion has them.
struct BodyRef {
  int robot = -1, link = -1, object = -1;
};

Pose bodyPose(const Cell& cell, const BodyRef& b, const State& st) {
  if (b.robot >= 0) {
    const RobotState& rs = st.robots[static_cast<size_t>(b.robot)];
    return geometryPose(
        cell.robots[static_cast<size_t>(b.robot)].model.links[static_cast<size_t>(b.link)],
        rs.frames, rs.grip);
  }
  return st.X_SO[static_cast<size_t>(b.object)];
}

json cameraJson(const Camera& c) {
  // The eye as GL's polarview places it (thesis appendix A): the view transform is
  // T(0, 0, -distance) Rz(-twist) Rx(-incidence) Rz(-azimuth) about the look-at point, so the
  // eye and the view's up direction are Rz(azimuth) Rx(incidence) Rz(twist) applied to
  // (0, 0, distance) and to (0, 1, 0).
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(deg2rad(c.azimuth), Vec3::UnitZ()) *
       Eigen::AngleAxisd(deg2rad(c.incidence), Vec3::UnitX()) *
       Eigen::AngleAxisd(deg2rad(c.twist), Vec3::UnitZ()))
          .toRotationMatrix();
  const Vec3 eye = c.lookat + R * Vec3(0, 0, c.distance);
  const Vec3 up = R * Vec3::UnitY();
  return {{"index", c.index},       {"fovy", c.fovy},         {"aspect", c.aspect},
          {"near", c.clip_near},    {"far", c.clip_far},      {"eye", vec(eye)},
          {"target", vec(c.lookat)}, {"up", vec(up)},
          {"polar", {c.distance, c.azimuth, c.incidence, c.twist}}};
}

}  // namespace

std::vector<double> frameTimes(double cycle_time, double fps, std::vector<double> extra) {
  if (!(fps > 0)) throw std::invalid_argument("scene: fps must be positive");
  const double T = std::max(0.0, cycle_time);
  std::vector<double> ts;
  const auto n = static_cast<long>(std::floor(T * fps + kFrameSlack));
  ts.reserve(static_cast<size_t>(n) + 2 + extra.size());
  for (long k = 0; k <= n; ++k) ts.push_back(static_cast<double>(k) / fps);
  ts.push_back(T);
  for (double t : extra)
    if (std::isfinite(t)) ts.push_back(std::clamp(t, 0.0, T));
  std::sort(ts.begin(), ts.end());
  std::vector<double> out;
  for (double t : ts)
    if (out.empty() || t - out.back() >= kSameFrame) out.push_back(t);
  return out;
}

namespace {

// What every document starts with: the files, the background, the materials, cameras and
// lights of the cell.
json cellHeader(const Cell& cell, const SceneOptions& o) {
  json doc;
  doc["format"] = "olp-scene";
  doc["version"] = 1;
  doc["units"] = "mm";
  doc["cell_file"] = o.cell_name;
  doc["program_file"] = o.program_name;
  doc["background"] = cell.bgcolor ? vec(*cell.bgcolor) : json(nullptr);

  json materials = json::array();
  for (const Material& m : cell.materials)
    materials.push_back({{"index", m.index},
                         {"ambient", vec(m.ambient)},
                         {"diffuse", vec(m.diffuse)},
                         {"specular", vec(m.specular)},
                         {"shininess", m.shininess}});
  doc["materials"] = materials;
  json cameras = json::array();
  for (const Camera& c : cell.cameras) cameras.push_back(cameraJson(c));
  doc["cameras"] = cameras;
  json lights = json::array();
  for (const Light& l : cell.lights)
    lights.push_back({{"index", l.index},
                      {"on", l.on},
                      {"color", vec(l.color)},
                      {"ambient", vec(l.ambient)},
                      {"position", {l.position[0], l.position[1], l.position[2], l.position[3]}}});
  doc["lights"] = lights;
  return doc;
}

// What the robots look like, shared by every body and frame: the meshes of their VISUAL
// pieces, each once, and the materials of the pieces.
struct Looks {
  json meshes = json::array();
  json materials = json::array();
  std::map<std::string, size_t> mesh_index;  ///< by the mesh's file and part
  std::map<std::string, size_t> material_index;

  size_t mesh(const VisualPiece& v) {
    auto [it, added] =
        mesh_index.emplace(v.shape.mesh_path + "\n" + v.shape.mesh_part, meshes.size());
    if (added) {
      json j = meshJson(*v.mesh);
      j.erase("type");
      meshes.push_back(j);
    }
    return it->second;
  }
  size_t material(const VisualMaterial& m) {
    const json j = {{"name", m.name}, {"color", vec(m.color)}, {"roughness", m.roughness}};
    auto [it, added] = material_index.emplace(j.dump(), materials.size());
    if (added) materials.push_back(j);
    return it->second;
  }
};

// The visual pieces of link k in the frame of its geometry (the body's frame); null when it
// has none (it is drawn as its shape).
json visualJson(const RobotModel& m, size_t k, Looks& looks) {
  json pieces = json::array();
  const Pose X_GF = m.links[k].X_FG.inverse();
  for (const VisualPiece& v : m.visuals) {
    if (v.link != static_cast<int>(k)) continue;
    const json shape = v.mesh ? json{{"type", "mesh"}, {"mesh", looks.mesh(v)}} : shapeJson(v.shape);
    pieces.push_back({{"shape", shape},
                      {"pose", poseNumbers(X_GF * v.X_FV)},
                      {"look", looks.material(m.materials[static_cast<size_t>(v.material)])}});
  }
  return pieces.empty() ? json(nullptr) : pieces;
}

// The bodies, in the collision world's order and with its names: each robot's link pieces,
// the objects (the floor comes after them, floorJson). Their poses are set by the caller.
json bodiesJson(const Cell& cell, std::vector<BodyRef>& refs, Looks& looks) {
  json bodies = json::array();
  for (size_t r = 0; r < cell.robots.size(); ++r) {
    const RobotModel& m = cell.robots[r].model;
    for (size_t k = 0; k < m.links.size(); ++k) {
      const LinkGeometry& g = m.links[k];
      json b = {{"name", m.bodyName(g)},
                {"kind", g.slide != 0 ? "finger" : "link"},
                {"robot", r + 1},
                {"fixed", g.frame == 0},
                {"shape", shapeJson(g.shape)},
                {"visual", visualJson(m, k, looks)}};
      b.update(drawJson(k < cell.robot_draw.size() ? std::optional(cell.robot_draw[k])
                                                   : std::nullopt));
      bodies.push_back(b);
      refs.push_back({static_cast<int>(r), static_cast<int>(k), -1});
    }
  }
  for (size_t i = 0; i < cell.objects.size(); ++i) {
    const Object& ob = cell.objects[i];
    json b = {{"name", ob.name},
              {"kind", "object"},
              {"fixed", ob.physics.fixed},
              {"shape", shapeJson(ob.shape)}};
    b.update(drawJson(ob.draw));
    bodies.push_back(b);
    refs.push_back({-1, -1, static_cast<int>(i)});
  }
  return bodies;
}

void addFloor(const Cell& cell, json& bodies) {
  if (cell.floor_z)
    bodies.push_back({{"name", "floor"},
                      {"kind", "floor"},
                      {"fixed", true},
                      {"shape", {{"type", "plane"}}},
                      {"mode", "flat"},
                      {"material", nullptr},
                      {"pose", {0.0, 0.0, *cell.floor_z, 0.0, 0.0, 0.0, 1.0}}});
}

// The clearance chart's axes (chart.hpp), rounded as the report rounds times: the scrubber
// draws these, the report's SVG the same.
json chartJson(double cycle_time, const Report* report, const std::vector<vet::CurveSample>& curve) {
  const ChartAxes a = clearanceAxes(cycle_time, report, curve);
  auto rounded = [](const std::vector<double>& v) {
    json out = json::array();
    for (double x : v) out.push_back(std::round(x * 1e6) / 1e6);
    return out;
  };
  json chart = {{"t_end", a.t_end}, {"time_ticks", rounded(a.time_ticks)}};
  if (report) {
    chart["ylo"] = a.ylo;
    chart["yhi"] = a.yhi;
    chart["value_ticks"] = rounded(a.value_ticks);
  }
  return chart;
}

}  // namespace

json stateDocument(const Cell& cell, const State& st, const SceneOptions& o) {
  json doc = cellHeader(cell, o);
  std::vector<BodyRef> refs;
  Looks looks;
  json bodies = bodiesJson(cell, refs, looks);
  doc["meshes"] = looks.meshes;
  doc["looks"] = looks.materials;
  for (size_t i = 0; i < refs.size(); ++i) bodies[i]["pose"] = poseNumbers(bodyPose(cell, refs[i], st));
  addFloor(cell, bodies);
  doc["bodies"] = bodies;
  const Vec3 tp = st.robots.empty() ? Vec3(Vec3::Zero()) : Vec3(st.robots[0].frames.X_ST.translation());
  const std::array<float, 3> tool = {static_cast<float>(tp.x()), static_cast<float>(tp.y()),
                                     static_cast<float>(tp.z())};
  json timeline;
  timeline["duration"] = 0.0;
  timeline["fps"] = o.fps;
  timeline["frames"] = 1;
  timeline["times"] = {0.0};
  timeline["pose_encoding"] =
      "base64 float32 little-endian, x y z qx qy qz qw per frame from frame `first` on";
  timeline["tracks"] = json::array();
  timeline["tool"] = base64(tool.data(), sizeof tool);
  doc["timeline"] = timeline;
  doc["program"] = {{"points", json::array()}, {"segments", json::array()}, {"holds", json::array()}};
  doc["report"] = nullptr;
  doc["curve"] = nullptr;
  doc["chart"] = chartJson(0, nullptr, {});
  return doc;
}

namespace {

// The timeline's poses at `times`: each body's first pose into `bodies`, and a track for a
// body that moves, of the frames from the last one where it still stands as at the start to
// the first one from which it stays as at the end: a part that the hand carries for a few
// seconds of a long cycle keeps a few seconds of poses.
json timelineJson(const Cell& cell, const Motion& motion, const std::vector<BodyRef>& refs,
                  const std::vector<double>& times, const SceneOptions& o, json& bodies) {
  std::vector<std::vector<std::array<double, 7>>> poses(refs.size());
  std::vector<float> tool;
  tool.reserve(times.size() * 3);
  for (size_t f = 0; f < times.size(); ++f) {
    const State st = motion.stateAt(times[f]);
    for (size_t i = 0; i < refs.size(); ++i)
      poses[i].push_back(poseNumbers(bodyPose(cell, refs[i], st)));
    const Vec3 tp = st.robots.empty() ? Vec3(Vec3::Zero()) : Vec3(st.robots[0].frames.X_ST.translation());
    for (int k = 0; k < 3; ++k) tool.push_back(static_cast<float>(tp[k]));
  }
  json tracks = json::array();
  for (size_t i = 0; i < refs.size(); ++i) {
    const auto& p = poses[i];
    bodies[i]["pose"] = p.front();
    size_t first = 0, last = p.size() - 1;
    while (first < last && p[first + 1] == p.front()) ++first;
    while (last > first && p[last - 1] == p.back()) --last;
    if (first == last) continue;  // never moves
    std::vector<float> v;
    v.reserve((last - first + 1) * 7);
    for (size_t f = first; f <= last; ++f)
      for (double x : p[f]) v.push_back(static_cast<float>(x));
    bodies[i]["track"] = tracks.size();
    tracks.push_back({{"body", i},
                      {"first", first},
                      {"count", last - first + 1},
                      {"poses", base64(v.data(), v.size() * sizeof(float))}});
  }
  json timeline;
  timeline["duration"] = motion.path().cycleTime();
  timeline["fps"] = o.fps;
  timeline["frames"] = times.size();
  timeline["times"] = times;
  timeline["pose_encoding"] =
      "base64 float32 little-endian, x y z qx qy qz qw per frame from frame `first` on";
  timeline["tracks"] = tracks;
  timeline["tool"] = base64(tool.data(), tool.size() * sizeof(float));
  return timeline;
}

// The program: its points where the tool is when it arrives, its segments and its holds.
json programJson(const Cell& cell, const Motion& motion) {
  const Path& path = motion.path();
  json points = json::array();
  const Program& prog = motion.program();
  for (int k = 0; k < path.pointCount(); ++k) {
    const double t = path.arrivalTime(k);
    const ProgramPoint& p = prog.points[static_cast<size_t>(k)];
    points.push_back({{"number", p.number},
                      {"via", p.via},
                      {"t", t},
                      {"position", vec(motion.toolPose(t).translation())}});
  }
  json segments = json::array();
  for (const PathSegment& s : path.segments()) {
    json seg = {{"index", s.index},
                {"from_point", s.from_point},
                {"to_point", s.to_point},
                {"t_start", s.t_start},
                {"t_end", s.t_end()}};
    // A program run from robot code: the line and command of the move that ends the segment.
    if (const auto k = static_cast<size_t>(s.to_point - 1); k < prog.commands.size()) {
      seg["line"] = prog.lines[k];
      seg["command"] = prog.commands[k];
    }
    segments.push_back(std::move(seg));
  }
  json holds = json::array();
  for (const Hold& h : motion.holds())
    holds.push_back({{"object", cell.objects[static_cast<size_t>(h.object)].name},
                     {"t_grasp", h.t_grasp},
                     {"t_release", std::isfinite(h.t_release) ? json(h.t_release) : json(nullptr)}});
  return {{"points", points}, {"segments", segments}, {"holds", holds}};
}

// The report's verdict, settings and outcomes; its findings as the JSON report writes them.
json reportSummaryJson(const Report& r, const json& findings) {
  json grasps = json::array();
  for (const GraspOutcome& g : r.grasps)
    grasps.push_back({{"point", g.point}, {"object", g.object}, {"ok", g.ok}});
  json placements = json::array();
  for (const PlacementOutcome& p : r.placements)
    placements.push_back({{"point", p.point}, {"object", p.object}, {"ok", p.ok},
                          {"drift", p.drift}, {"tilt", p.tilt}});
  return {{"verdict", r.verdict()},   {"clearance", r.clearance}, {"tolerance", r.tolerance},
          {"physics", r.physics},     {"findings", findings},     {"grasps", grasps},
          {"placements", placements}};
}

// The curve thinned for the scrubber: per stretch of time the smallest distance; a stretch the
// curve skips (no pair within reach) stays a gap.
json curveJson(const std::vector<vet::CurveSample>& c, double T, int samples) {
  const int n = std::max(1, samples);
  std::vector<size_t> keep;
  long bucket = -1;
  for (size_t i = 0; i < c.size(); ++i) {
    const long b = T > 0 ? std::min<long>(n - 1, static_cast<long>(c[i].t / T * n)) : 0;
    if (b != bucket || keep.empty()) {
      keep.push_back(i);
      bucket = b;
    } else if (c[i].distance < c[keep.back()].distance) {
      keep.back() = i;
    }
  }
  json t = json::array(), d = json::array(), pair = json::array(), pairs = json::array();
  std::map<std::array<std::string, 2>, int> index;
  for (size_t i : keep) {
    t.push_back(std::round(c[i].t * 1e6) / 1e6);
    d.push_back(std::isfinite(c[i].distance) ? json(std::round(c[i].distance * 1e4) / 1e4)
                                              : json(nullptr));
    if (c[i].bodies[0].empty()) {
      pair.push_back(-1);
      continue;
    }
    auto [it, added] = index.emplace(c[i].bodies, static_cast<int>(index.size()));
    if (added) pairs.push_back(c[i].bodies);
    pair.push_back(it->second);
  }
  return {{"t", t}, {"distance", d}, {"pairs", pairs}, {"pair", pair}};
}

}  // namespace

json sceneDocument(const Cell& cell, const Motion& motion, const SceneOptions& o) {
  const double T = motion.path().cycleTime();
  json doc = cellHeader(cell, o);
  std::vector<BodyRef> refs;
  Looks looks;
  json bodies = bodiesJson(cell, refs, looks);
  doc["meshes"] = looks.meshes;
  doc["looks"] = looks.materials;
  json findings = json::array();
  if (o.report)
    for (const Finding& f : o.report->findings) findings.push_back(findingJson(f));

  // The frames: at the rate asked for, plus the moments that must be seen exactly: each
  // finding's worst moment as the document writes it, each grasp and release.
  std::vector<double> extra;
  for (const json& f : findings) extra.push_back(f["t_worst"].get<double>());
  for (const Hold& h : motion.holds()) extra.insert(extra.end(), {h.t_grasp, h.t_release});
  doc["timeline"] = timelineJson(cell, motion, refs, frameTimes(T, o.fps, extra), o, bodies);
  addFloor(cell, bodies);
  doc["bodies"] = bodies;
  doc["program"] = programJson(cell, motion);
  doc["report"] = o.report ? reportSummaryJson(*o.report, findings) : json(nullptr);
  const bool curve = o.curve && !o.curve->empty();
  doc["curve"] = curve ? curveJson(*o.curve, T, o.curve_samples) : json(nullptr);
  doc["chart"] = chartJson(T, o.report, curve ? *o.curve : std::vector<vet::CurveSample>{});
  return doc;
}

std::string base64(const void* bytes, size_t size) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(bytes);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (size_t i = 0; i < size; i += 3) {
    const unsigned v = (unsigned(p[i]) << 16) | (i + 1 < size ? unsigned(p[i + 1]) << 8 : 0u) |
                       (i + 2 < size ? unsigned(p[i + 2]) : 0u);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < size ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[v & 63] : '=';
  }
  return out;
}

std::vector<unsigned char> unbase64(const std::string& text) {
  auto digit = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  if (text.size() % 4 != 0) throw std::invalid_argument("base64: length not a multiple of 4");
  std::vector<unsigned char> out;
  for (size_t i = 0; i < text.size(); i += 4) {
    int d[4];
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + static_cast<size_t>(k)];
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        d[k] = 0, ++pad;
        continue;
      }
      if (pad > 0 || (d[k] = digit(c)) < 0) throw std::invalid_argument("base64: bad character");
    }
    const unsigned v = (unsigned(d[0]) << 18) | (unsigned(d[1]) << 12) | (unsigned(d[2]) << 6) |
                       unsigned(d[3]);
    out.push_back(static_cast<unsigned char>(v >> 16));
    if (pad < 2) out.push_back(static_cast<unsigned char>((v >> 8) & 255));
    if (pad < 1) out.push_back(static_cast<unsigned char>(v & 255));
  }
  return out;
}

}  // namespace olp::scene
