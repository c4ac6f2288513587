olp_library(olp_io olp::io
  SOURCES olp_file.cpp pts_file.cpp
  DEPS olp::cell olp::geometry)
