// RRT*: S. Karaman, E. Frazzoli, "Sampling-based algorithms for optimal motion planning",
// IJRR 2011. Choose-parent and rewire within the shrinking radius gamma (log n / n)^(1/d).

#include <algorithm>
#include <limits>

#include "planner_common.hpp"
#include "planners.hpp"

namespace ltlplan {

void RrtStar::search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
                     const detail::SolveClock& clock, StagePlan& out) const {
  auto nn = makeNearestNeighbors(o.nearest_neighbors);
  std::vector<int> parent;
  std::vector<double> cost;
  std::vector<std::vector<int>> children;
  std::vector<bool> goal;
  auto addNode = [&](const Vec2& p, int par, double c) {
    const int id = nn->add(p);
    parent.push_back(par);
    cost.push_back(c);
    children.emplace_back();
    goal.push_back(problem.isGoal(p));
    if (par >= 0) children[static_cast<std::size_t>(par)].push_back(id);
    return id;
  };
  addNode(problem.start(), -1, 0.0);
  int best_goal = goal[0] ? 0 : -1;
  const double measure = std::max(problem.samplingMeasure(), 1e-12);
  std::vector<int> near;
  std::vector<int> stack;
  std::size_t stop_at = o.max_iterations;
  if (best_goal < 0 && detail::usableInitialPath(problem, o)) {
    // The given path is the first solution: a chain of tree nodes from the root.
    const std::vector<Vec2>& init = *o.initial_path;
    int par = 0;
    for (std::size_t i = 1; i < init.size(); ++i) {
      par = addNode(init[i], par, cost[static_cast<std::size_t>(par)] + (init[i] - init[i - 1]).norm());
    }
    best_goal = par;
    stop_at = std::min(o.max_iterations, o.anytime_iterations);
  }
  for (std::size_t it = 0; it < stop_at; ++it) {
    if (detail::pastDeadline(o, deadline, it)) {
      if (best_goal < 0) out.status = PlannerStatus::Timeout;
      break;
    }
    ++out.iterations;
    ++out.samples;
    const Vec2 s = detail::drawSample(problem, rng, o.goal_bias);
    const int nearest = nn->nearest(s);
    if (goal[static_cast<std::size_t>(nearest)]) continue;  // nothing leaves the goal
    const Vec2 from = nn->point(nearest);
    if ((s - from).squaredNorm() == 0.0) continue;
    const Vec2 x = detail::steer(from, s, o.step_size);
    if (!problem.motionValid(from, x, nearest == 0)) continue;
    const double r = detail::rrtStarRadius(measure, static_cast<std::size_t>(nn->size()) + 1, o.step_size);
    nn->withinRadius(x, r, &near);
    // Choose the parent that gives x the lowest cost.
    int par = nearest;
    double best_cost = cost[static_cast<std::size_t>(nearest)] + (x - from).norm();
    for (int v : near) {
      if (v == nearest || goal[static_cast<std::size_t>(v)]) continue;
      const double c = cost[static_cast<std::size_t>(v)] + (x - nn->point(v)).norm();
      if (c < best_cost && problem.motionValid(nn->point(v), x, v == 0)) {
        best_cost = c;
        par = v;
      }
    }
    const int id = addNode(x, par, best_cost);
    if (goal[static_cast<std::size_t>(id)]) {
      if (best_goal < 0) {
        out.first_solution_s = clock.elapsed();
        stop_at = std::min(o.max_iterations, it + 1 + o.anytime_iterations);
      }
      if (best_goal < 0 || best_cost < cost[static_cast<std::size_t>(best_goal)]) best_goal = id;
      continue;  // goal nodes are leaves: no rewiring through them
    }
    // Rewire the neighbours through x when that is shorter.
    for (int v : near) {
      if (v == 0 || v == par) continue;
      const double c = best_cost + (nn->point(v) - x).norm();
      if (c >= cost[static_cast<std::size_t>(v)] || !problem.motionValid(x, nn->point(v), false)) continue;
      auto& sib = children[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
      sib.erase(std::find(sib.begin(), sib.end(), v));
      parent[static_cast<std::size_t>(v)] = id;
      children[static_cast<std::size_t>(id)].push_back(v);
      const double delta = cost[static_cast<std::size_t>(v)] - c;
      stack.assign(1, v);
      while (!stack.empty()) {
        const int w = stack.back();
        stack.pop_back();
        cost[static_cast<std::size_t>(w)] -= delta;
        for (int ch : children[static_cast<std::size_t>(w)]) stack.push_back(ch);
      }
    }
    // Rewiring may have improved a goal node that is not the current best.
    if (best_goal >= 0) {
      for (int v : near) {
        if (goal[static_cast<std::size_t>(v)] && cost[static_cast<std::size_t>(v)] < cost[static_cast<std::size_t>(best_goal)]) best_goal = v;
      }
    }
  }
  detail::recordTree(&out, *nn, parent, o.record_graph);
  if (best_goal >= 0) {
    // A goal node's cost can also drop through rewiring of an ancestor; pick the cheapest.
    for (int v = 0; v < nn->size(); ++v) {
      if (goal[static_cast<std::size_t>(v)] && cost[static_cast<std::size_t>(v)] < cost[static_cast<std::size_t>(best_goal)]) best_goal = v;
    }
    out.status = PlannerStatus::Solved;
    out.path = detail::tracePath(*nn, parent, best_goal);
  }
}

}  // namespace ltlplan
