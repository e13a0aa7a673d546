"""Whole-task path length against the task's optimum, by map, task and planner.

Usage::

    python benchmarks/task_optimum.py [--seeds 10] [--maps paper office_small] [--spacing 0]
        [--before /path/to/other/python] [--json out.json]

For every map and task (the paper's map: its two tasks; a map of ``benchmarks/maps``: the tasks
given with ``--tasks``, default ``sequence`` and ``after_avoid`` where the map has them) and every
planner (``rrt``, ``rrtconnect``, ``prm``, ``rrtstar``, ``prmstar``, ``ompl:RRTConnect`` when the
core has OMPL, ``channel``: the route-channel path alone, before any
shortening (the sampler gets one iteration, so every stage takes its channel path), and
``channel+shorten``: the same path shortened), it plans with default options for each seed and
prints the median and the worst of length / optimum. The optimum is
``ltlplan._core.task_optimum`` (visibility graph x DFA), a certified interval [lower, upper]; the
ratios divide by ``lower``, so they are upper bounds on the true ratios.

``--before DIR`` also plans with the ``ltlplan`` package found in DIR (e.g. a released version,
``/work/main/python``), in a subprocess, and prints its ratios next to these ("before" and
"after"); the optimum is always this core's.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
PLANNERS = ["rrt", "rrtconnect", "prm", "rrtstar", "prmstar", "ompl:RRTConnect", "channel", "channel+shorten"]


def map_path(name: str) -> Path:
    if name == "paper":
        return ROOT / "examples" / "paper.json"
    p = Path(name)
    return p if p.suffix == ".json" else ROOT / "benchmarks" / "maps" / f"{name}.json"


def tasks_of(name: str, data: dict[str, Any], wanted: list[str]) -> dict[str, str]:
    tasks = data.get("tasks", {})
    keys = list(tasks) if name == "paper" else [k for k in wanted if k in tasks]
    return {k: tasks[k]["ltl"] for k in keys}


def lengths(maps: list[str], wanted: list[str], seeds: int) -> dict[str, Any]:
    """Path lengths per map, task, planner: {map: {task: {planner: [length per seed]}}}."""
    import numpy as np

    import ltlplan
    from ltlplan import _core

    out: dict[str, Any] = {}
    for name in maps:
        path = map_path(name)
        data = json.loads(path.read_text())
        m = ltlplan.Map.from_json(path)
        out[name] = {}
        for key, ltl in tasks_of(name, data, wanted).items():
            row: dict[str, list[float]] = {}
            for planner in PLANNERS:
                if planner.startswith("ompl:") and not _core.has_ompl():
                    continue
                row[planner] = []
                for seed in range(1, seeds + 1):
                    if planner.startswith("channel"):
                        # The sampler gets one iteration, so every stage takes its channel path.
                        res = ltlplan.plan(
                            m, ltl, planner="rrt", seed=seed, max_iterations=1, shorten=planner != "channel"
                        )
                        if any(s.source != "channel" for s in res.stages):
                            res = None
                    else:
                        res = ltlplan.plan(m, ltl, planner=planner, seed=seed)
                    if res is None or str(res.status) != "solved":
                        row[planner].append(float("nan"))
                        continue
                    p = np.asarray(res.path, dtype=float)
                    row[planner].append(float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()))
            out[name][key] = row
    return out


def optimum(name: str, ltl: str, spacing: float) -> dict[str, Any]:
    import ltlplan
    from ltlplan import _core
    from ltlplan.plan import resolve_task

    m = ltlplan.Map.from_json(map_path(name))
    d = m.decompose()
    dfa, _ = resolve_task(ltl, m, d)
    return _core.task_optimum(m.core, dfa, spacing=spacing)


def stats(values: list[float], opt: float) -> tuple[str, str]:
    good = [v / opt for v in values if v == v]
    if len(good) < len(values) or not good:
        fails = len(values) - len(good)
        if not good:
            return "-", f"{fails} unsolved"
        return f"{statistics.median(good):.4f}", f"{max(good):.4f} ({fails} unsolved)"
    return f"{statistics.median(good):.4f}", f"{max(good):.4f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--maps", nargs="+", default=["paper"])
    ap.add_argument("--tasks", nargs="+", default=["sequence", "after_avoid"])
    ap.add_argument("--spacing", type=float, default=0.0, help="oracle: edge point spacing (m; 0: automatic)")
    ap.add_argument("--before", type=Path, help="also plan with the ltlplan package in this directory")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--lengths-only", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.lengths_only:
        print(json.dumps(lengths(args.maps, args.tasks, args.seeds)))
        return
    after = lengths(args.maps, args.tasks, args.seeds)
    before = None
    if args.before is not None:
        env = dict(os.environ, PYTHONPATH=str(args.before))
        cmd = [sys.executable, __file__, "--lengths-only", "--seeds", str(args.seeds), "--maps", *args.maps]
        cmd += ["--tasks", *args.tasks]
        before = json.loads(subprocess.run(cmd, env=env, check=True, capture_output=True, text=True).stdout)
    report: dict[str, Any] = {"seeds": args.seeds, "maps": {}}
    for name, tasks in after.items():
        report["maps"][name] = {}
        for key, row in tasks.items():
            data = json.loads(map_path(name).read_text())
            opt = optimum(name, tasks_of(name, data, args.tasks)[key], args.spacing)
            if not opt["found"]:
                print(f"{name} / {key}: no optimum ({opt['message']})")
                continue
            lo, hi = opt["lower"], opt["upper"]
            print(
                f"\n{name} / {key}: optimum in [{lo:.4f}, {hi:.4f}] m (spacing {opt['spacing']:.4g} m, "
                f"{opt['vertices']} points, {opt['time_s']:.2f} s); length / {lo:.4f}, {args.seeds} seeds"
            )
            head = "| planner | median | worst |" + (" median before | worst before |" if before else "")
            print(head)
            print("|" + "---|" * (head.count("|") - 1))
            report["maps"][name][key] = {"lower": lo, "upper": hi, "after": row}
            for planner, values in row.items():
                med, worst = stats(values, lo)
                line = f"| {planner} | {med} | {worst} |"
                if before:
                    bv = before.get(name, {}).get(key, {}).get(planner)
                    if bv is None:
                        line += " - | - |"
                    else:
                        bm, bw = stats(bv, lo)
                        line += f" {bm} | {bw} |"
                        report["maps"][name][key].setdefault("before", {})[planner] = bv
                print(line)
    if args.json:
        args.json.write_text(json.dumps(report, indent=1) + "\n")


if __name__ == "__main__":
    main()
