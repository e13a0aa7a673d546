"""Warnings for formulas whose finite-trace meaning is likely a surprise.

On finite traces some familiar LTL idioms change meaning:

* ``G F a`` ("infinitely often a") only says that ``a`` holds at the last
  step, and so does ``F G a`` ("eventually always a").
* A strong ``X`` is false at the last step, so ``G(a -> X b)`` forbids the
  trace to end where ``a`` holds, and ``X true`` only says "the trace goes on".
* A weak ``N`` is true at the last step, so ``F N a`` is always true.
* ``G(g1 & X G !us)`` forces ``g1`` at every step (the intended "after g1
  never enter us" is ``G(g1 -> G !us)``).

:func:`pattern_warnings` finds these syntactically (cheap, used by
:func:`~ltlplan.ltl.to_dfa`); :func:`ltlplan.ltl.lint` adds the semantic checks
(unsatisfiable, valid) computed on the DFA.
"""

from __future__ import annotations

from .formula import (
    OP_AND,
    OP_AP,
    OP_EQUIV,
    OP_F,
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
    Formula,
    to_string,
)

__all__ = ["LtlfSemanticsWarning", "pattern_warnings"]


class LtlfSemanticsWarning(UserWarning):
    """A formula means something unexpected on finite traces, or is trivial."""


# The (universal, existential) flags of each operand of the operators that say nothing
# themselves; None: as for the node itself. ``a U b``: a is checked at non-final steps, b may be
# met at the last one (likewise M); R and W hold their universal side to the end.
_OPERAND_FLAGS: dict[int, tuple[tuple[bool | None, bool | None], ...]] = {
    OP_NOT: ((False, False),),
    OP_AND: ((None, None),),
    OP_OR: ((None, None),),
    OP_IMPLIES: ((False, False), (None, None)),
    OP_EQUIV: ((False, False), (False, False)),
    OP_U: ((False, False), (False, True)),
    OP_M: ((False, False), (False, True)),
    OP_R: ((False, True), (True, False)),
    OP_W: ((True, False), (False, True)),
}


def _last_step_only(f: Formula, pattern: str, body: Formula) -> str:
    """The warning for ``G F body`` and ``F G body``: on finite traces both only require
    ``body`` at the last step."""
    meaning = " does not mean 'infinitely often'; it" if pattern == "G F" else ""
    return (
        f"'{to_string(f)}': on finite traces '{pattern}'{meaning} only requires "
        f"'{to_string(body)}' at the last step (the trace must end there)"
    )


def _step(f: Formula, universal: bool, existential: bool, out: list[str]) -> list[tuple[Formula, bool, bool]]:
    """Append the warnings about the node ``f`` itself; return its children to visit, in order.

    ``universal``: ``f`` is evaluated at every remaining position (under ``G``,
    right of ``R``, left of ``W``), so in particular at the last step.
    ``existential``: ``f`` may be satisfied at the last step (under ``F``,
    right of ``U``...), with positive polarity.
    """
    kids: list[tuple[Formula, bool, bool]] = []
    op = f.op
    a = f.args
    if op == OP_G:
        inner = a[0]
        if inner.op == OP_F:
            out.append(_last_step_only(f, "G F", inner.args[0]))
        elif (
            inner.op == OP_AND
            and any(c.op == OP_AP for c in inner.args)
            and any(c.op in (OP_X, OP_N) for c in inner.args)
        ):
            props = [c.name for c in inner.args if c.op == OP_AP]
            out.append(
                f"'{to_string(f)}' forces {', '.join(repr(p) for p in props)} at every step; "
                "if you mean 'after g1, never enter us', write 'G(g1 -> G !us)'"
            )
        kids.append((inner, True, False))
        return kids
    if op == OP_F:
        inner = a[0]
        if inner.op == OP_G:
            out.append(_last_step_only(f, "F G", inner.args[0]))
        elif inner.op == OP_N:
            out.append(
                f"'{to_string(f)}' is always true on finite traces: the weak next 'N' holds at the last step"
            )
            kids.append((inner.args[0], False, False))
            return kids
        kids.append((inner, False, True))
        return kids
    if op == OP_X:
        inner = a[0]
        if inner.op == OP_TRUE:
            out.append(
                f"'{to_string(f)}' only requires that the trace does not end here (another step exists)"
            )
        elif universal:
            out.append(
                f"strong next in '{to_string(f)}' is false at the last step of a finite trace, so the "
                "surrounding 'G' (or R/W) makes the trace unable to end wherever it is required; "
                f"write 'N {to_string(inner)}' (weak next) if the trace may end there"
            )
        kids.append((inner, False, False))
        return kids
    if op == OP_N:
        if existential:
            out.append(
                f"'{to_string(f)}' is true at the last step (weak next), so it is satisfied by simply "
                "ending the trace there"
            )
        kids.append((a[0], False, False))
        return kids
    flags = _OPERAND_FLAGS.get(op)
    if flags is not None:
        return [
            (x, universal if u is None else u, existential if e is None else e)
            for x, (u, e) in zip(a, flags if op not in (OP_AND, OP_OR) else flags * len(a), strict=True)
        ]
    # constants and propositions: nothing to say
    return kids


def pattern_warnings(formula: Formula) -> list[str]:
    """Syntactic finite-trace warnings for ``formula`` (deduplicated, in order).

    A depth-first walk in pre-order with an explicit stack, so deep formulas need
    no deep Python recursion.
    """
    out: list[str] = []
    seen: set[tuple[int, bool, bool]] = set()
    stack: list[tuple[Formula, bool, bool]] = [(formula, False, False)]
    while stack:
        f, universal, existential = stack.pop()
        key = (id(f), universal, existential)
        if key in seen:
            continue
        seen.add(key)
        stack.extend(reversed(_step(f, universal, existential, out)))
    uniq: list[str] = []
    for w in out:
        if w not in uniq:
            uniq.append(w)
    return uniq
