"""Label traces of paths and the DFA run over three-valued letters.

A leaf of the package (numpy and the core only): planning (:mod:`ltlplan.plan`) and
verification (:mod:`ltlplan.control.tracking`) read a path's letters with the same functions.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core

__all__ = ["label_trace", "visit_completions", "visit_run"]


def label_trace(decomposition: _core.Decomposition, points: np.ndarray) -> list[frozenset[str]]:
    """Letters of the cells a polyline passes through (one letter per visited cell).

    A letter holds the names of the regions the cell visits (the robot's centre is in the
    region's visit area: ``visit_depth`` inside it, or at its target) and, with a trailing
    ``"?"``, the regions the cell is in without visiting them (the band between a region's edge
    and its visit area). :func:`visit_run` reads such a trace the way planning does. With
    ``visit_depth=0`` (or a point robot) there are no bands and the letters are the regions
    containing the cell.

    Raises ValueError if the polyline leaves the free cells.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    cells = decomposition.trace_polyline(pts)
    if -1 in cells:
        raise ValueError("the polyline leaves the free cells (it enters an obstacle or leaves the workspace)")
    return [frozenset(decomposition.visit_label_names(c)) for c in cells]


def visit_completions(letter: Any) -> list[list[str]]:
    """The plain letters a three-valued letter stands for: its visited regions plus every subset
    of its uncertain ones (names with a trailing ``"?"``, given back without it)."""
    names = sorted(letter)
    sure = [n for n in names if not n.endswith("?")]
    unsure = [n[:-1] for n in names if n.endswith("?")]
    out = []
    for mask in range(1 << len(unsure)):
        out.append(sorted(sure + [n for k, n in enumerate(unsure) if (mask >> k) & 1]))
    return out


def visit_run(dfa: Any, trace: Any) -> tuple[list[frozenset[int]], bool]:
    """Run a task DFA on a trace of three-valued letters (from :func:`label_trace`).

    A letter with uncertain regions (``"name?"``: the robot's centre is in the region, not in
    its visit area) may be read either way: the run keeps the set of DFA states reachable under
    every reading, and the trace is accepted when every state of the final set is accepting.
    So a band counts as *in* a region where the task forbids the region and as *outside* where
    the task asks for a visit. Returns the state set after the initial state and after each
    letter, and whether the trace is accepted.
    """
    states = frozenset({int(dfa.initial)})
    out = [states]
    for letter in trace:
        states = frozenset(int(dfa.step(q, c)) for q in states for c in visit_completions(letter))
        out.append(states)
    accepting = set(dfa.accepting)
    return out, all(q in accepting for q in states)
