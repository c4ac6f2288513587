// libFuzzer target: the `.robot` reader (mesh paths are only named, not read).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/robot/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)olp::parseRobotModel(text, "fuzz.robot", "");
  } catch (const olp::InputError&) {
  }
  return 0;
}
