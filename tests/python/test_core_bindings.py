"""The compiled core through its Python bindings."""

from __future__ import annotations

import copy
import json
import threading
from pathlib import Path

import numpy as np
import pytest
from conftest import CHOICE_DFA, SEQUENTIAL_DFA

import ltlplan
from ltlplan import _core
from ltlplan.plan import _alphabet, _letters

ROOT = Path(__file__).resolve().parents[2]


def paper_dict(paper_map_path):
    return json.loads(paper_map_path.read_text())


def test_map_views(paper_map):
    assert paper_map.region_names == ["start", "g1", "g2", "g3", "g4", "us"]
    assert paper_map.workspace == (0.0, 0.0, 10.0, 10.0)
    assert paper_map.start == (1.0, 1.0)
    assert paper_map.region("us").description == "unsafe zone"
    assert len(paper_map.obstacles) == 5
    assert "sequential_with_safety" in paper_map.tasks
    again = ltlplan.Map.from_dict(paper_map.to_dict())
    assert again.region_names == paper_map.region_names


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            lambda d: d["workspace"].__setitem__("rect", [0, 0, float("nan"), 10]),
            "workspace.rect[2]: must be a finite",
        ),
        (lambda d: d.__setitem__("obstacle", []), "did you mean 'obstacles'"),
        (lambda d: d.__setitem__("start", [6.3, 1.0]), "start: is inside obstacle 'o1'"),
        (lambda d: d["regions"][1].__setitem__("rect", [1.5, 8.5, 0.5, 9.5]), "regions[1].rect: xmin"),
        (lambda d: d["regions"].append({"name": "g1", "rect": [2, 2, 3, 3]}), "duplicate region name 'g1'"),
        (lambda d: d["obstacles"][0].__setitem__("rect", [5.8, 0, 6.8, 11]), "outside the workspace"),
        (lambda d: d.__setitem__("robot_radius", "big"), "robot_radius: must be a number"),
    ],
)
def test_map_errors_name_the_field(paper_map_path, edit, message):
    d = paper_dict(paper_map_path)
    edit(d)
    with pytest.raises(ValueError, match=None) as info:
        ltlplan.Map.from_dict(d)
    assert message in str(info.value)


def test_map_file_errors(tmp_path):
    with pytest.raises(ValueError, match="cannot read map file"):
        ltlplan.Map.from_json(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema_version": 1,\n "workspace": }')
    with pytest.raises(ValueError, match="line 2, column"):
        ltlplan.Map.from_json(bad)


def test_covered_region_warns(paper_map_path):
    d = paper_dict(paper_map_path)
    d["obstacles"].append({"name": "lid", "rect": [8.4, 3.9, 9.6, 5.1]})  # covers g3
    with pytest.warns(ltlplan.MapWarning, match="region 'g3' is entirely covered"):
        m = ltlplan.Map.from_dict(d)
    # A task that needs g3 is unsatisfiable, and the message says why.
    res = ltlplan.plan(m, SEQUENTIAL_DFA)
    assert res.status == ltlplan.PlanStatus.UNSATISFIABLE
    assert "g3" in res.message


def test_decomposition(paper_map):
    for merge in (True, False):
        d = paper_map.decompose(merge=merge)
        assert d.merged is merge
        rects = d.rects
        assert rects.shape == (d.num_cells, 4)
        area = float(np.sum((rects[:, 2] - rects[:, 0]) * (rects[:, 3] - rects[:, 1])))
        assert area == pytest.approx(d.free_area)
        obstacles = sum((o.rect[2] - o.rect[0]) * (o.rect[3] - o.rect[1]) for o in paper_map.obstacles)
        assert area == pytest.approx(100.0 - obstacles)
        assert d.label_names(d.start_cell) == ["start"]
        assert d.locate((6.3, 1.0)) == -1  # inside obstacle o1
        cells = d.locate_many(np.array([[1.0, 9.0], [9.0, 9.0]]))
        assert d.label_names(int(cells[0])) == ["g1"]
        assert d.label_names(int(cells[1])) == ["g4"]
        letters = sorted(tuple(x) for x in d.letters())
        assert letters == [(), ("g1",), ("g2",), ("g3",), ("g4",), ("start",), ("us",)]
        for e in d.edges[:20]:
            assert d.has_edge(e.target, e.source)
            assert e.width > 0
    assert paper_map.decompose(True).num_cells < paper_map.decompose(False).num_cells
    assert paper_map.decompose(True) is paper_map.decompose(True)  # cached


def test_search_product(paper_map):
    d = paper_map.decompose()
    dfa = ltlplan.Dfa.from_json_text(json.dumps(SEQUENTIAL_DFA))
    bfs = ltlplan.search_product(d, dfa, "bfs")
    dij = ltlplan.search_product(d, dfa, "dijkstra")
    assert bfs.status == dij.status == "solved"
    assert bfs.cost == len(bfs.steps) - 1
    assert [s.dfa_state for s in dij.stages] == [0, 1, 2, 3, 4]
    assert dij.stages[-1].target_cell == -1
    with pytest.raises(ValueError, match="is not one of"):
        ltlplan.search_product(d, dfa, "astar")


def test_plan_solves_and_checks_out(paper_map):
    dfa = ltlplan.Dfa.from_json_text(json.dumps(SEQUENTIAL_DFA))
    res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, planner="rrt", seed=4)
    assert res.solved, res.message
    assert res.path.dtype == np.float64 and res.path.shape[1] == 2
    assert tuple(res.path[0]) == paper_map.start
    assert res.decomposition.first_collision(res.path) is None
    trace = [sorted(x) for x in res.label_trace()]
    assert dfa.accepts(trace)
    assert res.path_length == pytest.approx(res.core.path_length)
    assert set(res.timings) >= {"decomposition_s", "dfa_s", "product_search_s", "low_level_s", "total_s"}
    assert res.counts["motion_checks"] > 0
    assert len(res.stages) == 4
    out = json.loads(res.to_json())
    assert out["status"] == "solved" and len(out["path"]) == len(res.path)


def test_plan_is_deterministic_per_seed(paper_map):
    a = ltlplan.plan(paper_map, SEQUENTIAL_DFA, planner="prm", seed=11)
    b = ltlplan.plan(paper_map, SEQUENTIAL_DFA, planner="prm", seed=11)
    c = ltlplan.plan(paper_map, SEQUENTIAL_DFA, planner="prm", seed=12)
    np.testing.assert_array_equal(a.path, b.path)
    assert a.path.shape != c.path.shape or not np.array_equal(a.path, c.path)


def test_baseline_refuses_the_choice_task(paper_map):
    res = ltlplan.plan(paper_map, CHOICE_DFA, high_level="none")
    assert res.status == ltlplan.PlanStatus.UNSUPPORTED_TASK
    assert "choice between regions" in res.message
    assert res.path.shape == (0, 2)
    ok = ltlplan.plan(paper_map, CHOICE_DFA, high_level="dijkstra")
    assert ok.solved
    assert any("g2" in x for x in ok.label_trace())


def test_plan_option_errors(paper_map):
    with pytest.raises(ValueError, match="did you mean 'step_size'"):
        ltlplan.plan(paper_map, SEQUENTIAL_DFA, stepsize=0.3)
    with pytest.raises(ValueError, match="planner: 'rrtx' is not one of"):
        ltlplan.plan(paper_map, SEQUENTIAL_DFA, planner="rrtx")
    with pytest.raises(ValueError, match="clearance"):
        ltlplan.plan(paper_map, SEQUENTIAL_DFA, clearance=-1.0)
    with pytest.raises(ValueError, match="timeout_s: must be a finite number"):
        ltlplan.plan(paper_map, SEQUENTIAL_DFA, timeout_s=float("inf"))
    with pytest.raises(ValueError, match=r"options.seed: ndarray is not a JSON value"):
        ltlplan.plan(paper_map, SEQUENTIAL_DFA, seed=np.zeros(2))
    bad = copy.deepcopy(SEQUENTIAL_DFA)
    bad["transitions"][0] = [0, 1]
    with pytest.raises(ValueError, match=r"dfa.transitions\[0\]"):
        ltlplan.plan(paper_map, bad)
    unknown = copy.deepcopy(SEQUENTIAL_DFA)
    unknown["propositions"][0] = "g9"
    unknown["letters"][1] = ["g9"]
    with pytest.raises(ValueError, match="proposition 'g9' is not a region"):
        ltlplan.plan(paper_map, unknown)


def test_budget_failure_is_a_status(paper_map):
    # Pure sampling: a stage whose sampler runs out of iterations fails.
    res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, max_iterations=2, goal_bias=0.0, low_level="sampling")
    assert res.status == ltlplan.PlanStatus.LOW_LEVEL_FAILURE
    assert "max_iterations=2" in res.message
    # With the route channel (the default) the channel path stands in for the sampler.
    res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, max_iterations=2, goal_bias=0.0)
    assert res.solved, res.message
    assert "channel" in [s.source for s in res.stages]
    assert all(len(s.channel_path) >= 2 for s in res.stages)
    path = res.path
    assert all(
        res.decomposition.segment_valid(tuple(path[i - 1]), tuple(path[i])) for i in range(1, len(path))
    )
    assert res.options["low_level"] == "channel"


def test_low_level_option_is_checked(paper_map):
    with pytest.raises(ValueError, match="low_level: 'grid' is not one of"):
        ltlplan.plan(paper_map, SEQUENTIAL_DFA, low_level="grid")
    assert ltlplan.default_options()["low_level"] == "channel"


def test_plans_run_in_parallel_threads(paper_map):
    d = paper_map.decompose()
    dfa = _core.Dfa.from_json_text(json.dumps(SEQUENTIAL_DFA))
    results: dict[int, object] = {}

    def work(seed: int) -> None:
        results[seed] = _core.plan(d, dfa, {"seed": seed, "planner": "prm"})

    threads = [threading.Thread(target=work, args=(s,)) for s in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(results[s].status == "solved" for s in range(4))
    serial = _core.plan(d, dfa, {"seed": 2, "planner": "prm"})
    np.testing.assert_array_equal(serial.path, results[2].path)


def test_plan_takes_its_options_as_a_dict_only(paper_map):
    # One way in: a dict, converted once into the JSON document the core's reader reads.
    d = paper_map.decompose()
    dfa = _core.Dfa.from_json_text(json.dumps(SEQUENTIAL_DFA))
    with pytest.raises(TypeError):
        _core.plan(d, dfa, json.dumps({"seed": 2}))  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        _core.timeout_result(json.dumps({"seed": 2}), "")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="options.*seeed"):
        _core.plan(d, dfa, {"seeed": 2})
    assert _core.timeout_result({"seed": 2}, "late").status == "timeout"


def test_default_options_are_documented_keys():
    opts = ltlplan.default_options()
    assert opts["planner"] == "rrt"
    assert {
        "step_size",
        "goal_bias",
        "max_iterations",
        "num_samples",
        "k_neighbors",
        "seed",
        "clearance",
    } <= set(opts)


def test_shortening_and_raw_path(paper_map):
    res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, seed=5)
    raw = res.core.raw_path
    assert res.path_length <= float(np.sum(np.linalg.norm(np.diff(raw, axis=0), axis=1))) + 1e-9
    assert res.timings["shorten_s"] >= 0.0
    off = ltlplan.plan(paper_map, SEQUENTIAL_DFA, seed=5, shorten=False)
    np.testing.assert_array_equal(off.path, off.core.raw_path)
    np.testing.assert_array_equal(off.core.raw_path, raw)
    for st in res.stages:
        assert st.path.shape[1] == 2 and st.raw_path.shape[1] == 2


@pytest.mark.parametrize("planner", ["rrt", "prm", "rrtstar", "prmstar", "rrtconnect"])
@pytest.mark.parametrize("corridor", ["route", "safe"])
def test_every_planner_and_corridor_solves_the_paper_task(paper_map, planner, corridor):
    dfa = ltlplan.Dfa.from_json_text(json.dumps(SEQUENTIAL_DFA))
    res = ltlplan.plan(
        paper_map, SEQUENTIAL_DFA, planner=planner, corridor=corridor, seed=3, anytime_iterations=200
    )
    assert res.solved, res.message
    assert dfa.accepts([sorted(x) for x in res.label_trace()])
    assert res.decomposition.first_collision(res.path, 0.1) is None


def test_text_tasks_are_memoised_per_alphabet(paper_map_path):
    data = json.loads(paper_map_path.read_text())
    a = ltlplan.plan(copy.deepcopy(data), "F g2 & G !us", planner="rrtconnect")
    b = ltlplan.plan(copy.deepcopy(data), "F g2 & G !us", planner="rrtconnect")
    assert a.dfa is b.dfa  # same text, same alphabet: the DFA is reused
    assert a.decomposition.alphabet_key == b.decomposition.alphabet_key
    # The key reads back as the map's region names and letters.
    assert _alphabet(a.decomposition.alphabet_key) == (tuple(a.map.region_names), _letters(a.decomposition))
    # g2 overlapping us adds the letter {g2, us}: another alphabet, another DFA, still exact.
    other = copy.deepcopy(data)
    us = next(r for r in other["regions"] if r["name"] == "us")["rect"]
    g2 = next(r for r in other["regions"] if r["name"] == "g2")
    g2["rect"] = [us[0], us[1], us[0] + 0.5, us[1] + 0.5]
    c = ltlplan.plan(other, "F g2 & G !us", planner="rrtconnect")
    assert c.decomposition.alphabet_key != a.decomposition.alphabet_key
    assert c.dfa is not a.dfa
    assert _alphabet(c.decomposition.alphabet_key) == (tuple(c.map.region_names), _letters(c.decomposition))
    assert c.status == ltlplan.PlanStatus.UNSATISFIABLE  # g2 now lies inside us
    assert a.solved and b.solved


@pytest.mark.parametrize(
    "path", ["examples/paper.json", "benchmarks/maps/clutter.json", "benchmarks/maps/maze.json"]
)
@pytest.mark.parametrize("merge", [True, False])
def test_alphabet_key_reads_back_as_the_letters(path, merge):
    m = ltlplan.Map.from_json(ROOT / path)
    d = m.decompose(merge=merge)
    assert _alphabet(d.alphabet_key) == (tuple(m.region_names), _letters(d))
