"""Differential-drive robot, PID path tracking and verification of the driven trajectory.

>>> import ltlplan
>>> res = ltlplan.plan("examples/paper.json", task, verify=True)   # doctest: +SKIP
>>> res.tracking.passed, res.tracking.max_cross_track_error          # doctest: +SKIP

See ``docs/control.md`` for the model, the controller, the options and what is verified.
"""

from __future__ import annotations

from .diff_drive import DiffDriveRobot, body_velocity, diff_drive_step, wheel_speeds, wrap_angle
from .pid import PidController
from .plot import plot_cross_track_error, plot_tracking
from .tracking import (
    CollisionInfo,
    Simulation,
    StepDistances,
    TrackingOptions,
    TrackingReport,
    Waypoints,
    cross_track_errors,
    default_max_time,
    obstacle_distances,
    resample_path,
    simulate,
    stage_milestones,
    track_and_verify,
    verify_trajectory,
)

__all__ = [
    "CollisionInfo",
    "DiffDriveRobot",
    "PidController",
    "Simulation",
    "StepDistances",
    "TrackingOptions",
    "TrackingReport",
    "Waypoints",
    "body_velocity",
    "cross_track_errors",
    "default_max_time",
    "diff_drive_step",
    "obstacle_distances",
    "plot_cross_track_error",
    "plot_tracking",
    "resample_path",
    "simulate",
    "stage_milestones",
    "track_and_verify",
    "verify_trajectory",
    "wheel_speeds",
    "wrap_angle",
]
