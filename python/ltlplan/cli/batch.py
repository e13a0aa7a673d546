"""``ltlplan batch``: plan many problems from a JSON Lines file, in parallel and resumable."""

from __future__ import annotations

import argparse
import os
from typing import Any

from .common import EXIT_NOT_SOLVED, EXIT_OK, say
from .progress import CountBar


def add_parser(sub: Any) -> None:
    """Add ``batch`` to the subcommands ``sub``."""
    p = sub.add_parser(
        "batch",
        help="plan many problems from a JSON Lines file, in parallel and resumable",
        description='Each line of PROBLEMS is one problem: {"id", "map", "ltl" | "task" | '
        '"dfa", and plan() keywords such as "planner", "seed"}. Results are appended to --out '
        "one line per problem; a rerun skips the ids already there.",
    )
    p.add_argument("problems", help="problems file (JSON Lines)")
    p.add_argument("--out", required=True, help="results file (JSON Lines, appended)")
    p.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="parallel workers (default: CPUs)"
    )
    p.add_argument("--executor", default="process", help="process (default), ray or dask")
    p.add_argument("--no-path", dest="path", action="store_false", help="leave the paths out of the results")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan batch``; 1 when a problem errs or fails verification."""
    from ..batch import run_batch

    with CountBar("batch") as bar:
        summary = run_batch(
            args.problems,
            args.out,
            workers=args.workers,
            executor=args.executor,
            include_path=args.path,
            progress=bar,
        )
    say(summary)
    say(f"results in {args.out}")
    return EXIT_OK if summary.errors == 0 and summary.verification_failed == 0 else EXIT_NOT_SOLVED
