// The vetter: a short pipeline of stages (stages.hpp) over one read-only context.

#include "engine/vet/vet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "engine/collision/model.hpp"
#include "engine/core/error.hpp"
#include "engine/core/text.hpp"
#include "engine/path/motion.hpp"
#include "engine/physics/physics.hpp"
#include "engine/vet/controller.hpp"
#include "engine/contact/expected.hpp"
#include "engine/vet/stages.hpp"

namespace olp::vet {

void VetSettings::validate() const {
  if (!(checks.clearance >= 0)) throw InputError("clearance must not be negative");
  if (!(checks.tolerance > 0)) throw InputError("tolerance must be positive");
  if (!(checks.grasp_tolerance >= 0)) throw InputError("grasp_tolerance must not be negative");
  if (!(checks.tip_deg > 0 && checks.tip_deg <= 180))
    throw InputError("tip must lie in (0, 180] degrees");
  if (!(horizon >= 0)) throw InputError("horizon must not be negative");
  if (!(accuracy_fraction > 0 && accuracy_fraction < 1))
    throw InputError("accuracy fraction must lie in (0, 1)");
  if (!(jobs >= 1 && jobs <= 256)) throw InputError("jobs must lie in 1..256");
}

namespace {

template <class T>
void append(std::vector<T>& to, std::vector<T>&& from) {
  to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
}

}  // namespace

VetResult vetProgramTraced(const Cell& cell, const Program& program, const VetSettings& settings,
                           const std::string& cell_name, const std::string& program_name) {
  settings.validate();
  if (cell.robots.empty()) throw InputError(cell_name, 0, "the cell has no robot to run the program");
  const auto start = std::chrono::steady_clock::now();
  const RobotInstance& robot = cell.robots.front();
  Motion motion(cell, program, Path::build(robot, program));
  for (const CarriedPart& c : settings.devices.carried) motion.addTrack(c.object, c.track);
  const collision::CollisionModel bodies(cell);

  Report r;
  r.cell = cell_name;
  r.program = program_name;
  r.robot = robot.model.name;
  r.clearance = settings.checks.clearance;
  r.tolerance = settings.checks.tolerance;
  r.grasp_tolerance = settings.checks.grasp_tolerance;
  r.physics = settings.checks.physics;
  r.cycle_time = motion.path().cycleTime();

  // Physics first: settled poses move later grasps, and the sweep sees the real stacks. Its
  // rest poses are the one change made to the motion; everything after reads it as it then
  // stands.
  physics::Outcome settled;
  if (settings.checks.physics) {
    physics::PhysicsSettings ps = settings.physics;
    ps.tolerance = settings.checks.tolerance;
    if (settings.progress && !ps.progress)
      ps.progress = [&settings](double t, double T) { settings.progress("physics", t, T); };
    settled = physics::simulate(motion, settings.checks.settle_mm, settings.checks.settle_deg, ps);
    physics::applyRestPoses(settled, motion);
  }
  const ExpectedContact expected(motion, bodies, settings.checks);
  const VetContext ctx(cell, program, settings, motion, bodies, expected);

  PlacementStage placed = judgePlacements(ctx, settled);
  r.placements = std::move(placed.placements);
  append(r.findings, std::move(placed.findings));
  append(r.findings, checkPoints(ctx));
  append(r.findings, controllerFindings(robot, program, ctx.path));
  append(r.findings, checkJointRanges(ctx));
  SweepStage swept = sweepPath(ctx);
  append(r.findings, eventFindings(ctx, swept.tracks));
  GraspStage grasped = checkGrasps(ctx);
  r.grasps = std::move(grasped.grasps);
  append(r.findings, std::move(grasped.findings));
  r.segments = segmentSummaries(ctx, swept.tracks);
  r.pair_minima = pairMinima(ctx, swept.tracks);

  std::stable_sort(r.findings.begin(), r.findings.end(), [](const Finding& a, const Finding& b) {
    return a.t_start != b.t_start ? a.t_start < b.t_start : a.t_worst < b.t_worst;
  });
  r.distance_queries = swept.queries;
  r.pairs_swept = swept.pairs_swept;
  // The falls for the view: each part that physics moved on its own follows its track to where
  // it came to rest. The checks above read the rest poses alone (a released part at its rest
  // pose from the release on, a disturbed one where it lay until it came to rest), so the
  // report is what it is without them.
  physics::applyTracks(settled, motion);
  r.elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return VetResult{std::move(r), Trace{motion, std::move(swept.curve)}};
}

void overrideClearance(VetSettings& settings, double mm, std::string_view what) {
  if (!ranges::kClearance.contains(mm))  // the cell's own range (CHECKS clearance)
    throw InputError(fmt::format("{}: {}, got {}", what, describe(ranges::kClearance),
                                 formatNumber(mm)));
  settings.checks.clearance = mm;
}

Report vetProgram(const Cell& cell, const Program& program, const VetSettings& settings,
                  const std::string& cell_name, const std::string& program_name) {
  return vetProgramTraced(cell, program, settings, cell_name, program_name).report;
}

}  // namespace olp::vet
