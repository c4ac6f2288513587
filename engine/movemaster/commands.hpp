#pragma once
// The Movemaster commands (docs/movemaster.md): one table of every command, its operands with
// their fields and ranges and its help text. The reader checks syntax
// against it, the interpreter dispatches on it, the docs list it.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace olp::movemaster {

/// What an operand is written as.
enum class Field {
  Integer,  ///< a whole number within [min, max]
  Real,     ///< a number within [min, max] (one decimal is what the controller keeps)
  Hand,     ///< O or C
  Accel,    ///< H or L
  Bit,      ///< +b or -b: a bit number within [min, max] and whether it is on (+) or off (-)
};

struct Operand {
  std::string_view name;  ///< as the help writes it: "a", "x", "O|C"
  Field field = Field::Integer;
  double min = 0, max = 0;
  bool optional = false;  ///< this and every later operand may be left out
};

enum class Group { Motion, Hand, Position, Flow, Io, Query, Setup };

struct CommandSpec {
  std::string_view name;  ///< two capital letters
  Group group = Group::Motion;
  std::vector<Operand> operands;
  std::string_view help;  ///< what it does, in one line
};

/// Every command of docs/movemaster.md, in the docs' order.
std::span<const CommandSpec> commandTable();
/// The command named `name` (capitals), or nullptr.
const CommandSpec* findCommand(std::string_view name);
/// "MO a[, O|C]": the command with its operands as the help writes them.
std::string synopsis(const CommandSpec& c);

/// The controller's numbers (docs/movemaster.md, "The controller's state").
inline constexpr int kMaxPosition = 629;
inline constexpr int kMaxCounter = 99;
inline constexpr int kMaxLine = 2048;
inline constexpr int kMaxLineSteps = 255;
inline constexpr int kPortBits = 8;    ///< input and output bits 0..7
inline constexpr int kMaxNesting = 9;  ///< RC loops and GS calls open at once
inline constexpr int kMaxPallet = 9;

}  // namespace olp::movemaster
