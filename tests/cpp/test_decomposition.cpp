#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "ltlplan/decomposition.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

// Oracle: area of a union of rectangles by coordinate compression and brute-force cover tests.
double unionArea(const std::vector<Rect>& rects) {
  std::vector<double> xs;
  std::vector<double> ys;
  for (const Rect& r : rects) {
    xs.insert(xs.end(), {r.xmin, r.xmax});
    ys.insert(ys.end(), {r.ymin, r.ymax});
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  double area = 0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
      const Vec2 c(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[k] + ys[k + 1]));
      for (const Rect& r : rects) {
        if (r.containsStrict(c)) {
          area += (xs[i + 1] - xs[i]) * (ys[k + 1] - ys[k]);
          break;
        }
      }
    }
  }
  return area;
}

std::vector<Rect> blockedRects(const Map& m) {
  std::vector<Rect> out;
  const Rect cb = m.configurationBounds();
  for (const Rect& r : m.inflatedObstacles()) {
    if (r.overlapsInterior(cb)) out.push_back(r.intersection(cb));
  }
  return out;
}

// Stutter-free label sequences of length <= max_len starting at the start cell.
std::set<std::vector<std::vector<int>>> labelLanguage(const Decomposition& d, std::size_t max_len) {
  using Seq = std::vector<std::vector<int>>;
  std::set<Seq> out;
  std::map<Seq, std::set<int>> frontier;
  frontier[{d.cell(d.startCell()).labels}] = {d.startCell()};
  while (!frontier.empty()) {
    std::map<Seq, std::set<int>> next;
    for (auto& [seq, cells] : frontier) {
      out.insert(seq);
      // Close under moves that keep the label.
      std::vector<int> todo(cells.begin(), cells.end());
      std::set<int> closed = cells;
      while (!todo.empty()) {
        const int c = todo.back();
        todo.pop_back();
        for (int n : [&] {
               std::vector<int> v;
               const auto [b, e] = d.outEdgeRange(c);
               for (int i = b; i < e; ++i) v.push_back(d.edges()[static_cast<std::size_t>(i)].to);
               return v;
             }()) {
          if (d.cell(n).labels == seq.back() && closed.insert(n).second) todo.push_back(n);
        }
      }
      if (seq.size() >= max_len) continue;
      for (int c : closed) {
        const auto [b, e] = d.outEdgeRange(c);
        for (int i = b; i < e; ++i) {
          const int n = d.edges()[static_cast<std::size_t>(i)].to;
          if (d.cell(n).labels == seq.back()) continue;
          Seq s2 = seq;
          s2.push_back(d.cell(n).labels);
          next[s2].insert(n);
        }
      }
    }
    frontier = std::move(next);
  }
  return out;
}

class RandomMaps : public ::testing::TestWithParam<int> {};

TEST_P(RandomMaps, CellsPartitionTheFreeSpace) {
  const int seed = GetParam();
  const double radius = (seed % 3 == 0) ? 0.25 : 0.0;
  const auto m = testing::randomMap(static_cast<unsigned>(seed), 3 + seed % 6, 2 + seed % 3, radius);
  const double free_area = m->configurationBounds().area() - unionArea(blockedRects(*m));
  for (bool merge : {true, false}) {
    const auto d = Decomposition::build(m, {merge});
    EXPECT_NEAR(d->freeArea(), free_area, 1e-9) << "merge=" << merge;
    const auto& cells = d->cells();
    for (std::size_t i = 0; i < cells.size(); ++i) {
      ASSERT_EQ(cells[i].id, static_cast<int>(i));
      ASSERT_TRUE(cells[i].rect.isValid());
      for (std::size_t k = i + 1; k < cells.size(); ++k) {
        ASSERT_FALSE(cells[i].rect.overlapsInterior(cells[k].rect)) << i << " overlaps " << k;
      }
      for (const Rect& b : blockedRects(*m)) ASSERT_FALSE(cells[i].rect.overlapsInterior(b));
      // Labels are uniform over the cell and equal to the regions covering its centre.
      std::vector<int> expect;
      for (std::size_t r = 0; r < m->regions.size(); ++r) {
        const Rect& rr = m->regions[r].rect;
        if (rr.containsStrict(cells[i].rect.center())) {
          expect.push_back(static_cast<int>(r));
          ASSERT_TRUE(rr.containsRect(cells[i].rect));
        } else {
          ASSERT_FALSE(rr.overlapsInterior(cells[i].rect));
        }
      }
      ASSERT_EQ(cells[i].labels, expect);
    }
    if (merge) {
      const auto grid = Decomposition::build(m, {false});
      EXPECT_LE(d->numCells(), grid->numCells());
    }
  }
}

TEST_P(RandomMaps, AdjacencyMatchesBruteForce) {
  const int seed = GetParam();
  const auto m = testing::randomMap(static_cast<unsigned>(seed) + 1000, 2 + seed % 5, 2);
  for (bool merge : {true, false}) {
    const auto d = Decomposition::build(m, {merge});
    std::set<std::pair<int, int>> expect;
    const auto& cells = d->cells();
    for (const Cell& a : cells) {
      for (const Cell& b : cells) {
        if (a.id == b.id) continue;
        const Rect& p = a.rect;
        const Rect& q = b.rect;
        const bool vertical = (p.xmax == q.xmin || p.xmin == q.xmax) && std::min(p.ymax, q.ymax) > std::max(p.ymin, q.ymin);
        const bool horizontal = (p.ymax == q.ymin || p.ymin == q.ymax) && std::min(p.xmax, q.xmax) > std::max(p.xmin, q.xmin);
        if (vertical || horizontal) expect.insert({a.id, b.id});
      }
    }
    std::set<std::pair<int, int>> got;
    for (const CellEdge& e : d->edges()) {
      ASSERT_TRUE(got.insert({e.from, e.to}).second) << "duplicate edge";
      ASSERT_GT(e.width(), 0.0);
      // The portal lies on both cells' boundaries.
      ASSERT_TRUE(d->cell(e.from).rect.contains(e.a) && d->cell(e.from).rect.contains(e.b));
      ASSERT_TRUE(d->cell(e.to).rect.contains(e.a) && d->cell(e.to).rect.contains(e.b));
      ASSERT_GE(d->findEdge(e.to, e.from), 0) << "adjacency must be symmetric without one-way zones";
      // The portal is the whole shared interval of the two rectangles.
      const Rect& p = d->cell(e.from).rect;
      const Rect& q = d->cell(e.to).rect;
      const Vec2 lo(std::max(p.xmin, q.xmin), std::max(p.ymin, q.ymin));
      const Vec2 hi(std::min(p.xmax, q.xmax), std::min(p.ymax, q.ymax));
      EXPECT_EQ(e.a, lo);
      EXPECT_EQ(e.b, hi);
    }
    // Edges are grouped by `from` and ordered by `to` (the CSR order outEdgeRange relies on).
    for (std::size_t i = 1; i < d->edges().size(); ++i) {
      const CellEdge& a = d->edges()[i - 1];
      const CellEdge& b = d->edges()[i];
      ASSERT_TRUE(std::tie(a.from, a.to) < std::tie(b.from, b.to));
    }
    EXPECT_EQ(got, expect);
  }
}

TEST_P(RandomMaps, MergedAndGridGiveTheSameLabelSequences) {
  const int seed = GetParam();
  const auto m = testing::randomMap(static_cast<unsigned>(seed) + 2000, 3 + seed % 4, 3);
  const auto merged = Decomposition::build(m, {true});
  const auto grid = Decomposition::build(m, {false});
  EXPECT_EQ(labelLanguage(*merged, 5), labelLanguage(*grid, 5));
}

TEST_P(RandomMaps, LocateAndTraceAgreeWithBruteForce) {
  const int seed = GetParam();
  const auto m = testing::randomMap(static_cast<unsigned>(seed) + 3000, 4, 2, seed % 2 ? 0.2 : 0.0);
  const auto d = Decomposition::build(m, {seed % 2 == 0});
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(-0.5, 10.5);
  for (int i = 0; i < 500; ++i) {
    const Vec2 p(u(rng), u(rng));
    const int c = d->locate(p);
    int brute = -1;
    for (const Cell& cell : d->cells()) {
      if (cell.rect.containsStrict(p)) brute = cell.id;
    }
    if (brute >= 0) {
      EXPECT_EQ(c, brute);
    } else if (c >= 0) {
      EXPECT_TRUE(d->cell(c).rect.contains(p));  // on a boundary: any touching cell
    }
  }
  for (int i = 0; i < 100; ++i) {
    const Vec2 a(u(rng), u(rng));
    const Vec2 b(u(rng), u(rng));
    const auto cr = d->traceSegment(a, b);
    std::set<int> traced;
    for (std::size_t k = 0; k < cr.size(); ++k) {
      traced.insert(cr[k].cell);
      if (k > 0) EXPECT_LE(cr[k - 1].t0, cr[k].t0);
    }
    const int n = 4000;
    for (int k = 0; k <= n; ++k) {
      const Vec2 p = a + (static_cast<double>(k) / n) * (b - a);
      for (const Cell& cell : d->cells()) {
        if (cell.rect.containsStrict(p)) EXPECT_TRUE(traced.count(cell.id)) << "sample in cell " << cell.id << " not traced";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomMaps, ::testing::Range(0, 40));

TEST(Decomposition, PaperMap) {
  const auto m = testing::paperMap();
  const auto merged = Decomposition::build(m, {true});
  const auto grid = Decomposition::build(m, {false});
  EXPECT_LT(merged->numCells(), grid->numCells());
  const double free_area = 100.0 - (1.0 * 3.0 + 2.0 * 1.0 + 1.0 * 3.2 + 1.5 * 1.5 + 1.4 * 0.8);
  EXPECT_NEAR(merged->freeArea(), free_area, 1e-9);
  EXPECT_NEAR(grid->freeArea(), free_area, 1e-9);
  const int s = merged->startCell();
  EXPECT_EQ(merged->labelNames(s), std::vector<std::string>{"start"});
  EXPECT_TRUE(merged->regionsWithoutCells().empty());
  // Paper grid: every edge of every rectangle cuts the whole map.
  std::vector<double> xs = {0, 10};
  std::vector<double> ys = {0, 10};
  for (const auto& r : m->regions) {
    xs.insert(xs.end(), {r.rect.xmin, r.rect.xmax});
    ys.insert(ys.end(), {r.rect.ymin, r.rect.ymax});
  }
  for (const auto& o : m->obstacles) {
    xs.insert(xs.end(), {o.rect.xmin, o.rect.xmax});
    ys.insert(ys.end(), {o.rect.ymin, o.rect.ymax});
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  int free_cells = 0;
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
      const Vec2 c(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[k] + ys[k + 1]));
      bool blocked = false;
      for (const auto& o : m->obstacles) blocked |= o.rect.containsStrict(c);
      free_cells += blocked ? 0 : 1;
    }
  }
  EXPECT_EQ(grid->numCells(), free_cells);
}

TEST(Decomposition, OneWayZonesRemoveEdgesAgainstTheirDirection) {
  for (int seed = 0; seed < 30; ++seed) {
    const auto m = testing::randomMap(static_cast<unsigned>(seed) + 4000, 3, 2, 0.0, 2);
    const auto d = Decomposition::build(m, {seed % 2 == 0});
    for (const CellEdge& e : d->edges()) {
      const Vec2 dir = d->cell(e.to).rect.center() - d->cell(e.from).rect.center();
      for (const OneWayZone& z : m->one_way) {
        if (z.rect.contains(e.a) && z.rect.contains(e.b)) {
          const Vec2 u = unitVector(z.direction);
          // An edge inside a zone never points against it along the zone's axis.
          const double along = (e.side == Side::Left || e.side == Side::Right) ? dir.x() * u.x() : dir.y() * u.y();
          EXPECT_GE(along, 0.0);
        }
      }
      // Removed edges leave the reverse edge in place only where a zone forbids it.
      if (d->findEdge(e.to, e.from) < 0) {
        bool explained = false;
        for (const OneWayZone& z : m->one_way) explained |= z.rect.contains(e.a) && z.rect.contains(e.b);
        EXPECT_TRUE(explained);
      }
    }
  }
}

TEST(Decomposition, StartInsideGrownObstacleIsAnError) {
  Map m;
  m.workspace = Rect(0, 0, 10, 10);
  m.start = Vec2(2.95, 2.95);
  m.robot_radius = 0.1;
  m.obstacles.push_back({"o", ObstacleShape::Rectangle, Rect(3, 3, 4, 4)});
  // The disc clears the corner (distance 0.0707 < 0.1 fails) -> validate rejects it.
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m.start = Vec2(2.92, 2.92);  // disc-free (0.113 > 0.1) but inside the rectangular growth
  m.validate();
  EXPECT_THROW(Decomposition::build(std::make_shared<Map>(m)), std::invalid_argument);
}

}  // namespace
}  // namespace ltlplan
