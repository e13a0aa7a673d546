#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/planner.hpp"
#include "ltlplan/polygon.hpp"
#include "map_json_util.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

using nlohmann::json;

json pts(const std::vector<std::pair<double, double>>& v) {
  json a = json::array();
  for (const auto& [x, y] : v) a.push_back({x, y});
  return a;
}

using testing::baseMap;
using testing::errorOf;

/// An L: the square [4, 8]^2 less its upper-right quarter.
const std::vector<std::pair<double, double>> kL = {{4, 4}, {8, 4}, {8, 6}, {6, 6}, {6, 8}, {4, 8}};

/// Ray casting (even-odd), the slow oracle of point-in-polygon.
bool rayInside(const std::vector<Vec2>& v, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y() > p.y()) != (v[j].y() > p.y()) &&
        p.x() < (v[j].x() - v[i].x()) * (p.y() - v[i].y()) / (v[j].y() - v[i].y()) + v[i].x()) {
      in = !in;
    }
  }
  return in;
}

/// A random x-monotone rectilinear polygon: columns with random floors and ceilings (each
/// column's span overlaps its neighbour's), notches on both sides, equal heights giving
/// collinear vertices. Counter-clockwise.
std::vector<Vec2> randomPolygon(std::mt19937& rng, int columns, const Rect& box) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> xs = {box.xmin};
  for (int i = 1; i < columns; ++i) xs.push_back(box.xmin + (box.xmax - box.xmin) * (i + 0.8 * (u(rng) - 0.5)) / columns);
  xs.push_back(box.xmax);
  std::vector<double> lo;
  std::vector<double> hi;
  const double h = box.ymax - box.ymin;
  for (int i = 0; i < columns; ++i) {
    double b = box.ymin + 0.45 * h * u(rng);
    double t = box.ymax - 0.45 * h * u(rng);
    if (u(rng) < 0.2 && i > 0) b = lo.back();  // collinear vertices
    if (i > 0) {  // overlap the previous column
      b = std::min(b, hi.back() - 0.01 * h);
      t = std::max(t, lo.back() + 0.01 * h);
    }
    lo.push_back(b);
    hi.push_back(t);
  }
  std::vector<Vec2> v;
  for (int i = 0; i < columns; ++i) {
    v.emplace_back(xs[static_cast<std::size_t>(i)], lo[static_cast<std::size_t>(i)]);
    v.emplace_back(xs[static_cast<std::size_t>(i) + 1], lo[static_cast<std::size_t>(i)]);
  }
  for (int i = columns - 1; i >= 0; --i) {
    v.emplace_back(xs[static_cast<std::size_t>(i) + 1], hi[static_cast<std::size_t>(i)]);
    v.emplace_back(xs[static_cast<std::size_t>(i)], hi[static_cast<std::size_t>(i)]);
  }
  // Drop the vertex repeated where two columns' floors (or ceilings) are equal.
  std::vector<Vec2> out;
  for (const Vec2& p : v) {
    if (out.empty() || !(out.back() == p)) out.push_back(p);
  }
  if (out.front() == out.back()) out.pop_back();
  return out;
}

TEST(Polygon, EachRuleHasItsMessage) {
  auto err = [](const std::vector<std::pair<double, double>>& v) {
    std::vector<Vec2> p;
    for (const auto& [x, y] : v) p.emplace_back(x, y);
    try {
      rectilinearPolygon(p, "obstacles[3].polygon");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err({{0, 0}, {1, 0}}).find("obstacles[3].polygon: needs at least 3 vertices"), std::string::npos);
  EXPECT_NE(err({{0, 0}, {1, 0}, {0, 0}}).find("obstacles[3].polygon: needs at least 3 distinct"), std::string::npos);
  EXPECT_NE(err({{0, 0}, {1, 0}, {1, NAN}, {0, 1}}).find("obstacles[3].polygon[2]: must be finite"), std::string::npos);
  EXPECT_NE(err({{0, 0}, {1, 0}, {0, 1}}).find("obstacles[3].polygon: edge 1 from (1, 0) to (0, 1) is slanted; only "
                                               "polygons whose edges are all horizontal or vertical"),
            std::string::npos)
      << err({{0, 0}, {1, 0}, {0, 1}});
  EXPECT_NE(err({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}}).find("vertices 1 and 2 are the same point (1, 0)"),
            std::string::npos);
  // A bow tie of axis-aligned edges: edges 0 (0,0)-(2,0) ... a figure eight.
  const std::string cross = err({{0, 0}, {2, 0}, {2, 2}, {1, 2}, {1, -1}, {0, -1}});
  EXPECT_NE(cross.find("obstacles[3].polygon: edges 0 and 3 cross at (1, 0)"), std::string::npos) << cross;
  // Touching itself at a vertex.
  const std::string touch = err({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}});
  EXPECT_NE(touch.find("obstacles[3].polygon: edges 0 and 3 cross at (1, 0)"), std::string::npos) << touch;
  const std::string at_vertex = err({{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 0.0 + 0}, {2, 1}, {0, 1}});
  EXPECT_FALSE(at_vertex.empty());
  // A spike: the outline turns back along itself.
  const std::string spike = err({{0, 0}, {2, 0}, {2, 2}, {2, 3}, {2, 1}, {0, 1}});
  EXPECT_NE(spike.find("edges 2 and 3 overlap at (2, 3): the outline turns back along itself"), std::string::npos) << spike;
  std::vector<Vec2> many;
  for (std::size_t i = 0; i <= kMaxPolygonVertices / 2; ++i) {
    many.emplace_back(static_cast<double>(i), static_cast<double>(i % 2));
    many.emplace_back(static_cast<double>(i + 1), static_cast<double>(i % 2));
  }
  EXPECT_THROW(rectilinearPolygon(many, "p"), std::invalid_argument);
}

TEST(Polygon, MapErrorsNameTheField) {
  json j = baseMap();
  j["obstacles"].push_back({{"name", "tri"}, {"polygon", pts({{0, 0}, {1, 0}, {0, 1}})}});
  EXPECT_NE(errorOf(j).find("obstacles[1].polygon: edge 1 from (1, 0) to (0, 1) is slanted"), std::string::npos)
      << errorOf(j);
  j = baseMap();
  j["regions"][0] = {{"name", "a"}, {"polygon", pts({{2, 2}, {4, 2}, {4, 4}, {3, 4}, {3, 1}, {2, 1}})}};
  EXPECT_NE(errorOf(j).find("regions[0].polygon: edges 0 and 3 cross at (3, 2)"), std::string::npos) << errorOf(j);
  j = baseMap();
  j["regions"][0] = {{"name", "a"}, {"polygon", pts({{2, 2}, {12, 2}, {12, 3}, {2, 3}})}};
  EXPECT_NE(errorOf(j).find("regions[0].polygon: the polygon (bounding box"), std::string::npos) << errorOf(j);
  EXPECT_NE(errorOf(j).find("is outside the workspace"), std::string::npos);
  j = baseMap();
  j["obstacles"][0] = {{"name", "o"}, {"polygon", pts({{5, 5}, {11, 5}, {11, 6}, {5, 6}})}};
  EXPECT_NE(errorOf(j).find("obstacles[0].polygon: its piece"), std::string::npos) << errorOf(j);
  j = baseMap();
  j["regions"][0]["polygon"] = pts(kL);
  EXPECT_NE(errorOf(j).find("regions[0]: has both \"rect\" and \"polygon\""), std::string::npos) << errorOf(j);
  j = baseMap();
  j["obstacles"][0] = {{"name", "o"}, {"type", "polygon"}};
  EXPECT_NE(errorOf(j).find("obstacles[0].polygon: is missing"), std::string::npos) << errorOf(j);
  j = baseMap();
  j["obstacles"][0] = {{"name", "o"}, {"polygon", {{1, 2}, "x"}}};
  EXPECT_NE(errorOf(j).find("obstacles[0].polygon[1]"), std::string::npos) << errorOf(j);
  j = baseMap();
  j["obstacles"].push_back({{"name", "o"}, {"polygon", pts(kL)}});
  EXPECT_NE(errorOf(j).find("obstacles[1].name: duplicate obstacle name 'o'"), std::string::npos) << errorOf(j);
  j = baseMap();
  j["start"] = {5, 5};
  j["obstacles"][0] = {{"name", "ell"}, {"polygon", pts(kL)}};
  EXPECT_NE(errorOf(j).find("start: is inside obstacle 'ell'"), std::string::npos) << errorOf(j);
  j = baseMap();
  j["regions"][0] = {{"name", "a"}, {"polygon", pts(kL)}, {"target", {7, 7}}};
  EXPECT_NE(errorOf(j).find("regions[0].target: (7, 7) is outside the region 'a' (a polygon)"), std::string::npos)
      << errorOf(j);
}

TEST(Polygon, ClockwiseIsReversedWithAWarningAndClosingVertexDropped) {
  json j = baseMap();
  std::vector<std::pair<double, double>> cw(kL.rbegin(), kL.rend());
  cw.push_back(cw.front());  // an explicit closing vertex
  j["regions"][0] = {{"name", "a"}, {"polygon", pts(cw)}};
  j["obstacles"][0] = {{"name", "o"}, {"polygon", pts({{0, 9}, {0, 10}, {1, 10}, {1, 9}})}};
  const Map m = mapFromJson(j);
  ASSERT_EQ(m.regions[0].polygon.size(), 6U);
  EXPECT_GT(shoelaceArea(m.regions[0].polygon), 0.0);
  EXPECT_TRUE(m.regions[0].polygon_reversed);
  ASSERT_EQ(m.warnings.size(), 2U);
  EXPECT_EQ(m.warnings[0],
            "regions[0].polygon: the vertices of region 'a' run clockwise; they were reversed to counter-clockwise");
  EXPECT_EQ(m.warnings[1],
            "obstacles[0].polygon: the vertices of obstacle 'o' run clockwise; they were reversed to counter-clockwise");
  // Written back counter-clockwise, read without a warning, same pieces.
  const Map again = mapFromJson(mapToJson(m));
  EXPECT_TRUE(again.warnings.empty());
  EXPECT_EQ(again.regions[0].pieces, m.regions[0].pieces);
  ASSERT_EQ(again.obstacles.size(), 1U);
  EXPECT_EQ(again.obstacles[0].rect, Rect(0, 9, 1, 10));
  EXPECT_EQ(mapToJson(again), mapToJson(m));
}

TEST(Polygon, OrientationOfHugeCoordinatesNeedsNoArithmetic) {
  // The shoelace sum overflows here; the orientation is read off the lowest-leftmost corner.
  std::vector<Vec2> ccw;
  for (const auto& [x, y] : kL) ccw.emplace_back(1e300 * x, 1e300 * y);
  EXPECT_FALSE(rectilinearPolygon(ccw, "p").reversed);
  const RectilinearPolygon cw = rectilinearPolygon(std::vector<Vec2>(ccw.rbegin(), ccw.rend()), "p");
  EXPECT_TRUE(cw.reversed);
  EXPECT_EQ(cw.vertices, ccw);
  EXPECT_EQ(cw.pieces.size(), 2U);
}

TEST(Polygon, AreaOfPiecesIsTheShoelaceAreaAndPiecesAreDisjoint) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int columns = 1 + trial % 40;
    const std::vector<Vec2> v = randomPolygon(rng, columns, Rect(-3, 1, 17, 9));
    const RectilinearPolygon p = rectilinearPolygon(v, "p");
    EXPECT_FALSE(p.reversed);
    double area = 0.0;
    for (const Rect& r : p.pieces) area += r.area();
    EXPECT_NEAR(area, shoelaceArea(v), 1e-9 * std::abs(shoelaceArea(v))) << "trial " << trial;
    for (std::size_t i = 0; i < p.pieces.size(); ++i) {
      for (std::size_t k = i + 1; k < p.pieces.size(); ++k) {
        ASSERT_FALSE(p.pieces[i].overlapsInterior(p.pieces[k])) << "trial " << trial;
      }
    }
    // Reversed, the same polygon: reversed back, the same pieces.
    const RectilinearPolygon q = rectilinearPolygon(std::vector<Vec2>(v.rbegin(), v.rend()), "p");
    EXPECT_TRUE(q.reversed);
    EXPECT_EQ(q.pieces, p.pieces);
  }
}

TEST(Polygon, PointInPolygonOracleAgainstCellLabels) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 20.0);
  std::uniform_real_distribution<double> uy(0.0, 10.0);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<Vec2> region = randomPolygon(rng, 5 + 6 * trial, Rect(0.5, 0.5, 19.5, 9.5));
    json j = json::parse(R"({"schema_version": 1, "workspace": {"rect": [0, 0, 20, 10]}, "start": [0.1, 0.1]})");
    json poly = json::array();
    for (const Vec2& p : region) poly.push_back({p.x(), p.y()});
    j["regions"] = {{{"name", "r"}, {"polygon", poly}}};
    const auto m = std::make_shared<Map>(mapFromJson(j));
    const auto d = Decomposition::build(m);
    for (int k = 0; k < 1000; ++k) {
      const Vec2 p(ux(rng), uy(rng));
      const int c = d->locate(p);
      ASSERT_GE(c, 0);
      const bool labelled = !d->cell(c).labels.empty();
      ASSERT_EQ(labelled, rayInside(region, p)) << "trial " << trial << " point (" << p.x() << ", " << p.y() << ")";
      ASSERT_EQ(insidePieces(m->regions[0].cover(), p), rayInside(region, p));
    }
  }
}

TEST(Polygon, ErosionIsInsideTheDiscErosionAndExactForRectangles) {
  EXPECT_EQ(erodeRects({Rect(0, 0, 4, 2)}, 0.5), std::vector<Rect>{Rect(0.5, 0.5, 3.5, 1.5)});
  EXPECT_TRUE(erodeRects({Rect(0, 0, 4, 2)}, 1.0).empty());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const std::vector<Vec2> v = randomPolygon(rng, 2 + trial % 9, Rect(0, 0, 10, 6));
    const RectilinearPolygon p = rectilinearPolygon(v, "p");
    const double depth = 0.05 + 0.5 * u(rng);
    const std::vector<Rect> e = erodeRects(p.pieces, depth);
    for (int k = 0; k < 300; ++k) {
      const Vec2 q(10 * u(rng), 6 * u(rng));
      const bool in_e = insidePieces(e, q);
      // The square of half-side depth around q inside the polygon <=> q in the erosion
      // (checked on the square's boundary and centre points).
      bool square_inside = rayInside(v, q);
      for (int s = 0; s < 64 && square_inside; ++s) {
        const double t = -depth + 2 * depth * s / 63.0;
        for (const Vec2& b : {Vec2(q.x() + t, q.y() - depth), Vec2(q.x() + t, q.y() + depth),
                              Vec2(q.x() - depth, q.y() + t), Vec2(q.x() + depth, q.y() + t)}) {
          square_inside = square_inside && rayInside(v, b);
        }
      }
      if (in_e) EXPECT_TRUE(square_inside) << "trial " << trial;
      // The disc of radius depth is inside the polygon wherever the erosion holds q.
      if (in_e) {
        for (int s = 0; s < 32; ++s) {
          const double a = 2 * M_PI * s / 32;
          EXPECT_TRUE(rayInside(v, q + 0.999 * depth * Vec2(std::cos(a), std::sin(a))));
        }
      }
    }
  }
}

/// A floor plan: an L-shaped room region and a U-shaped obstacle, walls as polygons.
json floorPlan(bool polygons) {
  json j = json::parse(R"({"schema_version": 1, "workspace": {"rect": [0, 0, 12, 10]}, "start": [1, 1],
    "robot_radius": 0.3})");
  if (polygons) {
    j["regions"] = {{{"name", "ell"}, {"polygon", pts({{7, 5}, {11, 5}, {11, 9}, {9, 9}, {9, 7}, {7, 7}})}},
                    {{"name", "dock"}, {"rect", {1, 7, 3, 9}}}};
    // A U open to the top: the robot must go around it or into its pocket.
    j["obstacles"] = {{{"name", "u"}, {"polygon", pts({{3, 2}, {7, 2}, {7, 6}, {6, 6}, {6, 3}, {4, 3}, {4, 6}, {3, 6}})}}};
  }
  return j;
}

TEST(Polygon, LShapedRoomAndUObstacleWithEveryPlanner) {
  const auto m = std::make_shared<Map>(mapFromJson(floorPlan(true)));
  ASSERT_EQ(m->obstacles.size(), 3U);  // the U: two arms and the bottom
  ASSERT_TRUE(m->regions[0].isPolygon());
  const auto d = Decomposition::build(m);
  // The pocket of the U: inside the free cells, not in any obstacle.
  EXPECT_GE(d->locate(Vec2(5, 5)), 0);
  EXPECT_LT(d->locate(Vec2(3.5, 4)), 0);
  // F(ell & F(dock)) & G !u-pocket...: visit the L, then the dock.
  const Dfa dfa({"ell", "dock"}, {{}, {"ell"}, {"dock"}}, 3, 0, {2}, {{0, 1, 0}, {1, 1, 2}, {2, 2, 2}}, -1);
  for (const std::string planner : {"rrt", "rrtconnect", "prm", "rrtstar", "prmstar"}) {
    PlanOptions o;
    o.planner = planner;
    o.seed = 4;
    const PlanResult r = plan(*d, dfa, o);
    ASSERT_EQ(r.status, PlanStatus::Solved) << planner << ": " << r.message;
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      ASSERT_TRUE(d->collision().segmentValid(r.path[i - 1], r.path[i])) << planner << " segment " << i;
    }
    EXPECT_TRUE(dfa.accepts(testing::labelTrace(*d, r.path))) << planner;
    // The visit of the L keeps the robot's disc inside the L (the conservative erosion).
    bool deep = false;
    for (const Vec2& p : r.path) {
      bool disc_in = insidePieces(m->regions[0].pieces, p);
      for (int s = 0; s < 16 && disc_in; ++s) {
        const double a = 2 * M_PI * s / 16;
        disc_in = insidePieces(m->regions[0].pieces, p + 0.2999 * Vec2(std::cos(a), std::sin(a)));
      }
      deep |= disc_in;
    }
    EXPECT_TRUE(deep) << planner;
  }
}

TEST(Polygon, RectanglesAsPolygonsGiveTheSameCellsAndPaths) {
  json rects = mapToJson(*testing::paperMap());
  rects["robot_radius"] = 0.15;
  json polys = rects;
  auto asPolygon = [](json& item) {
    const auto r = item["rect"];
    item.erase("rect");
    const double x0 = r[0], y0 = r[1], x1 = r[2], y1 = r[3];
    item["polygon"] = pts({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
  };
  for (auto& o : polys["obstacles"]) asPolygon(o);
  for (auto& r : polys["regions"]) asPolygon(r);
  const auto a = Decomposition::build(std::make_shared<Map>(mapFromJson(rects)));
  const auto b = Decomposition::build(std::make_shared<Map>(mapFromJson(polys)));
  ASSERT_EQ(a->numCells(), b->numCells());
  for (int c = 0; c < a->numCells(); ++c) {
    EXPECT_EQ(a->cell(c).rect, b->cell(c).rect);
    EXPECT_EQ(a->cell(c).labels, b->cell(c).labels);
    EXPECT_EQ(a->cell(c).visits, b->cell(c).visits);
  }
  ASSERT_EQ(a->edges().size(), b->edges().size());
  for (const std::string planner : {"rrt", "rrtconnect", "prm", "rrtstar", "prmstar"}) {
    PlanOptions o;
    o.planner = planner;
    o.seed = 2;
    const PlanResult ra = plan(*a, testing::sequentialDfa(), o);
    const PlanResult rb = plan(*b, testing::sequentialDfa(), o);
    ASSERT_EQ(ra.status, PlanStatus::Solved) << planner << ": " << ra.message;
    EXPECT_EQ(ra.path, rb.path) << planner;
    EXPECT_EQ(ra.raw_path, rb.raw_path) << planner;
  }
}

TEST(Polygon, RegionWithAnObstacleHoleInside) {
  json j = floorPlan(false);
  // A ring-like room: a U-shaped region with a pillar (an obstacle) standing in it.
  j["regions"] = {{{"name", "hall"}, {"polygon", pts({{2, 2}, {10, 2}, {10, 8}, {8, 8}, {8, 4}, {4, 4}, {4, 8}, {2, 8}})}}};
  j["obstacles"] = {{{"name", "pillar"}, {"rect", {5, 2.5, 7, 3.5}}}};
  j["robot_radius"] = 0.1;
  const auto m = std::make_shared<Map>(mapFromJson(j));
  const auto d = Decomposition::build(m);
  EXPECT_LT(d->locate(Vec2(6, 3)), 0);                       // in the pillar
  EXPECT_EQ(d->labelNames(d->locate(Vec2(3, 6))), std::vector<std::string>{"hall"});
  EXPECT_EQ(d->labelNames(d->locate(Vec2(9, 3))), std::vector<std::string>{"hall"});
  EXPECT_TRUE(d->labelNames(d->locate(Vec2(6, 6))).empty());  // the notch is outside
  // Free area in the hall: the polygon less the pillar grown by the radius.
  double hall = 0.0;
  for (const Cell& c : d->cells()) {
    if (!c.labels.empty()) hall += c.rect.area();
  }
  const Rect grown = Rect(5, 2.5, 7, 3.5).inflated(0.1);
  EXPECT_NEAR(hall, 32.0 - grown.area(), 1e-9);
  const Dfa reach({"hall"}, {{}, {"hall"}}, 2, 0, {1}, {{0, 1}, {1, 1}}, -1);
  PlanOptions o;
  const PlanResult r = plan(*d, reach, o);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  // Goal scheduling refuses polygon regions clearly.
  o.high_level = HighLevel::None;
  const PlanResult g = plan(*d, reach, o);
  EXPECT_EQ(g.status, PlanStatus::UnsupportedTask);
  EXPECT_NE(g.message.find("region 'hall' is a polygon"), std::string::npos) << g.message;
}

}  // namespace
}  // namespace ltlplan
