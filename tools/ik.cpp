// olp ik: every inverse-kinematics solution for a controller position.

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "engine/core/text.hpp"
#include "robots/robots.hpp"
#include "tools/common.hpp"

namespace olp::cli {

Command addIk(CLI::App& parent) {
  struct Opts {
    std::string robot, pose;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "ik", "Inverse kinematics: every solution for a controller position X,Y,Z,P,R, each marked "
            "in or out of the joint ranges; exit 1 if none is in range");
  app->add_option("--robot", o->robot, "model name (RVM1) or a .robot file")->required();
  app->add_option("--pose", o->pose, "controller position X,Y,Z,P,R (mm, deg)")->required();
  app->add_flag("--json", o->json, "machine-readable output on standard output");
  return {app, [o]() {
            const RobotModel m = robots::loadModel(o->robot);
            const auto v = parseList(o->pose, "--pose", 5);
            const robots::ControllerPosition c{v[0], v[1], v[2], v[3], v[4]};
            const Pose X_0T = robots::toolPoseFromController(m, c, m.X_WT);
            const robots::IkResult ik = robots::solveIk(m, X_0T, m.X_WT);
            if (o->json) {
              nlohmann::json j;
              j["robot"] = m.name;
              j["pose"] = {{"x", c.x}, {"y", c.y}, {"z", c.z}, {"pitch", c.pitch}, {"roll", c.roll}};
              j["solutions"] = nlohmann::json::array();
              for (const auto& s : ik.solutions)
                j["solutions"].push_back({{"joints", std::vector<double>(s.q.data(), s.q.data() + s.q.size())},
                                          {"in_range", s.in_range},
                                          {"branch", s.branch}});
              if (!ik.unreachable.empty()) j["unreachable"] = ik.unreachable;
              std::cout << jsonText(j, 2) << "\n";
            } else {
              fmt::print("robot: {}\n", m.name);
              fmt::print("pose (X, Y, Z, P, R): {}\n", joinFixed(v, 1));
              if (ik.solutions.empty()) fmt::print("unreachable: {}\n", ik.unreachable);
              int k = 0;
              for (const auto& s : ik.solutions) {
                std::string why;
                if (!s.in_range) {
                  const int b = m.firstOutOfRange(s.q);
                  why = fmt::format(" ({} outside {}..{})", m.joints[static_cast<size_t>(b)].name,
                                    formatNumber(m.joints[static_cast<size_t>(b)].min),
                                    formatNumber(m.joints[static_cast<size_t>(b)].max));
                }
                fmt::print("{}  {:<18} {:<12} {}{}\n", ++k, s.branch,
                           s.in_range ? "in range" : "out of range", joinFixed(s.q, 4), why);
              }
            }
            return ik.anyInRange() ? kOk : kNegative;
          }};
}

}  // namespace olp::cli
