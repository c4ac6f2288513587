#pragma once
// The devices of a cell (docs/devices.md): conveyors, feeders, photo-eyes, presence sensors,
// turntables and end stops, each with its pose in {S} and its wiring to the robot's I/O bits.
// The model only: what a device does on the program's clock is not here.

#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "engine/core/names.hpp"
#include "engine/core/pose.hpp"
#include "engine/core/text.hpp"

namespace olp {

/// The robot's input and output bits a device can be wired to: 0 .. kDeviceBits - 1, the
/// RV-M1's eight of each (the Movemaster reader's `kPortBits`; a test holds them equal).
inline constexpr int kDeviceBits = 8;

namespace ranges {
inline constexpr Range kBeltSpeed{1e-3, 2000, "mm/s"};  ///< conveyor speed
inline constexpr Range kFeedPeriod{0.1, 3600, "s"};     ///< feeder `every`
inline constexpr Range kTurnTime{1e-3, 600, "s"};       ///< turntable seconds
inline constexpr Range kTurnAngle{-360, 360, "deg"};    ///< turntable degrees (not 0)
inline constexpr long kMaxFeedCount = 10000;            ///< feeder `count`
}  // namespace ranges

/// A belt: a fixed box (length along its x, width along y, height along z, its frame at the
/// centre of its bottom face) whose top carries what rests on it at `speed` mm/s along +x.
struct Conveyor {
  double length = 0, width = 0, height = 0;
  double speed = 0;  ///< mm/s
};

/// Puts a copy of a free object at the feeder's pose, every `every` seconds or (without it) at
/// each rising edge of the device's output bit; at most `count` copies (0: no limit).
struct Feeder {
  std::string object;           ///< the name of the object copied
  std::optional<double> every;  ///< s; empty: on the output bit's rising edge
  long count = 0;
};

/// A beam between two points in the device's frame; on while a body crosses it.
struct Photoeye {
  Vec3 p1_D = Vec3::Zero(), p2_D = Vec3::Zero();
};

/// On while a part's centre lies in a box (LX LY LZ, frame at the centre of its bottom face).
struct Presence {
  Vec3 size = Vec3::Zero();
};

/// A round table (radius, height; frame at the centre of its bottom face) that turns its top
/// by `degrees` (about its z, counter-clockwise for positive) in `seconds` at each rising edge.
struct Turntable {
  double radius = 0, height = 0;
  double degrees = 0, seconds = 0;
};

/// A fixed end stop, a box LX LY LZ: a fixture named as a device for reports.
struct EndStop {
  Vec3 size = Vec3::Zero();
};

enum class DeviceKind { Conveyor, Feeder, Photoeye, Presence, Turntable, Stop };
inline constexpr NameTable<DeviceKind, 6> kDeviceKindNames = {{
    {DeviceKind::Conveyor, "conveyor"},
    {DeviceKind::Feeder, "feeder"},
    {DeviceKind::Photoeye, "photoeye"},
    {DeviceKind::Presence, "presence"},
    {DeviceKind::Turntable, "turntable"},
    {DeviceKind::Stop, "stop"},
}};
static_assert(distinctNames(kDeviceKindNames));

/// A `DEVICES` record with its `DEVICE POSITIONS` pose. The variant's alternatives are in
/// DeviceKind's order.
struct Device {
  int index = 0;  ///< 1..n, as the file numbers it
  std::string name;
  std::variant<Conveyor, Feeder, Photoeye, Presence, Turntable, EndStop> spec;
  Pose X_SD = Pose::Identity();  ///< the device's frame in {S}
  std::optional<int> in_bit;     ///< the robot reads the device on this input bit
  std::optional<int> out_bit;    ///< the robot's output bit that drives the device

  DeviceKind kind() const { return static_cast<DeviceKind>(spec.index()); }
  std::string_view kindName() const { return nameIn(kDeviceKindNames, kind()); }
};

/// The record's fields after `n TYPE NAME` as the `.olp` writes them, wiring included:
/// "500 120 60 100 run out 1". The reader reads them back to the same device.
std::string deviceFieldsText(const Device& d);

/// What a device does, in words for `olp info`: "belt 500 x 120 x 60 mm at 100 mm/s, runs
/// while output bit 1 is on".
std::string describeDevice(const Device& d);

}  // namespace olp
