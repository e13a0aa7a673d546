"""Why a task is unsatisfiable on a map: the reached DFA states, the first required region no
route reaches, and the cause.

When the product search of :func:`ltlplan.plan` finds no accepting state, :func:`explain`
searches the product of the cell decomposition and the task's DFA again (here, in numpy, so that
it can tell which DFA states are reached) and then re-runs the reachability on relaxed
problems to find what closes the way:

``task_unsatisfiable``
    The task accepts no trace on any map (``F a & G !a``).
``covered_by_obstacles``
    The required region has no free cell for the robot's centre: it lies under obstacles (grown
    by ``robot_radius``).
``too_narrow``
    A point robot has a route, the robot does not: the widest way has a passage narrower than
    the robot's diameter. The passage is found by bisecting the robot radius: the largest radius
    with a route, ``r*``, makes the narrowest passage on the widest way ``2 r*`` wide, and the
    pair of obstacles (or obstacle and workspace boundary) that far apart there names it.
``one_way``
    With the one-way zones' removed edges put back, a route exists: the zone, its direction,
    and where the route would cross it against the direction.
``safety_rule``
    Without one of the task's own safety rules (a top-level conjunct whose every live DFA state
    is accepting, ``G !us``, ``G(g1 -> G !us)``, or the "not before" part of ``!us U g1``) a
    route exists: the rule, its English reading, and the region the route would have to enter.
``several``
    No single relaxation opens a route, relaxing several together does (listed in ``causes``).
``walled_off``
    The region has free cells but no route reaches it even for a point robot that ignores the
    one-way zones and the task's safety rules.
``start_violates``
    The start's own label already breaks the task and no relaxation above changes that.
``unknown``
    None of the above (e.g. no free cell lies in two required regions at once, a task given as
    a DFA table whose rules cannot be relaxed, or the time budget ran out).
"""

from __future__ import annotations

import itertools
import json
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from . import _core
from .automaton import core_dfa
from .map import Map, MapWarning

CAUSES = (
    "task_unsatisfiable",
    "covered_by_obstacles",
    "too_narrow",
    "one_way",
    "safety_rule",
    "several",
    "walled_off",
    "start_violates",
    "unknown",
)

_OPPOSITE = {"+x": "-x", "-x": "+x", "+y": "-y", "-y": "+y"}
# Bisection steps for the narrowest passage: the radius is found to robot_radius / 2**steps.
_BISECTION_STEPS = 10
# Larger decompositions are not explained (their edges would take long to read).
_MAX_CELLS = 300_000
# Above this many obstacles next to the route the passage is not matched to a pair (n**2 pairs).
_MAX_PAIR_OBSTACLES = 3000


@dataclass(frozen=True)
class Explanation:
    """Why a task has no route on a map.

    Attributes
    ----------
    cause
        One of :data:`CAUSES`.
    region
        The first required region no route reaches, as text (``"g1"``, ``"g1 and g2"`` when
        both at once, ``"g1 or g2"`` when either); ``None`` for ``task_unsatisfiable``.
    regions
        The names in ``region``.
    reachable_states
        The DFA states the product search reaches (the trap state left out), in order.
    state_formulas
        What is left of the task in each reachable state (``state_formulas[k]`` belongs to
        ``reachable_states[k]``).
    numbers
        Measurements of the cause, SI units: ``robot_radius``, ``robot_diameter``,
        ``passage_width``, ``passage_x``, ``passage_y`` (too narrow); ``crossing_x``,
        ``crossing_y`` (one way); ``entry_x``, ``entry_y`` (safety rule); ``free_area_point``
        (covered: the region's free area for a point robot).
    details
        Names: ``obstacles`` (covered, too narrow), ``passage_between``, ``zone``,
        ``zone_direction``, ``move_direction``, ``rule``, ``rule_english``, ``rule_regions``,
        ``causes`` (several).
    message
        One sentence for people.
    """

    cause: str
    region: str | None
    regions: tuple[str, ...]
    reachable_states: tuple[int, ...]
    state_formulas: tuple[str, ...]
    numbers: dict[str, float] = field(default_factory=dict)
    details: dict[str, Any] = field(default_factory=dict)
    message: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {
            "cause": self.cause,
            "region": self.region,
            "regions": list(self.regions),
            "reachable_states": list(self.reachable_states),
            "state_formulas": list(self.state_formulas),
            "numbers": dict(self.numbers),
            "details": {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.details.items()},
            "message": self.message,
        }


# --- automata and the product ----------------------------------------------------------------


@dataclass
class _Automaton:
    """A DFA as arrays, with each cell's letter index for one decomposition."""

    table: np.ndarray  # (Q, L) successor states
    initial: int
    accepting: frozenset[int]
    trap: int | None
    letters: list[frozenset[str]]
    formulas: list[str]
    cell_letter: np.ndarray  # (num_cells,) letter index per cell

    @property
    def num_states(self) -> int:
        return int(self.table.shape[0])

    def live(self) -> np.ndarray:
        """States from which an accepting state can be reached (in the DFA graph)."""
        q = self.num_states
        live = np.zeros(q, dtype=bool)
        live[list(self.accepting)] = True
        changed = True
        while changed:
            new = live | live[self.table].any(axis=1)
            changed = bool((new != live).any())
            live = new
        return live


def _core_automaton(dfa: _core.Dfa, d: _core.Decomposition) -> _Automaton:
    # The task's own DFA over the cells' plain labels (the regions containing each cell): the
    # explanation speaks of the task's states. Where the decomposition has visit bands, planning
    # reads a band cell both ways (see ltlplan.labels.visit_run); reading it as inside the region
    # is the reading under which a forbidden region blocks, which is what an explanation names.
    data = json.loads(dfa.to_json_text())
    letters = [frozenset(x) for x in data["letters"]]
    props = frozenset(data.get("propositions") or {x for letter in letters for x in letter})
    index = {letter: k for k, letter in enumerate(letters)}
    cell_letter = np.empty(d.num_cells, dtype=np.int64)
    for c, lab in enumerate(_cell_labels(d)):
        k = index.get(frozenset(lab) & props)
        if k is None:
            raise ValueError(f"cell {c}'s letter {sorted(lab)} is not in the DFA's alphabet")
        cell_letter[c] = k
    return _Automaton(
        table=np.asarray(data["transitions"], dtype=np.int64).reshape(data["num_states"], -1),
        initial=int(data["initial"]),
        accepting=frozenset(int(a) for a in data["accepting"]),
        trap=None if data.get("trap") is None else int(data["trap"]),
        letters=letters,
        formulas=list(data.get("state_formulas") or [""] * int(data["num_states"])),
        cell_letter=cell_letter,
    )


def _py_automaton(dfa: Any, d: _core.Decomposition) -> _Automaton:
    """An ``ltlplan.ltl.Dfa`` over the cells of ``d`` (letters projected onto its propositions)."""
    labels = _cell_labels(d)
    index: dict[tuple[str, ...], int] = {}
    cell_letter = np.empty(len(labels), dtype=np.int64)
    for c, lab in enumerate(labels):
        if lab not in index:
            index[lab] = dfa.letter_index(set(lab))
        cell_letter[c] = index[lab]
    return _Automaton(
        table=np.asarray(dfa.transitions, dtype=np.int64).reshape(dfa.num_states, -1),
        initial=int(dfa.initial),
        accepting=frozenset(dfa.accepting),
        trap=dfa.trap,
        letters=list(dfa.letters),
        formulas=dfa.state_formulas(),
        cell_letter=cell_letter,
    )


def _cell_labels(d: _core.Decomposition) -> list[tuple[str, ...]]:
    return [tuple(sorted(d.label_names(c))) for c in range(d.num_cells)]


@dataclass
class _Graph:
    """A decomposition's directed cell graph as arrays: out-edges (CSR) and, for the one-way
    relaxation, the reverses of the edges a one-way zone removed (CSR)."""

    indptr: np.ndarray
    ind: np.ndarray
    rev_indptr: np.ndarray
    rev_ind: np.ndarray

    @staticmethod
    def of(d: _core.Decomposition) -> _Graph:
        edges = d.edges
        src = np.fromiter((e.source for e in edges), dtype=np.int64, count=len(edges))
        dst = np.fromiter((e.target for e in edges), dtype=np.int64, count=len(edges))
        n = d.num_cells
        # A portal is shared by both cells, so without one-way zones every edge has its reverse:
        # the edges whose reverse is missing are the ones a zone removed.
        key = src * n + dst
        missing = ~np.isin(dst * n + src, key)
        indptr, ind = _csr(n, src, dst)
        rev_indptr, rev_ind = _csr(n, dst[missing], src[missing])
        return _Graph(indptr, ind, rev_indptr, rev_ind)


class _Graphs:
    """The graphs of the decompositions one explanation looks at (each built once)."""

    def __init__(self) -> None:
        self._items: list[tuple[_core.Decomposition, _Graph]] = []

    def __call__(self, d: _core.Decomposition) -> _Graph:
        for k, g in self._items:
            if k is d:
                return g
        g = _Graph.of(d)
        self._items.append((d, g))
        return g


@dataclass
class _Reach:
    """Product reachability from the start: ``cost[node]`` (-1 unreached), ``parent[node]``;
    a product node is ``cell * num_states + dfa_state``."""

    num_states: int
    start: int  # the start node: the start cell, the DFA state after its letter
    cost: np.ndarray
    parent: np.ndarray
    goal: int  # a reached accepting node of least cost, or -1

    def reached_states(self) -> list[int]:
        nodes = np.flatnonzero(self.cost >= 0)
        return sorted({int(q) for q in np.unique(nodes % self.num_states)})

    def cells_to(self, node: int) -> list[int]:
        out = []
        while node >= 0:
            out.append(node // self.num_states)
            node = int(self.parent[node])
        return out[::-1]


def _csr(n: int, src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    order = np.argsort(src, kind="stable")
    counts = np.bincount(src, minlength=n)
    indptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    return indptr, dst[order]


def _reach(
    d: _core.Decomposition,
    a: _Automaton,
    *,
    symmetric: bool = False,
    deadline: float | None = None,
    graph: _Graph | None = None,
) -> _Reach:
    """Breadth-first reachability in the product of ``d`` and ``a`` from the start.

    The product's successors are computed a layer at a time from the cell graph (memory: the
    cell graph and two numbers per product node). ``symmetric``: the edges one-way zones removed
    are added back at cost 1 (the original edges cost 0), so ``cost`` counts the crossings
    against a zone's direction (a 0-1 breadth-first search).
    """
    g = graph if graph is not None else _Graph.of(d)
    q = a.num_states
    n = d.num_cells * q
    cost = np.full(n, -1, dtype=np.int64)
    parent = np.full(n, -1, dtype=np.int64)
    trap = -1 if a.trap is None else a.trap
    sc = d.start_cell
    start = sc * q + int(a.table[a.initial, a.cell_letter[sc]])
    cost[start] = 0
    acc = np.zeros(q, dtype=bool)
    acc[list(a.accepting)] = True

    def expand(frontier: np.ndarray, indptr: np.ndarray, ind: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        frontier = frontier[frontier % q != trap]  # nothing leaves the trap
        cells = frontier // q
        starts = indptr[cells]
        counts = indptr[cells + 1] - starts
        total = int(counts.sum())
        if total == 0:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        offs = np.repeat(starts - (np.cumsum(counts) - counts), counts) + np.arange(total)
        to_cells = ind[offs]
        par = np.repeat(frontier, counts)
        nbrs = to_cells * q + a.table[par % q, a.cell_letter[to_cells]]
        fresh = cost[nbrs] < 0
        nbrs, par = nbrs[fresh], par[fresh]
        nbrs, first = np.unique(nbrs, return_index=True)
        return nbrs, par[first]

    level = 0
    layer = np.array([start], dtype=np.int64)
    while layer.size:
        # Closure over the cost-0 edges (breadth first: fewest cells within one cost level).
        frontier = layer
        reached = [layer]
        while frontier.size:
            if deadline is not None and time.perf_counter() > deadline:
                raise TimeoutError("explanation: the time budget ran out")
            nbrs, par = expand(frontier, g.indptr, g.ind)
            cost[nbrs] = level
            parent[nbrs] = par
            reached.append(nbrs)
            frontier = nbrs
        if not symmetric:
            break
        layer_all = np.concatenate(reached)
        if acc[layer_all % q].any():
            break
        nbrs, par = expand(layer_all, g.rev_indptr, g.rev_ind)
        level += 1
        cost[nbrs] = level
        parent[nbrs] = par
        layer = nbrs
    goal = -1
    hits = np.flatnonzero((cost >= 0) & np.tile(acc, d.num_cells))
    if hits.size:
        goal = int(hits[np.argmin(cost[hits])])
    return _Reach(q, start, cost, parent, goal)


# --- the required region ------------------------------------------------------------------


def _frontier(a: _Automaton, reached: list[int], first: int) -> tuple[int, int, list[frozenset[str]]] | None:
    """The first DFA transition out of the reached states into a live state: ``(q, q', letters)``.

    "First": the reached state closest to ``first`` (the state after the start cell's letter) in
    the DFA (ties: lower numbers).
    """
    live = a.live()
    inside = set(reached)
    # Distance of each reached state from the initial state, within the reached states.
    order: list[int] = []
    seen: set[int] = set()
    queue = [first] if first in inside else reached[:1]
    seen.update(queue)
    while queue:
        order.extend(sorted(queue))
        nxt = []
        for s in sorted(queue):
            for t in a.table[s]:
                t = int(t)
                if t in inside and t not in seen:
                    seen.add(t)
                    nxt.append(t)
        queue = nxt
    order.extend(q for q in reached if q not in seen)
    for s in order:
        targets: dict[int, list[frozenset[str]]] = {}
        for li, t in enumerate(a.table[s]):
            t = int(t)
            if t != s and t not in inside and live[t]:
                targets.setdefault(t, []).append(a.letters[li])
        if targets:
            t = min(targets)
            return s, t, targets[t]
    return None


def _required(letters: Sequence[frozenset[str]]) -> tuple[str, tuple[str, ...]]:
    """The regions a set of letters asks for: all of them (``"g1 and g2"``) or a choice."""
    common = frozenset.intersection(*letters) if letters else frozenset()
    if common:
        names = tuple(sorted(common))
        return " and ".join(names), names
    minimal = sorted({x for x in letters if x and not any(y < x for y in letters if y)}, key=sorted)
    names = tuple(sorted(set().union(*minimal))) if minimal else ()
    return " or ".join(" and ".join(sorted(x)) for x in minimal), names


# --- relaxed problems ---------------------------------------------------------------------


class _Budget:
    def __init__(self, timeout_s: float) -> None:
        self.deadline = time.perf_counter() + timeout_s
        self.graphs = _Graphs()

    def left(self) -> float:
        return self.deadline - time.perf_counter()

    def check(self) -> None:
        if self.left() <= 0:
            raise TimeoutError("explanation: the time budget ran out")


def _conjuncts(f: Any) -> list[Any]:
    """The operands of nested ``&`` at the top of a formula, left to right."""
    from .ltl.formula import OP_AND

    if f.op == OP_AND:
        return [x for a in f.args for x in _conjuncts(a)]
    return [f]


def _with_radius(m: Map, radius: float) -> Map:
    data = m.to_dict()
    data["robot_radius"] = float(radius)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MapWarning)
        return Map.from_dict(data)


class _Task:
    """The task as a formula (relaxable) or as a fixed core DFA."""

    def __init__(self, dfa: _core.Dfa, formula: str | None) -> None:
        self.dfa = dfa
        self.formula = formula
        self.parsed = None
        self.relaxed: dict[Any, Any] = {}
        self._dfas: dict[tuple[str, Any], _core.Dfa] = {}
        if formula is not None:
            from . import ltl

            self.parsed = ltl.parse(formula)

    def core_dfa(self, d: _core.Decomposition, formula: Any = None) -> _core.Dfa:
        """The task's (or ``formula``'s) core DFA over ``d``'s letters."""
        if formula is None and self.formula is None:
            return self.dfa
        from . import ltl

        text = self.formula if formula is None else str(formula)
        assert text is not None
        key = (text, tuple(sorted(tuple(letter) for letter in d.letters())))
        if key not in self._dfas:
            # No warnings: an unsatisfiable relaxed task is an answer here, not the user's mistake.
            table = ltl.to_dfa(ltl.parse(text), letters=[set(x) for x in key[1]], warn=False)
            self._dfas[key] = core_dfa(table)
        return self._dfas[key]

    def automaton(self, d: _core.Decomposition, formula: Any = None) -> _Automaton:
        """The task's (or ``formula``'s) DFA over ``d``'s letters, as arrays (raises for a DFA
        table that lacks a letter of ``d``)."""
        return _core_automaton(self.core_dfa(d, formula), d)

    def safety_conjuncts(self, d: _core.Decomposition) -> list[Any]:
        """The task's rules: top-level conjuncts that are safety formulas (every live state of
        their DFA accepts: ``G !us``, ``G(g1 -> G !us)``), and the rule part of ``a U b`` /
        ``a W b`` with ``a`` propositional ("do not enter us before g1"), relaxed to ``F b`` /
        ``true``."""
        if self.parsed is None:
            return []
        from . import ltl
        from .ltl.formula import OP_U, OP_W

        out = []
        for c in _conjuncts(self.parsed):
            if c.is_propositional:
                continue  # a condition on the start only
            if c.op in (OP_U, OP_W) and c.args[0].is_propositional and c.args[0] is not ltl.TRUE:
                self.relaxed[c] = ltl.Finally(c.args[1]) if c.op == OP_U else ltl.TRUE
                out.append(c)
                continue
            a = ltl.to_dfa(c, letters=[set(x) for x in d.letters()], warn=False)
            live = [q for q in range(a.num_states) if q != a.trap]
            if live and all(a.is_accepting(q) for q in live) and a.trap is not None:
                self.relaxed[c] = ltl.TRUE
                out.append(c)
        return out

    def without(self, rules: Sequence[Any]) -> Any:
        """The task with ``rules`` relaxed (dropped, or ``a U b`` weakened to ``F b``)."""
        from . import ltl

        rest = [self.relaxed.get(c, ltl.TRUE) if c in rules else c for c in _conjuncts(self.parsed)]
        return ltl.And(*rest) if rest else ltl.TRUE

    def needed(self, q_formula: str, letter: frozenset[str]) -> tuple[str, ...]:
        """The names in ``letter`` the residual task ``q_formula`` needs to move on: those whose
        removal from the letter changes the successor (over all letters of its propositions)."""
        from . import ltl

        try:
            f = ltl.parse(q_formula)
            full = ltl.to_dfa(f, warn=False)
        except ValueError:
            return tuple(sorted(letter))
        target = full.step(full.initial, set(letter))
        need = tuple(sorted(p for p in letter if full.step(full.initial, set(letter - {p})) != target))
        return need or tuple(sorted(letter))


def _sat(d: _core.Decomposition, a: _Automaton, symmetric: bool, budget: _Budget) -> _Reach | None:
    r = _reach(d, a, symmetric=symmetric, deadline=budget.deadline, graph=budget.graphs(d))
    return r if r.goal >= 0 else None


# --- the causes' numbers --------------------------------------------------------------------


def _obstacle_rects(m: Map) -> np.ndarray:
    return np.array([o.rect for o in m.obstacles], dtype=float).reshape(-1, 4)


def _gap_box(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    """The rectangle between two rectangles (their overlap along an axis where they overlap)."""

    def between(a0: float, a1: float, b0: float, b1: float) -> tuple[float, float]:
        if a1 <= b0:
            return a1, b0
        if b1 <= a0:
            return b1, a0
        return max(a0, b0), min(a1, b1)

    x0, x1 = between(a[0], a[2], b[0], b[2])
    y0, y1 = between(a[1], a[3], b[1], b[3])
    return x0, y0, x1, y1


def _passage_candidates(
    m: Map, lo: float, hi: float, near: np.ndarray
) -> list[tuple[float, str, str, tuple[float, ...]]]:
    """Pairs (obstacle, obstacle or the workspace boundary) that close a passage at a robot radius
    in ``[lo, hi]``: ``(radius, name, name, gap box)``. With rectangles grown by the radius, two
    close at half their L-infinity distance; an obstacle and the boundary at half their distance.
    Only obstacles within ``2 hi`` of the rectangles ``near`` (the route's cells) are paired."""
    obs = _obstacle_rects(m)
    names = [o.name for o in m.obstacles]
    wx0, wy0, wx1, wy1 = m.workspace
    out: list[tuple[float, str, str, tuple[float, ...]]] = []
    eps = 1e-9 * max(1.0, wx1 - wx0, wy1 - wy0)
    if len(obs) and len(near):
        g = 2.0 * hi + eps
        close = np.zeros(len(obs), dtype=bool)
        for k in range(0, len(near), 256):
            r = near[k : k + 256]
            close |= (
                (obs[:, None, 0] - g <= r[None, :, 2])
                & (r[None, :, 0] <= obs[:, None, 2] + g)
                & (obs[:, None, 1] - g <= r[None, :, 3])
                & (r[None, :, 1] <= obs[:, None, 3] + g)
            ).any(axis=1)
        idx = np.flatnonzero(close)
    else:
        idx = np.zeros(0, dtype=np.int64)
    if len(idx) <= _MAX_PAIR_OBSTACLES:
        sub = obs[idx]
        for i in range(len(idx)):
            rest = sub[i + 1 :]
            if rest.size == 0:
                break
            a = sub[i]
            sx = np.maximum(0.0, np.maximum(rest[:, 0] - a[2], a[0] - rest[:, 2]))
            sy = np.maximum(0.0, np.maximum(rest[:, 1] - a[3], a[1] - rest[:, 3]))
            v = np.maximum(sx, sy) / 2.0
            for j in np.flatnonzero((v >= lo - eps) & (v <= hi + eps) & (v > 0)):
                out.append(
                    (float(v[j]), f"'{names[idx[i]]}'", f"'{names[idx[i + 1 + j]]}'", _gap_box(a, rest[j]))
                )
    boundary = "the workspace boundary"
    for i in [int(j) for j in idx]:
        a = obs[i]
        sides = (
            (a[0] - wx0, (wx0, a[1], a[0], a[3])),
            (wx1 - a[2], (a[2], a[1], wx1, a[3])),
            (a[1] - wy0, (a[0], wy0, a[2], a[1])),
            (wy1 - a[3], (a[0], a[3], a[2], wy1)),
        )
        for dist, box in sides:
            v = dist / 2.0
            if v > 0 and lo - eps <= v <= hi + eps:
                out.append((float(v), f"'{names[i]}'", boundary, tuple(float(x) for x in box)))
    return out


def _narrowest_passage(m: Map, merge: bool, task: _Task, budget: _Budget) -> dict[str, Any] | None:
    """The largest robot radius with a route (bisection) and the passage that closes above it.

    Each step decomposes the map for a radius and asks the core's product search for a route.
    The pair of obstacles whose gap closes inside the final bracket, next to the route, names
    the passage; the width is reported exactly when the task is checked to have a route just
    below that pair's radius and none just above it, else as the bracket's middle.
    """
    radius = m.robot_radius
    base = m.to_dict()

    def route_at(r: float) -> tuple[_core.Decomposition, Any] | None:
        data = dict(base, robot_radius=float(r))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MapWarning)
            dr = Map.from_dict(data).decompose(merge, timeout_s=max(budget.left(), 1e-3))
        route = _core.search_product(dr, task.core_dfa(dr), "bfs", 0, max(budget.left(), 1e-3))
        if route.status == "solved":
            return dr, route
        if route.status != "unsatisfiable":
            raise TimeoutError("explanation: the time budget ran out")
        return None

    lo, hi = 0.0, radius
    best = None
    for _ in range(_BISECTION_STEPS):
        if budget.left() <= 0:
            break
        r = 0.5 * (lo + hi)
        try:
            found = route_at(r)
        except (ValueError, RuntimeError, TimeoutError):
            if budget.left() <= 0:
                break
            found = None
        if found is not None:
            lo, best = r, found
        else:
            hi = r
    if best is None:
        best = route_at(0.0)
        if best is None:
            return None
    d_lo, route = best
    route_rects = np.array([d_lo.cell(c).rect for c in route.cells], dtype=float).reshape(-1, 4)
    out: dict[str, Any] = {"radius_lo": lo, "radius_hi": hi}
    mid = 0.5 * (lo + hi)
    candidates = _passage_candidates(m, lo, hi, route_rects)

    def touches(box: Sequence[float]) -> bool:
        return bool(
            (
                (route_rects[:, 0] <= box[2])
                & (box[0] <= route_rects[:, 2])
                & (route_rects[:, 1] <= box[3])
                & (box[1] <= route_rects[:, 3])
            ).any()
        )

    pool = [c for c in candidates if touches(c[3])]
    out["width"] = 2.0 * mid
    if pool:
        v, a, b, box = min(pool, key=lambda c: (abs(c[0] - mid), c[1], c[2]))
        tiny = 1e-6 * max(radius, 1e-9)
        try:
            exact = v - tiny > 0 and route_at(v - tiny) is not None and route_at(v + tiny) is None
        except (ValueError, RuntimeError, TimeoutError):
            exact = False
        if exact:
            out.update(width=2.0 * v, between=(a, b), x=0.5 * (box[0] + box[2]), y=0.5 * (box[1] + box[3]))
    return out


def _zone_of_crossing(m: Map, d: _core.Decomposition, a: int, b: int) -> dict[str, Any] | None:
    """The one-way zone that removed the edge ``a -> b`` (whose reverse ``b -> a`` is kept)."""
    for e in d.out_edges(b):
        if e.target != a:
            continue
        (px0, py0), (px1, py1) = e.portal
        for z in m.one_way:
            x0, y0, x1, y1 = z.rect
            if all(x0 <= px <= x1 and y0 <= py <= y1 for px, py in ((px0, py0), (px1, py1))):
                return {
                    "zone": z.name,
                    "direction": z.direction,
                    "x": 0.5 * (px0 + px1),
                    "y": 0.5 * (py0 + py1),
                }
    return None


def _obstacles_over(m: Map, rects: Sequence[Sequence[float]]) -> list[str]:
    """Names of the obstacles (grown by the radius) over any of the rectangles, each once."""
    r = m.robot_radius
    names = [
        o.name
        for o in m.obstacles
        if any(
            o.rect[0] - r < x1 and x0 < o.rect[2] + r and o.rect[1] - r < y1 and y0 < o.rect[3] + r
            for x0, y0, x1, y1 in rects
        )
    ]
    return list(dict.fromkeys(names))  # the pieces of a polygon obstacle share its name


def _region_free_area(d: _core.Decomposition, name: str) -> float:
    return float(sum(c.area for c in d.cells if name in d.label_names(c.id)))


def _fmt(x: float) -> str:
    return f"{x:.3g}"


# --- the explanation ------------------------------------------------------------------------


def explain(
    map: Map,
    decomposition: _core.Decomposition,
    dfa: _core.Dfa,
    formula: str | None = None,
    *,
    timeout_s: float = 10.0,
) -> Explanation | None:
    """Explain why no route through ``decomposition`` satisfies the task.

    Parameters
    ----------
    map, decomposition, dfa
        The planning problem (the result of :func:`ltlplan.plan` holds all three).
    formula
        The task's formula text, when it has one: it lets the explanation tell an unsatisfiable
        task from an unsatisfiable map and relax the task's safety rules; without it only the
        map's causes are looked for.
    timeout_s
        Time budget; when it runs out the explanation says what it found so far.

    Returns
    -------
    Explanation or None
        ``None`` when a route does exist (the task is not unsatisfiable on this map).
    """
    budget = _Budget(timeout_s)
    try:
        return _explain(map, decomposition, dfa, formula, budget, timeout_s)
    except TimeoutError:
        return _without_search(
            "unknown",
            f"no route satisfies the task; the explanation ran out of time (timeout_s {timeout_s:g})",
        )


def _without_search(
    cause: str,
    message: str,
    *,
    numbers: dict[str, float] | None = None,
    details: dict[str, Any] | None = None,
) -> Explanation:
    """An explanation found before (or instead of) the product search: no region, no states."""
    return Explanation(
        cause=cause,
        region=None,
        regions=(),
        reachable_states=(),
        state_formulas=(),
        numbers=numbers or {},
        details=details or {},
        message=message,
    )


def _explain(
    map: Map,
    decomposition: _core.Decomposition,
    dfa: _core.Dfa,
    formula: str | None,
    budget: _Budget,
    timeout_s: float,
) -> Explanation | None:
    task = _Task(dfa, formula)
    m, d = map, decomposition
    merge = bool(d.merged)

    # The task by itself.
    if dfa.is_empty():
        by_itself = formula is None
        if task.parsed is not None:
            from . import ltl

            try:
                by_itself = not ltl.is_satisfiable(task.parsed)
            except ValueError:  # too many propositions for all subsets: judge by the map's letters
                by_itself = False
        if by_itself:
            reading = _english(task.parsed)
            what = f"'{reading}' ({formula})" if task.parsed is not None else "the task's automaton"
            return _without_search(
                "task_unsatisfiable",
                f"the task is unsatisfiable by itself, on any map: {what} accepts no trace",
                details={"reading": reading} if reading else {},
            )

    if d.num_cells > _MAX_CELLS:
        # The cell graph reaches Python one edge object at a time (a few microseconds each).
        return _without_search(
            "unknown",
            f"the decomposition has {d.num_cells} cells, more than the explanation reads "
            f"({_MAX_CELLS}); merged cells (merge=True) give the same routes with far fewer",
            numbers={"num_cells": float(d.num_cells)},
        )
    a = _core_automaton(dfa, d)
    reach = _reach(d, a, deadline=budget.deadline, graph=budget.graphs(d))
    if reach.goal >= 0:
        return None  # a route exists
    reached = [q for q in reach.reached_states() if q != a.trap]
    formulas = tuple(a.formulas[q] for q in reached)
    start_label = tuple(sorted(d.label_names(d.start_cell)))

    # The first required region: a DFA transition out of the reached states into a live one.
    start_violates = not reached
    front = _frontier(a, reached, reach.start % a.num_states) if reached else None
    front_formulas = a.formulas
    if front is None and task.parsed is not None:
        # The DFA over the map's letters has no way on (e.g. no cell carries a letter the task
        # needs): read the region off the DFA over all letters of the task's propositions.
        from . import ltl

        try:
            full = _py_automaton(ltl.to_dfa(task.parsed, warn=False), d)
            full_reach = _reach(d, full, deadline=budget.deadline, graph=budget.graphs(d))
            full_reached = [q for q in full_reach.reached_states() if q != full.trap]
            if full_reached:
                start_violates = False
                front = _frontier(full, full_reached, full_reach.start % full.num_states)
                front_formulas = full.formulas
        except ValueError:
            front = None
    if front is not None:
        region: str | None
        regions: tuple[str, ...]
        region, regions = _required(front[2])
        if task.parsed is not None and len(regions) > 1 and " or " not in region:
            # Names a letter carries only because regions overlap on this map (g1 inside us) are
            # not required: keep those the residual task needs.
            need = set.intersection(*(set(task.needed(front_formulas[front[0]], x)) for x in front[2]))
            if need:
                regions = tuple(sorted(need))
                region = " and ".join(regions)
    elif start_violates:
        region = " and ".join(start_label) if start_label else None
        regions = start_label
    else:
        region, regions = None, ()

    def done(cause: str, why: str, numbers: dict[str, float] | None = None, **details: Any) -> Explanation:
        if dfa.is_empty():
            states = "the task's DFA over the map's letters has no accepting state"
        else:
            states = "DFA states reached: " + (
                ", ".join(f"{q} ({f})" if f else str(q) for q, f in zip(reached, formulas, strict=True))
                or "none"
            )
        return Explanation(
            cause=cause,
            region=region,
            regions=tuple(regions),
            reachable_states=tuple(reached),
            state_formulas=formulas,
            numbers={k: float(v) for k, v in (numbers or {}).items()},
            details=details,
            message=f"{why} ({states})",
        )

    lead = f"no route reaches {region}" if region else "no route satisfies the task"
    if start_violates:
        lead = f"the start ({_fmt(m.start[0])}, {_fmt(m.start[1])}) already breaks the task"
        if start_label:
            lead += f" (it lies in {', '.join(start_label)})"

    # (a) Covered by obstacles: the region has no free cell for the robot's centre.
    covered = set(d.regions_without_cells())
    both = region is not None and region != "" and " or " not in region
    blocked = [r for r in regions if r in covered]
    if regions and not start_violates and (blocked if both else len(blocked) == len(regions)):
        name = blocked[0]
        spec = m.region(name)
        obstacles = _obstacles_over(m, spec.pieces or (spec.rect,))
        numbers = {"robot_radius": m.robot_radius}
        why = f"{lead}: {name} is covered by obstacles ({', '.join(repr(o) for o in obstacles)})"
        if m.robot_radius > 0:
            point_area = _region_free_area(
                _with_radius(m, 0.0).decompose(merge, timeout_s=max(budget.left(), 1e-3)), name
            )
            numbers["free_area_point"] = point_area
            if point_area > 0:
                why += (
                    f": a point robot could stand in it ({_fmt(point_area)} m² free), the robot "
                    f"(robot_radius {_fmt(m.robot_radius)} m) cannot"
                )
        return done("covered_by_obstacles", why, numbers, obstacles=obstacles)
    if both and len(regions) > 1 and not start_violates:
        wanted = set(regions)
        if not any(wanted <= set(d.label_names(c)) for c in range(d.num_cells)):
            return done("unknown", f"{lead}: no free cell lies in {region} at once")

    # Relaxed problems: a point robot, the one-way zones' edges back, the task's rules relaxed.
    rules = task.safety_conjuncts(d)
    point: tuple[_core.Decomposition, _Automaton] | None = None
    if m.robot_radius > 0:
        try:
            d0 = _with_radius(m, 0.0).decompose(merge, timeout_s=max(budget.left(), 1e-3))
            point = (d0, task.automaton(d0))
        except (ValueError, TimeoutError):
            point = None  # a DFA table that lacks the point map's letters

    def relaxed(names: Sequence[str], safety: Sequence[Any] | None = None) -> _Reach | None:
        """Reachability with the named relaxations together (``safety``: the safety rules
        relaxed with ``"safety_rule"``, all of them by default)."""
        dx = point[0] if "too_narrow" in names and point is not None else d
        if "safety_rule" in names:
            ax = task.automaton(dx, task.without(rules if safety is None else safety))
        else:
            ax = point[1] if dx is not d and point is not None else a
        return _sat(dx, ax, "one_way" in names, budget)

    try:
        # (b) Too narrow for the robot.
        if point is not None and relaxed(["too_narrow"]) is not None:
            return _narrow(done, lead, m, merge, task, budget)
        # (c) Cut off by a one-way zone.
        if m.one_way:
            r1 = relaxed(["one_way"])
            if r1 is not None:
                crossing = _crossing(m, d, r1)
                if crossing is not None:
                    why = (
                        f"{lead}: it is cut off by the one-way zone '{crossing['zone']}' (direction "
                        f"{crossing['direction']}): every route would have to cross it in the "
                        f"direction {_OPPOSITE[crossing['direction']]}, at "
                        f"({_fmt(crossing['x'])}, {_fmt(crossing['y'])})"
                    )
                    return done(
                        "one_way",
                        why,
                        {
                            "crossing_x": crossing["x"],
                            "crossing_y": crossing["y"],
                            "crossings": crossing["count"],
                        },
                        zone=crossing["zone"],
                        zone_direction=crossing["direction"],
                        move_direction=_OPPOSITE[crossing["direction"]],
                    )
        # (d) Excluded by the task's own safety rules: each alone, then all of them.
        for subset in [[rule] for rule in rules] + ([rules] if len(rules) > 1 else []):
            budget.check()
            r2 = relaxed(["safety_rule"], subset)
            if r2 is not None:
                return _safety(done, lead, d, subset, r2, start_violates)
        # Several causes together: the smallest combination of relaxations that opens a route.
        kinds = [
            k
            for k, ok in (
                ("too_narrow", point is not None),
                ("one_way", bool(m.one_way)),
                ("safety_rule", bool(rules)),
            )
            if ok
        ]
        for size in range(2, len(kinds) + 1):
            for combo in itertools.combinations(kinds, size):
                if relaxed(combo) is not None:
                    words = {
                        "too_narrow": "a passage too narrow for the robot",
                        "one_way": "a one-way zone",
                        "safety_rule": "the task's own safety rules",
                    }
                    return done(
                        "several",
                        f"{lead}: no single cause closes the way, these together do: "
                        + " and ".join(words[c] for c in combo),
                        causes=tuple(combo),
                    )
    except TimeoutError:
        return done("unknown", f"{lead}; the explanation ran out of time (timeout_s {timeout_s:g})")
    if start_violates:
        return done("start_violates", lead)
    if region and all(r not in covered for r in regions):
        return done(
            "walled_off",
            f"{lead}: {region} has free cells, but no route reaches "
            + ("them" if len(regions) > 1 else "it")
            + ", even for a point robot that ignores the one-way zones"
            + (
                " and the task's safety rules"
                if task.parsed is not None
                else " (the task is an automaton: its rules cannot be relaxed)"
            ),
        )
    return done("unknown", lead)


class _Done(Protocol):
    """``done(cause, why, numbers, **details)``: the explanation with the search's region and
    states (made inside :func:`_explain`)."""

    def __call__(
        self, cause: str, why: str, numbers: dict[str, float] | None = None, **details: Any
    ) -> Explanation: ...


def _narrow(done: _Done, lead: str, m: Map, merge: bool, task: _Task, budget: _Budget) -> Explanation:
    p = _narrowest_passage(m, merge, task, budget)
    numbers = {"robot_radius": m.robot_radius, "robot_diameter": 2.0 * m.robot_radius}
    details: dict[str, Any] = {}
    why = f"{lead}: the way is too narrow for the robot"
    if p is not None and "width" in p:
        numbers["passage_width"] = p["width"]
        where = ""
        if "between" in p:
            numbers["passage_x"], numbers["passage_y"] = p["x"], p["y"]
            details["passage_between"] = p["between"]
            where = f" between {p['between'][0]} and {p['between'][1]} at ({_fmt(p['x'])}, {_fmt(p['y'])})"
        why += (
            f": the narrowest passage on the widest way is {_fmt(p['width'])} m wide{where}, "
            f"the robot's diameter is {_fmt(2.0 * m.robot_radius)} m (robot_radius {_fmt(m.robot_radius)} m)"
        )
    return done("too_narrow", why, numbers, **details)


def _crossing(m: Map, d: _core.Decomposition, r: _Reach) -> dict[str, Any] | None:
    """The first crossing against a one-way zone on the relaxed route ``r`` and their count."""
    cells = r.cells_to(r.goal)
    first = None
    count = 0
    for cu, cv in itertools.pairwise(cells):
        if cu != cv and not d.has_edge(cu, cv):
            count += 1
            if first is None:
                first = _zone_of_crossing(m, d, cu, cv)
    if first is not None:
        first["count"] = float(count)
    return first


def _english(f: Any) -> str:
    if f is None:
        return ""
    from . import ltl

    return ltl.to_english(f)


def _safety(
    done: _Done,
    lead: str,
    d: _core.Decomposition,
    rules: Sequence[Any],
    relaxed: _Reach,
    start_violates: bool,
) -> Explanation:
    """The safety-rule explanation: the rule, its reading, where the relaxed route breaks it."""
    from . import ltl

    f = ltl.And(*rules) if len(rules) > 1 else rules[0]
    text, reading = str(f), ltl.to_english(f)
    rd = ltl.to_dfa(f, letters=[set(x) for x in d.letters()], warn=False)
    q = rd.initial
    entry: tuple[int, tuple[str, ...]] | None = None
    for c in relaxed.cells_to(relaxed.goal):
        labels = tuple(sorted(d.label_names(c)))
        q = rd.step(q, set(labels))
        if q == rd.trap:
            entry = (c, labels)
            break
    props = sorted(f.propositions)
    numbers: dict[str, float] = {}
    why = f"{lead}: the task's own rule '{reading}' ({text}) " + (
        "forbids it" if start_violates else "excludes it"
    )
    if entry is not None:
        cx, cy = d.cell(entry[0]).center
        numbers = {"entry_x": float(cx), "entry_y": float(cy)}
        entered = [r for r in entry[1] if r in props] or list(entry[1])
        where = ", ".join(entered)
        if not start_violates:
            why += f": every route there enters {where} (first at ({_fmt(cx)}, {_fmt(cy)}))"
    return done(
        "safety_rule",
        why,
        numbers,
        rule=text,
        rule_english=reading,
        rule_regions=tuple(props),
    )


def explain_result(result: Any, *, timeout_s: float = 10.0) -> Explanation | None:
    """:func:`explain` for an unsatisfiable :class:`~ltlplan.plan.PlanResult` (None otherwise)."""
    if str(result.status) != "unsatisfiable" or result.decomposition is None or result.dfa is None:
        return None
    return explain(result.map, result.decomposition, result.dfa, result.formula, timeout_s=timeout_s)


__all__ = ["CAUSES", "Explanation", "explain", "explain_result"]
