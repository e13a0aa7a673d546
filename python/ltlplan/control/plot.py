"""Plots of a tracking run. Every function draws on a given matplotlib Axes and returns it;
nothing here calls ``plt.show()``.

The figures themselves are in :mod:`ltlplan.control.figures` (they need only the
report); :func:`plot_tracking` draws the map underneath first, which is the one place
the control package uses :mod:`ltlplan.plotting`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .figures import draw_tracking, plot_cross_track_error

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..map import Map
    from .tracking import TrackingReport

__all__ = ["plot_cross_track_error", "plot_tracking"]


def plot_tracking(
    ax: Axes,
    report: TrackingReport,
    *,
    map: Map | None = None,
    waypoints: bool = False,
    headings: int = 0,
    max_error: bool = True,
    title: str | None = None,
    path_kw: dict[str, Any] | None = None,
    trajectory_kw: dict[str, Any] | None = None,
) -> Axes:
    """The planned path and the driven trajectory (on the map, if given).

    ``map``: draw it first (:func:`ltlplan.plotting.plot_map`). The other parameters are
    :func:`ltlplan.control.figures.draw_tracking`'s, which draws the rest; returns ``ax``.
    """
    if map is not None:
        from ..plotting import plot_map

        plot_map(ax, map)
    return draw_tracking(
        ax,
        report,
        waypoints=waypoints,
        headings=headings,
        max_error=max_error,
        title=title,
        path_kw=path_kw,
        trajectory_kw=trajectory_kw,
    )
