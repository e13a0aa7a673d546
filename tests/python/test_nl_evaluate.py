"""Evaluation by LTLf equivalence: accuracy, exact match, breakdowns, failures."""

from __future__ import annotations

import json

import pytest

from ltlplan.nl.evaluate import classify_pattern, evaluate, evaluate_file, load_jsonl

ROWS = [
    {"id": "a", "source": "s1", "text": "go to g1 then g2", "ltl": "F (g1 & F g2)", "props": ["g1", "g2"]},
    {"id": "b", "source": "s1", "text": "reach g2 avoiding g1", "ltl": "G !g1 & F g2", "props": ["g1", "g2"]},
    {"id": "c", "source": "s2", "text": "go to g1", "ltl": "F g2", "props": ["g1", "g2"]},  # wrong reference
    {
        "id": "d",
        "source": "s2",
        "text": "go to the moon",
        "ltl": "F g1",
        "props": ["g1", "g2"],
    },  # unknown place
]


@pytest.fixture()
def data_file(tmp_path):
    p = tmp_path / "eval.jsonl"
    p.write_text("".join(json.dumps(r) + "\n" for r in ROWS) + "\n")
    return p


def _table_translator(text, regions, method="rules", **kw):
    # answers of a translator that reads ROWS' texts as English says (a fixed table, so the
    # scoring is tested apart from the translator's own progress)
    from ltlplan.nl import UnknownReferenceError

    table = {"go to g1 then g2": "F(g1 & F g2)", "reach g2 avoiding g1": "F g2 & G !g1", "go to g1": "F g1"}
    if text not in table:
        raise UnknownReferenceError("moon", [("g1", 0.2)])
    return _Answer(table[text])


def test_evaluate_file(data_file) -> None:
    seen = []
    rep = evaluate_file(data_file, progress=lambda d, t: seen.append((d, t)), translator=_table_translator)
    assert seen[-1] == (4, 4)
    assert rep.total == 4
    assert rep.semantic_accuracy == pytest.approx(0.5)
    # b is equivalent but written differently: not an exact match
    assert rep.exact_match == pytest.approx(0.25)
    assert {r.id for r in rep.failures} == {"c", "d"}
    fail_d = next(r for r in rep.failures if r.id == "d")
    assert (
        fail_d.prediction is None and "UnknownReferenceError" in fail_d.error and fail_d.outcome == "refused"
    )
    fail_c = next(r for r in rep.failures if r.id == "c")
    assert fail_c.counterexample and fail_c.outcome == "wrong"
    src = rep.per_source()
    assert src["s1"]["semantic_accuracy"] == 1.0 and src["s2"]["semantic_accuracy"] == 0.0
    assert rep.per_pattern()["sequence"]["n"] == 1
    text = rep.summary()
    assert "semantic accuracy" in text and "s1" in text and "reach-avoid" in text and "[c]" in text
    d = rep.to_dict()
    json.dumps(d)
    assert d["total"] == 4 and len(d["failures"]) == 2 and d["failures"][0]["text"]
    assert d["latency"]["median_ms"] >= 0


def test_evaluate_file_with_the_real_translator(data_file) -> None:
    rep = evaluate_file(data_file, embeddings=False)
    by = {r.id: r for r in rep.records}
    assert by["a"].outcome == "correct"  # "go to g1 then g2"
    assert by["c"].outcome == "wrong" and by["c"].inversion is False  # the reference is wrong
    assert by["d"].outcome == "refused" and "UnknownReferenceError" in by["d"].error
    assert rep.count("crash") == 0


def test_limit(data_file) -> None:
    assert evaluate_file(data_file, limit=2, embeddings=False).total == 2


def test_bad_files(tmp_path) -> None:
    with pytest.raises(ValueError, match="cannot read"):
        load_jsonl(tmp_path / "missing.jsonl")
    p = tmp_path / "bad.jsonl"
    p.write_text('{"text": "x"}\n')
    with pytest.raises(ValueError, match="'ltl'"):
        load_jsonl(p)
    p.write_text("{not json\n")
    with pytest.raises(ValueError, match="invalid JSON"):
        load_jsonl(p)
    with pytest.raises(ValueError, match="does not parse"):
        evaluate([{"text": "go to g1", "ltl": "F (", "props": ["g1"]}])


@pytest.mark.parametrize(
    ("ltl", "pattern"),
    [
        ("F a", "visit"),
        ("F(a & F b)", "sequence"),
        ("F((a | b) & F c)", "choice-sequence"),
        ("F b & G !a", "reach-avoid"),
        ("!a U b", "avoid-until"),
        ("F b & G a", "stay-reach"),
        ("a U b", "stay-until"),
        ("F G a", "reach-stay"),
        ("G F a", "patrol"),
        ("G(a -> F b)", "response"),
        ("G(a -> X b)", "immediate-response"),
        ("G(a -> G !b)", "future-avoidance"),
        ("F(a & F(!a & F a))", "counting"),
        ("F a & F b", "coverage"),
        ("G !a", "avoid"),
    ],
)
def test_classify_pattern(ltl: str, pattern: str) -> None:
    assert classify_pattern(ltl) == pattern


def test_regions_override() -> None:
    rep = evaluate(
        [{"text": "go to the kitchen", "ltl": "F kitchen"}], regions=["kitchen", "hall"], embeddings=False
    )
    assert rep.semantic_accuracy == 1.0


# ---------------------------------------------------------------------------------------------
# outcomes with a fake translator: correct, wrong, inversion, refusal, crash


class _Answer:
    def __init__(self, ltl: str | None) -> None:
        self.ltl = ltl


def _fake(answers: dict):
    """A translator answering from a table: a formula, or an exception to raise."""

    def tr(text, regions, method="rules", **kw):
        a = answers[text]
        if isinstance(a, BaseException):
            raise a
        return _Answer(a)

    return tr


def _nl_error(name: str, base: type = ValueError) -> type:
    # an error class of the translator package that this test has never heard of
    return type(name, (base,), {"__module__": "ltlplan.nl.somewhere"})


def test_outcomes_with_a_fake_translator() -> None:
    from ltlplan.nl import AmbiguousReferenceError, TranslationError, UnknownReferenceError

    NewRefusal = _nl_error("AmbiguousThingError")
    wrapped = TranslationError("could not read")
    wrapped.__cause__ = KeyError("ORFEWER")
    rows = [
        {"id": "ok", "construction": "visit", "text": "t-ok", "ltl": "F a", "props": ["a", "b"]},
        {"id": "eq", "construction": "visit", "text": "t-eq", "ltl": "F a & F b", "props": ["a", "b"]},
        {"id": "wrong", "construction": "visit", "text": "t-wrong", "ltl": "F a", "props": ["a", "b"]},
        {"id": "inv", "construction": "passive", "text": "t-inv", "ltl": "G !a", "props": ["a", "b"]},
        {
            "id": "inv2",
            "construction": "passive",
            "text": "t-inv2",
            "ltl": "(!b U a) & F b",
            "props": ["a", "b"],
        },
        {"id": "ref1", "construction": "passive", "text": "t-ref1", "ltl": "F a", "props": ["a"]},
        {"id": "ref2", "construction": "passive", "text": "t-ref2", "ltl": "F a", "props": ["a"]},
        {"id": "ref3", "construction": "passive", "text": "t-ref3", "ltl": "F a", "props": ["a"]},
        {"id": "ref4", "construction": "passive", "text": "t-ref4", "ltl": "F a", "props": ["a"]},
        {"id": "crash1", "construction": "counting", "text": "t-crash1", "ltl": "F a", "props": ["a"]},
        {"id": "crash2", "construction": "counting", "text": "t-crash2", "ltl": "F a", "props": ["a"]},
        {"id": "crash3", "construction": "counting", "text": "t-crash3", "ltl": "F a", "props": ["a"]},
        {"id": "crash4", "construction": "counting", "text": "t-crash4", "ltl": "F a", "props": ["a"]},
        {
            "id": "no1",
            "construction": "refuse",
            "text": "t-no1",
            "ltl": None,
            "expect": "refuse",
            "props": ["a"],
        },
        {
            "id": "no2",
            "construction": "refuse",
            "text": "t-no2",
            "ltl": None,
            "expect": "refuse",
            "props": ["a"],
        },
    ]
    answers = {
        "t-ok": "F a",
        "t-eq": "F b & F a",
        "t-wrong": "F b",  # shares traces with F a: wrong, not an inversion
        "t-inv": "F a",
        "t-inv2": "F b & G !a",
        "t-ref1": TranslationError("no task"),
        "t-ref2": UnknownReferenceError("the moon", [("a", 0.1)]),
        "t-ref3": AmbiguousReferenceError("the room", [("a", 0.5), ("b", 0.5)]),
        "t-ref4": NewRefusal("two readings"),
        "t-crash1": KeyError("ORFEWER"),
        "t-crash2": IndexError("list index out of range"),
        "t-crash3": ValueError("plain value error from outside the package"),
        "t-crash4": wrapped,
        "t-no1": TranslationError("nothing to do"),
        "t-no2": "F a",
    }
    rep = evaluate(rows, translator=_fake(answers))
    by = {r.id: r for r in rep.records}
    assert [by[i].outcome for i in ("ok", "eq", "wrong", "inv", "inv2")] == ["correct"] * 2 + ["wrong"] * 3
    assert by["eq"].exact is False and by["ok"].exact is True
    assert by["wrong"].inversion is False and by["wrong"].counterexample
    assert by["inv"].inversion is True and by["inv2"].inversion is True
    assert {by[f"ref{k}"].outcome for k in range(1, 5)} == {"refused"}
    assert by["ref4"].error_type == "AmbiguousThingError"
    assert {by[f"crash{k}"].outcome for k in range(1, 5)} == {"crash"}
    assert by["crash1"].error == "KeyError: 'ORFEWER'"
    assert by["crash4"].error_type == "TranslationError<-KeyError"
    assert by["no1"].outcome == "correct" and by["no1"].correct
    assert by["no2"].outcome == "wrong" and by["no2"].inversion is None
    assert rep.count("correct") == 3 and rep.count("wrong") == 4 and rep.count("refused") == 4
    assert len(rep.crashes) == 4 and len(rep.inversions) == 2
    assert rep.answered == 6
    assert rep.wrong_among_answered == pytest.approx(4 / 6)
    assert rep.refusal_rate == pytest.approx(4 / 13)
    assert rep.semantic_accuracy == pytest.approx(3 / 15)
    per = rep.per_construction()
    assert per["passive"]["n"] == 6 and per["passive"]["refused"] == 4 and per["passive"]["inversions"] == 2
    assert per["counting"]["crash"] == 4 and per["refuse"]["semantic_accuracy"] == pytest.approx(0.5)
    assert rep.per_pattern()["refuse"]["n"] == 2 and rep.per_pattern()["ordered"]["n"] == 1
    text = rep.summary()
    for needle in (
        "wrong among answered",
        "polarity inversions",
        "crashes",
        "construction",
        "[crash1]",
        "[inv]",
    ):
        assert needle in text
    d = rep.to_dict()
    json.dumps(d)
    assert d["crashes"] == 4 and d["inversions"] == 2 and d["per_construction"]["counting"]["crash"] == 4
    assert d["wrong_among_answered"] == pytest.approx(4 / 6)


def test_crashes_never_abort_a_run() -> None:
    def boom(text, regions, **kw):
        if text == "b":
            raise RecursionError("deep")
        if text == "c":
            return None
        return _Answer("F g1")

    rows = [{"text": t, "ltl": "F g1", "props": ["g1"]} for t in ("a", "b", "c", "d")]
    rep = evaluate(rows, translator=boom)
    assert [r.outcome for r in rep.records] == ["correct", "crash", "crash", "correct"]
    assert rep.records[1].error == "RecursionError: deep"
    assert rep.records[2].error_type == "TypeError"


def test_unparsable_answer_is_wrong() -> None:
    rep = evaluate([{"text": "x", "ltl": "F g1", "props": ["g1"]}], translator=lambda *a, **k: _Answer("F ("))
    assert rep.records[0].outcome == "wrong" and "does not parse" in rep.records[0].error


def test_map_reference_and_refusal_lines(tmp_path) -> None:
    (tmp_path / "maps").mkdir()
    doc = {
        "regions": [
            {"name": "rosas_bakery", "rect": [0, 0, 1, 1], "description": "Rosa's Bakery (bakery)"},
            {"name": "corvo", "rect": [2, 0, 3, 1], "description": "Corvo Coffee Roasters (coffee shop)"},
        ]
    }
    (tmp_path / "maps" / "town.json").write_text(json.dumps(doc))
    rows = [
        {"id": "m", "text": "go to the bakery", "ltl": "F rosas_bakery", "map": "maps/town.json"},
        {"id": "r", "text": "go to the zoo", "ltl": None, "expect": "refuse", "map": "maps/town.json"},
    ]
    p = tmp_path / "c.jsonl"
    p.write_text("".join(json.dumps(r) + "\n" for r in rows))
    seen = []

    def tr(text, regions, **kw):
        seen.append(regions)
        return _Answer("F rosas_bakery")

    rep = evaluate_file(p, translator=tr)
    assert seen[0] == [
        {"name": "rosas_bakery", "description": "Rosa's Bakery (bakery)"},
        {"name": "corvo", "description": "Corvo Coffee Roasters (coffee shop)"},
    ]
    assert [r.outcome for r in rep.records] == ["correct", "wrong"]
    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps({"text": "x", "ltl": None}) + "\n")
    with pytest.raises(ValueError, match="expect"):
        load_jsonl(bad)
    bad.write_text(json.dumps({"text": "x", "ltl": "F a", "map": "maps/none.json"}) + "\n")
    with pytest.raises(ValueError, match="cannot read"):
        evaluate_file(bad, translator=tr)


def test_challenge_set_with_the_real_translator_never_aborts() -> None:
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "data" / "nl_challenge" / "challenge.jsonl"
    rows = load_jsonl(path)[::25]
    rep = evaluate(rows, base_dir=path.parent, embeddings=False)
    assert rep.total == len(rows)
    assert sum(rep.count(o) for o in ("correct", "wrong", "refused", "crash")) == rep.total
    assert set(rep.per_construction()) == {r["construction"] for r in rows}


def test_an_answer_nested_too_deeply_is_scored_not_raised() -> None:
    deep = "F(" * 3000 + "g1" + ")" * 3000
    rows = [{"text": "x", "ltl": "F g1", "props": ["g1"]}, {"text": "y", "ltl": "F g1", "props": ["g1"]}]
    answers = {"x": deep, "y": "F g1"}
    rep = evaluate(rows, translator=lambda t, r, **k: _Answer(answers[t]))
    assert [r.outcome for r in rep.records] == ["wrong", "correct"]
    assert "does not parse" in rep.records[0].error and "nested more than" in rep.records[0].error
