// A Movemaster program of 10,000 lines (5,000 PD and 5,000 MO) read (MovemasterParse) and read
// and run into its trace (MovemasterRun), without vetting, in the pick-place cell. The clock
// of the run times each move: MovemasterMoveTimes/timeSegment times the trace's 4,999 moves
// as the run does, MovemasterMoveTimes/pathBuild as the run did before timeSegment (a Path
// built for each move's two points), both in the same run.
//
// MovemasterLoopVet/N: a pick-and-place of five commands (over the block, at it closing, up
// with it, down again opening, up) run N times by an RC loop in the stack cell, read, run and
// vetted without physics; MovemasterLoopPts/N vets the same points as a `.pts` (the run's trace
// written and read back before the clock starts). Per iteration the two should cost alike, and
// N = 1000 ten times N = 100.
//
//   build/tests/bench/olp_bench --benchmark_filter='Movemaster'

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <filesystem>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/path.hpp"
#include "engine/vet/vet.hpp"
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

const olp::Cell& stackCell() {
  static const olp::Cell cell = olp::loadCell(
      std::string(OLP_SOURCE_DIR) + "/scenes/movemaster/stack/stack.olp",
      [](const std::string& m, const std::string& d) {
        return olp::robots::loadModel(m, {std::filesystem::path(d)});
      });
  return cell;
}

// The five commands, N times, from stack.mvm's positions 1..3 (home, over the first block, at
// it). Each iteration's first move starts where the one before ended.
std::string pickPlaceLoop(long n) {
  return fmt::format(
      "NW\n"
      "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\n"
      "PD 2, 0.0, 260.0, 95.0, -90.0, 0.0\n"
      "PD 3, 0.0, 260.0, 15.0, -90.0, 0.0\n"
      "10 SP 7, H\n20 MO 1, O\n30 RC {}\n"
      "40 MO 2, O\n50 MO 3, C\n60 MO 2, C\n70 MO 3, O\n80 MO 2, O\n"
      "90 NX\n100 ED\nRN\n",
      n);
}

olp::vet::VetSettings noPhysics(const olp::Cell& cell) {
  olp::vet::VetSettings v;
  v.checks = cell.checks;
  v.checks.physics = false;
  return v;
}

void MovemasterLoopVet(benchmark::State& state) {
  const olp::Cell& cell = stackCell();
  const std::string text = pickPlaceLoop(state.range(0));
  const olp::vet::VetSettings v = noPhysics(cell);
  for (auto _ : state) {
    const olp::Program trace =
        olp::movemaster::runProgram(olp::movemaster::parseMovemaster(text, "loop.mvm"), cell);
    const olp::Report r = olp::vet::vetProgram(cell, trace, v, "stack.olp", "loop.mvm");
    if (!r.findings.empty()) state.SkipWithError("the loop has findings");
    benchmark::DoNotOptimize(r.findings.size());
  }
}
BENCHMARK(MovemasterLoopVet)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

void MovemasterLoopPts(benchmark::State& state) {
  const olp::Cell& cell = stackCell();
  const olp::Program pts = olp::parseProgram(
      olp::writeProgram(olp::movemaster::runProgram(
          olp::movemaster::parseMovemaster(pickPlaceLoop(state.range(0)), "loop.mvm"), cell)),
      "loop.pts");
  const olp::vet::VetSettings v = noPhysics(cell);
  for (auto _ : state) {
    const olp::Report r = olp::vet::vetProgram(cell, pts, v, "stack.olp", "loop.pts");
    if (!r.findings.empty()) state.SkipWithError("the loop has findings");
    benchmark::DoNotOptimize(r.findings.size());
  }
}
BENCHMARK(MovemasterLoopPts)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
