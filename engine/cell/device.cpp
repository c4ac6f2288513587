// The device model's words: its fields as the `.olp` writes them, and a description.

#include "engine/cell/device.hpp"

#include <fmt/format.h>

namespace olp {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string num(double v) {
  return formatNumber(v);
}
std::string vec(const Vec3& v) {
  return fmt::format("{} {} {}", num(v.x()), num(v.y()), num(v.z()));
}
std::string size(const Vec3& v) {
  return fmt::format("{} x {} x {} mm", num(v.x()), num(v.y()), num(v.z()));
}

}  // namespace

std::string deviceFieldsText(const Device& d) {
  std::string out = std::visit(
      Overloaded{
          [](const Conveyor& c) {
            return fmt::format("{} {} {} {}", num(c.length), num(c.width), num(c.height),
                               num(c.speed));
          },
          [&](const Feeder& f) {
            return f.every ? fmt::format("{} every {}", f.object, num(*f.every))
                           : fmt::format("{} on out {}", f.object, d.out_bit.value_or(0));
          },
          [](const Photoeye& p) { return fmt::format("{} {}", vec(p.p1_D), vec(p.p2_D)); },
          [](const Presence& p) { return fmt::format("box {}", vec(p.size)); },
          [](const Turntable& t) {
            return fmt::format("{} {} {} {}", num(t.radius), num(t.height), num(t.degrees),
                               num(t.seconds));
          },
          [](const EndStop& s) { return fmt::format("box {}", vec(s.size)); },
      },
      d.spec);
  if (d.kind() == DeviceKind::Conveyor && d.out_bit) out += fmt::format(" run out {}", *d.out_bit);
  if (d.kind() == DeviceKind::Turntable && d.out_bit) out += fmt::format(" out {}", *d.out_bit);
  if (const auto* f = std::get_if<Feeder>(&d.spec); f && f->count > 0)
    out += fmt::format(" count {}", f->count);
  if (d.in_bit) out += fmt::format(" in {}", *d.in_bit);
  return out;
}

std::string describeDevice(const Device& d) {
  return std::visit(
      Overloaded{
          [&](const Conveyor& c) {
            return fmt::format("belt {} at {} mm/s along x, {}",
                               size(Vec3(c.length, c.width, c.height)), num(c.speed),
                               d.out_bit ? fmt::format("runs while output bit {} is on", *d.out_bit)
                                         : std::string("always runs"));
          },
          [&](const Feeder& f) {
            const std::string when =
                f.every ? fmt::format("every {} s", num(*f.every))
                        : fmt::format("at each rising edge of output bit {}", *d.out_bit);
            const std::string limit =
                f.count > 0 ? fmt::format(", at most {}", f.count) : std::string(", no limit");
            return fmt::format("copies {} (named {}#1, {}#2, ...) {}{}", f.object, f.object,
                               f.object, when, limit);
          },
          [&](const Photoeye& p) {
            return fmt::format(
                "beam ({}) to ({}), {}", vec(p.p1_D), vec(p.p2_D),
                d.in_bit ? fmt::format("sets input bit {}", *d.in_bit) : std::string("not wired"));
          },
          [&](const Presence& p) {
            return fmt::format(
                "box {}, {}", size(p.size),
                d.in_bit ? fmt::format("sets input bit {}", *d.in_bit) : std::string("not wired"));
          },
          [&](const Turntable& t) {
            return fmt::format("table r {} h {} mm, turns {} deg in {} s {}", num(t.radius),
                               num(t.height), num(t.degrees), num(t.seconds),
                               d.out_bit
                                   ? fmt::format("at each rising edge of output bit {}", *d.out_bit)
                                   : std::string("never (not wired)"));
          },
          [&](const EndStop& s) { return fmt::format("fixed end stop {}", size(s.size)); },
      },
      d.spec);
}

}  // namespace olp
