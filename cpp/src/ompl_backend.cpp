// The same stage problem handed to OMPL: ltlplan's exact state and motion checks become OMPL's
// StateValidityChecker and MotionValidator, the stage's sampling region OMPL's state sampler,
// the stage's target a sampleable goal region.
//
// OMPL seeds its random generators from one process-wide seed (ompl::RNG::setSeed, honoured only
// before the first generator exists), so OMPL runs are not reproducible per call the way the
// built-in planners are.

#include "ompl_backend.hpp"

#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>

#include "planner_common.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace ltlplan {

namespace {

Vec2 toVec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1]};
}

class Validity final : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, const PlanningProblem& p) : ob::StateValidityChecker(si), p_(p) {}
  bool isValid(const ob::State* s) const override {
    const Vec2 v = toVec(s);
    return v == p_.start() || p_.isValid(v);
  }

 private:
  const PlanningProblem& p_;
};

class Motion final : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, const PlanningProblem& p) : ob::MotionValidator(si), p_(p) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Vec2 a = toVec(s1);
    const bool ok = p_.motionValid(a, toVec(s2), a == p_.start());
    if (ok) ++valid_; else ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    // Bisect for the last valid fraction of the motion (used by a few planners to extend).
    const Vec2 a = toVec(s1);
    const Vec2 b = toVec(s2);
    double lo = 0.0;
    double hi = 1.0;
    for (int i = 0; i < 20; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (p_.motionValid(a, a + mid * (b - a), a == p_.start())) lo = mid; else hi = mid;
    }
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const PlanningProblem& p_;
};

/// OMPL's samplers draw from the stage's own sampling region (its route cells).
class StageSampler final : public ob::StateSampler {
 public:
  StageSampler(const ob::StateSpace* space, const PlanningProblem& p, Rng& rng) : ob::StateSampler(space), p_(p), rng_(rng) {}
  void sampleUniform(ob::State* s) override { set(s, p_.sampleFree(rng_)); }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    const Vec2 c = toVec(near);
    set(s, clamp(Vec2(c.x() + rng_.uniform(-distance, distance), c.y() + rng_.uniform(-distance, distance))));
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double stddev) override {
    // Box-Muller with the stage's generator.
    const double u1 = std::max(rng_.uniform(), 1e-300);
    const double u2 = rng_.uniform();
    const double r = stddev * std::sqrt(-2.0 * std::log(u1));
    const Vec2 c = toVec(mean);
    set(s, clamp(Vec2(c.x() + r * std::cos(2.0 * M_PI * u2), c.y() + r * std::sin(2.0 * M_PI * u2))));
  }

 private:
  Vec2 clamp(const Vec2& v) const { return p_.bounds().closestPoint(v); }
  static void set(ob::State* s, const Vec2& v) {
    auto* r = s->as<ob::RealVectorStateSpace::StateType>();
    r->values[0] = v.x();
    r->values[1] = v.y();
  }
  const PlanningProblem& p_;
  Rng& rng_;
};

class Target final : public ob::GoalSampleableRegion {
 public:
  Target(const ob::SpaceInformationPtr& si, const PlanningProblem& p, Rng& rng) : ob::GoalSampleableRegion(si), p_(p), rng_(rng) {
    setThreshold(0.5);  // GoalRegion tests distanceGoal() < threshold: 0 inside, 1 outside
  }
  bool isSatisfied(const ob::State* s) const override { return p_.isGoal(toVec(s)); }
  double distanceGoal(const ob::State* s) const override { return p_.isGoal(toVec(s)) ? 0.0 : 1.0; }
  void sampleGoal(ob::State* s) const override {
    Vec2 g = p_.start();
    ++drawn_;
    for (int i = 0; i < 100; ++i) {
      if (!p_.sampleGoal(rng_, &g)) break;
      if (p_.isValid(g)) {
        found_ = true;
        break;
      }
    }
    auto* r = s->as<ob::RealVectorStateSpace::StateType>();
    r->values[0] = g.x();
    r->values[1] = g.y();
  }
  unsigned int maxSampleCount() const override { return kMaxSamples; }
  /// Every goal sample OMPL may draw was drawn and none was valid. OMPL's
  /// PlannerInputStates::nextGoal(ptc) then waits for more (for goals sampled by another
  /// thread) until the termination condition holds, which a motion-check budget never
  /// reaches while nothing is checked; the termination condition asks this instead.
  bool exhausted() const { return !found_ && drawn_ >= kMaxSamples; }

 private:
  static constexpr unsigned int kMaxSamples = 1000;
  const PlanningProblem& p_;
  Rng& rng_;
  mutable unsigned int drawn_ = 0;
  mutable bool found_ = false;
};

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::map<std::string, Factory>& registry() {
  // LazyPRM (adds vertices without checking them, so a budget in
  // motion checks never stops it) and InformedRRTstar (samples the whole space until it has a
  // solution) do not fit stage problems and are left out.
  static const std::map<std::string, Factory> r = {
      {"RRT", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRT>(si); }},
      {"RRTConnect", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); }},
      {"RRTstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); }},
      {"PRM", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }},
      {"PRMstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRMstar>(si); }},
      {"BITstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::BITstar>(si); }},
  };
  return r;
}

class OmplPlanner final : public detail::TimedPlanner {
 public:
  explicit OmplPlanner(std::string name) : name_(std::move(name)) {
    if (registry().count(name_) == 0) {
      std::string names;
      for (const auto& n : omplPlannerNames()) names += (names.empty() ? "" : ", ") + n;
      throw std::invalid_argument("planner: 'ompl:" + name_ + "' is not an available OMPL planner (" + names + ")");
    }
  }
  std::string name() const override { return "ompl:" + name_; }


 protected:
  void search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
              const detail::SolveClock& clock, StagePlan& out) const override {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    const Rect b = problem.bounds();
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, b.xmin);
    bounds.setLow(1, b.ymin);
    bounds.setHigh(0, b.xmax);
    bounds.setHigh(1, b.ymax);
    space->setBounds(bounds);
    space->setStateSamplerAllocator(
        [&problem, &rng](const ob::StateSpace* sp) { return std::make_shared<StageSampler>(sp, problem, rng); });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<Validity>(si, problem));
    si->setMotionValidator(std::make_shared<Motion>(si, problem));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::RealVectorStateSpace> start(space);
    start[0] = problem.start().x();
    start[1] = problem.start().y();
    pdef->addStartState(start);
    auto target = std::make_shared<Target>(si, problem, rng);
    pdef->setGoal(target);
    // Stop at the first exact solution (optimizing planners too: any path meets the cost
    // threshold), at the deadline, or after max_iterations motion checks. step_size and
    // goal_bias become OMPL's "range" and "goal_bias" where the planner has them.
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    pdef->setOptimizationObjective(objective);
    ob::PlannerPtr planner = registry().at(name_)(si);
    planner->setProblemDefinition(pdef);
    if (planner->params().hasParam("range")) planner->params().setParam("range", std::to_string(o.step_size));
    if (planner->params().hasParam("goal_bias")) planner->params().setParam("goal_bias", std::to_string(o.goal_bias));
    planner->setup();
    const std::size_t check_budget = o.max_iterations;
    ob::PlannerTerminationCondition ptc([&]() {
      return Clock::now() > deadline || clock.checks() >= check_budget || target->exhausted() ||
             (o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed));
    });
    const ob::PlannerStatus status = planner->solve(ptc);
    out.iterations = clock.checks();
    if (status == ob::PlannerStatus::EXACT_SOLUTION) {
      auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
      for (unsigned int i = 0; i < static_cast<unsigned int>(path->getStateCount()); ++i) out.path.push_back(toVec(path->getState(i)));
      detail::cutAtGoal(problem, &out.path);
      // OMPL's roadmap planners treat motions as symmetric; re-check the directed ones.
      bool ok = !out.path.empty() && problem.isGoal(out.path.back());
      for (std::size_t i = 1; ok && i < out.path.size(); ++i) ok = problem.motionValid(out.path[i - 1], out.path[i], i == 1);
      if (ok) {
        out.status = PlannerStatus::Solved;
        out.first_solution_s = clock.elapsed();
      } else {
        out.path.clear();
      }
    } else if (Clock::now() > deadline) {
      out.status = PlannerStatus::Timeout;
    }
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    out.graph_nodes = data.numVertices();
    out.graph_edges = data.numEdges();
    if (o.record_graph) {
      for (unsigned int i = 0; i < data.numVertices(); ++i) out.graph.nodes.push_back(toVec(data.getVertex(i).getState()));
      for (unsigned int i = 0; i < data.numVertices(); ++i) {
        std::vector<unsigned int> edges;
        data.getEdges(i, edges);
        for (unsigned int j : edges) out.graph.edges.push_back({static_cast<int>(i), static_cast<int>(j)});
      }
    }
  }

 private:
  std::string name_;
};

}  // namespace

std::unique_ptr<SamplingPlanner> makeOmplPlanner(const std::string& name) { return std::make_unique<OmplPlanner>(name); }

std::vector<std::string> omplPlannerNames() {
  std::vector<std::string> names;
  for (const auto& [n, v] : registry()) names.push_back(n);
  return names;
}

}  // namespace ltlplan
