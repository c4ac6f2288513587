// Per-call cost of the RV-M1's kinematics: forward (toolPose), closed-form inverse (solveIk,
// every solution), and a numerical inverse (Orocos KDL's Levenberg-Marquardt solver) on the
// same seeded targets, started as an interactive user would start it: from the home
// configuration, and from a seed near the answer. The numerical solver's convergence rate is
// reported as a counter.

#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "engine/robot/kinematics.hpp"
#include "robots/robots.hpp"

namespace {

using olp::JointVector;
using olp::Pose;
using olp::RobotModel;

constexpr int kTargets = 1024;
constexpr double kMm = 1e-3;  // KDL works in metres: its default tolerances are scaled for them

const RobotModel& model() {
  static const RobotModel m = olp::robots::loadModel("rvm1");
  return m;
}

struct Target {
  JointVector q;     // the configuration the target came from
  JointVector near;  // a seed a few degrees from it
  Pose X_0T;         // the tool pose to solve for
};

// Seeded targets, uniform in the joint ranges.
const std::vector<Target>& targets() {
  static const std::vector<Target> t = [] {
    const RobotModel& m = model();
    std::mt19937 rng(1988);
    std::uniform_real_distribution<double> jitter(-5.0, 5.0);
    std::vector<Target> out;
    for (int k = 0; k < kTargets; ++k) {
      Target x;
      x.q.resize(m.dof());
      x.near.resize(m.dof());
      for (int i = 0; i < m.dof(); ++i) {
        const olp::Joint& j = m.joints[static_cast<size_t>(i)];
        x.q[i] = std::uniform_real_distribution<double>(j.min, j.max)(rng);
        x.near[i] = x.q[i] + jitter(rng);
      }
      x.X_0T = olp::toolPose(m, x.q);
      out.push_back(x);
    }
    return out;
  }();
  return t;
}

// The chain from the model's modified-D-H rows: KDL's segments put the joint first and the
// fixed frame after it, so a fixed segment carries row 1's X part, each joint i carries
// RotZ(q_i) and then row i+1's X part with d(i), the last joint the tool.
KDL::Chain kdlChain(const RobotModel& m) {
  auto dh = [](const olp::Joint& row, double d_mm) {
    return KDL::Frame::DH_Craig1989(row.a * kMm, olp::deg2rad(row.alpha), d_mm * kMm, 0.0);
  };
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), dh(m.joints[0], m.joints[0].d)));
  for (size_t i = 0; i < m.joints.size(); ++i) {
    const olp::Joint& j = m.joints[i];
    const KDL::Joint joint(KDL::Joint::RotZ, 1.0, olp::deg2rad(j.theta_offset));
    if (i + 1 < m.joints.size()) {
      chain.addSegment(KDL::Segment(joint, dh(m.joints[i + 1], m.joints[i + 1].d)));
    } else {
      const Eigen::Matrix4d T = m.X_WT.matrix();
      const KDL::Rotation R(T(0, 0), T(0, 1), T(0, 2), T(1, 0), T(1, 1), T(1, 2), T(2, 0), T(2, 1),
                            T(2, 2));
      chain.addSegment(KDL::Segment(
          joint, KDL::Frame(R, KDL::Vector(T(0, 3) * kMm, T(1, 3) * kMm, T(2, 3) * kMm))));
    }
  }
  return chain;
}

KDL::Frame toKdl(const Pose& X) {
  const Eigen::Matrix4d T = X.matrix();
  return KDL::Frame(KDL::Rotation(T(0, 0), T(0, 1), T(0, 2), T(1, 0), T(1, 1), T(1, 2), T(2, 0),
                                  T(2, 1), T(2, 2)),
                    KDL::Vector(T(0, 3) * kMm, T(1, 3) * kMm, T(2, 3) * kMm));
}

KDL::JntArray toKdl(const JointVector& q) {
  KDL::JntArray a(static_cast<unsigned>(q.size()));
  for (int i = 0; i < q.size(); ++i) a(static_cast<unsigned>(i)) = olp::deg2rad(q[i]);
  return a;
}

JointVector fromKdl(const KDL::JntArray& a) {
  JointVector q(static_cast<Eigen::Index>(a.rows()));
  for (unsigned i = 0; i < a.rows(); ++i) q[i] = olp::rad2deg(a(i));
  return q;
}

// The chain must be the model: checked once before any timing.
void checkChain(const KDL::Chain& chain) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  double worst = 0;
  for (const Target& t : targets()) {
    KDL::Frame F;
    fk.JntToCart(toKdl(t.q), F);
    const KDL::Frame G = toKdl(t.X_0T);
    worst = std::max(worst, (F.p - G.p).Norm() / kMm);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(F.M(r, c) - G.M(r, c)));
  }
  if (worst > 1e-9) {
    std::fprintf(stderr, "KDL chain differs from the model by %g\n", worst);
    std::abort();
  }
}

// A solve counts as converged when the joints it returns reach the target to 0.01 mm and
// 1e-3 in every rotation entry (about 0.06 degrees; what KDL's default tolerance gives),
// whatever the solver's own return code says.
bool reaches(const JointVector& q, const Pose& X_0T) {
  const Pose X = olp::toolPose(model(), q);
  return (X.translation() - X_0T.translation()).norm() < 1e-2 &&
         (X.linear() - X_0T.linear()).cwiseAbs().maxCoeff() < 1e-3;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const RobotModel& m = model();
  const auto& t = targets();
  size_t k = 0;
  for (auto _ : state) {
    Pose X = olp::toolPose(m, t[k].q);
    benchmark::DoNotOptimize(X);
    k = (k + 1) % t.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ForwardKinematics);

void BM_ClosedFormIk(benchmark::State& state) {
  const RobotModel& m = model();
  const auto& t = targets();
  size_t k = 0, solutions = 0, calls = 0;
  for (auto _ : state) {
    olp::robots::IkResult r = olp::robots::solveIk(m, t[k].X_0T, m.X_WT);
    solutions += r.solutions.size();
    ++calls;
    benchmark::DoNotOptimize(r);
    k = (k + 1) % t.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["solutions"] = static_cast<double>(solutions) / static_cast<double>(calls);
}
BENCHMARK(BM_ClosedFormIk);

enum class Seed { Home, Near };

// eps: KDL's default 1e-5 on the weighted error (about 5e-4 mm and 1e-3 in the rotation on
// these targets), or 1e-10, "tight" (about 1e-8 mm and 1e-7).
void BM_NumericalIkKdlLma(benchmark::State& state, Seed seed, double eps) {
  const RobotModel& m = model();
  const KDL::Chain chain = kdlChain(m);
  checkChain(chain);
  // Position in metres weighted 1, rotation 0.01 (KDL's default): the 6-D error of a 5-joint
  // arm, which is zero on these targets since they are poses the arm can take.
  Eigen::Matrix<double, 6, 1> L;
  L << 1, 1, 1, 0.01, 0.01, 0.01;
  KDL::ChainIkSolverPos_LMA solver(chain, L, eps);
  JointVector home(5);
  home << 0, 0, 0, 90, 0;
  const KDL::JntArray q_home = toKdl(home);
  const auto& t = targets();
  auto seedOf = [&](const Target& x) { return seed == Seed::Home ? q_home : toKdl(x.near); };

  // One untimed pass over every target for the counters (the solver is deterministic).
  size_t rc_ok = 0, converged = 0, in_range = 0, same = 0;
  double iterations = 0, worst_mm = 0;
  KDL::JntArray q_out(chain.getNrOfJoints());
  for (const Target& x : t) {
    if (solver.CartToJnt(seedOf(x), toKdl(x.X_0T), q_out) == KDL::SolverI::E_NOERROR) ++rc_ok;
    iterations += solver.lastNrOfIter;
    JointVector q = fromKdl(q_out);
    for (int i = 0; i < q.size(); ++i) q[i] = olp::wrapDeg(q[i]);
    if (!reaches(q, x.X_0T)) continue;
    ++converged;
    worst_mm =
        std::max(worst_mm, (olp::toolPose(m, q).translation() - x.X_0T.translation()).norm());
    if (m.inRange(q, 1e-6)) ++in_range;
    double d = 0;
    for (int i = 0; i < q.size(); ++i) d = std::max(d, std::abs(olp::wrapDeg(q[i] - x.q[i])));
    if (d < 0.5) ++same;  // another branch is tens of degrees away
  }

  size_t k = 0;
  for (auto _ : state) {
    const int rc = solver.CartToJnt(seedOf(t[k]), toKdl(t[k].X_0T), q_out);
    benchmark::DoNotOptimize(rc);
    benchmark::DoNotOptimize(q_out.data.data());
    k = (k + 1) % t.size();
  }
  state.SetItemsProcessed(state.iterations());
  const double n = static_cast<double>(t.size());
  state.counters["solver_ok"] = static_cast<double>(rc_ok) / n;      // its own return code
  state.counters["converged"] = static_cast<double>(converged) / n;  // reaches the target
  state.counters["in_range"] = static_cast<double>(in_range) / n;    // ... within the ranges
  state.counters["same_config"] = static_cast<double>(same) / n;     // ... the target's joints
  state.counters["iterations"] = iterations / n;
  state.counters["worst_mm"] = worst_mm;  // position error of the worst converged solve
}
BENCHMARK_CAPTURE(BM_NumericalIkKdlLma, seed_home, Seed::Home, 1e-5);
BENCHMARK_CAPTURE(BM_NumericalIkKdlLma, seed_near, Seed::Near, 1e-5);
BENCHMARK_CAPTURE(BM_NumericalIkKdlLma, seed_home_tight, Seed::Home, 1e-10);
BENCHMARK_CAPTURE(BM_NumericalIkKdlLma, seed_near_tight, Seed::Near, 1e-10);

}  // namespace

BENCHMARK_MAIN();
