// The 3D view's scene for `vet --html` and `path --html`.

#include "engine/path/motion.hpp"
#include "engine/path/path.hpp"
#include "engine/scene/scene.hpp"
#include "tools/view.hpp"

namespace olp::cli {

nlohmann::json sceneFor(const Cell& cell, const vet::VetResult& vet, const std::string& cell_name,
                        const std::string& program_name) {
  scene::SceneOptions o;
  o.report = &vet.report;
  o.curve = &vet.trace.curve;
  o.cell_name = cell_name;
  o.program_name = program_name;
  return scene::sceneDocument(cell, vet.trace.motion, o);
}

nlohmann::json sceneFor(const Cell& cell, const Program& prog, const std::string& cell_name,
                        const std::string& program_name) {
  const Motion motion(cell, prog, Path::build(cell.robots.at(0), prog));
  scene::SceneOptions o;
  o.cell_name = cell_name;
  o.program_name = program_name;
  return scene::sceneDocument(cell, motion, o);
}

}  // namespace olp::cli
