// The studio's jog: inverse and forward kinematics and the live clearance over the whole
// cell, as the server answers one slider step (budget: under 2 ms for the pallet cell), in
// the studio alone (StudioJog) and through the server's request handler (StudioApiJog).
//
//   build/tests/bench/olp_bench --benchmark_filter='Studio(Api)?Jog'

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <cstddef>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/studio/studio.hpp"
#include "robots/robots.hpp"
#include "tools/studio/api.hpp"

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

// The same jog as the server answers it: the request parsed, the studio's jog, the state as
// JSON for the answer and for the pages (the state and the log line pushed over the websocket,
// not the program): everything the server does for a slider step but the socket's bytes.
void BM_StudioApiJog(benchmark::State& state, const std::string& name) {
  auto s = openScene(name);
  std::size_t pushed = 0, messages = 0;
  olp::cli::StudioApi api(*s, "t", [&](const std::string& m, olp::web::Message) {
    pushed += m.size();
    ++messages;
  });
  const int n = static_cast<int>(s->program().points.size());
  olp::web::HttpRequest up, down;
  up.method = down.method = "POST";
  up.resource = down.resource = "/api/jog";
  up.headers = down.headers = {{"X-Olp-Token", "t"}, {"Host", "127.0.0.1"}};
  up.body = R"({"axis":"z","delta":1,"frame":"world"})";
  down.body = R"({"axis":"z","delta":-1,"frame":"world"})";
  int k = 0, done = 0, refused = 0;
  std::size_t answered = 0;
  for (auto _ : state) {
    if (done % 64 == 0) {
      state.PauseTiming();
      (void)s->selectPoint(k);
      k = (k + 1) % n;
      state.ResumeTiming();
    }
    const olp::web::HttpResponse r = api.handle(done % 2 ? down : up);
    ++done;
    if (r.status != 200) ++refused;
    answered += r.body.size();
    benchmark::DoNotOptimize(r.body.data());
  }
  state.counters["refused"] = static_cast<double>(refused);
  state.counters["answer_bytes"] = static_cast<double>(answered) / static_cast<double>(done);
  state.counters["pushed_bytes"] = static_cast<double>(pushed) / static_cast<double>(messages);
}

using olp::studio::Axis;
using olp::studio::Frame;
BENCHMARK_CAPTURE(BM_StudioApiJog, pallet, std::string("pallet"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioApiJog, pick_place, std::string("pick-place"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioJog, pallet_world_z, std::string("pallet"), Axis::Z, Frame::World)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioJog, pallet_tool_x, std::string("pallet"), Axis::X, Frame::Tool)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioJog, pallet_pitch, std::string("pallet"), Axis::Pitch, Frame::World)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_StudioJog, pick_place_world_z, std::string("pick-place"), Axis::Z, Frame::World)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
