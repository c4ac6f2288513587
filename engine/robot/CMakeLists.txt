olp_library(olp_robot olp::robot
  SOURCES robot_model.cpp robot_file.cpp kinematics.cpp visual.cpp
  DEPS olp::core olp::geometry)
