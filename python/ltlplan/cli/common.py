"""What every subcommand shares: exit statuses, the one-line error type, the argument parser,
the snake_case/dashed flags, messages (``say``), outputs (a file or ``-`` for stdout) and
figures."""

from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path
from typing import Any, NoReturn

from .._io import write_bytes_atomic, write_text_atomic

EXIT_OK, EXIT_NOT_SOLVED, EXIT_BAD_INPUT = 0, 1, 2


class CliError(ValueError):
    """Bad command-line input; printed without a traceback."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2) instead of the usage block."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def flag(parser: Any, name: str, **kw: Any) -> None:
    """Add --name (snake_case, the library's spelling) with --dashed-name as an alias."""
    flags = [f"--{name}"]
    if "_" in name:
        flags.append(f"--{name.replace('_', '-')}")
    parser.add_argument(*flags, dest=name, **kw)


def save_figure(fig: Any, path: str | Path) -> None:
    """Write a matplotlib figure (format from the suffix, PNG without one) atomically."""
    buf = io.BytesIO()
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    fig.savefig(buf, format=fmt, dpi=120, bbox_inches="tight")
    write_bytes_atomic(path, buf.getvalue())


def new_figure(ncols: int = 1, size: float = 6.0) -> tuple[Any, Any]:
    """A figure of ``ncols`` square axes, ``size`` inches each."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size * ncols, size))
    axes = fig.subplots(1, ncols)
    return fig, axes


class Messages:
    """Where the command line's messages go: stdout, or stderr when an output is ``-`` (stdout
    then carries the data alone); nowhere with ``--quiet``."""

    to_stderr = False
    quiet = False


def say(*parts: Any) -> None:
    """Print a message (not data): to stdout, to stderr when stdout carries an output written
    to ``-``, nowhere with ``--quiet``."""
    if Messages.quiet:
        return
    print(*parts, file=sys.stderr if Messages.to_stderr else sys.stdout)


def write_output(target: str, text: str, what: str = "") -> None:
    """Write ``text`` to the file ``target``, or to stdout (nothing else on it) for ``-``."""
    if not text.endswith("\n"):
        text += "\n"
    if target == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    write_text_atomic(target, text)
    say(f"wrote {target}" + (f" ({what})" if what else ""))


FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp", "pgf")


def check_outputs(args: argparse.Namespace) -> None:
    """Output files must go to existing folders, figures to a format matplotlib writes;
    checked before any work is done."""
    flags = (
        ("plot", "json", "hoa", "dot", "html", "out")
        if args.command == "view"
        else ("plot", "json", "hoa", "dot", "html")
    )
    to_stdout = [f for f in flags if getattr(args, f, None) == "-"]
    if "plot" in to_stdout:
        raise CliError("--plot -: a figure cannot go to stdout; give a file name (.png, .svg, .pdf)")
    if len(to_stdout) > 1:
        raise CliError("only one output can be '-' (stdout): " + ", ".join(f"--{f} -" for f in to_stdout))
    for name in flags:
        target = getattr(args, name, None)
        if not target or target == "-" or not isinstance(target, str):
            continue
        folder = Path(target).parent
        if str(folder) and not folder.is_dir():
            raise CliError(f"--{name} {target}: the folder '{folder}' does not exist")
        if Path(target).is_dir():
            raise CliError(f"--{name} {target}: is a folder; give a file name")
        if name == "plot":
            fmt = Path(target).suffix.lstrip(".").lower()
            if fmt and fmt not in FIGURE_FORMATS:
                raise CliError(f"--plot {target}: unknown figure format '.{fmt}'; use .png, .svg or .pdf")
