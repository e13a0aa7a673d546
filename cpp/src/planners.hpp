#pragma once
// The built-in sampling planners (one algorithm per file).

#include "planner_common.hpp"

namespace ltlplan {

class Rrt final : public detail::TimedPlanner {
 public:
  std::string name() const override { return "rrt"; }

 protected:
  void search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
              const detail::SolveClock& clock, StagePlan& out) const override;
};

/// PRM, and PRM* (k = e (1 + 1/d) log n neighbours, anytime) when `star`.
class Prm final : public detail::TimedPlanner {
 public:
  explicit Prm(bool star) : star_(star) {}
  std::string name() const override { return star_ ? "prmstar" : "prm"; }

 protected:
  void search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
              const detail::SolveClock& clock, StagePlan& out) const override;

 private:
  bool star_;
};

class RrtStar final : public detail::TimedPlanner {
 public:
  std::string name() const override { return "rrtstar"; }

 protected:
  void search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
              const detail::SolveClock& clock, StagePlan& out) const override;
};

class RrtConnect final : public detail::TimedPlanner {
 public:
  std::string name() const override { return "rrtconnect"; }

 protected:
  void search(const PlanningProblem& problem, Rng& rng, const SamplingOptions& o, Clock::time_point deadline,
              const detail::SolveClock& clock, StagePlan& out) const override;
};

}  // namespace ltlplan
