"""``ltlplan nl-eval``: measure the English translator on a JSON Lines file."""

from __future__ import annotations

import argparse
import json
from typing import Any

from .common import EXIT_OK, say, write_output
from .options import add_nl_flags
from .progress import CountBar
from .tasks import nl_kwargs


def add_parser(sub: Any) -> None:
    """Add ``nl-eval`` to the subcommands ``sub``."""
    p = sub.add_parser("nl-eval", help="measure the English translator on a JSONL file")
    p.add_argument("file")
    add_nl_flags(p)
    p.add_argument("--limit", type=int)
    p.add_argument(
        "--failures", type=int, default=15, metavar="N", help="failures of each kind to print (default 15)"
    )
    p.add_argument("--json", metavar="FILE", help="write the full report ('-' for stdout)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan nl-eval``."""
    from ..nl import evaluate

    with CountBar("nl-eval") as bar:
        report = evaluate.evaluate_file(
            args.file, method=args.method, limit=args.limit, progress=bar, **nl_kwargs(args)
        )
    say(report.summary(max_failures=args.failures))
    if args.json:
        write_output(args.json, json.dumps(report.to_dict(), indent=1))
    return EXIT_OK
