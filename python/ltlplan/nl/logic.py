"""Formula building blocks for the translator, LTLf equivalence and an English read-back.

The LTL package (:mod:`ltlplan.ltl`) owns parsing, semantics and automata; this module
imports what it needs from there and adds what translation needs on top: pattern
builders (sequences, counting), a comparison that tolerates formulas too large to
compare, and :func:`english`, which reads a formula back as a sentence so a user can
check what the translator understood.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..ltl.checks import counterexample, equivalent
from ..ltl.english import to_english
from ..ltl.formula import (
    FALSE,
    OP_AND,
    OP_OR,
    TRUE,
    And,
    Finally,
    Formula,
    Globally,
    Next,
    Not,
    Or,
)
from ..ltl.parser import LtlSyntaxError, parse

__all__ = [
    "LtlSyntaxError",
    "at_least",
    "at_most",
    "conj",
    "counterexample",
    "disj",
    "english",
    "equivalent",
    "exactly",
    "parse",
    "sequence",
]


def _flat(
    items: Iterable[Formula], op: int, unit: Formula, zero: Formula
) -> list[Formula] | None:
    """The operands of an ``op`` chain over ``items``: nested ``op`` nodes flattened, ``unit``
    and repeats dropped; ``None`` when some operand is ``zero`` (the chain collapses to it)."""
    out: list[Formula] = []
    for f in items:
        parts = f.args if f.op == op else (f,)
        for p in parts:
            if p is unit or p in out:
                continue
            if p is zero:
                return None
            out.append(p)
    return out


def conj(items: Iterable[Formula]) -> Formula:
    """Conjunction without duplicates and without ``true`` (``true`` when empty)."""
    out = _flat(items, OP_AND, TRUE, FALSE)
    if out is None:
        return FALSE
    return And(*out) if out else TRUE


def disj(items: Iterable[Formula]) -> Formula:
    """Disjunction without duplicates (``false`` when empty)."""
    out = _flat(items, OP_OR, FALSE, TRUE)
    if out is None:
        return TRUE
    return Or(*out) if out else FALSE


def sequence(
    stages: Sequence[Sequence[Formula]],
    stay_last: bool = False,
    immediate: Sequence[bool] | None = None,
) -> Formula:
    """Visit the goals of each stage (in any order within a stage) before the next stage.

    ``[[a], [b], [c]]`` gives ``F(a & F(b & F c))``; ``[[a, b], [c]]`` gives
    ``F(a & F c) & F(b & F c)`` (``a`` and ``b`` in any order, both before ``c``).
    With ``stay_last`` the last stage's goals must hold to the end (``F G c``).
    ``immediate[k]`` makes stage ``k`` follow stage ``k - 1`` at the very next step
    (``F(a & X b)``).
    """
    imm = list(immediate) if immediate is not None else [False] * len(stages)
    rest: Formula | None = None  # what must hold from the step a stage is reached
    for k in range(len(stages) - 1, -1, -1):
        parts = []
        for g in stages[k]:
            if rest is None:
                parts.append(Globally(g) if stay_last else g)
            else:
                parts.append(conj([g, rest]))
        rest = Next(parts[0]) if k > 0 and imm[k] and len(parts) == 1 else conj([Finally(p) for p in parts])
    return rest if rest is not None else TRUE


def at_least(a: Formula, n: int) -> Formula:
    """``a`` holds during at least ``n`` separate visits (maximal runs)."""
    if n <= 0:
        return TRUE
    f = Finally(a)
    for _ in range(n - 1):
        f = Finally(And(a, Finally(And(Not(a), f))))
    return f


def at_most(a: Formula, n: int) -> Formula:
    """``a`` holds during at most ``n`` separate visits (``n = 0``: never)."""
    if n < 0:
        return FALSE
    if n == 0:
        return Globally(Not(a))
    return Not(at_least(a, n + 1))


def exactly(a: Formula, n: int) -> Formula:
    """Exactly ``n`` separate visits of ``a``."""
    if n <= 0:
        return Globally(Not(a))
    return And(at_least(a, n), at_most(a, n))


# -- equivalence -------------------------------------------------------------------------
# LTLf language equivalence and a shortest disagreeing trace: ltlplan.ltl.checks's, re-exported.


# -- English read-back ---------------------------------------------------------------------
def english(formula: Formula | str) -> str:
    """The formula read back in English (:func:`ltlplan.ltl.to_english`)."""
    f = parse(formula) if isinstance(formula, str) else formula
    return str(to_english(f))
