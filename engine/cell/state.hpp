#pragma once
// The state of a cell at one moment: everything that varies while a program runs, computed
// from the immutable Cell and Path (Model/Data split).

#include <vector>

#include "engine/core/pose.hpp"
#include "engine/robot/kinematics.hpp"

namespace olp {

struct RobotState {
  JointVector q;      ///< joint values (deg or mm)
  double grip = 0;    ///< gripper opening (mm)
  FkFrames frames;    ///< every link frame and the tool in {S}
};

struct State {
  double t = 0;                   ///< s
  std::vector<RobotState> robots; ///< one per cell robot
  std::vector<Pose> X_SO;         ///< every object's pose in {S}
  std::vector<bool> held;         ///< whether each object is in the hand
};

}  // namespace olp
