#include "ltlplan/decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <map>
#include <tuple>

#include "ltlplan/polygon.hpp"

namespace ltlplan {

std::string toString(Side s) {
  switch (s) {
    case Side::Left: return "left";
    case Side::Right: return "right";
    case Side::Bottom: return "bottom";
    case Side::Top: return "top";
  }
  return "?";
}

namespace {

enum class ItemKind { Obstacle, Region, Zone, Visit };

struct Item {
  Rect rect;
  ItemKind kind;
  int index;
  int ix0;  // first slab covered
  int ix1;  // one past the last slab covered
};

// Label and zone sets are interned: an interval carries small ids, not vectors.
struct Interval {
  double ymin;
  double ymax;
  int blocked;  // 0 or 1 (an int, not a bool: no partial-register stores in the hot loop)
  int labels;
  int zones;
  int visits;
};

bool sameState(const Interval& a, const Interval& b) {
  return a.blocked == b.blocked && a.labels == b.labels && a.zones == b.zones && a.visits == b.visits;
}

class Interner {
 public:
  int id(const std::vector<int>& v) {
    const auto it = ids_.find(v);
    if (it != ids_.end()) return it->second;
    const int i = static_cast<int>(sets_.size());
    ids_.emplace(v, i);
    sets_.push_back(v);
    return i;
  }
  const std::vector<int>& set(int i) const { return sets_[static_cast<std::size_t>(i)]; }

 private:
  std::map<std::vector<int>, int> ids_;
  std::vector<std::vector<int>> sets_;
};

std::string sizeMessage(std::size_t cells, std::size_t limit, const std::string& what) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "max_cells: %s %zu cells (about %.1f GB); the limit is max_cells=%zu",
                what.c_str(), cells,
                static_cast<double>(cells) * static_cast<double>(DecompositionOptions::kBytesPerCell) / 1e9, limit);
  return buf;
}

void sortUnique(std::vector<double>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

int indexOf(const std::vector<double>& xs, double x) {
  return static_cast<int>(std::lower_bound(xs.begin(), xs.end(), x) - xs.begin());
}

void insertSorted(std::vector<int>* v, int x) { v->insert(std::lower_bound(v->begin(), v->end(), x), x); }

void eraseSorted(std::vector<int>* v, int x) {
  auto it = std::lower_bound(v->begin(), v->end(), x);
  if (it != v->end() && *it == x) v->erase(it);
}

Vec2 sideDirection(Side s) {
  switch (s) {
    case Side::Left: return {-1.0, 0.0};
    case Side::Right: return {1.0, 0.0};
    case Side::Bottom: return {0.0, -1.0};
    case Side::Top: return {0.0, 1.0};
  }
  return {0.0, 0.0};
}

}  // namespace

std::shared_ptr<const Decomposition> Decomposition::build(std::shared_ptr<const Map> map,
                                                          const DecompositionOptions& options) {
  if (!map) throw std::invalid_argument("decompose: map is null");
  std::shared_ptr<Decomposition> d(new Decomposition());
  d->map_ = std::move(map);
  d->options_ = options;
  d->computeVisitAreas();
  d->buildMerged();
  d->buildAdjacency();
  d->finish();
  if (d->options_.progress) d->options_.progress(1.0);
  return d;
}

double Decomposition::requestedVisitDepth() const {
  return options_.visit_depth ? *options_.visit_depth : map_->robot_radius;
}

void Decomposition::computeVisitAreas() {
  const Map& m = *map_;
  if (options_.visit_depth && (!std::isfinite(*options_.visit_depth) || *options_.visit_depth < 0.0)) {
    throw std::invalid_argument("visit_depth: must be a finite number >= 0 (metres; how far inside a region the "
                                "robot's centre must get to visit it), or null for the robot's radius");
  }
  const double depth = requestedVisitDepth();
  const Rect cb = m.configurationBounds();
  const std::vector<Rect> grown = m.inflatedObstacles();
  visit_rects_.clear();
  visit_pieces_.clear();
  visit_depths_.clear();
  visit_notes_.clear();
  for (const Region& r : m.regions) {
    if (r.isPolygon()) {
      computePolygonVisitArea(r, depth, cb, grown);
      continue;
    }
    if (r.target) {
      const double h = r.target_tolerance / std::sqrt(2.0);
      const Vec2& t = *r.target;
      visit_rects_.push_back(Rect(t.x() - h, t.y() - h, t.x() + h, t.y() + h).intersection(r.rect));
      visit_depths_.push_back(-1.0);
      continue;
    }
    if (depth == 0.0) {
      visit_rects_.push_back(r.rect);
      visit_depths_.push_back(0.0);
      continue;
    }
    const Rect shrunk = r.rect.inflated(-depth);
    std::string why;
    char buf[200];
    if (!(shrunk.xmin < shrunk.xmax) || !(shrunk.ymin < shrunk.ymax)) {
      std::snprintf(buf, sizeof buf, "it is %.3g x %.3g m, too small for visit_depth %.3g m", r.rect.width(),
                    r.rect.height(), depth);
      why = buf;
    } else if (!shrunk.overlapsInterior(cb) || regionFullyBlocked(shrunk.intersection(cb), grown)) {
      std::snprintf(buf, sizeof buf, "its part deeper than visit_depth %.3g m is blocked by obstacles", depth);
      why = buf;
    }
    if (why.empty()) {
      visit_rects_.push_back(shrunk);
      visit_depths_.push_back(depth);
    } else {
      visit_rects_.push_back(r.rect);
      visit_depths_.push_back(0.0);
      visit_notes_.push_back("region '" + r.name + "': " + why + "; a visit is the robot's centre inside it");
    }
  }
  for (std::size_t i = visit_pieces_.size(); i < visit_rects_.size(); ++i) visit_pieces_.push_back({visit_rects_[i]});
}

void Decomposition::computePolygonVisitArea(const Region& r, double depth, const Rect& cb,
                                            const std::vector<Rect>& grown) {
  // A rectangle region's entries above are pushed in order; catch up first.
  for (std::size_t i = visit_pieces_.size(); i < visit_rects_.size(); ++i) visit_pieces_.push_back({visit_rects_[i]});
  // A visit is measured in the polygon's exact cover, or in the inner cover of a polygon with
  // slanted edges (it lies in the polygon, so a visit there is a visit of the polygon).
  const std::vector<Rect> base = r.visitBase();
  std::vector<Rect> area;
  double got = 0.0;
  std::string why;
  if (r.target) {
    const double h = r.target_tolerance / std::sqrt(2.0);
    const Vec2& t = *r.target;
    const Rect square(t.x() - h, t.y() - h, t.x() + h, t.y() + h);
    for (const Rect& p : base) {
      if (p.overlapsInterior(square)) area.push_back(p.intersection(square));
    }
    got = -1.0;
  } else if (depth == 0.0) {
    area = base;
  } else {
    // The polygon eroded by the square of half-side depth: inside its erosion by the disc, so a
    // visit keeps the robot's disc of radius depth inside the region (conservative near the
    // polygon's reflex corners).
    area = erodeRects(base, depth);
    got = depth;
    char buf[200];
    if (area.empty()) {
      std::snprintf(buf, sizeof buf, "no part of the polygon is deeper than visit_depth %.3g m", depth);
      why = buf;
    } else {
      bool blocked = true;
      for (const Rect& a : area) {
        if (a.overlapsInterior(cb) && !regionFullyBlocked(a.intersection(cb), grown)) {
          blocked = false;
          break;
        }
      }
      if (blocked) {
        std::snprintf(buf, sizeof buf, "its part deeper than visit_depth %.3g m is blocked by obstacles", depth);
        why = buf;
      }
    }
    if (!why.empty()) {
      area = base;
      got = 0.0;
      visit_notes_.push_back("region '" + r.name + "': " + why + "; a visit is the robot's centre inside it");
    }
  }
  Rect box = area.empty() ? r.rect : area.front();
  for (const Rect& a : area) {
    box.xmin = std::min(box.xmin, a.xmin);
    box.ymin = std::min(box.ymin, a.ymin);
    box.xmax = std::max(box.xmax, a.xmax);
    box.ymax = std::max(box.ymax, a.ymax);
  }
  visit_rects_.push_back(box);
  visit_pieces_.push_back(std::move(area));
  visit_depths_.push_back(got);
}

void Decomposition::buildMerged() {
  const Map& m = *map_;
  const Rect cb = m.configurationBounds();
  const bool merge = options_.merge;

  std::vector<Item> items;
  items.reserve(m.obstacles.size() + 2 * m.regions.size() + m.one_way.size());
  auto add = [&](const Rect& r, ItemKind kind, int index) {
    if (!r.overlapsInterior(cb)) return;
    items.push_back({r.intersection(cb), kind, index, 0, 0});
  };
  for (std::size_t i = 0; i < m.obstacles.size(); ++i) {
    add(m.obstacles[i].rect.inflated(m.robot_radius), ItemKind::Obstacle, static_cast<int>(i));
  }
  // A polygon region is the rectangles of its cover (disjoint interiors: where two of them
  // meet, one item of the region ends and the next begins, so the label counts it once).
  for (std::size_t i = 0; i < m.regions.size(); ++i) {
    for (const Rect& p : m.regions[i].cover()) add(p, ItemKind::Region, static_cast<int>(i));
  }
  for (std::size_t i = 0; i < m.one_way.size(); ++i) add(m.one_way[i].rect, ItemKind::Zone, static_cast<int>(i));
  for (std::size_t i = 0; i < m.regions.size(); ++i) {
    for (const Rect& p : visit_pieces_[i]) add(p, ItemKind::Visit, static_cast<int>(i));
  }

  xs_.reserve(2 * items.size() + 2);
  xs_ = {cb.xmin, cb.xmax};
  for (const Item& it : items) {
    xs_.push_back(it.rect.xmin);
    xs_.push_back(it.rect.xmax);
  }
  sortUnique(&xs_);
  std::vector<double> global_ys;  // the grid cuts every slab at every y
  if (!merge) {
    global_ys = {cb.ymin, cb.ymax};
    for (const Item& it : items) {
      global_ys.push_back(it.rect.ymin);
      global_ys.push_back(it.rect.ymax);
    }
    sortUnique(&global_ys);
    const std::size_t grid = (xs_.size() - 1) * (global_ys.size() - 1);
    if (options_.max_cells > 0 && grid > options_.max_cells) {
      throw std::invalid_argument(sizeMessage(grid, options_.max_cells,
                                              "the unmerged grid (merge=false) would have up to " +
                                                  std::to_string(xs_.size() - 1) + " x " +
                                                  std::to_string(global_ys.size() - 1) + " =") +
                                  "; use merge=true (cells with equal labels merged) or raise max_cells");
    }
  }
  const int num_slabs = static_cast<int>(xs_.size()) - 1;
  const bool timed = options_.deadline != std::chrono::steady_clock::time_point::max();

  // Items starting / ending at each slab boundary, grouped by boundary (counting sort).
  const auto slots = static_cast<std::size_t>(num_slabs) + 2;
  std::vector<int> start_at(slots, 0);
  std::vector<int> end_at(slots, 0);
  for (Item& it : items) {
    it.ix0 = indexOf(xs_, it.rect.xmin);
    it.ix1 = indexOf(xs_, it.rect.xmax);
    ++start_at[static_cast<std::size_t>(it.ix0) + 1];
    ++end_at[static_cast<std::size_t>(it.ix1) + 1];
  }
  for (std::size_t k = 1; k < slots; ++k) {
    start_at[k] += start_at[k - 1];
    end_at[k] += end_at[k - 1];
  }
  std::vector<int> starts(items.size());
  std::vector<int> ends(items.size());
  {
    std::vector<int> fs(start_at.begin(), start_at.end() - 1);
    std::vector<int> fe(end_at.begin(), end_at.end() - 1);
    for (std::size_t i = 0; i < items.size(); ++i) {
      starts[static_cast<std::size_t>(fs[static_cast<std::size_t>(items[i].ix0)]++)] = static_cast<int>(i);
      ends[static_cast<std::size_t>(fe[static_cast<std::size_t>(items[i].ix1)]++)] = static_cast<int>(i);
    }
  }

  struct OpenCell {
    Interval iv;
    int cell;
  };
  std::vector<OpenCell> prev_open;
  std::vector<OpenCell> cur_open;
  slab_offsets_.reserve(static_cast<std::size_t>(num_slabs) + 1);
  slab_offsets_.assign(1, 0);
  cells_.reserve(2 * items.size() + 1);
  slab_entries_.reserve(4 * items.size() + 1);

  struct Event {
    double y;
    int kind;  // 0 = remove (at ymax), 1 = add (at ymin)
    int item;
  };
  // Events of the active items, kept sorted by (y, kind, item) as items enter and leave.
  std::vector<Event> events;
  auto eventLess = [](const Event& a, const Event& b) {
    return std::tie(a.y, a.kind, a.item) < std::tie(b.y, b.kind, b.item);
  };
  auto insertEvent = [&](const Event& e) { events.insert(std::upper_bound(events.begin(), events.end(), e, eventLess), e); };
  auto eraseEvent = [&](const Event& e) {
    const auto it = std::lower_bound(events.begin(), events.end(), e, eventLess);
    if (it != events.end() && it->item == e.item && it->kind == e.kind) events.erase(it);
  };
  Interner interner;
  Interner zone_interner;
  Interner visit_interner;
  const int empty_labels = interner.id({});
  const int empty_zones = zone_interner.id({});
  const int empty_visits = visit_interner.id({});
  std::vector<int> regions;  // regions / zones / visit areas covering the current interval, sorted
  std::vector<int> zones;
  std::vector<int> visits;
  std::vector<double> bps;
  std::vector<Interval> merged;

  for (int k = 0; k < num_slabs; ++k) {
    if (options_.progress && (k & 255) == 0) options_.progress(0.5 * k / num_slabs);
    if (timed && (k & 15) == 0 && std::chrono::steady_clock::now() > options_.deadline) {
      throw DeadlineExceeded("decomposition: the time budget (timeout_s) ran out after " + std::to_string(k) + " of " +
                             std::to_string(num_slabs) + " slabs (" + std::to_string(cells_.size()) + " cells so far)");
    }
    if (options_.max_cells > 0 && cells_.size() > options_.max_cells) {
      throw std::invalid_argument(sizeMessage(cells_.size(), options_.max_cells,
                                              "the decomposition reached more than") +
                                  " after " + std::to_string(k) + " of " + std::to_string(num_slabs) +
                                  " slabs; raise max_cells");
    }
    for (int n = end_at[static_cast<std::size_t>(k)]; n < end_at[static_cast<std::size_t>(k) + 1]; ++n) {
      const int id = ends[static_cast<std::size_t>(n)];
      const Item& it = items[static_cast<std::size_t>(id)];
      eraseEvent({it.rect.ymin, 1, id});
      eraseEvent({it.rect.ymax, 0, id});
    }
    for (int n = start_at[static_cast<std::size_t>(k)]; n < start_at[static_cast<std::size_t>(k) + 1]; ++n) {
      const int id = starts[static_cast<std::size_t>(n)];
      const Item& it = items[static_cast<std::size_t>(id)];
      insertEvent({it.rect.ymin, 1, id});
      insertEvent({it.rect.ymax, 0, id});
    }
    if (merge) {
      // Items are clipped to the bounds, so every event lies in [cb.ymin, cb.ymax].
      bps.clear();
      bps.push_back(cb.ymin);
      for (const Event& e : events) {
        if (e.y != bps.back()) bps.push_back(e.y);
      }
      if (bps.back() != cb.ymax) bps.push_back(cb.ymax);
    } else {
      bps = global_ys;
    }
    merged.clear();
    int blocked = 0;
    regions.clear();
    zones.clear();
    visits.clear();
    int label_id = empty_labels;
    int zone_id = empty_zones;
    int visit_id = empty_visits;
    std::size_t ev = 0;
    for (std::size_t j = 0; j + 1 < bps.size(); ++j) {
      bool labels_changed = false;
      bool zones_changed = false;
      bool visits_changed = false;
      while (ev < events.size() && events[ev].y <= bps[j]) {
        const Event& e = events[ev++];
        const Item& it = items[static_cast<std::size_t>(e.item)];
        const int delta = e.kind == 1 ? 1 : -1;
        switch (it.kind) {
          case ItemKind::Obstacle: blocked += delta; break;
          case ItemKind::Region:
            if (delta > 0) insertSorted(&regions, it.index); else eraseSorted(&regions, it.index);
            labels_changed = true;
            break;
          case ItemKind::Zone:
            if (delta > 0) insertSorted(&zones, it.index); else eraseSorted(&zones, it.index);
            zones_changed = true;
            break;
          case ItemKind::Visit:
            if (delta > 0) insertSorted(&visits, it.index); else eraseSorted(&visits, it.index);
            visits_changed = true;
            break;
        }
      }
      if (labels_changed) label_id = interner.id(regions);
      if (zones_changed) zone_id = zone_interner.id(zones);
      if (visits_changed) visit_id = visit_interner.id(visits);
      const Interval iv{bps[j], bps[j + 1], blocked > 0 ? 1 : 0, label_id, zone_id, visit_id};
      if (merge && !merged.empty() && sameState(merged.back(), iv) && merged.back().ymax == iv.ymin) {
        merged.back().ymax = iv.ymax;
      } else {
        merged.push_back(iv);
      }
    }
    cur_open.clear();
    std::size_t p = 0;
    for (const Interval& iv : merged) {
      if (iv.blocked) continue;
      int cell_id = -1;
      if (merge) {
        while (p < prev_open.size() && prev_open[p].iv.ymin < iv.ymin) ++p;
        if (p < prev_open.size() && prev_open[p].iv.ymin == iv.ymin &&
            prev_open[p].iv.ymax == iv.ymax && sameState(prev_open[p].iv, iv)) {
          cell_id = prev_open[p].cell;
          cells_[static_cast<std::size_t>(cell_id)].rect.xmax = xs_[static_cast<std::size_t>(k) + 1];
        }
      }
      if (cell_id < 0) {
        cell_id = static_cast<int>(cells_.size());
        Cell c;
        c.id = cell_id;
        c.rect = Rect(xs_[static_cast<std::size_t>(k)], iv.ymin, xs_[static_cast<std::size_t>(k) + 1], iv.ymax);
        c.labels = interner.set(iv.labels);
        c.visits = visit_interner.set(iv.visits);
        if (c.visits.size() != c.labels.size()) has_bands_ = true;
        cells_.push_back(std::move(c));
      }
      slab_entries_.push_back({iv.ymin, iv.ymax, cell_id});
      cur_open.push_back({iv, cell_id});
    }
    slab_offsets_.push_back(static_cast<int>(slab_entries_.size()));
    std::swap(prev_open, cur_open);
  }
}

void Decomposition::buildAdjacency() {
  // Read off the slab index: two cells are adjacent across x = xs_[k+1] when one ends there
  // and the other starts there with overlapping y-ranges (both slabs' entries are sorted by y),
  // and adjacent across y when they are consecutive, touching entries of a slab. Cells are
  // rectangles, so each pair shares one interval; it is recorded once, from the final rects.
  auto addPair = [this](int from, int to, bool vertical, double at, double lo, double hi) {
    CellEdge fwd;
    fwd.from = from;
    fwd.to = to;
    fwd.side = vertical ? Side::Right : Side::Top;
    fwd.a = vertical ? Vec2(at, lo) : Vec2(lo, at);
    fwd.b = vertical ? Vec2(at, hi) : Vec2(hi, at);
    CellEdge back = fwd;
    back.from = to;
    back.to = from;
    back.side = vertical ? Side::Left : Side::Bottom;
    edges_.push_back(fwd);
    edges_.push_back(back);
  };
  const int num_slabs = static_cast<int>(slab_offsets_.size()) - 1;
  edges_.reserve(6 * cells_.size());
  auto entry = [this](int i) -> const SlabEntry& { return slab_entries_[static_cast<std::size_t>(i)]; };
  auto rect = [this](int cell) -> const Rect& { return cells_[static_cast<std::size_t>(cell)].rect; };
  const bool timed = options_.deadline != std::chrono::steady_clock::time_point::max();
  auto checkDeadline = [&](int k) {
    if (timed && (k & 15) == 0 && std::chrono::steady_clock::now() > options_.deadline) {
      throw DeadlineExceeded("decomposition: the time budget (timeout_s) ran out while joining the " +
                             std::to_string(cells_.size()) + " cells (slab " + std::to_string(k) + " of " +
                             std::to_string(num_slabs) + ")");
    }
  };
  for (int k = 0; k < num_slabs; ++k) {
    checkDeadline(k);
    if (options_.progress && (k & 255) == 0) options_.progress(0.5 + 0.5 * k / num_slabs);
    const int b = slab_offsets_[static_cast<std::size_t>(k)];
    const int e = slab_offsets_[static_cast<std::size_t>(k) + 1];
    const double x0 = xs_[static_cast<std::size_t>(k)];
    // Across y: consecutive touching entries; recorded in the first slab both cells span.
    for (int i = b; i + 1 < e; ++i) {
      if (entry(i).ymax != entry(i + 1).ymin) continue;
      const Rect& lo_r = rect(entry(i).cell);
      const Rect& hi_r = rect(entry(i + 1).cell);
      const double lo = std::max(lo_r.xmin, hi_r.xmin);
      if (lo != x0) continue;
      addPair(entry(i).cell, entry(i + 1).cell, false, lo_r.ymax, lo, std::min(lo_r.xmax, hi_r.xmax));
    }
    // Across x = xs_[k+1]: cells ending there against cells starting there.
    if (k + 1 >= num_slabs) continue;
    const double x = xs_[static_cast<std::size_t>(k) + 1];
    int i = b;
    int j = slab_offsets_[static_cast<std::size_t>(k) + 1];
    const int je = slab_offsets_[static_cast<std::size_t>(k) + 2];
    while (i < e && j < je) {
      if (rect(entry(i).cell).xmax != x) { ++i; continue; }
      if (rect(entry(j).cell).xmin != x) { ++j; continue; }
      const double lo = std::max(entry(i).ymin, entry(j).ymin);
      const double hi = std::min(entry(i).ymax, entry(j).ymax);
      if (hi > lo) addPair(entry(i).cell, entry(j).cell, true, x, lo, hi);
      // Advance the interval that ends first (entries are disjoint within a slab).
      if (entry(i).ymax < entry(j).ymax) {
        ++i;
      } else if (entry(j).ymax < entry(i).ymax) {
        ++j;
      } else {
        ++i;
        ++j;
      }
    }
  }

  // One-way zones remove the edges that point against their direction.
  const auto& zones = map_->one_way;
  if (!zones.empty()) {
    edges_.erase(std::remove_if(edges_.begin(), edges_.end(),
                                [&](const CellEdge& e) {
                                  const Vec2 dir = sideDirection(e.side);
                                  for (const OneWayZone& z : zones) {
                                    if (z.rect.contains(e.a) && z.rect.contains(e.b) &&
                                        dir.dot(unitVector(z.direction)) < 0.0) {
                                      return true;
                                    }
                                  }
                                  return false;
                                }),
                 edges_.end());
  }
  checkDeadline(0);
  // Edges grouped by `from` (counting sort), each group ordered by `to`: the order a sort by
  // (from, to) gives, without sorting all edges.
  out_offsets_.assign(cells_.size() + 1, 0);
  for (const CellEdge& e : edges_) ++out_offsets_[static_cast<std::size_t>(e.from) + 1];
  for (std::size_t i = 0; i < cells_.size(); ++i) out_offsets_[i + 1] += out_offsets_[i];
  std::vector<CellEdge> grouped(edges_.size());
  std::vector<int> fill(out_offsets_.begin(), out_offsets_.end() - 1);
  for (const CellEdge& e : edges_) grouped[static_cast<std::size_t>(fill[static_cast<std::size_t>(e.from)]++)] = e;
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    std::sort(grouped.begin() + out_offsets_[i], grouped.begin() + out_offsets_[i + 1],
              [](const CellEdge& a, const CellEdge& b) { return a.to < b.to; });
  }
  edges_ = std::move(grouped);
}

void Decomposition::finish() {
  std::vector<Rect> obstacles;
  for (const Obstacle& o : map_->obstacles) obstacles.push_back(o.rect);
  collision_ = std::make_unique<CollisionChecker>(std::move(obstacles), map_->robot_radius,
                                                  map_->configurationBounds());
  start_cell_ = locate(map_->start);
  if (start_cell_ < 0) {
    throw std::invalid_argument(
        "start: the point is not inside any free cell (it is within robot_radius of an obstacle "
        "or of the workspace boundary); move it into free space");
  }
}

int Decomposition::findEdge(int from, int to) const {
  if (from < 0 || from >= numCells()) return -1;
  const auto [b, e] = outEdgeRange(from);
  for (int i = b; i < e; ++i) {
    if (edges_[static_cast<std::size_t>(i)].to == to) return i;
  }
  return -1;
}

int Decomposition::locate(const Vec2& p) const {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || xs_.size() < 2) return -1;
  if (p.x() < xs_.front() || p.x() > xs_.back()) return -1;
  int k = static_cast<int>(std::upper_bound(xs_.begin(), xs_.end(), p.x()) - xs_.begin()) - 1;
  const int last = static_cast<int>(xs_.size()) - 2;
  k = std::min(k, last);
  // Half-open search in slab k, then closed fallbacks (boundaries with obstacles, the slab to
  // the left when p lies on a slab edge).
  auto search = [&](int slab, bool closed) -> int {
    const auto b = slab_entries_.begin() + slab_offsets_[static_cast<std::size_t>(slab)];
    const auto e = slab_entries_.begin() + slab_offsets_[static_cast<std::size_t>(slab) + 1];
    auto it = std::upper_bound(b, e, p.y(), [](double y, const SlabEntry& s) { return y < s.ymin; });
    if (it != b) {
      const SlabEntry& s = *(it - 1);
      if (p.y() < s.ymax || (closed && p.y() <= s.ymax)) return s.cell;
    }
    if (closed && it != e && it->ymin == p.y()) return it->cell;
    return -1;
  };
  int c = search(k, false);
  if (c >= 0) return c;
  c = search(k, true);
  if (c >= 0) return c;
  if (k > 0 && p.x() == xs_[static_cast<std::size_t>(k)]) return search(k - 1, true);
  return -1;
}

void Decomposition::cellsIntersecting(const Rect& box, std::vector<int>* out) const {
  out->clear();
  if (xs_.size() < 2 || box.xmax < xs_.front() || box.xmin > xs_.back()) return;
  int k0 = static_cast<int>(std::upper_bound(xs_.begin(), xs_.end(), box.xmin) - xs_.begin()) - 1;
  k0 = std::max(k0 - 1, 0);  // a cell ending exactly at box.xmin still touches it
  const int last = static_cast<int>(xs_.size()) - 2;
  for (int k = k0; k <= last; ++k) {
    if (xs_[static_cast<std::size_t>(k)] > box.xmax) break;
    if (xs_[static_cast<std::size_t>(k) + 1] < box.xmin) continue;
    const auto b = slab_entries_.begin() + slab_offsets_[static_cast<std::size_t>(k)];
    const auto e = slab_entries_.begin() + slab_offsets_[static_cast<std::size_t>(k) + 1];
    // Entries are disjoint and sorted, so ymax is sorted too.
    auto it = std::lower_bound(b, e, box.ymin, [](const SlabEntry& s, double y) { return s.ymax < y; });
    for (; it != e && it->ymin <= box.ymax; ++it) out->push_back(it->cell);
  }
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

std::vector<CellCrossing> Decomposition::traceSegment(const Vec2& a, const Vec2& b) const {
  std::vector<CellCrossing> out;
  traceSegment(a, b, &out);
  return out;
}

void Decomposition::traceSegment(const Vec2& a, const Vec2& b, std::vector<CellCrossing>* out) const {
  out->clear();
  const double len = (b - a).norm();
  if (len == 0.0) {
    const int c = locate(a);
    if (c >= 0) out->push_back({c, 0.0, 1.0});
    return;
  }
  thread_local std::vector<int> cand;
  cellsIntersecting(Rect(std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
                         std::max(a.y(), b.y())),
                    &cand);
  for (int c : cand) {
    double t0 = 0.0;
    double t1 = 0.0;
    if (!clipSegment(a, b, cells_[static_cast<std::size_t>(c)].rect, &t0, &t1)) continue;
    if ((t1 - t0) * len <= 1e-12) continue;
    out->push_back({c, t0, t1});
  }
  std::sort(out->begin(), out->end(), [](const CellCrossing& x, const CellCrossing& y) {
    return std::tie(x.t0, x.t1, x.cell) < std::tie(y.t0, y.t1, y.cell);
  });
}

std::vector<int> Decomposition::tracePolyline(const std::vector<Vec2>& points) const {
  std::vector<int> seq;
  auto push = [&seq](int c) {
    if (seq.empty() || seq.back() != c) seq.push_back(c);
  };
  if (points.empty()) return seq;
  if (points.size() == 1) {
    push(locate(points[0]));
    return seq;
  }
  constexpr double kGap = 1e-9;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const auto cr = traceSegment(points[i], points[i + 1]);
    double reached = 0.0;
    for (const CellCrossing& c : cr) {
      if (c.t0 > reached + kGap) push(-1);
      push(c.cell);
      reached = std::max(reached, c.t1);
    }
    if (reached < 1.0 - kGap) push(-1);
  }
  return seq;
}

double Decomposition::freeArea() const {
  double a = 0.0;
  for (const Cell& c : cells_) a += c.rect.area();
  return a;
}

std::vector<std::string> Decomposition::labelNames(int cell) const {
  std::vector<std::string> out;
  for (int r : cells_.at(static_cast<std::size_t>(cell)).labels) {
    out.push_back(map_->regions[static_cast<std::size_t>(r)].name);
  }
  return out;
}

std::vector<std::string> Decomposition::visitLabelNames(int cell) const {
  const Cell& c = cells_.at(static_cast<std::size_t>(cell));
  std::vector<std::string> out;
  std::vector<std::string> band;
  for (int r : c.labels) {
    const std::string& n = map_->regions[static_cast<std::size_t>(r)].name;
    if (std::binary_search(c.visits.begin(), c.visits.end(), r)) {
      out.push_back(n);
    } else {
      band.push_back(n + "?");
    }
  }
  std::sort(out.begin(), out.end());
  std::sort(band.begin(), band.end());
  out.insert(out.end(), band.begin(), band.end());
  return out;
}

std::vector<std::string> Decomposition::regionsWithoutCells() const {
  std::vector<bool> seen(map_->regions.size(), false);
  for (const Cell& c : cells_) {
    for (int r : c.labels) seen[static_cast<std::size_t>(r)] = true;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (!seen[i]) out.push_back(map_->regions[i].name);
  }
  return out;
}

}  // namespace ltlplan
