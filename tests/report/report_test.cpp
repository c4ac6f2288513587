// The report's text and verdict, against reports built by hand.

#include "engine/report/report.hpp"

#include <gtest/gtest.h>

namespace olp {
namespace {

Finding finding(const std::string& kind, Severity s, int point, const std::string& body) {
  Finding f;
  f.kind = kind;
  f.severity = s;
  f.point = point;
  f.bodies = {body};
  f.message = body + " " + kind;
  return f;
}

TEST(ReportText, PlacementsSayOkMovedOrFailed) {
  Report r;
  r.placements = {{8, "brick", true, 0.1, 0.0}, {16, "slab", false, 4.0, 0.0},
                  {24, "cube", false, 18.0, 49.4}};
  r.findings = {finding("placement_drift", Severity::Warn, 16, "slab"),
                finding("dropped", Severity::Fail, 24, "cube")};
  const std::string t = reportText(r);
  EXPECT_NE(t.find("placement at point 8: brick ok (drift 0.10 mm, tilt 0.00 deg)\n"), t.npos) << t;
  EXPECT_NE(t.find("placement at point 16: slab moved (drift 4.00 mm, tilt 0.00 deg)\n"), t.npos) << t;
  EXPECT_NE(t.find("placement at point 24: cube FAILED (drift 18.00 mm, tilt 49.40 deg)\n"), t.npos) << t;
  EXPECT_NE(t.find("FAIL dropped: cube dropped\n"), t.npos) << t;
  EXPECT_EQ(r.verdict(), "fail");
}

TEST(ReportText, VerdictFollowsTheWorstFinding) {
  Report r;
  EXPECT_EQ(r.verdict(), "pass");
  r.findings = {finding("near_miss", Severity::Warn, 0, "x")};
  EXPECT_EQ(r.verdict(), "warn");
  r.findings.push_back(finding("collision", Severity::Fail, 0, "y"));
  EXPECT_EQ(r.verdict(), "fail");
}

}  // namespace
}  // namespace olp
