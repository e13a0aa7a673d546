"""Direct LTLf semantics on finite traces: the reference oracle.

A trace is a non-empty list of letters; a letter is the set of proposition
names true at that step.  With ``n = len(trace)`` and ``0 <= i < n``:

=================  ==========================================================
``p``              ``p in trace[i]``
``X a``            ``i + 1 < n`` and ``a`` at ``i + 1`` (strong next)
``N a``            ``i + 1 == n`` or ``a`` at ``i + 1`` (weak next)
``F a``            ``a`` at some ``j`` in ``[i, n)``
``G a``            ``a`` at every ``j`` in ``[i, n)``
``a U b``          ``b`` at some ``j >= i`` and ``a`` at every ``k`` in ``[i, j)``
``a R b``          ``!(!a U !b)``: ``b`` up to and including the first ``a``,
                   or ``b`` to the end
``a W b``          ``(a U b) | G a``
``a M b``          ``b U (a & b)``
=================  ==========================================================

This module deliberately shares no code with the DFA construction.
"""

from __future__ import annotations

from collections.abc import Iterable

from .formula import (
    OP_AND,
    OP_AP,
    OP_EQUIV,
    OP_F,
    OP_FALSE,
    OP_G,
    OP_IMPLIES,
    OP_M,
    OP_N,
    OP_NOT,
    OP_OR,
    OP_R,
    OP_TRUE,
    OP_U,
    OP_W,
    OP_X,
    RECURSION_SAFE_HEIGHT,
    Formula,
    bottom_up,
)

__all__ = ["as_trace", "holds"]


def as_trace(trace: Iterable[Iterable[str]]) -> list[frozenset[str]]:
    """Validate a trace and convert each letter to a frozenset of names.

    Raises
    ------
    ValueError
        If the trace is empty or a letter is not a set of strings.
    """
    if isinstance(trace, (str, bytes)):
        raise ValueError("a trace must be a list of letters (sets of proposition names), got a string")
    out = []
    for k, letter in enumerate(trace):
        if isinstance(letter, (str, bytes)):
            raise ValueError(
                f"trace[{k}] is the string {letter!r}; a letter is a set of names, e.g. {{{letter!r}}}"
            )
        try:
            s = frozenset(letter)
        except TypeError:
            raise ValueError(f"trace[{k}] must be a set of proposition names, got {letter!r}") from None
        for name in s:
            if not isinstance(name, str):
                raise ValueError(f"trace[{k}] contains {name!r}; proposition names must be strings")
        out.append(s)
    if not out:
        raise ValueError("LTLf traces are non-empty: the trace has no letter")
    return out


def _ev(f: Formula, i: int, tr: list[frozenset[str]], n: int, memo: dict[tuple[int, int], bool]) -> bool:
    key = (id(f), i)
    hit = memo.get(key)
    if hit is not None:
        return hit
    op = f.op
    a = f.args
    if op == OP_TRUE:
        r = True
    elif op == OP_FALSE:
        r = False
    elif op == OP_AP:
        r = f.name in tr[i]
    elif op == OP_NOT:
        r = not _ev(a[0], i, tr, n, memo)
    elif op == OP_AND:
        r = all(_ev(x, i, tr, n, memo) for x in a)
    elif op == OP_OR:
        r = any(_ev(x, i, tr, n, memo) for x in a)
    elif op == OP_IMPLIES:
        r = (not _ev(a[0], i, tr, n, memo)) or _ev(a[1], i, tr, n, memo)
    elif op == OP_EQUIV:
        r = _ev(a[0], i, tr, n, memo) == _ev(a[1], i, tr, n, memo)
    elif op == OP_X:
        r = i + 1 < n and _ev(a[0], i + 1, tr, n, memo)
    elif op == OP_N:
        r = i + 1 >= n or _ev(a[0], i + 1, tr, n, memo)
    elif op == OP_F:
        r = any(_ev(a[0], j, tr, n, memo) for j in range(i, n))
    elif op == OP_G:
        r = all(_ev(a[0], j, tr, n, memo) for j in range(i, n))
    elif op == OP_U:
        r = False
        for j in range(i, n):
            if _ev(a[1], j, tr, n, memo):
                r = True
                break
            if not _ev(a[0], j, tr, n, memo):
                break
    elif op == OP_R:
        # b must hold at j unless a held at some k < j (k >= i).
        r = True
        for j in range(i, n):
            if not _ev(a[1], j, tr, n, memo):
                r = False
                break
            if _ev(a[0], j, tr, n, memo):
                break
    elif op == OP_W:
        r = True
        for j in range(i, n):
            if _ev(a[1], j, tr, n, memo):
                break
            if not _ev(a[0], j, tr, n, memo):
                r = False
                break
    elif op == OP_M:
        r = False
        for j in range(i, n):
            if not _ev(a[1], j, tr, n, memo):
                break
            if _ev(a[0], j, tr, n, memo):
                r = True
                break
    else:  # pragma: no cover
        raise AssertionError(f"unknown operator {op}")
    memo[key] = r
    return r


def holds(formula: Formula | str, trace: Iterable[Iterable[str]], i: int = 0) -> bool:
    """Whether ``formula`` holds at position ``i`` of the finite ``trace``.

    Parameters
    ----------
    formula : Formula or str
        The formula (text is parsed).
    trace : list of sets of str
        Non-empty sequence of letters; each letter is the set of propositions
        true at that step (names not in the formula are ignored).
    i : int
        Position, ``0 <= i < len(trace)``.

    Raises
    ------
    ValueError
        For an empty trace or an out-of-range position.
    """
    if isinstance(formula, str):
        from .parser import parse

        formula = parse(formula)
    if not isinstance(formula, Formula):
        raise TypeError(f"holds() expects a Formula or formula text, got {type(formula).__name__}")
    tr = as_trace(trace)
    n = len(tr)
    if type(i) is not int or not 0 <= i < n:
        raise ValueError(f"position i must be in 0..{n - 1} for a trace of {n} letters, got {i!r}")
    memo: dict[tuple[int, int], bool] = {}
    if formula.height > RECURSION_SAFE_HEIGHT:
        # Operands first, at every position: each call then finds its operands' values and
        # recursion stays one level deep however deep the formula is.
        for g in bottom_up(formula):
            for j in range(n - 1, -1, -1):
                _ev(g, j, tr, n, memo)
    return _ev(formula, i, tr, n, memo)
