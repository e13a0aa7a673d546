// PRM: L. E. Kavraki, P. Svestka, J.-C. Latombe, M. H. Overmars, "Probabilistic roadmaps for path
// planning in high-dimensional configuration spaces", 1996. PRM*: S. Karaman, E. Frazzoli,
// "Sampling-based algorithms for optimal motion planning", 2011 (k = e (1 + 1/d) log n).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_set>

#include "planner_common.hpp"
#include "planners.hpp"

namespace ltlplan {

namespace {

using Adjacency = std::vector<std::vector<std::pair<int, double>>>;

// Dijkstra from node 0 to the closest goal node; empty when none is reachable.
std::vector<int> shortestToGoal(const Adjacency& adj, const std::vector<bool>& goal, double* cost) {
  const std::size_t n = adj.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[0] = 0.0;
  heap.push({0.0, 0});
  int found = -1;
  while (!heap.empty()) {
    const auto [du, u] = heap.top();
    heap.pop();
    if (du > dist[static_cast<std::size_t>(u)]) continue;
    if (goal[static_cast<std::size_t>(u)]) {
      found = u;
      break;
    }
    for (const auto& [v, w] : adj[static_cast<std::size_t>(u)]) {
      const double nd = du + w;
      if (nd < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = nd;
        parent[static_cast<std::size_t>(v)] = u;
        heap.push({nd, v});
      }
    }
  }
  std::vector<int> nodes;
  if (found < 0) return nodes;
  *cost = dist[static_cast<std::size_t>(found)];
  for (int v = found; v >= 0; v = parent[static_cast<std::size_t>(v)]) nodes.push_back(v);
  return {nodes.rbegin(), nodes.rend()};
}

}  // namespace

void Prm::search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
                 const detail::SolveClock& clock, StagePlan& out) const {
  auto nn = makeNearestNeighbors(o.nearest_neighbors);
  Adjacency adj;  // directed out-edges with lengths
  std::vector<bool> goal;
  auto addNode = [&](const Vec2& p) {
    nn->add(p);
    adj.emplace_back();
    goal.push_back(problem.isGoal(p));
  };
  addNode(problem.start());
  std::unordered_set<std::uint64_t> tried;
  std::vector<int> nbrs;
  std::size_t drawn = 0;
  bool timed_out = false;
  double best = std::numeric_limits<double>::infinity();
  std::size_t stop_at = o.max_iterations;
  if (detail::usableInitialPath(problem, o)) {
    // The given path is the first solution: its points become nodes joined in order (directed
    // out of the start and into the goal, as every roadmap edge there), so the query is answered
    // before any sample; the roadmap then grows from it for anytime_iterations samples (PRM with
    // its k_neighbors, PRM* with its growing k) and the query is asked again after every round.
    const std::vector<Vec2>& init = *o.initial_path;
    for (std::size_t i = 1; i < init.size(); ++i) {
      addNode(init[i]);
      const int u = static_cast<int>(i) - 1;
      const int v = static_cast<int>(i);
      const double len = (init[i] - init[i - 1]).norm();
      adj[static_cast<std::size_t>(u)].push_back({v, len});
      if (u != 0 && !goal[static_cast<std::size_t>(v)]) adj[static_cast<std::size_t>(v)].push_back({u, len});
      tried.insert((static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint32_t>(v));
      ++out.graph_edges;
    }
    double c = 0.0;
    const auto nodes = shortestToGoal(adj, goal, &c);
    if (!nodes.empty()) {
      best = c;
      for (int v : nodes) out.path.push_back(nn->point(v));
      out.status = PlannerStatus::Solved;
      stop_at = std::min(stop_at, o.anytime_iterations);
    }
  }
  // Connect node u to its nearest neighbours (directed out of the start and into the goal, as
  // every roadmap edge there); `joined(a, b)` is told of every edge added between non-goal nodes
  // and `into_goal(a)` of every edge a -> goal node.
  auto connect = [&](int u, auto&& joined, auto&& into_goal) {
    const int k = star_ ? detail::prmStarK(static_cast<std::size_t>(nn->size())) : o.k_neighbors;
    nn->kNearest(nn->point(u), k + 1, &nbrs);
    for (int v : nbrs) {
      if (v == u) continue;
      const auto key = (static_cast<std::uint64_t>(std::min(u, v)) << 32) | static_cast<std::uint32_t>(std::max(u, v));
      if (!tried.insert(key).second) continue;
      const bool gu = goal[static_cast<std::size_t>(u)];
      const bool gv = goal[static_cast<std::size_t>(v)];
      if (gu && gv) continue;  // the stage ends on entering the goal: no goal-goal edges
      const double len = (nn->point(u) - nn->point(v)).norm();
      if (gu || gv || u == 0 || v == 0) {
        const int from = gu ? v : gv ? u : u == 0 ? u : v;
        const int to = from == u ? v : u;
        if (problem.motionValid(nn->point(from), nn->point(to), from == 0)) {
          adj[static_cast<std::size_t>(from)].push_back({to, len});
          ++out.graph_edges;
          if (goal[static_cast<std::size_t>(to)]) into_goal(from); else joined(from, to);
        }
      } else if (problem.motionValid(nn->point(u), nn->point(v), false)) {
        adj[static_cast<std::size_t>(u)].push_back({v, len});
        adj[static_cast<std::size_t>(v)].push_back({u, len});
        ++out.graph_edges;
        joined(u, v);
      }
    }
  };
  auto takePath = [&](const std::vector<int>& nodes, double cost) {
    best = cost;
    out.path.clear();
    for (int v : nodes) out.path.push_back(nn->point(v));
    out.status = PlannerStatus::Solved;
  };
  if (out.status != PlannerStatus::Solved && goal[0]) takePath({0}, 0.0);  // the start is in the goal
  if (out.status != PlannerStatus::Solved) {
    // Until the first solution every sample is connected as it is drawn, and the query is
    // answered as soon as the roadmap joins the start to a goal node: a union-find over the
    // non-goal nodes (every edge between them is travelled both ways, edges out of the start
    // lead away from it), each component marking whether an edge leads from it into the goal.
    // Dijkstra then runs once, on the first roadmap that has a path.
    std::vector<int> uf_parent;
    std::vector<char> reaches_goal;
    auto find = [&](int x) {
      while (uf_parent[static_cast<std::size_t>(x)] != x) {
        uf_parent[static_cast<std::size_t>(x)] = uf_parent[static_cast<std::size_t>(uf_parent[static_cast<std::size_t>(x)])];
        x = uf_parent[static_cast<std::size_t>(x)];
      }
      return x;
    };
    auto grow = [&]() {
      while (uf_parent.size() < static_cast<std::size_t>(nn->size())) {
        uf_parent.push_back(static_cast<int>(uf_parent.size()));
        reaches_goal.push_back(0);
      }
    };
    auto joined = [&](int a, int b) {
      const int ra = find(a);
      const int rb = find(b);
      if (ra == rb) return;
      uf_parent[static_cast<std::size_t>(rb)] = ra;
      reaches_goal[static_cast<std::size_t>(ra)] |= reaches_goal[static_cast<std::size_t>(rb)];
    };
    auto intoGoal = [&](int a) { reaches_goal[static_cast<std::size_t>(find(a))] = 1; };
    grow();
    for (; drawn < stop_at; ++drawn) {
      if (detail::pastDeadline(o, deadline, drawn)) {
        timed_out = true;
        break;
      }
      ++out.samples;
      ++out.iterations;  // for PRM an iteration is one sample drawn
      const Vec2 s = detail::drawSample(problem, rng, o.goal_bias);
      if (!problem.isValid(s)) continue;
      addNode(s);
      grow();
      connect(nn->size() - 1, joined, intoGoal);
      if (!reaches_goal[static_cast<std::size_t>(find(0))]) continue;
      double cost = 0.0;
      const auto nodes = shortestToGoal(adj, goal, &cost);
      if (nodes.empty()) continue;  // cannot happen: the union-find only joins nodes reachable both ways
      out.first_solution_s = clock.elapsed();
      takePath(nodes, cost);
      ++drawn;
      stop_at = std::min(stop_at, drawn + (star_ ? o.anytime_iterations : 0));
      break;
    }
  }
  auto ignore2 = [](int, int) {};
  auto ignore1 = [](int) {};
  while (out.status == PlannerStatus::Solved && drawn < stop_at && !timed_out) {
    // Improvement (PRM*, or PRM from a given path): growth rounds of num_samples samples, then
    // the query again.
    const int first_new = nn->size();
    const std::size_t round = std::min(o.num_samples, stop_at - drawn);
    for (std::size_t i = 0; i < round; ++i, ++drawn) {
      if (detail::pastDeadline(o, deadline, drawn)) {
        timed_out = true;
        break;
      }
      ++out.samples;
      ++out.iterations;
      const Vec2 s = detail::drawSample(problem, rng, o.goal_bias);
      if (problem.isValid(s)) addNode(s);
    }
    for (int u = first_new; u < nn->size() && !timed_out; ++u) {
      if (detail::pastDeadline(o, deadline, static_cast<std::size_t>(u))) {
        timed_out = true;
        break;
      }
      connect(u, ignore2, ignore1);
    }
    if (timed_out) break;
    double cost = 0.0;
    const auto nodes = shortestToGoal(adj, goal, &cost);
    if (!nodes.empty() && cost < best) takePath(nodes, cost);
  }
  if (out.status != PlannerStatus::Solved && timed_out) out.status = PlannerStatus::Timeout;
  out.graph_nodes = static_cast<std::size_t>(nn->size());
  if (o.record_graph) {
    for (int i = 0; i < nn->size(); ++i) out.graph.nodes.push_back(nn->point(i));
    for (std::size_t u = 0; u < adj.size(); ++u) {
      for (const auto& edge : adj[u]) {
        const int v = edge.first;
        if (static_cast<int>(u) < v || goal[static_cast<std::size_t>(v)] || u == 0) out.graph.edges.push_back({static_cast<int>(u), v});
      }
    }
  }
}

}  // namespace ltlplan
