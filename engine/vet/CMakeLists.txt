# Expected contact (expected.hpp): the one rule of which pairs may touch when. Its own target,
# since physics asks it too and the vetter builds on physics.
olp_library(olp_expected olp::expected
  SOURCES expected.cpp
  DEPS olp::path olp::collision)

olp_library(olp_vet olp::vet
  SOURCES bounds.cpp sweep.cpp vet.cpp
  DEPS olp::path olp::collision olp::physics olp::report olp::expected)
