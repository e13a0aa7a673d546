#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ltlplan/planner.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/product.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

// A 10 x 4 m corridor with a room (x 4..7) and a nook too narrow for the robot's disc.
std::shared_ptr<Map> roomMap(double radius) {
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0.0, 0.0, 10.0, 4.0);
  m->start = Vec2(0.6, 0.6);
  m->robot_radius = radius;
  m->regions.push_back({"room", Rect(4.0, 0.0, 7.0, 4.0), "", {}, {}, 0.1, {}, 0.1});
  m->regions.push_back({"nook", Rect(8.0, 0.0, 8.5, 3.0), "", {}, {}, 0.1, {}, 0.1});
  m->validate();
  return m;
}

// F(room & F(!room & F room)) over {room}: 0 -room-> 1 -!room-> 2 -room-> 3 (accepting).
Dfa twice() {
  return testing::dfaOverAllLetters({"room"}, 4, 0, {3}, [](int q, int m) {
    const bool in = (m & 1) != 0;
    if (q == 0) return in ? 1 : 0;
    if (q == 1) return in ? 1 : 2;
    if (q == 2) return in ? 3 : 2;
    return 3;
  }, -1);
}

TEST(Visit, CellsAreSplitWhereTheDiscIsInside) {
  const auto d = Decomposition::build(roomMap(0.3));
  EXPECT_TRUE(d->hasVisitBands());
  EXPECT_DOUBLE_EQ(d->requestedVisitDepth(), 0.3);
  EXPECT_EQ(d->visitRect(0), Rect(4.3, 0.3, 6.7, 3.7));
  EXPECT_DOUBLE_EQ(d->visitDepth(0), 0.3);
  // the nook is 0.5 m wide: the centre rule
  EXPECT_EQ(d->visitRect(1), Rect(8.0, 0.0, 8.5, 3.0));
  EXPECT_DOUBLE_EQ(d->visitDepth(1), 0.0);
  ASSERT_EQ(d->visitNotes().size(), 1U);
  for (const Cell& c : d->cells()) {
    const bool in_room = c.rect.xmin >= 4.0 && c.rect.xmax <= 7.0;
    const bool deep = c.rect.xmin >= 4.3 && c.rect.xmax <= 6.7;
    const bool has = std::find(c.visits.begin(), c.visits.end(), 0) != c.visits.end();
    EXPECT_EQ(has, in_room && deep) << c.rect.str();
    EXPECT_TRUE(std::includes(c.labels.begin(), c.labels.end(), c.visits.begin(), c.visits.end()));
  }
  // depth 0: no bands, the letters as the regions give them
  DecompositionOptions o;
  o.visit_depth = 0.0;
  const auto d0 = Decomposition::build(roomMap(0.3), o);
  EXPECT_FALSE(d0->hasVisitBands());
  o.visit_depth = -0.1;
  EXPECT_THROW(Decomposition::build(roomMap(0.3), o), std::invalid_argument);
}

TEST(Visit, RobustDfaNeedsARealExitBetweenTwoVisits) {
  const Dfa task = twice();
  // letters: {} , {room} definite, {room?} band
  const std::vector<VisitLetter> letters = {{{}, {}}, {{0}, {}}, {{}, {0}}};
  std::vector<int> idx;
  const Dfa v = visitDfa(task, letters, &idx);
  ASSERT_EQ(idx.size(), 3U);
  auto run = [&](const std::vector<int>& trace) {
    int q = v.initial();
    for (int k : trace) q = v.step(q, idx[static_cast<std::size_t>(k)]);
    return q;
  };
  // out, band, in, band, in: the band between the visits may still be the room -> not twice
  EXPECT_FALSE(v.isAccepting(run({0, 2, 1, 2, 1})));
  // out, band, in, band, out, band, in: a real exit -> twice
  EXPECT_TRUE(v.isAccepting(run({0, 2, 1, 2, 0, 2, 1})));
  // band only: never a visit, however often
  EXPECT_FALSE(v.isAccepting(run({0, 2, 0, 2, 0, 2})));
  // task states keep their numbers
  EXPECT_EQ(run({1}), 1);
  for (int q = 0; q < task.numStates(); ++q) {
    for (int l = 0; l < task.numLetters(); ++l) EXPECT_EQ(v.step(q, l), task.step(q, l));
  }
}

TEST(Visit, RobustDfaTreatsTheBandOfAForbiddenRegionAsInside) {
  // G !room: state 1 is the trap.
  const Dfa task = testing::dfaOverAllLetters({"room"}, 2, 0, {0}, [](int q, int m) { return (q == 1 || (m & 1)) ? 1 : 0; }, 1);
  std::vector<int> idx;
  const Dfa v = visitDfa(task, {{{}, {0}}}, &idx);
  EXPECT_EQ(v.step(0, idx[0]), v.trap());
}

TEST(Visit, PlanningReachesTheDepthAndOptionsMustAgree) {
  const auto d = Decomposition::build(roomMap(0.3));
  const Dfa task = twice();
  PlanOptions o;
  const PlanResult r = plan(*d, task, o);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  const Rect room(4.0, 0.0, 7.0, 4.0);
  // along the path: deep inside, out, deep inside again
  int phase = 0;
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
    for (int k = 0; k <= 200; ++k) {
      const Vec2 p = r.path[i] + (k / 200.0) * (r.path[i + 1] - r.path[i]);
      const double depth = std::min(std::min(p.x() - room.xmin, room.xmax - p.x()), std::min(p.y() - room.ymin, room.ymax - p.y()));
      if ((phase == 0 || phase == 2) && depth >= 0.3 - 1e-9) ++phase;
      if (phase == 1 && depth <= 0.0) ++phase;
    }
  }
  EXPECT_EQ(phase, 3);
  o.visit_depth = 0.5;
  EXPECT_THROW(plan(*d, task, o), std::invalid_argument);
  o.visit_depth = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_TRUE(planOptionsToJson(planOptionsFromJson({{"visit_depth", nullptr}})).at("visit_depth").is_null());
  EXPECT_DOUBLE_EQ(*planOptionsFromJson({{"visit_depth", 0.25}}).visit_depth, 0.25);
}

TEST(Visit, TargetsAreValidatedAndGiveTheVisitArea) {
  auto m = roomMap(0.3);
  m->regions[0].target = Vec2(6.0, 2.0);
  m->regions[0].target_tolerance = 0.2;
  m->validate();
  const auto d = Decomposition::build(m);
  const double h = 0.2 / std::sqrt(2.0);
  EXPECT_NEAR(d->visitRect(0).xmin, 6.0 - h, 1e-12);
  EXPECT_NEAR(d->visitRect(0).ymax, 2.0 + h, 1e-12);
  EXPECT_DOUBLE_EQ(d->visitDepth(0), -1.0);
  auto bad = *m;
  bad.regions[0].target = Vec2(2.0, 2.0);  // outside the room
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.regions[0].target = Vec2(6.0, 0.1);  // within the radius of the wall
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = *m;
  bad.regions[0].target_heading = 1.0;
  bad.regions[0].target.reset();
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  const Map back = mapFromJson(mapToJson(*m));
  ASSERT_TRUE(back.regions[0].target.has_value());
  EXPECT_EQ(*back.regions[0].target, Vec2(6.0, 2.0));
  EXPECT_DOUBLE_EQ(back.regions[0].target_tolerance, 0.2);
}

}  // namespace
}  // namespace ltlplan
