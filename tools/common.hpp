#pragma once
// What the subcommands share: exit codes, argument parsing, output helpers.

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/robot/robot_model.hpp"

namespace olp::cli {

enum Exit : int { kOk = 0, kNegative = 1, kBadInput = 2, kInternal = 3 };

/// A subcommand's action; it returns the exit status. Errors are thrown (InputError -> 2).
using Action = std::function<int()>;

/// Registers a subcommand: `setup` adds its options, returns the action to run.
struct Command {
  CLI::App* app = nullptr;
  Action run;
};

Command addFk(CLI::App& app);
Command addIk(CLI::App& app);

/// Parses "a,b,c" into n numbers (n = 0: any count); `what` names the option in errors.
std::vector<double> parseList(const std::string& s, const std::string& what, size_t n = 0);

/// Joint values for a model from "J1,J2,...": exactly dof values.
JointVector parseJoints(const std::string& s, const RobotModel& m);

/// "0.0, 589.0, 300.0" with `decimals` decimals.
std::string joinFixed(const std::vector<double>& v, int decimals);
std::string joinFixed(const JointVector& v, int decimals);

nlohmann::json poseJson(const Pose& X);

}  // namespace olp::cli
