#include "engine/studio/commands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <system_error>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"

namespace olp::studio {

namespace {

using Op = Command::Op;

/// The lines the command window's log keeps; older ones are dropped.
constexpr size_t kLogLines = 500;

Reply reply(bool ok, std::string text) {
  Reply r;
  r.ok = ok;
  r.text = std::move(text);
  return r;
}

const char* axisName(Axis a) {
  switch (a) {
    case Axis::X: return "x";
    case Axis::Y: return "y";
    case Axis::Z: return "z";
    case Axis::Pitch: return "pitch";
    case Axis::Roll: return "roll";
  }
  return "x";
}

std::optional<Axis> axisOf(const std::string& s) {
  if (s == "x") return Axis::X;
  if (s == "y") return Axis::Y;
  if (s == "z") return Axis::Z;
  if (s == "pitch" || s == "p") return Axis::Pitch;
  if (s == "roll" || s == "r") return Axis::Roll;
  return std::nullopt;
}

// "j3" -> 2; anything else -> nullopt.
std::optional<int> jointOf(const std::string& s) {
  if (s.size() < 2 || (s[0] != 'j' && s[0] != 'J')) return std::nullopt;
  const auto n = parseInt(std::string_view(s).substr(1));
  if (!n || *n < 1 || *n > 6) return std::nullopt;
  return static_cast<int>(*n) - 1;
}

std::string num(double v) { return formatNumber(v); }

}  // namespace

// The words of a line and a cursor over them, with errors that say what was expected.
struct Words {
  std::vector<std::string> w;
  size_t i = 0;
  std::string cmd;

  bool done() const { return i >= w.size(); }
  std::string fail(const std::string& expected) const {
    if (done()) return fmt::format("{}: expected {}", cmd, expected);
    return fmt::format("{}: expected {}, got '{}'", cmd, expected, w[i]);
  }
  std::optional<double> number() {
    if (done()) return std::nullopt;
    const auto v = parseDouble(w[i]);
    if (!v || !std::isfinite(*v)) return std::nullopt;
    ++i;
    return v;
  }
  // A point number (1-based) into a 0-based index.
  std::optional<int> point() {
    if (done()) return std::nullopt;
    const auto v = parseInt(w[i]);
    if (!v || *v < 1 || *v > 100000) return std::nullopt;
    ++i;
    return static_cast<int>(*v) - 1;
  }
};


namespace {

using Fail = std::optional<std::string>;

Fail optionalPoint(Words& in, Command& c) {
  if (in.done()) return std::nullopt;
  const auto p = in.point();
  if (!p) return in.fail("a point number (1, 2, ...)");
  c.index = *p;
  return std::nullopt;
}

Fail parseJoint(Words& in, Command& c) {
  c.op = Op::Joint;
  c.index = *jointOf(in.cmd);
  const auto v = in.number();
  if (!v) return in.fail(fmt::format("the value of joint {} (deg or mm)", c.index + 1));
  c.values = {*v};
  return std::nullopt;
}

Fail parseJoints(Words& in, Command& c) {
  c.op = Op::Joints;
  while (!in.done() && in.w[in.i] != "grip") {
    const auto v = in.number();
    if (!v) return in.fail("joint values (numbers), then optionally 'grip MM'");
    c.values.push_back(*v);
  }
  if (c.values.empty()) return in.fail("joint values J1 J2 ... (numbers)");
  if (!in.done()) {
    ++in.i;
    const auto g = in.number();
    if (!g) return in.fail("the gripper opening (mm)");
    c.grip = *g;
  }
  return std::nullopt;
}

Fail parseGrip(Words& in, Command& c) {
  c.op = Op::Grip;
  const auto v = in.number();
  if (!v) return in.fail("the gripper opening (mm)");
  c.values = {*v};
  return std::nullopt;
}

Fail parseJog(Words& in, Command& c) {
  if (!in.done()) {
    if (const auto j = jointOf(in.w[in.i])) {
      ++in.i;
      c.op = Op::JogJoint;
      c.index = *j;
      const auto v = in.number();
      if (!v) return in.fail("a step (deg or mm)");
      c.values = {*v};
      return std::nullopt;
    }
  }
  c.op = Op::Jog;
  if (!in.done() && (in.w[in.i] == "world" || in.w[in.i] == "tool"))
    c.frame = in.w[in.i++] == "tool" ? Frame::Tool : Frame::World;
  if (!in.done() && (in.w[in.i] == "wrist" || in.w[in.i] == "nowrist")) c.wrist = in.w[in.i++] == "wrist";
  const auto a = in.done() ? std::nullopt : axisOf(in.w[in.i]);
  if (!a) return in.fail("an axis (x, y, z, pitch, roll) or a joint (j1 ...)");
  ++in.i;
  c.axis = *a;
  const auto v = in.number();
  if (!v) return in.fail(c.axis == Axis::Pitch || c.axis == Axis::Roll ? "a step (deg)" : "a step (mm)");
  c.values = {*v};
  return std::nullopt;
}

Fail parseGoto(Words& in, Command& c) {
  c.op = Op::Goto;
  for (const char* what : {"x (mm)", "y (mm)", "z (mm)", "pitch (deg)", "roll (deg)"}) {
    const auto v = in.number();
    if (!v) return in.fail(fmt::format("X Y Z PITCH ROLL: {}", what));
    c.values.push_back(*v);
  }
  return std::nullopt;
}

Fail parseFrame(Words& in, Command& c) {
  c.op = Op::Mode;
  c.frame = in.cmd == "tool" ? Frame::Tool : Frame::World;
  return std::nullopt;
}

Fail parseWrist(Words& in, Command& c) {
  c.op = Op::Mode;
  if (in.done() || (in.w[in.i] != "on" && in.w[in.i] != "off")) return in.fail("on or off");
  c.wrist = in.w[in.i++] == "on";
  return std::nullopt;
}

Fail parseHold(Words& in, Command& c) {
  c.op = in.cmd == "hold" ? Op::Hold : Op::Release;
  while (!in.done()) c.names.push_back(in.w[in.i++]);
  if (c.names.empty()) return in.fail("object names");
  return std::nullopt;
}

Fail parseGuard(Words& in, Command& c) {
  c.op = Op::Guard;
  if (in.done() || (in.w[in.i] != "on" && in.w[in.i] != "off")) return in.fail("on or off");
  c.flag = in.w[in.i++] == "on";
  return std::nullopt;
}

Fail parsePick(Words& in, Command& c) {
  c.op = Op::Pick;
  if (in.done()) return in.fail("the name of the object to pick");
  c.name = in.w[in.i++];
  return std::nullopt;
}

Fail parsePlace(Words& in, Command& c) {
  c.op = Op::Place;
  for (const char* what : {"x (mm)", "y (mm)"}) {
    const auto v = in.number();
    if (!v) return in.fail(fmt::format("X Y where the part goes down: {}", what));
    c.values.push_back(*v);
  }
  return std::nullopt;
}

// The commands that take nothing: their op by name.
Fail parseBare(Words& in, Command& c) {
  const std::string& k = in.cmd;
  c.op = k == "add" ? Op::Add : k == "via" ? Op::Via : k == "compute" ? Op::Compute
       : k == "state" ? Op::State : k == "undo" ? Op::Undo : k == "redo" ? Op::Redo : Op::Help;
  return std::nullopt;
}

Fail parseInsert(Words& in, Command& c) {
  c.op = Op::Insert;
  const auto p = in.point();
  if (!p) return in.fail("the point number to insert before (1, 2, ...)");
  c.index = *p;
  if (!in.done() && in.w[in.i] == "via") c.flag = true, ++in.i;
  return std::nullopt;
}

Fail parseEdit(Words& in, Command& c) {
  const std::string& k = in.cmd;
  c.op = k == "replace" ? Op::Replace : k == "delete" ? Op::Delete : k == "up" ? Op::Up : Op::Down;
  return optionalPoint(in, c);
}

Fail parsePoint(Words& in, Command& c) {
  c.op = Op::Point;
  const auto p = in.point();
  if (!p) return in.fail("a point number (1, 2, ...)");
  c.index = *p;
  return std::nullopt;
}

Fail parseSpeed(Words& in, Command& c) {
  c.op = Op::Speed;
  const auto v = in.done() ? std::nullopt : parseInt(in.w[in.i]);
  if (!v || *v < 0 || *v > 9) return in.fail("a speed level 0..9");
  ++in.i;
  c.values = {static_cast<double>(*v)};
  return optionalPoint(in, c);
}

Fail parseAccel(Words& in, Command& c) {
  c.op = Op::Accel;
  if (in.done() || (in.w[in.i] != "h" && in.w[in.i] != "l" && in.w[in.i] != "H" && in.w[in.i] != "L"))
    return in.fail("h (high) or l (low)");
  c.flag = in.w[in.i] == "h" || in.w[in.i] == "H";
  ++in.i;
  return optionalPoint(in, c);
}

Fail parseMove(Words& in, Command& c) {
  c.op = Op::Move;
  if (in.done() || (in.w[in.i] != "J" && in.w[in.i] != "L" && in.w[in.i] != "j" && in.w[in.i] != "l"))
    return in.fail("J (joint interpolation) or L (a straight line)");
  c.flag = in.w[in.i] == "L" || in.w[in.i] == "l";
  ++in.i;
  c.values = {0};
  if (c.flag && in.i + 1 < in.w.size()) {  // L K N
    const auto k = parseInt(in.w[in.i]);
    if (!k || *k < 0 || *k > ProgramPoint::kMaxLineSteps)
      return in.fail(fmt::format("k, the line's intermediate positions 0..{}", ProgramPoint::kMaxLineSteps));
    c.values = {static_cast<double>(*k)};
    ++in.i;
  }
  return optionalPoint(in, c);
}

Fail parseHolds(Words& in, Command& c) {
  c.op = Op::PointHold;
  const auto p = in.point();
  if (!p) return in.fail("a point number, then the names of the objects held there");
  c.index = *p;
  while (!in.done()) c.names.push_back(in.w[in.i++]);
  return std::nullopt;
}

Fail parseVet(Words& in, Command& c) {
  c.op = Op::Vet;
  if (!in.done()) {
    const auto v = in.number();
    if (!v || *v < 0) return in.fail("a clearance in mm (>= 0) or nothing");
    c.values = {*v};
  }
  return std::nullopt;
}

Fail parseExport(Words& in, Command& c) {
  c.op = Op::Export;
  if (in.done()) return in.fail("a dialect (rvm1-basic, movemaster)");
  c.name = in.w[in.i++];
  if (!in.done() && in.w[in.i] != "force") c.text = in.w[in.i++];
  if (!in.done() && in.w[in.i] == "force") c.flag = true, ++in.i;
  return std::nullopt;
}

Fail parseSave(Words& in, Command& c) {
  c.op = Op::Save;
  if (!in.done() && in.w[in.i] == "cell") c.op = Op::SaveCell, ++in.i;
  else if (!in.done() && in.w[in.i] == "all") {
    c.op = Op::SaveAll, ++in.i;
    if (in.done()) return std::nullopt;
    c.name = in.w[in.i++];
    if (in.done()) return in.fail("the cell's file after the program's, or no file at all");
    c.text = in.w[in.i++];
    return std::nullopt;
  }
  if (!in.done()) c.name = in.w[in.i++];
  return std::nullopt;
}

Fail parseObject(Words& in, Command& c) {
  if (in.done()) return in.fail("an object name");
  c.name = in.w[in.i++];
  if (in.done()) return in.fail("pose, fixed, free or name");
  const std::string what = in.w[in.i++];
  if (what == "pose") {
    c.op = Op::ObjectPose;
    for (const char* v_name : {"x", "y", "z", "rz", "ry", "rx"}) {
      const auto v = in.number();
      if (!v) return in.fail(fmt::format("X Y Z RZ RY RX (mm, deg): {}", v_name));
      c.values.push_back(*v);
    }
    return std::nullopt;
  }
  if (what == "fixed" || what == "free") {
    c.op = Op::ObjectFixed;
    c.flag = what == "fixed";
    return std::nullopt;
  }
  if (what == "name") {
    c.op = Op::ObjectName;
    if (in.done()) return in.fail("the new name");
    c.text = in.w[in.i++];
    return std::nullopt;
  }
  --in.i;
  return in.fail("pose, fixed, free or name");
}

Fail parseReset(Words& in, Command& c) {
  c.op = Op::Reset;
  if (!in.done()) c.name = in.w[in.i++];
  return std::nullopt;
}

}  // namespace

const std::vector<CommandSpec>& commandTable() {
  static const std::vector<CommandSpec> table = {
      {{"j1", "j2", "j3", "j4", "j5", "j6"}, "j1 .. j5 VALUE", "set a joint (deg)", parseJoint},
      {{"joints"}, "joints J1 .. J5 [grip G]", "set every joint (and the gripper, mm)", parseJoints},
      {{"grip", "gripper"}, "grip MM", "open the gripper to MM", parseGrip},
      {{"jog"}, "jog j1 .. j5 DELTA | jog [world|tool] [wrist|nowrist] x|y|z|pitch|roll DELTA",
       "move a joint, or the tool (mm, deg) in the frame of the mode or the one named", parseJog},
      {{"goto"}, "goto X Y Z PITCH ROLL", "go to a controller position (mm, deg)", parseGoto},
      {{"world", "tool"}, "world | tool", "jog in world or tool coordinates", parseFrame},
      {{"wrist"}, "wrist on|off", "wrist-roll compensation for world jogs", parseWrist},
      {{"hold", "release"}, "hold NAME... | release NAME...", "take objects into the hand, let them go", parseHold},
      {{"guard"}, "guard on|off",
       "the teaching guard: refuse moves into something and grasps from afar (on), or let them (off)", parseGuard},
      {{"pick"}, "pick NAME", "add the four points that take NAME: over it, down, close on it, up", parsePick},
      {{"place"}, "place X Y", "add the four points that put the part held down at X Y: over, down, open, up",
       parsePlace},
      {{"add", "via"}, "add | via", "add a start/end point or a via point at the end", parseBare},
      {{"insert"}, "insert N [via]", "insert the current position before point N", parseInsert},
      {{"replace", "delete", "up", "down"}, "replace [N] | delete [N] | up [N] | down [N]",
       "edit point N (default: the current)", parseEdit},
      {{"point"}, "point N", "go to point N and make it current", parsePoint},
      {{"speed"}, "speed 0..9 [N]", "a point's speed level", parseSpeed},
      {{"accel"}, "accel h|l [N]", "a point's acceleration", parseAccel},
      {{"move"}, "move J|L [K N]", "the move to point N (default: the current): joints, or a line with K steps (0: olp chooses)",
       parseMove},
      {{"holds"}, "holds N [NAME...]", "the objects the hand holds at point N", parseHolds},
      {{"undo", "redo"}, "undo | redo", "take back the last change of the program or the cell, or make it again",
       parseBare},
      {{"compute"}, "compute", "time the path", parseBare},
      {{"vet"}, "vet [CLEARANCE]", "vet the program (near misses closer than CLEARANCE mm)", parseVet},
      {{"export"}, "export DIALECT [FILE] [force]",
       "the device code (rvm1-basic, movemaster), into FILE when named; refused when vetting fails", parseExport},
      {{"save"}, "save [FILE] | save cell [FILE] | save all [PROGRAM CELL]",
       "write the program (.pts), the cell (.olp) or both (all or none)", parseSave},
      {{"object"}, "object NAME pose X Y Z RZ RY RX | fixed | free | name NEW", "the objects subsystem", parseObject},
      {{"reset"}, "reset [NAME]", "objects (or the one named) back to their positions in the cell's file", parseReset},
      {{"state"}, "state", "where the robot is, the clearance, the current point", parseBare},
      {{"help"}, "help", "this list", parseBare},
  };
  return table;
}

std::variant<Command, std::string> parseCommand(std::string_view line) {
  Words in;
  in.w = splitFields(line);
  if (in.w.empty()) return std::string("expected a command (help lists them)");
  in.cmd = in.w[0];
  in.i = 1;
  for (const CommandSpec& spec : commandTable()) {
    if (std::find(spec.names.begin(), spec.names.end(), in.cmd) == spec.names.end()) continue;
    Command c;
    if (Fail e = spec.parse(in, c)) return *e;
    if (!in.done()) return fmt::format("{}: expected nothing more, got '{}'", in.cmd, in.w[in.i]);
    return c;
  }
  return fmt::format("unknown command '{}' (help lists them)", in.cmd);
}

std::string Command::line() const {
  auto pt = [&](const std::string& s) { return index >= 0 ? fmt::format("{} {}", s, index + 1) : s; };
  auto join = [](const std::vector<std::string>& v) {
    std::string out;
    for (const auto& s : v) out += " " + s;
    return out;
  };
  switch (op) {
    case Op::Joints: {
      std::string s = "joints";
      for (double v : values) s += " " + num(v);
      if (grip) s += " grip " + num(*grip);
      return s;
    }
    case Op::Joint: return fmt::format("j{} {}", index + 1, num(values.at(0)));
    case Op::Grip: return "grip " + num(values.at(0));
    case Op::JogJoint: return fmt::format("jog j{} {}", index + 1, num(values.at(0)));
    case Op::Jog: {
      std::string s = "jog";
      if (frame) s += *frame == Frame::Tool ? " tool" : " world";
      if (wrist) s += *wrist ? " wrist" : " nowrist";
      return s + fmt::format(" {} {}", axisName(axis), num(values.at(0)));
    }
    case Op::Goto:
      return fmt::format("goto {} {} {} {} {}", num(values.at(0)), num(values.at(1)), num(values.at(2)),
                         num(values.at(3)), num(values.at(4)));
    case Op::Mode:
      if (wrist) return std::string("wrist ") + (*wrist ? "on" : "off");
      return frame == Frame::Tool ? "tool" : "world";
    case Op::Hold: return "hold" + join(names);
    case Op::Release: return "release" + join(names);
    case Op::Guard: return flag ? "guard on" : "guard off";
    case Op::Pick: return "pick " + name;
    case Op::Place: return fmt::format("place {} {}", num(values.at(0)), num(values.at(1)));
    case Op::Add: return "add";
    case Op::Via: return "via";
    case Op::Insert: return fmt::format("insert {}{}", index + 1, flag ? " via" : "");
    case Op::Replace: return pt("replace");
    case Op::Delete: return pt("delete");
    case Op::Up: return pt("up");
    case Op::Down: return pt("down");
    case Op::Point: return fmt::format("point {}", index + 1);
    case Op::Speed: return pt(fmt::format("speed {}", static_cast<int>(values.at(0))));
    case Op::Accel: return pt(std::string("accel ") + (flag ? "h" : "l"));
    case Op::PointHold: return fmt::format("holds {}", index + 1) + join(names);
    case Op::Move:
      if (!flag) return pt("move J");
      return index >= 0 ? fmt::format("move L {} {}", static_cast<int>(values.at(0)), index + 1) : "move L";
    case Op::Compute: return "compute";
    case Op::Vet: return values.empty() ? "vet" : "vet " + num(values[0]);
    case Op::Export: return "export " + name + (text.empty() ? "" : " " + text) + (flag ? " force" : "");
    case Op::Save: return name.empty() ? "save" : "save " + name;
    case Op::SaveCell: return name.empty() ? "save cell" : "save cell " + name;
    case Op::SaveAll: return name.empty() ? "save all" : "save all " + name + " " + text;
    case Op::ObjectPose: {
      std::string s = "object " + name + " pose";
      for (double v : values) s += " " + num(v);
      return s;
    }
    case Op::ObjectFixed: return "object " + name + (flag ? " fixed" : " free");
    case Op::ObjectName: return "object " + name + " name " + text;
    case Op::Reset: return name.empty() ? "reset" : "reset " + name;
    case Op::Undo: return "undo";
    case Op::Redo: return "redo";
    case Op::State: return "state";
    case Op::Help: return "help";
  }
  return "help";
}

std::string CommandWindow::help() {
  std::string out;
  for (const CommandSpec& spec : commandTable()) out += fmt::format("{}\n    {}\n", spec.usage, spec.help);
  return out;
}

CommandWindow::CommandWindow(Studio& studio) : studio_(&studio) {
  if (studio.robotCode().empty()) return;
  const std::size_t n = studio.program().points.size();
  record("open " + studio.robotCode(),
         reply(true, fmt::format("a Movemaster program, opened as its run: {} point{}; edits change "
                                 "the points, and a save writes them as a .pts under another name, "
                                 "never over the program",
                                 n, n == 1 ? "" : "s")));
}

void CommandWindow::record(std::string line, const Reply& r) {
  log_.push_back({std::move(line), r.ok, r.text});
  ++logged_;
  if (log_.size() > kLogLines) log_.erase(log_.begin());
}

Reply CommandWindow::run(std::string_view line) {
  auto parsed = parseCommand(line);
  if (auto* err = std::get_if<std::string>(&parsed)) {
    Reply r = reply(false, *err);
    record(std::string(line), r);
    return r;
  }
  return execute(std::get<Command>(parsed));
}

Reply CommandWindow::execute(const Command& c) {
  Reply r;
  try {
    r = perform(c);
  } catch (const InputError& e) {
    r = reply(false, e.what());
  }
  record(c.line(), r);
  return r;
}

namespace {

Reply fromResult(const Result& res, std::string done = "") {
  return reply(res.ok, res.ok ? std::move(done) : res.message);
}

std::string stateText(const Studio& s) {
  const auto c = s.controller();
  const PointLabel l = s.label();
  std::string joints;
  for (int j = 0; j < s.state().q.size(); ++j) joints += (j ? " " : "") + formatFixed(s.state().q[j], 2);
  std::string out = fmt::format("joints {} grip {}\nx {} y {} z {} pitch {} roll {}\npoint {}:{} {}{}\n",
                                joints, formatFixed(s.state().grip, 1), formatFixed(c.x, 2),
                                formatFixed(c.y, 2), formatFixed(c.z, 2), formatFixed(c.pitch, 2),
                                formatFixed(c.roll, 2), l.point, l.segment, l.via,
                                s.dirty() ? " (unsaved changes)" : "");
  const Clearance& cl = s.clearance();
  if (cl.valid)
    out += fmt::format("clearance {} mm: {} - {}\n", formatFixed(cl.distance, 1), cl.bodies[0], cl.bodies[1]);
  return out;
}

}  // namespace

bool CommandWindow::isLong(const Command& c) {
  return c.op == Op::Compute || c.op == Op::Vet || c.op == Op::Export;
}

Reply CommandWindow::performAside(const Command& c, const Cell& cell, const Program& program,
                                  const std::string& robot_code) {
  try {
    switch (c.op) {
      case Op::Compute: {
        Reply r;
        r.path = computePath(cell, program);
        const size_t n = r.path->segments().size();
        r.text = fmt::format("{} points, {} segment{}, cycle time {} s", r.path->pointCount(), n,
                             n == 1 ? "" : "s", formatFixed(r.path->cycleTime(), 3));
        return r;
      }
      case Op::Vet: {
        Reply r;
        vet::VetResult v = vetTraced(cell, program,
                                     c.values.empty() ? std::nullopt : std::optional<double>(c.values[0]));
        r.report = std::move(v.report);
        r.trace = std::move(v.trace);
        r.text = reportText(*r.report);
        return r;
      }
      case Op::Export: {
        ExportResult e = exportCode(cell, program, c.name, c.flag);
        if (e.ok && !c.text.empty()) {
          // Into a file: the window says where, the answer still carries the code.
          std::error_code ec1, ec2;
          if (!robot_code.empty() && std::filesystem::weakly_canonical(c.text, ec1) ==
                                         std::filesystem::weakly_canonical(robot_code, ec2)) {
            e.ok = false;
            e.message = fmt::format("export: {} is the Movemaster program the studio opened, "
                                    "which it never writes over: name another file",
                                    c.text);
          } else if (Result w = writeTextFile(c.text, e.code, "device code"); !w) {
            e.ok = false;
            e.message = w.message;
          }
        }
        Reply r = reply(e.ok, !e.ok ? e.message : c.text.empty() ? e.code : "wrote " + c.text);
        r.report = std::move(e.report);
        if (e.ok) r.code = std::move(e.code);
        if (e.ok && !c.text.empty()) r.written = {c.text};
        return r;
      }
      default: return reply(false, "not long work: " + c.line());
    }
  } catch (const InputError& e) {
    return reply(false, e.what());
  }
}

// The saves: the program, the cell or both, to the files named or the opened ones.
Reply CommandWindow::performSave(const Command& c) {
  Studio& s = *studio_;
  switch (c.op) {
    case Op::Save: {
      const std::string path = c.name.empty() ? s.program().path : c.name;
      Reply r = fromResult(s.saveProgram(path), "wrote " + path);
      if (r.ok) r.written = {path};
      return r;
    }
    case Op::SaveCell: {
      const std::string path = c.name.empty() ? s.cell().path : c.name;
      Reply r = fromResult(s.saveCell(path), "wrote " + path);
      if (r.ok) r.written = {path};
      return r;
    }
    case Op::SaveAll: {
      const std::string program = c.name.empty() ? s.program().path : c.name;
      const std::string cell = c.name.empty() ? s.cell().path : c.text;
      Reply r = fromResult(s.save(program, cell), "wrote " + program + " and " + cell);
      if (r.ok) r.written = {program, cell};
      return r;
    }
    default: return reply(false, "not a save: " + c.line());
  }
}

// The commands on one object of the cell (reset: on one or all), named by c.name.
Reply CommandWindow::performOnObject(const Command& c) {
  Studio& s = *studio_;
  switch (c.op) {
    case Op::ObjectPose: {
      const int i = s.findObject(c.name);
      if (i < 0) return reply(false, fmt::format("no object named '{}'", c.name));
      return fromResult(s.setObjectPose(
          i, poseFromXyzRzyx(c.values.at(0), c.values.at(1), c.values.at(2),
                             {c.values.at(3), c.values.at(4), c.values.at(5)})));
    }
    case Op::ObjectFixed: {
      const int i = s.findObject(c.name);
      if (i < 0) return reply(false, fmt::format("no object named '{}'", c.name));
      return fromResult(s.setObjectFixed(i, c.flag));
    }
    case Op::ObjectName: {
      const int i = s.findObject(c.name);
      if (i < 0) return reply(false, fmt::format("no object named '{}'", c.name));
      return fromResult(s.setObjectName(i, c.text));
    }
    case Op::Reset: {
      const int i = c.name.empty() ? -1 : s.findObject(c.name);
      if (!c.name.empty() && i < 0) return reply(false, fmt::format("no object named '{}'", c.name));
      return fromResult(s.resetObjects(i));
    }
    default: return reply(false, "not an object command: " + c.line());
  }
}

Reply CommandWindow::perform(const Command& c) {
  Studio& s = *studio_;
  const int current = s.state().current;
  const int at = c.index >= 0 ? c.index : current;
  auto names = [&](bool into) -> Reply {
    for (const auto& n : c.names)
      if (s.findObject(n) < 0) return reply(false, fmt::format("no object named '{}'", n));
    for (const auto& n : c.names)
      if (Result r = s.setHeld(s.findObject(n), into); !r) return fromResult(r);
    return {};
  };
  switch (c.op) {
    case Op::Joints: {
      JointVector q(static_cast<int>(c.values.size()));
      for (size_t i = 0; i < c.values.size(); ++i) q[static_cast<int>(i)] = c.values[i];
      return fromResult(s.setJoints(q, c.grip ? *c.grip : s.state().grip));
    }
    case Op::Joint: return fromResult(s.setJoint(c.index, c.values.at(0)));
    case Op::Grip: return fromResult(s.setGripper(c.values.at(0)));
    case Op::JogJoint: return fromResult(s.jogJoint(c.index, c.values.at(0)));
    case Op::Jog:
      return fromResult(s.jog(c.frame.value_or(s.state().frame), c.axis, c.values.at(0),
                              c.wrist.value_or(s.state().wrist_compensation)));
    case Op::Goto:
      return fromResult(s.gotoController({c.values.at(0), c.values.at(1), c.values.at(2),
                                          c.values.at(3), c.values.at(4)}));
    case Op::Mode:
      s.setMode(c.frame.value_or(s.state().frame), c.wrist.value_or(s.state().wrist_compensation));
      return {};
    case Op::Hold: return names(true);
    case Op::Release: return names(false);
    case Op::Guard:
      s.setGuard(c.flag);
      return {};
    case Op::Pick: {
      const int i = s.findObject(c.name);
      if (i < 0) return reply(false, fmt::format("no object named '{}'", c.name));
      const Result res = s.pick(i);
      return fromResult(res, fmt::format("points {}..{}", s.program().points.size() - 3, s.program().points.size()));
    }
    case Op::Place: {
      const Result res = s.place(c.values.at(0), c.values.at(1));
      return fromResult(res, fmt::format("points {}..{}", s.program().points.size() - 3, s.program().points.size()));
    }
    case Op::Add:
    case Op::Via: {
      const Result res = s.addPoint(c.op == Op::Via);
      const PointLabel l = s.label();
      return fromResult(res, fmt::format("point {}:{} {}", l.point, l.segment, l.via));
    }
    case Op::Insert: return fromResult(s.insertPoint(c.index, c.flag));
    case Op::Replace: return fromResult(s.replacePoint(at));
    case Op::Delete: return fromResult(s.deletePoint(at));
    case Op::Up: return fromResult(s.movePoint(at, -1));
    case Op::Down: return fromResult(s.movePoint(at, 1));
    case Op::Point: return fromResult(s.selectPoint(c.index));
    case Op::Speed: return fromResult(s.setPointSpeed(at, static_cast<int>(c.values.at(0))));
    case Op::Accel: return fromResult(s.setPointAccel(at, c.flag));
    case Op::PointHold: return fromResult(s.setPointHold(c.index, c.names));
    case Op::Move: return fromResult(s.setPointMove(at, c.flag ? 'L' : 'J', static_cast<int>(c.values.at(0))));
    case Op::Compute:
    case Op::Vet:
    case Op::Export: return performAside(c, s.cell(), s.program(), s.robotCode());
    case Op::Save:
    case Op::SaveCell:
    case Op::SaveAll: return performSave(c);
    case Op::ObjectPose:
    case Op::ObjectFixed:
    case Op::ObjectName:
    case Op::Reset: return performOnObject(c);
    case Op::Undo: return fromResult(s.undo());
    case Op::Redo: return fromResult(s.redo());
    case Op::State: return reply(true, stateText(s));
    case Op::Help: return reply(true, help());
  }
  return reply(false, "unknown command");
}

}  // namespace olp::studio
