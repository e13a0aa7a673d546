"""DFA minimisation on transition tables.

Moore's partition refinement (vectorised with numpy) or Hopcroft's algorithm
(pure Python, the fallback without numpy), the quotient automaton renumbered
in BFS order with the trap last, and the choice of a representative formula
per merged class.  Works on plain tables (``rows[state][letter]``), so both
:func:`~ltlplan.ltl.to_dfa` and :meth:`~ltlplan.ltl.Dfa.minimize` use it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .formula import FALSE, TRUE, Formula

_np: Any
try:  # numpy is optional: it only speeds up minimisation.
    import numpy as _np
except ImportError:  # pragma: no cover - exercised only without numpy
    _np = None

__all__ = ["has_incoming", "minimize_table", "pick_representative"]


def _moore_numpy(trans: Any, acc: list[bool]) -> list[int]:
    """Moore's partition refinement, vectorised; returns a class id per state.

    Each round a state's signature is its class followed by its successors'
    classes.  Signatures are hashed to one int64 per state (random odd
    weights, wrapping arithmetic) and relabelled in order of first occurrence.
    Every round checks exactly that states sharing a hash share the whole
    signature; on a (practically impossible) collision it falls back to
    sorting the rows.
    """
    assert _np is not None
    n, width = trans.shape
    cls = _np.asarray(acc, dtype=_np.int64)
    if cls.min() == cls.max():
        cls = _np.zeros(n, dtype=_np.int64)
    k = int(cls.max()) + 1
    rng = _np.random.default_rng(0x5EED)
    weights = rng.integers(1, 2**61, size=width + 1, dtype=_np.int64) * 2 + 1
    sig = _np.empty((n, width + 1), dtype=_np.int64)
    with _np.errstate(over="ignore"):
        while True:
            sig[:, 0] = cls
            sig[:, 1:] = cls[trans]
            ids: dict[int, int] = {}
            firsts: list[int] = []
            labels = []
            for q, x in enumerate((sig @ weights).tolist()):
                c = ids.get(x)
                if c is None:
                    c = ids[x] = len(firsts)
                    firsts.append(q)
                labels.append(c)
            new = _np.asarray(labels, dtype=_np.int64)
            if not (sig == sig[_np.asarray(firsts, dtype=_np.int64)[new]]).all():  # pragma: no cover
                _, new = _np.unique(sig, axis=0, return_inverse=True)
                new = new.reshape(-1)
                k2 = int(new.max()) + 1
            else:
                k2 = len(firsts)
            if k2 == k:
                out: list[int] = new.tolist()
                return out
            cls, k = new, k2


def _hopcroft(rows: list[list[int]], acc: list[bool]) -> list[int]:
    """Hopcroft's algorithm (pure Python); returns a class id per state."""
    n = len(rows)
    width = len(rows[0]) if rows else 0
    inv: list[list[list[int]]] = [[[] for _ in range(n)] for _ in range(width)]
    for p, row in enumerate(rows):
        for a, q in enumerate(row):
            inv[a][q].append(p)
    acc_set = {q for q in range(n) if acc[q]}
    rej_set = set(range(n)) - acc_set
    blocks: list[set[int]] = [b for b in (acc_set, rej_set) if b]
    block_of = [0] * n
    for b, states in enumerate(blocks):
        for q in states:
            block_of[q] = b
    waiting = set(range(len(blocks)))
    while waiting:
        splitter = list(blocks[waiting.pop()])
        for a in range(width):
            pre: set[int] = set()
            inv_a = inv[a]
            for q in splitter:
                pre.update(inv_a[q])
            if not pre:
                continue
            hit: dict[int, set[int]] = {}
            for p in pre:
                hit.setdefault(block_of[p], set()).add(p)
            for b, inside in hit.items():
                if len(inside) == len(blocks[b]):
                    continue
                outside = blocks[b] - inside
                if len(inside) > len(outside):
                    inside, outside = outside, inside
                new_id = len(blocks)
                blocks[b] = outside
                blocks.append(inside)
                for q in inside:
                    block_of[q] = new_id
                # If b was waiting, both parts now are; otherwise the smaller
                # part suffices (Hopcroft's "process the smaller half").
                waiting.add(new_id)
    return block_of


def _quotient(
    rows: list[list[int]], acc: list[bool], initial: int, cls: list[int]
) -> tuple[list[list[int]], list[bool], list[list[int]]]:
    """Quotient by ``cls`` and renumber in BFS order from the initial class
    (letters in column order); unreachable classes are dropped.

    Returns the new table, acceptance, and for each new state the old states
    in it.
    """
    k = max(cls) + 1
    rep = [-1] * k
    for q, c in enumerate(cls):
        if rep[c] < 0:
            rep[c] = q
    if _np is not None and len(rows) * len(rows[0]) > 256:
        trans = _np.asarray(rows, dtype=_np.int64)
        cls_np = _np.asarray(cls, dtype=_np.int64)
        ctrans = cls_np[trans[_np.asarray(rep, dtype=_np.int64)]]  # k x width, class space
        order = _np.full(k, -1, dtype=_np.int64)
        start = cls[initial]
        order[start] = 0
        count = 1
        frontier = _np.asarray([start], dtype=_np.int64)
        while frontier.size:
            nxt = ctrans[frontier].ravel()
            nxt = nxt[order[nxt] < 0]
            if not nxt.size:
                break
            _, idx = _np.unique(nxt, return_index=True)
            fresh = nxt[_np.sort(idx)]
            order[fresh] = _np.arange(count, count + fresh.size)
            count += fresh.size
            frontier = fresh
        perm = _np.empty(count, dtype=_np.int64)
        reach = order >= 0
        perm[order[reach]] = _np.nonzero(reach)[0]
        new_rows = order[ctrans[perm]].tolist()
        queue = perm.tolist()
        position = order.tolist()
    else:
        width = len(rows[0])
        position = [-1] * k
        start = cls[initial]
        position[start] = 0
        queue = [start]
        head = 0
        new_rows = []
        while head < len(queue):
            c = queue[head]
            head += 1
            row = rows[rep[c]]
            out = []
            for a in range(width):
                d = cls[row[a]]
                j = position[d]
                if j < 0:
                    j = position[d] = len(queue)
                    queue.append(d)
                out.append(j)
            new_rows.append(out)
    members: list[list[int]] = [[] for _ in queue]
    for q, c in enumerate(cls):
        j = position[c]
        if j >= 0:
            members[j].append(q)
    new_acc = [acc[rep[c]] for c in queue]
    return new_rows, new_acc, members


def _classes(rows: list[list[int]], acc: list[bool], method: str) -> list[int]:
    if method == "moore" and _np is not None:
        return _moore_numpy(_np.asarray(rows, dtype=_np.int64), acc)
    if method in ("moore", "hopcroft"):
        return _hopcroft(rows, acc)
    raise ValueError(f"method must be 'moore' or 'hopcroft', got {method!r}")


def minimize_table(
    rows: list[list[int]], acc: list[bool], initial: int, method: str, free_initial: bool
) -> tuple[list[list[int]], list[bool], list[list[int]]]:
    """Minimise and renumber: BFS order from the initial state (letters in
    column order), except that the trap, if any, is numbered last.

    When the initial state has no incoming edge (``free_initial``), its
    acceptance only concerns the empty trace, which LTLf excludes: the
    initial state may then merge with any state that has the same successors,
    whatever that state's acceptance.  (No other state's class depends on the
    initial state in that case, so one extra comparison suffices.)
    """
    cls = _classes(rows, acc, method)
    new_rows, new_acc, members = _quotient(rows, acc, initial, cls)
    if free_initial and len(members[0]) == 1:
        row0 = new_rows[0]
        for q in range(1, len(new_rows)):
            if new_rows[q] == row0:
                merged_cls = list(range(len(new_rows)))
                merged_cls[0] = q
                merged_acc = list(new_acc)
                merged_acc[0] = new_acc[q]
                old_members = members
                new_rows, new_acc, grouped = _quotient(new_rows, merged_acc, q, merged_cls)
                members = [[m for c in grp for m in old_members[c]] for grp in grouped]
                break
    return _trap_last(new_rows, new_acc, members)


def _trap_last(
    rows: list[list[int]], acc: list[bool], members: list[list[int]]
) -> tuple[list[list[int]], list[bool], list[list[int]]]:
    """Move the trap (non-accepting sink), if any, to the last index."""
    n = len(rows)
    trap = next((q for q in range(n) if not acc[q] and all(t == q for t in rows[q])), None)
    if trap is None or trap == n - 1 or trap == 0:
        return rows, acc, members
    perm = list(range(n))  # old -> new
    for q in range(trap + 1, n):
        perm[q] = q - 1
    perm[trap] = n - 1
    new_rows: list[list[int]] = [[]] * n
    new_acc = [False] * n
    new_members: list[list[int]] = [[]] * n
    for q in range(n):
        new_rows[perm[q]] = [perm[t] for t in rows[q]]
        new_acc[perm[q]] = acc[q]
        new_members[perm[q]] = members[q]
    return new_rows, new_acc, new_members


def has_incoming(rows: list[list[int]], q: int) -> bool:
    return any(q in row for row in rows)


def pick_representative(members: list[int], formulas: Sequence[str | Formula]) -> int:
    """Representative of a merged class: ``false``/``true`` if present, else
    the smallest formula (first discovered on ties)."""
    best = members[0]
    best_key: tuple[int, int] | None = None
    for q in members:
        f = formulas[q]
        if f is FALSE or f is TRUE:
            return q
        key = (f.size if isinstance(f, Formula) else len(f), q)
        if best_key is None or key < best_key:
            best, best_key = q, key
    return best
