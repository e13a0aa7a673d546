// The library's contracts: error types (bad input vs I/O), ownership (what may outlive what) and
// thread safety of const methods.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>
#include <vector>

#include "ltlplan/errors.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/json_io.hpp"
#include "ltlplan/map.hpp"
#include "ltlplan/planner.hpp"
#include "ltlplan/product.hpp"
#include "ltlplan/stage_problem.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ltlplan_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The public headers offer the formats as text (nlohmann-json is internal): each text writer is
// read back by its reader, and it prints the document the internal JSON writer builds.
TEST(TextFormats, MapDfaOptionsAndResultRoundTripAsText) {
  const Map m = Map::fromFile(testing::sourcePath("examples/paper.json"));
  const std::string text = m.toJsonText();
  EXPECT_EQ(text, mapToJson(m).dump());
  EXPECT_EQ(Map::fromJsonText(text).toJsonText(), text);
  EXPECT_EQ(Map::fromJsonText(m.toJsonText(2)).toJsonText(), text);
  EXPECT_NE(m.toJsonText(2), text);  // indented over several lines
  EXPECT_NE(m.toJsonText(2).find('\n'), std::string::npos);
  // The example tasks travel as JSON text.
  EXPECT_TRUE(nlohmann::json::parse(m.tasks_json).contains("sequential_with_safety"));
  EXPECT_NE(text.find("\"sequential_with_safety\""), std::string::npos);
  Map no_tasks = m;
  no_tasks.tasks_json = "{}";
  EXPECT_EQ(no_tasks.toJsonText().find("\"tasks\""), std::string::npos);
  no_tasks.tasks_json = "{not json";
  try {
    (void)no_tasks.toJsonText();
    ADD_FAILURE() << "bad tasks_json accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("tasks: invalid JSON", 0), 0u) << e.what();
  }

  const Dfa d = testing::sequentialDfa();
  EXPECT_EQ(d.toJsonText(), dfaToJson(d).dump());
  const Dfa back = Dfa::fromJsonText(d.toJsonText());
  EXPECT_EQ(back.toJsonText(), d.toJsonText());
  EXPECT_EQ(back.trap(), 5);
  EXPECT_THROW(Dfa::fromJsonText(R"({"format": "ltlplan.dfa"})"), std::invalid_argument);

  const PlanOptions o = PlanOptions::fromJsonText(R"({"planner": "prm", "seed": 9, "visit_depth": 0.25})");
  EXPECT_EQ(o.planner, "prm");
  EXPECT_EQ(o.seed, 9u);
  ASSERT_TRUE(o.visit_depth.has_value());
  EXPECT_DOUBLE_EQ(*o.visit_depth, 0.25);
  EXPECT_EQ(o.toJsonText(), planOptionsToJson(o).dump());
  EXPECT_EQ(PlanOptions::fromJsonText(o.toJsonText()).toJsonText(), o.toJsonText());
  EXPECT_EQ(PlanOptions::fromJsonText("{}").toJsonText(), PlanOptions().toJsonText());
  try {
    (void)PlanOptions::fromJsonText(R"({"planer": "rrt"})");
    ADD_FAILURE() << "unknown key accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'planner'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PlanOptions::fromJsonText("{"), std::invalid_argument);

  const auto map = std::make_shared<Map>(m);
  DecompositionOptions dopts;
  dopts.visit_depth = o.visit_depth;
  const PlanResult r = plan(*Decomposition::build(map, dopts), d, o);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  const auto doc = nlohmann::json::parse(r.toJsonText());
  EXPECT_EQ(doc, planResultToJson(r));
  EXPECT_EQ(doc.at("status"), "solved");
  EXPECT_EQ(doc.at("path").size(), r.path.size());
  // The result records the options it ran with: step_size 0 (automatic) resolved.
  EXPECT_GT(r.options.sampling.step_size, 0.0);
  auto ran_with = planOptionsToJson(o);
  ran_with["step_size"] = r.options.sampling.step_size;
  EXPECT_EQ(doc.at("options"), ran_with);
}

TEST(Errors, IoErrorIsNotBadInput) {
  static_assert(!std::is_base_of_v<std::invalid_argument, IoError>);
  static_assert(std::is_base_of_v<std::runtime_error, IoError>);
  const fs::path dir = freshDir("io");
  const std::string missing = (dir / "missing.json").string();
  try {
    Map::fromFile(missing);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    FAIL() << "a missing file is not bad input: " << e.what();
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), missing);
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readTextFile(dir.string()), IoError);  // a directory
  // A config whose map file is missing: I/O; a config with a bad key: bad input.
  {
    std::ofstream(dir / "c.json") << R"({"map": "nowhere.json", "dfa": {}})";
    EXPECT_THROW(RunConfig::fromFile((dir / "c.json").string()), IoError);
    std::ofstream(dir / "bad.json") << "{ not json";
    EXPECT_THROW(RunConfig::fromFile((dir / "bad.json").string()), std::invalid_argument);
  }
  // Writing into a folder that does not exist, or over a folder.
  EXPECT_THROW(writeFileAtomic((dir / "no" / "out.json").string(), "{}"), IoError);
  fs::create_directories(dir / "sub");
  fs::create_directories(dir / "sub" / "x");
  std::ofstream(dir / "sub" / "x" / "f") << "keep";
  EXPECT_THROW(writeFileAtomic((dir / "sub" / "x").string(), "{}"), IoError);
  EXPECT_TRUE(fs::exists(dir / "sub" / "x" / "f"));
  for (const auto& e : fs::directory_iterator(dir / "sub")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left " << e.path();
  }
  writeFileAtomic((dir / "ok.json").string(), "{}\n");
  EXPECT_EQ(readTextFile((dir / "ok.json").string()), "{}\n");
  fs::remove_all(dir);
}

TEST(Ownership, TransitionSystemOutlivesTheCallersPointers) {
  // Neither the decomposition nor the DFA is kept by the caller: the transition system owns them.
  std::weak_ptr<const Decomposition> weak;
  std::unique_ptr<TransitionSystem> ts;
  {
    auto d = Decomposition::build(testing::paperMap());
    weak = d;
    ts = std::make_unique<TransitionSystem>(*d, testing::sequentialDfa());
  }
  ASSERT_FALSE(weak.expired());
  const TransitionSystem plain(*Decomposition::build(testing::paperMap()), testing::sequentialDfa());
  EXPECT_EQ(plain.decomposition().numCells(), ts->decomposition().numCells());
  const Route r = searchProduct(*ts);
  ASSERT_EQ(r.status, SearchStatus::Solved);
  EXPECT_TRUE(ts->dfa().isAccepting(r.steps.back().dfa_state));
  // A stage problem keeps the decomposition alive after the transition system is gone.
  auto problem = makeStageProblem(*ts, r.stages.front(), ts->decomposition().map().start, Corridor::Safe, 0.1);
  ts.reset();
  ASSERT_FALSE(weak.expired());
  EXPECT_TRUE(problem->isValid(problem->start()));
  problem.reset();
  EXPECT_TRUE(weak.expired());  // and nothing else holds it
  // Shared DFA: no copy.
  auto d = Decomposition::build(testing::paperMap());
  auto dfa = std::make_shared<const Dfa>(testing::sequentialDfa());
  const TransitionSystem shared(d, dfa);
  EXPECT_EQ(&shared.dfa(), dfa.get());
  EXPECT_THROW(TransitionSystem(d, nullptr), std::invalid_argument);
}

TEST(Threading, ConstStageProblemIsSafeToShare) {
  const auto d = Decomposition::build(testing::paperMap());
  const TransitionSystem ts(*d, testing::sequentialDfa());
  const Route r = searchProduct(ts);
  ASSERT_EQ(r.status, SearchStatus::Solved);
  const auto clearances = std::make_shared<const std::vector<double>>(cellClearances(*d, 0.1));
  std::vector<std::unique_ptr<CellStageProblem>> problems;
  for (const Stage& st : r.stages) {
    if (st.target_cell < 0) continue;
    problems.push_back(makeStageProblem(ts, st, d->cell(st.cells.front()).rect.center(), Corridor::Safe, 0.1, clearances));
  }
  ASSERT_FALSE(problems.empty());
  // Random motions, answered once serially, then by four threads at once.
  Rng rng(7);
  std::vector<std::pair<Vec2, Vec2>> motions;
  const Rect b = d->map().workspace;
  for (int i = 0; i < 4000; ++i) {
    const Vec2 a(rng.uniform(b.xmin, b.xmax), rng.uniform(b.ymin, b.ymax));
    const Vec2 c = a + Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2));
    motions.emplace_back(a, c);
  }
  auto answer = [&](std::vector<char>* out) {
    out->clear();
    for (const auto& p : problems) {
      for (const auto& [a, c] : motions) {
        out->push_back(static_cast<char>(p->motionValid(a, c, false)));
        out->push_back(static_cast<char>(p->isValid(a)));
      }
    }
  };
  std::vector<char> serial;
  answer(&serial);
  std::size_t valid = 0;
  for (char v : serial) valid += v != 0 ? 1 : 0;
  ASSERT_GT(valid, 0U);  // some motions are valid, some are not: the comparison can fail
  ASSERT_LT(valid, serial.size());
  std::vector<std::vector<char>> results(4);
  std::vector<std::thread> threads;
  for (auto& res : results) threads.emplace_back(answer, &res);
  for (auto& t : threads) t.join();
  for (const auto& res : results) EXPECT_EQ(res, serial);
  for (const auto& p : problems) EXPECT_EQ(p->motionChecks(), 5 * motions.size());
}

}  // namespace
}  // namespace ltlplan
