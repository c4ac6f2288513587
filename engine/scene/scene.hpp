#pragma once
// The scene document: everything the 3D view draws, as JSON (format "olp-scene", version 1;
// docs/view.md). The bodies of the cell with their shapes, materials and draw modes, the
// cell's cameras and lights, and a timeline of poses computed here by the engine: the view
// only plays them back. For a vet report it also carries the findings and the clearance
// curve.

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/cell/cell.hpp"
#include "engine/path/motion.hpp"
#include "engine/report/report.hpp"
#include "engine/vet/trace.hpp"

namespace olp::scene {

struct SceneOptions {
  /// Frames a second of the timeline (at least 30 for smooth playback); every finding's
  /// worst moment, every grasp and release and the end of the cycle are frames too.
  double fps = 30;
  /// The vet report whose findings, verdict and settings the view shows; null: a path alone.
  const Report* report = nullptr;
  /// The clearance curve under the scrubber (the vet trace's); null or empty: none.
  const std::vector<vet::CurveSample>* curve = nullptr;
  /// The curve is thinned to about this many samples: of each run of samples in one of as
  /// many equal stretches of time, the one with the smallest distance.
  int curve_samples = 2000;
  std::string cell_name, program_name;  ///< as the page names them
};

/// The scene document of `motion` (in `cell`; the motion's cell) over its whole cycle.
/// Motion::stateAt gives every pose, so a motion whose rest poses physics has set (the vet
/// trace's) shows the released parts where they settled. Throws InputError for a mesh file that cannot be read.
nlohmann::json sceneDocument(const Cell& cell, const Motion& motion, const SceneOptions& options);

/// The scene document of the cell at one moment, `state` (robot joints and gripper, objects
/// where they stand): the bodies posed there, a timeline of that one frame (duration 0), no
/// program, findings or curve. The studio draws the cell from it and moves the bodies live.
nlohmann::json stateDocument(const Cell& cell, const State& state, const SceneOptions& options);

/// The frame times of the timeline: 0, 1/fps, 2/fps ... the cycle time, plus `extra`
/// moments (clamped into the cycle), sorted, without duplicates (closer than 1 us).
std::vector<double> frameTimes(double cycle_time, double fps, std::vector<double> extra);

/// `bytes` in base64 (RFC 4648, with padding).
std::string base64(const void* bytes, size_t size);
/// The bytes of base64 text; throws std::invalid_argument for text that is not base64.
std::vector<unsigned char> unbase64(const std::string& text);

}  // namespace olp::scene
