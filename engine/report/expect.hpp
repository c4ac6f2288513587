#pragma once
// A scene's expected outcome (expect.json beside its cell and program): the verdict, the
// findings as (kind, bodies, segment and, for a Movemaster program, line), the grasp outcomes.
// Compared with a vet report, it says what changed; written from a report, it records what
// was found.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/report/report.hpp"

namespace olp {

/// The differences between `r` and `expect`, one human-readable line each; empty when the
/// report matches. Findings compare as a multiset of (kind, bodies as an unordered set,
/// segment, program line: absent and 0 for a `.pts`); grasps by point and object. Throws
/// InputError (naming `file`, "expect.json" when empty) when `expect` is not of the expected
/// shape.
std::vector<std::string> compareExpectation(const Report& r, const nlohmann::json& expect,
                                            const std::string& file = "");

/// What `r` found, in expect.json's shape (findings in report order, bodies sorted).
nlohmann::json expectationFromReport(const Report& r);

/// Reads and checks an expect.json file; throws InputError naming the file.
nlohmann::json loadExpectation(const std::string& path);

}  // namespace olp
