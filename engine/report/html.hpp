#pragma once
// The vet report as one self-contained HTML page for people (issue 6): the verdict, the
// findings, grasps and placements, and pictures drawn here from the cell's geometry as inline
// SVG: the minimum clearance over the whole program, and a top and a side view of the cell at
// the worst moment of each finding. No scripts, fonts or anything fetched from elsewhere; the
// markup is XHTML-compatible (every element closed, all text escaped).

#include <string>
#include <string_view>

#include "engine/cell/cell.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"

namespace olp {

struct HtmlSettings {
  /// Evenly spaced times at which the clearance curve and the tool path are measured (the
  /// findings' moments and the segment boundaries are added to them).
  int samples = 400;
  /// Findings that get a pair of views, in time order; a pass gets one pair at t = 0.
  int max_views = 4;
  /// Markup put at the top of the page, under the verdict (the 3D view's section, see
  /// engine/scene/viewer_assets.hpp); empty: none.
  std::string view;
};

/// The page for report `r`, the outcome of vetting `program` in `cell` (robot 1 runs it).
/// Distances for the curve are measured again with the collision world, among the pairs the
/// report lists in pair_minima whose closest approach was not expected and the findings'
/// pairs. Throws InputError for geometry it cannot read, as the collision world does.
std::string reportHtml(const Report& r, const Cell& cell, const Program& program,
                       const HtmlSettings& settings = {});

/// `s` with & < > " ' replaced by their character references.
std::string htmlEscape(std::string_view s);

}  // namespace olp
