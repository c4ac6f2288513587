#include "engine/path/motion.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace olp {

Motion::Motion(const Cell& cell, const Program& program, Path path)
    : cell_(&cell), program_(&program), path_(std::move(path)) {
  // Holds from the OBJECT STATUS flags: the flags at point k hold from the arrival at k until
  // the arrival at k + 1; 0 -> 1 is a grasp at k, 1 -> 0 a release at k.
  const size_t n_obj = cell.objects.size();
  holds_of_.assign(n_obj, {});
  std::vector<int> open(n_obj, -1);
  for (size_t k = 0; k < program.held.size(); ++k) {
    for (size_t i = 0; i < n_obj && i < program.held[k].size(); ++i) {
      const bool now = program.held[k][i];
      if (now && open[i] < 0) {
        Hold h;
        h.object = static_cast<int>(i);
        h.grasp_point = static_cast<int>(k);
        h.t_grasp = path_.arrivalTime(static_cast<int>(k));
        open[i] = static_cast<int>(holds_.size());
        holds_of_[i].push_back(open[i]);
        holds_.push_back(h);
      } else if (!now && open[i] >= 0) {
        Hold& h = holds_[static_cast<size_t>(open[i])];
        h.release_point = static_cast<int>(k);
        h.t_release = path_.arrivalTime(static_cast<int>(k));
        open[i] = -1;
      }
    }
  }
  rest_.assign(holds_.size(), std::nullopt);
  after_.assign(holds_.size(), Pose::Identity());
  tracks_.assign(cell.objects.size(), {});
  rebuild();
}

void Motion::setRestPose(int hold, const Pose& X_SO) {
  rest_[static_cast<size_t>(hold)] = X_SO;
  rebuild();
}

void Motion::setMovedPose(int object, double t, const Pose& X_SO) {
  addTrack(object, {{t, X_SO}, {t, X_SO}});
}

void Motion::addTrack(int object, std::vector<TrackSample> samples) {
  if (object < 0 || static_cast<size_t>(object) >= tracks_.size())
    throw std::invalid_argument("Motion::addTrack: no object " + std::to_string(object));
  if (samples.size() < 2)
    throw std::invalid_argument("Motion::addTrack: a track needs at least two samples, got " +
                                std::to_string(samples.size()));
  for (size_t k = 1; k < samples.size(); ++k)
    if (!(samples[k].t >= samples[k - 1].t))
      throw std::invalid_argument("Motion::addTrack: sample " + std::to_string(k) +
                                  " is earlier than the one before");
  auto& list = tracks_[static_cast<size_t>(object)];
  list.push_back(std::move(samples));
  std::stable_sort(list.begin(), list.end(),
                   [](const auto& a, const auto& b) { return a.front().t < b.front().t; });
  rebuild();
}

Pose Motion::trackPose(const std::vector<TrackSample>& track, double t) {
  if (t >= track.back().t) return track.back().X_SO;
  // The last sample at or before t, and the one after it.
  const auto next = std::upper_bound(track.begin(), track.end(), t,
                                     [](double x, const TrackSample& s) { return x < s.t; });
  const TrackSample& a = *(next - 1);
  const TrackSample& b = *next;
  if (t == a.t) return a.X_SO;
  const double u = (t - a.t) / (b.t - a.t);
  Pose X = Pose::Identity();
  X.translation() = (1 - u) * a.X_SO.translation() + u * b.X_SO.translation();
  X.linear() = Eigen::Quaterniond(a.X_SO.linear())
                   .slerp(u, Eigen::Quaterniond(b.X_SO.linear()))
                   .toRotationMatrix();
  return X;
}

// Where object i lies at t having lain at X since `since` (its start, or its last release):
// on the latest track that starts within [since, t], or at X.
Pose Motion::movedSince(int object, double since, double t, const Pose& X) const {
  const std::vector<TrackSample>* on = nullptr;
  for (const auto& track : tracks_[static_cast<size_t>(object)])
    if (track.front().t >= since && track.front().t <= t) on = &track;
  return on ? trackPose(*on, t) : X;
}

void Motion::rebuild() {
  // Each grasp fixes X_TO = inverse(X_ST) * X_SO at that moment (Eq. 4.1), with X_SO where the
  // object lies then: its initial pose, or where its previous hold left it.
  for (size_t i = 0; i < holds_of_.size(); ++i) {
    Pose X_SO = cell_->objects[i].X_SO;
    double since = -std::numeric_limits<double>::infinity();
    for (int hi : holds_of_[i]) {
      Hold& h = holds_[static_cast<size_t>(hi)];
      X_SO = movedSince(static_cast<int>(i), since, h.t_grasp, X_SO);
      since = h.t_release;
      h.X_TO = toolPose(h.t_grasp).inverse() * X_SO;
      if (h.release_point < 0) break;
      const auto& rest = rest_[static_cast<size_t>(hi)];
      X_SO = rest ? *rest : toolPose(h.t_release) * h.X_TO;
      after_[static_cast<size_t>(hi)] = X_SO;
    }
  }
}

Pose Motion::toolPose(double t) const {
  const RobotInstance& r = cell_->robots.front();
  return forwardKinematics(r.model, path_.q(t), r.X_SB, r.X_WT).X_ST;
}

Pose Motion::objectPose(int object, double t) const { return objectPose(object, t, nullptr); }

Pose Motion::objectPose(int object, double t, const Pose* X_ST) const {
  const auto& list = holds_of_[static_cast<size_t>(object)];
  Pose X = cell_->objects[static_cast<size_t>(object)].X_SO;
  double since = -std::numeric_limits<double>::infinity();
  for (int hi : list) {
    const Hold& h = holds_[static_cast<size_t>(hi)];
    if (t < h.t_grasp) break;
    if (t < h.t_release) return (X_ST ? *X_ST : toolPose(t)) * h.X_TO;  // Eq. 4.2
    // Released: it stays where the hand let it go, or where it came to rest.
    X = after_[static_cast<size_t>(hi)];
    since = h.t_release;
  }
  return tracks_[static_cast<size_t>(object)].empty() ? X : movedSince(object, since, t, X);
}

State Motion::stateAt(double t) const {
  t = std::clamp(t, 0.0, path_.cycleTime());
  State s;
  s.t = t;
  for (size_t r = 0; r < cell_->robots.size(); ++r) {
    const RobotInstance& inst = cell_->robots[r];
    RobotState rs;
    rs.q = r == 0 ? path_.q(t) : inst.model.zeroInRange();
    rs.grip = r == 0 ? path_.grip(t) : 0.0;
    rs.frames = forwardKinematics(inst.model, rs.q, inst.X_SB, inst.X_WT);
    s.robots.push_back(std::move(rs));
  }
  const size_t n_obj = cell_->objects.size();
  const Pose* X_ST = s.robots.empty() ? nullptr : &s.robots.front().frames.X_ST;
  s.X_SO.resize(n_obj);
  s.held.assign(n_obj, false);
  for (size_t i = 0; i < n_obj; ++i) {
    s.X_SO[i] = objectPose(static_cast<int>(i), t, X_ST);
    for (int hi : holds_of_[i]) {
      const Hold& h = holds_[static_cast<size_t>(hi)];
      if (t >= h.t_grasp && t < h.t_release) s.held[i] = true;
    }
  }
  return s;
}

}  // namespace olp
