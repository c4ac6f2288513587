#pragma once
// Vetting a program before download (docs/vetting.md): the continuous collision and clearance
// check along the whole path, joint ranges along the spline, reachability of the points,
// grasps, and the report.

#include <string>
#include <string_view>

#include "engine/cell/cell.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"
#include "engine/vet/settings.hpp"
#include "engine/vet/trace.hpp"

namespace olp::vet {

/// vetProgramTraced(...).report: the report alone.
Report vetProgram(const Cell& cell, const Program& program, const VetSettings& settings,
                  const std::string& cell_name, const std::string& program_name);

/// Sets the clearance of one vet (`olp vet --clearance`, the studio's vet) in place of the
/// cell's: a distance in the cell's own range (ranges::kClearance). Throws InputError
/// "WHAT: expected a value in 0..50 mm, got V" for any other value (NaN, infinite too).
void overrideClearance(VetSettings& settings, double mm, std::string_view what);

}  // namespace olp::vet
