"""Plots of a tracking run. Every function draws on a given matplotlib Axes and returns it;
nothing here calls ``plt.show()``.

The figures themselves are in :mod:`ltlplan.control.figures` (they need only the
report); :func:`plot_tracking` draws the map underneath first, which is the one place
the control package uses :mod:`ltlplan.plotting`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .figures import TrackingStyle, draw_tracking, plot_cross_track_error

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from typing_extensions import Unpack

    from ..map import Map
    from .tracking import TrackingReport

__all__ = ["plot_cross_track_error", "plot_tracking"]


def plot_tracking(
    ax: Axes, report: TrackingReport, *, map: Map | None = None, **style: Unpack[TrackingStyle]
) -> Axes:
    """The planned path and the driven trajectory (on the map, if given).

    ``map``: draw it first (:func:`ltlplan.plotting.plot_map`). The other keywords are
    :func:`ltlplan.control.figures.draw_tracking`'s (``waypoints``, ``headings``,
    ``max_error``, ``title``, ``path_kw``, ``trajectory_kw``), which draws the rest; returns
    ``ax``.
    """
    if map is not None:
        from ..plotting import plot_map

        plot_map(ax, map)
    return draw_tracking(ax, report, **style)
