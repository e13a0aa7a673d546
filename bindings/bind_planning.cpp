// DFA tables, product search, goal scheduling and the planner.

#include <csignal>
#include <cstdint>
#include <limits>

#include "common.hpp"
#include "ltlplan/hoa.hpp"
#include "ltlplan/json_io.hpp"
#include "ltlplan/planner.hpp"
#include "ltlplan/product.hpp"
#include "ltlplan/task_optimum.hpp"

namespace ltlplan::bindings {

namespace {

py::array_t<int> edgesToArray(const std::vector<std::pair<int, int>>& edges) {
  py::array_t<int> a({static_cast<py::ssize_t>(edges.size()), static_cast<py::ssize_t>(2)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    w(static_cast<py::ssize_t>(i), 0) = edges[i].first;
    w(static_cast<py::ssize_t>(i), 1) = edges[i].second;
  }
  return a;
}

/// Integers read from a Python array-like (a numpy array of an integer dtype, a list or tuple
/// of ints) through numpy, without a silent cast: floats, booleans and objects are refused
/// with the field's name. `ndim`: the array's rank (an empty input is always accepted).
py::array_t<std::int64_t> integerArray(const py::object& obj, int ndim, const std::string& field, const char* shape) {
  py::array a;
  try {
    a = py::module_::import("numpy").attr("asarray")(obj);
  } catch (const py::error_already_set&) {
    throw py::value_error(field + ": must be " + shape + " (rows of equal length)");
  }
  const char kind = a.dtype().kind();
  if (a.size() == 0) return py::array_t<std::int64_t>(std::vector<py::ssize_t>(static_cast<std::size_t>(ndim), 0));
  if (kind != 'i' && kind != 'u') {
    throw py::value_error(field + ": must hold integers (state indices), got " +
                          std::string(py::str(a.dtype())) + " values");
  }
  if (a.ndim() != ndim) {
    throw py::value_error(field + ": must be " + shape + ", got a " + std::to_string(a.ndim()) + "-D array");
  }
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>(a);
}

/// One int, or the error the Dfa constructor gives for a state that does not exist.
int stateIndex(std::int64_t v, const std::string& field) {
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    throw py::value_error(field + ": state " + std::to_string(v) + " does not exist");
  }
  return static_cast<int>(v);
}

/// A DFA's transition table: a (num_states, num_letters) integer array (or rows of ints) as rows.
std::vector<std::vector<int>> stateTable(const py::object& obj, const std::string& field) {
  const auto a = integerArray(obj, 2, field, "a (num_states, num_letters) table of state indices");
  const auto r = a.unchecked<2>();
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(a.shape(0)),
                                     std::vector<int>(static_cast<std::size_t>(a.shape(1))));
  for (py::ssize_t q = 0; q < a.shape(0); ++q) {
    for (py::ssize_t l = 0; l < a.shape(1); ++l) {
      rows[static_cast<std::size_t>(q)][static_cast<std::size_t>(l)] =
          stateIndex(r(q, l), field + "[" + std::to_string(q) + "][" + std::to_string(l) + "]");
    }
  }
  return rows;
}

/// A list of states: a 1-D integer array, or a list, tuple, set or frozenset of ints.
std::vector<int> stateList(const py::object& obj, const std::string& field) {
  const bool is_set = PyAnySet_Check(obj.ptr()) != 0;
  const auto a = integerArray(is_set ? py::object(py::module_::import("builtins").attr("sorted")(obj)) : obj, 1, field,
                              "a list of state indices");
  const auto r = a.unchecked<1>();
  std::vector<int> out(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<std::size_t>(i)] = stateIndex(r(i), field);
  return out;
}

/// The trap argument: None (no trap) or a state index.
int trapState(const py::object& trap) {
  if (trap.is_none()) return -1;
  if (PyBool_Check(trap.ptr()) || PyIndex_Check(trap.ptr()) == 0) {
    throw py::value_error("dfa.trap: must be a state index or None, got " +
                          std::string(py::str(py::type::handle_of(trap).attr("__name__"))));
  }
  const py::int_ i(trap);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  // Negative values mean "none" / "find it" to the constructor: not for Python callers.
  if (overflow != 0 || v < 0) throw py::value_error("dfa.trap: is not a state index");
  return stateIndex(v, "dfa.trap");
}

std::atomic<bool>* g_sigint_flag = nullptr;

extern "C" void onSigint(int /*signum*/) {
  if (g_sigint_flag != nullptr) g_sigint_flag->store(true);
}

/// Routes SIGINT to a flag for the lifetime of the guard, then restores the previous handler.
class SigintToFlag {
 public:
  explicit SigintToFlag(std::atomic<bool>* flag) : active_(flag != nullptr) {
    if (!active_) return;
    g_sigint_flag = flag;
    struct sigaction sa {};
    sa.sa_handler = onSigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &previous_);
  }
  ~SigintToFlag() {
    if (!active_) return;
    sigaction(SIGINT, &previous_, nullptr);
    g_sigint_flag = nullptr;
  }
  SigintToFlag(const SigintToFlag&) = delete;
  SigintToFlag& operator=(const SigintToFlag&) = delete;

 private:
  bool active_;
  struct sigaction previous_ {};
};

}  // namespace

/// The transition table as a (num_states, num_letters) int32 array.
py::array_t<std::int32_t> transitionArray(const Dfa& d) {
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(d.numStates()), static_cast<py::ssize_t>(d.numLetters())});
  auto w = a.mutable_unchecked<2>();
  for (int q = 0; q < d.numStates(); ++q) {
    for (int l = 0; l < d.numLetters(); ++l) w(q, l) = d.step(q, l);
  }
  return a;
}

// What the Dfa constructor takes for the states and the table: integer arrays or sequences of
// ints (a set or frozenset for the accepting states), checked by stateList / stateTable.
using StateList = py::typing::Union<py::array_t<std::int64_t>, py::typing::Iterable<int>>;
using StateTable = py::typing::Union<py::array_t<std::int64_t>, py::typing::Iterable<py::typing::Iterable<int>>>;
using OptionalState = py::typing::Optional<int>;
// A JSON object given as a dict (plan options, a DFA document): converted once by toJson.
using JsonObject = py::typing::Dict<py::str, py::object>;

void bindPlanning(py::module_& m) {
  py::register_exception<HoaError>(m, "HoaError", PyExc_ValueError);

  py::class_<Dfa, std::shared_ptr<Dfa>>(m, "Dfa")
      .def(py::init([](std::vector<std::string> propositions, std::vector<std::vector<std::string>> letters, int num_states,
                       int initial, const StateList& accepting, const StateTable& transitions, const OptionalState& trap,
                       std::vector<std::string> state_formulas) {
             return std::make_shared<Dfa>(std::move(propositions), std::move(letters), num_states, initial,
                                          stateList(accepting, "dfa.accepting"),
                                          stateTable(transitions, "dfa.transitions"), trapState(trap),
                                          std::move(state_formulas));
           }),
           py::arg("propositions"), py::arg("letters"), py::arg("num_states"), py::arg("initial"), py::arg("accepting"),
           py::arg("transitions"), py::arg("trap") = py::none(), py::arg("state_formulas") = std::vector<std::string>{},
           "A DFA table, built directly (no JSON): transitions[state][letter] as a (num_states, num_letters) integer "
           "array or rows of ints; accepting as integers; letters are lists of proposition names; trap: the "
           "non-accepting sink or None (none); state_formulas: one text per state or none. Raises ValueError naming "
           "the field.")
      .def_static("from_json_text", [](const std::string& text) {
             py::gil_scoped_release release;
             return std::make_shared<Dfa>(Dfa::fromJsonText(text));
           },
                  py::arg("text"), "Read the \"ltlplan.dfa\" JSON format (raises ValueError naming the field).")
      .def_static("from_dict", [](const JsonObject& d) { return std::make_shared<Dfa>(dfaFromJson(toJson(d, "dfa"))); },
                  py::arg("data"),
                  "Read an \"ltlplan.dfa\" document given as a dict: converted once into a JSON document and read "
                  "by the same reader as from_json_text (raises ValueError naming the field).")
      .def("to_json_text", [](const Dfa& d) { return d.toJsonText(); })
      .def_property_readonly("num_states", &Dfa::numStates)
      .def_property_readonly("num_letters", &Dfa::numLetters)
      .def_property_readonly("initial", &Dfa::initial)
      .def_property_readonly("trap", [](const Dfa& d) -> std::optional<int> {
        if (d.trap() < 0) return std::nullopt;
        return d.trap();
      }, "The non-accepting sink, or None.")
      .def_property_readonly("transitions", &transitionArray,
                             "transitions[state][letter]: a (num_states, num_letters) int32 array (a copy).")
      .def_property_readonly("accepting", [](const Dfa& d) {
        const auto a = d.accepting();
        return std::set<int>(a.begin(), a.end());
      })
      .def_property_readonly("propositions", &Dfa::propositions)
      .def_property_readonly("letters", &Dfa::letters)
      .def_property_readonly("state_formulas", &Dfa::stateFormulas)
      .def("letter_index", &Dfa::letterIndex, py::arg("letter"))
      .def("step", [](const Dfa& d, int q, const std::vector<std::string>& letter) {
        if (q < 0 || q >= d.numStates()) throw py::index_error("state out of range");
        const int l = d.letterIndex(letter);
        if (l < 0) throw py::value_error("letter is not in the DFA's alphabet");
        return d.step(q, l);
      }, py::arg("state"), py::arg("letter"))
      .def("accepts", &Dfa::accepts, py::arg("trace"))
      .def("is_empty", &Dfa::isEmpty);

  m.def("dfa_from_hoa", [](const std::string& text, std::optional<std::vector<std::vector<std::string>>> letters,
                           std::optional<std::string> alive, bool minimize) {
    HoaOptions o;
    o.letters = std::move(letters);
    o.alive = alive ? *alive : std::string();
    o.minimize = minimize;
    py::gil_scoped_release release;
    return std::make_shared<Dfa>(dfaFromHoa(text, o));
  }, py::arg("text"), py::arg("letters") = py::none(), py::arg("alive") = "auto", py::arg("minimize") = true,
     "Read one deterministic HOA v1 automaton as a DFA over finite traces (the C++ reader dfaFromHoa). letters: "
     "the letters that can occur (each projected onto the automaton's propositions, the empty letter added); "
     "None: an ltlplan-letters header's, else every subset. alive: the proposition of Spot's LTLf encoding, "
     "\"auto\" (\"alive\" when there is one) or None (read the automaton as it is). Raises HoaError (a "
     "ValueError) for malformed or unsupported input.");

  py::class_<Stage>(m, "Stage")
      .def_readonly("dfa_state", &Stage::dfa_state)
      .def_readonly("cells", &Stage::cells)
      .def_readonly("target_cell", &Stage::target_cell)
      .def("__repr__", [](const Stage& s) {
        return "<Stage q=" + std::to_string(s.dfa_state) + " cells=" + std::to_string(s.cells.size()) +
               " target=" + std::to_string(s.target_cell) + ">";
      });

  py::class_<Route>(m, "Route")
      .def_property_readonly("status", [](const Route& r) { return toString(r.status); })
      .def_readonly("message", &Route::message)
      .def_property_readonly("steps", [](const Route& r) {
        std::vector<std::pair<int, int>> out;
        for (const auto& s : r.steps) out.push_back({s.cell, s.dfa_state});
        return out;
      })
      .def_property_readonly("cells", [](const Route& r) {
        std::vector<int> out;
        for (const auto& s : r.steps) out.push_back(s.cell);
        return out;
      })
      .def_readonly("stages", &Route::stages)
      .def_readonly("cost", &Route::cost)
      .def_readonly("expanded", &Route::expanded)
      .def_readonly("generated", &Route::generated)
      .def_readonly("time_s", &Route::time_s);

  m.def("search_product", [](const Decomposition& d, const Dfa& dfa, const std::string& algorithm, std::size_t max_expansions,
                             double timeout_s, std::vector<bool> blocked_cells, std::vector<double> cell_penalty) {
    SearchOptions o;
    o.algorithm = highLevelFromString(algorithm);  // "none" is refused by the search
    o.max_expansions = max_expansions;
    o.timeout_s = timeout_s;
    o.blocked_cells = std::move(blocked_cells);
    o.cell_penalty = std::move(cell_penalty);
    py::gil_scoped_release release;
    const TransitionSystem ts(d, dfa);
    return searchProduct(ts, o);
  }, py::arg("decomposition"), py::arg("dfa"), py::arg("algorithm") = "dijkstra", py::arg("max_expansions") = 0,
     py::arg("timeout_s") = 0.0, py::arg("blocked_cells") = std::vector<bool>{}, py::arg("cell_penalty") = std::vector<double>{},
     "Search the transition system x DFA product for an accepting route (BFS: fewest cells; Dijkstra: shortest).");

  m.def("cell_letters", [](const Decomposition& d, const Dfa& dfa) {
    const TransitionSystem ts(d, dfa);
    std::vector<int> out;
    for (int c = 0; c < d.numCells(); ++c) out.push_back(ts.cellLetter(c));
    return out;
  }, py::arg("decomposition"), py::arg("dfa"), "Index of each cell's letter in the DFA's alphabet.");

  py::class_<ScheduledLeg>(m, "ScheduledLeg")
      .def_readonly("dfa_state", &ScheduledLeg::dfa_state)
      .def_readonly("next_state", &ScheduledLeg::next_state)
      .def_readonly("goal", &ScheduledLeg::goal)
      .def_readonly("excluded", &ScheduledLeg::excluded);

  py::class_<GoalSchedule>(m, "GoalSchedule")
      .def_readonly("supported", &GoalSchedule::supported)
      .def_readonly("satisfiable", &GoalSchedule::satisfiable)
      .def_readonly("reason", &GoalSchedule::reason)
      .def_readonly("legs", &GoalSchedule::legs);

  m.def("visit_dfa", [](const Decomposition& d, const Dfa& dfa) {
    const TransitionSystem ts(d, dfa);
    return ts.dfa();
  }, py::arg("decomposition"), py::arg("dfa"),
     "The automaton planning runs on this decomposition: the task's DFA read over three-valued letters where "
     "the decomposition has visit bands, else the task's DFA.");
  m.def("goal_schedule", [](const Decomposition& d, const Dfa& dfa) {
    const TransitionSystem ts(d, dfa);
    return goalSchedule(ts);
  }, py::arg("decomposition"), py::arg("dfa"), "The goal-scheduling baseline's legs, read off the DFA.");

  py::class_<StageResult>(m, "StageResult")
      .def_readonly("index", &StageResult::index)
      .def_readonly("dfa_state", &StageResult::dfa_state)
      .def_readonly("cells", &StageResult::cells)
      .def_readonly("target_cell", &StageResult::target_cell)
      .def_readonly("goal_region", &StageResult::goal_region)
      .def_readonly("excluded_regions", &StageResult::excluded_regions)
      .def_property_readonly("status", [](const StageResult& s) { return toString(s.plan.status); })
      .def_property_readonly("path", [](const StageResult& s) { return pointsToArray(s.path); },
                             "The stage's part of the final (shortened) path.")
      .def_property_readonly("raw_path", [](const StageResult& s) { return pointsToArray(s.plan.path); },
                             "The stage's path as the planner returned it.")
      .def_property_readonly("first_solution_s", [](const StageResult& s) { return s.plan.first_solution_s; },
                             "seconds from the stage's beginning to its first solution (hierarchical planning: the "
                             "route-channel path's construction included)")
      .def_readonly("channel_s", &StageResult::channel_s, "seconds spent building the route-channel path")
      .def_property_readonly("iterations", [](const StageResult& s) { return s.plan.iterations; })
      .def_property_readonly("samples", [](const StageResult& s) { return s.plan.samples; })
      .def_property_readonly("motion_checks", [](const StageResult& s) { return s.plan.motion_checks; })
      .def_property_readonly("graph_nodes", [](const StageResult& s) { return s.plan.graph_nodes; })
      .def_property_readonly("graph_edges", [](const StageResult& s) { return s.plan.graph_edges; })
      .def_property_readonly("time_s", [](const StageResult& s) { return s.plan.time_s; })
      .def_property_readonly("source", [](const StageResult& s) { return s.source; },
                             "\"sampling\" (the planner's path) or \"channel\" (the route-channel path)")
      .def_property_readonly("channel_path", [](const StageResult& s) { return pointsToArray(s.channel_path); },
                             "the stage's route-channel path (empty with low_level=\"sampling\")")
      .def_property_readonly("radius_only", [](const StageResult& s) { return s.radius_only; },
                             "the stage's motions were checked against the robot radius alone")
      .def_property_readonly("clearance_share", [](const StageResult& s) { return s.clearance_share; },
                             "share of the soft clearance the stage kept (1, 0.25 or 0)")
      .def_property_readonly("graph_points", [](const StageResult& s) { return pointsToArray(s.plan.graph.nodes); },
                             "Tree/roadmap nodes (with record_graph=True).")
      .def_property_readonly("graph_edge_index", [](const StageResult& s) { return edgesToArray(s.plan.graph.edges); },
                             "Tree/roadmap edges as (M, 2) node indices (with record_graph=True).");

  py::class_<PlanResult>(m, "PlanResult")
      .def_property_readonly("status", [](const PlanResult& r) { return toString(r.status); })
      .def_readonly("message", &PlanResult::message)
      .def_property_readonly("path", [](const PlanResult& r) { return pointsToArray(r.path); })
      .def_property_readonly("raw_path", [](const PlanResult& r) { return pointsToArray(r.raw_path); })
      .def_readonly("path_length", &PlanResult::path_length)
      .def_readonly("replans", &PlanResult::replans)
      .def_readonly("stages", &PlanResult::stages)
      .def_readonly("route", &PlanResult::route)
      .def("to_json_text", [](const PlanResult& r) { return r.toJsonText(); })
      .def_property_readonly("options_json", [](const PlanResult& r) { return r.options.toJsonText(); })
      .def_property_readonly("timings", [](const PlanResult& r) {
        py::dict d;
        d["decomposition_s"] = r.timings.decomposition_s;
        d["product_search_s"] = r.timings.product_search_s;
        d["low_level_s"] = r.timings.low_level_s;
        d["shorten_s"] = r.timings.shorten_s;
        d["total_s"] = r.timings.total_s;
        return d;
      })
      .def_property_readonly("counts", [](const PlanResult& r) {
        py::dict d;
        d["iterations"] = r.iterations;
        d["samples"] = r.samples;
        d["motion_checks"] = r.motion_checks;
        d["graph_nodes"] = r.graph_nodes;
        d["product_expanded"] = r.route.expanded;
        d["product_generated"] = r.route.generated;
        d["string_pulled"] = r.string_pulled;
        return d;
      });

  m.def("plan", [](const Decomposition& d, const Dfa& dfa, const JsonObject& options, bool handle_sigint, double elapsed_s) {
    // The options dict is converted once into a JSON document (no text) and read by the one reader.
    PlanOptions o = planOptionsFromJson(toJson(options, "options"));
    std::atomic<bool> cancel{false};  // outlives the plan call below
    o.cancel = &cancel;
    // Ctrl-C while the GIL is released: a C-level SIGINT handler raises the cancel flag, the
    // planners stop at their next check, and the caller sees status "cancelled".
    SigintToFlag guard(handle_sigint ? &cancel : nullptr);
    if (!(elapsed_s >= 0.0) || !std::isfinite(elapsed_s)) throw std::invalid_argument("elapsed_s: must be a finite number >= 0 (seconds)");
    const auto start = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(elapsed_s));
    py::gil_scoped_release release;
    return plan(d, dfa, o, start);
  }, py::arg("decomposition"), py::arg("dfa"), py::arg("options") = py::dict(), py::arg("handle_sigint") = false,
     py::arg("elapsed_s") = 0.0,
     "Plan with options given as a dict (keys: plan_option_keys(), as in the JSON config). With handle_sigint (main "
     "thread only), Ctrl-C stops planning and the result has status \"cancelled\". elapsed_s: time the caller "
     "already spent (decomposition, DFA); timeout_s counts it.");

  m.def("timeout_result", [](const JsonObject& options, const std::string& message, double decomposition_s, double total_s) {
    // The result of a call whose budget ran out before planning could begin (in the
    // decomposition or the DFA construction): no route, no path, the options validated.
    PlanResult r;
    r.status = PlanStatus::Timeout;
    r.message = message;
    r.options = planOptionsFromJson(toJson(options, "options"));
    r.timings.decomposition_s = decomposition_s;
    r.timings.total_s = total_s;
    return r;
  }, py::arg("options"), py::arg("message"), py::arg("decomposition_s") = 0.0, py::arg("total_s") = 0.0,
     "A result with status \"timeout\", no route and no path (options given as a dict, as for plan, validated).");

  m.def("task_optimum", [](const Map& map, const Dfa& dfa, double spacing, int corner_steps, double timeout_s) {
    TaskOptimumOptions o;
    o.spacing = spacing;
    o.corner_steps = corner_steps;
    o.timeout_s = timeout_s;
    TaskOptimum r;
    {
      py::gil_scoped_release release;
      r = taskOptimum(map, dfa, o);
    }
    py::dict out;
    out["found"] = r.found;
    out["timed_out"] = r.timed_out;
    out["lower"] = r.lower;
    out["upper"] = r.upper;
    out["lower_certified"] = r.lower_certified;
    out["path"] = pointsToArray(r.path);
    out["spacing"] = r.spacing;
    out["events"] = r.events;
    out["vertices"] = r.vertices;
    out["expanded"] = r.expanded;
    out["time_s"] = r.time_s;
    out["message"] = r.message;
    return out;
  }, py::arg("map"), py::arg("dfa"), py::arg("spacing") = 0.0, py::arg("corner_steps") = 8, py::arg("timeout_s") = 120.0,
     "The whole task's optimum on a rectangle map as a certified interval (visibility graph x DFA): a dict with "
     "found, lower, upper (lower <= optimum <= upper), path (of length upper), spacing, events, vertices, "
     "expanded, time_s, timed_out, lower_certified, message.");

  m.def("planner_names", &samplingPlannerNames, "Low-level planners this build offers (built-in, then ompl:NAME).");
  m.def("builtin_planner_names", &builtinPlannerNames, "The built-in low-level planners (the one list of their names).");
  m.def("high_level_names", &highLevelNames, "The values of the high_level option (the one list; the default first).");
  m.def("plan_option_keys", &planOptionKeys,
        "The plan options' keys (the one list: JSON config, Python keywords, command line), in reading order.");
  m.def("has_ompl", &hasOmpl, "Whether the OMPL backend (planner=\"ompl:<Name>\") was built in.");

  m.def("default_plan_options_json", []() { return PlanOptions().toJsonText(); });

  m.def("run_config_file", [](const std::string& path) {
    py::gil_scoped_release release;
    return runConfig(RunConfig::fromFile(path)).dump();
  }, py::arg("path"), "What ltlplan-run does: load a JSON config, plan, return the result JSON text.");
}

}  // namespace ltlplan::bindings
