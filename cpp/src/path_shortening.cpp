#include "ltlplan/path_shortening.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include "ltlplan/sampling/planner.hpp"

namespace ltlplan {

namespace {

double cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

}  // namespace

std::vector<Vec2> funnelPath(const Vec2& start, const std::vector<Portal>& portals, const Vec2& end) {
  // Portal list with the start and end as degenerate portals.
  std::vector<Portal> p;
  p.reserve(portals.size() + 2);
  p.push_back({start, start});
  p.insert(p.end(), portals.begin(), portals.end());
  p.push_back({end, end});
  std::vector<Vec2> path = {start};
  Vec2 apex = start;
  Vec2 left = start;
  Vec2 right = start;
  std::size_t apex_i = 0;
  std::size_t left_i = 0;
  std::size_t right_i = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Vec2& l = p[i].left;
    const Vec2& r = p[i].right;
    // Right side: r moves the right boundary inwards (counter-clockwise) or leaves it.
    if (cross(right - apex, r - apex) >= 0.0) {
      if (apex == right || cross(left - apex, r - apex) < 0.0) {
        right = r;
        right_i = i;
      } else {
        // r crosses the left boundary: the left point is a corner of the path.
        if (path.back() != left) path.push_back(left);
        apex = left;
        apex_i = left_i;
        right = apex;
        right_i = apex_i;
        i = apex_i;
        continue;
      }
    }
    // Left side, mirrored.
    if (cross(left - apex, l - apex) <= 0.0) {
      if (apex == left || cross(right - apex, l - apex) > 0.0) {
        left = l;
        left_i = i;
      } else {
        if (path.back() != right) path.push_back(right);
        apex = right;
        apex_i = right_i;
        left = apex;
        left_i = apex_i;
        i = apex_i;
        continue;
      }
    }
  }
  if (path.back() != end) path.push_back(end);
  return path;
}

double portalShrink(double width, double shrink) { return std::min(shrink, kPortalShare * width); }

Portal shrinkPortal(const Portal& p, double shrink_left, double shrink_right) {
  const Vec2& l = p.left;
  const Vec2& r = p.right;
  const double w = (r - l).norm();
  const double s = shrink_left + shrink_right;
  if (w <= s) {  // too narrow: one point, splitting the portal in the ratio of the shrinks
    const double t = w > 0.0 && s > 0.0 ? shrink_left / s : 0.5;
    return {l + t * (r - l), l + t * (r - l)};
  }
  const Vec2 u = (r - l) / w;
  return {l + shrink_left * u, r - shrink_right * u};
}

bool channelPortals(const Decomposition& d, const std::vector<int>& cells, double shrink, std::vector<Portal>* out) {
  out->clear();
  for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
    const int e = d.findEdge(cells[i], cells[i + 1]);
    if (e < 0) return false;
    const CellEdge& edge = d.edges()[static_cast<std::size_t>(e)];
    // edge.a, edge.b run in increasing x or y; orient them as seen when travelling across.
    // Travelling +x (Right) or -y (Bottom), +y / +x is on the left: the portal's upper end.
    const bool flip = edge.side == Side::Right || edge.side == Side::Bottom;
    const Portal raw{flip ? edge.b : edge.a, flip ? edge.a : edge.b};
    out->push_back(shrinkPortal(raw, shrink, shrink));
  }
  return true;
}

namespace {

// Point at arc length s along the path, with the index of its segment.
Vec2 pointAt(const std::vector<Vec2>& path, const std::vector<double>& cum, double s, std::size_t* seg) {
  std::size_t i = static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin());
  i = std::min(std::max<std::size_t>(i, 1), path.size() - 1);
  *seg = i - 1;
  const double len = cum[i] - cum[i - 1];
  const double t = len > 0.0 ? (s - cum[i - 1]) / len : 0.0;
  return path[i - 1] + std::clamp(t, 0.0, 1.0) * (path[i] - path[i - 1]);
}

/// A stage's channel: the portals up to (and including) the one into the goal cell, each end
/// pulled in by its own amount, and the direction that leads into the goal.
constexpr double kInside = 1e-5;  // least distance past the goal portal a stage ends

struct Sleeve {
  std::vector<Portal> raw;
  std::vector<double> shrink_left;
  std::vector<double> shrink_right;
  std::vector<Portal> portals;  // raw portals shrunk
  Vec2 inward;
  double depth = 0.0;  // how far past the goal portal the stage ends
  double extent = 0.0;  // the goal cell's extent in the inward direction

  void update() {
    portals.resize(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) portals[i] = shrinkPortal(raw[i], shrink_left[i], shrink_right[i]);
  }
  const Portal& entry() const { return portals.back(); }
};

bool makeSleeveFromCells(const Decomposition& d, const std::vector<int>& cells, double shrink, Sleeve* out);

/// A cell sequence with its loops cut: the first visit of each cell, then a jump to its last visit.
std::vector<int> withoutLoops(const std::vector<int>& cells) {
  std::vector<int> simple;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::size_t last = i;
    for (std::size_t j = i + 1; j < cells.size(); ++j) {
      if (cells[j] == cells[i]) last = j;
    }
    simple.push_back(cells[i]);
    i = last;
  }
  return simple;
}

bool makeSleeve(const Decomposition& d, const std::vector<Vec2>& piece, double shrink, Sleeve* out) {
  std::vector<int> cells = d.tracePolyline(piece);
  if (cells.size() < 2 || std::find(cells.begin(), cells.end(), -1) != cells.end()) return false;
  return makeSleeveFromCells(d, withoutLoops(cells), shrink, out);
}

bool makeSleeveFromCells(const Decomposition& d, const std::vector<int>& simple, double shrink, Sleeve* out) {
  if (simple.size() < 2 || !channelPortals(d, simple, 0.0, &out->raw)) return false;
  out->shrink_left.resize(out->raw.size());
  for (std::size_t i = 0; i < out->raw.size(); ++i) {
    out->shrink_left[i] = portalShrink((out->raw[i].right - out->raw[i].left).norm(), shrink);
  }
  out->shrink_right = out->shrink_left;
  out->update();
  const int e = d.findEdge(simple[simple.size() - 2], simple.back());
  switch (d.edges()[static_cast<std::size_t>(e)].side) {
    case Side::Right: out->inward = Vec2(1, 0); break;
    case Side::Left: out->inward = Vec2(-1, 0); break;
    case Side::Top: out->inward = Vec2(0, 1); break;
    case Side::Bottom: out->inward = Vec2(0, -1); break;
  }
  // The stage ends inside its goal cell by the clearance, as far as the cell allows: a visit
  // keeps the same room for a tracking controller as a pass by an obstacle does.
  const Rect& goal = d.cell(simple.back()).rect;
  const double extent = out->inward.x() != 0.0 ? goal.width() : goal.height();
  out->extent = extent;
  out->depth = std::max(kInside, std::min(shrink, 0.45 * extent));
  return true;
}

/// Pull in the portal ends that are vertices of segment a-b (the string bent there too close
/// to something). Returns whether any end was found.
bool widenAt(Sleeve* s, const Vec2& a, const Vec2& b, double step) {
  bool found = false;
  for (std::size_t i = 0; i < s->portals.size(); ++i) {
    for (const Vec2* v : {&a, &b}) {
      if (*v == s->portals[i].left) {
        s->shrink_left[i] += step;
        found = true;
      }
      if (*v == s->portals[i].right) {
        s->shrink_right[i] += step;
        found = true;
      }
    }
  }
  if (found) s->update();
  return found;
}


Vec2 entryPoint(const Sleeve& s, double t) {
  return s.entry().left + t * (s.entry().right - s.entry().left) + s.depth * s.inward;
}

std::vector<std::vector<Vec2>> pullStrings(const std::vector<Sleeve>& sleeves, const Vec2& start) {
  const std::size_t n = sleeves.size();
  std::vector<double> t(n, 0.5);
  auto via = [&](std::size_t k) { return k == 0 ? start : entryPoint(sleeves[k - 1], t[k - 1]); };
  auto leg = [&](std::size_t k, const Vec2& a, const Vec2& b) { return pathLength(funnelPath(a, sleeves[k].portals, b)); };
  // Coordinate descent over the meeting points, golden-section search on each.
  constexpr double kPhi = 0.6180339887498949;
  for (int sweep = 0; sweep < 3; ++sweep) {
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 a = via(k);
      auto cost = [&](double x) {
        const Vec2 v = entryPoint(sleeves[k], x);
        double c = leg(k, a, v);
        if (k + 1 < n) c += leg(k + 1, v, entryPoint(sleeves[k + 1], t[k + 1]));
        return c;
      };
      double lo = 0.0;
      double hi = 1.0;
      double x1 = hi - kPhi * (hi - lo);
      double x2 = lo + kPhi * (hi - lo);
      double f1 = cost(x1);
      double f2 = cost(x2);
      for (int it = 0; it < 40 && hi - lo > 1e-7; ++it) {
        if (f1 <= f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - kPhi * (hi - lo);
          f1 = cost(x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + kPhi * (hi - lo);
          f2 = cost(x2);
        }
      }
      const double best = 0.5 * (lo + hi);
      double fk = cost(t[k]);
      for (double cand : {best, 0.0, 1.0}) {
        const double f = cost(cand);
        if (f < fk) {
          t[k] = cand;
          fk = f;
        }
      }
    }
  }
  std::vector<std::vector<Vec2>> out;
  for (std::size_t k = 0; k < n; ++k) {
    out.push_back(funnelPath(via(k), sleeves[k].portals, via(k + 1)));
  }
  return out;
}

/// Elastic tightening: move each interior vertex towards the midpoint of its neighbours as far
/// as both of its segments stay valid (halving the step until they do).
void tightenStage(const PlanningProblem& problem, std::vector<Vec2>* path_io, int sweeps) {
  std::vector<Vec2>& path = *path_io;
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    bool moved = false;
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
      const Vec2 a = path[i - 1];
      const Vec2 b = path[i + 1];
      const Vec2 v = path[i];
      const double before = (v - a).norm() + (b - v).norm();
      for (double lambda = 1.0; lambda > 0.01; lambda *= 0.5) {
        const Vec2 w = v + lambda * (0.5 * (a + b) - v);
        if ((w - a).norm() + (b - w).norm() >= before - 1e-9) break;
        if (problem.isGoal(w)) continue;
        if (problem.motionValid(a, w, i == 1) && problem.motionValid(w, b, false)) {
          path[i] = w;
          moved = true;
          break;
        }
      }
    }
    if (!moved) break;
  }
}

/// Make a -> b valid by bending it around the cell corners nearest to it: the point of the
/// segment closest to a corner is pushed away from the corner to a little more than `clearance`
/// (an obstacle's grown corner and a forbidden cell's corner are cell corners), recursively on
/// both halves up to `depth` bends. The points to insert between a and b go to *out.
bool bendAroundCorners(const PlanningProblem& problem, const Decomposition& d, const Vec2& a, const Vec2& b,
                       bool from_start, bool last, double clearance, int depth, std::vector<Vec2>* out) {
  out->clear();
  if (problem.motionValid(a, b, from_start)) return true;
  if (depth == 0) return false;
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return false;
  const double push = 1.05 * clearance + 1e-5;
  const double reach = push + 1e-6;
  std::vector<int> cells;
  d.cellsIntersecting(Rect(std::min(a.x(), b.x()) - reach, std::min(a.y(), b.y()) - reach, std::max(a.x(), b.x()) + reach,
                           std::max(a.y(), b.y()) + reach),
                      &cells);
  std::vector<std::pair<double, Vec2>> corners;
  for (int c : cells) {
    const Rect& r = d.cell(c).rect;
    for (const Vec2& v : {Vec2(r.xmin, r.ymin), Vec2(r.xmax, r.ymin), Vec2(r.xmin, r.ymax), Vec2(r.xmax, r.ymax)}) {
      const double dist = pointSegmentDistance(v, a, b);
      if (dist < reach && (v - a).norm() > 1e-9 && (v - b).norm() > 1e-9) corners.push_back({dist, v});
    }
  }
  std::sort(corners.begin(), corners.end(), [](const auto& x, const auto& y) {
    return std::tie(x.first, x.second.x(), x.second.y()) < std::tie(y.first, y.second.x(), y.second.y());
  });
  corners.erase(std::unique(corners.begin(), corners.end(), [](const auto& x, const auto& y) { return x.second == y.second; }),
                corners.end());
  if (corners.size() > 3) corners.resize(3);
  const Vec2 normal = Vec2(-ab.y(), ab.x()) / std::sqrt(len2);
  std::vector<Vec2> left;
  std::vector<Vec2> right;
  for (const auto& [dist, v] : corners) {
    const double t = std::clamp((v - a).dot(ab) / len2, 0.0, 1.0);
    const Vec2 q = a + t * ab;
    std::vector<Vec2> dirs;
    if ((q - v).norm() > 1e-12) {
      dirs.push_back((q - v) / (q - v).norm());
    } else {
      dirs = {normal, -normal};
    }
    for (const Vec2& dir : dirs) {
      const Vec2 w = v + push * dir;
      if (problem.isGoal(w)) continue;
      if (!bendAroundCorners(problem, d, a, w, from_start, false, clearance, depth - 1, &left)) continue;
      if (!bendAroundCorners(problem, d, w, b, false, last, clearance, depth - 1, &right)) continue;
      out->assign(left.begin(), left.end());
      out->push_back(w);
      out->insert(out->end(), right.begin(), right.end());
      return true;
    }
  }
  return false;
}

/// Validate a pulled piece, pushing segments that graze something off it sideways
/// (a -> a + dn -> b + dn -> b, d from a hair to twice the clearance: a thin cell keeps only a
/// share of it) or bending them around the corners they pass too closely. True
/// when the piece ends up valid for its stage.
bool repairPiece(const PlanningProblem& problem, const Decomposition& dec, std::vector<Vec2>* piece, double clearance) {
  std::vector<Vec2>& p = *piece;
  if (p.size() < 2 || !problem.isGoal(p.back())) return false;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const bool from_start = i == 1;
    if (problem.motionValid(p[i - 1], p[i], from_start) && (i + 1 == p.size() || !problem.isGoal(p[i]))) continue;
    const Vec2 a = p[i - 1];
    const Vec2 b = p[i];
    const Vec2 d = b - a;
    const double len = d.norm();
    if (len == 0.0) return false;
    const Vec2 n(-d.y() / len, d.x() / len);
    bool fixed = false;
    for (double delta : {1e-6, 0.125 * clearance + 1e-6, 0.25 * clearance + 1e-6, 0.5 * clearance + 1e-6,
                         clearance + 1e-6, 2.0 * clearance + 1e-6}) {
      for (double side : {1.0, -1.0}) {
        const Vec2 a2 = a + side * delta * n;
        const Vec2 b2 = b + side * delta * n;
        if (problem.isGoal(a2) || (i + 1 < p.size() && problem.isGoal(b2))) continue;
        const bool last = i + 1 == p.size();
        if (!problem.motionValid(a, a2, from_start) || !problem.motionValid(a2, b2, false)) continue;
        if (!last && !problem.motionValid(b2, b, false)) continue;
        // The last segment must end in the goal: drop b, end at b2 if it is inside.
        if (last && !problem.isGoal(b2) && !problem.motionValid(b2, b, false)) continue;
        std::vector<Vec2> mid = {a2, b2};
        p.insert(p.begin() + static_cast<std::ptrdiff_t>(i), mid.begin(), mid.end());
        if (last && problem.isGoal(b2)) p.pop_back();
        i += 2;  // continue after the inserted detour
        fixed = true;
        break;
      }
      if (fixed) break;
    }
    if (!fixed) {
      const bool last = i + 1 == p.size();
      if (!last && problem.isGoal(b)) return false;
      std::vector<Vec2> mid;
      if (!bendAroundCorners(problem, dec, a, b, from_start, last, clearance, 3, &mid)) return false;
      p.insert(p.begin() + static_cast<std::ptrdiff_t>(i), mid.begin(), mid.end());
      i += mid.size();
    }
  }
  return true;
}

/// Round the string's bends around the portal ends it was pulled in from. A vertex v of the pulled
/// string that is a shrunk portal end lies at distance s from the raw end k (a grown obstacle's or a
/// cell's corner), but the segments leaving v at an angle come closer to k than s. Replace v by
/// points on the circle of radius s around k, from the tangent point of the incoming string to that
/// of the outgoing one, circumscribed (radius s / cos(half step)) so that every chord keeps s. An
/// arc with a point where the stage may not place one (another obstacle or cell closer than s)
/// keeps its vertex instead.
std::vector<Vec2> roundCorners(const PlanningProblem& problem, const std::vector<Vec2>& path, const Sleeve& sl) {
  if (path.size() < 3) return path;
  constexpr double kTwoPi = 2.0 * M_PI;
  std::vector<Vec2> out = {path[0]};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Vec2& v = path[i];
    Vec2 k = v;
    bool found = false;
    for (std::size_t j = 0; j < sl.portals.size() && !found; ++j) {
      if (v == sl.portals[j].left && sl.shrink_left[j] > 0.0) {
        k = sl.raw[j].left;
        found = true;
      } else if (v == sl.portals[j].right && sl.shrink_right[j] > 0.0) {
        k = sl.raw[j].right;
        found = true;
      }
    }
    const Vec2 prev = out.back();
    const Vec2 next = path[i + 1];
    const double r = (v - k).norm();
    const double turn = cross(v - prev, next - v);
    const Vec2 dp = prev - k;
    const Vec2 dn = next - k;
    if (!found || r <= 0.0 || turn == 0.0 || dp.norm() <= 1.001 * r || dn.norm() <= 1.001 * r) {
      out.push_back(v);
      continue;
    }
    const double sgn = turn > 0.0 ? 1.0 : -1.0;  // left turn: the string winds counter-clockwise about k
    const double t_in = std::atan2(dp.y(), dp.x()) + sgn * std::acos(r / dp.norm());
    const double t_out = std::atan2(dn.y(), dn.x()) - sgn * std::acos(r / dn.norm());
    double span = std::fmod(sgn * (t_out - t_in), kTwoPi);
    if (span < 0.0) span += kTwoPi;
    // The arc must bulge towards v's side of k (into the channel); a raw end in the middle of a
    // wall, or tangents that do not wind around k the short way, keep the vertex.
    const double mid = t_in + sgn * 0.5 * span;
    const Vec2 side = (v - k) / r;
    if (span > M_PI || std::cos(mid) * side.x() + std::sin(mid) * side.y() < 0.0) {
      out.push_back(v);
      continue;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(span / (M_PI / 12.0))));
    const double radius = r / std::cos(0.5 * span / n) * (1.0 + 1e-9);
    std::vector<Vec2> arc;
    for (int j = 0; j <= n; ++j) {
      const double t = t_in + sgn * span * j / n;
      arc.push_back(k + radius * Vec2(std::cos(t), std::sin(t)));
      if (!problem.isValid(arc.back()) || problem.isGoal(arc.back())) break;
    }
    if (arc.size() == static_cast<std::size_t>(n) + 1 && problem.isValid(arc.back()) && !problem.isGoal(arc.back())) {
      out.insert(out.end(), arc.begin(), arc.end());
    } else {
      out.push_back(v);
    }
  }
  out.push_back(path.back());
  return out;
}

/// Pull strings through the sleeves and repair them; empty when no valid result was found.
std::vector<std::vector<Vec2>> pullAndRepair(const Decomposition& d, const std::vector<ProblemFactory>& stages,
                                             std::vector<Sleeve>& sleeves, const Vec2& start, double clearance,
                                             std::size_t* checks) {
  // Where a pulled string violates a stage's rules it is repaired locally: a segment that runs
  // along an obstacle or forbidden edge is pushed off it (by a hair, or by the clearance), and a
  // bend too close to something pulls its portal end further in for the next round.
  for (int round = 0; round < 8; ++round) {
    auto next = pullStrings(sleeves, start);
    bool valid = true;
    bool widened = false;
    for (std::size_t k = 0; k < next.size(); ++k) {
      const auto problem = stages[k](next[k].front());
      // The string with its bends rounded about the portal ends, else as pulled.
      std::vector<Vec2> rounded = roundCorners(*problem, next[k], sleeves[k]);
      bool piece_ok = repairPiece(*problem, d, &rounded, clearance);
      if (piece_ok) {
        next[k] = std::move(rounded);
      } else {
        piece_ok = repairPiece(*problem, d, &next[k], clearance);
      }
      if (!piece_ok) {
        for (std::size_t i = 1; i < next[k].size(); ++i) {
          if (problem->motionValid(next[k][i - 1], next[k][i], i == 1)) continue;
          const double step = std::max(0.5 * clearance, 1e-4);
          widened |= widenAt(&sleeves[k], next[k][i - 1], next[k][i], step);
          if (k + 1 < sleeves.size()) widened |= widenAt(&sleeves[k + 1], next[k][i - 1], next[k][i], step);
        }
      }
      *checks += problem->motionChecks();
      valid = valid && piece_ok;
      // Later pieces start where this one ends.
      if (k + 1 < next.size() && !next[k].empty()) next[k + 1].front() = next[k].back();
    }
    if (valid) return next;
    if (!widened) break;  // nothing left to adjust
  }
  return {};
}

}  // namespace

void shortcutStage(const PlanningProblem& problem, std::vector<Vec2>* path_io, Rng& rng, std::size_t iterations) {
  std::vector<Vec2>& path = *path_io;
  if (path.size() < 3) return;
  // Greedy: from each kept vertex jump as far ahead as it sees. The last vertex is tried
  // first; otherwise galloping (1, 2, 4, ... ahead) then bisection finds a far visible vertex
  // in O(log n) checks instead of scanning back from the end.
  std::vector<Vec2> out = {path[0]};
  std::size_t i = 0;
  const std::size_t last = path.size() - 1;
  auto sees = [&](std::size_t a, std::size_t b) { return b == a + 1 || problem.motionValid(path[a], path[b], a == 0); };
  while (i < last) {
    std::size_t j = i + 1;
    if (last > i + 1 && sees(i, last)) {
      j = last;
    } else {
      std::size_t good = i + 1;
      std::size_t bad = last;
      for (std::size_t step = 2; i + step < last; step *= 2) {
        if (!sees(i, i + step)) {
          bad = i + step;
          break;
        }
        good = i + step;
      }
      while (bad > good + 1) {
        const std::size_t mid = good + (bad - good) / 2;
        if (sees(i, mid)) good = mid; else bad = mid;
      }
      j = good;
    }
    out.push_back(path[j]);
    i = j;
  }
  path.swap(out);
  tightenStage(problem, &path, 4);
  // Random shortcuts between points anywhere on the path (OMPL's partial shortcuts).
  // Arc length along the path, recomputed only when a shortcut changes the path.
  std::vector<double> cum;
  auto arcLengths = [&]() {
    cum.assign(path.size(), 0.0);
    for (std::size_t k = 1; k < path.size(); ++k) cum[k] = cum[k - 1] + (path[k] - path[k - 1]).norm();
  };
  arcLengths();
  for (std::size_t it = 0; it < iterations && path.size() >= 3; ++it) {
    const double total = cum.back();
    if (total <= 0.0) return;
    double s1 = rng.uniform() * total;
    double s2 = rng.uniform() * total;
    if (s1 > s2) std::swap(s1, s2);
    std::size_t ia = 0;
    std::size_t ib = 0;
    const Vec2 a = pointAt(path, cum, s1, &ia);
    const Vec2 b = pointAt(path, cum, s2, &ib);
    if (ia == ib) continue;  // same segment: nothing to gain
    const double old_len = (s2 - s1);
    if ((b - a).norm() >= old_len - 1e-9) continue;
    // New polyline: path[0..ia], a, b, path[ib+1..]; validate every new segment.
    const bool from_start = ia == 0;
    if (!problem.motionValid(path[ia], a, from_start)) continue;
    if (!problem.motionValid(a, b, from_start && a == path[0])) continue;
    if (!problem.motionValid(b, path[ib + 1], false)) continue;
    if (problem.isGoal(b) || problem.isGoal(a)) continue;  // only the final point may be in the goal
    std::vector<Vec2> next(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(ia + 1));
    if (next.back() != a) next.push_back(a);
    next.push_back(b);
    for (std::size_t k = ib + 1; k < path.size(); ++k) {
      if (next.back() != path[k]) next.push_back(path[k]);
    }
    path.swap(next);
    arcLengths();
  }
  tightenStage(problem, &path, 4);
}

std::vector<Vec2> channelPath(const Decomposition& d, const ProblemFactory& stage, const std::vector<int>& cells,
                              const Vec2& start, double clearance, std::size_t* motion_checks) {
  // Loops cannot occur in a shortest route's stage, but a re-routed one may repeat a cell.
  const std::vector<int> simple = withoutLoops(cells);
  std::vector<Sleeve> sleeves(1);
  if (!makeSleeveFromCells(d, simple, clearance + 1e-6, &sleeves[0])) return {};
  std::size_t checks = 0;
  auto pulled = pullAndRepair(d, {stage}, sleeves, start, clearance, &checks);
  if (motion_checks != nullptr) *motion_checks += checks;
  if (pulled.empty()) return {};
  return std::move(pulled.front());
}

std::vector<std::vector<Vec2>> taskChannelPaths(const Decomposition& d, const std::vector<ProblemFactory>& stages,
                                                const std::vector<std::vector<int>>& channels, const Vec2& start,
                                                double clearance, std::size_t* motion_checks) {
  if (stages.size() != channels.size() || stages.empty()) return {};
  std::vector<Sleeve> sleeves(channels.size());
  for (std::size_t k = 0; k < channels.size(); ++k) {
    if (!makeSleeveFromCells(d, withoutLoops(channels[k]), clearance + 1e-6, &sleeves[k])) return {};
  }
  std::size_t checks = 0;
  auto pulled = pullAndRepair(d, stages, sleeves, start, clearance, &checks);
  if (motion_checks != nullptr) *motion_checks += checks;
  return pulled;
}

namespace {

/// The point of the closed rectangle r minimising |a - p| + |p - b| (a convex function: on the
/// segment a-b where it meets r, else on r's boundary, found edge by edge by golden-section search).
Vec2 bestMeetingPoint(const Rect& r, const Vec2& a, const Vec2& b) {
  double t0 = 0.0;
  double t1 = 0.0;
  if (clipSegment(a, b, r, &t0, &t1)) return a + t0 * (b - a);
  auto f = [&](const Vec2& p) { return (p - a).norm() + (b - p).norm(); };
  Vec2 best = r.closestPoint(a);
  double fb = f(best);
  const auto c = r.corners();
  constexpr double kPhi = 0.6180339887498949;
  for (int e = 0; e < 4; ++e) {
    const Vec2 u = c[static_cast<std::size_t>(e)];
    const Vec2 v = c[static_cast<std::size_t>((e + 1) % 4)];
    double lo = 0.0;
    double hi = 1.0;
    double x1 = hi - kPhi * (hi - lo);
    double x2 = lo + kPhi * (hi - lo);
    double f1 = f(u + x1 * (v - u));
    double f2 = f(u + x2 * (v - u));
    for (int it = 0; it < 60 && hi - lo > 1e-10; ++it) {
      if (f1 <= f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - kPhi * (hi - lo);
        f1 = f(u + x1 * (v - u));
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + kPhi * (hi - lo);
        f2 = f(u + x2 * (v - u));
      }
    }
    for (double x : {0.0, 0.5 * (lo + hi), 1.0}) {
      const Vec2 p = u + x * (v - u);
      if (f(p) < fb) {
        fb = f(p);
        best = p;
      }
    }
  }
  return best;
}

/// The goal cell a stage point lies in, shrunk to where a stage point may be (kStageDepth inside).
bool stageBox(const Decomposition& d, const Vec2& p, Rect* out) {
  const int c = d.locate(p);
  if (c < 0) return false;
  const Rect& r = d.cell(c).rect;
  const double in = std::max(kInside, std::min(kStageDepth, 0.45 * std::min(r.width(), r.height())));
  *out = r.inflated(-in);
  return out->xmin <= out->xmax && out->ymin <= out->ymax;
}

}  // namespace

std::vector<std::vector<Vec2>> shortenTask(const Decomposition& d, const std::vector<ProblemFactory>& stages,
                                           std::vector<std::vector<Vec2>> pieces, std::size_t iterations, Rng& rng,
                                           std::size_t* motion_checks) {
  const std::size_t n = pieces.size();
  if (n < 1 || stages.size() != n) return pieces;
  for (const auto& p : pieces) {
    if (p.size() < 2) return pieces;
  }
  std::size_t checks = 0;
  std::vector<std::unique_ptr<PlanningProblem>> problems(n);
  auto problem = [&](std::size_t k) -> const PlanningProblem& {
    if (!problems[k] || problems[k]->start() != pieces[k].front()) {
      if (problems[k]) checks += problems[k]->motionChecks();
      problems[k] = stages[k](pieces[k].front());
    }
    return *problems[k];
  };
  // Would p do as the point between stage k and stage k + 1, with a before it and b after it?
  // (a_is_start: a is stage k's start; after_b: the vertex after b, if any.)
  auto stagePointValid = [&](std::size_t k, const Vec2& p, bool a_is_start, const Vec2& a, const Vec2& b,
                             const Vec2* after_b, std::unique_ptr<PlanningProblem>* next_out) {
    const PlanningProblem& pk = problem(k);
    if (!pk.isGoal(p) || pk.isGoal(a) || p == a || p == b) return false;
    if (!pk.motionValid(a, p, a_is_start)) return false;
    auto next = stages[k + 1](p);
    const bool ok = next->motionValid(p, b, true) && (after_b == nullptr || next->motionValid(b, *after_b, false));
    checks += next->motionChecks();
    if (ok) *next_out = std::move(next);
    return ok;
  };
  auto total = [&]() {
    double len = 0.0;
    for (const auto& p : pieces) len += pathLength(p);
    return len;
  };
  // 1. Slide each stage point to where its two legs are shortest (bisecting back towards where it
  //    was while that is not valid), sweeping until nothing moves.
  auto slide = [&]() {
    bool moved_any = false;
    for (int sweep = 0; sweep < 8; ++sweep) {
      bool moved = false;
      for (std::size_t k = 0; k + 1 < n; ++k) {
        std::vector<Vec2>& pk = pieces[k];
        std::vector<Vec2>& pn = pieces[k + 1];
        const Vec2 e = pk.back();
        const Vec2 a = pk[pk.size() - 2];
        const Vec2 b = pn[1];
        Rect box;
        if (!stageBox(d, e, &box)) continue;
        const Vec2 target = bestMeetingPoint(box, a, b);
        const double before = (e - a).norm() + (b - e).norm();
        for (double lambda = 1.0; lambda > 1e-3; lambda *= 0.5) {
          const Vec2 p = e + lambda * (target - e);
          if ((p - a).norm() + (b - p).norm() >= before - 1e-9) break;
          std::unique_ptr<PlanningProblem> next;
          if (!stagePointValid(k, p, pk.size() == 2, a, b, nullptr, &next)) continue;
          pk.back() = p;
          pn.front() = p;
          checks += next->motionChecks();
          if (problems[k + 1]) checks += problems[k + 1]->motionChecks();
          problems[k + 1] = std::move(next);
          moved = true;
          break;
        }
      }
      // The end of the last stage: as close to the vertex before it as its goal cell allows.
      std::vector<Vec2>& last = pieces[n - 1];
      Rect box;
      if (stageBox(d, last.back(), &box)) {
        const Vec2 e = last.back();
        const Vec2 a = last[last.size() - 2];
        const Vec2 target = box.closestPoint(a);
        const PlanningProblem& pl = problem(n - 1);
        for (double lambda = 1.0; lambda > 1e-3; lambda *= 0.5) {
          const Vec2 p = e + lambda * (target - e);
          if ((p - a).norm() >= (e - a).norm() - 1e-9) break;
          if (p == a || !pl.isGoal(p) || !pl.motionValid(a, p, last.size() == 2)) continue;
          last.back() = p;
          moved = true;
          break;
        }
      }
      moved_any = moved_any || moved;
      if (!moved) break;
    }
    return moved_any;
  };
  slide();
  // 2. Random shortcuts across a stage boundary: from a point on stage k's piece to a point on
  //    stage k + 1's, the new stage point where the shortcut enters the goal cell.
  for (std::size_t it = 0; n > 1 && it < iterations * (n - 1); ++it) {
    const std::size_t k = static_cast<std::size_t>(rng.index(n - 1));
    std::vector<Vec2>& pk = pieces[k];
    std::vector<Vec2>& pn = pieces[k + 1];
    std::vector<double> ck(pk.size(), 0.0);
    std::vector<double> cn(pn.size(), 0.0);
    for (std::size_t i = 1; i < pk.size(); ++i) ck[i] = ck[i - 1] + (pk[i] - pk[i - 1]).norm();
    for (std::size_t i = 1; i < pn.size(); ++i) cn[i] = cn[i - 1] + (pn[i] - pn[i - 1]).norm();
    if (ck.back() <= 0.0 || cn.back() <= 0.0) continue;
    std::size_t ia = 0;
    std::size_t ib = 0;
    const Vec2 a = pointAt(pk, ck, rng.uniform() * ck.back(), &ia);
    const Vec2 b = pointAt(pn, cn, rng.uniform() * cn.back(), &ib);
    Rect box;
    if (!stageBox(d, pk.back(), &box)) continue;
    double t0 = 0.0;
    double t1 = 0.0;
    if (!clipSegment(a, b, box, &t0, &t1)) continue;
    const Vec2 e = a + t0 * (b - a);
    const double old_len = (ck.back() - (ck[ia] + (a - pk[ia]).norm())) + (cn[ib] + (b - pn[ib]).norm());
    if ((e - a).norm() + (b - e).norm() >= old_len - 1e-9) continue;
    const PlanningProblem& prob = problem(k);
    if (a != pk[ia] && !prob.motionValid(pk[ia], a, ia == 0)) continue;
    std::unique_ptr<PlanningProblem> next;
    const Vec2* after_b = ib + 1 < pn.size() && b != pn[ib + 1] ? &pn[ib + 1] : nullptr;
    if (!stagePointValid(k, e, a == pk.front(), a, b, after_b, &next)) continue;
    std::vector<Vec2> nk(pk.begin(), pk.begin() + static_cast<std::ptrdiff_t>(ia + 1));
    if (nk.back() != a) nk.push_back(a);
    nk.push_back(e);
    std::vector<Vec2> nn = {e};
    if (b != e) nn.push_back(b);
    for (std::size_t i = ib + 1; i < pn.size(); ++i) {
      if (nn.back() != pn[i]) nn.push_back(pn[i]);
    }
    if (nn.size() < 2) continue;
    pk.swap(nk);
    pn.swap(nn);
    checks += next->motionChecks();
    if (problems[k + 1]) checks += problems[k + 1]->motionChecks();
    problems[k + 1] = std::move(next);
  }
  // 3. Each stage shortened again from its new start, and the stage points slid once more.
  const double before = total();
  std::vector<std::vector<Vec2>> saved = pieces;
  for (std::size_t k = 0; k < n; ++k) {
    auto p = stages[k](pieces[k].front());
    shortcutStage(*p, &pieces[k], rng, 0);
    checks += p->motionChecks();
    if (k + 1 < n) pieces[k + 1].front() = pieces[k].back();
  }
  for (auto& p : problems) {
    if (p) checks += p->motionChecks();
    p.reset();
  }
  slide();
  if (total() > before) pieces = std::move(saved);
  for (const auto& p : problems) {
    if (p) checks += p->motionChecks();
  }
  if (motion_checks != nullptr) *motion_checks += checks;
  return pieces;
}

std::vector<std::vector<Vec2>> shortenStages(const Decomposition& d, const std::vector<ProblemFactory>& stages,
                                             std::vector<std::vector<Vec2>> pieces, const ShortenOptions& o,
                                             Rng& rng, ShortenStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  auto total = [](const std::vector<std::vector<Vec2>>& ps) {
    double len = 0.0;
    for (const auto& p : ps) len += pathLength(p);
    return len;
  };
  stats->length_before = total(pieces);
  if (pieces.size() != stages.size() || pieces.empty()) return pieces;
  auto shortcutAll = [&](std::vector<std::vector<Vec2>>* ps) {
    for (std::size_t k = 0; k < ps->size(); ++k) {
      if ((*ps)[k].size() < 2) continue;
      if (k > 0) (*ps)[k].front() = (*ps)[k - 1].back();
      const auto problem = stages[k]((*ps)[k].front());
      shortcutStage(*problem, &(*ps)[k], rng, o.iterations);
      stats->motion_checks += problem->motionChecks();
    }
  };
  shortcutAll(&pieces);

  // String pulling. Each stage's piece passes a channel of distinct cells (loops inside a stage
  // keep the DFA state, so they can go) that ends in the cell where the stage enters its goal.
  // The funnel algorithm gives the shortest path through a channel between fixed end points;
  // the points where stages meet slide along the portal into each goal, placed by golden-section
  // search (the geodesic distance in a simple polygon is convex along a segment).
  // Two channels to pull through: the cells the path passes, and (when given) the high-level
  // route's cells, whose homotopy class is the one the route search found shortest.
  std::vector<std::vector<Sleeve>> candidates(1);
  bool ok = true;
  for (const auto& piece : pieces) {
    Sleeve sl;
    if (!makeSleeve(d, piece, o.clearance + 1e-6, &sl)) {
      ok = false;
      break;
    }
    candidates[0].push_back(std::move(sl));
  }
  if (!ok) candidates.clear();
  if (o.channels != nullptr && o.channels->size() == pieces.size()) {
    std::vector<Sleeve> route;
    for (const auto& cells : *o.channels) {
      Sleeve sl;
      if (!makeSleeveFromCells(d, cells, o.clearance + 1e-6, &sl)) break;
      route.push_back(std::move(sl));
    }
    if (route.size() == pieces.size()) candidates.push_back(std::move(route));
  }
  if (o.task) {  // the same channels with the stage points just inside their goals
    const std::size_t n = candidates.size();
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<Sleeve> shallow = candidates[i];
      for (Sleeve& sl : shallow) sl.depth = std::max(kInside, std::min(kStageDepth, 0.45 * sl.extent));
      candidates.push_back(std::move(shallow));
    }
  }
  std::vector<std::vector<Vec2>> best;
  for (auto& sleeves : candidates) {
    auto pulled = pullAndRepair(d, stages, sleeves, pieces.front().front(), o.clearance, &stats->motion_checks);
    if (!pulled.empty() && (best.empty() || total(pulled) < total(best))) best = std::move(pulled);
  }
  if (!best.empty() && total(best) < total(pieces) - 1e-9) {
    pieces = std::move(best);
    stats->funnel_applied = true;
    shortcutAll(&pieces);
  }
  if (o.task) pieces = shortenTask(d, stages, std::move(pieces), o.iterations, rng, &stats->motion_checks);
  stats->length_after = total(pieces);
  stats->time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pieces;
}

}  // namespace ltlplan
