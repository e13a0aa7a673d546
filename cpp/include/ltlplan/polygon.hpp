#pragma once
// Simple polygons in the map format: validation, orientation, the exact cover of a rectilinear
// polygon (every edge horizontal or vertical) by disjoint rectangles, and the outer and inner
// covers of a polygon with slanted edges at a resolution.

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

/// The default resolution (m) of the rectangle covers of polygons with slanted edges.
constexpr double kDefaultPolygonResolution = 0.05;

/// The most rectangles (before merging) the covers of one polygon with slanted edges may take.
constexpr std::size_t kMaxCoverRects = 10000000;

/// A validated simple polygon, slanted edges allowed, and two covers by rectangles with disjoint
/// interiors: `outer` holds the polygon and `inner` lies in it. With h = `resolution`:
///   erosion(P, h) ⊆ inner ⊆ P ⊆ outer ⊆ dilation(P, h)
/// (erosion / dilation by the disc of radius h). For a rectilinear polygon both are its exact
/// cover (rectilinearPolygon's pieces) and `slanted` is false.
struct PolygonCover {
  std::vector<Vec2> vertices;
  std::vector<Rect> outer;
  std::vector<Rect> inner;
  bool reversed = false;
  bool slanted = false;
  Rect bounds;
};

/// Validate `vertices` as a simple polygon (slanted edges allowed) and cover it. Rules as for
/// rectilinearPolygon (which a polygon without slanted edges goes through unchanged), except that
/// edges may be slanted; the simplicity test of a polygon with slanted edges uses floating-point
/// orientation tests on a bucket grid of the edges (typically O(n), quadratic when all edges
/// crowd into a few buckets); its orientation is the sign of the shoelace area (a zero area is
/// refused). The covers: the polygon is cut into vertical slabs at its vertices' x and each slab
/// into equal sub-slabs no wider than h / |slope| of its steepest edge, so no edge rises more
/// than h across a sub-slab; a trapezoid between a lower edge L and an upper edge U of a
/// sub-slab gives the outer rectangle [min L, max U] and the inner one [max L, min U] (when not
/// empty); equal intervals of neighbouring sub-slabs are merged. Coordinates computed on slanted
/// edges are rounded to the nearest double (the containments hold up to that rounding). A
/// `resolution` that is not a finite number > 0 is refused naming polygon_resolution; a cover
/// that would take more than kMaxCoverRects rectangles before merging is refused (asking for a
/// coarser polygon_resolution).
PolygonCover polygonCover(const std::vector<Vec2>& vertices, double resolution, const std::string& field);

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
