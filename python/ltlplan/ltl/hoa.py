"""Hanoi Omega-Automata (HOA v1) input: :func:`from_hoa`, the core's reader.

HOA text has one reader, the C++ core's (``dfaFromHoa``, ``cpp/src/hoa.cpp``; from Python
``_core.dfa_from_hoa``): :func:`from_hoa` hands it the text and the options, the core parses
the automaton and builds the DFA, and the table comes back as arrays
(:meth:`Dfa.from_core`). The writers (:func:`dfa_to_hoa`, :func:`dfa_to_dot`) live in
:mod:`ltlplan.ltl.export` and are re-exported here.

Reading
-------
A deterministic automaton (one initial state, no alternation) with acceptance ``t``, ``f`` or
``Inf(k)`` (``acc-name: Buchi``) and implicit or explicit labels, aliases (``@a``) and state
labels, over at most 64 atomic propositions. The finite-word reading is: with state-based
marks, a word is accepted iff it ends in a marked state; with transition-based marks, iff the
*last* transition taken is marked (converted to state-based acceptance by splitting states).
Automata produced for LTLf by Spot through the ``alive`` encoding
(``ltlfilt --from-ltlf | ltl2tgba -D``) are read as omega-automata and converted
(``alive=...``); ``autfilt --to-finite`` output needs no special handling.
"""

from __future__ import annotations

from collections.abc import Iterable

from .. import _core
from .dfa import Dfa
from .export import dfa_to_dot, dfa_to_hoa
from .letters import as_letter

__all__ = ["HoaError", "dfa_to_dot", "dfa_to_hoa", "from_hoa"]

HoaError = _core.HoaError
"""Malformed or unsupported HOA input (a :class:`ValueError`; the core's ``HoaError``)."""


def from_hoa(
    text: str,
    letters: Iterable[Iterable[str]] | None = None,
    *,
    alive: str | None = "auto",
    minimize: bool = True,
) -> Dfa:
    """Read a deterministic automaton in HOA v1 format as a finite-word DFA.

    Parameters
    ----------
    text : str
        One HOA automaton (``HOA: v1`` ... ``--END--``).
    letters : list of sets of str, optional
        Restrict the alphabet to these letters (projected onto the automaton's
        propositions, empty letter added).  Default: the letters listed in an
        ``ltlplan-letters:`` header (written by :func:`dfa_to_hoa`), else all
        subsets of the propositions (at most 16).
    alive : str or None
        Name of the proposition that encodes "the trace has not ended yet"
        (Spot's ``ltlfilt --from-ltlf`` encoding).  ``"auto"`` (default) uses
        ``"alive"`` when the automaton has an AP of that name.  With it the
        automaton is read over infinite words: a finite word is accepted iff,
        read with ``alive`` true, it reaches a state from which the
        ``!alive`` continuation is accepted (the acceptance condition is then
        the usual omega one).  ``None`` disables this.
    minimize : bool
        Minimise the result (default).

    Returns
    -------
    Dfa

    Raises
    ------
    HoaError
        (a :class:`ValueError`) for malformed or unsupported input: missing
        ``HOA: v1``, undeclared AP index or alias, several or no initial
        states, alternation, nondeterminism, unsupported acceptance, ...
        Messages give the place (``HOA line 12, column 2: ...``).
    """
    if not isinstance(text, str):
        raise TypeError(f"from_hoa() expects HOA text, got {type(text).__name__}")
    if isinstance(letters, (str, bytes)):
        raise ValueError("letters must be a list of sets of proposition names, got a string")
    names = None
    if letters is not None:
        names = [sorted(as_letter(x, f"letters[{k}]")) for k, x in enumerate(letters)]
    return Dfa.from_core(_core.dfa_from_hoa(text, names, alive, minimize))
