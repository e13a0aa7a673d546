#pragma once
// Shortening of planned paths: shortcuts within each stage and the funnel algorithm along the
// path's cell channel. Every change is re-validated exactly by the stage's own problem
// (collision with the robot radius, the cells a stage may pass, clearance, one-way zones),
// so a shortened path is never less valid than the planned one.

#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/sampling/problem.hpp"
#include "ltlplan/sampling/rng.hpp"

namespace ltlplan {

/// A portal as seen travelling along a channel: its left and right end points.
struct Portal {
  Vec2 left;
  Vec2 right;
};

/// Shortest polyline from `start` to `end` that passes through every portal in order (the
/// "simple stupid funnel" string-pulling algorithm; exact for a channel of convex cells).
std::vector<Vec2> funnelPath(const Vec2& start, const std::vector<Portal>& portals, const Vec2& end);

/// How much of a portal's length string pulling keeps clear at each end: the portal is shrunk by
/// min(shrink, kPortalShare * width) at both ends, so a narrow door or slot keeps its middle
/// kPortalShare-complement open instead of closing. kPortalShare > kClearanceShare / 2 keeps the
/// shrunk ends beyond the soft clearance of a door or slot (see cellClearances).
constexpr double kPortalShare = 0.3;
double portalShrink(double width, double shrink);

/// The portal with its left end moved shrink_left (m) towards the right and its right end
/// shrink_right towards the left; a portal narrower than both together becomes one point.
Portal shrinkPortal(const Portal& p, double shrink_left, double shrink_right);

/// The portals between consecutive cells of a channel, each shrunk by `shrink` at both ends
/// (a portal narrower than 2 * shrink collapses to its midpoint). False if two consecutive cells
/// are not adjacent.
bool channelPortals(const Decomposition& d, const std::vector<int>& cells, double shrink, std::vector<Portal>* out);

/// Shorten one stage's path in place: greedy vertex shortcuts, then `iterations` random
/// shortcuts between points anywhere on the path. The path keeps its start and still ends on
/// entering the goal.
void shortcutStage(const PlanningProblem& problem, std::vector<Vec2>* path, Rng& rng, std::size_t iterations);

/// Builds stage k's problem for a given start point.
using ProblemFactory = std::function<std::unique_ptr<PlanningProblem>(const Vec2& start)>;

/// The route-channel path of one stage: from `start` through the portals between consecutive
/// `cells` (the stage's route cells followed by its target cell), each shrunk at both ends by
/// portalShrink(width, clearance), string-pulled (funnel algorithm, with the entry point into the
/// target placed by golden-section search) and repaired locally where it grazes something. The
/// result is valid for the stage's problem (every segment checked by its motionValid); empty when
/// no valid path was found. `motion_checks` (optional) is increased by the checks made.
std::vector<Vec2> channelPath(const Decomposition& d, const ProblemFactory& stage, const std::vector<int>& cells,
                              const Vec2& start, double clearance, std::size_t* motion_checks = nullptr);

/// The route-channel paths of a whole route at once: piece k runs from where piece k - 1 ends
/// through `channels[k]` (stage k's route cells followed by its target cell), the points where the
/// stages meet placed together (coordinate descent over all of them) instead of stage by stage.
/// Each piece is valid for its stage's problem; empty when no valid set was found.
std::vector<std::vector<Vec2>> taskChannelPaths(const Decomposition& d, const std::vector<ProblemFactory>& stages,
                                                const std::vector<std::vector<int>>& channels, const Vec2& start,
                                                double clearance, std::size_t* motion_checks = nullptr);

struct ShortenOptions {
  std::size_t iterations = 100;
  /// Clearance the stages keep; portals are shrunk by it before string pulling.
  double clearance = 0.0;
  /// Optional: per stage, a channel of cells (ending in the stage's goal cell) to pull the
  /// string through besides the one the path itself passes, e.g. the high-level route's.
  const std::vector<std::vector<int>>* channels = nullptr;
  /// Shorten the whole task, not leg by leg: the stage points (where one stage enters its goal and
  /// the next begins) slide inside their goal cells to where the two legs meeting there are
  /// shortest, shortcuts cross stage boundaries, and strings are pulled with the stage points just
  /// inside the goal (kStageDepth) instead of the clearance deep. Every change is validated by the
  /// stages' own problems, so the label trace stays accepted and the robot radius and the soft
  /// clearance are kept as before.
  bool task = false;
};

/// How far inside its goal cell a stage point lies when the whole task is shortened (m; at most
/// 0.45 of the cell's extent).
constexpr double kStageDepth = 1e-3;

/// The whole-task pass on its own (what shortenStages does after its legs when options.task is
/// set): slide every stage point inside its goal cell and take `iterations` random shortcuts that
/// cross a stage boundary (the new stage point where the shortcut enters the goal cell), then
/// shortcut each stage again. Pieces as for shortenStages; each stays valid for its stage.
std::vector<std::vector<Vec2>> shortenTask(const Decomposition& d, const std::vector<ProblemFactory>& stages,
                                           std::vector<std::vector<Vec2>> pieces, std::size_t iterations, Rng& rng,
                                           std::size_t* motion_checks = nullptr);

struct ShortenStats {
  double length_before = 0.0;
  double length_after = 0.0;
  bool funnel_applied = false;
  std::size_t motion_checks = 0;
  double time_s = 0.0;
};

/// Shorten a path made of stage pieces (piece k starts where piece k-1 ends and ends on
/// entering stage k's goal). Returns the new pieces; each is valid for its stage's problem.
std::vector<std::vector<Vec2>> shortenStages(const Decomposition& d, const std::vector<ProblemFactory>& stages,
                                             std::vector<std::vector<Vec2>> pieces, const ShortenOptions& options,
                                             Rng& rng, ShortenStats* stats);

}  // namespace ltlplan
