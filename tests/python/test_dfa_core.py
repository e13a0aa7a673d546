"""The task's DFA crosses between Python and the core as arrays (``ltlplan.automaton.core_dfa``
= ``ltl.Dfa.to_core``, ``_core.Dfa(...)``; back: ``ltl.Dfa.from_core``), not as JSON text. Its
oracle is the JSON path: a document written here from the table's public attributes (not by
the project's writer, which itself goes through ``to_core``), read by
``_core.Dfa.from_json_text``: on many random tables and on DFAs of random formulas both give
the same automaton."""

from __future__ import annotations

import itertools
import json
import random
from pathlib import Path

import numpy as np
import pytest

import ltlplan
from ltlplan import _core, ltl
from ltlplan.automaton import core_dfa

ROOT = Path(__file__).resolve().parents[2]
PROPS = ["a", "b", "c", "d"]


def random_table(rng: random.Random) -> ltl.Dfa:
    """A random complete DFA over a random alphabet (some with a trap, some with none)."""
    props = rng.sample(PROPS, rng.randint(0, len(PROPS)))
    subsets = [frozenset(s) for k in range(len(props) + 1) for s in itertools.combinations(sorted(props), k)]
    letters = rng.sample(subsets, rng.randint(1, len(subsets)))
    n = rng.randint(1, 9)
    rows = [[rng.randrange(n) for _ in letters] for _ in range(n)]
    if n > 1 and rng.random() < 0.5:
        trap = rng.randrange(n)
        rows[trap] = [trap] * len(letters)
    accepting = [q for q in range(n) if rng.random() < 0.4]
    formulas = [f"s{q}" for q in range(n)] if rng.random() < 0.5 else None
    return ltl.Dfa(props, letters, rows, rng.randrange(n), accepting, formulas)


def json_of(table: ltl.Dfa) -> str:
    """The ``ltlplan.dfa`` document of ``table``, written from its public attributes."""
    return json.dumps(
        {
            "format": "ltlplan.dfa",
            "version": 1,
            "propositions": list(table.propositions),
            "letters": [sorted(x) for x in table.letters],
            "num_states": table.num_states,
            "initial": table.initial,
            "accepting": sorted(table.accepting),
            "trap": table.trap,
            "transitions": [list(r) for r in table.transitions],
            "state_formulas": table.state_formulas(),
        }
    )


def same_automaton(x: _core.Dfa, y: _core.Dfa) -> None:
    assert x.to_json_text() == y.to_json_text()
    assert (x.num_states, x.num_letters, x.initial, x.trap, x.accepting) == (
        y.num_states,
        y.num_letters,
        y.initial,
        y.trap,
        y.accepting,
    )
    assert x.propositions == y.propositions and x.letters == y.letters
    assert x.state_formulas == y.state_formulas


def test_random_tables_cross_as_arrays_as_through_json():
    rng = random.Random(15)
    with_trap = without_trap = 0
    for _ in range(600):
        table = random_table(rng)
        arrays = core_dfa(table)
        same_automaton(arrays, _core.Dfa.from_json_text(json_of(table)))
        # The table itself, read back cell by cell (an independent check of the columns' order).
        for q in range(table.num_states):
            for k, letter in enumerate(table.letters):
                assert arrays.step(q, sorted(letter)) == table.transitions[q][k]
        assert arrays.trap == table.trap and arrays.accepting == set(table.accepting)
        with_trap += table.trap is not None
        without_trap += table.trap is None
    assert with_trap > 100 and without_trap > 100


def test_random_tables_come_back_from_the_core_as_they_went():
    rng = random.Random(16)
    for _ in range(300):
        table = random_table(rng)
        core = core_dfa(table)
        assert core.transitions.dtype == np.int32
        assert core.transitions.shape == (table.num_states, len(table.letters))
        back = ltl.Dfa.from_core(core)
        assert back == table
        assert back.trap == table.trap and back.state_formulas() == table.state_formulas()
        # the writer is the core's: the document is the oracle's, key for key
        assert json.loads(table.to_json()) == json.loads(json_of(table))
        assert ltl.Dfa.from_json(table.to_json()) == table


def test_from_core_keeps_the_cores_trap_among_several_sinks():
    # states 1 and 2 are both non-accepting sinks; the document names 2
    doc = {"propositions": ["a"], "letters": [[], ["a"]], "num_states": 3, "initial": 0,
           "accepting": [], "transitions": [[1, 2], [1, 1], [2, 2]], "trap": 2}
    back = ltl.Dfa.from_dict(doc)
    assert back.trap == 2
    assert ltl.Dfa.from_json(back.to_json()).trap == 2


def test_random_formulas_cross_as_arrays_as_through_json():
    rng = random.Random(3)
    atoms = ["g1", "g2", "us"]
    letters = [set(), {"g1"}, {"g2"}, {"us"}, {"g1", "us"}]

    def formula(depth: int) -> str:
        if depth == 0 or rng.random() < 0.25:
            return rng.choice(atoms)
        op = rng.choice(["!", "F", "G", "X", "&", "|", "U"])
        if op in "!FGX":
            return f"{op}({formula(depth - 1)})"
        return f"({formula(depth - 1)}) {op} ({formula(depth - 1)})"

    sizes = set()
    for _ in range(120):
        table = ltl.to_dfa(ltl.parse(formula(3)), letters=letters, warn=False)
        arrays = core_dfa(table)
        same_automaton(arrays, _core.Dfa.from_json_text(json_of(table)))
        for trace_len in (1, 2, 3):
            for _ in range(5):
                trace = [sorted(rng.choice(letters)) for _ in range(trace_len)]
                assert arrays.accepts(trace) == table.accepts([set(x) for x in trace])
        sizes.add(table.num_states)
    assert len(sizes) >= 4  # the formulas give automata of several sizes


def test_plan_with_an_ltl_dfa_task_is_the_plan_with_its_json_table():
    m = ltlplan.Map.from_json(ROOT / "examples" / "paper.json")
    letters = [set(x) for x in m.decompose().letters()]
    table = ltl.to_dfa(ltl.parse("F(g1 & F g2) & G !us"), letters=letters)
    by_arrays = ltlplan.plan(m, table, seed=4)
    by_dict = ltlplan.plan(m, json.loads(table.to_json()), seed=4)
    assert by_arrays.solved and by_dict.solved
    assert by_arrays.dfa is not None and by_dict.dfa is not None
    same_automaton(by_arrays.dfa, by_dict.dfa)
    np.testing.assert_array_equal(by_arrays.path, by_dict.path)


def test_the_constructor_takes_arrays_of_any_integer_dtype_and_lists():
    rows = [[0, 1], [1, 1]]
    ref = _core.Dfa(["g"], [[], ["g"]], 2, 0, [1], rows)
    for transitions in (np.array(rows, dtype=np.uint8), np.array(rows, dtype=np.int64), tuple(map(tuple, rows))):
        for accepting in ([1], (1,), {1}, frozenset({1}), np.array([1], dtype=np.int16)):
            same_automaton(_core.Dfa(["g"], [[], ["g"]], 2, 0, accepting, transitions), ref)
    assert _core.Dfa([], [[]], 1, 0, [], [[0]]).accepting == set()
    assert _core.Dfa([], [[]], 1, 0, np.array([], dtype=np.int64), [[0]]).trap is None  # trap given as none


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"transitions": [[0, 1.5], [1, 1]]}, r"^dfa\.transitions: must hold integers"),
        ({"transitions": np.array([[0.0, 1.0], [1.0, 1.0]])}, r"^dfa\.transitions: must hold integers"),
        ({"transitions": [[True, False], [True, True]]}, r"^dfa\.transitions: must hold integers"),
        ({"transitions": [[0, 1], [1]]}, r"^dfa\.transitions: must be a \(num_states, num_letters\) table"),
        ({"transitions": [0, 1]}, r"^dfa\.transitions: must be a \(num_states, num_letters\) table.*1-D"),
        ({"transitions": [[0, 1], [1, 2]]}, r"^dfa\.transitions\[1\]\[1\]: state 2 does not exist"),
        ({"transitions": [[0, 1], [1, 2**40]]}, r"^dfa\.transitions\[1\]\[1\]: state 1099511627776 does not exist"),
        ({"transitions": [[0, 1, 1], [1, 1, 1]]}, r"^dfa\.transitions\[0\]: needs one entry per letter"),
        ({"transitions": [[0, 1]]}, r"^dfa\.transitions: needs one row per state"),
        ({"accepting": [0.5]}, r"^dfa\.accepting: must hold integers"),
        ({"accepting": [3]}, r"^dfa\.accepting: state 3 does not exist"),
        ({"trap": -2}, r"^dfa\.trap: is not a state index"),
        ({"trap": True}, r"^dfa\.trap: must be a state index or None"),
        ({"trap": 0}, r"^dfa\.trap: state 0 is not a non-accepting sink"),
        ({"state_formulas": ["x"]}, r"^dfa\.state_formulas: needs one entry per state"),
    ],
)
def test_bad_tables_are_refused_naming_the_field(kwargs, message):
    args = {
        "propositions": ["g"],
        "letters": [[], ["g"]],
        "num_states": 2,
        "initial": 0,
        "accepting": [1],
        "transitions": [[0, 1], [1, 1]],
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=message):
        _core.Dfa(**args)


def test_a_dfa_document_given_as_a_dict_is_read_by_the_json_reader():
    table = random_table(random.Random(1))
    doc = json.loads(table.to_json())
    same_automaton(_core.Dfa.from_dict(doc), _core.Dfa.from_json_text(table.to_json()))
    doc["transitions"][0][0] = 99
    with pytest.raises(ValueError, match=r"^dfa\.transitions\[0\]\[0\]: state 99 does not exist"):
        _core.Dfa.from_dict(doc)
    with pytest.raises(ValueError, match=r"^dfa\.initial: object is not a JSON value"):
        _core.Dfa.from_dict({**json.loads(table.to_json()), "initial": object()})
