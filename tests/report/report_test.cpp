// The report's text and verdict, against reports built by hand; the finding kinds' names.

#include "engine/report/report.hpp"

#include <gtest/gtest.h>

#include <string_view>
#include <vector>

namespace olp {
namespace {

Finding finding(FindingKind kind, Severity s, int point, const std::string& body) {
  Finding f;
  f.kind = kind;
  f.severity = s;
  f.point = point;
  f.bodies = {body};
  f.message = body + " " + std::string(name(kind));
  return f;
}

TEST(ReportText, PlacementsSayOkMovedOrFailed) {
  Report r;
  r.placements = {{8, "brick", true, 0.1, 0.0}, {16, "slab", false, 4.0, 0.0},
                  {24, "cube", false, 18.0, 49.4}};
  r.findings = {finding(FindingKind::PlacementDrift, Severity::Warn, 16, "slab"),
                finding(FindingKind::Dropped, Severity::Fail, 24, "cube")};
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
  r.findings = {finding(FindingKind::NearMiss, Severity::Warn, 0, "x")};
  EXPECT_EQ(r.verdict(), "warn");
  r.findings.push_back(finding(FindingKind::Collision, Severity::Fail, 0, "y"));
  EXPECT_EQ(r.verdict(), "fail");
}

// Every kind has a name, and the name reads back as its kind (that the table lists each kind
// once under a name of its own is checked where it is defined, distinctNames).
// The one gate: a row per verdict, with and without --strict.
TEST(ReportGate, FailsOnFailuresAndWithStrictOnWarnings) {
  struct Row {
    std::vector<Severity> severities;
    const char* verdict;
    bool passes, passes_strict;
  };
  const Row rows[] = {{{}, "pass", true, true},
                      {{Severity::Warn}, "warn", true, false},
                      {{Severity::Fail}, "fail", false, false},
                      {{Severity::Warn, Severity::Fail}, "fail", false, false}};
  for (const Row& row : rows) {
    Report r;
    for (Severity s : row.severities) r.findings.push_back(finding(FindingKind::NearMiss, s, 0, "x"));
    EXPECT_EQ(r.verdict(), row.verdict);
    EXPECT_EQ(r.passes(false), row.passes) << row.verdict;
    EXPECT_EQ(r.passes(true), row.passes_strict) << row.verdict;
  }
}

TEST(FindingKinds, EachHasItsOwnNameThatReadsBack) {
  static_assert(distinctNames(kFindingKinds));
  for (const auto& [kind, kind_name] : kFindingKinds) {
    EXPECT_FALSE(kind_name.empty());
    EXPECT_EQ(name(kind), kind_name);
    EXPECT_EQ(parseFindingKind(kind_name), kind) << kind_name;
  }
  // The names the reports have always written (docs/report.md, "JSON").
  EXPECT_EQ(name(FindingKind::SelfCollision), "self_collision");
  EXPECT_EQ(name(FindingKind::PdAmbiguous), "pd_ambiguous");
  EXPECT_EQ(name(FindingKind::Disturbed), "disturbed");
  EXPECT_EQ(parseFindingKind("Collision"), std::nullopt);
  EXPECT_EQ(parseFindingKind(""), std::nullopt);
}

TEST(Severities, TheReportsNamesAndTheTextLabel) {
  // The JSON report and the 3D view's document write the name; the text reports the label.
  EXPECT_EQ(name(Severity::Warn), "warn");
  EXPECT_EQ(name(Severity::Fail), "fail");
  EXPECT_EQ(label(Severity::Warn), "warn");
  EXPECT_EQ(label(Severity::Fail), "FAIL");
  EXPECT_EQ(valueIn(kSeverities, "fail"), Severity::Fail);
  EXPECT_EQ(valueIn(kSeverities, "FAIL"), std::nullopt);
}

}  // namespace
}  // namespace olp
