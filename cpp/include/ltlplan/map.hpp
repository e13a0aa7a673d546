#pragma once
// The map model: workspace, start, named regions, obstacles, robot radius, one-way zones.

#include <optional>
#include <string>
#include <vector>

#include "ltlplan/geometry.hpp"
#include "ltlplan/grid.hpp"
#include "ltlplan/polygon.hpp"

namespace ltlplan {

/// A named area of the workspace; its name is an LTL proposition.
struct Region {
  std::string name;
  /// The region's rectangle; for a polygon region, the bounding box of its polygon.
  Rect rect;
  std::string description;
  std::vector<std::string> aliases;
  /// Optional point a visit must reach: the robot's centre within target_tolerance (m) of it.
  /// Planning uses the square of half-side target_tolerance / sqrt(2) around it (inside that
  /// disc). The target must lie in the region and be reachable for the robot's radius.
  std::optional<Vec2> target;
  double target_tolerance = kDefaultTargetTolerance;
  /// Optional heading (rad) the robot must have at the target (docking), within heading_tolerance
  /// (rad). Needs a target. Planning is geometric; the tracker turns in place at the target and
  /// verification checks the heading there.
  std::optional<double> target_heading;
  double heading_tolerance = kDefaultHeadingTolerance;
  static constexpr double kDefaultTargetTolerance = 0.1;
  static constexpr double kDefaultHeadingTolerance = 0.1;
  /// What the region is for: "goal", "unsafe", "zone", "start" or free text; empty when not
  /// given. Figures style regions by kind; planning does not read it.
  std::string kind;
  /// A polygon region's vertices, counter-clockwise (validate() checks them, drops a repeated
  /// closing vertex and reverses clockwise ones); empty for a rectangle region. Edges may be
  /// slanted (see `slanted`).
  std::vector<Vec2> polygon;
  /// A polygon region's cover by rectangles with disjoint interiors (filled by validate()):
  /// exact for a rectilinear polygon; for one with slanted edges its outer cover at
  /// Map::polygon_resolution (it holds the polygon; the labels use it, so the robot counts as
  /// possibly in the region wherever it may be). Empty for a rectangle region. Use cover().
  std::vector<Rect> pieces;
  /// For a polygon with slanted edges, its inner cover at Map::polygon_resolution (it lies in the
  /// polygon; visits are measured in it); empty otherwise. Use visitBase().
  std::vector<Rect> inner_pieces;
  /// The polygon has a slanted edge: `pieces` and `inner_pieces` differ by a band of width at
  /// most polygon_resolution along the slanted edges, where the region is three-valued.
  bool slanted = false;
  /// The polygon was given clockwise and validate() reversed it (a warning).
  bool polygon_reversed = false;
  /// The rectangles whose union is the region: `pieces`, or `rect` alone.
  std::vector<Rect> cover() const { return pieces.empty() ? std::vector<Rect>{rect} : pieces; }
  /// Where a visit is measured: the inner cover of a slanted polygon, else cover().
  std::vector<Rect> visitBase() const { return slanted ? inner_pieces : cover(); }
  /// A polygon that is not a single rectangle (a rectangle given as 4 vertices is one).
  bool isPolygon() const { return pieces.size() > 1 || slanted; }
};

/// Obstacle shapes: a rectangle, or a rectangle of a polygon obstacle's cover.
enum class ObstacleShape { Rectangle, PolygonPiece };

/// One rectangle of obstacle. A polygon obstacle of the map file becomes the rectangles of its
/// cover (`shape` PolygonPiece, all with the polygon's name, `outline` its index in
/// Map::obstacle_outlines), so every check against obstacles stays a disc-vs-rectangle check:
/// the exact cover of a rectilinear polygon, the outer cover (which holds the polygon, within
/// Map::polygon_resolution of it) of one with slanted edges.
struct Obstacle {
  std::string name;
  ObstacleShape shape = ObstacleShape::Rectangle;
  Rect rect;
  /// Index into Map::obstacle_outlines for a polygon's piece, else -1.
  int outline = -1;
  /// Number of the piece within its polygon (0, 1, ...), else -1.
  int part = -1;
};

/// A polygon obstacle as the map gives it (its pieces are in Map::obstacles).
struct ObstacleOutline {
  std::string name;
  /// Counter-clockwise vertices, without a repeated closing vertex.
  std::vector<Vec2> vertices;
  /// Position of the obstacle in the map file's "obstacles" (for messages: obstacles[i].polygon).
  std::size_t index = 0;
  /// The vertices were given clockwise and have been reversed (a warning).
  bool reversed = false;
  /// Some edge is slanted: the pieces are the outer cover at Map::polygon_resolution.
  bool slanted = false;
};

/// Direction of travel allowed inside a one-way zone.
enum class Direction { PosX, NegX, PosY, NegY };

std::string toString(Direction d);
Direction directionFromString(const std::string& s);  // "+x", "-x", "+y", "-y"
Vec2 unitVector(Direction d);

/// A rectangle in which motion against `direction` is not allowed: the cell graph loses the
/// edges that point against it and planners reject segments with a component against it.
struct OneWayZone {
  std::string name;
  Rect rect;
  Direction direction = Direction::PosX;
};

/// A validated map. Construct with fromJsonText or fromFile (or fill the fields and call validate()).
struct Map {
  static constexpr int kSchemaVersion = 1;

  std::string name;
  Rect workspace;
  Vec2 start = Vec2::Zero();
  double robot_radius = 0.0;
  /// Resolution (m) of the rectangle covers of polygons with slanted edges (polygonCover): the
  /// outer cover of an obstacle or region strays at most this far outside the polygon, the inner
  /// cover of a region at most this far inside. Rectilinear polygons are covered exactly.
  double polygon_resolution = kDefaultPolygonResolution;
  std::vector<Region> regions;
  std::vector<Obstacle> obstacles;
  /// The polygon obstacles' outlines (for figures and toJson); their pieces are in `obstacles`.
  std::vector<ObstacleOutline> obstacle_outlines;
  std::vector<OneWayZone> one_way;
  /// Example tasks shipped with the map, as the JSON text of their object
  /// ({"name": {"text": ..., "ltl": ...}}); not interpreted.
  std::string tasks_json = "{}";
  /// The coordinate frame of the map's coordinates, written into exported paths (ROS
  /// header.frame_id).
  std::string frame_id = "map";
  /// Non-fatal findings of validate(), e.g. a region entirely covered by obstacles.
  std::vector<std::string> warnings;

  /// Parse and validate map JSON text (docs/map_format.md). Throws std::invalid_argument
  /// naming the field and the fix (fromFile: IoError when the file cannot be read).
  /// `base_dir`: the directory relative "grid" paths are read from (fromFile: the map file's
  /// directory). A map with "grid" (a map_server YAML file) takes its workspace from the grid's
  /// extent and gets the grid's blocked pixels as obstacles (gridObstacleRects; unknown pixels
  /// are blocked unless "unknown_is_free" is true), after the obstacles it lists itself.
  static Map fromJsonText(const std::string& text, const std::string& base_dir = "");
  /// Read and validate a map file (see fromJsonText).
  static Map fromFile(const std::string& path);
  /// The map as JSON text (`indent` < 0: on one line), read back by fromJsonText.
  std::string toJsonText(int indent = -1) const;

  /// Check all fields; throws std::invalid_argument. Recomputes `warnings`, and the pieces of
  /// polygon regions.
  void validate();
  /// Append a polygon obstacle, number `index` of the map file's obstacles: validates
  /// `vertices` (polygonCover at polygon_resolution; messages name obstacles[index].polygon), records its
  /// outline and appends its pieces to `obstacles`. Call validate() after.
  void addPolygonObstacle(const std::string& obstacle_name, const std::vector<Vec2>& vertices, std::size_t index);

  /// Index of the region with this name, or -1.
  int regionIndex(const std::string& region_name) const;
  std::vector<std::string> regionNames() const;
  /// The free configuration space bounds: the workspace shrunk by robot_radius.
  Rect configurationBounds() const { return workspace.inflated(-robot_radius); }
  /// Obstacle rectangles grown by robot_radius (what the cell decomposition removes).
  std::vector<Rect> inflatedObstacles() const;
};

/// True when the rectangles `blocks` together cover all of `area` (up to measure zero).
bool regionFullyBlocked(const Rect& area, const std::vector<Rect>& blocks);

/// Read a whole file; throws IoError (ltlplan/errors.hpp) if it cannot be opened or read.
std::string readTextFile(const std::string& path);

}  // namespace ltlplan
