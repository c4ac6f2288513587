// The devices on the program's clock: an event-driven kinematic run of belts, feeders,
// turntables and sensors (docs/devices.md).

#include "engine/devices/clock.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/geometry/mesh.hpp"

namespace olp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;  // mm, s: what counts as touching, as now
constexpr double kGap = 1e-6;  // mm: a part this close to what holds it is held
constexpr double kOnBelt =
    1.0;  // mm: a part whose bottom is this close to a belt's top rests on it

// The box of `local` bounds placed at X_AB, as bounds in frame A.
Eigen::AlignedBox3d placed(const Eigen::AlignedBox3d& local, const Pose& X_AB) {
  Eigen::AlignedBox3d out;
  for (int k = 0; k < 8; ++k)
    out.extend(X_AB * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)));
  return out;
}

Eigen::AlignedBox3d bottomCentredBox(const Vec3& size) {
  return Eigen::AlignedBox3d(Vec3(-size.x() / 2, -size.y() / 2, 0),
                             Vec3(size.x() / 2, size.y() / 2, size.z()));
}

Eigen::AlignedBox3d localBounds(const Shape& shape) {
  if (shape.kind != Shape::Kind::Mesh) return shapeBounds(shape);
  const TriangleMesh mesh = shapeMesh(shape);
  return shapeBounds(shape, &mesh);
}

// Whether two intervals overlap by more than touching.
bool overlaps(double a0, double a1, double b0, double b1) {
  return a0 < b1 - kEps && b0 < a1 - kEps;
}

// The range of s for which some point of the segment p1 + u (p2 - p1), u in [0, 1], lies in
// the box lo..hi after moving by -s * dir: min and max of s over a convex polygon of (u, s),
// found among its vertices. Empty (lo > hi) when the segment never meets the box.
std::pair<double, double> segmentHits(const Vec3& p1, const Vec3& p2, const Vec3& dir,
                                      const Eigen::AlignedBox3d& box) {
  // Constraints a * u + b * s <= c.
  struct Half {
    double a, b, c;
  };
  std::vector<Half> halves = {{-1, 0, 0}, {1, 0, 1}};
  const Vec3 U = p2 - p1;
  for (int k = 0; k < 3; ++k) {
    // lo <= p1 + u U - s dir <= hi
    halves.push_back({U[k], -dir[k], box.max()[k] - p1[k]});
    halves.push_back({-U[k], dir[k], p1[k] - box.min()[k]});
  }
  double lo = kInf, hi = -kInf;
  for (size_t i = 0; i < halves.size(); ++i)
    for (size_t j = i + 1; j < halves.size(); ++j) {
      const Half &m = halves[i], &n = halves[j];
      const double det = m.a * n.b - m.b * n.a;
      if (std::abs(det) < 1e-12) continue;
      const double u = (m.c * n.b - m.b * n.c) / det;
      const double s = (m.a * n.c - m.c * n.a) / det;
      const bool inside = std::all_of(halves.begin(), halves.end(), [&](const Half& h) {
        return h.a * u + h.b * s <= h.c + 1e-9 * (1 + std::abs(h.c));
      });
      if (!inside) continue;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  return {lo, hi};
}

// The range of s for which the point p + s * dir lies in the box.
std::pair<double, double> pointHits(const Vec3& p, const Vec3& dir,
                                    const Eigen::AlignedBox3d& box) {
  double lo = -kInf, hi = kInf;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dir[k]) < 1e-12) {
      if (p[k] < box.min()[k] || p[k] > box.max()[k]) return {kInf, -kInf};
      continue;
    }
    double a = (box.min()[k] - p[k]) / dir[k], b = (box.max()[k] - p[k]) / dir[k];
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  return {lo, hi};
}

}  // namespace

double DevicePart::travelAt(double t) const {
  if (travel.empty() || t <= travel.front().first)
    return travel.empty() ? 0 : travel.front().second;
  if (t >= travel.back().first) return travel.back().second;
  const auto it = std::upper_bound(travel.begin(), travel.end(), t,
                                   [](double v, const auto& k) { return v < k.first; });
  const auto& [t1, s1] = *it;
  const auto& [t0, s0] = *(it - 1);
  return t1 > t0 ? s0 + (s1 - s0) * (t - t0) / (t1 - t0) : s1;
}

DeviceClock::DeviceClock(const Cell& cell) : cell_(cell) {
  // Only free objects ride or are copied: a fixed one's mesh is not read.
  for (const Object& o : cell.objects)
    bounds_.push_back(o.physics.fixed ? Eigen::AlignedBox3d() : localBounds(o.shape));
  std::vector<std::string> templates;
  for (const Device& d : cell.devices) {
    if (const auto* f = std::get_if<Feeder>(&d.spec)) {
      feeders_.push_back({d.index, 0, 0});
      templates.push_back(f->object);
    }
    if (d.kind() == DeviceKind::Turntable) turntables_.push_back({d.index, {}});
  }
  // Free objects at rest on a belt ride it; a feeder's object is only its copies' pattern.
  for (const Object& o : cell.objects) {
    if (o.physics.fixed || std::find(templates.begin(), templates.end(), o.name) != templates.end())
      continue;
    DevicePart p;
    p.name = o.name;
    p.object = o.index;
    p.X_S_in = o.X_SO;
    p.belt = beltUnder(p);
    if (p.belt == 0) continue;
    p.state = DevicePart::State::Riding;
    p.travel.push_back({0, 0});
    parts_.push_back(std::move(p));
  }
  for (FeederState& f : feeders_) {
    const Device& d = device(f.device);
    DevicePart probe;
    probe.object = cell.findObject(std::get<Feeder>(d.spec).object)->index;
    probe.X_S_in = d.X_SD;
    f.belt = beltUnder(probe);
    // A timed feeder's first copy is due at once.
    if (const auto& every = std::get<Feeder>(d.spec).every) f.clock = *every;
  }
  feed(std::nullopt);
}

int DeviceClock::beltUnder(const DevicePart& p) const {
  for (const Device& d : cell_.devices) {
    if (d.kind() != DeviceKind::Conveyor) continue;
    const auto& c = std::get<Conveyor>(d.spec);
    const Eigen::AlignedBox3d e = extentOn(p, d.index, 0);
    if (std::abs(e.min().z() - c.height) <= kOnBelt && std::abs(e.center().x()) < c.length / 2 &&
        std::abs(e.center().y()) <= c.width / 2)
      return d.index;
  }
  return 0;
}

Eigen::AlignedBox3d DeviceClock::extentOn(const DevicePart& p, int belt, double s) const {
  Eigen::AlignedBox3d e =
      placed(bounds_[static_cast<size_t>(p.object - 1)], device(belt).X_SD.inverse() * p.X_S_in);
  e.translate(Vec3(s, 0, 0));
  return e;
}

bool DeviceClock::running(int belt) const {
  const Device& d = device(belt);
  return !d.out_bit || (outputs_ >> *d.out_bit & 1u);
}

bool DeviceClock::output(int bit) const {
  return outputs_ >> bit & 1u;
}

void DeviceClock::feed(std::optional<int> rising_bit) {
  for (FeederState& f : feeders_) {
    const Device& d = device(f.device);
    const auto& spec = std::get<Feeder>(d.spec);
    const bool due = spec.every ? f.clock >= *spec.every - kEps
                                : rising_bit && d.out_bit == *rising_bit;
    if (!due || (spec.count > 0 && f.made >= spec.count)) continue;
    const Object* o = cell_.findObject(spec.object);
    assert(o);  // the reader checked it
    DevicePart p;
    // Numbered by object, not by feeder: two feeders of one part make distinct names.
    ++f.made;
    p.name = fmt::format("{}#{}", spec.object, ++copies_[spec.object]);
    p.object = o->index;
    p.copy = copies_made_++;
    p.t_in = t_;
    p.X_S_in = d.X_SD;
    p.travel.push_back({t_, 0});
    p.belt = f.belt;
    p.state = p.belt ? DevicePart::State::Riding : DevicePart::State::Still;
    parts_.push_back(std::move(p));
    f.clock = 0;
  }
}

double DeviceClock::nextEvent() const {
  double next = kInf;
  for (const FeederState& f : feeders_) {
    const Device& d = device(f.device);
    const auto& spec = std::get<Feeder>(d.spec);
    if (!spec.every || (spec.count > 0 && f.made >= spec.count)) continue;
    // A timed feeder's clock runs while the belt its copies land on runs.
    if (f.belt && !running(f.belt)) continue;
    next = std::min(next, t_ + (*spec.every - f.clock));
  }
  for (const Device& b : cell_.devices) {
    if (b.kind() != DeviceKind::Conveyor || !running(b.index)) continue;
    const auto& c = std::get<Conveyor>(b.spec);
    for (const DevicePart& p : parts_) {
      if (p.state != DevicePart::State::Riding || p.belt != b.index) continue;
      const double s = p.travel.back().second;
      const Eigen::AlignedBox3d e = extentOn(p, b.index, s);
      // The end of the belt, unless a stop or another part stands in the way first.
      double gap = c.length / 2 - e.center().x();
      for (const Device& st : cell_.devices) {
        if (st.kind() != DeviceKind::Stop) continue;
        const Eigen::AlignedBox3d se =
            placed(bottomCentredBox(std::get<EndStop>(st.spec).size), b.X_SD.inverse() * st.X_SD);
        if (se.min().x() >= e.max().x() - kEps &&
            overlaps(e.min().y(), e.max().y(), se.min().y(), se.max().y()) &&
            overlaps(e.min().z(), e.max().z(), se.min().z(), se.max().z()))
          gap = std::min(gap, se.min().x() - e.max().x());
      }
      for (const DevicePart& q : parts_) {
        if (&q == &p || q.state != DevicePart::State::Riding || q.belt != b.index) continue;
        const Eigen::AlignedBox3d qe = extentOn(q, b.index, q.travel.back().second);
        if (qe.min().x() >= e.max().x() - kEps &&
            overlaps(e.min().y(), e.max().y(), qe.min().y(), qe.max().y()) &&
            overlaps(e.min().z(), e.max().z(), qe.min().z(), qe.max().z()))
          gap = std::min(gap, qe.min().x() - e.max().x());
      }
      if (gap > kGap) next = std::min(next, t_ + gap / c.speed);
    }
  }
  return next;
}

void DeviceClock::step(double t) {
  const double dt = t - t_;
  for (const Device& b : cell_.devices) {
    if (b.kind() != DeviceKind::Conveyor || !running(b.index) || dt <= 0) continue;
    const auto& c = std::get<Conveyor>(b.spec);
    std::vector<DevicePart*> on;
    for (DevicePart& p : parts_)
      if (p.state == DevicePart::State::Riding && p.belt == b.index) on.push_back(&p);
    // Front to back: each part moves as far as the belt takes it, held by what is ahead.
    std::sort(on.begin(), on.end(), [&](const DevicePart* x, const DevicePart* y) {
      const double fx = extentOn(*x, b.index, x->travel.back().second).max().x();
      const double fy = extentOn(*y, b.index, y->travel.back().second).max().x();
      return fx != fy ? fx > fy : x->name < y->name;
    });
    std::vector<Eigen::AlignedBox3d> moved;
    for (DevicePart* p : on) {
      const double s = p->travel.back().second;
      const Eigen::AlignedBox3d e = extentOn(*p, b.index, s);
      double to = s + c.speed * dt;
      for (const Device& st : cell_.devices) {
        if (st.kind() != DeviceKind::Stop) continue;
        const Eigen::AlignedBox3d se =
            placed(bottomCentredBox(std::get<EndStop>(st.spec).size), b.X_SD.inverse() * st.X_SD);
        if (se.min().x() >= e.max().x() - kEps &&
            overlaps(e.min().y(), e.max().y(), se.min().y(), se.max().y()) &&
            overlaps(e.min().z(), e.max().z(), se.min().z(), se.max().z()))
          to = std::min(to, s + se.min().x() - e.max().x());
      }
      for (const Eigen::AlignedBox3d& qe : moved)
        if (qe.min().x() >= e.max().x() - kEps &&
            overlaps(e.min().y(), e.max().y(), qe.min().y(), qe.max().y()) &&
            overlaps(e.min().z(), e.max().z(), qe.min().z(), qe.max().z()))
          to = std::min(to, s + qe.min().x() - e.max().x());
      to = std::max(to, s);
      if (to != s) {
        if (p->travel.back().first != t_) p->travel.push_back({t_, s});
        p->travel.push_back({t, to});
      }
      moved.push_back(extentOn(*p, b.index, to));
      // Off the end: the centre is past it.
      if (extentOn(*p, b.index, to).center().x() >= c.length / 2 - kEps) {
        p->state = DevicePart::State::Dropped;
        p->t_out = t;
      }
    }
  }
  for (FeederState& f : feeders_) {
    const auto& spec = std::get<Feeder>(device(f.device).spec);
    if (spec.every && (!f.belt || running(f.belt))) f.clock += dt;
  }
  t_ = t;
  feed(std::nullopt);
}

void DeviceClock::advanceTo(double t) {
  assert(t >= t_ - kEps);
  // Each step ends at the next event or at t, and always later than now.
  while (t_ < t) step(std::min(t, std::max(nextEvent(), std::nextafter(t_, kInf))));
}

void DeviceClock::setOutput(double t, int bit, bool on) {
  advanceTo(t);
  const bool was = output(bit);
  if (was == on) return;
  outputs_ = on ? outputs_ | (1u << bit) : outputs_ & ~(1u << bit);
  output_log_.push_back({t_, {bit, on}});
  if (!on) return;
  feed(bit);
  for (TurntableState& tt : turntables_) {
    const Device& d = device(tt.device);
    if (d.out_bit != bit) continue;
    const double seconds = std::get<Turntable>(d.spec).seconds;
    if (tt.starts.empty() || tt.starts.back() + seconds <= t_ + kEps) tt.starts.push_back(t_);
  }
}

bool DeviceClock::take(double t, const std::string& name) {
  advanceTo(t);
  for (DevicePart& p : parts_)
    if (p.name == name &&
        (p.state == DevicePart::State::Riding || p.state == DevicePart::State::Still)) {
      p.state = DevicePart::State::Taken;
      p.t_out = t_;
      return true;
    }
  return false;
}

Pose DeviceClock::poseAt(const DevicePart& p, double t) const {
  Pose X = p.X_S_in;
  if (p.belt)
    X.pretranslate(device(p.belt).X_SD.linear().col(0) * p.travelAt(std::min(t, p.t_out)));
  return X;
}

double DeviceClock::turntableAngle(int n, double t) const {
  for (const TurntableState& tt : turntables_) {
    if (tt.device != n) continue;
    const auto& spec = std::get<Turntable>(device(n).spec);
    double deg = 0;
    for (double start : tt.starts)
      deg += spec.degrees * std::clamp((t - start) / spec.seconds, 0.0, 1.0);
    return deg;
  }
  return 0;
}

std::pair<double, double> DeviceClock::seenAt(const Device& sensor, const DevicePart& p) const {
  const Eigen::AlignedBox3d& local = bounds_[static_cast<size_t>(p.object - 1)];
  const Vec3 dir_S = p.belt ? Vec3(device(p.belt).X_SD.linear().col(0)) : Vec3::UnitX();
  if (const auto* eye = std::get_if<Photoeye>(&sensor.spec)) {
    // In the part's frame at s = 0 the beam moves by -s along the belt's direction.
    const Pose X_OS = p.X_S_in.inverse();
    return segmentHits(X_OS * (sensor.X_SD * eye->p1_D), X_OS * (sensor.X_SD * eye->p2_D),
                       X_OS.linear() * dir_S, local);
  }
  const auto& pr = std::get<Presence>(sensor.spec);
  const Pose X_DS = sensor.X_SD.inverse();
  return pointHits(X_DS * (p.X_S_in * local.center()), X_DS.linear() * dir_S,
                   bottomCentredBox(pr.size));
}

std::vector<BitSpan> DeviceClock::inputSpans(int bit) const {
  const Device* sensor = nullptr;
  for (const Device& d : cell_.devices)
    if (d.in_bit == bit) sensor = &d;
  std::vector<BitSpan> spans;
  if (!sensor) return spans;
  for (const DevicePart& p : parts_) {
    // The travel at which the sensor sees the part, then the times the part is there.
    const std::pair<double, double> hit = seenAt(*sensor, p);
    if (!(hit.first <= hit.second)) continue;
    if (!p.belt) {
      if (hit.first <= 0 && 0 <= hit.second) spans.push_back({p.t_in, std::min(p.t_out, t_)});
      continue;
    }
    // Along the knots of its travel (linear between them, and s never decreases).
    const double end = std::min(p.t_out, t_);
    std::vector<std::pair<double, double>> knots = p.travel;
    if (knots.back().first < end) knots.push_back({end, knots.back().second});
    double on = kInf;  // when the sensor began to see it; kInf: it does not now
    auto at = [&](double t, bool in) {
      if (in && on == kInf) on = t;
      if (!in && on != kInf) {
        spans.push_back({on, t});
        on = kInf;
      }
    };
    at(knots.front().first,
       knots.front().second >= hit.first && knots.front().second <= hit.second);
    for (size_t k = 1; k < knots.size(); ++k) {
      const auto [t0, s0] = knots[k - 1];
      const auto [t1, s1] = knots[k];
      if (t1 > end) break;
      if (s1 == s0 || t1 == t0) continue;
      auto time = [&](double s) { return t0 + (t1 - t0) * (s - s0) / (s1 - s0); };
      if (s0 < hit.first && s1 >= hit.first) at(time(hit.first), true);
      if (s0 <= hit.second && s1 > hit.second) at(time(hit.second), false);
    }
    if (on != kInf) spans.push_back({on, end < t_ ? end : kInf});
  }
  // Merged, in time order.
  std::sort(spans.begin(), spans.end(),
            [](const BitSpan& a, const BitSpan& b) { return a.on < b.on; });
  std::vector<BitSpan> merged;
  for (const BitSpan& s : spans) {
    if (!merged.empty() && s.on <= merged.back().off)
      merged.back().off = std::max(merged.back().off, s.off);
    else
      merged.push_back(s);
  }
  return merged;
}

bool DeviceClock::input(double t, int bit) {
  advanceTo(t);
  const Device* sensor = nullptr;
  for (const Device& d : cell_.devices)
    if (d.in_bit == bit) sensor = &d;
  if (!sensor) return false;
  // The parts in the cell now, each where its travel has taken it.
  return std::any_of(parts_.begin(), parts_.end(), [&](const DevicePart& p) {
    if (p.state != DevicePart::State::Riding && p.state != DevicePart::State::Still) return false;
    const auto [lo, hi] = seenAt(*sensor, p);
    const double s = p.travel.back().second;
    return lo <= s && s <= hi;
  });
}

std::vector<std::pair<double, bool>> DeviceClock::outputChanges(int bit) const {
  std::vector<std::pair<double, bool>> out;
  for (const auto& [t, change] : output_log_)
    if (change.first == bit) out.push_back({t, change.second});
  return out;
}

}  // namespace olp
