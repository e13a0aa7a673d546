#include "ltlplan/planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <string_view>

#include "ltlplan/json_formats.hpp"
#include "ltlplan/json_util.hpp"
#include "ltlplan/path_shortening.hpp"
#include "ltlplan/stage_problem.hpp"
#include "planner_common.hpp"

namespace ltlplan {

std::string toString(Corridor c) { return c == Corridor::Route ? "route" : "safe"; }

Corridor corridorFromString(const std::string& s) {
  if (s == "route") return Corridor::Route;
  if (s == "safe") return Corridor::Safe;
  throw std::invalid_argument("corridor: '" + s + "' is not one of \"route\", \"safe\"");
}

std::string toString(LowLevel l) { return l == LowLevel::Channel ? "channel" : "sampling"; }

LowLevel lowLevelFromString(const std::string& s) {
  if (s == "channel") return LowLevel::Channel;
  if (s == "sampling") return LowLevel::Sampling;
  throw std::invalid_argument("low_level: '" + s + "' is not one of \"channel\", \"sampling\"");
}

std::string toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Solved: return "solved";
    case PlanStatus::Unsatisfiable: return "unsatisfiable";
    case PlanStatus::LowLevelFailure: return "low_level_failure";
    case PlanStatus::Timeout: return "timeout";
    case PlanStatus::UnsupportedTask: return "unsupported_task";
    case PlanStatus::Cancelled: return "cancelled";
  }
  return "?";
}

void PlanOptions::validate() const {
  makeSamplingPlanner(planner);  // throws for unknown names
  const auto& o = sampling;
  if (!(o.step_size >= 0.0) || !std::isfinite(o.step_size)) {
    throw std::invalid_argument("step_size: must be a finite number >= 0 (metres; 0 = 1/20 of the workspace)");
  }
  detail::validateCounts(o);
  if (!(clearance >= 0.0) || !std::isfinite(clearance)) throw std::invalid_argument("clearance: must be a finite number >= 0 (metres)");
  if (!(timeout_s > 0.0) || !std::isfinite(timeout_s)) throw std::invalid_argument("timeout_s: must be a finite number > 0 (seconds)");
  if (!(portal_step >= 0.0) || !std::isfinite(portal_step)) throw std::invalid_argument("portal_step: must be a finite number >= 0 (metres)");
  if (max_replans < 0) throw std::invalid_argument("max_replans: must be >= 0");
  if (visit_depth && (!(*visit_depth >= 0.0) || !std::isfinite(*visit_depth))) {
    throw std::invalid_argument("visit_depth: must be a finite number >= 0 (metres; how far inside a region the robot's "
                                "centre must get to visit it), or null for the robot's radius");
  }
}

namespace {

// The option keys in the order they are read (and checked); planOptionKeys() lists them.
enum Key {
  kPlanner, kHighLevel, kSeed, kStepSize, kGoalBias, kMaxIterations, kNumSamples, kKNeighbors,
  kNearestNeighbors, kRecordGraph, kAnytimeIterations, kClearance, kLowLevel, kCorridor, kTimeout, kPortalStep,
  kMaxExpansions, kShorten, kShortenIterations, kShortenTask, kMaxReplans, kVisitDepth, kNumKeys
};

}  // namespace

const std::vector<std::string>& planOptionKeys() {
  // One name per Key, in its order (the array's size is checked against kNumKeys).
  static constexpr std::array<const char*, kNumKeys> kNames = {
      "planner", "high_level", "seed", "step_size", "goal_bias", "max_iterations",
      "num_samples", "k_neighbors", "nearest_neighbors", "record_graph", "anytime_iterations", "clearance",
      "low_level", "corridor", "timeout_s", "portal_step", "max_expansions", "shorten", "shorten_iterations",
      "shorten_task", "max_replans", "visit_depth"};
  static_assert(kNames[kNumKeys - 1] != nullptr, "a name for every key");
  static const std::vector<std::string> kKeys(kNames.begin(), kNames.end());
  return kKeys;
}

PlanOptions planOptionsFromJson(const nlohmann::json& j) {
  using json_util::getDouble;
  using json_util::getUInt64;
  if (!j.is_object()) json_util::fail("options", "must be a JSON object");
  const auto& kNames = planOptionKeys();
  // One pass over the given keys (an options object has a handful of them).
  std::array<const nlohmann::json*, kNumKeys> given{};
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string_view key = it.key();
    const auto k = static_cast<std::size_t>(std::find(kNames.begin(), kNames.end(), key) - kNames.begin());
    if (k == kNumKeys) {
      static const std::set<std::string> kKeys(kNames.begin(), kNames.end());
      json_util::rejectUnknownKeys(j, kKeys, "options");  // throws, suggesting the closest key
      json_util::fail("options", "unknown key '" + it.key() + "'");
    }
    given[k] = &it.value();
  }
  auto at = [&](Key k) { return given[static_cast<std::size_t>(k)]; };
  auto name = [&](Key k) { return std::string(kNames[static_cast<std::size_t>(k)]); };
  auto str = [&](Key k) { return json_util::getString(*at(k), name(k)); };
  PlanOptions o;
  if (at(kPlanner)) o.planner = str(kPlanner);
  if (at(kHighLevel)) o.high_level = highLevelFromString(str(kHighLevel));
  if (at(kSeed)) o.seed = getUInt64(*at(kSeed), name(kSeed));
  if (at(kStepSize)) o.sampling.step_size = getDouble(*at(kStepSize), name(kStepSize));
  if (at(kGoalBias)) o.sampling.goal_bias = getDouble(*at(kGoalBias), name(kGoalBias));
  if (at(kMaxIterations)) o.sampling.max_iterations = getUInt64(*at(kMaxIterations), name(kMaxIterations));
  if (at(kNumSamples)) o.sampling.num_samples = getUInt64(*at(kNumSamples), name(kNumSamples));
  if (at(kKNeighbors)) o.sampling.k_neighbors = json_util::getInt(*at(kKNeighbors), name(kKNeighbors));
  if (at(kNearestNeighbors)) o.sampling.nearest_neighbors = nearestNeighborsTypeFromString(str(kNearestNeighbors));
  if (at(kRecordGraph)) o.sampling.record_graph = json_util::getBool(*at(kRecordGraph), name(kRecordGraph));
  if (at(kAnytimeIterations)) {
    o.sampling.anytime_iterations = getUInt64(*at(kAnytimeIterations), name(kAnytimeIterations));
  }
  if (at(kClearance)) o.clearance = getDouble(*at(kClearance), name(kClearance));
  if (at(kLowLevel)) o.low_level = lowLevelFromString(str(kLowLevel));
  if (at(kCorridor)) o.corridor = corridorFromString(str(kCorridor));
  if (at(kTimeout)) o.timeout_s = getDouble(*at(kTimeout), name(kTimeout));
  if (at(kPortalStep)) o.portal_step = getDouble(*at(kPortalStep), name(kPortalStep));
  if (at(kMaxExpansions)) o.max_expansions = getUInt64(*at(kMaxExpansions), name(kMaxExpansions));
  if (at(kShorten)) o.shorten = json_util::getBool(*at(kShorten), name(kShorten));
  if (at(kShortenIterations)) o.shorten_iterations = getUInt64(*at(kShortenIterations), name(kShortenIterations));
  if (at(kShortenTask)) o.shorten_task = json_util::getBool(*at(kShortenTask), name(kShortenTask));
  if (at(kMaxReplans)) o.max_replans = json_util::getInt(*at(kMaxReplans), name(kMaxReplans));
  if (at(kVisitDepth) && !at(kVisitDepth)->is_null()) o.visit_depth = getDouble(*at(kVisitDepth), name(kVisitDepth));
  o.validate();
  return o;
}

nlohmann::json planOptionsToJson(const PlanOptions& o) {
  return {{"planner", o.planner},
          {"high_level", toString(o.high_level)},
          {"seed", o.seed},
          {"step_size", o.sampling.step_size},
          {"goal_bias", o.sampling.goal_bias},
          {"max_iterations", o.sampling.max_iterations},
          {"num_samples", o.sampling.num_samples},
          {"k_neighbors", o.sampling.k_neighbors},
          {"nearest_neighbors", o.sampling.nearest_neighbors == NearestNeighborsType::KdTree ? "kdtree" : "linear"},
          {"record_graph", o.sampling.record_graph},
          {"anytime_iterations", o.sampling.anytime_iterations},
          {"clearance", o.clearance},
          {"low_level", toString(o.low_level)},
          {"corridor", toString(o.corridor)},
          {"timeout_s", o.timeout_s},
          {"portal_step", o.portal_step},
          {"max_expansions", o.max_expansions},
          {"shorten", o.shorten},
          {"shorten_iterations", o.shorten_iterations},
          {"shorten_task", o.shorten_task},
          {"max_replans", o.max_replans},
          {"visit_depth", o.visit_depth ? nlohmann::json(*o.visit_depth) : nlohmann::json(nullptr)}};
}

PlanOptions PlanOptions::fromJsonText(const std::string& text) { return planOptionsFromJson(parseJson(text, "options")); }

std::string PlanOptions::toJsonText() const { return planOptionsToJson(*this).dump(); }

namespace {

nlohmann::json pointsJson(const std::vector<Vec2>& pts) {
  nlohmann::json a = nlohmann::json::array();
  for (const Vec2& p : pts) a.push_back({p.x(), p.y()});
  return a;
}

}  // namespace

nlohmann::json planResultToJson(const PlanResult& result) {
  nlohmann::json j;
  j["status"] = toString(result.status);
  j["message"] = result.message;
  j["path"] = pointsJson(result.path);
  j["path_length"] = result.path_length;
  j["raw_path"] = pointsJson(result.raw_path);
  j["replans"] = result.replans;
  nlohmann::json r = nlohmann::json::array();
  for (const RouteStep& s : result.route.steps) r.push_back({s.cell, s.dfa_state});
  j["route"] = r;
  j["route_cost"] = result.route.cost;
  nlohmann::json st = nlohmann::json::array();
  for (const StageResult& s : result.stages) {
    nlohmann::json js = {{"index", s.index},
                         {"dfa_state", s.dfa_state},
                         {"status", toString(s.plan.status)},
                         {"path", pointsJson(s.path)},
                         {"raw_path", pointsJson(s.plan.path)},
                         {"iterations", s.plan.iterations},
                         {"samples", s.plan.samples},
                         {"motion_checks", s.plan.motion_checks},
                         {"graph_nodes", s.plan.graph_nodes},
                         {"graph_edges", s.plan.graph_edges},
                         {"time_s", s.plan.time_s},
                         {"first_solution_s", s.plan.first_solution_s},
                         {"channel_s", s.channel_s},
                         {"source", s.source},
                         {"radius_only", s.radius_only},
                         {"clearance_share", s.clearance_share}};
    if (!s.goal_region.empty()) {
      js["goal_region"] = s.goal_region;
      js["excluded_regions"] = s.excluded_regions;
    } else {
      js["cells"] = s.cells;
      js["target_cell"] = s.target_cell;
    }
    st.push_back(js);
  }
  j["stages"] = st;
  j["timings"] = {{"decomposition_s", result.timings.decomposition_s},
                  {"product_search_s", result.timings.product_search_s},
                  {"low_level_s", result.timings.low_level_s},
                  {"shorten_s", result.timings.shorten_s},
                  {"total_s", result.timings.total_s}};
  j["counts"] = {{"iterations", result.iterations},
                 {"samples", result.samples},
                 {"motion_checks", result.motion_checks},
                 {"graph_nodes", result.graph_nodes},
                 {"product_expanded", result.route.expanded},
                 {"product_generated", result.route.generated},
                 {"string_pulled", result.string_pulled}};
  j["options"] = planOptionsToJson(result.options);
  return j;
}

std::string PlanResult::toJsonText() const { return planResultToJson(*this).dump(); }

GoalSchedule goalSchedule(const TransitionSystem& ts) {
  // The legs are read off the task's DFA over the cells' labels; a leg's goal is then reached in
  // the goal region's visit area (makeLegProblem), its excluded regions are avoided whole.
  const Dfa& dfa = ts.taskDfa();
  const Decomposition& d = ts.decomposition();
  GoalSchedule out;
  std::set<int> letter_set;
  for (int c = 0; c < d.numCells(); ++c) letter_set.insert(ts.cellTaskLetter(c));
  const std::vector<int> letters(letter_set.begin(), letter_set.end());
  // Proposition sets of the letters, by index into dfa.propositions().
  std::vector<std::set<std::string>> names(static_cast<std::size_t>(dfa.numLetters()));
  const auto all = dfa.letters();
  for (int l : letters) names[static_cast<std::size_t>(l)] = std::set<std::string>(all[static_cast<std::size_t>(l)].begin(), all[static_cast<std::size_t>(l)].end());

  int q = dfa.step(dfa.initial(), ts.cellTaskLetter(d.startCell()));
  std::set<int> visited;
  while (!dfa.isAccepting(q)) {
    const std::string at = "at DFA state " + std::to_string(q);
    if (q == dfa.trap()) {
      out.satisfiable = false;
      out.reason = "the start cell's label already violates the task";
      return out;
    }
    if (!visited.insert(q).second) {
      out.reason = "goal scheduling needs the task to progress without returning to a state (" + at + ")";
      return out;
    }
    std::vector<int> progress;
    std::vector<int> trapping;
    std::vector<int> safe;
    std::set<int> next;
    for (int l : letters) {
      const int q2 = dfa.step(q, l);
      if (q2 == q) {
        safe.push_back(l);
      } else if (q2 == dfa.trap()) {
        trapping.push_back(l);
      } else {
        progress.push_back(l);
        next.insert(q2);
      }
    }
    auto letterList = [&](const std::vector<int>& ls) {
      std::string s;
      for (int l : ls) s += (s.empty() ? "" : ", ") + dfa.letterString(l);
      return s;
    };
    if (progress.empty()) {
      out.satisfiable = false;
      out.reason = "no region of the map makes progress on the task " + at;
      return out;
    }
    if (next.size() > 1) {
      out.reason = "the task branches " + at + ": the letters " + letterList(progress) +
                   " lead to different states; goal scheduling can only follow one sequence of goals";
      return out;
    }
    // A goal proposition g: exactly the non-trapping letters that contain g make progress.
    std::string goal;
    std::set<std::string> common = names[static_cast<std::size_t>(progress.front())];
    for (int l : progress) {
      std::set<std::string> keep;
      for (const auto& n : common) {
        if (names[static_cast<std::size_t>(l)].count(n) != 0) keep.insert(n);
      }
      common = keep;
    }
    for (const auto& g : common) {
      const bool exact = std::none_of(safe.begin(), safe.end(), [&](int l) { return names[static_cast<std::size_t>(l)].count(g) != 0; });
      if (exact) {
        goal = g;
        break;
      }
    }
    if (goal.empty()) {
      out.reason = "progress " + at + " happens on " + letterList(progress) +
                   ", which is a choice between regions, not one goal region; goal scheduling cannot "
                   "express it (use high_level=\"dijkstra\" or \"bfs\")";
      return out;
    }
    // Excluded regions: trapping letters must each contain a proposition no safe or
    // progressing letter contains.
    std::set<std::string> used;
    for (int l : safe) used.insert(names[static_cast<std::size_t>(l)].begin(), names[static_cast<std::size_t>(l)].end());
    for (int l : progress) used.insert(names[static_cast<std::size_t>(l)].begin(), names[static_cast<std::size_t>(l)].end());
    std::set<std::string> excluded;
    for (int l : trapping) {
      bool found = false;
      for (const auto& n : names[static_cast<std::size_t>(l)]) {
        if (used.count(n) == 0) {
          excluded.insert(n);
          found = true;
        }
      }
      if (!found) {
        out.reason = "the task forbids the combination " + dfa.letterString(l) + " " + at +
                     " but not its regions alone; goal scheduling can only exclude whole regions";
        return out;
      }
    }
    out.legs.push_back({q, *next.begin(), goal, std::vector<std::string>(excluded.begin(), excluded.end())});
    q = *next.begin();
  }
  out.supported = true;
  return out;
}

std::unique_ptr<CellStageProblem> makeStageProblem(const TransitionSystem& ts, const Stage& st, const Vec2& start,
                                                   Corridor corridor, double clearance, CellClearances clearances) {
  const Decomposition& d = ts.decomposition();
  const Dfa& dfa = ts.dfa();
  if (st.target_cell < 0) throw std::invalid_argument("stage problem: the final stage has no target");
  auto keeps = [&](int c) { return dfa.step(st.dfa_state, ts.cellLetter(c)) == st.dfa_state; };
  // Cells outside the corridor are harmless when their letter keeps the DFA state (the
  // clearance only guards the others); with Corridor::Safe they are part of the corridor.
  const CellRole harmless = corridor == Corridor::Safe ? CellRole::Allowed : CellRole::Outside;
  std::vector<CellRole> roles(static_cast<std::size_t>(d.numCells()), CellRole::Forbidden);
  for (int c = 0; c < d.numCells(); ++c) {
    if (keeps(c)) roles[static_cast<std::size_t>(c)] = harmless;
  }
  std::vector<int> sample_cells;
  for (int c : st.cells) {
    if (!keeps(c)) continue;
    roles[static_cast<std::size_t>(c)] = CellRole::Allowed;
    if (std::find(sample_cells.begin(), sample_cells.end(), c) == sample_cells.end()) sample_cells.push_back(c);
  }
  const int entry = st.cells.front();
  if (roles[static_cast<std::size_t>(entry)] != CellRole::Allowed) roles[static_cast<std::size_t>(entry)] = CellRole::ExitOnly;
  roles[static_cast<std::size_t>(st.target_cell)] = CellRole::Target;
  // Cells with the target's letter (e.g. the other pieces of a region's visit band around it)
  // lead to the same DFA state: they are not entered (the stage ends in its target), but they
  // need no clearance, or a small target flanked by them would push the stage off its
  // clearance everywhere.
  const int target_letter = ts.cellLetter(st.target_cell);
  for (int c = 0; c < d.numCells(); ++c) {
    if (roles[static_cast<std::size_t>(c)] == CellRole::Forbidden && ts.cellLetter(c) == target_letter) {
      roles[static_cast<std::size_t>(c)] = CellRole::Outside;
    }
  }
  if (sample_cells.empty()) sample_cells.push_back(entry);  // nodes may sit in the cell being left
  return std::make_unique<CellStageProblem>(d, std::move(roles), std::move(sample_cells), std::vector<int>{st.target_cell},
                                            start, clearance, std::move(clearances));
}

std::unique_ptr<RegionStageProblem> makeLegProblem(const Decomposition& d, const ScheduledLeg& leg, const Vec2& start,
                                                   double clearance, CellClearances clearances) {
  const Map& m = d.map();
  std::vector<Rect> excluded;
  for (const auto& n : leg.excluded) excluded.push_back(m.regions[static_cast<std::size_t>(m.regionIndex(n))].rect);
  return std::make_unique<RegionStageProblem>(d, d.visitRect(m.regionIndex(leg.goal)),
                                              std::move(excluded), start, clearance, std::move(clearances));
}

namespace {

Rng stageRng(std::uint64_t seed, std::size_t stage) {
  return Rng(mixSeed(seed) ^ mixSeed(0x5851f42d4c957f2dULL * (stage + 1)));
}

void accumulate(PlanResult* r, const StageResult& s) {
  r->iterations += s.plan.iterations;
  r->samples += s.plan.samples;
  r->motion_checks += s.plan.motion_checks;
  r->graph_nodes += s.plan.graph_nodes;
  r->timings.low_level_s += s.plan.time_s;
}

void appendPath(std::vector<Vec2>* path, const std::vector<Vec2>& piece) {
  for (std::size_t i = 0; i < piece.size(); ++i) {
    if (!path->empty() && i == 0 && (path->back() - piece[0]).norm() == 0.0) continue;
    path->push_back(piece[i]);
  }
}

/// Failure status and message for a stage.
void stageFailed(PlanResult* r, const StageResult& s, const std::string& what) {
  r->status = s.plan.status == PlannerStatus::Timeout ? PlanStatus::Timeout : PlanStatus::LowLevelFailure;
  r->message = what + (s.plan.status == PlannerStatus::Timeout
                           ? ": the time budget (timeout_s) ran out"
                           : ": no path found within max_iterations=" + std::to_string(r->options.sampling.max_iterations));
}

/// Shorten the solved stage pieces (if asked) and assemble the final path.
void finishPath(const Decomposition& d, const std::vector<ProblemFactory>& factories, const PlanOptions& o,
                PlanResult* r, const std::vector<std::vector<int>>* channels = nullptr) {
  std::vector<std::vector<Vec2>> pieces;
  for (const StageResult& s : r->stages) pieces.push_back(s.plan.path);
  r->raw_path.clear();
  for (const auto& piece : pieces) appendPath(&r->raw_path, piece);
  if (o.shorten && !pieces.empty()) {
    Rng rng(mixSeed(o.seed) ^ 0xa0761d6478bd642fULL);
    ShortenOptions so;
    so.iterations = o.shorten_iterations;
    so.clearance = o.clearance;
    so.channels = channels;
    so.task = o.shorten_task;
    ShortenStats stats;
    pieces = shortenStages(d, factories, std::move(pieces), so, rng, &stats);
    r->timings.shorten_s = stats.time_s;
    r->string_pulled = stats.funnel_applied;
    r->motion_checks += stats.motion_checks;
  }
  r->path = {d.map().start};
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    r->stages[k].path = pieces[k];
    appendPath(&r->path, pieces[k]);
  }
}

/// Why a task that has no route for the robot's radius might have one for a point: the route a
/// point robot would take and the first gap on it too narrow for the robot, with the numbers.
/// Empty when the radius is not the reason (or the check runs past the deadline).
std::string radiusReason(const TransitionSystem& ts, HighLevel algorithm, Clock::time_point deadline) {
  const Decomposition& d = ts.decomposition();
  const Map& m = d.map();
  if (!(m.robot_radius > 0.0)) return "";
  try {
    auto point = std::make_shared<Map>(m);
    point->robot_radius = 0.0;
    DecompositionOptions dopt = d.options();
    dopt.deadline = deadline;
    const auto d0 = Decomposition::build(point, dopt);
    const TransitionSystem ts0(*d0, ts.taskDfa());
    SearchOptions so;
    so.algorithm = algorithm;
    so.timeout_s = std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count());
    const Route r0 = searchProduct(ts0, so);
    if (r0.status != SearchStatus::Solved) return "";
    const double need = 2.0 * m.robot_radius;
    for (std::size_t i = 0; i + 1 < r0.steps.size(); ++i) {
      const int e = d0->findEdge(r0.steps[i].cell, r0.steps[i + 1].cell);
      if (e < 0) continue;
      const CellEdge& edge = d0->edges()[static_cast<std::size_t>(e)];
      const Vec2 mid = edge.midpoint();
      if (d.locate(mid) >= 0) continue;  // the robot's centre fits here
      // The gap: the free stretch of the portal's line around its midpoint, between obstacles.
      const bool horizontal = edge.side == Side::Top || edge.side == Side::Bottom;
      const double at = horizontal ? mid.x() : mid.y();
      const double line = horizontal ? mid.y() : mid.x();
      double lo = horizontal ? m.workspace.xmin : m.workspace.ymin;
      double hi = horizontal ? m.workspace.xmax : m.workspace.ymax;
      std::string lo_name = "the workspace boundary";
      std::string hi_name = "the workspace boundary";
      for (const Obstacle& ob : m.obstacles) {
        const Rect& r = ob.rect;
        const double a0 = horizontal ? r.ymin : r.xmin;
        const double a1 = horizontal ? r.ymax : r.xmax;
        if (!(a0 <= line && line <= a1)) continue;
        const double b0 = horizontal ? r.xmin : r.ymin;
        const double b1 = horizontal ? r.xmax : r.ymax;
        if (b1 <= at && b1 > lo) {
          lo = b1;
          lo_name = "'" + ob.name + "'";
        }
        if (b0 >= at && b0 < hi) {
          hi = b0;
          hi_name = "'" + ob.name + "'";
        }
      }
      const double width = hi - lo;
      if (width >= need) continue;
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "; the task has a route for a point robot, but it passes a gap %.3g m wide at (%.3g, %.3g) "
                    "(between %s and %s): the robot (robot_radius %.3g m) needs %.3g m",
                    width, mid.x(), mid.y(), lo_name.c_str(), hi_name.c_str(), m.robot_radius, need);
      return buf;
    }
    return "; the task has a route for a point robot: the robot's radius (robot_radius " +
           std::to_string(m.robot_radius) + " m) closes it";
  } catch (const std::exception&) {
    return "";  // a letter the DFA does not know, a deadline: no reason to give
  }
}

void planHierarchical(const TransitionSystem& ts, const SamplingPlanner& planner, const PlanOptions& o,
                      Clock::time_point deadline, PlanResult* r) {
  const Decomposition& d = ts.decomposition();
  SearchOptions so;
  so.algorithm = o.high_level;  // Bfs or Dijkstra: goal scheduling (None) does not search
  so.max_expansions = o.max_expansions;
  so.cancel = o.cancel;
  const Rect& ws = d.map().workspace;
  if (o.portal_step > 0.0) {
    so.portal_step = o.portal_step;
  } else {  // automatic: 1/50 of the workspace, at most 8 pieces per portal
    so.portal_step = std::max(ws.width(), ws.height()) / 50.0;
    so.max_portal_pieces = 8;
  }
  auto search = [&]() {
    so.timeout_s = std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count());
    Route route = searchProduct(ts, so);
    r->timings.product_search_s += route.time_s;
    r->route.expanded += route.expanded;
    r->route.generated += route.generated;
    return route;
  };
  Route route = search();
  if (route.status != SearchStatus::Solved) {
    r->status = route.status == SearchStatus::BudgetExhausted ? PlanStatus::Timeout : PlanStatus::Unsatisfiable;
    r->message = route.message;
    if (r->status == PlanStatus::Unsatisfiable) r->message += radiusReason(ts, so.algorithm, deadline);
    return;
  }
  // Executed route steps (completed stages) and the stage factories for shortening.
  std::vector<RouteStep> executed;
  std::vector<ProblemFactory> factories;
  Vec2 p = d.map().start;
  std::size_t stage_index = 0;
  int replans = 0;
  std::size_t k = 0;
  const auto t_cl = Clock::now();
  const CellClearances clearances = std::make_shared<const std::vector<double>>(cellClearances(d, o.clearance));
  // The soft clearances per cell and the joint placement of the channel paths serve the channel
  // paths of the stages after them: their time is charged to the next stage's channel_s.
  const double clearances_s = std::chrono::duration<double>(Clock::now() - t_cl).count();
  r->timings.low_level_s += clearances_s;
  double pending_s = o.low_level == LowLevel::Channel ? clearances_s : 0.0;
  // The route-channel paths of the whole route, their meeting points placed together; a stage
  // that starts where its joint piece starts takes it, any other builds its own from where it is.
  std::vector<std::vector<Vec2>> joint;
  auto jointChannels = [&]() {
    joint.clear();
    if (o.low_level != LowLevel::Channel || route.stages.size() < 3) return;
    const auto t_joint = Clock::now();
    std::vector<ProblemFactory> fs;
    std::vector<std::vector<int>> cells;
    for (std::size_t i = 0; i + 1 < route.stages.size(); ++i) {
      const Stage st = route.stages[i];
      fs.push_back([&ts, st, &o, &clearances](const Vec2& s) -> std::unique_ptr<PlanningProblem> {
        return makeStageProblem(ts, st, s, o.corridor, o.clearance, clearances);
      });
      cells.push_back(st.cells);
      cells.back().push_back(st.target_cell);
    }
    std::size_t checks = 0;
    joint = taskChannelPaths(d, fs, cells, p, o.clearance, &checks);
    // Stage by stage, each from where the one before ends: the shorter of the two is taken (the
    // joint placement's repairs may need a wider berth than one stage's).
    std::vector<std::vector<Vec2>> chain;
    Vec2 at = p;
    for (std::size_t i = 0; i < fs.size(); ++i) {
      chain.push_back(channelPath(d, fs[i], cells[i], at, o.clearance, &checks));
      if (chain.back().empty()) {
        chain.clear();
        break;
      }
      at = chain.back().back();
    }
    auto total = [](const std::vector<std::vector<Vec2>>& ps) {
      double len = 0.0;
      for (const auto& x : ps) len += pathLength(x);
      return len;
    };
    if (!chain.empty() && (joint.empty() || total(chain) < total(joint))) joint = std::move(chain);
    r->motion_checks += checks;
    const double joint_s = std::chrono::duration<double>(Clock::now() - t_joint).count();
    r->timings.low_level_s += joint_s;
    pending_s += joint_s;
  };
  jointChannels();
  while (k + 1 < route.stages.size()) {
    const Stage st = route.stages[k];
    StageResult sr;
    sr.index = static_cast<int>(stage_index);
    sr.dfa_state = st.dfa_state;
    sr.cells = st.cells;
    sr.target_cell = st.target_cell;
    // The route-channel path: the route's cells are free, convex and joined by portals, so a
    // path through the portals exists; it is built with the soft clearance, and with the robot
    // radius alone where the clearance cannot be kept along the channel.
    double stage_clearance = o.clearance;
    CellClearances stage_clearances = clearances;
    std::size_t channel_checks = 0;
    const auto t_channel = Clock::now();
    if (o.low_level == LowLevel::Channel && k < joint.size() && joint[k].front() == p) {
      sr.channel_path = joint[k];
    } else if (o.low_level == LowLevel::Channel) {
      std::vector<int> channel = st.cells;
      channel.push_back(st.target_cell);
      sr.channel_path = channelPath(d, [&](const Vec2& s) -> std::unique_ptr<PlanningProblem> {
        return makeStageProblem(ts, st, s, o.corridor, o.clearance, clearances);
      }, channel, p, o.clearance, &channel_checks);
      // Where the channel cannot keep the clearance, a quarter of it, else the radius alone.
      for (const double scale : {0.25, 0.0}) {
        if (!sr.channel_path.empty() || !(o.clearance > 0.0)) break;
        CellClearances scaled;
        if (scale > 0.0) {
          std::vector<double> v = *clearances;
          for (double& x : v) x *= scale;
          scaled = std::make_shared<const std::vector<double>>(std::move(v));
        }
        const double c = scale * o.clearance;
        sr.channel_path = channelPath(d, [&](const Vec2& s) -> std::unique_ptr<PlanningProblem> {
          return makeStageProblem(ts, st, s, o.corridor, c, scaled);
        }, channel, p, c, &channel_checks);
        if (!sr.channel_path.empty()) {
          sr.radius_only = scale == 0.0;
          sr.clearance_share = scale;
          stage_clearance = c;
          stage_clearances = scaled;
        }
      }
    }
    const double channel_s = o.low_level == LowLevel::Channel
                                 ? std::chrono::duration<double>(Clock::now() - t_channel).count() + pending_s
                                 : 0.0;
    pending_s = 0.0;
    sr.channel_s = channel_s;
    const auto problem = makeStageProblem(ts, st, p, o.corridor, stage_clearance, stage_clearances);
    Rng rng = stageRng(o.seed, stage_index + 1000 * static_cast<std::size_t>(replans));
    SamplingOptions sampling = o.sampling;
    if (!sr.channel_path.empty()) sampling.initial_path = &sr.channel_path;
    sr.plan = planner.solve(*problem, rng, sampling, deadline);
    if (o.cancel && o.cancel->load()) {  // stopped (e.g. Ctrl-C), even if a solution was at hand
      accumulate(r, sr);
      r->stages.push_back(sr);
      r->status = PlanStatus::Cancelled;
      r->message = "planning was cancelled";
      return;
    }
    if (sr.plan.status != PlannerStatus::Solved && !sr.channel_path.empty()) {
      // The sampler found nothing within its budget: the channel path is the stage's solution.
      sr.plan.status = PlannerStatus::Solved;
      sr.plan.path = sr.channel_path;
      sr.source = "channel";
      sr.plan.first_solution_s = sr.plan.time_s;  // the stage waited for the sampler to give up
    } else if (!sr.channel_path.empty() && sr.plan.path == sr.channel_path) {
      sr.source = "channel";  // a planner that started from the channel path kept it unchanged
    }
    // The stage's clock starts before the route-channel path is built.
    sr.plan.time_s += channel_s;
    sr.plan.first_solution_s += channel_s;
    sr.plan.motion_checks += channel_checks;
    accumulate(r, sr);
    if (sr.plan.status == PlannerStatus::Solved) {
      r->stages.push_back(sr);
      for (int c : st.cells) executed.push_back({c, st.dfa_state});
      factories.push_back([&ts, st, &o, stage_clearance, stage_clearances](const Vec2& s) -> std::unique_ptr<PlanningProblem> {
        return makeStageProblem(ts, st, s, o.corridor, stage_clearance, stage_clearances);
      });
      p = sr.plan.path.back();
      ++stage_index;
      ++k;
      continue;
    }
    const std::string what = "stage " + std::to_string(stage_index) + " (DFA state " + std::to_string(st.dfa_state) +
                             ", " + std::to_string(st.cells.size()) + " cells, into cell " + std::to_string(st.target_cell) + ")";
    if (sr.plan.status == PlannerStatus::Timeout || replans >= o.max_replans) {
      r->stages.push_back(sr);
      stageFailed(r, sr, what);
      if (replans > 0) r->message += " after " + std::to_string(replans) + " re-routings";
      return;
    }
    // High-level feedback: make the stage's cells expensive (Dijkstra) or close them (BFS) and
    // search again from where the robot is.
    ++replans;
    const int here = st.cells.front();
    if (so.algorithm == HighLevel::Dijkstra) {
      if (so.cell_penalty.empty()) so.cell_penalty.assign(static_cast<std::size_t>(d.numCells()), 1.0);
      for (int c : st.cells) {
        if (c != here) so.cell_penalty[static_cast<std::size_t>(c)] *= 5.0;
      }
      so.cell_penalty[static_cast<std::size_t>(st.target_cell)] *= 5.0;
    } else {
      if (so.blocked_cells.empty()) so.blocked_cells.assign(static_cast<std::size_t>(d.numCells()), false);
      for (int c : st.cells) {
        if (c != here) so.blocked_cells[static_cast<std::size_t>(c)] = true;
      }
    }
    so.start_cell = here;
    so.start_dfa_state = st.dfa_state;
    so.start_point = p;
    route = search();
    if (route.status != SearchStatus::Solved) {
      r->stages.push_back(sr);
      stageFailed(r, sr, what);
      r->message += "; re-routing around it found no other route";
      return;
    }
    k = 0;
    jointChannels();
  }
  for (int c : route.stages.back().cells) executed.push_back({c, route.stages.back().dfa_state});
  r->route.steps = executed;
  r->route.stages = splitStages(executed);
  r->route.cost = route.cost;
  r->route.status = SearchStatus::Solved;
  r->replans = replans;
  // The route's channel per stage: its cells plus the target cell.
  std::vector<std::vector<int>> channels;
  for (std::size_t i = 0; i + 1 < r->route.stages.size(); ++i) {
    channels.push_back(r->route.stages[i].cells);
    channels.back().push_back(r->route.stages[i].target_cell);
  }
  finishPath(d, factories, o, r, &channels);
  r->status = PlanStatus::Solved;
}

void planGoalScheduling(const TransitionSystem& ts, const SamplingPlanner& planner, const PlanOptions& o,
                        Clock::time_point deadline, PlanResult* r) {
  const Decomposition& d = ts.decomposition();
  const Map& m = d.map();
  const auto t_sched = Clock::now();
  const GoalSchedule schedule = goalSchedule(ts);
  r->timings.product_search_s = std::chrono::duration<double>(Clock::now() - t_sched).count();
  if (!schedule.supported) {
    r->status = schedule.satisfiable ? PlanStatus::UnsupportedTask : PlanStatus::Unsatisfiable;
    r->message = (schedule.satisfiable ? "goal scheduling cannot plan this task: " : "") + schedule.reason;
    return;
  }
  for (const auto& leg : schedule.legs) {
    std::vector<std::string> names = leg.excluded;
    names.push_back(leg.goal);
    for (const auto& n : names) {
      if (m.regions[static_cast<std::size_t>(m.regionIndex(n))].isPolygon()) {
        r->status = PlanStatus::UnsupportedTask;
        r->message = "goal scheduling (high_level \"none\") supports rectangle regions only so far; region '" + n +
                     "' is a polygon: use high_level \"dijkstra\" or \"bfs\"";
        return;
      }
    }
  }
  Vec2 p = m.start;
  std::vector<ProblemFactory> factories;
  const CellClearances clearances = std::make_shared<const std::vector<double>>(cellClearances(d, o.clearance));
  for (std::size_t k = 0; k < schedule.legs.size(); ++k) {
    const ScheduledLeg& leg = schedule.legs[k];
    const auto problem = makeLegProblem(d, leg, p, o.clearance, clearances);
    Rng rng = stageRng(o.seed, k);
    StageResult sr;
    sr.index = static_cast<int>(k);
    sr.dfa_state = leg.dfa_state;
    sr.goal_region = leg.goal;
    sr.excluded_regions = leg.excluded;
    sr.plan = planner.solve(*problem, rng, o.sampling, deadline);
    accumulate(r, sr);
    r->stages.push_back(sr);
    if (sr.plan.status != PlannerStatus::Solved) {
      stageFailed(r, sr, "leg " + std::to_string(k) + " (to " + leg.goal + ")");
      return;
    }
    factories.push_back([&d, leg, &o, clearances](const Vec2& s) -> std::unique_ptr<PlanningProblem> {
      return makeLegProblem(d, leg, s, o.clearance, clearances);
    });
    p = sr.plan.path.back();
  }
  finishPath(d, factories, o, r);
  r->status = PlanStatus::Solved;
}

}  // namespace

PlanResult plan(const Decomposition& decomposition, const Dfa& dfa, const PlanOptions& options_in) {
  return plan(decomposition, dfa, options_in, Clock::now());
}

PlanResult plan(const Decomposition& decomposition, const Dfa& dfa, const PlanOptions& options_in, Clock::time_point t0) {
  options_in.validate();
  PlanOptions options = options_in;
  if (options.cancel != nullptr) options.sampling.cancel = options.cancel;
  if (options.sampling.step_size == 0.0) {
    const Rect& ws = decomposition.map().workspace;
    options.sampling.step_size = std::max(ws.width(), ws.height()) / 20.0;
  }
  if (options.visit_depth.value_or(decomposition.map().robot_radius) != decomposition.requestedVisitDepth()) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "visit_depth: the options ask for %g m but the decomposition was built for %g m; decompose with the "
                  "same visit_depth",
                  options.visit_depth.value_or(decomposition.map().robot_radius), decomposition.requestedVisitDepth());
    throw std::invalid_argument(buf);
  }
  PlanResult r;
  r.options = options;
  // The result may outlive the caller's flag and path: it keeps neither pointer.
  r.options.cancel = nullptr;
  r.options.sampling.cancel = nullptr;
  r.options.sampling.initial_path = nullptr;
  const TransitionSystem ts(decomposition, dfa);
  const auto planner = makeSamplingPlanner(options.planner);
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeout_s));
  if (Clock::now() > deadline) {  // the caller's phases (decomposition, DFA) used the budget up
    r.status = PlanStatus::Timeout;
    char buf[160];
    std::snprintf(buf, sizeof buf, "the time budget (timeout_s=%g) ran out before planning began (%.3g s spent before)",
                  options.timeout_s, std::chrono::duration<double>(Clock::now() - t0).count());
    r.message = buf;
  } else if (options.high_level == HighLevel::None) {
    planGoalScheduling(ts, *planner, options, deadline, &r);
  } else {
    planHierarchical(ts, *planner, options, deadline, &r);
  }
  if (options.cancel && options.cancel->load() && r.status != PlanStatus::Solved) {
    r.status = PlanStatus::Cancelled;
    r.message = "planning was cancelled";
  }
  if (r.status != PlanStatus::Solved) {
    r.path.clear();
    r.raw_path.clear();
  }
  r.path_length = pathLength(r.path);
  r.timings.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace ltlplan
