"""``ltlplan verify``: check a stored plan again: its planned path, then the robot driven along
it by the PID tracker."""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

from ..control import track_and_verify
from ..map import Map
from ..stored import check_planned_path, compress_trace, load_plan, read_json
from .common import EXIT_NOT_SOLVED, EXIT_OK, flag, save_figure, say, write_output
from .options import parse_assignments


def add_parser(sub: Any) -> None:
    """Add ``verify`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "verify",
        help="verify a stored plan: drive it with the PID tracker and check the task",
        description="Read a result written by 'ltlplan plan --json', rebuild the task's DFA over the "
        "map, check the planned path, drive the robot along it and verify the driven trajectory.",
        epilog="exit status: 0 passed, 1 failed, 2 invalid input (missing file, no path or task, "
        "another map)",
    )
    p.add_argument("map", help="map JSON file the plan was made on")
    p.add_argument("plan", help="result JSON written by 'ltlplan plan --json'")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--ltl", help="verify against this formula instead of the plan's")
    g.add_argument("--dfa", help="verify against this DFA table file instead of the plan's task")
    p.add_argument(
        "--tracking", action="append", metavar="KEY=VALUE", help="tracker option (repeatable), e.g. kp=4"
    )
    flag(p, "any_map", action="store_true", help="verify even if the map's geometry changed since planning")
    p.add_argument("--json", metavar="FILE", help="write the verification report ('-' for stdout)")
    p.add_argument("--arrays", action="store_true", help="include the per-pose arrays in --json")
    p.add_argument("--plot", metavar="FILE", help="draw the driven trajectory and the cross-track error")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan verify``; 1 when the planned path or the driven trajectory fails."""
    m = Map.from_json(args.map)
    doc = read_json(args.plan, "plan file")
    task: Any = None
    if args.ltl is not None:
        task = args.ltl
    elif args.dfa is not None:
        task = read_json(args.dfa, "DFA file")
    stored = load_plan(m, doc, task=task, any_map=args.any_map)
    formula = stored.formula
    options: dict[str, Any] = {}
    recorded = doc.get("tracking")
    if isinstance(recorded, dict) and isinstance(recorded.get("options"), dict):
        options.update(recorded["options"])  # verify as the plan was verified
    options.update(parse_assignments(args.tracking, "--tracking"))
    length = float(np.sum(np.linalg.norm(np.diff(stored.path, axis=0), axis=1)))
    say(f"plan: {len(stored.path)} points, {length:.2f} m" + (f"; task {formula}" if formula else ""))
    path_failures, trace = check_planned_path(stored)
    if path_failures:
        for f in path_failures:
            say(f)
    else:
        say(f"planned path: collision-free, label trace {compress_trace(trace)} accepted")
    report = track_and_verify(stored, **options)
    say(report.summary())
    for f in report.failures:
        say(f"  - {f}")
    say(f"driven trajectory: label trace {compress_trace(report.label_trace)}")
    passed = report.passed and not path_failures
    if args.json:
        out = {
            "passed": passed,
            "formula": formula,
            "planned_path": {"passed": not path_failures, "failures": path_failures, "label_trace": trace},
            "tracking": report.to_dict(arrays=args.arrays),
        }
        write_output(args.json, json.dumps(out, indent=1))
    if args.plot:
        from matplotlib.figure import Figure

        from ..control import plot_cross_track_error, plot_tracking

        fig = Figure(figsize=(12, 6))
        axes = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1, 1.2]})
        plot_tracking(axes[0], report, map=m)
        plot_cross_track_error(axes[1], report)
        axes[1].set_title("cross-track error", fontsize=9)
        save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
    say("verification " + ("PASSED" if passed else "FAILED"))
    return EXIT_OK if passed else EXIT_NOT_SOLVED
