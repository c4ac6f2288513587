# Pictures of a vet run: the 3D view's scene document (scene.cpp) and the HTML report
# (html.cpp), both drawn from what the vet computed (its trace) with the collision model's
# shapes.
olp_library(olp_scene olp::scene
  SOURCES scene.cpp html.cpp chart.cpp
  DEPS olp::path olp::report olp::vet olp::collision nlohmann_json::nlohmann_json fmt::fmt)
