#pragma once
// Expected contact (docs/vetting.md, "Expected contact"): which pairs of bodies may touch, and
// when. The rule is written here once; the sweep, the clearance curve, the segment summaries,
// physics (the hand passing through the part it approaches or leaves) and the tests all ask
// it, as every query in Drake honours one collision filter.
//
// A grasp or a release happens at a point k. Its approach runs from the start of the last
// segment before k in which the joints move up to the arrival at k; its retreat from the
// arrival at k to the end of the first segment after k in which the joints move. Every span
// begins and ends at one of Path::breakpoints(), so between two consecutive breakpoints each
// pair has one answer throughout.

#include <string>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/collision/model.hpp"
#include "engine/path/motion.hpp"

namespace olp::vet {

/// How a pair of bodies is checked.
enum class Contact {
  Skip,      ///< not checked at all (adjacent links, a base on what it stands on, `allow`
             ///< pairs, the fingers on the part they grasp: the grasp check's business)
  Expected,  ///< may touch: only a penetration beyond the tolerance is a finding
  Normal,    ///< closer than the clearance is a near miss
};

/// A closed span of time (s); empty when t1 < t0.
struct Span {
  double t0 = 0, t1 = -1;
  bool contains(double t) const { return t >= t0 && t <= t1; }
};

/// The approach to point `point` (0-based): from the start of the last segment ending by the
/// arrival at it in which the joints move, up to that arrival (just the arrival if none does).
Span approachTo(const Path& path, int point);
/// The retreat from point `point`: from the arrival at it to the end of the first segment
/// starting from then on in which the joints move (to the cycle time if none does).
Span retreatFrom(const Path& path, int point);

/// The spans of one hold (Motion::holds()).
struct HoldSpans {
  Span approach_grasp;    ///< approachTo(grasp point)
  Span held;              ///< grasp to release (to the cycle time when never released)
  Span retreat_grasp;     ///< retreatFrom(grasp point)
  Span approach_release;  ///< approachTo(release point); empty when never released
  Span retreat_release;   ///< retreatFrom(release point); empty when never released

  /// Whether the hand may meet its part while the part is free: approaching it to grasp it,
  /// or retreating from it once let go.
  bool handOnFreePart(double t) const {
    return approach_grasp.contains(t) || retreat_release.contains(t);
  }
  /// From the earliest start to the latest end of the spans that are not empty: every time
  /// one of them contains (empty when all are).
  Span whole() const;
};

HoldSpans holdSpans(const Path& path, const Hold& hold);

/// The rule for every pair of a cell's collision model over one motion.
class ExpectedContact {
 public:
  /// From `motion` as it runs (after physics set its rest poses: what a part touches when it
  /// is let go is read where it lies then), the collision model of the same cell and the
  /// cell's checks (allow, tolerance, grasp_tolerance). Both must outlive this.
  ///
  /// What stands on what is read at t = 0: a robot's base-frame links and every body within
  /// `tolerance` of them. What a part touches at its grasp and at its release (every other
  /// body but robot links within `grasp_tolerance`) is read at those moments.
  ExpectedContact(const Motion& motion, const collision::CollisionModel& model,
                  const CheckSettings& checks);

  /// The pair at time t (s).
  Contact at(const collision::BodyPair& pair, double t) const;
  /// The pair over [t0, t1], which must lie between two consecutive Path::breakpoints(): the
  /// answer at every moment inside it (the one at its middle).
  Contact over(const collision::BodyPair& pair, double t0, double t1) const {
    return at(pair, 0.5 * (t0 + t1));
  }

  /// Bodies of the moving robot (robot 0, not on its base frame) on the tool frame: the hand
  /// and its fingers.
  bool isHand(int body) const { return hand_[static_cast<size_t>(body)]; }
  /// Bodies of the moving robot that slide with the gripper opening.
  bool isFinger(int body) const { return finger_[static_cast<size_t>(body)]; }
  /// Two robot links of one robot on the same or neighbouring frames.
  bool adjacentLinks(int a, int b) const;
  /// A robot's base-frame link and a body it stands on at t = 0 (a < b).
  bool standsOn(const collision::BodyPair& pair) const;
  /// A pair named by the checks' `allow` patterns.
  bool allowed(int a, int b) const;

 private:
  const Motion* motion_;
  const collision::CollisionModel* model_;
  const CheckSettings* checks_;
  std::vector<bool> hand_, finger_;
  std::vector<int> frame_;  ///< per robot-link body: its frame (0..n, n + 1 the tool), else -1
  std::vector<collision::BodyPair> stands_on_;  ///< sorted
  std::vector<HoldSpans> spans_;
  /// Per body: the holds of its object in the order their whole spans start, those starts,
  /// and the latest end of the whole spans up to each, so that `at` looks only at the holds
  /// whose spans may contain its time (a loop grasps one part a thousand times).
  struct BodyHolds {
    std::vector<int> holds;
    std::vector<double> t0, latest_t1;
  };
  std::vector<BodyHolds> holds_of_body_;
  std::vector<std::vector<int>> touching_at_grasp_, touching_at_release_;  ///< per hold, sorted
};

/// Whether `name` matches `pattern`, where `*` stands for any run of characters (the checks'
/// `allow` patterns).
bool wildcardMatch(const std::string& pattern, const std::string& name);

}  // namespace olp::vet
