"""Text normalisation never changes meaning: accents folded, contractions only where the
word is not English as written, spelling corrected only for non-words and never out of or
into a polarity-bearing word (except the swapped/doubled-letter typos of one)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from ltlplan.nl import normalize
from ltlplan.nl.grounding import region_index
from ltlplan.nl.normalize import (
    POLARITY_WORDS,
    CombinedSpeller,
    SpellCorrector,
    english_words,
    fold_accents,
    tokenize,
)

spellchecker = pytest.importorskip("spellchecker")

CHALLENGE = Path(__file__).resolve().parents[1] / "data" / "nl_challenge"


def _top_words(n: int) -> list[str]:
    freq = spellchecker.SpellChecker(language="en").word_frequency.dictionary
    return sorted(freq, key=lambda w: (-freq[w], w))[:n]


def _map_regions(name: str) -> list[dict]:
    doc = json.loads((CHALLENGE / "maps" / f"{name}.json").read_text())
    return [{"name": r["name"], "description": r["description"]} for r in doc["regions"]]


MAPS = [
    ["g1", "g2", "g3", "g4"],
    ["kitchen", "office", "lab", "hall", "lobby", "work_area", "reach_zone", "exclusion_zone"],
    ["aisle_1", "aisle_2", "loading_dock", "cold_storage"],
    _map_regions("harbour_city"),
    _map_regions("campus"),
]


@pytest.fixture(scope="module")
def spellers() -> list:
    return [region_index(m).speller for m in MAPS]


def test_no_common_english_word_is_rewritten(spellers) -> None:
    top = _top_words(1000)
    assert len(top) == 1000 and "the" in top and "york" not in top[:10]
    for w in top:
        toks = tokenize(w)
        if "'" in w:  # contractions are expanded, and only they
            assert all("'" not in t for t in toks) and 1 <= len(toks) <= 3, (w, toks)
            assert w.startswith(toks[0]) or w in ("won't", "ain't"), (w, toks)
            continue
        assert toks == [w], (w, toks)
        for sp in spellers:
            assert sp.correct(w) is None, (w, sp.correct(w))


@pytest.mark.parametrize(
    "word", ["york", "including", "excluding", "wherever", "whenever", "beach", "reach", "work"]
)
def test_words_from_the_report_stay(spellers, word) -> None:
    for sp in spellers:
        assert sp.correct(word) is None


def test_including_is_kept_in_a_command(spellers) -> None:
    toks = tokenize("Visit g1 and g2, including g3.")
    assert spellers[0].correct_tokens(toks) == (toks, [])
    assert "including" in toks


@pytest.mark.parametrize(
    ("typo", "fixed"),
    [
        ("vist", "visit"),
        ("reahc", "reach"),
        ("patorl", "patrol"),
        ("remian", "remain"),
        ("kitchn", "kitchen"),
        ("ofice", "office"),
        ("avodi", "avoid"),  # swapped letters of a polarity word: no other reading
        ("aviod", "avoid"),
        ("nevre", "never"),
        ("utnil", "until"),
        ("excpet", "except"),
        ("wihtout", "without"),
    ],
)
def test_real_typos_are_fixed(spellers, typo, fixed) -> None:
    assert typo not in english_words()
    assert spellers[1].correct(typo) == fixed


@pytest.mark.parametrize("typo", ["nver", "nevr", "avod", "exept", "unles", "wihout"])
def test_other_typos_of_polarity_words_are_left_for_the_parser_to_report(spellers, typo) -> None:
    # a dropped or changed letter of a polarity word could be another word ("nver" is one
    # letter from "over" too): never guess, leave it
    assert typo not in english_words()
    for sp in spellers:
        assert sp.correct(typo) is None


def test_polarity_words_are_never_corrected_into_each_other(spellers) -> None:
    for w in POLARITY_WORDS:
        for sp in spellers:
            assert sp.correct(w) is None


def test_region_words_win_ties() -> None:
    region = SpellCorrector(["beech"])
    keywords = SpellCorrector(["bench"])
    assert "beich" not in english_words()
    assert CombinedSpeller(region, keywords).correct("beich") == "beech"
    assert CombinedSpeller(keywords, region).correct("beich") == "bench"


def test_accents_are_folded_not_deleted() -> None:
    assert tokenize("Go to the café") == ["go", "to", "the", "cafe"]
    assert tokenize("Visit the Crêperie, then the résidence") == [
        "visit",
        "the",
        "creperie",
        ",",
        "then",
        "the",
        "residence",
    ]
    assert fold_accents("Señora Straße Ørsted Æbeltoft naïve") == "senora strasse orsted aebeltoft naive"
    assert tokenize("Ｇ１ then g２") == ["g1", "then", "g2"]  # full-width forms


def test_contractions_only_where_the_word_is_not_english() -> None:
    assert tokenize("were you there") == ["were", "you", "there"]
    assert tokenize("weren't") == ["were", "not"]
    assert tokenize("we're going") == ["we", "are", "going"]
    assert tokenize("youre there") == ["you", "are", "there"]
    assert tokenize("don't go") == ["do", "not", "go"]


def test_no_corpus_artefacts() -> None:
    # digits spelt as words before an ordinal suffix are not English: left as written
    assert tokenize("onest floor") == ["onest", "floor"]
    assert tokenize("twond floor") == ["twond", "floor"]
    assert tokenize("1st floor") == ["first", "floor"]
    # "though" is a word: not rewritten to "through"
    assert tokenize("go though the hall") == ["go", "though", "the", "hall"]


def test_without_the_word_list_nothing_is_corrected(monkeypatch) -> None:
    english_words.cache_clear()
    monkeypatch.setitem(sys.modules, "spellchecker", None)
    try:
        with pytest.warns(RuntimeWarning, match="pyspellchecker"):
            assert english_words() == frozenset()
        sp = SpellCorrector(["visit", "work"])
        assert sp.correct("vist") is None and sp.correct("york") is None
    finally:
        monkeypatch.delitem(sys.modules, "spellchecker")
        english_words.cache_clear()
    assert "york" in english_words()
    assert normalize.SpellCorrector(["visit"]).correct("vist") == "visit"
