// One contract every sampling planner must meet (as OMPL's PlannerTest does for its planners).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>

#include "ltlplan/planner.hpp"
#include "ltlplan/stage_problem.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

struct Problems {
  std::shared_ptr<const Decomposition> d;
  std::vector<std::unique_ptr<PlanningProblem>> problems;
};

// Stage problems of the paper's sequential task (route from Dijkstra, each stage starting in
// its entry cell's centre) and the goal-scheduling legs.
Problems paperProblems(double clearance) {
  Problems out;
  out.d = Decomposition::build(testing::paperMap(), {true});
  static const Dfa dfa = testing::sequentialDfa();
  const TransitionSystem ts(*out.d, dfa);
  const Route r = searchProduct(ts, {});
  Vec2 p = out.d->map().start;
  for (std::size_t k = 0; k + 1 < r.stages.size(); ++k) {
    out.problems.push_back(makeStageProblem(ts, r.stages[k], p, Corridor::Route, clearance));
    p = out.d->cell(r.stages[k].target_cell).rect.center();
  }
  const GoalSchedule s = goalSchedule(ts);
  p = out.d->map().start;
  for (const ScheduledLeg& leg : s.legs) {
    out.problems.push_back(makeLegProblem(*out.d, leg, p, clearance));
    const Rect& g = out.d->map().regions[static_cast<std::size_t>(out.d->map().regionIndex(leg.goal))].rect;
    p = g.center();
  }
  return out;
}

class PlannerContract : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannerContract, SolvesWithValidMotions) {
  const auto planner = makeSamplingPlanner(GetParam());
  for (double clearance : {0.0, 0.1}) {
    const Problems ps = paperProblems(clearance);
    ASSERT_EQ(ps.problems.size(), 8U);
    for (std::size_t i = 0; i < ps.problems.size(); ++i) {
      const PlanningProblem& pr = *ps.problems[i];
      Rng rng(42 + i);
      StagePlan sp = planner->solve(pr, rng, SamplingOptions{}, Clock::time_point::max());
      // OMPL's planners draw from OMPL's process-wide generator, which cannot be seeded per call
      // (see SameSeedSamePath), so an ompl: planner's run is not reproducible and may miss within
      // the budget; the contract gives it three attempts. The project's planners get one.
      const int attempts = GetParam().rfind("ompl:", 0) == 0 ? 3 : 1;
      for (int k = 1; k < attempts && sp.status != PlannerStatus::Solved; ++k) {
        sp = planner->solve(pr, rng, SamplingOptions{}, Clock::time_point::max());
      }
      ASSERT_EQ(sp.status, PlannerStatus::Solved) << GetParam() << " problem " << i;
      ASSERT_GE(sp.path.size(), 2U);
      EXPECT_EQ(sp.path.front(), pr.start());
      EXPECT_TRUE(pr.isGoal(sp.path.back()));
      for (std::size_t k = 1; k < sp.path.size(); ++k) {
        EXPECT_TRUE(pr.motionValid(sp.path[k - 1], sp.path[k], k == 1)) << "segment " << k;
        EXPECT_FALSE(pr.isGoal(sp.path[k - 1])) << "the path must stop on entering the goal";
        // Never touches an obstacle (exact check with the robot radius).
        EXPECT_TRUE(ps.d->collision().segmentValid(sp.path[k - 1], sp.path[k]));
      }
      EXPECT_GT(sp.motion_checks, 0U);
      EXPECT_GE(sp.graph_nodes, sp.path.size());
    }
  }
}

TEST_P(PlannerContract, SameSeedSamePath) {
  if (GetParam().rfind("ompl:", 0) == 0) GTEST_SKIP() << "OMPL seeds its generators once per process";
  const auto planner = makeSamplingPlanner(GetParam());
  const Problems ps = paperProblems(0.1);
  for (std::size_t i = 0; i < ps.problems.size(); ++i) {
    Rng a(7);
    Rng b(7);
    Rng c(8);
    const auto pa = planner->solve(*ps.problems[i], a, SamplingOptions{}, Clock::time_point::max());
    const auto pb = planner->solve(*ps.problems[i], b, SamplingOptions{}, Clock::time_point::max());
    const auto pc = planner->solve(*ps.problems[i], c, SamplingOptions{}, Clock::time_point::max());
    ASSERT_EQ(pa.path.size(), pb.path.size());
    for (std::size_t k = 0; k < pa.path.size(); ++k) EXPECT_EQ(pa.path[k], pb.path[k]);
    EXPECT_EQ(pa.motion_checks, pb.motion_checks);
    bool differs = pa.path.size() != pc.path.size();
    for (std::size_t k = 0; !differs && k < pa.path.size(); ++k) differs = pa.path[k] != pc.path[k];
    EXPECT_TRUE(differs) << "another seed should give another path (problem " << i << ")";
  }
}

TEST_P(PlannerContract, RespectsItsBudgets) {
  const auto planner = makeSamplingPlanner(GetParam());
  const Problems ps = paperProblems(0.1);
  const PlanningProblem& hard = *ps.problems[1];  // g1 -> g2 around the unsafe zone
  SamplingOptions o;
  o.max_iterations = 3;
  o.num_samples = 3;
  o.goal_bias = 0.0;
  Rng rng(1);
  const StagePlan sp = planner->solve(hard, rng, o, Clock::time_point::max());
  EXPECT_EQ(sp.status, PlannerStatus::Failed);
  // OMPL planners count motion checks and look at the budget between their own iterations.
  EXPECT_LE(sp.iterations, GetParam().rfind("ompl:", 0) == 0 ? 3U + 64U : 3U);
  EXPECT_TRUE(sp.path.empty());
  Rng rng2(1);
  const StagePlan late = planner->solve(hard, rng2, SamplingOptions{}, Clock::now() - std::chrono::seconds(1));
  EXPECT_EQ(late.status, PlannerStatus::Timeout);
  EXPECT_TRUE(late.path.empty());
  o.step_size = -1;
  EXPECT_THROW(planner->solve(hard, rng2, o, Clock::time_point::max()), std::invalid_argument);
}

TEST_P(PlannerContract, RecordsTheGraphWhenAsked) {
  const auto planner = makeSamplingPlanner(GetParam());
  const Problems ps = paperProblems(0.1);
  SamplingOptions o;
  o.record_graph = true;
  Rng rng(3);
  const StagePlan sp = planner->solve(*ps.problems[0], rng, o, Clock::time_point::max());
  ASSERT_EQ(sp.status, PlannerStatus::Solved);
  EXPECT_EQ(sp.graph.nodes.size(), sp.graph_nodes);
  EXPECT_FALSE(sp.graph.edges.empty());
  for (const auto& [a, b] : sp.graph.edges) {
    ASSERT_LT(static_cast<std::size_t>(std::max(a, b)), sp.graph.nodes.size());
  }
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract, ::testing::ValuesIn(samplingPlannerNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), ':', '_');
                           return n;
                         });

// Whether the recorded roadmap leads from node 0 into the goal (edges out of the start and into
// the goal are directed, the others are travelled both ways), leaving out node `skip`.
bool roadmapReaches(const PlanningProblem& pr, const PlannerGraph& g, int skip) {
  const std::size_t n = g.nodes.size();
  std::vector<std::vector<int>> out(n);
  for (const auto& [a, b] : g.edges) {
    if (a == skip || b == skip) continue;
    out[static_cast<std::size_t>(a)].push_back(b);
    if (a != 0 && !pr.isGoal(g.nodes[static_cast<std::size_t>(b)])) out[static_cast<std::size_t>(b)].push_back(a);
  }
  std::vector<bool> seen(n, false);
  std::vector<int> stack{0};
  seen[0] = true;
  while (!stack.empty()) {
    const int u = stack.back();
    stack.pop_back();
    if (pr.isGoal(g.nodes[static_cast<std::size_t>(u)])) return true;
    for (int v : out[static_cast<std::size_t>(u)]) {
      if (v != 0 && !seen[static_cast<std::size_t>(v)]) {
        seen[static_cast<std::size_t>(v)] = true;
        stack.push_back(v);
      }
    }
  }
  return false;
}

TEST(StepSize, ZeroIsOneTwentiethOfTheBoundsForTreePlanners) {
  const Problems ps = paperProblems(0.1);
  const PlanningProblem& p = *ps.problems[1];
  const Rect b = p.bounds();
  const double automatic = std::max(b.width(), b.height()) / 20.0;
  for (const std::string name : {"rrt", "rrtconnect"}) {
    for (const double step : {0.0, automatic / 4.0}) {
      const auto planner = makeSamplingPlanner(name);
      SamplingOptions o;
      EXPECT_EQ(o.step_size, 0.0);  // the default is automatic
      o.step_size = step;
      o.record_graph = true;
      Rng rng(5);
      const StagePlan sp = planner->solve(p, rng, o, Clock::time_point::max());
      ASSERT_EQ(sp.status, PlannerStatus::Solved) << name;
      const double limit = step == 0.0 ? automatic : step;
      double longest = 0.0;
      for (const auto& [i, j] : sp.graph.edges) {
        longest = std::max(longest, (sp.graph.nodes[static_cast<std::size_t>(i)] - sp.graph.nodes[static_cast<std::size_t>(j)]).norm());
      }
      EXPECT_LE(longest, limit + 1e-9) << name << " step " << step;
      EXPECT_GT(longest, 0.5 * limit) << name << " step " << step;  // the trees do take full steps
    }
  }
}

TEST(Prm, AnswersTheQueryAsSoonAsTheRoadmapConnects) {
  // PRM and PRM* stop at the first sample whose connections join the start to the goal: the
  // recorded roadmap has a path, and without its last node it has none (a slow search over the
  // recorded graph checks the roadmap's union-find).
  for (const std::string name : {"prm", "prmstar"}) {
    const auto planner = makeSamplingPlanner(name);
    for (double clearance : {0.0, 0.1}) {
      const Problems ps = paperProblems(clearance);
      for (std::size_t i = 0; i < ps.problems.size(); ++i) {
        for (std::uint64_t seed : {1U, 2U, 3U}) {
          SamplingOptions o;
          o.record_graph = true;
          o.anytime_iterations = 0;
          Rng rng(seed * 100 + i);
          const StagePlan sp = planner->solve(*ps.problems[i], rng, o, Clock::time_point::max());
          ASSERT_EQ(sp.status, PlannerStatus::Solved) << name << " problem " << i;
          const int last = static_cast<int>(sp.graph.nodes.size()) - 1;
          ASSERT_GT(last, 0);
          EXPECT_NE(std::find(sp.path.begin(), sp.path.end(), sp.graph.nodes.back()), sp.path.end())
              << "the path passes the sample that joined the roadmap";
          EXPECT_TRUE(roadmapReaches(*ps.problems[i], sp.graph, -1)) << name << " problem " << i;
          EXPECT_FALSE(roadmapReaches(*ps.problems[i], sp.graph, last)) << name << " problem " << i << " seed " << seed;
          EXPECT_EQ(sp.samples, sp.iterations);
          EXPECT_LE(sp.graph_nodes, sp.samples + 1);
        }
      }
    }
  }
}

TEST(InitialPath, RoadmapAndTreePlannersStartFromIt) {
  // A valid path (RRT-Connect's) given to every built-in planner: with no improvement budget it
  // is the answer before any sample; with one, the result is valid, never longer, and the same
  // for the same seed.
  const Problems ps = paperProblems(0.1);
  const auto seeder = makeSamplingPlanner("rrtconnect");
  int replaced = 0;
  int kept = 0;
  for (std::size_t i = 0; i < ps.problems.size(); ++i) {
    const PlanningProblem& pr = *ps.problems[i];
    Rng r0(11 + i);
    const StagePlan init = seeder->solve(pr, r0, SamplingOptions{}, Clock::time_point::max());
    ASSERT_EQ(init.status, PlannerStatus::Solved);
    for (const std::string name : {"rrt", "rrtconnect", "prm", "rrtstar", "prmstar"}) {
      const auto planner = makeSamplingPlanner(name);
      SamplingOptions o;
      o.initial_path = &init.path;
      o.anytime_iterations = 0;
      Rng rng(5);
      const StagePlan at_once = planner->solve(pr, rng, o, Clock::time_point::max());
      ASSERT_EQ(at_once.status, PlannerStatus::Solved) << name;
      EXPECT_EQ(at_once.samples, 0U) << name;
      EXPECT_EQ(at_once.path, init.path) << name;
      EXPECT_EQ(at_once.first_solution_s, 0.0) << name;
      o.anytime_iterations = 300;
      Rng a(5);
      Rng b(5);
      const StagePlan pa = planner->solve(pr, a, o, Clock::time_point::max());
      const StagePlan pb = planner->solve(pr, b, o, Clock::time_point::max());
      ASSERT_EQ(pa.status, PlannerStatus::Solved) << name;
      EXPECT_GT(pa.samples, 0U) << name;
      EXPECT_LE(pa.iterations, 300U) << name;
      EXPECT_EQ(pa.first_solution_s, 0.0) << name;
      EXPECT_EQ(pa.path, pb.path) << name << " problem " << i;
      EXPECT_LE(pathLength(pa.path), pathLength(init.path) + 1e-9) << name << " problem " << i;
      EXPECT_EQ(pa.path.front(), pr.start());
      EXPECT_TRUE(pr.isGoal(pa.path.back()));
      for (std::size_t k = 1; k < pa.path.size(); ++k) {
        EXPECT_TRUE(pr.motionValid(pa.path[k - 1], pa.path[k], k == 1)) << name << " segment " << k;
        EXPECT_TRUE(ps.d->collision().segmentValid(pa.path[k - 1], pa.path[k]));
      }
      if (name != "rrt" && name != "rrtconnect") continue;
      // RRT and RRT-Connect grow their own trees within anytime_iterations: the result is the
      // shorter of the initial path and the path the same planner finds on its own with that
      // budget and seed.
      SamplingOptions alone;
      alone.max_iterations = 300;
      Rng c(5);
      const StagePlan own = planner->solve(pr, c, alone, Clock::time_point::max());
      const bool shorter = own.status == PlannerStatus::Solved && pathLength(own.path) < pathLength(init.path);
      EXPECT_EQ(pa.path, shorter ? own.path : init.path) << name << " problem " << i;
      (shorter ? replaced : kept) += 1;
    }
  }
  // Both outcomes occur on these problems.
  EXPECT_GT(replaced, 0);
  EXPECT_GT(kept, 0);
}

TEST(InitialPath, RrtFamilyWithoutItPlansToItsFirstSolution) {
  // Without an initial path (the pure sampling mode) RRT and RRT-Connect stop at their first own
  // solution, found after it was started, within max_iterations.
  const Problems ps = paperProblems(0.1);
  for (const std::string name : {"rrt", "rrtconnect"}) {
    for (std::size_t i = 0; i < ps.problems.size(); ++i) {
      Rng rng(3 + i);
      const StagePlan p = makeSamplingPlanner(name)->solve(*ps.problems[i], rng, SamplingOptions{}, Clock::time_point::max());
      ASSERT_EQ(p.status, PlannerStatus::Solved) << name;
      EXPECT_GT(p.first_solution_s, 0.0) << name;
      EXPECT_GT(p.iterations, 0U) << name;
    }
  }
}

/// An open square whose goal set can be sampled but holds no valid state.
class InvalidGoal final : public PlanningProblem {
 public:
  Vec2 start() const override { return {1.0, 1.0}; }
  Vec2 sampleFree(Rng& rng) const override { return {rng.uniform(0.0, 10.0), rng.uniform(0.0, 10.0)}; }
  bool sampleGoal(Rng& rng, Vec2* out) const override {
    *out = Vec2(rng.uniform(8.0, 9.0), rng.uniform(8.0, 9.0));
    return true;
  }
  bool isGoal(const Vec2& p) const override { return p.x() > 8.0 && p.x() < 9.0 && p.y() > 8.0 && p.y() < 9.0; }
  bool isValid(const Vec2& p) const override { return !isGoal(p); }
  bool motionValid(const Vec2& a, const Vec2& b, bool) const override {
    countMotionCheck();
    return isValid(a) && isValid(b);
  }
  Rect bounds() const override { return {0.0, 0.0, 10.0, 10.0}; }
  double samplingMeasure() const override { return 100.0; }
};

TEST(PlannerRegistry, OmplGivesUpWhenNoGoalSampleIsValid) {
  // OMPL's RRT-Connect waits for a valid goal sample until its termination condition holds;
  // the backend ends that wait once every goal sample OMPL may draw was invalid, instead of at
  // the deadline (the motion-check budget is never reached when nothing is checked).
  if (!hasOmpl()) GTEST_SKIP() << "built without OMPL";
  const InvalidGoal problem;
  Rng rng(1);
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  const StagePlan p = makeSamplingPlanner("ompl:RRTConnect")->solve(problem, rng, SamplingOptions{}, deadline);
  EXPECT_EQ(p.status, PlannerStatus::Failed);  // not Timeout: it stopped long before the deadline
  EXPECT_LT(Clock::now(), deadline);
  // The built-in RRT-Connect gives up within its iteration budget too.
  SamplingOptions o;
  o.max_iterations = 200;
  Rng r2(1);
  EXPECT_EQ(makeSamplingPlanner("rrtconnect")->solve(problem, r2, o, deadline).status, PlannerStatus::Failed);
}

TEST(PlannerRegistry, OmplNamesNeedTheBackend) {
  if (hasOmpl()) {
    EXPECT_NO_THROW(makeSamplingPlanner("ompl:RRTConnect"));
    EXPECT_THROW(makeSamplingPlanner("ompl:NoSuchPlanner"), std::invalid_argument);
  } else {
    try {
      makeSamplingPlanner("ompl:RRTConnect");
      FAIL();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("LTLPLAN_WITH_OMPL"), std::string::npos);
    }
  }
}

TEST(StageProblem, TargetOnlyAtTheEndAndExitOnlyOnce) {
  // Three cells in a row: A | B | C. Stage in B with target C; A is forbidden.
  Map m;
  m.workspace = Rect(0, 0, 3, 1);
  m.start = Vec2(1.5, 0.5);
  m.regions.push_back({"a", Rect(0, 0, 1, 1), "", {}});
  m.regions.push_back({"c", Rect(2, 0, 3, 1), "", {}});
  const auto d = Decomposition::build(std::make_shared<Map>(m), {true});
  ASSERT_EQ(d->numCells(), 3);
  const int a = d->locate(Vec2(0.5, 0.5));
  const int b = d->locate(Vec2(1.5, 0.5));
  const int c = d->locate(Vec2(2.5, 0.5));
  std::vector<CellRole> roles(3, CellRole::Forbidden);
  roles[static_cast<std::size_t>(b)] = CellRole::Allowed;
  roles[static_cast<std::size_t>(c)] = CellRole::Target;
  const CellStageProblem p(*d, roles, {b}, {c}, m.start, 0.0);
  EXPECT_TRUE(p.motionValid(Vec2(1.2, 0.5), Vec2(1.8, 0.5), false));
  EXPECT_TRUE(p.motionValid(Vec2(1.2, 0.5), Vec2(2.5, 0.5), false));    // ends in the target
  EXPECT_FALSE(p.motionValid(Vec2(2.5, 0.5), Vec2(1.5, 0.5), false));   // leaves the target
  EXPECT_FALSE(p.motionValid(Vec2(1.5, 0.5), Vec2(0.5, 0.5), false));   // forbidden cell
  EXPECT_TRUE(p.isGoal(Vec2(2.5, 0.5)));
  EXPECT_FALSE(p.isValid(Vec2(0.5, 0.5)));
  // Clearance keeps motions 0.2 away from A.
  const CellStageProblem q(*d, roles, {b}, {c}, m.start, 0.2);
  EXPECT_FALSE(q.motionValid(Vec2(1.1, 0.5), Vec2(1.5, 0.5), false));
  EXPECT_TRUE(q.motionValid(Vec2(1.3, 0.5), Vec2(1.5, 0.5), false));
  // Exit-only: B may be left but not re-entered.
  roles[static_cast<std::size_t>(b)] = CellRole::ExitOnly;
  roles[static_cast<std::size_t>(a)] = CellRole::Allowed;
  roles[static_cast<std::size_t>(c)] = CellRole::Forbidden;
  const CellStageProblem e(*d, roles, {a}, {}, m.start, 0.0);
  EXPECT_TRUE(e.motionValid(Vec2(1.5, 0.5), Vec2(0.5, 0.5), true));
  EXPECT_TRUE(e.motionValid(Vec2(1.5, 0.5), Vec2(1.4, 0.5), true));
  EXPECT_FALSE(e.motionValid(Vec2(0.5, 0.5), Vec2(1.5, 0.5), false));
  EXPECT_TRUE(e.motionValid(Vec2(0.5, 0.5), Vec2(0.6, 0.5), false));
}

TEST(StageProblem, OneWayZoneRejectsMotionAgainstIt) {
  Map m;
  m.workspace = Rect(0, 0, 4, 2);
  m.start = Vec2(0.5, 1);
  m.one_way.push_back({"lane", Rect(1, 0, 3, 2), Direction::PosX});
  const auto d = Decomposition::build(std::make_shared<Map>(m), {true});
  std::vector<CellRole> roles(static_cast<std::size_t>(d->numCells()), CellRole::Allowed);
  const CellStageProblem p(*d, roles, {0}, {}, m.start, 0.0);
  EXPECT_TRUE(p.motionValid(Vec2(0.5, 1), Vec2(3.5, 1), false));
  EXPECT_FALSE(p.motionValid(Vec2(3.5, 1), Vec2(0.5, 1), false));
  EXPECT_TRUE(p.motionValid(Vec2(2, 0.5), Vec2(2, 1.5), false));  // across the lane is fine
  EXPECT_TRUE(p.motionValid(Vec2(0.9, 1), Vec2(0.1, 1), false));  // outside the zone
}

}  // namespace
}  // namespace ltlplan
