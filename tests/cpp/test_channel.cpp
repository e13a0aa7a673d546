// The route channel as every stage's guaranteed path, and the soft clearance: whenever the route
// search finds a route, the plan is solved and every segment passes the exact check for the
// robot's radius; narrow doors and slots stay open; the clearance is kept where there is room.

#include <limits>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ltlplan/path_shortening.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/planner.hpp"
#include "ltlplan/stage_problem.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

void expectExactlyFree(const Decomposition& d, const std::vector<Vec2>& path) {
  ASSERT_GE(path.size(), 1U);
  EXPECT_EQ((path.front() - d.map().start).norm(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_TRUE(d.collision().segmentValid(path[i - 1], path[i])) << "segment " << i;
  }
}

/// The least distance from a path's segments to the obstacles (the exact segment distances).
double pathClearance(const Decomposition& d, const std::vector<Vec2>& path) {
  double closest = 1e9;
  for (std::size_t i = 1; i < path.size(); ++i) closest = std::min(closest, d.collision().segmentDistance(path[i - 1], path[i]));
  return closest;
}

/// Plans with every built-in planner for seeds 0, 1 and 2 and checks that each plan is solved,
/// exactly free and accepted; `check(planner, seed, clearance)` is given each path's clearance.
template <class Check>
void planWithEveryBuiltinPlanner(const Decomposition& d, const Dfa& dfa, Check check) {
  for (const std::string& planner : builtinPlannerNames()) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      PlanOptions o;
      o.planner = planner;
      o.seed = seed;
      const PlanResult r = plan(d, dfa, o);
      testing::expectSolvedFreeAccepted(d, dfa, r, planner + " seed " + std::to_string(seed));
      if (::testing::Test::HasFatalFailure()) return;
      check(planner, seed, pathClearance(d, r.path));
    }
  }
}

/// F a & G !b over every letter of {a, b}: 0 = not yet, 1 = done, 2 = trap.
Dfa reachAvoid() {
  return testing::dfaOverAllLetters({"a", "b"}, 3, 0, {1}, [](int q, int mask) {
    if (q == 2 || (mask & 2) != 0) return 2;
    return q == 1 || (mask & 1) != 0 ? 1 : 0;
  }, 2);
}

/// F(a & F b) over every letter of {a, b}.
Dfa sequence() {
  return testing::dfaOverAllLetters({"a", "b"}, 3, 0, {2}, [](int q, int mask) {
    if (q == 0) return (mask & 1) != 0 ? 1 : 0;
    if (q == 1) return (mask & 2) != 0 ? 2 : 1;
    return 2;
  }, -1);
}

/// Random rectangles anywhere (not on a grid), a random radius, random start and regions: doors
/// and slots of every width, many only a little wider than the robot.
std::shared_ptr<Map> randomRealMap(unsigned seed) {
  std::mt19937 rng(seed);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    auto m = std::make_shared<Map>();
    m->workspace = Rect(0, 0, 10, 10);
    m->robot_radius = seed % 3 == 0 ? 0.0 : u(0.02, 0.4);
    const int n = 4 + static_cast<int>(seed % 12);
    for (int i = 0; i < n; ++i) {
      const double x = u(0, 9.5);
      const double y = u(0, 9.5);
      m->obstacles.push_back({"o" + std::to_string(i), ObstacleShape::Rectangle,
                              Rect(x, y, std::min(10.0, x + u(0.1, 4.0)), std::min(10.0, y + u(0.1, 4.0)))});
    }
    for (const char* name : {"a", "b"}) {
      const double x = u(0, 9);
      const double y = u(0, 9);
      m->regions.push_back({name, Rect(x, y, x + u(0.3, 2.0), y + u(0.3, 2.0)), "", {}});
    }
    m->start = Vec2(u(0.5, 9.5), u(0.5, 9.5));
    bool blocked = false;
    for (const auto& o : m->obstacles) blocked |= o.rect.inflated(m->robot_radius + 1e-3).contains(m->start);
    if (blocked) continue;
    try {
      m->validate();
      Decomposition::build(m);
    } catch (const std::invalid_argument&) {
      continue;
    }
    return m;
  }
  throw std::runtime_error("randomRealMap: no valid map");
}

TEST(Channel, RouteFoundMeansSolvedOnRandomMaps) {
  int routes = 0;
  int from_channel = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    const auto m = randomRealMap(seed);
    const auto d = Decomposition::build(m);
    for (const Dfa& dfa : {reachAvoid(), sequence()}) {
      const TransitionSystem ts(*d, dfa);
      SearchOptions so;
      const Route route = searchProduct(ts, so);
      for (const char* planner : {"rrt", "rrtconnect", "prm", "rrtstar", "prmstar"}) {
        PlanOptions o;
        o.planner = planner;
        o.seed = seed;
        o.clearance = seed % 2 == 0 ? 0.1 : 0.3;
        o.sampling.max_iterations = 300;  // small: the channel path often has to stand in
        o.sampling.anytime_iterations = 100;
        const PlanResult r = plan(*d, dfa, o);
        if (route.status != SearchStatus::Solved) {
          EXPECT_EQ(r.status, PlanStatus::Unsatisfiable) << seed;
          continue;
        }
        ++routes;
        ASSERT_EQ(r.status, PlanStatus::Solved) << "seed " << seed << " " << planner << ": " << r.message;
        expectExactlyFree(*d, r.path);
        EXPECT_TRUE(dfa.accepts(testing::labelTrace(*d, r.path))) << seed << " " << planner;
        for (const StageResult& s : r.stages) {
          EXPECT_FALSE(s.channel_path.empty()) << "seed " << seed << " " << planner << " stage " << s.index;
          from_channel += s.source == "channel" ? 1 : 0;
        }
      }
    }
  }
  EXPECT_GT(routes, 100);       // the claim was tested on many routes
  EXPECT_GT(from_channel, 10);  // and the channel path had to stand in on some
}

// Two walls with 0.2 m slots at different heights, a point robot, the default clearance 0.1.
std::shared_ptr<Map> twoSlots() {
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0, 0, 10, 10);
  m->start = Vec2(1, 8);
  m->regions.push_back({"a", Rect(8.5, 8.5, 9.5, 9.5), "", {}});
  m->obstacles.push_back({"w1a", ObstacleShape::Rectangle, Rect(3.0, 0.0, 3.3, 4.9)});
  m->obstacles.push_back({"w1b", ObstacleShape::Rectangle, Rect(3.0, 5.1, 3.3, 10.0)});
  m->obstacles.push_back({"w2a", ObstacleShape::Rectangle, Rect(6.0, 0.0, 6.3, 2.9)});
  m->obstacles.push_back({"w2b", ObstacleShape::Rectangle, Rect(6.0, 3.1, 6.3, 10.0)});
  m->validate();
  return m;
}

TEST(Channel, SlotsForAPointRobotStayOpen) {
  const auto d = Decomposition::build(twoSlots());
  const Dfa dfa({"a"}, {{}, {"a"}}, 2, 0, {1}, {{0, 1}, {1, 1}}, -1);
  // Through both slots, and off their walls by a share of the half-width (0.1 m).
  planWithEveryBuiltinPlanner(*d, dfa, [](const std::string& planner, std::uint64_t seed, double clearance) {
    EXPECT_GT(clearance, 0.01) << planner << " " << seed;
  });
  if (HasFatalFailure()) return;
  // The sampler alone threads the slots too: the soft clearance leaves them open.
  PlanOptions o;
  o.low_level = LowLevel::Sampling;
  o.planner = "rrtconnect";
  const PlanResult r = plan(*d, dfa, o);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  expectExactlyFree(*d, r.path);
}

// An office floor: 20 x 12 m, robot radius 0.3 m, a corridor with 1.2 m doors to six rooms,
// desks, and a wet patch across half the corridor that must never be entered.
std::shared_ptr<Map> office() {
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0, 0, 20, 12);
  m->robot_radius = 0.3;
  m->start = Vec2(1, 6);
  int k = 0;
  auto wall = [&](double x0, double y0, double x1, double y1) {
    m->obstacles.push_back({"w" + std::to_string(k++), ObstacleShape::Rectangle, Rect(x0, y0, x1, y1)});
  };
  for (double y0 : {4.9, 7.0}) {
    double x = 0.0;
    for (double door : {2.4, 7.4, 12.4, 17.4}) {
      wall(x, y0, door, y0 + 0.1);
      x = door + 1.2;
    }
    wall(x, y0, 20.0, y0 + 0.1);
  }
  for (double xw : {5.0, 10.0, 15.0}) {
    wall(xw - 0.05, 0.0, xw + 0.05, 4.9);
    wall(xw - 0.05, 7.1, xw + 0.05, 12.0);
  }
  for (double x0 : {0.5, 5.5, 10.5, 15.5}) {
    for (double y0 : {0.5, 8.0}) {
      wall(x0 + 0.5, y0 + 1.0, x0 + 2.3, y0 + 1.8);
      wall(x0 + 3.0, y0 + 0.2, x0 + 3.6, y0 + 0.8);
    }
  }
  m->regions.push_back({"a", Rect(16.0, 10.0, 17.5, 11.5), "", {}});
  m->regions.push_back({"b", Rect(9.0, 5.0, 11.0, 6.1), "", {}});
  m->validate();
  return m;
}

TEST(Channel, OfficeDoorsForARobotOfRealSize) {
  const auto d = Decomposition::build(office());
  const Dfa dfa = reachAvoid();  // lab a, never the wet patch b
  // The doors leave 0.3 m each side of the robot's centre: the full clearance fits there. The
  // narrowest place of the route, the 0.7 m between a desk and a cabinet in the target room,
  // leaves 0.05 m each side: the path keeps half of that.
  planWithEveryBuiltinPlanner(*d, dfa, [](const std::string& planner, std::uint64_t seed, double clearance) {
    EXPECT_GE(clearance, 0.3 + 0.5 * 0.05 - 1e-6) << planner << " " << seed;
    EXPECT_LE(clearance, 0.3 + 0.05) << planner << " " << seed;
  });
}

namespace {

/// The clearance of one cell by the direct scan: every line between two consecutive edge
/// coordinates of the grown candidates, each line checked against every candidate.
double directCellClearance(const Decomposition& d, int c, double clearance) {
  const CollisionChecker& cc = d.collision();
  const Rect& bounds = cc.bounds();
  const double cap = clearance / kClearanceShare;
  const double reach = cc.robotRadius() + 2.0 * cap;
  const Rect& r = d.cell(c).rect;
  std::vector<int> cand;
  cc.candidates(Rect(r.xmin - reach, r.ymin - reach, r.xmax + reach, r.ymax + reach), &cand);
  std::vector<Rect> grown;
  for (int k : cand) grown.push_back(cc.obstacles()[static_cast<std::size_t>(k)].inflated(cc.robotRadius()));
  double half = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = axis == 0 ? r.ymin : r.xmin;
    const double hi = axis == 0 ? r.ymax : r.xmax;
    std::vector<double> cuts{lo, hi};
    for (const Rect& g : grown) {
      for (double v : {axis == 0 ? g.ymin : g.xmin, axis == 0 ? g.ymax : g.xmax}) {
        if (v > lo && v < hi) cuts.push_back(v);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      if (cuts[k + 1] <= cuts[k]) continue;
      const double at = 0.5 * (cuts[k] + cuts[k + 1]);
      double left = axis == 0 ? bounds.xmin : bounds.ymin;
      double right = axis == 0 ? bounds.xmax : bounds.ymax;
      for (const Rect& g : grown) {
        const double a0 = axis == 0 ? g.ymin : g.xmin;
        const double a1 = axis == 0 ? g.ymax : g.xmax;
        if (!(a0 < at && at < a1)) continue;
        const double b0 = axis == 0 ? g.xmin : g.ymin;
        const double b1 = axis == 0 ? g.xmax : g.ymax;
        if (b1 <= (axis == 0 ? r.xmin : r.ymin) + 1e-12) left = std::max(left, b1);
        if (b0 >= (axis == 0 ? r.xmax : r.ymax) - 1e-12) right = std::min(right, b0);
      }
      half = std::min(half, 0.5 * (right - left));
    }
  }
  return std::min(clearance, kClearanceShare * std::max(half, 0.0));
}

}  // namespace

TEST(Channel, CellClearancesEqualTheDirectScanOfEveryLine) {
  // The sweep over the candidates' edges against the scan of every candidate for every line:
  // identical values, on random maps and on a map of many thin obstacles in a row (the shape
  // that made the scan quadratic).
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const auto d = Decomposition::build(randomRealMap(seed + 300));
    const std::vector<double> soft = cellClearances(*d, 0.2);
    for (int c = 0; c < d->numCells(); ++c) {
      EXPECT_EQ(soft[static_cast<std::size_t>(c)], directCellClearance(*d, c, 0.2)) << "seed " << seed << " cell " << c;
    }
  }
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0, 0, 10, 10);
  m->start = Vec2(0.5, 0.5);
  for (int i = 0; i < 40; ++i) {
    const double x = 2.0 + 0.1 * i;
    m->obstacles.push_back({"s" + std::to_string(i), ObstacleShape::Rectangle, Rect(x, 5.0 + 0.01 * i, x + 0.1, 6.0 + 0.02 * i)});
  }
  m->validate();
  const auto d = Decomposition::build(m);
  for (double clearance : {0.05, 0.3}) {
    const std::vector<double> soft = cellClearances(*d, clearance);
    for (int c = 0; c < d->numCells(); ++c) {
      EXPECT_EQ(soft[static_cast<std::size_t>(c)], directCellClearance(*d, c, clearance)) << "cell " << c;
    }
  }
}

TEST(Channel, CellClearancesAgreeWithABruteForceFreeRadius) {
  for (unsigned seed = 1; seed <= 15; ++seed) {
    const auto d = Decomposition::build(randomRealMap(seed + 100));
    const double clearance = 0.2;
    const std::vector<double> soft = cellClearances(*d, clearance);
    ASSERT_EQ(soft.size(), static_cast<std::size_t>(d->numCells()));
    const CollisionChecker& cc = d->collision();
    const Rect& b = cc.bounds();
    for (int c = 0; c < d->numCells(); ++c) {
      // Oracle: walk outwards from the cell along dense rows and columns, in steps, over every
      // obstacle grown by the radius, until something blocks.
      const Rect& r = d->cell(c).rect;
      auto blocked = [&](const Vec2& p) {
        if (!b.contains(p)) return true;
        for (const Rect& o : cc.obstacles()) {
          if (o.inflated(cc.robotRadius()).containsStrict(p)) return true;
        }
        return false;
      };
      constexpr int kLines = 200;
      constexpr double kStep = 1e-3;
      double w = 1e9;
      for (int axis = 0; axis < 2; ++axis) {
        for (int k = 0; k < kLines; ++k) {
          const double t = (k + 0.5) / kLines;
          double lo = axis == 0 ? r.xmin : r.ymin;
          double hi = axis == 0 ? r.xmax : r.ymax;
          const double at = axis == 0 ? r.ymin + t * r.height() : r.xmin + t * r.width();
          auto pt = [&](double v) { return axis == 0 ? Vec2(v, at) : Vec2(at, v); };
          while (!blocked(pt(lo - kStep)) && hi - lo < 2.0) lo -= kStep;
          while (!blocked(pt(hi + kStep)) && hi - lo < 2.0) hi += kStep;
          w = std::min(w, 0.5 * (hi - lo));
        }
      }
      const double v = soft[static_cast<std::size_t>(c)];
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, clearance);
      // The oracle steps by kStep and may step over a short narrowing between its lines.
      EXPECT_LE(v, kClearanceShare * (w + kStep) + 1e-9) << "cell " << c;
      EXPECT_GE(v, std::min(clearance, kClearanceShare * (w - kStep)) - 1e-9 - 0.02) << "cell " << c;
    }
  }
  // A strip between two obstacles: the clearance is a share of its half-width, not the open
  // space at its ends.
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0, 0, 10, 10);
  m->start = Vec2(1, 1);
  m->obstacles.push_back({"l", ObstacleShape::Rectangle, Rect(4.0, 4.0, 4.95, 6.0)});
  m->obstacles.push_back({"r", ObstacleShape::Rectangle, Rect(5.05, 4.0, 6.0, 6.0)});
  m->validate();
  const auto d = Decomposition::build(m);
  const std::vector<double> soft = cellClearances(*d, 0.1);
  const int strip = d->locate(Vec2(5.0, 5.0));
  ASSERT_GE(strip, 0);
  EXPECT_NEAR(soft[static_cast<std::size_t>(strip)], 0.5 * 0.05, 0.01);
  EXPECT_DOUBLE_EQ(soft[static_cast<std::size_t>(d->locate(Vec2(1.0, 1.0)))], 0.1);
}

TEST(Channel, PlannersStartFromTheChannelPath) {
  const auto d = Decomposition::build(testing::paperMap());
  const Dfa dfa = testing::sequentialDfa();
  int kept = 0;
  for (const std::string planner : {"rrt", "rrtconnect", "prm", "rrtstar", "prmstar"}) {
    PlanOptions o;
    o.planner = planner;
    o.shorten = false;
    const PlanResult r = plan(*d, dfa, o);
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
    for (const StageResult& s : r.stages) {
      ASSERT_FALSE(s.channel_path.empty());
      // "channel": the planner kept the channel path unchanged; "sampling": it found a shorter one.
      EXPECT_EQ(s.source, s.plan.path == s.channel_path ? "channel" : "sampling") << planner;
      kept += s.source == "channel" ? 1 : 0;
      // Seeded with the channel path, the raw result is never longer than it.
      EXPECT_LE(pathLength(s.plan.path), pathLength(s.channel_path) + 1e-9) << planner << " stage " << s.index;
      // Their first solution is the channel path, there as soon as it is built.
      EXPECT_GT(s.channel_s, 0.0);
      EXPECT_EQ(s.plan.first_solution_s, s.channel_s);
      EXPECT_GE(s.plan.time_s, s.channel_s);
    }
  }
  EXPECT_GT(kept, 0);  // RRT's and RRT-Connect's own paths are seldom shorter than the pulled string
}

TEST(Channel, PureSamplingHasNoChannelPath) {
  // low_level "sampling": no channel path, RRT and RRT-Connect plan to their own first solution.
  const auto d = Decomposition::build(testing::paperMap());
  for (const std::string planner : {"rrt", "rrtconnect"}) {
    PlanOptions o;
    o.planner = planner;
    o.low_level = LowLevel::Sampling;
    const PlanResult r = plan(*d, testing::sequentialDfa(), o);
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
    for (const StageResult& s : r.stages) {
      EXPECT_TRUE(s.channel_path.empty());
      EXPECT_EQ(s.source, "sampling");
      EXPECT_EQ(s.channel_s, 0.0);
      EXPECT_GT(s.plan.first_solution_s, 0.0);
      EXPECT_GT(s.plan.iterations, 0U);
    }
  }
}

TEST(Channel, OptionSpelling) {
  const PlanOptions o = planOptionsFromJson(nlohmann::json::parse(R"({"low_level": "sampling"})"));
  EXPECT_EQ(o.low_level, LowLevel::Sampling);
  EXPECT_EQ(PlanOptions().low_level, LowLevel::Channel);
  EXPECT_EQ(planOptionsToJson(planOptionsFromJson(planOptionsToJson(o))), planOptionsToJson(o));
  try {
    planOptionsFromJson(nlohmann::json::parse(R"({"low_level": "grid"})"));
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("low_level: 'grid' is not one of"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ltlplan

namespace ltlplan {
namespace {

std::shared_ptr<Map> manyObstacles(int n) {
  std::mt19937 rng(7);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0, 0, 100, 100);
  m->start = Vec2(0.5, 0.5);
  for (int i = 0; i < n; ++i) {
    const double x = u(2, 98);
    const double y = u(2, 98);
    m->obstacles.push_back({"o" + std::to_string(i), ObstacleShape::Rectangle, Rect(x, y, x + u(0.1, 1), y + u(0.1, 1))});
  }
  m->validate();
  return m;
}

TEST(Budgets, SizeGuardRefusesWithTheNumbers) {
  const auto m = manyObstacles(300);
  DecompositionOptions o;
  o.merge = false;
  o.max_cells = 10000;  // the grid of 300 rectangles has about 600 x 600 cells
  try {
    Decomposition::build(m, o);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("max_cells=10000"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unmerged grid"), std::string::npos) << msg;
    EXPECT_NE(msg.find("GB"), std::string::npos) << msg;
  }
  // The merged decomposition of the same map is far smaller and passes; a tighter limit stops it.
  o.merge = true;
  const auto d = Decomposition::build(m, o);
  EXPECT_LT(static_cast<std::size_t>(d->numCells()), o.max_cells);
  o.max_cells = static_cast<std::size_t>(d->numCells()) / 2;
  EXPECT_THROW(Decomposition::build(m, o), std::invalid_argument);
  o.max_cells = 0;  // no limit
  EXPECT_EQ(Decomposition::build(m, o)->numCells(), d->numCells());
}

TEST(Budgets, DeadlineCoversTheDecompositionAndThePlan) {
  const auto m = manyObstacles(300);
  DecompositionOptions o;
  o.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_THROW(Decomposition::build(m, o), DeadlineExceeded);
  o.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  const auto d = Decomposition::build(m, o);
  // A plan whose caller already spent its whole budget times out instead of planning.
  const Dfa dfa({}, {{}}, 1, 0, {}, {{0}}, -1);  // accepts nothing: the search would run to the end
  PlanOptions po;
  po.timeout_s = 1.0;
  const PlanResult late = plan(*d, dfa, po, Clock::now() - std::chrono::seconds(2));
  EXPECT_EQ(late.status, PlanStatus::Timeout) << late.message;
  const PlanResult now = plan(*d, dfa, po, Clock::now());
  EXPECT_EQ(now.status, PlanStatus::Unsatisfiable) << now.message;
}

}  // namespace
}  // namespace ltlplan

namespace ltlplan {
namespace {

TEST(Messages, ARouteClosedByTheRadiusSaysWhereAndByHowMuch) {
  // Two rooms joined by a 0.55 m door; the robot is 0.6 m wide.
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0, 0, 10, 5);
  m->robot_radius = 0.3;
  m->start = Vec2(1, 2.5);
  m->regions.push_back({"a", Rect(8, 2, 9, 3), "", {}});
  m->obstacles.push_back({"south", ObstacleShape::Rectangle, Rect(5, 0, 5.2, 2.225)});
  m->obstacles.push_back({"north", ObstacleShape::Rectangle, Rect(5, 2.775, 5.2, 5)});
  m->validate();
  const auto d = Decomposition::build(m);
  const Dfa reach({"a"}, {{}, {"a"}}, 2, 0, {1}, {{0, 1}, {1, 1}}, -1);
  const PlanResult r = plan(*d, reach, PlanOptions{});
  ASSERT_EQ(r.status, PlanStatus::Unsatisfiable);
  EXPECT_NE(r.message.find("gap 0.55 m wide"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("needs 0.6 m"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("'south' and 'north'"), std::string::npos) << r.message;
  // A 0.65 m door lets the robot through: solved.
  m->obstacles[1].rect = Rect(5, 2.875, 5.2, 5);
  const PlanResult ok = plan(*Decomposition::build(m), reach, PlanOptions{});
  EXPECT_EQ(ok.status, PlanStatus::Solved) << ok.message;
}

}  // namespace
}  // namespace ltlplan
