find_package(assimp REQUIRED)

olp_library(olp_geometry olp::geometry
  SOURCES shape.cpp mesh.cpp byu.cpp primitive_fit.cpp
  DEPS olp::core)
# assimp stays behind mesh.hpp: only loadMeshFile sees it.
target_link_libraries(olp_geometry PRIVATE assimp::assimp)
