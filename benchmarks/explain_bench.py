"""Time the explanation of unsatisfiable plans on the robot-size benchmark maps.

Each map (benchmarks/maps/) is planned with every task it stores, for a robot larger than the
map was made for, so that slots and aisles close or passages become too narrow. The office
floor and the maze are left out: the office's start is within 0.5 m of a wall, so no robot
large enough to close its 1.2 m doors fits, and the maze keeps every task solvable at 0.6 m,
the largest radius (in 0.05 m steps) that its start allows. The table gives per map the number
of tasks, how many came back ``unsatisfiable``, their causes, and the explanation's time
(``result.timings["explain_s"]``: median and largest) against the largest whole call.

    PYTHONPATH=python .venv/bin/python benchmarks/explain_bench.py
    PYTHONPATH=python .venv/bin/python benchmarks/explain_bench.py --maps slots warehouse --json out.json
"""

from __future__ import annotations

import argparse
import json
import statistics
import warnings
from collections import Counter
from pathlib import Path

import ltlplan

ROOT = Path(__file__).resolve().parents[1]
MAPS_DIR = ROOT / "benchmarks" / "maps"
# Map -> the robot radius it is planned with here (the map's own radius is smaller).
RADII = {
    "slots": 0.15,
    "warehouse": 0.65,
    "random2000": 0.5,
    "random10000": 0.4,
}


def run(name: str, radius: float) -> dict:
    data = json.loads((MAPS_DIR / f"{name}.json").read_text())
    data["robot_radius"] = radius
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = ltlplan.Map.from_dict(data)
        rows = []
        for task_name, task in sorted(m.tasks.items()):
            r = ltlplan.plan(m, task["ltl"])
            rows.append(
                {
                    "task": task_name,
                    "status": r.status.value,
                    "cause": r.explanation.cause if r.explanation else None,
                    "region": r.explanation.region if r.explanation else None,
                    "explain_s": r.timings.get("explain_s", 0.0),
                    "total_s": r.timings["total_s"],
                    "cells": r.decomposition.num_cells,
                }
            )
    return {"map": name, "robot_radius": radius, "rows": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", nargs="+", default=list(RADII), choices=list(RADII))
    ap.add_argument("--json", type=Path, help="write the per-task rows here")
    args = ap.parse_args()
    out = []
    print(
        "| map | radius (m) | cells | tasks | unsatisfiable | causes | explain_s median / max | total_s max |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name in args.maps:
        res = run(name, RADII[name])
        out.append(res)
        rows = res["rows"]
        unsat = [r for r in rows if r["status"] == "unsatisfiable"]
        causes = Counter(r["cause"] for r in unsat)
        times = [r["explain_s"] for r in unsat] or [0.0]
        total = max(r["total_s"] for r in rows)
        print(
            f"| {name} | {RADII[name]:g} | {rows[0]['cells']} | {len(rows)} | {len(unsat)} | "
            + ", ".join(f"{c} {k}" for c, k in sorted(causes.items()))
            + f" | {statistics.median(times):.3f} / {max(times):.3f} | {total:.3f} |"
        )
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
