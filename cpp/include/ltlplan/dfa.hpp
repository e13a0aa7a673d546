#pragma once
// A deterministic finite automaton over finite traces, given as a table.

#include <map>
#include <string>
#include <vector>

namespace ltlplan {

/// DFA over an explicit alphabet of letters; a letter is a set of proposition names.
/// transitions[state][letter] is the successor. The trap state, if any, is the unique
/// non-accepting sink (-1 when there is none).
class Dfa {
 public:
  /// Build from a table; throws std::invalid_argument on inconsistent input. `trap` = -2 means
  /// "find it": the non-accepting state whose transitions all loop back to itself, if any.
  Dfa(std::vector<std::string> propositions, std::vector<std::vector<std::string>> letters,
      int num_states, int initial, std::vector<int> accepting, std::vector<std::vector<int>> transitions,
      int trap = -2, std::vector<std::string> state_formulas = {});

  /// Read the "ltlplan.dfa" JSON format written by ltlplan.ltl.Dfa.to_json(); throws
  /// std::invalid_argument naming the field.
  static Dfa fromJsonText(const std::string& text);
  /// The DFA in the "ltlplan.dfa" JSON format, on one line.
  std::string toJsonText() const;

  int numStates() const { return num_states_; }
  int numLetters() const { return static_cast<int>(letters_.size()); }
  int initial() const { return initial_; }
  int trap() const { return trap_; }
  bool isAccepting(int q) const { return accepting_[static_cast<std::size_t>(q)]; }
  std::vector<int> accepting() const;
  const std::vector<std::string>& propositions() const { return propositions_; }
  /// Letters as sorted lists of proposition names.
  std::vector<std::vector<std::string>> letters() const;
  const std::vector<std::string>& stateFormulas() const { return state_formulas_; }

  int step(int q, int letter) const {
    return table_[static_cast<std::size_t>(q) * letters_.size() + static_cast<std::size_t>(letter)];
  }
  /// Index of the letter obtained by projecting `names` onto the propositions, or -1 when the
  /// projection is not in the alphabet. Names that are not propositions are ignored.
  int letterIndex(const std::vector<std::string>& names) const;
  /// Like letterIndex but takes proposition indices (sorted, deduplicated).
  int letterIndexOfProps(const std::vector<int>& props) const;
  int propositionIndex(const std::string& name) const;
  std::string letterString(int letter) const;

  /// Run the trace from the initial state; throws if a letter is not in the alphabet.
  int run(const std::vector<std::vector<std::string>>& trace) const;
  bool accepts(const std::vector<std::vector<std::string>>& trace) const;

  /// States reachable from q (including q).
  std::vector<bool> reachableFrom(int q) const;
  /// True when no accepting state is reachable from the initial state.
  bool isEmpty() const;

  /// The minimal DFA of the same language of non-empty traces over the same alphabet (Moore's
  /// partition refinement; an initial state without incoming transitions may merge with a state
  /// of the same successors, its acceptance only concerning the empty trace), as
  /// ltlplan.ltl.Dfa.minimize does: states numbered in breadth-first order from the initial
  /// state, the trap last; a state's formula is "false" / "true" if one of its class has it,
  /// else the shortest of its class.
  Dfa minimized() const;

 private:
  std::vector<std::string> propositions_;
  std::vector<std::vector<int>> letters_;  // sorted proposition indices
  std::map<std::vector<int>, int> letter_lookup_;
  int num_states_ = 0;
  int initial_ = 0;
  int trap_ = -1;
  std::vector<bool> accepting_;
  std::vector<int> table_;
  std::vector<std::string> state_formulas_;
};

}  // namespace ltlplan
