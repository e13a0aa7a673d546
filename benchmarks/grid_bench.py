"""Grid maps at scale: reading an occupancy grid into obstacle rectangles, decomposing it and
planning on it, for square office floors of N x N pixels at 5 cm (benchmarks/grid_maps.py).

Each size runs in its own process so that the peak memory (max RSS) is that size's alone.

    python benchmarks/grid_bench.py --sizes 500 1000 2000 4000 --planners rrt prm
    python benchmarks/grid_bench.py --noise 1e-3 --rough 0.3     # SLAM-like: specks, ragged walls
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _grid_maps():
    spec = importlib.util.spec_from_file_location("grid_maps", HERE / "grid_maps.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _status_mb(key: str) -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1]) / 1024
    return float("nan")


def _reset_peak() -> float:
    """Reset the process's peak RSS (Linux: /proc/self/clear_refs) to the current RSS; returns it (MB)."""
    with contextlib.suppress(OSError):
        Path("/proc/self/clear_refs").write_text("5")
    return _status_mb("VmRSS")


def _peak() -> float:
    """Peak RSS since the last reset (MB); falls back to getrusage's lifetime peak."""
    v = _status_mb("VmHWM")
    return v if v == v else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def one(size: int, planners: list[str], seed: int, verify: bool, noise: float, rough: float) -> dict:
    import numpy as np

    import ltlplan

    gm = _grid_maps()
    image, keys = gm.office(size, size, 0.05, room_m=4.0, seed=seed, noise=noise, rough=rough)
    occ = np.where(image == gm.OCCUPIED, 100, np.where(image == gm.FREE, 0, -1)).astype(np.int8)
    occ = np.flipud(occ)
    del image
    rss0 = _reset_peak()
    t = time.perf_counter()
    m = ltlplan.Map.from_grid(occ, resolution=0.05, **keys)
    read_s = time.perf_counter() - t
    t = time.perf_counter()
    d = m.decompose(max_cells=0)
    dec_s = time.perf_counter() - t
    rss1 = _peak()
    row = {
        "pixels": f"{size}x{size}",
        "metres": size * 0.05,
        "obstacles": len(m.obstacles),
        "read_s": read_s,
        "decompose_s": dec_s,
        "cells": d.num_cells,
        "edges": len(d.edges),
        "rss_before_mb": rss0,
        "peak_rss_mb": rss1,
        "peak_added_mb": rss1 - rss0,
        "plans": {},
    }
    task = keys["tasks"]["patrol"]["ltl"]
    for p in planners:
        t = time.perf_counter()
        res = ltlplan.plan(m, task, planner=p, seed=seed, verify=verify, max_cells=0)
        wall = time.perf_counter() - t
        row["plans"][p] = {
            "status": res.status.value,
            "wall_s": wall,
            "product_search_s": res.timings.get("product_search_s"),
            "low_level_s": res.timings.get("low_level_s"),
            "length_m": res.path_length,
            "verified": None if res.tracking is None else bool(res.tracking.passed),
        }
    row["peak_rss_after_planning_mb"] = _peak()
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[500, 1000, 2000])
    ap.add_argument("--planners", nargs="*", default=["rrt"])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--verify", action="store_true", help="drive each path with the tracker and verify it")
    ap.add_argument(
        "--noise", type=float, default=2e-4, help="share of pixels that are single occupied specks"
    )
    ap.add_argument("--rough", type=float, default=0.0, help="probability of a ragged pixel beside a wall")
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--json", help="write the rows to this file")
    a = ap.parse_args()
    if a.one is not None:
        print(json.dumps(one(a.one, a.planners, a.seed, a.verify, a.noise, a.rough)))
        return
    rows = []
    for n in a.sizes:
        cmd = [
            sys.executable,
            __file__,
            "--one",
            str(n),
            "--seed",
            str(a.seed),
            "--noise",
            str(a.noise),
            "--rough",
            str(a.rough),
            "--planners",
            *a.planners,
        ]
        if a.verify:
            cmd.append("--verify")
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        rows.append(json.loads(out.strip().splitlines()[-1]))
        r = rows[-1]
        plans = ", ".join(
            f"{p} {v['status']} {v['wall_s']:.2f} s"
            + ("" if v["verified"] is None else f" verified={v['verified']}")
            for p, v in r["plans"].items()
        )
        print(
            f"{r['pixels']:>10} ({r['metres']:.0f} m): {r['obstacles']} obstacle rects, "
            f"read {r['read_s']:.3f} s, "
            f"decompose {r['decompose_s']:.3f} s, {r['cells']} cells, {r['edges']} edges, "
            f"peak RSS {r['peak_rss_mb']:.0f} MB (+{r['peak_added_mb']:.0f} MB over "
            f"{r['rss_before_mb']:.0f} MB before reading); {plans}; "
            f"peak RSS after planning {r['peak_rss_after_planning_mb']:.0f} MB",
            flush=True,
        )
    if a.json:
        Path(a.json).write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
