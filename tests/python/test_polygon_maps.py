"""Polygon obstacles and regions: read by the core's single map reader (dicts included), covered
exactly by rectangles, planned with every planner and verified, drawn as their outlines."""

from __future__ import annotations

import copy
import json
import random
import warnings
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from matplotlib.path import Path as MplPath

import ltlplan
from ltlplan import _core
from ltlplan.plotting import plot_map

ROOT = Path(__file__).resolve().parents[2]
FLOORPLAN = ROOT / "examples" / "floorplan" / "floorplan.json"
PLANNERS = ["rrt", "rrtconnect", "prm", "rrtstar", "prmstar"]

L_ROOM = [[7, 5], [11, 5], [11, 9], [9, 9], [9, 7], [7, 7]]
U_BLOCK = [[3, 2], [7, 2], [7, 6], [6, 6], [6, 3], [4, 3], [4, 6], [3, 6]]


def floor(**extra) -> dict:
    d = {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, 12, 10]},
        "start": [1, 1],
        "robot_radius": 0.3,
        "regions": [
            {"name": "ell", "polygon": copy.deepcopy(L_ROOM)},
            {"name": "dock", "rect": [1, 7, 3, 9]},
            {"name": "pocket", "polygon": [[4, 3], [6, 3], [6, 6], [4, 6]]},
        ],
        "obstacles": [{"name": "u", "polygon": copy.deepcopy(U_BLOCK)}],
    }
    d.update(extra)
    return d


def error_of(data: dict) -> str:
    with pytest.raises(ValueError) as e:
        ltlplan.Map.from_dict(data)
    return str(e.value)


# --- the reader -------------------------------------------------------------------------------


def test_dict_path_reaches_the_core_reader_and_agrees_with_the_text_path():
    m = _core.Map.from_dict(floor())
    assert [o.name for o in m.obstacles] == ["u", "u", "u"]  # the U's two arms and its base
    assert m.regions[0].polygon == [tuple(map(float, p)) for p in L_ROOM]
    assert m.to_json_text() == _core.Map.from_json_text(json.dumps(floor())).to_json_text()


@pytest.mark.parametrize(
    ("where", "polygon", "message"),
    [
        (
            "obstacles",
            [[0, 0], [1, 0]],
            "obstacles[0].polygon: needs at least 3 vertices [[x, y], ...], got 2",
        ),
        (
            "obstacles",
            [[1, 1], [3, 3], [3, 1], [1, 3]],
            "obstacles[0].polygon: edges 0 and 2 cross or touch at (2, 2)",
        ),
        (
            "regions",
            [[1, 1], [2, 2], [3, 3]],
            "regions[0].polygon: has no area",
        ),
        (
            "regions",
            [[2, 2], [4, 2], [4, 4], [3, 4], [3, 1], [2, 1]],
            "regions[0].polygon: edges 0 and 3 cross at (3, 2)",
        ),
        (
            "obstacles",
            [[2, 2], [4, 2], [4, 2], [4, 4], [2, 4]],
            "obstacles[0].polygon: vertices 1 and 2 are the same point",
        ),
        (
            "obstacles",
            [[2, 2], [4, 2], [4, 4], [4, 5], [4, 3], [2, 3]],
            "obstacles[0].polygon: edges 2 and 3 overlap",
        ),
        ("obstacles", [[2, 2], [4, 2], "x"], "obstacles[0].polygon[2]"),
        ("regions", "square", "regions[0].polygon: must be an array of vertices"),
        ("obstacles", [[2, 2], [14, 2], [14, 3], [2, 3]], "obstacles[0].polygon: its piece [2, 2, 14, 3]"),
    ],
)
def test_each_rule_has_an_error_naming_the_field(where, polygon, message):
    d = floor(regions=[], obstacles=[])
    d[where] = [{"name": "p", "polygon": polygon}]
    assert message in error_of(d)


def test_non_finite_vertices_are_refused_naming_the_vertex():
    d = floor(regions=[], obstacles=[{"name": "p", "polygon": [[2, 2], [4, 2], [4, float("nan")], [2, 4]]}])
    assert "obstacles[0].polygon[2][1]" in error_of(d)


def test_clockwise_is_reversed_with_a_map_warning_and_the_closing_vertex_dropped():
    d = floor()
    d["regions"][0]["polygon"] = [*L_ROOM[::-1], L_ROOM[-1]]  # clockwise, closed explicitly
    with pytest.warns(
        ltlplan.MapWarning, match=r"regions\[0\]\.polygon: the vertices of region 'ell' run clockwise"
    ):
        m = ltlplan.Map.from_dict(d)
    ell = m.region("ell")
    assert len(ell.polygon) == 6
    assert set(ell.polygon) == {tuple(map(float, p)) for p in L_ROOM}
    x, y = np.array(ell.polygon).T
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0  # counter-clockwise now
    # written back counter-clockwise: read again without a warning
    again = ltlplan.Map.from_dict(m.to_dict())
    assert again.warnings == [] and again.region("ell").polygon == ell.polygon


def test_pieces_area_is_the_shoelace_area_and_plot_draws_the_outline():
    m = ltlplan.Map.from_dict(floor())
    ell = m.region("ell")
    assert ell.rect == (7.0, 5.0, 11.0, 9.0)  # the bounding box
    assert sum((p[2] - p[0]) * (p[3] - p[1]) for p in ell.pieces) == pytest.approx(12.0)
    assert [o.polygon for o in m.obstacle_outlines] == [tuple(tuple(map(float, p)) for p in U_BLOCK)]
    fig, ax = plt.subplots()
    plot_map(ax, m)
    patches = {p.get_gid(): p for p in ax.patches}
    assert type(patches["region:ell"]).__name__ == "Polygon"
    assert np.allclose(patches["region:ell"].get_xy()[:6], L_ROOM)
    assert type(patches["obstacle:u"]).__name__ == "Polygon"
    assert np.allclose(patches["obstacle:u"].get_xy()[:8], U_BLOCK)
    # one patch for the U, not one per rectangle of its cover
    assert sum(1 for p in ax.patches if p.get_gid() == "obstacle:u") == 1
    plt.close(fig)


def test_point_in_polygon_oracle_against_the_cells():
    """Matplotlib's point-in-polygon test (an independent implementation) against the labels of
    the cells that contain 1,000 random points, on the floor plan example."""
    m = ltlplan.Map.from_json(FLOORPLAN)
    d = m.decompose(visit_depth=0.0)
    rng = random.Random(5)
    paths = {r.name: MplPath(np.array(r.polygon)) for r in m.regions if r.polygon is not None}
    checked = 0
    for _ in range(1000):
        p = (rng.uniform(0, 20), rng.uniform(0, 12))
        c = d.locate(p)
        if c < 0:
            continue  # in an obstacle grown by the radius
        labels = set(d.label_names(c))
        for name, path in paths.items():
            assert (name in labels) == path.contains_point(p), (name, p)
        checked += 1
    assert checked > 800


# --- planning ----------------------------------------------------------------------------------


@pytest.mark.parametrize("planner", PLANNERS)
def test_l_shaped_room_and_u_obstacle_with_every_planner_verified(planner):
    m = ltlplan.Map.from_dict(floor())
    # the L, then into the U's pocket, then the dock
    res = ltlplan.plan(m, "F(ell & F(pocket & F(dock)))", planner=planner, seed=3, verify=True)
    assert res.solved, f"{res.status}: {res.message}"
    rep = res.tracking
    assert rep.passed, rep.reason
    assert rep.collision is None and rep.min_obstacle_distance >= -rep.options.collision_tolerance
    # the L's visit keeps the robot's disc inside the L (the conservative erosion)
    ell = MplPath(np.array(L_ROOM))
    angles = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    assert any(
        all(ell.contains_point((x + 0.299 * np.cos(a), y + 0.299 * np.sin(a))) for a in angles)
        for x, y in res.path
    )


@pytest.mark.parametrize("planner", PLANNERS)
def test_floor_plan_example_with_every_planner_verified(planner):
    m = ltlplan.Map.from_json(FLOORPLAN)
    res = ltlplan.plan(m, m.tasks["rounds"]["ltl"], planner=planner, seed=2, verify=True)
    assert res.solved, f"{res.status}: {res.message}"
    assert res.tracking.passed, res.tracking.reason
    wet = MplPath(np.array(m.region("wet").polygon))
    assert not any(wet.contains_point(tuple(p)) for p in res.tracking.trajectory[:, :2])


def rect_as_polygon(item: dict) -> dict:
    x0, y0, x1, y1 = item.pop("rect")
    item["polygon"] = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    return item


@pytest.mark.parametrize("planner", PLANNERS)
def test_rectangles_given_as_polygons_plan_the_same(planner):
    rects = json.loads((ROOT / "examples" / "paper.json").read_text())
    rects["robot_radius"] = 0.2
    polys = copy.deepcopy(rects)
    polys["regions"] = [rect_as_polygon(r) for r in polys["regions"]]
    polys["obstacles"] = [rect_as_polygon(o) for o in polys["obstacles"]]
    a, b = ltlplan.Map.from_dict(rects), ltlplan.Map.from_dict(polys)
    da, db = a.decompose(), b.decompose()
    assert [(c.rect, da.label_names(c.id)) for c in da.cells] == [
        (c.rect, db.label_names(c.id)) for c in db.cells
    ]
    task = rects["tasks"]["sequential_with_safety"]["ltl"]
    ra = ltlplan.plan(a, task, planner=planner, seed=4)
    rb = ltlplan.plan(b, task, planner=planner, seed=4)
    assert ra.solved and rb.solved
    assert np.array_equal(ra.path, rb.path)
    assert ra.route == rb.route


def test_region_with_an_obstacle_hole_and_goal_scheduling_refusal():
    d = floor(
        regions=[
            {"name": "hall", "polygon": [[2, 2], [10, 2], [10, 8], [8, 8], [8, 4], [4, 4], [4, 8], [2, 8]]}
        ],
        obstacles=[{"name": "pillar", "rect": [5, 2.5, 7, 3.5]}],
        robot_radius=0.1,
    )
    m = ltlplan.Map.from_dict(d)
    dec = m.decompose(visit_depth=0.0)
    assert dec.locate((6, 3)) == -1
    hall = sum(c.area for c in dec.cells if "hall" in dec.label_names(c.id))
    assert hall == pytest.approx(32.0 - 2.2 * 1.2)
    res = ltlplan.plan(m, "F hall", planner="rrt", seed=1, verify=True)
    assert res.solved and res.tracking.passed, res.message
    none = ltlplan.plan(m, "F hall", high_level="none")
    assert none.status == "unsupported_task" and "region 'hall' is a polygon" in none.message


def test_task_optimum_refuses_polygon_regions_clearly():
    from ltlplan.plan import resolve_task

    m = ltlplan.Map.from_dict(floor())
    dfa, _ = resolve_task("F ell", m, m.decompose())
    with pytest.raises(ValueError, match="region 'ell' is a polygon"):
        _core.task_optimum(m.core, dfa)


# --- the validator, fuzzed against a brute-force oracle -----------------------------------------

DOCUMENTED = (
    "needs at least 3 vertices",
    "needs at least 3 distinct vertices",
    "must be finite",
    "are the same point",
    "cross at",
    "cross or touch at",
    "has no area",
    "is too thin for polygon_resolution",
    "overlap",
    "is outside the workspace",
)


def simple_by_brute_force(v: list[tuple[float, float]]) -> bool:
    """Whether a polygon whose edges are all axis-aligned and of positive length is simple: no
    two neighbouring edges run back along each other, no two other edges share a point."""
    n = len(v)
    edges = [(v[i], v[(i + 1) % n]) for i in range(n)]

    def box(e):
        (ax, ay), (bx, by) = e
        return min(ax, bx), min(ay, by), max(ax, bx), max(ay, by)

    for i in range(n):
        (ax, ay), (bx, by) = edges[i]
        (cx, cy), (dx, dy) = edges[(i + 1) % n]
        if (bx - ax) * (dx - cx) + (by - ay) * (dy - cy) < 0:  # collinear and opposite
            return False
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            a, b = box(edges[i]), box(edges[j])
            if a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]:
                return False
    return True


def _orient(a, b, c) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def simple_slanted_by_brute_force(v: list[tuple[float, float]]) -> bool:
    """Whether a polygon (slanted edges allowed, no zero-length edge) is simple, testing every
    pair of edges (with the same orientation predicate as the core): neighbours only meet at
    their common vertex (no turning back along a line), other edges share no point."""
    n = len(v)
    edges = [(v[i], v[(i + 1) % n]) for i in range(n)]

    def on(a, b, c) -> bool:
        return min(a[0], b[0]) <= c[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= c[1] <= max(a[1], b[1])

    def meet(a, b, c, d) -> bool:
        o1, o2, o3, o4 = _orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)
        if o1 * o2 < 0 and o3 * o4 < 0:
            return True
        return (
            (o1 == 0 and on(a, b, c))
            or (o2 == 0 and on(a, b, d))
            or (o3 == 0 and on(c, d, a))
            or (o4 == 0 and on(c, d, b))
        )

    for i in range(n):
        a, b = edges[i]
        c = edges[(i + 1) % n][1]
        back = (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1]) < 0
        if n > 3 and _orient(a, b, c) == 0 and back:
            return False
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if meet(*edges[i], *edges[j]):
                return False
    return True


def ray_inside(v, p) -> bool:
    inside = False
    for i in range(len(v)):
        (xi, yi), (xj, yj) = v[i], v[i - 1]
        if (yi > p[1]) != (yj > p[1]) and p[0] < (xj - xi) * (p[1] - yi) / (yj - yi) + xi:
            inside = not inside
    return inside


def walk_polygon(moves: list[int], scale: float) -> list[tuple[float, float]]:
    """Vertices of a closed rectilinear walk: alternating x and y moves from (0, 0), closed by
    an x move back to x = 0 and the implicit y move to the start."""
    x = y = 0.0
    v = [(x, y)]
    for k, d in enumerate(moves):
        if k % 2 == 0:
            x += d * scale
        else:
            y += d * scale
        v.append((x, y))
    if len(moves) % 2 == 1:  # end with a y move
        v.append((x, y))
    v.append((0.0, y))
    return v


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    moves=st.lists(st.integers(-6, 6), min_size=1, max_size=24),
    scale=st.sampled_from([1.0, 0.25, 1e-3]),
    slant=st.one_of(st.none(), st.tuples(st.integers(0, 30), st.floats(-0.5, 0.5, allow_nan=False))),
    closing=st.booleans(),
    reverse=st.booleans(),
    zero=st.sampled_from([False, False, False, True]),
)
def test_fuzz_validator_gives_only_documented_errors_and_exact_covers(
    moves, scale, slant, closing, reverse, zero
):
    if not zero:  # most walks without zero-length moves, so that crossings and covers are tested
        moves = [d or 1 for d in moves]
    v = walk_polygon(moves, scale)
    if reverse:
        v = v[::-1]
    if slant is not None and slant[1] != 0.0:
        k = slant[0] % len(v)
        v[k] = (v[k][0] + slant[1] * scale, v[k][1])
    given_v = [list(p) for p in v] + ([list(v[0])] if closing else [])
    base = {"schema_version": 1, "workspace": {"rect": [-200, -200, 200, 200]}, "start": [199, 199]}
    for where in ("regions", "obstacles"):
        data = dict(base, **{where: [{"name": "p", "polygon": copy.deepcopy(given_v)}]})
        msg = ""
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ltlplan.MapWarning)
                m = ltlplan.Map.from_dict(data)
        except ValueError as e:
            msg = str(e)
            assert msg.startswith(f"{where}[0].polygon"), msg
            assert any(d in msg for d in DOCUMENTED), msg
            accepted = False
        else:
            accepted = True
        # the oracle: the same decision
        w = [tuple(p) for p in given_v]
        if len(w) > 1 and w[0] == w[-1]:  # one explicit closing vertex is dropped
            w.pop()
        n = len(w)
        zero = any(w[i] == w[(i + 1) % n] for i in range(n))
        slanted = any(w[i][0] != w[(i + 1) % n][0] and w[i][1] != w[(i + 1) % n][1] for i in range(n))
        xs, ys = np.array(w).T if n else (np.zeros(0), np.zeros(0))
        shoelace = abs(0.5 * float(np.sum(xs * np.roll(ys, -1) - np.roll(xs, -1) * ys)))
        if slanted:
            expect = n >= 3 and not zero and simple_slanted_by_brute_force(w) and shoelace > 0
        else:
            expect = n >= 3 and not zero and simple_by_brute_force(w)
        if slanted and not accepted and "is too thin for polygon_resolution" in msg:
            continue  # a region thinner than the resolution everywhere: refused, documented
        assert accepted == expect, (where, w)
        if not accepted:
            continue
        pieces = m.region("p").pieces if where == "regions" else tuple(o.rect for o in m.obstacles)
        area = sum((p[2] - p[0]) * (p[3] - p[1]) for p in pieces)
        if slanted:  # the outer cover holds the polygon
            assert area >= shoelace * (1 - 1e-12) - 1e-12
            rng = random.Random(len(w))
            x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()
            for _ in range(50):
                p = (rng.uniform(x0, x1), rng.uniform(y0, y1))
                if ray_inside(w, p):
                    assert any(q[0] <= p[0] <= q[2] and q[1] <= p[1] <= q[3] for q in pieces), (w, p)
            continue
        assert area == pytest.approx(shoelace, rel=1e-12, abs=1e-12)
        for i, a in enumerate(pieces):
            for b in pieces[i + 1 :]:
                assert not (a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3])
        rng = random.Random(len(w))
        x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()
        for _ in range(50):
            p = (rng.uniform(x0, x1), rng.uniform(y0, y1))
            in_pieces = any(q[0] < p[0] < q[2] and q[1] < p[1] < q[3] for q in pieces)
            assert in_pieces == ray_inside(w, p), (w, p)


def test_target_in_a_polygon_region_near_its_reflex_corner():
    d = floor()
    d["regions"][0]["target"] = [8.9, 6.9]
    d["regions"][0]["target_tolerance"] = 0.4
    m = ltlplan.Map.from_dict(d)
    dec = m.decompose()
    h = 0.4 / np.sqrt(2)
    got = sorted(tuple(p) for p in dec.visit_pieces[0])
    # the target's square cut to the L: its part in the notch above the lower arm is left out
    want = sorted([(8.9 - h, 6.9 - h, 9.0, 7.0), (9.0, 6.9 - h, 8.9 + h, 6.9 + h)])
    assert np.allclose(got, want)
    assert dec.visit_depths[0] == -1.0
    res = ltlplan.plan(m, "F ell", planner="rrtconnect", seed=1, verify=True)
    assert res.solved and res.tracking.passed, res.message
    assert min(np.hypot(x - 8.9, y - 6.9) for x, y in res.path) <= 0.4
    # a target in the notch is outside the polygon
    d["regions"][0]["target"] = [8.5, 8.5]
    assert "regions[0].target: (8.5, 8.5) is outside the region 'ell' (a polygon)" in error_of(d)


def test_visit_depth_fallbacks_for_polygon_regions():
    thin = [[1, 5], [5, 5], [5, 5.4], [1.4, 5.4], [1.4, 8], [1, 8]]  # an L of 0.4 m wide arms
    blocked = [[7, 1], [11, 1], [11, 4], [9, 4], [9, 2], [7, 2]]  # an L under an obstacle
    d = floor(
        regions=[{"name": "thin", "polygon": thin}, {"name": "hidden", "polygon": blocked}],
        obstacles=[{"name": "cover", "rect": [6.5, 0.5, 11.5, 4.5]}],
    )
    with pytest.warns(ltlplan.MapWarning, match="region 'hidden' is entirely covered by obstacles"):
        m = ltlplan.Map.from_dict(d)
    dec = m.decompose()  # visit depth = the radius, 0.3 m
    notes = " ".join(dec.visit_notes)
    assert "region 'thin': no part of the polygon is deeper than visit_depth 0.3 m" in notes
    assert "region 'hidden': its part deeper than visit_depth 0.3 m is blocked by obstacles" in notes
    assert list(dec.visit_depths) == [0.0, 0.0]
    assert sorted(map(tuple, dec.visit_pieces[0])) == sorted(m.region("thin").pieces)
    # a depth the arms allow: the erosion keeps the disc inside the L
    dec = m.decompose(visit_depth=0.15)
    assert dec.visit_depths[0] == 0.15
    area = sum((p[2] - p[0]) * (p[3] - p[1]) for p in dec.visit_pieces[0])
    # the arms shrunk by 0.15 on each side: 3.7 x 0.1 and 0.1 x 2.7, sharing 0.1 x 0.1
    assert area == pytest.approx(0.37 + 0.27 - 0.01, abs=1e-9)


@pytest.mark.parametrize("merge", [True, False])
def test_cells_match_the_polygons_with_and_without_merging(merge):
    m = ltlplan.Map.from_json(FLOORPLAN)
    d = m.decompose(merge, visit_depth=0.0)
    paths = {r.name: MplPath(np.array(r.polygon)) for r in m.regions if r.polygon is not None}
    for c in d.cells:
        x0, y0, x1, y1 = c.rect
        centre = ((x0 + x1) / 2, (y0 + y1) / 2)
        for name, path in paths.items():
            assert (name in d.label_names(c.id)) == path.contains_point(centre), (merge, name, c.rect)
    free = sum(c.area for c in d.cells)
    assert free == pytest.approx(m.decompose(not merge, visit_depth=0.0).free_area)


# --- slanted edges: outer covers for obstacles, three-valued bands for regions --------------------

SLANTED = ROOT / "examples" / "slanted" / "slanted.json"


def _seg_point(p, a, b) -> float:
    p, a, b = (np.asarray(v, dtype=float) for v in (p, a, b))
    d = b - a
    t = 0.0 if not d.any() else float(np.clip(np.dot(p - a, d) / np.dot(d, d), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * d)))


def _seg_seg(a, b, c, d) -> float:
    """Exact distance between two segments (0 when they cross)."""
    o1, o2, o3, o4 = _orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return 0.0
    return min(_seg_point(a, c, d), _seg_point(b, c, d), _seg_point(c, a, b), _seg_point(d, a, b))


def seg_polygon_distance(a, b, v) -> float:
    """Distance from the segment ab to the closed polygon v (0 when it enters it)."""
    if ray_inside(v, a) or ray_inside(v, b):
        return 0.0
    return min(_seg_seg(a, b, v[i], v[(i + 1) % len(v)]) for i in range(len(v)))


def boundary_distance(v, p) -> float:
    return min(_seg_point(p, v[i], v[(i + 1) % len(v)]) for i in range(len(v)))


def slanted_map(**extra) -> dict:
    d = json.loads(SLANTED.read_text())
    d.update(extra)
    return d


def test_slanted_covers_hold_the_polygons_and_visits_lie_in_them():
    m = ltlplan.Map.from_dict(slanted_map())
    h = 0.05
    rng = random.Random(3)
    for outline in m.obstacle_outlines:
        pieces = [o.rect for o in m.obstacles if o.name == outline.name]
        assert len(pieces) > 10
        v = outline.polygon
        xs, ys = np.array(v).T
        for _ in range(2000):
            p = (rng.uniform(xs.min() - 0.2, xs.max() + 0.2), rng.uniform(ys.min() - 0.2, ys.max() + 0.2))
            inside = any(q[0] <= p[0] <= q[2] and q[1] <= p[1] <= q[3] for q in pieces)
            if ray_inside(v, p):
                assert inside, (outline.name, p)  # the outer cover holds the polygon
            elif boundary_distance(v, p) > h + 1e-9:
                assert not inside, (outline.name, p)  # and strays at most polygon_resolution
    dec = m.decompose()
    for i, r in enumerate(m.regions):
        if r.polygon is None:
            continue
        v = r.polygon
        depth = dec.visit_depths[i]
        assert depth == pytest.approx(m.robot_radius)
        for q in dec.visit_pieces[i]:  # every visit rectangle keeps the disc inside the polygon
            for corner in ((q[0], q[1]), (q[2], q[1]), (q[2], q[3]), (q[0], q[3])):
                assert ray_inside(v, corner) or boundary_distance(v, corner) < 1e-9
                assert boundary_distance(v, corner) >= depth - 1e-9


@pytest.mark.parametrize("planner", _core.builtin_planner_names())
def test_slanted_example_with_every_planner_verified_and_clear_of_the_true_walls(planner):
    m = ltlplan.Map.from_json(SLANTED)
    res = ltlplan.plan(m, m.tasks["tour"]["ltl"], planner=planner, seed=2, verify=True)
    assert res.solved, res.message
    assert res.tracking is not None and res.tracking.passed, res.tracking
    path = np.asarray(res.path)
    walls = [o.polygon for o in m.obstacle_outlines]
    wet = m.region("wet").polygon
    hall = m.region("hall").polygon
    for a, b in zip(path[:-1], path[1:]):
        for w in walls:
            assert seg_polygon_distance(a, b, w) >= m.robot_radius - 1e-9
        assert seg_polygon_distance(a, b, wet) > 0.0  # the centre never enters the true wet floor
    # the hall is visited with the robot's disc inside the true hexagon
    assert any(ray_inside(hall, p) and boundary_distance(hall, p) >= m.robot_radius - 1e-9 for p in path)


@pytest.mark.parametrize("planner", _core.builtin_planner_names())
def test_slanted_corridor_a_few_radii_wide_is_planned_through(planner):
    # A barrier across the map whose one way through is the slanted corridor (about four radii wide).
    d = slanted_map(start=[2.0, 1.5], regions=[{"name": "top", "rect": [1, 9, 4, 11]}])
    d["obstacles"] = [o for o in d["obstacles"] if o["name"].startswith("corridor")]
    d["obstacles"] += [
        {"name": "barrier_w", "rect": [0, 3.4, 12.7, 3.6]},
        {"name": "barrier_e", "rect": [14.3, 3.4, 20, 3.6]},
    ]
    m = ltlplan.Map.from_dict(d)
    res = ltlplan.plan(m, "F top", planner=planner, seed=1, verify=True)
    assert res.solved, res.message
    assert res.tracking is not None and res.tracking.passed
    path = np.asarray(res.path)
    for a, b in zip(path[:-1], path[1:]):
        for o in m.obstacle_outlines:
            assert seg_polygon_distance(a, b, o.polygon) >= m.robot_radius - 1e-9


def test_slanted_region_bands_are_three_valued_and_shrink_with_the_resolution():
    cells = []
    bands = []
    for h in (0.2, 0.05, 0.02):
        m = ltlplan.Map.from_dict(slanted_map(polygon_resolution=h))
        dec = m.decompose(visit_depth=0.0)
        cells.append(dec.num_cells)
        band = sum(c.area for c in dec.cells if any(n.endswith("?") for n in dec.visit_label_names(c.id)))
        bands.append(band)
        # the band lies within h of a slanted edge of its region
        for c in dec.cells:
            for n in dec.visit_label_names(c.id):
                if n.endswith("?"):
                    v = m.region(n[:-1]).polygon
                    x0, y0, x1, y1 = c.rect
                    centre = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
                    assert boundary_distance(v, centre) <= h + 1e-9
    assert cells[0] < cells[1] < cells[2]
    assert bands[0] > bands[1] > bands[2] > 0
    # G !wet reads the band as wet: a start just outside the true wet floor, in its band, already
    # breaks the task (conservative), one outside the band does not
    m = ltlplan.Map.from_dict(slanted_map(robot_radius=0.0))
    dec = m.decompose()
    a, b = np.array([9.5, 0.8]), np.array([7.75, 3.2])  # a slanted edge of the triangle
    out = np.array([2.4, 1.75]) / np.hypot(2.4, 1.75)
    starts = [a + t * (b - a) + 0.003 * out for t in np.linspace(0.1, 0.9, 41)]
    in_band = [p for p in starts if dec.visit_label_names(dec.locate(tuple(p))) == ["wet?"]]
    assert in_band and not any(ray_inside(m.region("wet").polygon, p) for p in in_band)
    start = [float(v) for v in in_band[0]]
    res = ltlplan.plan(ltlplan.Map.from_dict(slanted_map(robot_radius=0.0, start=start)), "G !wet & F dock")
    assert not res.solved
    clear = [float(v) for v in a + 0.5 * (b - a) + 0.2 * out]
    res = ltlplan.plan(ltlplan.Map.from_dict(slanted_map(robot_radius=0.0, start=clear)), "G !wet & F dock")
    assert res.solved, res.message


def test_polygon_resolution_has_one_spelling_and_is_checked():
    m = ltlplan.Map.from_json(SLANTED, polygon_resolution=0.1)
    assert json.loads(m.core.to_json_text())["polygon_resolution"] == 0.1
    coarse = len(m.obstacles)
    fine = len(ltlplan.Map.from_json(SLANTED).obstacles)
    assert coarse < fine
    assert "polygon_resolution: must be a finite number > 0" in error_of(slanted_map(polygon_resolution=0))
    assert "polygon_resolution" in error_of(slanted_map(polygon_resolution="x"))
    # rectilinear polygons do not depend on it
    a = ltlplan.Map.from_json(FLOORPLAN)
    b = ltlplan.Map.from_json(FLOORPLAN, polygon_resolution=0.7)
    assert [o.rect for o in a.obstacles] == [o.rect for o in b.obstacles]
    assert [r.pieces for r in a.regions] == [r.pieces for r in b.regions]


def test_slanted_regions_are_refused_by_goal_scheduling_and_the_task_optimum():
    from ltlplan.plan import resolve_task

    m = ltlplan.Map.from_json(SLANTED)
    none = ltlplan.plan(m, "F hall", high_level="none")
    assert none.status == "unsupported_task" and "region 'hall' is a polygon" in none.message
    dfa, _ = resolve_task("F hall", m, m.decompose())
    with pytest.raises(ValueError, match="region 'rug' is a polygon"):
        _core.task_optimum(m.core, dfa)


def test_cli_polygon_resolution_flag_reaches_the_map(tmp_path, capsys):
    from ltlplan.cli import main

    out = tmp_path / "r.json"
    argv = ["plan", str(SLANTED), "--task_name", "corridor", "--verify", "--json", str(out)]
    assert main([*argv, "--polygon_resolution", "0.2"]) == 0
    coarse = json.loads(out.read_text())
    assert main(argv) == 0
    default = json.loads(out.read_text())
    capsys.readouterr()
    # both solved; the coarser cover is another map (its fingerprint) with fewer cells
    assert coarse["status"] == default["status"] == "solved"
    assert coarse["map"]["fingerprint"] != default["map"]["fingerprint"]
    last = [max(max(s) for s in r["stage_cells"]) for r in (coarse, default)]
    assert last[0] < last[1]
    assert main([*argv, "--polygon_resolution", "-1"]) != 0
    assert "polygon_resolution: must be a finite number > 0" in capsys.readouterr().err
