"""HOA output and input, Graphviz output."""

from __future__ import annotations

import itertools
import json
import re
from pathlib import Path

import pytest
from test_ltl_support import MAP_LETTERS

from ltlplan.ltl import HoaError, equivalent, from_hoa, holds, to_dfa

ALL_AB = [set(), {"a"}, {"b"}, {"a", "b"}]


def all_traces(letters: list[set[str]], max_len: int) -> list[list[set[str]]]:
    out = []
    for n in range(1, max_len + 1):
        out.extend([list(t) for t in itertools.product(letters, repeat=n)])
    return out


def same_language(dfa, formula: str, letters: list[set[str]], max_len: int = 5) -> bool:
    return all(dfa.accepts(t) == holds(formula, t) for t in all_traces(letters, max_len))


# ---------------------------------------------------------------------------
# writing
# ---------------------------------------------------------------------------
def test_hoa_header_and_body_full_alphabet() -> None:
    text = to_dfa("a U b").to_hoa()
    lines = text.splitlines()
    assert lines[0] == "HOA: v1"
    for needle in (
        "States: 3",
        "Start: 0",
        'AP: 2 "a" "b"',
        "acc-name: Buchi",
        "Acceptance: 1 Inf(0)",
        "deterministic",
        "state-acc",
        "complete",
        "--BODY--",
        "--END--",
    ):
        assert needle in text
    assert "ltlplan-letters" not in text
    # guards over AP indices, e.g. [!0&!1]; the accepting state is marked {0}
    assert re.search(r"^\[!0&!1\] \d+$", text, re.M)
    assert re.search(r'^State: \d+ "true" \{0\}$', text, re.M)
    assert from_hoa(text) == to_dfa("a U b")


def test_hoa_explicit_alphabet_guards_cover_exactly_the_letters() -> None:
    dfa = to_dfa("F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)", MAP_LETTERS)
    text = dfa.to_hoa()
    assert "complete" not in text
    assert "explicit alphabet of 6 letters" in text
    assert "ltlplan-letters: 0 1 2 4 8 16" in text
    # read back over *all* valuations: letters outside the alphabet have no
    # transition (-> rejected), the alphabet's letters behave as before.
    full = from_hoa(
        text,
        letters=[
            set(s)
            for s in itertools.chain.from_iterable(
                itertools.combinations(["g1", "g2", "g3", "g4", "us"], r) for r in range(6)
            )
        ],
    )
    assert len(full.letters) == 32
    for trace in all_traces(MAP_LETTERS, 4):
        assert full.accepts(trace) == dfa.accepts(trace)
    assert not full.accepts([{"g1", "g2"}])
    assert not full.accepts([{"g1"}, {"g2", "g3"}, {"g3"}, {"g4"}])
    back = from_hoa(text)
    assert back == dfa
    assert back.letters == dfa.letters


def test_hoa_of_formula_without_propositions() -> None:
    text = to_dfa("X true", warn=False).to_hoa()
    assert "AP: 0" in text and "[t]" in text
    assert from_hoa(text).accepts([set(), set()]) and not from_hoa(text).accepts([set()])


def test_dot_output() -> None:
    dfa = to_dfa("F(g1 & F g2) & G !us", [set(), {"g1"}, {"g2"}, {"us"}])
    dot = dfa.to_dot()
    assert dot.startswith("digraph dfa {") and dot.rstrip().endswith("}")
    assert "doublecircle" in dot
    assert "(trap)" in dot and "fillcolor=lightgray" in dot
    assert "__start -> 0;" in dot
    assert '0 -> 1 [label="{g1}"];' in dot
    assert 'label="else"' in dot
    full = to_dfa("a U b").to_dot()
    assert 'label="a & !b"' in full or 'label="!b & a"' in full


# ---------------------------------------------------------------------------
# reading foreign automata
# ---------------------------------------------------------------------------
HOA_DATA = Path(__file__).resolve().parents[2] / "tests" / "data" / "hoa"
# Spot's automaton of "F a" (state-based acceptance); the C++ reader's tests read it too.
SPOT_FINITE_FA = (HOA_DATA / "spot_state_based_fa.hoa").read_text()


def test_state_based_finite_automaton() -> None:
    dfa = from_hoa(SPOT_FINITE_FA)
    assert equivalent("F a", "F a")
    assert same_language(dfa, "F a", [set(), {"a"}])
    assert dfa.num_states == 2


def test_transition_based_acceptance_means_last_transition() -> None:
    # One state; the transition reading 'a' is accepting: a word is accepted
    # iff its last letter contains a ("G F a" on finite traces).
    text = """HOA: v1
States: 1
Start: 0
AP: 1 "a"
Acceptance: 1 Inf(0)
--BODY--
State: 0
[0] 0 {0}
[!0] 0
--END--
"""
    dfa = from_hoa(text)
    assert dfa.num_states == 2  # split into "last was accepting" or not
    assert same_language(dfa, "G F a", [set(), {"a"}], 6)


def test_implicit_labels_aliases_comments_and_state_labels() -> None:
    implicit = """HOA: v1 /* a comment /* nested */ */
States: 2 Start: 0 AP: 2 "a" "b" Acceptance: 1 Inf(0)
--BODY--
State: 0 "start"
0 1 0 1   /* valuations: {}, {a}, {b}, {a,b} */
State: 1 {0}
1 1 1 1
--END--
"""
    assert same_language(from_hoa(implicit), "F a", ALL_AB)
    aliased = """HOA: v1
States: 2
Start: 0
AP: 2 "a" "b"
Alias: @goal 0 & !1
Alias: @other !@goal
Acceptance: 1 Inf(0)
--BODY--
State: 0
[@goal] 1
[@other] 0
State: 1 {0}
[t] 1
--END--
"""
    assert same_language(from_hoa(aliased), "F(a & !b)", ALL_AB)
    state_labels = """HOA: v1
States: 3
Start: 0
AP: 1 "a"
Acceptance: 1 Inf(0)
--BODY--
State: [0] 0
1
State: [!0] 1
1
State: [t] 2 {0}
2
--END--
"""
    # state 0 only has an edge when a holds; state 1 only on !a (both lead to
    # state 1, which is never accepting); missing edges go to a trap.
    d = from_hoa(state_labels)
    assert d.is_empty()


def test_acceptance_t_and_f() -> None:
    base = """HOA: v1
States: 1
Start: 0
AP: 1 "a"
Acceptance: {acc}
--BODY--
State: 0
[0] 0
--END--
"""
    all_acc = from_hoa(base.format(acc="0 t"))
    assert same_language(all_acc, "G a", [set(), {"a"}])  # missing edges reject
    assert from_hoa(base.format(acc="0 f")).is_empty()


def test_spot_alive_encoding() -> None:
    # Buchi automaton for from_ltlf("F a") = alive & F(alive & a) & (alive U G !alive)
    text = """HOA: v1
name: "alive & F(a & alive) & (alive U G!alive)"
States: 3
Start: 0
AP: 2 "a" "alive"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc deterministic
--BODY--
State: 0
[!0&1] 0
[0&1] 1
State: 1
[1] 1
[!1] 2
State: 2 {0}
[!1] 2
--END--
"""
    dfa = from_hoa(text)
    assert dfa.propositions == ("a",)
    assert same_language(dfa, "F a", [set(), {"a"}], 6)
    with pytest.raises(HoaError, match="alive"):
        from_hoa(SPOT_FINITE_FA, alive="alive")
    # alive=None reads it as a plain automaton over {a, alive}
    plain = from_hoa(text, alive=None)
    assert plain.propositions == ("a", "alive")


# ---------------------------------------------------------------------------
# malformed input
# ---------------------------------------------------------------------------
GOOD = SPOT_FINITE_FA


def _malformed_cases() -> list[tuple[str, str]]:
    """The malformed inputs shared with the C++ reader's tests (tests/data/hoa/malformed.json)."""
    doc = json.loads((HOA_DATA / "malformed.json").read_text())
    base = (HOA_DATA / doc["base"]).read_text()
    out = []
    for case in doc["cases"]:
        if "text" in case:
            text = case["text"]
        elif "replace" in case:
            old, new = case["replace"]
            assert old in base, old
            text = base.replace(old, new, 1)
        else:
            text = base * case["repeat"]
        out.append((text, case["message"]))
    return out


def test_the_shared_malformed_cases_are_read() -> None:
    cases = _malformed_cases()
    assert len(cases) >= 20 and len({m for _, m in cases}) >= 18


@pytest.mark.parametrize(("text", "message"), _malformed_cases())
def test_malformed_hoa(text: str, message: str) -> None:
    with pytest.raises(HoaError, match=re.escape(message)) as info:
        from_hoa(text)
    assert isinstance(info.value, ValueError)


def test_hoa_errors_give_the_line() -> None:
    with pytest.raises(HoaError, match=r"HOA line 12, column 2"):
        from_hoa(GOOD.replace("[0] 1", "[2] 1"))
    # a string is placed where it starts, also when it runs on over later lines
    with pytest.raises(HoaError, match=r"HOA line 2, column 7: unterminated string"):
        from_hoa('HOA: v1\nname: "F a\nStates: 2\n')


def test_explicit_letters_restrict_the_alphabet() -> None:
    dfa = from_hoa(SPOT_FINITE_FA, letters=[{"a", "zz"}])
    assert dfa.letters == [frozenset(), frozenset({"a"})]
    assert dfa == to_dfa("F a")


# ---------------------------------------------------------------------------
# one reader: the core's
# ---------------------------------------------------------------------------
def test_hoa_error_is_the_cores_and_a_value_error() -> None:
    from ltlplan import _core

    assert HoaError is _core.HoaError and issubclass(HoaError, ValueError)
    with pytest.raises(HoaError, match="missing header"):
        _core.dfa_from_hoa("States: 1\n")
    with pytest.raises(TypeError):
        from_hoa(b"HOA: v1")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="got a string"):
        from_hoa(SPOT_FINITE_FA, letters="a")
    with pytest.raises(ValueError, match=re.escape("letters[0] must be a set")):
        from_hoa(SPOT_FINITE_FA, letters=["a"])


def test_forty_propositions_round_trip_through_wide_letter_masks() -> None:
    # The writer's ltlplan-letters masks need 40 bits here; the reader restores the alphabet.
    names = [f"p{i:02d}" for i in range(40)]
    avoid = " | ".join(names[1:-1])
    letters = [set()] + [{p} for p in names] + [{names[0], names[-1]}]
    dfa = to_dfa(f"F({names[0]} & F {names[-1]}) & G !({avoid})", letters)
    assert len(dfa.propositions) == 40
    text = dfa.to_hoa()
    assert "ltlplan-letters:" in text and str(1 << 39) in text
    back = from_hoa(text)
    assert back == dfa
    for trace in (
        [{names[0]}, {names[-1]}],
        [{names[0], names[-1]}],
        [{names[-1]}, {names[0]}],
        [{names[0]}, {names[5]}, {names[-1]}],
    ):
        assert back.accepts(trace) == holds(f"F({names[0]} & F {names[-1]}) & G !({avoid})", trace), trace
