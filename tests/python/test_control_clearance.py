"""Verification uses the planner's geometry: the exact distance from the robot's centre to
each obstacle rectangle (a disc against a rectangle: round corners), with a stated tolerance,
and labels the robot's centre by the regions containing it where it is outside the cells."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import rect_map

import ltlplan
from ltlplan import _core
from ltlplan.control import TrackingOptions, simulate, verify_trajectory
from ltlplan.control.clearance import (
    RectDistance,
    boundary_distance,
    point_rect_distance,
    segment_rect_distance,
)
from ltlplan.control.tracking import obstacle_distances


def make_map(obstacles=(), regions=(), radius=0.0, start=(0.5, 0.5), size=5.0):
    return rect_map("clearance", obstacles, regions, radius, start, size)


def true_dfa():
    return _core.Dfa([], [[]], 1, 0, [0], [[0]])


def reach_dfa(goal="g"):
    return _core.Dfa([goal], [[], [goal]], 2, 0, [1], [[0, 1], [1, 1]])


# ------------------------------------------------------------------------------------------
# oracles for the vectorised distances
# ------------------------------------------------------------------------------------------
def random_rects(rng, n, lo=-1.0, hi=1.0, size=1.0):
    a = rng.uniform(lo, hi, (n, 2))
    wh = rng.uniform(0.0, size, (n, 2)) * rng.choice([0.0, 1.0], (n, 1), p=[0.05, 0.95]) + 1e-3
    return np.hstack([a, a + wh])


def random_segments(rng, n):
    a = rng.uniform(-2.0, 2.0, (n, 2))
    kind = rng.integers(0, 4, n)
    d = rng.normal(0.0, 1.0, (n, 2))
    d[kind == 0] = 0.0  # points
    d[kind == 1, 1] = 0.0  # horizontal
    d[kind == 2, 0] = 0.0  # vertical
    return a, a + d


def brute_point_rect(p, r):
    """Distance from one point to one rectangle, written out per case."""
    x, y = p
    dx = r[0] - x if x < r[0] else (x - r[2] if x > r[2] else 0.0)
    dy = r[1] - y if y < r[1] else (y - r[3] if y > r[3] else 0.0)
    return math.hypot(dx, dy)


def brute_signed(p, r):
    inside = r[0] <= p[0] <= r[2] and r[1] <= p[1] <= r[3]
    if inside:
        return -min(p[0] - r[0], r[2] - p[0], p[1] - r[1], r[3] - p[1])
    return brute_point_rect(p, r)


def test_point_rect_distance_matches_a_per_point_loop():
    rng = np.random.default_rng(1)
    pts = rng.uniform(-2.0, 2.0, (200, 2))
    rects = random_rects(rng, 50)
    got = point_rect_distance(pts, rects)
    want = np.array([[brute_point_rect(p, r) for r in rects] for p in pts])
    assert got.shape == (200, 50)
    assert np.max(np.abs(got - want)) < 1e-12


def test_segment_rect_distance_matches_the_core_on_random_rectangles():
    rng = np.random.default_rng(2)
    a, b = random_segments(rng, 4000)
    rects = random_rects(rng, 4000)
    got = segment_rect_distance(a, b, rects)
    want = np.array(
        [_core.segment_rect_distance(tuple(a[i]), tuple(b[i]), tuple(rects[i])) for i in range(len(a))]
    )
    assert np.any(want == 0.0) and np.any(want > 0.5)  # both cases occur
    assert np.max(np.abs(got - want)) < 1e-12


def test_segment_rect_distance_matches_dense_sampling_of_each_segment():
    """Brute force: the smallest per-point distance over 2,001 points of the segment, for the
    plain and the signed distance (inside: minus the depth)."""
    rng = np.random.default_rng(3)
    a, b = random_segments(rng, 300)
    rects = random_rects(rng, 300)
    plain = segment_rect_distance(a, b, rects)
    signed = segment_rect_distance(a, b, rects, signed=True)
    ts = np.linspace(0.0, 1.0, 2001)
    for i in range(len(a)):
        pts = a[i] + ts[:, None] * (b[i] - a[i])
        step = float(np.linalg.norm(b[i] - a[i])) / 2000
        d_plain = min(brute_point_rect(p, rects[i]) for p in pts)
        d_signed = min(brute_signed(p, rects[i]) for p in pts)
        # sampling can only miss the true minimum, by at most half a sample step
        assert plain[i] <= d_plain + 1e-12 and d_plain <= plain[i] + step
        assert signed[i] <= d_signed + 1e-12 and d_signed <= signed[i] + step
        assert (signed[i] < 0.0) == (d_signed < -step) or abs(d_signed) <= step


def test_boundary_distance_is_signed_and_exact():
    a = np.array([[1.0, 1.0], [0.2, 4.0], [2.0, 2.0]])
    b = np.array([[4.0, 1.0], [-0.3, 4.0], [2.0, 2.0]])
    got = boundary_distance(a, b, (0.0, 0.0, 5.0, 5.0))
    assert got.tolist() == pytest.approx([1.0, -0.3, 2.0])


def test_rect_distance_finds_the_nearest_rectangle_of_every_step():
    rng = np.random.default_rng(4)
    rects = random_rects(rng, 800, lo=0.0, hi=20.0, size=1.2)
    walk = np.cumsum(rng.normal(0.0, 0.05, (1500, 2)), axis=0) + 10.0
    index = RectDistance(rects)
    reach = 0.7
    res = index.polyline(walk, reach)
    a, b = walk[:-1], walk[1:]
    for k in range(len(a)):
        d = segment_rect_distance(
            np.repeat(a[k : k + 1], len(rects), 0), np.repeat(b[k : k + 1], len(rects), 0), rects, signed=True
        )
        j = int(np.argmin(d))
        if d[j] <= reach:
            assert res.distance[k] == d[j] and res.obstacle[k] == j
        else:
            assert res.distance[k] == math.inf and res.obstacle[k] == -1
    # nearest() widens the reach until something is found
    far = np.array([[40.0, 40.0], [41.0, 40.0]])
    res = index.nearest(far, reach=0.5)
    want = segment_rect_distance(
        np.repeat(far[:1], len(rects), 0), np.repeat(far[1:], len(rects), 0), rects, signed=True
    )
    assert res.distance[0] == want.min() and res.reach >= want.min()


def test_obstacle_distances_on_a_map_match_brute_force():
    rng = np.random.default_rng(5)
    rects = random_rects(rng, 60, lo=0.5, hi=9.0, size=0.8)
    m = make_map(obstacles=[(f"o{i}", tuple(r)) for i, r in enumerate(rects)], size=10.0, start=(0.1, 0.1))
    pts = np.cumsum(rng.normal(0.0, 0.03, (2000, 2)), axis=0) + 5.0
    near = obstacle_distances(m.core, pts)
    a, b = pts[:-1], pts[1:]
    brute = np.min(
        [segment_rect_distance(a, b, np.repeat(r[None, :], len(a), 0), signed=True) for r in rects], axis=0
    )
    found = near.obstacle >= 0
    assert np.all(near.obstacle_distance[found] == brute[found])
    assert near.obstacle_distance.min() == brute.min()
    assert np.all(brute[~found] > near.reach)
    wall = np.minimum.reduce(
        [
            np.minimum(a[:, 0], b[:, 0]),
            10.0 - np.maximum(a[:, 0], b[:, 0]),
            np.minimum(a[:, 1], b[:, 1]),
            10.0 - np.maximum(a[:, 1], b[:, 1]),
        ]
    )
    assert np.allclose(near.boundary_distance, wall)


# ------------------------------------------------------------------------------------------
# collisions: the planner's rule (disc vs rectangle), with collision_tolerance
# ------------------------------------------------------------------------------------------
def corner_pass(radius, gap, n=201):
    """Straight drive past the top-right corner (3, 3) of a box, perpendicular to its diagonal,
    closest approach radius + gap."""
    u = np.array([1.0, 1.0]) / math.sqrt(2.0)
    v = np.array([1.0, -1.0]) / math.sqrt(2.0)
    s = np.linspace(-1.0, 1.0, n)
    return np.array([3.0, 3.0]) + (radius + gap) * u + s[:, None] * v


@pytest.mark.parametrize("radius", [0.3, 0.1])
def test_a_robot_passing_a_corner_diagonally_just_clear_of_it_is_not_a_collision(radius):
    m = make_map(obstacles=[("box", (2.0, 2.0, 3.0, 3.0))], radius=radius)
    d = m.decompose()
    traj = corner_pass(radius, 0.01)
    # the robot's centre goes where the square-grown obstacle is (no cell there): the old
    # check of the grown rectangle called this a collision / leaving the free cells
    mid = traj[len(traj) // 2]
    assert d.locate(tuple(mid)) == -1
    rep = verify_trajectory(traj, d, true_dfa(), path=traj)
    assert rep.passed, rep.reason
    assert rep.collision is None
    assert rep.min_obstacle_distance == pytest.approx(0.01, abs=1e-9)
    assert rep.nearest_obstacle == "box"
    assert rep.min_obstacle_distance_position == pytest.approx(tuple(traj[len(traj) // 2 + 1]), abs=1e-9) or (
        rep.min_obstacle_distance_position == pytest.approx(tuple(mid), abs=1e-9)
    )
    assert "closest to obstacles 0.010 m (box)" in rep.summary()
    assert rep.to_dict(arrays=False)["min_obstacle_distance"] == pytest.approx(0.01, abs=1e-9)
    # the planner's exact test agrees: the swept disc touches nothing
    assert d.first_collision(traj) is None


@pytest.mark.parametrize("radius", [0.3, 0.1])
def test_a_robot_passing_a_corner_1_cm_too_close_collides(radius):
    m = make_map(obstacles=[("box", (2.0, 2.0, 3.0, 3.0))], radius=radius)
    d = m.decompose()
    traj = corner_pass(radius, -0.01)
    rep = verify_trajectory(traj, d, true_dfa(), path=traj)
    assert not rep.passed
    assert rep.collision is not None and rep.collision.obstacle == "box"
    assert rep.reason.startswith("collision:")
    assert rep.min_obstacle_distance == pytest.approx(-0.01, abs=1e-9)
    # the contact point is where the overlap reaches the tolerance
    c = np.array(rep.collision.position)
    tol = TrackingOptions().collision_tolerance
    assert np.hypot(*(c - 3.0)) == pytest.approx(radius - tol, abs=1e-9)
    assert d.first_collision(traj) is not None


def test_collision_tolerance_is_the_overlap_allowed_and_applies_to_a_point_robot():
    m = make_map(obstacles=[("wall", (2.0, 0.0, 3.0, 2.0))], radius=0.0)
    d = m.decompose()
    for depth, tol, collides in [
        (0.0005, 1e-3, False),
        (0.002, 1e-3, True),
        (0.0005, 0.0, True),
        (0.002, 0.005, False),
    ]:
        traj = np.array([[1.0, 1.0], [2.0 + depth, 1.0], [1.0, 1.2]])
        rep = verify_trajectory(traj, d, true_dfa(), path=traj, options={"collision_tolerance": tol})
        assert (rep.collision is not None) == collides, (depth, tol, rep.reason)
        assert rep.min_obstacle_distance == pytest.approx(-depth, abs=1e-12)
        if collides:
            assert rep.collision.position[0] == pytest.approx(2.0 + tol, abs=1e-9)


@pytest.mark.parametrize("bad", [-0.001, math.nan, math.inf, "1mm", True])
def test_collision_tolerance_must_be_a_finite_non_negative_number(bad):
    with pytest.raises(ValueError, match="collision_tolerance"):
        TrackingOptions(collision_tolerance=bad)


def test_collision_tolerance_reaches_verification_through_plan():
    m = make_map(
        obstacles=[("wall", (2.0, 0.0, 3.0, 3.0))], regions=[("g", (4.0, 0.2, 4.8, 1.0))], radius=0.2
    )
    res = ltlplan.plan(
        m, "F g", planner="rrtconnect", seed=0, verify=True, tracking={"collision_tolerance": 0.002}
    )
    assert res.solved, res.message
    assert res.tracking.options.collision_tolerance == 0.002
    assert res.tracking.passed, res.reason if hasattr(res, "reason") else res.tracking.reason
    assert res.tracking.min_obstacle_distance >= -0.002
    # the reported distance is the exact distance of the driven trajectory
    near = obstacle_distances(m.core, res.tracking.trajectory[:, :2])
    assert res.tracking.min_obstacle_distance == pytest.approx(float(near.clearance(0.2).min()), abs=1e-12)


# ------------------------------------------------------------------------------------------
# the label trace outside the cells
# ------------------------------------------------------------------------------------------
def compressed(seq):
    out = []
    for x in seq:
        x = sorted(x)
        if not out or out[-1] != x:
            out.append(x)
    return out


def dense_letters(m, traj, per_step=20, depth=0.0):
    """The three-valued letters at densely sampled points: a region is visited ('g') where the
    point is ``depth`` inside it, entered without a visit ('g?') where it is inside it but less
    deep."""
    regions = [(r.name, r.rect) for r in m.regions]
    out = []
    for k in range(len(traj) - 1):
        for t in np.linspace(0.0, 1.0, per_step, endpoint=False):
            p = traj[k] + t * (traj[k + 1] - traj[k])
            inside = [(n, min(p[0] - r[0], r[2] - p[0], p[1] - r[1], r[3] - p[1])) for n, r in regions]
            sure = sorted(n for n, dep in inside if dep > depth)
            band = sorted(n + "?" for n, dep in inside if 0.0 < dep <= depth)
            out.append(sure + band)
    return compressed(out)


def test_passing_a_corner_adds_no_letter_when_nothing_changes_there():
    m = make_map(obstacles=[("box", (2.0, 2.0, 3.0, 3.0))], radius=0.3)
    d = m.decompose()
    traj = corner_pass(0.3, 0.01)
    rep = verify_trajectory(traj, d, true_dfa(), path=traj)
    assert -1 not in rep.cell_trace  # the stretch by the corner is part of the cells' visits
    assert len(rep.label_trace) == len(rep.cell_trace) == len(rep.cell_entry_times)
    assert all(letter == [] for letter in rep.label_trace)


@pytest.mark.parametrize("visit_depth", [0.0, None, 0.12])
def test_a_region_edge_by_a_corner_is_seen_where_the_robot_crosses_it(visit_depth):
    """Region g's edge x = 3.1 runs through the square-grown corner of the box, where there is
    no cell: the letter there comes from the regions (and visit areas) containing the robot's
    centre, and the trace agrees with a per-point evaluation at densely sampled points (the
    robot's radius 0.3 m is the default visit_depth)."""
    m = make_map(
        obstacles=[("box", (2.0, 2.0, 3.0, 3.0))],
        regions=[("g", (3.1, 3.1, 5.0, 5.0)), ("h", (3.05, 0.0, 5.0, 3.05))],
        radius=0.3,
    )
    d = m.decompose(visit_depth=visit_depth)
    depth = 0.3 if visit_depth is None else visit_depth
    rng = np.random.default_rng(7)
    for _ in range(30):
        gap = rng.uniform(0.002, 0.1)
        traj = corner_pass(0.3, gap, n=int(rng.integers(20, 300)))
        traj = traj + rng.normal(0.0, 0.0005, traj.shape)
        rep = verify_trajectory(traj, d, true_dfa(), path=traj)
        assert rep.collision is None, rep.reason
        assert compressed(rep.label_trace) == dense_letters(m, traj, depth=depth), (gap, rep.label_trace)
    if visit_depth != 0.0:
        return
    # and the DFA sees the visit to g
    traj = corner_pass(0.3, 0.01)
    rep = verify_trajectory(traj, d, reach_dfa("g"), path=traj)
    assert rep.accepted and ["g"] in rep.label_trace


# ------------------------------------------------------------------------------------------
# precise vertices: no corner cut where the path passes close to an obstacle
# ------------------------------------------------------------------------------------------
def test_a_corner_hugged_by_the_path_is_driven_precisely_not_cut():
    m = make_map(obstacles=[("block", (2.0, 0.0, 3.0, 2.0))], start=(0.5, 2.002))
    d = m.decompose()
    path = np.array([[0.5, 2.002], [3.002, 2.002], [3.002, 0.5]])  # 2 mm around the corner
    assert d.first_collision(path) is None
    cut = verify_trajectory(simulate(path), d, true_dfa())
    assert cut.collision is not None and cut.collision.obstacle == "block"  # switches 4 cm early
    assert cut.max_cross_track_error > 0.01
    sim = simulate(path, precise=[1])
    rep = verify_trajectory(sim, d, true_dfa())
    assert rep.passed, rep.reason
    assert rep.max_cross_track_error < 0.003
    # the robot came within precise_tolerance of the vertex
    gap = np.min(np.linalg.norm(sim.trajectory[:, :2] - path[1], axis=1))
    assert gap <= TrackingOptions().precise_tolerance
    with pytest.raises(ValueError, match="precise"):
        simulate(path, precise=[5])


def test_track_and_verify_drives_precisely_where_the_plan_is_close_to_obstacles():
    """Over a wall through a gap 0.21 m high for a robot of radius 0.1: the plan passes within
    5 mm of the wall and the ceiling and turns sharply at both; the robot follows it there to
    a few millimetres (with precise_clearance=0 it cuts those corners by centimetres)."""
    m = make_map(
        obstacles=[("wall", (2.0, 0.0, 2.2, 4.0)), ("ceiling", (1.5, 4.21, 2.7, 5.0))],
        regions=[("g", (2.5, 0.3, 3.0, 0.8))],
        radius=0.1,
        start=(1.0, 1.0),
    )
    from ltlplan.control import track_and_verify

    for seed in (0, 1):
        res = ltlplan.plan(m, "F g", planner="rrtconnect", seed=seed)
        assert res.solved, res.message
        assert obstacle_distances(m.core, res.path).clearance(0.1).min() < 0.05
        rep = track_and_verify(res)
        assert rep.passed, rep.reason
        assert rep.max_cross_track_error < 0.005
        assert rep.min_obstacle_distance >= -rep.options.collision_tolerance
        loose = track_and_verify(res, precise_clearance=0.0)
        assert loose.max_cross_track_error > 0.01


@pytest.mark.parametrize(
    ("kw", "field"),
    [({"precise_clearance": -0.1}, "precise_clearance"), ({"precise_tolerance": 0.0}, "precise_tolerance")],
)
def test_precise_options_are_checked(kw, field):
    with pytest.raises(ValueError, match=field):
        TrackingOptions(**kw)
