#pragma once
// Sampling-based planners over a PlanningProblem.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ltlplan/sampling/nearest.hpp"
#include "ltlplan/sampling/problem.hpp"

namespace ltlplan {

using Clock = std::chrono::steady_clock;

enum class PlannerStatus { Solved, Failed, Timeout };
std::string toString(PlannerStatus s);

/// Options shared by the sampling planners (the names are the JSON/Python/CLI keys).
struct SamplingOptions {
  /// RRT family: longest edge added to a tree (m). 0 (the default) = automatic: 1/20 of the
  /// larger side of the workspace (plan(), which records the value in the result's options), or
  /// of the problem's bounds when a planner is called on its own.
  double step_size = 0.0;
  /// Probability of sampling the goal set instead of the free space (RRT), or share of
  /// roadmap samples placed in the goal set (PRM).
  double goal_bias = 0.05;
  /// RRT: iterations per stage; PRM: samples per stage, over all growth rounds.
  std::size_t max_iterations = 20000;
  /// PRM*, and PRM given an initial_path: samples per growth round once a solution is known (the improvement rounds, each
  /// ending with a query). Until the first solution PRM and PRM* connect every sample as it is
  /// drawn and answer the query as soon as the roadmap joins the start to the goal.
  std::size_t num_samples = 300;
  /// PRM: neighbours tried per new roadmap node (PRM* uses e (1 + 1/d) log n instead).
  int k_neighbors = 10;
  /// RRT* / PRM* (and PRM given an initial_path): iterations (PRM: samples) spent improving the
  /// path after the first solution, within max_iterations and the time budget (0 = stop at the
  /// first solution).
  std::size_t anytime_iterations = 1000;
  NearestNeighborsType nearest_neighbors = NearestNeighborsType::KdTree;
  /// Keep the tree / roadmap in the result (for plots).
  bool record_graph = false;
  /// Set to true (from any thread or a signal handler) to stop planning; the planner then
  /// returns with status Timeout. Not owned; may be null (the one cancellation convention:
  /// PlanOptions::cancel, SearchOptions::cancel).
  const std::atomic<bool>* cancel = nullptr;
  /// A valid path from the start into the goal to begin with (not owned; may be null; not part
  /// of the JSON). PRM, RRT* and PRM* take it as their first solution: its points become tree /
  /// roadmap nodes joined in order, and they spend anytime_iterations improving on it. RRT and
  /// RRT-Connect take it as their first solution too and grow their own trees for
  /// anytime_iterations, keeping their path only where it is shorter. The OMPL planners ignore
  /// it. The caller guarantees that every segment is a
  /// valid motion.
  const std::vector<Vec2>* initial_path = nullptr;
};

/// A tree or roadmap, for plots and statistics.
struct PlannerGraph {
  std::vector<Vec2> nodes;
  std::vector<std::pair<int, int>> edges;
};

struct StagePlan {
  PlannerStatus status = PlannerStatus::Failed;
  std::vector<Vec2> path;
  std::size_t iterations = 0;
  std::size_t samples = 0;
  std::size_t motion_checks = 0;
  std::size_t graph_nodes = 0;
  std::size_t graph_edges = 0;
  double time_s = 0.0;
  /// When the first solution was found (anytime planners keep improving after it).
  double first_solution_s = 0.0;
  PlannerGraph graph;
};

class SamplingPlanner {
 public:
  virtual ~SamplingPlanner() = default;
  virtual std::string name() const = 0;
  /// Plan until solved, the iteration budget is spent, or the deadline passes.
  virtual StagePlan solve(const PlanningProblem& problem, Rng& rng, const SamplingOptions& options,
                          Clock::time_point deadline) const = 0;
};

/// A planner of builtinPlannerNames() (or "ompl:<Name>" when built with OMPL); throws
/// std::invalid_argument for other names.
std::unique_ptr<SamplingPlanner> makeSamplingPlanner(const std::string& name);
/// The built-in planners' names, the one list of them: "rrt", "prm", "rrtstar", "prmstar",
/// "rrtconnect".
std::vector<std::string> builtinPlannerNames();
/// builtinPlannerNames() and, when built with OMPL, "ompl:<Name>" for each OMPL planner offered.
std::vector<std::string> samplingPlannerNames();
/// Whether the OMPL backend was built in.
bool hasOmpl();

double pathLength(const std::vector<Vec2>& path);

}  // namespace ltlplan
