#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <limits>

#include "ltlplan/product.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

// Task DFAs over regions a (bit 1), b (bit 2), c (bit 4), all 8 letters.
Dfa sequencing() { return testing::sequenceAbc(); }  // F(a & F(b & F c))
Dfa disjunction() {  // F((a | b) & F c)
  return testing::dfaOverAllLetters({"a", "b", "c"}, 3, 0, {2}, [](int q, int m) {
    int s = q;
    if (s == 0 && (m & 3)) s = 1;
    if (s == 1 && (m & 4)) s = 2;
    return s;
  }, -1);
}
Dfa safety() {  // F c & G !a
  return testing::dfaOverAllLetters({"a", "b", "c"}, 3, 0, {1}, [](int q, int m) {
    if (q == 2 || (m & 1)) return 2;
    return (q == 1 || (m & 4)) ? 1 : 0;
  }, 2);
}
Dfa strictOrder() {  // (!b U a) & F b
  return testing::dfaOverAllLetters({"a", "b", "c"}, 4, 0, {2}, [](int q, int m) {
    if (q == 3) return 3;
    if (q == 0) {
      if (m & 1) return (m & 2) ? 2 : 1;
      return (m & 2) ? 3 : 0;
    }
    if (q == 1) return (m & 2) ? 2 : 1;
    return 2;
  }, 3);
}

struct Oracle {
  double best_moves = std::numeric_limits<double>::infinity();
  double best_cost = std::numeric_limits<double>::infinity();
};

// Enumerate every walk of up to max_moves moves from the start cell.
Oracle bruteForce(const Decomposition& d, const TransitionSystem& ts, int max_moves) {
  Oracle o;
  const Dfa& dfa = ts.dfa();
  std::function<void(int, int, Vec2, double, int)> walk = [&](int c, int q, Vec2 here, double cost, int moves) {
    if (q == dfa.trap()) return;
    if (dfa.isAccepting(q)) {
      o.best_moves = std::min(o.best_moves, static_cast<double>(moves));
      o.best_cost = std::min(o.best_cost, cost);
      return;
    }
    if (moves == max_moves) return;
    const auto [b, e] = d.outEdgeRange(c);
    for (int i = b; i < e; ++i) {
      const CellEdge& edge = d.edges()[static_cast<std::size_t>(i)];
      walk(edge.to, dfa.step(q, ts.cellLetter(edge.to)), edge.midpoint(), cost + (edge.midpoint() - here).norm(), moves + 1);
    }
  };
  walk(d.startCell(), ts.initialDfaState(), d.map().start, 0.0, 0);
  return o;
}

void checkRoute(const Decomposition& d, const TransitionSystem& ts, const Route& r) {
  const Dfa& dfa = ts.dfa();
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.front().cell, d.startCell());
  int q = ts.initialDfaState();
  EXPECT_EQ(r.steps.front().dfa_state, q);
  for (std::size_t i = 1; i < r.steps.size(); ++i) {
    ASSERT_GE(d.findEdge(r.steps[i - 1].cell, r.steps[i].cell), 0) << "route uses a missing edge";
    q = dfa.step(q, ts.cellLetter(r.steps[i].cell));
    ASSERT_NE(q, dfa.trap());
    ASSERT_EQ(q, r.steps[i].dfa_state);
  }
  EXPECT_TRUE(dfa.isAccepting(q));
  // Stages partition the route.
  std::size_t n = 0;
  for (std::size_t k = 0; k < r.stages.size(); ++k) {
    n += r.stages[k].cells.size();
    if (k + 1 < r.stages.size()) {
      EXPECT_EQ(r.stages[k].target_cell, r.stages[k + 1].cells.front());
      EXPECT_NE(r.stages[k].dfa_state, r.stages[k + 1].dfa_state);
    } else {
      EXPECT_EQ(r.stages[k].target_cell, -1);
    }
  }
  EXPECT_EQ(n, r.steps.size());
}

class ProductOracle : public ::testing::TestWithParam<int> {};

TEST_P(ProductOracle, SearchesMatchBruteForce) {
  const int seed = GetParam();
  const auto m = testing::randomMap(static_cast<unsigned>(seed) + 500, 1 + seed % 3, 3);
  const auto d = Decomposition::build(m, {true});
  if (d->numCells() > 40) GTEST_SKIP() << "too many cells for the brute-force oracle";
  const int max_moves = d->numCells() > 20 ? 6 : 8;
  for (const Dfa& dfa : {sequencing(), disjunction(), safety(), strictOrder()}) {
    const TransitionSystem ts(*d, dfa);
    const Oracle o = bruteForce(*d, ts, max_moves);
    SearchOptions bfs;
    bfs.algorithm = HighLevel::Bfs;
    const Route rb = searchProduct(ts, bfs);
    const Route rd = searchProduct(ts, {});
    if (rb.status == SearchStatus::Solved) {
      checkRoute(*d, ts, rb);
      EXPECT_EQ(rb.cost, static_cast<double>(rb.steps.size() - 1));
      if (o.best_moves <= max_moves) EXPECT_EQ(rb.cost, o.best_moves);
      else EXPECT_GT(rb.cost, max_moves);
    } else {
      EXPECT_EQ(rb.status, SearchStatus::Unsatisfiable);
      EXPECT_FALSE(o.best_moves <= max_moves) << "BFS missed a route the oracle found";
    }
    ASSERT_EQ(rd.status, rb.status);
    if (rd.status == SearchStatus::Solved) {
      checkRoute(*d, ts, rd);
      // Recompute the route's cost from its cells.
      double cost = 0.0;
      Vec2 here = m->start;
      for (std::size_t i = 1; i < rd.steps.size(); ++i) {
        const CellEdge& e = d->edges()[static_cast<std::size_t>(d->findEdge(rd.steps[i - 1].cell, rd.steps[i].cell))];
        cost += (e.midpoint() - here).norm();
        here = e.midpoint();
      }
      EXPECT_NEAR(cost, rd.cost, 1e-9);
      EXPECT_LE(rd.cost, o.best_cost + 1e-9);
      if (rd.steps.size() - 1 <= static_cast<std::size_t>(max_moves)) EXPECT_NEAR(rd.cost, o.best_cost, 1e-9);
    }
  }
}

// With portals cut into pieces, the best cost of a walk is a dynamic program over the pieces.
TEST_P(ProductOracle, PortalPiecesMatchTheDynamicProgram) {
  const int seed = GetParam();
  const auto m = testing::randomMap(static_cast<unsigned>(seed) + 700, 1 + seed % 3, 3);
  const auto d = Decomposition::build(m, {true});
  if (d->numCells() > 30) GTEST_SKIP() << "too many cells for the brute-force oracle";
  const double step = 1.5;
  auto pieces = [&](const CellEdge& e) {
    const int k = std::max(1, static_cast<int>(std::ceil(e.width() / step)));
    std::vector<Vec2> out;
    for (int i = 0; i < k; ++i) out.push_back(e.a + ((i + 0.5) / k) * (e.b - e.a));
    return out;
  };
  const Dfa dfa = sequencing();
  const TransitionSystem ts(*d, dfa);
  // Without and with cell penalties (the search's pruning of steps straight back depends on
  // them): the walk's cost inside a cell is multiplied by that cell's penalty.
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> pen(1.0, 4.0);
  for (const bool penalised : {false, true}) {
    std::vector<double> penalty(static_cast<std::size_t>(d->numCells()), 1.0);
    if (penalised) {
      for (double& p : penalty) p = pen(rng);
    }
    double best = std::numeric_limits<double>::infinity();
    const int max_moves = 6;
    std::function<void(int, int, std::vector<std::pair<Vec2, double>>, int)> walk =
        [&](int c, int q, std::vector<std::pair<Vec2, double>> front, int moves) {
          if (dfa.isAccepting(q)) {
            for (const auto& f : front) best = std::min(best, f.second);
            return;
          }
          if (moves == max_moves) return;
          const auto [b, e] = d->outEdgeRange(c);
          for (int i = b; i < e; ++i) {
            const CellEdge& edge = d->edges()[static_cast<std::size_t>(i)];
            std::vector<std::pair<Vec2, double>> next;
            for (const Vec2& p : pieces(edge)) {
              double cost = std::numeric_limits<double>::infinity();
              for (const auto& f : front) {
                cost = std::min(cost, f.second + penalty[static_cast<std::size_t>(c)] * (p - f.first).norm());
              }
              next.push_back({p, cost});
            }
            walk(edge.to, dfa.step(q, ts.cellLetter(edge.to)), next, moves + 1);
          }
        };
    walk(d->startCell(), ts.initialDfaState(), {{m->start, 0.0}}, 0);
    SearchOptions o;
    o.portal_step = step;
    if (penalised) o.cell_penalty = penalty;
    const Route r = searchProduct(ts, o);
    if (r.status != SearchStatus::Solved) {
      EXPECT_FALSE(std::isfinite(best));
      continue;
    }
    checkRoute(*d, ts, r);
    EXPECT_LE(r.cost, best + 1e-9) << "penalised " << penalised;
    if (r.steps.size() - 1 <= static_cast<std::size_t>(max_moves)) EXPECT_NEAR(r.cost, best, 1e-9) << "penalised " << penalised;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, ProductOracle, ::testing::Range(0, 30));

// One enum for the high_level option and the search: the search refuses "none" (goal
// scheduling) instead of picking an algorithm for it.
TEST(Product, RefusesNoneAsASearch) {
  const auto d = Decomposition::build(testing::paperMap(), {true});
  const TransitionSystem ts(*d, testing::sequentialDfa());
  SearchOptions o;
  o.algorithm = HighLevel::None;
  try {
    (void)searchProduct(ts, o);
    ADD_FAILURE() << "none accepted as a search";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("algorithm: \"none\" is no route search", 0), 0u) << e.what();
  }
  EXPECT_EQ(highLevelFromString(toString(HighLevel::None)), HighLevel::None);
}

TEST(Product, PaperTasks) {
  const auto m = testing::paperMap();
  const auto d = Decomposition::build(m, {true});
  const Dfa seq = testing::sequentialDfa();
  const TransitionSystem ts(*d, seq);
  for (auto alg : {HighLevel::Bfs, HighLevel::Dijkstra}) {
    SearchOptions o;
    o.algorithm = alg;
    const Route r = searchProduct(ts, o);
    ASSERT_EQ(r.status, SearchStatus::Solved);
    checkRoute(*d, ts, r);
    EXPECT_EQ(r.stages.size(), 5U);  // q0 .. q4
  }
  const Dfa choice = testing::choiceDfa();
  const TransitionSystem tc(*d, choice);
  const Route rc = searchProduct(tc, {});
  ASSERT_EQ(rc.status, SearchStatus::Solved);
  // The first stage ends in g2, the nearer of the two choices.
  EXPECT_EQ(d->labelNames(rc.stages[0].target_cell), std::vector<std::string>{"g2"});
}

TEST(Product, UnsatisfiableAndBlocked) {
  const auto m = testing::paperMap();
  const auto d = Decomposition::build(m, {true});
  // F g1 & G !g1 over {g1}.
  const Dfa never({"g1"}, {{}, {"g1"}}, 2, 0, {}, {{0, 1}, {1, 1}}, -2);
  const TransitionSystem ts(*d, never);
  const Route r = searchProduct(ts, {});
  EXPECT_EQ(r.status, SearchStatus::Unsatisfiable);
  EXPECT_NE(r.message.find("accepts no trace"), std::string::npos) << r.message;
  // Blocking every g1 cell makes the sequential task unsatisfiable.
  const Dfa seq = testing::sequentialDfa();
  const TransitionSystem t2(*d, seq);
  SearchOptions o;
  o.blocked_cells.assign(static_cast<std::size_t>(d->numCells()), false);
  for (const Cell& c : d->cells()) {
    if (d->labelNames(c.id) == std::vector<std::string>{"g1"}) o.blocked_cells[static_cast<std::size_t>(c.id)] = true;
  }
  EXPECT_EQ(searchProduct(t2, o).status, SearchStatus::Unsatisfiable);
  // A budget of one expansion stops the search.
  SearchOptions tiny;
  tiny.max_expansions = 1;
  EXPECT_EQ(searchProduct(t2, tiny).status, SearchStatus::BudgetExhausted);
}

TEST(Product, DfaPropositionMustBeARegion) {
  const auto m = testing::paperMap();
  const auto d = Decomposition::build(m, {true});
  const Dfa bad({"g9"}, {{}, {"g9"}}, 2, 0, {1}, {{0, 1}, {1, 1}}, -1);
  try {
    const TransitionSystem ts(*d, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("proposition 'g9' is not a region"), std::string::npos);
  }
  // A DFA whose alphabet lacks one of the map's letters is refused too.
  const Dfa partial({"g1", "g2"}, {{}, {"g1"}}, 1, 0, {0}, {{0, 0}}, -1);
  EXPECT_THROW(TransitionSystem(*d, partial), std::invalid_argument);
}

}  // namespace
}  // namespace ltlplan
