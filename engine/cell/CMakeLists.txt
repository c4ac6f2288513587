olp_library(olp_cell olp::cell
  SOURCES cell.cpp
  DEPS olp::robot olp::geometry olp::devices)
