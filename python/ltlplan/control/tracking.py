"""Drive a differential-drive robot along a planned path with a PID heading controller,
then verify the *driven* trajectory (not only the planned path).

Pipeline (each step is a function you can call alone)::

    path (N, 2) --resample_path--> waypoints --simulate--> Simulation (poses, times, ...)
         --verify_trajectory(decomposition, dfa)--> TrackingReport (passed, reason, ...)

:func:`track_and_verify` chains them for a :class:`ltlplan.plan.PlanResult`; it is what
``ltlplan.plan(..., verify=True, tracking={...})`` calls.

Tracking law (per time step ``dt``), with ``w`` the current waypoint and ``(x, y, theta)`` the
pose:

* distance error ``e_d = |w - (x, y)|``, heading error
  ``e_theta = wrap(atan2(w_y - y, w_x - x) - theta)``;
* ``omega = PID(e_theta)`` (``kp``, ``ki``, ``kd``, integral clamped to ``integral_limit``,
  output clamped to ``max_angular_speed``);
* ``v = min(max_linear_speed, max(approach_gain * d_stop, min_speed))
  * max(0, 1 - |e_theta| / turn_in_place_angle)``: the robot slows down as the heading error
  grows and turns in place once it reaches ``turn_in_place_angle``; ``d_stop`` is the
  distance along the path to the next *stop point* (a sharp corner, a stage end or the goal);
* ``(v, omega)`` are turned into wheel speeds within ``max_wheel_speed`` (turning first) and
  applied to the kinematic model (:class:`~ltlplan.control.diff_drive.DiffDriveRobot`);
* waypoint switching: an ordinary waypoint is done when the robot is within
  ``switch_radius`` of it or has passed the line through it perpendicular to the path; a
  *milestone* (the end of a route stage, where the robot must enter the stage's target cell)
  and the final waypoint are done only when the robot is within ``goal_tolerance`` of them
  *and* inside the cell they lie in. At the final waypoint the robot stops.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..labels import visit_completions
from .clearance import RectDistance, boundary_distance, segment_rect_distance
from .diff_drive import DiffDriveRobot, wrap_angle
from .pid import PidController

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from .. import _core
    from .protocols import PlanLike

Rect = tuple[float, float, float, float]

#: A milestone counts as entered when the robot is this far inside its cell (metres); it keeps
#: the label trace of the driven trajectory robust to rounding at the cell boundary.
INSIDE_EPS = 1e-6
_DUP_EPS = 1e-12


# --------------------------------------------------------------------------------------------
# options
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TrackingOptions:
    """Robot, controller, simulation and verification options (SI units).

    The defaults track the planner's jagged RRT/PRM paths on the paper map without cutting
    corners by more than a few centimetres (the planner keeps ``clearance`` = 0.1 m).

    Attributes
    ----------
    wheel_base
        Distance between the wheels ``L`` (m). Default 0.3.
    max_wheel_speed
        Limit on each wheel's speed (m/s). Default 0.5.
    robot_radius
        Radius of the robot disc for collision checks (m); ``None``: the map's
        ``robot_radius``. It may not be smaller than the map's (the cells are built with it).
    left_wheel_scale, right_wheel_scale
        Actual wheel speed = scale x command: model a mis-calibrated robot. Default 1.0.
    dt
        Simulation (and control) time step (s). Default 0.01.
    max_time_s
        Simulated-time budget (s); ``None``: ``20 + 3 * length / max_linear_speed
        + 2 * total_turning / max_angular_speed``. Running out fails verification.
    start_theta
        Initial heading (rad); ``None``: along the first path segment.
    kp, ki, kd
        PID gains on the heading error (1/s, 1/s^2, dimensionless). Defaults 5.0, 0.5, 0.05.
    integral_limit
        Clamp on the heading-error integral (rad s). Default 0.2.
    max_linear_speed
        Cruise speed (m/s). Default 0.4.
    max_angular_speed
        Limit on the commanded turn rate (rad/s). Default 2.5 (the wheels allow
        ``2 * max_wheel_speed / wheel_base`` = 3.33).
    turn_in_place_angle
        Heading error (rad) at which the linear speed reaches zero; speed falls linearly from
        full at zero error. Default 0.5 (about 29 degrees).
    approach_gain
        Speed limit per metre of distance to the next stop point (1/s): ``v <= approach_gain
        * d_stop``. Default 1.5.
    min_speed
        Floor of that limit (m/s), so stop points are reached in finite time. Default 0.05.
    waypoint_spacing
        Largest distance between consecutive waypoints after resampling (m); the path's own
        vertices are always kept. Default 0.1.
    switch_radius
        Distance at which an ordinary waypoint counts as reached (m). Default 0.04.
    goal_tolerance
        Distance within which the robot must come to a milestone or the final waypoint (m),
        and within which the final position must lie for ``reached_goal``. Default 0.03.
    cross_track_limit
        If set (m), verification also fails when the maximum cross-track error exceeds it.
        Default ``None``.
    collision_tolerance
        How far (m) the robot's disc may overlap an obstacle or the workspace boundary before
        verification calls it a collision: a collision is a driven step whose exact distance
        from the robot's centre to an obstacle rectangle is below ``robot_radius -
        collision_tolerance`` (the planner's rule, disc against rectangle with round corners,
        less this tolerance for the simulated robot's rounding). Default 0.001.
    precise_clearance
        :func:`track_and_verify` drives precisely through every path vertex next to a path
        segment that passes closer than this to an obstacle (m, beyond the robot's radius):
        the robot slows down, comes within ``precise_tolerance`` of the vertex and turns
        there, instead of switching early and cutting the corner into the obstacle.
        Default 0.05; 0 turns it off.
    precise_tolerance
        How close (m) the robot must come to such a vertex. Default 0.001.
    """

    wheel_base: float = 0.3
    max_wheel_speed: float = 0.5
    robot_radius: float | None = None
    left_wheel_scale: float = 1.0
    right_wheel_scale: float = 1.0
    dt: float = 0.01
    max_time_s: float | None = None
    start_theta: float | None = None
    kp: float = 5.0
    ki: float = 0.5
    kd: float = 0.05
    integral_limit: float = 0.2
    max_linear_speed: float = 0.4
    max_angular_speed: float = 2.5
    turn_in_place_angle: float = 0.5
    approach_gain: float = 1.5
    min_speed: float = 0.05
    waypoint_spacing: float = 0.1
    switch_radius: float = 0.04
    goal_tolerance: float = 0.03
    cross_track_limit: float | None = None
    collision_tolerance: float = 1e-3
    precise_clearance: float = 0.05
    precise_tolerance: float = 0.001

    def __post_init__(self) -> None:
        def number(name: str) -> float:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"tracking option {name}: must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"tracking option {name}: must be finite, got {value!r}")
            return float(value)

        positive = (
            "wheel_base",
            "max_wheel_speed",
            "dt",
            "max_linear_speed",
            "max_angular_speed",
            "turn_in_place_angle",
            "approach_gain",
            "waypoint_spacing",
            "goal_tolerance",
            "precise_tolerance",
        )
        non_negative = (
            "kp",
            "ki",
            "kd",
            "integral_limit",
            "min_speed",
            "switch_radius",
            "collision_tolerance",
            "precise_clearance",
        )
        for name in positive:
            if number(name) <= 0.0:
                raise ValueError(f"tracking option {name}: must be > 0, got {getattr(self, name)!r}")
        for name in non_negative:
            if number(name) < 0.0:
                raise ValueError(f"tracking option {name}: must be >= 0, got {getattr(self, name)!r}")
        for name in ("left_wheel_scale", "right_wheel_scale", "start_theta"):
            if getattr(self, name) is not None:
                number(name)
        for name in ("robot_radius", "cross_track_limit"):
            if getattr(self, name) is not None and number(name) < 0.0:
                raise ValueError(f"tracking option {name}: must be >= 0 or None, got {getattr(self, name)!r}")
        if self.max_time_s is not None and number("max_time_s") <= 0.0:
            raise ValueError(f"tracking option max_time_s: must be > 0 or None, got {self.max_time_s!r}")
        if self.turn_in_place_angle > math.pi:
            raise ValueError(
                f"tracking option turn_in_place_angle: must be <= pi, got {self.turn_in_place_angle!r}"
            )
        if self.switch_radius >= self.waypoint_spacing:
            raise ValueError(
                f"tracking option switch_radius ({self.switch_radius}) must be smaller than waypoint_spacing "
                f"({self.waypoint_spacing}); otherwise waypoints are skipped and corners cut"
            )

    @classmethod
    def names(cls) -> list[str]:
        """The option names (the keyword arguments of :func:`track_and_verify`)."""
        return [f.name for f in dataclasses.fields(cls)]

    @classmethod
    def from_kwargs(cls, options: Mapping[str, Any] | None = None) -> TrackingOptions:
        """Options from a mapping of names to values.

        Raises
        ------
        ValueError
            For unknown names (listing them and the valid ones) and invalid values.
        """
        options = dict(options or {})
        unknown = sorted(set(options) - set(cls.names()))
        if unknown:
            raise ValueError(
                f"tracking: unknown option(s) {', '.join(repr(u) for u in unknown)}; "
                f"valid options are {', '.join(cls.names())}"
            )
        return cls(**options)

    def replace(self, **changes: Any) -> TrackingOptions:
        """A copy with some options changed (unknown names raise ValueError)."""
        return TrackingOptions.from_kwargs({**self.to_dict(), **changes})

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    def robot(self, radius: float = 0.0) -> DiffDriveRobot:
        """A :class:`DiffDriveRobot` with these wheel parameters (pose at the origin)."""
        return DiffDriveRobot(
            wheel_base=self.wheel_base,
            max_wheel_speed=self.max_wheel_speed,
            radius=self.robot_radius if self.robot_radius is not None else radius,
            left_wheel_scale=self.left_wheel_scale,
            right_wheel_scale=self.right_wheel_scale,
        )

    def effective_max_angular_speed(self) -> float:
        return min(self.max_angular_speed, 2.0 * self.max_wheel_speed / self.wheel_base)


# --------------------------------------------------------------------------------------------
# waypoints
# --------------------------------------------------------------------------------------------
@dataclass
class Waypoints:
    """A resampled path.

    Attributes
    ----------
    points
        ``(K, 2)`` waypoints; the first is the path's start, the last its end.
    segment
        ``(K,)`` index of the path segment each waypoint lies on; a path vertex ``i > 0``
        belongs to segment ``i - 1`` (the one that ends in it). The stretch from waypoint
        ``j - 1`` to ``j`` lies on segment ``segment[j]``.
    vertex
        ``(K,)`` index of the (deduplicated) path vertex a waypoint is, or -1 for inserted ones.
    path
        The path with consecutive duplicate points removed, ``(N', 2)``.
    path_index
        ``(N,)`` index into ``path`` of every point of the original path.
    """

    points: np.ndarray
    segment: np.ndarray
    vertex: np.ndarray
    path: np.ndarray
    path_index: np.ndarray


def resample_path(path: ArrayLike, spacing: float) -> Waypoints:
    """Insert points on every segment so that consecutive waypoints are at most ``spacing`` apart.

    The path's vertices are kept (corners are never cut by resampling); consecutive duplicate
    points are removed first.

    Raises
    ------
    ValueError
        If the path is empty, not ``(N, 2)``, not finite, or ``spacing <= 0``.
    """
    pts = _as_points(path, "path")
    if len(pts) == 0:
        raise ValueError("path: is empty; nothing to track")
    if not (spacing > 0.0 and math.isfinite(spacing)):
        raise ValueError(f"waypoint_spacing: must be a finite number > 0, got {spacing!r}")
    keep = np.ones(len(pts), dtype=bool)
    if len(pts) > 1:
        keep[1:] = np.linalg.norm(np.diff(pts, axis=0), axis=1) > _DUP_EPS
    path_index = np.cumsum(keep) - 1
    clean = pts[keep]
    out = [clean[:1]]
    seg = [np.zeros(1, dtype=np.int64)]
    vertex = [np.zeros(1, dtype=np.int64)]
    for s in range(len(clean) - 1):
        a, b = clean[s], clean[s + 1]
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / spacing - 1e-9))
        t = np.arange(1, n + 1, dtype=float) / n
        piece = a + t[:, None] * (b - a)
        piece[-1] = b
        out.append(piece)
        seg.append(np.full(n, s, dtype=np.int64))
        v = np.full(n, -1, dtype=np.int64)
        v[-1] = s + 1
        vertex.append(v)
    return Waypoints(np.concatenate(out), np.concatenate(seg), np.concatenate(vertex), clean, path_index)


def _as_points(points: ArrayLike, name: str) -> np.ndarray:
    a = np.asarray(points, dtype=float)
    if a.size == 0:
        return np.zeros((0, 2))
    if a.ndim != 2 or a.shape[1] < 2:
        raise ValueError(f"{name}: must be an (N, 2) array of points, got shape {a.shape}")
    a = np.ascontiguousarray(a[:, :2])
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: contains NaN or infinity")
    return a


def _turn_angles(path: np.ndarray) -> np.ndarray:
    """Absolute turn angle at every vertex (0 at both ends)."""
    turns = np.zeros(len(path))
    if len(path) >= 3:
        d = np.diff(path, axis=0)
        cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
        dot = np.sum(d[:-1] * d[1:], axis=1)
        turns[1:-1] = np.abs(np.arctan2(cross, dot))
    return turns


# --------------------------------------------------------------------------------------------
# simulation
# --------------------------------------------------------------------------------------------
@dataclass
class Simulation:
    """What :func:`simulate` returns.

    Attributes
    ----------
    trajectory
        ``(M, 3)`` poses ``(x, y, theta)``, the start pose first.
    times
        ``(M,)`` time of each pose (s).
    wheel_speeds
        ``(M - 1, 2)`` commanded ``(v_left, v_right)`` applied from pose ``k`` to ``k + 1``.
    segment_window
        ``(M, 2)`` range of path segments (inclusive) the robot is between at each pose, used
        for the cross-track error.
    waypoints
        The resampled path the tracker followed.
    milestones
        Waypoint indices that had to be reached within ``goal_tolerance`` (inside their cell).
    completed
        The robot met the stop condition at the final waypoint.
    timed_out
        The time budget ran out first.
    duration_s
        Time of the last pose (the arrival time when ``completed``).
    max_time_s
        The time budget that applied (``options.max_time_s`` or the automatic one).
    options
        The options used.
    robot_radius
        Radius of the simulated robot (m).
    waypoint_times
        ``(K,)`` time (s) the tracker reached each waypoint (the first at 0; a waypoint is
        reached when the tracker switches past it, or stops at it as the last); NaN for the
        waypoints it never reached.
    """

    trajectory: np.ndarray
    times: np.ndarray
    wheel_speeds: np.ndarray
    segment_window: np.ndarray
    waypoints: Waypoints
    milestones: list[int]
    completed: bool
    timed_out: bool
    duration_s: float
    max_time_s: float
    options: TrackingOptions
    robot_radius: float = 0.0
    waypoint_times: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def path(self) -> np.ndarray:
        """The planned path (duplicates removed)."""
        return self.waypoints.path

    @property
    def steps(self) -> int:
        """Number of simulation steps taken."""
        return len(self.trajectory) - 1


def default_max_time(path: np.ndarray, options: TrackingOptions) -> float:
    """The automatic time budget (s) used when ``max_time_s`` is ``None``."""
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))) if len(path) > 1 else 0.0
    turning = float(np.sum(_turn_angles(path))) + math.pi
    return (
        20.0 + 3.0 * length / options.max_linear_speed + 2.0 * turning / options.effective_max_angular_speed()
    )


def _inside(rect: Rect, x: float, y: float) -> bool:
    return rect[0] + INSIDE_EPS < x < rect[2] - INSIDE_EPS and rect[1] + INSIDE_EPS < y < rect[3] - INSIDE_EPS


def simulate(
    path: ArrayLike,
    options: TrackingOptions | Mapping[str, Any] | None = None,
    *,
    milestones: Mapping[int, Rect | None] | Sequence[int] | None = None,
    start_pose: Sequence[float] | None = None,
    robot: DiffDriveRobot | None = None,
    precise: Sequence[int] | None = None,
    headings: Mapping[int, tuple[float, float]] | None = None,
) -> Simulation:
    """Drive the robot along ``path`` with the PID tracker.

    Parameters
    ----------
    path
        ``(N, 2)`` planned path; the robot starts at ``path[0]`` unless ``start_pose`` says
        otherwise.
    options
        :class:`TrackingOptions` or a mapping of option names (default options if ``None``).
    milestones
        Path vertex indices the robot must reach within ``goal_tolerance`` before moving on
        (instead of switching at ``switch_radius``), optionally mapped to a rectangle
        ``(xmin, ymin, xmax, ymax)`` the robot must also be inside (the target cell of a
        route stage). The last vertex is always a milestone (the goal).
    start_pose
        ``(x, y, theta)``; default ``path[0]`` with ``options.start_theta`` (or the direction
        of the first segment).
    robot
        The robot (its pose is overwritten by the start pose); default
        ``options.robot()``.
    precise
        Path vertex indices to pass precisely: each is a stop point and counts as reached
        only within ``precise_tolerance`` (what :func:`track_and_verify` does at vertices
        near obstacles).
    headings
        Milestone vertex indices mapped to ``(heading, tolerance)`` (rad): once the robot has
        reached the milestone it turns in place until its heading is within half the tolerance
        of the given heading (docking at a region's ``target_heading``).

    Returns
    -------
    Simulation
        Poses, times, wheel commands and whether the robot arrived.
    """
    opts = options if isinstance(options, TrackingOptions) else TrackingOptions.from_kwargs(options)
    wp = resample_path(path, opts.waypoint_spacing)
    clean = wp.path
    n_clean = len(clean)

    # milestones on the deduplicated path -> waypoint indices
    ms_rect: dict[int, Rect | None] = {}
    if milestones is not None:
        items = milestones.items() if isinstance(milestones, Mapping) else ((i, None) for i in milestones)
        n_path = len(wp.path_index)
        for i, rect in items:
            i = int(i)
            if not -n_path <= i < n_path:
                raise ValueError(
                    f"milestones: vertex index {i} is out of range for a path of {n_path} points"
                )
            ms_rect[int(wp.path_index[i])] = None if rect is None else tuple(float(v) for v in rect)  # type: ignore[assignment]
    ms_rect.setdefault(n_clean - 1, None)
    vertex_wp = np.flatnonzero(wp.vertex >= 0)  # waypoint index of each (deduplicated) vertex
    K = len(wp.points)
    must = np.zeros(K, dtype=bool)
    rect_of: list[Rect | None] = [None] * K
    for vertex, rect in ms_rect.items():
        j = int(vertex_wp[vertex])
        must[j] = True
        rect_of[j] = rect
    milestone_wps = np.flatnonzero(must).tolist()
    exact = np.zeros(K, dtype=bool)
    if precise is not None:
        n_path = len(wp.path_index)
        for i in precise:
            i = int(i)
            if not -n_path <= i < n_path:
                raise ValueError(f"precise: vertex index {i} is out of range for a path of {n_path} points")
            exact[int(vertex_wp[int(wp.path_index[i])])] = True
    # on the segments into and out of a precise vertex the robot turns (almost) in place
    # instead of turning while it drives, which would swing it off the line
    exact_seg = np.zeros(K, dtype=bool)
    for j in map(int, np.flatnonzero(exact)):
        s_in = wp.segment[j]
        exact_seg |= wp.segment == s_in
        if j + 1 < K:
            exact_seg |= wp.segment == wp.segment[j + 1]

    # stop points (milestones and sharp corners) and the along-path distance from each
    # waypoint to the next stop point at or after it
    stop = must | exact
    stop[vertex_wp[_turn_angles(clean) >= opts.turn_in_place_angle]] = True
    pts = wp.points
    piece = np.zeros(K)
    if K > 1:
        piece[1:] = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    arc = np.cumsum(piece)
    next_stop = np.minimum.accumulate(np.where(stop, np.arange(K), K - 1)[::-1])[::-1]
    to_stop = (arc[next_stop] - arc).tolist()

    wx = pts[:, 0].tolist()
    wy = pts[:, 1].tolist()
    # direction of the stretch that ends in each waypoint (for the "passed it" test)
    d = np.zeros((K, 2))
    if K > 1:
        d[1:] = np.diff(pts, axis=0)
    dx = d[:, 0].tolist()
    dy = d[:, 1].tolist()
    seg = wp.segment.tolist()
    seg_before = [seg[0], *seg[:-1]]  # segment of the stretch ending in waypoint j - 1
    must_l = must.tolist()
    heading_of: list[tuple[float, float] | None] = [None] * K
    if headings:
        n_path = len(wp.path_index)
        for i, (h, htol) in headings.items():
            i = int(i)
            if not -n_path <= i < n_path:
                raise ValueError(f"headings: vertex index {i} is out of range for a path of {n_path} points")
            j = int(vertex_wp[int(wp.path_index[i])])
            if not must[j]:
                raise ValueError(f"headings: vertex {i} is not a milestone")
            heading_of[j] = (float(h), 0.5 * float(htol))

    if robot is None:
        robot = opts.robot()
    if start_pose is None:
        if opts.start_theta is not None:
            theta0 = opts.start_theta
        elif K > 1:
            theta0 = math.atan2(wy[1] - wy[0], wx[1] - wx[0])
        else:
            theta0 = 0.0
        start_pose = (wx[0], wy[0], theta0)
    robot.pose = tuple(start_pose)  # type: ignore[assignment]

    pid = PidController(
        opts.kp, opts.ki, opts.kd, opts.integral_limit, opts.effective_max_angular_speed(), angular=True
    )
    max_time = opts.max_time_s if opts.max_time_s is not None else default_max_time(clean, opts)
    dt = opts.dt
    max_steps = max(0, math.ceil(max_time / dt - 1e-9))
    v_max = opts.max_linear_speed
    k_app = opts.approach_gain
    v_min = opts.min_speed
    tip = opts.turn_in_place_angle
    r_switch = opts.switch_radius
    tol = opts.goal_tolerance
    tol_exact = opts.precise_tolerance
    exact_l = exact.tolist()
    exact_seg_l = exact_seg.tolist()
    tip_exact = min(opts.turn_in_place_angle, 0.1)
    last = K - 1

    poses: list[tuple[float, float, float]] = [robot.pose]
    commands: list[tuple[float, float]] = []
    windows: list[tuple[int, int]] = []
    reached_at = [math.nan] * K
    reached_at[0] = 0.0
    target = min(1, last)
    completed = False
    step = 0
    x, y, _ = robot.pose
    while True:
        # --- waypoint switching at the current pose
        before = target
        docking: float | None = None  # the heading to turn to in place, at a docking milestone
        while True:
            ex = wx[target] - x
            ey = wy[target] - y
            dist = math.hypot(ex, ey)
            if must_l[target]:
                rect = rect_of[target]
                reached = dist <= (min(tol, tol_exact) if exact_l[target] else tol) and (
                    rect is None or _inside(rect, x, y)
                )
            elif exact_l[target]:
                reached = dist <= tol_exact
            else:
                reached = dist <= r_switch or (ex * dx[target] + ey * dy[target]) <= 0.0
            if reached and heading_of[target] is not None:
                h, half = heading_of[target]  # type: ignore[misc]
                if abs(wrap_angle(h - robot.theta)) > half:
                    docking = h
                    break
            if not reached:
                break
            reached_at[target] = step * dt
            if target == last:
                completed = True
                break
            target += 1
            pid.reset_derivative()
        windows.append((seg_before[before], seg[target]))
        if completed or step >= max_steps:
            break
        # --- control
        if docking is not None:  # at the target: turn in place to the docking heading
            heading_error = wrap_angle(docking - robot.theta)
            omega = pid.update(heading_error, dt)
            v = 0.0
        else:
            heading_error = wrap_angle(math.atan2(ey, ex) - robot.theta)
            omega = pid.update(heading_error, dt)
            v = min(v_max, max(k_app * (dist + to_stop[target]), v_min))
            scale = 1.0 - abs(heading_error) / (tip_exact if exact_seg_l[target] else tip)
            v = v * scale if scale > 0.0 else 0.0
        v_left, v_right = robot.saturate(v, omega)
        commands.append((v_left, v_right))
        x, y, _ = robot.step(v_left, v_right, dt)
        poses.append((x, y, robot.theta))
        step += 1

    trajectory = np.array(poses, dtype=float)
    times = np.arange(len(poses), dtype=float) * dt
    return Simulation(
        trajectory=trajectory,
        times=times,
        wheel_speeds=np.array(commands, dtype=float).reshape(-1, 2),
        segment_window=np.array(windows, dtype=np.int64).reshape(-1, 2),
        waypoints=wp,
        milestones=milestone_wps,
        completed=completed,
        timed_out=not completed,
        duration_s=float(times[-1]),
        max_time_s=float(max_time),
        options=opts,
        robot_radius=robot.radius,
        waypoint_times=np.array(reached_at, dtype=float),
    )


# --------------------------------------------------------------------------------------------
# cross-track error
# --------------------------------------------------------------------------------------------
def _point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances from points ``p`` (M, 2) to segment ``[a, b]``."""
    d = b - a
    dd = float(d @ d)
    if dd == 0.0:
        to_a: np.ndarray = np.linalg.norm(p - a, axis=1)
        return to_a
    t = np.clip(((p - a) @ d) / dd, 0.0, 1.0)
    out: np.ndarray = np.linalg.norm(p - (a + t[:, None] * d), axis=1)
    return out


def cross_track_errors(
    points: ArrayLike, path: ArrayLike, segment_window: ArrayLike | None = None
) -> np.ndarray:
    """Distance from each point to the planned path.

    Parameters
    ----------
    points
        ``(M, 2)`` positions (extra columns such as theta are ignored).
    path
        ``(N, 2)`` planned path.
    segment_window
        Optional ``(M, 2)`` inclusive ranges of path segments, non-decreasing in both columns
        (what :func:`simulate` records): the error of point ``k`` is its distance to segments
        ``window[k, 0] .. window[k, 1]``, i.e. to the part of the path the robot is on, so a
        robot that drives past a fold of the path is not credited with the far side. Without
        it, the distance to the whole path.

    Returns
    -------
    numpy.ndarray
        ``(M,)`` errors in metres.
    """
    p = _as_points(points, "points")
    q = _as_points(path, "path")
    m = len(p)
    if m == 0:
        return np.zeros(0)
    if len(q) == 0:
        raise ValueError("path: is empty")
    if len(q) == 1:
        to_q: np.ndarray = np.linalg.norm(p - q[0], axis=1)
        return to_q
    err = np.full(m, np.inf)
    if segment_window is not None:
        w = np.asarray(segment_window, dtype=np.int64).reshape(-1, 2)
        if len(w) != m:
            raise ValueError(f"segment_window: has {len(w)} rows for {m} points")
        lo, hi = w[:, 0], w[:, 1]
        if np.any(np.diff(lo) < 0) or np.any(np.diff(hi) < 0) or np.any(lo > hi):
            raise ValueError("segment_window: ranges must be non-decreasing with lo <= hi")
        n_seg = len(q) - 1
        lo = np.clip(lo, 0, n_seg - 1)
        hi = np.clip(hi, 0, n_seg - 1)
        for s in range(int(lo.min()), int(hi.max()) + 1):
            k0 = int(np.searchsorted(hi, s, side="left"))
            k1 = int(np.searchsorted(lo, s, side="right"))
            if k0 < k1:
                err[k0:k1] = np.minimum(err[k0:k1], _point_segment_distance(p[k0:k1], q[s], q[s + 1]))
        return err
    a = q[:-1]
    d = q[1:] - a
    dd = np.maximum(np.sum(d * d, axis=1), 1e-300)
    chunk = max(1, 2_000_000 // len(a))
    for k0 in range(0, m, chunk):
        pk = p[k0 : k0 + chunk, None, :]
        t = np.clip(np.sum((pk - a) * d, axis=2) / dd, 0.0, 1.0)
        dist = np.linalg.norm(pk - (a + t[..., None] * d), axis=2)
        err[k0 : k0 + chunk] = dist.min(axis=1)
    return err


# --------------------------------------------------------------------------------------------
# verification
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class CollisionInfo:
    """Where and when the driven robot first touches an obstacle or leaves the workspace.

    Attributes
    ----------
    time_s
        Time of first contact (s), interpolated within the step.
    position
        Robot centre at first contact ``(x, y)``.
    step
        Index of the pose that starts the colliding step.
    obstacle
        Obstacle name, or ``"workspace boundary"``.
    obstacle_index
        Index into the map's obstacles, -1 for the boundary.
    """

    time_s: float
    position: tuple[float, float]
    step: int
    obstacle: str
    obstacle_index: int

    def to_dict(self) -> dict[str, Any]:
        return {
            "time_s": self.time_s,
            "position": list(self.position),
            "step": self.step,
            "obstacle": self.obstacle,
            "obstacle_index": self.obstacle_index,
        }


@dataclass
class TrackingReport:
    """The verdict on a driven trajectory.

    Attributes
    ----------
    passed
        All checks passed: no collision (the robot's disc keeps its exact distance from every
        obstacle and the workspace boundary, less ``collision_tolerance``), its label trace
        is accepted by the task's DFA, it ended in the final goal, the tracker finished in
        time and (if ``cross_track_limit`` is set) the cross-track error stayed within it.
    reason
        ``"ok"`` or the failures, joined by ``"; "`` (each says what, where and when).
    failures
        The individual failure messages.
    trajectory
        ``(M, 3)`` driven poses ``(x, y, theta)``.
    times
        ``(M,)`` time of each pose (s).
    wheel_speeds
        ``(M - 1, 2)`` commanded wheel speeds.
    path
        The planned path ``(N, 2)``.
    waypoints
        The resampled waypoints the tracker followed ``(K, 2)``.
    cross_track_error
        ``(M,)`` distance of each pose to the planned path (m).
    max_cross_track_error, rms_cross_track_error
        Their maximum and root mean square (m).
    max_cross_track_time_s, max_cross_track_position
        When and where the maximum occurred.
    duration_s
        Completion time (s): time of the last pose.
    reached_goal
        The final position is within ``goal_tolerance`` of the path's end and has the label
        of the path's final cell.
    completed, timed_out
        Whether the tracker met its stop condition / ran out of ``max_time_s``.
    final_distance
        Distance from the final position to the path's end (m).
    label_trace
        The letter of each cell the driven trajectory passes through, in order: the sorted
        names of the regions it visits (the robot's centre in their visit areas, see
        ``visit_depth``), then, each with a trailing ``"?"``, those it is in without visiting
        them.
    cell_trace
        The cells themselves, one per letter of ``label_trace``; -1 for a stretch outside
        every cell (by an obstacle corner, where the disc is clear of the obstacle but the
        centre is inside the rectangle the obstacle was grown into for the cells): its letter
        is read from the regions (and visit areas) containing it.
    cell_entry_times
        Approximate time the trajectory entered each cell of ``cell_trace`` (s).
    dfa_states
        DFA state after each letter of the label trace (the initial state first); -1 where a
        band letter leaves it open between several states (see ``dfa_state_sets``).
    dfa_state_sets
        The DFA states possible after each letter: a band letter (``"name?"``) is read both
        ways, as :func:`ltlplan.labels.visit_run` does.
    accepted
        The DFA accepts the label trace under every reading of its band letters.
    collision
        :class:`CollisionInfo` of the first collision, or ``None``.
    off_route_cells
        Cells the robot visited that are not on the high-level route (informational; the
        DFA check decides).
    distance_travelled, path_length
        Length of the driven and of the planned path (m).
    steps
        Simulation steps.
    robot_radius
        Radius of the robot disc that was checked (m).
    min_obstacle_distance
        Smallest distance from the robot's disc to an obstacle or the workspace boundary
        along the driven trajectory (m; exact, swept between poses; negative: overlap). A
        collision is an overlap beyond ``collision_tolerance``.
    min_obstacle_distance_time_s, min_obstacle_distance_position
        When and where (robot centre, end of the step) it occurred.
    nearest_obstacle
        Name of the obstacle it is measured to, or ``"workspace boundary"``.
    options
        The tracking options used.
    waypoint_times
        ``(K,)`` time (s) the tracker reached each of ``waypoints`` (NaN: never), from the
        simulation; empty for a trajectory verified as a plain array.
    """

    passed: bool
    reason: str
    failures: list[str]
    trajectory: np.ndarray
    times: np.ndarray
    wheel_speeds: np.ndarray
    path: np.ndarray
    waypoints: np.ndarray
    cross_track_error: np.ndarray
    max_cross_track_error: float
    rms_cross_track_error: float
    max_cross_track_time_s: float
    max_cross_track_position: tuple[float, float]
    duration_s: float
    reached_goal: bool
    completed: bool
    timed_out: bool
    final_distance: float
    label_trace: list[list[str]]
    cell_trace: list[int]
    cell_entry_times: list[float | None]
    dfa_states: list[int]
    accepted: bool
    collision: CollisionInfo | None
    off_route_cells: list[int]
    distance_travelled: float
    path_length: float
    steps: int
    robot_radius: float
    min_obstacle_distance: float = math.inf
    min_obstacle_distance_time_s: float = 0.0
    min_obstacle_distance_position: tuple[float, float] = (math.nan, math.nan)
    nearest_obstacle: str = ""
    dfa_state_sets: list[list[int]] = field(default_factory=list)
    options: TrackingOptions = field(default_factory=TrackingOptions)
    waypoint_times: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def summary(self) -> str:
        """One line: verdict, errors, time."""
        verdict = "PASSED" if self.passed else "FAILED"
        return (
            f"tracking {verdict}: {self.reason}; cross-track max {self.max_cross_track_error:.3f} m, "
            f"rms {self.rms_cross_track_error:.3f} m; closest to obstacles "
            f"{self.min_obstacle_distance:.3f} m ({self.nearest_obstacle}); "
            f"{self.duration_s:.2f} s, {self.steps} steps"
        )

    def to_dict(self, *, arrays: bool = True) -> dict[str, Any]:
        """JSON-serialisable data (``arrays=False`` leaves out the per-pose arrays)."""

        def num(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        d: dict[str, Any] = {
            "passed": self.passed,
            "reason": self.reason,
            "failures": list(self.failures),
            "max_cross_track_error": num(self.max_cross_track_error),
            "rms_cross_track_error": num(self.rms_cross_track_error),
            "max_cross_track_time_s": num(self.max_cross_track_time_s),
            "max_cross_track_position": [num(v) for v in self.max_cross_track_position],
            "duration_s": self.duration_s,
            "reached_goal": self.reached_goal,
            "completed": self.completed,
            "timed_out": self.timed_out,
            "final_distance": num(self.final_distance),
            "label_trace": [list(x) for x in self.label_trace],
            "cell_trace": list(self.cell_trace),
            "cell_entry_times": [None if t is None else float(t) for t in self.cell_entry_times],
            "dfa_states": list(self.dfa_states),
            "dfa_state_sets": [list(x) for x in self.dfa_state_sets],
            "accepted": self.accepted,
            "collision": None if self.collision is None else self.collision.to_dict(),
            "off_route_cells": list(self.off_route_cells),
            "distance_travelled": self.distance_travelled,
            "path_length": self.path_length,
            "steps": self.steps,
            "robot_radius": self.robot_radius,
            "min_obstacle_distance": num(self.min_obstacle_distance),
            "min_obstacle_distance_time_s": self.min_obstacle_distance_time_s,
            "min_obstacle_distance_position": [num(v) for v in self.min_obstacle_distance_position],
            "nearest_obstacle": self.nearest_obstacle,
            "options": self.options.to_dict(),
        }
        if arrays:
            d["trajectory"] = self.trajectory.tolist()
            d["times"] = self.times.tolist()
            d["wheel_speeds"] = self.wheel_speeds.tolist()
            d["cross_track_error"] = self.cross_track_error.tolist()
            d["path"] = self.path.tolist()
            d["waypoints"] = self.waypoints.tolist()
            d["waypoint_times"] = [num(float(t)) for t in self.waypoint_times]
        return d


# --------------------------------------------------------------------------------------------
# exact distances to obstacles along a driven trajectory, and its label trace
# --------------------------------------------------------------------------------------------
_INDEX_CACHE: dict[int, tuple[Any, RectDistance]] = {}


def _obstacle_index(core_map: Any) -> RectDistance:
    """The broad phase over a map's obstacle rectangles (kept for the last few maps)."""
    hit = _INDEX_CACHE.get(id(core_map))
    if hit is not None and hit[0] is core_map:
        return hit[1]
    rects = np.array([o.rect for o in core_map.obstacles], dtype=float).reshape(-1, 4)
    index = RectDistance(rects)
    if len(_INDEX_CACHE) >= 8:
        _INDEX_CACHE.pop(next(iter(_INDEX_CACHE)))
    _INDEX_CACHE[id(core_map)] = (core_map, index)
    return index


@dataclass
class StepDistances:
    """Per step ``points[i] -> points[i + 1]`` of a polyline (one entry for a single point):
    the exact distance from the robot's centre to the nearest obstacle rectangle and to the
    workspace boundary (what :func:`obstacle_distances` returns).

    Attributes
    ----------
    obstacle_distance
        Smallest signed distance from the step to an obstacle rectangle (m; negative: the
        centre enters the rectangle, by that depth); ``inf`` where no obstacle lies within
        ``reach``.
    obstacle
        Index of that obstacle in the map (-1 where none).
    boundary_distance
        Smallest signed distance from the step to the workspace boundary (m; negative outside).
    reach
        Distance up to which obstacles were searched; the smallest ``obstacle_distance`` of the
        polyline is always found.
    """

    obstacle_distance: np.ndarray
    obstacle: np.ndarray
    boundary_distance: np.ndarray
    reach: float

    def clearance(self, radius: float) -> np.ndarray:
        """Distance from the robot's disc to the nearest obstacle or the boundary, per step
        (m; negative: overlap)."""
        out: np.ndarray = np.minimum(self.obstacle_distance, self.boundary_distance) - radius
        return out

    @property
    def obstacle_is_nearest(self) -> np.ndarray:
        return (self.obstacle >= 0) & (self.obstacle_distance <= self.boundary_distance)

    def name(self, core_map: Any, k: int) -> str:
        if self.obstacle_is_nearest[k]:
            return str(core_map.obstacles[int(self.obstacle[k])].name)
        return "workspace boundary"

    def first_contact(self, core_map: Any, k: int, a: np.ndarray, b: np.ndarray, threshold: float) -> float:
        """Smallest fraction f of step k (from a to b) at which the centre comes closer than
        ``threshold`` to what is nearest on that step (bisection on the exact distance)."""
        if self.obstacle_is_nearest[k]:
            rect = np.asarray(core_map.obstacles[int(self.obstacle[k])].rect, dtype=float)[None, :]

            def dist(f: float) -> float:
                return float(
                    segment_rect_distance(a[None, :], (a + f * (b - a))[None, :], rect, signed=True)[0]
                )

        else:
            bounds = tuple(float(v) for v in core_map.workspace)

            def dist(f: float) -> float:
                return float(boundary_distance(a[None, :], (a + f * (b - a))[None, :], bounds)[0])  # type: ignore[arg-type]

        if dist(0.0) < threshold:
            return 0.0
        lo, hi = 0.0, 1.0
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            if dist(mid) < threshold:
                hi = mid
            else:
                lo = mid
        return hi


def obstacle_distances(core_map: Any, points: ArrayLike) -> StepDistances:
    """Exact distances from every step of a polyline to the map's obstacles and boundary.

    The distance is the planner's: Euclidean distance from the segment the robot's centre
    sweeps to each obstacle rectangle (so a disc of radius ``r`` touches an obstacle when it is
    below ``r``; corners are round). A uniform grid finds the candidates
    (:class:`~ltlplan.control.clearance.RectDistance`).
    """
    p = _as_points(points, "points")
    if len(p) == 0:
        raise ValueError("points: empty")
    index = _obstacle_index(core_map)
    radius = float(core_map.robot_radius)
    near = index.nearest(p, reach=max(1.0, 4.0 * radius))
    a = p[:-1] if len(p) > 1 else p
    b = p[1:] if len(p) > 1 else p
    wall = boundary_distance(a, b, tuple(float(v) for v in core_map.workspace))  # type: ignore[arg-type]
    return StepDistances(near.distance, near.obstacle, wall, near.reach)


def _rect(r: Sequence[float]) -> Rect:
    """``[x0, y0, x1, y1]`` as a :data:`Rect` of floats."""
    x0, y0, x1, y1 = (float(v) for v in r)
    return (x0, y0, x1, y1)


def _in_pieces(m: np.ndarray, pieces: Sequence[Rect]) -> bool:
    """Whether point m lies in the union of rectangles with disjoint interiors as a region:
    strictly inside one, or on the seam of two (the union's interior); not on its outline."""
    closed = 0
    for r in pieces:
        if r[0] <= m[0] <= r[2] and r[1] <= m[1] <= r[3]:
            if r[0] < m[0] < r[2] and r[1] < m[1] < r[3]:
                return True
            closed += 1
            if closed >= 2:
                return True
    return False


def _letter_at(
    m: np.ndarray, regions: Sequence[tuple[str, Sequence[Rect], Sequence[Rect]]]
) -> tuple[str, ...]:
    """The three-valued letter at point m: visited regions, then the others containing it + '?'.
    ``regions``: (name, the region's rectangles, its visit area's rectangles)."""
    inside = [(n, v) for n, r, v in regions if _in_pieces(m, r)]
    sure = sorted(n for n, v in inside if _in_pieces(m, v))
    band = sorted(n + "?" for n, v in inside if not _in_pieces(m, v))
    return tuple(sure + band)


def _letters_along(
    a: np.ndarray,
    b: np.ndarray,
    regions: Sequence[tuple[str, Sequence[Rect], Sequence[Rect]]],
    blocks: np.ndarray | None = None,
) -> list[tuple[str, ...]]:
    """The letters (regions and visit areas containing them) of the points of segment [a, b],
    in order along it. ``regions``: (name, its rectangles, its visit area's rectangles; one
    each for a rectangle region, the pieces of a polygon region). ``blocks`` (an (K, 4) array of
    rectangles, optional): only the parts of the segment inside one of them count (the parts
    outside every cell, where the obstacles were grown into rectangles)."""
    d = b - a
    cuts = {0.0, 1.0}
    edges: list[tuple[Sequence[float], Sequence[float]]] = [
        (p, p) for _, rs, vs in regions for p in (*rs, *vs)
    ]
    if blocks is not None:
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        near = blocks[
            (blocks[:, 0] <= hi[0])
            & (blocks[:, 2] >= lo[0])
            & (blocks[:, 1] <= hi[1])
            & (blocks[:, 3] >= lo[1])
        ]
        edges += [(tuple(x), tuple(x)) for x in near.tolist()]
    else:
        near = None
    for r, v in edges:
        for k in (0, 1):
            if d[k] != 0.0:
                for edge in (r[k], r[k + 2], v[k], v[k + 2]):
                    f = (edge - a[k]) / d[k]
                    if 0.0 < f < 1.0:
                        cuts.add(float(f))
    out: list[tuple[str, ...]] = []
    for t0, t1 in itertools.pairwise(sorted(cuts)):  # cuts holds 0 and 1
        m = a + 0.5 * (t0 + t1) * d
        if near is not None and not np.any(
            (near[:, 0] < m[0]) & (m[0] < near[:, 2]) & (near[:, 1] < m[1]) & (m[1] < near[:, 3])
        ):
            continue  # inside a cell: the cell's letter covers it
        letter = _letter_at(m, regions)
        if not out or out[-1] != letter:
            out.append(letter)
    return out


def _trace(
    decomposition: _core.Decomposition, core_map: Any, pts: np.ndarray
) -> tuple[list[int], list[list[str]], list[int | None]]:
    """Cells, letters and entry points (indices into ``pts``, ``None`` if crossed between two
    points) of a polyline's label trace.

    Inside the cells this is the core's trace (one letter per visited cell). A stretch outside
    every cell (cell -1: the robot's centre by an obstacle corner, where the disc is clear of
    the obstacle but inside the rectangle the obstacle was grown into) gets the letter of the
    regions containing it; a stretch with the letter of the cell before or after it adds
    nothing (it is part of the same visit).
    """
    cells = [int(c) for c in decomposition.trace_polyline(pts)]
    if -1 not in cells:
        located = np.asarray(decomposition.locate_many(pts))
        run_starts = (
            np.flatnonzero(np.r_[True, located[1:] != located[:-1]]) if len(located) else np.zeros(0, int)
        )
        run_cells = located[run_starts].tolist()
        entries: list[int | None] = []
        j = 0
        for c in cells:
            k = j
            while k < len(run_cells) and run_cells[k] != c:
                k += 1
            if k < len(run_cells):
                entries.append(int(run_starts[k]))
                j = k + 1
            else:
                entries.append(None)
        return cells, [list(decomposition.visit_label_names(c)) for c in cells], entries
    regions = [
        (
            str(r.name),
            [_rect(p) for p in r.pieces],
            [_rect(p) for p in vp],
        )
        for r, vp in zip(core_map.regions, decomposition.visit_pieces, strict=True)
    ]
    radius = float(core_map.robot_radius)
    blocks = np.array([tuple(o.rect) for o in core_map.obstacles], dtype=float).reshape(-1, 4)
    blocks = blocks + np.array([-radius, -radius, radius, radius])
    x0, y0, x1, y1 = (float(v) for v in core_map.workspace)
    big = 1.0 + max(x1 - x0, y1 - y0)
    outside = [  # beyond the configuration bounds (the workspace shrunk by the radius)
        (x0 - big, y0 - big, x0 + radius, y1 + big),
        (x1 - radius, y0 - big, x1 + big, y1 + big),
        (x0 - big, y0 - big, x1 + big, y0 + radius),
        (x0 - big, y1 - radius, x1 + big, y1 + big),
    ]
    blocks = np.vstack([blocks, np.array(outside, dtype=float)])
    letter_of: dict[int, tuple[str, ...]] = {}

    def cell_letter(c: int) -> tuple[str, ...]:
        if c not in letter_of:
            letter_of[c] = tuple(decomposition.visit_label_names(c))
        return letter_of[c]

    items: list[tuple[int, tuple[str, ...], int]] = []

    def push(c: int, letter: tuple[str, ...], k: int) -> None:
        if items and items[-1][1] == letter and (items[-1][0] == c or c == -1):
            return  # the same cell, or a gap continuing the visit before it
        if c >= 0 and items and items[-1][0] == -1 and items[-1][1] == letter:
            k = items[-1][2]
            items.pop()  # a gap that is the start of this cell's visit
            if items and items[-1][0] == c:
                return
        items.append((c, letter, k))

    steps = [(pts[k], pts[k + 1], k) for k in range(len(pts) - 1)] if len(pts) > 1 else [(pts[0], pts[0], 0)]
    for a, b, k in steps:
        for c in decomposition.trace_polyline(np.array([a, b])):
            c = int(c)
            if c >= 0:
                push(c, cell_letter(c), k)
            else:
                for letter in _letters_along(a, b, regions, blocks):
                    push(-1, letter, k)
    return [c for c, _, _ in items], [list(x) for _, x, _ in items], [k for _, _, k in items]


def _dedupe(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points without consecutive duplicates and the original index of each kept point."""
    if len(points) <= 1:
        return points, np.arange(len(points))
    keep = np.ones(len(points), dtype=bool)
    keep[1:] = np.any(np.diff(points, axis=0) != 0.0, axis=1)
    idx = np.flatnonzero(keep)
    return points[idx], idx


def _fmt_point(p: Sequence[float]) -> str:
    return f"({p[0]:.3f}, {p[1]:.3f})"


def _fmt_letter(names: Sequence[str]) -> str:
    return "{" + ", ".join(names) + "}"


def verify_trajectory(
    trajectory: Simulation | ArrayLike,
    decomposition: _core.Decomposition,
    dfa: _core.Dfa,
    *,
    path: ArrayLike | None = None,
    times: ArrayLike | None = None,
    options: TrackingOptions | Mapping[str, Any] | None = None,
    route_cells: Sequence[int] | None = None,
) -> TrackingReport:
    """Verify a driven trajectory against the map and the task.

    Parameters
    ----------
    trajectory
        A :class:`Simulation` (its path, times, options and cross-track windows are used),
        or an ``(M, 2)`` / ``(M, 3)`` array of positions / poses.
    decomposition
        The core cell decomposition the plan was made on (its map gives obstacles, regions
        and the robot radius). Collisions are decided by the exact distance from every step
        of the trajectory to every obstacle rectangle (:func:`obstacle_distances`), as the
        planner decides them, less ``collision_tolerance``.
    dfa
        The task's core DFA.
    path
        The planned path (required with a plain array; ignored with a Simulation).
    times
        Time of each pose (default ``k * options.dt``; ignored with a Simulation).
    options
        Tracking options (``robot_radius``, ``goal_tolerance``, ``cross_track_limit``,
        ``collision_tolerance``, ``dt``); ignored with a Simulation, which carries its own.
    route_cells
        Cells of the high-level route; visits to other cells are listed in
        ``off_route_cells``.

    Returns
    -------
    TrackingReport
    """
    core_map = decomposition.map
    map_radius = float(core_map.robot_radius)
    if isinstance(trajectory, Simulation):
        sim = trajectory
        opts = sim.options
        poses = sim.trajectory
        plan_path = sim.path
        t = sim.times
        window: np.ndarray | None = sim.segment_window
        completed, timed_out = sim.completed, sim.timed_out
        wheel = sim.wheel_speeds
        wps = sim.waypoints.points
        wp_times = sim.waypoint_times
    else:
        opts = options if isinstance(options, TrackingOptions) else TrackingOptions.from_kwargs(options)
        raw = np.asarray(trajectory, dtype=float)
        if raw.ndim != 2 or raw.shape[1] not in (2, 3) or len(raw) == 0:
            raise ValueError(f"trajectory: must be a non-empty (M, 2) or (M, 3) array, got shape {raw.shape}")
        if not np.all(np.isfinite(raw)):
            raise ValueError("trajectory: contains NaN or infinity")
        poses = raw if raw.shape[1] == 3 else np.column_stack([raw, np.zeros(len(raw))])
        if path is None:
            raise ValueError("path: the planned path is required to verify a trajectory given as an array")
        plan_path = _as_points(path, "path")
        if len(plan_path) == 0:
            raise ValueError("path: is empty")
        t = np.arange(len(poses), dtype=float) * opts.dt if times is None else np.asarray(times, dtype=float)
        if t.shape != (len(poses),):
            raise ValueError(f"times: must have one entry per pose ({len(poses)}), got shape {t.shape}")
        window = None
        completed, timed_out = True, False
        wheel = np.zeros((0, 2))
        wps = plan_path
        wp_times = np.zeros(0)
    if opts.robot_radius is not None:
        radius = float(opts.robot_radius)
    elif isinstance(trajectory, Simulation):
        radius = max(map_radius, trajectory.robot_radius)  # a robot given to simulate() may be larger
    else:
        radius = map_radius
    if radius < map_radius:
        raise ValueError(
            f"tracking option robot_radius ({radius}) is smaller than the map's robot_radius ({map_radius}); "
            "the cells are built for the map's radius, so set robot_radius in the map instead"
        )
    xy = np.ascontiguousarray(poses[:, :2])
    failures: list[str] = []

    # 1. collisions and clearance: exact disc-vs-rectangle distance along every step
    pts, idx = _dedupe(xy)
    near = obstacle_distances(core_map, pts)
    tol = float(opts.collision_tolerance)
    clear = near.clearance(radius)
    k_min = int(np.argmin(clear))
    k_min_pose = int(idx[min(k_min + 1, len(idx) - 1)]) if len(pts) > 1 else int(idx[0])
    min_obstacle_distance = float(clear[k_min])
    nearest_name = near.name(core_map, k_min)
    collision: CollisionInfo | None = None
    hits = np.flatnonzero(clear < -tol)
    if len(hits):
        i = int(hits[0])
        o = int(near.obstacle[i]) if near.obstacle_is_nearest[i] else -1
        a = pts[i]
        b = pts[i + 1] if i + 1 < len(pts) else pts[i]
        frac = near.first_contact(core_map, i, a, b, radius - tol)
        pos = a + frac * (b - a)
        k0 = int(idx[i])
        k1 = int(idx[i + 1]) if i + 1 < len(pts) else k0
        # the robot moves from pose k1 - 1 to k1 (earlier poses between k0 and k1 - 1 coincide)
        step_k = max(k1 - 1, k0)
        time_s = float(t[step_k] + frac * (t[k1] - t[step_k])) if k1 > step_k else float(t[k0])
        name = core_map.obstacles[o].name if o >= 0 else "workspace boundary"
        collision = CollisionInfo(time_s, (float(pos[0]), float(pos[1])), step_k, name, o)
        what = f"obstacle '{name}'" if o >= 0 else "the workspace boundary"
        failures.append(
            f"collision: the robot (radius {radius:g} m) touches {what} at t={time_s:.2f} s, "
            f"position {_fmt_point(pos)} (overlap {-float(clear[i]) * 1e3:.1f} mm, tolerance "
            f"collision_tolerance={tol:g} m)"
        )

    # 2. the label trace of the driven trajectory: one letter per visited cell. Where the
    # robot's centre is outside every cell without touching anything (the cells are the free
    # space less the obstacles grown into rectangles; the disc may pass closer to a corner,
    # as the planner's exact test allows), the letter is the set of regions containing it.
    cells, label_trace, entry_steps = _trace(decomposition, core_map, pts)
    # a region with a target_heading is visited only where the robot also has that heading
    # (within heading_tolerance): elsewhere in its visit area the letter is the band's
    for r, vp in zip(core_map.regions, decomposition.visit_pieces, strict=True):
        if r.target_heading is None:
            continue
        name = str(r.name)
        h, htol = float(r.target_heading), float(r.heading_tolerance)
        for k, letter in enumerate(label_trace):
            if name not in letter:
                continue
            a = entry_steps[k]
            later = [e for e in entry_steps[k + 1 :] if e is not None]
            ok = False
            if a is not None:
                p0 = int(idx[a])
                p1 = int(idx[later[0]]) if later and later[0] < len(idx) else len(poses)
                seg = poses[p0 : max(p1, p0 + 1)]
                inside = np.zeros(len(seg), dtype=bool)
                for vr in vp:  # the visit area's rectangles (one for a rectangle region)
                    inside |= (
                        (vr[0] < seg[:, 0]) & (seg[:, 0] < vr[2]) & (vr[1] < seg[:, 1]) & (seg[:, 1] < vr[3])
                    )
                err = np.abs((seg[:, 2] - h + np.pi) % (2.0 * np.pi) - np.pi)
                ok = bool(np.any(inside & (err <= htol)))
            if not ok:
                sure = sorted(n for n in letter if not n.endswith("?") and n != name)
                band = sorted([n for n in letter if n.endswith("?")] + [name + "?"])
                label_trace[k] = sure + band
    entry_times: list[float | None] = [None if k is None else float(t[idx[k]]) for k in entry_steps]
    free_cells = [c for c in cells if c >= 0]

    # 3. the DFA on the label trace; a band letter ("name?": in the region, not in its visit
    # area) is read both ways and the run keeps every state it may lead to (ltlplan.labels.visit_run)
    qs = frozenset({int(dfa.initial)})
    state_sets = [qs]
    accepted = False
    dfa_failure: str | None = None
    trap = dfa.trap
    accepting = set(dfa.accepting)

    def where(k: int) -> str:
        return f"cell {cells[k]}" if cells[k] >= 0 else "a point outside the cells, by an obstacle corner"

    for k, letter in enumerate(label_trace):
        try:
            qs = frozenset(int(dfa.step(q, c)) for q in qs for c in visit_completions(letter))
        except ValueError:
            dfa_failure = (
                f"task: the trajectory's letter {_fmt_letter(letter)} ({where(k)}) "
                "is not in the DFA's alphabet"
            )
            break
        state_sets.append(qs)
        if trap is not None and trap in qs and dfa_failure is None:
            when = entry_times[k]
            at = f" at t={when:.2f} s" if when is not None else ""
            dfa_failure = (
                f"task violated: entering {where(k)} {_fmt_letter(letter)}{at} sends the DFA to "
                f"its trap state (visited so far: {_fmt_trace(label_trace[: k + 1])})"
            )
    if dfa_failure is None:
        accepted = all(q in accepting for q in qs)
        if not accepted:
            ending = (
                f"DFA state {next(iter(qs))}"
                if len(qs) == 1
                else f"DFA states {sorted(qs)} (a band letter read both ways)"
            )
            dfa_failure = (
                f"task not completed: the label trace {_fmt_trace(label_trace)} ends in non-accepting "
                f"{ending}"
            )
    if dfa_failure is not None:
        failures.append(dfa_failure)

    # 4. the final goal
    end = plan_path[-1]
    final = xy[-1]
    final_distance = float(np.hypot(*(final - end)))
    end_cell = decomposition.locate((float(end[0]), float(end[1])))
    final_cell = decomposition.locate((float(final[0]), float(final[1])))
    same_label = (
        end_cell >= 0
        and final_cell >= 0
        and sorted(decomposition.label_names(end_cell)) == sorted(decomposition.label_names(final_cell))
    )
    reached_goal = final_distance <= opts.goal_tolerance + 1e-12 and same_label
    if not reached_goal:
        goal_label = (
            _fmt_letter(sorted(decomposition.label_names(end_cell))) if end_cell >= 0 else "(no cell)"
        )
        failures.append(
            f"goal not reached: the robot ends at {_fmt_point(final)}, {final_distance:.3f} m from the "
            f"path's end {_fmt_point(end)} (tolerance {opts.goal_tolerance:g} m, "
            f"goal cell label {goal_label})"
        )
    if timed_out:
        failures.append(f"timeout: the tracker did not finish within max_time_s={t[-1]:.1f} s")

    # 5. cross-track error
    err = cross_track_errors(xy, plan_path, window)
    k_max = int(np.argmax(err))
    max_err = float(err[k_max])
    rms = float(np.sqrt(np.mean(err**2)))
    if opts.cross_track_limit is not None and max_err > opts.cross_track_limit:
        failures.append(
            f"cross-track error {max_err:.3f} m at t={t[k_max]:.2f} s, position {_fmt_point(xy[k_max])} "
            f"exceeds cross_track_limit={opts.cross_track_limit:g} m"
        )

    route = set(int(c) for c in route_cells) if route_cells is not None else None
    off_route = sorted({c for c in free_cells if route is not None and c not in route})
    travelled = float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1))) if len(xy) > 1 else 0.0
    plan_len = (
        float(np.sum(np.linalg.norm(np.diff(plan_path, axis=0), axis=1))) if len(plan_path) > 1 else 0.0
    )
    return TrackingReport(
        passed=not failures,
        reason="ok" if not failures else "; ".join(failures),
        failures=failures,
        trajectory=poses,
        times=t,
        wheel_speeds=wheel,
        path=plan_path,
        waypoints=wps,
        cross_track_error=err,
        max_cross_track_error=max_err,
        rms_cross_track_error=rms,
        max_cross_track_time_s=float(t[k_max]),
        max_cross_track_position=(float(xy[k_max, 0]), float(xy[k_max, 1])),
        duration_s=float(t[-1]),
        reached_goal=bool(reached_goal),
        completed=bool(completed),
        timed_out=bool(timed_out),
        final_distance=final_distance,
        label_trace=label_trace,
        cell_trace=cells,
        cell_entry_times=entry_times,
        dfa_states=[next(iter(x)) if len(x) == 1 else -1 for x in state_sets],
        dfa_state_sets=[sorted(x) for x in state_sets],
        accepted=bool(accepted),
        collision=collision,
        off_route_cells=off_route,
        distance_travelled=travelled,
        path_length=plan_len,
        steps=len(poses) - 1,
        robot_radius=radius,
        min_obstacle_distance=min_obstacle_distance,
        min_obstacle_distance_time_s=float(t[k_min_pose]),
        min_obstacle_distance_position=(float(xy[k_min_pose, 0]), float(xy[k_min_pose, 1])),
        nearest_obstacle=nearest_name,
        options=opts,
        waypoint_times=wp_times,
    )


def _fmt_trace(trace: Sequence[Sequence[str]]) -> str:
    return " ".join(_fmt_letter(x) for x in _compress(trace))


def _compress(trace: Sequence[Sequence[str]]) -> list[Sequence[str]]:
    """Drop consecutive repeats (for messages)."""
    out: list[Sequence[str]] = []
    for x in trace:
        if not out or list(out[-1]) != list(x):
            out.append(x)
    return out


# --------------------------------------------------------------------------------------------
# the plan-level entry point
# --------------------------------------------------------------------------------------------
def stage_milestones(result: PlanLike) -> dict[int, Rect | None]:
    """Vertex indices of ``result.path`` where route stages end, mapped to the cell each lies in.

    The robot must actually enter these cells (a stage ends by entering its target cell, which
    changes the DFA state), so the tracker treats them as milestones. The path's end is
    included.
    """
    d = result.decomposition
    path = np.asarray(result.path, dtype=float)
    out: dict[int, Rect | None] = {}
    ends = [np.asarray(st.path, dtype=float)[-1] for st in result.stages if len(st.path)]
    ends.append(path[-1])
    pos = 0
    for e in ends:
        hits = np.flatnonzero(np.all(np.abs(path[pos:] - e) <= 1e-12, axis=1))
        if len(hits) == 0:
            continue
        i = pos + int(hits[0])
        pos = i
        c = -1 if d is None else d.locate((float(e[0]), float(e[1])))
        if d is not None and c >= 0:
            out[i] = _rect(d.cell(c).rect)
    out.setdefault(len(path) - 1, None)
    return out


def docking_headings(
    result: PlanLike, milestones: Mapping[int, Rect | None]
) -> dict[int, tuple[float, float]]:
    """Milestones in the visit area of a region with a ``target_heading``, mapped to
    ``(heading, heading_tolerance)``: there the tracker turns in place before it moves on."""
    d = result.decomposition
    if d is None:
        return {}
    path = np.asarray(result.path, dtype=float)
    regions = list(d.map.regions)
    out: dict[int, tuple[float, float]] = {}
    for i in milestones:
        c = d.locate((float(path[i][0]), float(path[i][1])))
        if c < 0:
            continue
        for r in d.cell(c).visit_indices:
            reg = regions[int(r)]
            if reg.target_heading is not None:
                out[int(i)] = (float(reg.target_heading), float(reg.heading_tolerance))
                break
    return out


def track_and_verify(result: PlanLike, **options: Any) -> TrackingReport:
    """Drive the robot along a solved plan's path and verify the driven trajectory.

    Parameters
    ----------
    result
        A solved plan (:class:`ltlplan.plan.PlanResult`, or any :class:`~.protocols.PlanLike`).
    **options
        :class:`TrackingOptions` fields (``wheel_base``, ``max_wheel_speed``, ``dt``, ``kp``,
        ``ki``, ``kd``, ``integral_limit``, ``waypoint_spacing``, ``switch_radius``,
        ``goal_tolerance``, ``max_time_s``, ...).

    Returns
    -------
    TrackingReport

    Raises
    ------
    ValueError
        For unknown or invalid options, or a plan without a path.
    """
    opts = TrackingOptions.from_kwargs(options)
    path = np.asarray(result.path, dtype=float)
    if len(path) == 0:
        status = getattr(result, "status", "unknown")
        raise ValueError(
            f"tracking: the plan has no path to track (status {status}); plan a solvable task first"
        )
    d, dfa = result.decomposition, result.dfa
    if d is None or dfa is None:
        raise ValueError(
            "tracking: the plan has no decomposition or no DFA (it was not solved); plan a solvable "
            "task first"
        )
    map_radius = float(d.map.robot_radius)
    if opts.robot_radius is not None and opts.robot_radius < map_radius:
        raise ValueError(
            f"tracking option robot_radius ({opts.robot_radius}) is smaller than the map's robot_radius "
            f"({map_radius}); the cells are built for the map's radius, so set robot_radius in the map "
            "instead"
        )
    robot = opts.robot(radius=map_radius)
    precise: list[int] = []
    if opts.precise_clearance > 0.0 and len(path) > 2:
        near = obstacle_distances(d.map, path).clearance(robot.radius)
        tight = near < opts.precise_clearance  # per segment
        precise = [i for i in range(1, len(path) - 1) if tight[i - 1] or tight[i]]
    milestones = stage_milestones(result)
    sim = simulate(
        path,
        opts,
        milestones=milestones,
        robot=robot,
        precise=precise,
        headings=docking_headings(result, milestones),
    )
    route_cells = [c for c, _ in result.route] if result.route else None
    return verify_trajectory(sim, d, dfa, route_cells=route_cells)
