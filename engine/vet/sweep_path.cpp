// The sweep stage: every pair that can come near, window by window along the path, each on its
// own clock (sweep.hpp), with expected contact asked once per pair and window; runs of windows
// on the workers, appended in time order.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <utility>

#include "engine/collision/world.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/vet/stages.hpp"
#include "engine/vet/workers.hpp"

namespace olp::vet {

namespace {

using collision::Body;
using collision::BodyKind;
using collision::BodyPair;

/// s: windows shorter than this (breakpoints that coincide but for rounding) are not swept.
constexpr double kShortestWindow = 1e-12;
/// mm a body may travel in one window: a window between two breakpoints is split in halves
/// while some body may travel more, so that the boxes grown by that travel stay close to the
/// path and far clutter is never proposed.
constexpr double kWindowTravel = 50.0;
/// s: no window is split shorter.
constexpr double kMinWindow = 1e-3;
/// Breakpoints' windows per run: the runs are swept on the workers, each from its own start
/// (a pair's first sample in a run is measured, not taken from the run before), so the
/// report depends on this number and not on how many workers there are.
constexpr size_t kRunWindows = 4;
/// Above the clearance, a window's smallest clearance is reported to the tolerance plus this
/// fraction of how far it lies above the clearance (docs/vetting.md, "The continuous check
/// and its guarantee").
constexpr double kSlackGrowth = 0.1;

/// One pair swept over one window.
struct Swept {
  BodyPair pair;
  Contact cls;
  SweepRequest req;
  SweepResult res;
  Attachment att_a, att_b;  ///< what each body moves with (bounds.hpp)
};

/// The robot at one moment of a window, as the sweep places its bodies.
struct WindowKinematics {
  FkFrames frames;
  double grip = 0;  ///< the gripper's opening (mm)
  /// Per body: its geometry frame then, once a pair has asked for it (placed[i]).
  std::vector<Pose> X;
  std::vector<unsigned char> placed;
};

/// One window between two breakpoints, with its middle (where expected contact is asked).
struct Window {
  double a = 0, b = 0, tm = 0;
};

// Per segment (in Path::segments() order): whether it starts, passes or ends at a point
// whose joint values are out of their ranges.
std::vector<bool> segmentsNotSwept(const VetContext& ctx) {
  std::vector<bool> bad_number;
  for (int k : unreachablePoints(ctx)) {
    const size_t n = static_cast<size_t>(ctx.pointNumber(k));
    if (bad_number.size() <= n) bad_number.resize(n + 1, false);
    bad_number[n] = true;
  }
  auto bad = [&](int number) {
    return number >= 0 && static_cast<size_t>(number) < bad_number.size() &&
           bad_number[static_cast<size_t>(number)];
  };
  std::vector<bool> out;
  for (const PathSegment& s : ctx.path.segments())
    out.push_back(bad(s.from_point) || bad(s.to_point) ||
                  std::any_of(s.via_points.begin(), s.via_points.end(), bad));
  return out;
}

// A part the devices carry appears where its track starts (a feeder's copy) and may stand
// still, then ride, then stop: the start of its track is a breakpoint of the sweep (its jump
// there lies between two windows), and so is every change of its speed, so that a window's
// travel bound is not spread over a stretch where the part stands. A cell without devices has
// none.
void addCarriedBreakpoints(const VetContext& ctx, std::vector<double>& bps) {
  if (ctx.settings.devices.carried.empty() || bps.empty()) return;
  const double t0 = bps.front(), t1 = bps.back();
  for (const CarriedPart& c : ctx.settings.devices.carried)
    for (const TrackSample& s : c.track)
      if (s.t > t0 && s.t < t1) bps.push_back(s.t);
  std::sort(bps.begin(), bps.end());
  bps.erase(std::unique(bps.begin(), bps.end()), bps.end());
}

// The windows between the path's breakpoints that are swept, in time order.
std::vector<Window> windowsToSweep(const VetContext& ctx) {
  const Path& path = ctx.path;
  std::vector<double> bps = path.breakpoints();
  addCarriedBreakpoints(ctx, bps);
  const std::vector<bool> skip = segmentsNotSwept(ctx);
  std::vector<Window> out;
  for (size_t w = 1; w < bps.size(); ++w) {
    const double wa = bps[w - 1], wb = bps[w];
    if (wb - wa <= kShortestWindow) continue;
    const double tm = 0.5 * (wa + wb);
    if (const PathSegment* s = path.segmentAt(tm); s && skip[static_cast<size_t>(s - path.segments().data())])
      continue;
    out.push_back({wa, wb, tm});
  }
  return out;
}

// Appends a later run's sweep to the earlier ones': a pair's samples and the curve go on
// from the last moment already there (a run's first sample repeats the previous run's last).
void appendRun(SweepStage& to, SweepStage&& run) {
  to.queries += run.queries;
  to.pairs_swept += run.pairs_swept;
  for (auto& [pair, tr] : run.tracks) {
    Track& into = to.tracks[pair];
    for (size_t i = 0; i < tr.samples.size(); ++i) {
      if (!into.samples.empty() && tr.samples[i].t <= into.samples.back().t) continue;
      into.samples.push_back(tr.samples[i]);
      into.thresholds.push_back(tr.thresholds[i]);
      into.expected.push_back(tr.expected[i]);
    }
  }
  for (CurveSample& c : run.curve)
    if (to.curve.empty() || c.t > to.curve.back().t) to.curve.push_back(std::move(c));
}

// One run of windows, swept on one thread, with its own placements and kinematics cache.
class PathSweep {
 public:
  PathSweep(const VetContext& ctx, const std::function<void(double)>& progress)
      : ctx_(ctx), progress_(progress) {
    carried_.assign(ctx.cell.objects.size(), nullptr);
    device_object_.assign(ctx.cell.objects.size(), false);
    for (const CarriedPart& c : ctx.settings.devices.carried)
      carried_[static_cast<size_t>(c.object)] = &c;
    for (int o : ctx.settings.devices.device_objects) device_object_[static_cast<size_t>(o)] = true;
  }

  SweepStage run(const std::vector<Window>& windows) {
    const Attachment still;
    const int n = ctx_.bodies.size();
    for (const Window& win : windows) {
      const double wa = win.a, wb = win.b, tm = win.tm;
      window_a_ = wa, window_b_ = wb;
      progress_(wa);
      forgetWindow();
      held_in_window_.assign(ctx_.cell.objects.size(), -1);
      for (size_t hi = 0; hi < ctx_.motion.holds().size(); ++hi) {
        const Hold& h = ctx_.motion.holds()[hi];
        if (tm >= h.t_grasp && tm < h.t_release)
          held_in_window_[static_cast<size_t>(h.object)] = static_cast<int>(hi);
      }
      std::vector<Attachment> att(static_cast<size_t>(n));
      std::vector<int> moving;
      for (int i = 0; i < n; ++i) {
        att[static_cast<size_t>(i)] = attachmentOf(i);
        if (att[static_cast<size_t>(i)].frame > 0 || freeCarried(i)) moving.push_back(i);
      }
      // The travel bound of every body over [a, b] (0 for what does not move with the robot).
      auto travel = [&](double a, double b, std::vector<double>& moved) {
        moved.assign(static_cast<size_t>(n), 0.0);
        double most = 0;
        for (int i : moving) {
          moved[static_cast<size_t>(i)] =
              ctx_.bounds.pairBound(travelOver(a, b), att[static_cast<size_t>(i)], still) + carriedTravel(i, a, b);
          most = std::max(most, moved[static_cast<size_t>(i)]);
        }
        return most;
      };
      // What does not move with the robot stays where it is through the window unless a
      // hold begins or ends inside it: then every body is placed again for each part.
      const bool still_stay = std::none_of(
          ctx_.motion.holds().begin(), ctx_.motion.holds().end(), [&](const Hold& h) {
            return (h.t_grasp > wa && h.t_grasp < wb) || (h.t_release > wa && h.t_release < wb);
          });
      placeAll(wa);
      std::vector<double> moved;
      std::vector<std::pair<double, double>> todo = {{wa, wb}};
      while (!todo.empty()) {
        const auto [a, b] = todo.back();
        todo.pop_back();
        const double most = travel(a, b, moved);
        if (most > kWindowTravel && b - a > kMinWindow) {
          const double m = 0.5 * (a + b);
          todo.push_back({m, b});
          todo.push_back({a, m});  // earlier half first
          continue;
        }
        if (a != wa) {
          if (still_stay)
            placeMoving(a, moving);
          else
            placeAll(a);
        }
        sweepWindow(a, b, tm, att, moved, moving);
      }
    }
    return std::move(out_);
  }

 private:
  // One window: the pairs that can come within reach, in their (sorted) order. Expected
  // contact is asked at `tm`, the middle of the breakpoints' window the window lies in.
  void sweepWindow(double wa, double wb, double tm, const std::vector<Attachment>& att,
                   const std::vector<double>& moved, const std::vector<int>& moving) {
    const double reach = ctx_.checks.clearance + ctx_.settings.horizon;
    std::vector<Swept> swept;
    for (const BodyPair& p : pairsNear(moved, moving, reach)) {
      Contact cls = ctx_.expected.at(p, tm);
      if (cls == Contact::Normal) cls = carriedContact(p, cls);
      if (cls == Contact::Skip) continue;
      Swept sw{p, cls, {}, {}, att[static_cast<size_t>(p.a)], att[static_cast<size_t>(p.b)]};
      sw.req.t0 = wa;
      sw.req.t1 = wb;
      sw.req.threshold = cls == Contact::Expected ? 0.0 : ctx_.checks.clearance;
      sw.req.accuracy = ctx_.accuracy;
      if (auto it = out_.tracks.find(p); it != out_.tracks.end() && !it->second.samples.empty())
        sw.req.start = it->second.samples.back();
      swept.push_back(std::move(sw));
      ++out_.pairs_swept;
    }
    for (Swept& sw : swept) sw.res = sweepPair(sw.req, distanceOf(sw), boundOf(sw));
    // The window's smallest clearance, accurate: every pair refined against it.
    double target = std::numeric_limits<double>::infinity();
    for (const Swept& sw : swept)
      if (sw.cls == Contact::Normal)
        for (const PairSample& smp : sw.res.samples) target = std::min(target, smp.d);
    // A clearance that is no finding is reported to the tolerance (growing above the
    // clearance), a finding to the finer sweep accuracy.
    const double slack = target < ctx_.checks.clearance
                             ? ctx_.accuracy
                             : ctx_.checks.tolerance + kSlackGrowth * (target - ctx_.checks.clearance);
    if (std::isfinite(target))
      for (Swept& sw : swept)
        if (sw.cls == Contact::Normal)
          refineToTarget(sw.res, sw.req, distanceOf(sw), boundOf(sw), target, slack);
    for (Swept& sw : swept) {
      out_.queries += sw.res.queries;
      Track& tr = out_.tracks[sw.pair];
      for (const PairSample& smp : sw.res.samples) {
        if (!tr.samples.empty() && smp.t <= tr.samples.back().t) continue;
        tr.samples.push_back(smp);
        tr.thresholds.push_back(sw.req.threshold);
        tr.expected.push_back(sw.cls == Contact::Expected);
      }
    }
    addToCurve(swept);
  }

  // Every body where it is at time a, and its box there.
  void placeAll(double a) {
    window_X_ = ctx_.bodies.poses(ctx_.motion.stateAt(a));
    boxes_.resize(window_X_.size());
    for (size_t i = 0; i < window_X_.size(); ++i)
      boxes_[i] = collision::bodyBounds(ctx_.bodies.body(static_cast<int>(i)), window_X_[i]);
  }

  // The bodies that move with the robot where they are at time a, and their boxes there; the
  // others stay.
  void placeMoving(double a, const std::vector<int>& moving) {
    for (int i : moving) {
      const size_t k = static_cast<size_t>(i);
      window_X_[k] = poseAt(i, a);
      boxes_[k] = collision::bodyBounds(ctx_.bodies.body(i), window_X_[k]);
    }
  }

  // The pairs, sorted, of which one body at least moves in the window and whose boxes at the
  // window's start, each grown by its body's travel bound `moved`, come within `reach`: every
  // pair that can come within reach in the window. Only the moving bodies are looked at, each
  // against every other body, so that still bodies, however many, cost a box test each.
  std::vector<BodyPair> pairsNear(const std::vector<double>& moved, const std::vector<int>& moving,
                                  double reach) const {
    auto grown = [&](int i) {
      Eigen::AlignedBox3d b = boxes_[static_cast<size_t>(i)];
      b.min().array() -= moved[static_cast<size_t>(i)];
      b.max().array() += moved[static_cast<size_t>(i)];
      return b;
    };
    // The bodies that travel, and the box around all their grown boxes: a still body farther
    // from it than reach is farther from each of them.
    std::vector<int> travelling;
    Eigen::AlignedBox3d all;
    for (int m : moving)
      if (moved[static_cast<size_t>(m)] > 0) travelling.push_back(m), all.extend(grown(m));
    if (travelling.empty()) return {};
    std::vector<int> others;
    for (int j = 0; j < ctx_.bodies.size(); ++j)
      if (moved[static_cast<size_t>(j)] > 0 || all.exteriorDistance(boxes_[static_cast<size_t>(j)]) <= reach)
        others.push_back(j);
    std::vector<BodyPair> pairs;
    for (int m : travelling) {
      const Eigen::AlignedBox3d bm = grown(m);
      for (int j : others) {
        // A pair of two travelling bodies is taken from the side of its first body.
        if (j == m || (moved[static_cast<size_t>(j)] > 0 && j < m)) continue;
        if (bm.exteriorDistance(grown(j)) > reach) continue;
        pairs.push_back({std::min(m, j), std::max(m, j)});
      }
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
  }

  // The window's caches of the robot's kinematics and of the path's travel: every pair of a
  // window is sampled at the same moments (the window's ends, their halves) and bounded over
  // the same intervals, so each is worked out once per window, not once per pair. A cached
  // value is the one computed afresh, to the bit.
  void forgetWindow() {
    kinematics_.clear();
    last_kinematics_ = nullptr;
    travel_.clear();
  }

  // The robot's frames and the gripper's opening at time t (a pair's samples come in runs at
  // the same t for both of its bodies: the last one is looked at first).
  WindowKinematics& kinematicsAt(double t) const {
    if (last_kinematics_ && last_kinematics_t_ == t) return *last_kinematics_;
    auto [it, added] = kinematics_.try_emplace(t);
    if (added) {
      WindowKinematics& k = it->second;
      forwardKinematics(ctx_.model, ctx_.path.q(t), ctx_.robot.X_SB, ctx_.robot.X_WT, k.frames);
      k.grip = ctx_.path.grip(t);
      k.X.resize(static_cast<size_t>(ctx_.bodies.size()));
      k.placed.assign(static_cast<size_t>(ctx_.bodies.size()), 0);
    }
    last_kinematics_t_ = t;
    last_kinematics_ = &it->second;
    return it->second;
  }

  // How far the joints and fingers travel over [t0, t1].
  const PathTravel& travelOver(double t0, double t1) const {
    auto [it, added] = travel_.try_emplace({t0, t1});
    if (added) it->second = ctx_.bounds.travel(ctx_.path, t0, t1);
    return it->second;
  }

  // Body i's geometry frame at time t within the current window (what moves with the robot
  // placed once per moment: the holds do not change within a window).
  Pose poseAt(int i, double t) const {
    const Body& b = ctx_.bodies.body(i);
    const bool link = ctx_.isMovingLink(i);
    const int h = !link && b.kind == BodyKind::Object ? held_in_window_[static_cast<size_t>(b.object)] : -1;
    if (!link && h < 0) {
      if (b.kind == BodyKind::Object && carried_[static_cast<size_t>(b.object)])
        return ctx_.motion.objectPose(b.object, t);
      return window_X_[static_cast<size_t>(i)];
    }
    WindowKinematics& k = kinematicsAt(t);
    const size_t u = static_cast<size_t>(i);
    if (!k.placed[u]) {
      k.X[u] = link ? geometryPose(ctx_.bodies.link(i), k.frames, k.grip)
                    : Pose(k.frames.X_ST * ctx_.motion.holds()[static_cast<size_t>(h)].X_TO);
      k.placed[u] = 1;
    }
    return k.X[u];
  }

  // Whether body i is a part on its devices' track in the current window (the window
  // overlaps the track's span) that nobody holds.
  bool freeCarried(int i) const {
    const Body& b = ctx_.bodies.body(i);
    if (b.kind != BodyKind::Object) return false;
    const CarriedPart* c = carried_[static_cast<size_t>(b.object)];
    return c && held_in_window_[static_cast<size_t>(b.object)] < 0 && window_b_ >= c->track.front().t &&
           window_a_ <= c->track.back().t;
  }

  // A carried part on its track that nobody holds rides on its belt's top and stops where it
  // meets a stop, as the devices' clock moves it: its pairs with the devices are not checked
  // (the clock keeps it out of them). With another such part it may touch (they queue): only
  // a penetration beyond the tolerance is a finding, as where a feeder puts a copy onto the
  // part before it (settings.hpp).
  Contact carriedContact(const BodyPair& p, Contact cls) const {
    auto device = [&](int i) {
      const Body& b = ctx_.bodies.body(i);
      return b.kind == BodyKind::Object && device_object_[static_cast<size_t>(b.object)];
    };
    const bool a = freeCarried(p.a), b = freeCarried(p.b);
    if ((a && device(p.b)) || (b && device(p.a))) return Contact::Skip;
    if (a && b) return Contact::Expected;
    return cls;
  }

  // mm: a bound on how far body i moves on its devices' track over [t0, t1] within the current
  // window (0 for what the devices do not carry, or the hand holds): the length of the track's
  // polyline there (its positions are linear between samples), plus its turn (the slerp's
  // angle) times the largest distance of the body's points from its origin.
  double carriedTravel(int i, double t0, double t1) const {
    if (!freeCarried(i) || t1 <= t0) return 0;
    const Body& b = ctx_.bodies.body(i);
    const std::vector<TrackSample>& tr = carried_[static_cast<size_t>(b.object)]->track;
    const double radius = MotionBounds::heldRadius(b.geometry.localBounds(), Pose::Identity());
    double d = 0;
    for (size_t k = 1; k < tr.size(); ++k) {
      const TrackSample& s0 = tr[k - 1];
      const TrackSample& s1 = tr[k];
      const double lo = std::max(t0, s0.t), hi = std::min(t1, s1.t);
      if (hi <= lo || s1.t <= s0.t) continue;
      const double share = (hi - lo) / (s1.t - s0.t);
      const double turn = Eigen::AngleAxisd(s0.X_SO.linear().transpose() * s1.X_SO.linear()).angle();
      d += share * ((s1.X_SO.translation() - s0.X_SO.translation()).norm() + turn * radius);
    }
    return d;
  }

  Attachment attachmentOf(int i) const {
    if (ctx_.isMovingLink(i)) return ctx_.linkAttachment(i);
    const Body& b = ctx_.bodies.body(i);
    if (b.kind == BodyKind::Object) {
      const int h = held_in_window_[static_cast<size_t>(b.object)];
      if (h >= 0)
        return ctx_.bounds.attach(
            LinkGeometry::kToolFrame,
            MotionBounds::heldRadius(b.geometry.localBounds(),
                                     ctx_.motion.holds()[static_cast<size_t>(h)].X_TO));
    }
    return Attachment{};
  }

  // A swept pair's distance and motion bound, as the sweep asks them (each function holds two
  // pointers, small enough not to be allocated per pair and window).
  DistanceAt distanceOf(const Swept& sw) const {
    return [this, s = &sw](double t) {
      const BodyPair& p = s->pair;
      const collision::DistanceResult d =
          collision::distance(ctx_.bodies.body(p.a).geometry, poseAt(p.a, t),
                              ctx_.bodies.body(p.b).geometry, poseAt(p.b, t), true);
      return PairSample{t, d.distance, d.p_A, d.p_B};
    };
  }

  BoundOver boundOf(const Swept& sw) const {
    return [this, s = &sw](double t0, double t1) {
      if (t1 <= t0) return 0.0;
      return ctx_.bounds.pairBound(travelOver(t0, t1), s->att_a, s->att_b) +
             carriedTravel(s->pair.a, t0, t1) + carriedTravel(s->pair.b, t0, t1);
    };
  }

  // The window's part of the clearance curve: at every moment some counted pair was sampled,
  // the smallest distance among the pairs the check counts there. A pair of normal proximity
  // counts throughout (linear between its samples); a pair of expected proximity only at its
  // samples that penetrate beyond the collision depth, as the events count it.
  void addToCurve(const std::vector<Swept>& swept) {
    std::vector<CurveSample>& curve = out_.curve;
    std::vector<double> ts;
    for (const Swept& sw : swept)
      for (const PairSample& smp : sw.res.samples)
        if (sw.cls == Contact::Normal || smp.d < -ctx_.collision_depth) ts.push_back(smp.t);
    std::sort(ts.begin(), ts.end());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    // Each pair's first sample at or after t: the times only grow, so it only moves on.
    std::vector<size_t> next(swept.size(), 0);
    for (double t : ts) {
      if (!curve.empty() && t <= curve.back().t) continue;
      CurveSample c;
      c.t = t;
      c.distance = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < swept.size(); ++k) {
        const Swept& sw = swept[k];
        const std::vector<PairSample>& v = sw.res.samples;
        size_t& i = next[k];
        while (i < v.size() && v[i].t < t) ++i;
        double d = std::numeric_limits<double>::infinity();
        if (sw.cls == Contact::Normal) {
          if (i == v.size()) continue;
          if (v[i].t == t || i == 0) {
            d = v[i].d;
          } else {
            const PairSample& a = v[i - 1];
            d = a.d + (v[i].d - a.d) * (t - a.t) / (v[i].t - a.t);
          }
        } else {
          for (size_t j = i; j < v.size() && v[j].t == t; ++j)
            if (v[j].d < -ctx_.collision_depth) d = v[j].d;
        }
        if (d < c.distance)
          c.distance = d,
          c.bodies = {ctx_.bodies.body(sw.pair.a).name, ctx_.bodies.body(sw.pair.b).name};
      }
      if (std::isfinite(c.distance)) curve.push_back(std::move(c));
    }
  }

  const VetContext& ctx_;
  const std::function<void(double)>& progress_;
  SweepStage out_;
  std::vector<int> held_in_window_;  ///< per object: the hold carrying it in the window, or -1
  std::vector<const CarriedPart*> carried_;  ///< per object: its devices' track, or null
  std::vector<bool> device_object_;          ///< per object: whether it stands for a device
  double window_a_ = 0, window_b_ = 0;       ///< the breakpoints' window being swept
  collision::BodyPoses window_X_;    ///< every body at the start of the window being swept
  std::vector<Eigen::AlignedBox3d> boxes_;  ///< every body's box there
  // A moment's bits, mixed (0 and -0, equal as keys, hash alike).
  struct TimeHash {
    static uint64_t bits(double t) {
      uint64_t u = 0;
      if (t != 0) std::memcpy(&u, &t, sizeof u);
      return u * 0x9E3779B97F4A7C15ull;
    }
    size_t operator()(double t) const { return static_cast<size_t>(bits(t) >> 17); }
    size_t operator()(const std::pair<double, double>& i) const {
      return static_cast<size_t>((bits(i.first) ^ (bits(i.second) >> 23)) >> 11);
    }
  };
  mutable std::unordered_map<double, WindowKinematics, TimeHash> kinematics_;
  mutable WindowKinematics* last_kinematics_ = nullptr;
  mutable double last_kinematics_t_ = 0;
  mutable std::unordered_map<std::pair<double, double>, PathTravel, TimeHash> travel_;
};

}  // namespace

// The windows in runs of kRunWindows, each run swept on a worker into a result of its own;
// the runs' results are appended in time order. The runs do not depend on the number of
// workers, and each run's result on itself alone, so the report is the same for any number.
SweepStage sweepPath(const VetContext& ctx) {
  const std::vector<Window> windows = windowsToSweep(ctx);
  std::vector<std::vector<Window>> runs;
  for (size_t k = 0; k < windows.size(); k += kRunWindows)
    runs.emplace_back(windows.begin() + static_cast<long>(k),
                      windows.begin() + static_cast<long>(std::min(windows.size(), k + kRunWindows)));
  // Progress from whichever worker gets there, the latest moment reached only.
  std::mutex progress_mutex;
  double shown = -1;
  const std::function<void(double)> progress = [&](double t) {
    if (!ctx.settings.progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    if (t <= shown) return;
    shown = t;
    ctx.settings.progress("sweep", t, ctx.path.cycleTime());
  };
  std::vector<SweepStage> swept(runs.size());
  Workers workers(ctx.settings.jobs);
  workers.run(runs.size(), [&](size_t k, int) { swept[k] = PathSweep(ctx, progress).run(runs[k]); });
  SweepStage out;
  for (SweepStage& r : swept) appendRun(out, std::move(r));
  return out;
}

}  // namespace olp::vet
