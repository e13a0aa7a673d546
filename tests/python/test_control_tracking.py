"""Path tracking and trajectory verification on small hand-made maps."""

from __future__ import annotations

import itertools
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from conftest import rect_map
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlplan import _core
from ltlplan.control import (
    TrackingOptions,
    cross_track_errors,
    resample_path,
    simulate,
    verify_trajectory,
)

DOCS = Path(__file__).resolve().parents[2] / "docs" / "control.md"


def make_map(obstacles=(), regions=(), radius=0.0, start=(0.5, 1.0), size=5.0):
    return rect_map("test", obstacles, regions, radius, start, size)


def reach_dfa(goal="g"):
    """F goal."""
    return _core.Dfa([goal], [[], [goal]], 2, 0, [1], [[0, 1], [1, 1]])


def reach_avoid_dfa():
    """F g & G !us: state 2 is the trap."""
    return _core.Dfa(["g", "us"], [[], ["g"], ["us"]], 3, 0, [1], [[0, 1, 2], [1, 1, 2], [2, 2, 2]], 2)


def true_dfa():
    """The task 'true' (every trace is accepted)."""
    return _core.Dfa([], [[]], 1, 0, [0], [[0]])


def goal_rect(decomposition, point):
    return tuple(decomposition.cell(decomposition.locate(tuple(point))).rect)


# ------------------------------------------------------------------------------------------
# options
# ------------------------------------------------------------------------------------------
def test_unknown_option_names_raise_value_error_naming_them():
    with pytest.raises(ValueError, match=r"unknown option\(s\) 'k_p', 'speed'.*valid options are wheel_base"):
        TrackingOptions.from_kwargs({"k_p": 1.0, "speed": 2.0, "kp": 1.0})


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"dt": 0.0}, "dt"),
        ({"wheel_base": -0.3}, "wheel_base"),
        ({"kp": -1.0}, "kp"),
        ({"integral_limit": math.inf}, "integral_limit"),
        ({"max_time_s": -1.0}, "max_time_s"),
        ({"robot_radius": -0.1}, "robot_radius"),
        ({"turn_in_place_angle": 4.0}, "turn_in_place_angle"),
        ({"switch_radius": 0.2, "waypoint_spacing": 0.1}, "switch_radius"),
        ({"kd": "fast"}, "kd"),
        ({"goal_tolerance": True}, "goal_tolerance"),
    ],
)
def test_invalid_option_values_name_the_field(kw, field):
    with pytest.raises(ValueError, match=field):
        TrackingOptions.from_kwargs(kw)


def test_options_round_trip_and_replace():
    o = TrackingOptions(kp=3.0)
    assert TrackingOptions.from_kwargs(o.to_dict()) == o
    assert o.replace(ki=0.0).ki == 0.0 and o.replace(ki=0.0).kp == 3.0
    json.dumps(o.to_dict())
    with pytest.raises(ValueError, match="nope"):
        o.replace(nope=1)


def test_docs_list_every_option_with_its_default():
    text = DOCS.read_text(encoding="utf-8")
    for f in TrackingOptions.names():
        default = getattr(TrackingOptions(), f)
        shown = "None" if default is None else f"{default:g}"
        row = re.search(rf"^\|\s*`{f}`\s*\|\s*`?([^|`]+)`?\s*\|", text, flags=re.M)
        assert row, f"docs/control.md has no table row for option {f}"
        assert row.group(1).strip() == shown, (
            f"docs/control.md gives {f} = {row.group(1)!r}, code has {shown}"
        )


# ------------------------------------------------------------------------------------------
# resampling and cross-track error
# ------------------------------------------------------------------------------------------
def test_a_plan_without_decomposition_or_dfa_is_refused_naming_what_is_missing():
    from types import SimpleNamespace

    from ltlplan.control import track_and_verify

    m = make_map(regions=[("g", (3.0, 3.0, 4.0, 4.0))])
    d = m.decompose()
    path = np.array([[0.5, 1.0], [3.5, 3.5]])
    for decomposition, dfa in ((None, reach_dfa()), (d, None)):
        plan = SimpleNamespace(path=path, stages=[], route=[], decomposition=decomposition, dfa=dfa)
        with pytest.raises(ValueError, match="no decomposition or no DFA"):
            track_and_verify(plan)
    solved = SimpleNamespace(path=path, stages=[], route=[], decomposition=d, dfa=reach_dfa())
    assert track_and_verify(solved).accepted


def test_resample_keeps_vertices_and_spacing():
    path = np.array([[0, 0], [1, 0], [1, 0], [1, 0.25], [3, 0.25]], dtype=float)
    wp = resample_path(path, 0.3)
    assert len(wp.path) == 4  # the duplicate is gone
    assert wp.path_index.tolist() == [0, 1, 1, 2, 3]
    gaps = np.linalg.norm(np.diff(wp.points, axis=0), axis=1)
    assert gaps.max() <= 0.3 + 1e-12 and gaps.min() > 0
    for v, p in enumerate(wp.path):
        (j,) = np.flatnonzero(wp.vertex == v)
        assert np.array_equal(wp.points[j], p)
    # each stretch j-1 -> j lies on segment segment[j]
    for j in range(1, len(wp.points)):
        s = wp.segment[j]
        a, b = wp.path[s], wp.path[s + 1]
        for p in (wp.points[j - 1], wp.points[j]):
            assert abs((b - a)[0] * (p - a)[1] - (b - a)[1] * (p - a)[0]) < 1e-12


def test_resample_rejects_bad_input():
    with pytest.raises(ValueError, match="empty"):
        resample_path(np.zeros((0, 2)), 0.1)
    with pytest.raises(ValueError, match="NaN"):
        resample_path([[0, 0], [np.nan, 1]], 0.1)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=1, max_size=6),
    st.lists(st.tuples(st.floats(-6, 6), st.floats(-6, 6)), min_size=1, max_size=30),
)
def test_global_cross_track_error_matches_brute_force(path, points):
    path = np.array(path)
    points = np.array(points)
    got = cross_track_errors(points, path)
    for p, e in zip(points, got, strict=True):
        best = np.linalg.norm(p - path[0])
        for a, b in itertools.pairwise(path):
            d = b - a
            t = 0.0 if d @ d == 0 else min(1.0, max(0.0, (p - a) @ d / (d @ d)))
            best = min(best, np.linalg.norm(p - (a + t * d)))
        assert e == pytest.approx(best, abs=1e-9)


def test_windowed_cross_track_error_ignores_the_far_side_of_a_fold():
    path = np.array([[0, 0], [4, 0], [4, 0.2], [0, 0.2]], dtype=float)
    p = np.array([[2.0, 0.1]])
    assert cross_track_errors(p, path)[0] == pytest.approx(0.1)
    # on the first leg the robot is judged against segment 0 only ... and on the way back against 2
    assert cross_track_errors(p, path, [[0, 0]])[0] == pytest.approx(0.1)
    assert cross_track_errors(np.array([[2.0, 0.0]]), path, [[2, 2]])[0] == pytest.approx(0.2)
    with pytest.raises(ValueError, match="non-decreasing"):
        cross_track_errors(np.zeros((2, 2)), path, [[1, 1], [0, 0]])


# ------------------------------------------------------------------------------------------
# tracking behaviour
# ------------------------------------------------------------------------------------------
def test_straight_line_is_tracked_with_tiny_error():
    m = make_map(regions=[("g", (4.0, 0.5, 4.8, 1.5))])
    d = m.decompose()
    path = np.array([[0.5, 1.0], [4.5, 1.0]])
    sim = simulate(path, milestones={1: goal_rect(d, path[-1])})
    rep = verify_trajectory(sim, d, reach_dfa())
    assert rep.passed, rep.reason
    assert rep.max_cross_track_error < 1e-9
    assert rep.completed and rep.reached_goal and not rep.timed_out
    assert rep.final_distance <= TrackingOptions().goal_tolerance
    # at cruise speed most of the way: 4 m at 0.4 m/s plus the slow-down at the end
    assert 10.0 < rep.duration_s < 12.5
    assert np.all(np.abs(rep.trajectory[:, 2]) < 1e-12)
    assert rep.label_trace == [[], ["g"]]


def test_straight_line_with_initial_heading_error_converges():
    path = np.array([[0.5, 1.0], [4.5, 1.0]])
    sim = simulate(path, {"start_theta": 0.4})
    err = cross_track_errors(sim.trajectory, path, sim.segment_window)
    assert sim.completed
    assert err.max() < 0.02
    late = sim.times > 3.0
    assert err[late].max() < 1e-3  # converged


def test_integral_term_rejects_wheel_miscalibration():
    path = np.array([[0.5, 1.0], [4.5, 1.0]])
    with_i = simulate(path, {"right_wheel_scale": 0.8})
    without_i = simulate(path, {"right_wheel_scale": 0.8, "ki": 0.0})
    e_i = cross_track_errors(with_i.trajectory, path, with_i.segment_window)
    e_p = cross_track_errors(without_i.trajectory, path, without_i.segment_window)
    mid = slice(len(e_i) // 3, 2 * len(e_i) // 3)
    assert with_i.completed and without_i.completed
    assert e_i[mid].mean() < 0.8 * e_p[mid].mean()
    assert e_i.max() < 0.02 and e_p.max() < 0.02  # the bearing-to-waypoint law is stiff laterally


def corner_setup():
    """A 90-degree left turn; the unsafe region hugs the inside of the corner at the planner's
    clearance (0.1 m)."""
    m = make_map(regions=[("us", (0.0, 1.1, 3.9, 5.0)), ("g", (3.9, 4.0, 4.5, 4.9))])
    d = m.decompose()
    path = np.array([[0.5, 1.0], [4.0, 1.0], [4.0, 4.5]])
    return m, d, path


def test_90_degree_corner_stays_in_the_allowed_cells_with_default_gains():
    _, d, path = corner_setup()
    allowed = set(d.trace_polyline(path))
    sim = simulate(path, milestones={2: goal_rect(d, path[-1])})
    rep = verify_trajectory(sim, d, reach_avoid_dfa(), route_cells=sorted(allowed))
    assert rep.passed, rep.reason
    assert set(rep.cell_trace) <= allowed
    assert rep.cell_trace == d.trace_polyline(path)
    assert rep.off_route_cells == []
    assert rep.max_cross_track_error < 0.05  # half the clearance
    # the robot slowed down before the corner and turned in place there
    near = np.linalg.norm(rep.trajectory[:-1, :2] - path[1], axis=1) < 0.1
    vl, vr = rep.wheel_speeds[near].T
    v, omega = (vl + vr) / 2, (vr - vl) / 0.3
    assert np.any((np.abs(v) < 1e-12) & (omega > 1.0))
    arriving = (
        (rep.trajectory[:-1, 0] > 3.5) & (rep.trajectory[:-1, 0] < 3.9) & (rep.trajectory[:-1, 1] < 1.01)
    )
    speeds = np.mean(rep.wheel_speeds[arriving], axis=1)
    assert speeds[-1] < 0.5 * speeds[0] < 0.5 * TrackingOptions().max_linear_speed + 1e-9


def test_corner_cutting_tracker_fails_and_says_where():
    """Negative control: sparse waypoints and a huge switching radius cut the corner into 'us'."""
    _, d, path = corner_setup()
    opts = {"waypoint_spacing": 1.0, "switch_radius": 0.9, "turn_in_place_angle": math.pi}
    rep = verify_trajectory(simulate(path, opts), d, reach_avoid_dfa())
    assert not rep.passed
    assert not rep.accepted
    assert "trap" in rep.reason and "{us}" in rep.reason
    assert rep.dfa_states[-1] == 2
    assert rep.max_cross_track_error > 0.1


def hug_setup(radius=0.2):
    """The path hugs obstacle 'block' 5 cm (beyond the robot radius) along its top and right side."""
    m = make_map(
        obstacles=[("block", (2.0, 0.0, 3.0, 2.0))],
        regions=[("g", (2.8 + radius, 0.3, 3.7 + radius, 0.9))],
        radius=radius,
        start=(0.5, 2.0 + radius + 0.05),
    )
    d = m.decompose()
    c = 0.05 + radius
    path = np.array([[0.5, 2.0 + c], [3.0 + c, 2.0 + c], [3.0 + c, 0.6]])
    assert d.first_collision(path) is None
    return m, d, path


def test_obstacle_hugging_path_is_tracked_safely_with_defaults():
    _, d, path = hug_setup()
    rep = verify_trajectory(simulate(path, milestones={2: goal_rect(d, path[-1])}), d, reach_dfa())
    assert rep.passed, rep.reason
    assert rep.collision is None
    assert rep.max_cross_track_error < 0.05


def test_obstacle_hugging_path_fails_when_tracking_error_pushes_robot_into_it():
    _, d, path = hug_setup()
    opts = {"waypoint_spacing": 1.0, "switch_radius": 0.9, "turn_in_place_angle": math.pi}
    rep = verify_trajectory(simulate(path, opts), d, reach_dfa())
    assert not rep.passed
    c = rep.collision
    assert c is not None
    assert c.obstacle == "block" and c.obstacle_index == 0
    assert rep.reason.startswith("collision:")
    assert "'block'" in rep.reason and f"t={c.time_s:.2f} s" in rep.reason
    # the reported contact: the robot disc overlaps the block by collision_tolerance there,
    # and nowhere before by more
    tol = TrackingOptions().collision_tolerance
    gap = _core.segment_rect_distance(c.position, c.position, (2.0, 0.0, 3.0, 2.0))
    assert gap == pytest.approx(0.2 - tol, abs=1e-6)
    traj = rep.trajectory[:, :2]
    before = traj[rep.times < c.time_s - 1e-9]
    assert d.first_collision(before, -tol - 1e-9) is None
    assert rep.times[c.step] <= c.time_s <= rep.times[c.step + 1]
    assert rep.min_obstacle_distance < -tol and rep.nearest_obstacle == "block"
    json.dumps(rep.to_dict(), allow_nan=False)


def test_larger_tracking_radius_is_checked_with_a_margin():
    _, d, path = hug_setup(radius=0.2)
    rep = verify_trajectory(simulate(path, {"robot_radius": 0.3}), d, reach_dfa())
    assert not rep.passed and rep.collision is not None and rep.robot_radius == 0.3
    with pytest.raises(ValueError, match="robot_radius"):
        verify_trajectory(simulate(path, {"robot_radius": 0.1}), d, reach_dfa())


def test_collision_point_is_exact_for_a_straight_drive_into_an_obstacle():
    m = make_map(obstacles=[("wall", (2.0, 0.0, 3.0, 2.0))], radius=0.2)
    d = m.decompose()
    traj = np.column_stack([np.linspace(0.5, 4.5, 401), np.full(401, 1.0)])  # 1 cm steps, dt 0.01 s
    rep = verify_trajectory(traj, d, true_dfa(), path=traj)
    tol = TrackingOptions().collision_tolerance
    assert rep.collision is not None
    assert rep.collision.position == pytest.approx((1.8 + tol, 1.0), abs=1e-9)
    assert rep.collision.time_s == pytest.approx((1.8 + tol - 0.5) / 0.01 * 0.01, abs=1e-9)
    assert rep.collision.obstacle == "wall"
    assert f"collision_tolerance={tol:g} m" in rep.reason
    # without a tolerance, the first touch at exactly the radius
    exact = verify_trajectory(traj, d, true_dfa(), path=traj, options={"collision_tolerance": 0.0})
    assert exact.collision is not None
    assert exact.collision.position == pytest.approx((1.8, 1.0), abs=1e-9)


def test_leaving_the_workspace_is_a_collision_with_the_boundary():
    m = make_map(radius=0.1)
    d = m.decompose()
    traj = np.array([[0.5, 1.0], [0.5, 0.2], [0.5, 0.05]])
    rep = verify_trajectory(traj, d, true_dfa(), path=traj)
    assert rep.collision is not None and rep.collision.obstacle == "workspace boundary"
    assert rep.collision.obstacle_index == -1
    assert rep.collision.position[1] == pytest.approx(0.1 - TrackingOptions().collision_tolerance, abs=1e-9)
    assert rep.nearest_obstacle == "workspace boundary"
    assert rep.min_obstacle_distance == pytest.approx(0.05 - 0.1)


def test_stage_end_barely_inside_a_cell_is_entered():
    """The planner may end a stage a millimetre inside its target cell; stopping within
    goal_tolerance is not enough there, the robot must get into the cell."""
    m = make_map(regions=[("g", (2.0, 0.5, 3.0, 1.5))])
    d = m.decompose()
    path = np.array([[0.5, 1.0], [2.001, 1.0]])
    plain = simulate(path)
    assert plain.completed and plain.trajectory[-1, 0] < 2.0  # within tolerance but outside g
    assert not verify_trajectory(plain, d, reach_dfa()).passed
    sim = simulate(path, milestones={-1: goal_rect(d, path[-1])})
    rep = verify_trajectory(sim, d, reach_dfa())
    assert sim.trajectory[-1, 0] > 2.0
    assert rep.passed, rep.reason


def test_intermediate_milestone_must_be_entered_before_moving_on():
    m = make_map(regions=[("a", (2.0, 0.0, 3.0, 1.0)), ("g", (0.2, 2.0, 1.0, 3.0))])
    d = m.decompose()
    dfa = _core.Dfa(
        ["a", "g"], [[], ["a"], ["g"]], 3, 0, [2], [[0, 1, 0], [1, 1, 2], [2, 2, 2]]
    )  # F(a & F g)
    path = np.array([[0.5, 1.2], [2.002, 0.998], [0.5, 2.5]])  # touches 'a' at a corner-ish point
    strict = simulate(path, milestones={1: goal_rect(d, path[1]), 2: goal_rect(d, path[2])})
    rep = verify_trajectory(strict, d, dfa)
    assert rep.passed, rep.reason
    assert ["a"] in rep.label_trace
    loose = verify_trajectory(simulate(path), d, dfa)  # switches 4 cm early: misses 'a'
    assert not loose.passed and "not completed" in loose.reason


def test_timeout_fails_verification():
    m = make_map(regions=[("g", (4.0, 0.5, 4.8, 1.5))])
    d = m.decompose()
    path = np.array([[0.5, 1.0], [4.5, 1.0]])
    rep = verify_trajectory(simulate(path, {"max_time_s": 2.0}), d, reach_dfa())
    assert not rep.passed and rep.timed_out and not rep.reached_goal
    assert "timeout" in rep.reason and "goal not reached" in rep.reason
    assert rep.steps == 200 and rep.duration_s == pytest.approx(2.0)


def test_cross_track_limit_option():
    m = make_map(regions=[("g", (4.0, 0.5, 4.8, 1.5))])
    d = m.decompose()
    path = np.array([[0.5, 1.0], [4.5, 1.0]])
    ms = {1: goal_rect(d, path[-1])}
    assert verify_trajectory(simulate(path, {"start_theta": 0.4}, milestones=ms), d, reach_dfa()).passed
    rep = verify_trajectory(
        simulate(path, {"start_theta": 0.4, "cross_track_limit": 1e-3}, milestones=ms), d, reach_dfa()
    )
    assert not rep.passed and "cross_track_limit" in rep.reason


def test_planned_path_as_trajectory_passes_and_report_is_json():
    _, d, path = corner_setup()
    rep = verify_trajectory(path, d, reach_avoid_dfa(), path=path)
    assert rep.passed, rep.reason
    assert rep.max_cross_track_error == 0.0
    d2 = rep.to_dict()
    text = json.dumps(d2, allow_nan=False)
    assert json.loads(text)["label_trace"] == [[], [], ["g"]]
    assert "trajectory" not in rep.to_dict(arrays=False)


def test_verify_rejects_bad_trajectories():
    _, d, path = corner_setup()
    with pytest.raises(ValueError, match="path"):
        verify_trajectory(path, d, reach_avoid_dfa())
    with pytest.raises(ValueError, match="trajectory"):
        verify_trajectory(np.zeros((3, 4)), d, reach_avoid_dfa(), path=path)
    with pytest.raises(ValueError, match="NaN"):
        verify_trajectory(np.array([[0.5, 1.0], [np.nan, 1.0]]), d, reach_avoid_dfa(), path=path)


def test_single_point_path():
    sim = simulate(np.array([[1.0, 1.0]]))
    assert sim.completed and sim.steps == 0


# ------------------------------------------------------------------------------------------
# speed
# ------------------------------------------------------------------------------------------
def lawnmower(rows=60, width=20.0):
    pts = []
    for i in range(rows):
        y = 0.5 * i
        pts += [(0.0, y), (width, y)] if i % 2 == 0 else [(width, y), (0.0, y)]
    return np.array(pts)


def test_simulation_stops_at_its_time_budget():
    # Speed is measured in benchmarks/tracking_bench.py, not asserted here.
    path = lawnmower()
    opts = TrackingOptions(max_time_s=50.0)  # 5,000 steps of 0.01 s
    sim = simulate(path, opts)
    assert sim.steps == 5000
