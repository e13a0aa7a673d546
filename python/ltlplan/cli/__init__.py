"""The ``ltlplan`` command line.

Every subcommand chains library calls; the options are the Python keyword names (snake_case;
the dashed spelling is accepted too). Invalid input prints one line and exits with status 2
(``--debug`` shows the traceback); a task that cannot be planned, or a plan that fails
verification, exits with status 1. See ``docs/cli.md``.

One module per subcommand (``plan``, ``decompose``, ``view``, ``ltl2dfa``, ``translate``,
``verify``, ``demo``, ``batch``, ``nl_eval``, ``finetune``), each with ``add_parser(sub)``
and ``run(args)``; what they share is in ``common`` (exit statuses, messages, outputs),
``progress`` (terminal progress bars), ``options`` (planner and translator flags) and
``tasks`` (reading the task). Reading and writing stored plans is the library's
(:mod:`ltlplan.stored`).
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import TextIO

from ..map import map_fingerprint
from . import (
    batch,
    decompose,
    demo,
    finetune,
    ltl2dfa,
    nl_eval,
    plan,
    progress,
    translate,
    verify,
    view,
)
from .common import EXIT_BAD_INPUT, EXIT_NOT_SOLVED, EXIT_OK, CliError, Messages, Parser, check_outputs, say
from .progress import PlanProgress, plan_progress

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_NOT_SOLVED",
    "EXIT_OK",
    "CliError",
    "PlanProgress",
    "build_parser",
    "main",
    "map_fingerprint",
    "plan_progress",
    "progress",
    "say",
]

# in the order of ``ltlplan --help``
_COMMANDS = (plan, decompose, view, ltl2dfa, translate, verify, demo, batch, nl_eval, finetune)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    from .. import __version__

    ap = Parser(
        prog="ltlplan",
        description="Motion planning from LTLf tasks given in English or LTL.",
        epilog="Exit status: 0 success, 1 not solved / verification failed, 2 invalid input. "
        "See docs/cli.md.",
    )
    ap.add_argument("--debug", action="store_true", help="show tracebacks")
    ap.add_argument("--version", action="version", version=f"ltlplan {__version__}")
    ap.add_argument(
        "-q", "--quiet", action="store_true", help="no messages and no progress bars (errors and data only)"
    )
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=Parser)
    for command in _COMMANDS:
        command.add_parser(sub)
    for sp in sub.choices.values():  # --quiet after the command name too
        sp.add_argument(
            "-q", "--quiet", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS
        )
    return ap


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    print(f"ltlplan: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 not solved / failed, 2 bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, or a usage error (already printed in one line)
        return int(e.code) if isinstance(e.code, int) else EXIT_BAD_INPUT
    func: Callable[[argparse.Namespace], int] = args.func
    Messages.quiet = bool(getattr(args, "quiet", False))
    Messages.to_stderr = False
    try:
        check_outputs(args)
        Messages.to_stderr = any(getattr(args, f, None) == "-" for f in ("json", "hoa", "dot", "html")) or (
            args.command == "view" and args.out == "-"
        )
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return func(args)
    except KeyboardInterrupt:
        print("ltlplan: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. head
        return EXIT_OK
    except (ValueError, KeyError, OSError, ImportError, TypeError) as e:
        if args.debug:
            raise
        msg = e.args[0] if isinstance(e, KeyError) and e.args else str(e)
        print(f"ltlplan: error: {msg}", file=sys.stderr)
        return EXIT_BAD_INPUT
