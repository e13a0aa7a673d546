"""Plan on maps made by real ROS mapping pipelines, with every planner, and verify each plan by
driving it with the tracker. Expects a directory with the nav2 maps ``depot.yaml``,
``depot_keepout.yaml`` (the depot with its keepout zones painted occupied, a nav2 keepout
filter mask) and ``tb3_sandbox.yaml`` (a TurtleBot3 SLAM map):

    python benchmarks/ros_maps.py --maps DIR [--seeds 3]

On the plain depot the keepout zones become ``unsafe`` regions (the bounding boxes of the
connected pixel groups the mask adds) and the task says to stay out of them; on the mask itself
they are obstacles.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from collections import deque
from pathlib import Path

import numpy as np
from PIL import Image

import ltlplan


def keepout_regions(plain: Path, mask: Path, resolution: float) -> list[dict]:
    """Bounding boxes (world coordinates) of the 4-connected groups of pixels the mask marks
    occupied (0) and the plain map does not."""
    a = np.array(Image.open(plain))
    b = np.array(Image.open(mask))
    added = np.flipud((b == 0) & (a != 0))
    seen = np.zeros_like(added)
    h, w = added.shape
    out = []
    for r0, c0 in zip(*np.nonzero(added), strict=True):
        if seen[r0, c0]:
            continue
        q = deque([(r0, c0)])
        seen[r0, c0] = True
        rmin = rmax = r0
        cmin = cmax = c0
        n = 0
        while q:
            r, c = q.popleft()
            n += 1
            rmin, rmax, cmin, cmax = min(rmin, r), max(rmax, r), min(cmin, c), max(cmax, c)
            for rr, cc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
                if 0 <= rr < h and 0 <= cc < w and added[rr, cc] and not seen[rr, cc]:
                    seen[rr, cc] = True
                    q.append((rr, cc))
        if n >= 50:  # a zone, not a stray pixel of the painting
            out.append(
                [cmin * resolution, rmin * resolution, (cmax + 1) * resolution, (rmax + 1) * resolution]
            )
    return [
        {"name": f"keepout_{k}", "rect": [round(v, 4) for v in rect], "kind": "unsafe"}
        for k, rect in enumerate(out)
    ]


def cases(maps: Path) -> list[tuple[str, dict, str]]:
    depot_goals = [
        {"name": "dock", "rect": [2.0, 10.0, 4.0, 12.0], "kind": "goal"},
        {"name": "aisle", "rect": [18.5, 9.0, 19.7, 11.0], "kind": "goal"},
        {"name": "bay", "rect": [27.8, 1.0, 29.2, 2.0], "kind": "goal"},
    ]
    keepout = keepout_regions(maps / "depot.pgm", maps / "depot_keepout.pgm", 0.05)
    avoid = " & ".join(f"!{r['name']}" for r in keepout)
    base = {"schema_version": 1, "start": [2.0, 2.0], "robot_radius": 0.25}
    return [
        (
            "depot (keepout zones as unsafe regions)",
            {**base, "grid": str(maps / "depot.yaml"), "regions": depot_goals + keepout},
            f"F dock & F aisle & F bay & G({avoid})",
        ),
        (
            "depot_keepout (zones as obstacles)",
            {**base, "grid": str(maps / "depot_keepout.yaml"), "regions": depot_goals},
            "F dock & F aisle & F bay",
        ),
        (
            "tb3_sandbox (SLAM, unknown outside)",
            {
                "schema_version": 1,
                "grid": str(maps / "tb3_sandbox.yaml"),
                "start": [-1.6, 0.0],
                "robot_radius": 0.105,
                "regions": [
                    {"name": "a", "rect": [0.35, 0.35, 0.75, 0.75], "kind": "goal"},
                    {"name": "b", "rect": [-0.75, -0.75, -0.35, -0.35], "kind": "goal"},
                    {"name": "c", "rect": [1.4, -0.2, 1.8, 0.2], "kind": "goal"},
                ],
            },
            "F(a & F(b & F c))",
        ),
    ]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--maps", type=Path, required=True, help="directory of the ROS map_server maps")
    ap.add_argument("--seeds", type=int, default=1)
    ap.add_argument("--plots", type=Path, help="write a figure per map into this directory")
    a = ap.parse_args()
    failures = 0
    for title, doc, task in cases(a.maps):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "map.json"
            path.write_text(json.dumps(doc))
            t = time.perf_counter()
            m = ltlplan.Map.from_json(path)
            read_s = time.perf_counter() - t
        d = m.decompose()
        print(
            f"{title}: {len(m.obstacles)} obstacle rects (read {read_s * 1e3:.0f} ms), "
            f"{d.num_cells} cells; task {task}"
        )
        for planner in ltlplan.PLANNERS:
            for seed in range(1, a.seeds + 1):
                t = time.perf_counter()
                res = ltlplan.plan(m, task, planner=planner, seed=seed, verify=True)
                wall = time.perf_counter() - t
                ok = res.solved and res.tracking is not None and res.tracking.passed
                failures += not ok
                reason = "" if ok else f" ({res.message or res.tracking.reason})"
                print(
                    f"  {planner:>10} seed {seed}: {res.status.value}, {res.path_length:.1f} m, "
                    f"verified={bool(res.tracking and res.tracking.passed)}, {wall:.2f} s{reason}",
                    flush=True,
                )
        if a.plots is not None:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt

            from ltlplan.plotting import plot_plan

            a.plots.mkdir(parents=True, exist_ok=True)
            fig, ax = plt.subplots(figsize=(9, 6))
            plot_plan(ax, res)
            name = title.split()[0]
            fig.savefig(a.plots / f"{name}.png", dpi=90, bbox_inches="tight")
            plt.close(fig)
    print(f"{failures} plans failed")


if __name__ == "__main__":
    main()
