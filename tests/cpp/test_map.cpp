#include <gtest/gtest.h>

#include "ltlplan/map.hpp"
#include "ltlplan/json_formats.hpp"
#include "map_json_util.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

using nlohmann::json;

using testing::baseMap;
using testing::errorOf;

TEST(Map, LoadsPaperMap) {
  const auto m = testing::paperMap();
  EXPECT_EQ(m->regions.size(), 6U);
  EXPECT_EQ(m->obstacles.size(), 5U);
  EXPECT_EQ(m->regionIndex("us"), 5);
  EXPECT_EQ(m->regions[5].description, "unsafe zone");
  EXPECT_TRUE(nlohmann::json::parse(m->tasks_json).contains("sequential_with_safety"));
  EXPECT_TRUE(m->warnings.empty());
  // Round trip.
  const Map again = mapFromJson(mapToJson(*m));
  EXPECT_EQ(again.regionNames(), m->regionNames());
  EXPECT_EQ(again.obstacles[2].rect, m->obstacles[2].rect);
}

TEST(Map, ErrorsNameTheField) {
  json j = baseMap();
  j["regions"][0]["rect"] = {3, 2, 2, 3};
  EXPECT_NE(errorOf(j).find("regions[0].rect: xmin (3.000000) must be < xmax"), std::string::npos) << errorOf(j);

  j = baseMap();
  j["obstacles"][0]["rect"] = {5, 5, 5, 6};
  EXPECT_NE(errorOf(j).find("obstacles[0].rect"), std::string::npos);

  j = baseMap();
  j["regions"][0]["rect"] = {8, 8, 11, 9};
  EXPECT_NE(errorOf(j).find("outside the workspace"), std::string::npos);

  j = baseMap();
  j["start"] = {5.5, 5.5};
  EXPECT_NE(errorOf(j).find("start: is inside obstacle 'o'"), std::string::npos) << errorOf(j);

  j = baseMap();
  j["start"] = {11, 5};
  EXPECT_NE(errorOf(j).find("start: (11.000000, 5.000000) is outside the workspace"), std::string::npos);

  j = baseMap();
  j["obstacle"] = json::array();
  EXPECT_NE(errorOf(j).find("unknown key 'obstacle' (did you mean 'obstacles'?)"), std::string::npos) << errorOf(j);

  j = baseMap();
  j["regions"].push_back({{"name", "a"}, {"rect", {4, 4, 5, 5}}});
  EXPECT_NE(errorOf(j).find("duplicate region name 'a'"), std::string::npos);

  j = baseMap();
  j["regions"][0]["name"] = "Kitchen Area";
  EXPECT_NE(errorOf(j).find("not a valid proposition name"), std::string::npos);

  j = baseMap();
  j.erase("schema_version");
  EXPECT_NE(errorOf(j).find("schema_version: is missing"), std::string::npos);

  j = baseMap();
  j["workspace"]["rect"] = {0, 0, "ten", 10};
  EXPECT_NE(errorOf(j).find("workspace.rect[2]: must be a number, got string"), std::string::npos) << errorOf(j);

  j = baseMap();
  j["obstacles"][0] = {{"polygon", {{0, 0}, {1, 1}, {1, 0}, {0, 1}}}};
  EXPECT_NE(errorOf(j).find("obstacles[0].polygon: edges 0 and 2 cross or touch at (0.5, 0.5)"), std::string::npos)
      << errorOf(j);

  j = baseMap();
  j["robot_radius"] = -1;
  EXPECT_NE(errorOf(j).find("robot_radius"), std::string::npos);

  j = baseMap();
  j["robot_radius"] = 0.6;
  j["start"] = {0.5, 5};
  EXPECT_NE(errorOf(j).find("closer than robot_radius to the workspace boundary"), std::string::npos);
}

TEST(Map, InvalidJsonTextReportsLine) {
  try {
    Map::fromJsonText("{\n \"schema_version\": 1,\n \"workspace\": {\"rect\": [0, 0, 10, 10]\n}");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("invalid JSON at line"), std::string::npos) << e.what();
  }
}

TEST(Map, WarnsWhenARegionIsCovered) {
  json j = baseMap();
  j["obstacles"].push_back({{"name", "cover1"}, {"rect", {1.5, 1.5, 2.6, 3.5}}});
  j["obstacles"].push_back({{"name", "cover2"}, {"rect", {2.5, 1.8, 3.2, 3.1}}});
  const Map m = mapFromJson(j);
  ASSERT_EQ(m.warnings.size(), 1U);
  EXPECT_NE(m.warnings[0].find("region 'a' is entirely covered"), std::string::npos);

  json k = baseMap();
  k["obstacles"].push_back({{"name", "half"}, {"rect", {1.5, 1.5, 2.6, 3.5}}});
  EXPECT_TRUE(mapFromJson(k).warnings.empty());
}

TEST(Map, OneWayZonesParse) {
  json j = baseMap();
  j["one_way"] = json::array({{{"rect", {0, 4, 10, 5}}, {"direction", "+x"}}});
  const Map m = mapFromJson(j);
  ASSERT_EQ(m.one_way.size(), 1U);
  EXPECT_EQ(m.one_way[0].direction, Direction::PosX);
  j["one_way"][0]["direction"] = "east";
  EXPECT_NE(errorOf(j).find("one_way[0].direction"), std::string::npos);
}

}  // namespace
}  // namespace ltlplan

namespace ltlplan {
namespace {

// Found by the config fuzzer: nlohmann reports a number too large for a double as out_of_range,
// which must become the ordinary bad-input error.
TEST(Map, HugeNumbersAreBadInputNotACrash) {
  try {
    parseJson(R"({"map": 11111000000009951084489762988000000099510844E8976298894})", "config");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("number overflow"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ltlplan
