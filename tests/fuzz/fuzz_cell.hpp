#pragma once
// What the Movemaster fuzz targets share: the bundled pick-and-place cell they run programs
// in, and the bound on the commands a run takes, which keeps one input fast.

#include <string>

#include "engine/io/olp_file.hpp"
#include "robots/robots.hpp"

namespace olp::fuzz {

inline const Cell& pickPlaceCell() {
  static const Cell cell = loadCell(
      OLP_SOURCE_DIR "/scenes/pick-place/pick-place.olp",
      [](const std::string& name, const std::string&) { return robots::loadModel(name, {}); });
  return cell;
}

/// Commands a run (or one command of the twin) takes before it is a runaway.
inline constexpr long kMaxSteps = 2000;

}  // namespace olp::fuzz
