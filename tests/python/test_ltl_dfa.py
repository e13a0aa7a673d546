"""LTLf -> DFA: language agreement with the oracle, minimality, API, JSON."""

from __future__ import annotations

import json
import re
import sys
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_ltl_support import MAP_LETTERS, boolean_of_temporal, formula_and_props, ltl, traces

from ltlplan.ltl import Dfa, LtlfSemanticsWarning, holds, make_letters, parse, to_dfa

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
from ltl_bench import coverage, sequencing  # noqa: E402  (the task families the benchmark times)

SEQUENTIAL = "F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)"
CHOICE = "F((g1 | g2) & F(g3 & F g4))"


def quiet_dfa(f: object, letters: object = None, **kw: object) -> Dfa:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", LtlfSemanticsWarning)
        return to_dfa(f, letters, **kw)  # type: ignore[arg-type]


def map_letters(n: int, extra: tuple[str, ...] = ()) -> list[set[str]]:
    return [set()] + [{f"g{i}"} for i in range(1, n + 1)] + [{x} for x in extra]


# ---------------------------------------------------------------------------
# language agreement (the acceptance criterion)
# ---------------------------------------------------------------------------
@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_props(), st.data())
def test_dfa_agrees_with_holds_over_all_subsets(fp: tuple, data: st.DataObject) -> None:
    f, props = fp
    dfa = quiet_dfa(f)
    assert dfa.initial == 0
    assert dfa.propositions == tuple(sorted(f.propositions))
    assert len(dfa.letters) == 2 ** len(dfa.propositions)
    for tr in data.draw(st.lists(traces(props), min_size=1, max_size=20)):
        assert dfa.accepts(tr) == holds(f, tr), (str(f), tr)
    # minimal: a second minimisation (either algorithm) changes nothing
    assert dfa.minimize().num_states == dfa.num_states
    assert dfa.minimize("hopcroft").num_states == dfa.num_states
    assert dfa.minimize() == dfa


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(boolean_of_temporal(), st.data())
def test_dfa_agrees_with_holds_on_boolean_combinations_of_temporal_formulas(
    fp: tuple, data: st.DataObject
) -> None:
    f, props = fp
    dfa = quiet_dfa(f)
    for tr in data.draw(st.lists(traces(props, max_len=6), min_size=10, max_size=25)):
        assert dfa.accepts(tr) == holds(f, tr), (str(f), tr)
    assert dfa.minimize().num_states == dfa.num_states


CURATED = [
    "F(a & X b) & G c",
    "(a U X b) & G !c",
    "X(F a | F b) & X G c",
    "G(a | X b) & F c",
    "(F a | G b) & (F b | G a)",
    "G(F a | F b) & F c",
    "(a U b) R (c | X a)",
    "(a R b) U (c & N a)",
    "(a W X b) & (b M N c)",
    "G(a -> X(b U c)) & F a",
    "F(a & N(b | X c))",
    "!(F a & G(b -> X a))",
    "(X a <-> N b) U c",
    "G(a <-> X b)",
    "F(a & X X b) | G(c -> N N a)",
    "(F G a) & (G F b)",
    "X true & N false",
    "G(N false -> a)",
]


@pytest.mark.parametrize("text", CURATED)
def test_dfa_agrees_with_holds_on_all_short_traces(text: str) -> None:
    import itertools

    f = parse(text)
    props = sorted(f.propositions)
    letters = [set(c) for r in range(len(props) + 1) for c in itertools.combinations(props, r)]
    dfa = quiet_dfa(f)
    for n in range(1, 5):
        for tr in itertools.product(letters, repeat=n):
            assert dfa.accepts(list(tr)) == holds(f, list(tr)), (text, tr)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_props(), st.data())
def test_dfa_agrees_with_holds_over_explicit_letters(fp: tuple, data: st.DataObject) -> None:
    f, props = fp
    letters = data.draw(st.lists(st.frozensets(st.sampled_from([*props, "other"])), min_size=1, max_size=5))
    dfa = quiet_dfa(f, letters)
    alphabet = dfa.letters
    assert frozenset() in alphabet
    assert len(set(alphabet)) == len(alphabet)
    assert set(alphabet) == {frozenset(x) & f.propositions for x in letters} | {frozenset()}
    pool = [set(x) for x in letters] + [set()]
    for _ in range(15):
        tr = data.draw(st.lists(st.sampled_from(pool), min_size=1, max_size=8))
        assert dfa.accepts(tr) == holds(f, tr), (str(f), letters, tr)
    assert dfa.minimize().num_states == dfa.num_states
    assert dfa.minimize("hopcroft").num_states == dfa.num_states


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formula_and_props(), st.data())
def test_json_and_hoa_round_trips_keep_the_language(fp: tuple, data: st.DataObject) -> None:
    f, props = fp
    explicit = data.draw(st.booleans())
    letters = [set(), {props[0]}, {props[1]}, set(props[:2])] if explicit else None
    dfa = quiet_dfa(f, letters)
    back = Dfa.from_json(dfa.to_json())
    assert back == dfa
    assert back.state_formulas() == dfa.state_formulas()
    hoa = ltl.from_hoa(dfa.to_hoa())
    assert hoa.letters == dfa.letters
    assert hoa.num_states == dfa.num_states
    pool = [set(x) for x in dfa.letters]
    for _ in range(15):
        tr = data.draw(st.lists(st.sampled_from(pool), min_size=1, max_size=8))
        expected = holds(f, tr)
        assert back.accepts(tr) == expected
        assert hoa.accepts(tr) == expected


# ---------------------------------------------------------------------------
# known families and the paper's tasks
# ---------------------------------------------------------------------------
@pytest.mark.parametrize("n", [1, 2, 3, 5, 8, 16])
def test_sequencing_has_n_plus_one_states_and_no_trap(n: int) -> None:
    dfa = to_dfa(sequencing(n), map_letters(n))
    assert dfa.num_states == n + 1
    assert dfa.trap is None
    assert dfa.accepting == frozenset({n})
    # over all subsets (a letter may hold several goals) the size is the same
    if n <= 8:
        assert to_dfa(sequencing(n)).num_states == n + 1


@pytest.mark.parametrize("n", [1, 2, 3, 4, 6])
def test_coverage_has_two_to_the_n_states(n: int) -> None:
    dfa = to_dfa(coverage(n), map_letters(n))
    assert dfa.num_states == 2**n
    assert dfa.trap is None
    if n <= 4:
        assert to_dfa(coverage(n)).num_states == 2**n


@pytest.mark.parametrize("n", [1, 2, 4, 7])
def test_avoidance_adds_a_trap(n: int) -> None:
    dfa = to_dfa(f"{sequencing(n)} & G !a", map_letters(n, ("a",)))
    assert dfa.num_states == n + 2
    assert dfa.trap is not None
    assert dfa.trap == dfa.num_states - 1
    assert dfa.trap not in dfa.accepting
    assert all(dfa.step(q, {"a"}) == dfa.trap for q in range(dfa.num_states))


def test_paper_sequential_task_with_safety() -> None:
    dfa = to_dfa(SEQUENTIAL, MAP_LETTERS)
    assert dfa.num_states == 6
    assert dfa.propositions == ("g1", "g2", "g3", "g4", "us")
    assert dfa.letters == [frozenset(x) for x in MAP_LETTERS]
    assert dfa.trap == 5
    assert dfa.accepting == frozenset({4})
    assert dfa.transitions == (
        (0, 1, 0, 0, 0, 0),
        (1, 1, 2, 1, 1, 5),
        (2, 2, 2, 3, 2, 5),
        (3, 3, 3, 3, 4, 5),
        (4, 4, 4, 4, 4, 5),
        (5, 5, 5, 5, 5, 5),
    )
    # 'us' is harmless before g1 and fatal after it
    assert dfa.step(0, {"us"}) == 0
    for q in (1, 2, 3, 4):
        assert dfa.step(q, {"us"}) == dfa.trap
    assert dfa.accepts([set(), {"us"}, {"g1"}, {"g2"}, {"g3"}, {"g4"}])
    assert not dfa.accepts([{"g1"}, {"us"}, {"g2"}, {"g3"}, {"g4"}])
    assert not dfa.accepts([{"g1"}, {"g2"}, {"g3"}])
    assert dfa.state_formula(5) == "false"
    assert dfa.state_formula(4) == "G !us"


def test_paper_choice_task() -> None:
    dfa = to_dfa(CHOICE, MAP_LETTERS)
    assert dfa.num_states == 4
    assert dfa.trap is None
    assert dfa.accepting == frozenset({3})
    assert dfa.step(0, {"g1"}) == dfa.step(0, {"g2"}) == 1
    assert dfa.step(0, {"g3"}) == 0
    assert dfa.step(1, {"g3"}) == 2
    assert dfa.step(2, {"g4"}) == 3
    assert dfa.propositions == ("g1", "g2", "g3", "g4")
    assert dfa.letters == [frozenset(x) for x in MAP_LETTERS[:5]]  # 'us' projects to {}
    assert dfa.state_formulas() == ["F((g1 | g2) & F(g3 & F g4))", "F(g3 & F g4)", "F g4", "true"]


def test_exact_json_format() -> None:
    dfa = to_dfa("F(g1 & F g2)", [set(), {"g1"}, {"g2"}])
    data = json.loads(dfa.to_json())
    assert sorted(data) == sorted([
        "format",
        "version",
        "propositions",
        "letters",
        "num_states",
        "initial",
        "accepting",
        "trap",
        "transitions",
        "state_formulas",
    ])
    assert data == {
        "format": "ltlplan.dfa",
        "version": 1,
        "propositions": ["g1", "g2"],
        "letters": [[], ["g1"], ["g2"]],
        "num_states": 3,
        "initial": 0,
        "accepting": [2],
        "trap": None,
        "transitions": [[0, 1, 0], [1, 1, 2], [2, 2, 2]],
        "state_formulas": ["F(g1 & F g2)", "F g2", "true"],
    }
    assert dfa.to_dict() == data
    assert json.loads(dfa.to_json(indent=2)) == data
    with_trap = json.loads(to_dfa("!g2 U g1", [set(), {"g1"}, {"g2"}]).to_json())
    assert with_trap["trap"] == with_trap["num_states"] - 1
    assert with_trap["state_formulas"][with_trap["trap"]] == "false"


# ---------------------------------------------------------------------------
# API contract
# ---------------------------------------------------------------------------
def test_letters_are_projected_deduped_sorted_and_include_empty() -> None:
    dfa = to_dfa("F a", [{"a", "x"}, {"y"}, {"a"}])
    assert dfa.letters == [frozenset(), frozenset({"a"})]
    assert make_letters(["b", "a"]) == [frozenset(), {"a"}, {"b"}, {"a", "b"}]
    assert make_letters(["a"], [{"a"}, {"zz"}]) == [frozenset(), frozenset({"a"})]


def test_letter_validation() -> None:
    with pytest.raises(ValueError, match="string"):
        to_dfa("F a", ["a"])
    with pytest.raises(ValueError, match="string"):
        to_dfa("F a", "ab")
    with pytest.raises(ValueError, match="strings"):
        to_dfa("F a", [{1}])
    many = sequencing(17)
    with pytest.raises(ValueError, match="17 propositions"):
        to_dfa(many)
    # explicit letters lift the limit
    assert to_dfa(many, map_letters(17)).num_states == 18
    assert quiet_dfa(coverage(16), [set()]).num_states == 1  # unsatisfiable: one trap


def test_step_accepts_and_errors() -> None:
    dfa = to_dfa("F(g1 & F g2)", [set(), {"g1"}, {"g2"}])
    assert dfa.step(0, {"g1", "kitchen"}) == 1  # names outside are ignored
    assert dfa.step(0, frozenset()) == 0
    assert dfa.step(1, ["g2"]) == 2
    with pytest.raises(ValueError, match=r"\{g1, g2\}.*not in"):
        dfa.step(0, {"g1", "g2"})
    with pytest.raises(ValueError, match="state"):
        dfa.step(7, set())
    with pytest.raises(ValueError, match="non-empty"):
        dfa.accepts([])
    assert dfa.run([{"g1"}, {"g2"}]) == [0, 1, 2]
    assert dfa.accepts([{"g1"}, {"g2"}])
    assert not dfa.accepts([{"g2"}, {"g1"}])
    assert dfa.shortest_accepted_trace() == [frozenset({"g1"}), frozenset({"g2"})]


def test_emptiness_and_universality_ignore_the_empty_trace() -> None:
    assert quiet_dfa("F a & G !a").is_empty()
    assert quiet_dfa("G false").is_empty()  # false on every non-empty trace
    assert not quiet_dfa("G false").is_universal()
    assert quiet_dfa("F true").is_universal()  # true on every non-empty trace
    assert quiet_dfa("a | !a").is_universal()
    assert quiet_dfa("N false | X true").is_universal()
    assert not quiet_dfa("F a").is_empty() and not quiet_dfa("F a").is_universal()
    assert quiet_dfa("G false").num_states == 1
    assert quiet_dfa("F(g1 & g2)", [set(), {"g1"}, {"g2"}]).is_empty()
    assert quiet_dfa("G false").shortest_accepted_trace() is None


def test_formula_text_or_object_and_state_formulas() -> None:
    f = parse("a U b")
    d1, d2 = to_dfa(f), to_dfa("a U b")
    assert d1 == d2
    assert d1.state_formula(0) == "a U b"
    assert all(isinstance(s, str) for s in d1.state_formulas())
    with pytest.raises(TypeError):
        to_dfa(3)  # type: ignore[arg-type]


def test_unminimised_dfa_is_larger_or_equal_and_same_language() -> None:
    f = parse("(a U b) & (c R !a) | X(a W c)")
    raw = quiet_dfa(f, minimize=False)
    small = quiet_dfa(f)
    assert raw.num_states >= small.num_states
    assert raw.minimize() == small


def test_max_states_guard() -> None:
    with pytest.raises(ValueError, match="max_states"):
        to_dfa(coverage(6), map_letters(6), max_states=10)


def test_dfa_constructor_validates() -> None:
    with pytest.raises(ValueError, match="transitions\\[1\\]"):
        Dfa(["a"], [[], ["a"]], [[0, 1], [0]], 0, [1])
    with pytest.raises(ValueError, match="not among the propositions"):
        Dfa(["a"], [[], ["b"]], [[0, 0]], 0, [])
    with pytest.raises(ValueError, match="distinct"):
        Dfa(["a"], [[], []], [[0, 0]], 0, [])
    with pytest.raises(ValueError, match="initial"):
        Dfa(["a"], [[], ["a"]], [[0, 0]], 3, [])
    d = Dfa(["a"], [[], ["a"]], [[0, 1], [1, 1]], 0, [1], ["F a", "true"])
    assert d.accepts([set(), {"a"}]) and d.trap is None
    assert d.minimize().num_states == 2


# ---------------------------------------------------------------------------
# from_json validation
# ---------------------------------------------------------------------------
def good_doc() -> dict:
    return to_dfa("!g2 U g1", [set(), {"g1"}, {"g2"}]).to_dict()


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda d: d.pop("transitions"), "transitions"),
        (lambda d: d.update(format="dfa"), "format"),
        (lambda d: d.update(version=2), "version"),
        (lambda d: d.update(propositions=["g1", "g1"]), "propositions"),
        (lambda d: d.update(propositions=["g1", ""]), "propositions"),
        (lambda d: d.update(letters=[[], ["g1"], ["g1"]]), "letters"),
        (lambda d: d.update(letters=[[], ["g1", "g1"], ["g2"]]), "letters[1]"),
        (lambda d: d.update(letters=[[], "g1", ["g2"]]), "letters[1]"),
        (lambda d: d.update(letters=[[], ["g1"], ["zz"]]), "letters[2]"),
        (lambda d: d.update(num_states=0), "num_states"),
        (lambda d: d.update(num_states=True), "num_states"),
        (lambda d: d["transitions"].pop(), "transitions"),
        (lambda d: d["transitions"][0].append(0), "transitions[0]"),
        (lambda d: d["transitions"][0].__setitem__(0, 9), "transitions[0]"),
        (lambda d: d.update(initial=5), "initial"),
        (lambda d: d.update(accepting=[7]), "accepting"),
        (lambda d: d.update(trap=0), "trap"),
        (lambda d: d.update(trap=None), "trap"),
        (lambda d: d.update(state_formulas=["x"]), "state_formulas"),
    ],
)
def test_from_json_names_the_bad_field(mutate, field: str) -> None:
    # one reader (the core's): the text and the dict give the same message, naming the field
    doc = good_doc()
    mutate(doc)
    with pytest.raises(ValueError, match=re.escape(f"dfa.{field}")):
        Dfa.from_json(json.dumps(doc))
    with pytest.raises(ValueError, match=re.escape(f"dfa.{field}")):
        Dfa.from_dict(doc)


def test_from_json_reads_any_order_of_propositions_and_names() -> None:
    # the reader sorts what the writer sorts: unsorted propositions and letters are the same table
    doc = good_doc()
    doc["propositions"] = ["g2", "g1"]
    doc["letters"] = [[], ["g1"], ["g2"]][::-1]
    doc["transitions"] = [row[::-1] for row in doc["transitions"]]
    doc.pop("state_formulas")
    back = Dfa.from_dict(doc)
    assert back.propositions == ("g1", "g2")
    assert back.letters == [frozenset({"g2"}), frozenset({"g1"}), frozenset()]
    want = to_dfa("!g2 U g1", [set(), {"g1"}, {"g2"}])
    for trace in ([{"g1"}], [set(), {"g1"}], [{"g2"}], [set(), set()], [set(), {"g2"}, {"g1"}]):
        assert back.accepts(trace) == want.accepts(trace), trace
    assert back.state_formulas() == [""] * back.num_states
    assert back.trap == want.trap


def test_from_json_rejects_non_json_and_non_objects() -> None:
    with pytest.raises(ValueError, match="invalid JSON"):
        Dfa.from_json("{")
    with pytest.raises(ValueError, match="JSON object"):
        Dfa.from_json("[1, 2]")
    assert Dfa.from_json(json.dumps(good_doc())) == to_dfa("!g2 U g1", [set(), {"g1"}, {"g2"}])
