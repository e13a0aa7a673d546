#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "ltlplan/json_io.hpp"
#include "ltlplan/planner.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

bool visits(const std::vector<std::vector<std::string>>& trace, const std::string& name, std::size_t* first = nullptr) {
  for (std::size_t i = 0; i < trace.size(); ++i) {
    if (std::find(trace[i].begin(), trace[i].end(), name) != trace[i].end()) {
      if (first != nullptr) *first = i;
      return true;
    }
  }
  return false;
}

struct Case {
  std::string planner;
  HighLevel high_level;
  bool merge;
};

class PaperTasks : public ::testing::TestWithParam<Case> {};

TEST_P(PaperTasks, SequentialWithSafety) {
  const Case c = GetParam();
  const auto d = Decomposition::build(testing::paperMap(), {c.merge});
  const Dfa dfa = testing::sequentialDfa();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlanOptions o;
    o.planner = c.planner;
    o.high_level = c.high_level;
    o.seed = seed;
    const PlanResult r = plan(*d, dfa, o);
    ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
    EXPECT_EQ(r.path.front(), d->map().start);
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      ASSERT_TRUE(d->collision().segmentValid(r.path[i - 1], r.path[i])) << "segment " << i << " touches an obstacle";
    }
    const auto trace = testing::labelTrace(*d, r.path);
    EXPECT_TRUE(dfa.accepts(trace));
    std::size_t g1 = 0;
    ASSERT_TRUE(visits(trace, "g1", &g1));
    for (std::size_t i = g1; i < trace.size(); ++i) {
      EXPECT_EQ(std::find(trace[i].begin(), trace[i].end(), "us"), trace[i].end()) << "enters us after g1";
    }
    EXPECT_NEAR(r.path_length, pathLength(r.path), 1e-9);
    EXPECT_GT(r.motion_checks, 0U);
  }
}

TEST_P(PaperTasks, ChoiceTask) {
  const Case c = GetParam();
  const auto d = Decomposition::build(testing::paperMap(), {c.merge});
  const Dfa dfa = testing::choiceDfa();
  PlanOptions o;
  o.planner = c.planner;
  o.high_level = c.high_level;
  o.seed = 3;
  const PlanResult r = plan(*d, dfa, o);
  if (c.high_level == HighLevel::None) {
    EXPECT_EQ(r.status, PlanStatus::UnsupportedTask);
    EXPECT_NE(r.message.find("choice between regions"), std::string::npos) << r.message;
    EXPECT_TRUE(r.path.empty());
    return;
  }
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  const auto trace = testing::labelTrace(*d, r.path);
  EXPECT_TRUE(dfa.accepts(trace));
  EXPECT_TRUE(visits(trace, "g2"));   // the nearer choice
  EXPECT_FALSE(visits(trace, "g1"));
}

INSTANTIATE_TEST_SUITE_P(
    All, PaperTasks,
    ::testing::Values(Case{"rrt", HighLevel::Dijkstra, true}, Case{"rrt", HighLevel::Bfs, true},
                      Case{"prm", HighLevel::Dijkstra, true}, Case{"prm", HighLevel::Bfs, true},
                      Case{"rrt", HighLevel::Bfs, false}, Case{"prm", HighLevel::Dijkstra, false},
                      Case{"rrt", HighLevel::None, true}, Case{"prm", HighLevel::None, true}),
    [](const ::testing::TestParamInfo<Case>& info) {
      return info.param.planner + "_" + toString(info.param.high_level) + (info.param.merge ? "_merged" : "_grid");
    });

TEST(Plan, GoalScheduleOfTheSequentialTask) {
  const auto d = Decomposition::build(testing::paperMap(), {true});
  const Dfa dfa = testing::sequentialDfa();
  const TransitionSystem ts(*d, dfa);
  const GoalSchedule s = goalSchedule(ts);
  ASSERT_TRUE(s.supported) << s.reason;
  ASSERT_EQ(s.legs.size(), 4U);
  EXPECT_EQ(s.legs[0].goal, "g1");
  EXPECT_TRUE(s.legs[0].excluded.empty());
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_EQ(s.legs[i].goal, "g" + std::to_string(i + 1));
    EXPECT_EQ(s.legs[i].excluded, std::vector<std::string>{"us"});
  }
}

TEST(Plan, UnsatisfiableIsAStatus) {
  const auto d = Decomposition::build(testing::paperMap(), {true});
  const Dfa never({"g1"}, {{}, {"g1"}}, 2, 0, {}, {{0, 1}, {1, 1}}, -2);
  for (HighLevel h : {HighLevel::Dijkstra, HighLevel::Bfs, HighLevel::None}) {
    PlanOptions o;
    o.high_level = h;
    const PlanResult r = plan(*d, never, o);
    EXPECT_EQ(r.status, PlanStatus::Unsatisfiable) << toString(h);
    EXPECT_FALSE(r.message.empty());
  }
}

TEST(Plan, LowLevelBudgetFailureIsAStatus) {
  // Pure sampling (the paper's mode): a stage whose sampler runs out of iterations fails.
  const auto d = Decomposition::build(testing::paperMap(), {true});
  PlanOptions o;
  o.sampling.max_iterations = 2;
  o.sampling.goal_bias = 0.0;
  o.low_level = LowLevel::Sampling;
  const PlanResult r = plan(*d, testing::sequentialDfa(), o);
  EXPECT_EQ(r.status, PlanStatus::LowLevelFailure);
  EXPECT_NE(r.message.find("max_iterations=2"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.empty());
  // With the route channel the same budget still solves: the channel path stands in.
  o.low_level = LowLevel::Channel;
  const PlanResult c = plan(*d, testing::sequentialDfa(), o);
  ASSERT_EQ(c.status, PlanStatus::Solved) << c.message;
  EXPECT_TRUE(testing::sequentialDfa().accepts(testing::labelTrace(*d, c.path)));
  int from_channel = 0;
  for (const StageResult& s : c.stages) {
    EXPECT_FALSE(s.channel_path.empty());
    from_channel += s.source == "channel" ? 1 : 0;
  }
  EXPECT_GT(from_channel, 0);
  for (std::size_t i = 1; i < c.path.size(); ++i) EXPECT_TRUE(d->collision().segmentValid(c.path[i - 1], c.path[i]));
}

TEST(Plan, OptionsJson) {
  const PlanOptions o = planOptionsFromJson(nlohmann::json::parse(R"({"planner": "prm", "seed": 9, "k_neighbors": 4})"));
  EXPECT_EQ(o.planner, "prm");
  EXPECT_EQ(o.seed, 9U);
  EXPECT_EQ(o.sampling.k_neighbors, 4);
  EXPECT_EQ(planOptionsToJson(planOptionsFromJson(planOptionsToJson(o))), planOptionsToJson(o));
  auto err = [](const char* text) {
    try {
      planOptionsFromJson(nlohmann::json::parse(text));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err(R"({"planner": "rrtx"})").find("planner: 'rrtx' is not one of"), std::string::npos);
  EXPECT_NE(err(R"({"stepsize": 1})").find("did you mean 'step_size'"), std::string::npos);
  EXPECT_NE(err(R"({"goal_bias": 2})").find("goal_bias: must be in [0, 1]"), std::string::npos);
  EXPECT_NE(err(R"({"seed": -1})").find("seed: must be >= 0"), std::string::npos);
  EXPECT_NE(err(R"({"high_level": "astar"})").find("high_level"), std::string::npos);
}

TEST(Plan, RunConfig) {
  nlohmann::json cfg = {{"map", "examples/paper.json"},
                        {"dfa", dfaToJson(testing::sequentialDfa())},
                        {"planner", "rrt"},
                        {"seed", 2}};
  const RunConfig rc = RunConfig::fromJson(cfg, LTLPLAN_SOURCE_DIR);
  const auto out = runConfig(rc);
  EXPECT_EQ(out.at("status"), "solved");
  EXPECT_GT(out.at("path").size(), 2U);
  EXPECT_GT(out.at("decomposition").at("num_cells").get<int>(), 0);
  cfg["colour"] = "red";
  EXPECT_THROW(RunConfig::fromJson(cfg, LTLPLAN_SOURCE_DIR), std::invalid_argument);
}

}  // namespace
}  // namespace ltlplan

namespace ltlplan {
namespace {

// A wall with a 20 um slot, 2 m long (the short way: random samples practically never thread
// it) and a wide gap (the long way).
std::shared_ptr<Map> slotMap() {
  auto m = std::make_shared<Map>();
  m->workspace = Rect(0, 0, 10, 4);
  m->start = Vec2(1, 2);
  m->regions.push_back({"g", Rect(8.5, 1.5, 9.5, 2.5), "", {}});
  m->obstacles.push_back({"low", ObstacleShape::Rectangle, Rect(4, 0, 6, 1.99999)});
  m->obstacles.push_back({"high", ObstacleShape::Rectangle, Rect(4, 2.00001, 6, 3.0)});
  m->validate();
  return m;
}

TEST(Plan, FeedbackReroutesAroundAStageThatFails) {
  const auto d = Decomposition::build(slotMap(), {true});
  const Dfa reach({"g"}, {{}, {"g"}}, 2, 0, {1}, {{0, 1}, {1, 1}}, -1);
  PlanOptions o;
  o.sampling.max_iterations = 3000;
  o.clearance = 0.1;
  o.corridor = Corridor::Route;
  o.low_level = LowLevel::Sampling;  // the feedback loop serves pure sampling
  const PlanResult r = plan(*d, reach, o);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_GE(r.replans, 1);
  // The path goes over the wall through the wide gap, not through the slot.
  bool over = false;
  for (const Vec2& p : r.path) over |= p.y() > 3.0 && p.x() >= 4.0 && p.x() <= 6.0;
  EXPECT_TRUE(over);
  EXPECT_TRUE(reach.accepts(testing::labelTrace(*d, r.path)));
  o.max_replans = 0;
  const PlanResult no = plan(*d, reach, o);
  EXPECT_EQ(no.status, PlanStatus::LowLevelFailure);
  // The route channel threads the slot: no re-routing, and the path goes through it, keeping
  // a share of the slot's half-width from both walls.
  o.low_level = LowLevel::Channel;
  const PlanResult thin = plan(*d, reach, o);
  ASSERT_EQ(thin.status, PlanStatus::Solved) << thin.message;
  EXPECT_EQ(thin.replans, 0);
  bool through = false;
  for (std::size_t i = 1; i < thin.path.size(); ++i) {
    through |= thin.path[i].x() > 4.0 && thin.path[i - 1].x() < 6.0 && std::abs(thin.path[i].y() - 2.0) < 0.00001;
    EXPECT_TRUE(d->collision().segmentValid(thin.path[i - 1], thin.path[i]));
  }
  EXPECT_TRUE(through);
  EXPECT_TRUE(reach.accepts(testing::labelTrace(*d, thin.path)));
}

TEST(Plan, ShorteningNeverLengthensAndKeepsTheTaskSatisfied) {
  const auto d = Decomposition::build(testing::paperMap(), {true});
  const Dfa dfa = testing::sequentialDfa();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlanOptions o;
    o.seed = seed;
    const PlanResult r = plan(*d, dfa, o);
    ASSERT_EQ(r.status, PlanStatus::Solved);
    EXPECT_LE(pathLength(r.path), pathLength(r.raw_path) + 1e-9);
    EXPECT_TRUE(dfa.accepts(testing::labelTrace(*d, r.path)));
    // Hard: the robot radius everywhere; soft: the clearance wherever the cells passed allow it.
    const std::vector<double> soft = cellClearances(*d, o.clearance);
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      EXPECT_TRUE(d->collision().segmentValid(r.path[i - 1], r.path[i]));
      double keep = o.clearance;
      std::vector<int> touched;
      for (const Vec2& p : {r.path[i - 1], r.path[i]}) {
        d->cellsIntersecting(Rect(p.x(), p.y(), p.x(), p.y()), &touched);
        for (int c : touched) keep = std::min(keep, soft[static_cast<std::size_t>(c)]);
      }
      for (const CellCrossing& cr : d->traceSegment(r.path[i - 1], r.path[i])) keep = std::min(keep, soft[static_cast<std::size_t>(cr.cell)]);
      // The first stage leaves the start, which may itself be closer than its clearance.
      if (i > 1) EXPECT_TRUE(d->collision().segmentValid(r.path[i - 1], r.path[i], keep - 1e-9)) << i << " keep " << keep << " dist " << d->collision().segmentDistance(r.path[i - 1], r.path[i]) << " at " << r.path[i - 1].transpose() << " -> " << r.path[i].transpose();
    }
    o.shorten = false;
    const PlanResult raw = plan(*d, dfa, o);
    ASSERT_EQ(raw.path.size(), raw.raw_path.size());
    EXPECT_EQ(raw.path, raw.raw_path);
    EXPECT_EQ(raw.raw_path, r.raw_path);  // shortening runs after planning, with its own seed
  }
}

}  // namespace
}  // namespace ltlplan

namespace ltlplan {
namespace {

TEST(Plan, CancelFlagStopsPlanning) {
  const auto d = Decomposition::build(testing::paperMap(), {true});
  PlanOptions o;
  o.planner = "prmstar";
  o.sampling.anytime_iterations = 1000000;
  o.sampling.max_iterations = 1000000;
  std::atomic<bool> cancel{true};  // already raised
  o.cancel = &cancel;
  const PlanResult r = plan(*d, testing::sequentialDfa(), o);
  EXPECT_EQ(r.status, PlanStatus::Cancelled);
  EXPECT_TRUE(r.path.empty());
  // The result does not keep the caller's flag (it may outlive it).
  EXPECT_EQ(r.options.cancel, nullptr);
  EXPECT_EQ(r.options.sampling.cancel, nullptr);
  for (const StageResult& s : r.stages) EXPECT_LE(s.plan.iterations, 32U);  // stopped at the first check
  cancel.store(false);
  o.sampling.anytime_iterations = 10;
  EXPECT_EQ(plan(*d, testing::sequentialDfa(), o).status, PlanStatus::Solved);
}

}  // namespace
}  // namespace ltlplan

namespace ltlplan {
namespace {

// The registry: one list of option keys, high-level searches and built-in planners, which the
// reader, the writer and the planner factory all follow.
TEST(Registry, OptionKeysAreWhatTheReaderAndTheWriterUse) {
  const auto& keys = planOptionKeys();
  const nlohmann::json written = planOptionsToJson(PlanOptions());
  ASSERT_EQ(written.size(), keys.size());
  std::set<std::string> seen;
  for (const auto& k : keys) {
    EXPECT_TRUE(seen.insert(k).second) << "repeated key " << k;
    ASSERT_TRUE(written.contains(k)) << k;
    // Each key is read back alone (an unknown one would be refused).
    EXPECT_NO_THROW(planOptionsFromJson({{k, written.at(k)}})) << k;
  }
  EXPECT_EQ(keys.front(), "planner");
  try {
    (void)planOptionsFromJson({{"stepsize", 0.5}});
    ADD_FAILURE() << "unknown key accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'step_size'"), std::string::npos) << e.what();
  }
}

TEST(Registry, HighLevelNamesAndPlannerNames) {
  const auto& names = highLevelNames();
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names.front(), toString(PlanOptions().high_level));  // the default first
  for (const auto& n : names) EXPECT_EQ(toString(highLevelFromString(n)), n);
  try {
    (void)highLevelFromString("astar");
    ADD_FAILURE() << "unknown high_level accepted";
  } catch (const std::invalid_argument& e) {
    for (const auto& n : names) EXPECT_NE(std::string(e.what()).find("\"" + n + "\""), std::string::npos) << e.what();
  }
  const auto builtin = builtinPlannerNames();
  EXPECT_EQ(builtin, (std::vector<std::string>{"rrt", "prm", "rrtstar", "prmstar", "rrtconnect"}));
  const auto all = samplingPlannerNames();
  ASSERT_GE(all.size(), builtin.size());
  EXPECT_TRUE(std::equal(builtin.begin(), builtin.end(), all.begin()));
  for (std::size_t i = builtin.size(); i < all.size(); ++i) EXPECT_EQ(all[i].rfind("ompl:", 0), 0u) << all[i];
  for (const auto& n : builtin) EXPECT_NE(makeSamplingPlanner(n), nullptr) << n;
  EXPECT_THROW(makeSamplingPlanner("rrtstr"), std::invalid_argument);
}

}  // namespace
}  // namespace ltlplan
