"""The benchmark maps for robots of real size (benchmarks/maps/, written by
benchmarks/make_maps.py): they regenerate byte for byte, carry a task of every kind, and every
task is satisfiable for the map's robot radius."""

from __future__ import annotations

import contextlib
import io
import itertools
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import load_script

import ltlplan
from ltlplan import _core
from ltlplan.labels import visit_run
from ltlplan.plan import resolve_task

ROOT = Path(__file__).resolve().parents[2]
MAPS = ROOT / "benchmarks" / "maps"


make_maps = load_script(ROOT / "benchmarks" / "make_maps.py")
ALL_MAPS = make_maps.ROBOT_SIZE_MAPS + make_maps.SMALL_MAPS
KINDS = {
    "visit",
    "sequence",
    "coverage",
    "choice",
    "reach_avoid",
    "avoid_until",
    "future_avoidance",
    "after_avoid",
    "patrol",
    "response",
    "counting",
}


def test_maps_regenerate_byte_for_byte(tmp_path, monkeypatch):
    monkeypatch.setattr(make_maps, "HERE", tmp_path)
    with contextlib.redirect_stdout(io.StringIO()):
        make_maps.robot_size_maps()
    written = sorted(p.name for p in tmp_path.glob("*.json"))
    assert written == sorted(f"{n}.json" for n in ALL_MAPS)
    for name in written:
        assert (tmp_path / name).read_bytes() == (MAPS / name).read_bytes(), name


@pytest.mark.parametrize("name", ALL_MAPS)
def test_map_has_every_task_kind_and_each_is_satisfiable(name):
    data = json.loads((MAPS / f"{name}.json").read_text())
    m = ltlplan.Map.from_dict(data)
    assert m.warnings == []
    assert set(m.tasks) == KINDS
    d = m.decompose()
    unsolved = {}
    for kind, task in m.tasks.items():
        dfa, _ = resolve_task(task["ltl"], m, d)
        route = _core.search_product(d, dfa, "dijkstra")
        if route.status != "solved":
            unsolved[kind] = route.message
        else:
            assert route.cost > 0.0  # the start satisfies no task: every route moves
    assert unsolved == {}


@pytest.mark.parametrize(
    ("name", "radius", "door"),
    [("office", 0.3, 1.2), ("office_small", 0.3, 1.2), ("warehouse", 0.35, 1.0)],
)
def test_floor_maps_have_a_real_robot_and_doors_a_few_radii_wide(name, radius, door):
    m = ltlplan.Map.from_json(MAPS / f"{name}.json")
    assert m.robot_radius == radius
    assert 2.5 * radius <= door <= 4.0 * radius + 1e-9
    # the narrowest door: the smallest gap between two pieces of one wall
    walls: dict[str, list[tuple[float, ...]]] = {}
    for o in m.obstacles:
        if o.name.startswith(("wall", "bay_wall")):
            walls.setdefault(o.name.rstrip("0123456789"), []).append(tuple(o.rect))
    gaps = []
    for pieces in walls.values():
        horizontal = all(r[2] - r[0] > r[3] - r[1] for r in pieces)
        k = (0, 2) if horizontal else (1, 3)
        pieces.sort(key=lambda r: r[k[0]])
        gaps += [b[k[0]] - a[k[1]] for a, b in itertools.pairwise(pieces)]
    assert gaps and min(gaps) == pytest.approx(door)


def test_slot_maps_have_point_robot_and_0_2_m_slots():
    for name in ("slots", "slots_small"):
        m = ltlplan.Map.from_json(MAPS / f"{name}.json")
        assert m.robot_radius == 0.0
        obs = sorted((tuple(o.rect) for o in m.obstacles), key=lambda r: (r[0], r[1]))
        slots = [b[1] - a[3] for a, b in zip(obs[::2], obs[1::2], strict=True)]
        assert slots and all(s == pytest.approx(0.2) for s in slots)


# ------------------------------------------------------------------------------------------
# the small maps, planned with default options by every planner, driven and verified
# ------------------------------------------------------------------------------------------
SMALL_TASKS = [(name, kind) for name in make_maps.SMALL_MAPS for kind in sorted(KINDS)]
PLANNERS = ["rrt", "rrtconnect", "prm", "rrtstar", "prmstar"] + (
    ["ompl:RRTConnect"] if _core.has_ompl() else []
)
_loaded: dict[str, ltlplan.Map] = {}


def small_map(name: str) -> ltlplan.Map:
    if name not in _loaded:
        _loaded[name] = ltlplan.Map.from_json(MAPS / f"{name}.json")
    return _loaded[name]


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize(("name", "kind"), SMALL_TASKS)
def test_small_map_task_is_solved_and_verified_with_default_options(name, kind, planner):
    m = small_map(name)
    task = m.tasks[kind]["ltl"]
    for seed in (0, 1):
        res = ltlplan.plan(m, task, planner=planner, seed=seed, verify=True)
        assert res.solved, f"seed {seed}: {res.status}: {res.message}"
        rep = res.tracking
        assert rep.passed, f"seed {seed}: {rep.reason}"
        assert rep.accepted and rep.collision is None
        assert rep.min_obstacle_distance >= -rep.options.collision_tolerance
        # the plan's own trace satisfies the task too, read with the visit rule
        trace = res.label_trace()
        assert visit_run(res.dfa, trace)[1]
        assert_visits_are_deep(m, res, trace)


def assert_visits_are_deep(m, res, trace):
    """Every cell the path visits a region in lies robot_radius deep in the region (or, for a
    region too small for the disc, inside it), measured on the cells' rectangles."""
    d = res.decomposition
    cells = list(d.trace_polyline(res.path))
    assert len(cells) == len(trace)
    rects = {r.name: r.rect for r in m.regions}
    visited = set()
    for c, letter in zip(cells, trace, strict=True):
        cr = d.cell(c).rect
        for n in letter:
            if n.endswith("?"):
                continue
            r = rects[n]
            dep = m.robot_radius if min(r[2] - r[0], r[3] - r[1]) > 2 * m.robot_radius else 0.0
            assert cr[0] >= r[0] + dep - 1e-9 and cr[2] <= r[2] - dep + 1e-9, (n, cr, r)
            assert cr[1] >= r[1] + dep - 1e-9 and cr[3] <= r[3] - dep + 1e-9, (n, cr, r)
            visited.add(n)
    # some region of the task is visited (every task of these maps asks for one)
    assert visited


def _length(p) -> float:
    return float(np.sum(np.linalg.norm(np.diff(np.asarray(p, dtype=float), axis=0), axis=1)))


@pytest.mark.parametrize("name", ["office_small", "slots_small", "maze_small"])
def test_planners_starting_from_the_channel_path_have_it_as_their_first_solution(name):
    # Every built-in planner takes each stage's route-channel path as its first solution: it is
    # there as soon as the channel path is built (first_solution_s == channel_s), the planner's
    # own path is never longer, and the same seed gives the same plan. A stage whose planner kept
    # the channel path unchanged says so (source "channel"). In the pure sampling mode there is
    # no channel path and RRT-Connect's first solution is its own.
    m = small_map(name)
    task = m.tasks["sequence"]["ltl"]
    for planner in ("rrt", "rrtconnect", "prm", "rrtstar", "prmstar"):
        a = ltlplan.plan(m, task, planner=planner, seed=4, shorten=False)
        b = ltlplan.plan(m, task, planner=planner, seed=4, shorten=False)
        assert a.solved, a.message
        assert a.path.tolist() == b.path.tolist()
        for st in a.stages:
            assert len(st.channel_path) >= 2
            raw, ch = st.raw_path, st.channel_path
            same = np.array_equal(np.asarray(raw), np.asarray(ch))
            assert st.source == ("channel" if same else "sampling")
            assert st.channel_s > 0.0
            assert st.first_solution_s == st.channel_s
            assert st.time_s >= st.channel_s
            assert _length(raw) <= _length(ch) + 1e-9
            assert a.decomposition.first_collision(raw) is None
    r = ltlplan.plan(m, task, planner="rrtconnect", seed=4, shorten=False, low_level="sampling")
    assert r.solved, r.message
    for st in r.stages:
        assert len(st.channel_path) == 0
        assert st.source == "sampling"
        assert st.channel_s == 0.0
        assert st.first_solution_s > 0.0
