olp_library(olp_report olp::report
  SOURCES report.cpp expect.cpp
  DEPS olp::core nlohmann_json::nlohmann_json)
