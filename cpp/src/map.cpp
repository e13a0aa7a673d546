#include "ltlplan/map.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "ltlplan/errors.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/json_util.hpp"
#include "ltlplan/polygon.hpp"

namespace ltlplan {

std::string toString(Direction d) {
  switch (d) {
    case Direction::PosX: return "+x";
    case Direction::NegX: return "-x";
    case Direction::PosY: return "+y";
    case Direction::NegY: return "-y";
  }
  return "?";
}

Direction directionFromString(const std::string& s) {
  if (s == "+x") return Direction::PosX;
  if (s == "-x") return Direction::NegX;
  if (s == "+y") return Direction::PosY;
  if (s == "-y") return Direction::NegY;
  throw std::invalid_argument("direction '" + s + "' is not one of \"+x\", \"-x\", \"+y\", \"-y\"");
}

Vec2 unitVector(Direction d) {
  switch (d) {
    case Direction::PosX: return {1.0, 0.0};
    case Direction::NegX: return {-1.0, 0.0};
    case Direction::PosY: return {0.0, 1.0};
    case Direction::NegY: return {0.0, -1.0};
  }
  return {0.0, 0.0};
}

std::string readTextFile(const std::string& path) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "cannot read file", errno != 0 ? std::strerror(errno) : "");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "cannot read file", "it is a directory");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError(path, "cannot read file", errno != 0 ? std::strerror(errno) : "read error");
  return s.str();
}

nlohmann::json parseJson(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::out_of_range& e) {
    // e.g. a number too large for a double
    std::string msg = e.what();
    const auto pos = msg.find(']');
    throw std::invalid_argument(what + ": invalid JSON (" + (pos == std::string::npos ? msg : msg.substr(pos + 2)) + ")");
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the error; turn it into line:column.
    std::size_t line = 1;
    std::size_t col = 1;
    const std::size_t stop = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    for (std::size_t i = 0; i < stop; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string msg = e.what();
    const auto pos = msg.find("parse error");
    if (pos != std::string::npos) msg = msg.substr(pos);
    throw std::invalid_argument(what + ": invalid JSON at line " + std::to_string(line) +
                                ", column " + std::to_string(col) + " (" + msg + ")");
  }
}

namespace {

/// A number as %g writes it.
std::string gstr(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

/// A proposition name: [a-z_][a-z0-9_]*.
bool isIdentifier(const std::string& s) {
  if (s.empty() || !((s[0] >= 'a' && s[0] <= 'z') || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

const std::set<std::string> kRegionKeys = {"name",   "rect",           "polygon",           "description",       "aliases",
                                           "target", "target_tolerance", "target_heading", "heading_tolerance",
                                           "kind"};
const std::set<std::string> kObstacleKeys = {"name", "type", "rect", "polygon"};
const std::set<std::string> kZoneKeys = {"name", "rect", "direction"};
const std::set<std::string> kWorkspaceKeys = {"rect"};
const std::set<std::string> kMapKeys = {"schema_version", "name", "note", "description",
                                        "workspace", "start", "regions", "obstacles",
                                        "robot_radius", "one_way", "tasks", "grid",
                                        "unknown_is_free", "frame_id", "polygon_resolution"};

}  // namespace

namespace {

/// Index of the first item whose name repeats an earlier item's, or npos (one sort, no set).
template <class T>
std::size_t firstDuplicateName(const std::vector<T>& items) {
  if (items.size() < 2) return std::string::npos;
  std::vector<std::size_t> order(items.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return items[a].name < items[b].name; });
  std::size_t first = std::string::npos;
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (items[order[k]].name == items[order[k - 1]].name) first = std::min(first, order[k]);
  }
  return first;
}

}  // namespace

bool regionFullyBlocked(const Rect& area, const std::vector<Rect>& blocks) {
  // Most regions meet no obstacle: answer that without allocating.
  if (std::none_of(blocks.begin(), blocks.end(), [&](const Rect& b) { return b.overlapsInterior(area); })) {
    return false;
  }
  return subtractRects(area, blocks).empty();
}

namespace {

Map readMap(const nlohmann::json& j, const std::string& base_dir, const OccupancyGrid* given_grid);

/// A polygon's vertices [[x, y], ...] (finite numbers; the geometry is checked by rectilinearPolygon).
std::vector<Vec2> readPolygon(const nlohmann::json& v, const std::string& field) {
  if (!v.is_array()) json_util::fail(field, "must be an array of vertices [[x, y], [x, y], ...]");
  std::vector<Vec2> out;
  out.reserve(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) out.push_back(json_util::getPoint(v[k], field + "[" + std::to_string(k) + "]"));
  return out;
}

}  // namespace

void Map::addPolygonObstacle(const std::string& obstacle_name, const std::vector<Vec2>& vertices, std::size_t index) {
  PolygonCover p = polygonCover(vertices, polygon_resolution, "obstacles[" + std::to_string(index) + "].polygon");
  ObstacleOutline outline;
  outline.name = obstacle_name;
  outline.vertices = std::move(p.vertices);
  outline.index = index;
  outline.reversed = p.reversed;
  outline.slanted = p.slanted;
  const int id = static_cast<int>(obstacle_outlines.size());
  obstacle_outlines.push_back(std::move(outline));
  obstacles.reserve(obstacles.size() + p.outer.size());
  for (std::size_t k = 0; k < p.outer.size(); ++k) {
    Obstacle ob;
    ob.name = obstacle_name;
    ob.shape = ObstacleShape::PolygonPiece;
    ob.rect = p.outer[k];
    ob.outline = id;
    ob.part = static_cast<int>(k);
    obstacles.push_back(std::move(ob));
  }
}

Map mapFromJson(const nlohmann::json& j, const std::string& base_dir) { return readMap(j, base_dir, nullptr); }

Map mapFromJsonWithGrid(const nlohmann::json& j, const OccupancyGrid& grid) {
  if (j.is_object() && j.contains("grid")) {
    json_util::fail("grid", "is given twice (as an array and in the map); remove the \"grid\" key");
  }
  return readMap(j, "", &grid);
}

namespace {

Map readMap(const nlohmann::json& j, const std::string& base_dir, const OccupancyGrid* given_grid) {
  using json_util::fail;
  namespace fs = std::filesystem;
  if (!j.is_object()) fail("map", "must be a JSON object");
  json_util::rejectUnknownKeys(j, kMapKeys, "map");
  Map m;
  if (!j.contains("schema_version")) {
    fail("schema_version", "is missing; add \"schema_version\": " + std::to_string(Map::kSchemaVersion));
  }
  const int version = json_util::getInt(j.at("schema_version"), "schema_version");
  if (version != Map::kSchemaVersion) {
    fail("schema_version", "is " + std::to_string(version) + " but this version of ltlplan reads " +
                               std::to_string(Map::kSchemaVersion));
  }
  if (j.contains("name")) m.name = json_util::getString(j.at("name"), "name");
  if (j.contains("frame_id")) {
    m.frame_id = json_util::getString(j.at("frame_id"), "frame_id");
    if (m.frame_id.empty()) fail("frame_id", "must not be empty (the default is \"map\")");
  }
  bool unknown_is_free = false;
  if (j.contains("unknown_is_free")) unknown_is_free = json_util::getBool(j.at("unknown_is_free"), "unknown_is_free");
  OccupancyGrid file_grid;
  const OccupancyGrid* grid = given_grid;
  if (j.contains("grid")) {
    fs::path p(json_util::getString(j.at("grid"), "grid"));
    if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
    file_grid = readGrid(p.string());
    grid = &file_grid;
  }
  if (grid == nullptr && j.contains("unknown_is_free")) {
    fail("unknown_is_free", "applies to grid maps only; add \"grid\" or remove it");
  }
  if (grid != nullptr) {
    grid->validate();
    if (j.contains("workspace")) {
      fail("workspace", "is taken from the grid's extent in a grid map; remove it");
    }
    m.workspace = grid->extent();
  } else {
    if (!j.contains("workspace")) fail("workspace", "is missing; add {\"rect\": [xmin, ymin, xmax, ymax]}");
  }
  if (grid == nullptr) {
    const auto& w = j.at("workspace");
    if (!w.is_object()) fail("workspace", "must be an object {\"rect\": [xmin, ymin, xmax, ymax]}");
    json_util::rejectUnknownKeys(w, kWorkspaceKeys, "workspace");
    if (!w.contains("rect")) fail("workspace.rect", "is missing");
    m.workspace = json_util::getRect(w.at("rect"), "workspace.rect");
  }
  if (!j.contains("start")) fail("start", "is missing; add \"start\": [x, y]");
  m.start = json_util::getPoint(j.at("start"), "start");
  if (j.contains("robot_radius")) {
    m.robot_radius = json_util::getDouble(j.at("robot_radius"), "robot_radius");
  }
  if (j.contains("polygon_resolution")) {
    m.polygon_resolution = json_util::getDouble(j.at("polygon_resolution"), "polygon_resolution");
    if (!std::isfinite(m.polygon_resolution) || !(m.polygon_resolution > 0.0)) {
      fail("polygon_resolution", "must be a finite number > 0 (metres; how far the rectangle covers of a polygon "
                                 "with slanted edges may stray from it; default " +
                                     gstr(kDefaultPolygonResolution) + ")");
    }
  }
  if (j.contains("regions")) {
    const auto& rs = j.at("regions");
    if (!rs.is_array()) fail("regions", "must be an array of {\"name\", \"rect\"} objects");
    m.regions.reserve(rs.size());
    for (std::size_t i = 0; i < rs.size(); ++i) {
      // Field names are only built for an error message.
      auto where = [i] { return "regions[" + std::to_string(i) + "]"; };
      const auto& r = rs[i];
      if (!r.is_object()) fail(where(), "must be an object with \"name\" and \"rect\"");
      json_util::rejectUnknownKeysLazy(r, kRegionKeys, where);
      Region reg;
      if (!r.contains("name")) fail(where() + ".name", "is missing");
      reg.name = json_util::getStringLazy(r.at("name"), [&] { return where() + ".name"; });
      if (r.contains("rect") && r.contains("polygon")) {
        fail(where(), "has both \"rect\" and \"polygon\"; give one of them");
      }
      if (r.contains("polygon")) {
        reg.polygon = readPolygon(r.at("polygon"), where() + ".polygon");
      } else {
        if (!r.contains("rect")) fail(where() + ".rect", "is missing (or give \"polygon\": [[x, y], ...])");
        reg.rect = json_util::getRectLazy(r.at("rect"), [&] { return where() + ".rect"; });
      }
      if (r.contains("description")) {
        reg.description = json_util::getStringLazy(r.at("description"), [&] { return where() + ".description"; });
      }
      if (r.contains("kind")) {
        reg.kind = json_util::getStringLazy(r.at("kind"), [&] { return where() + ".kind"; });
        if (reg.kind.empty()) fail(where() + ".kind", "must not be empty (leave it out instead)");
      }
      if (r.contains("aliases")) {
        const auto& al = r.at("aliases");
        if (!al.is_array()) fail(where() + ".aliases", "must be an array of strings");
        for (std::size_t k = 0; k < al.size(); ++k) {
          reg.aliases.push_back(
              json_util::getStringLazy(al[k], [&] { return where() + ".aliases[" + std::to_string(k) + "]"; }));
        }
      }
      if (r.contains("target")) {
        reg.target = json_util::getPoint(r.at("target"), where() + ".target");
      }
      if (r.contains("target_tolerance")) {
        reg.target_tolerance = json_util::getDouble(r.at("target_tolerance"), where() + ".target_tolerance");
      }
      if (r.contains("target_heading")) {
        reg.target_heading = json_util::getDouble(r.at("target_heading"), where() + ".target_heading");
      }
      if (r.contains("heading_tolerance")) {
        reg.heading_tolerance = json_util::getDouble(r.at("heading_tolerance"), where() + ".heading_tolerance");
      }
      m.regions.push_back(std::move(reg));
    }
  }
  if (j.contains("obstacles")) {
    const auto& os = j.at("obstacles");
    if (!os.is_array()) fail("obstacles", "must be an array of {\"rect\"} objects");
    m.obstacles.reserve(os.size());
    for (std::size_t i = 0; i < os.size(); ++i) {
      auto where = [i] { return "obstacles[" + std::to_string(i) + "]"; };
      const auto& o = os[i];
      if (!o.is_object()) fail(where(), "must be an object with \"rect\"");
      json_util::rejectUnknownKeysLazy(o, kObstacleKeys, where);
      Obstacle ob;
      ob.name = o.contains("name") ? json_util::getStringLazy(o.at("name"), [&] { return where() + ".name"; })
                                   : "obstacle_" + std::to_string(i);
      std::string type = "rect";
      if (o.contains("type")) type = json_util::getStringLazy(o.at("type"), [&] { return where() + ".type"; });
      if (type != "rect" && type != "polygon") {
        fail(where() + ".type", "is '" + type + "'; the supported types are \"rect\" and \"polygon\"");
      }
      if (o.contains("rect") && o.contains("polygon")) {
        fail(where(), "has both \"rect\" and \"polygon\"; give one of them");
      }
      if (type == "polygon" && !o.contains("polygon")) {
        fail(where() + ".polygon", "is missing (type \"polygon\" needs \"polygon\": [[x, y], ...])");
      }
      if (o.contains("polygon")) {
        if (type == "rect" && o.contains("type")) {
          fail(where() + ".type", "is \"rect\" but the obstacle gives \"polygon\"; use \"polygon\" or leave it out");
        }
        m.addPolygonObstacle(ob.name, readPolygon(o.at("polygon"), where() + ".polygon"), i);
        continue;
      }
      if (!o.contains("rect")) fail(where() + ".rect", "is missing (or give \"polygon\": [[x, y], ...])");
      ob.rect = json_util::getRectLazy(o.at("rect"), [&] { return where() + ".rect"; });
      m.obstacles.push_back(std::move(ob));
    }
  }
  if (grid != nullptr) {
    const std::vector<Rect> rects = gridObstacleRects(*grid, unknown_is_free);
    m.obstacles.reserve(m.obstacles.size() + rects.size());
    for (std::size_t i = 0; i < rects.size(); ++i) {
      Obstacle ob;
      ob.name = "grid_" + std::to_string(i);
      ob.rect = rects[i];
      m.obstacles.push_back(std::move(ob));
    }
  }
  if (j.contains("one_way")) {
    const auto& zs = j.at("one_way");
    if (!zs.is_array()) fail("one_way", "must be an array of {\"rect\", \"direction\"} objects");
    for (std::size_t i = 0; i < zs.size(); ++i) {
      auto where = [i] { return "one_way[" + std::to_string(i) + "]"; };
      const auto& z = zs[i];
      if (!z.is_object()) fail(where(), "must be an object with \"rect\" and \"direction\"");
      json_util::rejectUnknownKeysLazy(z, kZoneKeys, where);
      OneWayZone zone;
      zone.name = z.contains("name") ? json_util::getStringLazy(z.at("name"), [&] { return where() + ".name"; })
                                     : "one_way_" + std::to_string(i);
      if (!z.contains("rect")) fail(where() + ".rect", "is missing");
      zone.rect = json_util::getRectLazy(z.at("rect"), [&] { return where() + ".rect"; });
      if (!z.contains("direction")) fail(where() + ".direction", "is missing (\"+x\", \"-x\", \"+y\" or \"-y\")");
      const std::string d = json_util::getStringLazy(z.at("direction"), [&] { return where() + ".direction"; });
      try {
        zone.direction = directionFromString(d);
      } catch (const std::invalid_argument& e) {
        fail(where() + ".direction", e.what());
      }
      m.one_way.push_back(std::move(zone));
    }
  }
  if (j.contains("tasks")) {
    if (!j.at("tasks").is_object()) fail("tasks", "must be an object of named example tasks");
    m.tasks_json = j.at("tasks").dump();
  }
  m.validate();
  return m;
}

}  // namespace

Map Map::fromJsonText(const std::string& text, const std::string& base_dir) {
  return mapFromJson(parseJson(text, "map"), base_dir);
}

Map Map::fromFile(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return mapFromJson(parseJson(readTextFile(path), path), dir.empty() ? "." : dir);
}

std::string Map::toJsonText(int indent) const { return mapToJson(*this).dump(indent); }

nlohmann::json mapToJson(const Map& map) {
  using nlohmann::json;
  auto rect = [](const Rect& r) { return json::array({r.xmin, r.ymin, r.xmax, r.ymax}); };
  json j;
  j["schema_version"] = Map::kSchemaVersion;
  if (!map.name.empty()) j["name"] = map.name;
  j["workspace"] = {{"rect", rect(map.workspace)}};
  j["start"] = json::array({map.start.x(), map.start.y()});
  if (map.robot_radius != 0.0) j["robot_radius"] = map.robot_radius;
  if (map.frame_id != "map") j["frame_id"] = map.frame_id;
  if (map.polygon_resolution != kDefaultPolygonResolution) j["polygon_resolution"] = map.polygon_resolution;
  j["regions"] = json::array();
  auto polygon = [](const std::vector<Vec2>& vs) {
    json a = json::array();
    for (const Vec2& p : vs) a.push_back(json::array({p.x(), p.y()}));
    return a;
  };
  for (const auto& r : map.regions) {
    json jr = {{"name", r.name}};
    if (r.polygon.empty()) {
      jr["rect"] = rect(r.rect);
    } else {
      jr["polygon"] = polygon(r.polygon);
    }
    if (!r.description.empty()) jr["description"] = r.description;
    if (!r.aliases.empty()) jr["aliases"] = r.aliases;
    if (r.target) {
      jr["target"] = json::array({r.target->x(), r.target->y()});
      if (r.target_tolerance != Region::kDefaultTargetTolerance) jr["target_tolerance"] = r.target_tolerance;
    }
    if (r.target_heading) {
      jr["target_heading"] = *r.target_heading;
      if (r.heading_tolerance != Region::kDefaultHeadingTolerance) jr["heading_tolerance"] = r.heading_tolerance;
    }
    if (!r.kind.empty()) jr["kind"] = r.kind;
    j["regions"].push_back(jr);
  }
  j["obstacles"] = json::array();
  for (const auto& o : map.obstacles) {
    if (o.outline < 0) {
      j["obstacles"].push_back({{"name", o.name}, {"rect", rect(o.rect)}});
    } else if (o.part == 0) {  // a polygon obstacle once, as its outline
      const ObstacleOutline& out = map.obstacle_outlines.at(static_cast<std::size_t>(o.outline));
      j["obstacles"].push_back({{"name", out.name}, {"polygon", polygon(out.vertices)}});
    }
  }
  if (!map.one_way.empty()) {
    j["one_way"] = json::array();
    for (const auto& z : map.one_way) {
      j["one_way"].push_back(
          {{"name", z.name}, {"rect", rect(z.rect)}, {"direction", toString(z.direction)}});
    }
  }
  const nlohmann::json tasks = parseJson(map.tasks_json, "tasks");
  if (!tasks.empty()) j["tasks"] = tasks;
  return j;
}

void Map::validate() {
  using json_util::fail;
  warnings.clear();
  if (!workspace.isValid()) fail("workspace.rect", "must be finite with xmin < xmax and ymin < ymax");
  if (!std::isfinite(robot_radius) || robot_radius < 0.0) {
    fail("robot_radius", "must be a finite number >= 0 (metres)");
  }
  if (!std::isfinite(polygon_resolution) || !(polygon_resolution > 0.0)) {
    fail("polygon_resolution", "must be a finite number > 0 (metres)");
  }
  if (2.0 * robot_radius >= std::min(workspace.width(), workspace.height())) {
    fail("robot_radius", "is too large for the workspace: the robot does not fit");
  }
  if (!std::isfinite(start.x()) || !std::isfinite(start.y())) fail("start", "must be finite");
  if (!workspace.contains(start)) {
    fail("start", "(" + std::to_string(start.x()) + ", " + std::to_string(start.y()) +
                      ") is outside the workspace " + workspace.str());
  }
  if (!configurationBounds().contains(start)) {
    fail("start", "is closer than robot_radius to the workspace boundary; move it inwards");
  }
  const std::size_t region_dup = firstDuplicateName(regions);
  for (std::size_t i = 0; i < regions.size(); ++i) {
    auto where = [i] { return "regions[" + std::to_string(i) + "]"; };  // for error messages
    Region& r = regions[i];
    const std::string shape = r.polygon.empty() ? ".rect" : ".polygon";
    if (!isIdentifier(r.name)) {
      fail(where() + ".name", "'" + r.name +
                                "' is not a valid proposition name; use lowercase letters, digits "
                                "and '_', starting with a letter or '_' (e.g. \"g1\", \"blue_room\")");
    }
    if (r.name == "true" || r.name == "false") {
      fail(where() + ".name", "'" + r.name + "' is reserved in LTL; choose another name");
    }
    if (i == region_dup) fail(where() + ".name", "duplicate region name '" + r.name + "'");
    if (!r.polygon.empty()) {
      PolygonCover p = polygonCover(r.polygon, polygon_resolution, where() + ".polygon");
      r.polygon = std::move(p.vertices);
      r.rect = p.bounds;
      r.slanted = p.slanted;
      r.polygon_reversed = r.polygon_reversed || p.reversed;
      if (p.slanted) {
        if (p.inner.empty()) {
          fail(where() + ".polygon", "region '" + r.name + "' is too thin for polygon_resolution " +
                                         gstr(polygon_resolution) +
                                         " m: its inner cover (the rectangles surely inside it, where a visit is "
                                         "measured) is empty; use a finer polygon_resolution");
        }
        r.pieces = std::move(p.outer);
        r.inner_pieces = std::move(p.inner);
      } else {
        r.pieces = p.outer.size() > 1 ? std::move(p.outer) : std::vector<Rect>{};
        r.inner_pieces.clear();
      }
    } else {
      r.pieces.clear();
      r.inner_pieces.clear();
      r.slanted = false;
    }
    if (!r.rect.isValid()) fail(where() + ".rect", "must be finite with xmin < xmax and ymin < ymax");
    if (!workspace.containsRect(r.rect)) {
      fail(where() + shape, (r.polygon.empty() ? r.rect.str() : "the polygon (bounding box " + r.rect.str() + ")") +
                                " is outside the workspace " + workspace.str());
    }
  }
  // Obstacle i of the vector is obstacle `index` of the map file (polygons' pieces follow each
  // other under one number); names repeat only among the pieces of one polygon.
  std::vector<std::size_t> file_index(obstacles.size());
  std::vector<std::size_t> named;  // the first piece of each polygon and every rectangle
  {
    std::size_t next = 0;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const Obstacle& o = obstacles[i];
      if (o.outline >= 0 && static_cast<std::size_t>(o.outline) >= obstacle_outlines.size()) {
        fail("obstacles[" + std::to_string(i) + "]", "names an outline that does not exist");
      }
      if (o.outline >= 0 && o.part > 0 && i > 0 && obstacles[i - 1].outline == o.outline) {
        file_index[i] = file_index[i - 1];
        continue;
      }
      file_index[i] = o.outline >= 0 ? obstacle_outlines[static_cast<std::size_t>(o.outline)].index : next;
      next = file_index[i] + 1;
      named.push_back(i);
    }
  }
  std::size_t obstacle_dup = std::string::npos;
  {
    std::vector<std::size_t> order = named;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return obstacles[a].name < obstacles[b].name; });
    for (std::size_t k = 1; k < order.size(); ++k) {
      if (obstacles[order[k]].name == obstacles[order[k - 1]].name) obstacle_dup = std::min(obstacle_dup, order[k]);
    }
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const std::string shape = o.outline >= 0 ? ".polygon" : ".rect";
    auto where = [&] { return "obstacles[" + std::to_string(file_index[i]) + "]"; };
    if (i == obstacle_dup) {
      fail(where() + ".name", "duplicate obstacle name '" + o.name + "'");
    }
    if (!o.rect.isValid()) fail(where() + shape, "must be finite with xmin < xmax and ymin < ymax");
    if (!workspace.containsRect(o.rect)) {
      fail(where() + shape, (o.outline >= 0 ? "its piece " : "") + o.rect.str() + " is outside the workspace " +
                                workspace.str());
    }
    if (pointRectDistance(start, o.rect) <= robot_radius) {
      fail("start", o.rect.containsStrict(start) || robot_radius == 0.0
                        ? "is inside obstacle '" + o.name + "'; move the start into free space"
                        : "is within robot_radius of obstacle '" + o.name + "'; move it away");
    }
  }
  const std::vector<Rect> grown = inflatedObstacles();
  for (std::size_t i = 0; i < regions.size(); ++i) {
    auto where = [i] { return "regions[" + std::to_string(i) + "]"; };
    const Region& r = regions[i];
    if (!std::isfinite(r.target_tolerance) || !(r.target_tolerance > 0.0)) {
      fail(where() + ".target_tolerance", "must be a finite number > 0 (metres)");
    }
    if (!std::isfinite(r.heading_tolerance) || !(r.heading_tolerance > 0.0) || r.heading_tolerance > M_PI) {
      fail(where() + ".heading_tolerance", "must be a number in (0, pi] (radians)");
    }
    if (r.target_heading && !std::isfinite(*r.target_heading)) {
      fail(where() + ".target_heading", "must be a finite angle (radians)");
    }
    if (r.target_heading && !r.target) {
      fail(where() + ".target_heading", "needs a target point: add \"target\": [x, y] to region '" + r.name + "'");
    }
    if (!r.target) continue;
    const Vec2& t = *r.target;
    char at[96];
    std::snprintf(at, sizeof at, "(%g, %g)", t.x(), t.y());
    if (!std::isfinite(t.x()) || !std::isfinite(t.y())) fail(where() + ".target", "must be finite");
    const std::vector<Rect> cover = r.visitBase();
    if (std::none_of(cover.begin(), cover.end(), [&](const Rect& p) { return p.contains(t); })) {
      fail(where() + ".target",
           std::string(at) + " is outside the region '" + r.name + "' " +
               (r.polygon.empty() ? r.rect.str()
                : r.slanted       ? std::string("(a polygon with slanted edges: the target must lie in its inner "
                                                "cover, at most polygon_resolution inside its edges; move it inwards "
                                                "or use a finer polygon_resolution)")
                                  : std::string("(a polygon)")) +
               "; put the target inside its region");
    }
    if (!configurationBounds().contains(t)) {
      fail(where() + ".target", std::string(at) + " is closer than robot_radius to the workspace boundary: the " +
                                    "robot cannot reach it; move it inwards");
    }
    for (const Obstacle& o : obstacles) {
      // The cells keep the centre out of the obstacles grown by robot_radius into rectangles.
      if (o.rect.inflated(robot_radius).containsStrict(t)) {
        fail(where() + ".target", std::string(at) + (o.rect.containsStrict(t) || robot_radius == 0.0
                                                         ? " is inside obstacle '"
                                                         : " is within robot_radius of obstacle '") +
                                      o.name + "': the robot cannot reach it; move it into free space");
      }
    }
  }
  for (const Region& r : regions) {
    const std::vector<Rect> cover = r.cover();
    if (std::all_of(cover.begin(), cover.end(), [&](const Rect& p) { return regionFullyBlocked(p, grown); })) {
      warnings.push_back("region '" + r.name + "' is entirely covered by obstacles" +
                         (robot_radius > 0.0 ? " (grown by robot_radius)" : std::string()) +
                         "; no task can visit it");
    }
  }
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (regions[i].polygon_reversed) {
      warnings.push_back("regions[" + std::to_string(i) + "].polygon: the vertices of region '" + regions[i].name +
                         "' run clockwise; they were reversed to counter-clockwise");
    }
  }
  for (const ObstacleOutline& o : obstacle_outlines) {
    if (o.reversed) {
      warnings.push_back("obstacles[" + std::to_string(o.index) + "].polygon: the vertices of obstacle '" + o.name +
                         "' run clockwise; they were reversed to counter-clockwise");
    }
  }
  const std::size_t zone_dup = firstDuplicateName(one_way);
  for (std::size_t i = 0; i < one_way.size(); ++i) {
    auto where = [i] { return "one_way[" + std::to_string(i) + "]"; };
    if (i == zone_dup) {
      fail(where() + ".name", "duplicate one-way zone name '" + one_way[i].name + "'");
    }
    if (!one_way[i].rect.isValid()) fail(where() + ".rect", "must be finite with xmin < xmax and ymin < ymax");
    if (!workspace.containsRect(one_way[i].rect)) {
      fail(where() + ".rect", one_way[i].rect.str() + " is outside the workspace " + workspace.str());
    }
  }
}

int Map::regionIndex(const std::string& region_name) const {
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (regions[i].name == region_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> Map::regionNames() const {
  std::vector<std::string> out;
  out.reserve(regions.size());
  for (const auto& r : regions) out.push_back(r.name);
  return out;
}

std::vector<Rect> Map::inflatedObstacles() const {
  std::vector<Rect> out;
  out.reserve(obstacles.size());
  for (const auto& o : obstacles) out.push_back(o.rect.inflated(robot_radius));
  return out;
}

}  // namespace ltlplan
