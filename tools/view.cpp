// The 3D view's scene for `vet --html` and `path --html`.

#include <fmt/format.h>

#include "engine/path/motion.hpp"
#include "engine/path/path.hpp"
#include "engine/physics/physics.hpp"
#include "engine/scene/scene.hpp"
#include "tools/common.hpp"

namespace olp::cli {

nlohmann::json sceneFor(const Cell& cell, const Program& prog, const Report* report,
                        const std::string& cell_name, const std::string& program_name) {
  Motion motion(cell, prog, Path::build(cell.robots.at(0).model, prog));
  // Where the released parts came to rest, as the vet found it: the same settling run.
  if (report && report->physics)
    physics::simulate(motion, cell.checks.settle_mm, cell.checks.settle_deg);
  scene::SceneOptions o;
  o.report = report;
  o.cell_name = cell_name;
  o.program_name = program_name;
  return scene::sceneDocument(cell, motion, o);
}

}  // namespace olp::cli
