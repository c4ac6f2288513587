// olp_engine_poses CELL PROGRAM [--physics] T...: the engine's pose of every body at each
// time T, as JSON, for the browser tests to compare with what the 3D view draws. The program
// is a .pts or a Movemaster program (run as the controller runs it, up to where it stops, as
// `olp vet` runs it for a cell without devices). Robot link
// pieces by forward kinematics of the timed path's joints (Path::q, Path::grip), objects as
// Motion places them (after settling when --physics is given, falls included, as `olp vet`
// does).
//   {"bodies": [names], "poses": [{"t": T, "pose": {name: [16 numbers, row-major]}}]}
// olp_engine_poses --frames: Shape::X_GF of a box, a cylinder, a sphere and a mesh, each with
// its shape as the scene document writes it, for the test of the view's twin (frames.js):
//   [{"shape": {...}, "X_GF": [16 numbers, row-major] or null for a mesh}]

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/geometry/shape.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/motion.hpp"
#include "engine/physics/physics.hpp"
#include "engine/robot/kinematics.hpp"
#include "robots/robots.hpp"

namespace {

std::vector<double> rowMajor(const olp::Pose& X) {
  std::vector<double> m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m.push_back(X.matrix()(i, j));
  return m;
}

int printFrames() {
  using namespace olp;
  using nlohmann::json;
  const std::vector<std::pair<Shape, json>> shapes = {
      {Shape::makeBox(30, 60, 40), {{"type", "box"}, {"size", {30.0, 60.0, 40.0}}}},
      {Shape::makeBox(12.5, 7, 0.25), {{"type", "box"}, {"size", {12.5, 7.0, 0.25}}}},
      {Shape::makeCylinder(20, 50), {{"type", "cylinder"}, {"radius", 20.0}, {"height", 50.0}}},
      {Shape::makeSphere(10), {{"type", "sphere"}, {"radius", 10.0}}},
      {Shape::makeMesh("part.byu"), {{"type", "mesh"}}}};
  json out = json::array();
  for (const auto& [shape, doc] : shapes) {
    json frame;
    try {
      frame = rowMajor(shape.X_GF());
    } catch (const std::logic_error&) {
      frame = nullptr;  // a mesh has no centred frame
    }
    out.push_back({{"shape", doc}, {"X_GF", frame}});
  }
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace olp;
  if (argc == 2 && std::string(argv[1]) == "--frames") return printFrames();
  if (argc < 4) {
    std::cerr << "usage: olp_engine_poses CELL PROGRAM [--physics] T...\n";
    return 2;
  }
  try {
    const Cell cell = loadCell(argv[1], [](const std::string& name, const std::string& dir) {
      return robots::loadModel(name, {std::filesystem::path(dir)});
    });
    const std::string program_path = argv[2];
    Program prog = movemaster::isMovemasterFile(program_path, readTextFile(program_path))
                       ? movemaster::loadAndRun(program_path, cell)
                       : loadProgram(program_path);
    checkProgramForCell(prog, cell);
    const RobotInstance& r = cell.robots.at(0);
    const Path path = Path::build(r.model, prog);
    Motion motion(cell, prog, path);
    std::vector<double> times;
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--physics") {
        const physics::Outcome o = physics::simulate(motion, cell.checks.settle_mm, cell.checks.settle_deg);
        physics::applyRestPoses(o, motion);
        physics::applyTracks(o, motion);
      } else {
        times.push_back(std::stod(a));
      }
    }
    const auto rows = rowMajor;
    nlohmann::json out;
    out["bodies"] = nlohmann::json::array();
    for (const LinkGeometry& g : r.model.links) out["bodies"].push_back(r.model.bodyName(g));
    for (const Object& o : cell.objects) out["bodies"].push_back(o.name);
    if (cell.floor_z) out["bodies"].push_back("floor");
    out["poses"] = nlohmann::json::array();
    for (double t : times) {
      const FkFrames fk = forwardKinematics(r.model, path.q(t), r.X_SB, r.X_WT);
      nlohmann::json pose;
      for (const LinkGeometry& g : r.model.links)
        pose[r.model.bodyName(g)] = rows(geometryPose(g, fk, path.grip(t)));
      for (size_t i = 0; i < cell.objects.size(); ++i)
        pose[cell.objects[i].name] = rows(motion.objectPose(static_cast<int>(i), t));
      out["poses"].push_back({{"t", t}, {"pose", pose}});
    }
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "olp_engine_poses: " << e.what() << "\n";
    return 2;
  }
}
