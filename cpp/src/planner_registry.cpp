// Planner names -> implementations.

#include <array>
#include <stdexcept>

#include "ltlplan/sampling/planner.hpp"
#include "planners.hpp"

#ifdef LTLPLAN_WITH_OMPL
#include "ompl_backend.hpp"
#endif

namespace ltlplan {

std::string toString(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::Solved: return "solved";
    case PlannerStatus::Failed: return "failed";
    case PlannerStatus::Timeout: return "timeout";
  }
  return "?";
}

double pathLength(const std::vector<Vec2>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

namespace {

/// The built-in planners: the one list of their names (JSON, C++, Python and the command line
/// read it through builtinPlannerNames) and how each is made.
struct BuiltInPlanner {
  const char* name;
  std::unique_ptr<SamplingPlanner> (*make)();
};

const std::array<BuiltInPlanner, 5> kBuiltInPlanners = {{
    {"rrt", []() -> std::unique_ptr<SamplingPlanner> { return std::make_unique<Rrt>(); }},
    {"prm", []() -> std::unique_ptr<SamplingPlanner> { return std::make_unique<Prm>(false); }},
    {"rrtstar", []() -> std::unique_ptr<SamplingPlanner> { return std::make_unique<RrtStar>(); }},
    {"prmstar", []() -> std::unique_ptr<SamplingPlanner> { return std::make_unique<Prm>(true); }},
    {"rrtconnect", []() -> std::unique_ptr<SamplingPlanner> { return std::make_unique<RrtConnect>(); }},
}};

}  // namespace

std::vector<std::string> builtinPlannerNames() {
  std::vector<std::string> names;
  for (const auto& p : kBuiltInPlanners) names.emplace_back(p.name);
  return names;
}

std::unique_ptr<SamplingPlanner> makeSamplingPlanner(const std::string& name) {
  for (const auto& p : kBuiltInPlanners) {
    if (name == p.name) return p.make();
  }
  if (name.rfind("ompl:", 0) == 0) {
#ifdef LTLPLAN_WITH_OMPL
    return makeOmplPlanner(name.substr(5));
#else
    throw std::invalid_argument("planner: '" + name +
                                "' needs the OMPL backend; rebuild with -DLTLPLAN_WITH_OMPL=ON (Debian libompl-dev)");
#endif
  }
  std::string names;
  for (const auto& n : samplingPlannerNames()) names += (names.empty() ? "\"" : ", \"") + n + "\"";
  throw std::invalid_argument("planner: '" + name + "' is not one of " + names);
}

std::vector<std::string> samplingPlannerNames() {
  std::vector<std::string> names = builtinPlannerNames();
#ifdef LTLPLAN_WITH_OMPL
  for (const auto& n : omplPlannerNames()) names.push_back("ompl:" + n);
#endif
  return names;
}

bool hasOmpl() {
#ifdef LTLPLAN_WITH_OMPL
  return true;
#else
  return false;
#endif
}

}  // namespace ltlplan
