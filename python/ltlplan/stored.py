"""Plan result documents: writing a :class:`~ltlplan.PlanResult` as the JSON document that
``ltlplan plan --json`` writes, and reading one back.

:func:`plan_document` builds the document (the result's :meth:`~ltlplan.PlanResult.to_dict`
plus the map's identity, the decomposition's ``merge`` setting, the DFA table and, with
``record_graph``, the trees/roadmaps). :func:`read_json` reads a JSON file with an error that
names it; :func:`result_map_path` finds the map a document names and :func:`check_same_map`
refuses a map whose geometry changed since planning. :func:`load_plan` rebuilds the plan on its
map (a :class:`StoredPlan`, which :func:`ltlplan.control.track_and_verify` drives), and
:func:`check_planned_path` checks the planned path itself. Every bad input is a ``ValueError``
naming the field or file.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from .labels import visit_run
from .map import Map, map_fingerprint
from .plan import resolve_task

__all__ = [
    "StoredPlan",
    "StoredStage",
    "check_planned_path",
    "check_same_map",
    "compress_trace",
    "load_plan",
    "plan_document",
    "read_json",
    "result_map_path",
]

_R = 4  # decimals kept for the coordinates of trees and roadmaps


def _round(a: Any, nd: int = _R) -> Any:
    return np.round(np.asarray(a, dtype=float), nd).tolist()


def plan_document(res: Any, m: Any | None = None, merge: bool | None = None) -> dict[str, Any]:
    """The result document of a :class:`~ltlplan.PlanResult`: :meth:`~ltlplan.PlanResult.to_dict`,
    the decomposition's ``merge`` setting, the DFA table, the map's identity and, when the plan
    was made with ``record_graph=True``, the stages' trees/roadmaps (``graphs``: one
    ``{"nodes": [[x, y], ...], "edges": [[i, j], ...]}`` per stage)."""
    m = res.map if m is None else m
    doc: dict[str, Any] = res.to_dict()
    if merge is None:
        merge = bool(res.decomposition.merged) if res.decomposition is not None else True
    doc["merge"] = bool(merge)
    doc["map"] = {"name": m.name, "source": m.source, "fingerprint": map_fingerprint(m)}
    doc["dfa"] = None if res.dfa is None else json.loads(res.dfa.to_json_text())
    if res.options.get("record_graph"):
        doc["graphs"] = [
            {
                "nodes": _round(np.asarray(st.graph_points).reshape(-1, 2)),
                "edges": np.asarray(st.graph_edge_index, dtype=int).reshape(-1, 2).tolist(),
            }
            for st in res.stages
        ]
    return doc


def read_json(path: str | Path, what: str) -> Any:
    """The JSON value in the file ``path``; ``what`` names the file in the errors.

    Raises
    ------
    ValueError
        The file cannot be read, or holds invalid JSON (line and column given).
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise ValueError(f"cannot read {what} '{path}': {e.strerror or e}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: invalid JSON at line {e.lineno}, column {e.colno} ({e.msg})") from None


def _map_info(doc: dict[str, Any]) -> dict[str, Any]:
    info = doc.get("map")
    return info if isinstance(info, dict) else {}


def result_map_path(doc: dict[str, Any], result_path: str | Path) -> Path:
    """The map file a result document names (``map.source``), as given or relative to the
    folder of the result file ``result_path``.

    Raises
    ------
    ValueError
        The document names no map, or no such file exists.
    """
    source: Any = _map_info(doc).get("source")
    if not source or not isinstance(source, str):
        raise ValueError(f"{result_path}: the result does not name its map; pass --map MAP")
    candidates = [Path(source), Path(result_path).resolve().parent / source]
    found: Path | None = next((c for c in candidates if c.is_file()), None)
    if found is None:
        raise ValueError(f"the result's map '{source}' was not found; pass --map MAP")
    return found


def check_same_map(doc: dict[str, Any], m: Map, where: str, *, what: str = "result", action: str) -> None:
    """Refuse a map whose geometry differs from the one the document records (its fingerprint).

    ``where`` names the map given (its file), ``what`` the document ("result" or "plan") and
    ``action`` what ``--any-map`` would do anyway (e.g. "draw it on this map").

    Raises
    ------
    ValueError
        The recorded fingerprint differs from the map's.
    """
    info = _map_info(doc)
    recorded = info.get("fingerprint")
    if recorded and recorded != map_fingerprint(m):
        raise ValueError(
            f"map mismatch: the {what} was made on map '{info.get('name')}' ({info.get('source')}), whose "
            f"geometry differs from '{m.name}' ({where}); pass --any-map to {action} anyway"
        )


@dataclass
class StoredStage:
    """One stage of a stored plan: its index and its part of the path."""

    index: int
    path: np.ndarray


@dataclass
class StoredPlan:
    """A plan read back from its result document: what :func:`ltlplan.control.track_and_verify`
    reads of a :class:`~ltlplan.PlanResult` (it is a :class:`ltlplan.control.PlanLike`)."""

    path: np.ndarray
    stages: list[StoredStage]
    route: list[tuple[int, int]]
    decomposition: _core.Decomposition
    dfa: _core.Dfa
    status: str = "solved"
    formula: str | None = field(default=None)


def _stored_path(doc: dict[str, Any]) -> np.ndarray:
    raw = doc.get("path")
    if not raw:
        status = doc.get("status", "unknown")
        raise ValueError(
            f"plan: the file has no path (status {status}); only a solved plan written by "
            "'ltlplan plan --json' can be verified"
        )
    try:
        path = np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("plan: 'path' must be a list of [x, y] points") from None
    if path.ndim != 2 or path.shape[1] != 2 or not np.all(np.isfinite(path)):
        raise ValueError(f"plan: 'path' must be a list of finite [x, y] points, got shape {path.shape}")
    return path


def load_plan(map_obj: Map, doc: Any, *, task: Any = None, any_map: bool = False) -> StoredPlan:
    """Rebuild a plan from its result document (written by ``ltlplan plan --json`` or
    :func:`plan_document`) on a map.

    The DFA is rebuilt from the document's formula over the map's letters (``task``, a formula
    or DFA table, replaces it); a document without a formula uses its stored DFA table. The
    plan's ``formula`` is the task's formula text (``None`` for a DFA table).

    Raises
    ------
    ValueError
        The document has no path or no task, the path is malformed, or the plan was made on
        another map (its recorded geometry or the path's start differ; ``any_map=True``
        accepts a changed geometry).
    """
    if not isinstance(doc, dict):
        raise ValueError(
            f"plan: expected a JSON object written by 'ltlplan plan --json', got {type(doc).__name__}"
        )
    path = _stored_path(doc)
    if not any_map:
        check_same_map(doc, map_obj, str(map_obj.source), what="plan", action="verify it on this map")
    sx, sy = map_obj.start
    if float(np.hypot(path[0, 0] - sx, path[0, 1] - sy)) > 1e-6:
        raise ValueError(
            f"map mismatch: the path starts at ({path[0, 0]:g}, {path[0, 1]:g}) but the map's start is "
            f"({sx:g}, {sy:g}); the plan was made for another map"
        )
    options = doc.get("options") or {}
    merge = doc.get("merge", options.get("merge", True))
    try:
        d = map_obj.decompose(merge=bool(merge), visit_depth=options.get("visit_depth"))
    except ValueError as e:
        raise ValueError(f"plan: options.{e}") from None
    if task is None:
        formula = doc.get("formula")
        task = formula if formula else doc.get("dfa")
    if not task:
        raise ValueError(
            "plan: the file has neither a 'formula' nor a 'dfa' table; pass the task with --ltl FORMULA "
            "or --dfa FILE"
        )
    dfa, formula_text = resolve_task(task, map_obj, d)
    stages = []
    for k, st in enumerate(doc.get("stages") or []):
        try:
            pts = np.asarray(st.get("path") or [], dtype=float).reshape(-1, 2)
        except (AttributeError, TypeError, ValueError):
            raise ValueError(
                f"plan: stages[{k}] must be an object whose 'path' is a list of [x, y] points"
            ) from None
        stages.append(StoredStage(index=k, path=pts))
    try:
        route = [(int(c), int(q)) for c, q in (doc.get("route") or [])]
    except (TypeError, ValueError):
        raise ValueError("plan: 'route' must be a list of [cell, dfa_state] pairs") from None
    if any(not 0 <= c < d.num_cells for c, _ in route):
        route = []  # cell IDs of another decomposition: informational only, drop them
    return StoredPlan(path=path, stages=stages, route=route, decomposition=d, dfa=dfa, formula=formula_text)


def check_planned_path(plan: StoredPlan) -> tuple[list[str], list[list[str]]]:
    """Failures of the planned path itself (exact collision check, label trace on the DFA)
    and its label trace (the region names of each cell it passes, visit bands read as
    ``name?``)."""
    d = plan.decomposition
    failures: list[str] = []
    hit = d.first_collision(np.ascontiguousarray(plan.path), 0.0)
    if hit is not None:
        i, o = int(hit[0]), int(hit[1])
        what = f"obstacle '{d.map.obstacles[o].name}'" if o >= 0 else "the workspace boundary"
        failures.append(f"planned path: segment {i} touches {what}")
    cells = [int(c) for c in d.trace_polyline(np.ascontiguousarray(plan.path))]
    trace = [list(d.visit_label_names(c)) for c in cells if c >= 0]
    if -1 in cells:
        failures.append("planned path: leaves the free cells")
    elif not visit_run(plan.dfa, trace)[1]:
        failures.append("planned path: its label trace is not accepted by the task's DFA")
    return failures, trace


def compress_trace(trace: Sequence[Sequence[str]]) -> str:
    """A label trace as text, repeated letters once: ``{} {g1} {}``."""
    out: list[str] = []
    for letter in trace:
        text = "{" + ",".join(letter) + "}"
        if not out or out[-1] != text:
            out.append(text)
    return " ".join(out)
