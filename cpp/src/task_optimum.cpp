#include "ltlplan/task_optimum.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>

namespace ltlplan {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Quadrant k around a point: 0 (+x, +y), 1 (-x, +y), 2 (-x, -y), 3 (+x, -y); k and k +- 1 are
/// adjacent (counter-clockwise order).
int quadrantOf(double sx, double sy) {
  if (sx > 0.0) return sy > 0.0 ? 0 : 3;
  return sy > 0.0 ? 1 : 2;
}

struct Local {
  std::array<int, 4> letter{};  // -1: not enterable (an obstacle, outside the bounds, a letter the DFA lacks)
};

struct Vertex {
  Vec2 p;
  bool grid = false;  // a point spaced along a region edge (not a corner)
  Local local;
};

class Solver {
 public:
  Solver(const Map& map, const Dfa& dfa, std::vector<Rect> obstacles, const Rect& bounds, double spacing, double eps,
         Clock::time_point deadline)
      : dfa_(dfa), obstacles_(std::move(obstacles)), bounds_(bounds), spacing_(spacing), probe_(0.25 * eps),
        deadline_(deadline), nq_(dfa.numStates()) {
    for (const Region& r : map.regions) {
      const int p = dfa.propositionIndex(r.name);
      if (p < 0) continue;
      const Rect c = r.rect.intersection(bounds_);
      region_rects_.push_back(r.rect);
      region_props_.push_back(p);
      if (c.xmin <= c.xmax && c.ymin <= c.ymax) clipped_.push_back(c);
    }
    addVertex(map.start, false);
    for (const Rect& o : obstacles_) {
      for (const Vec2& c : o.corners()) addVertex(c, false);
    }
    for (const Rect& r : clipped_) {
      for (const Vec2& c : r.corners()) addVertex(c, false);
      addEdgePoints(r);
    }
  }

  bool timedOut() const { return timed_out_; }
  std::size_t numVertices() const { return v_.size(); }
  std::size_t expanded() const { return expanded_; }

  /// Dijkstra over (vertex, quadrant, DFA state). Returns the length (inf when none) and the path.
  double solve(std::vector<Vec2>* path) {
    const std::size_t n = v_.size() * 4 * static_cast<std::size_t>(nq_);
    dist_.assign(n, kInf);
    parent_.assign(n, -1);
    std::vector<char> done(n, 0);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    best_ = kInf;
    best_node_ = -1;
    const Local& s = v_[0].local;
    for (int k = 0; k < 4; ++k) {
      if (s.letter[k] < 0) continue;
      const int q = dfa_.step(dfa_.initial(), s.letter[k]);
      if (q == dfa_.trap()) continue;
      relax(&heap, node(0, k, q), 0.0, -1);
    }
    std::vector<std::pair<int, int>> arrivals;
    std::vector<std::pair<int, int>> closure;
    while (!heap.empty()) {
      const auto [d, id] = heap.top();
      heap.pop();
      if (done[static_cast<std::size_t>(id)] != 0) continue;
      done[static_cast<std::size_t>(id)] = 1;
      if (d >= best_) break;
      if ((++expanded_ & 63) == 0 && Clock::now() > deadline_) {
        timed_out_ = true;
        return kInf;
      }
      const int vi = id / (4 * nq_);
      const int k = (id / nq_) % 4;
      const int q = id % nq_;
      const Vertex& v = v_[static_cast<std::size_t>(vi)];
      if (dfa_.isAccepting(q)) {
        candidate(d, id, v.p);
        continue;
      }
      // Around the point: into an adjacent quadrant, for free.
      for (const int k2 : {(k + 1) % 4, (k + 3) % 4}) {
        const int l = v.local.letter[static_cast<std::size_t>(k2)];
        if (l < 0) continue;
        const int q2 = dfa_.step(q, l);
        if (q2 != dfa_.trap()) relax(&heap, node(vi, k2, q2), d, id);
      }
      // Straight to every other vertex.
      for (std::size_t wi = 0; wi < v_.size(); ++wi) {
        if (static_cast<int>(wi) == vi) continue;
        const Vertex& w = v_[wi];
        const double len = (w.p - v.p).norm();
        if (d + len >= best_ || len == 0.0) continue;
        double t_acc = kInf;
        if (!walk(v.p, k, q, w.p, &w.local, &arrivals, &t_acc)) continue;
        if (t_acc < kInf) candidate(d + t_acc * len, id, v.p + t_acc * (w.p - v.p));
        for (const auto& [ka, qa] : arrivals) {
          if (!w.grid) {
            relax(&heap, node(static_cast<int>(wi), ka, qa), d + len, id);
            continue;
          }
          // A point on an edge is a bend only where the DFA changes state there.
          closure.clear();
          aroundPoint(w.local, ka, qa, &closure);
          for (const auto& [kc, qc] : closure) {
            if (qc != qa) relax(&heap, node(static_cast<int>(wi), kc, qc), d + len, id);
          }
        }
      }
      // Straight to the closest point of each region (the last visit needs no edge point).
      for (const Rect& r : clipped_) {
        const Vec2 x = r.closestPoint(v.p);
        const double len = (x - v.p).norm();
        if (len == 0.0 || d + len >= best_) continue;
        const Local lx = localAt(x);
        double t_acc = kInf;
        if (!walk(v.p, k, q, x, &lx, &arrivals, &t_acc)) continue;
        if (t_acc < kInf) candidate(d + t_acc * len, id, v.p + t_acc * (x - v.p));
        for (const auto& [ka, qa] : arrivals) {
          closure.clear();
          aroundPoint(lx, ka, qa, &closure);
          for (const auto& [kc, qc] : closure) {
            if (dfa_.isAccepting(qc)) candidate(d + len, id, x);
          }
        }
      }
    }
    if (best_node_ < 0) return kInf;
    path->clear();
    path->push_back(best_end_);
    for (int u = best_node_; u >= 0; u = parent_[static_cast<std::size_t>(u)]) {
      const Vec2& p = v_[static_cast<std::size_t>(u / (4 * nq_))].p;
      if (path->back() != p) path->push_back(p);
    }
    std::reverse(path->begin(), path->end());
    return best_;
  }

 private:
  int node(int v, int k, int q) const { return (v * 4 + k) * nq_ + q; }

  template <typename Heap>
  void relax(Heap* heap, int id, double d, int from) {
    if (d < dist_[static_cast<std::size_t>(id)]) {
      dist_[static_cast<std::size_t>(id)] = d;
      parent_[static_cast<std::size_t>(id)] = from;
      heap->push({d, id});
    }
  }

  void candidate(double cost, int from, const Vec2& end) {
    if (cost < best_) {
      best_ = cost;
      best_node_ = from;
      best_end_ = end;
    }
  }

  bool freePoint(const Vec2& p) const {
    if (!bounds_.contains(p)) return false;
    for (const Rect& o : obstacles_) {
      if (o.containsStrict(p)) return false;
    }
    return true;
  }

  /// The DFA letter of a point in an open face (-1 when the DFA has no such letter).
  int letterAt(const Vec2& p) const {
    std::vector<int>& props = props_scratch_;
    props.clear();
    for (std::size_t i = 0; i < region_rects_.size(); ++i) {
      if (region_rects_[i].containsStrict(p)) props.push_back(region_props_[i]);
    }
    std::sort(props.begin(), props.end());
    props.erase(std::unique(props.begin(), props.end()), props.end());
    return dfa_.letterIndexOfProps(props);
  }

  /// Letter of the face at p + probe * dir, or -1 where that is not free.
  int probeLetter(const Vec2& p, const Vec2& dir) const {
    const Vec2 x = p + probe_ * dir;
    return freePoint(x) ? letterAt(x) : -1;
  }

  Local localAt(const Vec2& p) const {
    Local l;
    l.letter[0] = probeLetter(p, Vec2(1, 1));
    l.letter[1] = probeLetter(p, Vec2(-1, 1));
    l.letter[2] = probeLetter(p, Vec2(-1, -1));
    l.letter[3] = probeLetter(p, Vec2(1, -1));
    return l;
  }

  void addVertex(const Vec2& p, bool grid) {
    if (!freePoint(p)) return;
    v_.push_back({p, grid, localAt(p)});
  }

  /// Points along the four edges of r: the corners, every place where another rectangle's edge
  /// meets it, and between those at most spacing_ apart.
  void addEdgePoints(const Rect& r) {
    for (int e = 0; e < 4; ++e) {
      const bool horizontal = e < 2;
      const double fixed = e == 0 ? r.ymin : e == 1 ? r.ymax : e == 2 ? r.xmin : r.xmax;
      const double lo = horizontal ? r.xmin : r.ymin;
      const double hi = horizontal ? r.xmax : r.ymax;
      std::vector<double> cuts = {lo, hi};
      auto meet = [&](const Rect& o) {
        const double a0 = horizontal ? o.ymin : o.xmin;
        const double a1 = horizontal ? o.ymax : o.xmax;
        if (!(a0 <= fixed && fixed <= a1)) return;
        for (double c : {horizontal ? o.xmin : o.ymin, horizontal ? o.xmax : o.ymax}) {
          if (c > lo && c < hi) cuts.push_back(c);
        }
      };
      for (const Rect& o : clipped_) meet(o);
      for (const Rect& o : obstacles_) meet(o);
      meet(bounds_);
      std::sort(cuts.begin(), cuts.end());
      cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
      for (std::size_t i = 0; i < cuts.size(); ++i) {
        auto at = [&](double s) { return horizontal ? Vec2(s, fixed) : Vec2(fixed, s); };
        if (i > 0 && i + 1 < cuts.size()) addVertex(at(cuts[i]), true);
        if (i + 1 == cuts.size()) break;
        const double len = cuts[i + 1] - cuts[i];
        const int pieces = std::max(1, static_cast<int>(std::ceil(len / spacing_ - 1e-9)));
        for (int j = 1; j < pieces; ++j) addVertex(at(cuts[i] + len * j / pieces), true);
      }
    }
  }

  /// The (quadrant, state) pairs reachable around a point from (k, q), moving between adjacent
  /// enterable quadrants.
  void aroundPoint(const Local& l, int k, int q, std::vector<std::pair<int, int>>* out) const {
    const std::size_t start = out->size();
    auto add = [&](int kk, int qq) {
      for (std::size_t i = start; i < out->size(); ++i) {
        if ((*out)[i].first == kk && (*out)[i].second == qq) return;
      }
      out->push_back({kk, qq});
    };
    add(k, q);
    for (std::size_t i = start; i < out->size(); ++i) {
      const auto [kk, qq] = (*out)[i];
      for (const int k2 : {(kk + 1) % 4, (kk + 3) % 4}) {
        const int let = l.letter[static_cast<std::size_t>(k2)];
        if (let < 0) continue;
        const int q2 = dfa_.step(qq, let);
        if (q2 != dfa_.trap()) add(k2, q2);
      }
    }
  }

  /// Step the DFA along a -> b, leaving a in quadrant k with state q. False when the segment
  /// is blocked or no run survives. *arrivals: (quadrant at b, state) pairs, before the moves
  /// around b. *t_acc: the earliest fraction of the segment where a run is accepting.
  bool walk(const Vec2& a, int k, int q, const Vec2& b, const Local* at_b, std::vector<std::pair<int, int>>* arrivals,
            double* t_acc) const {
    arrivals->clear();
    if (!bounds_.contains(b)) return false;
    for (const Rect& o : obstacles_) {
      if (segmentCrossesInterior(a, b, o)) return false;
    }
    const Vec2 d = b - a;
    const double len = d.norm();
    const Vec2 u = d / len;
    const Vec2 nrm(-u.y(), u.x());
    const bool axis = std::abs(d.x()) <= 1e-12 * len || std::abs(d.y()) <= 1e-12 * len;
    const int sides = axis ? 2 : 1;
    // Side s of the segment: 0 left, 1 right (one side when it is diagonal).
    auto sideVec = [&](int s) { return axis ? (s == 0 ? nrm : Vec2(-nrm)) : Vec2(0, 0); };
    auto depart = [&](int s) {
      const Vec2 x = u + sideVec(s);
      return quadrantOf(x.x(), x.y());
    };
    auto arrive = [&](int s) {
      const Vec2 x = -u + sideVec(s);
      return quadrantOf(x.x(), x.y());
    };
    std::vector<double>& ts = ts_scratch_;
    ts.assign({0.0, 1.0});
    for (const Rect& r : region_rects_) {
      double t0 = 0.0;
      double t1 = 0.0;
      if (!clipSegment(a, b, r, &t0, &t1)) continue;
      if (t0 > 0.0 && t0 < 1.0) ts.push_back(t0);
      if (t1 > 0.0 && t1 < 1.0) ts.push_back(t1);
    }
    std::sort(ts.begin(), ts.end());
    std::size_t m = 1;
    for (std::size_t i = 1; i < ts.size(); ++i) {
      if ((ts[i] - ts[m - 1]) * len > 1e-12) ts[m++] = ts[i];
    }
    ts.resize(m);
    if (ts.back() < 1.0) ts.back() = 1.0;
    // cur[s * nq + q]: a run on side s of the current sub-interval in state q.
    std::vector<char>& cur = cur_scratch_;
    std::vector<char>& next = next_scratch_;
    cur.assign(static_cast<std::size_t>(2 * nq_), 0);
    *t_acc = kInf;
    std::vector<std::pair<int, int>>& here = here_scratch_;
    std::array<int, 2> side_letter{};
    auto enter = [&](std::size_t i, const std::vector<std::pair<int, int>>& at_point, std::vector<char>* into) {
      // Runs entering sub-interval i from the quadrants at its start, then switching sides.
      const Vec2 mid = a + 0.5 * (ts[i] + ts[i + 1]) * d;
      for (int s = 0; s < sides; ++s) side_letter[static_cast<std::size_t>(s)] = axis ? probeLetter(mid, sideVec(s)) : (freePoint(mid) ? letterAt(mid) : -1);
      into->assign(static_cast<std::size_t>(2 * nq_), 0);
      std::vector<int> stack;
      for (const auto& [kk, qq] : at_point) {
        for (int s = 0; s < sides; ++s) {
          const int let = side_letter[static_cast<std::size_t>(s)];
          if (depart(s) != kk || let < 0) continue;
          const int q2 = dfa_.step(qq, let);
          if (q2 == dfa_.trap() || (*into)[static_cast<std::size_t>(s * nq_ + q2)] != 0) continue;
          (*into)[static_cast<std::size_t>(s * nq_ + q2)] = 1;
          stack.push_back(s * nq_ + q2);
        }
      }
      while (!stack.empty()) {  // along the sub-interval the path may cross it to the other side
        const int x = stack.back();
        stack.pop_back();
        const int s2 = 1 - x / nq_;
        if (s2 >= sides) continue;
        const int let = side_letter[static_cast<std::size_t>(s2)];
        if (let < 0) continue;
        const int q2 = dfa_.step(x % nq_, let);
        if (q2 == dfa_.trap() || (*into)[static_cast<std::size_t>(s2 * nq_ + q2)] != 0) continue;
        (*into)[static_cast<std::size_t>(s2 * nq_ + q2)] = 1;
        stack.push_back(s2 * nq_ + q2);
      }
      for (int x = 0; x < 2 * nq_; ++x) {
        if ((*into)[static_cast<std::size_t>(x)] != 0 && dfa_.isAccepting(x % nq_)) *t_acc = std::min(*t_acc, ts[i]);
      }
    };
    here.assign({{k, q}});
    for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
      enter(i, here, &cur);
      if (i + 2 == ts.size()) break;
      // The breakpoint between sub-intervals i and i + 1: arrive, move around it, leave.
      const Vec2 p = a + ts[i + 1] * d;
      const Local lp = localAt(p);
      here.clear();
      for (int x = 0; x < 2 * nq_; ++x) {
        if (cur[static_cast<std::size_t>(x)] == 0) continue;
        const int ka = arrive(x / nq_);
        if (lp.letter[static_cast<std::size_t>(ka)] < 0) continue;
        const std::size_t before = here.size();
        aroundPoint(lp, ka, x % nq_, &here);
        for (std::size_t j = before; j < here.size(); ++j) {
          if (dfa_.isAccepting(here[j].second)) *t_acc = std::min(*t_acc, ts[i + 1]);
        }
      }
      if (here.empty()) return false;
    }
    (void)next;
    for (int x = 0; x < 2 * nq_; ++x) {
      if (cur[static_cast<std::size_t>(x)] == 0) continue;
      const int ka = arrive(x / nq_);
      if (at_b->letter[static_cast<std::size_t>(ka)] < 0) continue;
      const std::pair<int, int> pr{ka, x % nq_};
      if (std::find(arrivals->begin(), arrivals->end(), pr) == arrivals->end()) arrivals->push_back(pr);
    }
    return !arrivals->empty() || *t_acc < kInf;
  }

  const Dfa& dfa_;
  std::vector<Rect> obstacles_;
  Rect bounds_;
  double spacing_;
  double probe_;
  Clock::time_point deadline_;
  int nq_;
  std::vector<Rect> region_rects_;
  std::vector<int> region_props_;
  std::vector<Rect> clipped_;
  std::vector<Vertex> v_;
  std::vector<double> dist_;
  std::vector<int> parent_;
  double best_ = kInf;
  int best_node_ = -1;
  Vec2 best_end_ = Vec2::Zero();
  bool timed_out_ = false;
  std::size_t expanded_ = 0;
  mutable std::vector<int> props_scratch_;
  mutable std::vector<double> ts_scratch_;
  mutable std::vector<char> cur_scratch_;
  mutable std::vector<char> next_scratch_;
  mutable std::vector<std::pair<int, int>> here_scratch_;
};

/// The most state changes an accepting run can make (longest path between distinct states,
/// the trap left out); -1 when the states have a cycle.
int longestChain(const Dfa& dfa) {
  const int n = dfa.numStates();
  std::vector<int> memo(static_cast<std::size_t>(n), -2);  // -2 unknown, -3 on the stack
  bool cyclic = false;
  std::function<int(int)> go = [&](int q) -> int {
    int& m = memo[static_cast<std::size_t>(q)];
    if (m >= 0) return m;
    if (m == -3) {
      cyclic = true;
      return 0;
    }
    m = -3;
    int best = 0;
    for (int l = 0; l < dfa.numLetters(); ++l) {
      const int q2 = dfa.step(q, l);
      if (q2 == q || q2 == dfa.trap()) continue;
      best = std::max(best, 1 + go(q2));
    }
    memo[static_cast<std::size_t>(q)] = best;
    return best;
  };
  const int k = go(dfa.initial());
  return cyclic ? -1 : k;
}

}  // namespace

TaskOptimum taskOptimum(const Map& map, const Dfa& dfa, const TaskOptimumOptions& options) {
  const auto t0 = Clock::now();
  if (!(options.spacing >= 0.0) || !std::isfinite(options.spacing)) {
    throw std::invalid_argument("spacing: must be a finite number >= 0 (metres; 0 = automatic)");
  }
  if (options.corner_steps < 1 || options.corner_steps > 64) throw std::invalid_argument("corner_steps: must be 1 to 64");
  if (!(options.timeout_s > 0.0)) throw std::invalid_argument("timeout_s: must be > 0 (seconds)");
  for (const auto& p : dfa.propositions()) {
    if (map.regionIndex(p) < 0) throw std::invalid_argument("dfa: proposition '" + p + "' is not a region of the map");
  }
  for (const Region& r : map.regions) {
    if (r.isPolygon()) {
      throw std::invalid_argument("map: the task optimum supports rectangle regions only so far; region '" + r.name +
                                  "' is a polygon (polygon obstacles are fine)");
    }
  }
  for (int q = 0; q < dfa.numStates(); ++q) {
    for (int l = 0; l < dfa.numLetters(); ++l) {
      const int q1 = dfa.step(q, l);
      if (dfa.step(q1, l) != q1) {
        throw std::invalid_argument("task optimum: the DFA changes state on a repeated letter " + dfa.letterString(l) +
                                    " (state " + std::to_string(q) + "); the optimum is defined for tasks whose runs "
                                    "ignore repeated letters (no X)");
      }
    }
  }
  const Rect& ws = map.workspace;
  const double scale = std::max({1.0, ws.width(), ws.height()});
  const double eps = 1e-9 * scale;
  TaskOptimum out;
  out.spacing = options.spacing > 0.0 ? options.spacing : std::max(ws.width(), ws.height()) / 1000.0;
  const int chain = longestChain(dfa);
  out.lower_certified = chain >= 0;
  const Rect bounds = map.configurationBounds().inflated(-eps);
  const double r = map.robot_radius;
  // Obstacle models: for a point robot the rectangles; else the rectangles grown by the radius
  // with stepped corners, inside the round corners (lower) and around them (upper).
  auto model = [&](bool around) {
    std::vector<Rect> obs;
    const int n = options.corner_steps;
    for (const Obstacle& o : map.obstacles) {
      const Rect& x = o.rect;
      if (!(r > 0.0)) {
        obs.push_back(x.inflated(eps));
        continue;
      }
      const int steps = around ? n : n + 1;
      for (int i = 0; i < steps; ++i) {
        const double a0 = 0.5 * M_PI * i / n;
        const double a1 = around ? 0.5 * M_PI * (i + 1) / n : a0;
        const double gx = r * std::cos(a0);
        const double gy = r * std::sin(a1);
        obs.push_back(Rect(x.xmin - gx, x.ymin - gy, x.xmax + gx, x.ymax + gy).inflated(eps));
      }
    }
    return obs;
  };
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeout_s));
  if (!bounds.contains(map.start)) {
    out.message = "the start is outside the workspace shrunk by the robot radius";
    return out;
  }
  Solver upper(map, dfa, model(true), bounds, out.spacing, eps, deadline);
  std::vector<Vec2> path;
  const double u = upper.solve(&path);
  out.vertices = upper.numVertices();
  out.expanded = upper.expanded();
  double l = u;
  if (r > 0.0 && std::isfinite(u)) {
    Solver lower(map, dfa, model(false), bounds, out.spacing, eps, deadline);
    std::vector<Vec2> lp;
    l = lower.solve(&lp);
    out.vertices += lower.numVertices();
    out.expanded += lower.expanded();
    out.timed_out = lower.timedOut();
  }
  out.timed_out = out.timed_out || upper.timedOut();
  out.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (out.timed_out) {
    out.message = "the time budget (timeout_s) ran out";
    return out;
  }
  if (!std::isfinite(u)) {
    out.message = "no path satisfies the task";
    return out;
  }
  out.found = true;
  out.upper = u;
  out.path = std::move(path);
  out.events = chain >= 0 ? chain : static_cast<int>(out.path.size());
  // Each state change the optimum makes at a bend off the graph's points costs at most one
  // spacing (to the nearest point on the same piece of edge and back); the grown eps adds a hair.
  out.lower = std::max(0.0, l - out.events * out.spacing - 4.0 * eps * static_cast<double>(out.path.size() + 1));
  return out;
}

}  // namespace ltlplan
