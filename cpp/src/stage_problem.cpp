#include "ltlplan/stage_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <stdexcept>

namespace ltlplan {

namespace {

Rect segmentBox(const Vec2& a, const Vec2& b, double pad) {
  return {std::min(a.x(), b.x()) - pad, std::min(a.y(), b.y()) - pad, std::max(a.x(), b.x()) + pad,
          std::max(a.y(), b.y()) + pad};
}

std::vector<double> cumulativeAreas(const Decomposition& d, const std::vector<int>& cells) {
  std::vector<double> cum;
  double total = 0.0;
  for (int c : cells) {
    total += d.cell(c).rect.area();
    cum.push_back(total);
  }
  return cum;
}

double obstacleClearance(const CollisionChecker& cc, const Vec2& p, double reach) {
  std::vector<int> cand;
  cc.candidates(Rect(p.x() - reach, p.y() - reach, p.x() + reach, p.y() + reach), &cand);
  double best = std::numeric_limits<double>::infinity();
  for (int i : cand) best = std::min(best, pointRectDistance(p, cc.obstacles()[static_cast<std::size_t>(i)]));
  return best - cc.robotRadius();
}

/// Smallest per-cell clearance of the cells in `cells` (`fallback` when there are none).
double smallestOf(const std::vector<double>& clearances, const std::vector<int>& cells, double fallback) {
  double m = std::numeric_limits<double>::infinity();
  for (int c : cells) m = std::min(m, clearances[static_cast<std::size_t>(c)]);
  return std::isfinite(m) ? m : fallback;
}

}  // namespace

namespace {

/// Reused buffers of halfWidthAcross.
struct SweepScratch {
  std::vector<double> cuts;
  std::vector<std::pair<double, int>> enter;
  std::vector<std::pair<double, int>> leave;
  std::multiset<double> left;
  std::multiset<double> right;
};

/// Half the free width across a cell along one axis: for every line through the cell parallel
/// to `axis` (0: rows at fixed y, measured in x; 1: columns at fixed x, measured in y), the free
/// interval on it between the nearest grown obstacles beside the cell and the bounds, halved; the
/// smallest over all lines (the width only changes where a grown obstacle's edge starts or ends,
/// so one line per interval between those edges is exact). One sweep along the cell: the grown
/// obstacles wholly on one side enter the active sets where their span starts and leave where it
/// ends, so a cell with k candidates costs O(k log k), not one scan of all k per interval.
double halfWidthAcross(const Rect& cell, const std::vector<Rect>& grown, const Rect& bounds, int axis, SweepScratch* s) {
  const double lo = axis == 0 ? cell.ymin : cell.xmin;
  const double hi = axis == 0 ? cell.ymax : cell.xmax;
  const double cmin = axis == 0 ? cell.xmin : cell.ymin;
  const double cmax = axis == 0 ? cell.xmax : cell.ymax;
  s->cuts.assign({lo, hi});
  s->enter.clear();
  s->leave.clear();
  for (std::size_t i = 0; i < grown.size(); ++i) {
    const Rect& g = grown[i];
    const double a0 = axis == 0 ? g.ymin : g.xmin;
    const double a1 = axis == 0 ? g.ymax : g.xmax;
    if (a0 > lo && a0 < hi) s->cuts.push_back(a0);
    if (a1 > lo && a1 < hi) s->cuts.push_back(a1);
    const double b0 = axis == 0 ? g.xmin : g.ymin;
    const double b1 = axis == 0 ? g.xmax : g.ymax;
    const bool left = b1 <= cmin + 1e-12;
    const bool right = b0 >= cmax - 1e-12;
    if (!left && !right) continue;  // overlaps the cell's extent across: it never bounds a line
    if (!(a1 > lo) || !(a0 < hi) || !(a0 < a1)) continue;  // no line of the cell crosses it
    s->enter.push_back({a0, static_cast<int>(i)});
    s->leave.push_back({a1, static_cast<int>(i)});
  }
  std::sort(s->cuts.begin(), s->cuts.end());
  std::sort(s->enter.begin(), s->enter.end());
  std::sort(s->leave.begin(), s->leave.end());
  s->left.clear();
  s->right.clear();
  auto sideOf = [&](int i, double* v) {
    const Rect& g = grown[static_cast<std::size_t>(i)];
    const double b1 = axis == 0 ? g.xmax : g.ymax;
    if (b1 <= cmin + 1e-12) {
      *v = b1;
      return 0;
    }
    *v = axis == 0 ? g.xmin : g.ymin;
    return 1;
  };
  std::size_t ei = 0;
  std::size_t li = 0;
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < s->cuts.size(); ++k) {
    if (s->cuts[k + 1] <= s->cuts[k]) continue;
    const double at = 0.5 * (s->cuts[k] + s->cuts[k + 1]);
    // Active on the line at `at`: a0 < at < a1. Every a0 or a1 inside (lo, hi) is a cut, so the
    // comparisons with `at` decide exactly as the scan of all candidates did.
    for (; ei < s->enter.size() && s->enter[ei].first < at; ++ei) {
      double v = 0.0;
      if (sideOf(s->enter[ei].second, &v) == 0) s->left.insert(v); else s->right.insert(v);
    }
    for (; li < s->leave.size() && !(s->leave[li].first > at); ++li) {
      double v = 0.0;
      auto& set = sideOf(s->leave[li].second, &v) == 0 ? s->left : s->right;
      const auto it = set.find(v);
      if (it != set.end()) set.erase(it);  // absent when it left before it entered (a1 <= a0 is skipped)
    }
    double left = axis == 0 ? bounds.xmin : bounds.ymin;
    double right = axis == 0 ? bounds.xmax : bounds.ymax;
    if (!s->left.empty()) left = std::max(left, *s->left.rbegin());
    if (!s->right.empty()) right = std::min(right, *s->right.begin());
    smallest = std::min(smallest, 0.5 * (right - left));
  }
  return smallest;
}

}  // namespace

std::vector<double> cellClearances(const Decomposition& d, double clearance) {
  std::vector<double> out(static_cast<std::size_t>(d.numCells()), clearance);
  if (!(clearance > 0.0)) return out;
  const CollisionChecker& cc = d.collision();
  const Rect& bounds = cc.bounds();  // the robot's centre cannot go beyond: it narrows a passage too
  const double cap = clearance / kClearanceShare;  // half-width from which the full clearance is kept
  const double reach = cc.robotRadius() + 2.0 * cap;
  std::vector<int> cand;
  std::vector<Rect> grown;
  SweepScratch scratch;
  for (int c = 0; c < d.numCells(); ++c) {
    const Rect& r = d.cell(c).rect;
    cc.candidates(Rect(r.xmin - reach, r.ymin - reach, r.xmax + reach, r.ymax + reach), &cand);
    grown.clear();
    for (int k : cand) grown.push_back(cc.obstacles()[static_cast<std::size_t>(k)].inflated(cc.robotRadius()));
    const double half = std::min(halfWidthAcross(r, grown, bounds, 0, &scratch), halfWidthAcross(r, grown, bounds, 1, &scratch));
    out[static_cast<std::size_t>(c)] = std::min(clearance, kClearanceShare * std::max(half, 0.0));
  }
  return out;
}

bool respectsOneWay(const std::vector<OneWayZone>& zones, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len = d.norm();
  if (len == 0.0) return true;
  for (const OneWayZone& z : zones) {
    double t0 = 0.0;
    double t1 = 0.0;
    if (!clipSegment(a, b, z.rect, &t0, &t1) || (t1 - t0) * len <= 1e-12) continue;
    if (d.dot(unitVector(z.direction)) < -1e-12 * len) return false;
  }
  return true;
}

CellStageProblem::CellStageProblem(const Decomposition& decomposition, std::vector<CellRole> roles,
                                   std::vector<int> sample_cells, std::vector<int> target_cells,
                                   const Vec2& start, double clearance, CellClearances clearances)
    : keep_(decomposition.shared_from_this()), d_(decomposition), roles_(std::move(roles)), sample_cells_(std::move(sample_cells)),
      target_cells_(std::move(target_cells)), start_(start), clearance_(clearance),
      clearances_(std::move(clearances)), bounds_(decomposition.map().configurationBounds()) {
  if (roles_.size() != static_cast<std::size_t>(d_.numCells())) {
    throw std::invalid_argument("stage problem: one role per cell is needed");
  }
  if (!(clearance_ >= 0.0) || !std::isfinite(clearance_)) throw std::invalid_argument("clearance must be >= 0");
  if (clearances_ && clearances_->size() != roles_.size()) {
    throw std::invalid_argument("stage problem: one clearance per cell is needed");
  }
  sample_cum_ = cumulativeAreas(d_, sample_cells_);
  target_cum_ = cumulativeAreas(d_, target_cells_);
  sample_area_ = sample_cum_.empty() ? 0.0 : sample_cum_.back();
  start_clearance_ = marginAt(start_);
  if (start_clearance_ > 0.0) {
    const double local = start_clearance_;
    std::vector<int> cand;
    d_.cellsIntersecting(segmentBox(start_, start_, local), &cand);
    for (int c : cand) {
      const Rect& r = d_.cell(c).rect;
      const CellRole role = roles_[static_cast<std::size_t>(c)];
      if (role == CellRole::Allowed || role == CellRole::Outside || r.contains(start_)) continue;
      start_clearance_ = std::min(start_clearance_, pointRectDistance(start_, r));
    }
    start_clearance_ = std::min(start_clearance_, obstacleClearance(d_.collision(), start_, local + d_.collision().robotRadius()));
    start_clearance_ = std::max(start_clearance_, 0.0);
  }
}

double CellStageProblem::marginAt(const Vec2& p) const {
  if (!clearances_) return clearance_;
  thread_local std::vector<int> touch;  // per-thread scratch: const methods are thread-safe
  d_.cellsIntersecting(segmentBox(p, p, 0.0), &touch);
  return smallestOf(*clearances_, touch, clearance_);
}

Vec2 CellStageProblem::sampleIn(const std::vector<int>& cells, const std::vector<double>& cumulative, Rng& rng) const {
  // Half the samples pick a cell by area, half uniformly: small cells of a route are usually
  // its bottlenecks (doors, slots), which area-weighted sampling alone would starve.
  std::size_t i = 0;
  if (rng.uniform() < 0.5) {
    const double u = rng.uniform() * cumulative.back();
    i = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
  } else {
    i = static_cast<std::size_t>(rng.index(cells.size()));
  }
  i = std::min(i, cells.size() - 1);
  const Rect& r = d_.cell(cells[i]).rect;
  return {rng.uniform(r.xmin, r.xmax), rng.uniform(r.ymin, r.ymax)};
}

Vec2 CellStageProblem::sampleFree(Rng& rng) const {
  if (sample_cells_.empty()) return start_;
  return sampleIn(sample_cells_, sample_cum_, rng);
}

bool CellStageProblem::sampleGoal(Rng& rng, Vec2* out) const {
  if (target_cells_.empty()) return false;
  *out = sampleIn(target_cells_, target_cum_, rng);
  return true;
}

bool CellStageProblem::isGoal(const Vec2& p) const {
  for (int c : target_cells_) {
    if (d_.cell(c).rect.containsStrict(p)) return true;
  }
  return false;
}

bool CellStageProblem::clearOf(const Vec2& a, const Vec2& b, double margin, int leaving, int entering) const {
  if (margin <= 0.0) return true;
  thread_local std::vector<int> near;  // per-thread scratch
  d_.cellsIntersecting(segmentBox(a, b, margin), &near);
  for (int c : near) {
    const CellRole role = roles_[static_cast<std::size_t>(c)];
    if (role == CellRole::Allowed || role == CellRole::Outside || c == entering || c == leaving) continue;
    if (segmentRectDistance(a, b, d_.cell(c).rect) < margin) return false;
  }
  return true;
}

bool CellStageProblem::isValid(const Vec2& p) const {
  if (!bounds_.contains(p)) return false;
  const int c = d_.locate(p);
  if (c < 0) return false;
  const CellRole role = roles_[static_cast<std::size_t>(c)];
  if (role != CellRole::Allowed && role != CellRole::Target) return false;
  const double margin = marginAt(p);
  if (!clearOf(p, p, margin, -1, role == CellRole::Target ? c : -1)) return false;
  return d_.collision().pointValid(p, margin);
}

bool CellStageProblem::motionValid(const Vec2& a, const Vec2& b, bool from_start) const {
  countMotionCheck();
  if (!bounds_.contains(a) || !bounds_.contains(b)) return false;
  // The segment must be covered by the cells its roles allow, in the allowed order.
  // Per-thread scratch; marginAt and clearOf below use buffers of their own.
  thread_local std::vector<CellCrossing> crossings;
  d_.traceSegment(a, b, &crossings);
  constexpr double kGap = 1e-9;
  double reached = 0.0;
  int entering = -1;
  int leaving = -1;
  for (const CellCrossing& cr : crossings) {
    if (cr.t0 > reached + kGap) return false;  // passes outside every free cell
    switch (roles_[static_cast<std::size_t>(cr.cell)]) {
      case CellRole::Allowed: break;
      case CellRole::Target:
        if (cr.t1 < 1.0) return false;  // may only be entered at the very end
        entering = cr.cell;
        break;
      case CellRole::ExitOnly:
        // May only be left: the motion must start inside it. Nodes inside it were reached
        // this way too, so the path never re-enters it.
        if (cr.t0 > 0.0) return false;
        leaving = cr.cell;
        break;
      case CellRole::Forbidden:
      case CellRole::Outside: return false;
    }
    reached = std::max(reached, cr.t1);
  }
  if (crossings.empty() || reached < 1.0 - kGap) return false;
  // A motion that ends on the target's boundary leads into it (the next motion enters): it need
  // not keep clearance from it.
  for (std::size_t i = 0; i < target_cells_.size() && entering < 0; ++i) {
    if (d_.cell(target_cells_[i]).rect.contains(b)) entering = target_cells_[i];
  }
  if (!respectsOneWay(d_.map().one_way, a, b)) return false;
  // The soft clearance here: the smallest of the cells passed and of those touched at the ends.
  double local = clearance_;
  if (clearances_) {
    local = std::min(marginAt(a), marginAt(b));
    for (const CellCrossing& cr : crossings) local = std::min(local, (*clearances_)[static_cast<std::size_t>(cr.cell)]);
  }
  const double margin = from_start ? std::min(local, start_clearance_) : local;
  if (!clearOf(a, b, margin, leaving, entering)) return false;
  if (!d_.collision().segmentValid(a, b, margin)) return false;
  // A start closer than its clearance to forbidden space may be left with the smaller margin,
  // but the motion must end where the clearance holds, or nothing could continue from there.
  if (margin < local) {
    const double end = marginAt(b);
    return clearOf(b, b, end, leaving, entering) && d_.collision().pointValid(b, end);
  }
  return true;
}

RegionStageProblem::RegionStageProblem(const Decomposition& decomposition, const Rect& goal,
                                       std::vector<Rect> excluded, const Vec2& start, double clearance,
                                       CellClearances clearances)
    : keep_(decomposition.shared_from_this()), d_(decomposition), goal_(goal), excluded_(std::move(excluded)), start_(start), clearance_(clearance),
      clearances_(std::move(clearances)), bounds_(decomposition.map().configurationBounds()) {
  if (!(clearance_ >= 0.0) || !std::isfinite(clearance_)) throw std::invalid_argument("clearance must be >= 0");
  if (clearances_ && clearances_->size() != static_cast<std::size_t>(d_.numCells())) {
    throw std::invalid_argument("stage problem: one clearance per cell is needed");
  }
  const double local = marginAt(start_);
  start_clearance_ = local;
  for (const Rect& r : excluded_) start_clearance_ = std::min(start_clearance_, pointRectDistance(start_, r));
  start_clearance_ = std::min(start_clearance_, obstacleClearance(d_.collision(), start_, local + d_.collision().robotRadius()));
  start_clearance_ = std::max(start_clearance_, 0.0);
}

double RegionStageProblem::marginAt(const Vec2& p) const {
  if (!clearances_) return clearance_;
  thread_local std::vector<int> cells;
  d_.cellsIntersecting(segmentBox(p, p, 0.0), &cells);
  return smallestOf(*clearances_, cells, clearance_);
}

double RegionStageProblem::marginAlong(const Vec2& a, const Vec2& b) const {
  if (!clearances_) return clearance_;
  thread_local std::vector<CellCrossing> crossings;
  d_.traceSegment(a, b, &crossings);
  double m = std::min(marginAt(a), marginAt(b));
  for (const CellCrossing& cr : crossings) m = std::min(m, (*clearances_)[static_cast<std::size_t>(cr.cell)]);
  return m;
}

Vec2 RegionStageProblem::sampleFree(Rng& rng) const {
  return {rng.uniform(bounds_.xmin, bounds_.xmax), rng.uniform(bounds_.ymin, bounds_.ymax)};
}

bool RegionStageProblem::sampleGoal(Rng& rng, Vec2* out) const {
  const Rect g = goal_.intersection(bounds_);
  if (!(g.xmin < g.xmax && g.ymin < g.ymax)) return false;
  *out = Vec2(rng.uniform(g.xmin, g.xmax), rng.uniform(g.ymin, g.ymax));
  return true;
}

bool RegionStageProblem::isValid(const Vec2& p) const {
  if (!bounds_.contains(p)) return false;
  const double margin = marginAt(p);
  for (const Rect& r : excluded_) {
    if (r.contains(p) || pointRectDistance(p, r) < margin) return false;
  }
  return d_.collision().pointValid(p, margin);
}

bool RegionStageProblem::motionValid(const Vec2& a, const Vec2& b, bool from_start) const {
  countMotionCheck();
  if (!bounds_.contains(a) || !bounds_.contains(b)) return false;
  const double local = marginAlong(a, b);
  const double margin = from_start ? std::min(local, start_clearance_) : local;
  for (const Rect& r : excluded_) {
    if (margin > 0.0 ? segmentRectDistance(a, b, r) < margin : segmentCrossesInterior(a, b, r)) return false;
  }
  if (!respectsOneWay(d_.map().one_way, a, b)) return false;
  if (!d_.collision().segmentValid(a, b, margin)) return false;
  return margin >= local || isValid(b);  // see CellStageProblem::motionValid
}

}  // namespace ltlplan
