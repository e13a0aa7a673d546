#pragma once
// The map model: workspace, start, named regions, obstacles, robot radius, one-way zones.

#include <optional>
#include <string>
#include <vector>

#include "ltlplan/geometry.hpp"
#include "ltlplan/grid.hpp"

namespace ltlplan {

/// A named area of the workspace; its name is an LTL proposition.
struct Region {
  std::string name;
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
};

/// Obstacle shapes. Only rectangles are supported; the type field keeps the format open.
enum class ObstacleShape { Rectangle };

struct Obstacle {
  std::string name;
  ObstacleShape shape = ObstacleShape::Rectangle;
  Rect rect;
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
  std::vector<Region> regions;
  std::vector<Obstacle> obstacles;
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

  /// Check all fields; throws std::invalid_argument. Recomputes `warnings`.
  void validate();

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
