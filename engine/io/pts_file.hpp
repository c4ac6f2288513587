#pragma once
// The points file `.pts` of docs/formats.md: JOINT ANGLES (the robot's points) and OBJECT STATUS
// (which objects the hand holds at each point).

#include <string>
#include <string_view>

#include "engine/cell/cell.hpp"
#include "engine/path/program.hpp"

namespace olp {

/// Parses a `.pts` file's text; `display_name` is the file name messages use. Checks the point,
/// segment and via numbering of docs/formats.md (S/E point k carries segment k, the via points
/// after it carry k and count 1, 2, ...). Throws InputError with file and line.
Program parseProgram(std::string_view text, const std::string& display_name);
/// Reads and parses a `.pts` file.
Program loadProgram(const std::string& path);
/// The `.pts` text of a program; parseProgram reads it back to the same program.
std::string writeProgram(const Program& program);

/// Requires one OBJECT STATUS flag per object of `cell` in every record (when the program has
/// the section). Throws InputError naming the program's file and the record's line.
void checkProgramForCell(const Program& program, const Cell& cell);

}  // namespace olp
