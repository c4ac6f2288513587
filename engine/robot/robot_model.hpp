#pragma once
// A robot model as its `.robot` file describes it (docs/formats.md): the kinematic chain in Craig's
// modified Denavit-Hartenberg form, ranges and speeds, tool, gripper, controller frame, and
// link geometry. Immutable while a program runs; everything that varies lives in a state.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/pose.hpp"
#include "engine/geometry/shape.hpp"

namespace olp {

/// Joint values: degrees for revolute joints, mm for prismatic ones. At most 6 joints.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

enum class JointType { Revolute, Prismatic };

/// deg or mm: a joint value this far beyond its range still counts as inside it (rounding).
constexpr double kJointRangeSlack = 1e-9;

/// One row of the modified D-H table: alpha(i-1), a(i-1), d(i), theta offset.
struct Joint {
  double alpha = 0;         ///< deg
  double a = 0;             ///< mm
  double d = 0;             ///< mm (the offset added to q for a prismatic joint)
  double theta_offset = 0;  ///< deg (added to q for a revolute joint)
  JointType type = JointType::Revolute;
  double min = 0, max = 0;  ///< deg or mm
  double vmax = 0;          ///< top speed, deg/s or mm/s
  std::string name;
  int line = 0;  ///< its record's line in the model's file (0: not read from a file)
};

struct GripperSpec {
  double stroke = 0;   ///< mm, the largest opening
  double time = 0;     ///< s, to open or close fully
  double open_at = 0;  ///< mm, at or above it the controller's hand state is open
};

/// One piece of link geometry. `frame` is the link frame it is fixed to (0 = the base frame,
/// 1..n the joints' frames) or kToolFrame; a finger slides along the tool's x axis by
/// `slide` * opening / 2.
struct TriangleMesh;  // engine/geometry/mesh.hpp

struct LinkGeometry {
  static constexpr int kToolFrame = -1;
  std::string name;
  int frame = 0;
  Pose X_FG = Pose::Identity();  ///< the geometry's frame in its link frame
  Shape shape;
  double slide = 0;  ///< +1 / -1 for the two fingers, 0 for rigid links
};

/// A material of what is drawn (a `VISUAL` section's table, assets/materials.txt).
struct VisualMaterial {
  std::string name;
  Vec3 color = Vec3::Ones();  ///< r g b, 0..1
  double roughness = 0.5;     ///< 0 glossy .. 1 matt
};

/// One piece of what a link looks like (`VISUAL`): drawn only, never checked. It is fixed to
/// the frame of its link's geometry record (`links[link]`'s frame, sliding with a finger).
struct VisualPiece {
  int link = 0;                  ///< index into `RobotModel::links`
  Pose X_FV = Pose::Identity();  ///< the piece's frame in its link frame
  Shape shape;
  /// A mesh shape's triangles, read with the model (null for a primitive).
  std::shared_ptr<const TriangleMesh> mesh;
  int material = 0;  ///< index into `RobotModel::materials`
  int line = 0;      ///< its record's line in the model's file
};

class CartesianKinematics;  // engine/robot/cartesian.hpp

struct RobotModel {
  std::string name;  ///< as cells reference it, e.g. "RVM1"
  std::string source;  ///< the file it was read from (for messages)
  std::vector<Joint> joints;
  Pose X_WT = Pose::Identity();  ///< default tool frame in the last link frame
  GripperSpec gripper;
  double accel_time_high = 0;  ///< s to reach top speed with acceleration flag H
  double accel_time_low = 0;   ///< s with flag L
  Pose X_C0 = Pose::Identity();  ///< base frame {0} in the controller's coordinate system
  /// The joints the controller's NT (the nest) and OG (the origin, until HO sets another)
  /// move to, from CONTROLLER POSITIONS; empty where the model gives none.
  JointVector nest, origin;
  std::string ik;                 ///< name of the model's closed-form inverse kinematics
  int ik_line = 0;                ///< its line in `source` (0: no IK section)
  std::vector<std::string> dialects;
  int dialects_line = 0;  ///< where DIALECTS stands in `source` (its last line if it has none)
  std::vector<LinkGeometry> links;
  /// What the links look like (VISUAL); a link without pieces is drawn as its geometry.
  std::vector<VisualPiece> visuals;
  std::vector<VisualMaterial> materials;  ///< the VISUAL section's table
  /// The model's inverse kinematics for straight-line moves, attached by the robot library
  /// (robots/) when it loads a model whose `IK` it knows; null otherwise.
  std::shared_ptr<const CartesianKinematics> cartesian;

  int dof() const { return static_cast<int>(joints.size()); }
  /// True when every joint is within its range (with `tol` slack, deg or mm).
  bool inRange(const JointVector& q, double tol = kJointRangeSlack) const;
  /// Index of the first joint out of range, or -1.
  int firstOutOfRange(const JointVector& q, double tol = kJointRangeSlack) const;
  /// The joints of a robot nothing moves (a cell's other robots, the studio's start): each at
  /// zero, clamped into its range.
  JointVector zeroInRange() const;
  /// The link geometry's name as reports use it: "<model>.<link>" in lower case.
  std::string bodyName(const LinkGeometry& link) const;
};

/// The text of a file the model names (a VISUAL mesh, its materials table) by its resolved
/// path, or nullopt to read it from disk: how a model compiled into the program finds the
/// assets compiled in with it.
using ModelFileSource = std::function<std::optional<std::string>(const std::string& path)>;

/// Parses a `.robot` file's text; `display_name` is the file name messages use and
/// `base_dir` the folder that mesh paths are relative to. Throws InputError with file and line.
RobotModel parseRobotModel(std::string_view text, const std::string& display_name,
                           const std::string& base_dir, const ModelFileSource& files = {});
/// Reads and parses a `.robot` file.
RobotModel loadRobotModel(const std::string& path);

}  // namespace olp
