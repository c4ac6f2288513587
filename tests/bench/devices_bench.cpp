// The cost of a cell that moves (docs/devices.md): the palletising cell
// (scenes/devices/palletising) read, run with its devices and vetted as `olp vet` vets it, one
// thread, physics as the cell says; against the same bodies and the same trace with the boxes
// standing where they are picked.
//
// DevicesPalletising/cell: the whole of it, as `olp vet` does it: the program read, run with
// the devices (DeviceIo), the vetted world made (vettedWorld) and vetted with the parts' tracks.
// DevicesPalletising/vet: the vetting alone of that world, that trace and those tracks.
// DevicesPalletising/standing: the same world and trace (the same objects: the copies, the
// belt's and the stop's boxes), each box standing still at the stop, where the hand takes it,
// from when it came to rest there until it is taken, and off the cell before (a track of two
// samples); no box rides. The program cannot be run without its devices (it waits on the eye),
// so this case times the vetting alone: compare it with DevicesPalletising/vet, and see
// DevicesPalletising/cell less /vet for the read and the run.
//
//   build/tests/bench/olp_bench --benchmark_filter=DevicesPalletising

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "engine/devices/device_io.hpp"
#include "engine/devices/vetted_world.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/core/text.hpp"
#include "engine/vet/vet.hpp"
#include "robots/robots.hpp"

namespace {

const std::string kDir = std::string(OLP_SOURCE_DIR) + "/scenes/devices/palletising/";

const olp::Cell& palletisingCell() {
  static const olp::Cell cell =
      olp::loadCell(kDir + "palletising.olp", [](const std::string& m, const std::string& d) {
        return olp::robots::loadModel(m, {std::filesystem::path(d)});
      });
  return cell;
}

struct DeviceRun {
  olp::Program trace;
  olp::VettedWorld world;
};

// The program read and run with the cell's devices, and the world they made.
DeviceRun runWithDevices(const olp::Cell& cell, const std::string& text) {
  const olp::movemaster::MovemasterProgram mm =
      olp::movemaster::parseMovemaster(text, "palletising.mvm");
  olp::DeviceIo devices(cell);
  olp::movemaster::RunSettings s;
  s.io = &devices;
  olp::Program trace = olp::movemaster::runProgram(mm, cell, s);
  return {std::move(trace), olp::vettedWorld(cell, devices.clock())};
}

olp::vet::VetSettings settingsFor(const olp::Cell& cell, const olp::vet::DeviceMotion& devices) {
  olp::vet::VetSettings v;
  v.checks = cell.checks;
  v.devices = devices;
  return v;
}

void count(benchmark::State& state, const olp::Report& r, const olp::Program& trace) {
  state.counters["points"] = static_cast<double>(trace.points.size());
  state.counters["queries"] = static_cast<double>(r.distance_queries);
  state.counters["pairs"] = static_cast<double>(r.pairs_swept);
  state.counters["findings"] = static_cast<double>(r.findings.size());
  state.counters["path_s"] = r.cycle_time;
}

void DevicesPalletisingCell(benchmark::State& state) {
  const olp::Cell& cell = palletisingCell();
  const std::string text = olp::readTextFile(kDir + "palletising.mvm");
  olp::Report r;
  olp::Program trace;
  for (auto _ : state) {
    const DeviceRun run = runWithDevices(cell, text);
    r = olp::vet::vetProgram(run.world.cell, run.trace, settingsFor(cell, run.world.devices),
                             "palletising.olp", "palletising.mvm");
    trace = run.trace;
    benchmark::DoNotOptimize(r.findings.size());
  }
  count(state, r, trace);
}
BENCHMARK(DevicesPalletisingCell)->Name("DevicesPalletising/cell")->Unit(benchmark::kMillisecond);

void DevicesPalletisingVet(benchmark::State& state) {
  const olp::Cell& cell = palletisingCell();
  const DeviceRun run = runWithDevices(cell, olp::readTextFile(kDir + "palletising.mvm"));
  const olp::vet::VetSettings v = settingsFor(cell, run.world.devices);
  olp::Report r;
  for (auto _ : state) {
    r = olp::vet::vetProgram(run.world.cell, run.trace, v, "palletising.olp", "palletising.mvm");
    benchmark::DoNotOptimize(r.findings.size());
  }
  count(state, r, run.trace);
}
BENCHMARK(DevicesPalletisingVet)->Name("DevicesPalletising/vet")->Unit(benchmark::kMillisecond);

// Each track cut to where its part stands at its end (taken: at the stop, where the hand took
// it), from the first sample at that pose on: the part appears there and stands still.
olp::vet::DeviceMotion standing(olp::vet::DeviceMotion m) {
  for (olp::vet::CarriedPart& c : m.carried) {
    const olp::Pose& last = c.track.back().X_SO;
    size_t k = 0;
    while (!c.track[k].X_SO.isApprox(last, 1e-9)) ++k;
    c.track = {{c.track[k].t, last}, {c.track.back().t, last}};
  }
  return m;
}

void DevicesPalletisingStanding(benchmark::State& state) {
  const olp::Cell& cell = palletisingCell();
  const DeviceRun run = runWithDevices(cell, olp::readTextFile(kDir + "palletising.mvm"));
  const olp::vet::VetSettings v = settingsFor(cell, standing(run.world.devices));
  olp::Report r;
  for (auto _ : state) {
    r = olp::vet::vetProgram(run.world.cell, run.trace, v, "palletising.olp", "palletising.mvm");
    benchmark::DoNotOptimize(r.findings.size());
  }
  count(state, r, run.trace);
}
BENCHMARK(DevicesPalletisingStanding)
    ->Name("DevicesPalletising/standing")
    ->Unit(benchmark::kMillisecond);

}  // namespace
