olp_library(olp_geometry olp::geometry
  SOURCES shape.cpp
  DEPS olp::core)
