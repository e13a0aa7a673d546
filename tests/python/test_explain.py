"""Why a task is unsatisfiable: one map built for each cause, with the cause, the region and the
numbers asserted; the product reachability behind it checked against the core's search and a
plain breadth-first search over (cell, DFA state) pairs."""

from __future__ import annotations

import json
import random
import warnings
from collections import deque

import pytest

import ltlplan
from ltlplan import _core, ltl
from ltlplan.cli import main
from ltlplan.explain import CAUSES, _core_automaton, _reach, explain, explain_result
from ltlplan.plan import resolve_task


def _map(radius: float = 0.3, **parts) -> dict:
    m = {"schema_version": 1, "workspace": {"rect": [0, 0, 10, 10]}, "start": [1, 1], "robot_radius": radius}
    m.update(parts)
    return m


def _plan(m: dict, task, **kw) -> ltlplan.PlanResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ltlplan.MapWarning)
        warnings.simplefilter("ignore", ltl.LtlfSemanticsWarning)  # the tasks here are meant to fail
        return ltlplan.plan(m, task, **kw)


GOAL = {"name": "g1", "rect": [8, 8, 9.5, 9.5]}
# A wall across the map at y 5..5.5 with a door from x 4.8 to 5.2 (0.4 m wide).
DOOR = [{"name": "wall_a", "rect": [0, 5, 4.8, 5.5]}, {"name": "wall_b", "rect": [5.2, 5, 10, 5.5]}]


def _unsat(m: dict, task, **kw):
    r = _plan(m, task, **kw)
    assert r.status == "unsatisfiable", r.message
    e = r.explanation
    assert e is not None and e.cause in CAUSES
    assert e.message and ("why: " + e.message) in r.message
    return r, e


# --- covered by obstacles -------------------------------------------------------------------


def test_region_under_an_obstacle_is_covered():
    m = _map(
        regions=[{"name": "g1", "rect": [8, 8, 9, 9]}],
        obstacles=[{"name": "block", "rect": [7.9, 7.9, 9.1, 9.1]}],
    )
    _, e = _unsat(m, "F g1")
    assert e.cause == "covered_by_obstacles"
    assert e.region == "g1" and e.regions == ("g1",)
    assert e.details["obstacles"] == ["block"]
    assert e.numbers["free_area_point"] == 0.0  # not even a point robot fits
    assert "g1 is covered by obstacles ('block')" in e.message


def test_region_covered_only_for_the_robot_radius():
    # A 0.2 m slot between two obstacles runs through g1: a point fits, a 0.3 m robot does not.
    m = _map(
        regions=[{"name": "g1", "rect": [8, 8, 9, 9]}],
        obstacles=[{"name": "left", "rect": [7, 7, 8.4, 10]}, {"name": "right", "rect": [8.6, 7, 10, 10]}],
    )
    _, e = _unsat(m, "F g1")
    assert e.cause == "covered_by_obstacles" and e.region == "g1"
    assert sorted(e.details["obstacles"]) == ["left", "right"]
    assert e.numbers["free_area_point"] == pytest.approx(0.2 * 1.0)
    assert e.numbers["robot_radius"] == 0.3
    assert "a point robot could stand in it" in e.message
    # The same map with a point robot is solved: the radius is what covers it.
    assert _plan(_map(0.0, **{k: m[k] for k in ("regions", "obstacles")}), "F g1").solved


# --- too narrow -----------------------------------------------------------------------------


@pytest.mark.parametrize("merge", [True, False])
def test_door_too_narrow_gives_width_and_diameter(merge):
    m = _map(regions=[GOAL], obstacles=DOOR)
    r, e = _unsat(m, "F g1", merge=merge)
    assert e.cause == "too_narrow" and e.region == "g1"
    assert e.reachable_states == (0,) and e.state_formulas == ("F g1",)
    assert e.numbers["passage_width"] == pytest.approx(0.4, abs=1e-9)
    assert e.numbers["robot_diameter"] == pytest.approx(0.6)
    assert (e.numbers["passage_x"], e.numbers["passage_y"]) == pytest.approx((5.0, 5.25))
    assert set(e.details["passage_between"]) == {"'wall_a'", "'wall_b'"}
    assert "0.4 m wide between 'wall_a' and 'wall_b'" in e.message and "diameter is 0.6 m" in e.message
    # The core's own point-robot clause stays in the message, the explanation follows it.
    assert r.message.index("point robot") < r.message.index("why: ")


def test_narrowest_passage_is_that_of_the_widest_way():
    # Two doors, 0.4 m and 0.5 m wide, for a robot 0.6 m across: the 0.5 m door bounds the widest
    # way. Below half its width the robot has a route, above it none (the bisection's claim).
    walls = [
        {"name": "w1", "rect": [0, 5, 2.8, 5.5]},
        {"name": "w2", "rect": [3.2, 5, 6.75, 5.5]},
        {"name": "w3", "rect": [7.25, 5, 10, 5.5]},
    ]
    m = _map(regions=[GOAL], obstacles=walls)
    _, e = _unsat(m, "F g1")
    assert e.cause == "too_narrow"
    width = e.numbers["passage_width"]
    assert width == pytest.approx(0.5, abs=1e-9)
    assert e.numbers["passage_x"] == pytest.approx(7.0) and e.numbers["passage_y"] == pytest.approx(5.25)
    assert set(e.details["passage_between"]) == {"'w2'", "'w3'"}
    assert _plan(_map(width / 2 - 0.01, regions=[GOAL], obstacles=walls), "F g1").solved
    assert _plan(_map(width / 2 + 0.01, regions=[GOAL], obstacles=walls), "F g1").status == "unsatisfiable"


def test_second_goal_behind_a_gap_at_the_boundary():
    # g1 is on the start's side; g2 lies behind a wall that leaves 0.2 m to the workspace edge.
    m = _map(
        regions=[{"name": "g1", "rect": [1, 8, 2, 9]}, {"name": "g2", "rect": [8, 8, 9.5, 9.5]}],
        obstacles=[{"name": "wall", "rect": [5, 0, 5.5, 9.8]}],
    )
    _, e = _unsat(m, "F(g1 & F g2)")
    assert e.cause == "too_narrow"
    assert e.region == "g2"  # g1 is reached: the first required region no route reaches is g2
    assert e.reachable_states == (0, 1) and e.state_formulas[1] == "F g2"
    assert e.numbers["passage_width"] == pytest.approx(0.2, abs=1e-9)
    assert e.details["passage_between"] == ("'wall'", "the workspace boundary")


def test_dfa_table_task_is_explained_too():
    m = _map(regions=[GOAL], obstacles=DOOR)
    table = json.loads(ltl.to_dfa(ltl.parse("F g1")).to_json())
    r, e = _unsat(m, table)
    assert r.formula is None
    assert e.cause == "too_narrow" and e.numbers["passage_width"] == pytest.approx(0.4, abs=1e-9)


# --- one-way zones --------------------------------------------------------------------------


def _one_way_map(direction: str) -> dict:
    walls = [{"name": "wall_a", "rect": [0, 5, 4, 5.5]}, {"name": "wall_b", "rect": [6, 5, 10, 5.5]}]
    lane = [{"name": "down_lane", "rect": [4, 5, 6, 5.5], "direction": direction}]
    return _map(regions=[GOAL], obstacles=walls, one_way=lane)


def test_goal_cut_off_by_a_one_way_zone():
    _, e = _unsat(_one_way_map("-y"), "F g1")
    assert e.cause == "one_way" and e.region == "g1"
    assert e.details["zone"] == "down_lane"
    assert e.details["zone_direction"] == "-y" and e.details["move_direction"] == "+y"
    assert 4.0 <= e.numbers["crossing_x"] <= 6.0 and 5.0 <= e.numbers["crossing_y"] <= 5.5
    assert e.numbers["crossings"] >= 1
    assert "one-way zone 'down_lane' (direction -y)" in e.message
    # The zone pointing the robot's way: solved, nothing to explain.
    r = _plan(_one_way_map("+y"), "F g1")
    assert r.solved and r.explanation is None


def test_narrow_one_way_door_needs_both_relaxations():
    # The 0.4 m door is also a one-way zone pointing back: neither alone opens the way.
    lane = [{"name": "door_lane", "rect": [4.8, 5, 5.2, 5.5], "direction": "-y"}]
    _, e = _unsat(_map(regions=[GOAL], obstacles=DOOR, one_way=lane), "F g1")
    assert e.cause == "several"
    assert e.details["causes"] == ("too_narrow", "one_way")


# --- the task's own safety rule -------------------------------------------------------------


def test_goal_inside_an_unsafe_zone():
    m = _map(regions=[{"name": "g1", "rect": [8, 8, 9, 9]}, {"name": "us", "rect": [7, 7, 10, 10]}])
    _, e = _unsat(m, "F g1 & G !us")
    assert e.cause == "safety_rule" and e.region == "g1"
    assert e.details["rule"] == "G !us"
    assert e.details["rule_english"] == ltl.to_english(ltl.parse("G !us")) == "never enter us"
    assert e.details["rule_regions"] == ("us",)
    assert 7 <= e.numbers["entry_x"] <= 10 and 7 <= e.numbers["entry_y"] <= 10
    assert "'never enter us' (G !us)" in e.message and "enters us" in e.message


def test_goal_surrounded_by_a_ring_of_unsafe_zones():
    ring = [
        {"name": "us_s", "rect": [7, 7, 10, 8]},
        {"name": "us_n", "rect": [7, 9, 10, 10]},
        {"name": "us_w", "rect": [7, 8, 8, 9]},
        {"name": "us_e", "rect": [9, 8, 10, 9]},
    ]
    m = _map(regions=[{"name": "g1", "rect": [8, 8, 9, 9]}, *ring])
    rule = "G(!us_s & !us_n & !us_w & !us_e)"
    _, e = _unsat(m, f"F g1 & {rule}")
    assert e.cause == "safety_rule" and e.region == "g1"
    assert e.reachable_states == (0,)
    assert e.details["rule_english"] == ltl.to_english(ltl.parse(rule))
    assert set(e.details["rule_regions"]) == {"us_s", "us_n", "us_w", "us_e"}
    # Without the rule the same map is solved.
    assert _plan(m, "F g1").solved


def test_do_not_enter_before_is_a_rule_too():
    m = _map(regions=[{"name": "g1", "rect": [8, 8, 9, 9]}, {"name": "us", "rect": [7, 7, 10, 10]}])
    _, e = _unsat(m, "!us U g1")
    assert e.cause == "safety_rule"
    assert e.region == "g1"  # not "g1 and us": us is on g1's letter only because it covers g1
    assert e.details["rule_english"] == "do not enter us before g1"


def test_start_inside_the_unsafe_zone():
    m = _map(regions=[{"name": "us", "rect": [0, 0, 3, 3]}, {"name": "g1", "rect": [8, 8, 9, 9]}])
    _, e = _unsat(m, "F g1 & G !us")
    assert e.cause == "safety_rule" and e.region == "us"
    assert e.reachable_states == ()
    assert "the start (1, 1) already breaks the task (it lies in us)" in e.message


# --- the rest ---------------------------------------------------------------------------------


def test_walled_off_region():
    m = _map(
        regions=[{"name": "g1", "rect": [8, 8, 9, 9]}],
        obstacles=[{"name": "box_w", "rect": [7, 7, 7.5, 10]}, {"name": "box_s", "rect": [7, 7, 10, 7.5]}],
    )
    _, e = _unsat(m, "F g1")
    assert e.cause == "walled_off" and e.region == "g1"


def test_regions_that_never_overlap():
    m = _map(regions=[{"name": "g1", "rect": [8, 8, 9, 9]}, {"name": "g2", "rect": [1, 8, 2, 9]}])
    _, e = _unsat(m, "F(g1 & g2)")
    assert e.region == "g1 and g2" and e.regions == ("g1", "g2")
    assert "no free cell lies in g1 and g2 at once" in e.message


@pytest.mark.parametrize(
    "m",
    [
        _map(regions=[{"name": "a", "rect": [8, 8, 9, 9]}]),
        _map(0.0, regions=[{"name": "a", "rect": [0, 0, 10, 10]}]),
        _map(regions=[{"name": "a", "rect": [8, 8, 9, 9]}], obstacles=DOOR),
    ],
)
def test_task_unsatisfiable_by_itself_regardless_of_the_map(m):
    _, e = _unsat(m, "F a & G !a")
    assert e.cause == "task_unsatisfiable"
    assert e.region is None and e.reachable_states == ()
    assert e.details["reading"] == "visit a; never enter a"
    assert "unsatisfiable by itself, on any map" in e.message


def test_satisfiable_task_gets_no_explanation():
    m = _map(regions=[GOAL], obstacles=DOOR)
    r = _plan(_map(0.15, regions=[GOAL], obstacles=DOOR), "F g1")
    assert r.solved and r.explanation is None and "explanation" not in r.to_dict()
    # explain() itself says there is nothing to explain when a route exists.
    r0 = _plan(_map(0.15, regions=[GOAL], obstacles=DOOR), "F g1")
    assert explain(r0.map, r0.decomposition, r0.dfa, r0.formula) is None
    assert explain_result(r0) is None
    # ... and an unsatisfiable result carries it into its JSON.
    d = _plan(m, "F g1").to_dict()
    assert d["explanation"]["cause"] == "too_narrow"
    assert d["explanation"]["numbers"]["passage_width"] == pytest.approx(0.4, abs=1e-9)
    json.dumps(d)


def test_command_line_shows_why(tmp_path, capsys):
    path = tmp_path / "door.json"
    path.write_text(json.dumps(_map(regions=[GOAL], obstacles=DOOR)))
    out = tmp_path / "r.json"
    rc = main(["plan", str(path), "--ltl", "F g1", "--json", str(out)])
    assert rc == 1
    text = capsys.readouterr().out
    assert "status: unsatisfiable" in text and "why: no route reaches g1: the way is too narrow" in text
    assert json.loads(out.read_text())["explanation"]["cause"] == "too_narrow"


# --- the product reachability against oracles ---------------------------------------------------


def _slow_reached(d, dfa) -> tuple[set[int], bool]:
    """Plain BFS over (cell, DFA state) pairs with the core's DFA step and the cell neighbours."""
    labels = [list(d.label_names(c)) for c in range(d.num_cells)]
    trap = dfa.trap
    start = (d.start_cell, dfa.step(dfa.initial, labels[d.start_cell]))
    seen = {start}
    queue = deque([start])
    while queue:
        c, q = queue.popleft()
        if q == trap:
            continue
        for n in d.neighbors(c):
            nxt = (n, dfa.step(q, labels[n]))
            if nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    states = {q for _, q in seen}
    return states, bool(states & dfa.accepting)


def _slow_crossings(d, dfa) -> int | None:
    """Fewest crossings against a one-way zone to an accepting state: a 0-1 BFS with a deque over
    (cell, DFA state), kept edges cost 0, the reverses of the edges a zone removed cost 1."""
    labels = [list(d.label_names(c)) for c in range(d.num_cells)]
    out = {c: set(d.neighbors(c)) for c in range(d.num_cells)}
    back = {c: [b for b in range(d.num_cells) if c in out[b] and b not in out[c]] for c in range(d.num_cells)}
    start = (d.start_cell, dfa.step(dfa.initial, labels[d.start_cell]))
    best = {start: 0}
    queue = deque([start])
    while queue:
        c, q = node = queue.popleft()
        if q in dfa.accepting:
            return best[node]
        if q == dfa.trap:
            continue
        for n, w in [(n, 0) for n in sorted(out[c])] + [(n, 1) for n in back[c]]:
            nxt = (n, dfa.step(q, labels[n]))
            if best.get(nxt, 1 << 30) > best[node] + w:
                best[nxt] = best[node] + w
                (queue.appendleft if w == 0 else queue.append)(nxt)
    return None


TASKS = [
    "F(g1 & F g2)",
    "F g1 & G !g2",
    "!g2 U g1",
    "F(g2 & F(g1 & F g2))",
    "G(g1 -> G !g2) & F g2",
    "F g2 & G !g1",
]


def _random_map(seed: int) -> dict:
    """A wall across the map with one or two doors of random widths (one of them maybe a one-way
    lane), random blocks, a random robot radius: some tasks are solved, some not, for all causes."""
    rng = random.Random(seed)
    radius = rng.choice([0.0, 0.1, 0.2, 0.3])
    doors = sorted(rng.sample(range(1, 9), rng.randint(1, 2)))
    widths = [rng.uniform(0.2, 1.0) for _ in doors]
    obstacles, x = [], 0.0
    for k, (cx, w) in enumerate(zip(doors, widths, strict=True)):
        obstacles.append({"name": f"wall{k}", "rect": [x, 5, cx - w / 2, 5.5]})
        x = cx + w / 2
    obstacles.append({"name": "wall_end", "rect": [x, 5, 10, 5.5]})
    for k in range(rng.randint(0, 4)):
        bx, by = rng.uniform(2, 9), rng.uniform(6, 9)
        obstacles.append(
            {"name": f"o{k}", "rect": [bx, by, min(bx + rng.uniform(0.3, 2), 10), min(by + 0.5, 10)]}
        )
    zones = [
        {
            "name": f"lane{k}",
            "rect": [cx - w / 2, 5, cx + w / 2, 5.5],
            "direction": rng.choice(["+y", "-y", "-y"]),
        }
        for k, (cx, w) in enumerate(zip(doors, widths, strict=True))
        if rng.random() < 0.6
    ]
    regions = [{"name": "g1", "rect": [7, 7, 9, 9]}, {"name": "g2", "rect": [1, 6, 4, 8]}]
    if rng.random() < 0.3:
        regions[1] = {"name": "g2", "rect": [6.5, 6.5, 9.5, 9.5]}  # g2 around g1
    return {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, 10, 10]},
        "start": [1, 1],
        "robot_radius": radius,
        "regions": regions,
        "obstacles": obstacles,
        "one_way": zones,
    }


@pytest.mark.parametrize("seed", range(20))
def test_reachability_matches_the_core_search_and_a_plain_bfs(seed):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lm = ltlplan.Map.from_dict(_random_map(seed))
        d = lm.decompose(seed % 3 != 0)
        for text in TASKS:
            dfa, formula = resolve_task(text, lm, d)
            fast = _reach(d, _core_automaton(dfa, d))
            states, accepted = _slow_reached(d, dfa)
            assert set(fast.reached_states()) == states
            assert (fast.goal >= 0) == accepted == (_core.search_product(d, dfa).status == "solved")
            two_way = _reach(d, _core_automaton(dfa, d), symmetric=True)
            crossings = _slow_crossings(d, dfa)
            assert (two_way.goal >= 0) == (crossings is not None)
            if crossings is not None:
                assert two_way.cost[two_way.goal] == crossings
            e = explain(lm, d, dfa, formula)
            assert (e is None) == accepted
            if e is not None:
                assert set(e.reachable_states) == states - {dfa.trap}
                assert e.cause != "unknown", e.message
                if e.cause == "too_narrow":
                    # The bisection's claim: just below half the passage width the task has a
                    # route, the robot's own radius has none.
                    width = e.numbers["passage_width"]
                    assert width < 2 * lm.robot_radius
                    below = _random_map(seed)
                    below["robot_radius"] = width / 2 - 1e-3
                    assert _plan(below, text, merge=seed % 3 != 0).solved


def test_decomposition_too_large_to_explain_says_so(monkeypatch):
    import ltlplan.explain as ex

    monkeypatch.setattr(ex, "_MAX_CELLS", 3)
    _, e = _unsat(_map(regions=[GOAL], obstacles=DOOR), "F g1")
    assert e.cause == "unknown" and e.numbers["num_cells"] > 3
    assert "more than the explanation reads (3)" in e.message


def test_explanation_budget_runs_out_cleanly():
    r = _plan(_map(regions=[GOAL], obstacles=DOOR), "F g1")
    e = explain(r.map, r.decomposition, r.dfa, r.formula, timeout_s=1e-9)
    assert e is not None and e.cause == "unknown"
    assert "the explanation ran out of time (timeout_s 1e-09)" in e.message
