"""The HOA files the C++ reader is tested on (tests/data/hoa/*.hoa) and the DFAs next to them
(*.dfa.json), which the C++ test compares its reading with: they must be what the Python reader
makes of the same files, so that both readers agree."""

from __future__ import annotations

from pathlib import Path

import pytest

from ltlplan.ltl import Dfa, from_hoa

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = sorted((ROOT / "tests" / "data" / "hoa").glob("*.hoa"))


def test_there_are_fixtures() -> None:
    assert len(FIXTURES) >= 6


@pytest.mark.parametrize("path", FIXTURES, ids=lambda p: p.stem)
def test_fixture_is_the_python_readers_dfa(path: Path) -> None:
    expected = Dfa.from_json(path.with_suffix(".dfa.json").read_text())
    assert from_hoa(path.read_text()) == expected


def test_example_hoa_is_the_example_dfa() -> None:
    # examples/paper_sequential.hoa is the HOA text of examples/paper_sequential.dfa.json
    dfa = Dfa.from_json((ROOT / "examples" / "paper_sequential.dfa.json").read_text())
    assert (ROOT / "examples" / "paper_sequential.hoa").read_text() == dfa.to_hoa()
    assert from_hoa(dfa.to_hoa()) == dfa
