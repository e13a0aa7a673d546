#pragma once
// Internal helpers shared by the sampling planners.

#include <chrono>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "ltlplan/sampling/planner.hpp"

namespace ltlplan::detail {

/// Out of time, or asked to stop (checked every 32 iterations).
inline bool pastDeadline(const SamplingOptions& o, Clock::time_point deadline, std::size_t iteration) {
  if ((iteration & 31U) != 0U) return false;
  if (o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed)) return true;
  return Clock::now() > deadline;
}

/// The options other than step_size (whose rule differs: PlanOptions allows 0 = automatic).
inline void validateCounts(const SamplingOptions& o) {
  if (!(o.goal_bias >= 0.0 && o.goal_bias <= 1.0)) throw std::invalid_argument("goal_bias: must be in [0, 1]");
  if (o.max_iterations == 0) throw std::invalid_argument("max_iterations: must be >= 1");
  if (o.num_samples == 0) throw std::invalid_argument("num_samples: must be >= 1");
  if (o.k_neighbors < 1) throw std::invalid_argument("k_neighbors: must be >= 1");
}

/// The options a planner runs with: validated, and step_size 0 (automatic, the default)
/// resolved to 1/20 of the larger side of the problem's bounds.
inline SamplingOptions resolvedOptions(const SamplingOptions& given, const PlanningProblem& problem) {
  if (!(given.step_size >= 0.0) || !std::isfinite(given.step_size)) {
    throw std::invalid_argument("step_size: must be a finite number >= 0 (metres; 0 = 1/20 of the bounds)");
  }
  validateCounts(given);
  SamplingOptions o = given;
  if (o.step_size == 0.0) {
    const Rect b = problem.bounds();
    o.step_size = std::max(b.width(), b.height()) / 20.0;
    if (!(o.step_size > 0.0)) throw std::invalid_argument("step_size: 0 (automatic) needs bounds of positive size");
  }
  return o;
}

/// The point at most `step` from `from` towards `to`.
inline Vec2 steer(const Vec2& from, const Vec2& to, double step) {
  const Vec2 d = to - from;
  const double n = d.norm();
  if (n <= step) return to;
  return from + d * (step / n);
}

/// A sample: from the goal set with probability goal_bias (when it has one), else free space.
inline Vec2 drawSample(const PlanningProblem& p, Rng& rng, double goal_bias) {
  Vec2 s;
  if (rng.uniform() < goal_bias && p.sampleGoal(rng, &s)) return s;
  return p.sampleFree(rng);
}

/// Follow parent links from `v` to the root and return root -> v.
inline std::vector<Vec2> tracePath(const NearestNeighbors& nn, const std::vector<int>& parent, int v) {
  std::vector<Vec2> path;
  for (; v >= 0; v = parent[static_cast<std::size_t>(v)]) path.push_back(nn.point(v));
  return {path.rbegin(), path.rend()};
}

/// A single tree (root 0, parent links) as the plan's graph statistics, and its nodes and edges
/// when the caller asked to record them.
inline void recordTree(StagePlan* out, const NearestNeighbors& nn, const std::vector<int>& parent, bool record) {
  out->graph_nodes = static_cast<std::size_t>(nn.size());
  out->graph_edges = out->graph_nodes - 1;
  if (!record) return;
  for (int i = 0; i < nn.size(); ++i) out->graph.nodes.push_back(nn.point(i));
  for (int i = 1; i < nn.size(); ++i) out->graph.edges.push_back({parent[static_cast<std::size_t>(i)], i});
}

/// The options carry an initial path that starts at the problem's start, ends in its goal and
/// enters the goal only at its last point.
inline bool usableInitialPath(const PlanningProblem& p, const SamplingOptions& o) {
  if (o.initial_path == nullptr || o.initial_path->size() < 2) return false;
  const std::vector<Vec2>& path = *o.initial_path;
  if (path.front() != p.start() || !p.isGoal(path.back())) return false;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    if (p.isGoal(path[i])) return false;
  }
  return true;
}

/// RRT and RRT-Connect given a usable initial path (the route-channel path): it is their first
/// solution, there at once; their own search, limited to anytime_iterations (within
/// max_iterations), can only replace it with a shorter path. Returns the iteration budget.
inline std::size_t seededBudget(const SamplingOptions& o) { return std::min(o.max_iterations, o.anytime_iterations); }

/// The end of a seeded RRT / RRT-Connect run: the planner's own path (empty when it found none)
/// where it is shorter than the initial path, else the initial path; solved either way, with the
/// first solution at the planner's start.
inline void finishSeeded(const SamplingOptions& o, StagePlan* out) {
  if (out->path.empty() || !(pathLength(out->path) < pathLength(*o.initial_path))) out->path = *o.initial_path;
  out->status = PlannerStatus::Solved;
  out->first_solution_s = 0.0;
}

/// Truncate a path after its first point in the goal set (a stage ends on entering it).
inline void cutAtGoal(const PlanningProblem& p, std::vector<Vec2>* path) {
  for (std::size_t i = 1; i < path->size(); ++i) {
    if (p.isGoal((*path)[i])) {
      path->resize(i + 1);
      return;
    }
  }
}

/// Karaman & Frazzoli's RRT* radius for d = 2: gamma (log n / n)^(1/2), gamma above
/// 2 (1 + 1/d)^(1/d) (mu(X_free) / zeta_d)^(1/d), zeta_2 = pi.
inline double rrtStarRadius(double measure, std::size_t n, double step) {
  const double gamma = 1.1 * 2.0 * std::sqrt(1.5) * std::sqrt(measure / M_PI);
  const double nn = static_cast<double>(std::max<std::size_t>(n, 2));
  return std::min(gamma * std::sqrt(std::log(nn) / nn), step);
}

/// PRM*'s neighbour count: k = e (1 + 1/d) log n, d = 2.
inline int prmStarK(std::size_t n) {
  const double nn = static_cast<double>(std::max<std::size_t>(n, 2));
  return static_cast<int>(std::ceil(M_E * 1.5 * std::log(nn)));
}

/// Seconds and motion checks since a solve started.
class SolveClock {
 public:
  explicit SolveClock(const PlanningProblem& p) : problem_(p), t0_(Clock::now()), checks0_(p.motionChecks()) {}
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }
  std::size_t checks() const { return problem_.motionChecks() - checks0_; }

 private:
  const PlanningProblem& problem_;
  Clock::time_point t0_;
  std::size_t checks0_;
};

/// The frame of every planner's solve(): the options validated and resolved (resolvedOptions),
/// the clock started, the algorithm run (search), and the plan's motion_checks and time_s set.
class TimedPlanner : public SamplingPlanner {
 public:
  StagePlan solve(const PlanningProblem& problem, Rng& rng, const SamplingOptions& options,
                  Clock::time_point deadline) const final {
    const SamplingOptions o = resolvedOptions(options, problem);
    const SolveClock clock(problem);
    StagePlan out;
    search(problem, rng, o, deadline, clock, out);
    out.motion_checks = clock.checks();
    out.time_s = clock.elapsed();
    return out;
  }

 protected:
  /// The algorithm, given resolved options: sets everything in `out` but motion_checks and time_s.
  virtual void search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o,
                      Clock::time_point deadline, const SolveClock& clock, StagePlan& out) const = 0;
};

}  // namespace ltlplan::detail
