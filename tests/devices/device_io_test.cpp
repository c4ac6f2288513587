// The cell's devices as a Movemaster run's inputs and outputs: a program that starts the belt,
// waits on the photo-eye and stops the belt runs on the devices' clock.

#include "engine/devices/device_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "engine/io/olp_file.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/path.hpp"
#include "robots/robots.hpp"

// A namespace of its own: the tests are compiled in batches (a unity build).
namespace olp::device_io_test {

// The pick-place cell with the belt of docs/devices.md: block_a is the feeder's pattern, a
// 30 mm cube fed at x = -330 on a belt of 100 mm/s that output bit 1 runs; the eye at x = 130
// on input bit 1.
Cell beltCell() {
  Cell c = loadCell(std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/pick-place.olp",
                    [](const std::string& model, const std::string& d) {
                      return robots::loadModel(model, {std::filesystem::path(d)});
                    });
  Device belt{1,
              "belt",
              Conveyor{500, 120, 60, 100},
              poseFromXyzRzyx(-100, 300, 0, {0, 0, 0}),
              std::nullopt,
              1};
  Device feeder{2,
                "supply",
                Feeder{"block_a", 4.0, 0},
                poseFromXyzRzyx(-330, 300, 60, {0, 0, 0}),
                std::nullopt,
                std::nullopt};
  Device eye{3, "eye",       Photoeye{Vec3(130, 230, 80), Vec3(130, 370, 80)}, Pose::Identity(),
             1, std::nullopt};
  c.devices = {belt, feeder, eye};
  return c;
}

const char* kProgram =
    "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\n"
    "PD 2, 100.0, 300.0, 150.0, -90.0, 0.0\n"
    "10 MO 1\n"
    "20 OB +1\n"
    "30 TI 3\n"
    "40 TB -1, 30\n"
    "50 OB -1\n"
    "60 MO 2\n"
    "70 ED\n";

TEST(DeviceIo, AProgramWaitsOnTheEyeAndStopsTheBelt) {
  const Cell cell = beltCell();
  DeviceIo io(cell);
  EXPECT_EQ(io.deviceBits(), 0b10u);
  movemaster::RunSettings s;
  s.io = &io;
  const Program p = movemaster::runProgram(movemaster::parseMovemaster(kProgram, "p.mvm"), cell, s);
  EXPECT_FALSE(p.stop);
  // The cube's front (x -315) reaches the beam after 445 mm, 4.45 s after OB +1 at 0 s; the
  // loop looks every 0.3 s and sees it at 4.5 s, the 15th wait.
  EXPECT_EQ(std::count(p.commands.begin(), p.commands.end(), "TI 3"), 15);
  const auto changes = io.clock().outputChanges(1);
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_DOUBLE_EQ(changes[0].first, 0);
  EXPECT_TRUE(changes[0].second);
  EXPECT_NEAR(changes[1].first, 4.5, 1e-9);
  EXPECT_FALSE(changes[1].second);
  // The belt stopped with the cube 450 mm on, in the beam, and the second copy, fed after
  // 4 s of belt time, 50 mm on.
  ASSERT_EQ(io.clock().parts().size(), 2u);
  const DevicePart& cube = io.clock().parts()[0];
  EXPECT_EQ(cube.name, "block_a#1");
  EXPECT_NEAR(io.clock().poseAt(cube, 100).translation().x(), 120, 1e-9);
  const DevicePart& next = io.clock().parts()[1];
  EXPECT_EQ(next.name, "block_a#2");
  EXPECT_NEAR(next.t_in, 4, 1e-9);
  EXPECT_NEAR(io.clock().poseAt(next, 100).translation().x(), -280, 1e-9);
  // A second run starts the devices afresh.
  const Program again =
      movemaster::runProgram(movemaster::parseMovemaster(kProgram, "p.mvm"), cell, s);
  EXPECT_EQ(again.commands, p.commands);
  EXPECT_EQ(io.clock().outputChanges(1).size(), 2u);
}

// Waits for a cube, stops the belt, takes the cube off it where the belt stopped it (x 120,
// its centre 75 mm up), runs the belt again and waits for the next.
const char* kPickProgram =
    "PD 1, 0.0, 300.0, 150.0, -90.0, 0.0\n"
    "PD 3, 120.0, 300.0, 75.0, -90.0, 0.0\n"
    "10 MO 1, O\n"
    "20 OB +1\n"
    "30 TI 3\n"
    "40 TB -1, 30\n"
    "50 OB -1\n"
    "60 MO 3, O\n"
    "70 GC\n"
    "80 MO 1, C\n"
    "90 OB +1\n"
    "100 TI 3\n"
    "110 TB -1, 100\n"
    "120 OB -1\n"
    "130 ED\n";

TEST(DeviceIo, TheHandTakesAPartOffTheBeltAndTheEyeSeesTheNext) {
  const Cell cell = beltCell();
  DeviceIo io(cell);
  movemaster::RunSettings s;
  s.io = &io;
  const Program p =
      movemaster::runProgram(movemaster::parseMovemaster(kPickProgram, "p.mvm"), cell, s);
  ASSERT_FALSE(p.stop);
  // The first copy is the run's object 4 (after the cell's four): the hand holds it from GC.
  const auto gc = std::find(p.commands.begin(), p.commands.end(), "GC") - p.commands.begin();
  ASSERT_LT(gc, static_cast<long>(p.commands.size()));
  for (const std::vector<bool>& row : p.held) EXPECT_EQ(row.size(), 6u);
  EXPECT_FALSE(p.held[static_cast<size_t>(gc - 1)][4]);
  EXPECT_TRUE(p.held[static_cast<size_t>(gc)][4]);
  EXPECT_TRUE(p.held.back()[4]);
  // The devices know it taken as the hand began to close, after the move to position 3.
  const Path path = Path::build(cell.robots.front(), p);
  const DevicePart& cube = io.clock().parts()[0];
  EXPECT_EQ(cube.state, DevicePart::State::Taken);
  EXPECT_NEAR(cube.t_out, path.arrivalTime(static_cast<int>(gc - 1)), 1e-9);
  // The belt ran 4.5 s, stopped, and runs again at the second OB +1: the second copy, fed at
  // 4 s and 50 mm on, reaches the beam (its front from x -265 to 115) 3.95 s later; the loop
  // sees it at its first look after that.
  const auto changes = io.clock().outputChanges(1);
  ASSERT_EQ(changes.size(), 4u);
  const double restart = changes[2].first;
  const double seen = changes[3].first;
  EXPECT_GE(seen, restart + 3.95 - 1e-9);
  EXPECT_LT(seen, restart + 3.95 + 0.3);
  ASSERT_GE(io.clock().parts().size(), 2u);
  const DevicePart& second = io.clock().parts()[1];
  EXPECT_EQ(second.state, DevicePart::State::Riding);
  EXPECT_NEAR(io.clock().poseAt(second, seen).translation().x(), -280 + (seen - restart) * 100,
              1e-6);
  // The run's second copy is object 5: the hand never met it, so no point holds it.
  for (const std::vector<bool>& row : p.held) EXPECT_FALSE(row[5]);
}

TEST(DeviceIo, TheDevicesBitsBeforeAnInputsFiles) {
  const Cell cell = beltCell();
  // The file says bit 1 is on and bit 2 on from 1 s: bit 1 is the eye's, bit 2 the file's.
  movemaster::InputSchedule file = movemaster::parseInputs("0 1=1\n1 2=1\n", "in.txt");
  DeviceIo io(cell, &file);
  io.start();
  const Program none;
  const movemaster::InputPort at0 = io.inputs(0, none);
  EXPECT_EQ(at0.known, 0b110u);
  EXPECT_EQ(at0.value, 0u);
  const movemaster::InputPort at1 = io.inputs(1, none);
  EXPECT_EQ(at1.value, 0b100u);
}

}  // namespace olp::device_io_test
