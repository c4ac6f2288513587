#pragma once
// The workcell model (docs/formats.md, `.olp`): robots at their base poses, objects with names,
// geometry and physics settings, cameras, lights, materials, the vetting settings. Immutable
// while a program runs; what varies with time is in State (state.hpp).

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/cell/device.hpp"
#include "engine/geometry/shape.hpp"
#include "engine/robot/robot_model.hpp"

namespace olp {

/// `CAMERA n`. Angles in degrees here (the file writes fovy and polar in tenths of a degree).
struct Camera {
  int index = 0;  ///< 1..6
  double fovy = 40;
  double aspect = 1.5;
  double clip_near = 100, clip_far = 3000;
  double distance = 1500, azimuth = 0, incidence = 0, twist = 0;
  Vec3 lookat = Vec3::Zero();
};

/// `LIGHT n`.
struct Light {
  int index = 0;  ///< 1..8
  bool on = true;
  Vec3 color = Vec3::Ones();
  Vec3 ambient = Vec3::Zero();
  Eigen::Vector4d position = Eigen::Vector4d(0, 0, 1, 0);  ///< w = 0: directional
};

/// A `MATERIALS` record.
struct Material {
  int index = 0;
  Vec3 ambient = Vec3::Zero(), diffuse = Vec3::Zero(), specular = Vec3::Zero();
  double shininess = 0;
};

/// How a part is drawn (`ROBOT ATTRIBUTES`, `OBJECT ATTRIBUTES`).
struct DrawAttributes {
  std::string mode = "flat";  ///< flat, smooth, wire or box
  int material = 0;           ///< 0: none given
};

/// A robot of the cell: its model and where it stands.
struct RobotInstance {
  int index = 0;
  std::string model_name;  ///< as the cell names it ("RVM1")
  RobotModel model;
  Pose X_SB = Pose::Identity();  ///< base frame in {S} (`BS`)
  Pose X_WT = Pose::Identity();  ///< tool in the last link frame (`TW`, else the model's TOOL)
  bool tool_given = false;       ///< a `TW` record was present
  std::string geometry;          ///< `ROBOT GEOMETRY` BYU file replacing the link geometry, or empty
};

struct ObjectPhysics {
  bool fixed = false;             ///< fixed: part of the cell; free: can be grasped, settles
  std::optional<double> mass;     ///< kg; empty: from the volume at `kDefaultDensity`
  std::optional<double> friction; ///< empty: `kDefaultFriction`
  static constexpr double kDefaultDensity = 0.7e-6;  ///< kg/mm^3 (0.7 g/cm^3)
  static constexpr double kDefaultFriction = 0.6;
  /// kg: the mass a free part of `volume` mm^3 settles with.
  double massFor(double volume) const { return mass.value_or(volume * kDefaultDensity); }
  double frictionOrDefault() const { return friction.value_or(kDefaultFriction); }
};

/// Why `name` cannot name an object, or "" when it can: one word of letters, digits, '_' and
/// '-', and not "floor" (the floor plane's). The `.olp` reader, the writer and the studio all
/// ask here.
std::string objectNameProblem(const std::string& name);
/// Whether `name` can name an object (objectNameProblem gives no reason).
bool validObjectName(const std::string& name);

struct Object {
  int index = 0;  ///< 1..n, as the file numbers it
  std::string name;          ///< `OBJECT NAMES`, default "object<n>"
  Shape shape;               ///< primitive, or mesh file (+ part)
  Pose X_SO = Pose::Identity();  ///< initial pose in {S}
  ObjectPhysics physics;
  std::optional<DrawAttributes> draw;
};

/// `CHECKS`: the vetting settings with their defaults (docs/vetting.md).
struct CheckSettings {
  double clearance = 5.0;        ///< mm: closer than this is a near miss
  double tolerance = 0.1;        ///< mm: the continuous check's accuracy
  double grasp_tolerance = 1.0;  ///< mm
  double settle_mm = 2.0, settle_deg = 5.0;
  double tip_deg = 15.0;         ///< deg: a part that ends tilted more than this has tipped over
  bool physics = true;
  std::vector<std::pair<std::string, std::string>> allow;  ///< body-name patterns, `*` wildcard
};

struct Cell {
  std::string path;  ///< the file it was read from ("" when built in code)
  std::string base_dir;  ///< the folder its relative paths were resolved against ("" = none)
  int last_line = 0;     ///< the file's last line, where a section it lacks is missed (0: none)
  std::vector<Camera> cameras;
  std::vector<Light> lights;
  std::vector<Material> materials;
  bool has_bgcolor = false;            ///< the BGCOLOR section is present
  std::optional<Vec3> bgcolor;         ///< its colour, when it gives one
  std::vector<RobotInstance> robots;   ///< in index order 1..n
  std::vector<DrawAttributes> robot_draw;  ///< ROBOT ATTRIBUTES, by part number - 1
  std::vector<Object> objects;         ///< in index order 1..n
  std::vector<Device> devices;         ///< DEVICES, in index order 1..n (docs/devices.md)
  std::optional<double> floor_z = 0.0; ///< FLOOR: height in {S}; empty = off
  CheckSettings checks;

  /// The object named `name`, or nullptr.
  const Object* findObject(const std::string& name) const;
  /// The device named `name`, or nullptr.
  const Device* findDevice(const std::string& name) const;
};

}  // namespace olp
