#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "ltlplan/path_shortening.hpp"
#include "ltlplan/planner.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

// Oracle: shortest polyline through the portals with bends only on portal points, by dynamic
// programming over `n` evenly spaced points per portal (an upper bound on the optimum that
// converges to it).
double portalDp(const Vec2& start, const std::vector<Portal>& portals, const Vec2& end, int n) {
  std::vector<Vec2> prev = {start};
  std::vector<double> cost = {0.0};
  for (const Portal& p : portals) {
    std::vector<Vec2> cur;
    for (int i = 0; i <= n; ++i) cur.push_back(p.left + (static_cast<double>(i) / n) * (p.right - p.left));
    std::vector<double> c(cur.size(), std::numeric_limits<double>::infinity());
    for (std::size_t a = 0; a < prev.size(); ++a) {
      for (std::size_t b = 0; b < cur.size(); ++b) c[b] = std::min(c[b], cost[a] + (cur[b] - prev[a]).norm());
    }
    prev = cur;
    cost = c;
  }
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < prev.size(); ++a) best = std::min(best, cost[a] + (end - prev[a]).norm());
  return best;
}

TEST(Funnel, StraightChannelIsAStraightLine) {
  const std::vector<Portal> portals = {{Vec2(1, 1), Vec2(1, 0)}, {Vec2(2, 1), Vec2(2, 0)}};
  const auto path = funnelPath(Vec2(0.5, 0.5), portals, Vec2(2.5, 0.2));
  ASSERT_EQ(path.size(), 2U);
  EXPECT_EQ(path.back(), Vec2(2.5, 0.2));
}

TEST(Funnel, BendsAtTheInnerCorner) {
  // A corridor going +x, then +y: A=[0,1]x[0,1] -> B=[1,2]x[0,1] -> C=[1,2]x[1,3].
  const std::vector<Portal> portals = {{Vec2(1, 1), Vec2(1, 0)}, {Vec2(1, 1), Vec2(2, 1)}};
  const Vec2 start(0.2, 0.2);
  const Vec2 end(1.2, 2.8);
  const auto path = funnelPath(start, portals, end);
  ASSERT_EQ(path.size(), 3U);
  EXPECT_EQ(path[1], Vec2(1, 1));
  EXPECT_NEAR(pathLength(path), (Vec2(1, 1) - start).norm() + (end - Vec2(1, 1)).norm(), 1e-12);
}

TEST(Funnel, MatchesTheDynamicProgramOnRandomRoutes) {
  const Dfa reach = testing::sequenceAbc();
  int checked = 0;
  for (int seed = 0; seed < 60; ++seed) {
    const auto m = testing::randomMap(static_cast<unsigned>(seed) + 9000, 2 + seed % 5, 3);
    const auto d = Decomposition::build(m, {seed % 2 == 0});
    const TransitionSystem ts(*d, reach);
    const Route r = searchProduct(ts, {});
    if (r.status != SearchStatus::Solved) continue;
    // Each stage's cells (distinct) plus its target form a sleeve.
    for (std::size_t k = 0; k + 1 < r.stages.size(); ++k) {
      std::vector<int> cells = r.stages[k].cells;
      cells.push_back(r.stages[k].target_cell);
      if (cells.size() < 3) continue;
      // Shrunk a hair, so the string never runs along the boundary of a cell outside the channel.
      std::vector<Portal> portals;
      ASSERT_TRUE(channelPortals(*d, cells, 1e-6, &portals));
      const Vec2 start = d->cell(cells.front()).rect.center();
      const Vec2 end = d->cell(cells.back()).rect.center();
      const auto path = funnelPath(start, portals, end);
      EXPECT_EQ(path.front(), start);
      EXPECT_EQ(path.back(), end);
      const double dp = portalDp(start, portals, end, 400);
      double widest = 0.0;
      for (const Portal& p : portals) widest = std::max(widest, (p.right - p.left).norm());
      EXPECT_LE(pathLength(path), dp + 1e-9) << "seed " << seed;
      EXPECT_GE(pathLength(path), dp - 2.0 * widest / 400 * static_cast<double>(portals.size())) << "seed " << seed;
      // The pulled string stays inside the channel: its trace visits only channel cells.
      for (int c : d->tracePolyline(path)) EXPECT_NE(std::find(cells.begin(), cells.end(), c), cells.end());
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(Funnel, ShrunkPortalsKeepTheirOrientation) {
  const auto d = Decomposition::build(testing::paperMap(), {true});
  const Dfa dfa = testing::sequentialDfa();
  const TransitionSystem ts(*d, dfa);
  const Route r = searchProduct(ts, {});
  std::vector<int> cells;
  for (const auto& s : r.steps) cells.push_back(s.cell);
  std::vector<Portal> wide;
  std::vector<Portal> narrow;
  ASSERT_TRUE(channelPortals(*d, cells, 0.0, &wide));
  ASSERT_TRUE(channelPortals(*d, cells, 0.2, &narrow));
  ASSERT_EQ(wide.size(), narrow.size());
  for (std::size_t i = 0; i < wide.size(); ++i) {
    const double w = (wide[i].right - wide[i].left).norm();
    EXPECT_NEAR((narrow[i].right - narrow[i].left).norm(), std::max(0.0, w - 0.4), 1e-12);
    // Left is on the left of the travel direction (from cell i to cell i + 1).
    const Vec2 dir = d->cell(cells[i + 1]).rect.center() - d->cell(cells[i]).rect.center();
    const Vec2 lr = wide[i].right - wide[i].left;
    EXPECT_LT(dir.x() * lr.y() - dir.y() * lr.x(), 0.0) << "portal " << i;
  }
  std::vector<int> broken = {cells.front(), cells.back()};
  EXPECT_FALSE(channelPortals(*d, broken, 0.0, &wide));
}

class Shortening : public ::testing::TestWithParam<std::string> {};

TEST_P(Shortening, KeepsEveryStageValidAndNeverLengthens) {
  const auto d = Decomposition::build(testing::paperMap(), {true});
  const Dfa dfa = testing::sequentialDfa();
  const TransitionSystem ts(*d, dfa);
  const Route r = searchProduct(ts, {});
  const auto planner = makeSamplingPlanner(GetParam());
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    for (double clearance : {0.0, 0.1}) {
      std::vector<ProblemFactory> factories;
      std::vector<std::vector<Vec2>> pieces;
      Vec2 p = d->map().start;
      for (std::size_t k = 0; k + 1 < r.stages.size(); ++k) {
        const Stage st = r.stages[k];
        factories.push_back([&ts, st, clearance](const Vec2& s) -> std::unique_ptr<PlanningProblem> {
          return makeStageProblem(ts, st, s, Corridor::Safe, clearance);
        });
        const auto problem = factories.back()(p);
        Rng rng(seed * 31 + k);
        const StagePlan sp = planner->solve(*problem, rng, SamplingOptions{}, Clock::time_point::max());
        ASSERT_EQ(sp.status, PlannerStatus::Solved);
        pieces.push_back(sp.path);
        p = sp.path.back();
      }
      Rng rng(seed);
      ShortenOptions so;
      so.clearance = clearance;
      ShortenStats stats;
      const auto out = shortenStages(*d, factories, pieces, so, rng, &stats);
      ASSERT_EQ(out.size(), pieces.size());
      EXPECT_LE(stats.length_after, stats.length_before + 1e-9);
      if (GetParam() != "prm") {  // PRM's roadmap paths are already short; RRT's wander
        EXPECT_LT(stats.length_after, 0.95 * stats.length_before) << "shortening should remove the sampling detours";
      }
      EXPECT_EQ(out.front().front(), d->map().start);
      std::vector<Vec2> whole;
      for (std::size_t k = 0; k < out.size(); ++k) {
        if (k > 0) EXPECT_EQ(out[k].front(), out[k - 1].back());
        const auto problem = factories[k](out[k].front());
        EXPECT_TRUE(problem->isGoal(out[k].back()));
        for (std::size_t i = 1; i < out[k].size(); ++i) {
          EXPECT_TRUE(problem->motionValid(out[k][i - 1], out[k][i], i == 1)) << "stage " << k << " segment " << i;
          EXPECT_FALSE(problem->isGoal(out[k][i - 1]));
        }
        for (const Vec2& q : out[k]) {
          if (whole.empty() || whole.back() != q) whole.push_back(q);
        }
      }
      std::vector<std::vector<std::string>> trace;
      for (int c : d->tracePolyline(whole)) {
        ASSERT_GE(c, 0);
        trace.push_back(d->labelNames(c));
      }
      EXPECT_TRUE(dfa.accepts(trace));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, Shortening, ::testing::Values("rrt", "prm", "rrtconnect"));

}  // namespace
}  // namespace ltlplan
