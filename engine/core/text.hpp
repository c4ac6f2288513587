#pragma once
// The grammar shared by the keyword-section files (.olp, .pts, .robot; docs/formats.md): comments,
// section headers of upper-case words, records of white-space separated fields, numbers in
// the C locale. Readers of the formats build on this and report errors with file and line.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace olp {

/// Parses a whole field as a number in the C locale ("-12.5", ".5", "1e3", "+2").
std::optional<double> parseDouble(std::string_view s);
/// Parses a whole field as a decimal integer.
std::optional<long> parseInt(std::string_view s);

/// Splits a line on white space.
std::vector<std::string> splitFields(std::string_view line);

/// Formats a number with the fewest digits that read back to the same double (at least %.6g
/// precision, never exponent-free garbage): 0.1 -> "0.1", 589 -> "589".
std::string formatNumber(double v);

/// A number with a fixed count of decimals, never "-0.0": formatFixed(-0.04, 1) = "0.0".
std::string formatFixed(double v, int decimals);

/// Parses a comma-separated list of numbers ("-90,24.4,-64.5"); nullopt if any is not one.
std::optional<std::vector<double>> parseNumberList(std::string_view s);

/// The largest magnitude a file's coordinates, sizes and joint values may have: a workcell
/// spans metres, and numbers far beyond (1e200 mm) break the geometry's arithmetic.
constexpr double kMaxMagnitude = 1e6;

/// A token as error messages quote it: at most kQuoteLength characters of it, then "...", so
/// that a megabyte-long word gives a one-line message (cut at a character's boundary).
constexpr size_t kQuoteLength = 80;
std::string clipped(std::string_view token);

/// The offset of the first byte of `text` that is not part of well-formed UTF-8 (an overlong
/// form, a surrogate, a stray continuation byte, a truncated sequence); nullopt if all is.
std::optional<size_t> invalidUtf8At(std::string_view text);

/// What is wrong with a line of a text file, or "" if nothing is: a NUL byte (which would cut
/// every message that quotes the line short) or bytes that are not UTF-8 ("a NUL byte at column
/// 3"). Every reader of text checks each line with it, comments included.
std::string lineProblem(std::string_view line);

/// A physical quantity's sane range, as kMaxMagnitude is for coordinates: every reader and
/// option checks its values against the one range stated here (docs/formats.md, "Ranges").
/// Beyond them the arithmetic breaks: a mass of 1e-310 kg divides to infinity, a joint speed
/// of 1e-9 deg/s takes longer than a double's seconds can count.
struct Range {
  double lo, hi;
  std::string_view unit;  ///< "kg", "s", "" for a pure number
  bool contains(double v) const { return v >= lo && v <= hi; }
};
namespace ranges {
inline constexpr Range kMass{1e-4, 1e4, "kg"};                 ///< OBJECT PHYSICS mass
inline constexpr Range kFriction{0, 10, ""};                   ///< OBJECT PHYSICS friction
inline constexpr Range kJointSpeed{0.1, 1e4, "deg/s or mm/s"};  ///< JOINTS vmax
inline constexpr Range kAccelTime{1e-3, 60, "s"};             ///< ACCELERATION high, low
inline constexpr Range kGripperTime{1e-3, 60, "s"};           ///< GRIPPER time
/// The sweep measures every pair within the clearance over the whole path, each to the sweep's
/// accuracy: its work grows with the clearance (pallet: 22,462 distance queries at 5 mm,
/// 473,743 at 50 mm), so the range ends where the check still answers in seconds.
inline constexpr Range kClearance{0, 50, "mm"};               ///< CHECKS clearance, --clearance
/// A shape's size (a box's sides, a cylinder's radius and height, a sphere's radius) and the
/// extent of a mesh's vertices about its origin. The sweep's motion bound grows with the size
/// of what the robot carries, and its samples with the bound: a workcell's parts span metres.
inline constexpr Range kShapeSize{0, 2000, "mm"};             ///< shape sizes, mesh vertices
inline constexpr Range kTolerance{1e-3, 100, "mm"};           ///< CHECKS tolerance
inline constexpr Range kGraspTolerance{0, 100, "mm"};         ///< CHECKS grasp_tolerance
inline constexpr Range kSettleDistance{0, 1e6, "mm"};         ///< CHECKS settle MM
inline constexpr Range kSettleAngle{0, 180, "deg"};           ///< CHECKS settle DEG
}  // namespace ranges
/// "expected a value in 0.1..10000 deg/s or mm/s": what a message says of a range.
std::string describe(const Range& range);

/// One record of a section: its fields, where it stands.
struct Record {
  std::string path;     ///< the file's name as messages give it
  std::string section;  ///< header of the section it belongs to, e.g. "OBJECT POSITIONS"
  int line = 0;
  std::vector<std::string> fields;

  size_t size() const { return fields.size(); }
  const std::string& operator[](size_t i) const { return fields[i]; }

  /// Throws InputError "FILE:LINE: SECTION: message".
  [[noreturn]] void fail(std::string_view message) const;
  /// Requires exactly n fields; `layout` names them: "n x y z rz ry rx".
  void expectFields(size_t n, std::string_view layout) const;
  /// Requires between lo and hi fields.
  void expectFields(size_t lo, size_t hi, std::string_view layout) const;
  /// Field i as a number; `what` names it in the error.
  double number(size_t i, std::string_view what) const;
  /// Field i as a number within +-kMaxMagnitude (a coordinate, a size, a joint value).
  double bounded(size_t i, std::string_view what) const;
  /// Field i as a number within `range` (a mass, a speed, a time, a tolerance).
  double inRange(size_t i, std::string_view what, const Range& range) const;
  /// Field i as a shape's size: positive, within ranges::kShapeSize.
  double shapeSize(size_t i, std::string_view what) const;
  /// Field i as an integer in [lo, hi].
  long integer(size_t i, std::string_view what, long lo, long hi) const;
};

/// A section: its header words (the name, "CAMERA"; an index where the header has one,
/// "CAMERA 3") and its records.
struct Section {
  std::string header;  ///< the whole header line, normalised to single spaces
  std::string name;    ///< the upper-case words
  std::optional<long> index;
  int line = 0;
  std::vector<Record> records;
};

/// A parsed keyword-section file. `path` is the name used in messages.
struct SectionFile {
  std::string path;
  std::vector<Section> sections;
  int last_line = 0;  ///< the number of the file's last line (where a missing section is missed)

  /// Throws InputError "FILE:LINE: message".
  [[noreturn]] void fail(int line, std::string_view message) const;
};

/// Parses text in the section grammar; `display_name` is the file name messages use.
/// `known` lists the section names of the file's kind ("OBJECT POSITIONS", "CAMERA"): a line of
/// upper-case words (and an index) is a header only when its words are one of them. In the
/// sections of `word_sections` a line of one upper-case word is a record (a model named `TINY`
/// under ROBOT NAME); any other line shaped like a header is an unknown section, and the error
/// names the nearest known one. Records before the first header are an error.
SectionFile parseSectionText(std::string_view text, std::string display_name,
                             const std::vector<std::string_view>& known,
                             const std::vector<std::string_view>& word_sections = {});

/// The name in `candidates` nearest to `word` by edit distance (ties: the first); "" if none.
std::string nearestName(std::string_view word, const std::vector<std::string_view>& candidates);

/// Reads a whole text file; throws InputError naming it if it cannot be read or is not a
/// regular file (a folder, a FIFO that would block, a device that never ends).
std::string readTextFile(const std::filesystem::path& path);

/// One output of a command: where it goes and what it holds.
struct OutputFile {
  std::filesystem::path path;
  std::string content;
};

/// Writes files whole or not at all, and a command's outputs all or none. A regular file (or a
/// new one) is written to a temporary file beside it, which then replaces it with the old
/// file's permissions; a symbolic link is written through, to its target; a device or a pipe
/// (`/dev/null`, `/dev/stdout`, a FIFO) is written straight into. Every temporary file is
/// written and every device opened before anything is replaced, so an output that cannot be
/// written (a missing folder) leaves all the others as they were. Throws InputError naming the
/// file that failed.
void writeFilesAtomically(const std::vector<OutputFile>& outputs);
/// writeFilesAtomically of one file.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace olp
