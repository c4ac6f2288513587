#pragma once
// The vet report (docs/report.md) of the checks of docs/vetting.md: findings, per-segment
// clearance, grasps, placements; as JSON (format "olp-vet-report", version 1) and as text for
// people.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/core/names.hpp"
#include "engine/core/pose.hpp"

namespace olp {

enum class Severity { Warn, Fail };
inline constexpr NameTable<Severity, 2> kSeverities = {{{Severity::Warn, "warn"},
                                                       {Severity::Fail, "fail"}}};
static_assert(distinctNames(kSeverities));
/// "warn" or "fail", as the reports and the 3D view's document write a finding's severity.
constexpr std::string_view name(Severity s) {
  return nameIn(kSeverities, s);
}
/// The text reports' label of a finding: "FAIL", in capitals to stand out, or "warn".
constexpr std::string_view label(Severity s) {
  return s == Severity::Fail ? "FAIL" : name(s);
}

/// What a finding is (docs/vetting.md, "Findings"). A new kind gets its row in kFindingKinds.
enum class FindingKind {
  Collision,
  NearMiss,
  SelfCollision,
  JointLimit,
  Unreachable,
  PdAmbiguous,
  MissedGrasp,
  GraspCrush,
  OpenGrasp,
  ReleaseClosed,
  PlacementDrift,
  Dropped,
  Disturbed,
  ControllerError,
  Runaway,
};

/// Each kind's name, as every report writes it and expect.json reads it (docs/report.md, "JSON").
inline constexpr NameTable<FindingKind, 15> kFindingKinds = {{
    {FindingKind::Collision, "collision"},
    {FindingKind::NearMiss, "near_miss"},
    {FindingKind::SelfCollision, "self_collision"},
    {FindingKind::JointLimit, "joint_limit"},
    {FindingKind::Unreachable, "unreachable"},
    {FindingKind::PdAmbiguous, "pd_ambiguous"},
    {FindingKind::MissedGrasp, "missed_grasp"},
    {FindingKind::GraspCrush, "grasp_crush"},
    {FindingKind::OpenGrasp, "open_grasp"},
    {FindingKind::ReleaseClosed, "release_closed"},
    {FindingKind::PlacementDrift, "placement_drift"},
    {FindingKind::Dropped, "dropped"},
    {FindingKind::Disturbed, "disturbed"},
    {FindingKind::ControllerError, "controller_error"},
    {FindingKind::Runaway, "runaway"},
}};
static_assert(distinctNames(kFindingKinds));

/// "collision", "near_miss", ...
constexpr std::string_view name(FindingKind kind) {
  return nameIn(kFindingKinds, kind);
}
/// The kind named `name`; nullopt for a name no kind has.
constexpr std::optional<FindingKind> parseFindingKind(std::string_view name) {
  return valueIn(kFindingKinds, name);
}

struct Finding {
  FindingKind kind = FindingKind::Collision;
  Severity severity = Severity::Fail;
  int segment = 0;   ///< the segment of t_worst (0: before any motion)
  int point = 0;     ///< the program point a finding at a point concerns (0: none)
  std::vector<std::string> bodies;
  double t_start = 0, t_end = 0, t_worst = 0;
  std::optional<double> distance;  ///< mm at t_worst (negative: penetration depth)
  std::vector<Vec3> points;        ///< nearest or deepest points in {S}
  /// Where a moved part came to rest (`disturbed`, `dropped`, `placement_drift`), in {S}.
  std::optional<Pose> rest_pose;
  std::string message;
  /// For a program run from robot code (docs/movemaster.md): the line of the program file the
  /// finding concerns (0: none) and its command.
  int line = 0;
  std::string command;
};

struct SegmentSummary {
  int index = 0, from_point = 0, to_point = 0;
  double t_start = 0, t_end = 0;
  std::optional<double> min_clearance;  ///< the closest unexpected pair within reach, mm
  std::array<std::string, 2> closest;
  std::string limiting_joint;  ///< a joint's name, "gripper" or ""
  /// mm: the tool point's largest distance from the straight line between its positions at
  /// the segment's ends (small for a straight-line move; large where one would help).
  double tool_deviation = 0;
};

struct GraspOutcome {
  int point = 0;
  std::string object;
  bool ok = false;
  std::array<double, 2> finger_gaps{};  ///< left, right: mm from each finger to the object
};

struct PlacementOutcome {
  int point = 0;
  std::string object;
  bool ok = true;
  double drift = 0, tilt = 0;  ///< mm, deg from the pose at release
};

/// The smallest distance the check measured for a pair of bodies over the whole path.
struct PairMinimum {
  std::array<std::string, 2> bodies;
  double distance = 0;  ///< mm
  double t = 0;         ///< s
  bool expected = false;  ///< proximity of this pair was expected at that moment
};

/// The parts a cell's devices brought in, as the run simulated them (docs/devices.md, "The
/// parts' tally"): the parts its belts carried or its feeders made, those the robot took and
/// let go, those that went off a belt's end.
struct DeviceTally {
  int parts_in = 0, placed = 0, dropped = 0;
  /// s of the cycle per part placed, and parts placed an hour; nullopt when none was placed.
  std::optional<double> perPart(double cycle_time) const;
  std::optional<double> perHour(double cycle_time) const;
};

struct Report {
  std::string cell, program, robot;
  double clearance = 0, tolerance = 0, grasp_tolerance = 0;
  bool physics = false;
  double cycle_time = 0;
  std::vector<SegmentSummary> segments;
  std::vector<Finding> findings;  ///< sorted by time
  std::vector<GraspOutcome> grasps;
  std::vector<PlacementOutcome> placements;
  /// Every pair the check measured (within clearance + horizon at some time), for pictures
  /// and cross-checks; not part of the JSON report.
  std::vector<PairMinimum> pair_minima;
  long distance_queries = 0;
  /// Pairs the sweep measured, each counted once per stretch of the path it was swept over.
  long pairs_swept = 0;
  /// The parts' tally of a cell with devices; none for a cell without.
  std::optional<DeviceTally> devices;
  double elapsed_ms = 0;

  /// "pass" (no findings), "warn" (warnings only) or "fail".
  std::string verdict() const;
  bool hasFailures() const;
  bool hasWarnings() const;
  /// The gate every user of a verdict applies (`olp vet`'s exit, `olp export`'s refusal, the
  /// studio's export and its "passes"): no failure, and with `strict` no warning either.
  bool passes(bool strict) const;
};

/// The JSON report of docs/report.md ("JSON"), as text (two-space indentation).
std::string reportJson(const Report& r);
/// One finding as the JSON report and the 3D view's scene document both write it: times
/// rounded to 1e-6 s, distances and points to 1e-4 mm; `point`, `line`, `rest_pose` only
/// where the finding has them.
nlohmann::json findingJson(const Finding& f);

/// JSON text as every writer of JSON writes it (`indent` as nlohmann's dump: -1 for one line):
/// strings that are not UTF-8 (a file name of Latin-1 bytes) have each bad byte replaced by
/// U+FFFD, so that a name never stops a report from being written.
std::string jsonText(const nlohmann::json& j, int indent = -1);
/// The report for people.
std::string reportText(const Report& r);
/// The tally's line of the report, as text and HTML write it: "parts: 4 in, 3 placed, 0
/// dropped; 12.500 s a part, 288.0 parts an hour" ("none placed" for the figures when none
/// was).
std::string deviceTallyText(const DeviceTally& d, double cycle_time);

}  // namespace olp
