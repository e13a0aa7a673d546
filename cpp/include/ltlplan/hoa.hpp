#pragma once
/// \file
/// Reading a deterministic automaton in the Hanoi Omega-Automata format (HOA v1) as a DFA, so
/// that an automaton printed by Spot (`ltl2tgba -D`, `ltl2tgba -D -M`, `autfilt --to-finite`,
/// or `ltlfilt --from-ltlf | ltl2tgba -D`) or by `ltlplan ltl2dfa --hoa` can be planned with
/// from C++. The same reading as the Python reader ltlplan.ltl.from_hoa.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ltlplan/dfa.hpp"

namespace ltlplan {

/// Malformed or unsupported HOA text. A std::invalid_argument (bad input); the message starts
/// with "HOA line L, column C: " where the place is known.
class HoaError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// How to read an HOA automaton.
struct HoaOptions {
  /// The letters that can occur (e.g. mapLetters() of a decomposition): each is projected onto
  /// the automaton's propositions (other names are dropped), duplicates are removed and the
  /// empty letter is added. Unset: the letters of an `ltlplan-letters:` header when there is
  /// one, else every subset of the propositions (at most 16 propositions).
  std::optional<std::vector<std::vector<std::string>>> letters;
  /// The proposition of Spot's LTLf encoding (`ltlfilt --from-ltlf`) that says "the trace has
  /// not ended". "auto" (default): "alive" when the automaton has a proposition of that name.
  /// "" reads the automaton as it is. With it the automaton is read over infinite words: a
  /// finite word is accepted iff, read with alive true, it reaches a state from which the
  /// !alive continuation is accepted.
  std::string alive = "auto";
  /// Minimise the result (default).
  bool minimize = true;
};

/// Read one deterministic HOA v1 automaton (`HOA: v1` ... `--END--`) as a DFA over finite
/// traces. Accepted: one initial state, no alternation, acceptance `t`, `f` or `Inf(k)`
/// (`acc-name: Buchi`), explicit labels (guards over AP indices with `t`, `f`, `!`, `&`, `|`,
/// parentheses and `@aliases`), implicit labels, state labels, state-based or transition-based
/// marks. Finite-word reading: with state-based marks a word is accepted iff it ends in a marked
/// state; with transition-based marks iff the last transition taken is marked. Valuations with
/// no transition lead to a non-accepting trap. The DFA's propositions are the AP names (sorted,
/// without the alive proposition). Throws HoaError for malformed or unsupported input:
/// nondeterminism, several initial states, unsupported acceptance, undeclared AP index or
/// alias, a state out of range, ...
Dfa dfaFromHoa(const std::string& text, const HoaOptions& options = {});

/// The same from a file; throws IoError (ltlplan/errors.hpp) when it cannot be read.
Dfa dfaFromHoaFile(const std::string& path, const HoaOptions& options = {});

}  // namespace ltlplan
