// Vetting speed: the continuous check on a bundled scene, against, in the same run, (a) dense
// sampling at the step that gives the same guarantee and (b) the same check with FCL's own
// broadphase (DynamicAABBTreeCollisionManager) in place of Bullet's.
//
//   build-bench/tests/bench/olp_bench --benchmark_filter=Vet

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/vet/dense.hpp"
#include "engine/vet/vet.hpp"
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

olp::vet::VetSettings settings(const Scene& s, olp::collision::BroadphaseKind b) {
  olp::vet::VetSettings v;
  v.checks = s.cell.checks;
  v.broadphase = b;
  return v;
}

void BM_VetContinuous(benchmark::State& state, const std::string& name,
                      olp::collision::BroadphaseKind b) {
  const Scene& s = scene(name);
  const auto v = settings(s, b);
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
  const auto v = settings(s, olp::collision::BroadphaseKind::Bullet);
  olp::vet::DenseResult d;
  for (auto _ : state) {
    d = olp::vet::denseCheck(s.cell, s.program, v);
    benchmark::DoNotOptimize(d.min_distance);
  }
  state.counters["points"] = static_cast<double>(s.program.points.size());
  state.counters["queries"] = static_cast<double>(d.distance_queries);
  state.counters["samples"] = static_cast<double>(d.samples);
}

using olp::collision::BroadphaseKind;
BENCHMARK_CAPTURE(BM_VetContinuous, pick_place, std::string("pick-place"), BroadphaseKind::Bullet)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pick_place_fcl_broadphase, std::string("pick-place"),
                  BroadphaseKind::Fcl)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetDenseSampling, pick_place, std::string("pick-place"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet, std::string("pallet"), BroadphaseKind::Bullet)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetContinuous, pallet_fcl_broadphase, std::string("pallet"),
                  BroadphaseKind::Fcl)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_VetDenseSampling, pallet, std::string("pallet"))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
