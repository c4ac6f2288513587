// libFuzzer target: the BYU reader, and its writer on what it read: the parts read back from
// their own text have the same vertices and triangles.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/geometry/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  olp::MeshParts m;
  try {
    m = olp::parseByu(text, "fuzz.byu");
  } catch (const olp::InputError&) {
    return 0;
  }
  const olp::MeshParts back = olp::parseByu(olp::writeByu(m), "fuzz.byu");
  if (back.parts.size() != m.parts.size()) std::abort();
  for (size_t p = 0; p < m.parts.size(); ++p)
    if (back.parts[p].vertices != m.parts[p].vertices ||
        back.parts[p].triangles != m.parts[p].triangles)
      std::abort();
  return 0;
}
