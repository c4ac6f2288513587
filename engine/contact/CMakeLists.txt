# Expected contact (expected.hpp): the one rule of which pairs may touch when. Below both
# physics (the hand passing through the part it approaches or leaves) and the vetter.
olp_library(olp_contact olp::contact
  SOURCES expected.cpp
  DEPS olp::path olp::collision)
