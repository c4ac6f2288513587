// Scene expectations (engine/report/expect.hpp): differences, multiset findings, bad files.

#include "engine/report/expect.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/core/error.hpp"

namespace olp {
namespace {

using nlohmann::json;

Finding finding(FindingKind kind, std::vector<std::string> bodies, int segment,
                Severity s = Severity::Fail) {
  Finding f;
  f.kind = kind;
  f.bodies = std::move(bodies);
  f.segment = segment;
  f.severity = s;
  return f;
}

Report twoCollisions() {
  Report r;
  r.findings = {finding(FindingKind::Collision, {"rvm1.finger_left", "pin"}, 3),
                finding(FindingKind::Collision, {"rvm1.finger_left", "pin"}, 3)};
  r.grasps = {{4, "block", true, {0, 0}}};
  return r;
}

bool mentions(const std::vector<std::string>& diffs, const std::string& text) {
  for (const auto& d : diffs)
    if (d.find(text) != std::string::npos) return true;
  return false;
}

TEST(Expect, ReportMatchesItsOwnExpectation) {
  const Report r = twoCollisions();
  EXPECT_TRUE(compareExpectation(r, expectationFromReport(r)).empty());
  const json e = expectationFromReport(r);
  EXPECT_EQ(e["verdict"], "fail");
  ASSERT_EQ(e["findings"].size(), 2u);
  EXPECT_EQ(e["findings"][0]["bodies"], json({"pin", "rvm1.finger_left"}));  // sorted
  EXPECT_EQ(e["grasps"][0], json({{"point", 4}, {"object", "block"}, {"ok", true}}));
}

TEST(Expect, BodiesAreAnUnorderedPair) {
  const json e = json::parse(R"({"verdict": "fail", "grasps": [{"point": 4, "object": "block", "ok": true}],
    "findings": [{"kind": "collision", "bodies": ["pin", "rvm1.finger_left"], "segment": 3},
                 {"kind": "collision", "bodies": ["rvm1.finger_left", "pin"], "segment": 3}]})");
  EXPECT_TRUE(compareExpectation(twoCollisions(), e).empty());
}

TEST(Expect, FindingsCompareAsAMultiset) {
  // One expected, two found: one is unexpected.
  json e = expectationFromReport(twoCollisions());
  e["findings"].erase(1);
  auto d = compareExpectation(twoCollisions(), e);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(mentions(d, "unexpected finding: collision [pin, rvm1.finger_left] in segment 3"));
  // Three expected, two found: one is missing.
  e = expectationFromReport(twoCollisions());
  e["findings"].push_back(e["findings"][0]);
  d = compareExpectation(twoCollisions(), e);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(mentions(d, "missing finding: collision [pin, rvm1.finger_left] in segment 3"));
}

TEST(Expect, SegmentAndKindMatter) {
  json e = expectationFromReport(twoCollisions());
  e["findings"][1]["segment"] = 4;
  auto d = compareExpectation(twoCollisions(), e);
  EXPECT_EQ(d.size(), 2u);
  EXPECT_TRUE(mentions(d, "missing finding: collision [pin, rvm1.finger_left] in segment 4"));
  EXPECT_TRUE(mentions(d, "unexpected finding: collision [pin, rvm1.finger_left] in segment 3"));
  e = expectationFromReport(twoCollisions());
  e["findings"][0]["kind"] = "near_miss";
  EXPECT_TRUE(mentions(compareExpectation(twoCollisions(), e), "missing finding: near_miss"));
}

// A Movemaster program's finding names its line, and the expectation keeps it.
TEST(Expect, AProgramLineMatters) {
  Report r;
  r.findings = {finding(FindingKind::ControllerError, {}, 5)};
  r.findings[0].line = 18;
  json e = expectationFromReport(r);
  EXPECT_EQ(e["findings"][0]["line"], 18);
  EXPECT_TRUE(compareExpectation(r, e).empty());
  e["findings"][0]["line"] = 17;
  const auto d = compareExpectation(r, e);
  EXPECT_TRUE(mentions(d, "missing finding: controller_error [] in segment 5 at line 17"));
  EXPECT_TRUE(mentions(d, "unexpected finding: controller_error [] in segment 5 at line 18"));
  // A `.pts` finding has no line, and its expectation none.
  EXPECT_FALSE(expectationFromReport(twoCollisions())["findings"][0].contains("line"));
}

TEST(Expect, VerdictAndGraspDifferences) {
  Report r = twoCollisions();
  json e = expectationFromReport(r);
  r.findings.clear();
  r.grasps[0].ok = false;
  r.grasps.push_back({12, "plate", true, {0, 0}});
  const auto d = compareExpectation(r, e);
  EXPECT_EQ(d.front(), "verdict pass, expected fail");
  EXPECT_TRUE(mentions(d, "grasp of block at point 4: not ok, expected ok"));
  EXPECT_TRUE(mentions(d, "unexpected grasp of plate at point 12"));
  EXPECT_EQ(d.size(), 5u);  // verdict, two missing findings, two grasps
  e["grasps"].push_back({{"point", 20}, {"object", "gone"}, {"ok", true}});
  EXPECT_TRUE(mentions(compareExpectation(r, e), "missing grasp of gone at point 20"));
}

TEST(Expect, WarnVerdict) {
  Report r;
  r.findings = {
      finding(FindingKind::NearMiss, {"rvm1.finger_left", "obstacle"}, 1, Severity::Warn)};
  EXPECT_EQ(expectationFromReport(r)["verdict"], "warn");
  EXPECT_TRUE(compareExpectation(r, expectationFromReport(r)).empty());
}

std::string errorOf(const json& e) {
  try {
    compareExpectation(Report{}, e, "scenes/x/expect.json");
  } catch (const InputError& err) {
    return err.what();
  }
  return "";
}

TEST(Expect, BadExpectationsNameTheFileAndWhatWasExpected) {
  EXPECT_EQ(errorOf(json::array()),
            "scenes/x/expect.json: expected a JSON object {\"verdict\", \"findings\", \"grasps\"}");
  EXPECT_EQ(errorOf(json::parse(R"({"findings": []})")),
            "scenes/x/expect.json: expected \"verdict\": \"pass\", \"warn\" or \"fail\"");
  EXPECT_EQ(errorOf(json::parse(R"({"verdict": "ok"})")),
            "scenes/x/expect.json: verdict: expected \"pass\", \"warn\" or \"fail\", got \"ok\"");
  EXPECT_EQ(errorOf(json::parse(R"({"verdict": "pass", "extra": 1})")),
            "scenes/x/expect.json: unknown key 'extra': expected verdict, findings or grasps");
  EXPECT_EQ(
      errorOf(json::parse(
          R"({"verdict": "pass", "findings": [{"kind": "crash", "bodies": [], "segment": 1}]})")),
      "scenes/x/expect.json: findings[0]: kind: expected one of collision, near_miss, "
      "self_collision, joint_limit, unreachable, pd_ambiguous, missed_grasp, grasp_crush, "
      "open_grasp, release_closed, placement_drift, dropped, disturbed, controller_error, "
      "runaway, got \"crash\"");
  EXPECT_EQ(errorOf(json::parse(R"({"verdict": "pass", "findings": [{"kind": "collision", "segment": 1}]})")),
            "scenes/x/expect.json: findings[0]: expected \"bodies\": an array of body names");
  EXPECT_EQ(errorOf(json::parse(R"({"verdict": "pass", "findings": [{"kind": "collision", "bodies": [], "segment": "1"}]})")),
            "scenes/x/expect.json: findings[0]: expected \"segment\": an integer");
  EXPECT_EQ(errorOf(json::parse(R"({"verdict": "pass", "findings": [{"kind": "runaway", "bodies": [], "segment": 1, "line": 0}]})")),
            "scenes/x/expect.json: findings[0]: expected \"line\": a program line, an integer from 1");
  EXPECT_EQ(errorOf(json::parse(R"({"verdict": "pass", "grasps": [{"point": 1, "object": "a"}]})")),
            "scenes/x/expect.json: grasps[0]: expected \"ok\": true or false");
}

TEST(Expect, LoadExpectationRejectsWhatIsNotJson) {
  const auto dir = std::filesystem::temp_directory_path() / "olp-expect-test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "expect.json").string();
  std::ofstream(path) << "{\"verdict\": \"pass\",";
  try {
    loadExpectation(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("expected JSON"), std::string::npos) << e.what();
  }
  std::ofstream(path) << R"({"verdict": "warn", "findings": [], "grasps": []})";
  EXPECT_EQ(loadExpectation(path)["verdict"], "warn");
  EXPECT_THROW(loadExpectation((dir / "none.json").string()), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace olp
