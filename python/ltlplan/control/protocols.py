"""What the tracker reads from a plan, as a structural type.

:func:`~ltlplan.control.track_and_verify` and
:func:`~ltlplan.control.stage_milestones` accept any object with these attributes;
:class:`ltlplan.PlanResult` is one.  The control layer therefore never imports the
planning layer above it (``ltlplan.plan`` imports ``ltlplan.control``, not the other
way round).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    import numpy as np

    from .. import _core

__all__ = ["PlanLike", "StageLike"]


class StageLike(Protocol):
    """One low-level stage of a plan: its piece of the path."""

    @property
    def path(self) -> Any:
        """``(N, 2)`` points (array-like)."""


class PlanLike(Protocol):
    """A solved plan as the tracker sees it."""

    @property
    def path(self) -> np.ndarray:
        """``(N, 2)`` float array, the path to drive."""

    @property
    def stages(self) -> Sequence[Any]:
        """Per-stage results, each with a ``path`` (:class:`StageLike`)."""

    @property
    def route(self) -> Sequence[tuple[int, int]]:
        """The high-level route as ``(cell, dfa_state)`` pairs (may be empty)."""

    @property
    def decomposition(self) -> _core.Decomposition | None:
        """The cell decomposition the path was planned in."""

    @property
    def dfa(self) -> _core.Dfa | None:
        """The task's automaton."""
