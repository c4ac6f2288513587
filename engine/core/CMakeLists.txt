olp_library(olp_core olp::core
  SOURCES error.cpp html_escape.cpp pose.cpp text.cpp
  DEPS Eigen3::Eigen fmt::fmt)
