#include "engine/viewer/viewer_assets.hpp"

#include <fmt/format.h>

#include "engine/core/html_escape.hpp"
#include "engine/core/text.hpp"
#include "engine/report/report.hpp"

namespace olp::scene {

extern const std::string_view kViewerBundle;  // viewer_bundle.cpp, generated from web/

namespace {

// JSON text safe inside a <script> element and a CDATA section: '<', '>' and '&' occur only
// within strings there, where their \u escapes mean the same.
std::string scriptJson(const nlohmann::json& j) {
  const std::string s = jsonText(j);
  std::string out;
  out.reserve(s.size() + 64);
  for (char c : s) {
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else out += c;
  }
  return out;
}

std::string cdataScript(std::string_view body) {
  std::string o = "<script>//<![CDATA[\n";
  o += body;
  o += "\n//]]></script>\n";
  return o;
}

constexpr const char* kPathStyle = R"(
body { font-family: sans-serif; margin: 1.5em; color: #222; background: #fff; max-width: 1100px; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.15em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
.files { color: #555; margin-top: 0; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; }
th { background: #f0f0f0; }
)";

}  // namespace

std::string_view viewerBundle() { return kViewerBundle; }

std::string viewerScripts(const nlohmann::json& scene) {
  std::string o = cdataScript("window.olpScene = " + scriptJson(scene) + ";");
  o += cdataScript(kViewerBundle);
  return o;
}

std::string viewerSection(const nlohmann::json& scene) {
  std::string o = "<section id=\"olp-view-section\">\n<h2>3D view</h2>\n";
  o += "<p class=\"note\">Drag to turn the cell, right-drag to pan, wheel to zoom; keys 1-6 "
       "the cell's cameras, 0 the whole cell, space play / pause, arrows step, b w f s c the "
       "render modes. Click a finding to see its worst moment; point at a body to name it.</p>\n";
  o += "<div id=\"olp-view\"><noscript><p>The 3D view needs scripts; the pictures below show "
       "the cell.</p></noscript></div>\n";
  o += viewerScripts(scene);
  o += "</section>\n";
  return o;
}

std::string pathPage(const nlohmann::json& scene, const std::string& title) {
  std::string o = "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n";
  o += "<head>\n<meta charset=\"utf-8\"/>\n<title>" + htmlEscape(title) + "</title>\n";
  o += std::string("<style>") + kPathStyle + "</style>\n</head>\n<body>\n";
  o += "<h1>Timed path</h1>\n";
  const double T = scene.at("timeline").at("duration").get<double>();
  o += fmt::format(
      "<p class=\"files\">program <b>{}</b> in cell <b>{}</b>; cycle time {} s; not vetted "
      "(olp vet checks it)</p>\n",
      htmlEscape(scene.value("program_file", "")), htmlEscape(scene.value("cell_file", "")),
      formatFixed(T, 2));
  o += viewerSection(scene);
  o += "<h2>Segments</h2>\n<table id=\"segments\">\n<thead><tr><th>segment</th><th>points</th>"
       "<th>start (s)</th><th>end (s)</th></tr></thead>\n<tbody>\n";
  for (const auto& s : scene.at("program").at("segments"))
    o += fmt::format("<tr><td>{}</td><td>{} &#8594; {}</td><td>{}</td><td>{}</td></tr>\n",
                     s.at("index").get<int>(), s.at("from_point").get<int>(),
                     s.at("to_point").get<int>(), formatFixed(s.at("t_start").get<double>(), 3),
                     formatFixed(s.at("t_end").get<double>(), 3));
  o += "</tbody>\n</table>\n</body>\n</html>\n";
  return o;
}

}  // namespace olp::scene
