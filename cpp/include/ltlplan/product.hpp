#pragma once
// Transition system (cells) x DFA product, explored on the fly by BFS or Dijkstra.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/dfa.hpp"

namespace ltlplan {

/// A three-valued letter: the propositions that hold for sure (the robot's centre is in the
/// region's visit area) and those that are uncertain (the centre is in the region but not in
/// its visit area); indices into a DFA's propositions, sorted.
struct VisitLetter {
  std::vector<int> definite;
  std::vector<int> uncertain;
};

/// The task DFA read robustly over three-valued letters: a trace is accepted when the task DFA
/// accepts it for every choice of the uncertain propositions, letter by letter (a band letter
/// counts as in the region where that makes the task harder: entering a region the task
/// forbids, and as outside where that does: visiting a region the task asks for). States
/// 0 .. n-1 are the task DFA's own states; further states are sets of them (the task DFA's
/// state is not yet known); a set that holds the trap is the trap. Letters: the task DFA's
/// letters (same indices), then one per distinct element of `letters` with uncertain
/// propositions, its names the definite propositions and the uncertain ones followed by '?'.
/// `letter_index` (if not null) receives the letter of each element of `letters`. Throws
/// std::invalid_argument when a completion (definite plus some uncertain propositions) is not in
/// the task DFA's alphabet or the automaton grows past 100,000 states.
Dfa visitDfa(const Dfa& task, const std::vector<VisitLetter>& letters, std::vector<int>* letter_index = nullptr);

/// The transition system of a decomposition: states = cells, transitions = directed
/// adjacency, labels = the cells' region sets, initial state = the cell containing the start.
/// Binding it to a DFA maps every cell to the index of its letter in the DFA's alphabet. When
/// the decomposition has visit bands (cells inside a region but not visit_depth deep), the
/// cells' letters are three-valued and dfa() is the visitDfa() of the task's DFA; otherwise it
/// is the task's DFA itself.
///
/// It owns what it refers to: a share of the decomposition (which is always held by a
/// std::shared_ptr, see Decomposition) and a DFA (copied, or shared). So this is safe, nothing
/// dangles:
/// \code
/// TransitionSystem ts(*Decomposition::build(map), Dfa::fromJsonText(text));
/// \endcode
/// Immutable: const methods may be called from several threads at once.
class TransitionSystem {
 public:
  /// Throws std::invalid_argument when a DFA proposition is not a region of the map or when a
  /// cell's letter (its labels projected on the DFA's propositions) is not in the alphabet.
  /// Takes a share of `decomposition`'s ownership and a copy of `dfa`.
  TransitionSystem(const Decomposition& decomposition, const Dfa& dfa);
  /// The same, sharing both (no copy of the DFA). Throws std::invalid_argument for null pointers.
  TransitionSystem(std::shared_ptr<const Decomposition> decomposition, std::shared_ptr<const Dfa> dfa);

  const Decomposition& decomposition() const { return *decomposition_; }
  /// The automaton the product runs on (the task's DFA, or its visitDfa()).
  const Dfa& dfa() const { return *dfa_; }
  /// The task's DFA as given.
  const Dfa& taskDfa() const { return *task_dfa_; }
  int cellLetter(int cell) const { return cell_letter_[static_cast<std::size_t>(cell)]; }
  /// The index in taskDfa()'s alphabet of the cell's labels (the regions containing it).
  int cellTaskLetter(int cell) const { return cell_task_letter_[static_cast<std::size_t>(cell)]; }
  /// DFA state after reading the start cell's letter.
  int initialDfaState() const;
  /// DFA propositions that no free cell carries.
  std::vector<std::string> propositionsWithoutCells() const;

 private:
  void bind();
  std::shared_ptr<const Decomposition> decomposition_;
  std::shared_ptr<const Dfa> task_dfa_;
  /// The DFA the cells' letters index: task_dfa_ itself, or its visitDfa() when there are bands.
  std::shared_ptr<const Dfa> dfa_;
  std::vector<int> cell_letter_;
  std::vector<int> cell_task_letter_;
};

/// The distinct letters (label sets, as region names) of a decomposition's cells, plus the
/// empty letter: the alphabet to build a task's DFA over. A cell in a visit band contributes
/// every completion of its three-valued letter (its visited regions plus any subset of the
/// regions it is in without visiting them).
std::vector<std::vector<std::string>> mapLetters(const Decomposition& decomposition);

/// One string that determines a task's DFA on this map: the region names in map order, then the
/// distinct label sets of the cells (region indices, sorted) and the empty one. Two
/// decompositions with the same key have the same mapLetters().
std::string alphabetKey(const Decomposition& decomposition);

/// The route search (the one enum of the high_level option and of SearchOptions): breadth-first
/// (fewest cells) or Dijkstra (shortest), or None, the goal-scheduling baseline without a route
/// search (PlanOptions only; searchProduct refuses it).
enum class HighLevel { Bfs, Dijkstra, None };
/// The option value's spelling: "bfs", "dijkstra", "none".
std::string toString(HighLevel h);
/// One of highLevelNames(); throws std::invalid_argument naming high_level for others.
HighLevel highLevelFromString(const std::string& s);
/// The spellings of high_level, the one list of them: "dijkstra" (the default), "bfs", "none".
const std::vector<std::string>& highLevelNames();

enum class SearchStatus { Solved, Unsatisfiable, BudgetExhausted };
std::string toString(SearchStatus s);

struct SearchOptions {
  /// HighLevel::Bfs or HighLevel::Dijkstra (None is refused: it is no search).
  HighLevel algorithm = HighLevel::Dijkstra;
  /// Stop after this many product-state expansions (0 = no limit).
  std::size_t max_expansions = 0;
  /// Wall-clock budget in seconds (0 = no limit).
  double timeout_s = 0.0;
  /// Cells the route may not enter (empty = none).
  std::vector<bool> blocked_cells;
  /// Dijkstra only: portals longer than this (m) are cut into pieces whose midpoints are the
  /// candidate entry points (0 = one piece per portal: distances between portal midpoints).
  double portal_step = 0.0;
  /// Dijkstra only: at most this many pieces per portal (0 = no limit).
  int max_portal_pieces = 0;
  /// Dijkstra only: cost multiplier (>= 1) for travelling inside each cell (empty = all 1).
  std::vector<double> cell_penalty;
  /// Set to true (from any thread or a signal handler) to stop the search (status
  /// BudgetExhausted). Not owned; may be null (the convention of PlanOptions::cancel).
  const std::atomic<bool>* cancel = nullptr;
  /// Search from (start_cell, start_dfa_state) at start_point instead of the map's start
  /// (start_cell < 0: the map's start cell, after reading its letter).
  int start_cell = -1;
  int start_dfa_state = -1;
  Vec2 start_point = Vec2::Zero();
};

struct RouteStep {
  int cell = -1;
  int dfa_state = -1;
};

/// A maximal run of route cells with the same DFA state. The stage ends when the path enters
/// `target_cell`, the first cell of the next stage (-1 for the final stage).
struct Stage {
  int dfa_state = -1;
  std::vector<int> cells;
  int target_cell = -1;
};

struct Route {
  SearchStatus status = SearchStatus::Unsatisfiable;
  std::string message;
  std::vector<RouteStep> steps;
  std::vector<Stage> stages;
  /// Dijkstra: metres along portal midpoints; BFS: number of cell moves.
  double cost = 0.0;
  std::size_t expanded = 0;   // product states expanded
  std::size_t generated = 0;  // product edges examined
  double time_s = 0.0;
};

/// Split route steps into stages.
std::vector<Stage> splitStages(const std::vector<RouteStep>& steps);

/// Search the product for an accepting route from the start cell. BFS minimises the number of
/// cells; Dijkstra the Euclidean length start -> portal (piece) midpoints. Only the reached part of the
/// product is ever built. Unsatisfiable tasks return status Unsatisfiable with a message.
Route searchProduct(const TransitionSystem& ts, const SearchOptions& options = {});

}  // namespace ltlplan
