#include "engine/movemaster/commands.hpp"

#include <algorithm>

namespace olp::movemaster {

namespace {

using F = Field;
// Operand fields, by what they hold.
constexpr Operand pos(std::string_view n, bool opt = false) {
  return {n, F::Integer, 1, kMaxPosition, opt};
}
constexpr Operand line(std::string_view n, bool opt = false) {
  return {n, F::Integer, 1, kMaxLine, opt};
}
constexpr Operand counter(std::string_view n) {
  return {n, F::Integer, 1, kMaxCounter, false};
}
constexpr Operand mm(std::string_view n) {
  return {n, F::Real, -9999.9, 9999.9, false};
}
constexpr Operand deg(std::string_view n) {
  return {n, F::Real, -360, 360, false};
}
constexpr Operand value(std::string_view n, bool opt = false) {
  return {n, F::Integer, -32768, 32767, opt};
}
constexpr Operand hand() {
  return {"O|C", F::Hand, 0, 0, true};
}
constexpr Operand bit(std::string_view n) {
  return {n, F::Bit, 0, kPortBits - 1, false};
}

// over 100 lines: the command table, one row per command of the language.
const std::vector<CommandSpec>& table() {
  static const std::vector<CommandSpec> t = {
      // Motion
      {"MO",
       Group::Motion,
       {pos("a"), hand()},
       "joint move to position a, the hand opened or closed on the way"},
      {"MS",
       Group::Motion,
       {pos("a"), {"n", F::Integer, 1, kMaxLineSteps, false}, hand()},
       "straight line to position a through n intermediate positions"},
      {"MJ",
       Group::Motion,
       {deg("w"), deg("s"), deg("e"), deg("p"), deg("r")},
       "joint move by relative angles of waist, shoulder, elbow, pitch and roll (deg)"},
      {"MP",
       Group::Motion,
       {mm("x"), mm("y"), mm("z"), deg("p"), deg("r")},
       "joint move to the position given by its values"},
      {"MA",
       Group::Motion,
       {pos("a"), pos("b"), hand()},
       "joint move to position a plus position b's values as increments"},
      {"MT",
       Group::Motion,
       {pos("a"), mm("b"), hand()},
       "joint move to position a moved b mm along the tool's approach axis"},
      {"DW",
       Group::Motion,
       {mm("x"), mm("y"), mm("z")},
       "joint move to the current position plus x, y, z (mm)"},
      {"IP", Group::Motion, {}, "joint move to the next defined position number"},
      {"DP", Group::Motion, {}, "joint move to the previous defined position number"},
      {"MC", Group::Motion, {pos("a"), pos("b")}, "continuous move through positions a..b"},
      {"NT", Group::Motion, {}, "move to the nest (mechanical origin)"},
      {"OG", Group::Motion, {}, "move to the user origin"},
      {"TI", Group::Motion, {{"n", F::Integer, 0, 32767, false}}, "wait n x 0.1 s"},
      // Hand
      {"GO", Group::Hand, {}, "open the hand"},
      {"GC", Group::Hand, {}, "close the hand"},
      {"GF",
       Group::Hand,
       {{"f", F::Integer, 0, 1, false}},
       "set the grip flag that PD stores"},
      {"GP",
       Group::Hand,
       {{"s", F::Integer, 0, 15, false},
        {"r", F::Integer, 0, 15, false},
        {"t", F::Integer, 0, 99, false}},
       "set the grip pressure (start, retained) and its time"},
      // Positions
      {"PD",
       Group::Position,
       {pos("a"), mm("x"), mm("y"), mm("z"), deg("p"), deg("r")},
       "define position a as X, Y, Z (mm), P, R (deg)"},
      {"HE", Group::Position, {pos("a")}, "store the current position as position a"},
      {"PL", Group::Position, {pos("a"), pos("b")}, "copy position b to position a"},
      {"PX", Group::Position, {pos("a"), pos("b")}, "exchange positions a and b"},
      {"SF",
       Group::Position,
       {pos("a"), pos("b")},
       "shift position a by position b's values"},
      {"PC",
       Group::Position,
       {pos("a"), pos("b", true)},
       "clear positions a..b (a alone: only a)"},
      {"PA",
       Group::Position,
       {{"i", F::Integer, 1, kMaxPallet, false},
        {"j", F::Integer, 1, 255, false},
        {"k", F::Integer, 1, 255, false}},
       "pallet i has j grid points along its column and k along its row"},
      {"PT",
       Group::Position,
       {{"i", F::Integer, 1, kMaxPallet, false}},
       "compute pallet i's grid point from its counters into its position"},
      // Flow
      {"GT", Group::Flow, {line("a")}, "go to line a"},
      {"GS", Group::Flow, {line("a")}, "call the subroutine at line a"},
      {"RT", Group::Flow, {}, "return from the subroutine"},
      {"RC",
       Group::Flow,
       {{"n", F::Integer, 1, 32767, false}},
       "repeat the lines up to NX n times"},
      {"NX", Group::Flow, {}, "end of the RC loop"},
      {"ED", Group::Flow, {}, "end of the program"},
      {"RN",
       Group::Flow,
       {line("a", true), line("b", true)},
       "run the stored program from line a to b"},
      {"CP", Group::Flow, {counter("c")}, "load counter c into the internal register"},
      {"EQ", Group::Flow, {value("v"), line("a")}, "go to line a if the register equals v"},
      {"NE", Group::Flow, {value("v"), line("a")}, "go to line a if the register is not v"},
      {"LG",
       Group::Flow,
       {value("v"), line("a")},
       "go to line a if the register is larger than v"},
      {"SM",
       Group::Flow,
       {value("v"), line("a")},
       "go to line a if the register is smaller than v"},
      {"SC", Group::Flow, {counter("c"), value("v", true)}, "set counter c to v (default 0)"},
      {"IC", Group::Flow, {counter("c")}, "add 1 to counter c"},
      {"DC", Group::Flow, {counter("c")}, "subtract 1 from counter c"},
      {"TB",
       Group::Flow,
       {bit("+-b"), line("a")},
       "go to line a if input bit b is on (+b) or off (-b)"},
      {"EA",
       Group::Flow,
       {bit("+-b"), line("a")},
       "jump to line a when input bit b changes (interrupt)"},
      {"DA",
       Group::Flow,
       {{"b", F::Integer, 0, kPortBits - 1, false}},
       "disable the interrupt of input bit b"},
      // I/O
      {"ID", Group::Io, {}, "read the input port into the register"},
      {"IN", Group::Io, {}, "read the input port with handshake"},
      {"OB", Group::Io, {bit("+-b")}, "set output bit b on (+b) or off (-b)"},
      {"OD",
       Group::Io,
       {{"n", F::Integer, 0, (1 << kPortBits) - 1, false}},
       "write n to the output port"},
      {"OT",
       Group::Io,
       {{"n", F::Integer, 0, (1 << kPortBits) - 1, false}},
       "write n to the output port with handshake"},
      // Queries (answered by a controller; ignored by a simulation)
      {"WH", Group::Query, {}, "where: the current position (ignored by a run)"},
      {"ER", Group::Query, {}, "the error state (ignored by a run)"},
      {"PR", Group::Query, {pos("a")}, "read position a (ignored by a run)"},
      {"CR", Group::Query, {counter("c")}, "read counter c (ignored by a run)"},
      {"DR", Group::Query, {}, "read the register (ignored by a run)"},
      {"LR", Group::Query, {line("a")}, "read line a (ignored by a run)"},
      // Setup
      {"TL",
       Group::Setup,
       {{"l", F::Real, 0, 300, false}},
       "the hand's length from the flange (mm)"},
      {"SP",
       Group::Setup,
       {{"n", F::Integer, 0, 9, false}, {"H|L", F::Accel, 0, 0, true}},
       "speed level n and high or low acceleration (default H)"},
      {"HO", Group::Setup, {}, "set the reference origin"},
      {"NW", Group::Setup, {}, "clear the stored program"},
      {"RS",
       Group::Setup,
       {},
       "reset the error state (a run has none to reset: it stops at the first error)"},
      {"DL", Group::Setup, {line("a"), line("b", true)}, "delete lines a..b"},
  };
  return t;
}

}  // namespace

std::span<const CommandSpec> commandTable() {
  return table();
}

const CommandSpec* findCommand(std::string_view name) {
  const auto& t = table();
  const auto it =
      std::find_if(t.begin(), t.end(), [&](const CommandSpec& c) { return c.name == name; });
  return it == t.end() ? nullptr : &*it;
}

std::string synopsis(const CommandSpec& c) {
  std::string s(c.name);
  int open = 0;
  for (size_t i = 0; i < c.operands.size(); ++i) {
    const Operand& o = c.operands[i];
    if (o.optional) s += "[", ++open;
    s += i == 0 ? " " : ", ";
    s += o.name;
  }
  s += std::string(static_cast<size_t>(open), ']');
  return s;
}

}  // namespace olp::movemaster
