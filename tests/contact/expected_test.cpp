// Expected contact (engine/contact/expected) on the fixture scene, worked by hand from
// docs/vetting.md ("Expected contact"): the block is picked at point 4 (over at 2, down to 3,
// close at 4, up to 5) and set down over the pin at point 8 (over at 6, down to 7, open at 8, up
// to 9).

#include "engine/contact/expected.hpp"

#include <gtest/gtest.h>

#include "engine/io/olp_file.hpp"
#include "engine/io/pts_file.hpp"
#include "support/fixture_scene.hpp"
#include "support/support.hpp"

namespace olp {
namespace {

using vet::Contact;

struct PickFixture {
  Cell cell;
  Program program;
  std::optional<Motion> motion;
  std::optional<collision::CollisionModel> model;

  explicit PickFixture(const std::vector<std::pair<std::string, std::string>>& allow = {}) {
    cell = parseCell(test::kFixtureCell, "fixture.olp", "",
                     [](const std::string&, const std::string&) { return test::rvm1(); });
    cell.checks.allow = allow;
    program = parseProgram(test::kFixtureProgram, "fixture.pts");
    motion.emplace(cell, program, Path::build(cell.robots.front(), program));
    model.emplace(cell);
  }
  const Path& path() const { return motion->path(); }
  /// Segment from point k to point k + 1 (1-based point numbers, as the file has them).
  const PathSegment& from(int k) const { return path().segments()[static_cast<size_t>(k - 1)]; }
  double middle(int k) const { return from(k).t_start + 0.5 * from(k).duration; }
  collision::BodyPair pair(const std::string& a, const std::string& b) const {
    const int i = model->find(a), j = model->find(b);
    EXPECT_GE(i, 0) << a;
    EXPECT_GE(j, 0) << b;
    return {std::min(i, j), std::max(i, j)};
  }
};

TEST(ExpectedContact, ApproachAndRetreatSpanTheMovingSegmentsAroundAPoint) {
  const PickFixture f;
  // Closing (3 -> 4) and opening (7 -> 8) move no joint: the approach reaches back over them.
  ASSERT_EQ(f.from(3).motion_time, 0);
  ASSERT_EQ(f.from(7).motion_time, 0);
  ASSERT_GT(f.from(2).motion_time, 0);
  ASSERT_GT(f.from(4).motion_time, 0);
  const double t4 = f.path().arrivalTime(3), t8 = f.path().arrivalTime(7);
  // The grasp's approach is "down" with "close", its retreat "up".
  const vet::Span a4 = vet::approachTo(f.path(), 3), r4 = vet::retreatFrom(f.path(), 3);
  EXPECT_EQ(a4.t0, f.from(2).t_start);
  EXPECT_EQ(a4.t1, t4);
  EXPECT_EQ(r4.t0, t4);
  EXPECT_EQ(r4.t1, f.from(4).t_end());
  const vet::Span a8 = vet::approachTo(f.path(), 7), r8 = vet::retreatFrom(f.path(), 7);
  EXPECT_EQ(a8.t0, f.from(6).t_start);
  EXPECT_EQ(a8.t1, t8);
  EXPECT_EQ(r8.t0, t8);
  EXPECT_EQ(r8.t1, f.from(8).t_end());
  // Nothing moves before the first point: its approach is the moment itself.
  const vet::Span a1 = vet::approachTo(f.path(), 0);
  EXPECT_EQ(a1.t0, 0);
  EXPECT_EQ(a1.t1, 0);

  const vet::HoldSpans sp = vet::holdSpans(f.path(), f.motion->holds().at(0));
  EXPECT_EQ(sp.held.t0, t4);
  EXPECT_EQ(sp.held.t1, t8);
  EXPECT_TRUE(sp.handOnFreePart(f.middle(2)));
  EXPECT_TRUE(sp.handOnFreePart(f.middle(8)));
  EXPECT_FALSE(sp.handOnFreePart(f.middle(5))) << "held, the part is not free";
  EXPECT_FALSE(sp.handOnFreePart(f.middle(1)));
  EXPECT_FALSE(sp.handOnFreePart(f.middle(9)));
}

TEST(ExpectedContact, AHoldNeverReleasedLastsToTheEnd) {
  PickFixture f;
  for (size_t k = 7; k < f.program.held.size(); ++k) f.program.held[k][1] = true;
  f.motion.emplace(f.cell, f.program, Path::build(f.cell.robots.front(), f.program));
  ASSERT_EQ(f.motion->holds().size(), 1u);
  const vet::HoldSpans sp = vet::holdSpans(f.path(), f.motion->holds()[0]);
  EXPECT_EQ(sp.held.t1, f.path().cycleTime());
  EXPECT_LT(sp.approach_release.t1, sp.approach_release.t0);
  EXPECT_LT(sp.retreat_release.t1, sp.retreat_release.t0);
  const vet::ExpectedContact e(*f.motion, *f.model, f.cell.checks);
  EXPECT_EQ(e.at(f.pair("rvm1.hand", "block"), f.middle(9)), Contact::Expected);
  EXPECT_EQ(e.at(f.pair("rvm1.finger_left", "block"), f.middle(9)), Contact::Skip);
  EXPECT_EQ(e.at(f.pair("block", "pin"), f.middle(6)), Contact::Normal) << "no release to expect";
}

TEST(ExpectedContact, TheHandAndItsPart) {
  const PickFixture f;
  const vet::ExpectedContact e(*f.motion, *f.model, f.cell.checks);
  const auto hand = f.pair("rvm1.hand", "block"), finger = f.pair("rvm1.finger_left", "block"),
             other = f.pair("rvm1.finger_right", "block");
  // Before the approach and after the retreat: like any other body.
  EXPECT_EQ(e.at(hand, f.middle(1)), Contact::Normal);
  EXPECT_EQ(e.at(finger, f.middle(1)), Contact::Normal);
  EXPECT_EQ(e.at(hand, f.middle(9)), Contact::Normal);
  EXPECT_EQ(e.at(finger, f.middle(9)), Contact::Normal);
  // Approaching, closing and holding: the fingers are the grasp check's, the hand may touch.
  for (int k : {2, 3, 4, 5, 6, 7}) {
    SCOPED_TRACE("segment from point " + std::to_string(k));
    EXPECT_EQ(e.at(hand, f.middle(k)), Contact::Expected);
    EXPECT_EQ(e.at(finger, f.middle(k)), Contact::Skip);
    EXPECT_EQ(e.at(other, f.middle(k)), Contact::Skip);
  }
  // Retreating from the release: the whole hand, fingers too, may still touch it.
  EXPECT_EQ(e.at(hand, f.middle(8)), Contact::Expected);
  EXPECT_EQ(e.at(finger, f.middle(8)), Contact::Expected);
  // The rest of the arm is never expected on the part.
  EXPECT_EQ(e.at(f.pair("rvm1.forearm", "block"), f.middle(2)), Contact::Normal);
  EXPECT_TRUE(e.isHand(f.model->find("rvm1.hand")));
  EXPECT_TRUE(e.isHand(f.model->find("rvm1.finger_left")));
  EXPECT_FALSE(e.isFinger(f.model->find("rvm1.hand")));
  EXPECT_FALSE(e.isHand(f.model->find("rvm1.flange")));
}

TEST(ExpectedContact, APartAndWhatItStoodOnOrIsSetOnto) {
  const PickFixture f;
  const vet::ExpectedContact e(*f.motion, *f.model, f.cell.checks);
  const auto table = f.pair("block", "table"), pin = f.pair("block", "pin");
  // Lifted off the table ("up" after the grasp): the table is expected.
  EXPECT_EQ(e.at(table, f.middle(4)), Contact::Expected);
  // Carried over (5 -> 6): neither.
  EXPECT_EQ(e.at(table, f.middle(5)), Contact::Normal);
  EXPECT_EQ(e.at(pin, f.middle(5)), Contact::Normal);
  // Set down ("down" and "open" before the release): what it touches when let go, the pin
  // it is pushed onto and the table under it.
  EXPECT_EQ(e.at(pin, f.middle(6)), Contact::Expected);
  EXPECT_EQ(e.at(pin, f.middle(7)), Contact::Expected);
  EXPECT_EQ(e.at(table, f.middle(6)), Contact::Expected);
  // Left there ("up" after the release): no longer the hand's doing.
  EXPECT_EQ(e.at(pin, f.middle(8)), Contact::Normal);
  // Before the grasp, the pin is nothing to the block.
  EXPECT_EQ(e.at(pin, f.middle(2)), Contact::Normal);
}

TEST(ExpectedContact, AdjacentLinksTheBaseAndAllowedPairsAreSkipped) {
  const PickFixture plain;
  const vet::ExpectedContact e(*plain.motion, *plain.model, plain.cell.checks);
  const double t = plain.middle(5);
  EXPECT_EQ(e.at(plain.pair("rvm1.base", "rvm1.waist"), t), Contact::Skip);
  EXPECT_EQ(e.at(plain.pair("rvm1.waist", "rvm1.upper_arm"), t), Contact::Skip);
  EXPECT_EQ(e.at(plain.pair("rvm1.flange", "rvm1.hand"), t), Contact::Skip);
  EXPECT_EQ(e.at(plain.pair("rvm1.hand", "rvm1.finger_left"), t), Contact::Skip);
  EXPECT_EQ(e.at(plain.pair("rvm1.base", "rvm1.upper_arm"), t), Contact::Normal);
  EXPECT_EQ(e.at(plain.pair("rvm1.waist", "rvm1.hand"), t), Contact::Normal);
  // The robot stands on the table at z = 0; the floor is 20 mm below it.
  EXPECT_EQ(e.at(plain.pair("rvm1.base", "table"), t), Contact::Skip);
  EXPECT_EQ(e.at(plain.pair("rvm1.base", "floor"), t), Contact::Normal);
  EXPECT_EQ(e.at(plain.pair("rvm1.forearm", "pin"), t), Contact::Normal);

  const PickFixture allowing(std::vector<std::pair<std::string, std::string>>{{"pin", "rvm1.*"}});
  const vet::ExpectedContact a(*allowing.motion, *allowing.model, allowing.cell.checks);
  EXPECT_EQ(a.at(allowing.pair("rvm1.forearm", "pin"), t), Contact::Skip);
  EXPECT_EQ(a.at(allowing.pair("pin", "rvm1.hand"), t), Contact::Skip);
  EXPECT_EQ(a.at(allowing.pair("block", "pin"), t), Contact::Normal);
}

TEST(ExpectedContact, OneAnswerBetweenTwoBreakpoints) {
  const PickFixture f;
  const vet::ExpectedContact e(*f.motion, *f.model, f.cell.checks);
  const std::vector<double> bps = f.path().breakpoints();
  int windows = 0;
  for (size_t w = 1; w < bps.size(); ++w) {
    const double a = bps[w - 1], b = bps[w];
    if (b - a <= 1e-9) continue;
    ++windows;
    for (int i = 0; i < f.model->size(); ++i)
      for (int j = i + 1; j < f.model->size(); ++j) {
        const collision::BodyPair p{i, j};
        const Contact c = e.over(p, a, b);
        for (double x : {1e-6, 0.25, 0.75, 1 - 1e-6})
          ASSERT_EQ(e.at(p, a + x * (b - a)), c)
              << f.model->body(i).name << " / " << f.model->body(j).name << " in [" << a << ", "
              << b << "]";
      }
  }
  EXPECT_GE(windows, 9);
}

TEST(ExpectedContact, WildcardPatterns) {
  EXPECT_TRUE(vet::wildcardMatch("rvm1.*", "rvm1.finger_left"));
  EXPECT_TRUE(vet::wildcardMatch("*", ""));
  EXPECT_TRUE(vet::wildcardMatch("*_left", "rvm1.finger_left"));
  EXPECT_TRUE(vet::wildcardMatch("a*b*c", "axxbyybc"));
  EXPECT_FALSE(vet::wildcardMatch("a*b*c", "axxbyyb"));
  EXPECT_FALSE(vet::wildcardMatch("pin", "pins"));
  EXPECT_FALSE(vet::wildcardMatch("rvm1.*", "rvm2.hand"));
}

}  // namespace
}  // namespace olp
