olp_library(olp_report olp::report
  SOURCES report.cpp expect.cpp
  DEPS olp::core nlohmann_json::nlohmann_json)

# The HTML report draws the cell in motion, so it needs the path and the collision world;
# olp::report itself stays free of them.
olp_library(olp_report_html olp::report_html
  SOURCES html.cpp
  DEPS olp::report olp::path olp::collision fmt::fmt)
