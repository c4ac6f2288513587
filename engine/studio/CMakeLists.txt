olp_library(olp_studio olp::studio
  SOURCES studio.cpp commands.cpp
  DEPS olp::robots olp::io olp::vet olp::movemaster)
