"""How deep planned paths get into the regions they visit.

For every map x task x planner x seed, ``ltlplan.plan(map, task, planner=..., seed=...)`` runs
with the default options. Its path is sampled densely (at most 5 mm apart) and, for every
stretch of the path with the robot's centre inside a region, the stretch's depth is the
largest distance from the centre to the region's edge along it. A stretch counts as a visit
when the task's DFA changes state where it begins, read with the centre rule (the letter of a
point is the set of regions containing it): these are the entries the task uses. The table
gives per map the number of visits and their depth: median, minimum and the share of visits at
least the robot's radius deep (the robot's disc inside the region).

The measurement is this file alone (geometry and the DFA given by the plan), so every version
of the planner is measured by the same code:

    PYTHONPATH=python .venv/bin/python benchmarks/visit_depth.py --seeds 3
    PYTHONPATH=OLD_TREE/python .venv/bin/python benchmarks/visit_depth.py --seeds 3   # another version
"""

from __future__ import annotations

import argparse
import itertools
import json
import statistics
from pathlib import Path

import numpy as np

import ltlplan

ROOT = Path(__file__).resolve().parents[1]
MAPS_DIR = ROOT / "benchmarks" / "maps"
MAPS = ("office_small", "maze_small", "slots_small")
PLANNERS = ("rrt", "rrtconnect", "prm", "rrtstar", "prmstar")
SPACING = 0.005


def dense(path: np.ndarray, spacing: float = SPACING) -> np.ndarray:
    out = [path[:1]]
    for a, b in itertools.pairwise(path):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing)))
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def visits(path: np.ndarray, regions: list[tuple[str, tuple[float, ...]]], dfa) -> list[tuple[str, float]]:
    """(region, depth) of every stretch inside a region whose entry changes the DFA's state."""
    pts = dense(np.asarray(path, dtype=float))
    inside = {}
    depth = {}
    for name, r in regions:
        dx = np.minimum(pts[:, 0] - r[0], r[2] - pts[:, 0])
        dy = np.minimum(pts[:, 1] - r[1], r[3] - pts[:, 1])
        dep = np.minimum(dx, dy)
        inside[name] = dep > 0.0
        depth[name] = dep
    names = [n for n, _ in regions]
    letters = [tuple(n for n in names if inside[n][i]) for i in range(len(pts))]
    q = int(dfa.initial)
    out = []
    prev: tuple[str, ...] | None = None
    for i, letter in enumerate(letters):
        if letter == prev:
            continue
        q2 = int(dfa.step(q, list(letter)))
        if q2 != q and q2 != dfa.trap:
            for n in letter:
                if prev is not None and n in prev:
                    continue
                j = i
                while j < len(pts) and inside[n][j]:
                    j += 1
                out.append((n, float(depth[n][i:j].max())))
        q = q2
        prev = letter
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=3, help="seeds 0..N-1 (default 3)")
    ap.add_argument("--maps", nargs="+", default=list(MAPS))
    ap.add_argument("--planners", nargs="+", default=list(PLANNERS))
    ap.add_argument("--tasks", nargs="+", default=None, help="task names (default: every task of the map)")
    ap.add_argument("--json", type=Path, default=None, help="write every visit to this file")
    args = ap.parse_args()
    rows = []
    every = []
    print(f"{'map':14} {'radius':>6} {'plans':>5} {'visits':>6} {'median':>7} {'min':>7} {'>= radius':>9}")
    for name in args.maps:
        m = ltlplan.Map.from_json(MAPS_DIR / f"{name}.json")
        regions = [(r.name, tuple(r.rect)) for r in m.regions]
        depths = []
        plans = 0
        for kind in sorted(m.tasks) if args.tasks is None else args.tasks:
            task = m.tasks[kind]["ltl"]
            for planner in args.planners:
                for seed in range(args.seeds):
                    res = ltlplan.plan(m, task, planner=planner, seed=seed)
                    if not res.solved:
                        print(f"  {name} {kind} {planner} seed {seed}: {res.status}")
                        continue
                    plans += 1
                    for region, dep in visits(res.path, regions, res.dfa):
                        depths.append(dep)
                        every.append(
                            {
                                "map": name,
                                "task": kind,
                                "planner": planner,
                                "seed": seed,
                                "region": region,
                                "depth": dep,
                            }
                        )
        rad = m.robot_radius
        share = sum(d >= rad - 1e-9 for d in depths) / len(depths) if depths else float("nan")
        med = statistics.median(depths) if depths else float("nan")
        low = min(depths) if depths else float("nan")
        rows.append((name, rad, plans, len(depths), med, low, share))
        print(f"{name:14} {rad:6.2f} {plans:5d} {len(depths):6d} {med:7.3f} {low:7.3f} {share:9.0%}")
    if args.json is not None:
        args.json.write_text(json.dumps(every, indent=1))


if __name__ == "__main__":
    main()
