"""Shared by the examples' render scripts: plan a map's named task, drive and verify it, and
save the figure (headless)."""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import ltlplan
from ltlplan.plotting import plot_plan


def render_task(map_path: Path, task_name: str, out: Path) -> int:
    """Plan task `task_name` of the map at `map_path` with RRT-Connect (seed 1), verify it by
    tracking, and write the figure to `out`. Returns the exit status (1 if unsolved or not
    verified)."""
    m = ltlplan.Map.from_json(map_path)
    task = m.tasks[task_name]["ltl"]
    res = ltlplan.plan(m, task, planner="rrtconnect", seed=1, verify=True)
    if not res.solved or res.tracking is None or not res.tracking.passed:
        print(f"render: {res.status}: {res.message}", file=sys.stderr)
        return 1
    fig, ax = plt.subplots(figsize=(10, 6.4))
    plot_plan(ax, res, title=f"{task}  (path {res.path_length:.1f} m, verified)")
    fig.savefig(out, dpi=80, bbox_inches="tight")
    plt.close(fig)
    print(f"render: wrote {out}")
    return 0
