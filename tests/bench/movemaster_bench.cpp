// A Movemaster program of 10,000 lines (5,000 PD and 5,000 MO) read (MovemasterParse) and read
// and run into its trace (MovemasterRun), without vetting, in the pick-place cell. The clock
// of the run times each move: MovemasterMoveTimes/timeSegment times the trace's 4,999 moves
// as the run does, MovemasterMoveTimes/pathBuild as the run did before timeSegment (a Path
// built for each move's two points), both in the same run.
//
//   build/tests/bench/olp_bench --benchmark_filter='Movemaster'

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/path.hpp"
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

const olp::Cell& pickPlaceCell() {
  static const olp::Cell cell = olp::loadCell(
      std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/pick-place.olp",
      [](const std::string& m, const std::string& d) {
        return olp::robots::loadModel(m, {std::filesystem::path(d)});
      });
  return cell;
}

void MovemasterRun(benchmark::State& state) {
  const olp::Cell& cell = pickPlaceCell();
  const std::string text = tenThousandLines();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        olp::movemaster::runProgram(olp::movemaster::parseMovemaster(text, "big.mvm"), cell));
}
BENCHMARK(MovemasterRun)->Unit(benchmark::kMillisecond);

// The robot time of every move of the run's trace: 0 times it with timeSegment, 1 with a Path
// of the move's two points.
void MovemasterMoveTimes(benchmark::State& state) {
  const olp::Cell& cell = pickPlaceCell();
  const olp::RobotInstance& r = cell.robots.front();
  const olp::Program trace =
      olp::movemaster::runProgram(olp::movemaster::parseMovemaster(tenThousandLines(), "big.mvm"),
                                  cell);
  const bool build = state.range(0) == 1;
  state.SetLabel(build ? "pathBuild" : "timeSegment");
  for (auto _ : state) {
    double t = 0;
    for (size_t k = 1; k < trace.points.size(); ++k) {
      if (build) {
        olp::Program two;
        two.path = trace.path;
        two.points = {trace.points[k - 1], trace.points[k]};
        two.lines = {trace.lines[k - 1], trace.lines[k]};
        t += olp::Path::build(r, two).cycleTime();
      } else {
        t += olp::timeSegment(r.model, r.X_WT, trace, k - 1, k).duration;
      }
    }
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(MovemasterMoveTimes)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
