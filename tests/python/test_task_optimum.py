"""The whole task's optimum (``_core.task_optimum``) and whole-task shortening (``shorten_task``)."""

from __future__ import annotations

import itertools
import json

import numpy as np
import pytest
from conftest import CHOICE_LTL, EXAMPLES, SEQUENTIAL_LTL

import ltlplan
from ltlplan import _core
from ltlplan.plan import resolve_task


def optimum(m: ltlplan.Map, task: str, **kw):
    dfa, _ = resolve_task(task, m, m.decompose())
    return _core.task_optimum(m.core, dfa, **kw)


def length(path) -> float:
    p = np.asarray(path, dtype=float)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def small_map(obstacles=(), regions=(), start=(1.0, 1.0), radius=0.0) -> ltlplan.Map:
    return ltlplan.Map.from_dict(
        {
            "schema_version": 1,
            "name": "small",
            "workspace": {"rect": [0, 0, 10, 10]},
            "start": list(start),
            "robot_radius": radius,
            "regions": [{"name": n, "rect": list(r)} for n, r in regions],
            "obstacles": [{"name": f"o{i}", "rect": list(r)} for i, r in enumerate(obstacles)],
        }
    )


def test_paper_optimum_interval_and_path(paper_map):
    r = optimum(paper_map, SEQUENTIAL_LTL, spacing=0.05)
    assert r["found"] and r["lower_certified"]
    assert r["lower"] <= r["upper"] <= r["lower"] + r["events"] * r["spacing"] + 1e-6
    path = np.asarray(r["path"])
    assert tuple(path[0]) == paper_map.start
    assert length(path) == pytest.approx(r["upper"], abs=1e-9)
    # Its bends on this map are corners: the optimum is the upper bound, 24.33 m.
    assert r["upper"] == pytest.approx(24.3256, abs=1e-3)
    # The path visits g1, g2, g3, g4 in order (first touch) and stays out of us after g1.
    choice = optimum(paper_map, CHOICE_LTL, spacing=0.05)
    assert choice["found"] and choice["upper"] < r["upper"]


def test_two_visits_match_a_brute_force_over_the_first_region():
    # No obstacles: the optimum of "a, then b" is the least |s - p| + dist(p, b) over a's boundary.
    a, b = (4.0, 8.0, 6.0, 9.0), (8.0, 1.0, 9.0, 2.0)
    m = small_map(regions=[("a", a), ("b", b)])
    s = np.array(m.start)
    t = np.linspace(0.0, 1.0, 40001)
    corners = np.array([[a[0], a[1]], [a[2], a[1]], [a[2], a[3]], [a[0], a[3]]])
    pts = np.concatenate([corners[i] + t[:, None] * (corners[(i + 1) % 4] - corners[i]) for i in range(4)])
    near_b = np.clip(pts, [b[0], b[1]], [b[2], b[3]])
    brute = float(np.min(np.linalg.norm(pts - s, axis=1) + np.linalg.norm(near_b - pts, axis=1)))
    r = optimum(m, "F(a & F b)", spacing=0.02)
    assert r["found"]
    assert r["lower"] <= brute + 1e-9
    assert r["upper"] >= brute - 1e-6
    assert r["upper"] - brute < 0.01


def test_reach_avoid_equals_the_shortest_path_around_the_forbidden_region():
    # "a, never z": z is one more obstacle; the visibility-graph oracle gives the same length.
    obstacles = [(3.0, 0.0, 4.0, 6.0), (6.0, 4.0, 7.0, 10.0)]
    z = (4.5, 3.0, 5.5, 8.0)
    a = (8.0, 8.0, 9.0, 9.0)
    m = small_map(obstacles=obstacles, regions=[("a", a), ("z", z)])
    r = optimum(m, "F a & G !z", spacing=0.1)
    ref, _ = _core.shortest_path([*obstacles, z], (0, 0, 10, 10), m.start, a)
    assert r["found"]
    assert r["upper"] == pytest.approx(ref, abs=1e-6)
    assert r["lower"] <= ref + 1e-9


def test_robot_radius_interval_holds_the_round_corner_optimum():
    m = small_map(obstacles=[(4.0, 0.0, 5.0, 6.0)], regions=[("a", (8.0, 1.0, 9.0, 2.0))], radius=0.5)
    r = optimum(m, "F a", spacing=0.05)
    assert r["found"]
    # The grown obstacle with square corners gives a path no shorter than the round-corner optimum.
    grown = [(3.5, -1.0, 5.5, 6.5)]
    square, _ = _core.shortest_path(grown, (0.5, 0.5, 9.5, 9.5), m.start, (8.0, 1.0, 9.0, 2.0))
    assert r["lower"] <= r["upper"] <= square + 1e-9
    assert r["upper"] - r["lower"] < 0.02 * r["upper"]


def test_bad_input_raises_value_error(paper_map):
    dfa, _ = resolve_task(SEQUENTIAL_LTL, paper_map, paper_map.decompose())
    with pytest.raises(ValueError, match="spacing"):
        _core.task_optimum(paper_map.core, dfa, spacing=-1.0)
    with pytest.raises(ValueError, match="corner_steps"):
        _core.task_optimum(paper_map.core, dfa, corner_steps=0)
    m = small_map(regions=[("a", (4.0, 4.0, 5.0, 5.0))])
    with pytest.raises(ValueError, match="repeated letter"):
        optimum(m, "X X a")


def test_shorten_task_option_spelling_and_default():
    assert ltlplan.default_options()["shorten_task"] is True
    with pytest.raises(ValueError, match="shorten_task"):
        ltlplan.plan(small_map(regions=[("a", (4, 4, 5, 5))]), "F a", shorten_task="yes")


@pytest.fixture(scope="module")
def sequential_optimum():
    m = ltlplan.Map.from_json(EXAMPLES / "paper.json")
    return optimum(m, SEQUENTIAL_LTL, spacing=0.01)


@pytest.mark.parametrize("planner", ["rrt", "rrtconnect", "prm", "rrtstar", "prmstar"])
def test_paper_sequential_task_near_its_optimum(paper_map, planner, sequential_optimum):
    opt = sequential_optimum
    on = ltlplan.plan(paper_map, SEQUENTIAL_LTL, planner=planner, seed=4)
    off = ltlplan.plan(paper_map, SEQUENTIAL_LTL, planner=planner, seed=4, shorten_task=False)
    assert on.status == "solved" and off.status == "solved"
    for res in (on, off):
        assert length(res.path) >= opt["lower"] - 1e-6  # shorter than the optimum would be a bug
    bound = 1.01 if planner.endswith("star") else 1.02
    assert length(on.path) / opt["lower"] <= bound
    assert length(on.path) < length(off.path)
    # The soft clearance (0.1 m) is kept from every obstacle: the paper's map has room for it.
    path = np.asarray(on.path)
    near = min(
        _core.segment_rect_distance(tuple(a), tuple(b), o.rect)
        for a, b in itertools.pairwise(path)
        for o in paper_map.obstacles
    )
    assert near >= 0.1 - 1e-6
    tracked = ltlplan.plan(paper_map, SEQUENTIAL_LTL, planner=planner, seed=4, verify=True)
    assert tracked.tracking.passed, tracked.tracking.summary()


def test_cli_and_config_spell_shorten_task(tmp_path, paper_map_path):
    from ltlplan.cli import main

    out = tmp_path / "r.json"
    task = "F(g1 & F g2)"
    assert main(["plan", str(paper_map_path), "--ltl", task, "--no-shorten_task", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["options"]["shorten_task"] is False
    assert main(["plan", str(paper_map_path), "--ltl", task, "--json", str(out)]) == 0
    on = json.loads(out.read_text())
    assert on["options"]["shorten_task"] is True
    assert on["path_length"] < doc["path_length"]  # the visit to g1 is 1 mm deep, not the clearance
