"""Plan the slanted floor's example task, drive and verify it, and draw the figure (headless).

    python examples/slanted/render.py [OUT.png]

Default output: examples/slanted/slanted.png next to this script.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import ltlplan
from ltlplan.plotting import plot_plan

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else HERE / "slanted.png"
    m = ltlplan.Map.from_json(HERE / "slanted.json")
    task = m.tasks["tour"]["ltl"]
    res = ltlplan.plan(m, task, planner="rrtconnect", seed=1, verify=True)
    if not res.solved or not res.tracking.passed:
        print(f"render: {res.status}: {res.message}", file=sys.stderr)
        return 1
    fig, ax = plt.subplots(figsize=(10, 6.4))
    plot_plan(ax, res, title=f"{task}  (path {res.path_length:.1f} m, verified)")
    fig.savefig(out, dpi=80, bbox_inches="tight")
    plt.close(fig)
    print(f"render: wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
