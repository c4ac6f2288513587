#include "engine/devices/vetted_world.hpp"

#include <algorithm>
#include <set>

namespace olp {

namespace {

// The object standing for a device that is a body: a belt's box, a stop's, a turntable's
// cylinder, fixed, its frame the device's (both at the centre of the bottom face).
std::optional<Shape> deviceShape(const Device& d) {
  if (const auto* c = std::get_if<Conveyor>(&d.spec)) return Shape::makeBox(c->length, c->width, c->height);
  if (const auto* s = std::get_if<EndStop>(&d.spec)) return Shape::makeBox(s->size.x(), s->size.y(), s->size.z());
  if (const auto* t = std::get_if<Turntable>(&d.spec)) return Shape::makeCylinder(t->radius, t->height);
  return std::nullopt;
}

// Where part slot `slot` stands while it is not in the cell: on the floor, upright, far out.
Pose parkingPose(const Cell& cell, const Eigen::AlignedBox3d& local, int slot) {
  Pose X = Pose::Identity();
  const double floor = cell.floor_z.value_or(0.0);
  X.translation() = Vec3(kParkingDistance + kParkingSpacing * (slot % kParkingRow),
                         kParkingDistance + kParkingSpacing * (slot / kParkingRow),
                         floor - (local.isEmpty() ? 0.0 : local.min().z()));
  return X;
}

}  // namespace

VettedWorld vettedWorld(const Cell& cell, const DeviceClock& clock) {
  VettedWorld w;
  w.cell = cell;
  std::vector<Object>& objects = w.cell.objects;
  const int n = static_cast<int>(cell.objects.size());
  int slot = 0;
  // A feeder's pattern is no body of the world: its copies are.
  std::set<int> patterns;
  for (const DevicePart& p : clock.parts())
    if (p.copy >= 0) patterns.insert(p.object);
  for (int o : patterns)
    objects[static_cast<size_t>(o - 1)].X_SO = parkingPose(cell, clock.objectBounds(o), slot++);
  // The copies in the order the feeders made them.
  std::vector<const DevicePart*> copies;
  for (const DevicePart& p : clock.parts())
    if (p.copy >= 0) copies.push_back(&p);
  std::sort(copies.begin(), copies.end(),
            [](const DevicePart* a, const DevicePart* b) { return a->copy < b->copy; });
  // Each part of the clock has a spot of its own after the patterns' (parts() order).
  const int first_part_slot = slot;
  for (const DevicePart* p : copies) {
    Object o = cell.objects[static_cast<size_t>(p->object - 1)];
    o.index = static_cast<int>(objects.size()) + 1;
    o.name = p->name;
    o.X_SO = parkingPose(cell, clock.objectBounds(p->object),
                         first_part_slot + static_cast<int>(p - clock.parts().data()));
    objects.push_back(std::move(o));
  }
  // Each part's track: where it appeared, every knot of its travel, where it left its belt
  // (taken or dropped) or, still riding, where the run ended. A dropped part leaves the world
  // there: it goes back to its spot off the cell (the dynamics do not take it; the `dropped`
  // finding says where it went off).
  for (const DevicePart& p : clock.parts()) {
    const int part_slot = slot++;
    std::vector<double> ts = {p.t_in};
    for (const auto& [t, s] : p.travel)
      if (t > p.t_in && t < p.t_out) ts.push_back(t);
    ts.push_back(std::min(p.t_out, std::max(p.t_in, clock.now())));
    vet::CarriedPart c;
    c.object = p.copy >= 0 ? n + p.copy : p.object - 1;
    for (double t : ts)
      if (c.track.empty() || t > c.track.back().t) c.track.push_back({t, clock.poseAt(p, t)});
    if (p.state == DevicePart::State::Dropped)
      c.track.push_back({c.track.back().t, parkingPose(cell, clock.objectBounds(p.object), part_slot)});
    if (c.track.size() < 2) c.track.push_back(c.track.back());  // it stands where it appeared
    w.devices.carried.push_back(std::move(c));
  }
  for (const Device& d : cell.devices) {
    const std::optional<Shape> shape = deviceShape(d);
    if (!shape) continue;
    Object o;
    o.index = static_cast<int>(objects.size()) + 1;
    o.name = d.name;
    o.shape = *shape;
    o.X_SO = d.X_SD;
    o.physics.fixed = true;
    w.devices.device_objects.push_back(static_cast<int>(objects.size()));
    objects.push_back(std::move(o));
  }
  return w;
}

}  // namespace olp
