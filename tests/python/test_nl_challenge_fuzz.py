"""Fuzzing the English translator: phrase sequences and mutated challenge sentences.

Whatever the input, ``translate`` either answers a formula over the map's regions or
raises one of its documented errors: a ``TranslationError`` (every refusal of the
translator is one; see ``ltlplan.nl.errors``) that was not raised from another kind of
exception (``ltlplan.nl.evaluate.classify_error``).
The maps are the challenge set's and an invented town of about a hundred places with
proper names and kinds (``nl_town.py``), with commands over the town built from templates.
The tests run ``LTLPLAN_NL_FUZZ_EXAMPLES`` inputs per strategy (150 by default);
``benchmarks/nl_bench.py --fuzz 50000`` runs the same strategies on 50,000 in all.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from nl_town import PLACES, town

from ltlplan.ltl import parse
from ltlplan.nl.evaluate import classify_error, line_regions, load_jsonl

CHALLENGE = Path(__file__).resolve().parents[1] / "data" / "nl_challenge" / "challenge.jsonl"
ROWS = load_jsonl(CHALLENGE)
REGIONS = [line_regions(r, CHALLENGE.parent) for r in ROWS]
SENTENCES = [r["text"] for r in ROWS]
WORDS = sorted({w for t in SENTENCES for w in re.findall(r"[A-Za-z0-9'éêñï]+|[.,;:!?]", t)})
EXTRA = [
    "at",
    "most",
    "least",
    "0",
    "-1",
    "99",
    "zero",
    "once",
    "twice",
    "times",
    "or",
    "more",
    "less",
    "fewer",
    "first",
    "second",
    "third",
    "last",
    "then",
    "not",
    "never",
    "until",
    "unless",
    "it",
    "there",
    "them",
    "->",
    "&",
    "|",
    "(",
    ")",
    "'",
    '"',
    "",
    " ",
    "\n",
    "\t",
    "é",
    "ß",
    "1st",
    "g0",
]
TOWN = town()
TOWN_SMALL = town(40)
#: Commands over the town: {p}/{q} a proper name, {k}/{j} a kind, {x} any place phrase.
TOWN_TEMPLATES = [
    "Go to the {k}.",
    "Go to {p}, then to the {k}.",
    "Visit {p} and {q}, but never enter the {k}.",
    "Do not go to the {k} until you have visited {p}.",
    "Every visit to {p} must be followed by a visit to the {j}.",
    "Avoid the {k} until you reach {q}.",
    "Keep visiting {p} and the {k}.",
    "Go to the {k} at most twice, and end at {p}.",
    "Once you reach {p}, the {k} must be avoided forever.",
    "Take me to the {x} near {p}.",
    "Stop by {p}, then the {j}, and finally {q}.",
    "If you are in the {k}, do not leave.",
    "Go to {p} or the {k}.",
]
TOWN_WORDS = sorted({w for _r, p, k in PLACES for w in f"{p} {k}".split()})
TOKENS = WORDS + EXTRA + TOWN_WORDS


def _names(regions) -> set[str]:
    return {r if isinstance(r, str) else r["name"] for r in regions}


def check(text: str, regions, embeddings=False) -> str:
    """Translate; return the outcome ("answered" or "refused"); raise on any other outcome."""
    from ltlplan.nl import TranslationError, translate

    try:
        tr = translate(text, regions, embeddings=embeddings)
    except Exception as e:  # the assertion is on the kind of exception
        kind, name = classify_error(e)
        if kind != "refused" or not isinstance(e, TranslationError):
            raise AssertionError(f"{name} on {text!r}: {e}") from e
        return "refused"
    try:
        f = parse(tr.ltl)
    except Exception as e:  # an answer the project cannot read back is a defect too
        raise AssertionError(
            f"the answer to {text!r} does not parse ({type(e).__name__}): {tr.ltl[:200]}"
        ) from e
    assert f.propositions <= _names(regions), (text, tr.ltl)
    return "answered"


@st.composite
def phrase_sequences(draw):
    k = draw(st.integers(0, len(ROWS) - 1))
    toks = draw(st.lists(st.sampled_from(TOKENS), min_size=0, max_size=18))
    return " ".join(toks), REGIONS[k]


def _mutate(text: str, ops: list[tuple[int, int, int]]) -> str:
    words = text.split(" ")
    for op, i, j in ops:
        if not words:
            words = [TOKENS[j % len(TOKENS)]]
        i %= len(words)
        if op == 0:  # delete a word
            del words[i]
        elif op == 1:  # duplicate a word
            words.insert(i, words[i])
        elif op == 2:  # swap two words
            j %= len(words)
            words[i], words[j] = words[j], words[i]
        elif op == 3:  # insert a word from the set's vocabulary
            words.insert(i, TOKENS[j % len(TOKENS)])
        elif op == 4 and words[i]:  # a typo inside a word
            w = words[i]
            p = j % len(w)
            words[i] = w[:p] + w[p + 1 :] if j % 2 else w[:p] + w[p:][::-1][:1] + w[p:]
        elif op == 5:  # cut the sentence
            words = words[: i + 1]
    return " ".join(words)


@st.composite
def mutated_sentences(draw):
    k = draw(st.integers(0, len(ROWS) - 1))
    ops = draw(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 40), st.integers(0, 10**6)), max_size=4))
    return _mutate(SENTENCES[k], ops), REGIONS[k]


@st.composite
def town_commands(draw):
    """A template over the town filled with proper names and kinds (some made up), then mutated."""
    tpl = draw(st.sampled_from(TOWN_TEMPLATES))
    place = st.sampled_from(PLACES)
    p, q = draw(place)[1], draw(place)[1]
    k, j = draw(place)[2], draw(place)[2]
    x = draw(st.sampled_from([p, k, "restaurant", "store", "g7", "bread shop", "place 12", "café", "park"]))
    text = tpl.format(p=p, q=q, k=k, j=j, x=x)
    ops = draw(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 40), st.integers(0, 10**6)), max_size=3))
    regions = draw(st.sampled_from([TOWN, TOWN_SMALL]))
    return _mutate(text, ops), regions


EXAMPLES = int(os.environ.get("LTLPLAN_NL_FUZZ_EXAMPLES", "150"))
FUZZ = settings(
    max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True
)


@FUZZ
@given(phrase_sequences())
def test_phrase_sequences_raise_only_documented_errors(case) -> None:
    check(*case)


@FUZZ
@given(mutated_sentences())
def test_mutated_sentences_raise_only_documented_errors(case) -> None:
    check(*case)


@FUZZ
@given(town_commands())
def test_town_commands_raise_only_documented_errors(case) -> None:
    check(*case)


@FUZZ
@given(st.text(max_size=60), st.integers(0, len(ROWS) - 1))
def test_arbitrary_text_raises_only_documented_errors(text, k) -> None:
    check(text, REGIONS[k])


def test_every_refusal_on_the_challenge_set_is_a_translation_error() -> None:
    from ltlplan.nl import TranslationError, translate

    # the commands the set expects refused, and every 20th other one (nl-eval runs them all)
    picked = [i for i, r in enumerate(ROWS) if r.get("expect") == "refuse" or i % 20 == 0]
    kinds: set[type] = set()
    for text, regions in ((SENTENCES[i], REGIONS[i]) for i in picked):
        try:
            translate(text, regions, embeddings=False)
        except Exception as e:  # the assertion is on the kind of exception
            assert isinstance(e, TranslationError), (type(e).__name__, text, str(e))
            kinds.add(type(e))
    # the set has refusals of each kind, so the check above saw each one
    assert {k.__name__ for k in kinds} >= {"AmbiguousTaskError", "UnknownReferenceError", "TranslationError"}


def test_the_errors_are_one_tree_of_value_errors() -> None:
    import ltlplan.nl as nl
    from ltlplan.nl import errors

    assert issubclass(nl.TranslationError, ValueError)
    for name in errors.__all__:
        cls = getattr(nl, name)
        assert cls is getattr(errors, name) and issubclass(cls, nl.TranslationError), name
    assert issubclass(nl.UnknownReferenceError, nl.GroundingError)
    assert issubclass(nl.AmbiguousReferenceError, nl.GroundingError)
    assert not issubclass(nl.GroundingError, nl.AmbiguousTaskError)


def test_the_checker_tells_crashes_from_refusals(monkeypatch) -> None:
    import ltlplan.nl as nl
    from ltlplan.nl import TranslationError

    def boom(*a, **k):
        raise KeyError("x")

    monkeypatch.setattr(nl, "translate", boom)
    try:
        check("go to g1", ["g1"])
    except AssertionError as e:
        assert "KeyError" in str(e)
    else:
        raise AssertionError("a KeyError must fail the check")

    def refuse(*a, **k):
        raise TranslationError("no task")

    monkeypatch.setattr(nl, "translate", refuse)
    assert check("go to g1", ["g1"]) == "refused"
    assert json.dumps(REGIONS[0])
