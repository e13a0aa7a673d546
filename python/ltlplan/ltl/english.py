"""Render LTLf tasks as English, to confirm what will be planned.

Common robot-task patterns get natural sentences::

    F(g1 & F(g2 & F g3))        visit g1, then g2, then g3
    F((g1 | g2) & F g3)         visit g1 or g2, then g3
    F a & F b & F c             visit a, b and c (in any order)
    G !a                        never enter a
    G(g1 -> G !us)              after g1, never enter us
    G(a -> F b)                 every time you are in a, visit b afterwards
    !b U a                      do not enter b before a
    a U b                       stay in a until you reach b
    G F a                       keep visiting a (on finite traces: end in a)

Top-level conjuncts are joined with "; ".  Anything else falls back to a
literal reading ("eventually (...)", "always (...)", ...).  The function
never raises for a valid formula.
"""

from __future__ import annotations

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
    And,
    Formula,
)

__all__ = ["to_english"]


def _flatten(f: Formula, op: int) -> list[Formula]:
    """The operands of nested ``op`` nodes (``&`` or ``|``), left to right."""
    out: list[Formula] = []
    stack = [f]
    while stack:
        g = stack.pop()
        if g.op == op:
            stack.extend(reversed(g.args))
        else:
            out.append(g)
    return out


def _conjuncts(f: Formula) -> list[Formula]:
    return _flatten(f, OP_AND)


def _disjuncts(f: Formula) -> list[Formula]:
    return _flatten(f, OP_OR)


def _is_prop(f: Formula) -> bool:
    return f.is_propositional


def _join(items: list[str], word: str) -> str:
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + f" {word} " + items[-1]


def _place(f: Formula) -> str:
    """A propositional formula as a place description."""
    op = f.op
    if op == OP_AP:
        return f.name  # type: ignore[return-value]
    if op == OP_OR:
        alts = _disjuncts(f)
        if all(a.op == OP_AP for a in alts):
            return _join([a.name for a in alts], "or")  # type: ignore[misc]
    if op == OP_AND:
        parts = _conjuncts(f)
        if all(a.op == OP_AP for a in parts):
            return _join([a.name for a in parts], "and") + " at the same time"  # type: ignore[misc]
        pos = [a for a in parts if a.op == OP_AP]
        neg = [a.args[0] for a in parts if a.op == OP_NOT and a.args[0].op == OP_AP]
        if pos and len(pos) + len(neg) == len(parts):
            return (
                _join([a.name for a in pos], "and")  # type: ignore[misc]
                + " but not "
                + _join([a.name for a in neg], "or")  # type: ignore[misc]
            )
    if op == OP_NOT and f.args[0].op == OP_AP:
        return f"anywhere outside {f.args[0].name}"
    if op == OP_TRUE:
        return "anywhere"
    return "a place where " + _generic(f)


def _avoided(f: Formula) -> str | None:
    """If ``f`` says "not in any of these places", the places; else None."""
    if f.op == OP_NOT and _is_prop(f.args[0]):
        return _place(f.args[0])
    parts = _conjuncts(f)
    if f.op == OP_AND and all(p.op == OP_NOT and p.args[0].op == OP_AP for p in parts):
        return _join([p.args[0].name for p in parts], "or")  # type: ignore[misc]
    return None


def _sequence(f: Formula) -> list[Formula] | None:
    """``F(p1 & F(p2 & ... F pn))`` -> ``[p1, ..., pn]`` (places)."""
    places: list[Formula] = []
    while f.op == OP_F:
        body = f.args[0]
        if _is_prop(body):
            return [*places, body]
        if body.op != OP_AND:
            return None
        parts = _conjuncts(body)
        later = [p for p in parts if p.op == OP_F]
        now = [p for p in parts if p.op != OP_F]
        if not (len(later) == 1 and now and all(_is_prop(p) for p in now)):
            return None
        places.append(now[0] if len(now) == 1 else And(*now))
        f = later[0]
    return None


def _implication(f: Formula) -> tuple[Formula, Formula] | None:
    """``a -> b`` or ``!a | b`` (a propositional) as ``(a, b)``."""
    if f.op == OP_IMPLIES:
        return f.args[0], f.args[1]
    if f.op == OP_OR and len(f.args) == 2:
        x, y = f.args
        if x.op == OP_NOT and _is_prop(x.args[0]):
            return x.args[0], y
    return None


def _place_or_reading(f: Formula) -> str:
    """A place for a propositional ``f``, else its literal reading."""
    return _place(f) if _is_prop(f) else _generic(f)


def _clause_step(f: Formula) -> tuple[str, Formula | None]:
    """The reading of ``f``, or a leading phrase and the subformula whose reading follows it."""
    op = f.op
    seq = _sequence(f)
    if seq is not None:
        return "visit " + ", then ".join(_place(p) for p in seq), None
    if op == OP_G:
        body = f.args[0]
        if body.op == OP_F:
            what = _place_or_reading(body.args[0])
            return f"keep visiting {what} (on finite traces: end in {what})", None
        avoided = _avoided(body)
        if avoided is not None:
            return f"never enter {avoided}", None
        if _is_prop(body):
            imp = _implication(body)
            if imp is not None and _avoided(imp[1]) is not None:
                return f"never be in {_place(imp[0])} and {_avoided(imp[1])} at the same time", None
            return f"always stay in {_place(body)}", None
        imp = _implication(body)
        if imp is not None and _is_prop(imp[0]):
            cond, then = imp
            where = _place(cond)
            if then.op == OP_G:
                return f"after {where}, ", then
            if then.op == OP_F and _is_prop(then.args[0]):
                return f"every time you are in {where}, visit {_place(then.args[0])} afterwards", None
            if then.op == OP_X and _is_prop(then.args[0]):
                return f"whenever you are in {where}, move next into {_place(then.args[0])}", None
            if then.op == OP_N and _is_prop(then.args[0]):
                return (
                    f"whenever you are in {where}, move next into {_place(then.args[0])} "
                    "(unless the route ends there)"
                ), None
            return f"whenever you are in {where}, ", then
        return "always: " + _generic(body), None
    if op == OP_F:
        body = f.args[0]
        if body.op == OP_G:
            what = _place_or_reading(body.args[0])
            return f"eventually stay in {what} (on finite traces: end in {what})", None
        return "eventually " + _generic(body), None
    if op == OP_U:
        a, b = f.args
        if _is_prop(a) and _is_prop(b):
            avoided = _avoided(a)
            if avoided is not None:
                return f"do not enter {avoided} before {_place(b)}", None
            return f"stay in {_place(a)} until you reach {_place(b)}", None
    if op == OP_W:
        a, b = f.args
        if _is_prop(a) and _is_prop(b):
            avoided = _avoided(a)
            if avoided is not None:
                return (
                    f"do not enter {avoided} before {_place(b)} (reaching {_place(b)} is not required)",
                    None,
                )
            return f"stay in {_place(a)} until you reach {_place(b)}, or forever", None
    if op == OP_NOT and f.args[0].op == OP_F and _is_prop(f.args[0].args[0]):
        return f"never enter {_place(f.args[0].args[0])}", None
    if _is_prop(f):
        return f"start in {_place(f)}", None
    return _generic(f), None


def _clause(f: Formula) -> str:
    """The reading of one top-level conjunct (its leading phrases gathered in a loop)."""
    lead: list[str] = []
    while True:
        text, then = _clause_step(f)
        if then is None:
            return "".join(lead) + text
        lead.append(text)
        f = then


_BARE = frozenset({OP_AP, OP_TRUE, OP_FALSE, OP_NOT, OP_X, OP_N, OP_F, OP_G})


class _Wrapped:
    """A work item of :func:`_generic`: the reading of ``f``, in parentheses unless bare."""

    __slots__ = ("f",)

    def __init__(self, f: Formula) -> None:
        self.f = f


def _template(f: Formula) -> list[str | _Wrapped]:
    """The literal reading of ``f``'s top operator: text and operands (read wrapped)."""
    op = f.op
    a = f.args
    if op == OP_AP:
        return [f.name]  # type: ignore[list-item]
    if op == OP_TRUE:
        return ["true"]
    if op == OP_FALSE:
        return ["false"]
    if op == OP_NOT:
        if a[0].op == OP_AP:
            return [f"not {a[0].name}"]
        return ["not ", _Wrapped(a[0])]
    if op in (OP_AND, OP_OR):
        word = " and " if op == OP_AND else " or "
        out: list[str | _Wrapped] = []
        for k, x in enumerate(a):
            if k:
                out.append(word)
            out.append(_Wrapped(x))
        return out
    if op == OP_IMPLIES:
        return ["if ", _Wrapped(a[0]), " then ", _Wrapped(a[1])]
    if op == OP_EQUIV:
        return [_Wrapped(a[0]), " exactly when ", _Wrapped(a[1])]
    if op == OP_X:
        return ["at the next step ", _Wrapped(a[0])]
    if op == OP_N:
        return ["at the next step, if there is one, ", _Wrapped(a[0])]
    if op == OP_F:
        return ["eventually ", _Wrapped(a[0])]
    if op == OP_G:
        return ["always ", _Wrapped(a[0])]
    if op == OP_U:
        return [_Wrapped(a[0]), " until ", _Wrapped(a[1])]
    if op == OP_R:
        return [_Wrapped(a[1]), " until and including when ", _Wrapped(a[0]), " (or to the end)"]
    if op == OP_W:
        return [_Wrapped(a[0]), " until ", _Wrapped(a[1]), " (or to the end)"]
    if op == OP_M:
        return [_Wrapped(a[1]), " until and including when ", _Wrapped(a[0]), ", which must happen"]
    return [str(f)]  # pragma: no cover


def _generic(f: Formula) -> str:
    """Literal reading of any formula (an explicit stack: no recursion however deep ``f``)."""
    pieces: list[str] = []
    stack: list[str | _Wrapped] = list(reversed(_template(f)))
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            pieces.append(item)
            continue
        g = item.f
        if g.op in _BARE:
            stack.extend(reversed(_template(g)))
        else:
            stack.append(")")
            stack.extend(reversed(_template(g)))
            stack.append("(")
    return "".join(pieces)


def _visit_atom(f: Formula) -> str | None:
    """``F p`` with a simple place ``p``: the place, for grouping."""
    if f.op == OP_F and (f.args[0].op == OP_AP or (f.args[0].op == OP_OR and _is_prop(f.args[0]))):
        return _place(f.args[0])
    return None


def to_english(formula: Formula | str) -> str:
    """An English sentence describing ``formula``.

    Parameters
    ----------
    formula : Formula or str
        The task.  Text that does not parse is returned with a note rather
        than raising.

    Returns
    -------
    str
        e.g. ``"visit g1, then g2; after g1, never enter us"``.
    """
    try:
        if isinstance(formula, str):
            from .parser import parse

            f = parse(formula)
        else:
            f = formula
        parts: list[str] = []
        visits: list[str] = []

        def flush() -> None:
            if len(visits) == 1:
                parts.append("visit " + visits[0])
            elif visits:
                parts.append("visit " + _join(visits, "and") + " (in any order)")
            visits.clear()

        for c in _conjuncts(f):
            v = _visit_atom(c)
            if v is not None:
                visits.append(v)
                continue
            flush()
            parts.append(_clause(c))
        flush()
        return "; ".join(parts)
    except Exception:  # never raise: this only confirms what will be planned
        return f"satisfy the LTLf formula {formula!s}"
