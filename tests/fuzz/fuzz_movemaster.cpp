// libFuzzer target: the Movemaster reader, and the controller's run of what it read. Any input
// is a program or an InputError, and any program runs in the bundled pick-and-place cell to its
// end, to a stop (a controller error, a runaway) or to an InputError (a program that makes no
// move); another exception, a crash, a sanitizer report or a hang is a bug. The run's bounds
// are kept small so that one input stays fast: a loop is a runaway after 2000 commands or
// 600 s of robot time.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/core/error.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/movemaster/run.hpp"
#include "fuzz_cell.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  olp::movemaster::MovemasterProgram prog;
  try {
    prog = olp::movemaster::parseMovemaster(text, "fuzz.mvm");
  } catch (const olp::InputError&) {
    return 0;
  }
  olp::movemaster::RunSettings bounds;
  bounds.max_steps = olp::fuzz::kMaxSteps;
  bounds.max_time = 600;
  try {
    (void)olp::movemaster::runProgram(prog, olp::fuzz::pickPlaceCell(), bounds);
  } catch (const olp::InputError&) {  // a program that makes no move, as `olp vet` says
  }
  return 0;
}
