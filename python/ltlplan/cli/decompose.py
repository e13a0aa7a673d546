"""``ltlplan decompose``: the cell decomposition of a map (summary; every cell and edge with
``--json``; a figure with ``--plot``)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..map import Map
from .common import EXIT_OK, flag, new_figure, save_figure, say, write_output
from .progress import plan_progress, progress_bar


def add_parser(sub: Any) -> None:
    """Add ``decompose`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "decompose",
        help="decompose a map into labelled cells",
        description="Print a summary of the cell decomposition; --json writes every cell and edge.",
    )
    p.add_argument("map")
    p.add_argument("--no-merge", dest="merge", action="store_false", help="the paper's unmerged grid")
    flag(p, "max_cells", type=int, help="refuse a decomposition with more cells (default 4000000; 0: none)")
    p.add_argument("--plot", metavar="FILE", help="write a figure of the cells and the directed graph")
    p.add_argument("--json", metavar="FILE", help="write every cell and edge as JSON ('-' for stdout)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan decompose``."""
    m = Map.from_json(args.map)
    progress = plan_progress()
    try:
        d = m.decompose(
            merge=args.merge,
            max_cells=args.max_cells,
            progress=None if progress is None else (lambda share: progress("decomposition", share)),
        )
    finally:
        if progress is not None:
            progress.close()
    say(f"{d.num_cells} cells, {len(d.edges)} directed edges, free area {d.free_area:.3f} m^2")
    say(f"start cell {d.start_cell}")
    say("regions: " + ", ".join(f"{r.name} ({r.kind or 'no kind'})" for r in m.regions))
    counts: dict[str, int] = {}
    for c in range(d.num_cells):
        for name in d.label_names(c):
            counts[name] = counts.get(name, 0) + 1
    if counts:
        say("labelled cells: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    missing = list(d.regions_without_cells()) if hasattr(d, "regions_without_cells") else []
    if missing:
        say("regions without a free cell: " + ", ".join(str(r) for r in missing))
    if not args.json:
        say("(--json FILE writes every cell and edge; '-' for stdout)")
    if args.plot:
        from ..plotting import plot_decomposition, plot_graph, plot_map

        fig, axes = new_figure(2, size=7.0)
        plot_map(axes[0], m, labels=False)
        plot_decomposition(axes[0], d, labels=True, fontsize=6 if d.num_cells <= 60 else 4)
        axes[0].set_title(f"{d.num_cells} cells ({'merged' if args.merge else 'grid, as in the paper'})")
        plot_map(axes[1], m, labels=False)
        plot_graph(axes[1], d, ids=d.num_cells <= 60)
        axes[1].set_title(f"directed graph: {d.num_cells} nodes, {len(d.edges)} edges")
        save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
    if args.json:
        bar = progress_bar(d.num_cells + len(d.edges), "listing")
        cells = []
        for cell in d.cells:
            cells.append({"id": cell.id, "rect": list(cell.rect), "labels": d.label_names(cell.id)})
            if bar is not None and len(cells) % 4096 == 0:
                bar.update(4096)
        edges = [{"source": e.source, "target": e.target, "portal": e.portal.tolist()} for e in d.edges]
        if bar is not None:
            bar.close()
        out = {"cells": cells, "edges": edges, "start_cell": d.start_cell, "merged": bool(args.merge)}
        write_output(args.json, json.dumps(out, indent=1))
    return EXIT_OK
