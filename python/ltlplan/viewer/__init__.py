"""The interactive plan viewer: one self-contained HTML page per plan.

:func:`view_data` reads a result document (what ``ltlplan plan --json`` writes, or
:func:`plan_document` of a :class:`~ltlplan.PlanResult`) and its map and gathers what the page
draws: the workspace, obstacles, regions and one-way zones; the decomposition's cells with their
IDs and labels; the route, coloured by stage, with each stage's DFA state; the sampling trees or
roadmaps of each stage (recorded with the planner option ``record_graph=True``); the path before
and after shortening; the driven trajectory (``verify=True``), or else the planned path, as
animation frames with the DFA state at each frame; and the DFA.

:func:`render_html` fills the page template (``template.html``, shipped with the package: inline
SVG, CSS and script, nothing loaded from the network) with that data; :func:`write_html` writes
the page. Large maps stay light: the cells are drawn as one path element, cell IDs only up to
``max_cell_ids`` cells, trees thinned to ``max_tree_edges`` edges and the animation to
``max_frames`` frames. See ``docs/viewer.md``.
"""

from __future__ import annotations

import json
import math
import os
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from .._io import write_text_atomic
from ..stored import plan_document

__all__ = ["plan_document", "render_html", "view_data", "write_html"]

_R = 4  # decimals kept for coordinates


def _round(a: Any, nd: int = _R) -> Any:
    return np.round(np.asarray(a, dtype=float), nd).tolist()


def _letter_index(letters: list[list[str]]) -> dict[tuple[str, ...], int]:
    return {tuple(sorted(x)): i for i, x in enumerate(letters)}


def _dfa_table(doc: dict[str, Any], m: Any, d: Any) -> dict[str, Any] | None:
    table = doc.get("dfa")
    if isinstance(table, dict) and "transitions" in table:
        return table
    formula = doc.get("formula")
    if not formula:
        return None
    from ..plan import resolve_task

    dfa, _ = resolve_task(formula, m, d)
    parsed: dict[str, Any] = json.loads(dfa.to_json_text())
    return parsed


def _edge_label(letters: list[str], everything: list[str]) -> str:
    """A short label of a transition: its letters, ``any``, or ``not`` the few it misses."""
    if len(letters) == len(everything):
        return "any"
    if len(letters) <= 2:
        return " ".join(letters)
    missing = [x for x in everything if x not in letters]
    if len(missing) <= 2:
        return "not " + " ".join(missing)
    return f"{len(letters)} letters"


def _dfa_graph(table: dict[str, Any]) -> dict[str, Any]:
    """States and edges of the DFA, edges labelled with the letters that take them."""
    letters = [sorted(x) for x in table["letters"]]
    n = int(table["num_states"])
    grouped: dict[tuple[int, int], list[str]] = {}
    for q, row in enumerate(table["transitions"]):
        for a, r in enumerate(row):
            text = "{" + ",".join(letters[a]) + "}"
            grouped.setdefault((q, int(r)), []).append(text)
    everything = ["{" + ",".join(x) + "}" for x in letters]
    edges = [
        {"source": q, "target": r, "letters": ls, "label": _edge_label(ls, everything)}
        for (q, r), ls in sorted(grouped.items())
    ]
    formulas = table.get("state_formulas") or [""] * n
    return {
        "num_states": n,
        "initial": int(table["initial"]),
        "accepting": sorted(int(q) for q in table["accepting"]),
        "trap": -1 if table.get("trap") is None else int(table["trap"]),
        "formulas": [str(f) for f in formulas],
        "edges": edges,
    }


def _thin_edges(nodes: np.ndarray, edges: np.ndarray, budget: int) -> tuple[list[float], int]:
    """Every k-th edge (k chosen so at most ``budget`` remain) as flat segment coordinates."""
    total = len(edges)
    if total == 0 or budget <= 0:
        return [], total
    step = max(1, math.ceil(total / budget))
    keep = edges[::step]
    seg = np.concatenate([nodes[keep[:, 0]], nodes[keep[:, 1]]], axis=1)
    return np.round(seg, _R).ravel().tolist(), total


def _frames_from_tracking(tr: dict[str, Any], max_frames: int) -> dict[str, Any] | None:
    traj = np.asarray(tr.get("trajectory") or [], dtype=float)
    times = np.asarray(tr.get("times") or [], dtype=float)
    if traj.ndim != 2 or len(traj) < 1 or traj.shape[1] < 2 or len(times) != len(traj):
        return None
    step = max(1, math.ceil(len(traj) / max_frames))
    idx = np.arange(0, len(traj), step)
    if idx[-1] != len(traj) - 1:
        idx = np.append(idx, len(traj) - 1)
    theta = traj[idx, 2] if traj.shape[1] > 2 else np.zeros(len(idx))
    t = times[idx]
    entries = np.asarray(tr.get("cell_entry_times") or [], dtype=float)
    states = [int(q) for q in tr.get("dfa_states") or []]
    cells = [int(c) for c in tr.get("cell_trace") or []]
    if states and len(states) == len(entries) + 1:
        k = np.searchsorted(entries, t, side="right")  # cells entered so far
        q = [states[int(i)] for i in k]
        c = [cells[int(i) - 1] if i > 0 else -1 for i in k]
    else:
        q, c = [-1] * len(idx), [-1] * len(idx)
    return {
        "source": "trajectory",
        "x": _round(traj[idx, 0]),
        "y": _round(traj[idx, 1]),
        "theta": _round(theta),
        "t": _round(t, 3),
        "state": q,
        "cell": c,
        "samples": len(traj),
    }


def _frames_from_path(
    path: np.ndarray, d: Any, table: dict[str, Any] | None, max_frames: int
) -> dict[str, Any]:
    """The planned path walked at a nominal 0.4 m/s, the DFA stepped on each cell entered."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(2, min(max_frames, int(s[-1] / 0.02) + 2)) if s[-1] > 0 else 1
    # every vertex of the path is a frame too: a stage may end a millimetre inside its goal
    # region, between two evenly spaced frames
    u = np.union1d(np.linspace(0.0, s[-1], n), s)
    n = len(u)
    x, y = np.interp(u, s, path[:, 0]), np.interp(u, s, path[:, 1])
    k = np.clip(np.searchsorted(s, u, side="right") - 1, 0, max(len(path) - 2, 0))
    if len(path) > 1:
        dx, dy = path[k + 1, 0] - path[k, 0], path[k + 1, 1] - path[k, 1]
        theta = np.arctan2(dy, dx)
    else:
        theta = np.zeros(n)
    cells = [int(c) for c in d.locate_many(np.ascontiguousarray(np.column_stack([x, y])))]
    states: list[int] = []
    if table is not None:
        index = _letter_index(table["letters"])
        props = set(table.get("propositions") or {x for letter in table["letters"] for x in letter})
        q, prev = int(table["initial"]), None
        for c in cells:
            if c >= 0 and c != prev:
                # the cell's letter projected on the DFA's propositions (e.g. "start" dropped)
                a = index.get(tuple(sorted(set(d.label_names(c)) & props)))
                if a is not None:
                    q = int(table["transitions"][q][a])
                prev = c
            states.append(q)
    else:
        states = [-1] * n
    return {
        "source": "path",
        "x": _round(x),
        "y": _round(y),
        "theta": _round(theta),
        "t": _round(u / 0.4, 3),
        "state": states,
        "cell": cells,
        "samples": n,
    }


def view_data(
    doc: dict[str, Any],
    m: Any,
    *,
    max_tree_edges: int = 20000,
    max_frames: int = 1500,
    max_cell_ids: int = 400,
    title: str | None = None,
) -> dict[str, Any]:
    """What the viewer page draws, from a result document and its map (a
    :class:`~ltlplan.map.Map`). The numbers and notes it gathers are in the returned dict
    (``cells``, ``stages``, ``path``, ``raw_path``, ``trees``, ``frames``, ``dfa``, ``notes``).

    Raises
    ------
    ValueError
        ``doc`` is not a result document, or a thinning limit is negative.
    """
    if not isinstance(doc, dict) or "status" not in doc:
        raise ValueError("result: expected a JSON object written by 'ltlplan plan --json' (no 'status')")
    for name, v in (
        ("max_tree_edges", max_tree_edges),
        ("max_frames", max_frames),
        ("max_cell_ids", max_cell_ids),
    ):
        if not isinstance(v, int) or v < 0:
            raise ValueError(f"{name}: must be an integer >= 0, got {v!r}")
    notes: list[str] = []
    merge = bool(doc.get("merge", (doc.get("options") or {}).get("merge", True)))
    d = m.decompose(merge=merge)
    rects = np.asarray(d.rects, dtype=float).reshape(-1, 4)
    label_sets: list[list[str]] = []
    set_index: dict[tuple[str, ...], int] = {}
    cell_labels: list[int] = []
    for c in range(d.num_cells):
        key = tuple(sorted(d.label_names(c)))
        if key not in set_index:
            set_index[key] = len(label_sets)
            label_sets.append(list(key))
        cell_labels.append(set_index[key])

    path = np.asarray(doc.get("path") or [], dtype=float).reshape(-1, 2)
    raw = doc.get("raw_path")
    raw_path = np.asarray(raw or [], dtype=float).reshape(-1, 2)
    if raw is None:
        notes.append("the result holds no path before shortening; only the final path is shown")
    elif len(path) and not doc.get("options", {}).get("shorten", True):
        notes.append("the plan was made without shortening: the path before and after is the same")

    stage_cells = doc.get("stage_cells") or []
    stages_doc = doc.get("stages") or []
    stages: list[dict[str, Any]] = []
    for k, st in enumerate(stages_doc):
        cells = stage_cells[k] if k < len(stage_cells) else st.get("cells", [])
        stages.append(
            {
                "index": k,
                "dfa_state": int(st.get("dfa_state", -1)),
                "cells": [int(c) for c in cells if 0 <= int(c) < d.num_cells],
                "target_cell": int(st.get("target_cell", -1)),
                "goal_region": st.get("goal_region", ""),
                "path": _round(np.asarray(st.get("path") or [], dtype=float).reshape(-1, 2)),
                "raw_path": _round(np.asarray(st.get("raw_path") or [], dtype=float).reshape(-1, 2)),
                "planner_source": st.get("source", ""),
                "status": st.get("status", ""),
            }
        )
    # The route's last stage: the accepting cell(s) after the last planned stage.
    if len(stage_cells) > len(stages):
        for k in range(len(stages), len(stage_cells)):
            q = doc["route"][-1][1] if doc.get("route") else -1
            stages.append(
                {
                    "index": k,
                    "dfa_state": int(q),
                    "cells": [int(c) for c in stage_cells[k] if 0 <= int(c) < d.num_cells],
                    "target_cell": -1,
                    "goal_region": "",
                    "path": [],
                    "raw_path": [],
                    "planner_source": "",
                    "status": "accepting",
                }
            )

    trees: list[dict[str, Any]] = []
    graphs = doc.get("graphs")
    if graphs:
        total = sum(len(g.get("edges") or []) for g in graphs)
        for k, g in enumerate(graphs):
            nodes = np.asarray(g.get("nodes") or [], dtype=float).reshape(-1, 2)
            edges = np.asarray(g.get("edges") or [], dtype=int).reshape(-1, 2)
            if max_tree_edges == 0:
                share = 0
            else:
                share = max_tree_edges if total == 0 else max(1, int(max_tree_edges * len(edges) / total))
            seg, n_edges = _thin_edges(nodes, edges, share)
            trees.append(
                {"stage": k, "segments": seg, "edges": n_edges, "shown": len(seg) // 4, "nodes": len(nodes)}
            )
    elif any(int(st.get("graph_nodes", 0)) > 0 for st in stages_doc):
        notes.append(
            "the result holds no sampling trees: plan with --record_graph and write the result with "
            "--json or --html to see them"
        )
    else:
        notes.append("no sampling trees recorded (plan with --record_graph to see them)")

    table = _dfa_table(doc, m, d)
    frames = None
    if isinstance(doc.get("tracking"), dict):
        frames = _frames_from_tracking(doc["tracking"], max_frames)
    if frames is None and len(path):
        frames = _frames_from_path(path, d, table, max_frames)
        notes.append("no driven trajectory in the result (plan with --verify): the planned path is animated")
    if frames is None:
        notes.append("no path: the plan was not solved")

    recorded = doc.get("tracking")
    tr: dict[str, Any] | None = recorded if isinstance(recorded, dict) else None
    verification = (
        None if tr is None else {"passed": bool(tr.get("passed")), "reason": str(tr.get("reason", ""))}
    )
    named = doc.get("map")
    info: dict[str, Any] = named if isinstance(named, dict) else {}
    return {
        "title": title or f"{m.name}: {doc.get('formula') or 'DFA task'}",
        "map": {
            "name": m.name,
            "source": str(info.get("source") or m.source or ""),
            "workspace": list(m.workspace),
            "start": list(m.start),
            "robot_radius": float(m.robot_radius),
            "obstacles": [{"name": o.name, "rect": list(o.rect)} for o in m.obstacles],
            "regions": [
                {"name": r.name, "rect": list(r.rect)}
                | (
                    {}
                    if r.polygon is None
                    else {"polygon": [list(v) for v in r.polygon], "pieces": [list(p) for p in r.pieces]}
                )
                for r in m.regions
            ],
            "one_way": [{"name": z.name, "rect": list(z.rect), "direction": z.direction} for z in m.one_way],
        },
        "status": str(doc.get("status")),
        "message": str(doc.get("message") or ""),
        "formula": doc.get("formula"),
        "planner": (doc.get("options") or {}).get("planner", ""),
        "high_level": (doc.get("options") or {}).get("high_level", ""),
        "path_length": float(doc.get("path_length") or 0.0),
        "verification": verification,
        "cells": {
            "count": int(d.num_cells),
            "rects": np.round(rects, _R).ravel().tolist(),
            "labels": cell_labels,
            "label_sets": label_sets,
            "show_ids": d.num_cells <= max_cell_ids,
            "merged": merge,
        },
        "stages": stages,
        "path": _round(path),
        "raw_path": _round(raw_path),
        "trees": trees,
        "frames": frames,
        "dfa": None if table is None else _dfa_graph(table),
        "notes": notes,
    }


def render_html(data: dict[str, Any]) -> str:
    """The page: the template with ``data`` embedded as JSON (no external resources)."""
    template = resources.files(__package__).joinpath("template.html").read_text(encoding="utf-8")
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False)
    payload = payload.replace("</", "<\\/").replace("<!--", "<\\!--")
    title = str(data.get("title", "ltlplan")).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return template.replace("__TITLE__", title).replace("/*__DATA__*/null", payload)


def write_html(path: str | os.PathLike[str], doc: dict[str, Any], m: Any, **kwargs: Any) -> dict[str, Any]:
    """Write the viewer page of a result document on map ``m`` to ``path``; returns the data
    drawn (:func:`view_data`; ``kwargs`` go to it)."""
    data = view_data(doc, m, **kwargs)
    write_text_atomic(Path(path), render_html(data))
    return data
