"""The English challenge set: every line well formed, every reference formula over its own
regions and satisfiable, the maps valid, and the file reproducible from its generator."""

from __future__ import annotations

import importlib.util
import json
from collections import Counter
from pathlib import Path

import pytest

from ltlplan.ltl import parse
from ltlplan.ltl.checks import is_satisfiable

DIR = Path(__file__).resolve().parents[1] / "data" / "nl_challenge"


def _jsonl(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line]


ROWS = _jsonl(DIR / "challenge.jsonl")

CONSTRUCTIONS = {
    "passive",
    "fronted-clause",
    "trailing-clause",
    "negation-scope",
    "quantified-event",
    "right-after",
    "counting",
    "coordination",
    "permission",
    "conditional",
    "unless",
    "come-back",
    "ordering",
    "typo",
    "many-place",
    "refuse",
}


def _region_names(row: dict) -> list[str]:
    if "map" in row:
        doc = json.loads((DIR / row["map"]).read_text())
        return [r["name"] for r in doc["regions"]]
    return [r if isinstance(r, str) else r["name"] for r in row["regions"]]


def test_size_and_constructions() -> None:
    assert len(ROWS) >= 800
    counts = Counter(r["construction"] for r in ROWS)
    assert set(counts) == CONSTRUCTIONS
    for c, n in counts.items():
        assert n >= (25 if c == "refuse" else 40), (c, n)
    assert len({r["id"] for r in ROWS}) == len(ROWS)
    assert len({r["text"] for r in ROWS}) == len(ROWS)


HELDOUT, HELDOUT2, HELDOUT3, HELDOUT4, HELDOUT5 = (
    _jsonl(DIR.parent / "nl_heldout" / f"heldout{n}.jsonl") for n in ("", "2", "3", "4", "5")
)

ALL_ROWS = ROWS + HELDOUT + HELDOUT2 + HELDOUT3 + HELDOUT4 + HELDOUT5


@pytest.mark.parametrize("row", ALL_ROWS, ids=[r["id"] for r in ALL_ROWS])
def test_line(row: dict) -> None:
    assert set(row) <= {"id", "construction", "text", "ltl", "regions", "map", "expect"}
    assert ("map" in row) != ("regions" in row)
    names = _region_names(row)
    assert len(names) == len(set(names)) and names
    if row.get("expect") == "refuse":
        assert row["ltl"] is None and row["construction"] == "refuse"
        return
    assert "expect" not in row
    f = parse(row["ltl"])
    assert f.propositions <= set(names), (row["ltl"], names)
    assert f.propositions, row
    assert is_satisfiable(f)


def test_heldout_set_is_separate_from_the_challenge_set() -> None:
    assert len(HELDOUT) >= 80
    assert {r["construction"] for r in HELDOUT} <= CONSTRUCTIONS
    assert not {r["text"] for r in HELDOUT} & {r["text"] for r in ROWS}
    assert len({r["id"] for r in HELDOUT}) == len(HELDOUT)


def test_second_heldout_set_is_separate_and_is_what_its_generator_writes(tmp_path) -> None:
    import importlib.util

    assert len(HELDOUT2) >= 150
    texts = {r["text"] for r in HELDOUT2}
    assert len(texts) == len(HELDOUT2)
    assert not texts & {r["text"] for r in ROWS + HELDOUT}
    assert len({r["id"] for r in HELDOUT2}) == len(HELDOUT2)
    path = DIR.parent / "nl_heldout" / "make_heldout2.py"
    spec = importlib.util.spec_from_file_location("make_heldout2", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rows = [json.loads(x) for x in (DIR.parent / "nl_heldout" / "heldout2.jsonl").read_text(encoding="utf-8").splitlines()]
    assert len(rows) == len(mod.LINES)
    for row, (construction, text, ltl, _regions) in zip(rows, mod.LINES):
        assert (row["construction"], row["text"], row["ltl"]) == (construction, text, ltl)


@pytest.mark.parametrize(("rows", "earlier", "script", "minimum"), [
    ("HELDOUT3", ("ROWS", "HELDOUT", "HELDOUT2"), "make_heldout3.py", 150),
    ("HELDOUT4", ("ROWS", "HELDOUT", "HELDOUT2", "HELDOUT3"), "make_heldout4.py", 200),
    ("HELDOUT5", ("ROWS", "HELDOUT", "HELDOUT2", "HELDOUT3", "HELDOUT4"), "make_heldout5.py", 80),
])
def test_later_heldout_sets_are_separate_and_are_what_their_generators_write(
    rows: str, earlier: tuple[str, ...], script: str, minimum: int
) -> None:
    import importlib.util

    these = globals()[rows]
    assert len(these) >= minimum
    texts = {r["text"] for r in these}
    assert len(texts) == len(these)
    assert not texts & {r["text"] for name in earlier for r in globals()[name]}
    assert len({r["id"] for r in these}) == len(these)
    path = DIR.parent / "nl_heldout" / script
    spec = importlib.util.spec_from_file_location(script[:-3], path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert len(these) == len(mod.LINES)
    for row, (construction, text, ltl, regions) in zip(these, mod.LINES, strict=True):
        assert (row["construction"], row["text"], row["ltl"]) == (construction, text, ltl)
        assert row["regions"] == regions


def test_maps_are_valid_ltlplan_maps() -> None:
    ltlplan = pytest.importorskip("ltlplan")
    paths = sorted((DIR / "maps").glob("*.json"))
    assert len(paths) == 4
    for p in paths:
        m = ltlplan.Map.from_json(str(p))
        doc = json.loads(p.read_text())
        assert 20 <= len(doc["regions"]) <= 60
        assert sorted(r.name for r in m.regions) == sorted(r["name"] for r in doc["regions"])
        for r in doc["regions"]:
            assert r["description"].endswith(")") and " (" in r["description"]


def test_many_place_lines_use_the_maps() -> None:
    many = [r for r in ROWS if r["construction"] == "many-place"]
    assert {r["map"] for r in many} == {f"maps/{p.name}" for p in (DIR / "maps").glob("*.json")}


def test_counting_references_follow_the_entry_counting_builders() -> None:
    from ltlplan.nl.logic import at_least, at_most, exactly

    seen = {parse(r["ltl"]) for r in ROWS if r["construction"] == "counting"}
    # every counting reference is a conjunction of the builders' formulas or a plain visit
    kinds = 0
    for f in seen:
        for n in range(1, 5):
            for p in sorted(f.propositions):
                x = parse(p)
                if f in (at_least(x, n), at_most(x, n), exactly(x, n)):
                    kinds += 1
    assert kinds >= 60


def test_file_is_reproducible_from_its_generator() -> None:
    pytest.importorskip("spellchecker")
    spec = importlib.util.spec_from_file_location("make_challenge", DIR / "make_challenge.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.build() == ROWS
