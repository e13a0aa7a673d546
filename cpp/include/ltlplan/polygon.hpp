#pragma once
// Simple polygons in the map format: validation, orientation, and the exact cover of a
// rectilinear polygon (every edge horizontal or vertical) by disjoint rectangles.

#include <cstddef>
#include <string>
#include <vector>

#include "ltlplan/geometry.hpp"

namespace ltlplan {

/// A validated polygon: counter-clockwise vertices without a repeated closing vertex, and
/// rectangles with pairwise disjoint interiors whose union is the polygon (closed sets).
struct RectilinearPolygon {
  std::vector<Vec2> vertices;
  std::vector<Rect> pieces;
  /// The vertices were given clockwise and have been reversed.
  bool reversed = false;
  /// The axis-aligned bounding box of the vertices.
  Rect bounds;
};

/// The most vertices a polygon may have. The self-intersection test is a sweep, O(n log n); the
/// rectangle cover costs the number of slabs times the edges crossing them (quadratic for a
/// comb of long teeth of different lengths).
constexpr std::size_t kMaxPolygonVertices = 20000;

/// Validate `vertices` as a simple rectilinear polygon and cover it by rectangles. Rules, each
/// an std::invalid_argument naming `field` ("obstacles[3].polygon"): at least 3 vertices; finite
/// numbers; at most kMaxPolygonVertices; an explicit closing vertex (equal to the first) is
/// dropped; no two consecutive vertices equal; every edge horizontal or vertical (slanted edges
/// are refused, not approximated); the outline does not cross, touch or overlap itself ("edges 2
/// and 5 cross at (x, y)"; edges are numbered from 0, edge k runs from vertex k to vertex k+1).
/// Vertices in the middle of a straight run are kept in `vertices` but do not cut the pieces.
/// Clockwise vertices are reversed (`reversed` is then true).
RectilinearPolygon rectilinearPolygon(const std::vector<Vec2>& vertices, const std::string& field);

/// Signed area by the shoelace formula (positive for counter-clockwise vertices).
double shoelaceArea(const std::vector<Vec2>& vertices);

/// `area` minus the union of `blocks` (closed sets; the result's closure), as rectangles with
/// disjoint interiors: the map is swept in slabs between the blocks' x edges and equal free
/// intervals of neighbouring slabs are merged into one rectangle. Exact (no arithmetic on
/// coordinates: every output coordinate is one of the inputs').
std::vector<Rect> subtractRects(const Rect& area, const std::vector<Rect>& blocks);

/// The erosion of the union of `pieces` (rectangles with disjoint interiors) by the square of
/// half-side `depth`: the points p whose square [p - depth, p + depth]^2 lies in the union, as
/// rectangles with disjoint interiors. It lies inside the erosion by the disc of radius `depth`
/// (the square holds the disc) and equals it except near the reflex corners, where the disc's
/// erosion is rounded; for one rectangle it is that rectangle shrunk by `depth`.
std::vector<Rect> erodeRects(const std::vector<Rect>& pieces, double depth);

/// True when p lies in the union of `pieces` as a region: strictly inside one of them, or on
/// the shared edge of two (a seam inside the union). False on the union's outline.
bool insidePieces(const std::vector<Rect>& pieces, const Vec2& p);

}  // namespace ltlplan
