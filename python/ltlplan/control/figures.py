"""Figures of a tracking run drawn from its report alone (no map).

Every function draws on a given matplotlib Axes and returns it; nothing here calls
``plt.show()``.  :func:`ltlplan.plotting.plot_plan` uses :func:`draw_tracking` for a
verified plan; :func:`ltlplan.control.plot_tracking` adds the map underneath.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from .tracking import TrackingReport

__all__ = ["TrackingStyle", "draw_tracking", "plot_cross_track_error"]


class TrackingStyle(TypedDict, total=False):
    """The keywords of :func:`draw_tracking` after the report, for functions that pass them on."""

    waypoints: bool
    headings: int
    max_error: bool
    title: str | None
    path_kw: dict[str, Any] | None
    trajectory_kw: dict[str, Any] | None


def draw_tracking(
    ax: Axes,
    report: TrackingReport,
    *,
    waypoints: bool = False,
    headings: int = 0,
    max_error: bool = True,
    title: str | None = None,
    path_kw: dict[str, Any] | None = None,
    trajectory_kw: dict[str, Any] | None = None,
) -> Axes:
    """The planned path and the driven trajectory of a tracking run (no map underneath;
    :func:`ltlplan.control.plot_tracking` draws the map first).

    Parameters
    ----------
    ax
        Axes to draw on.
    report
        A :class:`~ltlplan.control.TrackingReport`.
    waypoints
        Mark the resampled waypoints.
    headings
        Draw about this many heading arrows along the trajectory (0: none).
    max_error
        Mark where the cross-track error is largest.
    title
        Axes title; default: the verdict and the errors.
    path_kw, trajectory_kw
        Extra keyword arguments for the two lines.

    Returns
    -------
    Axes
    """
    path = np.asarray(report.path, dtype=float)
    traj = np.asarray(report.trajectory, dtype=float)
    pkw = {
        "color": "tab:red",
        "linewidth": 2.0,
        "label": "planned path",
        "gid": "planned-path",
        **(path_kw or {}),
    }
    tkw = {
        "color": "tab:green",
        "linewidth": 1.2,
        "linestyle": "--",
        "label": "driven trajectory",
        "gid": "driven-trajectory",
        **(trajectory_kw or {}),
    }
    if len(path):
        ax.plot(path[:, 0], path[:, 1], "-", **pkw)
    if len(traj):
        ax.plot(traj[:, 0], traj[:, 1], **tkw)
        ax.plot([traj[0, 0]], [traj[0, 1]], "o", color=tkw["color"], markersize=5, gid="trajectory-start")
        ax.plot([traj[-1, 0]], [traj[-1, 1]], "s", color=tkw["color"], markersize=5, gid="trajectory-end")
    if waypoints and len(report.waypoints):
        w = np.asarray(report.waypoints)
        ax.plot(w[:, 0], w[:, 1], ".", color="0.4", markersize=3, label="waypoints", gid="waypoints")
    if headings > 0 and len(traj) > 1:
        k = np.unique(np.linspace(0, len(traj) - 1, headings).astype(int))
        ax.quiver(
            traj[k, 0],
            traj[k, 1],
            np.cos(traj[k, 2]),
            np.sin(traj[k, 2]),
            angles="xy",
            color=tkw["color"],
            width=0.004,
            scale=25,
            gid="headings",
        )
    if max_error and len(traj) and np.isfinite(report.max_cross_track_error):
        x, y = report.max_cross_track_position
        ax.plot(
            [x],
            [y],
            "D",
            color="tab:orange",
            markersize=6,
            linestyle="none",
            label=f"max cross-track {report.max_cross_track_error:.3f} m",
            gid="max-cross-track",
        )
    if report.collision is not None:
        c = report.collision
        ax.plot(
            [c.position[0]],
            [c.position[1]],
            "X",
            color="red",
            markersize=11,
            linestyle="none",
            label="collision",
            gid="collision",
        )
        ax.annotate(
            f"{c.obstacle} @ {c.time_s:.1f} s",
            c.position,
            textcoords="offset points",
            xytext=(6, 6),
            color="red",
            fontsize=8,
        )
    if title is None:
        verdict = "passed" if report.passed else "FAILED"
        title = (
            f"tracking {verdict}: max {report.max_cross_track_error:.3f} m, "
            f"rms {report.rms_cross_track_error:.3f} m, {report.duration_s:.1f} s"
        )
    ax.set_title(title, fontsize=9)
    ax.set_aspect("equal")
    return ax


def plot_cross_track_error(ax: Axes, report: TrackingReport, *, limit: float | None = None) -> Axes:
    """Cross-track error over time, with a horizontal line at ``limit`` (default: the
    report's ``cross_track_limit`` option, if any)."""
    t = np.asarray(report.times, dtype=float)
    e = np.asarray(report.cross_track_error, dtype=float)
    ax.plot(t, e, color="tab:green", linewidth=1.0, gid="cross-track-error")
    if limit is None:
        limit = report.options.cross_track_limit
    if limit is not None:
        ax.axhline(limit, color="tab:red", linestyle="--", linewidth=1.0, gid="cross-track-limit")
    if report.collision is not None:
        ax.axvline(report.collision.time_s, color="red", linewidth=1.0, gid="collision-time")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("cross-track error [m]")
    return ax
