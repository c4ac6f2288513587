#pragma once
// The studio (RS's path and objects subsystems as library calls): a cell and the program being
// taught (the model) beside the robot's live configuration, the gripper, the objects the hand
// holds and where every object stands (the state). Every change goes through one call that
// either does all of it or, refused, leaves the state as it was and says why. After each move
// the live clearance is measured: the smallest distance from the programmed robot and what it
// holds to everything else in the cell. No web types; the server is a thin adapter over this.

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/cell/state.hpp"
#include "engine/path/path.hpp"
#include "engine/path/program.hpp"
#include "engine/report/report.hpp"
#include "engine/vet/trace.hpp"
#include "robots/robots.hpp"

namespace olp::studio {

/// What a call did: ok, or refused with the reason (the state is then unchanged).
struct Result {
  bool ok = true;
  std::string message;  ///< why it was refused; empty when ok
  static Result refuse(std::string why) { return {false, std::move(why)}; }
  explicit operator bool() const { return ok; }
};

enum class Frame { World, Tool };
enum class Axis { X, Y, Z, Pitch, Roll };

/// The smallest distance from robot 1 (its links and what the hand holds) to everything else:
/// the other objects, the floor, other robots.
struct Clearance {
  bool valid = false;  ///< false: there is nothing else to measure against
  double distance = 0; ///< mm; negative: they interpenetrate by that much
  std::array<std::string, 2> bodies;  ///< the robot's (or held object's) body first
  Vec3 p_A = Vec3::Zero(), p_B = Vec3::Zero();  ///< the nearest points in {S}
};

/// Where the tool point can go at one height (the users' fifth comment): the arm's reach
/// at the current tool height and pitch, as the annuli (radial intervals about the waist axis)
/// swept over the waist's range.
struct WorkspaceMap {
  bool valid = false;   ///< false: the base does not stand upright, so no floor map
  double z = 0;         ///< the tool height in {S}, mm
  double pitch = 0;     ///< the pitch it was taken at, deg
  Vec3 centre = Vec3::Zero();  ///< the waist axis at that height, in {S}
  /// The reachable distances from the waist axis, [r0, r1] mm each, ascending.
  std::vector<std::array<double, 2>> intervals;
  /// The waist's range as directions in {S} (deg about z from {S}'s x axis), from..to.
  double theta_from = 0, theta_to = 0;
};

/// RS's current-point display `point:segment via`; all 0 before the first point.
struct PointLabel {
  int point = 0, segment = 0, via = 0;
};

/// The live state; everything here changes with the user's moves.
struct StudioState {
  JointVector q;       ///< robot 1's joints (deg or mm)
  double grip = 0;     ///< gripper opening, mm
  std::vector<Pose> X_SO;         ///< every object's pose in {S} now
  std::vector<bool> held;         ///< the hand's current objects (RS's CURRENT OBJECTS)
  std::vector<Pose> X_TO;         ///< for each held object, its pose in the tool frame
  int current = -1;               ///< 0-based index of the current point, -1: none
  Frame frame = Frame::World;     ///< the frame Cartesian jogs use when none is named
  bool wrist_compensation = false;
  /// The teaching guard: moves into something by more than the cell's tolerance are refused,
  /// and so is a grasp with the fingers farther than grasp_tolerance from the part.
  bool guard = true;
  bool program_dirty = false, cell_dirty = false;
};

struct ExportResult {
  bool ok = false;
  std::string code;     ///< the device code, when ok
  std::string message;  ///< why not
  Report report;        ///< the vetting that decided
};

// Compute, vet and export of a program in its cell (robot 1), as the Studio's calls of the
// same names do. They read only what they are given, so that a copy of the studio's cell and
// program can be vetted on another thread while the studio goes on; what they return refers
// to the cell and the program given.

/// Studio::computePath of `program` in `cell`.
Path computePath(const Cell& cell, const Program& program);
/// Studio::vetTraced of `program` in `cell`.
vet::VetResult vetTraced(const Cell& cell, const Program& program,
                         std::optional<double> clearance = std::nullopt, bool physics = true);
/// Studio::exportCode of `program` in `cell`.
ExportResult exportCode(const Cell& cell, const Program& program, const std::string& dialect,
                        bool force, bool strict = false);

/// Writes `text` to `path` as a save does: a regular file or a new one, never a FIFO or a
/// device, whole or not at all. `what` names the file in a refusal ("the device code").
Result writeTextFile(const std::string& path, const std::string& text, const char* what);

class Studio {
 public:
  /// Opens the studio on a cell (robot 1 is taught) and a program (may have no points).
  /// The robot starts at the program's first point, else at zero joints clamped into range
  /// with the gripper open. Throws InputError for a cell without a robot, a program that does
  /// not fit the cell, or geometry the collision world cannot use. `robot_code`: the
  /// Movemaster program the points were run from (docs/studio.md, "A Movemaster program"),
  /// "" for a `.pts` or none; a save never writes over it.
  Studio(Cell cell, Program program, std::string robot_code = {});
  ~Studio();
  Studio(const Studio&) = delete;
  Studio& operator=(const Studio&) = delete;

  const Cell& cell() const { return cell_; }
  const Program& program() const { return program_; }
  const RobotInstance& robot() const { return cell_.robots.front(); }
  const StudioState& state() const { return state_; }
  /// The Movemaster program the points were run from, "" when none.
  const std::string& robotCode() const { return robot_code_; }
  bool dirty() const { return state_.program_dirty || state_.cell_dirty; }
  /// Counts the changes to the model (the program's points and files, the cell's objects):
  /// equal counts, the same program and cell. Moves of the robot leave it.
  std::uint64_t revision() const { return revision_; }

  /// The tool frame in {S} and the controller's position of the current joints.
  Pose toolPose() const;
  robots::ControllerPosition controller() const;
  /// The live clearance, measured after the last change.
  const Clearance& clearance() const { return clearance_; }
  PointLabel label() const;
  /// The cell at the current moment: robot joints, objects where they stand now.
  State cellState() const;
  /// Every body of the cell (robot link pieces, objects; the collision world's names) and
  /// the pose of its geometry frame in {S} now.
  std::vector<std::pair<std::string, Pose>> bodyPoses() const;

  // -- The path subsystem: moving the robot ----------------------------------------------

  /// Sets every joint and the gripper opening (forward kinematics sliders).
  Result setJoints(const JointVector& q, double grip);
  /// Sets joint j (0-based) to `value`, the rest unchanged.
  Result setJoint(int joint, double value);
  /// Moves joint j (0-based) by `delta`.
  Result jogJoint(int joint, double delta);
  Result setGripper(double opening);
  /// Moves the tool by `delta` (mm along x, y, z; degrees of the controller's pitch or roll),
  /// along {S} or the tool's own axes. Wrist-roll compensation (world jogs only) keeps a
  /// vertical tool's heading in {S} while the waist turns. IK picks the in-range solution
  /// nearest the current one.
  Result jog(Frame frame, Axis axis, double delta, bool wrist_compensation);
  /// The jogging mode every view shares: world or tool, wrist-roll compensation.
  void setMode(Frame frame, bool wrist_compensation);
  /// Goes to a position in the controller's coordinates (x y z mm, pitch roll deg).
  Result gotoController(const robots::ControllerPosition& c);
  /// Puts object `object` (0-based) into the hand or takes it out (RS's CURRENT OBJECTS).
  /// An object taken up keeps its pose relative to the tool from now on (thesis Eq. 4.1).
  /// With the guard on, taking it needs every finger within the cell's grasp_tolerance of it.
  Result setHeld(int object, bool held);
  /// The teaching guard (StudioState::guard), on or off; kept by undo like the mode.
  void setGuard(bool on) { state_.guard = on; }

  // -- Teaching by the part: four points at a time ----------------------------------------

  /// mm: how far above the grasp or the place PICK and PLACE come and go.
  static constexpr double kApproach = 80;
  /// PICK: appends the four points that take object `object` (0-based) off where it stands,
  /// the tool pointing down (pitch -90) with its fingers square to the part: over it
  /// (`above` mm over the grasp, speed 7, H), down to the part's centre (3, L), the hand
  /// closed to the part's width across the fingers with the part held (3, L), and up again
  /// (3, L). One change for undo; refused whole (nothing added, the robot where it was) if a
  /// point cannot be reached or the part does not fit the hand.
  Result pick(int object, double above = kApproach);
  /// PLACE: appends the four points that put the one object the hand holds down at (x, y) in
  /// {S} (the centre of its bounding box there), its bottom on the highest top of what stands
  /// under that point (or the floor), its fingers square to that: over it (speed 7, H), down
  /// (3, L), the hand opened fully with the part let go (3, L), up (3, L).
  Result place(double x, double y, double above = kApproach);

  // -- The path subsystem: the points ----------------------------------------------------

  /// ADD S/E POINT, ADD VIA POINT: appends the current configuration and current objects.
  Result addPoint(bool via);
  /// Inserts the current configuration before point `index` (0-based; size() appends).
  Result insertPoint(int index, bool via);
  /// Replaces point `index`'s joints, gripper and held objects with the current ones.
  Result replacePoint(int index);
  Result deletePoint(int index);
  /// Moves point `index` one place up (-1) or down (+1).
  Result movePoint(int index, int step);
  /// Makes `index` the current point and moves the robot, the hand and the objects there.
  Result selectPoint(int index);
  Result setPointSpeed(int index, int speed);
  Result setPointAccel(int index, bool high);
  /// The move to point `index`: 'J' (joint interpolation) or 'L' (a straight line with k
  /// intermediate positions, 0: olp chooses), as lineMoveProblem allows it.
  Result setPointMove(int index, char interp, int line_steps);
  /// The objects the hand holds at point `index`, by name.
  Result setPointHold(int index, const std::vector<std::string>& names);

  // -- Compute, vet, export --------------------------------------------------------------

  /// The timed path of the program. Throws InputError when the program cannot run (no
  /// points, a via point last or changing the gripper opening).
  Path computePath() const;
  /// Vets the program as `olp vet` does (the cell's CHECKS, a clearance override).
  Report vet(std::optional<double> clearance = std::nullopt, bool physics = true) const;
  /// The same, with what the pictures need (the motion as it ran, the clearance curve). The
  /// trace refers to this studio's cell and program: use it before the next change.
  vet::VetResult vetTraced(std::optional<double> clearance = std::nullopt, bool physics = true) const;
  using ExportResult = studio::ExportResult;
  /// The device code in `dialect`, refused when vetting fails (or warns, with `strict`) unless
  /// `force`, as `olp export` does.
  ExportResult exportCode(const std::string& dialect, bool force, bool strict = false) const;

  /// The workspace map at the current tool height and pitch: the reach measured by the
  /// inverse kinematics (in range) every `step` mm out from the waist axis, edges refined to
  /// 0.01 mm. The RV-M1's reach does not depend on its waist angle, so the annuli hold over
  /// the waist's whole range.
  WorkspaceMap workspaceMap(double step = 2.0) const;

  // -- The objects subsystem -------------------------------------------------------------

  /// SET OBJECT POSITION: the object's initial pose in the cell (and where it stands now).
  /// With the guard on, refused when it would put the object deeper into another body than
  /// the cell's tolerance (and than it already is).
  Result setObjectPose(int object, const Pose& X_SO);
  /// RESET OBJECT POSITION: every object not in the hand (or only `object`, 0-based) back to
  /// its pose in the cell as it was opened or last saved, undoing SET OBJECT POSITION.
  Result resetObjects(int object = -1);
  Result setObjectFixed(int object, bool fixed);
  Result setObjectName(int object, const std::string& name);
  /// The object named `name`, or -1.
  int findObject(const std::string& name) const;

  // -- Undo -----------------------------------------------------------------------------

  /// The changes undo() keeps: the oldest is dropped past this many.
  static constexpr std::size_t kUndoSteps = 200;
  /// Takes back the last change to the program or the cell (a point added, edited, moved or
  /// deleted, its speed, acceleration or held objects, an object's pose, name or fixedness, a
  /// reset): the program and the cell as they were before it, and the robot, the hand and the
  /// objects where they stood then. The files' names and the jogging mode stay. Refused when
  /// there is nothing to undo. A new change clears what redo() would make again.
  Result undo();
  /// Makes the change undo() took back again.
  Result redo();
  std::size_t undoSteps() const { return undo_.size(); }
  std::size_t redoSteps() const { return redo_.size(); }

  // -- Files -----------------------------------------------------------------------------

  /// Writes the program as a .pts and/or the cell as a .olp, all or none: each text is read
  /// back by its reader's rules first, and only regular files (or new ones) are written, never
  /// a FIFO or a device, and the program never over a Movemaster program (a file with its
  /// extension, or one that reads as one). Refused (nothing written) otherwise. Clears the unsaved marks of what
  /// it wrote.
  Result save(const std::optional<std::string>& program_path,
              const std::optional<std::string>& cell_path);
  /// save() of the program alone.
  Result saveProgram(const std::string& path);
  /// save() of the cell alone.
  Result saveCell(const std::string& path);

 private:
  /// Moves the robot; `guarded`: refused, the state unchanged, when the guard is on and the
  /// move takes the robot or what it holds deeper into something than the tolerance.
  Result move(const JointVector& q, double grip, bool guarded = true);
  /// The tool pointing down at `p_S` (in {S}), its fingers square to a part turned `yaw_S`
  /// degrees about {S}'s z axis: the controller position of it.
  robots::ControllerPosition downAt(const Vec3& p_S, double yaw_S) const;
  /// Appends the points of `steps` (a controller position and gripper each, in turn, or the
  /// held objects changed) as one change; refused whole.
  struct Step {
    const char* name;  ///< what the point is, in a refusal
    robots::ControllerPosition at;
    double grip;
    int speed;
    bool accel_high;
    int take = -1, release = -1;  ///< the object taken into the hand or let go at this point
  };
  Result addSteps(const std::string& what, const std::vector<Step>& steps);
  /// The deepest contact of body `body` (the collision model's index) with any other at poses
  /// X: how deep (mm, 0 when it touches nothing) and the other body's name.
  struct Contact {
    double depth = 0;
    std::string other;
  };
  Contact deepest(int body, const std::vector<Pose>& X) const;
  void measure();
  void renumber();
  ProgramPoint pointHere(bool via) const;
  std::vector<bool> heldHere() const;
  Result checkIndex(int index, bool allow_end = false) const;
  Result checkObject(int object) const;
  /// What undo() goes back to: the model and the state before a change.
  struct Snapshot {
    Cell cell;
    Program program;
    StudioState state;
    bool program_change = false;  ///< what the change it was taken before touched
  };
  /// Called by every change to the model just before it changes anything: a change of the
  /// program (else of the cell).
  void remember(bool program_change);
  /// Puts `to` in place (keeping the file names and the mode) and returns what was there.
  Snapshot restore(Snapshot to);
  /// `written` (the cell as writeCell writes it) with the comments and the layout of the file
  /// the cell came from, where its records did not change (else `written` itself).
  template <typename Models>
  std::string keptLayout(const std::string& written, const Models& models) const;

  Cell cell_;
  Program program_;
  std::string robot_code_;
  StudioState state_;
  Clearance clearance_;
  std::uint64_t revision_ = 0;
  std::vector<Pose> saved_X_SO_;  ///< the objects' poses in the cell as opened or last saved
  std::deque<Snapshot> undo_, redo_;
  struct Live;
  std::unique_ptr<Live> live_;  ///< the collision world, kept at the live state
};

}  // namespace olp::studio
