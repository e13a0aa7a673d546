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
  EXPECT_NE(err({{0, 0}, {1, 0}, {0, 1}}).find("obstacles[3].polygon: edge 1 from (1, 0) to (0, 1) is slanted; "
                                               "rectilinearPolygon takes only polygons whose edges are all "
                                               "horizontal or vertical"),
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
  j["obstacles"].push_back({{"name", "bow"}, {"polygon", pts({{1, 1}, {3, 3}, {3, 1}, {1, 3}})}});
  EXPECT_NE(errorOf(j).find("obstacles[1].polygon: edges 0 and 2 cross or touch at (2, 2)"), std::string::npos)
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

namespace ltlplan {
namespace {

using nlohmann::json;

std::vector<Vec2> vecs(const std::vector<std::pair<double, double>>& v) {
  std::vector<Vec2> out;
  for (const auto& [x, y] : v) out.emplace_back(x, y);
  return out;
}

json ptsOf(const std::vector<Vec2>& v) {
  json a = json::array();
  for (const Vec2& p : v) a.push_back({p.x(), p.y()});
  return a;
}

double boundaryDistance(const std::vector<Vec2>& v, const Vec2& p) {
  double d = INFINITY;
  for (std::size_t i = 0; i < v.size(); ++i) d = std::min(d, pointSegmentDistance(p, v[i], v[(i + 1) % v.size()]));
  return d;
}

/// Exact distance between two segments (0 when they meet), the oracle of the path checks.
double segmentSegmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
  };
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return 0.0;
  return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d), pointSegmentDistance(c, a, b),
                   pointSegmentDistance(d, a, b)});
}

/// Distance from the segment to the closed polygon (0 when it enters it).
double segmentPolygonDistance(const Vec2& a, const Vec2& b, const std::vector<Vec2>& v) {
  if (rayInside(v, a) || rayInside(v, b)) return 0.0;
  double dist = INFINITY;
  for (std::size_t i = 0; i < v.size(); ++i) dist = std::min(dist, segmentSegmentDistance(a, b, v[i], v[(i + 1) % v.size()]));
  return dist;
}

bool inAnyClosed(const std::vector<Rect>& rs, const Vec2& p) {
  return std::any_of(rs.begin(), rs.end(), [&](const Rect& r) { return r.contains(p); });
}
bool inAnyStrict(const std::vector<Rect>& rs, const Vec2& p) {
  return std::any_of(rs.begin(), rs.end(), [&](const Rect& r) { return r.containsStrict(p); });
}

/// A random star-shaped polygon with slanted edges (simple: vertices sorted by angle around
/// the centre); with `mixed`, every third vertex is moved to the previous vertex's x or y (a
/// vertical or horizontal edge), kept only where the polygon stays simple.
std::vector<Vec2> randomStar(std::mt19937& rng, int n, const Vec2& c, double rmax, bool mixed = false) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> ang;
  for (int i = 0; i < n; ++i) ang.push_back(2 * M_PI * (i + 0.7 * u(rng)) / n);
  std::vector<Vec2> v;
  for (double a : ang) {
    const double r = rmax * (0.3 + 0.7 * u(rng));
    v.push_back(c + r * Vec2(std::cos(a), std::sin(a)));
  }
  if (mixed) {
    for (std::size_t i = 2; i < v.size(); i += 3) {
      const Vec2 keep = v[i];
      if (u(rng) < 0.5) {
        v[i].x() = v[i - 1].x();
      } else {
        v[i].y() = v[i - 1].y();
      }
      try {
        polygonCover(v, 1.0, "p");
      } catch (const std::invalid_argument&) {
        v[i] = keep;
      }
    }
  }
  return v;
}

TEST(SlantedPolygon, CoversHoldThePolygonWithinTheResolution) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 80; ++trial) {
    const int n = 3 + static_cast<int>(u(rng) * 12);
    std::vector<Vec2> v = randomStar(rng, n, Vec2(5, 5), 4.0, trial % 2 == 1);
    if (trial % 4 == 3) std::reverse(v.begin(), v.end());  // clockwise: reversed, same covers
    const double h = 0.02 + 0.4 * u(rng);
    const PolygonCover c = polygonCover(v, h, "p");
    ASSERT_TRUE(c.slanted);
    ASSERT_EQ(c.reversed, shoelaceArea(v) < 0) << "trial " << trial;  // moving a vertex may turn a triangle over
    const double area = shoelaceArea(c.vertices);
    double ao = 0.0, ai = 0.0;
    for (const Rect& r : c.outer) ao += r.area();
    for (const Rect& r : c.inner) ai += r.area();
    EXPECT_LE(ai, area + 1e-9);
    EXPECT_GE(ao, area - 1e-9);
    for (const auto* set : {&c.outer, &c.inner}) {
      for (std::size_t i = 0; i < set->size(); ++i) {
        for (std::size_t j = i + 1; j < set->size(); ++j) {
          ASSERT_FALSE((*set)[i].overlapsInterior((*set)[j])) << "trial " << trial;
        }
      }
    }
    for (const Vec2& p : v) EXPECT_TRUE(inAnyClosed(c.outer, p));
    for (int s = 0; s < 4000; ++s) {
      const Vec2 p(0.5 + 9 * u(rng), 0.5 + 9 * u(rng));
      const bool in = rayInside(v, p);
      const double bd = boundaryDistance(v, p);
      if (bd < 1e-9) continue;
      if (in) {
        ASSERT_TRUE(inAnyClosed(c.outer, p)) << "trial " << trial << " a point of the polygon outside the outer cover";
        // Deeper than h: in the inner cover (the erosion by h is inside it).
        if (bd > h + 1e-9) ASSERT_TRUE(inAnyClosed(c.inner, p)) << "trial " << trial << " depth " << bd;
      } else {
        ASSERT_FALSE(inAnyStrict(c.inner, p)) << "trial " << trial << " the inner cover leaves the polygon";
        // Farther than h outside: not in the outer cover (it is inside the dilation by h).
        if (bd > h + 1e-9) ASSERT_FALSE(inAnyStrict(c.outer, p)) << "trial " << trial << " distance " << bd;
      }
    }
  }
}

TEST(SlantedPolygon, ExactForRectilinearAndRotatedShapes) {
  const std::vector<Vec2> ell = vecs({{4, 4}, {8, 4}, {8, 6}, {6, 6}, {6, 8}, {4, 8}});
  const PolygonCover c = polygonCover(ell, 0.05, "p");
  EXPECT_FALSE(c.slanted);
  EXPECT_EQ(c.outer, rectilinearPolygon(ell, "p").pieces);
  EXPECT_EQ(c.inner, c.outer);
  // A diamond (a square rotated by 45 degrees), |x| + |y| <= 1 around (5, 5): 2 slabs at vertex x,
  // each cut into sub-slabs so that no edge rises more than h.
  const std::vector<Vec2> diamond = vecs({{5, 4}, {6, 5}, {5, 6}, {4, 5}});
  const PolygonCover d = polygonCover(diamond, 0.1, "p");
  EXPECT_TRUE(d.slanted);
  double ao = 0.0, ai = 0.0;
  for (const Rect& r : d.outer) ao += r.area();
  for (const Rect& r : d.inner) ai += r.area();
  // 10 sub-slabs of width 0.1 per side: outer = 2 * sum_k 0.1 * 2 (1 - 0.1 k), inner the same with k + 1.
  double eo = 0.0, ei = 0.0;
  for (int k = 0; k < 10; ++k) {
    eo += 2 * 0.1 * 2 * (1 - 0.1 * k);
    ei += 2 * 0.1 * 2 * (1 - 0.1 * (k + 1));
  }
  EXPECT_NEAR(ao, eo, 1e-9);
  EXPECT_NEAR(ai, ei, 1e-9);
  // Clockwise input is reversed.
  const PolygonCover r = polygonCover(vecs({{4, 5}, {5, 6}, {6, 5}, {5, 4}}), 0.1, "p");
  EXPECT_TRUE(r.reversed);
  EXPECT_GT(shoelaceArea(r.vertices), 0.0);
  EXPECT_EQ(r.outer, d.outer);
}

TEST(SlantedPolygon, RectilinearFloorPlanTakesTheExactPathAtAnyResolution) {
  // The floor plan example: its polygons are rectilinear, so the map holds exactly the pieces of
  // rectilinearPolygon (the cover before slanted edges were supported), whatever the resolution.
  const Map m = Map::fromFile(testing::sourcePath("examples/floorplan/floorplan.json"));
  json j = mapToJson(m);
  j["polygon_resolution"] = 0.7;
  const Map coarse = mapFromJson(j);
  std::size_t k = 0;
  for (const ObstacleOutline& o : m.obstacle_outlines) {
    EXPECT_FALSE(o.slanted);
    const std::vector<Rect> exact = rectilinearPolygon(o.vertices, "p").pieces;
    for (const Rect& r : exact) {
      while (k < m.obstacles.size() && m.obstacles[k].outline != static_cast<int>(&o - m.obstacle_outlines.data())) ++k;
      ASSERT_LT(k, m.obstacles.size());
      EXPECT_EQ(m.obstacles[k].rect, r);
      EXPECT_EQ(coarse.obstacles[k].rect, r);
      ++k;
    }
  }
  for (std::size_t i = 0; i < m.regions.size(); ++i) {
    const Region& r = m.regions[i];
    EXPECT_FALSE(r.slanted);
    EXPECT_TRUE(r.inner_pieces.empty());
    if (r.polygon.empty()) continue;
    const std::vector<Rect> exact = rectilinearPolygon(r.polygon, "p").pieces;
    EXPECT_EQ(r.cover(), exact);
    EXPECT_EQ(coarse.regions[i].cover(), exact);
  }
  const auto a = Decomposition::build(std::make_shared<Map>(m));
  const auto b = Decomposition::build(std::make_shared<Map>(coarse));
  ASSERT_EQ(a->numCells(), b->numCells());
  for (int c = 0; c < a->numCells(); ++c) EXPECT_EQ(a->cell(c).rect, b->cell(c).rect);
}

TEST(SlantedPolygon, EachRuleHasItsMessage) {
  auto err = [](const std::vector<std::pair<double, double>>& v, double h = 0.05) {
    try {
      polygonCover(vecs(v), h, "regions[2].polygon");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err({{1, 1}, {3, 3}, {3, 1}, {1, 3}}).find("regions[2].polygon: edges 0 and 2 cross or touch at (2, 2)"),
            std::string::npos)
      << err({{1, 1}, {3, 3}, {3, 1}, {1, 3}});
  // A vertex on another edge (touching).
  const std::string touch = err({{0, 0}, {4, 0}, {2, 2}, {4, 4}, {0, 4}, {4, 2}, {2, 1}});
  EXPECT_NE(touch.find("cross or touch"), std::string::npos) << touch;
  // A spike along a slanted line.
  const std::string spike = err({{0, 0}, {2, 0}, {3, 1}, {2.5, 0.5}, {0, 1}});
  // Turning back also makes the edge after touch the edge before; either is reported.
  EXPECT_TRUE(spike.find("edges 1 and 2 overlap at (3, 1): the outline turns back along itself") != std::string::npos ||
              spike.find("edges 1 and 3 cross or touch at (2.5, 0.5)") != std::string::npos)
      << spike;
  EXPECT_NE(err({{0, 0}, {1, 1}, {2, 2}}).find("regions[2].polygon: has no area"), std::string::npos)
      << err({{0, 0}, {1, 1}, {2, 2}});
  EXPECT_NE(err({{0, 0}, {1, 0}, {0, 1}}, 0.0).find("polygon_resolution: must be a finite number > 0"),
            std::string::npos);
  EXPECT_NE(err({{0, 0}, {1, 0}, {0, 1}}, NAN).find("polygon_resolution"), std::string::npos);
  EXPECT_NE(err({{0, 0}, {1000, 0}, {0, 1000}}, 1e-6).find("use a coarser polygon_resolution"), std::string::npos);
  EXPECT_TRUE(err({{0, 0}, {1, 0}, {0, 1}}).empty());
}

TEST(SlantedPolygon, MapRulesAndRoundTrip) {
  json j = testing::baseMap();
  j["regions"][0] = {{"name", "a"}, {"polygon", ptsOf(vecs({{2, 2}, {4, 2}, {2, 4}}))}};
  j["polygon_resolution"] = 0.1;
  const Map m = mapFromJson(j);
  ASSERT_TRUE(m.regions[0].slanted);
  ASSERT_TRUE(m.regions[0].isPolygon());
  EXPECT_EQ(m.regions[0].rect, Rect(2, 2, 4, 4));
  const Map back = Map::fromJsonText(m.toJsonText());
  EXPECT_EQ(back.polygon_resolution, 0.1);
  EXPECT_EQ(back.regions[0].pieces, m.regions[0].pieces);
  EXPECT_EQ(back.regions[0].inner_pieces, m.regions[0].inner_pieces);
  j["polygon_resolution"] = -1;
  EXPECT_NE(testing::errorOf(j).find("polygon_resolution: must be a finite number > 0"), std::string::npos);
  j["polygon_resolution"] = 0.5;
  j["regions"][0] = {{"name", "a"}, {"polygon", ptsOf(vecs({{2, 2}, {4, 2}, {2, 2.3}}))}};
  EXPECT_NE(testing::errorOf(j).find("regions[0].polygon: region 'a' is too thin for polygon_resolution 0.5 m"),
            std::string::npos)
      << testing::errorOf(j);
  j["polygon_resolution"] = 0.05;
  j["regions"][0] = {{"name", "a"}, {"polygon", ptsOf(vecs({{2, 2}, {4, 2}, {2, 4}})) }, {"target", {3.02, 2.97}}};
  // Inside the triangle (x + y < 6) but not in its inner cover.
  EXPECT_NE(testing::errorOf(j).find("regions[0].target: (3.02, 2.97) is outside the region 'a' (a polygon with "
                                     "slanted edges"),
            std::string::npos)
      << testing::errorOf(j);
  j["regions"][0]["target"] = {2.5, 2.5};
  EXPECT_EQ(testing::errorOf(j), "");
  // Obstacles: the outer cover, all pieces under the polygon's name; clockwise gives a warning.
  json k = testing::baseMap();
  k["obstacles"][0] = {{"name", "tri"}, {"polygon", ptsOf(vecs({{5, 5}, {5, 8}, {8, 5}}))}};
  const Map mo = mapFromJson(k);
  ASSERT_EQ(mo.obstacle_outlines.size(), 1U);
  EXPECT_TRUE(mo.obstacle_outlines[0].slanted);
  EXPECT_TRUE(mo.obstacle_outlines[0].reversed);
  ASSERT_EQ(mo.warnings.size(), 1U);
  EXPECT_NE(mo.warnings[0].find("run clockwise"), std::string::npos);
  EXPECT_GT(mo.obstacles.size(), 10U);
  for (const Obstacle& o : mo.obstacles) EXPECT_EQ(o.name, "tri");
  k["start"] = {6, 6};
  EXPECT_NE(testing::errorOf(k).find("start: is inside obstacle 'tri'"), std::string::npos) << testing::errorOf(k);
}

/// The letters of a path read robustly (each band letter both ways): accepted for every reading.
bool robustlyAccepted(const Dfa& dfa, const Decomposition& d, const std::vector<Vec2>& path) {
  std::vector<int> states = {dfa.initial()};
  for (int c : d.tracePolyline(path)) {
    if (c < 0) return false;
    std::vector<std::string> sure;
    std::vector<std::string> maybe;
    for (const std::string& n : d.visitLabelNames(c)) {
      if (!n.empty() && n.back() == '?') {
        maybe.push_back(n.substr(0, n.size() - 1));
      } else {
        sure.push_back(n);
      }
    }
    std::vector<int> next;
    for (int q : states) {
      for (std::size_t mask = 0; mask < (std::size_t{1} << maybe.size()); ++mask) {
        std::vector<std::string> letter = sure;
        for (std::size_t k = 0; k < maybe.size(); ++k) {
          if ((mask >> k) & 1) letter.push_back(maybe[k]);
        }
        next.push_back(dfa.step(q, dfa.letterIndex(letter)));
      }
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    states = std::move(next);
  }
  return std::all_of(states.begin(), states.end(), [&](int q) { return dfa.isAccepting(q); });
}

/// A map of slanted shapes: a diagonal wall and a slanted corridor (obstacles), a hexagonal room,
/// a rotated rectangle and a triangular unsafe zone (regions).
json slantedMap() {
  json j = json::parse(R"({"schema_version": 1, "workspace": {"rect": [0, 0, 20, 12]}, "start": [1, 1],
    "robot_radius": 0.25})");
  std::vector<Vec2> hex;
  for (int k = 0; k < 6; ++k) hex.push_back(Vec2(16, 9) + 2.0 * Vec2(std::cos(M_PI * k / 3), std::sin(M_PI * k / 3)));
  const double a = 0.5;  // the rotated rectangle: 3 x 1.5 m at 0.5 rad around (4, 9)
  std::vector<Vec2> rot;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{-1.5, -0.75}, {1.5, -0.75}, {1.5, 0.75}, {-1.5, 0.75}}) {
    rot.push_back(Vec2(4, 9) + Vec2(x * std::cos(a) - y * std::sin(a), x * std::sin(a) + y * std::cos(a)));
  }
  j["regions"] = {{{"name", "hex"}, {"kind", "goal"}, {"polygon", ptsOf(hex)}},
                  {{"name", "rot"}, {"kind", "goal"}, {"polygon", ptsOf(rot)}},
                  {{"name", "tri"}, {"kind", "unsafe"}, {"polygon", ptsOf(vecs({{8, 1}, {12, 1}, {10, 4.5}}))}}};
  // The diagonal wall from (3, 2) to (8, 7), 0.3 m thick; the corridor between two slanted walls
  // 1.2 m apart (almost five robot radii), running from (11, 6) up to (14, 11).
  j["obstacles"] = {{{"name", "wall"}, {"polygon", ptsOf(vecs({{3, 2}, {3.3, 2}, {8, 6.7}, {8, 7}, {7.7, 7}, {3, 2.3}}))}},
                    {{"name", "left"}, {"polygon", ptsOf(vecs({{10.2, 6}, {10.6, 6}, {13.6, 11}, {13.2, 11}}))}},
                    {{"name", "right"}, {"polygon", ptsOf(vecs({{11.4, 5}, {11.8, 5}, {14.8, 10}, {14.4, 10}}))}}};
  return j;
}

TEST(SlantedPolygon, SlantedMapWithEveryPlannerKeepsClearOfTheTruePolygons) {
  const auto m = std::make_shared<Map>(mapFromJson(slantedMap()));
  const auto d = Decomposition::build(m);
  std::vector<std::vector<Vec2>> walls;
  for (const ObstacleOutline& o : m->obstacle_outlines) walls.push_back(o.vertices);
  ASSERT_EQ(walls.size(), 3U);
  const std::vector<Vec2>& hex = m->regions[0].polygon;
  const std::vector<Vec2>& tri = m->regions[2].polygon;
  // F(hex & F rot) & G !tri.
  const Dfa dfa({"hex", "rot", "tri"}, {{}, {"hex"}, {"rot"}, {"tri"}, {"hex", "rot"}}, 4, 0, {2},
                {{0, 1, 0, 3, 1}, {1, 1, 2, 3, 2}, {2, 2, 2, 3, 2}, {3, 3, 3, 3, 3}}, 3);
  const double r = m->robot_radius;
  for (const std::string& planner : builtinPlannerNames()) {
    PlanOptions o;
    o.planner = planner;
    o.seed = 5;
    const PlanResult res = plan(*d, dfa, o);
    ASSERT_EQ(res.status, PlanStatus::Solved) << planner << ": " << res.message;
    ASSERT_GE(res.path.size(), 2U);
    bool hex_deep = false;
    for (std::size_t i = 1; i < res.path.size(); ++i) {
      const Vec2& a = res.path[i - 1];
      const Vec2& b = res.path[i];
      ASSERT_TRUE(d->collision().segmentValid(a, b)) << planner;
      for (const auto& w : walls) {
        ASSERT_GE(segmentPolygonDistance(a, b, w), r - 1e-9) << planner << " segment " << i;
      }
      // The centre never enters the true unsafe triangle.
      ASSERT_GT(segmentPolygonDistance(a, b, tri), 0.0) << planner << " segment " << i;
    }
    for (const Vec2& p : res.path) hex_deep |= rayInside(hex, p) && boundaryDistance(hex, p) >= r - 1e-9;
    EXPECT_TRUE(hex_deep) << planner << ": the visit of hex keeps the disc inside the true hexagon";
    EXPECT_TRUE(robustlyAccepted(dfa, *d, res.path)) << planner;
  }
}

TEST(SlantedPolygon, CorridorIsPassableAndBandsAreThreeValued) {
  const auto m = std::make_shared<Map>(mapFromJson(slantedMap()));
  const auto d = Decomposition::build(m);
  // The middle of the corridor is free, the walls are not.
  EXPECT_GE(d->locate(Vec2(12.5, 8)), 0);
  EXPECT_LT(d->locate(Vec2(11.6, 8)), 0);
  EXPECT_LT(d->locate(Vec2(13.4, 8)), 0);
  EXPECT_TRUE(d->hasVisitBands());
  // Deep in the hexagon: a visit; just inside its slanted edge: the band; outside: nothing.
  EXPECT_EQ(d->visitLabelNames(d->locate(Vec2(16, 9))), std::vector<std::string>{"hex"});
  const Vec2 edge_mid = Vec2(16, 9) + 2.0 * std::cos(M_PI / 6) * Vec2(std::cos(M_PI / 6), std::sin(M_PI / 6));
  const Vec2 inward = (Vec2(16, 9) - edge_mid).normalized();
  EXPECT_EQ(d->visitLabelNames(d->locate(edge_mid + 0.01 * inward)), std::vector<std::string>{"hex?"});
  const int far = d->locate(edge_mid - 0.2 * inward);
  ASSERT_GE(far, 0);
  EXPECT_TRUE(d->visitLabelNames(far).empty());
  // With visit_depth 0 the band is the strip between the outer and the inner cover: none along
  // the horizontal top edge, some along a slanted edge.
  DecompositionOptions zero;
  zero.visit_depth = 0.0;
  const auto d0 = Decomposition::build(m, zero);
  EXPECT_EQ(d0->visitLabelNames(d0->locate(Vec2(16, 9 + 2 * std::sin(M_PI / 3) - 0.001))), std::vector<std::string>{"hex"});
  int band = 0;
  for (int k = 1; k < 20; ++k) {
    const Vec2 p = Vec2(18, 9) + (k / 20.0) * (Vec2(17, 9 + 2 * std::sin(M_PI / 3)) - Vec2(18, 9)) + 0.001 * inward;
    const std::vector<std::string> l = d0->visitLabelNames(d0->locate(p));
    EXPECT_TRUE(l == std::vector<std::string>{"hex"} || l == std::vector<std::string>{"hex?"});
    band += l == std::vector<std::string>{"hex?"};
  }
  EXPECT_GT(band, 10);
  // A finer resolution gives more cells and a thinner band.
  json fine = slantedMap();
  fine["polygon_resolution"] = 0.02;
  const auto df = Decomposition::build(std::make_shared<Map>(mapFromJson(fine)));
  EXPECT_GT(df->numCells(), d->numCells());
  auto bandArea = [](const Decomposition& dd) {
    double a = 0.0;
    for (const Cell& c : dd.cells()) {
      if (!c.labels.empty() && c.visits.empty()) a += c.rect.area();
    }
    return a;
  };
  EXPECT_LT(bandArea(*df), bandArea(*d));
}

}  // namespace
}  // namespace ltlplan
