"""Progress display: tqdm bars on a terminal only (none in pipes, files and logs, none with
``--quiet``)."""

from __future__ import annotations

import sys
from typing import Any

from .common import Messages


def is_terminal(stream: Any) -> bool:
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(callable(isatty) and isatty())
    except ValueError:  # a closed stream
        return False


def progress_bar(total: int, desc: str, stream: Any = None) -> Any:
    """A tqdm bar on ``stream`` (default stderr) when it is a terminal and ``--quiet`` is off;
    else ``None``."""
    stream = sys.stderr if stream is None else stream
    if Messages.quiet or not is_terminal(stream):
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="it", file=stream, leave=False)


class CountBar:
    """``progress(done, total)`` callbacks drawn as one :func:`progress_bar` bar (created on the
    first call, if stderr is a terminal)."""

    def __init__(self, desc: str, stream: Any = None) -> None:
        self.desc, self.stream = desc, stream
        self.bar: Any = None
        self._started = False

    def __call__(self, done: int, total: int) -> None:
        if not self._started:
            self._started = True
            self.bar = progress_bar(total, self.desc, self.stream)
        if self.bar is not None:
            self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __enter__(self) -> CountBar:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class PlanProgress:
    """The ``progress(phase, share)`` callback of :func:`ltlplan.plan` as a tqdm display: one
    bar per phase (decomposition, dfa, planning, tracking), in percent, cleared when the next
    phase begins. ``phases`` lists the phases seen, in order."""

    def __init__(self, stream: Any) -> None:
        from tqdm import tqdm  # imported here, not in the first phase's timing

        self._tqdm = tqdm
        self.stream = stream
        self.phases: list[str] = []
        self._bar: Any = None

    def __call__(self, phase: str, share: float) -> None:
        if not self.phases or self.phases[-1] != phase:
            self.close()
            self.phases.append(phase)
            self._bar = self._tqdm(
                total=100,
                desc=phase,
                file=self.stream,
                leave=False,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}",
            )
        done = round(100 * min(max(float(share), 0.0), 1.0))
        if done > self._bar.n:
            self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


def plan_progress(stream: Any = None) -> PlanProgress | None:
    """A :class:`PlanProgress` on ``stream`` (default ``sys.stderr``) when it is a terminal,
    else ``None`` (no progress output in pipes, files and logs)."""
    stream = sys.stderr if stream is None else stream
    if Messages.quiet or not is_terminal(stream):
        return None
    return PlanProgress(stream)
