#include "engine/movemaster/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <utility>

#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/geometry/mesh.hpp"
#include "engine/path/path.hpp"
#include "engine/robot/kinematics.hpp"
#include "robots/robots.hpp"
#include "robots/rvm1/rvm1.hpp"

namespace olp::movemaster {

namespace {

// A controller position: X Y Z (mm) P R (deg).
using Position = robots::ControllerPosition;

Position plus(const Position& a, const Position& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.pitch + b.pitch, a.roll + b.roll};
}

std::string describe(const Position& p) {
  return fmt::format("{}, {}, {}, {}, {}", formatFixed(p.x, 1), formatFixed(p.y, 1),
                     formatFixed(p.z, 1), formatFixed(p.pitch, 1), formatFixed(p.roll, 1));
}

// Thrown inside the run where the controller would stop; caught by the loop, never escapes.
struct Stop {
  bool runaway = false;
  std::string message;
};

[[noreturn]] void controllerError(std::string message) {
  throw Stop{false, std::move(message)};
}

// How often an armed interrupt's bit is looked at during a move (s of robot time).
constexpr double kInterruptStep = 0.01;

// How far the hand can be from an object's surface and still close on it (mm).
constexpr double kGraspReach = 1.0;

// Whether the tool point p_O (in the object's frame) lies within the shape `s` (grown by
// kGraspReach; a mesh by its bounds `mesh_bounds`), and the width the fingers close to along
// direction u_O (a unit vector in the object's frame); nullopt when it is not between them.
std::optional<double> closingWidth(const Shape& s, const Eigen::AlignedBox3d& mesh_bounds,
                                   const Vec3& p_O, const Vec3& u_O) {
  const double g = kGraspReach;
  switch (s.kind) {
    case Shape::Kind::Box:
      if (std::abs(p_O.x()) > s.box.x() / 2 + g || std::abs(p_O.y()) > s.box.y() / 2 + g ||
          p_O.z() < -g || p_O.z() > s.box.z() + g)
        return std::nullopt;
      return std::abs(u_O.x()) * s.box.x() + std::abs(u_O.y()) * s.box.y() +
             std::abs(u_O.z()) * s.box.z();
    case Shape::Kind::Cylinder:
      if (std::hypot(p_O.x(), p_O.y()) > s.radius + g || p_O.z() < -g || p_O.z() > s.height + g)
        return std::nullopt;
      return 2 * s.radius * std::sqrt(std::max(0.0, 1 - u_O.z() * u_O.z())) +
             std::abs(u_O.z()) * s.height;
    case Shape::Kind::Sphere:
      if ((p_O - s.X_GF().translation()).norm() > s.radius + g) return std::nullopt;
      return 2 * s.radius;
    case Shape::Kind::Mesh: {
      // A mesh part by its bounding box in its own frame.
      if (mesh_bounds.isEmpty()) return std::nullopt;
      Eigen::AlignedBox3d b = mesh_bounds;
      b.min().array() -= g;
      b.max().array() += g;
      if (!b.contains(p_O)) return std::nullopt;
      return u_O.cwiseAbs().dot(mesh_bounds.sizes());
    }
  }
  return std::nullopt;
}

// The values the open input bits (those no source gives) may take in a run: bit p of the set
// is the port value p. A run without branches has them all 0; a run of --branches all starts
// with every value and narrows the set at each open test to the outcome it takes.
using OpenValues = std::bitset<PortBits{1} << kPortBits>;

// EA's interrupt on one input bit: jump to `line` when the bit is `on` (or off).
struct Interrupt {
  std::optional<Statement> by;  // the EA that armed it; none: not armed
  bool on = false;
  int line = 0;
};
using Fired = std::pair<int, Statement>;  // the line an interrupt jumps to, and its EA

class Controller {
 public:
  /// `choices`: for a run of --branches all, the outcome to take at each open input test
  /// met, in order (false: the outcome of the lowest open value, true: the other); a test
  /// past its end takes false. nullptr: no branches, every open bit 0.
  Controller(const MovemasterProgram& prog, const Cell& cell, const RunSettings& s,
             const std::vector<bool>* choices = nullptr)
      : prog_(prog),
        robot_(cell.robots.front()),
        m_(robot_.model),
        settings_(s),
        choices_(choices),
        cell_objects_(cell.objects) {
    if (choices_)
      open_.set();
    else
      open_.set(0);
    X_WT_ = robot_.X_WT;
    for (const Object& o : cell.objects) {
      objects_.push_back(&o);
      X_SO_.push_back(o.X_SO);
      mesh_bounds_.push_back(o.shape.kind == Shape::Kind::Mesh && !o.physics.fixed
                                 ? meshBounds(shapeMesh(o.shape))
                                 : Eigen::AlignedBox3d());
    }
    out_.path = prog.path;
    grip_ = m_.gripper.stroke;
    if (m_.origin.size() > 0) origin_ = m_.origin;
    if (settings_.io) settings_.io->start();
  }

  Program run() {
    try {
      bool ran = false;
      for (const Statement& st : prog_.direct) {
        if (st.spec->name == "RN") {
          ran = true;
          const int from = st.has(0) ? st.integer(0) : 0;
          const int to = st.has(1) ? st.integer(1) : kMaxLine;
          runStored(st, from, to);
        } else {
          step(st);
          execute(st, nullptr);
        }
      }
      if (!ran && !prog_.stored.empty()) runStored(prog_.stored.front(), 0, kMaxLine);
    } catch (const Stop& stop) {
      out_.stop = ProgramStop{stop.runaway, current_ ? current_->file_line : 0,
                              current_ ? current_->text : std::string(), stop.message};
    }
    // Every point holds a flag for each object, copies made after it included.
    for (std::vector<bool>& row : out_.held) row.resize(objects_.size(), false);
    return std::move(out_);
  }

  // For a controller that takes commands as they come (Interpreter): one direct command, RN
  // running the stored lines; the controller's stop, if it stops. Each command starts with no
  // loop or call open, as RN does.
  std::optional<ProgramStop> runOne(const Statement& st) {
    steps_ = 0;
    loop_from_ = loop_to_ = nullptr;
    calls_.clear();
    loops_.clear();
    try {
      if (st.spec->name == "RN")
        runStored(st, st.has(0) ? st.integer(0) : 0, st.has(1) ? st.integer(1) : kMaxLine);
      else {
        step(st);
        execute(st, nullptr);
      }
    } catch (const Stop& stop) {
      return ProgramStop{stop.runaway, current_ ? current_->file_line : 0,
                         current_ ? current_->text : std::string(), stop.message};
    }
    return std::nullopt;
  }
  const Program& trace() const { return out_; }
  double robotTime() const { return time_; }
  std::optional<Position> where() const {
    if (!q_) return std::nullopt;
    return robots::controllerPosition(m_, *q_, X_WT_);
  }
  const std::optional<Position>& positionAt(int a) const {
    return positions_[static_cast<size_t>(a)];
  }
  int counterAt(int c) const { return counters_[static_cast<size_t>(c)]; }
  int internalRegister() const { return register_; }
  bool handClosed() const { return closed_; }
  int gripFlag() const { return grip_flag_; }
  int positionFlag(int a) const {
    return positions_[static_cast<size_t>(a)] ? flags_[static_cast<size_t>(a)] : -1;
  }
  std::array<int, 3> gripPressure() const { return grip_pressure_; }
  /// The program the controller's DL deletes lines of: the interpreter's own (a run's program
  /// is fixed by the reader, which has applied its DLs).
  void ownProgram(MovemasterProgram* p) { own_ = p; }
  /// The outcome taken at each open input test met (BranchRun::outcomes), and the choice.
  const std::vector<std::string>& outcomes() const { return outcomes_; }
  const std::vector<bool>& taken() const { return taken_; }

 private:
  // Counts a command; past the bounds the run stops.
  void step(const Statement& st) {
    current_ = &st;
    if (++steps_ > settings_.max_steps)
      throw Stop{true, fmt::format("more than {} commands run{}", settings_.max_steps, loopText())};
  }

  std::string loopText() const {
    if (!loop_to_) return "";
    return fmt::format(": the loop of lines {}..{} (stored lines {}..{}) does not end",
                       loop_to_->file_line, loop_from_->file_line, loop_to_->number,
                       loop_from_->number);
  }

  // The index of stored line `number`, or a controller error.
  size_t indexOf(int number) const {
    const auto& s = prog_.stored;
    const auto it = std::lower_bound(s.begin(), s.end(), number,
                                     [](const Statement& a, int n) { return a.number < n; });
    if (it == s.end() || it->number != number)
      controllerError(fmt::format("line {} does not exist", number));
    return static_cast<size_t>(it - s.begin());
  }

  void runStored(const Statement& rn, int from, int to) {
    const auto& s = prog_.stored;
    if (s.empty()) {
      current_ = &rn;
      controllerError("RN: no program is stored");
    }
    size_t pc = from ? indexOf(from) : 0;
    in_stored_ = true;
    while (pc < s.size() && s[pc].number <= to) {
      // An armed interrupt whose bit is as it waits for jumps before the command runs.
      if (const auto to_line = interruptAt(time_)) {
        pc = jumpIndex(*to_line);
        continue;
      }
      const Statement& st = s[pc];
      step(st);
      size_t next = pc + 1;
      if (!execute(st, &next)) break;
      if (pending_jump_) next = jumpIndex(*std::exchange(pending_jump_, std::nullopt));
      if (next <= pc) loop_from_ = &st, loop_to_ = &s[next];
      pc = next;
    }
    in_stored_ = false;
  }

  // The index of stored line `number` an interrupt jumps to; the error, if it does not exist,
  // is the EA's that armed it.
  size_t jumpIndex(Fired to) {
    fired_by_ = std::move(to.second);
    current_ = &fired_by_;
    return indexOf(to.first);
  }

  // The line an armed interrupt (EA) jumps to at time t, with the EA that armed it, and the
  // interrupt disarmed; nullopt when none is armed or its bit is not yet as it waits for. An
  // open bit reads as ID reads it.
  std::optional<Fired> interruptAt(double t) {
    if (armed_ == 0) return std::nullopt;
    const InputPort in = readInputs(t);
    const PortBits port = portValue(in, open_._Find_first());
    for (int b = 0; b < kPortBits; ++b) {
      Interrupt& i = interrupts_[static_cast<size_t>(b)];
      if (!i.by || ((port >> b) & 1U) != (i.on ? 1U : 0U)) continue;
      Fired fired{i.line, std::move(*i.by)};
      i = {};
      --armed_;
      return fired;
    }
    return std::nullopt;
  }

  int counter(const Statement& st, size_t i) {
    return counters_[static_cast<size_t>(st.integer(i))];
  }
  void setCounter(int c, long v) {
    if (v < -32768 || v > 32767)
      controllerError(fmt::format("counter {} out of -32768..32767 ({})", c, v));
    counters_[static_cast<size_t>(c)] = static_cast<int>(v);
  }

  const Position& position(int a) const {
    const auto& p = positions_[static_cast<size_t>(a)];
    if (!p) controllerError(fmt::format("position {} is not defined", a));
    return *p;
  }

  // Pose X_0T the controller reads from a position with the current tool length.
  Pose toolPose(const Position& p) const { return robots::toolPoseFromController(m_, p, X_WT_); }

  // The joints the controller moves to for tool pose X_0T: the solution with the waist toward
  // the tool point, in range, nearest to where the arm is.
  // What a move goes to, for a message: made only when the controller stops on it.
  using What = std::function<std::string()>;

  JointVector solve(const Pose& X_0T, const What& what, const JointVector* from = nullptr) const {
    const JointVector hint = from ? *from : q_ ? *q_ : JointVector::Zero(m_.dof());
    const robots::IkResult r = robots::solveIk(m_, X_0T, X_WT_, &hint);
    const robots::IkSolution* best = nullptr;
    double best_d = std::numeric_limits<double>::infinity();
    for (const auto& s : r.solutions) {
      if (!s.in_range || !s.branch.starts_with("front")) continue;
      const double d = (s.q - hint).norm();
      if (d < best_d) best = &s, best_d = d;
    }
    if (!best)
      controllerError(fmt::format(
          "{} cannot be reached{}", what(),
          r.unreachable.empty() ? std::string(" within the joint ranges") : ": " + r.unreachable));
    return best->q;
  }

  JointVector solve(const Position& p, const What& what, const JointVector* from = nullptr) const {
    return solve(toolPose(p), [&] { return fmt::format("{} ({})", what(), describe(p)); }, from);
  }

  Pose X_ST(const JointVector& q) const {
    return forwardKinematics(m_, q, robot_.X_SB, robot_.X_WT).X_ST;
  }

  // The hand state at joints q after it is set to `closed` at time t: the opening, the object
  // it holds. It closes on the cell's objects where the run left them and on the parts the
  // devices carry or made where they are at t (IoSource::parts).
  void setHand(bool closed, const JointVector& q, double t) {
    if (closed && !closed_) {
      const Pose X = X_ST(q);
      grip_ = 0;
      std::vector<LoosePart> loose = settings_.io ? settings_.io->parts(t) : std::vector<LoosePart>{};
      for (const LoosePart& p : loose)
        if (static_cast<size_t>(p.object) == objects_.size()) {
          // A copy a feeder made: an object of the run from now on.
          const Object& pattern = cell_objects_[static_cast<size_t>(p.pattern)];
          objects_.push_back(&pattern);
          X_SO_.push_back(p.X_SO);
          mesh_bounds_.push_back(mesh_bounds_[static_cast<size_t>(p.pattern)]);
        }
      std::vector<std::optional<Pose>> at(X_SO_.begin(), X_SO_.end());
      std::vector<bool> is_loose(objects_.size(), false);
      for (const LoosePart& p : loose) {
        const size_t i = static_cast<size_t>(p.object);
        at[i] = p.present ? std::optional<Pose>(p.X_SO) : std::nullopt;
        is_loose[i] = true;
      }
      for (size_t i = 0; i < objects_.size(); ++i) {
        if (objects_[i]->physics.fixed || !at[i]) continue;
        const Pose X_OS = at[i]->inverse();
        const Vec3 p_O = X_OS * X.translation();
        const Vec3 u_O = X_OS.linear() * X.linear().col(0);
        if (const auto w = closingWidth(objects_[i]->shape, mesh_bounds_[i], p_O, u_O)) {
          held_ = static_cast<int>(i);
          X_SO_[i] = *at[i];
          X_TO_ = X.inverse() * X_SO_[i];
          grip_ = std::min(*w, m_.gripper.stroke);
          if (is_loose[i]) settings_.io->take(t, static_cast<int>(i));
          break;
        }
      }
    } else if (!closed && closed_) {
      if (held_ >= 0) X_SO_[static_cast<size_t>(held_)] = X_ST(q) * X_TO_;
      held_ = -1;
      grip_ = m_.gripper.stroke;
    }
    closed_ = closed;
  }

  // The point of the trace at joints q, with the hand as it is now. A via point (MC) is passed
  // through without stopping; the move is timed at the S/E point that ends it.
  ProgramPoint pointAt(const JointVector& q, bool line, int k, double dwell, bool via) const {
    ProgramPoint pt;
    pt.number = static_cast<int>(out_.points.size()) + 1;
    via = via && !out_.points.empty();
    pt.segment = via ? stops_ : stops_ + 1;
    pt.via = via ? out_.points.back().via + 1 : 0;
    pt.speed = speed_;
    pt.accel_high = high_;
    for (int j = 0; j < m_.dof(); ++j) pt.joints[static_cast<size_t>(j)] = q[j];
    pt.grip = grip_;
    pt.interp = line && q_ ? 'L' : 'J';
    pt.line_steps = line && q_ ? k : 0;
    pt.dwell = dwell;
    return pt;
  }

  // s of robot time the move from the trace's last S/E point to the S/E point pt takes (0 for
  // the first), timed as the path times it.
  double moveTime(const Statement& st, const ProgramPoint& pt) {
    if (out_.points.empty()) return 0;
    out_.points.push_back(pt);
    out_.lines.push_back(st.file_line);
    double d = 0;
    try {
      d = timeSegment(m_, robot_.X_WT, out_, last_stop_, out_.points.size() - 1).duration;
    } catch (const InputError& e) {
      out_.points.pop_back();
      out_.lines.pop_back();
      // A straight line the arm cannot run: the controller stops on it.
      controllerError(e.message());
    }
    out_.points.pop_back();
    out_.lines.pop_back();
    return d;
  }

  // A point of the trace at joints q.
  void addPoint(const Statement& st, const JointVector& q, bool line = false, int k = 0,
                double dwell = 0, bool via = false) {
    const ProgramPoint pt = pointAt(q, line, k, dwell, via);
    via = pt.via > 0;
    stops_ = pt.segment;
    std::vector<bool> held(objects_.size(), false);
    if (held_ >= 0) held[static_cast<size_t>(held_)] = true;
    out_.points.push_back(pt);
    out_.lines.push_back(st.file_line);
    out_.commands.push_back(st.text);
    out_.held.push_back(std::move(held));
    q_ = q;
    // The robot time of the move to this point, timed as the path times it.
    const size_t end = out_.points.size() - 1;
    if (!via && end > 0) {
      const double t0 = time_;
      try {
        time_ += timeSegment(m_, robot_.X_WT, out_, last_stop_, end).duration;
      } catch (const InputError& e) {
        // A straight line the arm cannot run: the controller stops on it.
        popPoint();
        controllerError(e.message());
      }
      if (in_stored_ && armed_ > 0) interruptDuring(st, t0);
    }
    if (!via) last_stop_ = out_.points.size() - 1;
    if (time_ > settings_.max_time)
      throw Stop{true, fmt::format("more than {} s of robot time{}",
                                   formatNumber(settings_.max_time), loopText())};
  }

  // Takes the trace's last point back.
  void popPoint() {
    out_.points.pop_back();
    out_.lines.pop_back();
    out_.commands.pop_back();
    out_.held.pop_back();
    --stops_;
  }

  // An interrupt armed during the move that ends at the trace's last point, from t0 to the
  // clock: where its bit comes to be as it waits for (looked at every kInterruptStep s), the
  // arm stops at the point the path has reached then, the move to that point timed as a move
  // of its own, and the jump is left for the run to take after the command.
  void interruptDuring(const Statement& st, double t0) {
    const double t1 = time_;
    for (double t = t0 + kInterruptStep;; t = std::min(t + kInterruptStep, t1)) {
      if (const auto to = interruptAt(t)) {
        pending_jump_ = to;
        if (t < t1) cutMove(st, t0, t - t0);
        return;
      }
      if (t >= t1) return;
    }
  }

  // Ends the move to the last point (from the S/E point before it, through its via points)
  // where the path is `dt` s after it starts.
  void cutMove(const Statement& st, double t0, double dt) {
    Program seg;
    seg.path = out_.path;
    seg.points.assign(out_.points.begin() + static_cast<long>(last_stop_), out_.points.end());
    seg.lines.assign(out_.lines.begin() + static_cast<long>(last_stop_), out_.lines.end());
    for (size_t i = 0; i < seg.points.size(); ++i) seg.points[i].number = static_cast<int>(i) + 1;
    const JointVector q = Path::build(m_, seg, robot_.X_WT).q(dt);
    ProgramPoint end = out_.points.back();
    std::vector<bool> held = out_.held.back();
    while (out_.points.size() > last_stop_ + 1) popPoint();
    stops_ = out_.points.back().segment;
    end.number = static_cast<int>(out_.points.size()) + 1;
    end.segment = ++stops_;
    end.via = 0;
    end.interp = 'J';
    end.line_steps = 0;
    for (int j = 0; j < m_.dof(); ++j) end.joints[static_cast<size_t>(j)] = q[j];
    out_.points.push_back(end);
    out_.lines.push_back(st.file_line);
    out_.commands.push_back(st.text);
    out_.held.push_back(std::move(held));
    q_ = q;
    time_ = t0 + timeSegment(m_, robot_.X_WT, out_, last_stop_, out_.points.size() - 1).duration;
  }

  // A move to joints q, the hand set on the way when the command says O or C: it closes as the
  // arm arrives.
  void moveTo(const Statement& st, const JointVector& q, std::optional<char> hand,
              bool line = false, int k = 0) {
    if (hand) {
      double t = time_;
      if (*hand == 'C' && !closed_ && settings_.io) {
        ProgramPoint closing = pointAt(q, line, k, 0, false);
        closing.grip = 0;
        t += moveTime(st, closing);
      }
      setHand(*hand == 'C', q, t);
    }
    addPoint(st, q, line, k);
  }

  std::optional<char> handArg(const Statement& st, size_t i) const {
    if (!st.has(i)) return std::nullopt;
    return st.args[i].letter;
  }

  const JointVector& here(const Statement& st) const {
    if (!q_)
      controllerError(fmt::format(
          "{} needs the arm's position, and no absolute move has set it yet", st.spec->name));
    return *q_;
  }

  void jump(size_t* next, int number) { *next = indexOf(number); }

  // The input port as the command now running reads it.
  InputPort readInputs() { return readInputs(time_); }
  InputPort readInputs(double t) {
    if (!settings_.io) return {};
    InputPort in = settings_.io->inputs(t, out_);
    in.known &= kAllBits;
    in.value &= in.known;
    return in;
  }

  // The port's value for open bits p.
  static PortBits portValue(const InputPort& in, size_t p) {
    return in.value | (static_cast<PortBits>(p) & ~in.known & kAllBits);
  }

  // Whether an input test holds, `holds(p)` for each value p the open bits may have. Where
  // both outcomes are possible the run branches: it takes its choice and narrows the open
  // values to it, and says which it took (`yes`/`no`: the outcome in words).
  bool test(const Statement& st, const std::function<bool(size_t)>& holds, std::string_view yes,
            std::string_view no) {
    OpenValues when_true, when_false;
    for (size_t p = open_._Find_first(); p < open_.size(); p = open_._Find_next(p))
      (holds(p) ? when_true : when_false).set(p);
    if (when_false.none()) return true;
    if (when_true.none()) return false;
    // The first outcome is the lowest open value's, so that run 1 is the run without branches.
    const bool first = when_true.test(open_._Find_first());
    const size_t k = taken_.size();
    const bool other = choices_ && k < choices_->size() && (*choices_)[k];
    taken_.push_back(other);
    const bool result = other ? !first : first;
    open_ = result ? when_true : when_false;
    outcomes_.push_back(
        fmt::format("{}:{}: {}: {}", prog_.path, st.file_line, st.text, result ? yes : no));
    return result;
  }

  void setOutputs(PortBits bits) {
    const PortBits changed = (bits ^ outputs_) & kAllBits;
    outputs_ = bits & kAllBits;
    if (settings_.io) settings_.io->outputs(time_, outputs_, changed, out_);
  }

  // Runs one command; false at ED.
  bool execute(const Statement& st, size_t* next) {
    const std::string_view n = st.spec->name;
    auto I = [&](size_t i) { return st.integer(i); };
    auto V = [&](size_t i) { return st.args[i].value; };
    if (n == "MO" || n == "MS") {
      const Position& p = position(I(0));
      const JointVector q = solve(p, [&] { return fmt::format("position {}", I(0)); });
      last_position_ = I(0);
      if (n == "MO")
        moveTo(st, q, handArg(st, 1));
      else
        moveTo(st, q, handArg(st, 2), true, I(1));
    } else if (n == "MJ") {
      JointVector q = here(st);
      // Waist, shoulder, elbow, wrist pitch; the controller's roll R is -theta5.
      for (int j = 0; j < std::min(4, m_.dof()); ++j) q[j] += V(static_cast<size_t>(j));
      if (m_.dof() > 4) q[4] -= V(4);
      for (int j = 0; j < m_.dof(); ++j) {
        const Joint& jt = m_.joints[static_cast<size_t>(j)];
        if (q[j] < jt.min || q[j] > jt.max)
          controllerError(fmt::format("MJ takes {} to {} deg, outside {}..{}", jt.name,
                                      formatFixed(q[j], 1), formatNumber(jt.min),
                                      formatNumber(jt.max)));
      }
      moveTo(st, q, std::nullopt);
    } else if (n == "MP") {
      const Position p{V(0), V(1), V(2), V(3), V(4)};
      moveTo(st, solve(p, [] { return std::string("the position"); }), std::nullopt);
    } else if (n == "MA") {
      const Position p = plus(position(I(0)), position(I(1)));
      last_position_ = I(0);
      moveTo(st, solve(p, [&] { return fmt::format("position {} + {}", I(0), I(1)); }), handArg(st, 2));
    } else if (n == "MT") {
      Pose X = toolPose(position(I(0)));
      // The approach axis: the tool frame's z points from the tool point back to the wrist.
      X.translation() -= V(1) * X.linear().col(2);
      last_position_ = I(0);
      moveTo(
          st,
          solve(X, [&] { return fmt::format("position {} moved {} mm along the tool", I(0), formatNumber(V(1))); }),
          handArg(st, 2));
    } else if (n == "DW") {
      const Position c = robots::controllerPosition(m_, here(st), X_WT_);
      const Position p = plus(c, {V(0), V(1), V(2), 0, 0});
      moveTo(st, solve(p, [] { return std::string("the position"); }), std::nullopt);
    } else if (n == "IP" || n == "DP") {
      int a = last_position_;
      do a += n == "IP" ? 1 : -1;
      while (a >= 1 && a <= kMaxPosition && !positions_[static_cast<size_t>(a)]);
      if (a < 1 || a > kMaxPosition)
        controllerError(fmt::format("no defined position {} position {}",
                                    n == "IP" ? "after" : "before", last_position_));
      last_position_ = a;
      moveTo(st, solve(position(a), [&] { return fmt::format("position {}", a); }), std::nullopt);
    } else if (n == "MC") {
      // Through positions a..b without stopping: those between are via points of one move.
      const int a = I(0), b = I(1), dir = b >= a ? 1 : -1;
      std::vector<JointVector> qs;
      qs.reserve(static_cast<size_t>(std::abs(b - a)) + 1);
      for (int k = a;; k += dir) {
        qs.push_back(solve(
            position(k), [&] { return fmt::format("position {}", k); },
            qs.empty() ? nullptr : &qs.back()));
        if (k == b) break;
      }
      last_position_ = b;
      for (size_t i = 0; i < qs.size(); ++i) addPoint(st, qs[i], false, 0, 0, i + 1 < qs.size());
    } else if (n == "NT") {
      if (m_.nest.size() == 0)
        controllerError(fmt::format(
            "robot {} has no nest (CONTROLLER POSITIONS nest in its .robot)", m_.name));
      moveTo(st, m_.nest, std::nullopt);
    } else if (n == "OG") {
      if (!origin_)
        controllerError(fmt::format("robot {} has no origin (CONTROLLER POSITIONS origin in its "
                                    ".robot) and no HO has set one",
                                    m_.name));
      moveTo(st, *origin_, std::nullopt);
    } else if (n == "HO") {
      origin_ = here(st);
    } else if (n == "GF") {
      grip_flag_ = I(0);
    } else if (n == "GP") {
      grip_pressure_ = {I(0), I(1), I(2)};
    } else if (n == "EA") {
      Interrupt& i = interrupts_[static_cast<size_t>(I(0))];
      if (!i.by) ++armed_;
      i = {st, st.args[0].letter == '+', I(1)};
    } else if (n == "DA") {
      Interrupt& i = interrupts_[static_cast<size_t>(I(0))];
      if (i.by) --armed_;
      i = {};
    } else if (n == "DL") {
      // A run's program has its DLs applied by the reader; the interpreter's is its own.
      if (own_) {
        auto& lines = own_->stored;
        const int a = I(0), b = st.has(1) ? I(1) : I(0);
        std::erase_if(lines, [&](const Statement& l) {
          return l.number >= std::min(a, b) && l.number <= std::max(a, b);
        });
      }
    } else if (n == "TI") {
      if (q_) addPoint(st, *q_, false, 0, 0.1 * I(0));
    } else if (n == "GO" || n == "GC") {
      if (q_) {
        setHand(n == "GC", *q_, time_);
        addPoint(st, *q_);
      } else {
        closed_ = n == "GC";
        grip_ = closed_ ? 0 : m_.gripper.stroke;
      }
    } else if (n == "PD") {
      positions_[static_cast<size_t>(I(0))] = Position{V(1), V(2), V(3), V(4), V(5)};
      flags_[static_cast<size_t>(I(0))] = grip_flag_;
    } else if (n == "HE") {
      positions_[static_cast<size_t>(I(0))] = robots::controllerPosition(m_, here(st), X_WT_);
      flags_[static_cast<size_t>(I(0))] = closed_ ? 1 : 0;
    } else if (n == "PL") {
      positions_[static_cast<size_t>(I(0))] = position(I(1));
      flags_[static_cast<size_t>(I(0))] = flags_[static_cast<size_t>(I(1))];
    } else if (n == "PX") {
      std::swap(positions_[static_cast<size_t>(I(0))], positions_[static_cast<size_t>(I(1))]);
      std::swap(flags_[static_cast<size_t>(I(0))], flags_[static_cast<size_t>(I(1))]);
    } else if (n == "SF") {
      positions_[static_cast<size_t>(I(0))] = plus(position(I(0)), position(I(1)));
    } else if (n == "PC") {
      const int a = I(0), b = st.has(1) ? I(1) : I(0);
      for (int k = std::min(a, b); k <= std::max(a, b); ++k)
        positions_[static_cast<size_t>(k)].reset();
    } else if (n == "PA") {
      pallets_[static_cast<size_t>(I(0))] = {I(1), I(2)};
    } else if (n == "PT") {
      pallet(I(0));
    } else if (n == "GT") {
      jump(next, I(0));
    } else if (n == "GS") {
      if (calls_.size() >= kMaxNesting)
        controllerError(fmt::format("GS nested deeper than {} calls", kMaxNesting));
      calls_.push_back(*next);
      jump(next, I(0));
    } else if (n == "RT") {
      if (calls_.empty()) controllerError("RT without GS");
      *next = calls_.back();
      calls_.pop_back();
    } else if (n == "RC") {
      if (loops_.size() >= kMaxNesting)
        controllerError(fmt::format("RC nested deeper than {} loops", kMaxNesting));
      loops_.push_back({*next, I(0)});
    } else if (n == "NX") {
      if (loops_.empty()) controllerError("NX without RC");
      if (--loops_.back().second > 0)
        *next = loops_.back().first;
      else
        loops_.pop_back();
    } else if (n == "ED") {
      return false;
    } else if (n == "CP") {
      register_ = counter(st, 0);
      register_port_ = false;
    } else if (n == "EQ" || n == "NE" || n == "LG" || n == "SM") {
      const int v = I(0);
      auto holds = [&](long r) {
        return n == "EQ" ? r == v : n == "NE" ? r != v : n == "LG" ? r > v : r < v;
      };
      bool go = false;
      if (!register_port_) {
        go = holds(register_);
      } else {
        // The register holds the input port ID or IN read: its open bits may branch.
        const InputPort in = register_in_;
        const std::string w = std::to_string(v);
        const auto [yes, no] =
            n == "EQ" ? std::pair{"the input port reads " + w, "the input port does not read " + w}
            : n == "NE"
                ? std::pair{"the input port does not read " + w, "the input port reads " + w}
            : n == "LG" ? std::pair{"the input port reads more than " + w,
                                    "the input port reads " + w + " or less"}
                        : std::pair{"the input port reads less than " + w,
                                    "the input port reads " + w + " or more"};
        go = test(
            st, [&](size_t p) { return holds(static_cast<long>(portValue(in, p))); }, yes, no);
      }
      if (go) jump(next, I(1));
    } else if (n == "SC") {
      setCounter(I(0), st.has(1) ? I(1) : 0);
    } else if (n == "IC" || n == "DC") {
      setCounter(I(0), static_cast<long>(counter(st, 0)) + (n == "IC" ? 1 : -1));
    } else if (n == "TB") {
      const InputPort in = readInputs();
      const PortBits b = PortBits{1} << I(0);
      const bool want_on = st.args[0].letter == '+';
      const std::string bit = fmt::format("input bit {} ", I(0));
      const bool on = test(
          st, [&](size_t p) { return (portValue(in, p) & b) != 0; }, bit + "on", bit + "off");
      if (on == want_on) jump(next, I(1));
    } else if (n == "ID" || n == "IN") {
      // IN's handshake with the device (its strobe) is not simulated: it reads as ID does.
      register_in_ = readInputs();
      register_port_ = true;
      register_ = static_cast<int>(portValue(register_in_, open_._Find_first()));
    } else if (n == "OB") {
      const PortBits b = PortBits{1} << I(0);
      setOutputs(st.args[0].letter == '+' ? outputs_ | b : outputs_ & ~b);
    } else if (n == "OD" || n == "OT") {
      // OT's handshake (its strobe) is not simulated: it writes as OD does.
      setOutputs(static_cast<PortBits>(I(0)));
    } else if (n == "TL") {
      X_WT_.translation().z() = rvm1::kFlangeLength + V(0);
    } else if (n == "SP") {
      speed_ = I(0);
      high_ = !st.has(1) || st.args[1].letter == 'H';
    }
    // NW: the reader has taken it before every stored line; queries answer nothing in a run.
    // RS: a run stops at the controller's first error, so there is never one to reset.
    return true;
  }

  // PT i: pallet i's grid point (docs/movemaster.md, "Pallets").
  void pallet(int i) {
    const auto [cols, rows] = pallets_[static_cast<size_t>(i)];
    if (cols == 0) controllerError(fmt::format("pallet {} is not assigned (PA {}, j, k)", i, i));
    const int c = counters_[static_cast<size_t>(10 * i + 1)];
    const int r = counters_[static_cast<size_t>(10 * i + 2)];
    if (c < 1 || c > cols || r < 1 || r > rows)
      controllerError(
          fmt::format("pallet {}: counters {} and {} hold {} and {}, outside 1..{} and 1..{}", i,
                      10 * i + 1, 10 * i + 2, c, r, cols, rows));
    const Position& start = position(10 * i + 1);
    const Position& end_col = position(10 * i + 2);
    const Position& end_row = position(10 * i + 3);
    const Position& corner = position(10 * i + 4);
    const double u = cols > 1 ? (c - 1.0) / (cols - 1.0) : 0.0;
    const double v = rows > 1 ? (r - 1.0) / (rows - 1.0) : 0.0;
    auto mix = [&](double Position::*f) {
      return (1 - u) * (1 - v) * start.*f + u * (1 - v) * end_col.*f + (1 - u) * v * end_row.*f +
             u * v * corner.*f;
    };
    positions_[static_cast<size_t>(10 * i)] =
        Position{mix(&Position::x), mix(&Position::y), mix(&Position::z), mix(&Position::pitch),
                 mix(&Position::roll)};
    flags_[static_cast<size_t>(10 * i)] = flags_[static_cast<size_t>(10 * i + 1)];
  }

  const MovemasterProgram& prog_;
  const RobotInstance& robot_;
  const RobotModel& m_;
  RunSettings settings_;
  const std::vector<bool>* choices_ = nullptr;
  OpenValues open_;
  std::vector<bool> taken_;
  std::vector<std::string> outcomes_;
  InputPort register_in_;       // the port ID or IN last read ...
  bool register_port_ = false;  // ... and whether the register holds it (not CP's counter)
  Pose X_WT_;
  Program out_;
  const Statement* current_ = nullptr;
  const Statement* loop_from_ = nullptr;  // the last jump back: from this line ...
  const Statement* loop_to_ = nullptr;    // ... to this one
  long steps_ = 0;
  double time_ = 0;
  std::array<std::optional<Position>, kMaxPosition + 1> positions_{};
  std::array<int, kMaxCounter + 1> counters_{};
  std::array<std::pair<int, int>, kMaxPallet + 1> pallets_{};
  int register_ = 0;
  PortBits outputs_ = 0;
  int speed_ = 4;
  bool high_ = true;
  bool closed_ = false;
  double grip_ = 0;
  int held_ = -1;
  Pose X_TO_ = Pose::Identity();
  std::optional<JointVector> q_;
  int last_position_ = 0;
  std::optional<JointVector> origin_;  // where OG goes: the model's origin until HO sets one
  int grip_flag_ = 0;
  std::array<int, 3> grip_pressure_{10, 10, 3};
  std::array<int, kMaxPosition + 1> flags_{};  // the grip flag stored with each position
  std::array<Interrupt, kPortBits> interrupts_{};
  int armed_ = 0;
  std::optional<Fired> pending_jump_;  // fired during a move
  Statement fired_by_;                 // the EA of the last interrupt that fired
  bool in_stored_ = false;  // running stored lines, where an interrupt can jump
  int stops_ = 0;           // S/E points in the trace
  size_t last_stop_ = 0;    // the index of the last of them
  MovemasterProgram* own_ = nullptr;
  std::vector<size_t> calls_;
  std::vector<std::pair<size_t, int>> loops_;  // first line's index, passes left
  const std::vector<Object>& cell_objects_;
  /// The cell's objects, then the copies the devices made that the hand met (LoosePart).
  std::vector<const Object*> objects_;
  std::vector<Pose> X_SO_;
  std::vector<Eigen::AlignedBox3d> mesh_bounds_;  // a free mesh part's bounds in its frame
};

}  // namespace

Program runProgram(const MovemasterProgram& prog, const Cell& cell, const RunSettings& s) {
  if (cell.robots.empty())
    throw InputError(cell.path, cell.last_line, "the cell has no robot (no ROBOT MODELS section)");
  Program p = Controller(prog, cell, s).run();
  if (p.points.empty() && !p.stop)
    throw InputError(prog.path, 0,
                     "expected a program that moves the robot; this one makes no move");
  return p;
}

// The interpreter's state: its stored lines, which the controller reads at RN, and the
// controller. Held through a pointer without its type, since the controller's type is this
// file's own.
struct Interpreter::Impl {
  std::shared_ptr<void> state;
};

namespace {

struct InterpreterState {
  InterpreterState(const Cell& cell, const RunSettings& s) : controller(prog, cell, s) {
    controller.ownProgram(&prog);
  }
  MovemasterProgram prog;
  Controller controller;
};

InterpreterState& stateOf(const std::shared_ptr<void>& state) {
  return *static_cast<InterpreterState*>(state.get());
}

}  // namespace

Interpreter::Interpreter(const Cell& cell, const RunSettings& s) {
  if (cell.robots.empty())
    throw InputError(cell.path, cell.last_line, "the cell has no robot (no ROBOT MODELS section)");
  impl_ = std::make_unique<Impl>();
  impl_->state = std::make_shared<InterpreterState>(cell, s);
}

Interpreter::~Interpreter() = default;

void Interpreter::store(Statement st) {
  auto& s = stateOf(impl_->state).prog.stored;
  const auto it = std::lower_bound(s.begin(), s.end(), st.number,
                                   [](const Statement& a, int n) { return a.number < n; });
  if (it != s.end() && it->number == st.number)
    *it = std::move(st);
  else
    s.insert(it, std::move(st));
}

void Interpreter::clearProgram() {
  stateOf(impl_->state).prog.stored.clear();
}

std::optional<ProgramStop> Interpreter::execute(const Statement& st) {
  return stateOf(impl_->state).controller.runOne(st);
}

const Statement* Interpreter::storedLine(int number) const {
  const auto& s = stateOf(impl_->state).prog.stored;
  const auto it = std::lower_bound(s.begin(), s.end(), number,
                                   [](const Statement& a, int n) { return a.number < n; });
  return it != s.end() && it->number == number ? &*it : nullptr;
}

std::optional<robots::ControllerPosition> Interpreter::where() const {
  return stateOf(impl_->state).controller.where();
}
std::optional<robots::ControllerPosition> Interpreter::position(int a) const {
  return stateOf(impl_->state).controller.positionAt(a);
}
int Interpreter::counter(int c) const {
  return stateOf(impl_->state).controller.counterAt(c);
}
int Interpreter::internalRegister() const {
  return stateOf(impl_->state).controller.internalRegister();
}
bool Interpreter::handClosed() const {
  return stateOf(impl_->state).controller.handClosed();
}
int Interpreter::gripFlag() const {
  return stateOf(impl_->state).controller.gripFlag();
}
int Interpreter::positionFlag(int a) const {
  return stateOf(impl_->state).controller.positionFlag(a);
}
std::array<int, 3> Interpreter::gripPressure() const {
  return stateOf(impl_->state).controller.gripPressure();
}
double Interpreter::robotTime() const {
  return stateOf(impl_->state).controller.robotTime();
}
const Program& Interpreter::trace() const {
  return stateOf(impl_->state).controller.trace();
}

Branches runBranches(const MovemasterProgram& prog, const Cell& cell, const RunSettings& s,
                     int max_branches) {
  if (cell.robots.empty())
    throw InputError(cell.path, cell.last_line, "the cell has no robot (no ROBOT MODELS section)");
  Branches b;
  // Each run to make is the choices that lead to it; the earliest differences first.
  std::deque<std::vector<bool>> todo = {{}};
  while (!todo.empty() && static_cast<int>(b.runs.size()) < max_branches) {
    const std::vector<bool> choices = std::move(todo.front());
    todo.pop_front();
    Controller c(prog, cell, s, &choices);
    BranchRun r{c.run(), {}};
    r.outcomes = c.outcomes();
    if (r.trace.points.empty() && !r.trace.stop)
      throw InputError(prog.path, 0,
                       "expected a program that moves the robot; this one makes no move");
    // The other outcome of every open test this run met past the choices it was given.
    const std::vector<bool>& taken = c.taken();
    for (size_t j = choices.size(); j < taken.size(); ++j) {
      std::vector<bool> alt(taken.begin(), taken.begin() + static_cast<long>(j));
      alt.push_back(!taken[j]);
      todo.push_back(std::move(alt));
    }
    b.runs.push_back(std::move(r));
  }
  b.left = todo.size();
  return b;
}

Program loadAndRun(const std::string& path, const Cell& cell, const RunSettings& s) {
  return runProgram(loadMovemaster(path), cell, s);
}

void annotateReport(Report& r, const Program& p) {
  if (p.commands.empty() && !p.stop) return;
  auto tag = [&](Finding& f, int point) {
    if (point < 1 || point > static_cast<int>(p.commands.size())) return;
    f.line = p.lines[static_cast<size_t>(point - 1)];
    f.command = p.commands[static_cast<size_t>(point - 1)];
  };
  // Segment k ends at the (k + 1)-th S/E point (MC's via points lie inside a segment).
  std::vector<int> stops;
  for (const ProgramPoint& pt : p.points)
    if (pt.isStop()) stops.push_back(pt.number);
  auto segmentEnd = [&](int k) {
    return k >= 0 && static_cast<size_t>(k) < stops.size() ? stops[static_cast<size_t>(k)] : 0;
  };
  for (Finding& f : r.findings) tag(f, f.point ? f.point : f.segment ? segmentEnd(f.segment) : 1);
  if (!p.stop) return;
  Finding f;
  f.kind = p.stop->runaway ? FindingKind::Runaway : FindingKind::ControllerError;
  f.severity = Severity::Fail;
  f.segment = static_cast<int>(r.segments.size());
  f.t_start = f.t_end = f.t_worst = r.cycle_time;
  f.line = p.stop->line;
  f.command = p.stop->command;
  f.message = p.stop->runaway ? "the run does not end: " + p.stop->message
                              : "the controller stops: " + p.stop->message;
  r.findings.push_back(std::move(f));
}

std::vector<std::string> roundingCloser(const Report& original, const Report& rounded,
                                        double tolerance) {
  static constexpr double kClear = std::numeric_limits<double>::infinity();
  auto gap = [](const SegmentSummary& s) { return s.min_clearance.value_or(kClear); };
  auto pair = [](const SegmentSummary& s) { return s.closest[0] + " / " + s.closest[1]; };
  auto mm = [](double d) {
    return std::isinf(d) ? std::string("nothing within reach") : formatFixed(d, 2) + " mm";
  };
  std::vector<std::string> out;
  if (original.segments.size() == rounded.segments.size()) {
    for (size_t k = 0; k < rounded.segments.size(); ++k) {
      const SegmentSummary &a = original.segments[k], &b = rounded.segments[k];
      if (gap(b) < gap(a) - tolerance)
        out.push_back(fmt::format("segment {} (points {} -> {}): {}, {} -> {}", b.index,
                                  b.from_point, b.to_point, pair(b), mm(gap(a)), mm(gap(b))));
    }
    return out;
  }
  // The runs differ in their segments (via points exported as stops): the closest of each.
  auto closest = [&](const Report& r) {
    const SegmentSummary* best = nullptr;
    for (const SegmentSummary& s : r.segments)
      if (!best || gap(s) < gap(*best)) best = &s;
    return best;
  };
  const SegmentSummary *a = closest(original), *b = closest(rounded);
  if (b && gap(*b) < (a ? gap(*a) : kClear) - tolerance)
    out.push_back(fmt::format("segment {} (points {} -> {}): {}, {} (the closest before) -> {}",
                              b->index, b->from_point, b->to_point, pair(*b), mm(gap(*a)),
                              mm(gap(*b))));
  return out;
}

}  // namespace olp::movemaster
