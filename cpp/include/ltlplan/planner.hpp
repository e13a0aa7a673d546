#pragma once
// The hierarchical planner: product search for a route, then region-constrained sampling
// stage by stage; and the goal-scheduling baseline without the high-level planner.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/dfa.hpp"
#include "ltlplan/product.hpp"
#include "ltlplan/sampling/planner.hpp"
#include "ltlplan/stage_problem.hpp"

namespace ltlplan {

/// Which cells a stage's motions may pass through (sampling always stays in the route's cells).
enum class Corridor {
  Route,  // only the stage's route cells (the paper's rule)
  Safe,   // any cell whose letter keeps the DFA in the stage's state (default: the label trace
          // may differ from the route's, but every added letter leaves the DFA state unchanged,
          // so acceptance is the same, and shortcuts are no longer confined to the route)
};
std::string toString(Corridor c);
Corridor corridorFromString(const std::string& s);  // "route" | "safe"

/// How each stage of a route gets its path.
enum class LowLevel {
  Channel,   // the route-channel path (string-pulled through the stage's portals) is every stage's
             // guaranteed solution; the sampling planner runs with its budget and its path is used
             // when it finds one; PRM, RRT* and PRM* start from the channel path and improve on it
  Sampling,  // the paper's pure sampling: a stage fails when the planner finds no path
};
std::string toString(LowLevel l);
LowLevel lowLevelFromString(const std::string& s);  // "channel" | "sampling"

struct PlanOptions {
  std::string planner = "rrt";
  HighLevel high_level = HighLevel::Dijkstra;
  std::uint64_t seed = 0;
  /// Sampling options (step_size 0, the default, = 1/20 of the workspace's larger side).
  SamplingOptions sampling;
  /// Preferred distance (m) from cells a stage may not enter and from obstacles (beyond the
  /// robot radius), so that a tracking controller has room. A preference, not a wall: where the
  /// free space is narrower, motions keep a share of the local half-width (cellClearances).
  double clearance = 0.1;
  /// Hierarchical planning: where a stage's path comes from (see LowLevel).
  LowLevel low_level = LowLevel::Channel;
  Corridor corridor = Corridor::Safe;
  /// Wall-clock budget for the whole plan call (s).
  double timeout_s = 60.0;
  /// Dijkstra's entry points: portals are cut into pieces at most this long (m). 0 = automatic,
  /// 1/50 of the workspace's larger side and at most 8 pieces per portal; a value longer than every portal gives the plain
  /// portal-midpoint rule.
  double portal_step = 0.0;
  /// Product-search budget in expanded states (0 = unlimited).
  std::size_t max_expansions = 0;
  /// Shorten the path after planning (shortcuts and string pulling, validated exactly).
  bool shorten = true;
  /// Random shortcut attempts per stage.
  std::size_t shorten_iterations = 100;
  /// Shorten the whole task, not leg by leg (with shorten): the stage points, where one stage's
  /// visit ends and the next stage begins, slide inside their goal cells and shortcuts cross stage
  /// boundaries, every change validated by the stages' own rules (ShortenOptions::task).
  bool shorten_task = true;
  /// High-level feedback: how often a failed stage may send the route search around it.
  int max_replans = 3;
  /// How far (m) inside a region the robot's centre must get for the region to count as visited;
  /// empty (JSON null) = the robot's radius, i.e. its disc inside the region. A region too small
  /// for it is visited with the centre inside; a region with a target at its target. Being in a
  /// region without visiting it counts as in the region where the task forbids it and as outside
  /// where the task asks for it (see visitDfa). Must equal the decomposition's visit_depth.
  std::optional<double> visit_depth;
  /// Raise to stop planning from another thread or a signal handler; plan() then returns status
  /// Cancelled. Not owned (the caller keeps the flag alive for the call); may be null; not part
  /// of the JSON. The same convention as SamplingOptions::cancel and SearchOptions::cancel,
  /// which plan() sets to this flag; the result's options do not keep it.
  const std::atomic<bool>* cancel = nullptr;

  /// Keys: planOptionKeys() (planner, high_level, seed, step_size, goal_bias, max_iterations,
  /// num_samples, k_neighbors, nearest_neighbors, record_graph, anytime_iterations, clearance,
  /// low_level, corridor, timeout_s, portal_step, max_expansions, shorten, shorten_iterations,
  /// shorten_task, max_replans, visit_depth). Unknown keys are errors. Reads the JSON text of an object; throws std::invalid_argument
  /// naming the field.
  static PlanOptions fromJsonText(const std::string& text);
  /// The options as JSON text, every key present.
  std::string toJsonText() const;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The option keys of PlanOptions, the one list of them, in the order they are read and written:
/// the JSON config's keys, the Python keyword arguments and the command line's options.
const std::vector<std::string>& planOptionKeys();

enum class PlanStatus {
  Solved,
  Unsatisfiable,    // no route through the map satisfies the task
  LowLevelFailure,  // a stage found no path within its budget
  Timeout,          // the wall-clock budget ran out
  UnsupportedTask,  // goal scheduling cannot express the task
  Cancelled,        // stopped through PlanOptions::cancel (e.g. Ctrl-C)
};
std::string toString(PlanStatus s);

struct StageResult {
  int index = 0;
  int dfa_state = -1;
  /// Hierarchical: the stage's route cells and the cell that ends it.
  std::vector<int> cells;
  int target_cell = -1;
  /// Goal scheduling: the region to reach and the regions avoided.
  std::string goal_region;
  std::vector<std::string> excluded_regions;
  /// What the planner returned (raw; with low_level "channel" the route-channel path when the
  /// sampling planner found none) ... Hierarchical planning counts the stage's time_s and
  /// first_solution_s from the stage's beginning, the route-channel path's construction
  /// included: a planner that starts from the channel path has its first solution once that
  /// path is built; where the channel path stands in for a sampler that found none, the first
  /// solution is the stage's whole time.
  StagePlan plan;
  /// Where plan.path comes from: "sampling" (the planner, PRM / RRT* / PRM* possibly starting from the
  /// channel path) or "channel" (the route-channel path).
  std::string source = "sampling";
  /// Hierarchical: the stage's route-channel path (empty with low_level "sampling").
  std::vector<Vec2> channel_path;
  /// Seconds spent building channel_path (part of plan.time_s and plan.first_solution_s).
  double channel_s = 0.0;
  /// The soft clearance could not be kept through the channel, nor a quarter of it: the stage's
  /// motions were checked against the robot radius alone. (With a quarter, clearance_share is
  /// 0.25.)
  bool radius_only = false;
  double clearance_share = 1.0;
  /// ... and the stage's part of the final path (after shortening).
  std::vector<Vec2> path;
};

struct PlanTimings {
  double decomposition_s = 0.0;  // filled in by callers that decompose
  double product_search_s = 0.0;
  double low_level_s = 0.0;
  double shorten_s = 0.0;
  double total_s = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::Unsatisfiable;
  std::string message;
  std::vector<Vec2> path;
  /// The path before shortening.
  std::vector<Vec2> raw_path;
  std::vector<StageResult> stages;
  /// The route actually followed (after any re-routing).
  Route route;
  int replans = 0;
  /// Whether shortening could pull the path taut through its cell channel.
  bool string_pulled = false;
  PlanTimings timings;
  double path_length = 0.0;
  std::size_t iterations = 0;
  std::size_t samples = 0;
  std::size_t motion_checks = 0;
  std::size_t graph_nodes = 0;
  PlanOptions options;

  /// The result as JSON text (status, message, path, stages, route, timings, counts, options).
  std::string toJsonText() const;
};

/// One leg of goal scheduling, read off the DFA.
struct ScheduledLeg {
  int dfa_state = -1;
  int next_state = -1;
  std::string goal;
  std::vector<std::string> excluded;
};

struct GoalSchedule {
  bool supported = false;
  bool satisfiable = true;
  std::string reason;
  std::vector<ScheduledLeg> legs;
};

/// Read a sequence of (goal region, excluded regions) legs off the DFA, considering only the
/// letters that occur on the map. Fails (supported = false, with a reason) when the task
/// branches (a choice of goals), needs a goal that is not a single region, or forbids a
/// combination of regions rather than regions.
GoalSchedule goalSchedule(const TransitionSystem& ts);

/// The low-level problem of one route stage starting at `start`: sampling in the stage's
/// cells that keep its DFA state, motions through them (or, with Corridor::Safe, through any
/// cell that keeps the state), ending on entry into the stage's target cell.
/// `clearances`: the soft clearance per cell (cellClearances); null = `clearance` everywhere.
std::unique_ptr<CellStageProblem> makeStageProblem(const TransitionSystem& ts, const Stage& stage, const Vec2& start,
                                                   Corridor corridor, double clearance,
                                                   CellClearances clearances = nullptr);

/// The low-level problem of one goal-scheduling leg.
std::unique_ptr<RegionStageProblem> makeLegProblem(const Decomposition& d, const ScheduledLeg& leg, const Vec2& start,
                                                   double clearance, CellClearances clearances = nullptr);

/// Plan a path whose label trace the DFA accepts. Never throws for tasks that have no solution
/// (the status says so); throws std::invalid_argument for inconsistent input.
PlanResult plan(const Decomposition& decomposition, const Dfa& dfa, const PlanOptions& options);
/// The same, with timeout_s counted from `start` (when the caller began, e.g. before it built the
/// decomposition and the DFA), so that the budget covers every phase.
PlanResult plan(const Decomposition& decomposition, const Dfa& dfa, const PlanOptions& options, Clock::time_point start);

}  // namespace ltlplan
