// The scene document against the engine: every pose of every frame is the engine's pose at
// that moment (Motion::stateAt, then forward kinematics here), a released part lies where
// physics settled it, the frames include each finding's worst moment, meshes carry their
// vertices and triangles, and the cameras sit where GL's polarview puts them.

#include "engine/scene/chart.hpp"
#include "engine/scene/scene.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstring>

#include "engine/geometry/mesh.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/path/path.hpp"
#include "engine/physics/physics.hpp"
#include "engine/robot/kinematics.hpp"
#include "geometry/temp_dir.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using nlohmann::json;

// A block picked from the table and let go 15 mm above it, beside a fixed mesh wedge.
constexpr const char* kCell = R"(CAMERA 1
fovy 400
aspect 1.5
clip 100.0 3000.0
polar 1500.0 450 600 0
lookat 0.0 250.0 100.0
LIGHT 1
on
.8 .8 .8  .1 .1 .1  1. 1. 1. 0.
MATERIALS
1 .1 .1 .1  .6 .6 .6  .5 .5 .5  10
ROBOT MODELS
1 RVM1
ROBOT POSITIONS
1 BS 0.0 0.0 0.0 90.0 0.0 0.0
OBJECT GEOMETRY
1 box 600 500 20
2 box 30 30 30
3 wedge.byu
OBJECT NAMES
1 table
2 block
3 wedge
OBJECT PHYSICS
1 fixed
2 free
3 fixed
OBJECT POSITIONS
1 0 250 -20 0 0 0
2 -120 280 0 0 0 0
3 200 200 0 30 0 0
OBJECT ATTRIBUTES
1 flat 1
3 wire
FLOOR
-20
)";

// A triangular prism: 6 vertices, 8 triangles.
constexpr const char* kWedge = R"(1 6 8 24
1 8
0 0 0  40 0 0  0 40 0  0 0 20  40 0 20  0 40 20
1 3 -2
4 5 -6
1 2 -5
1 5 -4
2 3 -6
2 6 -5
3 1 -4
3 4 -6
)";

constexpr const char* kProgram = R"(JOINT ANGLES
   1   1   0     7     1    0.000000   37.563866  -88.036519   50.472653    0.000000    0.000000   60.0
   2   2   0     7     1   23.198591   26.597594  -86.146820   59.549226   23.198591    0.000000   60.0
   3   3   0     3     0   23.198591    9.899371  -78.509819   68.610447   23.198591    0.000000   60.0
   4   4   0     3     0   23.198591    9.899371  -78.509819   68.610447   23.198591    0.000000   30.0
   5   5   0     3     0   23.198591   26.597594  -86.146820   59.549226   23.198591    0.000000   30.0
   6   6   0     7     1  -23.198591   26.597594  -86.146820   59.549226  -23.198591    0.000000   30.0
   7   7   0     3     0  -23.198591   20.000000  -83.000000   63.000000  -23.198591    0.000000   30.0
   8   8   0     3     0  -23.198591   20.000000  -83.000000   63.000000  -23.198591    0.000000   60.0
   9   9   0     3     0  -23.198591   26.597594  -86.146820   59.549226  -23.198591    0.000000   60.0
OBJECT STATUS
   1   1   0   0 0 0
   2   2   0   0 0 0
   3   3   0   0 0 0
   4   4   0   0 1 0
   5   5   0   0 1 0
   6   6   0   0 1 0
   7   7   0   0 1 0
   8   8   0   0 0 0
   9   9   0   0 0 0
)";

struct Fixture {
  test::TempDir dir;
  Cell cell;
  Program program;
  Fixture() {
    dir.write("wedge.byu", kWedge);
    cell = parseCell(kCell, "cell.olp", dir.path().string(),
                     [](const std::string&, const std::string&) { return test::rvm1(); });
    program = parseProgram(kProgram, "prog.pts");
    checkProgramForCell(program, cell);
  }
  Motion motion() const { return Motion(cell, program, Path::build(cell.robots[0].model, program)); }
};

Pose poseOf(const std::vector<float>& p, size_t frame) {
  const float* v = p.data() + frame * 7;
  Pose X = Pose::Identity();
  X.translation() = Vec3(v[0], v[1], v[2]);
  X.linear() = Eigen::Quaterniond(v[6], v[3], v[4], v[5]).normalized().toRotationMatrix();
  return X;
}

std::vector<float> floats(const std::string& b64) {
  const auto bytes = scene::unbase64(b64);
  std::vector<float> out(bytes.size() / sizeof(float));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
  return out;
}

// The engine's pose of body `b` of the document at time t: link pieces by forward kinematics
// of the joints the motion has at t, objects as the motion places them.
Pose enginePose(const Cell& cell, const Motion& motion, const json& b, double t) {
  const State st = motion.stateAt(t);
  const std::string name = b.at("name");
  if (const Object* o = cell.findObject(name)) return st.X_SO[static_cast<size_t>(o - cell.objects.data())];
  const RobotInstance& r = cell.robots[0];
  const FkFrames fk = forwardKinematics(r.model, st.robots[0].q, r.X_SB, r.X_WT);
  for (const LinkGeometry& g : r.model.links)
    if (r.model.bodyName(g) == name) return geometryPose(g, fk, st.robots[0].grip);
  ADD_FAILURE() << "no body " << name;
  return Pose::Identity();
}

// Every body at every frame as the engine has it, to float precision.
void expectFramesMatch(const Cell& cell, const Motion& motion, const json& doc) {
  const std::vector<double> times = doc["timeline"]["times"];
  // Per body with a track: its poses from frame `first` on; before it the first, after it
  // the last.
  std::map<int, std::pair<size_t, std::vector<float>>> tracks;
  for (const json& tr : doc["timeline"]["tracks"]) {
    tracks[tr["body"]] = {tr["first"], floats(tr["poses"])};
    EXPECT_EQ(tracks[tr["body"]].second.size(), tr["count"].get<size_t>() * 7);
  }
  auto trackPose = [&](int body, size_t f) {
    const auto& [first, p] = tracks.at(body);
    const size_t count = p.size() / 7;
    return poseOf(p, std::min(f < first ? 0 : f - first, count - 1));
  };
  int moving = 0;
  for (size_t i = 0; i < doc["bodies"].size(); ++i) {
    const json& b = doc["bodies"][i];
    if (b["kind"] == "floor") continue;
    const bool has_track = b.contains("track");
    moving += has_track;
    for (size_t f = 0; f < times.size(); ++f) {
      const Pose drawn = has_track ? trackPose(static_cast<int>(i), f)
                                   : poseOf(b["pose"].get<std::vector<float>>(), 0);
      ASSERT_TRUE(test::posesNear(drawn, enginePose(cell, motion, b, times[f]), 1e-3, 1e-6))
          << b["name"] << " at frame " << f << ", t = " << times[f];
    }
  }
  EXPECT_GE(moving, 6);  // the arm's links, the fingers and the block
}

TEST(SceneDocument, EveryPoseAtEveryFrameIsTheEngines) {
  Fixture fx;
  const Motion motion = fx.motion();
  const json doc = scene::sceneDocument(fx.cell, motion, {});
  EXPECT_EQ(doc["format"], "olp-scene");
  EXPECT_EQ(doc["version"], 1);
  const std::vector<double> times = doc["timeline"]["times"];
  EXPECT_DOUBLE_EQ(times.back(), motion.path().cycleTime());
  for (size_t f = 1; f < times.size(); ++f) EXPECT_LE(times[f] - times[f - 1], 1.0 / 30 + 1e-9);
  expectFramesMatch(fx.cell, motion, doc);
}

// The studio's document of one moment: the same bodies as a path's document, each posed as
// the engine has it at that moment, one frame, nothing to play.
TEST(SceneDocument, AStateDocumentPosesEveryBodyAsTheEngineDoes) {
  const Fixture f;
  const Motion m = f.motion();
  const double t = 0.6 * m.path().cycleTime();  // the block in the hand
  const json doc = scene::stateDocument(f.cell, m.stateAt(t), {});
  const json full = scene::sceneDocument(f.cell, m, {});
  EXPECT_EQ(doc["format"], "olp-scene");
  ASSERT_EQ(doc["bodies"].size(), full["bodies"].size());
  for (size_t i = 0; i < doc["bodies"].size(); ++i) {
    const json& b = doc["bodies"][i];
    EXPECT_EQ(b["name"], full["bodies"][i]["name"]);
    EXPECT_EQ(b["shape"], full["bodies"][i]["shape"]);
    EXPECT_FALSE(b.contains("track"));
    if (b["kind"] == "floor") continue;
    const std::vector<double> p = b["pose"];
    Pose X = Pose::Identity();
    X.translation() = Vec3(p[0], p[1], p[2]);
    X.linear() = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).toRotationMatrix();
    EXPECT_TRUE(test::posesNear(X, enginePose(f.cell, m, b, t), 1e-9, 1e-9)) << b["name"];
  }
  EXPECT_EQ(doc["timeline"]["times"], json::array({0.0}));
  EXPECT_EQ(doc["timeline"]["duration"], 0.0);
  EXPECT_TRUE(doc["timeline"]["tracks"].empty());
  const std::vector<float> tool = floats(doc["timeline"]["tool"]);
  ASSERT_EQ(tool.size(), 3u);
  const Vec3 p_ST = m.toolPose(t).translation();
  EXPECT_NEAR(tool[0], p_ST.x(), 1e-3);
  EXPECT_NEAR(tool[2], p_ST.z(), 1e-3);
  EXPECT_TRUE(doc["report"].is_null());
  EXPECT_TRUE(doc["program"]["points"].empty());
}

TEST(SceneDocument, AReleasedPartLiesWherePhysicsSettledIt) {
  Fixture fx;
  Motion motion = fx.motion();
  const Pose released = motion.objectPose(1, motion.holds()[0].t_release);
  const physics::Outcome out = physics::simulate(motion, 2, 5);
  physics::applyRestPoses(out, motion);
  ASSERT_EQ(out.settled.size(), 1u);
  const physics::Settled& s = out.settled[0];
  ASSERT_GT(s.drop, 5.0) << "the block should fall to the table";
  const json doc = scene::sceneDocument(fx.cell, motion, {});
  expectFramesMatch(fx.cell, motion, doc);
  // After the release the block is at physics' rest pose, not where the hand let it go.
  const json& block = doc["bodies"][fx.cell.robots[0].model.links.size() + 1];
  ASSERT_EQ(block["name"], "block");
  const json& track = doc["timeline"]["tracks"][block["track"].get<int>()];
  const std::vector<float> p = floats(track["poses"]);
  const size_t first = track["first"];
  const std::vector<double> times = doc["timeline"]["times"];
  // The track ends at the release: from there on the block stays where it settled.
  const size_t last = first + p.size() / 7 - 1;
  EXPECT_DOUBLE_EQ(times[last], s.t_release);
  EXPECT_TRUE(test::posesNear(poseOf(p, last - first), s.X_rest, 1e-3, 1e-6));
  EXPECT_FALSE(test::posesNear(poseOf(p, last - first), released, 1.0, 1.0));
  // It begins where the hand takes the block.
  EXPECT_GT(first, 0u);
  EXPECT_LE(times[first], motion.holds()[0].t_grasp);
  EXPECT_GT(times[first + 1], motion.holds()[0].t_grasp - 1.0 / 30);
}

TEST(SceneDocument, FindingsWorstMomentsAreFramesAndTheCurveIsKept) {
  Fixture fx;
  const Motion motion = fx.motion();
  Report r;
  r.clearance = 5;
  Finding f;
  f.kind = FindingKind::NearMiss;
  f.bodies = {"rvm1.hand", "wedge"};
  f.t_start = 1.0, f.t_worst = 1.23456789, f.t_end = 1.5;
  f.distance = 2.5;
  f.points = {Vec3(1, 2, 3), Vec3(4, 5, 6)};
  r.findings.push_back(f);
  const std::vector<vet::CurveSample> curve = {
      {0.0, 40.0, {"rvm1.hand", "wedge"}}, {1.0, std::numeric_limits<double>::infinity(), {}},
      {1.2, 2.5, {"rvm1.hand", "wedge"}}, {1.4, 3.0, {"block", "wedge"}}};
  scene::SceneOptions o;
  o.report = &r;
  o.curve = &curve;
  const json doc = scene::sceneDocument(fx.cell, motion, o);
  const std::vector<double> times = doc["timeline"]["times"];
  // The worst moment as the document writes it (to 1e-6 s, as the JSON report) is a frame.
  EXPECT_NE(std::find(times.begin(), times.end(), 1.234568), times.end());
  for (const Hold& h : motion.holds()) {
    EXPECT_NE(std::find(times.begin(), times.end(), h.t_grasp), times.end());
    EXPECT_NE(std::find(times.begin(), times.end(), h.t_release), times.end());
  }
  const json& jf = doc["report"]["findings"][0];
  EXPECT_EQ(jf["kind"], "near_miss");
  EXPECT_EQ(jf["bodies"], json({"rvm1.hand", "wedge"}));
  EXPECT_EQ(jf["t_worst"], 1.234568);
  EXPECT_EQ(jf["points"][1], json({4.0, 5.0, 6.0}));
  EXPECT_EQ(doc["report"]["verdict"], "fail");
  EXPECT_EQ(doc["curve"]["t"], json({0.0, 1.0, 1.2, 1.4}));
  EXPECT_TRUE(doc["curve"]["distance"][1].is_null());
  EXPECT_EQ(doc["curve"]["pair"], json({0, -1, 0, 1}));
  EXPECT_EQ(doc["curve"]["pairs"][1], json({"block", "wedge"}));
}

// A finding is written by one writer (findingJson) for the JSON report and the scene document:
// rounded alike, `point` only where it concerns one, its rest pose and program line with it.
TEST(SceneDocument, FindingsAreWrittenAsTheJsonReportWritesThem) {
  Fixture fx;
  Report r;
  r.clearance = 5;
  Finding a;
  a.kind = FindingKind::NearMiss;
  a.severity = Severity::Warn;
  a.bodies = {"rvm1.hand", "wedge"};
  a.t_start = 0.1234564, a.t_worst = 0.2, a.t_end = 0.3;
  a.distance = 2.123456;
  a.points = {Vec3(1.00004, 2, 3), Vec3(4, 5, 6.00006)};
  Finding b;
  b.kind = FindingKind::Dropped;
  b.point = 3;
  b.bodies = {"block"};
  b.rest_pose = poseFromXyzRzyx(10.00001, 20, 0, {0, 0, 90});
  b.line = 12, b.command = "GC";
  b.message = "block dropped";
  r.findings = {a, b};
  scene::SceneOptions o;
  o.report = &r;
  const json doc = scene::sceneDocument(fx.cell, fx.motion(), o);
  const json report = json::parse(reportJson(r));
  EXPECT_EQ(doc["report"]["findings"], report["findings"]);
  const json& ja = doc["report"]["findings"][0];
  EXPECT_FALSE(ja.contains("point"));
  EXPECT_FALSE(ja.contains("rest_pose"));
  EXPECT_EQ(ja["t_start"], 0.123456);
  EXPECT_EQ(ja["distance"], 2.1235);
  EXPECT_EQ(ja["points"], json({{1.0, 2.0, 3.0}, {4.0, 5.0, 6.0001}}));
  const json& jb = doc["report"]["findings"][1];
  EXPECT_EQ(jb["point"], 3);
  EXPECT_EQ(jb["rest_pose"], json({10.0, 20.0, 0.0, 0.0, 0.0, 90.0}));
  EXPECT_EQ(jb["line"], 12);
  EXPECT_EQ(jb["command"], "GC");
}

// The clearance chart's axes are computed once (chart.hpp): the scene document carries them
// for the scrubber, as the report's SVG draws them. Reference: clearance 5, distances 2.5..40
// give 0..42 mm (40 * 1.05) with a tick every 10 mm.
TEST(SceneDocument, TheChartsAxesAreComputedOnceForTheSvgAndTheScrubber) {
  Fixture fx;
  const Motion motion = fx.motion();
  Report r;
  r.clearance = 5;
  const std::vector<vet::CurveSample> curve = {{0.0, 40.0, {"rvm1.hand", "wedge"}},
                                               {1.2, 2.5, {"rvm1.hand", "wedge"}}};
  scene::SceneOptions o;
  o.report = &r;
  o.curve = &curve;
  const json chart = scene::sceneDocument(fx.cell, motion, o)["chart"];
  EXPECT_DOUBLE_EQ(chart["ylo"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(chart["yhi"].get<double>(), 42.0);
  EXPECT_EQ(chart["value_ticks"], json({0.0, 10.0, 20.0, 30.0, 40.0}));
  const scene::ChartAxes axes = scene::clearanceAxes(motion.path().cycleTime(), &r, curve);
  EXPECT_EQ(chart["t_end"], axes.t_end);
  ASSERT_EQ(chart["time_ticks"].size(), axes.time_ticks.size());
  EXPECT_EQ(chart["time_ticks"][0], 0.0);
  const double step = scene::tickStep(axes.t_end, 12);
  EXPECT_NEAR(chart["time_ticks"][1].get<double>(), step, 1e-6);
  EXPECT_LE(axes.time_ticks.back(), axes.t_end + 1e-9);
  EXPECT_GT(axes.time_ticks.back() + step, axes.t_end);
  // A penetration lowers the bottom below it by 8% of the span; a path alone has no
  // distance axis.
  r.findings.push_back(Finding{});
  r.findings.back().distance = -2.0;
  const scene::ChartAxes deep = scene::clearanceAxes(10, &r, curve);
  EXPECT_DOUBLE_EQ(deep.ylo, -2.0 - 0.08 * 44.0);
  EXPECT_EQ(deep.time_ticks, std::vector<double>({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  const json path_only = scene::sceneDocument(fx.cell, motion, {})["chart"];
  EXPECT_FALSE(path_only.contains("ylo"));
  EXPECT_FALSE(path_only["time_ticks"].empty());
  EXPECT_DOUBLE_EQ(scene::tickStep(42, 5), 10);
  EXPECT_DOUBLE_EQ(scene::tickStep(7.3, 12), 1);
  EXPECT_DOUBLE_EQ(scene::tickStep(0, 12), 1);
}

// A program run from robot code (docs/movemaster.md): each segment names the line and command
// of the move that ends it, each finding its own, for the line under the timeline; a `.pts`
// names none.
TEST(SceneDocument, ARunOfRobotCodeNamesTheLineOfEachSegmentAndFinding) {
  Fixture fx;
  const json pts = scene::sceneDocument(fx.cell, fx.motion(), {});
  for (const json& g : pts["program"]["segments"]) EXPECT_FALSE(g.contains("line"));
  Program p = fx.program;
  for (int k = 1; k <= 9; ++k) {
    p.lines[static_cast<size_t>(k - 1)] = 10 + k;
    p.commands.push_back(fmt::format("MO {}", k));
  }
  const Motion m(fx.cell, p, Path::build(fx.cell.robots[0].model, p));
  Report r;
  Finding f;
  f.kind = FindingKind::NearMiss;
  f.segment = 2, f.point = 3, f.line = 13, f.command = "MO 3";
  r.findings.push_back(f);
  scene::SceneOptions o;
  o.report = &r;
  const json doc = scene::sceneDocument(fx.cell, m, o);
  const json& segs = doc["program"]["segments"];
  ASSERT_EQ(segs.size(), 8u);
  for (size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(segs[k]["line"], 12 + static_cast<int>(k));  // the move to point k + 2
    EXPECT_EQ(segs[k]["command"], fmt::format("MO {}", k + 2));
  }
  EXPECT_EQ(doc["report"]["findings"][0]["line"], 13);
  EXPECT_EQ(doc["report"]["findings"][0]["command"], "MO 3");
  EXPECT_FALSE(pts["report"].is_object());
}

TEST(SceneDocument, TheCurveIsThinnedKeepingEachStretchsMinimum) {
  Fixture fx;
  const Motion motion = fx.motion();
  const double T = motion.path().cycleTime();
  // 10000 samples of a curve with one sharp dip, thinned to 100.
  std::vector<vet::CurveSample> curve;
  const int n = 10000, dip = 6543;
  for (int i = 0; i < n; ++i)
    curve.push_back({T * i / n, i == dip ? -3.0 : 20.0 + std::sin(i * 0.01), {"rvm1.hand", "wedge"}});
  scene::SceneOptions o;
  o.curve = &curve;
  o.curve_samples = 100;
  const json doc = scene::sceneDocument(fx.cell, motion, o);
  const std::vector<double> d = doc["curve"]["distance"];
  EXPECT_LE(d.size(), 101u);
  EXPECT_GE(d.size(), 99u);
  EXPECT_EQ(*std::min_element(d.begin(), d.end()), -3.0);
  const std::vector<double> t = doc["curve"]["t"];
  EXPECT_NEAR(t[static_cast<size_t>(std::min_element(d.begin(), d.end()) - d.begin())],
              T * dip / n, 1e-6);
  // Each kept sample is the smallest of its stretch.
  // (Its stretch from the sample it was, not from its rounded time, which may round across.)
  for (size_t k = 0; k < t.size(); ++k) {
    const long i = std::lround(t[k] / T * n);
    const auto b = static_cast<long>(curve[static_cast<size_t>(i)].t / T * 100);
    for (const auto& c : curve)
      if (static_cast<long>(c.t / T * 100) == b) {
        EXPECT_LE(d[k], c.distance + 1e-4);
      }
  }
}

TEST(SceneDocument, BodiesCarryShapesMaterialsAndModes) {
  Fixture fx;
  const json doc = scene::sceneDocument(fx.cell, fx.motion(), {});
  std::map<std::string, json> by;
  for (const json& b : doc["bodies"]) by[b["name"]] = b;
  const size_t links = fx.cell.robots[0].model.links.size();
  EXPECT_EQ(doc["bodies"].size(), links + 3 + 1);  // links, objects, floor
  EXPECT_EQ(by["table"]["shape"], json({{"type", "box"}, {"size", {600.0, 500.0, 20.0}}}));
  EXPECT_EQ(by["table"]["material"], 1);
  EXPECT_EQ(by["table"]["mode"], "flat");
  EXPECT_EQ(by["table"]["fixed"], true);
  EXPECT_EQ(by["block"]["fixed"], false);
  EXPECT_EQ(by["floor"]["pose"][2], -20.0);
  EXPECT_EQ(by["wedge"]["mode"], "wire");
  const json& w = by["wedge"]["shape"];
  ASSERT_EQ(w["type"], "mesh");
  const TriangleMesh m = shapeMesh(fx.cell.objects[2].shape);
  const std::vector<float> v = floats(w["vertices"]);
  ASSERT_EQ(v.size(), m.vertices.size() * 3);
  for (size_t i = 0; i < m.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(v[i * 3 + k], static_cast<float>(m.vertices[i][k]));
  const auto tb = scene::unbase64(w["triangles"]);
  ASSERT_EQ(tb.size(), m.triangles.size() * 3 * 4);
  uint32_t t5[3];
  std::memcpy(t5, tb.data() + 5 * 12, 12);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(t5[k], static_cast<uint32_t>(m.triangles[5][k]));
  bool fingers = false;
  for (const json& b : doc["bodies"]) fingers |= b["kind"] == "finger";
  EXPECT_TRUE(fingers);
}

// The arm is drawn from its VISUAL pieces: each link body lists them, placed in the body's
// frame, and the meshes are in the document once (the two fingers share one), not per body or
// frame.
TEST(SceneDocument, LinksCarryTheirVisualPiecesAndTheMeshesOnce) {
  Fixture fx;
  const json doc = scene::sceneDocument(fx.cell, fx.motion(), {});
  const RobotModel& model = fx.cell.robots[0].model;
  ASSERT_EQ(model.visuals.size(), 11u);
  ASSERT_EQ(doc["meshes"].size(), 10u);
  ASSERT_EQ(doc["looks"].size(), 5u);
  EXPECT_EQ(doc["looks"][0], json({{"name", "rvm1_grey"}, {"color", {0.55, 0.57, 0.6}}, {"roughness", 0.45}}));
  size_t pieces = 0;
  for (size_t k = 0; k < model.links.size(); ++k) {
    const json& b = doc["bodies"][k];
    ASSERT_TRUE(b["visual"].is_array()) << b["name"];
    for (const json& piece : b["visual"]) {
      const VisualPiece& v = model.visuals[pieces++];
      ASSERT_EQ(v.link, static_cast<int>(k));
      const json& mesh = doc["meshes"][piece["shape"]["mesh"].get<size_t>()];
      const std::vector<float> xyz = floats(mesh["vertices"]);
      ASSERT_EQ(xyz.size(), v.mesh->vertices.size() * 3) << b["name"];
      for (size_t i = 0; i < v.mesh->vertices.size(); ++i)
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(xyz[i * 3 + c], static_cast<float>(v.mesh->vertices[i][c]));
      EXPECT_EQ(doc["looks"][piece["look"].get<size_t>()]["name"], model.materials[static_cast<size_t>(v.material)].name);
      const std::vector<double> p = piece["pose"];
      Pose X = Pose::Identity();
      X.translation() = Vec3(p[0], p[1], p[2]);
      X.linear() = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).toRotationMatrix();
      EXPECT_TRUE(test::posesNear(X, model.links[k].X_FG.inverse() * v.X_FV, 1e-9, 1e-9)) << b["name"];
    }
  }
  EXPECT_EQ(pieces, model.visuals.size());
  const json& right = doc["bodies"][8];
  ASSERT_EQ(right["name"], "rvm1.finger_right");
  EXPECT_EQ(right["visual"][0]["shape"], doc["bodies"][7]["visual"][0]["shape"]);  // one mesh
  // Objects have no pieces.
  EXPECT_FALSE(doc["bodies"][model.links.size()].contains("visual"));
}

TEST(SceneDocument, CamerasArePlacedAsPolarviewDoes) {
  Fixture fx;
  const json doc = scene::sceneDocument(fx.cell, fx.motion(), {});
  const json& c = doc["cameras"][0];
  // polar 1500 45 60 0 about (0, 250, 100): the eye at incidence 60 from the z axis, in the
  // vertical plane at azimuth 45 (measured from -y toward +x), the up direction in that plane.
  const Vec3 eye(c["eye"][0], c["eye"][1], c["eye"][2]), target(0, 250, 100);
  const Vec3 up(c["up"][0], c["up"][1], c["up"][2]);
  EXPECT_NEAR((eye - target).norm(), 1500, 1e-9);
  EXPECT_NEAR(eye.z() - target.z(), 1500 * std::cos(deg2rad(60)), 1e-9);
  EXPECT_NEAR(eye.x() - target.x(), 1500 * std::sin(deg2rad(60)) * std::sin(deg2rad(45)), 1e-9);
  EXPECT_NEAR(eye.y() - target.y(), -1500 * std::sin(deg2rad(60)) * std::cos(deg2rad(45)), 1e-9);
  EXPECT_NEAR(up.dot((target - eye).normalized()), 0, 1e-12);
  EXPECT_GT(up.z(), 0);
  EXPECT_DOUBLE_EQ(c["fovy"], 40.0);
}

TEST(SceneDocument, FrameTimesAndBase64) {
  EXPECT_EQ(scene::frameTimes(0.1, 30, {0.05, 0.1000000001, -1}),
            (std::vector<double>{0, 1.0 / 30, 0.05, 2.0 / 30, 0.1}));
  EXPECT_EQ(scene::base64("Man", 3), "TWFu");
  EXPECT_EQ(scene::base64("Ma", 2), "TWE=");
  EXPECT_EQ(scene::base64("M", 1), "TQ==");
  for (const std::string s : {"", "a", "ab", "abc", "abcd\xff\x01"}) {
    const auto b = scene::unbase64(scene::base64(s.data(), s.size()));
    EXPECT_EQ(std::string(b.begin(), b.end()), s);
  }
  EXPECT_THROW(scene::unbase64("TQ="), std::invalid_argument);
  EXPECT_THROW(scene::unbase64("T*=="), std::invalid_argument);
}

}  // namespace
}  // namespace olp
