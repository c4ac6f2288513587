#include "engine/robot/robot_model.hpp"

#include <algorithm>
#include <cctype>

namespace olp {

int RobotModel::firstOutOfRange(const JointVector& q, double tol) const {
  for (int i = 0; i < dof() && i < q.size(); ++i)
    if (q[i] < joints[i].min - tol || q[i] > joints[i].max + tol) return i;
  return -1;
}

JointVector RobotModel::zeroInRange() const {
  JointVector q = JointVector::Zero(dof());
  for (int j = 0; j < dof(); ++j)
    q[j] = std::clamp(0.0, joints[static_cast<size_t>(j)].min, joints[static_cast<size_t>(j)].max);
  return q;
}

bool RobotModel::inRange(const JointVector& q, double tol) const {
  return q.size() == dof() && firstOutOfRange(q, tol) < 0;
}

std::string RobotModel::bodyName(const LinkGeometry& link) const {
  std::string s = name + "." + link.name;
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace olp
