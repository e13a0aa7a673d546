#pragma once
// Rectangular cell decomposition of the free space, with labels and directed adjacency.

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ltlplan/collision.hpp"
#include "ltlplan/geometry.hpp"
#include "ltlplan/map.hpp"

namespace ltlplan {

/// A free rectangular cell; `labels` are the sorted indices of the regions covering it (the
/// robot's centre is inside them), `visits` those of the regions whose visit area covers it
/// (the centre is visit_depth inside, or at the region's target): a subset of `labels`.
struct Cell {
  int id = -1;
  Rect rect;
  std::vector<int> labels;
  std::vector<int> visits;
};

/// Side of the `from` cell on which the `to` cell lies.
enum class Side { Left, Right, Bottom, Top };
std::string toString(Side s);

/// Directed adjacency between two cells sharing an edge of positive length. The shared
/// interval ("portal") runs from `a` to `b`.
struct CellEdge {
  int from = -1;
  int to = -1;
  Side side = Side::Right;
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
  Vec2 midpoint() const { return 0.5 * (a + b); }
  double width() const { return (b - a).norm(); }
};

/// Where a segment passes through a cell: parameters t0 < t1 along a + t (b - a).
struct CellCrossing {
  int cell = -1;
  double t0 = 0.0;
  double t1 = 0.0;
};

/// Building a decomposition ran past DecompositionOptions::deadline.
class DeadlineExceeded : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DecompositionOptions {
  /// Merge neighbouring cells with equal labels into larger rectangles. `false` gives the
  /// paper's grid: every x and y edge of every obstacle, region and zone cuts the whole map.
  bool merge = true;
  /// Stop with DeadlineExceeded once this time has passed (checked between slabs of the
  /// sweep). Planning callers pass the deadline of the whole call, so that timeout_s covers the
  /// decomposition too. Default: none.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Size guard: a decomposition with more cells is refused (std::invalid_argument naming
  /// max_cells, with the cell count and the memory it would take); for the unmerged grid the
  /// count is known before anything is built. 0 = no limit.
  std::size_t max_cells = kDefaultMaxCells;
  /// Called now and then while building with the share done so far (0 to 1; the sweep is the
  /// first half, joining the cells the second), and with 1 at the end. May be empty.
  std::function<void(double)> progress;
  /// How far (m) inside a region the robot's centre must be for the region to count as visited;
  /// empty = the map's robot_radius (the robot's disc inside the region). A region whose
  /// rectangle shrunk by the depth is empty, or entirely blocked by obstacles, falls back to
  /// depth 0 (its centre inside the region); a region with a target is visited at its target
  /// (within target_tolerance) instead. Cells are split at the visit areas' edges.
  std::optional<double> visit_depth;
  static constexpr std::size_t kDefaultMaxCells = 4000000;
  /// Memory (bytes) a cell takes with its slab entry, adjacency and labels, for the guard's message.
  static constexpr std::size_t kBytesPerCell = 360;
};

/// Immutable once built, so every const method may be called from several threads at once. Always
/// held by a std::shared_ptr (build() is the only way to make one); objects that refer to it
/// (TransitionSystem, the stage problems) take a share of its ownership, so they may outlive the
/// caller's pointer. It shares the ownership of its Map.
class Decomposition : public std::enable_shared_from_this<Decomposition> {
 public:
  /// Decompose the free space of `map`. Obstacles are grown by the map's robot_radius into
  /// rectangles and the workspace is shrunk by it, so every cell is free for the robot's centre.
  static std::shared_ptr<const Decomposition> build(std::shared_ptr<const Map> map,
                                                    const DecompositionOptions& options = {});

  const Map& map() const { return *map_; }
  const std::shared_ptr<const Map>& mapPtr() const { return map_; }
  const DecompositionOptions& options() const { return options_; }

  int numCells() const { return static_cast<int>(cells_.size()); }
  const std::vector<Cell>& cells() const { return cells_; }
  const Cell& cell(int id) const { return cells_.at(static_cast<std::size_t>(id)); }
  const std::vector<CellEdge>& edges() const { return edges_; }
  /// Indices into edges() of the edges leaving `cell`, as a [begin, end) range.
  std::pair<int, int> outEdgeRange(int cell) const {
    return {out_offsets_[static_cast<std::size_t>(cell)],
            out_offsets_[static_cast<std::size_t>(cell) + 1]};
  }
  /// Index of the edge from -> to, or -1 if there is none.
  int findEdge(int from, int to) const;

  /// The free cell containing p (cells are half-open [min, max) except at the free-space
  /// boundary), or -1 if p is in an obstacle or outside the workspace.
  int locate(const Vec2& p) const;
  /// All cells whose closed rectangle meets the closed box, sorted by id, no duplicates.
  void cellsIntersecting(const Rect& box, std::vector<int>* out) const;
  /// Cells the segment passes through with positive length, ordered along it. Touching a cell
  /// only at a point does not count.
  std::vector<CellCrossing> traceSegment(const Vec2& a, const Vec2& b) const;
  /// The same into *out (cleared first); allocates nothing once *out has grown (motion checks).
  void traceSegment(const Vec2& a, const Vec2& b, std::vector<CellCrossing>* out) const;
  /// Cell sequence of a polyline, consecutive repeats removed; -1 marks a stretch outside
  /// every free cell.
  std::vector<int> tracePolyline(const std::vector<Vec2>& points) const;

  int startCell() const { return start_cell_; }
  /// Exact robot-vs-obstacle checks for this map (obstacles as given, the robot's radius).
  const CollisionChecker& collision() const { return *collision_; }
  double freeArea() const;
  std::vector<std::string> labelNames(int cell) const;
  /// Regions that no free cell carries (entirely covered by grown obstacles).
  std::vector<std::string> regionsWithoutCells() const;

  /// The visit area of region `region`: where the robot's centre counts as visiting it (the
  /// region shrunk by its visit depth, the square around its target, or the region itself).
  /// For a polygon region, the bounding box of its visit area (see visitPieces).
  const Rect& visitRect(int region) const { return visit_rects_.at(static_cast<std::size_t>(region)); }
  /// The visit area as rectangles with disjoint interiors (one for a rectangle region). For a
  /// polygon region with a visit depth: the polygon eroded by the square of half-side depth,
  /// inside its erosion by the disc (the robot's disc stays inside the region).
  const std::vector<Rect>& visitPieces(int region) const {
    return visit_pieces_.at(static_cast<std::size_t>(region));
  }
  /// The depth (m) a visit of region `region` reaches at least: visit_depth, 0 after the fallback
  /// for a small region, -1 for a region with a target (visited at its target).
  double visitDepth(int region) const { return visit_depths_.at(static_cast<std::size_t>(region)); }
  /// The visit_depth asked for (the map's robot_radius when the options leave it empty).
  double requestedVisitDepth() const;
  /// Regions whose visit fell back to depth 0, with the reason (one line each).
  const std::vector<std::string>& visitNotes() const { return visit_notes_; }
  /// Names of the regions visited in `cell` (its `visits`), then the names of the regions whose
  /// area contains the cell without visiting it, each followed by '?' (the three-valued letter
  /// that planning, the label trace and verification read).
  std::vector<std::string> visitLabelNames(int cell) const;
  /// True when some cell lies in a region without visiting it (a band between a region's edge
  /// and its visit area).
  bool hasVisitBands() const { return has_bands_; }

 private:
  struct SlabEntry {
    double ymin;
    double ymax;
    int cell;
  };
  Decomposition() = default;
  void computeVisitAreas();
  void computePolygonVisitArea(const Region& r, double depth, const Rect& cb, const std::vector<Rect>& grown);
  void buildMerged();
  void buildAdjacency();
  void finish();

  std::shared_ptr<const Map> map_;
  DecompositionOptions options_;
  std::vector<Cell> cells_;
  std::vector<CellEdge> edges_;
  std::vector<int> out_offsets_;
  // Slab index: slab k spans [xs_[k], xs_[k+1]]; its free cells are
  // slab_entries_[slab_offsets_[k] .. slab_offsets_[k+1]) sorted by ymin.
  std::vector<double> xs_;
  std::vector<int> slab_offsets_;
  std::vector<SlabEntry> slab_entries_;
  int start_cell_ = -1;
  std::unique_ptr<CollisionChecker> collision_;
  std::vector<Rect> visit_rects_;
  std::vector<std::vector<Rect>> visit_pieces_;
  std::vector<double> visit_depths_;
  std::vector<std::string> visit_notes_;
  bool has_bands_ = false;
};

}  // namespace ltlplan
