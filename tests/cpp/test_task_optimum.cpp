#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "ltlplan/path_shortening.hpp"
#include "ltlplan/planner.hpp"
#include "ltlplan/task_optimum.hpp"
#include "ltlplan/visibility.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

/// F(a & F b) over every letter of {a, b}.
Dfa sequenceAB() {
  return testing::dfaOverAllLetters({"a", "b"}, 3, 0, {2}, [](int q, int mask) {
    if (q == 0) return (mask & 1) != 0 ? ((mask & 2) != 0 ? 2 : 1) : 0;
    if (q == 1) return (mask & 2) != 0 ? 2 : 1;
    return 2;
  }, -1);
}

/// F a & G !b over every letter of {a, b} (state 2 is the trap).
Dfa reachAvoid() {
  return testing::dfaOverAllLetters({"a", "b"}, 3, 0, {1}, [](int q, int mask) {
    if (q == 2 || (mask & 2) != 0) return 2;
    return q == 1 || (mask & 1) != 0 ? 1 : 0;
  }, 2);
}

/// F(a & F b) & G(a -> G !c): after a, c is forbidden.
Dfa sequenceAfterAvoid() {
  return testing::dfaOverAllLetters({"a", "b", "c"}, 4, 0, {2}, [](int q, int mask) {
    const bool a = (mask & 1) != 0;
    const bool b = (mask & 2) != 0;
    const bool c = (mask & 4) != 0;
    if (q == 3) return 3;
    if (q == 0) return a ? (c ? 3 : (b ? 2 : 1)) : 0;
    if (q == 1) return c ? 3 : (b ? 2 : 1);
    return 2;
  }, 3);
}

Map emptyMap(const Vec2& start) {
  Map m;
  m.workspace = Rect(0, 0, 10, 10);
  m.start = start;
  return m;
}

// Slow oracle: the same kind of graph built the plain way. Its points are the rectangle corners
// and points along the region edges `spacing` apart, each moved `delta` off the edge into every
// face around it (so that a path through it is really inside or outside, never on an edge); every
// pair is joined where the segment misses the obstacles' interiors; a segment's letters are read
// at points 2 mm apart (no crossing computations, no quadrants) and the DFA is run over them;
// Dijkstra over (point, DFA state). Its paths are real paths with the letters it read, so it is
// within a few `delta` of the oracle's upper bound (same spacing) and not below its lower one.
double sampledOptimum(const Map& m, const Dfa& dfa, double spacing, double delta) {
  std::vector<Vec2> base;
  std::vector<Rect> rects;
  for (const auto& o : m.obstacles) rects.push_back(o.rect);
  for (const auto& r : m.regions) rects.push_back(r.rect);
  for (const Rect& r : rects) {
    for (const Vec2& c : r.corners()) base.push_back(c);
  }
  for (const auto& r : m.regions) {
    const auto c = r.rect.corners();
    for (int e = 0; e < 4; ++e) {
      const Vec2 u = c[static_cast<std::size_t>(e)];
      const Vec2 v = c[static_cast<std::size_t>((e + 1) % 4)];
      const int n = std::max(1, static_cast<int>(std::ceil((v - u).norm() / spacing - 1e-9)));
      for (int j = 1; j < n; ++j) base.push_back(u + (v - u) * (static_cast<double>(j) / n));
    }
  }
  auto freePt = [&](const Vec2& p) {
    for (const auto& o : m.obstacles) {
      if (o.rect.inflated(1e-12).containsStrict(p)) return false;
    }
    return m.workspace.contains(p);
  };
  std::vector<Vec2> pts = {m.start};
  for (const Vec2& b : base) {
    for (const Vec2& dir : {Vec2(1, 1), Vec2(-1, 1), Vec2(-1, -1), Vec2(1, -1)}) {
      const Vec2 p = b + delta * dir;
      if (freePt(p)) pts.push_back(p);
    }
  }
  auto letterAt = [&](const Vec2& p) {
    std::vector<std::string> names;
    for (const auto& r : m.regions) {
      if (r.rect.containsStrict(p)) names.push_back(r.name);
    }
    return dfa.letterIndex(names);
  };
  const std::size_t n = pts.size();
  // Letters along each segment (consecutive repeats merged), computed once per pair; an empty
  // list marks a blocked segment.
  std::vector<std::vector<int>> seq(n * n);
  std::vector<char> known(n * n, 0);
  auto letters = [&](std::size_t i, std::size_t j) -> const std::vector<int>& {
    std::vector<int>& out = seq[i * n + j];
    if (known[i * n + j] != 0) return out;
    known[i * n + j] = 1;
    for (const auto& o : m.obstacles) {
      if (segmentCrossesInterior(pts[i], pts[j], o.rect.inflated(1e-12))) return out;
    }
    const double len = (pts[j] - pts[i]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / 2e-3)));
    for (int s = 0; s <= steps; ++s) {
      const int l = letterAt(pts[i] + (pts[j] - pts[i]) * (static_cast<double>(s) / steps));
      if (out.empty() || out.back() != l) out.push_back(l);
    }
    return out;
  };
  const int nq = dfa.numStates();
  std::vector<double> dist(n * static_cast<std::size_t>(nq), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  const std::size_t s0 = static_cast<std::size_t>(dfa.step(dfa.initial(), letterAt(m.start)));
  dist[s0] = 0.0;
  heap.push({0.0, s0});
  while (!heap.empty()) {
    const auto [d, id] = heap.top();
    heap.pop();
    if (d > dist[id]) continue;
    const std::size_t i = id / static_cast<std::size_t>(nq);
    const int q = static_cast<int>(id % static_cast<std::size_t>(nq));
    if (dfa.isAccepting(q)) return d;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const std::vector<int>& ls = letters(i, j);
      if (ls.empty()) continue;
      int q2 = q;
      for (int l : ls) {
        if (l < 0 || q2 == dfa.trap()) break;
        q2 = dfa.step(q2, l);
      }
      if (q2 == dfa.trap() || std::find(ls.begin(), ls.end(), -1) != ls.end()) continue;
      const std::size_t to = j * static_cast<std::size_t>(nq) + static_cast<std::size_t>(q2);
      const double nd = d + (pts[j] - pts[i]).norm();
      if (nd < dist[to]) {
        dist[to] = nd;
        heap.push({nd, to});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

TEST(TaskOptimum, TwoVisitsWithoutObstaclesMatchTheirClosedForm) {
  // Start (1, 1), touch a = [4, 6] x [8, 9], then b = [8, 9] x [1, 2]: the optimum is the least of
  // |s - p| + dist(p, b) over the boundary of a (no obstacles: dist(p, b) is to b's nearest point).
  Map m = emptyMap(Vec2(1, 1));
  m.regions = {{"a", Rect(4, 8, 6, 9), "", {}}, {"b", Rect(8, 1, 9, 2), "", {}}};
  m.validate();
  const Rect a = m.regions[0].rect;
  const Rect b = m.regions[1].rect;
  double expect = std::numeric_limits<double>::infinity();
  const auto c = a.corners();
  for (int e = 0; e < 4; ++e) {
    for (int i = 0; i <= 200000; ++i) {
      const Vec2 p = c[static_cast<std::size_t>(e)] + (c[static_cast<std::size_t>((e + 1) % 4)] - c[static_cast<std::size_t>(e)]) * (i / 200000.0);
      expect = std::min(expect, (p - m.start).norm() + (b.closestPoint(p) - p).norm());
    }
  }
  TaskOptimumOptions o;
  o.spacing = 0.05;
  const TaskOptimum r = taskOptimum(m, sequenceAB(), o);
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_TRUE(r.lower_certified);
  EXPECT_EQ(r.events, 2);
  EXPECT_LE(r.lower, expect + 1e-9);
  EXPECT_GE(r.upper, expect - 1e-6);
  EXPECT_LE(r.upper - r.lower, r.events * o.spacing + 1e-6);
  EXPECT_NEAR(pathLength(r.path), r.upper, 1e-9);
  EXPECT_EQ(r.path.front(), m.start);
  // A finer spacing narrows the interval around the same optimum.
  o.spacing = 0.005;
  const TaskOptimum fine = taskOptimum(m, sequenceAB(), o);
  ASSERT_TRUE(fine.found);
  EXPECT_LE(fine.lower, expect + 1e-9);
  EXPECT_GE(fine.upper, expect - 1e-6);
  EXPECT_LE(fine.upper, r.upper + 1e-9);
  EXPECT_LT(fine.upper - expect, 0.01);
}

TEST(TaskOptimum, ReachAvoidIsTheShortestPathWithTheForbiddenRegionAsObstacle) {
  // F a & G !b: b is an obstacle for the whole task, so the optimum is the visibility-graph
  // shortest path into a among the obstacles and b (an independent oracle).
  int checked = 0;
  for (unsigned seed = 1; seed <= 60 && checked < 15; ++seed) {
    const auto mp = testing::randomMap(seed, 3, 2);
    const Map& m = *mp;
    const Rect a = m.regions[0].rect;
    const Rect b = m.regions[1].rect;
    if (a.overlapsInterior(b) || b.containsStrict(m.start) || a.containsStrict(m.start)) continue;
    bool bad = false;
    std::vector<Rect> obs = {b};
    for (const auto& o : m.obstacles) {
      bad = bad || o.rect.overlapsInterior(a);
      obs.push_back(o.rect);
    }
    if (bad) continue;
    const ShortestPath sp = shortestPathAmongRectangles(obs, m.workspace, m.start, a);
    TaskOptimumOptions o;
    o.spacing = 0.1;
    const TaskOptimum r = taskOptimum(m, reachAvoid(), o);
    ASSERT_EQ(r.found, sp.found) << "seed " << seed;
    if (!sp.found) continue;
    EXPECT_NEAR(r.upper, sp.length, 1e-6) << "seed " << seed;
    EXPECT_LE(r.lower, sp.length + 1e-9) << "seed " << seed;
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(TaskOptimum, AgreesWithAPlainSampledSearchOnSmallMaps) {
  // A sequence with a rule that starts half-way (after a, never c) on random maps: the slow
  // oracle (same spacing, letters read by sampling) lies in the interval, near its upper end.
  int checked = 0;
  for (unsigned seed = 1; seed <= 40 && checked < 4; ++seed) {
    const auto mp = testing::randomMap(seed, 2, 3);
    const Map& m = *mp;
    const Dfa dfa = sequenceAfterAvoid();
    TaskOptimumOptions o;
    o.spacing = 0.5;
    const TaskOptimum r = taskOptimum(m, dfa, o);
    constexpr double kDelta = 1e-4;
    const double slow = sampledOptimum(m, dfa, o.spacing, kDelta);
    if (!std::isfinite(slow)) {
      EXPECT_FALSE(r.found) << "seed " << seed;
      continue;
    }
    ASSERT_TRUE(r.found) << "seed " << seed;
    EXPECT_LE(r.lower, slow + 1e-9) << "seed " << seed;
    EXPECT_NEAR(r.upper, slow, 0.01) << "seed " << seed;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(TaskOptimum, RobotRadiusGivesAnIntervalAroundTheRoundCorners) {
  // One obstacle between start and goal; the robot (radius 0.5) rounds its corner. The optimum
  // lies between the inscribed and circumscribed corner steps.
  Map m = emptyMap(Vec2(1, 1));
  m.robot_radius = 0.5;
  m.obstacles = {{"w", ObstacleShape::Rectangle, Rect(4, 0, 5, 6)}};
  m.regions = {{"a", Rect(8, 1, 9, 2), "", {}}, {"b", Rect(0.6, 8, 1.6, 9), "", {}}};
  m.validate();
  const Dfa dfa = reachAvoid();  // reach a, never b (b is out of the way)
  TaskOptimumOptions o;
  o.spacing = 0.05;
  const TaskOptimum r = taskOptimum(m, dfa, o);
  ASSERT_TRUE(r.found) << r.message;
  // Exact: tangent from start to the circle of radius 0.5 about (4, 6), the arc to the tangent of
  // the circle about (5, 6), and the tangent down to a's nearest point region (8, 2).
  auto tangentLen = [](const Vec2& p, const Vec2& c, double rad) { return std::sqrt((p - c).squaredNorm() - rad * rad); };
  const Vec2 c1(4, 6);
  const Vec2 c2(5, 6);
  const Vec2 s = m.start;
  const Vec2 g(8, 2);
  // The tangent points, counter-clockwise angles about the corners: up the left side of c1, over
  // the top (clockwise), down the right side of c2.
  const double a_in = std::atan2(s.y() - c1.y(), s.x() - c1.x()) - std::acos(0.5 / (s - c1).norm()) + 2.0 * M_PI;
  const double a_out = std::atan2(g.y() - c2.y(), g.x() - c2.x()) + std::acos(0.5 / (g - c2).norm());
  ASSERT_GT(a_in, M_PI / 2);
  ASSERT_LT(a_out, M_PI / 2);
  const double exact = tangentLen(s, c1, 0.5) + 0.5 * (a_in - M_PI / 2) + 1.0 + 0.5 * (M_PI / 2 - a_out) + tangentLen(g, c2, 0.5);
  EXPECT_LE(r.lower, exact + 1e-9);
  EXPECT_GE(r.upper, exact - 1e-9);
  EXPECT_LT(r.upper - r.lower, 0.02 * exact);
}

TEST(TaskOptimum, RejectsTasksThatCountRepeatedLetters) {
  Map m = emptyMap(Vec2(1, 1));
  m.regions = {{"a", Rect(4, 4, 5, 5), "", {}}};
  m.validate();
  // X X a-like counting: state advances on every empty letter.
  const Dfa counting({"a"}, {{}, {"a"}}, 3, 0, {2}, {{1, 1}, {2, 2}, {2, 2}}, -1);
  EXPECT_THROW(taskOptimum(m, counting), std::invalid_argument);
  TaskOptimumOptions bad;
  bad.spacing = -1.0;
  EXPECT_THROW(taskOptimum(m, sequenceAB(), bad), std::invalid_argument);
}

struct PlannerBound {
  const char* planner;
  double ratio;  // the acceptance bound on length / optimum
};

TEST(TaskOptimum, PaperTasksPlannedNearTheOptimumAndNeverBelowIt) {
  // The paper's two tasks with every built-in planner, two fixed seeds: never shorter than the
  // oracle's lower bound, within 2% (first-solution planners) or 1% (RRT*, PRM*) of it.
  const auto map = testing::paperMap();
  const auto d = Decomposition::build(map, DecompositionOptions());
  for (const Dfa& dfa : {testing::sequentialDfa(), testing::choiceDfa()}) {
    const TaskOptimum opt = taskOptimum(*map, dfa);
    ASSERT_TRUE(opt.found) << opt.message;
    EXPECT_LT(opt.upper - opt.lower, 0.003 * opt.upper);
    for (const PlannerBound& pb : {PlannerBound{"rrt", 1.02}, PlannerBound{"rrtconnect", 1.02}, PlannerBound{"prm", 1.02},
                                   PlannerBound{"rrtstar", 1.01}, PlannerBound{"prmstar", 1.01}}) {
      for (std::uint64_t seed = 1; seed <= 2; ++seed) {
        PlanOptions o;
        o.planner = pb.planner;
        o.seed = seed;
        const PlanResult r = plan(*d, dfa, o);
        ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
        EXPECT_TRUE(dfa.accepts(testing::labelTrace(*d, r.path))) << pb.planner << " seed " << seed;
        for (std::size_t i = 1; i < r.path.size(); ++i) {
          ASSERT_TRUE(d->collision().segmentValid(r.path[i - 1], r.path[i])) << pb.planner << " segment " << i;
        }
        EXPECT_GE(r.path_length, opt.lower - 1e-6) << pb.planner << " seed " << seed;
        EXPECT_LE(r.path_length / opt.lower, pb.ratio) << pb.planner << " seed " << seed;
      }
    }
  }
}

TEST(TaskOptimum, PaperTasksRouteChannelPathAloneWithinFivePercent) {
  // The sampler gets one iteration, so every stage takes its route-channel path; unshortened, the
  // whole path is within 5% of the optimum (the stages' meeting points are placed together).
  const auto map = testing::paperMap();
  const auto d = Decomposition::build(map, DecompositionOptions());
  for (const Dfa& dfa : {testing::sequentialDfa(), testing::choiceDfa()}) {
    TaskOptimumOptions to;
    to.spacing = 0.02;
    const TaskOptimum opt = taskOptimum(*map, dfa, to);
    ASSERT_TRUE(opt.found);
    PlanOptions o;
    o.sampling.max_iterations = 1;
    o.shorten = false;
    const PlanResult r = plan(*d, dfa, o);
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
    for (const StageResult& s : r.stages) ASSERT_EQ(s.source, "channel");
    EXPECT_TRUE(dfa.accepts(testing::labelTrace(*d, r.path)));
    EXPECT_GE(r.path_length, opt.lower - 1e-6);
    EXPECT_LE(r.path_length / opt.lower, 1.05);
  }
}

TEST(TaskOptimum, WholeTaskShorteningKeepsTheTaskOnRobotSizeMaps) {
  // Random maps with a robot radius and a sequence with a rule from its second stage: with and
  // without whole-task shortening the path is accepted, collision-free for the radius, and never
  // shorter than the oracle's lower bound; shortening the whole task is not longer on the whole.
  int checked = 0;
  double with_total = 0.0;
  double without_total = 0.0;
  for (unsigned seed = 1; seed <= 40 && checked < 8; ++seed) {
    const auto mp = testing::randomMap(seed, 4, 3, 0.2);
    const auto d = Decomposition::build(mp, DecompositionOptions());
    const Dfa dfa = sequenceAfterAvoid();
    PlanOptions o;
    o.seed = seed;
    const PlanResult on = plan(*d, dfa, o);
    if (on.status != PlanStatus::Solved) continue;
    o.shorten_task = false;
    const PlanResult off = plan(*d, dfa, o);
    ASSERT_EQ(off.status, PlanStatus::Solved);
    TaskOptimumOptions to;
    to.spacing = 0.05;
    const TaskOptimum opt = taskOptimum(*mp, dfa, to);
    ASSERT_TRUE(opt.found) << "seed " << seed;
    for (const PlanResult* r : {&on, &off}) {
      EXPECT_TRUE(dfa.accepts(testing::labelTrace(*d, r->path))) << "seed " << seed;
      for (std::size_t i = 1; i < r->path.size(); ++i) {
        EXPECT_TRUE(d->collision().segmentValid(r->path[i - 1], r->path[i])) << "seed " << seed << " segment " << i;
      }
      EXPECT_GE(r->path_length, opt.lower - 1e-6) << "seed " << seed;
    }
    with_total += on.path_length;
    without_total += off.path_length;
    ++checked;
  }
  EXPECT_GE(checked, 5);
  EXPECT_LT(with_total, without_total);
}

TEST(TaskOptimum, PureSamplingModeStaysReproducible) {
  const auto d = Decomposition::build(testing::paperMap(), DecompositionOptions());
  PlanOptions o;
  o.low_level = LowLevel::Sampling;
  o.seed = 3;
  const PlanResult r1 = plan(*d, testing::sequentialDfa(), o);
  const PlanResult r2 = plan(*d, testing::sequentialDfa(), o);
  ASSERT_EQ(r1.status, PlanStatus::Solved);
  EXPECT_EQ(r1.path, r2.path);
  EXPECT_EQ(r1.raw_path, r2.raw_path);
}

}  // namespace
}  // namespace ltlplan
