// A Movemaster program of 10,000 lines (5,000 PD and 5,000 MO) read (MovemasterParse) and read
// and run into its trace (MovemasterRun), without vetting, in the pick-place cell.
//
//   build/tests/bench/olp_bench --benchmark_filter='Movemaster'

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/movemaster/run.hpp"
#include "robots/robots.hpp"

namespace {

std::string tenThousandLines() {
  std::string text;
  for (int i = 0; i < 5000; ++i) {
    const int a = i % 600 + 1;
    text += fmt::format("PD {}, {}.0, 300.0, {}.0, -90.0, 0.0\nMO {}, O\n", a, (i % 7) * 20 - 60,
                        100 + (i % 5) * 10, a);
  }
  return text;
}

void MovemasterParse(benchmark::State& state) {
  const std::string text = tenThousandLines();
  for (auto _ : state) benchmark::DoNotOptimize(olp::movemaster::parseMovemaster(text, "big.mvm"));
}
BENCHMARK(MovemasterParse)->Unit(benchmark::kMillisecond);

void MovemasterRun(benchmark::State& state) {
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/";
  const olp::Cell cell =
      olp::loadCell(dir + "pick-place.olp", [](const std::string& m, const std::string& d) {
        return olp::robots::loadModel(m, {std::filesystem::path(d)});
      });
  const std::string text = tenThousandLines();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        olp::movemaster::runProgram(olp::movemaster::parseMovemaster(text, "big.mvm"), cell));
}
BENCHMARK(MovemasterRun)->Unit(benchmark::kMillisecond);

}  // namespace
