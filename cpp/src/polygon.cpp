#include "ltlplan/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>

#include "ltlplan/json_util.hpp"

namespace ltlplan {

namespace {

using json_util::fail;

std::string pointStr(const Vec2& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%g, %g)", p.x(), p.y());
  return buf;
}

std::string numStr(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

/// Open runs of a slab sweep: y-intervals that continue into the next slab when unchanged.
class RunMerger {
 public:
  explicit RunMerger(std::vector<Rect>* out) : out_(out) {}
  /// The free (or covered) intervals of the slab [x0, x1], sorted and disjoint.
  void slab(double x0, double x1, const std::vector<std::pair<double, double>>& intervals) {
    next_.clear();
    std::size_t p = 0;
    for (const auto& [lo, hi] : intervals) {
      while (p < open_.size() && open_[p].lo < lo) close(open_[p++]);
      if (p < open_.size() && open_[p].lo == lo && open_[p].hi == hi && open_[p].x1 == x0) {
        Run r = open_[p++];
        r.x1 = x1;
        next_.push_back(r);
      } else {
        next_.push_back({lo, hi, x0, x1});
      }
    }
    while (p < open_.size()) close(open_[p++]);
    std::swap(open_, next_);
  }
  void finish() {
    for (const Run& r : open_) out_->emplace_back(r.x0, r.lo, r.x1, r.hi);
    open_.clear();
  }

 private:
  struct Run {
    double lo;
    double hi;
    double x0;
    double x1;
  };
  void close(const Run& r) { out_->emplace_back(r.x0, r.lo, r.x1, r.hi); }
  std::vector<Rect>* out_;
  std::vector<Run> open_;
  std::vector<Run> next_;
};

/// An edge of the outline after merging straight runs: from a to b, made of the given edges
/// first..first+count-1 (cyclically, numbers as given).
struct Edge {
  Vec2 a;
  Vec2 b;
  std::size_t first;
  std::size_t count;
  bool horizontal() const { return a.y() == b.y(); }
  double xmin() const { return std::min(a.x(), b.x()); }
  double xmax() const { return std::max(a.x(), b.x()); }
  double ymin() const { return std::min(a.y(), b.y()); }
  double ymax() const { return std::max(a.y(), b.y()); }
};

/// Direction of an axis-aligned edge: 0 +x, 1 +y, 2 -x, 3 -y.
int direction(const Vec2& a, const Vec2& b) {
  if (a.y() == b.y()) return b.x() > a.x() ? 0 : 2;
  return b.y() > a.y() ? 1 : 3;
}

/// The first point the two closed axis-aligned segments share, if any.
bool contact(const Edge& e, const Edge& f, Vec2* at) {
  if (e.xmin() > f.xmax() || f.xmin() > e.xmax() || e.ymin() > f.ymax() || f.ymin() > e.ymax()) return false;
  // Their bounding boxes meet, and each segment is its own bounding box (axis-aligned): the
  // segments meet in the boxes' intersection; its lower-left corner is a common point.
  *at = Vec2(std::max(e.xmin(), f.xmin()), std::max(e.ymin(), f.ymin()));
  return true;
}

/// The checks every polygon passes before its shape is looked at: at least 3 vertices, finite,
/// an explicit closing vertex dropped, at most kMaxPolygonVertices, no zero-length edge.
std::vector<Vec2> normalisedVertices(const std::vector<Vec2>& given, const std::string& field) {
  std::vector<Vec2> v = given;
  if (v.size() < 3) {
    fail(field, "needs at least 3 vertices [[x, y], ...], got " + std::to_string(v.size()));
  }
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k].x()) || !std::isfinite(v[k].y())) {
      fail(field + "[" + std::to_string(k) + "]", "must be finite");
    }
  }
  if (v.front() == v.back()) v.pop_back();  // an explicit closing vertex
  if (v.size() < 3) {
    fail(field, "needs at least 3 distinct vertices (the closing vertex, equal to the first, is dropped)");
  }
  if (v.size() > kMaxPolygonVertices) {
    fail(field, "has " + std::to_string(v.size()) + " vertices; at most " + std::to_string(kMaxPolygonVertices) +
                    " are supported (split the polygon into several)");
  }
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (v[k] == v[(k + 1) % n]) {
      fail(field, "vertices " + std::to_string(k) + " and " + std::to_string((k + 1) % n) + " are the same point " +
                      pointStr(v[k]) + " (a zero-length edge); remove one");
    }
  }
  return v;
}

/// The bounding box of a non-empty vertex list.
Rect boundsOf(const std::vector<Vec2>& v) {
  double x0 = v[0].x();
  double x1 = x0;
  double y0 = v[0].y();
  double y1 = y0;
  for (const Vec2& p : v) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  return Rect(x0, y0, x1, y1);
}

/// Reverses the vertices (clockwise given) if `reverse`, noting it, and sets the bounds.
template <class Out>
void orientAndBound(std::vector<Vec2>* v, bool reverse, Out* out) {
  if (reverse) {
    std::reverse(v->begin(), v->end());
    out->reversed = true;
  }
  out->bounds = boundsOf(*v);
}

/// Sorts the values and drops repeats.
void sortUnique(std::vector<double>* xs) {
  std::sort(xs->begin(), xs->end());
  xs->erase(std::unique(xs->begin(), xs->end()), xs->end());
}

}  // namespace

double shoelaceArea(const std::vector<Vec2>& v) {
  double twice = 0.0;
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % n];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

RectilinearPolygon rectilinearPolygon(const std::vector<Vec2>& given, const std::string& field) {
  std::vector<Vec2> v = normalisedVertices(given, field);
  const std::size_t n = v.size();
  auto edgeName = [n](std::size_t k) { return std::to_string(k % n); };
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& a = v[k];
    const Vec2& b = v[(k + 1) % n];
    if (a.x() != b.x() && a.y() != b.y()) {
      fail(field, "edge " + edgeName(k) + " from " + pointStr(a) + " to " + pointStr(b) +
                      " is slanted; rectilinearPolygon takes only polygons whose edges are all horizontal or "
                      "vertical (polygonCover takes slanted edges)");
    }
  }
  // Merge straight runs (a vertex in the middle of a straight edge) into one edge each.
  std::vector<int> dir(n);
  for (std::size_t k = 0; k < n; ++k) dir[k] = direction(v[k], v[(k + 1) % n]);
  std::size_t start = n;
  for (std::size_t k = 0; k < n; ++k) {
    if ((dir[k] - dir[(k + n - 1) % n] + 4) % 2 != 0) {  // a turn at vertex k
      start = k;
      break;
    }
  }
  if (start == n) {
    // No turn: every edge is on one line (it doubles back somewhere).
    std::size_t k = 0;
    while (dir[(k + 1) % n] == dir[k]) ++k;
    fail(field, "edges " + edgeName(k) + " and " + edgeName(k + 1) +
                    " overlap: the outline runs back along itself (all vertices lie on one line)");
  }
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < n;) {
    const std::size_t k = (start + i) % n;
    std::size_t count = 1;
    while (i + count < n && dir[(k + count) % n] == dir[k]) ++count;
    const std::size_t next = (k + count) % n;
    if ((dir[next] - dir[k] + 4) % 4 == 2) {
      fail(field, "edges " + edgeName(next + n - 1) + " and " + edgeName(next) + " overlap at " + pointStr(v[next]) +
                      ": the outline turns back along itself");
    }
    edges.push_back({v[k], v[(k + count) % n], k, count});
    i += count;
  }
  // No two edges that are not neighbours on the outline may meet; neighbours meet only at
  // their common vertex (they are perpendicular, and parallel edges are never neighbours).
  const std::size_t m = edges.size();
  // The given edge of merged edge e that holds p (for the message).
  auto givenEdge = [&](const Edge& e, const Vec2& p) {
    for (std::size_t c = 0; c < e.count; ++c) {
      const std::size_t k = (e.first + c) % n;
      const Vec2& a = v[k];
      const Vec2& b = v[(k + 1) % n];
      if (p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) && p.y() >= std::min(a.y(), b.y()) &&
          p.y() <= std::max(a.y(), b.y())) {
        return k;
      }
    }
    return e.first;
  };
  auto report = [&](std::size_t i, std::size_t j) {
    const Edge& e = edges[i];
    const Edge& f = edges[j];
    Vec2 at;
    contact(e, f, &at);
    std::size_t ke = givenEdge(e, at);
    std::size_t kf = givenEdge(f, at);
    if (ke > kf) std::swap(ke, kf);
    fail(field, "edges " + std::to_string(ke) + " and " + std::to_string(kf) +
                    (e.horizontal() == f.horizontal() ? " overlap at " : " cross at ") + pointStr(at) +
                    ": the outline of a polygon must not cross or touch itself");
  };
  // Parallel edges on one line, in order along it: each must begin after the ones before end.
  for (const bool horizontal : {true, false}) {
    std::vector<std::size_t> ids;
    for (std::size_t i = 0; i < m; ++i) {
      if (edges[i].horizontal() == horizontal) ids.push_back(i);
    }
    auto line = [&](std::size_t i) { return horizontal ? edges[i].a.y() : edges[i].a.x(); };
    auto lo = [&](std::size_t i) { return horizontal ? edges[i].xmin() : edges[i].ymin(); };
    auto hi = [&](std::size_t i) { return horizontal ? edges[i].xmax() : edges[i].ymax(); };
    std::sort(ids.begin(), ids.end(), [&](std::size_t a, std::size_t b) {
      return line(a) != line(b) ? line(a) < line(b) : lo(a) < lo(b);
    });
    for (std::size_t k = 1, reach = ids.empty() ? 0 : ids[0]; k < ids.size(); ++k) {
      const std::size_t i = ids[k];
      if (line(i) == line(reach) && lo(i) <= hi(reach)) report(reach, i);
      if (line(i) != line(reach) || hi(i) > hi(reach)) reach = i;
    }
  }
  // Horizontal against vertical edges: a sweep in x over the horizontal edges, each active on
  // [xmin, xmax] (closed), keyed by y; a vertical edge meets those in its y range, of which
  // only its two neighbours may touch it (at its ends).
  {
    struct Event {
      double x;
      int kind;  // 0 a horizontal edge starts, 1 a vertical edge, 2 a horizontal edge ends
      std::size_t edge;
    };
    std::vector<Event> events;
    events.reserve(m + m / 2 + 1);
    for (std::size_t i = 0; i < m; ++i) {
      if (edges[i].horizontal()) {
        events.push_back({edges[i].xmin(), 0, i});
        events.push_back({edges[i].xmax(), 2, i});
      } else {
        events.push_back({edges[i].a.x(), 1, i});
      }
    }
    std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
      return a.x != b.x ? a.x < b.x : (a.kind != b.kind ? a.kind < b.kind : a.edge < b.edge);
    });
    std::multimap<double, std::size_t> active;
    std::vector<std::multimap<double, std::size_t>::iterator> at(m, active.end());
    for (const Event& ev : events) {
      const Edge& e = edges[ev.edge];
      if (ev.kind == 0) {
        at[ev.edge] = active.emplace(e.a.y(), ev.edge);
      } else if (ev.kind == 2) {
        active.erase(at[ev.edge]);
      } else {
        for (auto it = active.lower_bound(e.ymin()); it != active.end() && it->first <= e.ymax(); ++it) {
          const std::size_t h = it->second;
          if (h == (ev.edge + 1) % m || ev.edge == (h + 1) % m) continue;  // a neighbour, at an end
          report(h, ev.edge);
        }
      }
    }
  }
  RectilinearPolygon out;
  // Orientation without arithmetic (the shoelace sum can overflow): at the lowest, then
  // leftmost vertex (a corner), a counter-clockwise outline leaves along the bottom (+x).
  std::size_t low = 0;
  for (std::size_t k = 1; k < n; ++k) {
    if (v[k].y() < v[low].y() || (v[k].y() == v[low].y() && v[k].x() < v[low].x())) low = k;
  }
  orientAndBound(&v, dir[low] != 0, &out);
  // Pieces: sweep the slabs between consecutive vertex x's; a vertical line inside a slab
  // crosses the horizontal edges that span the slab, and the polygon is inside between the
  // first and second crossing, the third and fourth, ... (even-odd).
  struct Span {
    double x0;
    double x1;
    double y;
  };
  std::vector<Span> spans;
  std::vector<double> xs;
  for (const Edge& e : edges) {
    if (e.horizontal()) spans.push_back({e.xmin(), e.xmax(), e.a.y()});
    xs.push_back(e.a.x());
  }
  sortUnique(&xs);
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.x0 < b.x0; });
  // The y's of the spans covering the slab, kept sorted (no two are equal: they would overlap).
  std::vector<double> ys;
  std::vector<std::size_t> by_end(spans.size());
  for (std::size_t i = 0; i < by_end.size(); ++i) by_end[i] = i;
  std::sort(by_end.begin(), by_end.end(), [&](std::size_t a, std::size_t b) { return spans[a].x1 < spans[b].x1; });
  std::vector<std::pair<double, double>> inside;
  std::size_t next_span = 0;
  std::size_t next_end = 0;
  RunMerger runs(&out.pieces);
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double xa = xs[k];
    const double xb = xs[k + 1];
    // Spans ending at xa leave, spans starting at xa enter.
    for (; next_end < by_end.size() && spans[by_end[next_end]].x1 <= xa; ++next_end) {
      const auto it = std::lower_bound(ys.begin(), ys.end(), spans[by_end[next_end]].y);
      if (it != ys.end() && *it == spans[by_end[next_end]].y) ys.erase(it);
    }
    for (; next_span < spans.size() && spans[next_span].x0 <= xa; ++next_span) {
      ys.insert(std::lower_bound(ys.begin(), ys.end(), spans[next_span].y), spans[next_span].y);
    }
    if (ys.size() % 2 != 0) throw std::logic_error(field + ": odd number of crossings in a slab");
    inside.clear();
    for (std::size_t i = 0; i < ys.size(); i += 2) inside.emplace_back(ys[i], ys[i + 1]);
    runs.slab(xa, xb, inside);
  }
  runs.finish();
  out.vertices = std::move(v);
  return out;
}

std::vector<Rect> subtractRects(const Rect& area, const std::vector<Rect>& blocks) {
  std::vector<Rect> out;
  if (!(area.xmin < area.xmax) || !(area.ymin < area.ymax)) return out;
  std::vector<Rect> near;
  std::vector<double> xs = {area.xmin, area.xmax};
  for (const Rect& b : blocks) {
    if (!b.overlapsInterior(area)) continue;
    const Rect c = b.intersection(area);
    near.push_back(c);
    xs.push_back(c.xmin);
    xs.push_back(c.xmax);
  }
  sortUnique(&xs);
  std::sort(near.begin(), near.end(), [](const Rect& a, const Rect& b) { return a.xmin < b.xmin; });
  std::vector<std::pair<double, double>> ys;
  std::vector<std::pair<double, double>> free;
  std::vector<std::size_t> active;
  std::size_t next = 0;
  RunMerger runs(&out);
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double xa = xs[k];
    const double xb = xs[k + 1];
    while (next < near.size() && near[next].xmin <= xa) active.push_back(next++);
    active.erase(std::remove_if(active.begin(), active.end(), [&](std::size_t i) { return near[i].xmax <= xa; }),
                 active.end());
    ys.clear();
    for (std::size_t i : active) ys.emplace_back(near[i].ymin, near[i].ymax);
    std::sort(ys.begin(), ys.end());
    free.clear();
    double reached = area.ymin;
    for (const auto& [lo, hi] : ys) {
      if (lo > reached) free.emplace_back(reached, lo);
      reached = std::max(reached, hi);
    }
    if (reached < area.ymax) free.emplace_back(reached, area.ymax);
    runs.slab(xa, xb, free);
  }
  runs.finish();
  return out;
}

std::vector<Rect> erodeRects(const std::vector<Rect>& pieces, double depth) {
  std::vector<Rect> out;
  if (pieces.empty()) return out;
  if (pieces.size() == 1) {
    const Rect r = pieces[0].inflated(-depth);
    if (r.xmin < r.xmax && r.ymin < r.ymax) out.push_back(r);
    return out;
  }
  Rect box = pieces[0];
  for (const Rect& p : pieces) {
    box.xmin = std::min(box.xmin, p.xmin);
    box.ymin = std::min(box.ymin, p.ymin);
    box.xmax = std::max(box.xmax, p.xmax);
    box.ymax = std::max(box.ymax, p.ymax);
  }
  // The complement of the union within its box, grown by the square, cut out of the box
  // shrunk by the depth (the complement outside the box grown by the square is the box's band).
  std::vector<Rect> holes = subtractRects(box, pieces);
  for (Rect& h : holes) h = h.inflated(depth);
  return subtractRects(box.inflated(-depth), holes);
}

bool insidePieces(const std::vector<Rect>& pieces, const Vec2& p) {
  int closed = 0;
  for (const Rect& r : pieces) {
    if (r.containsStrict(p)) return true;
    if (r.contains(p) && ++closed >= 2) return true;
  }
  return false;
}

namespace {

/// Twice the signed area of the triangle a, b, c (positive when counter-clockwise).
double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// c lies in the bounding box of a, b (for a c collinear with them: on the segment).
bool inBox(const Vec2& a, const Vec2& b, const Vec2& c) {
  return c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) && c.y() >= std::min(a.y(), b.y()) &&
         c.y() <= std::max(a.y(), b.y());
}

/// Whether the closed segments ab and cd meet; *at gets a common point (approximate for a
/// proper crossing).
bool segmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, Vec2* at) {
  const double o1 = orient(a, b, c);
  const double o2 = orient(a, b, d);
  const double o3 = orient(c, d, a);
  const double o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    const double t = o3 / (o3 - o4);
    *at = a + t * (b - a);
    return true;
  }
  if (o1 == 0 && inBox(a, b, c)) return *at = c, true;
  if (o2 == 0 && inBox(a, b, d)) return *at = d, true;
  if (o3 == 0 && inBox(c, d, a)) return *at = a, true;
  if (o4 == 0 && inBox(c, d, b)) return *at = b, true;
  return false;
}

/// Refuse an outline (slanted edges allowed) that crosses, touches or overlaps itself: the
/// edges sorted by their smallest x, each tested against the later ones whose x range overlaps.
void checkSimple(const std::vector<Vec2>& v, const std::string& field) {
  const std::size_t n = v.size();
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  auto x0 = [&](std::size_t k) { return std::min(v[k].x(), v[(k + 1) % n].x()); };
  auto x1 = [&](std::size_t k) { return std::max(v[k].x(), v[(k + 1) % n].x()); };
  auto y0 = [&](std::size_t k) { return std::min(v[k].y(), v[(k + 1) % n].y()); };
  auto y1 = [&](std::size_t k) { return std::max(v[k].y(), v[(k + 1) % n].y()); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x0(a) < x0(b); });
  for (std::size_t p = 0; p < n; ++p) {
    const std::size_t i = order[p];
    const double reach = x1(i);
    for (std::size_t q = p + 1; q < n && x0(order[q]) <= reach; ++q) {
      const std::size_t j = order[q];
      if (y0(i) > y1(j) || y0(j) > y1(i)) continue;
      const std::size_t lo = std::min(i, j);
      const std::size_t hi = std::max(i, j);
      const bool neighbours = hi == lo + 1 || (lo == 0 && hi == n - 1);
      if (neighbours && n > 3) {
        // They share one vertex; they meet elsewhere only when the outline turns back there.
        const std::size_t first = (hi == lo + 1) ? lo : hi;  // the edge that ends at the shared vertex
        const Vec2& a = v[first];
        const Vec2& b = v[(first + 1) % n];
        const Vec2& c = v[(first + 2) % n];
        if (orient(a, b, c) == 0 && (b - a).dot(c - b) < 0) {
          fail(field, "edges " + std::to_string(first) + " and " + std::to_string((first + 1) % n) + " overlap at " +
                          pointStr(b) + ": the outline turns back along itself");
        }
        continue;
      }
      if (neighbours) continue;  // a triangle: its edges meet at their common vertices only (checked by the area)
      Vec2 at;
      if (segmentsMeet(v[lo], v[(lo + 1) % n], v[hi], v[(hi + 1) % n], &at)) {
        fail(field, "edges " + std::to_string(lo) + " and " + std::to_string(hi) + " cross or touch at " + pointStr(at) +
                        ": the outline of a polygon must not cross or touch itself");
      }
    }
  }
}

/// y of the non-vertical edge a-b at x (exact at its ends).
double edgeY(const Vec2& a, const Vec2& b, double x) {
  if (x == a.x()) return a.y();
  if (x == b.x()) return b.y();
  return a.y() + (b.y() - a.y()) * ((x - a.x()) / (b.x() - a.x()));
}

}  // namespace

PolygonCover polygonCover(const std::vector<Vec2>& given, double resolution, const std::string& field) {
  if (!std::isfinite(resolution) || !(resolution > 0.0)) {
    fail("polygon_resolution", "must be a finite number > 0 (metres; how far the rectangle covers of a polygon "
                               "with slanted edges may stray from it)");
  }
  std::vector<Vec2> v = normalisedVertices(given, field);
  const std::size_t n = v.size();
  bool slanted = false;
  for (std::size_t k = 0; k < n && !slanted; ++k) {
    slanted = v[k].x() != v[(k + 1) % n].x() && v[k].y() != v[(k + 1) % n].y();
  }
  PolygonCover out;
  if (!slanted) {
    RectilinearPolygon r = rectilinearPolygon(given, field);
    out.vertices = std::move(r.vertices);
    out.outer = r.pieces;
    out.inner = std::move(r.pieces);
    out.reversed = r.reversed;
    out.bounds = r.bounds;
    return out;
  }
  out.slanted = true;
  checkSimple(v, field);
  long double twice = 0.0L;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& a = v[k];
    const Vec2& b = v[(k + 1) % n];
    twice += static_cast<long double>(a.x()) * b.y() - static_cast<long double>(b.x()) * a.y();
  }
  if (!(twice != 0.0L) || !std::isfinite(static_cast<double>(twice))) {
    fail(field, "has no area (its vertices lie on one line, or the coordinates are too large)");
  }
  orientAndBound(&v, twice < 0.0L, &out);

  // Non-vertical edges, left end first, sorted by it; vertical edges lie on slab boundaries.
  struct SEdge {
    Vec2 a;
    Vec2 b;
    double slope;
  };
  std::vector<SEdge> edges;
  std::vector<double> xs;
  xs.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    Vec2 a = v[k];
    Vec2 b = v[(k + 1) % n];
    xs.push_back(a.x());
    if (a.x() == b.x()) continue;
    if (b.x() < a.x()) std::swap(a, b);
    edges.push_back({a, b, std::abs((b.y() - a.y()) / (b.x() - a.x()))});
  }
  sortUnique(&xs);
  std::sort(edges.begin(), edges.end(), [](const SEdge& p, const SEdge& q) { return p.a.x() < q.a.x(); });

  // First pass: the number of sub-slabs of each slab, and the guard on the work.
  std::vector<std::size_t> subs(xs.size(), 1);
  {
    std::vector<std::size_t> active;
    std::size_t next = 0;
    std::size_t work = 0;
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
      const double xa = xs[k];
      const double xb = xs[k + 1];
      active.erase(std::remove_if(active.begin(), active.end(), [&](std::size_t e) { return edges[e].b.x() <= xa; }),
                   active.end());
      while (next < edges.size() && edges[next].a.x() <= xa) active.push_back(next++);
      double steepest = 0.0;
      for (std::size_t e : active) steepest = std::max(steepest, edges[e].slope);
      const double want = std::ceil((xb - xa) * steepest / resolution);
      if (!(want < 1e12)) {
        fail(field, "at polygon_resolution " + numStr(resolution) +
                        " m the cover of this polygon would be too large; use a coarser polygon_resolution");
      }
      subs[k] = std::max<std::size_t>(1, static_cast<std::size_t>(want));
      work += subs[k] * std::max<std::size_t>(1, active.size() / 2);
      if (work > kMaxCoverRects) {
        fail(field, "at polygon_resolution " + numStr(resolution) + " m the covers of this polygon would take "
                        "more than " + std::to_string(kMaxCoverRects) +
                        " rectangles; use a coarser polygon_resolution (m) or fewer slanted edges");
      }
    }
  }
  // Second pass: the trapezoids of each sub-slab.
  RunMerger outer(&out.outer);
  RunMerger inner(&out.inner);
  std::vector<std::size_t> active;
  std::vector<std::pair<double, std::size_t>> sorted;
  std::vector<std::pair<double, double>> oiv;
  std::vector<std::pair<double, double>> iiv;
  std::size_t next = 0;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const double xa = xs[k];
    const double xb = xs[k + 1];
    active.erase(std::remove_if(active.begin(), active.end(), [&](std::size_t e) { return edges[e].b.x() <= xa; }),
                 active.end());
    while (next < edges.size() && edges[next].a.x() <= xa) active.push_back(next++);
    // No two edges cross inside the open slab: their order at its middle is their order throughout.
    const double xm = 0.5 * (xa + xb);
    sorted.clear();
    for (std::size_t e : active) sorted.emplace_back(edgeY(edges[e].a, edges[e].b, xm), e);
    std::sort(sorted.begin(), sorted.end());
    if (sorted.size() % 2 != 0) throw std::logic_error(field + ": odd number of crossings in a slab");
    const std::size_t m = subs[k];
    for (std::size_t s = 0; s < m; ++s) {
      const double sa = s == 0 ? xa : xa + (xb - xa) * (static_cast<double>(s) / static_cast<double>(m));
      const double sb = s + 1 == m ? xb : xa + (xb - xa) * (static_cast<double>(s + 1) / static_cast<double>(m));
      oiv.clear();
      iiv.clear();
      for (std::size_t i = 0; i < sorted.size(); i += 2) {
        const SEdge& lo = edges[sorted[i].second];
        const SEdge& hi = edges[sorted[i + 1].second];
        const double l0 = edgeY(lo.a, lo.b, sa);
        const double l1 = edgeY(lo.a, lo.b, sb);
        const double h0 = edgeY(hi.a, hi.b, sa);
        const double h1 = edgeY(hi.a, hi.b, sb);
        const double olo = std::min(l0, l1);
        const double ohi = std::max(h0, h1);
        if (!oiv.empty() && olo <= oiv.back().second) {
          oiv.back().second = std::max(oiv.back().second, ohi);
        } else {
          oiv.emplace_back(olo, ohi);
        }
        const double ilo = std::max(l0, l1);
        const double ihi = std::min(h0, h1);
        if (ilo < ihi) iiv.emplace_back(ilo, ihi);
      }
      outer.slab(sa, sb, oiv);
      inner.slab(sa, sb, iiv);
    }
  }
  outer.finish();
  inner.finish();
  out.vertices = std::move(v);
  return out;
}

}  // namespace ltlplan
