"""Plan result documents written and read back (ltlplan.stored): the round trip, and bad
documents refused with a ValueError naming the field."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import EXAMPLES, SEQUENTIAL_LTL

import ltlplan
from ltlplan import control, stored
from ltlplan.map import map_fingerprint


@pytest.fixture(scope="module")
def solved():
    m = ltlplan.Map.from_json(EXAMPLES / "paper.json")
    res = ltlplan.plan(m, SEQUENTIAL_LTL, seed=3)
    assert res.solved
    return m, res, json.loads(json.dumps(stored.plan_document(res)))


def test_a_document_round_trips_to_a_plan_the_tracker_drives(solved) -> None:
    m, res, doc = solved
    assert doc["map"]["fingerprint"] == map_fingerprint(m)
    plan = stored.load_plan(m, doc)
    assert np.allclose(plan.path, res.path)
    assert plan.route == [tuple(x) for x in res.route]
    assert [len(s.path) for s in plan.stages] == [len(s.path) for s in res.stages]
    assert plan.formula == str(ltlplan.ltl.parse(SEQUENTIAL_LTL))
    failures, trace = stored.check_planned_path(plan)
    assert failures == []
    text = stored.compress_trace(trace)
    assert text.split().index("{g1}") < text.split().index("{g4}")
    assert control.track_and_verify(plan).passed
    # another task: the path does not satisfy it
    other = stored.load_plan(m, doc, task="G !g1")
    assert other.formula == "G !g1"
    assert stored.check_planned_path(other)[0] == [
        "planned path: its label trace is not accepted by the task's DFA"
    ]


def test_a_path_through_an_obstacle_is_reported(solved) -> None:
    m, _, doc = solved
    o = m.obstacles[0].rect
    centre = [(o[0] + o[2]) / 2, (o[1] + o[3]) / 2]
    plan = stored.load_plan(m, {**doc, "path": [list(m.start), centre, list(m.start)], "route": []})
    failures, _ = stored.check_planned_path(plan)
    assert any(f.startswith("planned path: segment 0 touches obstacle") for f in failures)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"path": None, "status": "timeout"}, "no path \\(status timeout\\)"),
        ({"path": [[0, 0, 0]]}, "finite \\[x, y\\] points"),
        ({"path": [[float("nan"), 1.0]]}, "finite \\[x, y\\] points"),
        ({"path": [[9.0, 9.0], [9.5, 9.5]]}, "the path starts at \\(9, 9\\)"),
        ({"formula": None, "dfa": None}, "neither a 'formula' nor a 'dfa'"),
        ({"stages": [{"path": "x"}]}, "stages\\[0\\]"),
        ({"route": [[1]]}, "'route' must be a list of \\[cell, dfa_state\\] pairs"),
        ({"map": {"name": "other", "source": "o.json", "fingerprint": "0" * 16}}, "map mismatch"),
    ],
)
def test_bad_documents_are_refused_naming_the_field(solved, change, message) -> None:
    m, _, doc = solved
    with pytest.raises(ValueError, match=message):
        stored.load_plan(m, {**doc, **change})


def test_a_changed_map_is_accepted_when_asked(solved) -> None:
    m, _, doc = solved
    moved = {**doc, "map": {**doc["map"], "fingerprint": "0" * 16}}
    with pytest.raises(ValueError, match="pass --any-map"):
        stored.check_same_map(moved, m, "here.json", action="draw it")
    assert stored.load_plan(m, moved, any_map=True).path.shape == (len(doc["path"]), 2)
    assert stored.load_plan(m, {**doc, "route": [[10**6, 0]]}).route == []  # another decomposition's IDs


def test_the_result_map_is_found_next_to_the_result(tmp_path: Path, solved) -> None:
    _, _, doc = solved
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "paper.json").write_text((EXAMPLES / "paper.json").read_text())
    result = tmp_path / "result.json"
    named = {**doc, "map": {**doc["map"], "source": "maps/paper.json"}}
    assert stored.result_map_path(named, result) == tmp_path / "maps" / "paper.json"
    with pytest.raises(ValueError, match="was not found"):
        stored.result_map_path({**doc, "map": {"source": "nowhere.json"}}, result)
    with pytest.raises(ValueError, match="does not name its map"):
        stored.result_map_path({"status": "solved"}, result)
    with pytest.raises(ValueError, match="cannot read plan file"):
        stored.read_json(tmp_path / "missing.json", "plan file")
    (tmp_path / "bad.json").write_text("{\n  oops")
    with pytest.raises(ValueError, match="invalid JSON at line 2"):
        stored.read_json(tmp_path / "bad.json", "plan file")
