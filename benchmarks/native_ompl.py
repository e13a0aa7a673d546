"""ltlplan's planners against native OMPL RRT-Connect in the same process, on the robot-size maps.

The ``ompl:`` backend (built with ``-DLTLPLAN_WITH_OMPL=ON``) runs OMPL's C++ planners on the
project's own stage problems, with the project's exact state and motion checks, so that every
planner of a row group solves the same stages of the same route with the same checker; only the
sampling differs. For every map in ``benchmarks/maps/`` (office, warehouse, slots, maze_robot,
random2000, random10000), every task of the map, every seed and every planner (the planners take
turns per seed), ``ltlplan.plan(map, task, planner=..., seed=...)`` runs with the default options
(no tracking: ``benchmarks/robot_size.py`` drives and verifies the same plans); ``--low_level
sampling`` runs the pure sampling mode instead (no channel path: every planner plans each stage
on its own, so the samplers alone are compared). Before the timed runs each task is planned once
untimed, so that the DFA translation (cached per task) is paid by no planner's run (the run loop,
the options and the table helpers are ``bench_common``'s, shared with ``robot_size.py``).

Per whole task:

* first solution: decomposition + DFA + product search + every stage's ``first_solution_s``
  (each stage's clock starts before its route-channel path is built, so every planner pays for
  the channel path; the project's planners start from it and have their first solution as soon
  as it is built; ``ompl:`` planners plan on their own after it);
* without the channel path: the same, less each stage's ``channel_s``, as earlier versions
  counted it (their ``first_solution_s`` left the channel path's construction out; run against
  such a version, the script reports its numbers in this column and the first);
* total: the whole ``plan`` call's ``total_s`` (sampling, improvement, shortening);
* the table's ratio is the ratio of medians, planner / ``ompl:RRTConnect``, over every task and
  seed of the map, in the same run.

Per leg (stage), against the leg's exact optimum: the shortest path from the stage's start into
its target cell through the cells the stage may use (``_core.shortest_path``: visibility graph +
Dijkstra among the obstacles grown by the robot radius and the cells whose label would change the
stage's DFA state; the soft clearance and one-way zones are left out, so it is a lower bound of
what the stage may drive):

* first: the stage's ``first_solution_s`` (median over legs, ms), and its ratio of medians
  against ``ompl:RRTConnect`` on the same legs (same map, task, seed and stage index);
* t(1.02): the time until the stage's path is within 1.02 x the leg optimum: the first solution
  when it already is (for the project's planners, which start from the route-channel path,
  that path's length), else the stage's whole time when the planner's returned path is (their
  improvement), else the stage's time plus the plan's shortening time when the shortened stage
  path is; legs that never get there count as infinitely slow (the median is then "-" when
  more than half do); ``reached`` gives their share.

    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --seeds 10
    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --seeds 3 --maps random10000
    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --seeds 2 --maps office --json out.json
    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --seeds 3 --low_level sampling --no-optimum
    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --table out.json
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from bench_common import (
    PLANNERS,
    REFERENCE,
    by_map_and_planner,
    check_planners,
    first_solution_s,
    fmt_ms,
    parse_run_options,
    ratio,
    report_runs,
    run_all,
    run_parser,
)

import ltlplan
from ltlplan import _core

TARGET = 1.02


def polyline_length(p) -> float:
    a = np.asarray(p, dtype=float).reshape(-1, 2)
    return float(np.sum(np.linalg.norm(np.diff(a, axis=0), axis=1))) if len(a) > 1 else 0.0


class LegOptimum:
    """Exact shortest path of a stage: from its start into its target cell through its cells."""

    def __init__(self, m: ltlplan.Map, decomposition, dfa) -> None:
        r = m.robot_radius
        x0, y0, x1, y1 = m.workspace
        self.bounds = (x0 + r, y0 + r, x1 - r, y1 - r)
        self.grown = [(o.rect[0] - r, o.rect[1] - r, o.rect[2] + r, o.rect[3] + r) for o in m.obstacles]
        self.d = decomposition
        # The stages' DFA states are those of the automaton planning runs on (the task's DFA over
        # three-valued letters where the map has visit bands), stepped by the cells' visit labels.
        self.dfa = _core.visit_dfa(decomposition, dfa)
        self.labels = [sorted(decomposition.visit_label_names(c)) for c in range(len(decomposition))]
        self.cache: dict = {}

    def __call__(self, stage, start) -> float:
        key = (stage.dfa_state, stage.target_cell, stage.cells[0], float(start[0]), float(start[1]))
        if key not in self.cache:
            q = stage.dfa_state
            free = {stage.cells[0], stage.target_cell}
            blocked = list(self.grown)
            for c in range(len(self.d)):
                if c not in free and self.dfa.step(q, self.labels[c]) != q:
                    blocked.append(tuple(self.d.cell(c).rect))
            goal = tuple(self.d.cell(stage.target_cell).rect)
            res = _core.shortest_path(blocked, self.bounds, (float(start[0]), float(start[1])), goal)
            self.cache[key] = math.nan if res is None else float(res[0])
        return self.cache[key]


def run_one(
    m, ltl: str, planner: str, seed: int, optimum: LegOptimum | None, low_level: str = "channel"
) -> dict:
    t0 = time.perf_counter()
    res = ltlplan.plan(m, ltl, planner=planner, seed=seed, low_level=low_level)
    row: dict = {"planner": planner, "seed": seed, "wall_s": time.perf_counter() - t0}
    row["status"] = str(res.status)
    row["solved"] = res.solved
    if not res.solved:
        row["message"] = res.message
        return row
    row["first_solution_s"] = first_solution_s(res)
    row["first_solution_nochannel_s"] = first_solution_s(res, with_channel=False)
    row["total_s"] = float(res.timings["total_s"])
    row["length"] = res.path_length
    shorten_s = float(res.timings.get("shorten_s", 0.0))
    legs = []
    seeded = not planner.startswith("ompl:")  # the project's planners start from the channel path
    for st in res.stages:
        raw = st.raw_path
        if len(raw) == 0:
            continue
        channel = st.channel_path
        first_len = (
            polyline_length(channel)
            if st.source == "channel" or (seeded and len(channel) > 1)
            else polyline_length(raw)
        )
        leg = {
            "first_s": float(st.first_solution_s),
            "time_s": float(st.time_s),
            "first_length": first_len,
            "raw_length": polyline_length(raw),
            "final_length": polyline_length(st.path),
            "source": st.source,
        }
        if optimum is not None and st.target_cell >= 0:
            opt = optimum(st, raw[0])
            leg["optimum"] = opt
            bound = TARGET * opt + 1e-9
            if not math.isfinite(opt):
                t = math.nan
            elif first_len <= bound:
                t = leg["first_s"]
            elif leg["raw_length"] <= bound:
                t = leg["time_s"]
            elif leg["final_length"] <= bound:
                t = leg["time_s"] + shorten_s
            else:
                t = math.inf
            leg["t_target_s"] = t
        legs.append(leg)
    row["legs"] = legs
    return row


def table(rows: list[dict]) -> str:
    by = by_map_and_planner(rows)
    out = [
        f"| map | planner | runs | solved | first solution, median ms | ratio to {REFERENCE} "
        "| without the channel path: ms, ratio "
        "| total, median ms | length, median m | leg first, median ms | leg ratio "
        f"| leg t({TARGET}), median ms | reached |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for (mp, pl), rs in by.items():
        ref = [r for r in by.get((mp, REFERENCE), []) if r["solved"]]
        solved = [r for r in rs if r["solved"]]
        fs = [r["first_solution_s"] for r in solved]
        nc = [r.get("first_solution_nochannel_s", r["first_solution_s"]) for r in solved]
        ref_nc = [r.get("first_solution_nochannel_s", r["first_solution_s"]) for r in ref]
        legs = [leg for r in solved for leg in r["legs"]]
        ref_legs = [leg for r in ref for leg in r["legs"]]
        tt = [leg["t_target_s"] for leg in legs if "t_target_s" in leg and not math.isnan(leg["t_target_s"])]
        reached = sum(1 for t in tt if math.isfinite(t))
        out.append(
            f"| {mp} | {pl} | {len(rs)} | {len(solved)} | {fmt_ms(fs)} | "
            f"{ratio(fs, [r['first_solution_s'] for r in ref])} | "
            f"{fmt_ms(nc)}, {ratio(nc, ref_nc)} | "
            f"{fmt_ms([r['total_s'] for r in solved])} | "
            f"{statistics.median([r['length'] for r in solved]):.2f} | "
            f"{fmt_ms([leg['first_s'] for leg in legs])} | "
            f"{ratio([leg['first_s'] for leg in legs], [leg['first_s'] for leg in ref_legs])} | "
            f"{fmt_ms(tt)} | {f'{reached}/{len(tt)}' if tt else '-'} |"
            if solved
            else f"| {mp} | {pl} | {len(rs)} | 0 | - | - | - | - | - | - | - | - | - |"
        )
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = run_parser(__doc__, f"default: {' '.join(PLANNERS)} {REFERENCE}")
    ap.add_argument("--no-optimum", action="store_true", help="skip the leg optima (faster)")
    ap.add_argument(
        "--low_level",
        choices=("channel", "sampling"),
        default="channel",
        help="the planners' low level (default channel; sampling: the pure sampling mode, every "
        "planner on its own, a stage it cannot solve fails)",
    )
    args = parse_run_options(ap, argv, table)
    if args is None:
        return 0
    if not _core.has_ompl():
        print("this build has no OMPL backend (build with -DLTLPLAN_WITH_OMPL=ON)", file=sys.stderr)
        return 2
    planners = args.planners or [*PLANNERS, REFERENCE]
    if REFERENCE not in planners:
        planners.append(REFERENCE)
    check_planners(planners)
    print(f"ltlplan from {Path(ltlplan.__file__).parent}; planners {' '.join(planners)}", file=sys.stderr)

    def prepare(m, _ltl, warm):
        return None if args.no_optimum or not warm.solved else LegOptimum(m, warm.decomposition, warm.dfa)

    def run(m, optimum, ltl, planner, seed):
        return run_one(m, ltl, planner, seed, optimum, args.low_level)

    rows = run_all(ap, args, planners, run, prepare)
    report_runs(rows, args, table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
