"""Polygon maps: reading (validation, orientation, the exact rectangle cover) and decomposing maps
whose obstacle and region are rectilinear polygons of N vertices each, and planning on them.

Each map has one polygon obstacle (a random x-monotone skyline of N vertices, notches on both
sides) in the lower half of a 100 m x 50 m workspace and one polygon region of N vertices in the
upper half; the robot (radius 0.05 m) plans "F r" from the lower-left corner.

    python benchmarks/polygon_bench.py --vertices 10 100 500 1000 2000 --seeds 3
    python benchmarks/polygon_bench.py --vertices 10 --seeds 1 --combs 500 2500 4999   # worst cases
    python benchmarks/polygon_bench.py --vertices --slanted 10 100 1000 --resolutions 0.2 0.05 0.01
    python benchmarks/polygon_bench.py --vertices --slanted 10 --resolutions 0.05 0.01 --seeds 1 --clearance_work

Slanted polygons (``--slanted N ...``): a random star-shaped polygon of N vertices (every edge
slanted) as the obstacle and another as the region, covered at each ``--resolutions`` value
(``polygon_resolution``, m), and the slanted example map (examples/slanted) at each resolution
with its task ``tour``. ``--clearance_work`` counts instead, per cell of the star maps, the grown
obstacle rectangles within reach of the planners' per-cell clearance (robot radius + 2 x
clearance / 0.5, default clearance 0.1 m), by brute force: that computation costs about k^2 for a
cell with k of them.
"""

from __future__ import annotations

import argparse
import json
import math
import random
import statistics
import time
from pathlib import Path

import numpy as np

import ltlplan


def skyline(rng: random.Random, vertices: int, box: tuple[float, float, float, float]) -> list[list[float]]:
    """A simple rectilinear polygon of about `vertices` vertices (counter-clockwise): columns
    with random floors and ceilings, each overlapping its neighbour's span."""
    x0, y0, x1, y1 = box
    cols = max(1, vertices // 4)
    xs = [
        x0 + (x1 - x0) * (i + (0.8 * (rng.random() - 0.5) if 0 < i < cols else 0.0)) / cols
        for i in range(cols + 1)
    ]
    h = y1 - y0
    lo: list[float] = []
    hi: list[float] = []
    for i in range(cols):
        b = y0 + 0.45 * h * rng.random()
        t = y1 - 0.45 * h * rng.random()
        if i:
            b = min(b, hi[-1] - 0.01 * h)
            t = max(t, lo[-1] + 0.01 * h)
        lo.append(b)
        hi.append(t)
    v = [p for i in range(cols) for p in ([xs[i], lo[i]], [xs[i + 1], lo[i]])]
    v += [p for i in reversed(range(cols)) for p in ([xs[i + 1], hi[i]], [xs[i], hi[i]])]
    out: list[list[float]] = []
    for p in v:
        if not out or out[-1] != p:
            out.append(p)
    if out[0] == out[-1]:
        out.pop()
    return out


def polygon_map(vertices: int, seed: int) -> dict:
    rng = random.Random(seed)
    return {
        "schema_version": 1,
        "name": f"polygon_{vertices}",
        "workspace": {"rect": [0, 0, 100, 50]},
        "start": [1, 1],
        "robot_radius": 0.05,
        "obstacles": [{"name": "wall", "polygon": skyline(rng, vertices, (5, 5, 95, 22))}],
        "regions": [{"name": "r", "polygon": skyline(rng, vertices, (5, 27, 95, 45))}],
    }


def comb(teeth: int, distinct: bool) -> list[list[float]]:
    """A comb of `teeth` long horizontal teeth on a vertical spine (4 teeth + 2 vertices): the
    worst case of a pairwise self-intersection test (every tooth overlaps every other in x);
    with `distinct` lengths also of the rectangle cover's sweep (every slab crossed by many)."""
    s = 0.009
    v = [[0.0, 0.0]]
    for k in range(teeth):
        length = 2 + (k * 7919 % teeth) * (90.0 / teeth) if distinct else 90.0
        v += [[length, 2 * k * s], [length, (2 * k + 1) * s], [1.0, (2 * k + 1) * s], [1.0, (2 * k + 2) * s]]
    v.append([0.0, 2 * teeth * s])
    return v


def star(rng: random.Random, vertices: int, centre: tuple[float, float], radius: float) -> list[list[float]]:
    """A random star-shaped polygon (simple: vertices sorted by angle around the centre)."""
    out = []
    for k in range(vertices):
        a = 2 * math.pi * (k + 0.7 * rng.random()) / vertices
        r = radius * (0.35 + 0.65 * rng.random())
        out.append([centre[0] + r * math.cos(a), centre[1] + r * math.sin(a)])
    return out


def slanted_map(vertices: int, seed: int, resolution: float) -> dict:
    rng = random.Random(seed)
    return {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, 100, 50]},
        "start": [1, 1],
        "robot_radius": 0.05,
        "polygon_resolution": resolution,
        "obstacles": [{"name": "wall", "polygon": star(rng, vertices, (30, 25), 20)}],
        "regions": [{"name": "r", "polygon": star(rng, vertices, (75, 25), 20)}],
    }


Row = tuple[int, int, float, float, int, float, bool]


def run_slanted(data: dict, task: str, planner: str, seed: int) -> Row:
    """Read, decompose and plan one map: obstacle rectangles, rectangles of the first region,
    read ms, decompose ms, cells, plan ms, solved."""
    t = time.perf_counter()
    m = ltlplan.Map.from_dict(data)
    t1 = time.perf_counter()
    d = m.decompose()
    t2 = time.perf_counter()
    res = ltlplan.plan(m, task, planner=planner, seed=seed)
    t3 = time.perf_counter()
    region = len(m.regions[0].pieces) if m.regions else 0
    ms = (1e3 * (t1 - t), 1e3 * (t2 - t1), 1e3 * (t3 - t2))
    return len(m.obstacles), region, ms[0], ms[1], d.num_cells, ms[2], bool(res.solved)


def slanted(args: argparse.Namespace) -> None:
    print()
    print(
        "| slanted star vertices | polygon_resolution m | obstacle rectangles | region rectangles (outer) "
        "| read ms | decompose ms | cells | plan ms | solved |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    med = statistics.median
    for n in args.slanted:
        for h in args.resolutions:
            rows = [run_slanted(slanted_map(n, s, h), "F r", args.planner, s) for s in range(args.seeds)]
            c = list(zip(*rows))
            print(
                f"| {n} | {h:g} | {int(med(c[0]))} | {int(med(c[1]))} | {med(c[2]):.2f} | {med(c[3]):.2f} "
                f"| {int(med(c[4]))} | {med(c[5]):.1f} | {sum(c[6])}/{args.seeds} |"
            )
    example = Path(__file__).resolve().parents[1] / "examples" / "slanted" / "slanted.json"
    base = json.loads(example.read_text())
    print()
    print(
        "| examples/slanted, polygon_resolution m | obstacle rectangles | read ms | decompose ms | cells "
        "| plan ms (tour) | solved |"
    )
    print("|---|---|---|---|---|---|---|")
    for h in args.resolutions:
        r = run_slanted(dict(base, polygon_resolution=h), base["tasks"]["tour"]["ltl"], args.planner, 1)
        print(f"| {h:g} | {r[0]} | {r[2]:.2f} | {r[3]:.2f} | {r[4]} | {r[5]:.1f} | {int(r[6])}/1 |")


def clearance_work(args: argparse.Namespace, clearance: float = 0.1, share: float = 0.5) -> None:
    """Per cell, the grown obstacle rectangles within reach of the per-cell clearance (brute force)."""
    print()
    print("| slanted star vertices | polygon_resolution m | cells | rectangles within reach, mean / max per cell "
          "| sum of k | sum of k^2 |")
    print("|---|---|---|---|---|---|")
    for n in args.slanted:
        for h in args.resolutions:
            data = slanted_map(n, 0, h)
            m = ltlplan.Map.from_dict(data)
            cells = np.asarray(m.decompose().rects, dtype=float)
            r = float(data["robot_radius"])
            reach = r + 2.0 * clearance / share
            grown = np.asarray([list(o.rect) for o in m.obstacles], dtype=float) + np.array([-r, -r, r, r])
            k = np.zeros(len(cells), dtype=np.int64)
            for i in range(0, len(cells), 1000):
                b = cells[i : i + 1000]
                near = (
                    (grown[None, :, 0] < b[:, None, 2] + reach)
                    & (grown[None, :, 2] > b[:, None, 0] - reach)
                    & (grown[None, :, 1] < b[:, None, 3] + reach)
                    & (grown[None, :, 3] > b[:, None, 1] - reach)
                )
                k[i : i + 1000] = near.sum(axis=1)
            print(
                f"| {n} | {h:g} | {len(cells)} | {k.mean():.1f} / {k.max()} | {int(k.sum()):,} "
                f"| {int((k.astype(float) ** 2).sum()):,} |"
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vertices", type=int, nargs="*", default=[10, 50, 100, 500, 1000, 2000])
    ap.add_argument("--slanted", type=int, nargs="*", default=[], help="star polygons of these many vertices")
    ap.add_argument(
        "--resolutions", type=float, nargs="+", default=[0.2, 0.05, 0.01], help="polygon_resolution (m)"
    )
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--planner", default="rrtconnect")
    ap.add_argument("--combs", type=int, nargs="*", default=[], help="also read combs of these many teeth")
    ap.add_argument(
        "--clearance_work", action="store_true", help="count the rectangles within reach of each cell's clearance"
    )
    args = ap.parse_args()
    if args.clearance_work:
        clearance_work(args)
        return
    if args.slanted:
        slanted(args)
    if not args.vertices:
        return
    print(
        "| vertices (obstacle, region) | obstacle rectangles | region rectangles | read ms | decompose ms "
        "| cells | plan ms | solved |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for n in args.vertices:
        read, dec, plan_t, cells, solved = [], [], [], [], 0
        counts = (0, 0, 0, 0)
        for seed in range(args.seeds):
            data = polygon_map(n, seed)
            t = time.perf_counter()
            m = ltlplan.Map.from_dict(data)
            read.append(time.perf_counter() - t)
            t = time.perf_counter()
            d = m.decompose()
            dec.append(time.perf_counter() - t)
            cells.append(d.num_cells)
            t = time.perf_counter()
            res = ltlplan.plan(m, "F r", planner=args.planner, seed=seed)
            plan_t.append(time.perf_counter() - t)
            solved += bool(res.solved)
            counts = (
                len(data["obstacles"][0]["polygon"]),
                len(data["regions"][0]["polygon"]),
                len(m.obstacles),
                len(m.region("r").pieces),
            )
        med = statistics.median
        print(
            f"| {counts[0]}, {counts[1]} | {counts[2]} | {counts[3]} | {1e3 * med(read):.2f} "
            f"| {1e3 * med(dec):.2f} | {int(med(cells))} | {1e3 * med(plan_t):.1f} | {solved}/{args.seeds} |"
        )

    if args.combs:
        print()
        print("| comb | vertices | rectangles | read ms |")
        print("|---|---|---|---|")
    for teeth in args.combs:
        for distinct in (False, True):
            data = {
                "schema_version": 1,
                "workspace": {"rect": [-1, -1, 100, 100]},
                "start": [99, 99],
                "obstacles": [{"name": "comb", "polygon": comb(teeth, distinct)}],
            }
            t = time.perf_counter()
            m = ltlplan.Map.from_dict(data)
            ms = 1e3 * (time.perf_counter() - t)
            kind = "teeth of distinct lengths" if distinct else "equal teeth"
            print(
                f"| {teeth} {kind} | {len(data['obstacles'][0]['polygon'])} | {len(m.obstacles)} | {ms:.1f} |"
            )


if __name__ == "__main__":
    main()
