// engine/vet/controller: points whose PD values the controller reads as another
// configuration are `pd_ambiguous` findings of the vet, one per point, failing the verdict.

#include <gtest/gtest.h>

#include <algorithm>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/vet/vet.hpp"
#include "support/fixture_scene.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

// From the fixture's start over the table, up to the arm raised with the hand tilted back over
// the waist axis (theta4 150: 155.1 mm behind it as the PD values are written), to the tool
// straight up within 1 mm of it, and back to the start.
constexpr const char* kProgram = R"(JOINT ANGLES
  1  1  0  7  1    0.0  37.563866  -88.036519   50.472653  0.0  0.0  60.0
  2  2  0  7  1   30.0  90.0         0.0       150.0       0.0  0.0  60.0
  3  3  0  7  1   30.0  90.0         0.0        89.8       0.0  0.0  60.0
  4  4  0  7  1    0.0  37.563866  -88.036519   50.472653  0.0  0.0  60.0
)";

TEST(VetController, PointsTheControllerReadsOtherwiseAreFindingsAtTheirPoints) {
  const Cell cell = parseCell(test::kFixtureCell, "cell.olp", "",
                              [](const std::string&, const std::string&) { return test::rvm1(); });
  const Program prog = parseProgram(kProgram, "raised.pts");
  vet::VetSettings vs;
  vs.checks = cell.checks;
  vs.checks.physics = false;
  const Report r = vet::vetProgram(cell, prog, vs, "cell.olp", "raised.pts");

  std::vector<const Finding*> pd;
  for (const Finding& f : r.findings)
    if (f.kind == FindingKind::PdAmbiguous) pd.push_back(&f);
  ASSERT_EQ(pd.size(), 2u) << reportText(r);
  EXPECT_EQ(pd[0]->point, 2);
  EXPECT_EQ(pd[0]->severity, Severity::Fail);
  // At its arrival, the end of segment 1, counted (as every finding at a point) in the
  // segment that leaves it.
  EXPECT_EQ(pd[0]->t_worst, r.segments[0].t_end);
  EXPECT_EQ(pd[0]->segment, 2);
  EXPECT_EQ(pd[0]->message.rfind("point 2: the tool point lies 155.1 mm behind the waist axis", 0),
            0u)
      << pd[0]->message;
  EXPECT_EQ(pd[1]->point, 3);
  EXPECT_EQ(pd[1]->message.rfind("point 3: the tool point lies 0.6 mm from the waist axis", 0), 0u)
      << pd[1]->message;
  EXPECT_EQ(r.verdict(), "fail");
  // The JSON report carries the kind and the point.
  const std::string json = reportJson(r);
  EXPECT_NE(json.find("\"kind\": \"pd_ambiguous\""), std::string::npos);
}

TEST(VetController, TheFixtureProgramHasNone) {
  const Cell cell = parseCell(test::kFixtureCell, "cell.olp", "",
                              [](const std::string&, const std::string&) { return test::rvm1(); });
  const Program prog = parseProgram(test::kFixtureProgram, "fixture.pts");
  vet::VetSettings vs;
  vs.checks = cell.checks;
  vs.checks.physics = false;
  const Report r = vet::vetProgram(cell, prog, vs, "cell.olp", "fixture.pts");
  EXPECT_TRUE(std::none_of(r.findings.begin(), r.findings.end(), [](const Finding& f) {
    return f.kind == FindingKind::PdAmbiguous;
  })) << reportText(r);
}

}  // namespace
}  // namespace olp
