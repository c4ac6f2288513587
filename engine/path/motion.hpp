#pragma once
// The cell in motion: the path of the cell's first robot plus the objects the hand carries
// (docs/paths.md, thesis Eqs. 4.1 - 4.2). Gives the State at any moment.

#include <limits>
#include <optional>
#include <vector>

#include "engine/cell/cell.hpp"
#include "engine/cell/state.hpp"
#include "engine/path/path.hpp"

namespace olp {

/// One stretch of time during which an object is carried by the hand.
struct Hold {
  int object = 0;         ///< 0-based object index
  int grasp_point = 0;    ///< 0-based point where the flag goes 0 -> 1
  int release_point = -1; ///< 0-based point where it goes 1 -> 0; -1: held to the end
  double t_grasp = 0;
  double t_release = std::numeric_limits<double>::infinity();
  Pose X_TO = Pose::Identity();  ///< the object in the tool frame, fixed at the grasp (Eq. 4.1)
};

/// One pose of an object that moves on its own (Motion::addTrack).
struct TrackSample {
  double t = 0;
  Pose X_SO = Pose::Identity();
};

class Motion {
 public:
  /// The program runs on robot 0 of the cell; other robots stand at their zero configuration
  /// clamped into their ranges.
  Motion(const Cell& cell, const Program& program, Path path);

  const Cell& cell() const { return *cell_; }
  const Program& program() const { return *program_; }
  const Path& path() const { return path_; }
  const std::vector<Hold>& holds() const { return holds_; }

  /// The state at time t (clamped to [0, cycle time]).
  State stateAt(double t) const;
  /// The tool frame of robot 0 in {S} at time t.
  Pose toolPose(double t) const;
  /// Object i's pose in {S} at time t.
  Pose objectPose(int object, double t) const;

  /// Replaces where the object of hold `h` lies from its release on (physics: where it came to
  /// rest); later grasps of that object are taken again from there.
  void setRestPose(int hold, const Pose& X_SO);
  /// Object i lies at X_SO from time t on (physics: where a part that something pushed or
  /// pulled from under it came to rest), until its next grasp, which takes it from there: a
  /// track of one jump.
  void setMovedPose(int object, double t, const Pose& X_SO);
  /// Object `object` follows `samples` (time order, at least two) from the first sample's
  /// time to the last's: positions interpolated linearly, rotations by slerp; from the last
  /// sample on it lies at the last pose until its next grasp, which takes it from there.
  /// A track counts from its first sample's time if nobody holds the object then; of two
  /// tracks, the one that starts later takes over from its start.
  void addTrack(int object, std::vector<TrackSample> samples);

 private:
  void rebuild();
  /// Object i's pose at time t, with robot 0's tool frame at t given when already known.
  Pose objectPose(int object, double t, const Pose* X_ST) const;
  Pose movedSince(int object, double since, double t, const Pose& X) const;
  /// A track's pose at t (at or after its first sample's time).
  static Pose trackPose(const std::vector<TrackSample>& track, double t);

  const Cell* cell_;
  const Program* program_;
  Path path_;
  std::vector<Hold> holds_;
  std::vector<std::vector<int>> holds_of_;   ///< per object: its holds in time order
  std::vector<std::optional<Pose>> rest_;    ///< per hold: the pose after release, if set
  std::vector<Pose> after_;                  ///< per hold: where it lies after its release
  /// per object: the tracks it followed while nobody held it, in the order of their starts
  std::vector<std::vector<std::vector<TrackSample>>> tracks_;
};

}  // namespace olp
