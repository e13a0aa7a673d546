"""Polygon maps: reading (validation, orientation, the exact rectangle cover) and decomposing maps
whose obstacle and region are rectilinear polygons of N vertices each, and planning on them.

Each map has one polygon obstacle (a random x-monotone skyline of N vertices, notches on both
sides) in the lower half of a 100 m x 50 m workspace and one polygon region of N vertices in the
upper half; the robot (radius 0.05 m) plans "F r" from the lower-left corner.

    python benchmarks/polygon_bench.py --vertices 10 100 500 1000 2000 --seeds 3
    python benchmarks/polygon_bench.py --vertices 10 --seeds 1 --combs 500 2500 4999   # worst cases
"""

from __future__ import annotations

import argparse
import random
import statistics
import time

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


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vertices", type=int, nargs="+", default=[10, 50, 100, 500, 1000, 2000])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--planner", default="rrtconnect")
    ap.add_argument("--combs", type=int, nargs="*", default=[], help="also read combs of these many teeth")
    args = ap.parse_args()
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
