"""File input and output: JSON Lines read with errors that name the line, and atomic output (a
crash never leaves a partial file behind)."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any


def read_jsonl(path: str | os.PathLike[str], what: str = "") -> list[tuple[int, Any]]:
    """The values of a JSON Lines file with their line numbers (1-based; blank lines skipped).

    Raises ``ValueError``: ``cannot read <what> '<path>': ...`` when the file cannot be read,
    ``<path>:<line>: invalid JSON (... at column ...)`` for a line that is not JSON.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        label = f"{what} " if what else ""
        raise ValueError(f"cannot read {label}'{p}': {e.strerror or e}") from None
    values: list[tuple[int, Any]] = []
    for n, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            values.append((n, json.loads(line)))
        except json.JSONDecodeError as e:
            raise ValueError(f"{p}:{n}: invalid JSON ({e.msg} at column {e.colno})") from None
    return values


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write to a temporary file in the same folder, then rename it over ``path``."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    try:
        # mkstemp makes the file private (0600); give it the mode a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    write_bytes_atomic(path, text.encode("utf-8"))
