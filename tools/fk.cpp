// olp fk: the tool pose for a set of joint values.

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/robot/kinematics.hpp"
#include "robots/robots.hpp"
#include "tools/common.hpp"

namespace olp::cli {

Command addFk(CLI::App& parent) {
  struct Opts {
    std::string robot, joints;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "fk", "Forward kinematics: the tool pose for joint values, as the controller's X Y Z P R "
            "and as the 4x4 pose of the tool in the robot's base frame");
  app->add_option("--robot", o->robot, "model name (RVM1) or a .robot file")->required();
  app->add_option("--joints", o->joints, "joint values J1,J2,... in degrees (mm for sliding joints)")
      ->required();
  app->add_flag("--json", o->json, "machine-readable output on standard output");
  return {app, [o]() {
            const RobotModel m = robots::loadModel(o->robot);
            const JointVector q = parseJoints(o->joints, m);
            const Pose X_0T = toolPose(m, q);
            const auto c = robots::controllerPosition(m, q, m.X_WT);
            if (!X_0T.matrix().allFinite() ||
                !std::isfinite(c.x + c.y + c.z + c.pitch + c.roll))
              throw InputError(fmt::format("--joints: {} give no finite tool pose", o->joints));
            const int bad = m.firstOutOfRange(q);
            if (o->json) {
              nlohmann::json j;
              j["robot"] = m.name;
              j["joints"] = std::vector<double>(q.data(), q.data() + q.size());
              j["in_range"] = bad < 0;
              j["controller"] = {{"x", c.x}, {"y", c.y}, {"z", c.z}, {"pitch", c.pitch},
                                 {"roll", c.roll}};
              j["tool_pose"] = poseJson(X_0T);
              std::cout << jsonText(j, 2) << "\n";
            } else {
              fmt::print("robot: {}\n", m.name);
              fmt::print("joints: {}\n", joinFixed(q, 1));
              fmt::print("controller position (X, Y, Z, P, R): {}\n",
                         joinFixed(std::vector<double>{c.x, c.y, c.z, c.pitch, c.roll}, 1));
              fmt::print("tool pose in the base frame:\n");
              for (int r = 0; r < 4; ++r) {
                fmt::print(" ");
                for (int k = 0; k < 4; ++k) fmt::print(" {:>10}", formatFixed(X_0T.matrix()(r, k), 4));
                fmt::print("\n");
              }
            }
            if (bad >= 0) {
              const Joint& jt = m.joints[static_cast<size_t>(bad)];
              fmt::print(stderr, "olp: note: joint {} ({}) = {} is outside its range {}..{}\n",
                         bad + 1, jt.name, formatNumber(q[bad]), formatNumber(jt.min),
                         formatNumber(jt.max));
            }
            return kOk;
          }};
}

}  // namespace olp::cli
