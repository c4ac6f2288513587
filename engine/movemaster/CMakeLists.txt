olp_library(olp_movemaster olp::movemaster
  SOURCES commands.cpp io.cpp reader.cpp run.cpp
  DEPS olp::robots olp::path olp::cell olp::report)
