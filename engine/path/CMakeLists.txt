olp_library(olp_path olp::path
  SOURCES path.cpp line.cpp motion.cpp
  DEPS olp::robot olp::cell)
