"""Budgets of ltlplan.plan: timeout_s covers the decomposition, and a size guard refuses a
decomposition that would not fit in memory, with the numbers."""

from __future__ import annotations

import random
import time
from pathlib import Path

import pytest

import ltlplan
from ltlplan import _core


def _random_map(n: int, seed: int = 3) -> dict:
    rnd = random.Random(seed)
    obstacles = []
    while len(obstacles) < n:
        x, y = rnd.uniform(2, 98), rnd.uniform(2, 98)
        w, h = rnd.uniform(0.1, 1), rnd.uniform(0.1, 1)
        obstacles.append({"name": f"o{len(obstacles)}", "rect": [x, y, x + w, y + h]})
    return {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, 100, 100]},
        "start": [0.5, 0.5],
        "regions": [{"name": "goal", "rect": [99.0, 99.0, 99.8, 99.8]}],
        "obstacles": obstacles,
    }


def test_size_guard_refuses_the_unmerged_grid_with_numbers():
    m = ltlplan.Map.coerce(_random_map(400))
    with pytest.raises(ValueError, match=r"unmerged grid.*max_cells=100000\b") as e:
        ltlplan.plan(m, "F goal", merge=False, max_cells=100000)
    assert "GB" in str(e.value) and "merge=true" in str(e.value)
    assert ltlplan.plan(m, "F goal").solved  # the merged decomposition is small


def test_timeout_covers_the_decomposition():
    m = ltlplan.Map.coerce(_random_map(1500))
    t0 = time.perf_counter()
    with pytest.raises(TimeoutError, match="timeout_s"):
        ltlplan.plan(m, "F goal", merge=False, max_cells=0, timeout_s=0.3)
    # The unmerged grid of 1500 rectangles takes tens of seconds; the budget stops it early.
    assert time.perf_counter() - t0 < 5.0
    with pytest.raises(_core.DeadlineExceeded):
        ltlplan.Map.coerce(_random_map(1500)).decompose(merge=False, timeout_s=0.1, max_cells=0)


def test_timeout_counts_what_was_spent_before_the_core():
    m = ltlplan.Map.from_json(Path(__file__).resolve().parents[2] / "examples" / "paper.json")
    d = m.decompose()
    dfa = ltlplan.plan(m, "F g1").dfa
    late = _core.plan(d, dfa, {"timeout_s": 1.0}, False, 2.0)
    assert late.status == "timeout" and "before planning began" in late.message
    assert _core.plan(d, dfa, {"timeout_s": 1.0}, False, 0.0).status == "solved"


def test_progress_reports_each_phase_in_order():
    m = ltlplan.Map.coerce(_random_map(300))
    seen: list[tuple[str, float]] = []
    res = ltlplan.plan(
        m, "F goal", merge=False, max_cells=0, progress=lambda phase, share: seen.append((phase, share))
    )
    assert res.solved, res.message
    phases = [p for p, _ in seen]
    assert phases.index("decomposition") < phases.index("dfa") < phases.index("planning")
    dec = [s for p, s in seen if p == "decomposition"]
    assert len(dec) > 3 and dec == sorted(dec) and dec[0] < 0.5 < dec[-1] and dec[-1] == 1.0
    assert [s for p, s in seen if p == "planning"] == [0.0, 1.0]

    # An error raised by the callback stops the decomposition and reaches the caller.
    def stop(share: float) -> None:
        if share > 0.2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        ltlplan.Map.coerce(_random_map(300)).decompose(merge=False, max_cells=0, progress=stop)
