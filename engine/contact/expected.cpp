#include "engine/contact/expected.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace olp::vet {

namespace {

using collision::Body;
using collision::BodyKind;
using collision::BodyPair;

/// s: a segment ending this close before an arrival (or starting this close after it) counts
/// as ending (starting) there; arrivals and segment ends are sums of the same durations.
constexpr double kSameMoment = 1e-12;

BodyPair ordered(int a, int b) {
  return BodyPair{std::min(a, b), std::max(a, b)};
}

bool contains(const std::vector<int>& sorted, int v) {
  return std::binary_search(sorted.begin(), sorted.end(), v);
}

}  // namespace

bool wildcardMatch(const std::string& pattern, const std::string& name) {
  // Greedy match with backtracking to the last '*'.
  size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && pattern[p] == name[n]) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++, mark = n;
    } else if (star != std::string::npos) {
      p = star + 1, n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

Span approachTo(const Path& path, int point) {
  const double t = path.arrivalTime(point);
  double start = t;
  for (const PathSegment& s : path.segments())
    if (s.t_end() <= t + kSameMoment && s.motion_time > 0) start = s.t_start;
  return {start, t};
}

Span retreatFrom(const Path& path, int point) {
  const double t = path.arrivalTime(point);
  for (const PathSegment& s : path.segments())
    if (s.t_start >= t - kSameMoment && s.motion_time > 0) return {t, s.t_end()};
  return {t, path.cycleTime()};
}

HoldSpans holdSpans(const Path& path, const Hold& h) {
  HoldSpans sp;
  sp.approach_grasp = approachTo(path, h.grasp_point);
  sp.retreat_grasp = retreatFrom(path, h.grasp_point);
  if (h.release_point >= 0) {
    sp.held = {h.t_grasp, h.t_release};
    sp.approach_release = approachTo(path, h.release_point);
    sp.retreat_release = retreatFrom(path, h.release_point);
  } else {
    sp.held = {h.t_grasp, path.cycleTime()};
  }
  return sp;
}

Span HoldSpans::whole() const {
  Span w{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Span& s : {approach_grasp, held, retreat_grasp, approach_release, retreat_release})
    if (s.t1 >= s.t0) w = {std::min(w.t0, s.t0), std::max(w.t1, s.t1)};
  return w;
}

ExpectedContact::ExpectedContact(const Motion& motion, const collision::CollisionModel& model,
                                 const CheckSettings& checks)
    : motion_(&motion), model_(&model), checks_(&checks) {
  const Cell& cell = motion.cell();
  const size_t n = static_cast<size_t>(model.size());
  hand_.assign(n, false);
  finger_.assign(n, false);
  frame_.assign(n, -1);
  for (int i = 0; i < model.size(); ++i) {
    const Body& b = model.body(i);
    if (b.kind != BodyKind::RobotLink) continue;
    const LinkGeometry& g = model.link(i);
    const int dof = cell.robots[static_cast<size_t>(b.robot)].model.dof();
    frame_[static_cast<size_t>(i)] = g.frame == LinkGeometry::kToolFrame ? dof + 1 : g.frame;
    if (b.robot != 0 || b.is_static) continue;
    hand_[static_cast<size_t>(i)] = g.frame == LinkGeometry::kToolFrame;
    finger_[static_cast<size_t>(i)] = g.slide != 0;
  }

  // What each robot's base stands on: the bodies touching its base-frame links at the start.
  const collision::BodyPoses X0 = model.poses(motion.stateAt(0));
  for (int i = 0; i < model.size(); ++i) {
    if (frame_[static_cast<size_t>(i)] != 0) continue;
    for (int j = 0; j < model.size(); ++j) {
      if (model.body(j).kind == BodyKind::RobotLink) continue;
      if (model.distance(ordered(i, j), X0).distance <= checks.tolerance)
        stands_on_.push_back(ordered(i, j));
    }
  }
  std::sort(stands_on_.begin(), stands_on_.end());

  // What a part touches when it is grasped and when it is let go.
  auto touching = [&](int object, double t) {
    const collision::BodyPoses X = model.poses(motion.stateAt(t));
    const int ob = model.objectBody(object);
    std::vector<int> out;
    for (int j = 0; j < model.size(); ++j) {
      if (j == ob || model.body(j).kind == BodyKind::RobotLink) continue;
      if (model.distance(ordered(ob, j), X).distance <= checks.grasp_tolerance) out.push_back(j);
    }
    return out;
  };
  for (const Hold& h : motion.holds()) {
    spans_.push_back(holdSpans(motion.path(), h));
    touching_at_grasp_.push_back(touching(h.object, h.t_grasp));
    touching_at_release_.push_back(h.release_point >= 0 ? touching(h.object, h.t_release)
                                                        : std::vector<int>{});
  }
  holds_of_body_.resize(n);
  for (size_t hi = 0; hi < motion.holds().size(); ++hi)
    holds_of_body_[static_cast<size_t>(model.objectBody(motion.holds()[hi].object))].holds.push_back(
        static_cast<int>(hi));
  for (BodyHolds& b : holds_of_body_) {
    auto start = [&](int h) { return spans_[static_cast<size_t>(h)].whole().t0; };
    std::stable_sort(b.holds.begin(), b.holds.end(),
                     [&](int x, int y) { return start(x) < start(y); });
    double latest = -std::numeric_limits<double>::infinity();
    for (const int h : b.holds) {
      const Span w = spans_[static_cast<size_t>(h)].whole();
      latest = std::max(latest, w.t1);
      b.t0.push_back(w.t0);
      b.latest_t1.push_back(latest);
    }
  }
}

bool ExpectedContact::adjacentLinks(int a, int b) const {
  const int fa = frame_[static_cast<size_t>(a)], fb = frame_[static_cast<size_t>(b)];
  return fa >= 0 && fb >= 0 && model_->body(a).robot == model_->body(b).robot &&
         std::abs(fa - fb) <= 1;
}

bool ExpectedContact::standsOn(const BodyPair& pair) const {
  return std::binary_search(stands_on_.begin(), stands_on_.end(), pair);
}

bool ExpectedContact::allowed(int a, int b) const {
  const std::string& na = model_->body(a).name;
  const std::string& nb = model_->body(b).name;
  for (const auto& [p, q] : checks_->allow)
    if ((wildcardMatch(p, na) && wildcardMatch(q, nb)) ||
        (wildcardMatch(p, nb) && wildcardMatch(q, na)))
      return true;
  return false;
}

Contact ExpectedContact::at(const BodyPair& pair, double t) const {
  const int a = pair.a, b = pair.b;
  if (adjacentLinks(a, b) || standsOn(pair) || allowed(a, b)) return Contact::Skip;
  bool expected = false;
  // Only the holds of the pair's own parts, each of which decides alone (the answer does not
  // depend on the order they are asked in).
  for (const int ob : {a, b}) {
    // The holds whose whole span starts by t, latest first, until none of those before ends
    // as late as t: a hold outside its whole span adds nothing.
    const BodyHolds& bh = holds_of_body_[static_cast<size_t>(ob)];
    size_t k = static_cast<size_t>(std::upper_bound(bh.t0.begin(), bh.t0.end(), t) - bh.t0.begin());
    while (k > 0 && bh.latest_t1[k - 1] >= t) {
      --k;
      const size_t hi = static_cast<size_t>(bh.holds[k]);
      const int other = a == ob ? b : a;
      const HoldSpans& sp = spans_[hi];
      // The fingers on the part they grasp are the grasp check's business.
      if (isFinger(other) && (sp.approach_grasp.contains(t) || sp.held.contains(t)))
        return Contact::Skip;
      if (isHand(other) && (sp.handOnFreePart(t) || sp.held.contains(t))) expected = true;
      // A part and what it stood on or against, as it is lifted away and as it is set down.
      if (sp.retreat_grasp.contains(t) && contains(touching_at_grasp_[hi], other)) expected = true;
      if (sp.approach_release.contains(t) && contains(touching_at_release_[hi], other))
        expected = true;
    }
  }
  return expected ? Contact::Expected : Contact::Normal;
}

}  // namespace olp::vet
