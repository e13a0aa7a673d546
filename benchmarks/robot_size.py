"""Plan and drive every task of the robot-size benchmark maps with every planner, and verify.

Maps (benchmarks/maps/, written by benchmarks/make_maps.py): an office floor (20 x 12 m,
robot radius 0.3 m, 1.2 m doors, furniture, a wet floor across half the corridor), a
warehouse floor (radius 0.35 m, 1.2 m aisles, 1.0 and 1.4 m doors, no-go zones), two walls
with 0.2 m slots for a point robot, a maze for a robot of radius 0.25 m, 2,000 and 10,000
random rectangles. Each map carries one task of every kind (visit, sequence, coverage, choice,
reach-avoid, avoid-until, future avoidance, avoidance after a visit, patrol, response,
counting).

For every map x task x planner x seed, ``ltlplan.plan(map, task, planner=..., seed=...,
verify=True)`` runs with the default options (the planners take turns per seed; each task is
planned once untimed before its runs, so that the DFA translation and the decomposition, cached
per task, are paid by no planner's run; ``bench_common.run_all``), and the table gives per map
and planner:

* planned: plans that came back ``solved``;
* verified: solved plans whose driven trajectory passed verification (``result.tracking``);
* first solution: median of decomposition + DFA + product search + every stage's
  ``first_solution_s`` (solved plans), in ms (since the route-channel path's construction
  counts in ``first_solution_s``, the stages' channel paths are included; before, they were
  not);
* length: median planned path length (m);
* clearance: the smallest distance from the robot's disc to an obstacle or the workspace
  boundary along the driven trajectory (exact segment-to-rectangle distances, measured here
  with ``ltlplan/control/clearance.py`` of this tree, so every version of the planner is
  measured by the same code): the median over the runs and the worst run;
* failures, grouped by reason (numbers and names replaced by ``#``), with the number of runs
  that had each (a run can fail verification for several reasons at once).

    PYTHONPATH=python .venv/bin/python benchmarks/robot_size.py --seeds 10
    PYTHONPATH=python .venv/bin/python benchmarks/robot_size.py --seeds 2 --maps office slots \\
        --planners rrt rrtconnect --json out.json
"""

from __future__ import annotations

import importlib.util
import re
import statistics
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
from bench_common import (
    PLANNERS,
    REFERENCE,
    ROOT,
    by_map_and_planner,
    check_planners,
    first_solution_s,
    fmt_ms,
    parse_run_options,
    report_runs,
    run_all,
    run_parser,
)

import ltlplan
from ltlplan import _core


def _clearance_module():
    """This tree's clearance code, loaded from its file (not from the ltlplan on the path)."""
    path = ROOT / "python" / "ltlplan" / "control" / "clearance.py"
    spec = importlib.util.spec_from_file_location("_robot_size_clearance", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


clearance = _clearance_module()


def default_planners() -> list[str]:
    out = list(PLANNERS)
    if _core.has_ompl():
        out.append(REFERENCE)
    return out


def driven_clearance(traj: np.ndarray, index, bounds, radius: float) -> float:
    """Smallest distance from the robot's disc to an obstacle or the boundary along ``traj``."""
    xy = np.asarray(traj, dtype=float)[:, :2]
    if len(xy) > 1:
        keep = np.r_[True, np.any(np.diff(xy, axis=0) != 0.0, axis=1)]
        xy = xy[keep]
    near = index.nearest(xy, reach=max(1.0, 4.0 * radius))
    a = xy[:-1] if len(xy) > 1 else xy
    b = xy[1:] if len(xy) > 1 else xy
    wall = clearance.boundary_distance(a, b, bounds)
    return float(min(near.distance.min(), wall.min()) - radius)


def reason_key(text: str) -> str:
    """A failure message without its numbers and details, for grouping."""
    t = re.sub(r"\(.*?\)", "", text)
    t = re.sub(r"'[^']*'", "'#'", t)
    t = re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", t)
    for cut in (" at t=", " at #", ";", " near "):
        if cut in t:
            t = t[: t.index(cut)]
    t = re.sub(r"\s+", " ", t).strip(" .:")
    return t[:90]


#: Shorter names of the common reasons, for the table (the JSON keeps every message).
SHORT = [
    (
        r"^low_level_failure: stage # : no path found within max_iterations=#.*",
        "no path within max_iterations",
    ),
    (r"^timeout: .*time budget ran out.*", "timeout_s ran out"),
    (r"^the trajectory leaves the free cells.*", "leaves the free cells"),
    (r"^task: the label trace is undefined.*", "label trace undefined"),
    (r"^collision: the robot touches obstacle.*", "collision with an obstacle"),
    (r"^collision: the robot touches the workspace boundary.*", "collision with the boundary"),
    (r"^task violated: entering (cell #|a point outside the cells, by an obstacle corner) ", "enters "),
]


def short_reason(key: str) -> str:
    for pattern, repl in SHORT:
        key = re.sub(pattern, repl, key)
    return key


def run_one(m, index, task: str, planner: str, seed: int) -> dict:
    row: dict = {"planner": planner, "seed": seed}
    t0 = time.perf_counter()
    try:
        res = ltlplan.plan(m, task, planner=planner, seed=seed, verify=True)
    except (ValueError, RuntimeError) as e:  # a planner that refuses the input
        row.update(status="error", message=str(e), solved=False, verified=False, failures=[f"error: {e}"])
        row["wall_s"] = time.perf_counter() - t0
        return row
    row["wall_s"] = time.perf_counter() - t0
    row["status"] = str(res.status)
    row["message"] = res.message
    row["solved"] = res.solved
    row["timings"] = dict(res.timings)
    if not res.solved:
        row.update(verified=False, failures=[f"{res.status}: {res.message}"])
        return row
    rep = res.tracking
    row["first_solution_s"] = first_solution_s(res)
    row["path_length"] = res.path_length
    row["verified"] = bool(rep.passed)
    row["failures"] = list(rep.failures)
    radius = float(rep.robot_radius)
    row["min_clearance"] = driven_clearance(rep.trajectory, index, tuple(m.workspace), radius)
    row["planned_min_clearance"] = driven_clearance(np.asarray(res.path), index, tuple(m.workspace), radius)
    if hasattr(rep, "min_obstacle_distance"):
        row["report_min_obstacle_distance"] = rep.min_obstacle_distance
    return row


def table(rows: list[dict]) -> str:
    by = by_map_and_planner(rows)
    out = [
        "| map | planner | runs | planned | verified | first solution, median ms | length, median m "
        "| driven clearance, median / worst m | failures (runs) |",
        "|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for (mp, pl), rs in by.items():
        solved = [r for r in rs if r["solved"]]
        ver = [r for r in rs if r["verified"]]
        fs = [r["first_solution_s"] for r in solved]
        ln = [r["path_length"] for r in solved]
        cl = [r["min_clearance"] for r in solved]
        reasons: Counter[str] = Counter()
        for r in rs:
            if not r["verified"]:
                for f in r["failures"]:
                    reasons[short_reason(reason_key(f))] += 1
        rtext = "; ".join(f"{k} ({n})" for k, n in reasons.most_common(4))
        if len(reasons) > 4:
            rtext += f"; {len(reasons) - 4} more"
        cl_text = f"{statistics.median(cl):.3f} / {min(cl):.3f}" if cl else "-"
        out.append(
            f"| {mp} | {pl} | {len(rs)} | {len(solved)} | {len(ver)} | {fmt_ms(fs)} | "
            f"{statistics.median(ln):.2f} | {cl_text} | {rtext or '-'} |"
            if ln
            else f"| {mp} | {pl} | {len(rs)} | 0 | 0 | - | - | - | {rtext or '-'} |"
        )
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = run_parser(__doc__, "default: the five built-in ones and ompl:RRTConnect with OMPL")
    args = parse_run_options(ap, argv, table)
    if args is None:
        return 0
    planners = args.planners or default_planners()
    check_planners(planners)
    t_start = time.perf_counter()
    print(
        f"ltlplan from {Path(ltlplan.__file__).parent}; planners {' '.join(planners)}; "
        f"seeds {args.first_seed}..{args.first_seed + args.seeds - 1}",
        file=sys.stderr,
    )
    indices: dict[int, tuple] = {}  # id(map) -> (map, index): the map kept alive with its key

    def prepare(m, _ltl, _warm):  # the obstacle index for the driven clearance, per map
        if id(m) not in indices:
            rects = np.array([o.rect for o in m.obstacles], dtype=float).reshape(-1, 4)
            indices[id(m)] = (m, clearance.RectDistance(rects))
        return indices[id(m)][1]

    rows = run_all(ap, args, planners, run_one, prepare)
    report_runs(rows, args, table)
    print(f"\n{len(rows)} runs in {time.perf_counter() - t_start:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
