olp_library(olp_report olp::report
  SOURCES report.cpp
  DEPS olp::core nlohmann_json::nlohmann_json)
