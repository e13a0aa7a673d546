// RRT: S. M. LaValle, "Rapidly-exploring random trees: a new tool for path planning", 1998.

#include <algorithm>

#include "planner_common.hpp"
#include "planners.hpp"

namespace ltlplan {

void Rrt::search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
                 const detail::SolveClock& clock, StagePlan& out) const {
  auto nn = makeNearestNeighbors(o.nearest_neighbors);
  std::vector<int> parent;
  nn->add(problem.start());
  parent.push_back(-1);
  int goal_node = problem.isGoal(problem.start()) ? 0 : -1;
  // Given the route-channel path, it is the first solution and the tree's own path (within
  // anytime_iterations) replaces it only where shorter.
  const bool seeded = goal_node < 0 && detail::usableInitialPath(problem, o);
  const std::size_t budget = seeded ? detail::seededBudget(o) : o.max_iterations;
  for (std::size_t it = 0; goal_node < 0 && it < budget; ++it) {
    if (detail::pastDeadline(o, deadline, it)) {
      out.status = PlannerStatus::Timeout;
      break;
    }
    ++out.iterations;
    ++out.samples;
    const Vec2 s = detail::drawSample(problem, rng, o.goal_bias);
    const int near = nn->nearest(s);
    const Vec2 from = nn->point(near);
    if ((s - from).squaredNorm() == 0.0) continue;
    const Vec2 to = detail::steer(from, s, o.step_size);
    if (!problem.motionValid(from, to, near == 0)) continue;
    const int id = nn->add(to);
    parent.push_back(near);
    if (problem.isGoal(to)) {
      goal_node = id;
      out.first_solution_s = clock.elapsed();
    }
  }
  detail::recordTree(&out, *nn, parent, o.record_graph);
  if (goal_node >= 0) {
    out.status = PlannerStatus::Solved;
    out.path = detail::tracePath(*nn, parent, goal_node);
  }
  if (seeded) detail::finishSeeded(o, &out);
}

}  // namespace ltlplan
