#pragma once
// Shared fixtures for the GoogleTest suite: the paper's map, hand-written DFAs, random maps.

#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/dfa.hpp"
#include "ltlplan/map.hpp"
#include "ltlplan/planner.hpp"

namespace ltlplan::testing {

inline std::string sourcePath(const std::string& rel) { return std::string(LTLPLAN_SOURCE_DIR) + "/" + rel; }

/// The label trace of a path through the decomposition, as lists of region names (a failed
/// expectation where the path leaves the free cells).
inline std::vector<std::vector<std::string>> labelTrace(const Decomposition& d, const std::vector<Vec2>& path) {
  std::vector<std::vector<std::string>> out;
  for (int c : d.tracePolyline(path)) {
    EXPECT_GE(c, 0) << "the path leaves the free cells";
    if (c >= 0) out.push_back(d.labelNames(c));
  }
  return out;
}

inline std::shared_ptr<Map> paperMap() { return std::make_shared<Map>(Map::fromFile(sourcePath("examples/paper.json"))); }

/// F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us), written by hand: q0..q4 and a trap.
inline Dfa sequentialDfa() {
  return Dfa({"g1", "g2", "g3", "g4", "us"}, {{}, {"g1"}, {"g2"}, {"g3"}, {"g4"}, {"us"}}, 6, 0, {4},
             {{0, 1, 0, 0, 0, 0}, {1, 1, 2, 1, 1, 5}, {2, 2, 2, 3, 2, 5}, {3, 3, 3, 3, 4, 5}, {4, 4, 4, 4, 4, 5},
              {5, 5, 5, 5, 5, 5}},
             5);
}

/// F((g1 | g2) & F(g3 & F g4)), by hand.
inline Dfa choiceDfa() {
  return Dfa({"g1", "g2", "g3", "g4"}, {{}, {"g1"}, {"g2"}, {"g3"}, {"g4"}}, 4, 0, {3},
             {{0, 1, 1, 0, 0}, {1, 1, 1, 2, 1}, {2, 2, 2, 2, 3}, {3, 3, 3, 3, 3}}, -1);
}

/// A DFA over region names {a, b, c, ...} with all 2^n letters, given a predicate on the
/// current state and letter bitmask.
template <class Step>
Dfa dfaOverAllLetters(const std::vector<std::string>& props, int num_states, int initial, std::vector<int> accepting,
                      Step step, int trap) {
  std::vector<std::vector<std::string>> letters;
  const int n = static_cast<int>(props.size());
  for (int mask = 0; mask < (1 << n); ++mask) {
    std::vector<std::string> l;
    for (int k = 0; k < n; ++k) {
      if ((mask >> k) & 1) l.push_back(props[static_cast<std::size_t>(k)]);
    }
    letters.push_back(l);
  }
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(num_states));
  for (int q = 0; q < num_states; ++q) {
    for (int mask = 0; mask < (1 << n); ++mask) rows[static_cast<std::size_t>(q)].push_back(step(q, mask));
  }
  return Dfa(props, letters, num_states, initial, std::move(accepting), rows, trap);
}

/// F(a & F(b & F c)) over all 8 letters of {a, b, c}: 0 = none yet, 1 = a, 2 = a then b, 3 = done.
inline Dfa sequenceAbc() {
  return dfaOverAllLetters({"a", "b", "c"}, 4, 0, {3}, [](int q, int m) {
    int s = q;
    if (s == 0 && (m & 1)) s = 1;
    if (s == 1 && (m & 2)) s = 2;
    if (s == 2 && (m & 4)) s = 3;
    return s;
  }, -1);
}

/// A plan is solved, its path starts at the map's start, every segment passes the exact
/// collision check and the DFA accepts its label trace (failed expectations name `what`).
inline void expectSolvedFreeAccepted(const Decomposition& d, const Dfa& dfa, const PlanResult& r, const std::string& what) {
  ASSERT_EQ(r.status, PlanStatus::Solved) << what << ": " << r.message;
  ASSERT_GE(r.path.size(), 1U) << what;
  EXPECT_EQ((r.path.front() - d.map().start).norm(), 0.0) << what;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_TRUE(d.collision().segmentValid(r.path[i - 1], r.path[i])) << what << " segment " << i;
  }
  EXPECT_TRUE(dfa.accepts(labelTrace(d, r.path))) << what;
}

/// Random map on [0, 10]^2 with coordinates on a 0.5 grid (so edges often coincide).
inline std::shared_ptr<Map> randomMap(unsigned seed, int num_obstacles, int num_regions, double robot_radius = 0.0,
                                      int num_zones = 0) {
  std::mt19937 rng(seed);
  auto coord = [&](int lo, int hi) { return 0.5 * std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto rect = [&](int max_size) {
    const double x0 = coord(0, 18);
    const double y0 = coord(0, 18);
    const double w = 0.5 * std::uniform_int_distribution<int>(1, max_size)(rng);
    const double h = 0.5 * std::uniform_int_distribution<int>(1, max_size)(rng);
    return Rect(x0, y0, std::min(10.0, x0 + w), std::min(10.0, y0 + h));
  };
  for (int attempt = 0; attempt < 1000; ++attempt) {
    auto m = std::make_shared<Map>();
    m->workspace = Rect(0, 0, 10, 10);
    m->robot_radius = robot_radius;
    for (int i = 0; i < num_obstacles; ++i) m->obstacles.push_back({"o" + std::to_string(i), ObstacleShape::Rectangle, rect(6)});
    for (int i = 0; i < num_regions; ++i) {
      m->regions.push_back({std::string(1, static_cast<char>('a' + i)), rect(8), "", {}});
    }
    for (int i = 0; i < num_zones; ++i) {
      m->one_way.push_back({"z" + std::to_string(i), rect(8), static_cast<Direction>(std::uniform_int_distribution<int>(0, 3)(rng))});
    }
    m->start = Vec2(std::uniform_real_distribution<double>(0.3, 9.7)(rng), std::uniform_real_distribution<double>(0.3, 9.7)(rng));
    bool blocked = false;
    for (const auto& o : m->obstacles) {
      if (o.rect.inflated(robot_radius + 1e-6).contains(m->start)) blocked = true;
    }
    if (blocked) continue;
    try {
      m->validate();
    } catch (const std::invalid_argument&) {
      continue;
    }
    return m;
  }
  throw std::runtime_error("randomMap: no valid map found");
}

}  // namespace ltlplan::testing
