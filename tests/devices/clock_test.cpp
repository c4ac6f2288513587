// The devices on the program's clock, against times and places worked out by hand from the
// belt's speed and the parts' sizes (docs/devices.md).

#include "engine/devices/clock.hpp"

#include <gtest/gtest.h>

#include <string>

#include "engine/io/olp_file.hpp"
#include "robots/robots.hpp"

// A namespace of its own: the tests are compiled in batches (a unity build).
namespace olp::clock_test {

// The belt of docs/devices.md: x from -350 to 150 at y = 300, its top at 60 mm, 100 mm/s
// while output bit 1 is on. Boxes 40 x 40 x 30 fed at x = -330 every 4 s of belt time.
constexpr const char* kHead = R"(ROBOT MODELS
1 RVM1
OBJECT GEOMETRY
1 box 40 40 30
2 box 40 40 30
OBJECT NAMES
1 box_1
2 loose
OBJECT POSITIONS
2 0 300 60 0 0 0
DEVICES
1 conveyor belt 500 120 60 100 run out 1
2 feeder supply box_1 every 4 count 18
3 photoeye eye 130 230 80 130 370 80 in 1
4 presence start box 40 40 30 in 2
5 turntable table2 150 40 90 2 out 3
)";
constexpr const char* kPositions = R"(DEVICE POSITIONS
1 -100 300 0 0 0 0
2 -330 300 60 0 0 0
4 -330 300 60 0 0 0
5 300 -300 0 0 0 0
)";

Cell parse(const std::string& text) {
  return parseCell(text, "cell.olp", "", [](const std::string& name, const std::string&) {
    return robots::loadModel(name);
  });
}

const DevicePart& part(const DeviceClock& clock, const std::string& name) {
  for (const DevicePart& p : clock.parts())
    if (p.name == name) return p;
  throw std::runtime_error("no part " + name);
}

double xAt(const DeviceClock& clock, const std::string& name, double t) {
  return clock.poseAt(part(clock, name), t).translation().x();
}

TEST(DeviceClock, TheBeltCarriesWhileItsBitIsOn) {
  const Cell cell = parse(std::string(kHead) + kPositions);
  DeviceClock clock(cell);
  // At the start: the feeder's first copy, and the loose box at rest on the belt.
  ASSERT_EQ(clock.parts().size(), 2u);
  EXPECT_EQ(part(clock, "box_1#1").state, DevicePart::State::Riding);
  EXPECT_EQ(part(clock, "loose").state, DevicePart::State::Riding);
  EXPECT_EQ(part(clock, "box_1#1").belt, 1);
  // The belt is off: nothing moves, and the feeder's clock waits with it.
  clock.advanceTo(10);
  EXPECT_EQ(clock.parts().size(), 2u);
  EXPECT_DOUBLE_EQ(xAt(clock, "box_1#1", 10), -330);
  clock.setOutput(10, 1, true);
  clock.advanceTo(11);
  EXPECT_NEAR(xAt(clock, "box_1#1", 11), -230, 1e-9);
  EXPECT_NEAR(xAt(clock, "box_1#1", 10.5), -280, 1e-9);
  EXPECT_NEAR(xAt(clock, "loose", 11), 100, 1e-9);
  clock.setOutput(11, 1, false);
  clock.advanceTo(20);
  EXPECT_NEAR(xAt(clock, "box_1#1", 20), -230, 1e-9);
  // The loose box rode 100 mm; its centre reaches the end (150) after 50 mm more: dropped
  // there, 0.5 s after the belt starts again.
  clock.setOutput(20, 1, true);
  clock.advanceTo(21);
  const DevicePart& loose = part(clock, "loose");
  EXPECT_EQ(loose.state, DevicePart::State::Dropped);
  EXPECT_NEAR(loose.t_out, 20.5, 1e-9);
  EXPECT_NEAR(xAt(clock, "loose", 21), 150, 1e-9);
  // The second copy: 4 s of belt time after the first (1 s before 11, 3 s after 20).
  EXPECT_EQ(clock.parts().size(), 2u);
  clock.advanceTo(23.5);
  ASSERT_EQ(clock.parts().size(), 3u);
  EXPECT_NEAR(part(clock, "box_1#2").t_in, 23, 1e-9);
  EXPECT_NEAR(xAt(clock, "box_1#2", 23.5), -280, 1e-9);
  EXPECT_EQ(clock.outputChanges(1),
            (std::vector<std::pair<double, bool>>{{10, true}, {11, false}, {20, true}}));
}

TEST(DeviceClock, TheEyeSeesABoxPassAndTheBeltDropsIt) {
  const Cell cell = parse(std::string(kHead) + kPositions);
  DeviceClock clock(cell);
  clock.setOutput(0, 1, true);
  // The loose box (x 0) reaches the beam at x 130 with its front (x 20) after 110 mm, 1.1 s;
  // it is dropped when its centre passes 150, at 1.5 s, still in the beam.
  EXPECT_FALSE(clock.input(1.0, 1));
  EXPECT_TRUE(clock.input(1.2, 1));
  EXPECT_FALSE(clock.input(1.6, 1));
  // box_1#1 from -330: front at 130 after 440 mm (4.4 s), dropped at 4.8 s.
  EXPECT_FALSE(clock.input(4.3, 1));
  EXPECT_TRUE(clock.input(4.5, 1));
  clock.advanceTo(5);
  const std::vector<BitSpan> spans = clock.inputSpans(1);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_NEAR(spans[0].on, 1.1, 1e-9);
  EXPECT_NEAR(spans[0].off, 1.5, 1e-9);
  EXPECT_NEAR(spans[1].on, 4.4, 1e-9);
  EXPECT_NEAR(spans[1].off, 4.8, 1e-9);
  // The presence box at the feeder sees box_1#1 until its centre leaves it (20 mm: 0.2 s),
  // and box_1#2 from its feeding at 4 s.
  const std::vector<BitSpan> here = clock.inputSpans(2);
  ASSERT_EQ(here.size(), 2u);
  EXPECT_NEAR(here[0].on, 0, 1e-9);
  EXPECT_NEAR(here[0].off, 0.2, 1e-9);
  EXPECT_NEAR(here[1].on, 4, 1e-9);
  EXPECT_NEAR(here[1].off, 4.2, 1e-9);
  // A bit no device sets is off.
  EXPECT_FALSE(clock.input(5, 6));
}

TEST(DeviceClock, AStopHoldsTheBoxesAndTheyQueue) {
  // An end stop 10 mm thick across the belt at x 150..160; no loose box.
  std::string head = kHead;
  head.replace(head.find("OBJECT POSITIONS\n2 0 300 60"), 27, "OBJECT POSITIONS\n2 0 0 0");
  const Cell cell =
      parse(head + "6 stop end box 10 200 100\n" + kPositions + "6 155 300 0 0 0 0\n");
  DeviceClock clock(cell);
  clock.setOutput(0, 1, true);
  // box_1#1's front (x -310) meets the stop (x 150) after 460 mm: held from 4.6 s on, in the
  // beam, never dropped.
  clock.advanceTo(8);
  EXPECT_NEAR(xAt(clock, "box_1#1", 4.6), 130, 1e-9);
  EXPECT_NEAR(xAt(clock, "box_1#1", 8), 130, 1e-9);
  EXPECT_EQ(part(clock, "box_1#1").state, DevicePart::State::Riding);
  EXPECT_TRUE(clock.input(8, 1));
  // box_1#2, fed at 4 s, queues behind it: its front meets #1's back (110) after 420 mm.
  clock.advanceTo(9);
  EXPECT_NEAR(xAt(clock, "box_1#2", 8.2), 90, 1e-9);
  EXPECT_NEAR(xAt(clock, "box_1#2", 9), 90, 1e-9);
  // The robot takes #1 at 9 s: #2 moves up to the stop, 40 mm, by 9.4 s.
  EXPECT_TRUE(clock.take(9, "box_1#1"));
  EXPECT_FALSE(clock.take(9, "box_1#1"));
  EXPECT_FALSE(clock.take(9, "nothing"));
  clock.advanceTo(10);
  EXPECT_NEAR(xAt(clock, "box_1#2", 9.2), 110, 1e-9);
  EXPECT_NEAR(xAt(clock, "box_1#2", 10), 130, 1e-9);
  // A taken part stays where it was taken, as far as the devices know.
  EXPECT_NEAR(xAt(clock, "box_1#1", 10), 130, 1e-9);
  EXPECT_EQ(part(clock, "box_1#1").state, DevicePart::State::Taken);
}

TEST(DeviceClock, TheTurntableTurnsOnEachRisingEdge) {
  const Cell cell = parse(std::string(kHead) + kPositions);
  DeviceClock clock(cell);
  clock.setOutput(1, 3, true);
  clock.setOutput(1.5, 3, false);
  clock.setOutput(2, 3, true);  // while it turns: no second turn
  clock.setOutput(4, 3, false);
  clock.setOutput(5, 3, true);
  clock.advanceTo(8);
  EXPECT_DOUBLE_EQ(clock.turntableAngle(5, 0.5), 0);
  EXPECT_DOUBLE_EQ(clock.turntableAngle(5, 2), 45);
  EXPECT_DOUBLE_EQ(clock.turntableAngle(5, 4), 90);
  EXPECT_DOUBLE_EQ(clock.turntableAngle(5, 6), 135);
  EXPECT_DOUBLE_EQ(clock.turntableAngle(5, 8), 180);
}

TEST(DeviceClock, AFeederOnItsBitAndItsCount) {
  std::string head = kHead;
  head.replace(head.find("every 4 count 18"), 16, "on out 2 count 2");
  const Cell cell = parse(head + kPositions);
  DeviceClock clock(cell);
  EXPECT_EQ(clock.parts().size(), 1u);  // only the loose box
  for (double t : {1.0, 2.0, 3.0}) {
    clock.setOutput(t, 2, true);
    clock.setOutput(t + 0.5, 2, false);
  }
  ASSERT_EQ(clock.parts().size(), 3u);
  EXPECT_EQ(clock.parts()[1].name, "box_1#1");
  EXPECT_DOUBLE_EQ(clock.parts()[1].t_in, 1);
  EXPECT_EQ(clock.parts()[2].name, "box_1#2");
  EXPECT_DOUBLE_EQ(clock.parts()[2].t_in, 2);
  // The belt never ran: both copies stand where the feeder put them.
  EXPECT_DOUBLE_EQ(xAt(clock, "box_1#2", 4), -330);
}

TEST(DeviceClock, TwoFeedersOfOnePartNumberTheirCopiesOn) {
  // A second feeder of box_1 on bit 4, off the belt: its copy is box_1#2, not a second #1.
  const Cell cell = parse(std::string(kHead) + "6 feeder other box_1 on out 4\n" + kPositions +
                          "6 0 0 0 0 0 0\n");
  DeviceClock clock(cell);
  clock.setOutput(1, 4, true);
  ASSERT_EQ(clock.parts().size(), 3u);
  EXPECT_EQ(clock.parts()[1].name, "box_1#1");
  EXPECT_EQ(clock.parts()[2].name, "box_1#2");
  EXPECT_EQ(clock.parts()[2].state, DevicePart::State::Still);
}

}  // namespace olp::clock_test
