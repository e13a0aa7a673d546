"""LTLf to DFA by formula progression: :func:`to_dfa`.

Construction
------------
A state is a normalised residual formula (see :mod:`ltlplan.ltl.normal`).
Reading a letter ``s`` from state ``f`` goes to ``prog(f, s)``, "what is left
to satisfy on the rest of the trace":

=============  ==============================================
``f``          ``prog(f, s)``
=============  ==============================================
``p`` / ``!p`` ``true``/``false`` depending on ``p in s``
``a & b``      ``prog(a) & prog(b)`` (``|`` likewise)
``X a``        ``a``, restricted to a non-empty rest
``N a``        ``a``, or the rest is empty
``F a``        ``prog(a) | F a``
``G a``        ``prog(a) & G a``
``a U b``      ``prog(b) | (prog(a) & a U b)``
``a R b``      ``prog(b) & (prog(a) | a R b)``
=============  ==============================================

A state accepts ("the trace may end here") iff its formula holds on the empty
continuation (``Formula.acc``).  The trace's first letter is read from the
initial state, so ``accepts([l0, ..., ln])`` equals ``holds(f, [l0, ..., ln])``.
Progression results are memoised per (subformula, letter); residuals are
hash-consed and canonical, so equal states merge on the fly, and the result
is minimised (:mod:`ltlplan.ltl.minimize`).  Deep residuals are progressed
bottom-up (operands first), so no Python recursion grows with the formula's
depth.  The automaton is a :class:`~ltlplan.ltl.Dfa` (:mod:`ltlplan.ltl.dfa`).
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence

from .dfa import Dfa
from .formula import (
    FALSE,
    OP_AND,
    OP_AP,
    OP_F,
    OP_FALSE,
    OP_G,
    OP_N,
    OP_NOT,
    OP_OR,
    OP_R,
    OP_TRUE,
    OP_U,
    OP_X,
    RECURSION_SAFE_HEIGHT,
    TRUE,
    Formula,
    bottom_up,
    to_string,
)
from .letters import make_letters
from .minimize import has_incoming, minimize_table, pick_representative
from .normal import _and_sorted, _or_sorted, dnf_and, dnf_and2, mk_and, mk_or, mk_or2, nnf, strong, weak
from .parser import parse
from .patterns import LtlfSemanticsWarning, pattern_warnings

__all__ = ["to_dfa"]


# ---------------------------------------------------------------------------
# progression
# ---------------------------------------------------------------------------
def _prog_operands(
    f: Formula, sigma: frozenset[str], cache: dict[Formula, Formula], zero: Formula, unit: Formula
) -> tuple[list[Formula] | None, bool, bool]:
    """The progressions of the operands of the conjunction or disjunction ``f``, ``unit`` left
    out; ``None`` when one is ``zero`` (it decides ``f``). Also: whether one changed other than
    by dropping out, and whether one is a disjunction."""
    out = []
    changed = False
    has_or = False
    for c in f.args:
        pc = _prog(c, sigma, cache)
        if pc is zero:
            return None, False, False
        if pc is unit:
            continue
        if pc is not c:
            changed = True
        if pc.op == OP_OR:
            has_or = True
        out.append(pc)
    return out, changed, has_or


def _prog(f: Formula, sigma: frozenset[str], cache: dict[Formula, Formula]) -> Formula:
    r = cache.get(f)
    if r is not None:
        return r
    op = f.op
    if op == OP_AP:
        r = TRUE if f.name in sigma else FALSE
    elif op == OP_NOT:
        r = FALSE if f.args[0].name in sigma else TRUE
    elif op == OP_AND:
        out, changed, distribute = _prog_operands(f, sigma, cache, FALSE, TRUE)
        if out is None:
            r = FALSE
        elif distribute:
            r = dnf_and(out)
        elif changed:
            r = mk_and(out)
        else:
            # Only removals: a subset of a canonical conjunction is canonical.
            r = _and_sorted(out)
    elif op == OP_OR:
        out, changed, _ = _prog_operands(f, sigma, cache, TRUE, FALSE)
        if out is None:
            r = TRUE
        else:
            r = mk_or(out) if changed else _or_sorted(out)
    elif op == OP_F:
        pa = _prog(f.args[0], sigma, cache)
        r = TRUE if pa is TRUE else (f if pa is FALSE else mk_or2(pa, f))
    elif op == OP_G:
        pa = _prog(f.args[0], sigma, cache)
        r = FALSE if pa is FALSE else (f if pa is TRUE else dnf_and2(pa, f))
    elif op == OP_U:
        pb = _prog(f.args[1], sigma, cache)
        if pb is TRUE:
            r = TRUE
        else:
            pa = _prog(f.args[0], sigma, cache)
            r = mk_or2(pb, FALSE if pa is FALSE else dnf_and2(pa, f))
    elif op == OP_R:
        pb = _prog(f.args[1], sigma, cache)
        if pb is FALSE:
            r = FALSE
        else:
            pa = _prog(f.args[0], sigma, cache)
            r = dnf_and2(pb, TRUE if pa is TRUE else mk_or2(pa, f))
    elif op == OP_X:
        r = strong(f.args[0])
    elif op == OP_N:
        r = weak(f.args[0])
    elif op in (OP_TRUE, OP_FALSE):
        r = f
    else:  # pragma: no cover - normalised formulas only
        raise AssertionError(f"progression of a non-normalised formula: {to_string(f)}")
    cache[f] = r
    return r


def _explore(
    f0: Formula, letters: Sequence[frozenset[str]], max_states: int
) -> tuple[list[Formula], list[list[int]]]:
    """Breadth-first exploration of the residuals reachable from ``f0``.

    A letter sharing no proposition with a state's formula has the same
    successor as the empty letter (always ``letters[0]``), so it is not
    progressed again.
    """
    caches: list[dict[Formula, Formula]] = [{} for _ in letters]
    pairs = list(zip(letters, caches, strict=False))
    assert not letters[0]
    empty_cache = caches[0]
    index: dict[Formula, int] = {f0: 0}
    states = [f0]
    rows: list[list[int]] = []
    prog = _prog
    i = 0
    while i < len(states):
        s = states[i]
        ps = s.propositions
        j_empty = -1
        row = []
        for sigma, cache in pairs:
            if j_empty >= 0 and sigma.isdisjoint(ps):
                row.append(j_empty)
                continue
            r = cache.get(s)
            if r is None:
                if s.height > RECURSION_SAFE_HEIGHT:
                    for g in bottom_up(s):  # operands first: recursion stays shallow
                        if g not in cache:
                            prog(g, sigma, cache)
                r = prog(s, sigma, cache)
            j = index.get(r)
            if j is None:
                j = len(states)
                if j >= max_states:
                    raise ValueError(
                        f"the DFA has more than max_states={max_states} states; "
                        "simplify the formula, restrict the letters, or raise max_states"
                    )
                index[r] = j
                states.append(r)
            if cache is empty_cache:
                j_empty = j
            row.append(j)
        rows.append(row)
        i += 1
    return states, rows


# ---------------------------------------------------------------------------
# entry point
# ---------------------------------------------------------------------------
def to_dfa(
    formula: Formula | str,
    letters: Iterable[Iterable[str]] | None = None,
    *,
    minimize: bool = True,
    warn: bool = True,
    max_states: int = 1_000_000,
) -> Dfa:
    """Translate an LTLf formula into a (minimal) DFA.

    Parameters
    ----------
    formula : Formula or str
        The task; text is parsed with :func:`ltlplan.ltl.parse`.
    letters : list of sets of str, optional
        The letters that can occur, e.g. ``[set(), {"g1"}, {"g2"}, {"us"}]``
        for a map whose cells carry at most one region each.  Each letter is
        projected onto the formula's propositions; duplicates are removed and
        the empty letter is always added.  ``None`` (default) uses all
        ``2**k`` subsets of the formula's ``k`` propositions (``k <= 16``).
    minimize : bool
        Minimise the automaton (default).  Without it states are the distinct
        normalised residual formulas.
    warn : bool
        Emit :class:`LtlfSemanticsWarning` for finite-trace surprises (see
        :func:`ltlplan.ltl.lint`) and for unsatisfiable or trivially true tasks.
    max_states : int
        Refuse (``ValueError``) automata larger than this.

    Returns
    -------
    Dfa
        States ``0..n-1`` with ``initial == 0``; ``accepts(trace)`` equals
        ``holds(formula, trace)`` for every non-empty trace over the letters.
    """
    f = parse(formula) if isinstance(formula, str) else formula
    if not isinstance(f, Formula):
        raise TypeError(f"to_dfa() expects a Formula or formula text, got {type(formula).__name__}")
    if warn:
        for msg in pattern_warnings(f):
            warnings.warn(msg, LtlfSemanticsWarning, stacklevel=2)
    props = tuple(sorted(f.propositions))
    alphabet = make_letters(props, letters)
    f0 = nnf(f)
    states, rows = _explore(f0, alphabet, max_states)
    acc = [s.acc for s in states]
    formulas: list[str | Formula] = list(states)
    if minimize:
        free = not has_incoming(rows, 0)
        rows, acc, members = minimize_table(rows, acc, 0, "moore", free)
        formulas = [formulas[pick_representative(m, states)] for m in members]
    dfa = Dfa._trusted(props, alphabet, rows, 0, frozenset(q for q, a in enumerate(acc) if a), formulas)
    if warn:
        where = "" if letters is None else " over the given letters"
        if dfa.is_empty():
            warnings.warn(
                f"the formula {to_string(f)!r} is unsatisfiable{where}: no finite trace satisfies it",
                LtlfSemanticsWarning,
                stacklevel=2,
            )
        elif dfa.is_universal():
            warnings.warn(
                f"the formula {to_string(f)!r} is valid{where}: every finite trace satisfies it, "
                "so the task asks for nothing",
                LtlfSemanticsWarning,
                stacklevel=2,
            )
    return dfa
