"""Immutable, hash-consed LTLf formulas and the Spot-style printer.

Every formula is built through the constructors of this module (``Ap``,
``Not``, ``And``, ...) or by :func:`ltlplan.ltl.parse`.  Construction goes
through an intern table, so two structurally equal formulas are always the same
Python object: equality and hashing are by identity, which is exact and fast.
The table holds its formulas weakly: a formula no longer referenced anywhere is
freed and its entry removed, so the table never outgrows the live formulas.
Formulas are immutable; attributes cannot be assigned after construction.

The structure is kept as written: ``parse("b & a")`` is ``And(b, a)``, not
``And(a, b)``.  Normalised formulas (negation normal form, sorted and
simplified conjunctions, as used for DFA construction) live in
:mod:`ltlplan.ltl.normal` and are ordinary :class:`Formula` objects too.
"""

from __future__ import annotations

import re
import weakref
import zlib
from collections.abc import Callable, Iterator
from typing import Any

__all__ = [
    "FALSE",
    "TRUE",
    "And",
    "Ap",
    "Equiv",
    "Finally",
    "Formula",
    "Globally",
    "Implies",
    "Next",
    "Not",
    "Or",
    "Release",
    "StrongRelease",
    "Until",
    "WeakNext",
    "WeakUntil",
    "to_spot",
    "to_string",
]

# Operator codes (small ints: compared in hot loops).
OP_TRUE = 0
OP_FALSE = 1
OP_AP = 2
OP_NOT = 3
OP_AND = 4
OP_OR = 5
OP_IMPLIES = 6
OP_EQUIV = 7
OP_X = 8  # strong next
OP_N = 9  # weak next
OP_F = 10
OP_G = 11
OP_U = 12
OP_R = 13
OP_W = 14
OP_M = 15

KIND_NAMES = (
    "true",
    "false",
    "ap",
    "not",
    "and",
    "or",
    "implies",
    "equiv",
    "next",
    "weak_next",
    "finally",
    "globally",
    "until",
    "release",
    "weak_until",
    "strong_release",
)

UNARY_OPS = frozenset({OP_NOT, OP_X, OP_N, OP_F, OP_G})
TEMPORAL_BINARY_OPS = frozenset({OP_U, OP_R, OP_W, OP_M})
TEMPORAL_OPS = frozenset({OP_X, OP_N, OP_F, OP_G, OP_U, OP_R, OP_W, OP_M})

# Empty-continuation value ("may the trace end here?") of each operator when it
# appears in negation normal form; see normal.py.  Computed for every node.
_ACC_CONST = {
    OP_TRUE: True,
    OP_FALSE: False,
    OP_AP: False,
    OP_NOT: False,
    OP_X: False,
    OP_N: True,
    OP_F: False,
    OP_G: True,
    OP_U: False,
    OP_R: True,
    OP_W: True,
    OP_M: False,
    OP_IMPLIES: False,
    OP_EQUIV: False,
}

_MASK = (1 << 61) - 1
#: The intern table: structure key ``(op, args, name)`` -> weak reference to the node.
#: A key holds its operands strongly, which the node does anyway; when the node dies,
#: the reference's callback removes the entry.
_TABLE: dict[tuple[Any, ...], weakref.ref[Formula]] = {}


def _forget(key: tuple[Any, ...]) -> Callable[[weakref.ref[Formula]], None]:
    def drop(ref: weakref.ref[Formula]) -> None:
        if _TABLE.get(key) is ref:
            del _TABLE[key]

    return drop


def interned(key: tuple[Any, ...]) -> Formula | None:
    """The live node with structure key ``(op, args, name)``, or ``None`` (never creates one)."""
    ref = _TABLE.get(key)
    return None if ref is None else ref()


def intern_table_size() -> int:
    """Number of entries in the intern table (the live formulas, plus entries whose
    node has just died and whose callback has not run yet)."""
    return len(_TABLE)


_setattr = object.__setattr__


class Formula:
    """An immutable LTLf formula node (hash-consed).

    Attributes
    ----------
    op : int
        Operator code (see :attr:`kind` for a readable name).
    args : tuple of Formula
        Operands, in the order written.
    name : str or None
        Proposition name for atomic propositions, else ``None``.

    Notes
    -----
    Do not instantiate directly; use the module constructors or
    :func:`ltlplan.ltl.parse`.  Structurally equal formulas are the same
    object, so ``==`` and ``hash`` are identity-based and O(1).
    """

    __slots__ = ("__weakref__", "_props", "acc", "args", "height", "name", "op", "shash", "size", "skey")

    op: int
    args: tuple[Formula, ...]
    name: str | None
    acc: bool
    height: int
    size: int
    skey: tuple[Any, ...]
    shash: int
    _props: frozenset[str] | None

    def __new__(cls, *_args: object, **_kwargs: object) -> Formula:  # pragma: no cover
        raise TypeError("build formulas with ltlplan.ltl.parse() or the constructors Ap, And, ...")

    @staticmethod
    def _make(op: int, args: tuple[Formula, ...], name: str | None) -> Formula:
        key = (op, args, name)
        ref = _TABLE.get(key)
        if ref is not None:
            node = ref()
            if node is not None:
                return node
        node = object.__new__(Formula)
        _setattr(node, "op", op)
        _setattr(node, "args", args)
        _setattr(node, "name", name)
        if op == OP_AP:
            sh = zlib.crc32(name.encode("utf-8"))  # type: ignore[union-attr]
            height = 0
            size = 1
            skey: tuple[Any, ...] = (0, name, 0)
            acc = False
        elif op == OP_NOT and args[0].op == OP_AP:
            sh = (args[0].shash * 31 + 7) & _MASK
            height = 0
            size = 2
            skey = (0, args[0].name, 1)
            acc = False
        elif not args:
            sh = op + 1
            height = 0
            size = 1
            skey = (0, "", op)
            acc = op == OP_TRUE
        else:
            h = op + 97
            height = 0
            size = 1
            for a in args:
                h = (h * 1000003 + a.shash) & _MASK
                if a.height > height:
                    height = a.height
                size += a.size
            sh = h
            height += 1
            skey = (height, op, sh)
            if op == OP_AND:
                acc = all(a.acc for a in args)
            elif op == OP_OR:
                acc = any(a.acc for a in args)
            else:
                acc = _ACC_CONST[op]
        _setattr(node, "shash", sh)
        _setattr(node, "height", height)
        _setattr(node, "size", size)
        _setattr(node, "skey", skey)
        _setattr(node, "acc", acc)
        _setattr(node, "_props", None)
        _TABLE[key] = weakref.ref(node, _forget(key))
        return node

    # -- immutability -----------------------------------------------------
    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError("Formula objects are immutable")

    def __delattr__(self, key: str) -> None:
        raise AttributeError("Formula objects are immutable")

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild, (self.op, self.args, self.name))

    def __copy__(self) -> Formula:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> Formula:
        return self

    # -- inspection -------------------------------------------------------
    @property
    def kind(self) -> str:
        """Readable operator name: ``"ap"``, ``"and"``, ``"until"``, ..."""
        return KIND_NAMES[self.op]

    @property
    def propositions(self) -> frozenset[str]:
        """The atomic proposition names occurring in the formula."""
        p = self._props
        if p is None:
            if self.height > RECURSION_SAFE_HEIGHT:
                for g in bottom_up(self):  # operands first: no deep recursion
                    if g._props is None:
                        _setattr(g, "_props", g._props_of_args())
            else:
                _setattr(self, "_props", self._props_of_args())
            p = self._props
            assert p is not None
        return p

    def _props_of_args(self) -> frozenset[str]:
        if self.op == OP_AP:
            return frozenset((self.name,))  # type: ignore[arg-type]
        if not self.args:
            return frozenset()
        if len(self.args) == 1:
            return self.args[0].propositions
        acc: set[str] = set()
        for x in self.args:
            acc |= x.propositions
        return frozenset(acc)

    @property
    def is_propositional(self) -> bool:
        """True when the formula has no temporal operator."""
        return all(n.op not in TEMPORAL_OPS for n in self.subformulas())

    def subformulas(self) -> Iterator[Formula]:
        """Yield every distinct subformula once (pre-order), including ``self``."""
        seen: set[int] = set()
        stack = [self]
        while stack:
            f = stack.pop()
            if id(f) in seen:
                continue
            seen.add(id(f))
            yield f
            stack.extend(reversed(f.args))

    # -- convenience operators -------------------------------------------
    def __and__(self, other: Formula) -> Formula:
        return And(self, other)

    def __or__(self, other: Formula) -> Formula:
        return Or(self, other)

    def __invert__(self) -> Formula:
        return Not(self)

    def __str__(self) -> str:
        return to_string(self)

    def __repr__(self) -> str:
        return f"parse({to_string(self)!r})"


def _height(f: Formula) -> int:
    return f.height


def bottom_up(f: Formula) -> list[Formula]:
    """The distinct subformulas of ``f`` (``f`` included), operands before the nodes
    that use them (by height).  Memoised recursive algorithms call themselves on
    this list first, so each call finds its operands done and recursion stays one
    level deep however deep ``f`` is."""
    return sorted(f.subformulas(), key=_height)


#: Formulas up to this height are walked by plain recursion (one Python frame per level,
#: well within the default recursion limit); deeper ones bottom-up (:func:`bottom_up`).
RECURSION_SAFE_HEIGHT = 200


def _rebuild(op: int, args: tuple[Formula, ...], name: str | None) -> Formula:
    return Formula._make(op, args, name)


def _check(x: object) -> Formula:
    if not isinstance(x, Formula):
        raise TypeError(f"expected a Formula, got {type(x).__name__} {x!r}")
    return x


# -- constructors (structural; no simplification) ---------------------------
TRUE: Formula = Formula._make(OP_TRUE, (), None)
FALSE: Formula = Formula._make(OP_FALSE, (), None)


def Ap(name: str) -> Formula:
    """Atomic proposition ``name`` (any non-empty string)."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"a proposition name must be a non-empty string, got {name!r}")
    return Formula._make(OP_AP, (), name)


def Not(a: Formula) -> Formula:
    """Negation ``!a``."""
    return Formula._make(OP_NOT, (_check(a),), None)


def _nary(op: int, items: tuple[Formula, ...], unit: Formula) -> Formula:
    for x in items:
        _check(x)
    if not items:
        return unit
    if len(items) == 1:
        return items[0]
    return Formula._make(op, tuple(items), None)


def And(*args: Formula) -> Formula:
    """Conjunction ``a & b & ...`` (kept in the given order, not flattened)."""
    return _nary(OP_AND, args, TRUE)


def Or(*args: Formula) -> Formula:
    """Disjunction ``a | b | ...`` (kept in the given order, not flattened)."""
    return _nary(OP_OR, args, FALSE)


def Implies(a: Formula, b: Formula) -> Formula:
    """Implication ``a -> b``."""
    return Formula._make(OP_IMPLIES, (_check(a), _check(b)), None)


def Equiv(a: Formula, b: Formula) -> Formula:
    """Equivalence ``a <-> b``."""
    return Formula._make(OP_EQUIV, (_check(a), _check(b)), None)


def Next(a: Formula) -> Formula:
    """Strong next ``X a``: a next step exists and ``a`` holds there."""
    return Formula._make(OP_X, (_check(a),), None)


def WeakNext(a: Formula) -> Formula:
    """Weak next ``N a``: either this is the last step or ``a`` holds next."""
    return Formula._make(OP_N, (_check(a),), None)


def Finally(a: Formula) -> Formula:
    """Eventually ``F a``."""
    return Formula._make(OP_F, (_check(a),), None)


def Globally(a: Formula) -> Formula:
    """Always ``G a`` (up to the end of the trace)."""
    return Formula._make(OP_G, (_check(a),), None)


def Until(a: Formula, b: Formula) -> Formula:
    """Strong until ``a U b``."""
    return Formula._make(OP_U, (_check(a), _check(b)), None)


def Release(a: Formula, b: Formula) -> Formula:
    """Release ``a R b`` (dual of until)."""
    return Formula._make(OP_R, (_check(a), _check(b)), None)


def WeakUntil(a: Formula, b: Formula) -> Formula:
    """Weak until ``a W b`` (``a U b`` or ``G a``)."""
    return Formula._make(OP_W, (_check(a), _check(b)), None)


def StrongRelease(a: Formula, b: Formula) -> Formula:
    """Strong release ``a M b`` (``b U (a & b)``)."""
    return Formula._make(OP_M, (_check(a), _check(b)), None)


# -- printer -------------------------------------------------------------------
_BARE_NAME = re.compile(r"[a-z_][A-Za-z0-9_]*\Z")
_KEYWORDS = frozenset({"true", "false"})
_SPOT_KEYWORDS = frozenset({"true", "false", "xor"})

_P_EQUIV, _P_IMPLIES, _P_OR, _P_AND, _P_BIN, _P_UNARY, _P_ATOM = 1, 2, 3, 4, 5, 6, 7

_BIN_SYM = {OP_U: "U", OP_R: "R", OP_W: "W", OP_M: "M"}


def format_name(name: str, spot: bool = False) -> str:
    """Return ``name`` bare when it is a plain lowercase identifier, else quoted."""
    keywords = _SPOT_KEYWORDS if spot else _KEYWORDS
    if _BARE_NAME.match(name) and name not in keywords:
        return name
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _fmt_right_assoc(
    f: Formula, sym: str, prec: int, spot: bool, memo: dict[int, tuple[str, int]]
) -> str:
    """``f``'s two operands joined by ``sym`` at precedence ``prec``, right-associative: the
    left operand is bracketed at equal precedence, the right one only below it."""
    (ls, lp), (rs, rp) = _fmt(f.args[0], spot, memo), _fmt(f.args[1], spot, memo)
    if lp <= prec:
        ls = f"({ls})"
    if rp < prec:
        rs = f"({rs})"
    return f"{ls} {sym} {rs}"


def _fmt(f: Formula, spot: bool, memo: dict[int, tuple[str, int]]) -> tuple[str, int]:
    hit = memo.get(id(f))
    if hit is not None:
        return hit
    op = f.op
    if op == OP_AP:
        res = (format_name(f.name, spot), _P_ATOM)  # type: ignore[arg-type]
    elif op == OP_TRUE:
        res = ("true", _P_ATOM)
    elif op == OP_FALSE:
        res = ("false", _P_ATOM)
    elif op in UNARY_OPS:
        s, p = _fmt(f.args[0], spot, memo)
        if op == OP_NOT:
            sym = "!"
        elif op == OP_X:
            sym = "X[!]" if spot else "X"
        elif op == OP_N:
            sym = "X" if spot else "N"
        elif op == OP_F:
            sym = "F"
        else:
            sym = "G"
        if p < _P_UNARY:
            res = (f"{sym}({s})", _P_UNARY)
        elif op == OP_NOT:
            res = ("!" + s, _P_UNARY)
        else:
            res = (f"{sym} {s}", _P_UNARY)
    elif op in TEMPORAL_BINARY_OPS:
        res = (_fmt_right_assoc(f, _BIN_SYM[op], _P_BIN, spot, memo), _P_BIN)
    elif op in (OP_AND, OP_OR):
        prec = _P_AND if op == OP_AND else _P_OR
        parts = []
        for a in f.args:
            s, p = _fmt(a, spot, memo)
            parts.append(f"({s})" if p <= prec else s)
        res = ((" & " if op == OP_AND else " | ").join(parts), prec)
    else:  # implies / equiv: right-associative
        prec = _P_IMPLIES if op == OP_IMPLIES else _P_EQUIV
        res = (_fmt_right_assoc(f, "->" if op == OP_IMPLIES else "<->", prec, spot, memo), prec)
    memo[id(f)] = res
    return res


def _print(f: Formula, spot: bool) -> str:
    memo: dict[int, tuple[str, int]] = {}
    if f.height > RECURSION_SAFE_HEIGHT:
        for g in bottom_up(f):
            _fmt(g, spot, memo)
    return _fmt(f, spot, memo)[0]


def to_string(formula: Formula) -> str:
    """Print ``formula`` in ltlplan syntax (``X`` strong, ``N`` weak next).

    The output has minimal parentheses and round-trips:
    ``parse(to_string(f)) is f``.
    """
    return _print(_check(formula), False)


def to_spot(formula: Formula) -> str:
    """Print ``formula`` in Spot's LTLf spelling.

    Identical to :func:`to_string` except for next: strong next is written
    ``X[!]`` and weak next ``X``, which is how Spot (``from_ltlf``) and Lydia
    read them.  Parse it back with ``parse(text, dialect="spot")``.
    """
    return _print(_check(formula), True)
