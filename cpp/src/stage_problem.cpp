#include "ltlplan/stage_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

}  // namespace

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
                                   const Vec2& start, double clearance)
    : d_(decomposition), roles_(std::move(roles)), sample_cells_(std::move(sample_cells)),
      target_cells_(std::move(target_cells)), start_(start), clearance_(clearance),
      bounds_(decomposition.map().configurationBounds()) {
  if (roles_.size() != static_cast<std::size_t>(d_.numCells())) {
    throw std::invalid_argument("stage problem: one role per cell is needed");
  }
  if (!(clearance_ >= 0.0) || !std::isfinite(clearance_)) throw std::invalid_argument("clearance must be >= 0");
  sample_cum_ = cumulativeAreas(d_, sample_cells_);
  target_cum_ = cumulativeAreas(d_, target_cells_);
  sample_area_ = sample_cum_.empty() ? 0.0 : sample_cum_.back();
  start_clearance_ = clearance_;
  if (clearance_ > 0.0) {
    std::vector<int> cand;
    d_.cellsIntersecting(segmentBox(start_, start_, clearance_), &cand);
    for (int c : cand) {
      const Rect& r = d_.cell(c).rect;
      const CellRole role = roles_[static_cast<std::size_t>(c)];
      if (role == CellRole::Allowed || role == CellRole::Outside || r.contains(start_)) continue;
      start_clearance_ = std::min(start_clearance_, pointRectDistance(start_, r));
    }
    start_clearance_ = std::min(start_clearance_, obstacleClearance(d_.collision(), start_, clearance_ + d_.collision().robotRadius()));
    start_clearance_ = std::max(start_clearance_, 0.0);
  }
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
  d_.cellsIntersecting(segmentBox(a, b, margin), &scratch_);
  for (int c : scratch_) {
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
  if (!clearOf(p, p, clearance_, -1, role == CellRole::Target ? c : -1)) return false;
  return d_.collision().pointValid(p, clearance_);
}

bool CellStageProblem::motionValid(const Vec2& a, const Vec2& b, bool from_start) const {
  ++motion_checks_;
  if (!bounds_.contains(a) || !bounds_.contains(b)) return false;
  // The segment must be covered by the cells its roles allow, in the allowed order.
  d_.traceSegment(a, b, &crossings_);
  const auto& crossings = crossings_;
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
  if (!respectsOneWay(d_.map().one_way, a, b)) return false;
  const double margin = from_start ? std::min(clearance_, start_clearance_) : clearance_;
  if (!clearOf(a, b, margin, leaving, entering)) return false;
  if (!d_.collision().segmentValid(a, b, margin)) return false;
  // A start closer than `clearance` to forbidden space may be left with the smaller margin, but
  // the motion must end where the full clearance holds, or nothing could continue from there.
  if (margin < clearance_) return clearOf(b, b, clearance_, leaving, entering) && d_.collision().pointValid(b, clearance_);
  return true;
}

RegionStageProblem::RegionStageProblem(const Decomposition& decomposition, const Rect& goal,
                                       std::vector<Rect> excluded, const Vec2& start, double clearance)
    : d_(decomposition), goal_(goal), excluded_(std::move(excluded)), start_(start), clearance_(clearance),
      bounds_(decomposition.map().configurationBounds()) {
  if (!(clearance_ >= 0.0) || !std::isfinite(clearance_)) throw std::invalid_argument("clearance must be >= 0");
  start_clearance_ = clearance_;
  for (const Rect& r : excluded_) start_clearance_ = std::min(start_clearance_, pointRectDistance(start_, r));
  start_clearance_ = std::min(start_clearance_, obstacleClearance(d_.collision(), start_, clearance_ + d_.collision().robotRadius()));
  start_clearance_ = std::max(start_clearance_, 0.0);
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
  for (const Rect& r : excluded_) {
    if (r.contains(p) || pointRectDistance(p, r) < clearance_) return false;
  }
  return d_.collision().pointValid(p, clearance_);
}

bool RegionStageProblem::motionValid(const Vec2& a, const Vec2& b, bool from_start) const {
  ++motion_checks_;
  if (!bounds_.contains(a) || !bounds_.contains(b)) return false;
  const double margin = from_start ? std::min(clearance_, start_clearance_) : clearance_;
  for (const Rect& r : excluded_) {
    if (margin > 0.0 ? segmentRectDistance(a, b, r) < margin : segmentCrossesInterior(a, b, r)) return false;
  }
  if (!respectsOneWay(d_.map().one_way, a, b)) return false;
  if (!d_.collision().segmentValid(a, b, margin)) return false;
  return margin >= clearance_ || isValid(b);  // see CellStageProblem::motionValid
}

}  // namespace ltlplan
