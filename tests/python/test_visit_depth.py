"""Visiting means being there: visit_depth, region targets, the three-valued label trace, and
the robust reading of the task's DFA (planning, the label trace and verification agree)."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

import ltlplan
from ltlplan import _core
from ltlplan.labels import label_trace, visit_completions, visit_run
from ltlplan.plan import resolve_task


def make_map(regions, obstacles=(), radius=0.3, start=(0.6, 0.6), size=(10.0, 4.0)):
    return ltlplan.Map.from_dict(
        {
            "schema_version": 1,
            "name": "visit",
            "workspace": {"rect": [0.0, 0.0, size[0], size[1]]},
            "start": list(start),
            "robot_radius": radius,
            "regions": [dict(r) for r in regions],
            "obstacles": [{"name": n, "rect": list(r)} for n, r in obstacles],
        }
    )


def depth_along(path, rect, spacing=0.002):
    """Depth of the robot's centre in ``rect`` at points at most ``spacing`` apart along the
    path (positive inside, negative outside)."""
    pts = [np.asarray(path[0], dtype=float)]
    for a, b in itertools.pairwise(np.asarray(path, dtype=float)):
        n = max(1, math.ceil(np.linalg.norm(b - a) / spacing))
        pts.extend(a + t * (b - a) for t in np.linspace(0.0, 1.0, n + 1)[1:])
    p = np.array(pts)
    return np.minimum(
        np.minimum(p[:, 0] - rect[0], rect[2] - p[:, 0]), np.minimum(p[:, 1] - rect[1], rect[3] - p[:, 1])
    )


def stretches(dep):
    """The maximal depth of each stretch of positive depth, in order."""
    out = []
    cur = None
    for x in dep:
        if x > 0.0:
            cur = x if cur is None else max(cur, x)
        elif cur is not None:
            out.append(cur)
            cur = None
    if cur is not None:
        out.append(cur)
    return out


ROOM = {"name": "room", "rect": [4.0, 0.0, 7.0, 4.0]}


# ------------------------------------------------------------------------------------------
# the default: the robot's disc inside the region
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("planner", ["rrt", "rrtconnect", "prm", "rrtstar", "prmstar"])
def test_a_visit_gets_the_disc_inside_the_region(planner):
    m = make_map([ROOM])
    for seed in range(3):
        res = ltlplan.plan(m, "F room", planner=planner, seed=seed, verify=True)
        assert res.solved, res.message
        assert res.tracking.passed, res.tracking.reason
        dep = depth_along(res.path, ROOM["rect"])
        assert dep.max() >= 0.3 - 1e-9
        # the driven robot got there too
        assert depth_along(res.tracking.trajectory[:, :2], ROOM["rect"]).max() >= 0.3 - 1e-6
        trace = res.label_trace()
        assert frozenset({"room?"}) in trace and frozenset({"room"}) in trace
        assert visit_run(res.dfa, trace)[1]


@pytest.mark.parametrize("depth", [0.0, 0.1, 0.6, 1.2])
def test_visit_depth_sets_how_deep(depth):
    m = make_map([ROOM])
    res = ltlplan.plan(m, "F room", seed=1, visit_depth=depth, verify=True)
    assert res.solved and res.tracking.passed, res.tracking.reason if res.tracking else res.message
    assert res.decomposition.visit_depth == depth
    assert res.options["visit_depth"] == depth
    assert depth_along(res.path, ROOM["rect"]).max() >= depth - 1e-9
    if depth == 0.0:
        assert not res.decomposition.has_visit_bands
        assert all(not n.endswith("?") for x in res.label_trace() for n in x)


def test_the_released_rule_is_visit_depth_zero():
    """visit_depth=0 labels the cells as before: the centre inside the region."""
    m = make_map([ROOM, {"name": "dock", "rect": [8.0, 1.0, 9.0, 2.0]}])
    d0 = m.decompose(visit_depth=0.0)
    for c in d0.cells:
        assert list(d0.visit_label_names(c.id)) == list(d0.label_names(c.id))
        assert list(c.visit_indices) == list(c.label_indices)


def test_a_region_too_small_for_the_disc_falls_back_to_the_centre():
    narrow = {"name": "nook", "rect": [5.0, 0.0, 5.5, 3.0]}  # 0.5 m wide, the disc is 0.6 m
    m = make_map([narrow])
    d = m.decompose()
    assert d.visit_depths == [0.0]
    assert tuple(d.visit_rects[0]) == tuple(narrow["rect"])
    assert len(d.visit_notes) == 1 and "'nook'" in d.visit_notes[0] and "too small" in d.visit_notes[0]
    res = ltlplan.plan(m, "F nook", seed=0, verify=True)
    assert res.solved and res.tracking.passed, res.tracking.reason
    assert depth_along(res.path, narrow["rect"]).max() > 0.0
    assert frozenset({"nook"}) in res.label_trace()
    # a depth it can take is used
    d2 = m.decompose(visit_depth=0.2)
    assert d2.visit_depths == [0.2]


def test_a_region_whose_deep_part_is_blocked_falls_back_to_the_centre():
    """The part of the region the disc can be in is a strip along its edge: the deep part is
    under a table (grown by the radius)."""
    region = {"name": "bay", "rect": [4.0, 0.0, 6.0, 2.0]}
    m = make_map([region], obstacles=[("table", (4.6, 0.6, 5.4, 1.4))])
    d = m.decompose()
    assert d.visit_depths == [0.0] and "blocked" in d.visit_notes[0]
    res = ltlplan.plan(m, "F bay", seed=0, verify=True)
    assert res.solved and res.tracking.passed, res.tracking.reason


# ------------------------------------------------------------------------------------------
# counting: two visits need a real exit in between
# ------------------------------------------------------------------------------------------
TWICE = "F(room & F(!room & F room))"


def test_counting_by_hand_made_paths():
    m = make_map([ROOM])
    d = m.decompose()
    dfa, _ = resolve_task(TWICE, m, d)
    y = 2.0
    # in deep, back to 0.1 m inside (the band), in deep again: one visit
    hop = np.array([[0.6, y], [5.0, y], [4.1, y], [5.0, y]])
    assert not visit_run(dfa, label_trace(d, hop))[1]
    # the same with the centre just outside the region in between: two visits
    out = np.array([[0.6, y], [5.0, y], [3.95, y], [5.0, y]])
    assert visit_run(dfa, label_trace(d, out))[1]
    # two hops of 20 um over the edge are no visit at all
    tiny = np.array([[0.6, y], [4.00002, y], [3.9, y], [4.00002, y]])
    assert not visit_run(dfa, label_trace(d, tiny))[1]
    # the centre rule (visit_depth 0) counts the tiny hops: what the option changes
    d0 = m.decompose(visit_depth=0.0)
    dfa0, _ = resolve_task(TWICE, m, d0)
    assert visit_run(dfa0, label_trace(d0, tiny))[1]


@pytest.mark.parametrize("planner", ["rrt", "prm", "rrtstar"])
def test_counting_plans_leave_and_come_back(planner):
    m = make_map([ROOM])
    for seed in range(3):
        res = ltlplan.plan(m, TWICE, planner=planner, seed=seed, verify=True)
        assert res.solved and res.tracking.passed, res.tracking.reason if res.tracking else res.message
        s = stretches(depth_along(res.path, ROOM["rect"]))
        # two stretches with the centre inside, each with the disc inside; between them the
        # centre is out of the region
        assert len(s) >= 2 and sum(x >= 0.3 - 1e-9 for x in s) >= 2, s
        s_driven = stretches(depth_along(res.tracking.trajectory[:, :2], ROOM["rect"]))
        assert sum(x >= 0.3 - 1e-3 for x in s_driven) >= 2, s_driven


# ------------------------------------------------------------------------------------------
# avoidance: the band counts as inside
# ------------------------------------------------------------------------------------------
def test_the_band_of_a_forbidden_region_counts_as_entering_it():
    wet = {"name": "wet", "rect": [4.0, 0.0, 5.0, 4.0]}
    goal = {"name": "goal", "rect": [8.0, 0.0, 10.0, 4.0]}
    m = make_map([wet, goal])
    d = m.decompose()
    dfa, _ = resolve_task("F goal & G !wet", m, d)
    # along the wet floor's edge, the centre 0.1 m inside it (less than visit_depth): a violation
    graze = np.array([[0.6, 0.6], [4.1, 0.6], [4.1, 3.5]])
    states, ok = visit_run(dfa, label_trace(d, graze))
    assert not ok and dfa.trap in states[-1]
    # a task that needs the wet floor crossed cannot be planned
    res = ltlplan.plan(m, "F goal & G !wet", seed=0)
    assert res.status == "unsatisfiable"
    # with a gap around it, the plan goes round and never has its centre in the region
    m2 = make_map([{"name": "wet", "rect": [4.0, 0.0, 5.0, 2.5]}, goal])
    res = ltlplan.plan(m2, "F goal & G !wet", seed=0, verify=True)
    assert res.solved and res.tracking.passed, res.tracking.reason
    assert depth_along(res.path, (4.0, 0.0, 5.0, 2.5)).max() <= 1e-9
    assert visit_run(res.dfa, res.label_trace())[1]


def test_the_visit_rule_never_lets_a_forbidden_region_in():
    """For every three-valued letter, the robust DFA step is one of the task DFA's steps for a
    reading of the letter, and a band letter of a forbidden region is the trap."""
    wet = {"name": "wet", "rect": [4.0, 0.0, 5.0, 4.0]}
    m = make_map([wet, ROOM | {"rect": [6.0, 0.0, 9.0, 4.0]}])
    d = m.decompose()
    dfa, _ = resolve_task("G !wet & F room", m, d)
    for c in d.cells:
        letter = d.visit_label_names(c.id)
        states, _ = visit_run(dfa, [letter])
        if "wet" in letter or "wet?" in letter:
            assert dfa.trap in states[-1]


# ------------------------------------------------------------------------------------------
# targets
# ------------------------------------------------------------------------------------------
def test_a_region_target_is_reached():
    dock = {"name": "dock", "rect": [7.0, 0.0, 10.0, 4.0], "target": [9.2, 0.8], "target_tolerance": 0.05}
    m = make_map([dock])
    d = m.decompose()
    assert d.visit_depths == [-1.0]
    h = 0.05 / math.sqrt(2.0)
    assert np.allclose(d.visit_rects[0], (9.2 - h, 0.8 - h, 9.2 + h, 0.8 + h))
    for planner in ("rrt", "prm", "rrtconnect"):
        res = ltlplan.plan(m, "F dock", planner=planner, seed=0, verify=True)
        assert res.solved and res.tracking.passed, res.tracking.reason if res.tracking else res.message
        dist = np.hypot(res.path[:, 0] - 9.2, res.path[:, 1] - 0.8).min()
        assert dist <= 0.05 + 1e-9
        driven = res.tracking.trajectory[:, :2]
        assert np.hypot(driven[:, 0] - 9.2, driven[:, 1] - 0.8).min() <= 0.05 + 1e-6


def test_the_target_is_read_the_same_from_a_dict_and_from_text():
    dock = {
        "name": "dock",
        "rect": [7.0, 0.0, 10.0, 4.0],
        "target": [9.0, 1.0],
        "target_tolerance": 0.2,
        "target_heading": 1.5,
        "heading_tolerance": 0.3,
    }
    data = {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, 10, 4]},
        "start": [0.6, 0.6],
        "robot_radius": 0.3,
        "regions": [dock],
    }
    from_dict = _core.Map.from_dict(data)
    from_text = _core.Map.from_json_text(json.dumps(data))
    for cm in (from_dict, from_text):
        r = cm.regions[0]
        assert r.target == (9.0, 1.0) and r.target_tolerance == 0.2
        assert r.target_heading == 1.5 and r.heading_tolerance == 0.3
    assert from_dict.to_json_text() == from_text.to_json_text()
    spec = ltlplan.Map.from_dict(data).regions[0]
    assert spec.target == (9.0, 1.0) and spec.target_heading == 1.5


# ------------------------------------------------------------------------------------------
# bad input names the field
# ------------------------------------------------------------------------------------------
BAD_TARGETS = [
    ({"target": [2.0, 1.0]}, "regions[0].target", "outside the region"),
    ({"target": [9.0, 0.1]}, "regions[0].target", "robot_radius"),
    ({"target": [8.2, 2.0]}, "regions[0].target", "obstacle 'pillar'"),
    ({"target": [9.0, 1.0], "target_tolerance": 0.0}, "regions[0].target_tolerance", "> 0"),
    ({"target": [9.0, 1.0], "target_tolerance": -1}, "regions[0].target_tolerance", "> 0"),
    ({"target_heading": 1.0}, "regions[0].target_heading", "needs a target"),
    ({"target": [9.0, 1.0], "heading_tolerance": 4.0}, "regions[0].heading_tolerance", "pi"),
    ({"target": "x"}, "regions[0].target", ""),
]


@pytest.mark.parametrize(("extra", "field", "words"), BAD_TARGETS)
@pytest.mark.parametrize("text", [False, True])
def test_bad_targets_are_value_errors_naming_the_field(extra, field, words, text):
    data = {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, 10, 4]},
        "start": [0.6, 0.6],
        "robot_radius": 0.3,
        "regions": [{"name": "dock", "rect": [7.0, 0.0, 10.0, 4.0], **extra}],
        "obstacles": [{"name": "pillar", "rect": [8.0, 1.8, 8.3, 2.2]}],
    }
    with pytest.raises(ValueError, match=r"regions\[0\]\.") as e:
        if text:
            _core.Map.from_json_text(json.dumps(data))
        else:
            _core.Map.from_dict(data)
    assert str(e.value).startswith(field), str(e.value)
    assert words in str(e.value)


@pytest.mark.parametrize("bad", [-0.1, math.inf, math.nan, "deep", True])
def test_bad_visit_depth_is_a_value_error(bad):
    m = make_map([ROOM])
    with pytest.raises(ValueError, match="visit_depth"):
        ltlplan.plan(m, "F room", visit_depth=bad)
    with pytest.raises(ValueError, match="visit_depth"):
        m.decompose(visit_depth=bad)


def test_options_and_decomposition_must_agree_on_visit_depth():
    m = make_map([ROOM])
    d = m.decompose(visit_depth=0.5)
    dfa, _ = resolve_task("F room", m, d)
    with pytest.raises(
        ValueError, match=r"visit_depth: the options ask for 0\.3 m but the decomposition was built for 0\.5"
    ):
        _core.plan(d, dfa, {})
    assert _core.plan(d, dfa, {"visit_depth": 0.5}).status == "solved"
    with pytest.raises(ValueError, match="visit_depth"):
        _core.plan(d, dfa, {"visit_depth": -1.0})
    assert ltlplan.default_options()["visit_depth"] is None


def test_the_cli_takes_visit_depth(tmp_path, capsys):
    import json

    from ltlplan.cli import main

    path = tmp_path / "m.json"
    path.write_text(json.dumps(make_map([ROOM]).to_dict()))
    out = tmp_path / "plan.json"
    assert main(["plan", str(path), "--ltl", "F room", "--visit_depth", "0.8", "--json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["options"]["visit_depth"] == 0.8
    assert depth_along(np.array(doc["path"]), ROOM["rect"]).max() >= 0.8 - 1e-9
    assert main(["plan", str(path), "--ltl", "F room", "--visit_depth", "-1"]) != 0
    assert "visit_depth" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------
# oracles: the cells' letters against a per-point evaluation, the robust DFA against a
# brute-force run over every reading of the band letters
# ------------------------------------------------------------------------------------------
def brute_letter(p, regions, depth, blocked):
    """The three-valued letter at point p, from the regions' rectangles alone."""
    sure, band = [], []
    for k, r in enumerate(regions):
        rect = r["rect"]
        if not (rect[0] < p[0] < rect[2] and rect[1] < p[1] < rect[3]):
            continue
        if "target" in r:
            t = r["target"]
            h = r.get("target_tolerance", 0.1) / math.sqrt(2.0)
            v = (
                max(rect[0], t[0] - h),
                max(rect[1], t[1] - h),
                min(rect[2], t[0] + h),
                min(rect[3], t[1] + h),
            )
        elif depth > 0 and min(rect[2] - rect[0], rect[3] - rect[1]) > 2 * depth and not blocked[k]:
            v = (rect[0] + depth, rect[1] + depth, rect[2] - depth, rect[3] - depth)
        else:
            v = rect
        (sure if v[0] < p[0] < v[2] and v[1] < p[1] < v[3] else band).append(r["name"])
    return sorted(sure) + sorted(n + "?" for n in band)


def random_map(rng):
    radius = float(rng.choice([0.0, 0.1, 0.25, 0.4]))
    regions = []
    for k in range(int(rng.integers(1, 6))):
        x0, y0 = rng.uniform(0.0, 8.0), rng.uniform(0.0, 8.0)
        w, h = rng.uniform(0.2, 3.0), rng.uniform(0.2, 3.0)
        r = {"name": f"r{k}", "rect": [x0, y0, min(10.0, x0 + w), min(10.0, y0 + h)]}
        regions.append(r)
    obstacles = []
    for k in range(int(rng.integers(0, 4))):
        x0, y0 = rng.uniform(0.0, 9.0), rng.uniform(0.0, 9.0)
        obstacles.append((f"o{k}", (x0, y0, x0 + rng.uniform(0.1, 1.0), y0 + rng.uniform(0.1, 1.0))))
    return regions, obstacles, radius


def test_cell_letters_match_a_per_point_evaluation():
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(60):
        regions, obstacles, radius = random_map(rng)
        # a target in the first region where it is free
        r0 = regions[0]["rect"]
        t = [0.5 * (r0[0] + r0[2]), 0.5 * (r0[1] + r0[3])]
        if rng.random() < 0.5:
            regions[0]["target"] = t
            regions[0]["target_tolerance"] = float(rng.uniform(0.02, 0.5))
        try:
            m = ltlplan.Map.from_dict(
                {
                    "schema_version": 1,
                    "workspace": {"rect": [0, 0, 10, 10]},
                    "start": [9.9 - radius, 9.9 - radius] if radius < 0.4 else [9.5, 9.5],
                    "robot_radius": radius,
                    "regions": regions,
                    "obstacles": [{"name": n, "rect": list(r)} for n, r in obstacles],
                }
            )
        except ValueError:
            continue  # the start or the target in an obstacle: another draw
        depth = float(rng.choice([0.0, 0.05, 0.3, radius]))
        d = m.decompose(visit_depth=depth)
        # which regions' deep parts are blocked: from the decomposition's own notes is what we
        # test, so find it by sampling the deep part against the grown obstacles
        grown = [(r[0] - radius, r[1] - radius, r[2] + radius, r[3] + radius) for _, r in obstacles]
        ws = (radius, radius, 10 - radius, 10 - radius)
        blocked = []
        for r in regions:
            rect = r["rect"]
            inner = (rect[0] + depth, rect[1] + depth, rect[2] - depth, rect[3] - depth)
            if inner[0] >= inner[2] or inner[1] >= inner[3]:
                blocked.append(False)
                continue
            xs = np.linspace(inner[0], inner[2], 41)[1:-1]
            ys = np.linspace(inner[1], inner[3], 41)[1:-1]
            free = any(
                ws[0] < x < ws[2]
                and ws[1] < y < ws[3]
                and not any(g[0] < x < g[2] and g[1] < y < g[3] for g in grown)
                for x in xs
                for y in ys
            )
            blocked.append(not free)
        for c in d.cells:
            x0, y0, x1, y1 = c.rect
            for _ in range(3):
                p = (rng.uniform(x0, x1), rng.uniform(y0, y1))
                if not (x0 < p[0] < x1 and y0 < p[1] < y1):
                    continue
                assert list(d.visit_label_names(c.id)) == brute_letter(p, regions, depth, blocked), (
                    c.rect,
                    p,
                    depth,
                    regions,
                )
                checked += 1
    assert checked > 1000


def test_the_robust_dfa_matches_a_run_over_every_reading():
    """The core's visit DFA (what planning runs on) against visit_run (a set of states per
    letter, built in Python): on random walks through the cells of random maps and tasks."""
    rng = np.random.default_rng(11)
    tasks = [
        "F r0",
        "F(r0 & F(!r0 & F r0))",
        "F r0 & G !r1",
        "!r1 U r0",
        "G(r0 -> F r1)",
        "F(r0 & F r1) & G !r2",
    ]
    runs = 0
    for _ in range(30):
        regions, _, radius = random_map(rng)
        while len(regions) < 3:
            regions.append(
                {"name": f"r{len(regions)}", "rect": [1.0 + len(regions), 1.0, 2.5 + len(regions), 2.5]}
            )
        m = make_map(regions, radius=max(radius, 0.1), start=(9.5, 9.5), size=(10.0, 10.0))
        d = m.decompose()
        for task in tasks:
            dfa, _ = resolve_task(task, m, d)
            vd = _core.visit_dfa(d, dfa)
            for _ in range(10):
                c = d.start_cell
                q = int(vd.step(vd.initial, list(d.visit_label_names(c))))
                trace = [d.visit_label_names(c)]
                for _ in range(int(rng.integers(1, 25))):
                    nb = d.neighbors(c)
                    if not nb:
                        break
                    c = int(rng.choice(nb))
                    trace.append(d.visit_label_names(c))
                    q = int(vd.step(q, list(trace[-1])))
                states, ok = visit_run(dfa, trace)
                assert (q in set(vd.accepting)) == ok, (task, trace)
                if len(states[-1]) == 1:
                    assert q == next(iter(states[-1]))  # a known state keeps its number
                runs += 1
    assert runs == 30 * len(tasks) * 10


def test_visit_completions():
    assert visit_completions(["a", "b?"]) == [["a"], ["a", "b"]]
    assert sorted(visit_completions(["a?", "b?"])) == [[], ["a"], ["a", "b"], ["b"]]
    assert visit_completions([]) == [[]]


@pytest.mark.parametrize("heading", [math.pi / 2, -2.5, 0.0])
def test_a_docking_heading_is_reached_and_checked(heading):
    from ltlplan.control import simulate, verify_trajectory
    from ltlplan.control.tracking import stage_milestones

    dock = {
        "name": "dock",
        "rect": [7.0, 0.0, 10.0, 4.0],
        "target": [9.2, 2.0],
        "target_tolerance": 0.1,
        "target_heading": heading,
        "heading_tolerance": 0.1,
    }
    m = make_map([dock])
    res = ltlplan.plan(m, "F dock", seed=0, verify=True)
    assert res.solved and res.tracking.passed, res.tracking.reason
    traj = res.tracking.trajectory
    h = 0.1 / math.sqrt(2.0)
    inside = (np.abs(traj[:, 0] - 9.2) < h) & (np.abs(traj[:, 1] - 2.0) < h)
    err = np.abs((traj[:, 2] - heading + np.pi) % (2 * np.pi) - np.pi)
    assert np.any(inside & (err <= 0.1))
    # the same plan driven without turning to the heading is not a visit
    sim = simulate(res.path, res.tracking.options, milestones=stage_milestones(res))
    end_err = abs((sim.trajectory[-1, 2] - heading + np.pi) % (2 * np.pi) - np.pi)
    rep = verify_trajectory(sim, res.decomposition, res.dfa)
    if end_err > 0.1 and not np.any(
        (np.abs(sim.trajectory[:, 0] - 9.2) < h)
        & (np.abs(sim.trajectory[:, 1] - 2.0) < h)
        & (np.abs((sim.trajectory[:, 2] - heading + np.pi) % (2 * np.pi) - np.pi) <= 0.1)
    ):
        assert not rep.accepted and "dock?" in rep.label_trace[-1]


def test_goal_scheduling_reaches_the_visit_area_and_avoids_the_whole_region():
    wet = {"name": "wet", "rect": [2.0, 0.0, 3.0, 2.5]}
    m = make_map([ROOM, wet])
    res = ltlplan.plan(m, "F room & G !wet", high_level="none", seed=0, verify=True)
    assert res.solved and res.tracking.passed, res.tracking.reason if res.tracking else res.message
    assert depth_along(res.path, ROOM["rect"]).max() >= 0.3 - 1e-9
    assert depth_along(res.path, wet["rect"]).max() <= 1e-9


def test_a_stored_plan_is_verified_with_its_visit_depth(tmp_path):
    import json

    from ltlplan.cli import main

    path = tmp_path / "m.json"
    path.write_text(json.dumps(make_map([ROOM]).to_dict()))
    out = tmp_path / "plan.json"
    assert main(["plan", str(path), "--ltl", "F room", "--visit_depth", "0.8", "--json", str(out)]) == 0
    assert main(["verify", str(path), str(out)]) == 0
    # the same path read with a deeper rule than it was planned for is no visit
    doc = json.loads(out.read_text())
    doc["options"]["visit_depth"] = 1.4
    out.write_text(json.dumps(doc))
    assert main(["verify", str(path), str(out)]) == 1


def test_ltlplan_run_decomposes_with_the_configs_visit_depth(ltlplan_run, tmp_path):
    import json
    import subprocess

    from ltlplan import ltl

    m = make_map([ROOM])
    letters = [set(x) for x in m.decompose(visit_depth=0.8).letters()]
    cfg = {
        "map": m.to_dict(),
        "dfa": json.loads(ltl.to_dfa(ltl.parse("F room"), letters=letters).to_json()),
        "visit_depth": 0.8,
    }
    (tmp_path / "c.json").write_text(json.dumps(cfg))
    p = subprocess.run(
        [ltlplan_run, str(tmp_path / "c.json")], capture_output=True, text=True, timeout=120, check=False
    )
    assert p.returncode == 0, p.stderr
    result = json.loads(p.stdout)
    assert result["status"] == "solved" and result["options"]["visit_depth"] == 0.8
    assert depth_along(np.array(result["path"]), ROOM["rect"]).max() >= 0.8 - 1e-9
    cfg["visit_depth"] = -0.5
    (tmp_path / "c.json").write_text(json.dumps(cfg))
    p = subprocess.run(
        [ltlplan_run, str(tmp_path / "c.json")], capture_output=True, text=True, timeout=120, check=False
    )
    assert p.returncode != 0 and "visit_depth" in p.stderr
