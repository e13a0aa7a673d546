"""``ltlplan plan``: plan a path for a task on a map (optionally verify, draw, export it and
write its result document or viewer page)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..map import Map
from ..plan import PlanResult, check_planner, plan
from ..stored import plan_document
from . import progress
from .common import EXIT_NOT_SOLVED, EXIT_OK, CliError, flag, new_figure, save_figure, say, write_output
from .options import add_nl_flags, add_planner_flags, parse_assignments, planner_options
from .tasks import resolve_task


def add_parser(sub: Any) -> None:
    """Add ``plan`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "plan",
        help="plan a path for a task on a map",
        description="Plan a collision-free path whose visited regions satisfy the task.",
        epilog='example: ltlplan plan examples/paper.json --task "Go to g1 or g2 first, then to g3, '
        'and finally to g4." --verify --plot out.png',
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("map", help="map JSON file")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--task", help="the task in English (translated first; the formula is printed)")
    g.add_argument("--ltl", help="the task as an LTLf formula")
    g.add_argument("--dfa", help="the task as a DFA table file (ltlplan.dfa JSON)")
    flag(
        g, "task_name", metavar="NAME", help='a task stored in the map\'s "tasks" (its LTL, else its English)'
    )
    add_planner_flags(p)
    add_nl_flags(p, pick=True)
    p.add_argument("--verify", action="store_true", help="drive the path with the PID tracker and verify it")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG/SVG/PDF)")
    p.add_argument(
        "--json",
        metavar="FILE",
        help="write the result JSON (read by 'ltlplan verify' and 'ltlplan view'; '-' for stdout)",
    )
    p.add_argument("--html", metavar="FILE", help="write the interactive viewer page ('-' for stdout)")
    p.add_argument(
        "--unknown_is_free", action="store_true", help="grid maps: unknown pixels are free, not obstacles"
    )
    p.add_argument(
        "--polygon_resolution",
        type=float,
        metavar="M",
        help="resolution (m) of the covers of polygons with slanted edges (default: the map's, 0.05)",
    )
    p.add_argument("--export", metavar="FILE", help="write the path (CSV, JSON, nav_msgs/Path YAML)")
    p.add_argument("--export_format", choices=("csv", "json", "nav_path"), help="default: from FILE's suffix")
    p.add_argument(
        "--export_source",
        choices=("path", "trajectory"),
        default="path",
        help="the planned path (default) or the driven trajectory (needs --verify)",
    )
    p.add_argument("--max_spacing", type=float, metavar="M", help="exported waypoints at most M metres apart")
    p.set_defaults(func=run)


def _print_result(res: PlanResult) -> None:
    say(f"status: {res.status.value}" + (f" ({res.message})" if res.message else ""))
    d = res.decomposition
    if res.route_stages and d is not None:
        say(f"route: {len(res.route)} cells in {len(res.route_stages)} stages (cost {res.route_cost:.2f})")
        for k, st in enumerate(res.route_stages):
            cells = ", ".join(
                f"{c}{{{','.join(d.visit_label_names(c))}}}" if d.label_names(c) else str(c) for c in st.cells
            )
            tail = f" -> cell {st.target_cell}" if st.target_cell >= 0 else " (accepting)"
            say(f"  stage {k} (DFA state {st.dfa_state}): {cells}{tail}")
    elif res.stages:
        say(
            "goal schedule: "
            + "; ".join(
                f"{s.goal_region}"
                + (f" avoiding {', '.join(s.excluded_regions)}" if s.excluded_regions else "")
                for s in res.stages
            )
        )
    if res.solved:
        say(f"path: {len(res.path)} points, {res.path_length:.2f} m")
    t = res.timings
    say("timings: " + ", ".join(f"{k} {v * 1e3:.2f} ms" for k, v in t.items()))
    if res.tracking is not None:
        tr = res.tracking
        say(
            f"tracking: {'passed' if tr.passed else 'FAILED'} ({tr.reason}); "
            f"max cross-track {tr.max_cross_track_error:.3f} m, rms {tr.rms_cross_track_error:.3f} m, "
            f"{tr.duration_s:.1f} s"
        )


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan plan``; 1 when the task is not solved or the plan fails verification."""
    m = Map.from_json(
        args.map, unknown_is_free=args.unknown_is_free or None, polygon_resolution=args.polygon_resolution
    )
    check_planner(args.planner)
    tracking = parse_assignments(args.tracking, "--tracking")
    if tracking and not args.verify:
        raise CliError("--tracking sets options of the tracker: add --verify")
    if tracking:
        from ..control import TrackingOptions

        TrackingOptions.from_kwargs(tracking)  # invalid options fail before planning
    task, _ = resolve_task(args, m)
    bar = progress.plan_progress()
    try:
        res = plan(
            m,
            task,
            planner=args.planner,
            high_level=args.high_level,
            seed=args.seed,
            merge=args.merge,
            max_cells=args.max_cells,
            progress=bar,
            verify=args.verify,
            tracking=tracking or None,
            **planner_options(args),
        )
    finally:
        if bar is not None:
            bar.close()
    _print_result(res)
    if args.plot:
        from ..plotting import plot_plan

        fig, ax = new_figure(size=7.0)
        plot_plan(ax, res, trees=bool(args.record_graph))
        save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
    if args.json or args.html:
        doc = plan_document(res, m, args.merge)
        if args.json:
            write_output(args.json, json.dumps(doc, indent=1))
        if args.html:
            from ..viewer import render_html, view_data

            write_output(args.html, render_html(view_data(doc, m)), "viewer")
    if args.export and res.solved:
        try:
            res.export(
                args.export, args.export_format, source=args.export_source, max_spacing=args.max_spacing
            )
        except ValueError as e:
            raise CliError(f"--export: {e}") from None
        say(f"wrote {args.export}")
    if not res.solved:
        return EXIT_NOT_SOLVED
    if res.tracking is not None and not res.tracking.passed:
        return EXIT_NOT_SOLVED
    return EXIT_OK
