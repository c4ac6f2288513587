#pragma once
// The vet report as one self-contained HTML page for people (docs/report.md): the verdict,
// the findings, grasps and placements, and pictures drawn as inline SVG from what the vet
// computed (its trace): the clearance curve the check measured, and a top and a side view of
// the cell at the worst moment of each finding, parts where physics let them rest. No scripts, fonts or anything fetched from elsewhere; the
// markup is XHTML-compatible (every element closed, all text escaped).

#include <string>
#include <string_view>

#include "engine/report/report.hpp"
#include "engine/vet/trace.hpp"

namespace olp {

struct HtmlSettings {
  /// Evenly spaced times at which the tool's path is drawn (the findings' moments and the
  /// segment boundaries are added to them).
  int samples = 400;
  /// Findings that get a pair of views, in time order; a pass gets one pair at t = 0.
  int max_views = 4;
  /// Markup put at the top of the page, under the verdict (the 3D view's section, see
  /// engine/viewer/viewer_assets.hpp); empty: none.
  std::string view;
};

/// The page for report `r` drawn from the same run's trace (vetProgramTraced): the curve is
/// the trace's, the bodies stand where trace.motion has them. Nothing is measured again.
std::string reportHtml(const Report& r, const vet::Trace& trace, const HtmlSettings& settings = {});

}  // namespace olp
