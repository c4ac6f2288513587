// libFuzzer target: the `.olp` reader. Any input is a cell or an InputError; anything else
// (another exception, a crash, a sanitizer report) is a bug. Robot models are the built-in
// ones; mesh paths resolve in an empty folder, so the target reads nothing but its input.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/io/olp_file.hpp"
#include "robots/robots.hpp"

namespace {

const std::string& emptyFolder() {
  static const std::string dir = [] {
    auto p = std::filesystem::temp_directory_path() / "olp_fuzz_olp_empty";
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const olp::ModelLoader load = [](const std::string& name, const std::string&) {
    if (name.ends_with(".robot")) throw olp::InputError("the fuzz target reads no .robot files");
    return olp::robots::loadModel(name, {});
  };
  try {
    (void)olp::parseCell(text, "fuzz.olp", emptyFolder(), load);
  } catch (const olp::InputError&) {
  }
  return 0;
}
