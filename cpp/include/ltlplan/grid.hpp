#pragma once
// Occupancy grids: the ROS map_server format (a YAML file and a PGM or PNG image) and the
// exact rectangle cover of a grid's blocked pixels.

#include <cstdint>
#include <string>
#include <vector>

#include "ltlplan/geometry.hpp"

namespace ltlplan {

/// A classified occupancy grid. Row 0 is the bottom row (y = origin.y), as in
/// nav_msgs/OccupancyGrid; the image of a map_server map is flipped when read.
struct OccupancyGrid {
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;
  static constexpr std::int8_t kUnknown = -1;

  int width = 0;
  int height = 0;
  double resolution = 0.0;  ///< metres per pixel
  Vec2 origin = Vec2::Zero();  ///< world position of the lower-left corner of pixel (0, 0)
  /// width * height values, row-major from the bottom row: kFree, kOccupied or kUnknown.
  std::vector<std::int8_t> cells;

  std::int8_t at(int col, int row) const {
    return cells[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
  /// The world rectangle the grid covers.
  Rect extent() const;
  /// World rectangle of pixel (col, row); neighbouring pixels share their coordinates exactly.
  Rect pixelRect(int col, int row) const;
  double x(int col) const { return origin.x() + col * resolution; }
  double y(int row) const { return origin.y() + row * resolution; }

  /// Check the size, resolution and values; throws std::invalid_argument naming the field.
  void validate() const;

  /// A grid from nav_msgs/OccupancyGrid values (row-major from the bottom row; -1 unknown,
  /// 0..100 occupancy in percent): a value above occupied_thresh * 100 is occupied, one below
  /// free_thresh * 100 is free, anything else unknown. Throws std::invalid_argument.
  static OccupancyGrid fromOccupancy(const std::vector<int>& values, int width, int height,
                                     double resolution, const Vec2& origin, double occupied_thresh = 0.65,
                                     double free_thresh = 0.196);
};

/// The parameters of a map_server YAML file.
struct GridYaml {
  std::string image;  ///< the image path as resolved (relative paths: next to the YAML file)
  double resolution = 0.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  ///< "trinary", "scale" or "raw"
};

/// A grid origin [x, y] or [x, y, yaw]: finite, yaw 0 (rotated grids are refused: cells and
/// obstacles are axis-aligned; rotate the image instead). Throws std::invalid_argument naming
/// `field` ("grid.origin").
Vec2 gridOrigin(const std::vector<double>& origin, const std::string& field);

/// Read a map_server YAML file (not the image). Throws std::invalid_argument naming the field
/// ("grid.resolution", ...); a yaw other than 0 is refused (rotate the image instead).
GridYaml readGridYaml(const std::string& path);

/// Classify the pixels of an image (8-bit, `channels` 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA,
/// rows from the top) the way map_server does, into a grid with row 0 at the bottom.
OccupancyGrid classifyImage(const unsigned char* pixels, int width, int height, int channels, const GridYaml& p);

/// Read a map_server YAML file and its image (PGM P5 or PNG, through stb_image).
OccupancyGrid readGrid(const std::string& yaml_path);

/// Blocked pixels (occupied, and unknown unless unknown_is_free) covered exactly by disjoint
/// rectangles: maximal runs of blocked pixels along each row, merged with the identical runs
/// of the rows above. The union of the rectangles is the union of the blocked pixels.
std::vector<Rect> gridObstacleRects(const OccupancyGrid& grid, bool unknown_is_free = false);

}  // namespace ltlplan
