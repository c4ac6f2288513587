olp_library(olp_report olp::report
  SOURCES report.cpp expect.cpp
  DEPS olp::core nlohmann_json::nlohmann_json)

# The HTML report draws what a vet run computed (its trace) with the collision model's shapes;
# olp::report itself stays free of them.
olp_library(olp_report_html olp::report_html
  SOURCES html.cpp
  DEPS olp::report olp::vet olp::collision fmt::fmt)
