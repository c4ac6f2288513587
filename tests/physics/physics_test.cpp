// Settling after release (vetting.md, Physics): parts let go above their support drop onto
// it, parts hanging over an edge fall, stacks stand, and every run repeats exactly.

#include "engine/physics/physics.hpp"

#include <gtest/gtest.h>

#include <cstring>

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

}  // namespace
}  // namespace olp::physics
