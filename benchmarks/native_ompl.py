"""ltlplan's planners against native OMPL RRT-Connect in the same process, on the robot-size maps.

The ``ompl:`` backend (built with ``-DLTLPLAN_WITH_OMPL=ON``) runs OMPL's C++ planners on the
project's own stage problems, with the project's exact state and motion checks, so that every
planner of a row group solves the same stages of the same route with the same checker; only the
sampling differs. For every map in ``benchmarks/maps/`` (office, warehouse, slots, maze_robot,
random2000, random10000), every task of the map, every seed and every planner (the planners take
turns per seed), ``ltlplan.plan(map, task, planner=..., seed=...)`` runs with the default options
(no tracking: ``benchmarks/robot_size.py`` drives and verifies the same plans). Before the timed
runs each task is planned once untimed, so that the DFA translation (cached per task) is paid by
no planner's run.

Per whole task:

* first solution: decomposition + DFA + product search + every stage's ``first_solution_s``
  (each stage's clock starts before its route-channel path is built, so every planner pays for
  the channel path; planners that start from it, RRT* and PRM*, have their first solution as soon
  as it is built);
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
  when it already is (for RRT* and PRM*, which start from the route-channel path, that path's
  length), else the stage's whole time when the planner's returned path is (RRT* / PRM*
  improvement), else the stage's time plus the plan's shortening time when the shortened stage
  path is; legs that never get there count as infinitely slow (the median is then "-" when
  more than half do); ``reached`` gives their share.

    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --seeds 10
    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --seeds 3 --maps random10000
    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --seeds 2 --maps office --json out.json
    PYTHONPATH=python .venv/bin/python benchmarks/native_ompl.py --table out.json
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

import ltlplan
from ltlplan import _core

ROOT = Path(__file__).resolve().parents[1]
MAPS_DIR = ROOT / "benchmarks" / "maps"
MAPS = ("office", "warehouse", "slots", "maze_robot", "random2000", "random10000")
PLANNERS = ("rrt", "rrtconnect", "prm", "rrtstar", "prmstar")
REFERENCE = "ompl:RRTConnect"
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
        self.dfa = dfa
        self.labels = [sorted(decomposition.label_names(c)) for c in range(len(decomposition))]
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


def first_solution_s(res, with_channel: bool = True) -> float:
    """Decomposition + DFA + product search + every stage's first solution; without the
    channel path's construction (``with_channel=False``) as earlier versions counted it (they
    have no ``channel_s``: their ``first_solution_s`` leaves it out)."""
    t = res.timings
    pre = t.get("decomposition_s", 0.0) + t.get("dfa_s", 0.0) + t.get("product_search_s", 0.0)
    stages = list(res.stages)
    if with_channel or not stages or not hasattr(stages[0], "channel_s"):
        return pre + sum(float(s.first_solution_s) for s in stages)
    return pre + sum(max(0.0, float(s.first_solution_s) - float(s.channel_s)) for s in stages)


def run_one(m, ltl: str, planner: str, seed: int, optimum: LegOptimum | None) -> dict:
    t0 = time.perf_counter()
    res = ltlplan.plan(m, ltl, planner=planner, seed=seed)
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
    seeded = planner in ("rrtstar", "prmstar")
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


def median_or_dash(v: list[float], scale: float = 1e3) -> str:
    if not v:
        return "-"
    x = statistics.median(v)
    if not math.isfinite(x):
        return "-"
    x *= scale
    return f"{x:.3g}" if x < 1000 else f"{x:,.0f}"


def ratio(a: list[float], b: list[float]) -> str:
    if not a or not b:
        return "-"
    ma, mb = statistics.median(a), statistics.median(b)
    if not (math.isfinite(ma) and math.isfinite(mb)) or mb <= 0.0:
        return "-"
    return f"{ma / mb:.2f}"


def table(rows: list[dict]) -> str:
    by: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in rows:
        by[(r["map"], r["planner"])].append(r)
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
            f"| {mp} | {pl} | {len(rs)} | {len(solved)} | {median_or_dash(fs)} | "
            f"{ratio(fs, [r['first_solution_s'] for r in ref])} | "
            f"{median_or_dash(nc)}, {ratio(nc, ref_nc)} | "
            f"{median_or_dash([r['total_s'] for r in solved])} | "
            f"{statistics.median([r['length'] for r in solved]):.2f} | "
            f"{median_or_dash([leg['first_s'] for leg in legs])} | "
            f"{ratio([leg['first_s'] for leg in legs], [leg['first_s'] for leg in ref_legs])} | "
            f"{median_or_dash(tt)} | {f'{reached}/{len(tt)}' if tt else '-'} |"
            if solved
            else f"| {mp} | {pl} | {len(rs)} | 0 | - | - | - | - | - | - | - | - | - |"
        )
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    ap.add_argument("--maps", nargs="+", default=list(MAPS), help=f"maps (default {' '.join(MAPS)})")
    ap.add_argument("--planners", nargs="+", default=None, help=f"default: {' '.join(PLANNERS)} {REFERENCE}")
    ap.add_argument("--tasks", nargs="+", default=None, help="task names (default: every task of the map)")
    ap.add_argument("--no-optimum", action="store_true", help="skip the leg optima (faster)")
    ap.add_argument("--json", type=Path, default=None, help="write every run to this file")
    ap.add_argument("--table", type=Path, nargs="+", default=None, help="print the table of saved runs")
    args = ap.parse_args(argv)
    if args.table:

        def restore(v):  # the JSON's "inf" / null back to floats
            if v == "inf" or v == "-inf":
                return float(v)
            if isinstance(v, list):
                return [restore(x) for x in v]
            if isinstance(v, dict):
                return {k: math.nan if (x is None and k.endswith("_s")) else restore(x) for k, x in v.items()}
            return v

        print(table([restore(r) for f in args.table for r in json.loads(f.read_text())]))
        return 0
    if args.seeds < 1:
        ap.error("--seeds: must be >= 1")
    if not _core.has_ompl():
        print("this build has no OMPL backend (build with -DLTLPLAN_WITH_OMPL=ON)", file=sys.stderr)
        return 2
    planners = args.planners or [*PLANNERS, REFERENCE]
    if REFERENCE not in planners:
        planners.append(REFERENCE)
    from ltlplan.plan import check_planner

    for p in planners:
        check_planner(p)
    print(f"ltlplan from {Path(ltlplan.__file__).parent}; planners {' '.join(planners)}", file=sys.stderr)
    rows: list[dict] = []
    for name in args.maps:
        path = MAPS_DIR / f"{name}.json"
        if not path.exists():
            ap.error(f"--maps: no map {path}")
        m = ltlplan.Map.from_json(path)
        names = args.tasks or list(m.tasks)
        t_map = time.perf_counter()
        for tn in names:
            if tn not in m.tasks:
                ap.error(f"--tasks: map {name} has no task {tn!r}")
            ltl = m.tasks[tn]["ltl"]
            warm = ltlplan.plan(m, ltl, planner="rrtconnect", seed=0)  # DFA and decomposition cached
            optimum = None if args.no_optimum else LegOptimum(m, warm.decomposition, warm.dfa)
            for seed in range(args.seeds):
                for pl in planners:
                    row = run_one(m, ltl, pl, seed, optimum)
                    row.update(map=name, task=tn)
                    rows.append(row)
        dt = time.perf_counter() - t_map
        print(f"{name}: {len(names)} tasks x {args.seeds} seeds in {dt:.1f} s", file=sys.stderr)
    print(table(rows))
    if args.json is not None:

        def clean(v):
            if isinstance(v, float) and not math.isfinite(v):
                return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
            if isinstance(v, list):
                return [clean(x) for x in v]
            if isinstance(v, dict):
                return {k: clean(x) for k, x in v.items()}
            return v

        args.json.write_text(json.dumps([clean(r) for r in rows], indent=1, default=float))
    return 0


if __name__ == "__main__":
    sys.exit(main())
