#include "robots/robots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <limits>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "robots/registry.hpp"

namespace olp::robots {
namespace detail {
extern const std::pair<std::string_view, std::string_view> kBuiltinModels[];
extern const int kBuiltinModelCount;
extern const std::pair<std::string_view, std::string_view> kBuiltinAssets[];
extern const int kBuiltinAssetCount;
}  // namespace detail

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

[[noreturn]] void noCode(const RobotModel& m, std::string_view what) {
  throw InputError(m.source, m.ik_line,
                   m.ik.empty() ? fmt::format("model {} has no {} (it names no IK)", m.name, what)
                                : fmt::format("model {} has no {} (IK '{}' is not one olp knows)",
                                              m.name, what, m.ik));
}
// The model with the code the library has for it. A model without IK has none (forward
// kinematics only); one that names an IK the library lacks, or whose joints that IK cannot
// drive, is refused where its file says so.
RobotModel withCode(RobotModel m) {
  if (m.ik.empty()) return m;
  const ModelCode* code = findModelCode(m.ik);
  if (!code) {
    std::string known;
    for (std::string_view n : registeredModelCodes())
      known += (known.empty() ? "" : ", ") + std::string(n);
    throw InputError(m.source, m.ik_line,
                     fmt::format("IK: '{}' is not an inverse kinematics olp knows ({})", m.ik,
                                 known));
  }
  code->check_structure(m);
  m.cartesian = code->cartesian();
  return m;
}

// The code of model `m`, or an InputError saying it has no `what`.
const ModelCode& codeOf(const RobotModel& m, std::string_view what) {
  const ModelCode* code = m.ik.empty() ? nullptr : findModelCode(m.ik);
  if (!code) noCode(m, what);
  return *code;
}
}  // namespace

std::vector<std::string> builtinModelNames() {
  std::vector<std::string> names;
  for (int i = 0; i < detail::kBuiltinModelCount; ++i)
    names.emplace_back(detail::kBuiltinModels[i].first);
  return names;
}

RobotModel loadModel(std::string_view name_or_path,
                     const std::vector<std::filesystem::path>& search_dirs) {
  namespace fs = std::filesystem;
  const std::string arg(name_or_path);
  if (arg.size() > 6 && arg.ends_with(".robot")) return withCode(loadRobotModel(arg));
  const std::string name = lower(arg);
  for (const fs::path& dir : search_dirs) {
    const fs::path p = dir / (name + ".robot");
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return withCode(loadRobotModel(p.string()));
  }
  for (int i = 0; i < detail::kBuiltinModelCount; ++i) {
    if (detail::kBuiltinModels[i].first == name) {
      const std::string display = fmt::format("robots/{0}/{0}.robot", name);
      // Its assets are compiled in too, under their paths from the project's root.
      auto assets = [](const std::string& path) -> std::optional<std::string> {
        for (int a = 0; a < detail::kBuiltinAssetCount; ++a)
          if (detail::kBuiltinAssets[a].first == path)
            return std::string(detail::kBuiltinAssets[a].second);
        return std::nullopt;
      };
      return withCode(parseRobotModel(detail::kBuiltinModels[i].second, display,
                                      fmt::format("robots/{}", name), assets));
    }
  }
  std::string known;
  for (const auto& n : builtinModelNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(fmt::format("unknown robot model '{}' (known: {}; or give a .robot file)", arg,
                               known));
}

bool IkResult::anyInRange() const {
  return std::any_of(solutions.begin(), solutions.end(),
                     [](const IkSolution& s) { return s.in_range; });
}

const IkSolution* IkResult::nearestInRange(const JointVector& q) const {
  const IkSolution* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const IkSolution& s : solutions) {
    if (!s.in_range || s.q.size() != q.size()) continue;
    const double d = (s.q - q).squaredNorm();
    if (d < best_d) best_d = d, best = &s;
  }
  return best;
}

IkResult solveIk(const RobotModel& m, const Pose& X_0T, const Pose& X_WT, const JointVector* q_hint) {
  IkResult r = codeOf(m, "inverse kinematics").solve_ik(m, X_0T, X_WT, q_hint);
  // Joint values that are not finite (a pose of 1e308) are never a solution.
  std::erase_if(r.solutions, [](const IkSolution& s) { return !s.q.allFinite(); });
  if (r.solutions.empty() && r.unreachable.empty())
    r.unreachable = "no finite joint values reach the pose";
  return r;
}

ControllerPosition controllerPosition(const RobotModel& m, const JointVector& q, const Pose& X_WT) {
  return codeOf(m, "controller coordinates").controller_position(m, q, X_WT);
}

Pose toolPoseFromController(const RobotModel& m, const ControllerPosition& p, const Pose& X_WT) {
  return codeOf(m, "controller coordinates").tool_pose_from_controller(m, p, X_WT);
}

std::string exportProgram(const RobotInstance& robot, const Program& p, const std::string& dialect,
                          const ExportOptions& o) {
  const RobotModel& m = robot.model;
  if (std::find(m.dialects.begin(), m.dialects.end(), dialect) == m.dialects.end()) {
    std::string known;
    for (const auto& d : m.dialects) known += (known.empty() ? "" : ", ") + d;
    throw InputError(m.source, m.dialects_line,
                     fmt::format("model {} has no dialect '{}' (it has: {})", m.name,
                                 clipped(dialect), known.empty() ? "none" : known));
  }
  return codeOf(m, "device-code writer").write_dialect(robot, p, dialect, o);
}

}  // namespace olp::robots
