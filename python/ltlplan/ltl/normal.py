"""Normal forms used by the DFA construction.

Normalised formulas are in negation normal form over the operators
``true false p !p & | X N F G U R`` (``W``, ``M``, ``->`` and ``<->`` are
rewritten away), and conjunctions/disjunctions are flattened, deduplicated,
sorted by a structural key, with ``true``/``false`` absorbed and a few cheap
subsumptions applied.  Because formulas are hash-consed, two residuals that
normalise to the same set of conjuncts are the same object, so the DFA
construction merges them for free.

Every rewrite here must hold in the *extended* semantics used by progression:
a residual formula is evaluated either at a position of the remaining trace
or at the *end* of the trace (the empty continuation), where its value is
``formula.acc`` (``true``, ``N a``, ``G a``, ``a R b`` hold; ``false``,
propositions, literals, ``X a``, ``F a``, ``a U b`` do not).  This is why, for
instance, ``F true`` is *not* simplified to ``true`` (it means "the trace
does not end here") and ``G false`` is not ``false`` (it means "the trace
ends here").
"""

from __future__ import annotations

from operator import attrgetter

from .formula import (
    FALSE,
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
    TRUE,
    Formula,
    bottom_up,
    interned,
)

__all__ = ["ALIVE", "END", "mk_and", "mk_not_ap", "mk_or", "nnf"]

_make = Formula._make
_skey = attrgetter("skey")

#: ``F true``: "the current position exists" (false at the end of the trace).
ALIVE: Formula = _make(OP_F, (TRUE,), None)
#: ``G false``: "the trace has ended" (true only on the empty continuation).
END: Formula = _make(OP_G, (FALSE,), None)


def mk_not_ap(p: Formula) -> Formula:
    """The negative literal ``!p`` of an atomic proposition."""
    return _make(OP_NOT, (p,), None)


def _lookup(op: int, arg: Formula) -> Formula | None:
    """The node ``op(arg)`` if it already exists (never creates one)."""
    return interned((op, (arg,), None))


def _and_sorted(items: list[Formula]) -> Formula:
    """Intern a conjunction whose items are already canonical and sorted."""
    n = len(items)
    if n == 0:
        return TRUE
    if n == 1:
        return items[0]
    return _make(OP_AND, tuple(items), None)


def _or_sorted(items: list[Formula]) -> Formula:
    n = len(items)
    if n == 0:
        return FALSE
    if n == 1:
        return items[0]
    return _make(OP_OR, tuple(items), None)


class _Drops:
    """Absorption bookkeeping.

    ``drop(victim, by)`` records that ``victim`` is redundant given ``by``
    (implied by it in a conjunction, implying it in a disjunction).  A victim
    is only dropped when its justification is kept: an item that justified a
    drop is never dropped itself, and a dropped item never justifies one.
    """

    __slots__ = ("keepers", "victims")

    def __init__(self) -> None:
        self.victims: set[Formula] = set()
        self.keepers: set[Formula] = set()

    def drop(self, victim: Formula, by: Formula) -> None:
        if victim in self.keepers or by in self.victims or victim is by:
            return
        self.victims.add(victim)
        self.keepers.add(by)


def _operands(
    items: list[Formula] | tuple[Formula, ...], op_self: int, unit: Formula, zero: Formula
) -> Formula | tuple[list[Formula], set[Formula]]:
    """The distinct operands of an ``op_self`` over ``items`` (nested ones flattened, ``unit``
    dropped) and their set; or the result where that already decides it: ``zero`` when an item
    is ``zero``, ``unit`` when no operand is left, the operand when one is."""
    flat: list[Formula] = []
    seen: set[Formula] = set()
    for x in items:
        if x.op == op_self:
            sub = x.args
        elif x is unit:
            continue
        elif x is zero:
            return zero
        else:
            sub = (x,)
        for y in sub:
            if y not in seen:
                seen.add(y)
                flat.append(y)
    if len(flat) < 2:
        return flat[0] if flat else unit
    return flat, seen


def _finish(op: int, flat: list[Formula], d: _Drops | None, empty: Formula) -> Formula:
    if d is not None and d.victims:
        flat = [y for y in flat if y not in d.victims]
    if not flat:  # pragma: no cover - a keeper always remains
        return empty
    if len(flat) == 1:
        return flat[0]
    flat.sort(key=_skey)
    return _make(op, tuple(flat), None)


def mk_and(items: list[Formula] | tuple[Formula, ...]) -> Formula:
    """Canonical conjunction of normalised formulas (no distribution).

    Flattens nested conjunctions, drops ``true``, returns ``false`` on any
    ``false`` or a complementary pair ``p & !p``, deduplicates, drops
    conjuncts implied by others -- ``(a | b) & a = a``,
    ``F(x & b) & F b = F(x & b)``, ``F(x & F b) & F b = F(x & F b)``,
    ``G(a | G b) & G b = G b``, ``G(a | b) & G b = G b``, ``p & F p = p``,
    ``p & F true = p`` -- and sorts by the structural key.
    """
    got = _operands(items, OP_AND, TRUE, FALSE)
    if isinstance(got, Formula):
        return got
    flat, seen = got
    if END in seen:
        # "the trace has ended" and-ed with anything: only the end counts.
        return END if all(y.acc for y in flat) else FALSE
    d: _Drops | None = None
    strong_atom: Formula | None = None
    for y in flat:
        op = y.op
        if op == OP_NOT:
            if y.args[0] in seen:
                return FALSE
        elif op == OP_OR:
            for z in y.args:
                if z in seen:
                    d = d or _Drops()
                    d.drop(y, z)
                    break
        elif op == OP_F:
            x = y.args[0]
            if x.op == OP_AND:
                for c in x.args:
                    fc = c if c.op == OP_F else _lookup(OP_F, c)
                    if fc is not None and fc in seen:
                        d = d or _Drops()
                        d.drop(fc, y)
            elif x in seen and not x.acc:
                d = d or _Drops()
                d.drop(y, x)
        elif op == OP_G:
            x = y.args[0]
            if x.op == OP_OR:
                for c in x.args:
                    gc = c if c.op == OP_G else _lookup(OP_G, c)
                    if gc is not None and gc in seen:
                        d = d or _Drops()
                        d.drop(y, gc)
                        break
        if strong_atom is None and not y.acc and y is not ALIVE:
            strong_atom = y
    if strong_atom is not None and ALIVE in seen:
        d = d or _Drops()
        d.drop(ALIVE, strong_atom)
    return _finish(OP_AND, flat, d, TRUE)


def _atom_implies(a: Formula, b: Formula) -> bool:
    """Cheap sufficient test for ``a -> b`` (extended semantics)."""
    if a is b:
        return True
    bop = b.op
    if bop == OP_F:
        z = b.args[0]
        if a is z:
            return not a.acc
        if a.op == OP_F:
            x = a.args[0]
            return x.op == OP_AND and (b in x.args or z in x.args)
        return False
    if bop == OP_G:
        z = b.args[0]
        if a.op == OP_G and z.op == OP_OR:
            return a.args[0] in z.args or a in z.args
        return False
    if b is ALIVE:
        return not a.acc
    if a is END:
        return b.acc
    return False


def _term_implies(t1: tuple[Formula, ...], t2: tuple[Formula, ...]) -> bool:
    for b in t2:
        for a in t1:
            if _atom_implies(a, b):
                break
        else:
            return False
    return True


_MAX_PAIRWISE = 48


def mk_or(items: list[Formula] | tuple[Formula, ...]) -> Formula:
    """Canonical disjunction of normalised formulas (dual of :func:`mk_and`).

    Drops disjuncts that imply another one: ``(a & b) | a = a``,
    ``F(x & F b) | F b = F b``, ``F(x & b) | F b = F b``,
    ``G(a | b) | G a = G(a | b)``, ``p | F p = F p``, and in general a
    conjunction whose every conjunct is implied by a conjunct of a smaller
    one.  A complementary pair ``p | !p`` becomes ``F true`` (true at every
    position, false at the end of the trace).
    """
    got = _operands(items, OP_OR, FALSE, TRUE)
    if isinstance(got, Formula):
        return got
    flat, seen = got
    if ALIVE in seen:
        # "the trace goes on" or-ed with anything: only the end matters.
        return TRUE if any(y.acc for y in flat) else ALIVE
    d: _Drops | None = None
    for y in list(flat):
        if y.op == OP_NOT and y.args[0] in seen:
            # p | !p == F true; both literals imply it.
            if ALIVE not in seen:
                seen.add(ALIVE)
                flat.append(ALIVE)
            d = d or _Drops()
            d.drop(y, ALIVE)
            d.drop(y.args[0], ALIVE)
    if END in seen and any(y.acc for y in flat if y is not END):
        d = d or _Drops()
        d.drop(END, next(y for y in flat if y.acc and y is not END))
    interesting = False
    for y in flat:
        op = y.op
        if op in (OP_AND, OP_F, OP_G) or y is END:
            interesting = True
            break
    if ALIVE in seen or interesting:
        if len(flat) <= _MAX_PAIRWISE:
            terms = [(y, y.args if y.op == OP_AND else (y,)) for y in flat]
            for y1, t1 in terms:
                for y2, t2 in terms:
                    if y1 is not y2 and len(t1) >= len(t2) and _term_implies(t1, t2):
                        d = d or _Drops()
                        d.drop(y1, y2)
        else:
            # Many terms: plain subset subsumption (a term containing all the
            # atoms of a smaller term implies it).
            sets = sorted(
                ((frozenset(y.args) if y.op == OP_AND else frozenset((y,)), y) for y in flat),
                key=lambda t: len(t[0]),
            )
            kept: list[tuple[frozenset[Formula], Formula]] = []
            for atoms, y in sets:
                by = next((k for ks, k in kept if ks <= atoms), None)
                if by is None:
                    kept.append((atoms, y))
                else:
                    d = d or _Drops()
                    d.drop(y, by)
    return _finish(OP_OR, flat, d, FALSE)


def mk_and2(a: Formula, b: Formula) -> Formula:
    """Binary :func:`mk_and` with fast paths for constants and equal operands."""
    if a is b:
        return a
    if a is TRUE:
        return b
    if b is TRUE:
        return a
    if a is FALSE or b is FALSE:
        return FALSE
    return mk_and((a, b))


def mk_or2(a: Formula, b: Formula) -> Formula:
    """Binary :func:`mk_or` with fast paths for constants and equal operands."""
    if a is b:
        return a
    if a is FALSE:
        return b
    if b is FALSE:
        return a
    if a is TRUE or b is TRUE:
        return TRUE
    return mk_or((a, b))


# -- disjunctive normal form over temporal atoms --------------------------------
# Progression results are kept as a disjunction of conjunctions of "atoms"
# (literals and temporal formulas).  The atoms come from a finite closure of
# the input formula, so there are finitely many such normal forms: this is
# what guarantees that the construction terminates.
_TERMS: dict[Formula, list[tuple[Formula, ...]]] = {}
#: A conjunction whose DNF would exceed this many terms is kept undistributed.
MAX_DNF_TERMS = 4096


def _terms(f: Formula) -> list[tuple[Formula, ...]]:
    hit = _TERMS.get(f)
    if hit is not None:
        return hit
    op = f.op
    if op == OP_TRUE:
        r: list[tuple[Formula, ...]] = [()]
    elif op == OP_FALSE:
        r = []
    elif op == OP_OR:
        r = []
        for c in f.args:
            r.extend(_terms(c))
    elif op == OP_AND:
        r = [()]
        for c in f.args:
            ct = _terms(c)
            r = [t + u for t in r for u in ct]
            if len(r) > MAX_DNF_TERMS:
                r = [(f,)]
                break
    else:
        r = [(f,)]
    if len(_TERMS) > 500_000:
        _TERMS.clear()
    _TERMS[f] = r
    return r


def dnf_and(factors: list[Formula] | tuple[Formula, ...]) -> Formula:
    """Conjunction of formulas, distributed into canonical DNF."""
    terms: list[tuple[Formula, ...]] = [()]
    for x in factors:
        xt = _terms(x)
        if not xt:
            return FALSE
        if len(xt) == 1:
            u = xt[0]
            terms = [t + u for t in terms]
        else:
            terms = [t + u for t in terms for u in xt]
            if len(terms) > MAX_DNF_TERMS:
                return mk_and(factors)
    if len(terms) == 1:
        return mk_and(terms[0])
    return mk_or([mk_and(t) for t in terms])


def dnf_and2(a: Formula, b: Formula) -> Formula:
    """Binary :func:`dnf_and` with fast paths."""
    if a.op != OP_OR and b.op != OP_OR:
        return mk_and2(a, b)
    if a is b:
        return a
    return dnf_and((a, b))


def to_dnf(f: Formula) -> Formula:
    """Canonical DNF of a normalised formula (temporal subformulas are atoms)."""
    if f.op != OP_AND and f.op != OP_OR:
        return f
    return dnf_and((f,))


def strong(a: Formula) -> Formula:
    """``a`` restricted to non-empty continuations (the residual of ``X a``)."""
    return to_dnf(a) if not a.acc else dnf_and2(to_dnf(a), ALIVE)


def weak(a: Formula) -> Formula:
    """``a`` or the end of the trace (the residual of ``N a``)."""
    return to_dnf(a) if a.acc else mk_or2(to_dnf(a), END)


def mk_x(a: Formula) -> Formula:
    if a is FALSE:
        return FALSE
    return _make(OP_X, (a,), None)


def mk_n(a: Formula) -> Formula:
    if a is TRUE:
        return TRUE
    return _make(OP_N, (a,), None)


def mk_f(a: Formula) -> Formula:
    if a is FALSE or a is END:
        return FALSE
    if a.op == OP_F:
        return a
    return _make(OP_F, (a,), None)


def mk_g(a: Formula) -> Formula:
    if a is TRUE or a is ALIVE:
        return TRUE
    if a.op == OP_G:
        return a
    return _make(OP_G, (a,), None)


def mk_u(a: Formula, b: Formula) -> Formula:
    if b is TRUE or b is ALIVE:
        return ALIVE
    if b is FALSE or b is END:
        return FALSE
    if a is TRUE or a is ALIVE:
        return mk_f(b)
    if a is FALSE or a is b:
        return strong(b)
    return _make(OP_U, (a, b), None)


def mk_r(a: Formula, b: Formula) -> Formula:
    if b is TRUE:
        return TRUE
    if b is FALSE or b is END:
        return END
    if a is FALSE or a is END:
        return mk_g(b)
    if a is TRUE or a is b:
        return weak(b)
    return _make(OP_R, (a, b), None)


def _nnf(f: Formula, neg: bool, memo: dict[tuple[Formula, bool], Formula]) -> Formula:
    key = (f, neg)
    hit = memo.get(key)
    if hit is not None:
        return hit
    op = f.op
    a = f.args
    if op == OP_TRUE:
        r = FALSE if neg else TRUE
    elif op == OP_FALSE:
        r = TRUE if neg else FALSE
    elif op == OP_AP:
        r = mk_not_ap(f) if neg else f
    elif op == OP_NOT:
        r = _nnf(a[0], not neg, memo)
    elif op in (OP_AND, OP_OR):
        parts = [_nnf(x, neg, memo) for x in a]
        r = mk_and(parts) if (op == OP_AND) != neg else mk_or(parts)
    elif op == OP_IMPLIES:
        if neg:
            r = mk_and2(_nnf(a[0], False, memo), _nnf(a[1], True, memo))
        else:
            r = mk_or2(_nnf(a[0], True, memo), _nnf(a[1], False, memo))
    elif op == OP_EQUIV:
        pa, na = _nnf(a[0], False, memo), _nnf(a[0], True, memo)
        pb, nb = _nnf(a[1], False, memo), _nnf(a[1], True, memo)
        r = mk_or2(mk_and2(pa, nb), mk_and2(na, pb)) if neg else mk_or2(mk_and2(pa, pb), mk_and2(na, nb))
    elif op == OP_X:
        r = mk_n(_nnf(a[0], True, memo)) if neg else mk_x(_nnf(a[0], False, memo))
    elif op == OP_N:
        r = mk_x(_nnf(a[0], True, memo)) if neg else mk_n(_nnf(a[0], False, memo))
    elif op == OP_F:
        r = mk_g(_nnf(a[0], True, memo)) if neg else mk_f(_nnf(a[0], False, memo))
    elif op == OP_G:
        r = mk_f(_nnf(a[0], True, memo)) if neg else mk_g(_nnf(a[0], False, memo))
    elif op == OP_U:
        x, y = _nnf(a[0], neg, memo), _nnf(a[1], neg, memo)
        r = mk_r(x, y) if neg else mk_u(x, y)
    elif op == OP_R:
        x, y = _nnf(a[0], neg, memo), _nnf(a[1], neg, memo)
        r = mk_u(x, y) if neg else mk_r(x, y)
    elif op == OP_W:
        # a W b = b R (a | b);  !(a W b) = !b U (!a & !b)
        x, y = _nnf(a[0], neg, memo), _nnf(a[1], neg, memo)
        r = mk_u(y, mk_and2(x, y)) if neg else mk_r(y, mk_or2(x, y))
    elif op == OP_M:
        # a M b = b U (a & b);  !(a M b) = !b R (!a | !b)
        x, y = _nnf(a[0], neg, memo), _nnf(a[1], neg, memo)
        r = mk_r(y, mk_or2(x, y)) if neg else mk_u(y, mk_and2(x, y))
    else:  # pragma: no cover - all operators handled
        raise AssertionError(f"unknown operator {op}")
    memo[key] = r
    return r


_NNF_MEMO: dict[tuple[Formula, bool], Formula] = {}


def nnf(formula: Formula, negate: bool = False) -> Formula:
    """Negation normal form of ``formula`` (or of its negation), simplified.

    The result is equivalent to the input on every non-empty finite trace,
    uses only ``true false p !p & | X N F G U R``, and its conjunctions and
    disjunctions are canonical (see :func:`mk_and`).
    """
    if len(_NNF_MEMO) > 1_000_000:
        _NNF_MEMO.clear()
    if formula.height > RECURSION_SAFE_HEIGHT:
        for g in bottom_up(formula):  # operands first, both polarities: recursion stays shallow
            _nnf(g, False, _NNF_MEMO)
            _nnf(g, True, _NNF_MEMO)
    return _nnf(formula, negate, _NNF_MEMO)
