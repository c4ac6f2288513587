// libFuzzer target: the controller twin's line parser and what it runs. The input is cut into
// lines at CR and LF, as the twin reads its pseudo-terminal, and each line goes to one twin of
// the bundled pick-and-place cell's controller. Whatever is on the line, the twin answers or
// raises its error state and never throws; an answer holds no line end (it would split into
// two answers) and ER answers 0, 1 or 2. A crash, a sanitizer report or a hang is a bug. Each
// command is bounded to 2000 steps so that one input stays fast.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "engine/controller/twin.hpp"
#include "fuzz_cell.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  olp::controller::Twin twin(olp::fuzz::pickPlaceCell(), {}, olp::fuzz::kMaxSteps);
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find_first_of("\r\n", start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    const olp::controller::LineResult r = twin.receive(line);
    for (const std::string& a : r.answers)
      if (a.find_first_of("\r\n") != std::string::npos) std::abort();
    const int mode = static_cast<int>(twin.errorMode());
    if (mode < 0 || mode > 2) std::abort();
  }
  return 0;
}
