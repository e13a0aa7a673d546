"""Grounding among many places: a town of about a hundred invented places, each "Proper
Name (kind)" (tests/python/nl_town.py).  Kinds match descriptions, proper names match with
and without their generic words and with typos, a kind several places share goes back to
the user with the candidates, and a name that looks like an identifier ("g7") but is not
on the map is refused, never mapped to the nearest region."""

from __future__ import annotations

from collections import Counter

import pytest
from nl_town import PLACES, town, town_map

import ltlplan
from ltlplan.nl import (
    AmbiguousReferenceError,
    AmbiguousTaskError,
    TranslationError,
    UnknownReferenceError,
    translate,
)
from ltlplan.nl.embeddings import EmbeddingGrounder
from ltlplan.nl.grounding import coerce_regions, phrase_numbers, region_index
from ltlplan.nl.logic import equivalent, parse
from ltlplan.nl.normalize import tokenize

TOWN = town()
KIND_COUNT = Counter(k for _r, _p, k in PLACES)
UNIQUE_KINDS = [(r, k) for r, _p, k in PLACES if KIND_COUNT[k] == 1]
SHARED_KINDS = sorted({k for _r, _p, k in PLACES if KIND_COUNT[k] > 1})


def ltl(text: str, regions=TOWN, **kw) -> str:
    return translate(text, regions, embeddings=kw.pop("embeddings", False), **kw).ltl


def test_the_town_is_large_and_valid() -> None:
    assert 60 <= len(TOWN) <= 120
    assert len({r["name"] for r in TOWN}) == len(TOWN)
    m = ltlplan.Map.from_dict(town_map())
    assert sorted(m.region_names) == sorted(r["name"] for r in TOWN)
    assert len(SHARED_KINDS) >= 4 and len(UNIQUE_KINDS) >= 60


@pytest.mark.parametrize(("region", "kind"), UNIQUE_KINDS)
def test_a_kind_only_one_place_has_names_it(region: str, kind: str) -> None:
    tr = translate(f"Go to the {kind}.", TOWN, embeddings=False)
    assert tr.ltl == f"F {region}"
    assert tr.groundings[kind].method == "kind"


@pytest.mark.parametrize("kind", SHARED_KINDS)
def test_a_kind_several_places_share_goes_to_the_user(kind: str) -> None:
    with pytest.raises(AmbiguousReferenceError) as ei:
        translate(f"Avoid the {kind}.", TOWN, embeddings=False)
    expected = {r for r, _p, k in PLACES if k == kind}
    assert {c for c, _s in ei.value.candidates} == expected


@pytest.mark.parametrize(("region", "proper"), [(r, p) for r, p, _k in PLACES])
def test_every_proper_name_as_written(region: str, proper: str) -> None:
    assert ltl(f"Go to {proper}.") == f"F {region}"


@pytest.mark.parametrize(
    ("text", "region"),
    [
        ("Go to Andaz.", "andaz"),  # without "5th Avenue"
        ("Go to the Andaz hotel.", "andaz"),  # the name and its (shared) kind
        ("Go to the hotel Andaz.", "andaz"),
        ("Head to Marlow Grand.", "marlow_grand"),  # without the generic "Hotel"
        ("Go to Juniper.", "juniper_inn"),  # "Hotel Juniper" without the leading "Hotel"
        ("Go to Paper Moon.", "paper_moon_books"),  # a leading part of the name
        ("Go to Audrey Bakery.", "audrey_bakery"),
        ("Visit Audrey Bakery and Cafe.", "audrey_bakery"),
        ("Go to the Orrin Museum.", "orrin_museum"),
        ("Go to Kestrel.", "kestrel_university"),
        ("Head to Lindqvist.", "lindqvist_station"),
        ("Go to Saint Brannock.", "saint_brannock"),
    ],
)
def test_proper_names_without_their_generic_words(text: str, region: str) -> None:
    assert ltl(text) == f"F {region}"


@pytest.mark.parametrize(
    ("text", "region"),
    [
        ("Go to Andaz 5th Avenu.", "andaz"),
        ("Go to Marlo Grand Hotel.", "marlow_grand"),
        ("Go to Trattoria Vseta.", "trattoria_vesta"),
        ("Go to Precint Nine.", "precinct_nine"),
        ("Go to Fenwik Park.", "fenwick_park"),
        ("Go to Kestral University.", "kestrel_university"),
        ("Go to the Gilded Stgae.", "the_gilded_stage"),
        ("Go to the chinese resturant.", "golden_lotus"),
        ("Go to the clothng store.", "threadline"),
    ],
)
def test_proper_names_and_kinds_with_typos(text: str, region: str) -> None:
    assert ltl(text) == f"F {region}"


def test_the_head_of_a_kind_several_places_share_is_ambiguous() -> None:
    restaurants = {r for r, _p, k in PLACES if k.endswith("restaurant")}
    with pytest.raises(AmbiguousReferenceError) as ei:
        translate("Go to the restaurant.", TOWN, embeddings=False)
    assert {c for c, _s in ei.value.candidates} == restaurants
    # ... and a place word ending a name counts: the flea market and Harrow Fresh Market
    with pytest.raises(AmbiguousReferenceError) as ei:
        translate("Go to the market.", TOWN, embeddings=False)
    assert {c for c, _s in ei.value.candidates} == {"greyfriars_market", "harrow_market"}
    # with one restaurant on the map, "the restaurant" is that one
    small = town(10)
    assert sum(k.endswith("restaurant") for _r, _p, k in PLACES[:10]) > 1
    one = [r for r in small if not r["description"].endswith("restaurant)")] + [
        {"name": "baan_siam", "description": "Baan Siam (thai restaurant)"}
    ]
    assert ltl("Go to the restaurant.", one) == "F baan_siam"


def test_a_first_word_two_places_share_is_ambiguous() -> None:
    with pytest.raises(AmbiguousReferenceError) as ei:
        translate("Visit Tarrow.", TOWN, embeddings=False)
    assert {c for c, _s in ei.value.candidates} == {"town_hall", "tarrow_courthouse"}
    assert ltl("Visit Tarrow Town Hall.") == "F town_hall"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "Go to the Chinese restaurant, then to Andaz, and never enter the gas station.",
            "F(golden_lotus & F andaz) & G !sunpeak_fuel",
        ),
        (
            "Visit the clothing store and the shoe store, but avoid Fenwick Park.",
            "F threadline & F stride_shoes & G !fenwick_park",
        ),
        (
            "Do not go to the bakery until you have visited the bank.",
            "(!audrey_bakery U first_tidewater_bank) & F audrey_bakery",
        ),
        ("Keep visiting the pharmacy and the post office.", "G F cedar_pharmacy & G F elm_post_office"),
        ("Go to Paper Moon Books, then the Thai restaurant.", "F(paper_moon_books & F baan_siam)"),
    ],
)
def test_commands_over_the_town(text: str, expected: str) -> None:
    assert equivalent(translate(text, TOWN, embeddings=False).formula, parse(expected))


def test_an_unknown_kind_is_reported_with_candidates() -> None:
    with pytest.raises(UnknownReferenceError) as ei:
        translate("Go to the airport.", TOWN, embeddings=False)
    assert ei.value.phrase == "airport"


# -- identifiers ----------------------------------------------------------------------------


def test_phrase_numbers() -> None:
    assert phrase_numbers(["g7"]) == ({7}, [("g", 7)])
    assert phrase_numbers(["room", "12"]) == ({12}, [])
    assert phrase_numbers(["the", "green", "one"]) == (set(), [])
    assert phrase_numbers(["landmark", "three"]) == ({3}, [])


def _compatible_oracle(phrase: str, regions) -> set[str] | None:
    """Which regions a phrase with numbers may mean, by brute force over the region's own
    words (name, aliases, description, tokenised): every number of the phrase among the
    region's numbers and, for an identifier ``g7``, an identifier of the region with the
    same number whose word starts with (or is spelled out by) the letters."""
    from ltlplan.nl.grounding import ABBREVIATIONS
    from ltlplan.nl.lexicon import NUMBER_WORDS, ORDINAL_WORDS

    def value(w: str) -> int | None:
        return int(w) if w.isdigit() else NUMBER_WORDS.get(w)

    toks = phrase.split()
    want = {int(t) for t in toks if t.isdigit()} | {
        NUMBER_WORDS[t] for t in toks if t in NUMBER_WORDS and t != "one"
    }
    ids = []
    for t in toks:
        letters = t.rstrip("0123456789")
        if letters and letters != t and letters.isalpha():
            want.add(int(t[len(letters) :]))
            ids.append((letters, int(t[len(letters) :])))
    if not want:
        return None
    out = set()
    for r in coerce_regions(regions):
        have = set()
        idents = set()
        for text in (r.name, r.description, *r.aliases):
            words = tokenize(text)
            for i, w in enumerate(words):
                head = w.rstrip("0123456789")
                if value(w) is not None:
                    have.add(value(w))
                    if i > 0 and words[i - 1].isalpha():
                        idents.add((words[i - 1], value(w)))
                elif w in ORDINAL_WORDS:
                    have.add(ORDINAL_WORDS[w])
                elif head != w and head.isalpha():
                    have.add(int(w[len(head) :]))
                    idents.add((head, int(w[len(head) :])))
        if want <= have and all(
            any(m == n and (w.startswith(p) or w in ABBREVIATIONS.get(p, ())) for w, m in idents)
            for p, n in ids
        ):
            out.add(r.name)
    return out


MAPS_WITH_NUMBERS = [
    ["g1", "g2", "g3"],
    ["room_1", "room_2", "kitchen"],
    ["landmark_1", "landmark_2", "landmark_12"],
    [{"name": "bay", "description": "loading bay 4"}, {"name": "dock", "aliases": ["dock seven"]}],
    town(25),
    # a number and an initial found apart are no identifier: "g7" is not seven_oaks_golf
    ["seven_oaks_golf", "three_gables", {"name": "gate_house", "description": "building 7"}],
    ["gate_seven", "goal7", {"name": "lobby", "aliases": ["r 12"]}, "room_3_annex"],
]


@pytest.mark.parametrize("regions", MAPS_WITH_NUMBERS)
@pytest.mark.parametrize(
    "phrase",
    [
        "g7",
        "g1",
        "g12",
        "g3",
        "b7",
        "r3",
        "r12",
        "o7",
        "goal 2",
        "room 3",
        "room 2",
        "landmark 12",
        "bay 4",
        "dock 7",
        "wp7",
        "engine house 4",
        "the green one",
        "kitchen",
    ],
)
def test_compatible_regions_match_a_brute_force_oracle(regions, phrase: str) -> None:
    idx = region_index(regions)
    got = idx.compatible(tokenize(phrase))
    assert got == _compatible_oracle(" ".join(tokenize(phrase)), regions)


@pytest.mark.parametrize(
    ("regions", "phrase", "want"),
    [
        # a spelled-out number and a word with the initial, apart: never an identifier
        (["seven_oaks_golf", "g1"], "g7", set()),
        (["seven_oaks_golf"], "o7", set()),
        (["three_gables", "g1"], "g3", set()),
        ([{"name": "gate_house", "description": "building 7"}], "g7", set()),
        ([{"name": "gate_house", "description": "building 7"}], "b7", {"gate_house"}),
        (["golf_course", "hole_7"], "g7", set()),
        # identifier-like names: the token itself, or the number right after the word
        (["seven_oaks_golf", "g7"], "g7", {"g7"}),
        (["goal_7", "goal_seven_b"], "g7", {"goal_7", "goal_seven_b"}),
        (["room_12", "twelve_rooms"], "r12", {"room_12"}),
        ([{"name": "dock", "aliases": ["wp 4"]}, "waypoint_4"], "wp4", {"dock", "waypoint_4"}),
    ],
)
def test_an_identifier_matches_only_identifier_like_names(regions, phrase: str, want: set[str]) -> None:
    idx = region_index(regions)
    assert idx.compatible(phrase) == want
    assert _compatible_oracle(phrase, regions) == want


def test_an_identifier_is_not_grounded_to_a_number_word_and_an_initial() -> None:
    regions = ["seven_oaks_golf", "g1", "g2"]
    with pytest.raises(TranslationError):  # the unknown g7, not the golf course
        translate("Go to g7.", regions, embeddings=False)
    assert translate("Go to the seven oaks golf.", regions, embeddings=False).ltl == "F seven_oaks_golf"
    assert translate("Go to g2.", ["seven_oaks_golf", "g2"], embeddings=False).ltl == "F g2"


class TrigramModel:
    """A deterministic stand-in for a sentence encoder: bags of character trigrams,
    hashed into 256 dimensions.  Similar strings get similar vectors."""

    def __init__(self) -> None:
        self.calls: list[list[str]] = []

    def encode(self, texts):
        import zlib

        import numpy as np

        self.calls.append(list(texts))
        out = np.zeros((len(texts), 256))
        for i, t in enumerate(texts):
            t = f"  {t.lower()} "
            for k in range(len(t) - 2):
                out[i, zlib.crc32(t[k : k + 3].encode()) % 256] += 1.0
        return out


@pytest.mark.parametrize("text", ["Visit g7.", "go to r3", "go to g12", "go to wp7", "go to goal 9"])
def test_an_unknown_identifier_is_refused_even_when_an_embedding_is_close(text: str) -> None:
    # the trigram model puts "the g7" next to "g1"/"g3"; the numbers rule refuses it
    grounder = EmbeddingGrounder(TrigramModel(), threshold=0.0, margin=0.0)
    ranked = grounder.rank("g7", coerce_regions(["g1", "g2", "g3"]))
    assert ranked == []
    # refused: unknown place, or no place at all ("goal 9" is no phrase of this map)
    with pytest.raises(TranslationError) as ei:
        translate(text, ["g1", "g2", "g3"], embeddings=grounder)
    assert not isinstance(ei.value, AmbiguousReferenceError)
    if isinstance(ei.value, UnknownReferenceError):
        assert ei.value.candidates == [] or all(c in ("g1", "g2", "g3") for c, _s in ei.value.candidates)


def test_an_identifier_on_the_map_is_still_ranked() -> None:
    grounder = EmbeddingGrounder(TrigramModel(), threshold=0.0, margin=0.0)
    regs = coerce_regions(["g1", "g2", "room_7", "room_8"])
    ranked = grounder.rank("the room number 7", regs)
    assert [r for r, _s in ranked] == ["room_7"]
    assert [r for r, _s in grounder.rank("the lobby", regs)] != []


@pytest.mark.parametrize("embeddings", [False, "fake"])
def test_an_unknown_identifier_with_a_fuzzy_twin_is_refused(embeddings) -> None:
    # "goal 7" and "goal 1" are 83% alike as strings; the fuzzy matcher must not take it
    emb = EmbeddingGrounder(TrigramModel(), threshold=0.0, margin=0.0) if embeddings else False
    idx = region_index(["g1"])
    assert idx.fuzzy("goal 7") == []
    assert idx.fuzzy("goal 1")[0][0] == "g1"
    with pytest.raises((UnknownReferenceError, AmbiguousTaskError)):
        translate("go to g7", ["g1"], embeddings=emb)


def _fuzzy_oracle(idx, phrase: str) -> list[tuple[str, float]]:
    """The full difflib ranking, every form of every region compared."""
    import difflib

    allowed = idx.compatible(phrase)
    scores: dict[str, float] = {}
    for region, forms in idx.display.items():
        if allowed is not None and region not in allowed:
            continue
        for f in forms:
            s = difflib.SequenceMatcher(None, phrase, f).ratio()
            if s > scores.get(region, 0.0):
                scores[region] = s
    return sorted(scores.items(), key=lambda kv: (-kv[1], kv[0]))


@pytest.mark.parametrize("n", [3, 25, None])
def test_fuzzy_ranking_with_bounds_equals_the_full_comparison(n) -> None:
    regions = town(n) if n != 3 else ["g1", "g2", "green_room"]
    idx = region_index(regions)
    phrases = [
        "bookshop",
        "sushi place",
        "marlo grand",
        "the gren room",
        "g7",
        "trattoria vsta",
        "precint",
        "andaz hotel",
        "kestral",
        "zzz",
        "a",
        "fenwik park",
        "post ofice",
        "room 3",
        "goal 1",
    ]
    for phrase in phrases:
        full = _fuzzy_oracle(idx, phrase)
        assert idx.fuzzy(phrase) == full[:5], phrase
        assert idx.fuzzy(phrase, top=None) == full, phrase
        assert idx.fuzzy(phrase, top=2) == full[:2], phrase


def test_fuzzy_ranking_without_the_fast_bound_is_the_same(monkeypatch) -> None:
    import ltlplan.nl.grounding as g

    idx = region_index(town(40))
    phrases = ["bookshop", "marlo grand", "trattoria vsta", "zzz", "fenwik park", "post ofice"]
    fast = {p: idx.fuzzy(p) for p in phrases}
    monkeypatch.setattr(g, "_indel_similarity", None)
    idx._fuzzy_cache.clear()
    for p in phrases:
        assert idx.fuzzy(p) == fast[p] == _fuzzy_oracle(idx, p)[:5], p
    idx._fuzzy_cache.clear()
