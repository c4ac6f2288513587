#include "engine/report/expect.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"

namespace olp {

namespace {

using nlohmann::json;

// A finding as a scene's expectation sees it: bodies sorted so that the pair is unordered; the
// program line of a Movemaster program's finding (0 for a `.pts`).
using Key = std::tuple<FindingKind, std::vector<std::string>, int, int>;

Key keyOf(FindingKind kind, std::vector<std::string> bodies, int segment, int line) {
  std::sort(bodies.begin(), bodies.end());
  return {kind, std::move(bodies), segment, line};
}

std::string describe(const Key& k) {
  const auto& [kind, bodies, segment, line] = k;
  std::string b;
  for (size_t i = 0; i < bodies.size(); ++i) b += (i ? ", " : "") + bodies[i];
  return fmt::format("{} [{}] in segment {}{}", name(kind), b, segment,
                     line ? fmt::format(" at line {}", line) : "");
}

// "collision, near_miss, ..., disturbed".
std::string kindNames() {
  std::string out;
  for (const auto& [kind, kind_name] : kFindingKinds)
    out += (out.empty() ? "" : ", ") + std::string(kind_name);
  return out;
}

[[noreturn]] void bad(const std::string& file, const std::string& what) {
  throw InputError(file.empty() ? "expect.json" : file, 0, what);
}

void check(const json& e, const std::string& file) {
  if (!e.is_object()) bad(file, "expected a JSON object {\"verdict\", \"findings\", \"grasps\"}");
  for (const auto& [k, v] : e.items())
    if (k != "verdict" && k != "findings" && k != "grasps")
      bad(file, fmt::format("unknown key '{}': expected verdict, findings or grasps", k));
  if (!e.contains("verdict") || !e["verdict"].is_string())
    bad(file, "expected \"verdict\": \"pass\", \"warn\" or \"fail\"");
  const std::string v = e["verdict"].get<std::string>();
  if (v != "pass" && v != "warn" && v != "fail")
    bad(file, fmt::format("verdict: expected \"pass\", \"warn\" or \"fail\", got \"{}\"", v));
  if (e.contains("findings")) {
    if (!e["findings"].is_array()) bad(file, "findings: expected an array");
    size_t i = 0;
    for (const json& f : e["findings"]) {
      const std::string at = fmt::format("findings[{}]", i++);
      if (!f.is_object() || !f.contains("kind") || !f["kind"].is_string())
        bad(file, at + ": expected an object with \"kind\" (a string)");
      if (const std::string kind = f["kind"].get<std::string>(); !parseFindingKind(kind))
        bad(file, fmt::format("{}: kind: expected one of {}, got \"{}\"", at, kindNames(), kind));
      if (!f.contains("bodies") || !f["bodies"].is_array())
        bad(file, at + ": expected \"bodies\": an array of body names");
      for (const json& b : f["bodies"])
        if (!b.is_string()) bad(file, at + ": bodies: expected strings");
      if (!f.contains("segment") || !f["segment"].is_number_integer())
        bad(file, at + ": expected \"segment\": an integer");
      if (f.contains("line") && (!f["line"].is_number_integer() || f["line"].get<long>() < 1))
        bad(file, at + ": expected \"line\": a program line, an integer from 1");
    }
  }
  if (e.contains("grasps")) {
    if (!e["grasps"].is_array()) bad(file, "grasps: expected an array");
    size_t i = 0;
    for (const json& g : e["grasps"]) {
      const std::string at = fmt::format("grasps[{}]", i++);
      if (!g.is_object() || !g.contains("point") || !g["point"].is_number_integer())
        bad(file, at + ": expected an object with \"point\" (an integer)");
      if (!g.contains("object") || !g["object"].is_string())
        bad(file, at + ": expected \"object\": a name");
      if (!g.contains("ok") || !g["ok"].is_boolean()) bad(file, at + ": expected \"ok\": true or false");
    }
  }
}

}  // namespace

std::vector<std::string> compareExpectation(const Report& r, const json& expect,
                                            const std::string& file) {
  check(expect, file);
  std::vector<std::string> diffs;
  const std::string want = expect["verdict"].get<std::string>();
  if (r.verdict() != want) diffs.push_back(fmt::format("verdict {}, expected {}", r.verdict(), want));

  // Findings: a multiset; each found finding uses up one expected one of the same key.
  std::map<Key, int> expected;
  std::vector<Key> expected_order;
  if (expect.contains("findings"))
    for (const json& f : expect["findings"]) {
      Key k = keyOf(*parseFindingKind(f["kind"].get<std::string>()),
                    f["bodies"].get<std::vector<std::string>>(), f["segment"].get<int>(),
                    f.value("line", 0));
      if (expected[k]++ == 0) expected_order.push_back(k);
    }
  std::vector<std::string> unexpected;
  for (const Finding& f : r.findings) {
    Key k = keyOf(f.kind, f.bodies, f.segment, f.line);
    auto it = expected.find(k);
    if (it != expected.end() && it->second > 0)
      --it->second;
    else
      unexpected.push_back("unexpected finding: " + describe(k) +
                           (f.message.empty() ? "" : " (" + f.message + ")"));
  }
  for (const Key& k : expected_order)
    for (int n = expected[k]; n > 0; --n) diffs.push_back("missing finding: " + describe(k));
  diffs.insert(diffs.end(), unexpected.begin(), unexpected.end());

  // Grasps, by (point, object).
  std::map<std::pair<int, std::string>, bool> found;
  for (const GraspOutcome& g : r.grasps) found[{g.point, g.object}] = g.ok;
  std::map<std::pair<int, std::string>, bool> wanted;
  if (expect.contains("grasps"))
    for (const json& g : expect["grasps"]) {
      std::pair<int, std::string> k{g["point"].get<int>(), g["object"].get<std::string>()};
      const bool ok = g["ok"].get<bool>();
      wanted[k] = ok;
      auto it = found.find(k);
      if (it == found.end())
        diffs.push_back(fmt::format("missing grasp of {} at point {}", k.second, k.first));
      else if (it->second != ok)
        diffs.push_back(fmt::format("grasp of {} at point {}: {}, expected {}", k.second, k.first,
                                    it->second ? "ok" : "not ok", ok ? "ok" : "not ok"));
    }
  for (const GraspOutcome& g : r.grasps)
    if (!wanted.count({g.point, g.object}))
      diffs.push_back(fmt::format("unexpected grasp of {} at point {} ({})", g.object, g.point,
                                  g.ok ? "ok" : "not ok"));
  return diffs;
}

json expectationFromReport(const Report& r) {
  json e;
  e["verdict"] = r.verdict();
  e["findings"] = json::array();
  for (const Finding& f : r.findings) {
    std::vector<std::string> bodies = f.bodies;
    std::sort(bodies.begin(), bodies.end());
    json ef = {{"kind", name(f.kind)}, {"bodies", bodies}, {"segment", f.segment}};
    if (f.line) ef["line"] = f.line;  // a Movemaster program's line
    e["findings"].push_back(ef);
  }
  e["grasps"] = json::array();
  for (const GraspOutcome& g : r.grasps)
    e["grasps"].push_back({{"point", g.point}, {"object", g.object}, {"ok", g.ok}});
  return e;
}

json loadExpectation(const std::string& path) {
  const std::string text = readTextFile(path);
  json e = json::parse(text, nullptr, false);
  if (e.is_discarded())
    bad(path, "expected JSON: {\"verdict\": ..., \"findings\": [...], \"grasps\": [...]}");
  check(e, path);
  return e;
}

}  // namespace olp
