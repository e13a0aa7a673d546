#pragma once
// The two kinds of low-level problem: a stage of a high-level route (cells with roles) and a
// goal-scheduling leg over the whole free space (regions to reach and to avoid).

#include <cstdint>
#include <memory>
#include <vector>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/sampling/problem.hpp"

namespace ltlplan {

/// The soft clearance of each cell: how far (m, beyond the robot radius) motions through the cell
/// keep from obstacles and from cells they may not enter. It is min(clearance, kClearanceShare *
/// w), where w is the half-width of the passage the cell lies in: for every row of the cell (a
/// line at fixed y), half the free interval between the grown obstacles (obstacles grown by the
/// robot radius) beside the cell on its left and right and the bounds the robot's centre must
/// stay in; for every column likewise; the smallest over all rows and columns. In open space this
/// is the full clearance; in a slot, a door or a strip narrower than 2 clearance / kClearanceShare
/// it is a share of its half-width, so the passage stays open. The robot radius stays the one
/// hard constraint.
constexpr double kClearanceShare = 0.5;
std::vector<double> cellClearances(const Decomposition& decomposition, double clearance);
using CellClearances = std::shared_ptr<const std::vector<double>>;

/// What a cell is to the current stage.
enum class CellRole : std::uint8_t {
  Forbidden,  // its letter would change the DFA state: not entered, and kept the soft clearance away from
  Outside,    // harmless but not part of the corridor: not entered, no clearance needed
  Allowed,    // may be sampled in and travelled through
  Target,     // entering it ends the stage: allowed only as the final stretch of a motion
  ExitOnly,   // the entry cell when re-entering it would change the DFA state: left once
};

/// One stage of the hierarchical planner. Motions must stay inside the union of cells whose
/// role allows them, respect one-way zones, and never touch an obstacle (exact check, robot
/// radius included): the hard constraints. They also keep the soft clearance from Forbidden
/// cells, from the target (unless entering it) and from obstacles: the smallest per-cell
/// clearance (`clearances`, see cellClearances) of the cells the motion passes or touches at its
/// ends; without `clearances` every cell has `clearance`. A motion from the start may come as close
/// as the start itself is, and must end where its own clearance holds.
///
/// Takes a share of the decomposition's ownership. Its const methods may be called from several
/// threads at once (scratch buffers are per thread; motionChecks() is an atomic count).
class CellStageProblem final : public PlanningProblem {
 public:
  CellStageProblem(const Decomposition& decomposition, std::vector<CellRole> roles,
                   std::vector<int> sample_cells, std::vector<int> target_cells, const Vec2& start,
                   double clearance, CellClearances clearances = nullptr);

  Vec2 start() const override { return start_; }
  Vec2 sampleFree(Rng& rng) const override;
  bool sampleGoal(Rng& rng, Vec2* out) const override;
  bool isGoal(const Vec2& p) const override;
  bool isValid(const Vec2& p) const override;
  bool motionValid(const Vec2& a, const Vec2& b, bool from_start) const override;
  Rect bounds() const override { return bounds_; }
  double samplingMeasure() const override { return sample_area_; }

 private:
  bool clearOf(const Vec2& a, const Vec2& b, double margin, int leaving, int entering) const;
  /// Soft clearance at a point: the smallest of the cells whose closed rectangle holds it.
  double marginAt(const Vec2& p) const;
  Vec2 sampleIn(const std::vector<int>& cells, const std::vector<double>& cumulative, Rng& rng) const;

  std::shared_ptr<const Decomposition> keep_;  // keeps d_ alive
  const Decomposition& d_;
  std::vector<CellRole> roles_;
  std::vector<int> sample_cells_;
  std::vector<double> sample_cum_;
  std::vector<int> target_cells_;
  std::vector<double> target_cum_;
  Vec2 start_;
  double clearance_;
  CellClearances clearances_;
  double start_clearance_;
  double sample_area_ = 0.0;
  Rect bounds_;
};

/// One leg of the goal-scheduling baseline: reach region `goal` anywhere in the free space while
/// avoiding the `excluded` rectangles (hard), keeping the soft clearance (as CellStageProblem)
/// from them and from obstacles. Shares the decomposition's ownership; const methods are
/// thread-safe, as for CellStageProblem.
class RegionStageProblem final : public PlanningProblem {
 public:
  RegionStageProblem(const Decomposition& decomposition, const Rect& goal, std::vector<Rect> excluded,
                     const Vec2& start, double clearance, CellClearances clearances = nullptr);

  Vec2 start() const override { return start_; }
  Vec2 sampleFree(Rng& rng) const override;
  bool sampleGoal(Rng& rng, Vec2* out) const override;
  bool isGoal(const Vec2& p) const override { return goal_.containsStrict(p); }
  bool isValid(const Vec2& p) const override;
  bool motionValid(const Vec2& a, const Vec2& b, bool from_start) const override;
  Rect bounds() const override { return bounds_; }
  double samplingMeasure() const override { return bounds_.area(); }

 private:
  std::shared_ptr<const Decomposition> keep_;  // keeps d_ alive
  const Decomposition& d_;
  Rect goal_;
  std::vector<Rect> excluded_;
  double marginAt(const Vec2& p) const;
  double marginAlong(const Vec2& a, const Vec2& b) const;

  Vec2 start_;
  double clearance_;
  CellClearances clearances_;
  double start_clearance_;
  Rect bounds_;
};

/// Motion a -> b has no component against the direction of any one-way zone it crosses.
bool respectsOneWay(const std::vector<OneWayZone>& zones, const Vec2& a, const Vec2& b);

}  // namespace ltlplan
