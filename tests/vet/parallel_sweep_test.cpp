// The sweep's work split: windows kept short where the robot moves fast, so that far clutter
// is never measured, and runs of windows swept on several threads with the same report as on
// one.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "engine/core/error.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/vet/vet.hpp"
#include "robots/robots.hpp"

namespace olp::vet {
namespace {

struct Scene {
  Cell cell;
  Program program;
};

Scene bundled(const std::string& name) {
  const std::string dir = std::string(OLP_SOURCE_DIR) + "/scenes/" + name + "/";
  Scene s;
  const std::string base = name.substr(name.find_last_of('/') + 1);
  s.cell = loadCell(dir + base + ".olp", [](const std::string& model, const std::string& d) {
    return robots::loadModel(model, {std::filesystem::path(d)});
  });
  s.program = loadProgram(dir + base + ".pts");
  checkProgramForCell(s.program, s.cell);
  return s;
}

VetResult vetWith(const Scene& s, int jobs, bool physics) {
  VetSettings v;
  v.checks = s.cell.checks;
  v.checks.physics = physics;
  v.jobs = jobs;
  VetResult r = vetProgramTraced(s.cell, s.program, v, "cell.olp", "prog.pts");
  r.report.elapsed_ms = 0;  // the one field that is a measurement of this run
  return r;
}

void expectSameCurve(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_EQ(a.curve[i].t, b.curve[i].t) << i;
    EXPECT_EQ(a.curve[i].distance, b.curve[i].distance) << i;
    EXPECT_EQ(a.curve[i].bodies, b.curve[i].bodies) << i;
  }
}

TEST(ParallelSweep, ReportIsTheSameOnOneThreadOrFour) {
  const Scene s = bundled("pallet");
  const VetResult one = vetWith(s, 1, false), four = vetWith(s, 4, false);
  EXPECT_EQ(reportJson(one.report), reportJson(four.report));
  EXPECT_EQ(one.report.distance_queries, four.report.distance_queries);
  EXPECT_EQ(one.report.pairs_swept, four.report.pairs_swept);
  expectSameCurve(one.trace, four.trace);
  ASSERT_EQ(one.report.pair_minima.size(), four.report.pair_minima.size());
  for (size_t i = 0; i < one.report.pair_minima.size(); ++i) {
    EXPECT_EQ(one.report.pair_minima[i].bodies, four.report.pair_minima[i].bodies);
    EXPECT_EQ(one.report.pair_minima[i].distance, four.report.pair_minima[i].distance);
  }
}

// The runs of windows are appended where the one before ends: the clearance curve goes on in
// time without a repeated or a backward moment at the runs' borders (the pallet task has 25
// runs), and it covers the path to its end.
TEST(ParallelSweep, CurveRunsOnInTimeAcrossTheRuns) {
  const Scene s = bundled("pallet");
  const VetResult r = vetWith(s, 2, false);
  const std::vector<CurveSample>& c = r.trace.curve;
  ASSERT_GT(c.size(), 100u);
  for (size_t i = 1; i < c.size(); ++i) ASSERT_LT(c[i - 1].t, c[i].t) << i;
  EXPECT_NEAR(c.back().t, r.report.cycle_time, 1e-6);
}

TEST(ParallelSweep, FailingProgramGivesTheSameFindingsOnThreeThreads) {
  const Scene s = bundled("faults/fixture-collision");
  const VetResult one = vetWith(s, 1, true), three = vetWith(s, 3, true);
  ASSERT_EQ(one.report.verdict(), "fail");
  EXPECT_EQ(reportJson(one.report), reportJson(three.report));
}

// Boxes on the floor behind the robot, 300 mm and more from anything that moves: the sweep
// must not measure a single pair more with them than without.
TEST(ParallelSweep, FarClutterIsNeverMeasured) {
  const Scene plain = bundled("pick-place");
  Scene cluttered = plain;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 20; ++c) {
      Object ob;
      ob.index = static_cast<int>(cluttered.cell.objects.size()) + 1;
      ob.name = "clutter_" + std::to_string(r * 20 + c + 1);
      ob.shape = Shape::makeBox(4, 4, 4);
      ob.X_SO = Pose::Identity();
      ob.X_SO.translation() = Vec3(-380.0 + 40.0 * c, -420.0 - 10.0 * r, 0.0);
      ob.physics.fixed = true;
      cluttered.cell.objects.push_back(ob);
    }
  for (auto& row : cluttered.program.held) row.resize(cluttered.cell.objects.size(), false);
  const VetResult a = vetWith(plain, 1, false), b = vetWith(cluttered, 1, false);
  EXPECT_EQ(a.report.verdict(), b.report.verdict());
  EXPECT_EQ(a.report.findings.size(), b.report.findings.size());
  EXPECT_EQ(a.report.pairs_swept, b.report.pairs_swept);
  EXPECT_EQ(a.report.distance_queries, b.report.distance_queries);
}

TEST(ParallelSweep, JobsOutOfRangeIsAnInputError) {
  VetSettings v;
  v.jobs = 0;
  EXPECT_THROW(v.validate(), InputError);
  v.jobs = 2;
  EXPECT_NO_THROW(v.validate());
}

}  // namespace
}  // namespace olp::vet
