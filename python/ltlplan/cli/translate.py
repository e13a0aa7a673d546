"""``ltlplan translate``: an English task to LTLf for a map, with its groundings."""

from __future__ import annotations

import argparse
from typing import Any

from ..map import Map
from .common import EXIT_OK, say
from .options import add_nl_flags
from .tasks import print_translation, translate


def add_parser(sub: Any) -> None:
    """Add ``translate`` to the subcommands ``sub``."""
    p = sub.add_parser("translate", help="translate an English task to LTL for a map")
    p.add_argument("text")
    p.add_argument("--map", required=True)
    add_nl_flags(p, pick=True)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan translate``."""
    formula, reading, notes, groundings = translate(args, args.text, Map.from_json(args.map))
    print_translation(formula, reading, notes)
    if groundings:
        say(
            "groundings: "
            + ", ".join(f"'{k}' -> {g.region} ({g.method}, {g.score:.2f})" for k, g in groundings.items())
        )
    return EXIT_OK
