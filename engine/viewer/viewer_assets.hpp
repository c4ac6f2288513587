#pragma once
// The 3D viewer as the olp binary carries it: the bundled script (web/, three.js included)
// and the HTML that embeds it with a scene document, self-contained (nothing fetched).

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace olp::scene {

/// The viewer bundle: defines the global `OlpViewer` (createView, View, Timeline) and, on a
/// page with `window.olpScene` and an element `#olp-view`, starts the view there and sets the
/// test hook `window.olpView`. ASCII; contains no "</script" nor "]]>".
std::string_view viewerBundle();

/// `<script>` elements that define `window.olpScene` as `scene` and run the bundle, the
/// contents in CDATA sections so that the page stays well-formed markup.
std::string viewerScripts(const nlohmann::json& scene);

/// The view's section of a page: a heading, the element the view draws in (with a note for
/// browsers without scripts or WebGL), then viewerScripts(scene).
std::string viewerSection(const nlohmann::json& scene);

/// A whole page for a timed path that was not vetted: the view, the program's segments.
/// `title` names it ("olp path: PROG in CELL").
std::string pathPage(const nlohmann::json& scene, const std::string& title);

}  // namespace olp::scene
