// The devices of a cell (docs/devices.md) in the `.olp`: every record read, the round trip,
// and one broken record per error, each error by its whole message.

#include "engine/cell/device.hpp"

#include <gtest/gtest.h>

#include <string>

#include "engine/core/error.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/movemaster/commands.hpp"
#include "geometry/temp_dir.hpp"
#include "robots/robots.hpp"

// A namespace of its own: the tests are compiled in batches (a unity build).
namespace olp::device_test {

using test::inputErrorOf;

// The devices' bits are the Movemaster port's bits, which the reader checks OB and TB against.
static_assert(kDeviceBits == movemaster::kPortBits);

// The palletising cell of docs/devices.md, with one device of every other kind besides.
constexpr const char* kCell = R"(ROBOT MODELS
1 RVM1
OBJECT GEOMETRY
1 box 600 400 20
2 box 40 40 30
OBJECT NAMES
1 table
2 box_1
OBJECT PHYSICS
1 fixed
OBJECT POSITIONS
1 300 0 -20 0 0 0
2 -330 300 60 0 0 0
DEVICES
1 conveyor belt 500 120 60 100 run out 1
2 feeder supply box_1 every 4 count 18
3 photoeye eye 130 230 80 130 370 80 in 1
4 presence here box 50 60 70 in 2
5 turntable table2 150 40 90 2.5 out 3
6 stop end box 10 120 40
7 feeder press box_1 on out 2
DEVICE POSITIONS
1 -100 300 0 0 0 0
2 -330 300 60 0 0 0
3 0 0 0 0 0 0
4 10 20 30 90 0 0
5 200 -250 0 0 0 0
6 155 300 60 0 0 0
)";

Cell parse(const std::string& text) {
  return parseCell(text, "cell.olp", "", [](const std::string& name, const std::string&) {
    return robots::loadModel(name);
  });
}

// kCell with its DEVICES records replaced by `devices` (DEVICE POSITIONS dropped).
std::string withDevices(const std::string& devices) {
  const std::string cell = kCell;
  return cell.substr(0, cell.find("DEVICES\n")) + "DEVICES\n" + devices;
}

// The message of the error `devices` (records of a DEVICES section) gives.
std::string errorOf(const std::string& devices) {
  return inputErrorOf([&] { (void)parse(withDevices(devices)); });
}

void expectPose(const Pose& X, double x, double y, double z, double rz) {
  const XyzRzyx p = xyzRzyxFromPose(X);
  EXPECT_NEAR(p.x, x, 1e-9);
  EXPECT_NEAR(p.y, y, 1e-9);
  EXPECT_NEAR(p.z, z, 1e-9);
  EXPECT_NEAR(p.r.rz, rz, 1e-9);
}

TEST(Devices, EveryKindIsRead) {
  const Cell c = parse(kCell);
  ASSERT_EQ(c.devices.size(), 7u);

  const Device& belt = c.devices[0];
  EXPECT_EQ(belt.index, 1);
  EXPECT_EQ(belt.name, "belt");
  EXPECT_EQ(belt.kind(), DeviceKind::Conveyor);
  const auto& conveyor = std::get<Conveyor>(belt.spec);
  EXPECT_EQ(conveyor.length, 500);
  EXPECT_EQ(conveyor.width, 120);
  EXPECT_EQ(conveyor.height, 60);
  EXPECT_EQ(conveyor.speed, 100);
  EXPECT_EQ(belt.out_bit, 1);
  EXPECT_FALSE(belt.in_bit);
  expectPose(belt.X_SD, -100, 300, 0, 0);

  const auto& supply = std::get<Feeder>(c.devices[1].spec);
  EXPECT_EQ(supply.object, "box_1");
  EXPECT_EQ(supply.every, 4.0);
  EXPECT_EQ(supply.count, 18);
  EXPECT_FALSE(c.devices[1].out_bit);

  const auto& eye = std::get<Photoeye>(c.devices[2].spec);
  EXPECT_EQ(eye.p1_D, Vec3(130, 230, 80));
  EXPECT_EQ(eye.p2_D, Vec3(130, 370, 80));
  EXPECT_EQ(c.devices[2].in_bit, 1);

  EXPECT_EQ(std::get<Presence>(c.devices[3].spec).size, Vec3(50, 60, 70));
  EXPECT_EQ(c.devices[3].in_bit, 2);
  expectPose(c.devices[3].X_SD, 10, 20, 30, 90);

  const auto& turn = std::get<Turntable>(c.devices[4].spec);
  EXPECT_EQ(turn.radius, 150);
  EXPECT_EQ(turn.height, 40);
  EXPECT_EQ(turn.degrees, 90);
  EXPECT_EQ(turn.seconds, 2.5);
  EXPECT_EQ(c.devices[4].out_bit, 3);

  EXPECT_EQ(std::get<EndStop>(c.devices[5].spec).size, Vec3(10, 120, 40));
  EXPECT_FALSE(c.devices[5].in_bit || c.devices[5].out_bit);

  // A device without a DEVICE POSITIONS record stands at the identity; a feeder on its bit.
  const Device& press = c.devices[6];
  EXPECT_FALSE(std::get<Feeder>(press.spec).every);
  EXPECT_EQ(std::get<Feeder>(press.spec).count, 0);
  EXPECT_EQ(press.out_bit, 2);
  EXPECT_TRUE(press.X_SD.isApprox(Pose::Identity()));

  EXPECT_EQ(c.findDevice("eye"), &c.devices[2]);
  EXPECT_EQ(c.findDevice("box_1"), nullptr);
}

TEST(Devices, WordsOfTheWiring) {
  // `out N`, `run out N` and `on out N` are one wiring; keywords in any order.
  const Cell c =
      parse(withDevices("1 conveyor a 500 120 60 100 out 4\n"
                        "2 conveyor b 500 120 60 100\n"
                        "3 turntable t 100 20 -45 1 on out 5\n"
                        "4 feeder f box_1 count 3 on out 6\n"
                        "5 photoeye e 0 0 0 0 100 0\n"));
  EXPECT_EQ(c.devices[0].out_bit, 4);
  EXPECT_FALSE(c.devices[1].out_bit);
  EXPECT_EQ(c.devices[2].out_bit, 5);
  EXPECT_EQ(std::get<Turntable>(c.devices[2].spec).degrees, -45);
  EXPECT_EQ(c.devices[3].out_bit, 6);
  EXPECT_EQ(std::get<Feeder>(c.devices[3].spec).count, 3);
  EXPECT_FALSE(c.devices[4].in_bit);
}

TEST(Devices, WrittenAndReadBack) {
  const Cell a = parse(kCell);
  const std::string text = writeCell(a);
  EXPECT_NE(text.find("\nDEVICES\n"
                      "1 conveyor belt 500 120 60 100 run out 1\n"
                      "2 feeder supply box_1 every 4 count 18\n"
                      "3 photoeye eye 130 230 80 130 370 80 in 1\n"
                      "4 presence here box 50 60 70 in 2\n"
                      "5 turntable table2 150 40 90 2.5 out 3\n"
                      "6 stop end box 10 120 40\n"
                      "7 feeder press box_1 on out 2\n"
                      "\nDEVICE POSITIONS\n"
                      "1 -100 300 0 0 0 0\n"),
            std::string::npos)
      << text;
  const Cell b = parse(text);
  ASSERT_EQ(b.devices.size(), a.devices.size());
  for (size_t i = 0; i < a.devices.size(); ++i) {
    const Device &x = a.devices[i], &y = b.devices[i];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.index, y.index);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.kind(), y.kind());
    EXPECT_EQ(deviceFieldsText(x), deviceFieldsText(y));
    EXPECT_EQ(x.in_bit, y.in_bit);
    EXPECT_EQ(x.out_bit, y.out_bit);
    EXPECT_TRUE(x.X_SD.isApprox(y.X_SD, 1e-12));
  }
  EXPECT_EQ(writeCell(b), text);
  // A cell without devices writes neither section.
  const Cell none = parse(std::string(kCell).substr(0, std::string(kCell).find("DEVICES\n")));
  EXPECT_EQ(writeCell(none).find("DEVICE"), std::string::npos);
}

TEST(Devices, Described) {
  const Cell c = parse(kCell);
  EXPECT_EQ(describeDevice(c.devices[0]),
            "belt 500 x 120 x 60 mm at 100 mm/s along x, runs while output bit 1 is on");
  EXPECT_EQ(describeDevice(c.devices[1]),
            "copies box_1 (named box_1#1, box_1#2, ...) every 4 s, at most 18");
  EXPECT_EQ(describeDevice(c.devices[2]), "beam (130 230 80) to (130 370 80), sets input bit 1");
  EXPECT_EQ(describeDevice(c.devices[3]), "box 50 x 60 x 70 mm, sets input bit 2");
  EXPECT_EQ(describeDevice(c.devices[4]),
            "table r 150 h 40 mm, turns 90 deg in 2.5 s at each rising edge of output bit 3");
  EXPECT_EQ(describeDevice(c.devices[5]), "fixed end stop 10 x 120 x 40 mm");
  EXPECT_EQ(describeDevice(c.devices[6]),
            "copies box_1 (named box_1#1, box_1#2, ...) at each rising edge of output bit 2, no "
            "limit");
}

TEST(Devices, RecordErrors) {
  // The kCell's DEVICES header is on line 14, so its first record is on line 15.
  EXPECT_EQ(errorOf("1 conveyor\n"),
            "cell.olp:15: DEVICES: expected a device, n TYPE NAME fields... (TYPE conveyor, "
            "feeder, photoeye, presence, turntable or stop), got 2 fields");
  EXPECT_EQ(errorOf("0 stop s box 1 1 1\n"),
            "cell.olp:15: DEVICES: device number must be at least 1, got 0");
  EXPECT_EQ(errorOf("1 belt b 500 120 60 100\n"),
            "cell.olp:15: DEVICES: expected conveyor, feeder, photoeye, presence, turntable or "
            "stop, got 'belt'");
  EXPECT_EQ(errorOf("1 conveyor b 500 120 60\n"),
            "cell.olp:15: DEVICES: expected at least 7 fields (n conveyor NAME LENGTH WIDTH "
            "HEIGHT SPEED [run out N]), got 6");
  EXPECT_EQ(errorOf("1 stop s box 1 1 1\n1 stop t box 1 1 1\n"),
            "cell.olp:16: DEVICES: duplicate device 1 (first on line 15)");
  EXPECT_EQ(errorOf("1 stop s box 1 1 1\n3 stop t box 1 1 1\n"),
            "cell.olp:14: DEVICES: device 2 is missing (devices are numbered 1..3 without gaps)");
}

TEST(Devices, NameErrors) {
  EXPECT_EQ(errorOf("1 stop s.1 box 1 1 1\n"),
            "cell.olp:15: DEVICES: name 's.1' may hold only letters, digits, '_' and '-'");
  EXPECT_EQ(errorOf("1 stop floor box 1 1 1\n"),
            "cell.olp:15: DEVICES: the name 'floor' is the floor plane's");
  EXPECT_EQ(errorOf("1 stop s box 1 1 1\n2 stop s box 1 1 1\n"),
            "cell.olp:16: DEVICES: duplicate device name 's' (first on line 15)");
  EXPECT_EQ(errorOf("1 stop table box 1 1 1\n"),
            "cell.olp:15: DEVICES: name 'table' is object 1's; a device needs a name of its own");
}

TEST(Devices, FieldErrors) {
  EXPECT_EQ(errorOf("1 conveyor b 0 120 60 100\n"),
            "cell.olp:15: DEVICES: LENGTH must be positive, got 0");
  EXPECT_EQ(errorOf("1 conveyor b 500 120 3000 100\n"),
            "cell.olp:15: DEVICES: HEIGHT: expected a value in 0..2000 mm, got 3000");
  EXPECT_EQ(errorOf("1 conveyor b 500 120 60 fast\n"),
            "cell.olp:15: DEVICES: SPEED: expected a number, got 'fast'");
  EXPECT_EQ(errorOf("1 conveyor b 500 120 60 -100\n"),
            "cell.olp:15: DEVICES: SPEED: expected a value in 0.001..2000 mm/s, got -100");
  EXPECT_EQ(errorOf("1 photoeye e 0 0 0 0 0 nan\n"),
            "cell.olp:15: DEVICES: Z2: expected a number, got 'nan'");
  EXPECT_EQ(errorOf("1 photoeye e 1 2 3 1 2 3\n"),
            "cell.olp:15: DEVICES: photoeye: the beam's two points are one point");
  EXPECT_EQ(errorOf("1 photoeye e 0 0 0 2e6 0 0\n"),
            "cell.olp:15: DEVICES: X2: expected a value within -1e6..1e6, got 2e6");
  EXPECT_EQ(errorOf("1 presence p cube 1 1 1\n"),
            "cell.olp:15: DEVICES: presence: expected 'box', got 'cube'");
  EXPECT_EQ(errorOf("1 stop s box 1 -1 1\n"), "cell.olp:15: DEVICES: LY must be positive, got -1");
  EXPECT_EQ(errorOf("1 turntable t 100 20 0 1\n"),
            "cell.olp:15: DEVICES: DEGREES: a turntable must turn; got 0");
  EXPECT_EQ(errorOf("1 turntable t 100 20 720 1\n"),
            "cell.olp:15: DEVICES: DEGREES: expected a value in -360..360 deg, got 720");
  EXPECT_EQ(errorOf("1 turntable t 100 20 90 0\n"),
            "cell.olp:15: DEVICES: SECONDS: expected a value in 0.001..600 s, got 0");
}

TEST(Devices, FeederErrors) {
  EXPECT_EQ(errorOf("1 feeder f box_2 every 4\n"),
            "cell.olp:15: DEVICES: feeder: no object is named 'box_2'");
  EXPECT_EQ(errorOf("1 feeder f table every 4\n"),
            "cell.olp:15: DEVICES: feeder: object 'table' is fixed; a feeder copies a free part");
  EXPECT_EQ(errorOf("1 feeder f box_1\n"),
            "cell.olp:15: DEVICES: feeder: expected every SECONDS or on out N");
  EXPECT_EQ(errorOf("1 feeder f box_1 every 4 on out 1\n"),
            "cell.olp:15: DEVICES: feeder: every SECONDS and on out N are two triggers; give one");
  EXPECT_EQ(errorOf("1 feeder f box_1 every 0.01\n"),
            "cell.olp:15: DEVICES: every: expected a value in 0.1..3600 s, got 0.01");
  EXPECT_EQ(errorOf("1 feeder f box_1 every 4 count 0\n"),
            "cell.olp:15: DEVICES: count 0 out of range 1..10000");
  EXPECT_EQ(errorOf("1 feeder f box_1 every 4 count 2.5\n"),
            "cell.olp:15: DEVICES: count: expected an integer, got '2.5'");
  EXPECT_EQ(errorOf("1 feeder f box_1 every 4 every 5\n"),
            "cell.olp:15: DEVICES: feeder: duplicate 'every'");
  EXPECT_EQ(errorOf("1 feeder f box_1 every\n"),
            "cell.olp:15: DEVICES: every: expected a value after it");
}

TEST(Devices, WiringErrors) {
  EXPECT_EQ(errorOf("1 photoeye e 0 0 0 0 100 0 in 8\n"),
            "cell.olp:15: DEVICES: input bit 8 out of range 0..7");
  EXPECT_EQ(errorOf("1 conveyor b 500 120 60 100 run out -1\n"),
            "cell.olp:15: DEVICES: output bit -1 out of range 0..7");
  EXPECT_EQ(errorOf("1 conveyor b 500 120 60 100 in 1\n"),
            "cell.olp:15: DEVICES: conveyor: expected run out N after its 7 fields, got 'in'");
  EXPECT_EQ(errorOf("1 conveyor b 500 120 60 100 run 1\n"),
            "cell.olp:15: DEVICES: conveyor: expected run out N after its 7 fields, got 'run'");
  EXPECT_EQ(errorOf("1 photoeye e 0 0 0 0 100 0 out 1\n"),
            "cell.olp:15: DEVICES: photoeye: expected in N after its 9 fields, got 'out'");
  EXPECT_EQ(errorOf("1 stop s box 1 1 1 in 1\n"),
            "cell.olp:15: DEVICES: stop: expected nothing after its 7 fields, got 'in'");
  EXPECT_EQ(errorOf("1 turntable t 100 20 90 1 out 1 out 2\n"),
            "cell.olp:15: DEVICES: turntable: duplicate 'out'");
  EXPECT_EQ(errorOf("1 photoeye e 0 0 0 0 100 0 in\n"),
            "cell.olp:15: DEVICES: in: expected a value after it");
  // One device sets an input bit; many may follow one output bit.
  EXPECT_EQ(errorOf("1 photoeye e 0 0 0 0 100 0 in 1\n2 presence p box 1 1 1 in 1\n"),
            "cell.olp:16: DEVICES: input bit 1 is already device 1's (line 15); one device sets a "
            "bit");
  EXPECT_NO_THROW(
      parse(withDevices("1 conveyor b 500 120 60 100 run out 1\n"
                        "2 feeder f box_1 on out 1\n")));
}

TEST(Devices, PositionErrors) {
  const std::string cell = kCell;
  const std::string head = cell.substr(0, cell.find("DEVICE POSITIONS\n")) + "DEVICE POSITIONS\n";
  // DEVICE POSITIONS is on line 22 of kCell.
  auto error = [&](const std::string& records) {
    return inputErrorOf([&] { (void)parse(head + records); });
  };
  EXPECT_EQ(error("1 0 0 0 0 0\n"),
            "cell.olp:23: DEVICE POSITIONS: expected 7 fields (n x y z rz ry rx), got 6");
  EXPECT_EQ(error("8 0 0 0 0 0 0\n"),
            "cell.olp:23: DEVICE POSITIONS: device 8 is not in DEVICES (devices: 1..7)");
  EXPECT_EQ(error("1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n"),
            "cell.olp:24: DEVICE POSITIONS: duplicate device 1 (first on line 23)");
  EXPECT_EQ(error("1 0 0 0 x 0 0\n"),
            "cell.olp:23: DEVICE POSITIONS: rz: expected a number, got 'x'");
  // Without DEVICES, every record names a device that is not there.
  EXPECT_EQ(
      inputErrorOf([&] {
        (void)parse(cell.substr(0, cell.find("DEVICES\n")) + "DEVICE POSITIONS\n1 0 0 0 0 0 0\n");
      }),
      "cell.olp:15: DEVICE POSITIONS: device 1 is not in DEVICES (devices: none)");
  EXPECT_EQ(inputErrorOf([&] { (void)parse(cell + "DEVICES\n"); }),
            "cell.olp:29: duplicate section DEVICES (first on line 14)");
}

}  // namespace olp::device_test
