// Settling after release (docs/vetting.md, "Physics"): parts let go above their support drop onto
// it, parts hanging over an edge fall, stacks stand, and every run repeats exactly.

#include "engine/physics/physics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "engine/geometry/mesh.hpp"
#include "engine/geometry/primitive_fit.hpp"
#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "support/support.hpp"

namespace olp::physics {
namespace {

Object box(int index, double lx, double ly, double lz, const Pose& X, bool fixed) {
  Object o;
  o.index = index;
  o.name = "object" + std::to_string(index);
  o.shape = Shape::makeBox(lx, ly, lz);
  o.X_SO = X;
  o.physics.fixed = fixed;
  return o;
}

Pose at(double x, double y, double z) { return poseFromXyzRzyx(x, y, z, {0, 0, 0}); }

// A table with its top at z = 0 and a 40 x 40 x 20 box on it at (x, 0, z).
Cell tableAndBox(double x, double z) {
  Cell c;
  c.objects.push_back(box(1, 400, 400, 20, at(0, 0, -20), true));
  c.objects.push_back(box(2, 40, 40, 20, at(x, 0, z), false));
  c.floor_z = -100;
  return c;
}

TEST(Physics, BoxReleasedAboveATableRestsStraightBelow) {
  const Cell c = tableAndBox(0, 3);
  const std::vector<Pose> X = settleObjects(c, {c.objects[0].X_SO, c.objects[1].X_SO});
  const Pose below = at(0, 0, 0);
  EXPECT_LT((X[1].translation() - below.translation()).norm(), 0.5);
  EXPECT_LT(tiltBetween(X[1], below), 0.5);
}

TEST(Physics, BoxOverhangingItsSupportBy70PercentFalls) {
  // The table's edge is at x = 200; 70 % of the box's 40 mm hang beyond it.
  const Cell c = tableAndBox(200 + 0.2 * 40, 0);
  const std::vector<Pose> X = settleObjects(c, {c.objects[0].X_SO, c.objects[1].X_SO});
  EXPECT_LT(X[1].translation().z(), -20.0);
}

TEST(Physics, BoxOverhangingBy30PercentStays) {
  const Cell c = tableAndBox(200 - 0.2 * 40, 0);
  const std::vector<Pose> X = settleObjects(c, {c.objects[0].X_SO, c.objects[1].X_SO});
  EXPECT_LT((X[1].translation() - c.objects[1].X_SO.translation()).norm(), 0.5);
}

TEST(Physics, RunsRepeatBitForBit) {
  // A box dropped tilted onto a corner of the table: enough contact to show any difference.
  Cell c = tableAndBox(190, 15);
  c.objects[1].X_SO = poseFromXyzRzyx(190, 0, 15, {20, 10, 5});
  const std::vector<Pose> X0 = {c.objects[0].X_SO, c.objects[1].X_SO};
  const std::vector<Pose> a = settleObjects(c, X0), b = settleObjects(c, X0);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::memcmp(a[i].matrix().data(), b[i].matrix().data(), sizeof(double) * 16), 0);
}

TEST(Physics, TallStackOfPlatesStands) {
  Cell c;
  c.objects.push_back(box(1, 60, 60, 10, at(0, 0, 0), true));
  for (int i = 0; i < 12; ++i) c.objects.push_back(box(i + 2, 40, 40, 10, at(0, 0, 10 + 10 * i), false));
  std::vector<Pose> X0;
  for (const Object& o : c.objects) X0.push_back(o.X_SO);
  PhysicsSettings s;
  s.max_settle = 30;
  s.rest_time = 30;
  const std::vector<Pose> X = settleObjects(c, X0, s);
  for (size_t i = 1; i < X.size(); ++i)
    EXPECT_LT((X[i].translation() - X0[i].translation()).norm(), 0.5) << i;
}

std::string sceneFile(const std::string& scene, const std::string& ext) {
  const std::string base = scene.substr(scene.find_last_of('/') + 1);
  return std::string(OLP_SOURCE_DIR) + "/scenes/" + scene + "/" + base + ext;
}

Cell sceneCell(const std::string& scene) {
  return loadCell(sceneFile(scene, ".olp"), [](const std::string& model, const std::string& dir) {
    return robots::loadModel(model, {std::filesystem::path(dir)});
  });
}

TEST(Physics, ObjectsAreTaggedByTheirPlaceInTheCell) {
  // scenes/physics/sweep built in code, with the default object index: the forearm pushes the
  // free box off its place, and the push is the robot's, not the box's own.
  Cell c;
  c.robots.push_back(test::rvm1Robot());
  Object table, b;
  table.name = "table";
  table.shape = Shape::makeBox(700, 500, 20);
  table.X_SO = at(0, 250, -20);
  table.physics.fixed = true;
  b.name = "box";
  b.shape = Shape::makeBox(40, 40, 100);
  b.X_SO = at(0, 240, 0);
  b.physics.friction = 0.5;
  c.objects = {table, b};
  c.floor_z = -20;
  const Program p = loadProgram(sceneFile("physics/sweep", ".pts"));
  Motion m(c, p, Path::build(c.robots[0].model, p));
  const Outcome o = simulate(m, 2, 5);
  ASSERT_EQ(o.disturbances.size(), 1u);
  EXPECT_EQ(o.disturbances[0].object, 1);
  EXPECT_EQ(o.disturbances[0].by, std::vector<int>{-1});
}

// A bundled scene's program, simulated with the default settings (settle 2 mm, 5 deg), or
// with `settings`.
struct SceneRun {
  explicit SceneRun(const std::string& scene, const PhysicsSettings& settings = {})
      : SceneRun(sceneCell(scene), scene, settings) {}
  SceneRun(Cell c, const std::string& scene, const PhysicsSettings& settings)
      : cell(std::move(c)),
        program(loadProgram(sceneFile(scene, ".pts"))),
        motion(cell, program, Path::build(cell.robots[0].model, program)),
        outcome(simulate(motion, 2, 5, settings)) {
    applyRestPoses(outcome, motion);
  }
  const Cell cell;
  const Program program;
  Motion motion;
  const Outcome outcome;
};

TEST(Physics, RestPosesDoNotSinkIntoTheirSupport) {
  // The pallet task: each plate comes to rest on the pallet's top (z = 10 mm), where the next
  // grasp takes it; the solver leaves resting bodies a little inside their support.
  const SceneRun run("pallet");
  const Outcome& o = run.outcome;
  ASSERT_EQ(o.settled.size(), 12u);
  for (const Settled& st : o.settled) {
    EXPECT_TRUE(st.rested) << st.object;
    EXPECT_GT(st.X_rest.translation().z(), 10.0 - 1e-3) << st.object;
    EXPECT_LT(st.X_rest.translation().z(), 10.0 + 1e-3) << st.object;
  }
  EXPECT_TRUE(o.disturbances.empty());
}

TEST(Physics, MeshPartsRestOnTheirFacesNotAMarginAbove) {
  // RS's own form: three blocks from one BYU file stacked into a tower. A moving mesh is its
  // convex hull in Bullet, whose margin lies outside its points: unshrunk, each block rested
  // 0.2 mm above the one below, and the next block set down on it collided with it.
  const SceneRun run("meshes/rs-tower");
  const Outcome& o = run.outcome;
  ASSERT_EQ(o.settled.size(), 3u);
  for (size_t i = 0; i < o.settled.size(); ++i) {
    const Settled& st = o.settled[i];
    EXPECT_TRUE(st.rested) << i;
    // The i-th 30 mm block ends with its centre 30 i + 15 mm up. (Not its pose's origin: the
    // blocks lie some 250 mm from the file's origin, so a tilt of 0.003 deg lifts that by
    // 0.015 mm.)
    const Shape& block = run.cell.objects[static_cast<size_t>(st.object)].shape;
    const Vec3 centre = st.X_rest * meshBounds(shapeMesh(block)).center();
    EXPECT_NEAR(centre.z(), 30.0 * static_cast<double>(i) + 15.0, 0.01) << i;
    EXPECT_LT(st.tilt, 0.01) << i;
  }
  EXPECT_TRUE(o.disturbances.empty());
}

TEST(Physics, PartsAtRestFarFromWhatMovesCostNoSteps) {
  // The pallet task: 61 s of motion; the world is stepped only around the grasps and releases.
  const SceneRun run("pallet");
  const Outcome& o = run.outcome;
  const double all = run.motion.path().cycleTime() / PhysicsSettings{}.step;
  EXPECT_LT(static_cast<double>(o.steps), 0.3 * all) << o.steps << " of " << all;
  // And the same run again gives the same poses, bit for bit.
  const SceneRun again("pallet");
  const Outcome& o2 = again.outcome;
  ASSERT_EQ(o.settled.size(), o2.settled.size());
  EXPECT_EQ(o.steps, o2.steps);
  for (size_t i = 0; i < o.settled.size(); ++i)
    EXPECT_EQ(std::memcmp(o.settled[i].X_rest.matrix().data(), o2.settled[i].X_rest.matrix().data(),
                          sizeof(double) * 16),
              0);
}

TEST(Physics, APartTheRobotOnlyComesNearCostsNoSteps) {
  // The blocks task: each block is lowered onto the one below, held there while the hand opens
  // and left, for about 0.6 s within 2 mm of it; the block below wakes only when the released
  // one comes to lie on it. What is simulated: the start's settle and three releases' (0.1 s
  // of rest each, 48 steps), and the few steps until each comes to rest.
  const SceneRun run("pick-place");
  const Outcome& o = run.outcome;
  ASSERT_EQ(o.settled.size(), 3u);
  const PhysicsSettings s;
  const double rest_steps = s.rest_time / s.step;
  EXPECT_LT(static_cast<double>(o.steps), 4 * rest_steps + 50) << o.steps;
  for (const Settled& st : o.settled) {
    EXPECT_TRUE(st.rested);
    EXPECT_LT(st.drift, 0.02);
  }
  EXPECT_TRUE(o.disturbances.empty());
}

// The thesis' sample in RS form: its program's joints, rounded to 0.1 deg, set each brick
// 0.2 - 0.4 mm into the bricks below, within the cell's tolerance of 1 mm. Pressed in by the
// hand, the bricks below do not move (with no tolerance, the hull bricks of a mesh were pushed
// 2 mm: `disturbed`); each released brick is lifted onto its supports and rests there.
TEST(Physics, PartsSetIntoTheirSupportsWithinTheToleranceRestOnThem) {
  PhysicsSettings with_tolerance;
  with_tolerance.tolerance = sceneCell("meshes/rs-sample").checks.tolerance;
  ASSERT_EQ(with_tolerance.tolerance, 1.0);
  const SceneRun run("meshes/rs-sample", with_tolerance);
  EXPECT_TRUE(run.outcome.disturbances.empty());
  ASSERT_EQ(run.outcome.settled.size(), 3u);
  const double tops[] = {40, 40, 80};  // the supports' tops: two bricks, then two more
  for (size_t k = 0; k < 3; ++k) {
    const Settled& st = run.outcome.settled[k];
    SCOPED_TRACE(run.cell.objects[static_cast<size_t>(st.object)].name);
    EXPECT_TRUE(st.rested);
    EXPECT_GT(tops[k] - st.X_release.translation().z(), 0.2);  // set in ...
    EXPECT_NEAR(st.X_rest.translation().z(), tops[k], 0.01);   // ... and resting on them
    EXPECT_LT(st.tilt, 0.2);
  }
}

// The same stack with its bricks as box primitives (each mesh part's fitted box, placed where
// the part lies) comes to rest where the mesh parts do.
TEST(Physics, AMeshStackRestsAsTheSameStackInBoxes) {
  PhysicsSettings ps;
  ps.tolerance = 1;
  const SceneRun meshes("meshes/rs-sample", ps);
  Cell boxes = sceneCell("meshes/rs-sample");
  for (Object& o : boxes.objects) {
    const std::optional<FittedPrimitive> f = fitPrimitive(shapeMesh(o.shape));
    ASSERT_TRUE(f);
    ASSERT_EQ(f->shape.kind, Shape::Kind::Box);
    o.shape = f->shape;
    o.X_SO = o.X_SO * f->X_MP;
  }
  const SceneRun primitives(boxes, "meshes/rs-sample", ps);
  ASSERT_EQ(meshes.outcome.settled.size(), primitives.outcome.settled.size());
  EXPECT_EQ(meshes.outcome.disturbances.size(), primitives.outcome.disturbances.size());
  for (size_t k = 0; k < meshes.outcome.settled.size(); ++k) {
    const Settled& m = meshes.outcome.settled[k];
    const Settled& b = primitives.outcome.settled[k];
    const Pose X_box = m.X_rest * fitPrimitive(shapeMesh(meshes.cell.objects[static_cast<size_t>(m.object)].shape))->X_MP;
    EXPECT_LT((X_box.translation() - b.X_rest.translation()).norm(), 1e-6);
    EXPECT_NEAR(m.drift, b.drift, 1e-6);
    EXPECT_NEAR(m.tilt, b.tilt, 1e-6);
  }
  EXPECT_EQ(meshes.outcome.steps, primitives.outcome.steps);
}

// A part the robot knocks over is simulated until it rests: the disturbance says where (the
// 40 x 40 x 100 mm box of scenes/physics/sweep ends lying on its side on the table), and the
// motion has it there from then on, where before it stood upright where the forearm met it.
TEST(Physics, ADisturbedPartRestsWhereTheMotionThenHasIt) {
  SceneRun run("physics/sweep");
  ASSERT_EQ(run.outcome.disturbances.size(), 1u);
  const Disturbance& d = run.outcome.disturbances[0];
  EXPECT_TRUE(d.rested);
  EXPECT_GT(d.t_rest, d.t);
  EXPECT_NEAR(d.X_rest.translation().z(), 20, 0.05);                      // half its 40 mm width
  EXPECT_NEAR(std::abs(d.X_rest.linear().col(2).z()), 0, 0.01);           // its axis level
  const double T = run.motion.path().cycleTime();
  EXPECT_TRUE(run.motion.objectPose(d.object, std::min(T, d.t_rest)).isApprox(d.X_rest, 1e-12));
  EXPECT_TRUE(run.motion.objectPose(d.object, 0).isApprox(run.cell.objects[1].X_SO, 1e-12));
}

// A prism of `sides` sides (a hull that is neither box nor cylinder: fitPrimitive says no),
// circumradius 20 mm, 30 mm tall, its frame at the centre of its bottom face, in a BYU file.
Shape prismMesh(int sides) {
  const TriangleMesh m = primitiveMesh(Shape::makeCylinder(20, 30), sides);
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) /
                                     ("olp-prism-" + std::to_string(sides) + ".byu");
  MeshParts parts;
  parts.parts = {m};
  parts.names = {""};
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  const std::string text = writeByu(parts);
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  return Shape::makeMesh(file.string());
}

// How far (mm) any free part of `c` moves, or rocks (the farthest of its bottom face's corners
// at its 20 mm radius), over two seconds of settling where the cell puts it.
double restlessness(const Cell& c) {
  std::vector<Pose> X0;
  for (const Object& o : c.objects) X0.push_back(o.X_SO);
  PhysicsSettings s;
  s.rest_time = 2;  // simulated on for the whole two seconds
  const std::vector<Pose> X = settleObjects(c, X0, s);
  double worst = 0;
  for (size_t i = 0; i < X.size(); ++i)
    for (const Vec3& p : {Vec3(20, 0, 0), Vec3(-10, 17, 0), Vec3(-10, -17, 0), Vec3(0, 0, 30)})
      worst = std::max(worst, (X[i] * p - X0[i] * p).norm());
  return worst;
}

// A table (top at z = 0) and `n` parts of `shape` stacked on it, each `h` mm tall.
Cell stackOf(const Shape& shape, int n, double h) {
  Cell c;
  c.objects.push_back(box(1, 400, 400, 20, at(0, 0, -20), true));
  for (int i = 0; i < n; ++i) {
    Object o = box(i + 2, 1, 1, 1, at(0, 0, h * i), false);
    o.shape = shape;
    c.objects.push_back(o);
  }
  c.floor_z = -100;
  return c;
}

// Hulls that are neither box nor cylinder (docs/vetting.md, Physics) rest on Bullet's convex
// hull contact (no face clipping): over two seconds a prism alone moves less than 0.001 mm, a
// stack of two up to 0.018 mm (the triangular one; 0.007 mm the hexagonal one), where a stack
// of two cubes moves 0.002 mm. The bounds keep those figures from growing.
TEST(Physics, PrismsRestOnATableAndInAStackOfTwo) {
  for (int sides : {3, 6}) {
    const Shape prism = prismMesh(sides);
    ASSERT_FALSE(fitPrimitive(shapeMesh(prism))) << sides;
    EXPECT_LT(restlessness(stackOf(prism, 1, 30)), 0.01) << sides << " sides, alone";
    EXPECT_LT(restlessness(stackOf(prism, 2, 30)), 0.03) << sides << " sides, a stack of two";
  }
  const Shape cube = Shape::makeBox(30, 30, 30);
  EXPECT_LT(restlessness(stackOf(cube, 1, 30)), 0.01);
  EXPECT_LT(restlessness(stackOf(cube, 2, 30)), 0.01);
}

}  // namespace
}  // namespace olp::physics
