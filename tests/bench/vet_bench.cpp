// Vetting speed: the continuous check on a bundled scene, against, in the same run, dense
// sampling at the step that gives the same guarantee and the frames of a 30 fps animation
// (what an animation-based check measures, with no guarantee between frames); and Bullet's
// broadphase against FCL's own (DynamicAABBTreeCollisionManager) over the states of a whole
// program.
//
// The cases: the thesis' sample (meshes/rs-sample), and the same cell with its bricks as box
// objects (built here); the thesis-style blocks task (pick-place, 26 points), the pallet task (98), the
// pallet task four times over (back and forth, built here from the pallet program), and the
// pallet task with 200 small fixed boxes on the table beyond the pallet (built here); each
// with physics on and off.
//
//   build-bench/tests/bench/olp_bench --benchmark_filter=Vet

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "engine/geometry/mesh.hpp"
#include "engine/geometry/primitive_fit.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/collision/world.hpp"
#include "engine/path/motion.hpp"
#include "engine/physics/physics.hpp"
#include "engine/vet/vet.hpp"
#include "dense.hpp"
#include "fcl_broadphase.hpp"
#include "robots/robots.hpp"

namespace {

struct Scene {
  olp::Cell cell;
  olp::Program program;
};

Scene loadScene(const std::string& name) {
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/" + name + "/";
  Scene s;
  const std::string base = name.substr(name.find_last_of('/') + 1);
  s.cell = olp::loadCell(dir + base + ".olp", [](const std::string& model, const std::string& d) {
    return olp::robots::loadModel(model, {std::filesystem::path(d)});
  });
  s.program = olp::loadProgram(dir + base + ".pts");
  return s;
}

// The program backwards: the same points in reverse order, each move at the speed it had
// forwards; a grasp becomes a release and a release a grasp, so the pallet task run backwards
// carries the plates from the pallet back onto the feeder's stack in the order they came.
olp::Program reversed(const olp::Program& p) {
  olp::Program r;
  const size_t n = p.points.size();
  for (size_t k = 0; k < n; ++k) {
    olp::ProgramPoint pt = p.points[n - 1 - k];
    const olp::ProgramPoint& next = p.points[std::min(n - 1, n - k)];  // the forward move out of it
    pt.speed = next.speed;
    pt.accel_high = next.accel_high;
    r.points.push_back(pt);
    if (!p.held.empty()) r.held.push_back(p.held[n - 1 - k]);
  }
  return r;
}

// Programs one after another, the first point of each after the first dropped (it is the
// last of the one before); points renumbered, every point a stop.
olp::Program concatenated(const std::vector<olp::Program>& parts) {
  olp::Program out;
  for (size_t i = 0; i < parts.size(); ++i)
    for (size_t k = i == 0 ? 0 : 1; k < parts[i].points.size(); ++k) {
      olp::ProgramPoint pt = parts[i].points[k];
      pt.number = pt.segment = static_cast<int>(out.points.size()) + 1;
      pt.via = 0;
      out.points.push_back(pt);
      if (!parts[i].held.empty()) out.held.push_back(parts[i].held[k]);
    }
  return out;
}

// The cases by name: a scene under scenes/, or one built from the pallet scene.
const Scene& scene(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Scene s;
  if (name == "rs-sample-boxes") {
    // The thesis' sample with its six bricks as box objects where the BYU file's parts lie.
    s = loadScene("meshes/rs-sample");
    for (olp::Object& o : s.cell.objects) {
      const std::optional<olp::FittedPrimitive> f = olp::fitPrimitive(olp::shapeMesh(o.shape));
      if (!f) throw std::runtime_error(o.name + " is not a box");
      o.shape = f->shape;
      o.X_SO = o.X_SO * f->X_MP;
    }
  } else if (name == "pallet-x4") {
    s = loadScene("pallet");
    const olp::Program back = reversed(s.program);
    s.program = concatenated({s.program, back, s.program, back});
  } else if (name == "pallet-clutter") {
    // 200 boxes of 4 mm on the table, 20 x 10 at 40 x 6 mm pitch, from 36 mm beyond the
    // pallet's far edge (y = 404) on: fixed, never near the path.
    s = loadScene("pallet");
    for (int r = 0; r < 10; ++r)
      for (int c = 0; c < 20; ++c) {
        olp::Object ob;
        ob.index = static_cast<int>(s.cell.objects.size()) + 1;
        ob.name = "clutter_" + std::to_string(r * 20 + c + 1);
        ob.shape = olp::Shape::makeBox(4, 4, 4);
        ob.X_SO = olp::Pose::Identity();
        ob.X_SO.translation() = olp::Vec3(-380.0 + 40.0 * c, 440.0 + 6.0 * r, 0.0);
        ob.physics.fixed = true;
        s.cell.objects.push_back(ob);
      }
    for (auto& row : s.program.held) row.resize(s.cell.objects.size(), false);
  } else {
    s = loadScene(name);
  }
  return cache.emplace(name, std::move(s)).first->second;
}

olp::vet::VetSettings settings(const Scene& s) {
  olp::vet::VetSettings v;
  v.checks = s.cell.checks;
  return v;
}

// The whole check (physics as the argument says), with the sweep's distance queries and the
// pairs it proposed (a pair counted once per window or piece it is swept over). `step_all`:
// every free part counts as near a moving body all the time, so none is ever frozen and the
// world is stepped over the whole cycle (what physics cost before parts at rest were frozen).
// `jobs`: the sweep's threads (the `_jobs2` cases time the wall clock, the others one CPU's
// time; the `_jobs1` twins time the same one-thread check on the wall clock beside them).
void BM_VetContinuous(benchmark::State& state, const std::string& name, bool physics,
                      bool step_all = false, int jobs = 1) {
  const Scene& s = scene(name);
  auto v = settings(s);
  v.checks.physics = physics;
  v.jobs = jobs;
  if (step_all) v.physics.wake_margin = 1e9;
  olp::Report r;
  for (auto _ : state) {
    r = olp::vet::vetProgram(s.cell, s.program, v, name, name);
    benchmark::DoNotOptimize(r.findings.size());
  }
  state.counters["points"] = static_cast<double>(s.program.points.size());
  state.counters["queries"] = static_cast<double>(r.distance_queries);
  state.counters["pairs"] = static_cast<double>(r.pairs_swept);
  state.counters["findings"] = static_cast<double>(r.findings.size());
  state.counters["path_s"] = r.cycle_time;
}

// Physics alone (the stage the whole check runs first): the steps it simulated, the steps in
// which something was awake, and the releases settled.
void BM_Physics(benchmark::State& state, const std::string& name) {
  const Scene& s = scene(name);
  const auto v = settings(s);
  olp::physics::PhysicsSettings ps = v.physics;
  ps.tolerance = v.checks.tolerance;  // as the vetter sets it
  olp::physics::Outcome o;
  for (auto _ : state) {
    const olp::Motion motion(s.cell, s.program, olp::Path::build(s.cell.robots.front().model, s.program));
    o = olp::physics::simulate(motion, v.checks.settle_mm, v.checks.settle_deg, ps);
    benchmark::DoNotOptimize(o.settled.size());
  }
  state.counters["steps"] = static_cast<double>(o.steps);
  state.counters["settled"] = static_cast<double>(o.settled.size());
  state.counters["disturbed"] = static_cast<double>(o.disturbances.size());
}

// Distances at each frame of a 30 fps animation of the same program (no physics).
void BM_VetFrames30(benchmark::State& state, const std::string& name) {
  const Scene& s = scene(name);
  const auto v = settings(s);
  olp::vet::DenseResult d;
  for (auto _ : state) {
    d = olp::vet::frameCheck(s.cell, s.program, v, 30.0);
    benchmark::DoNotOptimize(d.min_distance);
  }
  state.counters["points"] = static_cast<double>(s.program.points.size());
  state.counters["queries"] = static_cast<double>(d.distance_queries);
  state.counters["pairs"] = static_cast<double>(d.pairs);
  state.counters["samples"] = static_cast<double>(d.samples);
}

void BM_VetDenseSampling(benchmark::State& state, const std::string& name) {
  const Scene& s = scene(name);
  const auto v = settings(s);
  olp::vet::DenseResult d;
  for (auto _ : state) {
    d = olp::vet::denseCheck(s.cell, s.program, v);
    benchmark::DoNotOptimize(d.min_distance);
  }
  state.counters["points"] = static_cast<double>(s.program.points.size());
  state.counters["queries"] = static_cast<double>(d.distance_queries);
  state.counters["samples"] = static_cast<double>(d.samples);
}

// The pairs proposed at 200 moments of the program, by one broadphase or the other.
void BM_Broadphase(benchmark::State& state, const std::string& name, bool fcl) {
  const Scene& s = scene(name);
  const olp::Motion motion(s.cell, s.program,
                           olp::Path::build(s.cell.robots.front().model, s.program));
  const olp::collision::CollisionModel model(s.cell);
  std::vector<olp::collision::BodyPoses> poses;
  for (int k = 0; k <= 200; ++k)
    poses.push_back(model.poses(motion.stateAt(motion.path().cycleTime() * k / 200)));
  olp::collision::CollisionWorld bullet(model);
  olp::bench::FclBroadphase other(model);
  const double margin = s.cell.checks.clearance + 20;
  long pairs = 0;
  for (auto _ : state) {
    pairs = 0;
    for (const auto& X : poses)
      pairs += static_cast<long>(fcl ? other.candidatePairs(X, margin).size()
                                     : bullet.candidatePairs(X, margin).size());
  }
  state.counters["pairs"] = static_cast<double>(pairs);
}

BENCHMARK_CAPTURE(BM_VetContinuous, blocks_nophysics, std::string("pick-place"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, blocks_physics, std::string("pick-place"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, blocks_physics_step_all, std::string("pick-place"), true, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Physics, blocks, std::string("pick-place"))->Unit(benchmark::kMillisecond);
// The thesis' sample (18.2 s of motion), its bricks one BYU file's parts, beside the same cell
// with the bricks as boxes: the sweep alone and the whole check, one thread.
BENCHMARK_CAPTURE(BM_VetContinuous, rs_sample_mesh_nophysics, std::string("meshes/rs-sample"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, rs_sample_boxes_nophysics, std::string("rs-sample-boxes"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, rs_sample_mesh_physics, std::string("meshes/rs-sample"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, rs_sample_boxes_physics, std::string("rs-sample-boxes"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Physics, rs_sample_mesh, std::string("meshes/rs-sample"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Physics, rs_sample_boxes, std::string("rs-sample-boxes"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Physics, pallet, std::string("pallet"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetFrames30, blocks, std::string("pick-place"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetDenseSampling, pick_place, std::string("pick-place"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_nophysics, std::string("pallet"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_physics, std::string("pallet"), true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_nophysics_jobs1, std::string("pallet"), false, false, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_nophysics_jobs2, std::string("pallet"), false, false, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_physics_jobs1, std::string("pallet"), true, false, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_physics_jobs2, std::string("pallet"), true, false, 2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_physics_step_all, std::string("pallet"), true, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VetFrames30, pallet, std::string("pallet"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_x4_nophysics, std::string("pallet-x4"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_x4_physics, std::string("pallet-x4"), true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VetFrames30, pallet_x4, std::string("pallet-x4"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_clutter_nophysics, std::string("pallet-clutter"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_clutter_physics, std::string("pallet-clutter"), true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VetFrames30, pallet_clutter, std::string("pallet-clutter"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetDenseSampling, pallet, std::string("pallet"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Broadphase, pallet_bullet, std::string("pallet"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Broadphase, pallet_fcl, std::string("pallet"), true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
