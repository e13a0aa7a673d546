// RRT-Connect: J. J. Kuffner, S. M. LaValle, "RRT-Connect: An efficient approach to single-query
// path planning", ICRA 2000. One tree grows from the start, one from goal samples; each step
// extends one tree towards a sample and greedily connects the other tree to the new node.
//
// Motions are directed (a stage may leave its start cell once and enter its target only at the
// end), so the goal tree is grown backwards: a goal-tree edge child -> parent is the motion the
// robot will drive.

#include <algorithm>

#include "planner_common.hpp"
#include "planners.hpp"

namespace ltlplan {

namespace {

struct Tree {
  std::unique_ptr<NearestNeighbors> nn;
  std::vector<int> parent;
  bool from_start;

  Tree(NearestNeighborsType type, bool start) : nn(makeNearestNeighbors(type)), from_start(start) {}
  int add(const Vec2& p, int par) {
    parent.push_back(par);
    return nn->add(p);
  }
  /// The motion between a tree node and a new point, in driving direction.
  bool valid(const PlanningProblem& pr, int node, const Vec2& x) const {
    if (from_start) return pr.motionValid(nn->point(node), x, parent[static_cast<std::size_t>(node)] < 0);
    return pr.motionValid(x, nn->point(node), false);
  }
};

enum class Extend { Trapped, Advanced, Reached };

Extend extend(Tree& t, const PlanningProblem& pr, const Vec2& target, double step, int* added) {
  const int near = t.nn->nearest(target);
  const Vec2 from = t.nn->point(near);
  if ((target - from).squaredNorm() == 0.0) {
    *added = near;
    return Extend::Reached;
  }
  // The start tree never grows out of the goal; the goal tree never grows from the start side.
  if (t.from_start && pr.isGoal(from)) return Extend::Trapped;
  const Vec2 x = detail::steer(from, target, step);
  if (!t.valid(pr, near, x)) return Extend::Trapped;
  *added = t.add(x, near);
  return x == target ? Extend::Reached : Extend::Advanced;
}

}  // namespace

void RrtConnect::search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
                        const detail::SolveClock& clock, StagePlan& out) const {
  Tree start(o.nearest_neighbors, true);
  Tree goal(o.nearest_neighbors, false);
  start.add(problem.start(), -1);
  auto finishGraph = [&]() {
    out.graph_nodes = static_cast<std::size_t>(start.nn->size() + goal.nn->size());
    out.graph_edges = out.graph_nodes - 2;
    if (!o.record_graph) return;
    const int offset = start.nn->size();
    for (int i = 0; i < start.nn->size(); ++i) out.graph.nodes.push_back(start.nn->point(i));
    for (int i = 0; i < goal.nn->size(); ++i) out.graph.nodes.push_back(goal.nn->point(i));
    for (int i = 0; i < start.nn->size(); ++i) {
      if (start.parent[static_cast<std::size_t>(i)] >= 0) out.graph.edges.push_back({start.parent[static_cast<std::size_t>(i)], i});
    }
    for (int i = 0; i < goal.nn->size(); ++i) {
      if (goal.parent[static_cast<std::size_t>(i)] >= 0) out.graph.edges.push_back({offset + i, offset + goal.parent[static_cast<std::size_t>(i)]});
    }
  };
  if (problem.isGoal(problem.start())) {
    out.status = PlannerStatus::Solved;
    out.path = {problem.start()};
    finishGraph();
    return;
  }
  auto addGoalRoot = [&]() {
    Vec2 g;
    for (int tries = 0; tries < 20; ++tries) {
      if (!problem.sampleGoal(rng, &g)) return false;
      ++out.samples;
      if (problem.isValid(g)) {
        goal.add(g, -1);
        return true;
      }
    }
    return false;
  };
  // Given the route-channel path, it is the first solution and the trees' own path (within
  // anytime_iterations) replaces it only where shorter.
  const bool seeded = detail::usableInitialPath(problem, o);
  const std::size_t budget = seeded ? detail::seededBudget(o) : o.max_iterations;
  Tree* a = &start;
  Tree* b = &goal;
  for (std::size_t it = 0; it < budget; ++it) {
    if (detail::pastDeadline(o, deadline, it)) {
      out.status = PlannerStatus::Timeout;
      break;
    }
    ++out.iterations;
    if (goal.nn->size() == 0 || rng.uniform() < o.goal_bias) {
      const int roots = goal.nn->size();
      if (!addGoalRoot() && goal.nn->size() == 0) continue;
      if (goal.nn->size() > roots) {
        // A new goal state: try to connect the start tree straight to it.
        const Vec2 g = goal.nn->point(goal.nn->size() - 1);
        int ns = -1;
        Extend e = Extend::Advanced;
        while (e == Extend::Advanced) e = extend(start, problem, g, o.step_size, &ns);
        if (ns >= 0 && problem.isGoal(start.nn->point(ns))) {
          out.path = detail::tracePath(*start.nn, start.parent, ns);
          detail::cutAtGoal(problem, &out.path);
          out.status = PlannerStatus::Solved;
          out.first_solution_s = clock.elapsed();
          break;
        }
      }
    }
    const Vec2 s = problem.sampleFree(rng);
    ++out.samples;
    int na = -1;
    if (extend(*a, problem, s, o.step_size, &na) == Extend::Trapped) {
      std::swap(a, b);
      continue;
    }
    const Vec2 q = a->nn->point(na);
    if (a->from_start && problem.isGoal(q)) {  // the start tree itself reached the goal
      out.path = detail::tracePath(*start.nn, start.parent, na);
      out.status = PlannerStatus::Solved;
      out.first_solution_s = clock.elapsed();
      break;
    }
    // Connect the other tree to the new node.
    int nb = -1;
    Extend e = Extend::Advanced;
    while (e == Extend::Advanced) e = extend(*b, problem, q, o.step_size, &nb);
    if (e == Extend::Reached) {
      const int ns = a->from_start ? na : nb;
      const int ng = a->from_start ? nb : na;
      std::vector<Vec2> path = detail::tracePath(*start.nn, start.parent, ns);
      for (int v = goal.parent[static_cast<std::size_t>(ng)]; v >= 0; v = goal.parent[static_cast<std::size_t>(v)]) {
        path.push_back(goal.nn->point(v));
      }
      // The meeting point appears once (both trees hold it).
      detail::cutAtGoal(problem, &path);
      if (problem.isGoal(path.back())) {
        out.path = std::move(path);
        out.status = PlannerStatus::Solved;
        out.first_solution_s = clock.elapsed();
        break;
      }
    }
    std::swap(a, b);
  }
  if (seeded) detail::finishSeeded(o, &out);
  finishGraph();
}

}  // namespace ltlplan
