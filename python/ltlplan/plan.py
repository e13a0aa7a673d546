"""The planning entry point: map + task -> route -> path (-> tracked and verified)."""

from __future__ import annotations

import functools
import json
import os
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from . import _core
from . import export as _export
from .automaton import core_dfa
from .labels import label_trace
from .map import Map

if TYPE_CHECKING:
    from .control.tracking import TrackingReport
    from .explain import Explanation

#: The built-in low-level planners and the high-level route searches, read from the core's
#: registry (the one list of each, shared by C++, the JSON config and the command line).
PLANNERS: tuple[str, ...] = tuple(_core.builtin_planner_names())
HIGH_LEVEL: tuple[str, ...] = tuple(_core.high_level_names())


class PlanStatus(str, Enum):
    """Outcome of :func:`plan` (compares equal to its string value)."""

    SOLVED = "solved"
    UNSATISFIABLE = "unsatisfiable"
    LOW_LEVEL_FAILURE = "low_level_failure"
    TIMEOUT = "timeout"
    UNSUPPORTED_TASK = "unsupported_task"
    CANCELLED = "cancelled"

    def __str__(self) -> str:
        return self.value


def check_planner(name: str) -> None:
    """Raise ValueError unless ``name`` is a planner of this build (before any work is done)."""
    if name.startswith("ompl:"):
        if not _core.has_ompl():
            raise ValueError(
                f"planner '{name}': this build has no OMPL backend (build with -DLTLPLAN_WITH_OMPL=ON); "
                f"built-in planners: {', '.join(_core.planner_names())}"
            )
        return
    names = list(_core.planner_names())
    if name not in names:
        raise ValueError(f"planner: '{name}' is not one of {', '.join(names)} (or ompl:NAME with OMPL)")


def default_options() -> dict[str, Any]:
    """The planner options and their defaults (the keys of the JSON config)."""
    # json.loads is typed Any; the core writes a JSON object here.
    return cast("dict[str, Any]", json.loads(_core.default_plan_options_json()))


@functools.lru_cache(maxsize=1)
def _default_timeout() -> float:
    return float(default_options()["timeout_s"])


@dataclass
class PlanResult:
    """What :func:`plan` returns.

    Attributes
    ----------
    status, message
        Outcome; the message says why when the status is not ``solved``.
    path
        ``(N, 2)`` float array from the start; empty unless solved.
    stages
        Per-stage results (path, iterations, samples, motion checks, tree/roadmap size).
    route
        High-level route as ``(cell, dfa_state)`` pairs (empty for goal scheduling).
    route_stages, route_cost
        The route split into stages (cells per DFA state) and its cost.
    timings
        Seconds per phase: ``decomposition_s``, ``dfa_s``, ``product_search_s``,
        ``low_level_s``, ``total_s`` (and ``tracking_s`` with ``verify=True``).
    counts
        Iterations, samples, motion checks, graph nodes, product states expanded/generated.
    tracking
        The :class:`~ltlplan.control.TrackingReport` when ``verify=True``.
    explanation
        For the status ``unsatisfiable``: why (an :class:`~ltlplan.explain.Explanation`: the
        cause, the first required region no route reaches, the reached DFA states, the
        numbers); its message is appended to ``message``. ``None`` otherwise.
    decomposition, dfa
        The cell decomposition and the task's DFA; both ``None`` when ``timeout_s`` ran out in
        the decomposition (status ``timeout``, no route, no path).

    The core's result is converted to Python objects on first access of each attribute.
    """

    status: PlanStatus
    message: str
    timings: dict[str, float]
    map: Map
    decomposition: _core.Decomposition | None
    dfa: _core.Dfa | None
    core: _core.PlanResult = field(repr=False)
    formula: str | None = None
    tracking: TrackingReport | None = None
    explanation: Explanation | None = None

    @functools.cached_property
    def path(self) -> np.ndarray:
        return self.core.path

    @functools.cached_property
    def stages(self) -> list[Any]:
        return list(self.core.stages)

    @functools.cached_property
    def route(self) -> list[tuple[int, int]]:
        return list(self.core.route.steps)

    @functools.cached_property
    def route_stages(self) -> list[Any]:
        return list(self.core.route.stages)

    @functools.cached_property
    def route_cost(self) -> float:
        return self.core.route.cost

    @functools.cached_property
    def counts(self) -> dict[str, int]:
        return dict(self.core.counts)

    @functools.cached_property
    def options_json(self) -> str:
        return self.core.options_json

    @functools.cached_property
    def options(self) -> dict[str, Any]:
        """The options the plan ran with, defaults filled in (parsed on first use)."""
        # json.loads is typed Any; the core writes a JSON object here.
        return cast("dict[str, Any]", json.loads(self.options_json))

    @property
    def solved(self) -> bool:
        return self.status == PlanStatus.SOLVED

    @property
    def path_length(self) -> float:
        if len(self.path) < 2:
            return 0.0
        return float(np.sum(np.linalg.norm(np.diff(self.path, axis=0), axis=1)))

    def label_trace(self) -> list[frozenset[str]]:
        """Letters of the cells the planned path passes through, in order (see :func:`label_trace`)."""
        if self.decomposition is None:
            return []  # timed out in the decomposition: there is no path
        return label_trace(self.decomposition, self.path)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = json.loads(self.core.to_json_text())
        d["status"] = self.status.value
        d["message"] = self.message
        d["formula"] = self.formula
        d["path"] = self.path.tolist()
        d["timings"] = dict(self.timings)
        d["stage_cells"] = [list(s.cells) for s in self.route_stages]
        if self.tracking is not None:
            d["tracking"] = self.tracking.to_dict()
        if self.explanation is not None:
            d["explanation"] = self.explanation.to_dict()
        return d

    #: ``result.export(path, format=None, *, source="path", max_spacing=None, stamp_s=0.0)``:
    #: :func:`ltlplan.export.export` as a method.
    export = _export.export

    def to_json(self, indent: int | None = 1) -> str:
        return json.dumps(self.to_dict(), indent=indent)


def resolve_task(task: Any, m: Map, decomposition: _core.Decomposition) -> tuple[_core.Dfa, str | None]:
    """Turn a task (formula text, Formula, ltlplan.ltl.Dfa, core Dfa, DFA dict) into a core DFA.

    Formulas are translated over the letters that occur on the map (plus the empty letter).
    """
    if isinstance(task, _core.Dfa):
        return task, None
    if isinstance(task, dict):
        return _core.Dfa.from_dict(task), None
    if isinstance(task, str):
        if not task.strip():
            raise ValueError("task: the formula is empty")
        # Memoised on the text and the map's alphabet key (region names and cell letters, one
        # string from the core): planning the same task on the same map skips parsing.
        return _text_dfa(task, decomposition.alphabet_key)
    from . import ltl  # the LTL package; imported here so the core loads without it

    if isinstance(task, ltl.Dfa):
        return core_dfa(task), None
    if isinstance(task, ltl.Formula):
        formula = task
    else:
        raise TypeError(
            "task must be LTL formula text, an ltlplan.ltl.Formula, an ltlplan.ltl.Dfa, "
            f"a DFA table dict or an ltlplan._core.Dfa; got {type(task).__name__}"
        )
    ltl.check_propositions(formula, m.region_names)
    return _formula_dfa(str(formula), _letters(decomposition)), str(formula)


def _letters(decomposition: _core.Decomposition) -> tuple[tuple[str, ...], ...]:
    return tuple(sorted(tuple(letter) for letter in decomposition.letters()))


def _alphabet(key: str) -> tuple[tuple[str, ...], tuple[tuple[str, ...], ...]]:
    """(region names, letters as in ``_letters``) read back from ``Decomposition.alphabet_key``:
    ``"name,name,...|;i,j,;k,;"`` (region names, then label sets as region indices)."""
    names, sets = key.split("|")
    regions = tuple(n for n in names.split(",") if n)
    letters = tuple(
        sorted(tuple(sorted(regions[int(i)] for i in s.split(",") if i)) for s in sets.split(";")[:-1])
    )
    return regions, letters


@functools.lru_cache(maxsize=256)
def _text_dfa(text: str, alphabet_key: str) -> tuple[_core.Dfa, str]:
    """Formula text -> (DFA over the map's letters, printed formula); memoised."""
    from . import ltl

    regions, letters = _alphabet(alphabet_key)
    formula = ltl.parse(text)
    ltl.check_propositions(formula, list(regions))
    return _formula_dfa(str(formula), letters), str(formula)


@functools.lru_cache(maxsize=256)
def _formula_dfa(formula: str, letters: tuple[tuple[str, ...], ...]) -> _core.Dfa:
    """The DFA of a formula over a map's letters (memoised: planning the same task again on a
    map with the same letters reuses it)."""
    from . import ltl

    return core_dfa(ltl.to_dfa(ltl.parse(formula), letters=[set(x) for x in letters]))


def _timeout_result(
    m: Map,
    decomposition: _core.Decomposition | None,
    dfa: _core.Dfa | None,
    formula: str | None,
    opts: dict[str, Any],
    phase: str,
    detail: str,
    dec_s: float,
    dfa_s: float,
    t0: float,
) -> PlanResult:
    """The result of a call whose ``timeout_s`` ran out in ``phase``, before planning began."""
    total = time.perf_counter() - t0
    detail = detail.removeprefix("decomposition: ")
    budget = opts.get("timeout_s", _default_timeout())
    message = f"timeout_s={budget:g} ran out during the {phase} ({total:.2f} s)"
    if detail:
        message += f": {detail}"
    core_result = _core.timeout_result(opts, message, dec_s, total)  # validates the options
    return _wrap_core(
        core_result, PlanStatus.TIMEOUT, message, {"dfa_s": dfa_s}, m, decomposition, dfa, formula
    )


def _wrap_core(
    core_result: _core.PlanResult,
    status: PlanStatus,
    message: str,
    timings: dict[str, float],
    m: Map,
    decomposition: _core.Decomposition | None,
    dfa: _core.Dfa | None,
    formula: str | None,
) -> PlanResult:
    """The result of a call around its core result, the phases timed in Python added to the
    core's timings."""
    all_timings = core_result.timings
    all_timings.update(timings)
    return PlanResult(
        status=status,
        message=message,
        timings=all_timings,
        map=m,
        decomposition=decomposition,
        dfa=dfa,
        core=core_result,
        formula=formula,
    )


def plan(
    map: Map | dict[str, Any] | str | os.PathLike[str],
    task: Any,
    *,
    planner: str = "rrt",
    high_level: str = "dijkstra",
    seed: int = 0,
    merge: bool = True,
    max_cells: int | None = None,
    progress: Callable[[str, float], object] | None = None,
    verify: bool = False,
    tracking: dict[str, Any] | None = None,
    **options: Any,
) -> PlanResult:
    """Plan a collision-free path whose cell-label trace satisfies the task.

    Parameters
    ----------
    map
        A :class:`Map`, a map dict, or a path to a map JSON file.
    task
        LTLf formula text (``"F(g1 & F g2)"``), an ``ltlplan.ltl.Formula``, an
        ``ltlplan.ltl.Dfa``, a DFA table dict (``"ltlplan.dfa"`` format) or a core ``Dfa``.
    planner
        ``"rrt"``, ``"prm"``, ``"rrtstar"``, ``"prmstar"``, ``"rrtconnect"``, or
        ``"ompl:<Name>"`` (e.g. ``"ompl:RRTConnect"``) when the core was built with OMPL.
    high_level
        ``"dijkstra"`` (shortest route), ``"bfs"`` (fewest cells, as in the paper) or
        ``"none"`` (the goal-scheduling baseline).
    seed
        Seed of every random choice; the same seed and input give the same path.
    merge
        Merge cells with equal labels (``False``: the paper's grid).
    max_cells
        Size guard of the decomposition (default 4,000,000 cells; 0 = none): a larger one is
        refused with a ``ValueError`` giving its size, before the unmerged grid is built.
    progress
        Called as ``progress(phase, share)``: ``"decomposition"`` with the share of the cell
        decomposition built (0 to 1, now and then, from the core), then ``"dfa"``,
        ``"planning"`` and ``"tracking"`` (with ``verify``) with 0 when the phase begins and 1
        when it ends.
    verify
        Drive a differential-drive robot along the path with the PID tracker and verify the
        trajectory; the report is ``result.tracking``.
    tracking
        Options of the tracker (see :class:`ltlplan.control.TrackingOptions`).
    **options
        Planner options: the keys of :func:`default_options` (the core's one list of them,
        ``_core.plan_option_keys()``), e.g. ``step_size``, ``timeout_s``, ``clearance``,
        ``low_level``, ``visit_depth``; an unknown key is a ``ValueError`` naming it.

    Returns
    -------
    PlanResult
        Check ``result.status``; unsatisfiable tasks and planner failures are statuses, not
        exceptions.

        A budget that runs out gives the status ``timeout`` in every phase; when it runs out
        in the decomposition or the DFA construction, the message names the phase
        (``"timeout_s=0.5 ran out during the decomposition (0.52 s)"``) and the result has no
        route and no path (``decomposition`` and ``dfa`` are ``None`` where they were not built).

    Raises
    ------
    ValueError
        Invalid map, formula, options, or propositions that are not regions of the map; a
        decomposition larger than ``max_cells``.
    """
    t0 = time.perf_counter()
    m = Map.coerce(map)
    # timeout_s covers every phase: the decomposition gets what is left of it, the core is told
    # how much was spent before it (decomposition, DFA).
    timeout_s = options.get("timeout_s", _default_timeout())
    if not isinstance(timeout_s, (int, float)) or isinstance(timeout_s, bool) or not timeout_s > 0:
        raise ValueError("timeout_s: must be a finite number > 0 (seconds)")
    t_dec = time.perf_counter()
    left = float(timeout_s) - (t_dec - t0)
    report = progress if progress is not None else (lambda phase, share: None)
    opts = {"planner": planner, "high_level": high_level, "seed": seed, **options}
    try:
        decomposition = m.decompose(
            merge=merge,
            visit_depth=options.get("visit_depth"),
            timeout_s=max(left, 1e-6),
            max_cells=max_cells,
            progress=None if progress is None else (lambda share: report("decomposition", share)),
        )
    except _core.DeadlineExceeded as e:
        dec_s = time.perf_counter() - t_dec
        return _timeout_result(m, None, None, None, opts, "decomposition", str(e), dec_s, 0.0, t0)
    dec_s = time.perf_counter() - t_dec
    t_dfa = time.perf_counter()
    report("dfa", 0.0)
    dfa, formula = resolve_task(task, m, decomposition)
    report("dfa", 1.0)
    dfa_s = time.perf_counter() - t_dfa
    if time.perf_counter() - t0 >= float(timeout_s):
        # The DFA construction is not interruptible: its overrun is found when it ends.
        return _timeout_result(m, decomposition, dfa, formula, opts, "DFA construction", "", dec_s, dfa_s, t0)
    in_main = threading.current_thread() is threading.main_thread()
    report("planning", 0.0)
    core_result = _core.plan(decomposition, dfa, opts, in_main, time.perf_counter() - t0)
    report("planning", 1.0)
    if core_result.status == "cancelled" and in_main:
        raise KeyboardInterrupt("planning was interrupted")
    result = _wrap_core(
        core_result,
        PlanStatus(core_result.status),
        core_result.message,
        {"decomposition_s": dec_s, "dfa_s": dfa_s},
        m,
        decomposition,
        dfa,
        formula,
    )
    timings = result.timings
    if result.status == PlanStatus.UNSATISFIABLE:
        from .explain import explain_result

        t_why = time.perf_counter()
        left = float(timeout_s) - (t_why - t0)
        result.explanation = explain_result(result, timeout_s=min(10.0, max(1.0, left)))
        if result.explanation is not None:
            result.message += "; why: " + result.explanation.message
        timings["explain_s"] = time.perf_counter() - t_why
    if verify and result.solved:
        from .control import track_and_verify

        t_track = time.perf_counter()
        report("tracking", 0.0)
        result.tracking = track_and_verify(result, **(tracking or {}))
        report("tracking", 1.0)
        timings["tracking_s"] = time.perf_counter() - t_track
    timings["total_s"] = time.perf_counter() - t0
    return result
