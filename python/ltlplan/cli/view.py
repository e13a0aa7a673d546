"""``ltlplan view``: one self-contained HTML viewer page of a stored plan."""

from __future__ import annotations

import argparse
from typing import Any

from ..map import Map
from ..stored import check_same_map, read_json, result_map_path
from ..viewer import render_html, view_data
from .common import EXIT_OK, CliError, flag, say, write_output


def add_parser(sub: Any) -> None:
    """Add ``view`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "view",
        help="write an interactive HTML viewer of a plan",
        description="Write one self-contained HTML page (inline SVG and script, nothing from the network) "
        "showing a result written by 'ltlplan plan --json': map, cells, route by stage, trees, paths, the "
        "driven trajectory with a time slider, and the DFA.",
        epilog="example: ltlplan view result.json -o plan.html",
    )
    p.add_argument("result", help="result JSON written by 'ltlplan plan --json'")
    p.add_argument("--map", help="map JSON file (default: the map the result names)")
    p.add_argument("-o", "--out", required=True, metavar="FILE", help="HTML file to write ('-' for stdout)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--ltl", help="the task, for a result without one (e.g. written by ltlplan-run)")
    g.add_argument("--dfa", help="the task as a DFA table file, for a result without one")
    p.add_argument("--title", help="page title (default: map name and formula)")
    flag(
        p, "max_tree_edges", type=int, default=20000, help="tree/roadmap edges drawn at most (default 20000)"
    )
    flag(p, "max_frames", type=int, default=1500, help="animation frames at most (default 1500)")
    flag(p, "any_map", action="store_true", help="draw the result even if the map's geometry changed")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan view``."""
    doc = read_json(args.result, "result file")
    if not isinstance(doc, dict) or "status" not in doc:
        raise CliError(f"{args.result}: not a result written by 'ltlplan plan --json' (no 'status')")
    map_path = args.map if args.map is not None else str(result_map_path(doc, args.result))
    m = Map.from_json(map_path)
    if not args.any_map:
        check_same_map(doc, m, map_path, action="draw it on this map")
    if args.ltl is not None:  # the task, for a result that does not hold it (e.g. from ltlplan-run)
        doc = {**doc, "formula": args.ltl, "dfa": None}
    elif args.dfa is not None:
        doc = {**doc, "dfa": read_json(args.dfa, "DFA file")}
    data = view_data(doc, m, max_tree_edges=args.max_tree_edges, max_frames=args.max_frames, title=args.title)
    write_output(args.out, render_html(data), "viewer")
    for note in data["notes"]:
        say(f"note: {note}")
    return EXIT_OK
