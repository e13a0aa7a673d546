"""The HOA files of tests/data/hoa/*.hoa and the DFAs expected of them (*.dfa.json). The C++
tests read the same files (tests/cpp/test_hoa.cpp): there is one HOA reader, the core's, and
``ltlplan.ltl.from_hoa`` reaches it through the bindings, so both sides must read each file as
its expected DFA."""

from __future__ import annotations

from pathlib import Path

import pytest

from ltlplan import _core
from ltlplan.ltl import Dfa, from_hoa

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = sorted((ROOT / "tests" / "data" / "hoa").glob("*.hoa"))


def test_there_are_fixtures() -> None:
    assert len(FIXTURES) >= 6


@pytest.mark.parametrize("path", FIXTURES, ids=lambda p: p.stem)
def test_fixture_is_its_expected_dfa(path: Path) -> None:
    expected = Dfa.from_json(path.with_suffix(".dfa.json").read_text())
    got = from_hoa(path.read_text())
    assert got == expected
    assert got.state_formulas() == expected.state_formulas()
    # the binding alone gives the same table (from_hoa only converts)
    core = _core.dfa_from_hoa(path.read_text())
    assert Dfa.from_core(core) == expected
    assert core.transitions.shape == (expected.num_states, len(expected.letters))
    # and the writer's HOA of the expected DFA reads back as it
    assert from_hoa(expected.to_hoa()) == expected


def test_example_hoa_is_the_example_dfa() -> None:
    # examples/paper_sequential.hoa is the HOA text of examples/paper_sequential.dfa.json
    dfa = Dfa.from_json((ROOT / "examples" / "paper_sequential.dfa.json").read_text())
    assert (ROOT / "examples" / "paper_sequential.hoa").read_text() == dfa.to_hoa()
    assert from_hoa(dfa.to_hoa()) == dfa
