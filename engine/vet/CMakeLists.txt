olp_library(olp_vet olp::vet
  SOURCES bounds.cpp controller.cpp sweep.cpp vet.cpp
  DEPS olp::path olp::collision olp::physics olp::report)
