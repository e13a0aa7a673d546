#pragma once
// The optimum of a whole task on a rectangle map: the shortest path whose label trace the DFA
// accepts, as a certified interval. A visibility graph over the obstacle corners, the region
// corners and points spaced along the region edges, taken in product with the DFA: the DFA is
// stepped along each segment's sequence of faces (the letter changes where the segment crosses a
// region's edge) and around each point through the faces that meet there. Cells a safety rule
// forbids are obstacles in the states where they are forbidden, through the product.
//
// Semantics: the infimum over paths that keep out of the obstacles' interiors (grown by the robot
// radius) and whose trace (the letters of the open faces they pass, repeated letters merged) the
// DFA accepts; a visit counts from the first touch of a region. The optimum path bends only at
// obstacle and region corners and at the points where the DFA changes state; the latter are the
// only ones the graph has to approximate, so with edge points at most `spacing` apart the graph's
// shortest path is at most events * spacing longer than the optimum (events: the most DFA state
// changes an accepting run can make). One-way zones are not modelled: on a map with them `lower`
// stays a lower bound, `upper` may be below what a path that obeys them needs.

#include <cstddef>
#include <string>
#include <vector>

#include "ltlplan/dfa.hpp"
#include "ltlplan/geometry.hpp"
#include "ltlplan/map.hpp"

namespace ltlplan {

struct TaskOptimumOptions {
  /// Largest distance (m) between consecutive points placed on a region edge; 0 = automatic,
  /// 1/1000 of the workspace's larger side.
  double spacing = 0.0;
  /// With robot_radius > 0 the grown obstacles have round corners; each quarter circle is
  /// approximated by this many steps, inside the disc (the lower bound's obstacles) and around it
  /// (the upper bound's).
  int corner_steps = 8;
  /// Wall-clock budget (s); the result says when it ran out.
  double timeout_s = 120.0;
};

struct TaskOptimum {
  bool found = false;
  /// The budget ran out before the search finished (found is false then).
  bool timed_out = false;
  /// A certified interval for the optimum: lower <= optimum <= upper. `lower_certified` is false
  /// when the DFA has cycles between states (the events bound does not hold), in which case
  /// lower uses the events of the found path.
  double lower = 0.0;
  double upper = 0.0;
  bool lower_certified = true;
  /// A path of length `upper` (for robot_radius > 0: around the stepped obstacles).
  std::vector<Vec2> path;
  /// The spacing used, the bound on state changes, the graph's size and the time taken.
  double spacing = 0.0;
  int events = 0;
  std::size_t vertices = 0;
  std::size_t expanded = 0;
  double time_s = 0.0;
  std::string message;
};

/// The task optimum of `map` for `dfa`. Throws std::invalid_argument for a proposition that is
/// not a region of the map, a bad option, or a DFA that steps on a repeated letter (the trace of a
/// continuous path has no letter count; such a task, e.g. one built with X, is not supported).
TaskOptimum taskOptimum(const Map& map, const Dfa& dfa, const TaskOptimumOptions& options = {});

}  // namespace ltlplan
