// Vetting speed: the continuous check on a bundled scene, against, in the same run, dense
// sampling at the step that gives the same guarantee; and Bullet's broadphase against FCL's
// own (DynamicAABBTreeCollisionManager) over the states of a whole program.
//
//   build-bench/tests/bench/olp_bench --benchmark_filter=Vet

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/collision/world.hpp"
#include "engine/path/motion.hpp"
#include "engine/vet/vet.hpp"
#include "dense.hpp"
#include "fcl_broadphase.hpp"
#include "robots/robots.hpp"

namespace {

struct Scene {
  olp::Cell cell;
  olp::Program program;
};

// scenes/<name>/<name>.olp and .pts of the source tree.
const Scene& scene(const std::string& name) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/" + name + "/";
  Scene s;
  s.cell = olp::loadCell(dir + name + ".olp", [](const std::string& model, const std::string& d) {
    return olp::robots::loadModel(model, {std::filesystem::path(d)});
  });
  s.program = olp::loadProgram(dir + name + ".pts");
  return cache.emplace(name, std::move(s)).first->second;
}

olp::vet::VetSettings settings(const Scene& s) {
  olp::vet::VetSettings v;
  v.checks = s.cell.checks;
  return v;
}

void BM_VetContinuous(benchmark::State& state, const std::string& name) {
  const Scene& s = scene(name);
  const auto v = settings(s);
  long queries = 0;
  for (auto _ : state) {
    const olp::Report r = olp::vet::vetProgram(s.cell, s.program, v, name, name);
    queries = r.distance_queries;
    benchmark::DoNotOptimize(r.findings.size());
  }
  state.counters["points"] = static_cast<double>(s.program.points.size());
  state.counters["queries"] = static_cast<double>(queries);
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

BENCHMARK_CAPTURE(BM_VetContinuous, pick_place, std::string("pick-place"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetDenseSampling, pick_place, std::string("pick-place"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet, std::string("pallet"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetDenseSampling, pallet, std::string("pallet"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Broadphase, pallet_bullet, std::string("pallet"), false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Broadphase, pallet_fcl, std::string("pallet"), true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
