#include <gtest/gtest.h>

#include <stb_image_write.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/errors.hpp"
#include "ltlplan/grid.hpp"
#include "ltlplan/map.hpp"
#include "ltlplan/planner.hpp"
#include "ltlplan/sampling/planner.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A grid of free pixels.
OccupancyGrid freeGrid(int w, int h, double res) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = res;
  g.cells.assign(static_cast<std::size_t>(w * h), OccupancyGrid::kFree);
  return g;
}

/// A random grid: blobs of occupied pixels, unknown patches and single noise pixels.
OccupancyGrid randomGrid(unsigned seed, int w, int h, double res = 0.1) {
  std::mt19937 rng(seed);
  OccupancyGrid g = freeGrid(w, h, res);
  g.origin = Vec2(-1.0, 2.0);
  std::uniform_int_distribution<int> px(0, w - 1);
  std::uniform_int_distribution<int> py(0, h - 1);
  std::uniform_int_distribution<int> size(1, 6);
  for (int k = 0; k < 6; ++k) {
    const int x0 = px(rng);
    const int y0 = py(rng);
    const int sw = size(rng);
    const int sh = size(rng);
    const std::int8_t v = k % 3 == 2 ? OccupancyGrid::kUnknown : OccupancyGrid::kOccupied;
    for (int y = y0; y < std::min(h, y0 + sh); ++y) {
      for (int x = x0; x < std::min(w, x0 + sw); ++x) g.cells[static_cast<std::size_t>(y * w + x)] = v;
    }
  }
  for (int k = 0; k < 8; ++k) g.cells[static_cast<std::size_t>(py(rng) * w + px(rng))] = OccupancyGrid::kOccupied;
  return g;
}

bool blockedPixel(const OccupancyGrid& g, int c, int r, bool unknown_is_free) {
  const std::int8_t v = g.at(c, r);
  return v == OccupancyGrid::kOccupied || (v == OccupancyGrid::kUnknown && !unknown_is_free);
}

TEST(Grid, RectanglesCoverExactlyTheBlockedPixels) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const OccupancyGrid g = randomGrid(seed, 17 + static_cast<int>(seed % 5), 13 + static_cast<int>(seed % 7));
    for (bool unknown_is_free : {false, true}) {
      const auto rects = gridObstacleRects(g, unknown_is_free);
      // Rasterise the rectangles back: every pixel centre is covered by exactly the blocked pixels,
      // and by at most one rectangle (they are disjoint).
      for (int r = 0; r < g.height; ++r) {
        for (int c = 0; c < g.width; ++c) {
          const Vec2 centre = g.pixelRect(c, r).center();
          int covering = 0;
          for (const Rect& rc : rects) covering += rc.containsStrict(centre) ? 1 : 0;
          ASSERT_EQ(covering, blockedPixel(g, c, r, unknown_is_free) ? 1 : 0) << "seed " << seed << " pixel " << c << "," << r;
        }
      }
      // Each rectangle is a whole number of pixels.
      for (const Rect& rc : rects) {
        const double cols = rc.width() / g.resolution;
        const double rows = rc.height() / g.resolution;
        EXPECT_NEAR(cols, std::round(cols), 1e-9);
        EXPECT_NEAR(rows, std::round(rows), 1e-9);
      }
    }
  }
}

TEST(Grid, RunsMergeAcrossRows) {
  OccupancyGrid g = freeGrid(6, 4, 0.5);
  for (int r = 0; r < 4; ++r) {
    for (int c = 1; c < 4; ++c) g.cells[static_cast<std::size_t>(r * 6 + c)] = OccupancyGrid::kOccupied;
  }
  const auto rects = gridObstacleRects(g);
  ASSERT_EQ(rects.size(), 1U);
  EXPECT_EQ(rects[0], Rect(0.5, 0.0, 2.0, 2.0));
}

/// Brute-force distance from p to the union of the blocked pixels: every pixel's square.
double bruteDistance(const OccupancyGrid& g, const Vec2& p, bool unknown_is_free) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      if (blockedPixel(g, c, r, unknown_is_free)) best = std::min(best, pointRectDistance(p, g.pixelRect(c, r)));
    }
  }
  return best;
}

TEST(Grid, DiscCheckIsTheEuclideanInflation) {
  // The exact disc-vs-rectangle check against the merged rectangles equals thresholding a
  // brute-force Euclidean distance transform of the grid (over every pixel's square) at the
  // robot radius: the inflated obstacles have round corners. Checked at every pixel centre, at
  // random points, and for segments (against the brute-force segment-to-pixel distance).
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const OccupancyGrid g = randomGrid(100 + seed, 20, 16);
    const auto rects = gridObstacleRects(g);
    for (double radius : {0.0, 0.13, 0.27, 0.41}) {
      const Rect ext = g.extent();
      CollisionChecker cc(rects, radius, ext.inflated(1.0), seed % 2 == 0 ? 0 : CollisionChecker::kFclMinObstacles);
      for (int r = 0; r < g.height; ++r) {
        for (int c = 0; c < g.width; ++c) {
          const Vec2 p = g.pixelRect(c, r).center();
          ASSERT_EQ(cc.pointValid(p), bruteDistance(g, p, false) > radius) << "seed " << seed << " r " << radius << " pixel " << c << "," << r;
        }
      }
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> ux(ext.xmin, ext.xmax);
      std::uniform_real_distribution<double> uy(ext.ymin, ext.ymax);
      for (int k = 0; k < 300; ++k) {
        const Vec2 a(ux(rng), uy(rng));
        const Vec2 b = a + Vec2(std::uniform_real_distribution<double>(-0.5, 0.5)(rng),
                                std::uniform_real_distribution<double>(-0.5, 0.5)(rng));
        EXPECT_EQ(cc.pointValid(a), bruteDistance(g, a, false) > radius);
        double brute = std::numeric_limits<double>::infinity();
        for (int r = 0; r < g.height; ++r) {
          for (int c = 0; c < g.width; ++c) {
            if (blockedPixel(g, c, r, false)) brute = std::min(brute, segmentRectDistance(a, b, g.pixelRect(c, r)));
          }
        }
        EXPECT_NEAR(cc.segmentDistance(a, b), brute, 1e-12);
      }
    }
  }
}

TEST(Grid, InflatedCornersAreRound) {
  // One occupied pixel [0, 1]^2; a point diagonally off its corner at 0.8 r along each axis is
  // 1.13 r away: free for the disc check, though inside the square-inflated pixel.
  OccupancyGrid g = freeGrid(3, 3, 1.0);
  g.cells[4] = OccupancyGrid::kOccupied;
  const double r = 0.5;
  CollisionChecker cc(gridObstacleRects(g), r, g.extent());
  const Vec2 corner(2.0, 2.0);
  EXPECT_TRUE(cc.pointValid(corner + Vec2(0.8 * r, 0.8 * r)));
  EXPECT_TRUE(Rect(1, 1, 2, 2).inflated(r).contains(corner + Vec2(0.8 * r, 0.8 * r)));
  EXPECT_FALSE(cc.pointValid(corner + Vec2(0.6 * r, 0.6 * r)));
}

TEST(Grid, FromOccupancyThresholds) {
  const std::vector<int> v = {-1, 0, 19, 20, 50, 65, 66, 100};
  const OccupancyGrid g = OccupancyGrid::fromOccupancy(v, 8, 1, 0.05, Vec2(0, 0), 0.65, 0.196);
  const std::vector<std::int8_t> want = {-1, 0, 0, -1, -1, -1, 100, 100};
  EXPECT_EQ(g.cells, want);
  EXPECT_THROW(OccupancyGrid::fromOccupancy({0, 101}, 2, 1, 0.05, Vec2(0, 0)), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid::fromOccupancy({0, 0}, 3, 1, 0.05, Vec2(0, 0)), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid::fromOccupancy({0, 0}, 2, 1, 0.05, Vec2(0, 0), 0.2, 0.3), std::invalid_argument);
}

class GridFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ltlplan_grid_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream out(path(name), std::ios::binary);
    out << text;
  }
  /// A binary PGM (P5) of `rows` (top row first).
  void writePgm(const std::string& name, const std::vector<std::vector<int>>& rows) const {
    std::string s = "P5\n# test\n" + std::to_string(rows[0].size()) + " " + std::to_string(rows.size()) + "\n255\n";
    for (const auto& r : rows) {
      for (int v : r) s.push_back(static_cast<char>(v));
    }
    write(name, s);
  }
  std::string errorOf(const std::string& yaml) const {
    try {
      readGrid(path(yaml));
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(GridFiles, ReadsTrinaryPgmFlipped) {
  // 254 free, 0 occupied, 205 unknown (map_saver's colours).
  writePgm("m.pgm", {{0, 254, 205}, {254, 254, 254}});
  write("m.yaml", "image: m.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = readGrid(path("m.yaml"));
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_EQ(g.extent(), Rect(1.0, -2.0, 2.5, -1.0));
  // The image's top row is the grid's row 1.
  EXPECT_EQ(g.at(0, 1), OccupancyGrid::kOccupied);
  EXPECT_EQ(g.at(1, 1), OccupancyGrid::kFree);
  EXPECT_EQ(g.at(2, 1), OccupancyGrid::kUnknown);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(g.at(c, 0), OccupancyGrid::kFree);
}

TEST_F(GridFiles, NegateScaleAndRaw) {
  writePgm("m.pgm", {{0, 255, 128, 60}});
  write("neg.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n");
  OccupancyGrid g = readGrid(path("neg.yaml"));
  EXPECT_EQ(g.cells, (std::vector<std::int8_t>{0, 100, -1, -1}));
  write("raw.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\n");
  g = readGrid(path("raw.yaml"));  // raw: the value is the occupancy in percent; > 100 unknown
  EXPECT_EQ(g.cells, (std::vector<std::int8_t>{0, -1, -1, -1}));
  write("raw2.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: raw\noccupied_thresh: 0.5\nfree_thresh: 0.1\n");
  g = readGrid(path("raw2.yaml"));
  EXPECT_EQ(g.cells, (std::vector<std::int8_t>{0, -1, -1, 100}));
  write("scale.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n");
  g = readGrid(path("scale.yaml"));
  EXPECT_EQ(g.cells, (std::vector<std::int8_t>{100, 0, -1, 100}));
}

TEST_F(GridFiles, PngWithAlpha) {
  // Grey + alpha: in scale mode a transparent pixel is unknown; trinary averages the opacity in.
  const unsigned char px[] = {255, 255, 255, 0, 0, 255, 0, 0};
  ASSERT_NE(stbi_write_png(path("m.png").c_str(), 4, 1, 2, px, 8), 0);
  write("scale.yaml", "image: m.png\nresolution: 0.1\norigin: [0, 0, 0]\nmode: scale\n");
  EXPECT_EQ(readGrid(path("scale.yaml")).cells, (std::vector<std::int8_t>{0, -1, 100, -1}));
  write("tri.yaml", "image: m.png\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(readGrid(path("tri.yaml")).cells, (std::vector<std::int8_t>{0, -1, -1, 100}));
}

TEST_F(GridFiles, BadInputNamesTheField) {
  writePgm("m.pgm", {{0, 254}});
  write("noimg.yaml", "image: missing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  try {  // a file the map names that cannot be read is an I/O error, not bad input
    readGrid(path("noimg.yaml"));
    ADD_FAILURE() << "no error for a missing image";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.image: cannot read"), std::string::npos) << e.what();
  }
  write("thr.yaml", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.2\nfree_thresh: 0.5\n");
  EXPECT_NE(errorOf("thr.yaml").find("grid.free_thresh"), std::string::npos) << errorOf("thr.yaml");
  write("thr2.yaml", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n");
  EXPECT_NE(errorOf("thr2.yaml").find("grid.occupied_thresh"), std::string::npos);
  write("mode.yaml", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: trinery\n");
  EXPECT_NE(errorOf("mode.yaml").find("grid.mode: is 'trinery'"), std::string::npos) << errorOf("mode.yaml");
  write("yaw.yaml", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0.3]\n");
  EXPECT_NE(errorOf("yaw.yaml").find("grid.origin[2]"), std::string::npos);
  write("res.yaml", "image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n");
  EXPECT_NE(errorOf("res.yaml").find("grid.resolution"), std::string::npos);
  write("key.yaml", "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegat: 1\n");
  EXPECT_NE(errorOf("key.yaml").find("did you mean 'negate'"), std::string::npos) << errorOf("key.yaml");
  write("bad.pgm", "P5\n2 1\n255\n");  // truncated pixels
  write("trunc.yaml", "image: bad.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_NE(errorOf("trunc.yaml").find("is cut short"), std::string::npos) << errorOf("trunc.yaml");
  write("ascii.pgm", "P2\n2 1\n255\n0 254\n");
  write("ascii.yaml", "image: ascii.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  EXPECT_NE(errorOf("ascii.yaml").find("grid.image: cannot decode"), std::string::npos) << errorOf("ascii.yaml");
  write("syntax.yaml", "image: [m.pgm\n");
  EXPECT_NE(errorOf("syntax.yaml").find("invalid YAML"), std::string::npos);
  EXPECT_THROW(readGrid(path("nothere.yaml")), IoError);
}

/// Rooms and corridors: a 60 x 40 grid at 0.1 m, walls with doors, noise pixels, unknown space.
std::vector<std::vector<int>> roomsImage() {
  const int w = 60;
  const int h = 40;
  std::vector<std::vector<int>> img(static_cast<std::size_t>(h), std::vector<int>(static_cast<std::size_t>(w), 254));
  auto set = [&](int x, int y, int v) { img[static_cast<std::size_t>(h - 1 - y)][static_cast<std::size_t>(x)] = v; };
  for (int x = 0; x < w; ++x) {
    set(x, 0, 0);
    set(x, h - 1, 0);
  }
  for (int y = 0; y < h; ++y) {
    set(0, y, 0);
    set(w - 1, y, 0);
    if (y < 14 || y > 19) set(30, y, 0);  // a wall with a door 0.6 m wide
  }
  for (int x = 30; x < w; ++x) {
    if (x < 40 || x > 45) set(x, 25, 0);  // a wall with a door
  }
  for (int y = 30; y < 39; ++y) {
    for (int x = 2; x < 12; ++x) set(x, y, 205);  // unknown space
  }
  set(15, 10, 0);  // noise pixels
  set(20, 30, 0);
  set(50, 10, 0);
  return img;
}

TEST_F(GridFiles, GridMapPlansWithEveryPlanner) {
  writePgm("rooms.pgm", roomsImage());
  write("rooms.yaml", "image: rooms.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
  write("map.json", R"({"schema_version": 1, "grid": "rooms.yaml", "start": [1.0, 1.0], "robot_radius": 0.15,
    "frame_id": "odom",
    "regions": [{"name": "a", "rect": [4.5, 0.5, 5.5, 1.5], "kind": "goal"},
                {"name": "b", "rect": [4.5, 3.0, 5.5, 3.8], "kind": "goal"},
                {"name": "hall", "rect": [1.6, 2.4, 2.6, 3.4], "kind": "unsafe"}]})");
  const auto m = std::make_shared<Map>(Map::fromFile(path("map.json")));
  EXPECT_EQ(m->workspace, Rect(0, 0, 6, 4));
  EXPECT_EQ(m->frame_id, "odom");
  EXPECT_EQ(m->regions[2].kind, "unsafe");
  ASSERT_GT(m->obstacles.size(), 8U);
  const auto d = Decomposition::build(m);
  // Every cell is free for the robot (the decomposition grows each rectangle by the radius).
  for (const Cell& c : d->cells()) EXPECT_TRUE(d->collision().pointValid(c.rect.center())) << c.rect.str();
  // F(a & F b) & G !hall.
  const Dfa dfa({"a", "b", "hall"}, {{}, {"a"}, {"b"}, {"hall"}}, 4, 0, {2},
                {{0, 1, 0, 3}, {1, 1, 2, 3}, {2, 2, 2, 3}, {3, 3, 3, 3}}, 3);
  for (const std::string& planner : samplingPlannerNames()) {
    PlanOptions o;
    o.planner = planner;
    o.seed = 2;
    testing::expectSolvedFreeAccepted(*d, dfa, plan(*d, dfa, o), planner);
  }
  // The same map from the grid in memory.
  json j = json::parse(readTextFile(path("map.json")));
  j.erase("grid");
  const Map again = mapFromJsonWithGrid(j, readGrid(path("rooms.yaml")));
  ASSERT_EQ(again.obstacles.size(), m->obstacles.size());
  for (std::size_t i = 0; i < again.obstacles.size(); ++i) EXPECT_EQ(again.obstacles[i].rect, m->obstacles[i].rect);
  // Unknown space opened up gives fewer obstacles.
  j["unknown_is_free"] = true;
  EXPECT_LT(mapFromJsonWithGrid(j, readGrid(path("rooms.yaml"))).obstacles.size(), m->obstacles.size());
  // The expanded map round-trips through JSON without the grid.
  const Map round = mapFromJson(mapToJson(*m));
  EXPECT_EQ(round.obstacles.size(), m->obstacles.size());
  EXPECT_EQ(round.frame_id, "odom");
  EXPECT_EQ(round.regions[0].kind, "goal");
}

TEST_F(GridFiles, MapFileErrors) {
  writePgm("m.pgm", {{254, 254, 254}, {254, 254, 254}});
  write("m.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\n");
  auto err = [&](const std::string& text) {
    write("map.json", text);
    try {
      Map::fromFile(path("map.json"));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err(R"({"schema_version": 1, "grid": "m.yaml", "start": [1, 1], "workspace": {"rect": [0, 0, 3, 2]}})")
                .find("workspace: is taken from the grid"),
            std::string::npos);
  write("nope_map.json", R"({"schema_version": 1, "grid": "nope.yaml", "start": [1, 1]})");
  EXPECT_THROW(Map::fromFile(path("nope_map.json")), IoError);
  EXPECT_NE(err(R"({"schema_version": 1, "workspace": {"rect": [0, 0, 3, 2]}, "start": [1, 1], "unknown_is_free": true})")
                .find("unknown_is_free"),
            std::string::npos);
  EXPECT_NE(err(R"({"schema_version": 1, "grid": "m.yaml", "start": [1, 1], "regions": [{"name": "a", "rect": [0, 0, 1, 1], "kind": 3}]})")
                .find("regions[0].kind"),
            std::string::npos);
  EXPECT_NE(err(R"({"schema_version": 1, "grid": "m.yaml", "start": [1, 1], "frame_id": ""})").find("frame_id"), std::string::npos);
  EXPECT_EQ(err(R"({"schema_version": 1, "grid": "m.yaml", "start": [1, 1]})"), "");
}

TEST(RegionBlocked, SweepAgreesWithPointSamples) {
  // regionFullyBlocked against a dense sample of points (blocks on a 0.5 grid, samples between).
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(0, 8);
  for (int trial = 0; trial < 300; ++trial) {
    const Rect area(1, 1, 3, 3);
    std::vector<Rect> blocks;
    const int n = 1 + trial % 6;
    for (int k = 0; k < n; ++k) {
      const double x0 = 0.5 * u(rng);
      const double y0 = 0.5 * u(rng);
      blocks.emplace_back(x0, y0, x0 + 0.5 * (1 + u(rng) % 4), y0 + 0.5 * (1 + u(rng) % 4));
    }
    bool all = true;
    for (double x = 1.125; x < 3; x += 0.25) {
      for (double y = 1.125; y < 3; y += 0.25) {
        bool cov = false;
        for (const Rect& b : blocks) cov = cov || b.containsStrict(Vec2(x, y));
        all = all && cov;
      }
    }
    EXPECT_EQ(regionFullyBlocked(area, blocks), all) << trial;
  }
}

}  // namespace
}  // namespace ltlplan
