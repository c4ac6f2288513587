// olp info: what a cell holds.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"
#include "tools/common.hpp"

namespace olp::cli {

namespace {
std::string poseText(const Pose& X) {
  const XyzRzyx p = xyzRzyxFromPose(X);
  return fmt::format("x {} y {} z {}  rz {} ry {} rx {}", formatFixed(p.x, 1), formatFixed(p.y, 1),
                     formatFixed(p.z, 1), formatFixed(p.r.rz, 1), formatFixed(p.r.ry, 1),
                     formatFixed(p.r.rx, 1));
}
// kg: the mass a free object settles with (given, or from its volume); none for a fixed one,
// which never moves. The volume is physics' own: a mesh's taken whole, whichever way it faces.
std::optional<double> massOf(const Object& ob) {
  if (ob.physics.fixed) return std::nullopt;
  const TriangleMesh mesh =
      ob.shape.kind == Shape::Kind::Mesh ? shapeMesh(ob.shape) : TriangleMesh{};
  return ob.physics.massFor(std::abs(shapeVolume(ob.shape, &mesh)));
}
nlohmann::json poseObj(const Pose& X) {
  const XyzRzyx p = xyzRzyxFromPose(X);
  return {{"x", p.x}, {"y", p.y}, {"z", p.z}, {"rz", p.r.rz}, {"ry", p.r.ry}, {"rx", p.r.rx}};
}
// The devices on each input and each output bit, in bit order: bit -> device names.
struct Wiring {
  std::map<int, std::vector<std::string>> inputs, outputs;
};
Wiring wiringOf(const Cell& c) {
  Wiring w;
  for (const Device& d : c.devices) {
    if (d.in_bit) w.inputs[*d.in_bit].push_back(d.name);
    if (d.out_bit) w.outputs[*d.out_bit].push_back(d.name);
  }
  return w;
}
std::string bitsText(const std::map<int, std::vector<std::string>>& bits) {
  if (bits.empty()) return "none";
  std::string out;
  for (const auto& [bit, names] : bits)
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ", bit, fmt::join(names, " "));
  return out;
}
}  // namespace

Command addInfo(CLI::App& parent) {
  struct Opts {
    std::string cell;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* app = parent.add_subcommand(
      "info", "What a cell holds: robots, objects with their sizes and poses, devices and their wiring, "
      "cameras, lights, checks");
  app->add_option("CELL", o->cell, "the workcell (.olp)")->required();
  app->add_flag("--json", o->json, "machine-readable output on standard output");
  return {app, [o]() {
            const Cell c = loadCellFile(o->cell);
            if (o->json) {
              nlohmann::json j;
              j["cell"] = o->cell;
              j["robots"] = nlohmann::json::array();
              for (const auto& r : c.robots)
                j["robots"].push_back({{"index", r.index}, {"model", r.model.name},
                                       {"joints", r.model.dof()}, {"base", poseObj(r.X_SB)},
                                       {"tool", poseObj(r.X_WT)}});
              j["objects"] = nlohmann::json::array();
              for (const auto& ob : c.objects) {
                nlohmann::json oj = {{"index", ob.index},       {"name", ob.name},
                                     {"shape", ob.shape.describe()}, {"pose", poseObj(ob.X_SO)},
                                     {"fixed", ob.physics.fixed}};
                const std::optional<double> mass = massOf(ob);
                oj["mass"] = mass ? nlohmann::json(*mass) : nlohmann::json();
                oj["friction"] = ob.physics.frictionOrDefault();
                j["objects"].push_back(oj);
              }
              j["devices"] = nlohmann::json::array();
              for (const Device& d : c.devices)
                j["devices"].push_back(
                    {{"index", d.index},
                     {"name", d.name},
                     {"type", d.kindName()},
                     {"fields", deviceFieldsText(d)},
                     {"description", describeDevice(d)},
                     {"pose", poseObj(d.X_SD)},
                     {"in", d.in_bit ? nlohmann::json(*d.in_bit) : nlohmann::json()},
                     {"out", d.out_bit ? nlohmann::json(*d.out_bit) : nlohmann::json()}});
              const Wiring w = wiringOf(c);
              auto bitsJson = [](const std::map<int, std::vector<std::string>>& bits) {
                nlohmann::json b = nlohmann::json::object();
                for (const auto& [bit, names] : bits) b[std::to_string(bit)] = names;
                return b;
              };
              j["wiring"] = {{"inputs", bitsJson(w.inputs)}, {"outputs", bitsJson(w.outputs)}};
              j["floor"] = c.floor_z ? nlohmann::json(*c.floor_z) : nlohmann::json("off");
              j["cameras"] = static_cast<int>(c.cameras.size());
              j["lights"] = static_cast<int>(c.lights.size());
              j["checks"] = {{"clearance", c.checks.clearance},
                             {"tolerance", c.checks.tolerance},
                             {"grasp_tolerance", c.checks.grasp_tolerance},
                             {"settle", {c.checks.settle_mm, c.checks.settle_deg}},
                             {"tip", c.checks.tip_deg},
                             {"physics", c.checks.physics},
                             {"allow", c.checks.allow}};
              std::cout << jsonText(j, 2) << "\n";
              return kOk;
            }
            fmt::print("cell: {}\n", o->cell);
            fmt::print("robots: {}\n", c.robots.size());
            for (const auto& r : c.robots)
              fmt::print("  {} {} ({} joints)  base {}\n", r.index, r.model.name, r.model.dof(),
                         poseText(r.X_SB));
            fmt::print("objects: {}\n", c.objects.size());
            for (const auto& ob : c.objects) {
              const std::optional<double> mass = massOf(ob);
              fmt::print("  {} {:<12} {:<5} {:<22} {}  mass {} friction {}\n", ob.index, ob.name,
                         ob.physics.fixed ? "fixed" : "free", ob.shape.describe(), poseText(ob.X_SO),
                         mass ? fmt::format("{:.4g} kg", *mass) : std::string("-"),
                         formatNumber(ob.physics.frictionOrDefault()));
            }
            if (!c.devices.empty()) {
              fmt::print("devices: {}\n", c.devices.size());
              for (const Device& d : c.devices)
                fmt::print("  {} {:<9} {:<12} {}  {}\n", d.index, d.kindName(), d.name,
                           poseText(d.X_SD), describeDevice(d));
              const Wiring w = wiringOf(c);
              fmt::print("wiring: inputs {}; outputs {}\n", bitsText(w.inputs), bitsText(w.outputs));
            }
            fmt::print("floor: {}\n", c.floor_z ? formatNumber(*c.floor_z) : std::string("off"));
            fmt::print("cameras: {}  lights: {}  materials: {}\n", c.cameras.size(), c.lights.size(),
                       c.materials.size());
            fmt::print("checks: clearance {} mm, tolerance {} mm, grasp_tolerance {} mm, settle {} mm "
                       "{} deg, tip {} deg, physics {}\n",
                       formatNumber(c.checks.clearance), formatNumber(c.checks.tolerance),
                       formatNumber(c.checks.grasp_tolerance), formatNumber(c.checks.settle_mm),
                       formatNumber(c.checks.settle_deg), formatNumber(c.checks.tip_deg),
                       c.checks.physics ? "on" : "off");
            for (const auto& a : c.checks.allow) fmt::print("  allow {} {}\n", a.first, a.second);
            return kOk;
          }};
}

}  // namespace olp::cli
