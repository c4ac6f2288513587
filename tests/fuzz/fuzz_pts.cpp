// libFuzzer target: the `.pts` reader, and its writer on what it read: a program read back
// from its own text is the same program.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/io/pts_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  olp::Program p;
  try {
    p = olp::parseProgram(text, "fuzz.pts");
  } catch (const olp::InputError&) {
    return 0;
  }
  const olp::Program q = olp::parseProgram(olp::writeProgram(p), "fuzz.pts");
  if (q.points.size() != p.points.size() || q.held != p.held) std::abort();
  for (size_t i = 0; i < p.points.size(); ++i)
    if (q.points[i].joints != p.points[i].joints || q.points[i].grip != p.points[i].grip ||
        q.points[i].speed != p.points[i].speed || q.points[i].interp != p.points[i].interp)
      std::abort();
  return 0;
}
