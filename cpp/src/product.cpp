#include "ltlplan/product.hpp"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdint>
#include <deque>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <unordered_map>

namespace ltlplan {

namespace {

/// The high-level searches and their names, the one list of them (in highLevelNames() order).
struct HighLevelName {
  HighLevel value;
  const char* name;
};
constexpr HighLevelName kHighLevels[] = {
    {HighLevel::Dijkstra, "dijkstra"}, {HighLevel::Bfs, "bfs"}, {HighLevel::None, "none"}};

}  // namespace

std::string toString(HighLevel h) {
  for (const HighLevelName& e : kHighLevels) {
    if (e.value == h) return e.name;
  }
  return "?";
}

const std::vector<std::string>& highLevelNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const HighLevelName& e : kHighLevels) names.emplace_back(e.name);
    return names;
  }();
  return kNames;
}

HighLevel highLevelFromString(const std::string& s) {
  for (const HighLevelName& e : kHighLevels) {
    if (s == e.name) return e.value;
  }
  std::string names;
  for (const auto& n : highLevelNames()) names += (names.empty() ? "\"" : ", \"") + n + "\"";
  throw std::invalid_argument("high_level: '" + s + "' is not one of " + names);
}

std::string toString(SearchStatus s) {
  switch (s) {
    case SearchStatus::Solved: return "solved";
    case SearchStatus::Unsatisfiable: return "unsatisfiable";
    case SearchStatus::BudgetExhausted: return "budget_exhausted";
  }
  return "?";
}

Dfa visitDfa(const Dfa& task, const std::vector<VisitLetter>& letters, std::vector<int>* letter_index) {
  const auto& props = task.propositions();
  const int np = static_cast<int>(props.size());
  // Propositions: the task's, then "name?" for every proposition that is ever uncertain.
  std::vector<int> band_prop(static_cast<std::size_t>(np), -1);
  std::vector<std::string> names = props;
  for (const VisitLetter& l : letters) {
    for (int p : l.uncertain) {
      if (band_prop[static_cast<std::size_t>(p)] < 0) band_prop[static_cast<std::size_t>(p)] = 0;
    }
  }
  for (int p = 0; p < np; ++p) {
    if (band_prop[static_cast<std::size_t>(p)] == 0) {
      band_prop[static_cast<std::size_t>(p)] = static_cast<int>(names.size());
      names.push_back(props[static_cast<std::size_t>(p)] + "?");
    }
  }
  auto propNames = [&](const std::vector<int>& idx) {
    std::vector<std::string> out;
    for (int p : idx) out.push_back(props[static_cast<std::size_t>(p)]);
    return out;
  };
  // Letters: the task's own (definite), then the distinct three-valued ones; each letter's
  // completions as task letter indices.
  std::vector<std::vector<std::string>> out_letters = task.letters();
  std::vector<std::vector<int>> completions;
  for (int l = 0; l < task.numLetters(); ++l) completions.push_back({l});
  std::map<std::pair<std::vector<int>, std::vector<int>>, int> seen;
  if (letter_index != nullptr) letter_index->assign(letters.size(), -1);
  for (std::size_t i = 0; i < letters.size(); ++i) {
    const VisitLetter& vl = letters[i];
    int index = -1;
    if (vl.uncertain.empty()) {
      index = task.letterIndexOfProps(vl.definite);
      if (index < 0) {
        std::string n;
        for (const auto& x : propNames(vl.definite)) n += (n.empty() ? "" : ", ") + x;
        throw std::invalid_argument("dfa: the letter {" + n + "} is not in the DFA's alphabet");
      }
    } else {
      const auto key = std::make_pair(vl.definite, vl.uncertain);
      const auto it = seen.find(key);
      if (it != seen.end()) {
        index = it->second;
      } else {
        if (vl.uncertain.size() > 12) {
          throw std::invalid_argument("visit_depth: a cell lies in the visit bands of more than 12 regions at once");
        }
        std::vector<int> comp;
        const std::size_t n = vl.uncertain.size();
        for (std::size_t mask = 0; mask < (std::size_t{1} << n); ++mask) {
          std::vector<int> pset = vl.definite;
          for (std::size_t k = 0; k < n; ++k) {
            if ((mask >> k) & 1U) pset.push_back(vl.uncertain[k]);
          }
          std::sort(pset.begin(), pset.end());
          const int tl = task.letterIndexOfProps(pset);
          if (tl < 0) {
            std::string nm;
            for (const auto& x : propNames(pset)) nm += (nm.empty() ? "" : ", ") + x;
            throw std::invalid_argument("dfa: the letter {" + nm +
                                        "} (a cell in a region's visit band) is not in the DFA's alphabet; build the "
                                        "DFA over the map's letters (ltlplan.ltl.to_dfa(formula, "
                                        "letters=decomposition.letters()))");
          }
          comp.push_back(tl);
        }
        std::sort(comp.begin(), comp.end());
        comp.erase(std::unique(comp.begin(), comp.end()), comp.end());
        index = static_cast<int>(out_letters.size());
        std::vector<std::string> ln = propNames(vl.definite);
        for (int p : vl.uncertain) ln.push_back(names[static_cast<std::size_t>(band_prop[static_cast<std::size_t>(p)])]);
        out_letters.push_back(std::move(ln));
        completions.push_back(std::move(comp));
        seen.emplace(key, index);
      }
    }
    if (letter_index != nullptr) (*letter_index)[i] = index;
  }
  // States: the task's, then the reachable sets of them.
  const int nq = task.numStates();
  const int trap = task.trap();
  std::vector<std::vector<int>> sets;
  std::map<std::vector<int>, int> set_index;
  for (int q = 0; q < nq; ++q) {
    sets.push_back({q});
    set_index.emplace(std::vector<int>{q}, q);
  }
  constexpr std::size_t kMaxStates = 100000;
  std::vector<std::vector<int>> table;
  std::vector<int> succ;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    std::vector<int> row(out_letters.size(), 0);
    for (std::size_t l = 0; l < out_letters.size(); ++l) {
      succ.clear();
      for (int q : sets[s]) {
        for (int tl : completions[l]) succ.push_back(task.step(q, tl));
      }
      std::sort(succ.begin(), succ.end());
      succ.erase(std::unique(succ.begin(), succ.end()), succ.end());
      if (trap >= 0 && std::binary_search(succ.begin(), succ.end(), trap)) succ.assign(1, trap);
      auto it = set_index.find(succ);
      if (it == set_index.end()) {
        if (sets.size() >= kMaxStates) {
          throw std::invalid_argument("visit_depth: reading the task with visit bands needs more than 100000 automaton "
                                      "states; use visit_depth 0");
        }
        it = set_index.emplace(succ, static_cast<int>(sets.size())).first;
        sets.push_back(succ);
      }
      row[l] = it->second;
    }
    table.push_back(std::move(row));
  }
  std::vector<int> accepting;
  std::vector<std::string> formulas;
  const auto& tf = task.stateFormulas();
  for (std::size_t s = 0; s < sets.size(); ++s) {
    bool all = true;
    for (int q : sets[s]) all = all && task.isAccepting(q);
    if (all) accepting.push_back(static_cast<int>(s));
    if (!tf.empty()) {
      if (sets[s].size() == 1) {
        formulas.push_back(tf[static_cast<std::size_t>(sets[s][0])]);
      } else {
        std::string f;
        for (int q : sets[s]) f += (f.empty() ? "" : " | ") + ("(" + tf[static_cast<std::size_t>(q)] + ")");
        formulas.push_back("one of: " + f);
      }
    }
  }
  return Dfa(names, out_letters, static_cast<int>(sets.size()), task.initial(), accepting, table,
             trap >= 0 ? trap : -2, formulas);
}

TransitionSystem::TransitionSystem(const Decomposition& decomposition, const Dfa& dfa)
    : decomposition_(decomposition.shared_from_this()), task_dfa_(std::make_shared<const Dfa>(dfa)) {
  bind();
}

TransitionSystem::TransitionSystem(std::shared_ptr<const Decomposition> decomposition, std::shared_ptr<const Dfa> dfa)
    : decomposition_(std::move(decomposition)), task_dfa_(std::move(dfa)) {
  if (!decomposition_) throw std::invalid_argument("transition system: decomposition is null");
  if (!task_dfa_) throw std::invalid_argument("transition system: dfa is null");
  bind();
}

void TransitionSystem::bind() {
  const Decomposition& decomposition = *decomposition_;
  const Dfa& dfa = *task_dfa_;
  dfa_ = task_dfa_;
  const Map& m = decomposition.map();
  std::vector<int> region_to_prop(m.regions.size(), -1);
  for (const auto& p : dfa.propositions()) {
    const int r = m.regionIndex(p);
    if (r < 0) {
      std::string names;
      for (const auto& n : m.regionNames()) names += (names.empty() ? "" : ", ") + n;
      throw std::invalid_argument("dfa: proposition '" + p + "' is not a region of the map (regions: " +
                                  names + ")");
    }
    region_to_prop[static_cast<std::size_t>(r)] = dfa.propositionIndex(p);
  }
  cell_task_letter_.resize(static_cast<std::size_t>(decomposition.numCells()));
  std::vector<VisitLetter> visit_letters;
  bool bands = false;
  if (decomposition.hasVisitBands()) visit_letters.resize(static_cast<std::size_t>(decomposition.numCells()));
  std::vector<int> props;
  for (const Cell& c : decomposition.cells()) {
    props.clear();
    for (int r : c.labels) {
      const int p = region_to_prop[static_cast<std::size_t>(r)];
      if (p >= 0) props.push_back(p);
    }
    std::sort(props.begin(), props.end());
    const int l = dfa.letterIndexOfProps(props);
    if (l < 0) {
      std::string names;
      for (int p : props) names += (names.empty() ? "" : ", ") + dfa.propositions()[static_cast<std::size_t>(p)];
      throw std::invalid_argument("dfa: the letter {" + names + "} of cell " + std::to_string(c.id) + " " +
                                  c.rect.str() +
                                  " is not in the DFA's alphabet; build the DFA over the map's letters "
                                  "(ltlplan.ltl.to_dfa(formula, letters=decomposition.letters()))");
    }
    cell_task_letter_[static_cast<std::size_t>(c.id)] = l;
    if (!visit_letters.empty()) {
      VisitLetter& vl = visit_letters[static_cast<std::size_t>(c.id)];
      for (int r : c.labels) {
        const int p = region_to_prop[static_cast<std::size_t>(r)];
        if (p < 0) continue;
        if (std::binary_search(c.visits.begin(), c.visits.end(), r)) {
          vl.definite.push_back(p);
        } else {
          vl.uncertain.push_back(p);
        }
      }
      std::sort(vl.definite.begin(), vl.definite.end());
      std::sort(vl.uncertain.begin(), vl.uncertain.end());
      bands = bands || !vl.uncertain.empty();
    }
  }
  if (!bands) {
    cell_letter_ = cell_task_letter_;
    return;
  }
  dfa_ = std::make_shared<const Dfa>(visitDfa(dfa, visit_letters, &cell_letter_));
}

int TransitionSystem::initialDfaState() const {
  return dfa_->step(dfa_->initial(), cellLetter(decomposition_->startCell()));
}

std::vector<std::string> TransitionSystem::propositionsWithoutCells() const {
  std::set<int> carried;
  const Map& m = decomposition_->map();
  for (const Cell& c : decomposition_->cells()) {
    for (int r : c.labels) carried.insert(r);
  }
  std::vector<std::string> out;
  for (const auto& p : task_dfa_->propositions()) {
    if (carried.count(m.regionIndex(p)) == 0) out.push_back(p);
  }
  return out;
}

namespace {

/// The label sets (region indices, sorted) the cells' letters complete to: a cell's visited
/// regions plus any subset of the regions it is in without visiting them.
std::set<std::vector<int>> letterSets(const Decomposition& decomposition) {
  std::set<std::vector<int>> seen;
  seen.insert({});
  std::vector<int> band;
  for (const Cell& c : decomposition.cells()) {
    if (c.visits.size() == c.labels.size()) {
      seen.insert(c.labels);
      continue;
    }
    band.clear();
    std::set_difference(c.labels.begin(), c.labels.end(), c.visits.begin(), c.visits.end(), std::back_inserter(band));
    const std::size_t n = std::min<std::size_t>(band.size(), 12);  // visitDfa refuses more
    for (std::size_t mask = 0; mask < (std::size_t{1} << n); ++mask) {
      std::vector<int> l = c.visits;
      for (std::size_t k = 0; k < n; ++k) {
        if ((mask >> k) & 1U) l.push_back(band[k]);
      }
      std::sort(l.begin(), l.end());
      seen.insert(std::move(l));
    }
  }
  return seen;
}

}  // namespace

std::vector<std::vector<std::string>> mapLetters(const Decomposition& decomposition) {
  std::vector<std::vector<std::string>> out;
  for (const auto& l : letterSets(decomposition)) {
    std::vector<std::string> names;
    for (int r : l) names.push_back(decomposition.map().regions[static_cast<std::size_t>(r)].name);
    std::sort(names.begin(), names.end());
    out.push_back(std::move(names));
  }
  return out;
}

std::string alphabetKey(const Decomposition& decomposition) {
  // Region names are identifiers, so ',', ';' and '|' separate them unambiguously.
  std::string k;
  for (const Region& r : decomposition.map().regions) k += r.name + ",";
  k += "|;";  // the empty letter
  if (!decomposition.hasVisitBands()) {
    std::vector<const std::vector<int>*> sets;
    sets.reserve(decomposition.cells().size());
    for (const Cell& c : decomposition.cells()) {
      if (!c.labels.empty()) sets.push_back(&c.labels);
    }
    std::sort(sets.begin(), sets.end(), [](const auto* a, const auto* b) { return *a < *b; });
    const std::vector<int>* last = nullptr;
    for (const auto* s : sets) {
      if (last != nullptr && *s == *last) continue;
      last = s;
      for (int r : *s) k += std::to_string(r) + ",";
      k += ";";
    }
    return k;
  }
  for (const auto& s : letterSets(decomposition)) {
    if (s.empty()) continue;
    for (int r : s) k += std::to_string(r) + ",";
    k += ";";
  }
  return k;
}

std::vector<Stage> splitStages(const std::vector<RouteStep>& steps) {
  std::vector<Stage> stages;
  for (const RouteStep& s : steps) {
    if (stages.empty() || stages.back().dfa_state != s.dfa_state) {
      if (!stages.empty()) stages.back().target_cell = s.cell;
      stages.push_back({s.dfa_state, {}, -1});
    }
    stages.back().cells.push_back(s.cell);
  }
  return stages;
}

namespace {

using Clock = std::chrono::steady_clock;

/// Product-state bookkeeping: dense arrays for small products, a hash map beyond.
class StateTable {
 public:
  explicit StateTable(std::uint64_t n) : dense_(n <= kDenseLimit) {
    if (dense_) {
      parent_.assign(static_cast<std::size_t>(n), kUnseen);
      dist_.assign(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
    }
  }
  bool seen(std::uint64_t s) const {
    if (dense_) return parent_[static_cast<std::size_t>(s)] != kUnseen;
    return sparse_.count(s) != 0;
  }
  double dist(std::uint64_t s) const {
    if (dense_) return dist_[static_cast<std::size_t>(s)];
    const auto it = sparse_.find(s);
    return it == sparse_.end() ? std::numeric_limits<double>::infinity() : it->second.second;
  }
  std::int64_t parent(std::uint64_t s) const {
    if (dense_) return parent_[static_cast<std::size_t>(s)];
    return sparse_.at(s).first;
  }
  void set(std::uint64_t s, std::int64_t parent, double d) {
    if (dense_) {
      parent_[static_cast<std::size_t>(s)] = parent;
      dist_[static_cast<std::size_t>(s)] = d;
    } else {
      sparse_[s] = {parent, d};
    }
  }
  static constexpr std::int64_t kUnseen = -2;
  static constexpr std::int64_t kRoot = -1;

 private:
  static constexpr std::uint64_t kDenseLimit = std::uint64_t{1} << 25;
  bool dense_;
  std::vector<std::int64_t> parent_;
  std::vector<double> dist_;
  std::unordered_map<std::uint64_t, std::pair<std::int64_t, double>> sparse_;
};

/// Every portal cut into pieces of at most `step` metres (one piece each when step is 0).
class PortalPieces {
 public:
  PortalPieces(const Decomposition& d, double step, int max_pieces) {
    const auto& edges = d.edges();
    auto count = [&](const CellEdge& edge) {
      std::int64_t k = step > 0.0 ? std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(edge.width() / step))) : 1;
      return max_pieces > 0 ? std::min<std::int64_t>(k, max_pieces) : k;
    };
    std::size_t total = 0;
    for (const CellEdge& edge : edges) total += static_cast<std::size_t>(count(edge));
    first_.reserve(edges.size() + 1);
    mid_.reserve(total);
    cell_.reserve(total);
    from_.reserve(total);
    first_.push_back(0);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const CellEdge& edge = edges[e];
      const std::int64_t k = count(edge);
      for (std::int64_t i = 0; i < k; ++i) {
        const double t = (static_cast<double>(i) + 0.5) / static_cast<double>(k);
        mid_.push_back(edge.a + t * (edge.b - edge.a));
        cell_.push_back(edge.to);
        from_.push_back(edge.from);
      }
      first_.push_back(static_cast<std::int64_t>(mid_.size()));
    }
  }
  std::size_t size() const { return mid_.size(); }
  std::int64_t first(int edge) const { return first_[static_cast<std::size_t>(edge)]; }
  const Vec2& midpoint(std::int64_t piece) const { return mid_[static_cast<std::size_t>(piece)]; }
  /// The cell a piece's portal leads into.
  int cell(std::int64_t piece) const { return cell_[static_cast<std::size_t>(piece)]; }
  /// The cell a piece's portal leaves.
  int fromCell(std::int64_t piece) const { return from_[static_cast<std::size_t>(piece)]; }

 private:
  std::vector<std::int64_t> first_;
  std::vector<Vec2> mid_;
  std::vector<int> cell_;
  std::vector<int> from_;
};

/// Distance from a point to the nearest cell whose letter moves the DFA out of state q
/// (0 in accepting states, infinity when no cell can move q). Cells are listed lazily per state.
class ProgressHeuristic {
 public:
  ProgressHeuristic(const TransitionSystem& ts, const std::vector<bool>& blocked)
      : ts_(ts), blocked_(blocked), cells_(static_cast<std::size_t>(ts.dfa().numStates())),
        kind_(static_cast<std::size_t>(ts.dfa().numStates()), Kind::Unknown) {}

  double operator()(const Vec2& p, int q) {
    const Dfa& dfa = ts_.dfa();
    if (dfa.isAccepting(q)) return 0.0;
    const auto i = static_cast<std::size_t>(q);
    if (kind_[i] == Kind::Unknown) {
      const Decomposition& d = ts_.decomposition();
      for (int c = 0; c < d.numCells(); ++c) {
        if (!blocked_.empty() && blocked_[static_cast<std::size_t>(c)]) continue;
        const int q2 = dfa.step(q, ts_.cellLetter(c));
        if (q2 != q && q2 != dfa.trap()) cells_[i].push_back(d.cell(c).rect);
      }
      kind_[i] = cells_[i].empty() ? Kind::Dead : cells_[i].size() > kMaxCells ? Kind::Unguided : Kind::Cells;
    }
    switch (kind_[i]) {
      case Kind::Dead: return std::numeric_limits<double>::infinity();
      case Kind::Unguided: return 0.0;  // too many cells to scan
      default: break;
    }
    double best = std::numeric_limits<double>::infinity();
    for (const Rect& r : cells_[i]) best = std::min(best, pointRectDistance(p, r));
    return best;
  }

 private:
  enum class Kind : std::uint8_t { Unknown, Cells, Unguided, Dead };
  static constexpr std::size_t kMaxCells = 256;
  const TransitionSystem& ts_;
  const std::vector<bool>& blocked_;
  std::vector<std::vector<Rect>> cells_;
  std::vector<Kind> kind_;
};

/// A 4-ary min-heap: half the depth of a binary heap, so a push or pop touches fewer cache
/// lines. Pops in the order of T's operator< (a total order here), as std::priority_queue would.
template <typename T>
class QuadHeap {
 public:
  bool empty() const { return v_.empty(); }
  const T& top() const { return v_.front(); }
  void push(const T& x) {
    std::size_t i = v_.size();
    v_.push_back(x);
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!(x < v_[parent])) break;
      v_[i] = v_[parent];
      i = parent;
    }
    v_[i] = x;
  }
  void pop() {
    const T last = v_.back();
    v_.pop_back();
    const std::size_t n = v_.size();
    if (n == 0) return;
    std::size_t i = 0;
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = std::min(first + 4, n);
      for (std::size_t k = first + 1; k < end; ++k) {
        if (v_[k] < v_[best]) best = k;
      }
      if (!(v_[best] < last)) break;
      v_[i] = v_[best];
      i = best;
    }
    v_[i] = last;
  }

 private:
  std::vector<T> v_;
};

bool overBudget(const SearchOptions& o, std::size_t expanded, const Clock::time_point& t0) {
  if (o.max_expansions != 0 && expanded >= o.max_expansions) return true;
  if (o.cancel != nullptr && (expanded & 1023U) == 0U && o.cancel->load(std::memory_order_relaxed)) return true;
  if (o.timeout_s > 0.0 && (expanded & 1023U) == 0U &&
      std::chrono::duration<double>(Clock::now() - t0).count() > o.timeout_s) {
    return true;
  }
  return false;
}

std::string unsatMessage(const TransitionSystem& ts) {
  std::string msg = "no route through the map satisfies the task";
  const auto missing = ts.propositionsWithoutCells();
  if (!missing.empty()) {
    std::string names;
    for (const auto& n : missing) names += (names.empty() ? "" : ", ") + n;
    return msg + "; regions of the task with no free cell (covered by obstacles): " + names;
  }
  if (ts.dfa().isEmpty()) return msg + ": the task's automaton accepts no trace at all (the formula is unsatisfiable)";
  return msg;
}

}  // namespace

Route searchProduct(const TransitionSystem& ts, const SearchOptions& options) {
  const auto t0 = Clock::now();
  const Decomposition& d = ts.decomposition();
  const Dfa& dfa = ts.dfa();
  const int nq = dfa.numStates();
  const int trap = dfa.trap();
  if (options.algorithm == HighLevel::None) {
    throw std::invalid_argument("algorithm: \"none\" is no route search; use \"bfs\" or \"dijkstra\"");
  }
  const bool custom_start = options.start_cell >= 0;
  if (custom_start && (options.start_cell >= d.numCells() || options.start_dfa_state < 0 ||
                       options.start_dfa_state >= nq)) {
    throw std::invalid_argument("search: start_cell / start_dfa_state out of range");
  }
  const int start = custom_start ? options.start_cell : d.startCell();
  Route route;
  auto finish = [&](Route& r) -> Route& {
    r.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.stages = splitStages(r.steps);
    return r;
  };
  // The search's end: the route to product state `goal` (slot * nq + q) read back through the
  // table's parents, cellOf(slot) giving a slot's cell; unsatisfiable when goal < 0.
  auto finishAt = [&](const StateTable& table, std::int64_t goal, auto cellOf) -> Route& {
    if (goal < 0) {
      route.status = SearchStatus::Unsatisfiable;
      route.message = unsatMessage(ts);
      return finish(route);
    }
    route.cost = table.dist(static_cast<std::uint64_t>(goal));
    for (std::int64_t s = goal; s >= 0; s = table.parent(static_cast<std::uint64_t>(s))) {
      route.steps.push_back({cellOf(s / nq), static_cast<int>(s % nq)});
    }
    std::reverse(route.steps.begin(), route.steps.end());
    route.status = SearchStatus::Solved;
    return finish(route);
  };
  if (!options.blocked_cells.empty() && options.blocked_cells.size() != static_cast<std::size_t>(d.numCells())) {
    throw std::invalid_argument("search: blocked_cells needs one entry per cell");
  }
  if (!(options.portal_step >= 0.0) || !std::isfinite(options.portal_step)) {
    throw std::invalid_argument("portal_step: must be a finite number >= 0 (metres)");
  }
  if (!options.cell_penalty.empty()) {
    if (options.cell_penalty.size() != static_cast<std::size_t>(d.numCells())) {
      throw std::invalid_argument("search: cell_penalty needs one entry per cell");
    }
    for (double p : options.cell_penalty) {
      if (!(p >= 1.0)) throw std::invalid_argument("search: cell_penalty entries must be >= 1");
    }
  }
  auto blocked = [&](int c) { return !options.blocked_cells.empty() && options.blocked_cells[static_cast<std::size_t>(c)]; };
  const int q0 = custom_start ? options.start_dfa_state : ts.initialDfaState();
  if (q0 == trap || blocked(start)) {
    route.status = SearchStatus::Unsatisfiable;
    if (q0 != trap) {
      route.message = "the start cell is blocked";
    } else if (dfa.isEmpty()) {
      route.message = unsatMessage(ts);  // no trace at all: say why (e.g. a task region is covered)
    } else {
      route.message = "the start cell's label " + dfa.letterString(ts.cellLetter(start)) + " already violates the task";
    }
    return finish(route);
  }
  if (dfa.isAccepting(q0)) {
    route.status = SearchStatus::Solved;
    route.steps = {{start, q0}};
    return finish(route);
  }
  const auto& edges = d.edges();

  if (options.algorithm == HighLevel::Bfs) {
    // Product state id = cell * nq + q.
    const std::uint64_t n = static_cast<std::uint64_t>(d.numCells()) * static_cast<std::uint64_t>(nq);
    StateTable table(n);
    std::deque<std::uint64_t> queue;
    const std::uint64_t s0 = static_cast<std::uint64_t>(start) * nq + q0;
    table.set(s0, StateTable::kRoot, 0.0);
    queue.push_back(s0);
    std::int64_t goal = -1;
    while (!queue.empty() && goal < 0) {
      if (overBudget(options, route.expanded, t0)) {
        route.status = SearchStatus::BudgetExhausted;
        route.message = "product search stopped at its budget after " + std::to_string(route.expanded) + " expansions";
        return finish(route);
      }
      const std::uint64_t s = queue.front();
      queue.pop_front();
      ++route.expanded;
      const int c = static_cast<int>(s / nq);
      const int q = static_cast<int>(s % nq);
      const double depth = table.dist(s);
      const auto [eb, ee] = d.outEdgeRange(c);
      for (int ei = eb; ei < ee; ++ei) {
        ++route.generated;
        const int c2 = edges[static_cast<std::size_t>(ei)].to;
        if (blocked(c2)) continue;
        const int q2 = dfa.step(q, ts.cellLetter(c2));
        if (q2 == trap) continue;
        const std::uint64_t s2 = static_cast<std::uint64_t>(c2) * nq + q2;
        if (table.seen(s2)) continue;
        table.set(s2, static_cast<std::int64_t>(s), depth + 1.0);
        if (dfa.isAccepting(q2)) {
          goal = static_cast<std::int64_t>(s2);
          break;
        }
        queue.push_back(s2);
      }
    }
    return finishAt(table, goal, [](std::int64_t slot) { return static_cast<int>(slot); });
  }

  // Dijkstra over (entry point, q): slot 0 is "at the start point", the other slots are "just
  // entered through a piece of a portal". Each portal is cut into pieces no longer than
  // portal_step (one piece when portal_step is 0); the cost between consecutive entry points is
  // the Euclidean distance of the pieces' midpoints, times the penalty of the cell travelled
  // through. With one piece per portal this is the distance between portal midpoints.
  const PortalPieces pieces(d, options.portal_step, options.max_portal_pieces);
  const std::uint64_t n = (static_cast<std::uint64_t>(pieces.size()) + 1) * static_cast<std::uint64_t>(nq);
  StateTable table(n);
  // A*: the distance to the nearest cell that would move the DFA out of its state is a
  // consistent lower bound on the remaining cost (a state that no cell can move never
  // accepts and is pruned).
  ProgressHeuristic heuristic(ts, options.blocked_cells);
  struct Item {
    double f;
    double g;
    std::uint64_t s;
    bool operator<(const Item& o) const { return f < o.f || (f == o.f && s < o.s); }
  };
  QuadHeap<Item> heap;
  const Vec2 start_point = custom_start ? options.start_point : d.map().start;
  const std::uint64_t s0 = static_cast<std::uint64_t>(q0);
  table.set(s0, StateTable::kRoot, 0.0);
  heap.push({heuristic(start_point, q0), 0.0, s0});
  std::int64_t goal = -1;
  while (!heap.empty()) {
    const Item top = heap.top();
    heap.pop();
    const double dist = top.g;
    const std::uint64_t s = top.s;
    if (dist > table.dist(s)) continue;
    const int q = static_cast<int>(s % nq);
    const std::int64_t slot = static_cast<std::int64_t>(s / nq);
    if (dfa.isAccepting(q)) {
      goal = static_cast<std::int64_t>(s);
      break;
    }
    if (overBudget(options, route.expanded, t0)) {
      route.status = SearchStatus::BudgetExhausted;
      route.message = "product search stopped at its budget after " + std::to_string(route.expanded) + " expansions";
      return finish(route);
    }
    const int c = slot == 0 ? start : pieces.cell(slot - 1);
    const Vec2 here = slot == 0 ? start_point : pieces.midpoint(slot - 1);
    const double penalty = options.cell_penalty.empty() ? 1.0 : options.cell_penalty[static_cast<std::size_t>(c)];
    ++route.expanded;
    // Stepping straight back into the cell this state was entered from, in the same DFA state,
    // is dominated: the parent (expanded, in that cell and DFA state) reached every entry point
    // the detour could, at no more cost (triangle inequality; needs this cell's penalty >= that
    // cell's). Skipping it keeps the search exact (on the clutter benchmark map's first leg:
    // 1,897 instead of 2,693 expansions).
    int back_cell = -1;
    if (slot != 0) {
      const std::int64_t ps = table.parent(s);
      if (ps >= 0 && static_cast<int>(ps % nq) == q) back_cell = pieces.fromCell(slot - 1);
    }
    const auto [eb, ee] = d.outEdgeRange(c);
    for (int ei = eb; ei < ee; ++ei) {
      ++route.generated;
      const CellEdge& e = edges[static_cast<std::size_t>(ei)];
      if (blocked(e.to)) continue;
      const int q2 = dfa.step(q, ts.cellLetter(e.to));
      if (q2 == trap) continue;
      if (e.to == back_cell && q2 == q &&
          (options.cell_penalty.empty() || penalty >= options.cell_penalty[static_cast<std::size_t>(e.to)])) {
        continue;
      }
      for (std::int64_t piece = pieces.first(ei); piece < pieces.first(ei + 1); ++piece) {
        const std::uint64_t s2 = (static_cast<std::uint64_t>(piece) + 1) * nq + q2;
        const double nd = dist + penalty * (pieces.midpoint(piece) - here).norm();
        if (nd < table.dist(s2)) {
          const double h = heuristic(pieces.midpoint(piece), q2);
          if (!std::isfinite(h)) continue;
          table.set(s2, static_cast<std::int64_t>(s), nd);
          heap.push({nd + h, nd, s2});
        }
      }
    }
  }
  return finishAt(table, goal, [&](std::int64_t slot) { return slot == 0 ? start : pieces.cell(slot - 1); });
}

}  // namespace ltlplan
