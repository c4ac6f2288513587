#pragma once
// Reading a Movemaster program (docs/movemaster.md, "Three forms of one program"): a command
// stream, a stored program of numbered lines, or the GW-BASIC sender that `rvm1-basic` writes,
// told apart by the content. Every syntax error is an InputError at the file's line, before
// anything runs.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/movemaster/commands.hpp"

namespace olp::movemaster {

enum class Form { Stream, Stored, Basic };
/// "command stream", "stored program", "GW-BASIC sender".
std::string_view name(Form f);

/// One operand as read: a number (an integer field holds a whole number), a letter (O, C, H,
/// L) or a bit (its number and '+' or '-').
struct Arg {
  double value = 0;
  char letter = 0;
};

struct Statement {
  int file_line = 0;  ///< the line of the file it stands on
  int number = 0;     ///< its stored line number 1..kMaxLine; 0 for a direct command
  const CommandSpec* spec = nullptr;
  std::vector<Arg> args;  ///< the operands given (optional ones may be missing)
  std::string text;       ///< the command as written, without its line number

  bool has(size_t i) const { return i < args.size(); }
  int integer(size_t i) const { return static_cast<int>(args[i].value); }
};

struct MovemasterProgram {
  std::string path;  ///< the file name messages use
  Form form = Form::Stream;
  /// Direct commands in the order of the file (a stream is all of them); RN runs the stored
  /// program.
  std::vector<Statement> direct;
  /// The stored program's lines, sorted by number.
  std::vector<Statement> stored;
  /// What the reader passed over, for people: BASIC lines that send nothing.
  std::vector<std::string> notes;
};

/// The form the text is in: a BASIC sender where a line sends with `PRINT #` or opens with
/// `OPEN`, a stored program where a command line starts with its number, else a stream.
Form detectForm(std::string_view text);

/// Reads a program's text; `display_name` is the file name messages use. Throws InputError
/// `FILE:LINE: what was expected` for an unknown command, a missing or extra operand, a number
/// out of its field, a line number out of 1..2048 or given twice, a flow command outside a
/// numbered line, a direct command (RN NW DL) inside one, a NUL byte or an over-long line. A
/// direct DL deletes the lines stored above it, as the controller does when it takes it.
MovemasterProgram parseMovemaster(std::string_view text, const std::string& display_name);
MovemasterProgram loadMovemaster(const std::string& path);

/// Whether a program file is a Movemaster program rather than a `.pts`: by its extension
/// (.pts: no; .mvm, .bas: yes), else by its content (a `.pts` has a JOINT ANGLES section).
bool isMovemasterFile(const std::filesystem::path& path, std::string_view text);
/// Whether a file name has one of the Movemaster extensions (.mvm, .bas).
bool hasMovemasterExtension(const std::filesystem::path& path);

/// The longest line olp reads (characters, line end excluded).
inline constexpr size_t kMaxLineLength = 255;

}  // namespace olp::movemaster
