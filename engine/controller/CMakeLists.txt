olp_library(olp_controller olp::controller
  SOURCES twin.cpp
  DEPS olp::movemaster)
