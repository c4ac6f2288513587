#include "engine/studio/studio.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

#include "engine/collision/world.hpp"
#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "engine/movemaster/reader.hpp"
#include "engine/movemaster/run.hpp"
#include "engine/path/motion.hpp"
#include "engine/robot/kinematics.hpp"
#include "engine/vet/vet.hpp"
#include "robots/jog.hpp"

namespace olp::studio {

struct Studio::Live {
  explicit Live(const Cell& cell) : model(cell) {}
  collision::CollisionModel model;
};

namespace {

/// mm: gripper openings this close are one opening.
constexpr double kSameGrip = 1e-9;
/// A base stands upright when its z axis is within this (1 - cos) of the vertical.
constexpr double kUpright = 1e-9;
/// mm: a contact this much deeper than before is deeper (not the measurement's noise).
constexpr double kDeeper = 1e-6;
/// mm: PICK closes the hand to the part's width rounded to this.
constexpr double kWidthStep = 1e-6;
/// Pitch of a tool pointing straight down (the controller's angle, deg).
constexpr double kDown = -90;
/// Speed levels and accelerations of PICK's and PLACE's points: the move over the part, and
/// the slow moves down, closing or opening, and up.
constexpr int kTransferSpeed = 7, kNearSpeed = 3;
/// mm: how finely the workspace map finds where reachability changes.
constexpr double kEdgeResolution = 0.005;
/// mm: the farthest the workspace map looks, beyond any arm this studio teaches.
constexpr double kFarthest = 2000;
/// mm: a radius this close past kFarthest is still looked at (the steps' rounding).
constexpr double kRadiusSlack = 1e-9;

std::string rangeRefusal(const RobotModel& m, const JointVector& q) {
  const int j = m.firstOutOfRange(q);
  const Joint& jt = m.joints[static_cast<size_t>(j)];
  return fmt::format("joint {} ({}) would leave its range {}..{} (asked {})", j + 1, jt.name,
                     formatNumber(jt.min), formatNumber(jt.max), formatNumber(q[j]));
}

bool finite(const JointVector& q) { return q.allFinite(); }

// The smallest gap between two axis-aligned boxes: a lower bound on the distance of what they
// hold.
double boxGap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Vec3 gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

}  // namespace

Studio::Studio(Cell cell, Program program, std::string robot_code)
    : cell_(std::move(cell)), program_(std::move(program)), robot_code_(std::move(robot_code)) {
  if (cell_.robots.empty()) throw InputError(cell_.path, 0, "the cell has no robot");
  checkProgramForCell(program_, cell_);
  const RobotModel& m = robot().model;
  state_.q = m.zeroInRange();
  state_.grip = m.gripper.stroke;
  state_.X_SO.reserve(cell_.objects.size());
  for (const Object& o : cell_.objects) state_.X_SO.push_back(o.X_SO);
  saved_X_SO_ = state_.X_SO;
  state_.held.assign(cell_.objects.size(), false);
  state_.X_TO.assign(cell_.objects.size(), Pose::Identity());
  live_ = std::make_unique<Live>(cell_);
  if (!program_.points.empty()) {
    const Result r = selectPoint(0);
    if (!r) throw InputError(program_.path, program_.lines.empty() ? 0 : program_.lines[0], r.message);
  }
  measure();
}

Studio::~Studio() = default;

Pose Studio::toolPose() const {
  const RobotInstance& r = robot();
  return forwardKinematics(r.model, state_.q, r.X_SB, r.X_WT).X_ST;
}

robots::ControllerPosition Studio::controller() const {
  return robots::controllerPosition(robot().model, state_.q, robot().X_WT);
}

PointLabel Studio::label() const {
  if (state_.current < 0) return {};
  const ProgramPoint& p = program_.points[static_cast<size_t>(state_.current)];
  return {p.number, p.segment, p.via};
}

State Studio::cellState() const {
  State s;
  for (size_t r = 0; r < cell_.robots.size(); ++r) {
    const RobotInstance& inst = cell_.robots[r];
    RobotState rs;
    rs.q = r == 0 ? state_.q : inst.model.zeroInRange();
    rs.grip = r == 0 ? state_.grip : 0.0;
    rs.frames = forwardKinematics(inst.model, rs.q, inst.X_SB, inst.X_WT);
    s.robots.push_back(std::move(rs));
  }
  s.X_SO = state_.X_SO;
  s.held = state_.held;
  return s;
}

std::vector<std::pair<std::string, Pose>> Studio::bodyPoses() const {
  std::vector<std::pair<std::string, Pose>> out;
  const collision::CollisionModel& w = live_->model;
  const collision::BodyPoses X = w.poses(cellState());
  for (int i = 0; i < w.size(); ++i)
    if (w.body(i).kind != collision::BodyKind::Floor) out.emplace_back(w.body(i).name, X[static_cast<size_t>(i)]);
  return out;
}

// The robot and what it holds against everything else. Pairs are taken in the order of their
// bounding boxes' gaps, a lower bound on their distance, and measured exactly until that bound
// passes the smallest distance found: the minimum over the whole cell without measuring every
// pair.
void Studio::measure() {
  const collision::CollisionModel& w = live_->model;
  const collision::BodyPoses X = w.poses(cellState());
  std::vector<int> movers, others;
  for (int i = 0; i < w.size(); ++i) {
    const collision::Body& b = w.body(i);
    // Links fixed to the base frame never move, so they come no nearer whatever the user does
    // (and the base stands on its table): they are left out with the rest of the cell's static
    // pairs.
    if (b.kind == collision::BodyKind::RobotLink && b.robot == 0 && b.is_static) continue;
    const bool mover = (b.kind == collision::BodyKind::RobotLink && b.robot == 0) ||
                       (b.kind == collision::BodyKind::Object &&
                        state_.held[static_cast<size_t>(b.object)]);
    (mover ? movers : others).push_back(i);
  }
  struct Candidate {
    double bound;
    int a, b;
  };
  std::vector<Candidate> pairs;
  std::vector<Eigen::AlignedBox3d> box(static_cast<size_t>(w.size()));
  for (int i = 0; i < w.size(); ++i)
    box[static_cast<size_t>(i)] = collision::bodyBounds(w.body(i), X[static_cast<size_t>(i)]);
  for (int a : movers)
    for (int b : others)
      pairs.push_back({boxGap(box[static_cast<size_t>(a)], box[static_cast<size_t>(b)]), a, b});
  std::sort(pairs.begin(), pairs.end(),
            [](const Candidate& x, const Candidate& y) { return x.bound < y.bound; });
  Clearance best;
  for (const Candidate& c : pairs) {
    // Overlapping boxes (bound 0) may hide a deeper penetration than the deepest found yet.
    if (best.valid && c.bound > 0 && c.bound >= best.distance) break;
    const int lo = std::min(c.a, c.b), hi = std::max(c.a, c.b);
    const collision::DistanceResult d = w.distance({lo, hi}, X);
    if (best.valid && d.distance >= best.distance) continue;
    best.valid = true;
    best.distance = d.distance;
    const bool a_first = lo == c.a;
    best.bodies = {w.body(c.a).name, w.body(c.b).name};
    best.p_A = a_first ? d.p_A : d.p_B;
    best.p_B = a_first ? d.p_B : d.p_A;
  }
  clearance_ = best;
}

Result Studio::move(const JointVector& q, double grip, bool guarded) {
  const RobotModel& m = robot().model;
  if (q.size() != m.dof())
    return Result::refuse(fmt::format("expected {} joint values, got {}", m.dof(), q.size()));
  if (!finite(q) || !std::isfinite(grip)) return Result::refuse("joint values must be numbers");
  if (!m.inRange(q)) return Result::refuse(rangeRefusal(m, q));
  if (grip < 0 || grip > m.gripper.stroke + kSameGrip)
    return Result::refuse(fmt::format("the gripper opens 0..{} mm (asked {})",
                                      formatNumber(m.gripper.stroke), formatNumber(grip)));
  const StudioState before = state_;
  const Clearance was = clearance_;
  state_.q = q;
  state_.grip = grip;
  const Pose X_ST = toolPose();
  for (size_t i = 0; i < state_.held.size(); ++i)
    if (state_.held[i]) state_.X_SO[i] = X_ST * state_.X_TO[i];
  measure();
  // The guard: deeper into something than the tolerance, and deeper than before (a move out
  // of a contact the robot already is in, or along it, goes).
  const double tolerance = cell_.checks.tolerance;
  if (guarded && state_.guard && clearance_.valid && clearance_.distance < -tolerance &&
      (!was.valid || clearance_.distance < was.distance - kDeeper)) {
    const Clearance into = clearance_;
    state_ = before;
    clearance_ = was;
    return Result::refuse(fmt::format(
        "{} would go {} mm into {} (more than the tolerance, {} mm; guard off lets it)",
        into.bodies[0], formatFixed(-into.distance, 2), into.bodies[1], formatNumber(tolerance)));
  }
  return {};
}

Result Studio::setJoints(const JointVector& q, double grip) { return move(q, grip); }

Result Studio::setJoint(int joint, double value) {
  if (joint < 0 || joint >= robot().model.dof())
    return Result::refuse(fmt::format("no joint {} (the robot has {})", joint + 1, robot().model.dof()));
  JointVector q = state_.q;
  q[joint] = value;
  return move(q, state_.grip);
}

Result Studio::jogJoint(int joint, double delta) {
  const robots::JogResult r = robots::jogJoint(robot().model, state_.q, joint, delta);
  if (!r.ok) return Result::refuse(r.refused);
  return move(r.q, state_.grip);
}

Result Studio::setGripper(double opening) { return move(state_.q, opening); }

Result Studio::jog(Frame frame, Axis axis, double delta, bool wrist_compensation) {
  if (!std::isfinite(delta)) return Result::refuse("the step must be a number");
  const RobotInstance& r = robot();
  if (axis == Axis::Pitch || axis == Axis::Roll) {
    robots::ControllerPosition c = controller();
    (axis == Axis::Pitch ? c.pitch : c.roll) += delta;
    return gotoController(c);
  }
  Vec3 d = Vec3::Zero();
  d[axis == Axis::X ? 0 : axis == Axis::Y ? 1 : 2] = delta;
  const robots::JogMode mode = frame == Frame::Tool ? robots::JogMode::Tool
                               : wrist_compensation ? robots::JogMode::RollCompensated
                                                    : robots::JogMode::World;
  const robots::JogResult j = robots::jogCartesian(r.model, state_.q, r.X_SB, r.X_WT, d, mode);
  if (!j.ok) return Result::refuse(j.refused);
  return move(j.q, state_.grip);
}

void Studio::setMode(Frame frame, bool wrist_compensation) {
  state_.frame = frame;
  state_.wrist_compensation = wrist_compensation;
}

Result Studio::gotoController(const robots::ControllerPosition& c) {
  for (double v : {c.x, c.y, c.z, c.pitch, c.roll})
    if (!std::isfinite(v)) return Result::refuse("a controller position is five numbers");
  const RobotInstance& r = robot();
  const Pose X_0T = robots::toolPoseFromController(r.model, c, r.X_WT);
  const robots::IkResult ik = robots::solveIk(r.model, X_0T, r.X_WT, &state_.q);
  if (ik.solutions.empty()) return Result::refuse("out of the workspace: " + ik.unreachable);
  const robots::IkSolution* best = ik.nearestInRange(state_.q);
  if (!best) return Result::refuse(rangeRefusal(r.model, ik.solutions.front().q));
  return move(best->q, state_.grip);
}

Result Studio::checkObject(int object) const {
  if (object < 0 || object >= static_cast<int>(cell_.objects.size()))
    return Result::refuse(
        fmt::format("no object {} (the cell has {})", object + 1, cell_.objects.size()));
  return {};
}

Result Studio::setHeld(int object, bool held) {
  if (Result r = checkObject(object); !r) return r;
  const auto i = static_cast<size_t>(object);
  if (held && cell_.objects[i].physics.fixed)
    return Result::refuse(fmt::format("{} is fixed: the hand cannot take it", cell_.objects[i].name));
  if (held && !state_.held[i] && state_.guard) {
    // The guard: every finger within grasp_tolerance of the part.
    const collision::CollisionModel& w = live_->model;
    const collision::BodyPoses X = w.poses(cellState());
    const int b = w.objectBody(object);
    double gap = -1;
    for (int f = 0; f < w.size(); ++f)
      if (w.body(f).kind == collision::BodyKind::RobotLink && w.body(f).robot == 0 && w.link(f).slide != 0)
        gap = std::max(gap, w.distance({std::min(f, b), std::max(f, b)}, X).distance);
    const double tolerance = cell_.checks.grasp_tolerance;
    if (gap > tolerance)
      return Result::refuse(fmt::format(
          "{}: the fingers are {} mm from it; a grasp needs them within {} mm (grasp_tolerance; guard off lets it)",
          cell_.objects[i].name, formatFixed(gap, 2), formatNumber(tolerance)));
  }
  if (held && !state_.held[i]) state_.X_TO[i] = toolPose().inverse() * state_.X_SO[i];
  state_.held[i] = held;
  measure();
  return {};
}

int Studio::findObject(const std::string& name) const {
  for (size_t i = 0; i < cell_.objects.size(); ++i)
    if (cell_.objects[i].name == name) return static_cast<int>(i);
  return -1;
}

// -- Teaching by the part ------------------------------------------------------------------

robots::ControllerPosition Studio::downAt(const Vec3& p_S, double yaw_S) const {
  const RobotInstance& r = robot();
  const Vec3 p = r.model.X_C0 * (r.X_SB.inverse() * p_S);
  robots::ControllerPosition c{p.x(), p.y(), p.z(), kDown, 0.0};
  // The fingers close along the tool's x axis: its heading in {S} turns with the roll, one
  // way or the other; the roll nearest 0 that puts it square to the part.
  const auto heading = [&](double roll) {
    robots::ControllerPosition at = c;
    at.roll = roll;
    const Vec3 x = (r.X_SB * robots::toolPoseFromController(r.model, at, r.X_WT)).linear().col(0);
    return rad2deg(std::atan2(x.y(), x.x()));
  };
  const double h0 = heading(0), sense = wrapDeg(heading(10) - h0) > 0 ? 1.0 : -1.0;
  const double base = wrapDeg(sense * (yaw_S - h0));
  double best = base;
  for (int k = -4; k <= 4; ++k) {
    const double roll = base + 90.0 * k;
    if (roll > -180.0 && roll <= 180.0 && std::abs(roll) < std::abs(best)) best = roll;
  }
  c.roll = best;
  return c;
}

namespace {
double yawOf(const Pose& X) { return rad2deg(std::atan2(X.linear()(1, 0), X.linear()(0, 0))); }
}  // namespace

Result Studio::addSteps(const std::string& what, const std::vector<Step>& steps) {
  const StudioState before = state_;
  const Clearance was = clearance_;
  std::vector<ProgramPoint> points;
  std::vector<std::vector<bool>> held;
  for (size_t k = 0; k < steps.size(); ++k) {
    const Step& st = steps[k];
    Result r = gotoController(st.at);
    if (r) r = setGripper(st.grip);
    if (r && st.take >= 0) r = setHeld(st.take, true);
    if (r && st.release >= 0) r = setHeld(st.release, false);
    if (!r) {
      state_ = before;
      clearance_ = was;
      return Result::refuse(fmt::format("{}: {}: {}", what, st.name, r.message));
    }
    ProgramPoint p = pointHere(false);
    p.speed = st.speed;
    p.accel_high = st.accel_high;
    points.push_back(p);
    held.push_back(heldHere());
  }
  const StudioState after = state_;
  state_ = before;
  remember(true);
  state_ = after;
  if (program_.held.empty() && !cell_.objects.empty())
    program_.held.assign(program_.points.size(), std::vector<bool>(cell_.objects.size(), false));
  for (size_t k = 0; k < points.size(); ++k) {
    program_.points.push_back(points[k]);
    if (!cell_.objects.empty()) program_.held.push_back(held[k]);
  }
  renumber();
  state_.current = static_cast<int>(program_.points.size()) - 1;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::pick(int object, double above) {
  if (Result r = checkObject(object); !r) return r;
  const auto i = static_cast<size_t>(object);
  const Object& o = cell_.objects[i];
  if (o.physics.fixed) return Result::refuse(fmt::format("pick: {} is fixed: the hand cannot take it", o.name));
  if (state_.held[i]) return Result::refuse(fmt::format("pick: the hand holds {} already", o.name));
  const collision::CollisionModel& w = live_->model;
  const int b = w.objectBody(object);
  const Pose X_SG = w.pose(b, cellState());
  const Vec3 centre = w.body(b).geometry.bounds(X_SG).center();
  const double yaw = yawOf(state_.X_SO[i]);
  const robots::ControllerPosition at = downAt(centre, yaw), over = downAt(centre + Vec3(0, 0, above), yaw);
  // The part's width across the fingers (the tool's x axis) where they close on it.
  const RobotInstance& r = robot();
  const Vec3 u = (r.X_SB * robots::toolPoseFromController(r.model, at, r.X_WT)).linear().col(0);
  const Vec3 size = w.body(b).geometry.localBounds().sizes();
  double width = 0;
  for (int k = 0; k < 3; ++k) width += std::abs(u.dot(X_SG.linear().col(k))) * size[k];
  width = std::round(width / kWidthStep) * kWidthStep;  // 30, not 30.00000000000001
  const double open = r.model.gripper.stroke;
  if (width > open + kSameGrip)
    return Result::refuse(fmt::format("pick: {} is {} mm across the fingers; the hand opens {} mm at most",
                                      o.name, formatFixed(width, 2), formatNumber(open)));
  return addSteps("pick " + o.name, {{"over it", over, open, kTransferSpeed, true},
                                     {"down", at, open, kNearSpeed, false},
                                     {"closing", at, width, kNearSpeed, false, object},
                                     {"up", over, width, kNearSpeed, false}});
}

Result Studio::place(double x, double y, double above) {
  if (!std::isfinite(x) || !std::isfinite(y)) return Result::refuse("place: x and y must be numbers");
  int part = -1;
  std::vector<std::string> held;
  for (size_t i = 0; i < state_.held.size(); ++i)
    if (state_.held[i]) {
      part = static_cast<int>(i);
      held.push_back(cell_.objects[i].name);
    }
  if (held.empty()) return Result::refuse("place: the hand holds nothing");
  if (held.size() > 1)
    return Result::refuse(fmt::format("place: the hand holds {}; PLACE puts one down", fmt::join(held, ", ")));
  const collision::CollisionModel& w = live_->model;
  const State now = cellState();
  // What stands under (x, y): the highest top there, else the floor.
  std::optional<double> top;
  double yaw = 0;
  for (size_t i = 0; i < cell_.objects.size(); ++i) {
    if (state_.held[i]) continue;
    const int b = w.objectBody(static_cast<int>(i));
    const Eigen::AlignedBox3d box = w.body(b).geometry.bounds(w.pose(b, now));
    if (x < box.min().x() || x > box.max().x() || y < box.min().y() || y > box.max().y()) continue;
    if (!top || box.max().z() > *top) {
      top = box.max().z();
      yaw = yawOf(state_.X_SO[i]);
    }
  }
  if (!top) top = cell_.floor_z;
  if (!top)
    return Result::refuse(fmt::format("place: nothing stands under {} {} to put {} on", formatNumber(x),
                                      formatNumber(y), held.front()));
  // The tool where the part's box comes centred over (x, y), its bottom on that top.
  const RobotInstance& r = robot();
  const Vec3 guess(x, y, *top);
  const Pose X_ST = r.X_SB * robots::toolPoseFromController(r.model, downAt(guess, yaw), r.X_WT);
  State there = now;
  there.X_SO[static_cast<size_t>(part)] = X_ST * state_.X_TO[static_cast<size_t>(part)];
  const int b = w.objectBody(part);
  const Eigen::AlignedBox3d box = w.body(b).geometry.bounds(w.pose(b, there));
  const Vec3 tool = X_ST.translation() + Vec3(x - box.center().x(), y - box.center().y(), *top - box.min().z());
  const robots::ControllerPosition at = downAt(tool, yaw), over = downAt(tool + Vec3(0, 0, above), yaw);
  const double open = r.model.gripper.stroke;
  return addSteps("place " + held.front(), {{"over it", over, state_.grip, kTransferSpeed, true},
                                            {"down", at, state_.grip, kNearSpeed, false},
                                            {"opening", at, open, kNearSpeed, false, -1, part},
                                            {"up", over, open, kNearSpeed, false}});
}

// -- Points -------------------------------------------------------------------------------

std::vector<bool> Studio::heldHere() const { return state_.held; }

ProgramPoint Studio::pointHere(bool via) const {
  ProgramPoint p;
  p.via = via ? 1 : 0;
  for (int j = 0; j < state_.q.size() && j < 6; ++j) p.joints[static_cast<size_t>(j)] = state_.q[j];
  p.grip = state_.grip;
  return p;
}

// S/E point k carries segment k; the via points after it carry k and count 1, 2, ... (the
// numbering the .pts reader checks).
void Studio::renumber() {
  int stops = 0, vias = 0;
  for (size_t i = 0; i < program_.points.size(); ++i) {
    ProgramPoint& p = program_.points[i];
    p.number = static_cast<int>(i) + 1;
    if (p.isStop()) {
      p.segment = ++stops;
      vias = 0;
    } else {
      p.segment = stops;
      p.via = ++vias;
    }
  }
  program_.lines.assign(program_.points.size(), 0);
  if (!cell_.objects.empty() || !program_.held.empty())
    program_.held_lines.assign(program_.held.size(), 0);
}

Result Studio::checkIndex(int index, bool allow_end) const {
  const int n = static_cast<int>(program_.points.size());
  if (index < 0 || index > n || (index == n && !allow_end)) {
    if (n == 0) return Result::refuse("the program has no points yet");
    return Result::refuse(fmt::format("no point {} (the program has {}: 1..{})", index + 1, n, n));
  }
  return {};
}

Result Studio::insertPoint(int index, bool via) {
  if (Result r = checkIndex(index, true); !r) return r;
  if (index == 0 && via) return Result::refuse("the first point must be a start/end point, not a via point");
  if (via && index > 0) {
    // A via point lies within a segment: the gripper opening stays that of its start.
    const ProgramPoint& before = program_.points[static_cast<size_t>(index - 1)];
    if (std::abs(before.grip - state_.grip) > kSameGrip)
      return Result::refuse(fmt::format(
          "a via point keeps its segment's gripper opening ({} mm); the gripper is at {} mm",
          formatNumber(before.grip), formatNumber(state_.grip)));
  }
  remember(true);
  if (program_.held.empty() && !cell_.objects.empty())
    program_.held.assign(program_.points.size(), std::vector<bool>(cell_.objects.size(), false));
  program_.points.insert(program_.points.begin() + index, pointHere(via));
  if (!cell_.objects.empty())
    program_.held.insert(program_.held.begin() + index, heldHere());
  renumber();
  state_.current = index;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::addPoint(bool via) { return insertPoint(static_cast<int>(program_.points.size()), via); }

Result Studio::replacePoint(int index) {
  if (Result r = checkIndex(index); !r) return r;
  ProgramPoint& p = program_.points[static_cast<size_t>(index)];
  if (!p.isStop() &&
      std::abs(program_.points[static_cast<size_t>(index - 1)].grip - state_.grip) > kSameGrip)
    return Result::refuse(fmt::format(
        "a via point keeps its segment's gripper opening ({} mm); the gripper is at {} mm",
        formatNumber(program_.points[static_cast<size_t>(index - 1)].grip), formatNumber(state_.grip)));
  remember(true);
  ProgramPoint here = pointHere(!p.isStop());
  here.speed = p.speed;
  here.accel_high = p.accel_high;
  here.interp = p.interp;
  here.number = p.number, here.segment = p.segment, here.via = p.via;
  p = here;
  if (!program_.held.empty()) program_.held[static_cast<size_t>(index)] = heldHere();
  state_.current = index;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::deletePoint(int index) {
  if (Result r = checkIndex(index); !r) return r;
  if (index == 0 && program_.points.size() > 1 && !program_.points[1].isStop())
    return Result::refuse("point 2 is a via point and cannot become the first point; delete it first");
  remember(true);
  program_.points.erase(program_.points.begin() + index);
  if (!program_.held.empty()) program_.held.erase(program_.held.begin() + index);
  renumber();
  const int n = static_cast<int>(program_.points.size());
  state_.current = std::min(index, n - 1);
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::movePoint(int index, int step) {
  if (Result r = checkIndex(index); !r) return r;
  if (step != -1 && step != 1) return Result::refuse("a point moves one place up (-1) or down (+1)");
  const int to = index + step;
  if (to < 0 || to >= static_cast<int>(program_.points.size()))
    return Result::refuse(fmt::format("point {} is already the {}", index + 1, step < 0 ? "first" : "last"));
  const int first = std::min(index, to);
  // The first point stays a start/end point.
  if (first == 0 && !program_.points[1].isStop())
    return Result::refuse("a via point cannot become the first point");
  remember(true);
  std::swap(program_.points[static_cast<size_t>(index)], program_.points[static_cast<size_t>(to)]);
  if (!program_.held.empty())
    std::swap(program_.held[static_cast<size_t>(index)], program_.held[static_cast<size_t>(to)]);
  renumber();
  state_.current = to;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::selectPoint(int index) {
  if (Result r = checkIndex(index); !r) return r;
  const ProgramPoint& p = program_.points[static_cast<size_t>(index)];
  const RobotModel& m = robot().model;
  JointVector q(m.dof());
  for (int j = 0; j < m.dof(); ++j) q[j] = p.joints[static_cast<size_t>(j)];
  const StudioState before = state_;
  // Objects where the program has them on arrival at the point, when the program runs.
  try {
    const Path path = computePath();
    const Motion motion(cell_, program_, path);
    const double t = path.arrivalTime(index);
    for (size_t i = 0; i < cell_.objects.size(); ++i)
      state_.X_SO[i] = motion.objectPose(static_cast<int>(i), t);
  } catch (const InputError&) {
    // A program still being taught (a via point last): the objects stay where they are.
  }
  if (!program_.held.empty()) state_.held = program_.held[static_cast<size_t>(index)];
  state_.held.resize(cell_.objects.size(), false);
  if (Result r = move(q, p.grip, false); !r) {
    state_ = before;
    return Result::refuse(fmt::format("point {}: {}", index + 1, r.message));
  }
  const Pose X_TS = toolPose().inverse();
  for (size_t i = 0; i < state_.held.size(); ++i)
    if (state_.held[i]) state_.X_TO[i] = X_TS * state_.X_SO[i];
  state_.current = index;
  return {};
}

Result Studio::setPointSpeed(int index, int speed) {
  if (Result r = checkIndex(index); !r) return r;
  if (speed < 0 || speed > 9) return Result::refuse(fmt::format("speed: expected a level 0..9, got {}", speed));
  remember(true);
  program_.points[static_cast<size_t>(index)].speed = speed;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::setPointAccel(int index, bool high) {
  if (Result r = checkIndex(index); !r) return r;
  remember(true);
  program_.points[static_cast<size_t>(index)].accel_high = high;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::setPointMove(int index, char interp, int line_steps) {
  if (Result r = checkIndex(index); !r) return r;
  if (interp != 'J' && interp != 'L')
    return Result::refuse(fmt::format("move: expected J or L, got '{}'", std::string(1, interp)));
  Program p = program_;
  ProgramPoint& pt = p.points[static_cast<size_t>(index)];
  pt.interp = interp;
  pt.line_steps = interp == 'L' ? line_steps : 0;
  if (const std::string why = lineMoveProblem(p, static_cast<size_t>(index)); !why.empty())
    return Result::refuse(why);
  remember(true);
  program_.points[static_cast<size_t>(index)] = pt;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

Result Studio::setPointHold(int index, const std::vector<std::string>& names) {
  if (Result r = checkIndex(index); !r) return r;
  std::vector<bool> flags(cell_.objects.size(), false);
  for (const std::string& n : names) {
    const int i = findObject(n);
    if (i < 0) return Result::refuse(fmt::format("no object named '{}'", n));
    if (cell_.objects[static_cast<size_t>(i)].physics.fixed)
      return Result::refuse(fmt::format("{} is fixed: the hand cannot take it", n));
    flags[static_cast<size_t>(i)] = true;
  }
  remember(true);
  if (program_.held.empty())
    program_.held.assign(program_.points.size(), std::vector<bool>(cell_.objects.size(), false));
  program_.held[static_cast<size_t>(index)] = flags;
  state_.program_dirty = true;
  ++revision_;
  return {};
}

// -- Compute, vet, export -----------------------------------------------------------------

Path computePath(const Cell& cell, const Program& program) {
  const std::string name = program.path.empty() ? "program" : program.path;
  if (program.points.empty()) throw InputError(name, 0, "the program has no points");
  if (!program.points.back().isStop())
    throw InputError(name, 0,
                     fmt::format("the last point {} is a via point; a program ends at a start/end point",
                                 program.points.back().number));
  return Path::build(cell.robots.front(), program);
}

vet::VetResult vetTraced(const Cell& cell, const Program& program, std::optional<double> clearance,
                         bool physics) {
  (void)computePath(cell, program);  // refuses a program that cannot run, with the reason
  vet::VetSettings s;
  s.checks = cell.checks;
  if (clearance) vet::overrideClearance(s, *clearance, "clearance");
  if (!physics) s.checks.physics = false;
  vet::VetResult r = vet::vetProgramTraced(cell, program, s, cell.path.empty() ? "cell" : cell.path,
                                           program.path.empty() ? "program" : program.path);
  movemaster::annotateReport(r.report, program);  // a Movemaster run's lines and stop, as olp vet
  return r;
}

ExportResult exportCode(const Cell& cell, const Program& program, const std::string& dialect, bool force,
                        bool strict) {
  ExportResult out;
  const RobotInstance& robot = cell.robots.front();
  const auto& dialects = robot.model.dialects;
  if (std::find(dialects.begin(), dialects.end(), dialect) == dialects.end()) {
    std::string list;
    for (const auto& d : dialects) list += (list.empty() ? "" : ", ") + d;
    out.message = fmt::format("dialect: expected one of {}, got '{}'", list, dialect);
    return out;
  }
  out.report = vetTraced(cell, program).report;
  if (!out.report.passes(strict) && !force) {
    out.message = fmt::format("vetting says {}: no device code (force writes it anyway)",
                              out.report.verdict());
    return out;
  }
  try {
    out.code = robots::exportProgram(robot, program, dialect);
  } catch (const InputError& e) {
    out.message = e.what();
    return out;
  }
  out.ok = true;
  return out;
}

Path Studio::computePath() const { return studio::computePath(cell_, program_); }

Report Studio::vet(std::optional<double> clearance, bool physics) const {
  return vetTraced(clearance, physics).report;
}

vet::VetResult Studio::vetTraced(std::optional<double> clearance, bool physics) const {
  return studio::vetTraced(cell_, program_, clearance, physics);
}

ExportResult Studio::exportCode(const std::string& dialect, bool force, bool strict) const {
  return studio::exportCode(cell_, program_, dialect, force, strict);
}

WorkspaceMap Studio::workspaceMap(double step) const {
  WorkspaceMap map;
  const RobotInstance& r = robot();
  const RobotModel& m = r.model;
  // Drawn on the floor only under a base that stands upright.
  if (r.X_SB.linear().col(2).z() < 1 - kUpright || !(step > 0)) return map;
  const robots::ControllerPosition here = controller();
  const double dir = std::atan2(here.y, here.x);
  auto at = [&](double radius) {
    robots::ControllerPosition c = here;
    c.x = radius * std::cos(dir);
    c.y = radius * std::sin(dir);
    return c;
  };
  auto reachable = [&](double radius) {
    const Pose X_0T = robots::toolPoseFromController(m, at(radius), r.X_WT);
    return robots::solveIk(m, X_0T, r.X_WT, &state_.q).anyInRange();
  };
  // Where reachability changes between a and b (reachable(a) != reachable(b)).
  auto edge = [&](double a, double b) {
    const bool ra = reachable(a);
    while (b - a > kEdgeResolution) {
      const double mid = 0.5 * (a + b);
      (reachable(mid) == ra ? a : b) = mid;
    }
    return 0.5 * (a + b);
  };
  bool inside = reachable(0);
  double from = 0;
  for (double radius = step; radius <= kFarthest + kRadiusSlack; radius += step) {
    if (reachable(radius) == inside) continue;
    const double e = edge(radius - step, radius);
    if (inside) map.intervals.push_back({from, e});
    else from = e;
    inside = !inside;
  }
  if (inside) map.intervals.push_back({from, kFarthest});
  const Pose X_ST0 = r.X_SB * robots::toolPoseFromController(m, at(0), r.X_WT);
  map.valid = true;
  map.centre = X_ST0.translation();
  map.z = map.centre.z();
  map.pitch = here.pitch;
  const Vec3 x_B = r.X_SB.linear().col(0);
  const double yaw = rad2deg(std::atan2(x_B.y(), x_B.x()));
  map.theta_from = yaw + m.joints.front().min;
  map.theta_to = yaw + m.joints.front().max;
  return map;
}

// -- Objects ------------------------------------------------------------------------------

Studio::Contact Studio::deepest(int body, const collision::BodyPoses& X) const {
  const collision::CollisionModel& w = live_->model;
  const Eigen::AlignedBox3d box = collision::bodyBounds(w.body(body), X[static_cast<size_t>(body)]);
  Contact c;
  for (int j = 0; j < w.size(); ++j) {
    if (j == body || boxGap(box, collision::bodyBounds(w.body(j), X[static_cast<size_t>(j)])) > 0) continue;
    const double d = w.distance({std::min(j, body), std::max(j, body)}, X).distance;
    if (-d > c.depth) {
      c.depth = -d;
      c.other = w.body(j).name;
    }
  }
  return c;
}

Result Studio::setObjectPose(int object, const Pose& X_SO) {
  if (Result r = checkObject(object); !r) return r;
  if (!X_SO.matrix().allFinite()) return Result::refuse("a pose is six numbers");
  // The reader's range for coordinates: a cell saved is one the reader takes back.
  const Vec3 p = X_SO.translation();
  if (p.cwiseAbs().maxCoeff() > kMaxMagnitude)
    return Result::refuse(fmt::format("pose: x, y and z must be within -1e6..1e6 mm, got {} {} {}",
                                      formatNumber(p.x()), formatNumber(p.y()), formatNumber(p.z())));
  const auto i = static_cast<size_t>(object);
  if (state_.held[i])
    return Result::refuse(fmt::format("{} is in the hand: take it out first", cell_.objects[i].name));
  if (state_.guard) {
    // The guard: not deeper into anything than the tolerance, and than it already was.
    const collision::CollisionModel& w = live_->model;
    const int b = w.objectBody(object);
    State there = cellState();
    const Contact was = deepest(b, w.poses(there));
    there.X_SO[i] = X_SO;
    const Contact into = deepest(b, w.poses(there));
    const double tolerance = cell_.checks.tolerance;
    if (into.depth > tolerance && into.depth > was.depth + kDeeper)
      return Result::refuse(fmt::format(
          "{} would go {} mm into {} (more than the tolerance, {} mm; guard off lets it)",
          cell_.objects[i].name, formatFixed(into.depth, 2), into.other, formatNumber(tolerance)));
  }
  remember(false);
  cell_.objects[i].X_SO = X_SO;
  state_.X_SO[i] = X_SO;
  state_.cell_dirty = true;
  ++revision_;
  measure();
  return {};
}

Result Studio::resetObjects(int object) {
  if (object >= 0)
    if (Result r = checkObject(object); !r) return r;
  auto chosen = [&](size_t i) { return !state_.held[i] && (object < 0 || static_cast<size_t>(object) == i); };
  // Back where the file has them: a change of the cell when SET OBJECT POSITION moved them.
  bool moved = false;
  for (size_t i = 0; i < cell_.objects.size(); ++i)
    moved = moved || (chosen(i) && cell_.objects[i].X_SO.matrix() != saved_X_SO_[i].matrix());
  if (moved) {
    remember(false);
    state_.cell_dirty = true;
    ++revision_;
  }
  for (size_t i = 0; i < cell_.objects.size(); ++i)
    if (chosen(i)) state_.X_SO[i] = cell_.objects[i].X_SO = saved_X_SO_[i];
  measure();
  return {};
}

Result Studio::setObjectFixed(int object, bool fixed) {
  if (Result r = checkObject(object); !r) return r;
  const auto i = static_cast<size_t>(object);
  if (fixed && state_.held[i])
    return Result::refuse(fmt::format("{} is in the hand: take it out first", cell_.objects[i].name));
  if (cell_.objects[i].physics.fixed == fixed) return {};
  remember(false);
  cell_.objects[i].physics.fixed = fixed;
  live_ = std::make_unique<Live>(cell_);  // which bodies are static changed
  state_.cell_dirty = true;
  ++revision_;
  measure();
  return {};
}

Result Studio::setObjectName(int object, const std::string& name) {
  if (Result r = checkObject(object); !r) return r;
  if (const std::string why = objectNameProblem(name); !why.empty()) return Result::refuse(why);
  const int other = findObject(name);
  if (other >= 0 && other != object)
    return Result::refuse(fmt::format("object {} is already named '{}'", other + 1, name));
  remember(false);
  cell_.objects[static_cast<size_t>(object)].name = name;
  live_ = std::make_unique<Live>(cell_);  // bodies carry the names
  state_.cell_dirty = true;
  ++revision_;
  measure();
  return {};
}

// -- Undo -------------------------------------------------------------------------------

void Studio::remember(bool program_change) {
  undo_.push_back({cell_, program_, state_, program_change});
  if (undo_.size() > kUndoSteps) undo_.pop_front();
  redo_.clear();
  // Edited, a Movemaster run's points are the studio's own: they no longer name the program's
  // lines and commands, nor where its run stopped (undo brings them back).
  if (program_change && (!program_.commands.empty() || program_.stop)) {
    program_.commands.clear();
    program_.stop.reset();
    program_.lines.assign(program_.points.size(), 0);
  }
}

Studio::Snapshot Studio::restore(Snapshot to) {
  Snapshot was{cell_, program_, state_, to.program_change};
  const auto names = [](const Cell& c) {
    std::vector<std::pair<std::string, bool>> v;
    for (const Object& o : c.objects) v.emplace_back(o.name, o.physics.fixed);
    return v;
  };
  const bool bodies_changed = names(cell_) != names(to.cell);
  to.cell.path = cell_.path;
  to.program.path = program_.path;
  to.state.frame = state_.frame;
  to.state.wrist_compensation = state_.wrist_compensation;
  to.state.guard = state_.guard;
  // What the change touched differs from the file now (as far as the studio knows).
  to.state.program_dirty = state_.program_dirty || to.program_change;
  to.state.cell_dirty = state_.cell_dirty || !to.program_change;
  cell_ = std::move(to.cell);
  program_ = std::move(to.program);
  state_ = std::move(to.state);
  if (bodies_changed) live_ = std::make_unique<Live>(cell_);  // bodies carry names, fixedness
  ++revision_;
  measure();
  return was;
}

Result Studio::undo() {
  if (undo_.empty()) return Result::refuse("undo: nothing to undo");
  Snapshot to = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back(restore(std::move(to)));
  return {};
}

Result Studio::redo() {
  if (redo_.empty()) return Result::refuse("redo: nothing to redo");
  Snapshot to = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back(restore(std::move(to)));
  return {};
}

// -- Files --------------------------------------------------------------------------------

namespace {

// Where a save may write: a file name without NUL, and a regular file or none yet (a FIFO or a
// device would block the studio or swallow the cell).
Result checkTarget(const std::string& path, const char* what) {
  if (path.empty()) return Result::refuse(fmt::format("save: the {} has no file name yet; give one", what));
  if (path.find('\0') != std::string::npos)
    return Result::refuse(fmt::format("save: the {}'s file name holds a NUL character", what));
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);  // through links
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    return Result::refuse(
        fmt::format("nothing written: {} is not a regular file (the studio writes only those)", path));
  return {};
}

// A program is saved as points (a .pts), never over a Movemaster program: a file named as one
// (.mvm, .bas), or one that reads as one.
Result checkNotRobotCode(const std::string& path) {
  bool robot_code = movemaster::hasMovemasterExtension(path);
  std::error_code ec;
  if (!robot_code && std::filesystem::is_regular_file(path, ec)) {
    try {
      robot_code = movemaster::isMovemasterFile(path, readTextFile(path));
    } catch (const std::exception&) {
      // unreadable: the write itself says why
    }
  }
  if (!robot_code) return {};
  return Result::refuse(fmt::format(
      "save: {} is a Movemaster program; the studio saves points as a .pts and never writes over "
      "robot code: name another file, or export",
      path));
}

// The key of each record of a section file: its section's header, its first word and how
// many records of that section began with that word before it. Comments and blank lines have
// none (""); a header's key is itself with a leading '!'.
std::vector<std::string> recordKeys(const std::vector<std::string>& lines) {
  std::vector<std::string> keys;
  std::string header;
  std::map<std::string, int> seen;
  for (const std::string& l : lines) {
    const auto f = splitFields(l);
    if (f.empty() || f[0][0] == '#') {
      keys.emplace_back();
      continue;
    }
    const bool is_header = f[0].size() > 1 && std::all_of(f[0].begin(), f[0].end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    if (is_header) {
      header.clear();
      for (const auto& w : f) header += (header.empty() ? "" : " ") + w;
      keys.push_back("!" + header);
      continue;
    }
    // A number is its value: ".8" and "0.8" begin the same record.
    const auto v = parseDouble(f[0]);
    const std::string k = header + "\n" + (v && std::isfinite(*v) ? formatNumber(*v) : f[0]);
    keys.push_back(fmt::format("{}\n{}", k, seen[k]++));
  }
  return keys;
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from < text.size()) {
    const std::size_t end = text.find('\n', from);
    out.push_back(text.substr(from, end == std::string::npos ? std::string::npos : end - from));
    if (end == std::string::npos) break;
    from = end + 1;
  }
  return out;
}

// `now` (a whole file as its writer writes it) laid out as `original` is, where `was` is what
// the writer writes of `original`: each record whose written form did not change keeps the
// original's line, comments and blank lines stay where they are, changed records are written
// anew in their place, records and sections that are new come after their section or at the
// end, and records that are gone are dropped.
std::string mergeLayout(const std::string& original, const std::string& was, const std::string& now) {
  const auto o = linesOf(original), w = linesOf(was), n = linesOf(now);
  const auto ok = recordKeys(o), wk = recordKeys(w), nk = recordKeys(n);
  std::map<std::string, std::string> was_line, now_line;
  for (std::size_t i = 0; i < w.size(); ++i) was_line[wk[i]] = w[i];
  for (std::size_t i = 0; i < n.size(); ++i) now_line[nk[i]] = n[i];
  std::set<std::string> done;
  std::string out;
  // A record of `now` the writer also writes of the original, unchanged: where the original
  // has no line for it, it said it by leaving it out (a default).
  auto same = [&](const std::string& k) {
    const auto it = was_line.find(k);
    return it != was_line.end() && it->second == now_line[k];
  };
  // The records of `now`'s section `header` not written yet, in its order.
  auto rest = [&](const std::string& header) {
    bool inside = false;
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (nk[i].starts_with('!')) inside = nk[i] == header;
      else if (inside && !nk[i].empty() && !same(nk[i]) && done.insert(nk[i]).second) out += n[i] + "\n";
    }
  };
  std::string header;
  bool keep = true;  // the current section is still in `now`
  for (std::size_t i = 0; i < o.size(); ++i) {
    const std::string& k = ok[i];
    if (k.empty()) {
      if (keep || header.empty()) out += o[i] + "\n";
      continue;
    }
    if (k.starts_with('!')) {
      if (keep && !header.empty()) rest(header);
      header = k;
      keep = now_line.count(k) > 0;
      if (keep) out += o[i] + "\n";
      done.insert(k);
      continue;
    }
    if (!keep || !now_line.count(k)) continue;
    done.insert(k);
    out += (same(k) ? o[i] : now_line[k]) + "\n";
  }
  if (keep && !header.empty()) rest(header);
  for (std::size_t i = 0; i < n.size(); ++i)  // whole sections that are new
    if (nk[i].starts_with('!') && done.insert(nk[i]).second) {
      const std::size_t at = out.size();
      rest(nk[i]);
      if (out.size() > at || !was_line.count(nk[i])) out.insert(at, n[i] + "\n");
    }
  return out;
}

}  // namespace

template <typename Models>
std::string Studio::keptLayout(const std::string& written, const Models& models) const {
  // The file the cell was opened from (or last saved to), read again: where it is not there,
  // or cannot be read as a cell, the cell is written as the writer writes it.
  std::error_code ec;
  if (cell_.path.empty() || !std::filesystem::is_regular_file(cell_.path, ec)) return written;
  try {
    const std::string original = readTextFile(cell_.path);
    const std::string dir = std::filesystem::path(cell_.path).parent_path().string();
    const std::string was = writeCell(parseCell(original, cell_.path, dir.empty() ? "." : dir, models));
    const std::string merged = mergeLayout(original, was, written);
    // The merge must read back as the cell itself, else the writer's text goes.
    if (writeCell(parseCell(merged, cell_.path, dir.empty() ? "." : dir, models)) != written) return written;
    return merged;
  } catch (const std::exception&) {
    return written;
  }
}

Result writeTextFile(const std::string& path, const std::string& text, const char* what) {
  if (Result r = checkTarget(path, what); !r) return r;
  try {
    writeFilesAtomically({{path, text}});
  } catch (const std::exception& e) {
    return Result::refuse(fmt::format("nothing written: {}", e.what()));
  }
  return {};
}

Result Studio::save(const std::optional<std::string>& program_path,
                    const std::optional<std::string>& cell_path) {
  if (!program_path && !cell_path) return Result::refuse("save: nothing to save");
  if (program_path)
    if (Result r = checkTarget(*program_path, "program"); !r || !(r = checkNotRobotCode(*program_path)))
      return r;
  if (cell_path)
    if (Result r = checkTarget(*cell_path, "cell"); !r) return r;
  if (program_path && cell_path &&
      std::filesystem::weakly_canonical(*program_path) == std::filesystem::weakly_canonical(*cell_path))
    return Result::refuse("save: the program and the cell cannot go to one file");
  std::vector<OutputFile> files;
  try {
    // Each file is read back by its reader's rules before anything is written.
    if (program_path) {
      // A .pts has no dwell (a Movemaster run's TI): a save would not be the program.
      for (const ProgramPoint& p : program_.points)
        if (p.dwell > 0)
          return Result::refuse(fmt::format(
              "save: point {} waits {} s there (the controller's TI), which a .pts cannot hold: "
              "nothing written",
              p.number, formatNumber(p.dwell)));
      std::string text = writeProgram(program_);
      (void)parseProgram(text, *program_path);
      files.push_back({*program_path, std::move(text)});
    }
    if (cell_path) {
      const auto models = [this](const std::string& name, const std::string&) {
        for (const RobotInstance& r : cell_.robots)
          if (r.model_name == name) return r.model;
        throw InputError(fmt::format("no robot model '{}' in the cell", name));
      };
      const std::string dir = std::filesystem::path(*cell_path).parent_path().string();
      const std::string written = writeCell(cell_);
      std::string text = keptLayout(written, models);
      (void)parseCell(text, *cell_path, dir.empty() ? "." : dir, models);
      files.push_back({*cell_path, std::move(text)});
    }
    writeFilesAtomically(files);  // all or none
  } catch (const std::exception& e) {
    return Result::refuse(fmt::format("nothing written: {}", e.what()));
  }
  if (program_path) {
    program_.path = *program_path;
    state_.program_dirty = false;
  }
  if (cell_path) {
    cell_.path = *cell_path;
    state_.cell_dirty = false;
    saved_X_SO_.clear();
    for (const Object& o : cell_.objects) saved_X_SO_.push_back(o.X_SO);
  }
  ++revision_;
  return {};
}

Result Studio::saveProgram(const std::string& path) { return save(path, std::nullopt); }

Result Studio::saveCell(const std::string& path) { return save(std::nullopt, path); }

}  // namespace olp::studio
