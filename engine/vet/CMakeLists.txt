# The vetter: a pipeline (vet.cpp) of stages over one context (stages.hpp), a file a stage.
olp_library(olp_vet olp::vet
  SOURCES bounds.cpp controller.cpp sweep.cpp vet.cpp workers.cpp context.cpp placements.cpp
          points.cpp sweep_path.cpp events.cpp grasps.cpp
  DEPS olp::path olp::collision olp::physics olp::report olp::contact)
