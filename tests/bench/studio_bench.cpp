// The studio's jog: inverse and forward kinematics and the live clearance over the whole
// cell, as the server answers one slider step (budget: under 2 ms for the pallet cell).
//
//   build-bench/tests/bench/olp_bench --benchmark_filter=StudioJog

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/studio/studio.hpp"
#include "robots/robots.hpp"

namespace {

std::unique_ptr<olp::studio::Studio> openScene(const std::string& name) {
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/" + name + "/";
  olp::Cell cell = olp::loadCell(dir + name + ".olp", [](const std::string& model, const std::string& d) {
    return olp::robots::loadModel(model, {std::filesystem::path(d)});
  });
  return std::make_unique<olp::studio::Studio>(std::move(cell), olp::loadProgram(dir + name + ".pts"));
}

// Up and down by 1 mm in world z from each of the program's points in turn, so that the
// clearance is measured near the parts the program handles as well as in the open.
void BM_StudioJog(benchmark::State& state, const std::string& name, olp::studio::Axis axis,
                  olp::studio::Frame frame) {
  auto s = openScene(name);
  const int n = static_cast<int>(s->program().points.size());
  int k = 0, done = 0, refused = 0;
  double sign = 1;
  for (auto _ : state) {
    if (done % 64 == 0) {
      state.PauseTiming();
      (void)s->selectPoint(k);
      k = (k + 1) % n;
      state.ResumeTiming();
    }
    const olp::studio::Result r = s->jog(frame, axis, sign, false);
    sign = -sign;
    ++done;
    if (!r) ++refused;
    benchmark::DoNotOptimize(s->clearance().distance);
  }
  state.counters["refused"] = refused;
}

using olp::studio::Axis;
using olp::studio::Frame;
BENCHMARK_CAPTURE(BM_StudioJog, pallet_world_z, std::string("pallet"), Axis::Z, Frame::World)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioJog, pallet_tool_x, std::string("pallet"), Axis::X, Frame::Tool)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioJog, pallet_pitch, std::string("pallet"), Axis::Pitch, Frame::World)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioJog, pick_place_world_z, std::string("pick-place"), Axis::Z, Frame::World)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
