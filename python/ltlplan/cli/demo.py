"""``ltlplan demo``: reproduce the paper's two simulations (figures, a table, viewer pages)."""

from __future__ import annotations

import argparse
from typing import Any

from ..plan import HIGH_LEVEL, PLANNERS
from .common import EXIT_NOT_SOLVED, EXIT_OK, flag, say
from .progress import CountBar


def add_parser(sub: Any) -> None:
    """Add ``demo`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "demo",
        help="reproduce the paper's two simulations (figures and a table)",
        description="Plan the paper's tasks (the map's 'tasks') with each planner, with and without "
        "the high-level planner, verify every path with the PID tracker, and write figures, a "
        "table (Markdown, CSV, JSON), one viewer page per configuration and index.html to --out.",
    )
    p.add_argument("--map", help="map with 'tasks' (default examples/paper.json)")
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument(
        "--planners",
        nargs="+",
        default=["rrt", "prm"],
        metavar="PLANNER",
        help=f"low-level planners (default rrt prm; any of {', '.join(PLANNERS)})",
    )
    flag(
        p,
        "high_levels",
        nargs="+",
        default=list(HIGH_LEVEL),
        choices=HIGH_LEVEL,
        metavar="HIGH_LEVEL",
        help="route searches; 'none' is the goal-scheduling baseline (default dijkstra bfs none)",
    )
    p.add_argument("--trials", type=int, default=10, help="seeds per configuration (default 10)")
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument("--dpi", type=int, default=100, help="figure resolution (default 100)")
    p.add_argument("--no-figures", dest="figures", action="store_false", help="write no PNG figures")
    p.add_argument(
        "--no-viewer",
        dest="viewer",
        action="store_false",
        help="write no viewer pages (default: one per configuration, linked from index.html)",
    )
    p.add_argument(
        "--truecolor",
        dest="palette",
        action="store_false",
        help="store full-colour PNGs (default: a 256-colour palette, a third of the size)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan demo``; 1 when a result of the paper is not reproduced."""
    from ..demo import DEFAULT_MAP, run_demo

    with CountBar("demo") as bar:
        report = run_demo(
            args.map or DEFAULT_MAP,
            args.out,
            planners=args.planners,
            high_levels=args.high_levels,
            trials=args.trials,
            seed=args.seed,
            dpi=args.dpi,
            figures=args.figures,
            viewer=args.viewer,
            palette=args.palette,
            progress=bar,
        )
    say(report.summary())
    for p in report.files:
        say(f"wrote {p}")
    return EXIT_OK if report.reproduced else EXIT_NOT_SOLVED
