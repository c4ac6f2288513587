// engine/studio/commands: the command window's language, parsed strictly, each line run
// through the same studio calls a button uses and logged as its line.

#include "engine/studio/commands.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/core/text.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "geometry/temp_dir.hpp"
#include "support/support.hpp"

namespace olp::studio {
namespace {

Cell pickPlaceCell() {
  return loadCell(std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/pick-place.olp",
                  [](const std::string& model, const std::string& dir) {
                    return robots::loadModel(model, {std::filesystem::path(dir)});
                  });
}

std::string errorOf(std::string_view line) {
  auto r = parseCommand(line);
  if (auto* e = std::get_if<std::string>(&r)) return *e;
  return "(parsed)";
}

TEST(Commands, BadLinesSayWhatWasExpected) {
  EXPECT_EQ(errorOf(""), "expected a command (help lists them)");
  EXPECT_EQ(errorOf("fly 3"), "unknown command 'fly' (help lists them)");
  EXPECT_EQ(errorOf("j1"), "j1: expected the value of joint 1 (deg or mm)");
  EXPECT_EQ(errorOf("j1 thirty"), "j1: expected the value of joint 1 (deg or mm), got 'thirty'");
  EXPECT_EQ(errorOf("j1 nan"), "j1: expected the value of joint 1 (deg or mm), got 'nan'");
  EXPECT_EQ(errorOf("j1 30 40"), "j1: expected nothing more, got '40'");
  EXPECT_EQ(errorOf("jog w 10"), "jog: expected an axis (x, y, z, pitch, roll) or a joint (j1 ...), got 'w'");
  EXPECT_EQ(errorOf("jog z"), "jog: expected a step (mm)");
  EXPECT_EQ(errorOf("jog pitch x"), "jog: expected a step (deg), got 'x'");
  EXPECT_EQ(errorOf("goto 1 2 3"), "goto: expected X Y Z PITCH ROLL: pitch (deg)");
  EXPECT_EQ(errorOf("wrist maybe"), "wrist: expected on or off, got 'maybe'");
  EXPECT_EQ(errorOf("speed 12"), "speed: expected a speed level 0..9, got '12'");
  EXPECT_EQ(errorOf("speed 3 0"), "speed: expected a point number (1, 2, ...), got '0'");
  EXPECT_EQ(errorOf("accel fast"), "accel: expected h (high) or l (low), got 'fast'");
  EXPECT_EQ(errorOf("insert"), "insert: expected the point number to insert before (1, 2, ...)");
  EXPECT_EQ(errorOf("object block_a spin"), "object: expected pose, fixed, free or name, got 'spin'");
  EXPECT_EQ(errorOf("export"), "export: expected a dialect (rvm1-basic, movemaster)");
  EXPECT_EQ(errorOf("add now"), "add: expected nothing more, got 'now'");
  EXPECT_EQ(errorOf("undo 3"), "undo: expected nothing more, got '3'");
  EXPECT_EQ(errorOf("move"), "move: expected J (joint interpolation) or L (a straight line)");
  EXPECT_EQ(errorOf("move L 300 2"), "move: expected k, the line's intermediate positions 0..255, got '300'");
  EXPECT_EQ(errorOf("export movemaster a.mvm b"), "export: expected nothing more, got 'b'");
  EXPECT_EQ(errorOf("pick"), "pick: expected the name of the object to pick");
  EXPECT_EQ(errorOf("place 150"), "place: expected X Y where the part goes down: y (mm)");
  EXPECT_EQ(errorOf("guard maybe"), "guard: expected on or off, got 'maybe'");
}

TEST(Commands, EveryLineReadsBackAsItself) {
  for (const char* line :
       {"j1 30", "joints 0 30 -90 50 0 grip 60", "grip 25.5", "jog j3 -2", "jog z -10",
        "jog tool wrist x 0.1", "goto 0 300 200 -90 0", "world", "tool", "wrist on",
        "hold block_a block_b", "release block_a", "add", "via", "insert 3 via", "replace",
        "delete 4", "up 2", "down", "point 7", "speed 3", "speed 7 2", "accel l 5", "holds 4 block_a",
        "compute", "vet", "vet 2.5", "export rvm1-basic force", "save", "save out.pts",
        "save cell", "save all", "save all a.pts b.olp", "object block_a pose 1 2 3 4 5 6", "object table fixed", "object b name c",
        "reset", "reset block_a", "undo", "redo", "move J", "move L 3 2", "move J 4",
        "export movemaster out.mvm", "export rvm1-basic out.bas force", "state", "help",
        "guard on", "guard off", "pick block_a", "place 150 250.5"}) {
    auto r = parseCommand(line);
    ASSERT_TRUE(std::holds_alternative<Command>(r)) << line << ": " << std::get<std::string>(r);
    EXPECT_EQ(std::get<Command>(r).line(), line);
  }
  // Numbers are written so that they read back exactly.
  Command c;
  c.op = Command::Op::Joint;
  c.index = 0;
  c.values = {0.1 + 0.2};
  const auto back = std::get<Command>(parseCommand(c.line()));
  EXPECT_EQ(back.values[0], 0.1 + 0.2);
}

TEST(Commands, TeachAndSaveFromTheWindow) {
  Studio s(pickPlaceCell(), Program{});
  CommandWindow w(s);
  EXPECT_TRUE(w.run("joints 0 37.563866 -88.036519 50.472653 0 grip 60").ok);
  Reply r = w.run("add");
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.text, "point 1:1 0");
  EXPECT_TRUE(w.run("speed 7").ok);
  EXPECT_TRUE(w.run("jog z -20").ok);
  EXPECT_TRUE(w.run("via").ok);
  EXPECT_TRUE(w.run("jog z -20").ok);
  EXPECT_TRUE(w.run("grip 30").ok);
  r = w.run("hold block_a");  // the hand is not at it
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.text.rfind("block_a: the fingers are ", 0), 0u) << r.text;
  EXPECT_TRUE(w.run("guard off").ok);
  EXPECT_TRUE(w.run("hold block_a").ok);
  EXPECT_TRUE(w.run("guard on").ok);
  EXPECT_TRUE(w.run("add").ok);
  EXPECT_TRUE(w.run("accel l").ok);
  r = w.run("j2 300");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.text.find("would leave its range"), std::string::npos) << r.text;
  r = w.run("hold nothing");
  EXPECT_EQ(r.text, "no object named 'nothing'");
  r = w.run("compute");
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_TRUE(r.path);
  EXPECT_EQ(r.text.rfind("3 points, 1 segment, cycle time ", 0), 0u) << r.text;
  EXPECT_FALSE(w.run("save").ok);
  test::TempDir dir;
  const std::string out = (dir.path() / "t.pts").string();
  r = w.run("save " + out);
  ASSERT_TRUE(r.ok) << r.text;
  const Program p = loadProgram(out);
  ASSERT_EQ(p.points.size(), 3u);
  EXPECT_EQ(p.points[0].speed, 7);
  EXPECT_EQ(p.points[1].via, 1);
  EXPECT_FALSE(p.points[2].accel_high);
  EXPECT_EQ(p.points[2].grip, 30);
  EXPECT_TRUE(p.held[2][1]);
  EXPECT_FALSE(p.held[1][1]);
  // The log holds every line, the refused ones and the one that did not parse too.
  ASSERT_GE(w.log().size(), 16u);
  EXPECT_EQ(w.log()[0].line, "joints 0 37.563866 -88.036519 50.472653 0 grip 60");
  EXPECT_EQ(w.log()[13].line, "j2 300");
  EXPECT_FALSE(w.log()[13].ok);
  EXPECT_EQ(w.run("bogus").text, "unknown command 'bogus' (help lists them)");
  EXPECT_EQ(w.log().back().line, "bogus");
  EXPECT_NE(w.run("help").text.find("jog [world|tool]"), std::string::npos);
  ASSERT_TRUE(w.run("save " + out).ok);
  EXPECT_NE(w.run("state").text.find("point 3:2 0\n"), std::string::npos) << w.run("state").text;
}

// `help` is the command table: every command's usage and help, one after the other, and the
// parser knows every name the table gives.
TEST(Commands, HelpAndTheParserAreTheTable) {
  std::string expected;
  for (const CommandSpec& c : commandTable()) {
    expected += c.usage + "\n    " + c.help + "\n";
    for (const std::string& name : c.names)
      EXPECT_EQ(errorOf(name).rfind("unknown command", 0), std::string::npos) << name;
  }
  EXPECT_EQ(CommandWindow::help(), expected);
  EXPECT_EQ(commandTable().front().usage, "j1 .. j5 VALUE");
}

TEST(Commands, UndoRedoAndExportToAFileFromTheWindow) {
  Studio s(pickPlaceCell(), loadProgram(std::string(OLP_SOURCE_DIR) + "/scenes/pick-place/pick-place.pts"));
  CommandWindow w(s);
  EXPECT_EQ(w.run("undo").text, "undo: nothing to undo");
  ASSERT_TRUE(w.run("speed 2 1").ok);
  ASSERT_TRUE(w.run("undo").ok);
  EXPECT_EQ(s.program().points[0].speed, 7);
  ASSERT_TRUE(w.run("redo").ok);
  EXPECT_EQ(s.program().points[0].speed, 2);
  ASSERT_TRUE(w.run("speed 7 1").ok);
  EXPECT_EQ(w.run("reset nothing").text, "no object named 'nothing'");
  test::TempDir dir;
  const std::string out = (dir.path() / "pick.mvm").string();
  const Reply r = w.run("export movemaster " + out);
  ASSERT_TRUE(r.ok) << r.text;
  EXPECT_EQ(r.text, "wrote " + out);
  EXPECT_EQ(r.written, std::vector<std::string>{out});
  EXPECT_EQ(readTextFile(out), *r.code);
  const Reply into_dir = w.run("export movemaster " + dir.path().string());
  EXPECT_FALSE(into_dir.ok);
  EXPECT_EQ(into_dir.text, "nothing written: " + dir.path().string() +
                               " is not a regular file (the studio writes only those)");
}

}  // namespace
}  // namespace olp::studio
