#pragma once
// What a sampling-based planner sees of the world (OMPL's SpaceInformation + goal, in 2D).

#include <atomic>
#include <cstddef>

#include "ltlplan/geometry.hpp"
#include "ltlplan/sampling/rng.hpp"

namespace ltlplan {

/// A single-query problem: get from start() into the goal set through valid motions.
/// Motions are directed: motionValid(a, b, from_start) may differ from motionValid(b, a, ...),
/// because a stage may leave its start cell only once and may enter its target only at the end.
/// Implementations keep their const methods thread-safe (no shared mutable scratch), so one
/// problem may be shared by planners on several threads.
class PlanningProblem {
 public:
  virtual ~PlanningProblem() = default;
  virtual Vec2 start() const = 0;
  /// A sample from the free sampling region (valid with high probability; callers check).
  virtual Vec2 sampleFree(Rng& rng) const = 0;
  /// A sample in the goal set; false when the goal set has nothing to sample.
  virtual bool sampleGoal(Rng& rng, Vec2* out) const = 0;
  virtual bool isGoal(const Vec2& p) const = 0;
  /// A tree or roadmap node may be placed at p (the start is always valid).
  virtual bool isValid(const Vec2& p) const = 0;
  /// The straight motion a -> b is allowed; `from_start` tells that a is the start point.
  virtual bool motionValid(const Vec2& a, const Vec2& b, bool from_start) const = 0;
  /// The box every state lies in (the workspace shrunk by the robot radius).
  virtual Rect bounds() const = 0;
  /// Area of the sampling region (for the RRT*/PRM* connection radius).
  virtual double samplingMeasure() const = 0;

  PlanningProblem() = default;
  PlanningProblem(const PlanningProblem&) = delete;
  PlanningProblem& operator=(const PlanningProblem&) = delete;

  /// motionValid calls so far (over all threads).
  std::size_t motionChecks() const { return motion_checks_.load(std::memory_order_relaxed); }

 protected:
  /// Implementations count each motionValid call with countMotionCheck().
  void countMotionCheck() const { motion_checks_.fetch_add(1, std::memory_order_relaxed); }

 private:
  mutable std::atomic<std::size_t> motion_checks_{0};
};

}  // namespace ltlplan
