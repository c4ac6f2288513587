#pragma once
// The command window (RS's, and its users' second comment): every studio action as a short
// line of text, `j1 30`, `jog z -10`, `tool`, `add`, `via`, `compute`, `vet`, `save`. A line
// is parsed strictly into a Command; a button of the page builds the same Command, so that the
// window logs each press as the line that does it. `help` lists the language.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/path/path.hpp"
#include "engine/report/report.hpp"
#include "engine/studio/studio.hpp"
#include "engine/vet/trace.hpp"

namespace olp::studio {

struct Command {
  enum class Op {
    Joints,      ///< joints J1 .. Jn [grip G]
    Joint,       ///< jN VALUE
    Grip,        ///< grip MM
    JogJoint,    ///< jog jN DELTA
    Jog,         ///< jog [world|tool] [wrist] AXIS DELTA
    Goto,        ///< goto X Y Z PITCH ROLL
    Mode,        ///< world | tool | wrist on|off
    Hold,        ///< hold NAME...   (into the hand)
    Release,     ///< release NAME...
    Guard,       ///< guard on|off (the teaching guard)
    Pick,        ///< pick NAME (four points: over, down, close, up)
    Place,       ///< place X Y (four points: over, down, open, up)
    Add,         ///< add
    Via,         ///< via
    Insert,      ///< insert N [via]
    Replace,     ///< replace [N]
    Delete,      ///< delete [N]
    Up,          ///< up [N]
    Down,        ///< down [N]
    Point,       ///< point N (go there)
    Speed,       ///< speed LEVEL [N]
    Accel,       ///< accel h|l [N]
    Move,        ///< move J|L [K] [N] (the move to point N; K: a line's intermediate positions)
    PointHold,   ///< holds N [NAME...]
    Compute,     ///< compute
    Vet,         ///< vet [CLEARANCE]
    Export,      ///< export DIALECT [FILE] [force]
    Save,        ///< save [FILE]
    SaveCell,    ///< save cell [FILE]
    SaveAll,     ///< save all [PROGRAM CELL]   (both files, all or none)
    ObjectPose,  ///< object NAME pose X Y Z RZ RY RX
    ObjectFixed, ///< object NAME fixed | free
    ObjectName,  ///< object NAME name NEW
    Reset,       ///< reset [NAME] (objects back to their poses in the cell's file)
    Undo,        ///< undo
    Redo,        ///< redo
    State,       ///< state
    Help,        ///< help
  };
  Op op = Op::Help;
  std::vector<double> values;      ///< joint values, deltas, positions, poses
  int index = -1;                  ///< a point (0-based) or a joint (0-based); -1: the current
  Axis axis = Axis::X;
  std::optional<Frame> frame;      ///< Jog: the frame named, else the studio's mode
  std::optional<bool> wrist;       ///< Jog, Mode: wrist-roll compensation named
  std::optional<double> grip;      ///< Joints: the gripper opening named
  bool flag = false;               ///< Accel: high; ObjectFixed: fixed; Insert: via; Export: force
  std::string name;                ///< an object, a dialect, a file (SaveAll: the program's)
  std::vector<std::string> names;  ///< objects
  std::string text;                ///< ObjectName: the new name; SaveAll: the cell's file;
                                   ///< Export: the file to write the code into

  /// The line that does this, as the command window shows it (numbers read back exactly).
  std::string line() const;
};

struct Words;

/// One command of the language: the words that start it, its usage and help (what `help`
/// prints) and how the rest of its line is read into a Command (nullopt, or what was
/// expected). The parser, `help` and the API's list of commands are made from this table.
struct CommandSpec {
  std::vector<std::string> names;
  std::string usage;
  std::string help;
  std::optional<std::string> (*parse)(Words& in, Command& c);
};

/// The command window's language, one entry a command.
const std::vector<CommandSpec>& commandTable();

/// A line parsed, or why it is not one: "jog: expected an axis (x, y, z, pitch, roll), got 'w'".
std::variant<Command, std::string> parseCommand(std::string_view line);

/// What running a command gave.
struct Reply {
  bool ok = true;
  std::string text;                 ///< what the window prints
  std::optional<Path> path;         ///< compute
  std::optional<Report> report;     ///< vet, export
  std::optional<vet::Trace> trace;  ///< vet: the motion as it ran and the clearance curve
                                    ///< (refers to the studio's cell and program)
  std::optional<std::string> code;  ///< export: the device code
  std::vector<std::string> written; ///< save: the files written
};

/// One line of the window's log.
struct LogEntry {
  std::string line;
  bool ok = true;
  std::string text;
};

class CommandWindow {
 public:
  /// Opened on a Movemaster program's run, its log's first line says so, and what a save does.
  explicit CommandWindow(Studio& studio);

  /// Parses and runs a line typed into the window; a line that does not parse is logged with
  /// what was expected and changes nothing.
  Reply run(std::string_view line);
  /// Runs a command a button built; logged as its line().
  Reply execute(const Command& c);
  /// The lines run so far (the most recent 500).
  const std::vector<LogEntry>& log() const { return log_; }
  /// How many lines have been logged since the window opened (log() keeps the latest).
  std::size_t logged() const { return logged_; }
  /// The language, one command a line.
  static std::string help();
  /// Whether `c` is long work (compute, vet, export): performAside runs it anywhere.
  static bool isLong(const Command& c);
  /// Runs compute, vet or export on a cell and a program of its own (a copy of the
  /// studio's), on any thread; log() it afterwards. What it gives refers to them. Export
  /// never writes into `robot_code` (Studio::robotCode()).
  static Reply performAside(const Command& c, const Cell& cell, const Program& program,
                            const std::string& robot_code = {});
  /// Logs a command run elsewhere (performAside) with what it gave, as execute() would.
  void log(const Command& c, const Reply& r) { record(c.line(), r); }

 private:
  Reply perform(const Command& c);
  Reply performSave(const Command& c);
  Reply performOnObject(const Command& c);
  void record(std::string line, const Reply& r);
  Studio* studio_;
  std::vector<LogEntry> log_;
  std::size_t logged_ = 0;
};

}  // namespace olp::studio
