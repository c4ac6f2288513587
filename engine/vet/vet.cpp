#include "engine/vet/vet.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "engine/collision/world.hpp"
#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/path/motion.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/physics/physics.hpp"
#include "engine/vet/bounds.hpp"
#include "engine/vet/expected.hpp"
#include "engine/vet/sweep.hpp"

namespace olp::vet {

void VetSettings::validate() const {
  if (!(checks.clearance >= 0)) throw InputError("clearance must not be negative");
  if (!(checks.tolerance > 0)) throw InputError("tolerance must be positive");
  if (!(checks.grasp_tolerance >= 0)) throw InputError("grasp_tolerance must not be negative");
  if (!(horizon >= 0)) throw InputError("horizon must not be negative");
  if (!(accuracy_fraction > 0 && accuracy_fraction < 1))
    throw InputError("accuracy fraction must lie in (0, 1)");
}

namespace {

/// mm: how finely the grasp check resolves a finger's depth in a mesh part.
constexpr double kGraspDepthResolution = 1e-3;

using collision::Body;
using collision::BodyKind;
using collision::BodyPair;
using collision::CollisionWorld;

// One pair's samples over the whole path, with the threshold each sample was taken under.
struct Track {
  std::vector<PairSample> samples;
  std::vector<double> thresholds;
  std::vector<bool> expected;
};

class Vetter {
 public:
  Vetter(const Cell& cell, const Program& program, const VetSettings& s)
      : cell_(cell),
        program_(program),
        s_(s),
        robot_(cell.robots.front()),
        m_(robot_.model),
        motion_(cell, program, Path::build(robot_, program)),
        path_(motion_.path()),
        model_(cell),
        world_(model_),
        bounds_(robot_.model) {
    accuracy_ = s.checks.tolerance * s.accuracy_fraction;
    collision_depth_ = s.checks.tolerance - accuracy_;
  }

  VetResult run(const std::string& cell_name, const std::string& program_name) {
    const auto start = std::chrono::steady_clock::now();
    Report r;
    r.cell = cell_name;
    r.program = program_name;
    r.robot = m_.name;
    r.clearance = s_.checks.clearance;
    r.tolerance = s_.checks.tolerance;
    r.grasp_tolerance = s_.checks.grasp_tolerance;
    r.physics = s_.checks.physics;
    r.cycle_time = path_.cycleTime();

    classifyBodies();
    // Before the rest: settled poses move later grasps, and the sweep sees the real stacks.
    if (s_.checks.physics) settle(r);
    expected_.emplace(motion_, model_, s_.checks);
    checkPoints(r);
    checkJointLimits(r);
    sweep();
    collectEvents(r);
    checkGrasps(r);
    segmentSummaries(r);
    for (const auto& [pair, tr] : tracks_) {
      PairMinimum pm;
      pm.bodies = {model_.body(pair.a).name, model_.body(pair.b).name};
      pm.distance = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < tr.samples.size(); ++i)
        if (tr.samples[i].d < pm.distance)
          pm.distance = tr.samples[i].d, pm.t = tr.samples[i].t, pm.expected = tr.expected[i];
      r.pair_minima.push_back(pm);
    }

    std::stable_sort(r.findings.begin(), r.findings.end(), [](const Finding& a, const Finding& b) {
      return a.t_start != b.t_start ? a.t_start < b.t_start : a.t_worst < b.t_worst;
    });
    r.distance_queries = queries_;
    r.pairs_swept = pairs_swept_;
    r.elapsed_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return VetResult{std::move(r), Trace{motion_, std::move(curve_)}};
  }

 private:
  // --- bodies -------------------------------------------------------------------------------

  bool isRobotLink(int i) const { return model_.body(i).kind == BodyKind::RobotLink; }
  bool isMovingLink(int i) const {
    const Body& b = model_.body(i);
    return b.kind == BodyKind::RobotLink && b.robot == 0 && !b.is_static;
  }
  const LinkGeometry& link(int i) const {
    const Body& b = model_.body(i);
    return cell_.robots[static_cast<size_t>(b.robot)].model.links[static_cast<size_t>(b.link)];
  }
  int linkFrame(int i) const {
    const LinkGeometry& g = link(i);
    const int n = cell_.robots[static_cast<size_t>(model_.body(i).robot)].model.dof();
    return g.frame == LinkGeometry::kToolFrame ? n + 1 : g.frame;
  }

  void classifyBodies() {
    for (int i = 0; i < model_.size(); ++i) {
      if (!isMovingLink(i)) continue;
      const LinkGeometry& g = link(i);
      if (g.slide > 0) finger_left_ = i;
      if (g.slide < 0) finger_right_ = i;
      link_attach_[i] =
          bounds_.attach(g.frame, bounds_.linkRadius(g, model_.body(i).geometry.localBounds()), g.slide);
    }
  }

  // --- physics -----------------------------------------------------------------------------

  physics::PhysicsSettings physicsSettings() const {
    physics::PhysicsSettings ps = s_.physics;
    if (s_.progress && !ps.progress)
      ps.progress = [this](double t, double T) { s_.progress("physics", t, T); };
    return ps;
  }

  void settle(Report& r) {
    const physics::Outcome o =
        physics::simulate(motion_, s_.checks.settle_mm, s_.checks.settle_deg, physicsSettings());
    for (const physics::Settled& st : o.settled) {
      const Hold& h = motion_.holds()[static_cast<size_t>(st.hold)];
      const Object& ob = cell_.objects[static_cast<size_t>(st.object)];
      PlacementOutcome p;
      p.point = program_.points[static_cast<size_t>(h.release_point)].number;
      p.object = ob.name;
      p.drift = st.drift;
      p.tilt = st.tilt;
      // Off its support: it ended lower by more than half its own height (a part let go a
      // few mm above its support drops only those mm).
      const Eigen::AlignedBox3d& b = model_.body(model_.objectBody(st.object)).geometry.localBounds();
      const double height = b.sizes().z();
      const bool below_floor =
          cell_.floor_z && st.X_rest.translation().z() < *cell_.floor_z - s_.checks.settle_mm;
      const bool fell = st.drop > 0.5 * height;
      const bool tipped = st.tilt > 45.0;
      const bool drifted = st.drift > s_.checks.settle_mm || st.tilt > s_.checks.settle_deg;
      p.ok = !(below_floor || fell || tipped || drifted);
      r.placements.push_back(p);
      Finding f;
      f.point = p.point;
      f.t_start = st.t_release;
      f.t_end = f.t_worst = st.t_rest;
      f.segment = segmentAt(st.t_release);
      f.bodies = {ob.name};
      f.points = {st.X_release.translation(), st.X_rest.translation()};
      const std::string moved = fmt::format("drift {} mm, tilt {} deg", formatFixed(st.drift, 1),
                                            formatFixed(st.tilt, 1));
      if (below_floor || fell || tipped) {
        f.kind = "dropped";
        f.message = fmt::format("{} released at point {} {} ({})", ob.name, p.point,
                                below_floor ? "ends below the floor"
                                : tipped    ? "tips over"
                                            : fmt::format("falls off its support, {} mm down",
                                                          formatFixed(st.drop, 1)),
                                moved);
        r.findings.push_back(std::move(f));
      } else if (drifted) {
        f.kind = "placement_drift";
        f.severity = Severity::Warn;
        f.message = fmt::format("{} released at point {} settles {} from where it was let go "
                                "(settle {} mm, {} deg)",
                                ob.name, p.point, moved, formatNumber(s_.checks.settle_mm),
                                formatNumber(s_.checks.settle_deg));
        r.findings.push_back(std::move(f));
      }
    }
    for (const physics::Disturbance& d : o.disturbances) {
      const Object& ob = cell_.objects[static_cast<size_t>(d.object)];
      Finding f;
      f.kind = "disturbed";
      f.t_start = f.t_end = f.t_worst = d.t;
      f.segment = segmentAt(d.t);
      f.bodies = {ob.name};
      std::vector<std::string> by;
      for (int b : d.by) {
        const std::string name = b < 0 ? m_.name + " (robot)" : cell_.objects[static_cast<size_t>(b)].name;
        if (b < 0) f.bodies.push_back(m_.name);
        else f.bodies.push_back(name);
        by.push_back(name);
      }
      f.message = fmt::format("{} is moved {} mm, tilted {} deg while nobody holds it{}, {}", ob.name,
                              formatFixed(d.drift, 1), formatFixed(d.tilt, 1),
                              by.empty() ? "" : fmt::format(" (touching {})", fmt::join(by, ", ")),
                              segmentText(f.segment));
      r.findings.push_back(std::move(f));
    }
  }

  // --- points and joint ranges --------------------------------------------------------------

  int segmentAt(double t) const {
    const PathSegment* s = path_.segmentAt(t);
    return s ? s->index : 0;
  }
  std::string segmentText(int seg) const {
    for (const PathSegment& s : path_.segments())
      if (s.index == seg)
        return fmt::format("segment {} (points {} -> {})", s.index, s.from_point, s.to_point);
    return "at the start";
  }

  void checkPoints(Report& r) const {
    for (int k = 0; k < path_.pointCount(); ++k) {
      const JointVector& q = path_.pointJoints(k);
      const int j = m_.firstOutOfRange(q);
      if (j < 0) continue;
      const Joint& jt = m_.joints[static_cast<size_t>(j)];
      Finding f;
      f.kind = "unreachable";
      f.point = program_.points[static_cast<size_t>(k)].number;
      f.t_start = f.t_end = f.t_worst = path_.arrivalTime(k);
      f.segment = segmentAt(f.t_worst);
      f.message = fmt::format("point {}: joint {} ({}) = {} is outside its range {}..{}", f.point,
                              j + 1, jt.name, formatNumber(q[j]), formatNumber(jt.min),
                              formatNumber(jt.max));
      r.findings.push_back(std::move(f));
    }
  }

  void checkJointLimits(Report& r) const {
    // Splines through via points can overshoot: find where each piece leaves the range while
    // both its ends lie inside it.
    for (const PathSegment& s : path_.segments()) {
      if (s.motion_time <= 0) continue;
      for (int j = 0; j < m_.dof(); ++j) {
        const Joint& jt = m_.joints[static_cast<size_t>(j)];
        bool in = false;
        double t_in = 0, worst = 0, t_worst = 0;
        const int steps = 400;
        auto flush = [&](double t_out) {
          Finding f;
          f.kind = "joint_limit";
          f.t_start = t_in;
          f.t_end = t_out;
          f.t_worst = t_worst;
          f.segment = s.index;
          f.message = fmt::format("joint {} ({}) reaches {} beyond its range {}..{}, {}", j + 1,
                                  jt.name, formatFixed(worst, 2), formatNumber(jt.min),
                                  formatNumber(jt.max), segmentText(s.index));
          r.findings.push_back(std::move(f));
        };
        for (size_t k = 0; k < s.pieces.size(); ++k) {
          const Cubic& c = s.pieces[k].joints[static_cast<size_t>(j)];
          const bool ends_in = c.value(0) >= jt.min - 1e-9 && c.value(0) <= jt.max + 1e-9 &&
                               c.value(1) >= jt.min - 1e-9 && c.value(1) <= jt.max + 1e-9;
          for (int i = 0; i <= steps; ++i) {
            const double tau = static_cast<double>(i) / steps;
            const double v = c.value(tau);
            const double t = s.t_start + s.piece_time * (static_cast<double>(k) + tau);
            const bool out = ends_in && (v < jt.min - 1e-9 || v > jt.max + 1e-9);
            if (out && !in) in = true, t_in = t, worst = v, t_worst = t;
            if (out && std::abs(v - std::clamp(v, jt.min, jt.max)) >
                           std::abs(worst - std::clamp(worst, jt.min, jt.max)))
              worst = v, t_worst = t;
            if (!out && in) in = false, flush(t);
          }
        }
        if (in) flush(s.t_start + s.motion_time);
      }
    }
  }

  int objectBody(int object) const { return model_.objectBody(object); }

  // --- the sweep ----------------------------------------------------------------------------

  const FkFrames& framesAt(double t) const {
    if (t != fk_t_) {
      fk_t_ = t;
      forwardKinematics(m_, path_.q(t), robot_.X_SB, robot_.X_WT, fk_);
    }
    return fk_;
  }

  // Body i's geometry frame at time t within the current window.
  Pose poseAt(int i, double t) const {
    const Body& b = model_.body(i);
    if (isMovingLink(i)) return geometryPose(link(i), framesAt(t), path_.grip(t));
    if (b.kind == BodyKind::Object) {
      const int h = held_in_window_[static_cast<size_t>(b.object)];
      if (h >= 0) return framesAt(t).X_ST * motion_.holds()[static_cast<size_t>(h)].X_TO;
    }
    return window_X_[static_cast<size_t>(i)];
  }

  Attachment attachmentOf(int i) const {
    if (isMovingLink(i)) return link_attach_.at(i);
    const Body& b = model_.body(i);
    if (b.kind == BodyKind::Object) {
      const int h = held_in_window_[static_cast<size_t>(b.object)];
      if (h >= 0)
        return bounds_.attach(LinkGeometry::kToolFrame,
                              MotionBounds::heldRadius(b.geometry.localBounds(),
                                                       motion_.holds()[static_cast<size_t>(h)].X_TO));
    }
    return Attachment{};
  }

  void sweep() {
    const std::vector<double> bps = path_.breakpoints();
    const Attachment still;
    const double reach = s_.checks.clearance + s_.horizon;
    for (size_t w = 1; w < bps.size(); ++w) {
      const double wa = bps[w - 1], wb = bps[w];
      if (wb - wa <= 1e-12) continue;
      const double tm = 0.5 * (wa + wb);
      if (s_.progress) s_.progress("sweep", wa, path_.cycleTime());
      held_in_window_.assign(cell_.objects.size(), -1);
      for (size_t hi = 0; hi < motion_.holds().size(); ++hi) {
        const Hold& h = motion_.holds()[hi];
        if (tm >= h.t_grasp && tm < h.t_release) held_in_window_[static_cast<size_t>(h.object)] = static_cast<int>(hi);
      }
      window_X_ = model_.poses(motion_.stateAt(wa));
      const collision::BodyPoses& X = window_X_;
      std::vector<Attachment> att(static_cast<size_t>(model_.size()));
      std::vector<double> moved(static_cast<size_t>(model_.size()), 0.0);
      double max_moved = 0;
      for (int i = 0; i < model_.size(); ++i) {
        att[static_cast<size_t>(i)] = attachmentOf(i);
        moved[static_cast<size_t>(i)] = bounds_.pairBound(path_, att[static_cast<size_t>(i)], still, wa, wb);
        max_moved = std::max(max_moved, moved[static_cast<size_t>(i)]);
      }
      struct Swept {
        BodyPair pair;
        Contact cls;
        SweepRequest req;
        SweepResult res;
      };
      std::vector<Swept> swept;
      for (const BodyPair& p : world_.candidatePairs(X, reach + 2 * max_moved)) {
        if (moved[static_cast<size_t>(p.a)] <= 0 && moved[static_cast<size_t>(p.b)] <= 0) continue;
        // Boxes grown by each body's own motion bound.
        Eigen::AlignedBox3d ba = collision::bodyBounds(model_.body(p.a), X[static_cast<size_t>(p.a)]);
        Eigen::AlignedBox3d bb = collision::bodyBounds(model_.body(p.b), X[static_cast<size_t>(p.b)]);
        ba.min().array() -= moved[static_cast<size_t>(p.a)];
        ba.max().array() += moved[static_cast<size_t>(p.a)];
        bb.min().array() -= moved[static_cast<size_t>(p.b)];
        bb.max().array() += moved[static_cast<size_t>(p.b)];
        if (ba.exteriorDistance(bb) > reach) continue;
        const Contact cls = expected_->over(p, wa, wb);
        if (cls == Contact::Skip) continue;
        Swept sw{p, cls, {}, {}};
        sw.req.t0 = wa;
        sw.req.t1 = wb;
        sw.req.threshold = cls == Contact::Expected ? 0.0 : s_.checks.clearance;
        sw.req.accuracy = accuracy_;
        if (auto it = tracks_.find(p); it != tracks_.end() && !it->second.samples.empty())
          sw.req.start = it->second.samples.back();
        sw.res = sweepPair(sw.req, distanceOf(p), boundOf(p, att));
        swept.push_back(std::move(sw));
        ++pairs_swept_;
      }
      // The window's smallest clearance, accurate: every pair refined against it.
      double target = std::numeric_limits<double>::infinity();
      for (const Swept& sw : swept)
        if (sw.cls == Contact::Normal)
          for (const PairSample& smp : sw.res.samples) target = std::min(target, smp.d);
      // A clearance that is no finding is reported to the tolerance (growing above the
      // clearance), a finding to the finer sweep accuracy.
      const double slack = target < s_.checks.clearance
                               ? accuracy_
                               : s_.checks.tolerance + 0.1 * (target - s_.checks.clearance);
      for (Swept& sw : swept) {
        if (sw.cls == Contact::Normal && std::isfinite(target))
          refineToTarget(sw.res, sw.req, distanceOf(sw.pair), boundOf(sw.pair, att), target, slack);
        queries_ += sw.res.queries;
        Track& tr = tracks_[sw.pair];
        for (const PairSample& smp : sw.res.samples) {
          if (!tr.samples.empty() && smp.t <= tr.samples.back().t) continue;
          tr.samples.push_back(smp);
          tr.thresholds.push_back(sw.req.threshold);
          tr.expected.push_back(sw.cls == Contact::Expected);
        }
      }
      addToCurve(swept);
    }
  }

  // The window's part of the clearance curve: at every moment some counted pair was sampled,
  // the smallest distance among the pairs the check counts there. A pair of normal proximity
  // counts throughout (linear between its samples); a pair of expected proximity only at its
  // samples that penetrate beyond the collision depth, as the events count it.
  template <class Swept>
  void addToCurve(const std::vector<Swept>& swept) {
    std::vector<double> ts;
    for (const Swept& sw : swept)
      for (const PairSample& smp : sw.res.samples)
        if (sw.cls == Contact::Normal || smp.d < -collision_depth_) ts.push_back(smp.t);
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    for (double t : ts) {
      if (!curve_.empty() && t <= curve_.back().t) continue;
      CurveSample c;
      c.t = t;
      c.distance = std::numeric_limits<double>::infinity();
      for (const Swept& sw : swept) {
        const std::vector<PairSample>& v = sw.res.samples;
        double d = std::numeric_limits<double>::infinity();
        if (sw.cls == Contact::Normal) {
          const auto it = std::lower_bound(v.begin(), v.end(), t,
                                           [](const PairSample& a, double x) { return a.t < x; });
          if (it == v.end()) continue;
          if (it->t == t || it == v.begin()) {
            d = it->d;
          } else {
            const PairSample& a = *(it - 1);
            d = a.d + (it->d - a.d) * (t - a.t) / (it->t - a.t);
          }
        } else {
          for (const PairSample& smp : v)
            if (smp.t == t && smp.d < -collision_depth_) d = smp.d;
        }
        if (d < c.distance)
          c.distance = d, c.bodies = {model_.body(sw.pair.a).name, model_.body(sw.pair.b).name};
      }
      if (std::isfinite(c.distance)) curve_.push_back(std::move(c));
    }
  }

  DistanceAt distanceOf(const BodyPair& p) const {
    return [this, p](double t) {
      const collision::DistanceResult d = collision::distance(
          model_.body(p.a).geometry, poseAt(p.a, t), model_.body(p.b).geometry, poseAt(p.b, t), true);
      return PairSample{t, d.distance, d.p_A, d.p_B};
    };
  }

  BoundOver boundOf(const BodyPair& p, const std::vector<Attachment>& att) const {
    const Attachment A = att[static_cast<size_t>(p.a)], B = att[static_cast<size_t>(p.b)];
    return [this, A, B](double t0, double t1) { return bounds_.pairBound(path_, A, B, t0, t1); };
  }

  // --- findings from the tracks -------------------------------------------------------------

  std::string label(int i, double t) const {
    const Body& b = model_.body(i);
    if (b.kind == BodyKind::Object) {
      for (const Hold& h : motion_.holds())
        if (h.object == b.object && t >= h.t_grasp && t < h.t_release) return b.name + " (held)";
    }
    return b.name;
  }

  // One finding per event: a run of samples closer than the pair's threshold, from the
  // moment it comes within the clearance until it is clear again; a collision when its
  // deepest moment penetrates beyond the tolerance, else a near miss unless expected.
  void collectEvents(Report& r) const {
    for (const auto& [pair, tr] : tracks_) {
      size_t i = 0;
      const size_t n = tr.samples.size();
      while (i < n) {
        if (!(tr.samples[i].d < tr.thresholds[i])) {
          ++i;
          continue;
        }
        size_t j = i, worst = i;
        while (j + 1 < n && tr.samples[j + 1].d < tr.thresholds[j + 1]) {
          ++j;
          if (tr.samples[j].d < tr.samples[worst].d) worst = j;
        }
        const PairSample& w = tr.samples[worst];
        const bool penetrates = w.d < -collision_depth_;
        if (penetrates || !tr.expected[worst]) {
          Finding f;
          const bool self = isRobotLink(pair.a) && isRobotLink(pair.b);
          f.kind = penetrates ? (self ? "self_collision" : "collision") : "near_miss";
          f.severity = penetrates ? Severity::Fail : Severity::Warn;
          f.t_start = tr.samples[i].t;
          f.t_end = tr.samples[j].t;
          f.t_worst = w.t;
          f.segment = segmentAt(w.t);
          f.bodies = {model_.body(pair.a).name, model_.body(pair.b).name};
          f.distance = w.d;
          f.points = {w.p_A, w.p_B};
          const std::string la = label(pair.a, w.t), lb = label(pair.b, w.t);
          // Name the moving body first.
          const bool a_first = isMovingLink(pair.a) || la.ends_with("(held)") || !isMovingLink(pair.b);
          const std::string& first = a_first ? la : lb;
          const std::string& second = a_first ? lb : la;
          f.message = penetrates ? fmt::format("{} collides with {}, {} mm deep, {}", first, second,
                                               formatFixed(-w.d, 1), segmentText(f.segment))
                                 : fmt::format("{} comes within {} mm of {} (clearance {} mm), {}",
                                               first, formatFixed(w.d, 1), second,
                                               formatNumber(s_.checks.clearance),
                                               segmentText(f.segment));
          r.findings.push_back(std::move(f));
        }
        i = j + 1;
      }
    }
  }

  void checkGrasps(Report& r) {
    for (size_t hi = 0; hi < motion_.holds().size(); ++hi) {
      const Hold& h = motion_.holds()[hi];
      const Object& ob = cell_.objects[static_cast<size_t>(h.object)];
      const int point = program_.points[static_cast<size_t>(h.grasp_point)].number;
      const double grip = path_.grip(h.t_grasp);
      GraspOutcome g;
      g.point = point;
      g.object = ob.name;
      Finding f;
      f.point = point;
      f.t_start = f.t_end = f.t_worst = h.t_grasp;
      f.segment = segmentAt(h.t_grasp);
      f.bodies = {ob.name};
      if (finger_left_ < 0 || finger_right_ < 0) {
        f.kind = "missed_grasp";
        f.message = fmt::format("{} is grasped at point {} but robot {} has no fingers", ob.name,
                                point, m_.name);
        r.findings.push_back(f);
        r.grasps.push_back(g);
        continue;
      }
      const State st = motion_.stateAt(h.t_grasp);
      const collision::BodyPoses X = model_.poses(st);
      const int obody = objectBody(h.object);
      auto gap = [&](int finger) {
        const BodyPair pair{std::min(finger, obody), std::max(finger, obody)};
        const collision::DistanceResult d = model_.distance(pair, X);
        if (d.distance > 0 || d.penetration_exact) return d.distance;
        // A mesh pair that touches or crosses gives no exact depth: the finger's depth in the
        // part is how far it must open to clear it, found by bisection on its slide.
        const LinkGeometry& g = model_.link(finger);
        const double stroke = std::max(m_.gripper.stroke, 1.0);
        collision::BodyPoses Xs = X;
        auto clearAt = [&](double s) {
          Xs[static_cast<size_t>(finger)] =
              geometryPose(g, st.robots[0].frames, st.robots[0].grip + 2 * s);
          return model_.distance(pair, Xs, false).distance > 0;
        };
        double lo = 0, hi = stroke;
        if (!clearAt(hi)) return -hi;
        while (hi - lo > kGraspDepthResolution) {
          const double mid = 0.5 * (lo + hi);
          (clearAt(mid) ? hi : lo) = mid;
        }
        return -lo;
      };
      g.finger_gaps = {gap(finger_left_), gap(finger_right_)};
      // Opposite sides: the part's centre lies between the fingers' inner faces.
      const Vec3 c_T = h.X_TO * model_.body(obody).geometry.localBounds().center();
      const bool between = std::abs(c_T.x()) < grip / 2;
      const double gt = s_.checks.grasp_tolerance;
      const bool missed = !between || g.finger_gaps[0] > gt || g.finger_gaps[1] > gt;
      const bool crush = g.finger_gaps[0] < -gt || g.finger_gaps[1] < -gt;
      g.ok = !missed && !crush;
      r.grasps.push_back(g);
      const std::string gaps = fmt::format("finger gaps {} / {} mm", formatFixed(g.finger_gaps[0], 1),
                                           formatFixed(g.finger_gaps[1], 1));
      if (missed) {
        f.kind = "missed_grasp";
        f.bodies = {ob.name, model_.body(finger_left_).name, model_.body(finger_right_).name};
        f.message = between ? fmt::format("missed grasp of {} at point {}: {} (grasp tolerance {} mm)",
                                          ob.name, point, gaps, formatNumber(gt))
                            : fmt::format("missed grasp of {} at point {}: it is not between the "
                                          "fingers ({})",
                                          ob.name, point, gaps);
        r.findings.push_back(f);
      }
      if (crush) {
        f.kind = "grasp_crush";
        f.bodies = {ob.name, model_.body(finger_left_).name, model_.body(finger_right_).name};
        f.message = fmt::format("the fingers crush {} at point {}: {} (grasp tolerance {} mm; the "
                                "opening {} mm is narrower than the part)",
                                ob.name, point, gaps, formatNumber(gt), formatFixed(grip, 1));
        r.findings.push_back(f);
      }
      // Held with the hand fully open, at any point of the hold.
      const int last = h.release_point >= 0 ? h.release_point : path_.pointCount();
      for (int k = h.grasp_point; k < last; ++k) {
        const double o = program_.points[static_cast<size_t>(k)].grip;
        if (o >= m_.gripper.open_at) {
          Finding fo;
          fo.kind = "open_grasp";
          fo.point = program_.points[static_cast<size_t>(k)].number;
          fo.t_start = fo.t_end = fo.t_worst = path_.arrivalTime(k);
          fo.segment = segmentAt(fo.t_worst);
          fo.bodies = {ob.name};
          fo.message = fmt::format("{} is held at point {} with the gripper fully open ({} mm)",
                                   ob.name, fo.point, formatFixed(o, 1));
          r.findings.push_back(fo);
          break;
        }
      }
      if (h.release_point > 0) {
        const double before = program_.points[static_cast<size_t>(h.release_point - 1)].grip;
        const double at = program_.points[static_cast<size_t>(h.release_point)].grip;
        if (at <= before) {
          Finding fr;
          fr.kind = "release_closed";
          fr.severity = Severity::Warn;
          fr.point = program_.points[static_cast<size_t>(h.release_point)].number;
          fr.t_start = fr.t_end = fr.t_worst = h.t_release;
          fr.segment = segmentAt(h.t_release);
          fr.bodies = {ob.name};
          fr.message = fmt::format("{} is released at point {} but the gripper does not open",
                                   ob.name, fr.point);
          r.findings.push_back(fr);
        }
      }
    }
  }

  void segmentSummaries(Report& r) const {
    for (const PathSegment& s : path_.segments()) {
      SegmentSummary ss;
      ss.index = s.index;
      ss.from_point = s.from_point;
      ss.to_point = s.to_point;
      ss.t_start = s.t_start;
      ss.t_end = s.t_end();
      ss.tool_deviation = s.tool_deviation;
      ss.limiting_joint = s.limiting_joint >= 0 ? m_.joints[static_cast<size_t>(s.limiting_joint)].name
                          : s.limited_by == "gripper" ? "gripper"
                                                      : "";
      for (const auto& [pair, tr] : tracks_) {
        // The track is sorted by time: only its samples within the segment.
        const auto first = std::lower_bound(tr.samples.begin(), tr.samples.end(), s.t_start,
                                            [](const PairSample& a, double t) { return a.t < t; });
        for (size_t i = static_cast<size_t>(first - tr.samples.begin());
             i < tr.samples.size() && tr.samples[i].t <= s.t_end(); ++i) {
          const PairSample& smp = tr.samples[i];
          if (tr.expected[i]) continue;
          if (!ss.min_clearance || smp.d < *ss.min_clearance) {
            ss.min_clearance = smp.d;
            ss.closest = {model_.body(pair.a).name, model_.body(pair.b).name};
          }
        }
      }
      r.segments.push_back(std::move(ss));
    }
  }

  const Cell& cell_;
  const Program& program_;
  VetSettings s_;
  const RobotInstance& robot_;
  const RobotModel& m_;
  Motion motion_;
  const Path& path_;
  collision::CollisionModel model_;
  CollisionWorld world_;
  MotionBounds bounds_;
  double accuracy_ = 0, collision_depth_ = 0;

  int finger_left_ = -1, finger_right_ = -1;
  std::map<int, Attachment> link_attach_;
  std::optional<ExpectedContact> expected_;  ///< once physics has placed the released parts
  std::vector<int> held_in_window_;
  collision::BodyPoses window_X_;  ///< every body at the start of the window being swept
  std::map<BodyPair, Track> tracks_;
  std::vector<CurveSample> curve_;
  long queries_ = 0, pairs_swept_ = 0;
  mutable double fk_t_ = std::numeric_limits<double>::quiet_NaN();
  mutable FkFrames fk_;
};

}  // namespace

VetResult vetProgramTraced(const Cell& cell, const Program& program, const VetSettings& settings,
                           const std::string& cell_name, const std::string& program_name) {
  settings.validate();
  if (cell.robots.empty()) throw InputError(cell_name, 0, "the cell has no robot to run the program");
  Vetter v(cell, program, settings);
  return v.run(cell_name, program_name);
}

Report vetProgram(const Cell& cell, const Program& program, const VetSettings& settings,
                  const std::string& cell_name, const std::string& program_name) {
  return vetProgramTraced(cell, program, settings, cell_name, program_name).report;
}

}  // namespace olp::vet
