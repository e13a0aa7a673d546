"""One registry of planner names, high-level searches and option keys: the core holds each
list once and Python reads it from there (``PLANNERS``, ``HIGH_LEVEL``, ``default_options``)."""

from __future__ import annotations

import pytest

import ltlplan
from ltlplan import _core
from ltlplan.plan import check_planner


def test_planners_are_the_cores_built_in_planners():
    names = list(_core.planner_names())
    assert ltlplan.PLANNERS == tuple(_core.builtin_planner_names())
    assert ltlplan.PLANNERS == tuple(n for n in names if not n.startswith("ompl:"))
    assert names[: len(ltlplan.PLANNERS)] == list(ltlplan.PLANNERS)
    assert set(ltlplan.PLANNERS) == {"rrt", "prm", "rrtstar", "prmstar", "rrtconnect"}
    for name in ltlplan.PLANNERS:
        check_planner(name)  # accepted before any work is done
    with pytest.raises(ValueError, match="'rrtstr' is not one of rrt, prm"):
        check_planner("rrtstr")


def test_high_level_names_come_from_the_core_default_first():
    assert ltlplan.HIGH_LEVEL == tuple(_core.high_level_names()) == ("dijkstra", "bfs", "none")
    assert ltlplan.default_options()["high_level"] == ltlplan.HIGH_LEVEL[0]


def test_option_keys_are_the_cores_list():
    keys = list(_core.plan_option_keys())
    assert list(ltlplan.default_options()) == sorted(keys)  # every key, with its default
    assert len(set(keys)) == len(keys)
    assert keys[:3] == ["planner", "high_level", "seed"]


def test_an_unknown_option_or_search_is_refused_with_the_lists_names(tmp_path):
    m = ltlplan.Map.from_json("examples/paper.json")
    with pytest.raises(ValueError, match=r"unknown key 'stepsize'.*did you mean 'step_size'"):
        ltlplan.plan(m, "F g1", stepsize=0.5)
    with pytest.raises(ValueError) as e:
        ltlplan.plan(m, "F g1", high_level="astar")
    for name in ltlplan.HIGH_LEVEL:
        assert f'"{name}"' in str(e.value)


def test_the_search_takes_the_high_level_spellings_but_not_none():
    m = ltlplan.Map.from_json("examples/paper.json")
    d = m.decompose()
    dfa = _core.Dfa(["g1"], [[], ["g1"]], 2, 0, [1], [[0, 1], [1, 1]])
    for name in ("bfs", "dijkstra"):
        assert _core.search_product(d, dfa, name).status == "solved"
    with pytest.raises(ValueError, match='algorithm: "none" is no route search'):
        _core.search_product(d, dfa, "none")
    with pytest.raises(ValueError, match="high_level: 'astar' is not one of"):
        _core.search_product(d, dfa, "astar")
