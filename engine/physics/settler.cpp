#include "engine/physics/settler.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include "engine/physics/world.hpp"
#include "engine/contact/expected.hpp"

namespace olp::physics {
namespace {

// A recording ended at (t_end, X_end), a sample between two at its own pose left out; empty if
// nothing was recorded.
std::vector<TrackSample> thinned(std::vector<TrackSample> r, double t_end, const Pose& X_end) {
  if (r.empty()) return r;
  if (t_end > r.back().t)
    r.push_back({t_end, X_end});
  else
    r.back().X_SO = X_end;
  const auto same = [](const Pose& a, const Pose& b) {
    return (a.translation() - b.translation()).norm() <= kTrackStill &&
           (a.linear() - b.linear()).cwiseAbs().maxCoeff() <= 1e-6;
  };
  std::vector<TrackSample> thin;
  for (size_t j = 0; j < r.size(); ++j)
    if (j == 0 || j + 1 == r.size() || !same(r[j].X_SO, thin.back().X_SO) ||
        !same(r[j].X_SO, r[j + 1].X_SO))
      thin.push_back(r[j]);
  return thin;
}

}  // namespace

// The run's model (read-only once built: settings, events, the hand's spans) and its data
// (modes, reference poses, what is watched, the outcome so far).
struct Settler::Run {
  Run(const Motion& m, double mm, double deg, const PhysicsSettings& settings);

  // Grasps and releases in time order (a grasp before a release at the same moment).
  struct Event {
    double t;
    int kind;  // 0 grasp, 1 release
    int hold;
  };

  // The hand passes through a free part it approaches or leaves (expected contact, one rule).
  struct HandSpans {
    vet::HoldSpans spans;
    int object;
  };

  // What moves in a tick: a robot link or a held part (its boxes at both ends of the tick), or an
  // awake part that still moves (its box grown by how far it can go in the tick).
  struct Mover {
    btVector3 lo, hi;
    int object;  // the part it is, or -1 for a robot link
    int link;    // robot 1's link (in robotBoxes' order), or -1 for a part
    bool hand;
    bool robot;  // the robot or what it holds
  };

  // A frozen part and a kinematic body of the tick near it, measured step by step.
  struct Watched {
    int part;
    World::Kinematic body;
    bool hand;
  };

  // A release settling.
  struct Active {
    Settled r;
    double quiet = 0;  // s it has been at rest
  };

  // The kinematic body a mover of the robot is: a link, or a held part.
  static World::Kinematic kinematic(const Mover& m) {
    return World::Kinematic{m.link, m.link >= 0 ? -1 : m.object};
  }

  // --- model
  const PhysicsSettings s;
  const double settle_mm, settle_deg;
  Motion motion;  // the caller's, copied: rest poses are applied here as they are found
  const Cell& cell;
  const double T, dt, v_rest, w_rest;
  World w;
  const int n;
  std::vector<Event> events;
  std::vector<HandSpans> ignore;
  const int tick_steps;
  const double margin;
  // How deep kinematic body b may press into a part at rest without moving it: a held part up
  // to the tolerance (interference within it is contact, as in the sweep), a link kWakeDepth.
  const double held_depth;

  // --- data
  Outcome out;
  long k = 0;             // the next step
  size_t e = 0;           // the next event
  std::vector<Pose> ref;  // where each part lies when not disturbed (the motion's)
  std::vector<PartMode> mode;
  std::vector<bool> flagged, ignoring;
  std::vector<std::set<int>> touched;
  // Per part: its disturbance (index into out.disturbances) until it has come to rest.
  std::vector<int> restless;
  std::vector<std::pair<btVector3, btVector3>> frozen_box;
  int awake = 0;
  std::vector<Active> active;
  // Per part: its poses since it woke or was let go, for the view (empty while not recorded).
  std::vector<std::vector<TrackSample>> rec;
  std::vector<Mover> movers;
  std::vector<Watched> watched;
  // How far (m) each kinematic body has slid along or drawn away from a frozen part it
  // touches, since it first touched it: (part, link, object) -> (along, away).
  std::map<std::tuple<int, int, int>, std::pair<double, double>> slid;
  // The nearest points last measured between a frozen part and a kinematic body watched near
  // it, with where both were: (part, link, object) -> them. A body that stands still beside
  // the part (the arm at a point while the hand opens, a dwell) is not measured again: GJK
  // gives the same for the same transforms.
  struct MeasuredGap {
    btTransform T_part, T_body;
    std::optional<Gap> gap;
  };
  std::map<std::tuple<int, int, int>, MeasuredGap> measured_gap;
  State st_a;  // the state at the start of the tick
  // Robot 1's link boxes at the start of the tick (those at the end of the one before).
  std::vector<std::pair<btVector3, btVector3>> boxes_a, boxes_b;
  std::vector<bool> hand;
  double quiet_all = 0;
  bool stale = true;  // the kinematic bodies lag behind: the last step simulated was not the last
  // The two states asked for last, by time (the robot and what it holds, once per moment).
  struct Cached {
    double t = -1;
    State st;
    long used = -1;
  };
  Cached cache[2];
  long uses = 0;

  const State& stateAt(double t);
  void forgetStates() { cache[0].t = cache[1].t = -1; }

  // Part i freezes at X (a static body), watched for what moves near it; part i wakes.
  void freeze(int i, const Pose& X);
  void wake(int i);
  // Part i's recording from time t at X, its samples so far ended at (t_end, X_end) and thinned.
  void recordFrom(int i, double t, const Pose& X);
  std::vector<TrackSample> recorded(int i, double t_end, const Pose& X_end);
  void watchFor(int i);
  bool settling(int i) const;
  // A disturbed part comes to rest at X_SO at time t: the finding says where, and the motion
  // has it there from then on.
  void rests(int i, const Pose& X_SO, double t, bool rested);
  // A release ends: where it came to rest, its drift, tilt and drop.
  void finish(Active& a, double t, bool rested);
  bool apart(const Mover& m, const btVector3& lo, const btVector3& hi) const;
  bool handOn(int i, double t) const;
  double pressDepth(World::Kinematic b) const { return b.object >= 0 ? held_depth : kWakeDepth; }
  bool moves(const Watched& wt, const State& s0, const State& s1);
  std::optional<Gap> gapOf(const Watched& wt, const btTransform& T_b);
  bool pressedAt(int i, const Pose& X_SO, const State& st) const;

  // Statics (docs/vetting.md, Physics): part i, let go at rest at X at time t, set on its
  // supports where statics decide (World::restOnSupports), and nothing that moves (the tick's
  // movers; at the start robot 1's `links` boxes) comes near it: where it rests.
  std::optional<Pose> statics(int i, const Pose& X, double t,
                              const std::vector<std::pair<btVector3, btVector3>>* links = nullptr);

  void wakeNear(double t0, double t1);
  void doEvents(double t);
  void wakePressed(double t0, double t1);
  bool step(double t0, double t1);
  void watch(double t);
  void record(double t);
  void finishAndFreeze(double t);
  bool running() const;
  // Stage `which` of step k (Settler::stage).
  bool stage(Stage which);
};

Settler::Run::Run(const Motion& m, double mm, double deg, const PhysicsSettings& settings)
    : s(settings),
      settle_mm(mm),
      settle_deg(deg),
      motion(m),
      cell(motion.cell()),
      T(motion.path().cycleTime()),
      dt(s.step),
      v_rest(s.rest_speed * kM),
      w_rest(s.rest_spin * M_PI / 180),
      w(cell, s, s.robot),
      n(w.objectCount()),
      tick_steps(std::max(1, static_cast<int>(std::lround(s.tick / s.step)))),
      margin(s.wake_margin * kM),
      held_depth(std::max(kWakeDepth, s.tolerance * kM)) {
  for (size_t h = 0; h < motion.holds().size(); ++h) {
    const Hold& hd = motion.holds()[h];
    if (cell.objects[static_cast<size_t>(hd.object)].physics.fixed) continue;
    events.push_back({hd.t_grasp, 0, static_cast<int>(h)});
    ignore.push_back({vet::holdSpans(motion.path(), hd), hd.object});
    if (hd.release_point >= 0) events.push_back({hd.t_release, 1, static_cast<int>(h)});
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.t != b.t ? a.t < b.t : a.kind < b.kind;
  });
  const size_t un = static_cast<size_t>(n);
  ref.resize(un);
  mode.assign(un, PartMode::Fixed);
  flagged.assign(un, false);
  ignoring.assign(un, false);
  touched.assign(un, {});
  restless.assign(un, -1);
  rec.assign(un, {});
  frozen_box.resize(un);
  const State st0 = motion.stateAt(0);
  if (s.robot) w.moveRobot(cell, st0);
  st_a = st0;
  if (s.robot && w.hasRobot()) w.robotBoxes(cell, st_a, boxes_a, &hand);
  // At the start each free part, lowest first, is at rest where the cell puts it where statics
  // say so (frozen there, at no step); the others settle (a part put in the air falls).
  std::vector<int> order;
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    ref[u] = st0.X_SO[u];
    if (!cell.objects[u].physics.fixed) order.push_back(i);
  }
  std::vector<double> bottom(un, 0);
  for (int i : order) {
    btVector3 lo, hi;
    w.objectBoxAt(i, ref[static_cast<size_t>(i)], lo, hi);
    bottom[static_cast<size_t>(i)] = lo.z();
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return bottom[static_cast<size_t>(a)] < bottom[static_cast<size_t>(b)];
  });
  for (int i : order) {
    const size_t u = static_cast<size_t>(i);
    w.makeDynamic(i, ref[u]);
    mode[u] = PartMode::Awake;
    ++awake;
    recordFrom(i, 0, ref[u]);
    if (statics(i, ref[u], 0, &boxes_a)) freeze(i, ref[u]);
  }
}

std::optional<Pose> Settler::Run::statics(
    int i, const Pose& X, double t, const std::vector<std::pair<btVector3, btVector3>>* links) {
  btVector3 lo, hi;
  w.objectBoxAt(i, X, lo, hi);
  const Mover part{lo, hi, i, -1, false, false};
  // Nothing that moves comes near: the robot (but the hand where it passes through the part),
  // what it holds, an awake part.
  if (links) {
    for (size_t j = 0; j < links->size(); ++j) {
      if (hand[j] && handOn(i, t)) continue;
      if (!apart(part, (*links)[j].first, (*links)[j].second)) return std::nullopt;
    }
  }
  for (const Mover& m : movers) {
    if (m.object == i || (m.hand && handOn(i, t))) continue;
    if (!apart(m, lo, hi)) return std::nullopt;
  }
  for (int j = 0; j < n; ++j) {
    if (j == i || mode[static_cast<size_t>(j)] != PartMode::Awake) continue;
    btVector3 lo2, hi2;
    w.objectBox(j, lo2, hi2);
    if (!apart(part, lo2, hi2)) return std::nullopt;
  }
  return w.restOnSupports(i, X, held_depth, margin);
}

const State& Settler::Run::stateAt(double t) {
  ++uses;
  for (Cached& c : cache)
    if (c.t == t) {
      c.used = uses;
      return c.st;
    }
  Cached& c = cache[0].used <= cache[1].used ? cache[0] : cache[1];
  c.st = motion.stateAt(t);
  c.t = t;
  c.used = uses;
  return c.st;
}

void Settler::Run::freeze(int i, const Pose& X) {
  const size_t u = static_cast<size_t>(i);
  w.makeStatic(i, X);
  w.objectBox(i, frozen_box[u].first, frozen_box[u].second);
  mode[u] = PartMode::Frozen;
  --awake;
  rec[u].clear();
  watchFor(i);
}

void Settler::Run::wake(int i) {
  const Pose X = w.pose(i);
  w.makeDynamic(i, X);
  mode[static_cast<size_t>(i)] = PartMode::Awake;
  ++awake;
  recordFrom(i, static_cast<double>(k) * dt, X);
}

void Settler::Run::recordFrom(int i, double t, const Pose& X) {
  auto& r = rec[static_cast<size_t>(i)];
  r.clear();
  r.push_back({t, X});
}

std::vector<TrackSample> Settler::Run::recorded(int i, double t_end, const Pose& X_end) {
  std::vector<TrackSample> r;
  r.swap(rec[static_cast<size_t>(i)]);
  return thinned(std::move(r), t_end, X_end);
}

bool Settler::Run::settling(int i) const {
  return std::any_of(active.begin(), active.end(),
                     [i](const Active& a) { return a.r.object == i; });
}

void Settler::Run::rests(int i, const Pose& X_SO, double t, bool rested) {
  const size_t u = static_cast<size_t>(i);
  if (restless[u] < 0) return;
  Disturbance& d = out.disturbances[static_cast<size_t>(restless[u])];
  d.X_rest = X_SO;
  d.t_rest = t;
  d.rested = rested;
  d.track = recorded(i, t, X_SO);
  restless[u] = -1;
  motion.setMovedPose(i, t, X_SO);
  forgetStates();
}

void Settler::Run::finish(Active& a, double t, bool rested) {
  Settled& r = a.r;
  if (rested) w.projectOut(r.object);
  r.t_rest = t;
  r.rested = rested;
  r.X_rest = w.pose(r.object);
  const Pose P_release = w.measured(r.object, r.X_release), P_rest = w.measured(r.object, r.X_rest);
  r.drift = (P_rest.translation() - P_release.translation()).norm();
  r.tilt = tiltBetween(P_release, P_rest);
  r.drop = P_release.translation().z() - P_rest.translation().z();
  r.track = recorded(r.object, t, r.X_rest);
  if (r.drift <= settle_mm && r.tilt <= settle_deg) r.track.clear();  // settled where let go
  if (mode[static_cast<size_t>(r.object)] == PartMode::Awake) recordFrom(r.object, t, r.X_rest);
  motion.setRestPose(r.hold, r.X_rest);
  forgetStates();
  ref[static_cast<size_t>(r.object)] = r.X_rest;
  flagged[static_cast<size_t>(r.object)] = false;
  touched[static_cast<size_t>(r.object)].clear();
  out.settled.push_back(r);
}

// Whether a mover's box stays farther than the margin from the box lo-hi.
bool Settler::Run::apart(const Mover& m, const btVector3& lo, const btVector3& hi) const {
  for (int d = 0; d < 3; ++d)
    if (m.lo[d] - margin > hi[d] || m.hi[d] + margin < lo[d]) return true;
  return false;
}

// Frozen part i watched (afresh: nothing slid yet) for the tick's links and held parts near it.
void Settler::Run::watchFor(int i) {
  watched.erase(std::remove_if(watched.begin(), watched.end(),
                               [&](const Watched& wt) { return wt.part == i; }),
                watched.end());
  std::erase_if(slid, [&](const auto& kv) { return std::get<0>(kv.first) == i; });
  const size_t u = static_cast<size_t>(i);
  for (const Mover& m : movers)
    if (m.robot && m.object != i && !apart(m, frozen_box[u].first, frozen_box[u].second))
      watched.push_back({i, kinematic(m), m.hand});
}

// Whether the hand passes through part i at time t (grasp approach, release retreat).
bool Settler::Run::handOn(int i, double t) const {
  for (const HandSpans& sp : ignore)
    if (sp.object == i && sp.spans.handOnFreePart(t)) return true;
  return false;
}

// Whether the watched body would move its frozen part in the step from state s0 to s1: it
// presses into it, deeper than pressDepth at the step's end or by the next step's end at the
// step's pace (as Bullet pushes an awake part, one step ahead); or, since it first touched it,
// it has slid along it in contact (dragging it) or drawn away beneath it (a support taken away)
// by more than kWakeDepth in all; a held part sliding along it, by more than the tolerance (set
// into it within the tolerance, it is in contact, and moves along it as a program's rounding
// leaves it). Drawing away from above, or sliding while drawing away, moves nothing.
bool Settler::Run::moves(const Watched& wt, const State& s0, const State& s1) {
  const btTransform T0 = w.where(cell, s0, wt.body), T1 = w.where(cell, s1, wt.body);
  const auto key = std::make_tuple(wt.part, wt.body.link, wt.body.object);
  {
    // Farther from the part's box than the touch gap plus the most any of its points moves in
    // the step: it neither touches the part nor reaches into it by the next step's end (what
    // the nearest points below would say, at the cost of a box).
    btVector3 lo, hi;
    double radius = 0;
    w.kinematicBox(wt.body, T1, lo, hi, radius);
    const btMatrix3x3 turn = T0.getBasis().transposeTimes(T1.getBasis());
    const double cos_angle = std::clamp((turn[0][0] + turn[1][1] + turn[2][2] - 1) / 2, -1.0, 1.0);
    const double reach =
        (T1.getOrigin() - T0.getOrigin()).length() + std::acos(cos_angle) * radius + kTouchGap;
    const auto& [flo, fhi] = frozen_box[static_cast<size_t>(wt.part)];
    for (int d = 0; d < 3; ++d)
      if (lo[d] - reach > fhi[d] || hi[d] + reach < flo[d]) {
        slid.erase(key);
        return false;
      }
  }
  const std::optional<Gap> g = gapOf(wt, T1);
  if (!g) return true;
  const btVector3 step = g->point - T0 * (T1.inverse() * g->point);  // its nearest point's
  const double towards = step.dot(g->normal);
  if (g->distance - std::max(towards, 0.0) < -pressDepth(wt.body)) return true;
  if (g->distance >= kTouchGap) {
    slid.erase(key);
    return false;
  }
  auto& [along, away] = slid[key];
  if (towards >= 0 && g->distance < kWakeDepth) along += (step - towards * g->normal).length();
  if (towards < 0 && g->normal.z() > 0) away -= towards;  // the part lies on it
  if (wt.body.object >= 0) return along > held_depth || away > kWakeDepth;
  return along + away > kWakeDepth;
}

// The nearest points of frozen part wt.part where it lies and its watched body at T_b: those
// measured last for the pair where neither has moved since.
std::optional<Gap> Settler::Run::gapOf(const Watched& wt, const btTransform& T_b) {
  const btTransform& T_part = w.shapeTransform(wt.part);
  const auto [it, added] =
      measured_gap.try_emplace(std::make_tuple(wt.part, wt.body.link, wt.body.object));
  MeasuredGap& m = it->second;
  if (added || !(m.T_part == T_part) || !(m.T_body == T_b)) {
    m.T_part = T_part;
    m.T_body = T_b;
    m.gap = w.gap(wt.part, wt.body, T_b);
  }
  return m.gap;
}

// Whether a kinematic body of the tick (in state st) would press into part i put at X_SO: a
// part the robot pushed less than `settle` is not put back at its reference pose into the
// finger that pushed it.
bool Settler::Run::pressedAt(int i, const Pose& X_SO, const State& st) const {
  btVector3 lo, hi;
  w.objectBoxAt(i, X_SO, lo, hi);
  for (const Mover& m : movers) {
    if (!m.robot || m.object == i || (m.hand && handOn(i, st.t)) || apart(m, lo, hi)) continue;
    const World::Kinematic b = kinematic(m);
    const std::optional<Gap> g = w.gap(i, X_SO, b, w.where(cell, st, b));
    if (!g || g->distance < -pressDepth(b)) return true;
  }
  return false;
}

// A frozen part wakes when a falling or pushed part's box, grown by how far it can go within
// the tick, comes near it. One that the robot's or a held part's box comes near (a kinematic
// body: it moves the part only through their contact) is watched: each step measures their
// nearest points where the body is at the step's end (`moves`). A held part does not count
// for itself.
void Settler::Run::wakeNear(double t0, double t1) {
  const State st_b = motion.stateAt(t1);
  movers.clear();
  if (s.robot && w.hasRobot()) {
    boxes_b.clear();
    w.robotBoxes(cell, st_b, boxes_b);
    for (size_t j = 0; j < boxes_a.size(); ++j) {
      Mover m{boxes_a[j].first, boxes_a[j].second, -1, static_cast<int>(j), hand[j], true};
      m.lo.setMin(boxes_b[j].first);
      m.hi.setMax(boxes_b[j].second);
      movers.push_back(m);
    }
    boxes_a.swap(boxes_b);
  }
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    if (!st_a.held[u] && !st_b.held[u] && mode[u] != PartMode::Held) continue;
    Mover m{{}, {}, i, -1, false, true};
    btVector3 lo2, hi2;
    w.objectBoxAt(i, st_a.X_SO[u], m.lo, m.hi);
    w.objectBoxAt(i, st_b.X_SO[u], lo2, hi2);
    m.lo.setMin(lo2);
    m.hi.setMax(hi2);
    movers.push_back(m);
  }
  const double tick = t1 - t0;
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    if (mode[u] != PartMode::Awake || (!settling(i) && !w.moving(i, v_rest, w_rest))) continue;
    Mover m{{}, {}, i, -1, false, false};
    w.objectBox(i, m.lo, m.hi);
    const double reach = w.velocity(i).length() * tick + 0.5 * kGravity * tick * tick;
    m.lo -= btVector3(reach, reach, reach);
    m.hi += btVector3(reach, reach, reach);
    movers.push_back(m);
  }
  watched.clear();
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    if (mode[u] != PartMode::Frozen) continue;
    for (const Mover& m : movers) {
      if (m.robot || m.object == i || apart(m, frozen_box[u].first, frozen_box[u].second)) continue;
      wake(i);
      break;
    }
    if (mode[u] == PartMode::Frozen) watchFor(i);
  }
  st_a = st_b;
}

void Settler::Run::doEvents(double t) {
  while (e < events.size() && events[e].t <= t) {
    const Event& ev = events[e++];
    const Hold& hd = motion.holds()[static_cast<size_t>(ev.hold)];
    const size_t i = static_cast<size_t>(hd.object);
    if (ev.kind == 0) {
      for (size_t a = 0; a < active.size(); ++a)
        if (active[a].r.object == hd.object) {
          finish(active[a], ev.t, false);
          active.erase(active.begin() + static_cast<long>(a));
          break;
        }
      if (mode[i] == PartMode::Awake) --awake;
      rests(hd.object, w.pose(hd.object), ev.t, false);  // grasped where it lies
      rec[i].clear();
      w.makeKinematic(hd.object);
      mode[i] = PartMode::Held;
    } else {
      Active a;
      a.r.hold = ev.hold;
      a.r.object = hd.object;
      a.r.t_release = ev.t;
      a.r.X_release = motion.objectPose(hd.object, ev.t);
      w.makeDynamic(hd.object, a.r.X_release);
      ignoring[i] = false;
      mode[i] = PartMode::Awake;
      ++awake;
      recordFrom(hd.object, ev.t, a.r.X_release);
      // Let go at rest on static supports, its centre well within them: set on them, no step.
      if (motion.program().points[static_cast<size_t>(hd.release_point)].isStop() &&
          statics(hd.object, a.r.X_release, ev.t)) {
        finish(a, ev.t, true);
        freeze(hd.object, a.r.X_rest);
        continue;
      }
      // Set into its supports within the tolerance: lifted out along their normals, never the
      // supports pushed away (shallower interference is the solver's to resolve).
      if (s.tolerance > 0) w.projectOut(hd.object, kWakeDepth, held_depth);
      active.push_back(a);
    }
  }
}

void Settler::Run::wakePressed(double t0, double t1) {
  for (size_t j = 0; j < watched.size(); ++j) {
    const Watched wt = watched[j];
    if (mode[static_cast<size_t>(wt.part)] != PartMode::Frozen || (wt.hand && handOn(wt.part, t1)))
      continue;
    const State& s0 = stateAt(t0);
    const State& s1 = stateAt(t1);
    if (moves(wt, s0, s1)) wake(wt.part);
  }
}

bool Settler::Run::step(double t0, double t1) {
  // Nothing can move: no step. The robot and what it holds are put where they are when
  // stepping starts again.
  if (awake == 0) {
    stale = true;
    return false;
  }
  const State& st_c = stateAt(t1);
  // And, after a span not stepped, at its start.
  const State* st_0 = stale ? &stateAt(t0) : nullptr;
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    const bool on = handOn(i, t1);
    if (s.robot && on != ignoring[u]) w.ignoreHand(i, on), ignoring[u] = on;
    if (mode[u] == PartMode::Held) {
      if (st_0) w.moveObject(i, st_0->X_SO[u], true);
      w.moveObject(i, st_c.X_SO[u]);
    }
  }
  if (s.robot) {
    if (st_0) w.moveRobot(cell, *st_0, true);
    w.moveRobot(cell, st_c);
  }
  stale = false;
  w.step(dt);
  ++out.steps;
  w.touching(touched);
  return true;
}

void Settler::Run::watch(double t) {
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    if (mode[u] != PartMode::Awake || flagged[u] || settling(i)) continue;
    const Pose X = w.pose(i);
    const Pose P = w.measured(i, X), P_ref = w.measured(i, ref[u]);
    const double drift = (P.translation() - P_ref.translation()).norm();
    const double tilt = tiltBetween(P_ref, P);
    if (drift > settle_mm || tilt > settle_deg) {
      flagged[u] = true;
      Disturbance d;
      d.object = i;
      d.t = t;
      d.drift = drift;
      d.tilt = tilt;
      d.by.assign(touched[u].begin(), touched[u].end());
      restless[u] = static_cast<int>(out.disturbances.size());
      out.disturbances.push_back(d);
    }
  }
  for (int i = 0; i < n; ++i)
    if (mode[static_cast<size_t>(i)] == PartMode::Held) touched[static_cast<size_t>(i)].clear();
}

// Each awake part's pose, as often as kTrackPeriod asks, while it is recorded.
void Settler::Run::record(double t) {
  for (int i = 0; i < n; ++i) {
    auto& r = rec[static_cast<size_t>(i)];
    if (mode[static_cast<size_t>(i)] != PartMode::Awake || r.empty() ||
        t - r.back().t < kTrackPeriod - kTimeSlack)
      continue;
    r.push_back({t, w.pose(i)});
  }
}

void Settler::Run::finishAndFreeze(double t) {
  const bool still = w.quiet(v_rest, w_rest);
  quiet_all = still ? quiet_all + dt : 0;
  std::vector<Active> done;
  for (size_t a = 0; a < active.size();) {
    active[a].quiet = still ? active[a].quiet + dt : 0;
    const bool rested = active[a].quiet >= s.rest_time - kTimeSlack;
    if (rested || t - active[a].r.t_release >= s.max_settle - kTimeSlack) {
      done.push_back(active[a]);
      active.erase(active.begin() + static_cast<long>(a));
    } else {
      ++a;
    }
  }
  const bool at_rest = quiet_all >= s.rest_time - kTimeSlack && active.empty();
  if (at_rest) {
    // Everything at rest: each part freezes where it lies, one that was not disturbed back at
    // its reference pose (where the motion has it) unless the robot would press into it
    // there; the robot wakes it again where it would move it.
    quiet_all = 0;
    const State& st_c = stateAt(std::min(t, T));
    for (int i = 0; i < n; ++i) {
      const size_t u = static_cast<size_t>(i);
      if (mode[u] == PartMode::Awake &&
          !std::any_of(done.begin(), done.end(),
                       [&](const Active& a) { return a.r.object == i; })) {
        if (flagged[u]) rests(i, w.pose(i), t, true);
        freeze(i, flagged[u] || pressedAt(i, ref[u], st_c) ? w.pose(i) : ref[u]);
      }
    }
  }
  // The parts that came to rest, lowest first: each is moved out of what it rests on (frozen
  // by now) and frozen in turn.
  std::stable_sort(done.begin(), done.end(), [&](const Active& a, const Active& b) {
    return w.pose(a.r.object).translation().z() < w.pose(b.r.object).translation().z();
  });
  for (Active& a : done) {
    const bool rested = a.quiet >= s.rest_time - kTimeSlack;
    finish(a, t, rested);
    if (rested && at_rest) freeze(a.r.object, a.r.X_rest);
  }
}

bool Settler::Run::running() const {
  const double t_next = static_cast<double>(k + 1) * dt;
  // Past the cycle's end: on while a disturbed part still moves, up to max_settle.
  const bool moving_on =
      std::any_of(restless.begin(), restless.end(), [](int d) { return d >= 0; });
  return !(t_next > T && e == events.size() && active.empty() &&
           (!moving_on || t_next > T + s.max_settle + kTimeSlack));
}

bool Settler::Run::stage(Stage which) {
  const double t_now = static_cast<double>(k) * dt, t_next = static_cast<double>(k + 1) * dt;
  const double t0 = std::min(t_now, T), t1 = std::min(t_next, T);
  switch (which) {
    case Stage::Wake:
      if (k % tick_steps == 0)
        wakeNear(t0, std::min(static_cast<double>(k + tick_steps) * dt, T));
      return true;
    case Stage::Events:
      doEvents(t_next);
      return true;
    case Stage::Press:
      wakePressed(t0, t1);
      return true;
    case Stage::Step:
      return step(t0, t1);
    case Stage::Watch:
      watch(t_next);
      return true;
    case Stage::Record:
      record(t_next);
      return true;
    case Stage::Finish:
      finishAndFreeze(t_next);
      return true;
  }
  return true;
}

Settler::Settler(const Motion& motion, double settle_mm, double settle_deg,
                 const PhysicsSettings& settings)
    : run_(std::make_unique<Run>(motion, settle_mm, settle_deg, settings)) {}
Settler::~Settler() = default;

bool Settler::running() const {
  return run_->running();
}
void Settler::advance() {
  Run& r = *run_;
  if (r.s.progress && r.k % kProgressSteps == 0)
    r.s.progress(std::min(static_cast<double>(r.k) * r.dt, r.T), r.T);
  for (Stage which : kStages)
    if (!r.stage(which)) break;
  ++r.k;
}
bool Settler::stage(Stage which) {
  return run_->stage(which);
}

Outcome Settler::outcome() const {
  Outcome o = run_->out;
  // Disturbed parts that still moved when the settle ran out: where they were then.
  for (int i = 0; i < run_->n; ++i) {
    const int d = run_->restless[static_cast<size_t>(i)];
    if (d < 0) continue;
    Disturbance& dist = o.disturbances[static_cast<size_t>(d)];
    dist.X_rest = run_->w.pose(i);
    dist.t_rest = std::max(run_->T, dist.t);
    dist.rested = false;
    dist.track = thinned(run_->rec[static_cast<size_t>(i)], dist.t_rest, dist.X_rest);
  }
  return o;
}

void Settler::wakeNear(double t0, double t1) {
  run_->wakeNear(t0, t1);
}
void Settler::events(double t) {
  run_->doEvents(t);
}
void Settler::wakePressed(double t0, double t1) {
  run_->wakePressed(t0, t1);
}
bool Settler::step(double t0, double t1) {
  return run_->step(t0, t1);
}
void Settler::watch(double t) {
  run_->watch(t);
}
void Settler::record(double t) {
  run_->record(t);
}
void Settler::finishAndFreeze(double t) {
  run_->finishAndFreeze(t);
}
PartMode Settler::mode(int object) const {
  return run_->mode.at(static_cast<size_t>(object));
}
Pose Settler::pose(int object) const {
  if (run_->mode.at(static_cast<size_t>(object)) == PartMode::Fixed)
    return run_->cell.objects[static_cast<size_t>(object)].X_SO;
  return run_->w.pose(object);
}
long Settler::steps() const {
  return run_->out.steps;
}
const Motion& Settler::motion() const {
  return run_->motion;
}

}  // namespace olp::physics
