"""Grounding: region names, aliases, derived phrases, fuzzy matching, errors."""

from __future__ import annotations

import pytest

import ltlplan
from ltlplan.nl import (
    AmbiguousReferenceError,
    AmbiguousTaskError,
    RegionInfo,
    UnknownReferenceError,
    coerce_regions,
    translate,
)
from ltlplan.nl.grounding import region_index
from ltlplan.nl.logic import equivalent, parse
from ltlplan.nl.normalize import SpellCorrector, damerau_levenshtein, tokenize

NAMES = [
    "g1",
    "g2",
    "landmark_1",
    "landmark_2",
    "landmark_3",
    "first_floor",
    "second_floor",
    "green_room",
    "blue_room",
    "charging_station",
]


def regions_of(text: str, regions=NAMES) -> list[str]:
    idx = region_index(regions)
    return [m.regions[0] for m in idx.find_mentions(tokenize(text))]


@pytest.mark.parametrize(
    ("phrase", "region"),
    [
        ("g1", "g1"),
        ("G1", "g1"),
        ("g 1", "g1"),
        ("goal 1", "g1"),
        ("goal one", "g1"),
        ("landmark three", "landmark_3"),
        ("landmark 3", "landmark_3"),
        ("the third landmark", "landmark_3"),
        ("landmark3", "landmark_3"),
        ("the first floor", "first_floor"),
        ("the 1st floor", "first_floor"),
        ("floor one", "first_floor"),
        ("level 2", "second_floor"),
        ("green room", "green_room"),
        ("the green box", "green_room"),
        ("the large green rectangular room", "green_room"),
        ("the green", "green_room"),
        ("green_room", "green_room"),
        ("the charging station", "charging_station"),
        ("Blue-Room", "blue_room"),
    ],
)
def test_name_variants(phrase: str, region: str) -> None:
    assert regions_of(f"go to {phrase} now") == [region]


def test_shared_head_noun() -> None:
    assert regions_of("go through the green or blue room") == ["green_room", "blue_room"]
    assert regions_of("stay on the first and second floor") == ["first_floor", "second_floor"]


def test_aliases_and_descriptions() -> None:
    regs = [
        {"name": "us", "description": "unsafe zone"},
        {"name": "k1", "aliases": ["the kitchen", "galley"]},
        RegionInfo("dock", "loading dock", ("bay",)),
    ]
    assert regions_of("avoid the unsafe zone us and go to the galley", regs) == ["us", "k1"]
    assert regions_of("go to the unsafe area", regs) == ["us"]
    assert regions_of("visit the bay, then the loading dock", regs) == ["dock", "dock"]


def test_map_regions_are_used(paper_map) -> None:
    infos = coerce_regions(paper_map)
    assert [r.name for r in infos] == paper_map.region_names
    tr = translate("go to goal four but never enter the unsafe zone", paper_map, embeddings=False)
    assert equivalent(tr.formula, parse("F g4 & G !us"))


def test_regionspec_objects_and_dicts() -> None:
    specs = [
        ltlplan.RegionSpec("lab", (0, 0, 1, 1), "robotics laboratory", ("workshop",)),
        {"name": "depot", "description": "storage depot"},
    ]
    tr = translate("go to the workshop then the storage depot", specs, embeddings=False)
    assert equivalent(tr.formula, parse("F(lab & F depot)"))


def test_coerce_regions_errors() -> None:
    with pytest.raises(ValueError, match="no region"):
        coerce_regions([])
    with pytest.raises(ValueError, match="twice"):
        coerce_regions(["a", "a"])
    with pytest.raises(ValueError, match="not a valid proposition"):
        coerce_regions(["Blue Room"])
    with pytest.raises(ValueError, match="name"):
        coerce_regions([{"description": "x"}])
    with pytest.raises(TypeError):
        coerce_regions([3.5])


def test_ambiguous_bare_modifier() -> None:
    regs = ["blue_room", "blue_zone", "red_room"]
    assert regions_of("go to the blue room", regs) == ["blue_room"]
    with pytest.raises(AmbiguousReferenceError) as ei:
        translate("go to the blue", regs, embeddings=False)
    assert {c for c, _ in ei.value.candidates} >= {"blue_room", "blue_zone"}


def test_fuzzy_phrase() -> None:
    tr = translate("go to the chargingstation", NAMES, embeddings=False)
    assert tr.ltl == "F charging_station"
    assert tr.groundings["chargingstation"].method == "fuzzy"


def test_unknown_phrase() -> None:
    with pytest.raises(UnknownReferenceError, match="pink room"):
        translate("avoid the pink room", ["green_room", "blue_room"], embeddings=False)


def test_unknown_origin_is_reported() -> None:
    # every word is used or reported: an origin that names no region is not dropped silently
    with pytest.raises(AmbiguousTaskError) as ei:
        translate("go from the pink room to the green room", ["green_room", "blue_room"], embeddings=False)
    assert "pink" in ei.value.unused and "pink" in str(ei.value)
    tr = translate("go from the blue room to the green room", ["green_room", "blue_room"], embeddings=False)
    assert tr.ltl == "F(blue_room & F green_room)"


def test_tokenize() -> None:
    assert tokenize("Don't go to the 2nd floor, OK?") == [
        "do",
        "not",
        "go",
        "to",
        "the",
        "second",
        "floor",
        ",",
        "ok",
        "?",
    ]
    assert tokenize("do n't") == ["do", "not"]
    assert tokenize("you've reached 1st floor") == ["you", "have", "reached", "first", "floor"]
    assert tokenize("g1->g2 & g3") == ["g1", "then", "g2", "and", "g3"]
    assert tokenize("room12") == ["room", "12"]
    assert tokenize("go to to the the kitchen") == ["go", "to", "the", "kitchen"]


def test_spell_corrector() -> None:
    sc = SpellCorrector(["green", "landmark", "through", "avoid"], known=["the"], priority={"green": 0})
    assert sc.correct("gren") == "green"
    assert sc.correct("landmrak") == "landmark"
    assert sc.correct("thruogh") == "through"
    assert sc.correct("the") is None
    assert sc.correct("xyzzy") is None
    assert damerau_levenshtein("abcd", "abdc") == 1
    assert damerau_levenshtein("kitten", "sitting") == 3


def test_unknown_modifier_of_a_known_place_is_checked_not_dropped() -> None:
    # "the fish shop": "shop" names the bakery's description, but "fish" is not understood;
    # without embeddings nothing vouches for the longer phrase, so the command is refused
    town = [{"name": "bakery", "description": "shop that sells bread and cakes"}, "bank"]
    with pytest.raises(AmbiguousTaskError) as ei:
        translate("go to the fish shop", town, embeddings=False)
    assert "fish" in ei.value.unused
    assert translate("go to the shop", town, embeddings=False).ltl == "F bakery"


TOWN = [
    {"name": "rosas_bakery", "description": "Rosa's Bakery (bakery)"},
    {"name": "marlow", "description": "Marlow Grand Hotel (hotel)"},
    {"name": "juniper_hotel", "description": "Hotel Juniper (hotel)"},
    {"name": "plover_florist", "description": "Plover Florist (florist)"},
    {"name": "harbour_police", "description": "Harbour Police Station (police station)"},
    {"name": "harbour_station", "description": "Harbour Road Station (train station)"},
]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Take me to the bakery.", "F rosas_bakery"),  # the kind
        ("Marlow Grand Hotel is off limits.", "G !marlow"),  # the full proper name
        ("go to Marlow Grand, then to the florist", "F(marlow & F plover_florist)"),  # without "Hotel"
        ("Stop by Plover.", "F plover_florist"),  # a distinctive first word
        ("visit Harbour Police Station", "F harbour_police"),
    ],
)
def test_named_places_and_kinds(text: str, expected: str) -> None:
    assert equivalent(translate(text, TOWN, embeddings=False).formula, parse(expected))


@pytest.mark.parametrize("text", ["Go to the hotel.", "never enter the hotel"])
def test_a_kind_or_name_shared_by_several_places_is_refused(text: str) -> None:
    with pytest.raises(AmbiguousReferenceError) as ei:
        translate(text, TOWN, embeddings=False)
    assert len(ei.value.candidates) >= 2


def test_a_negating_modifier_never_joins_a_place_phrase() -> None:
    # "the non yellow room" is not the yellow room, however close the strings are
    with pytest.raises(AmbiguousTaskError) as ei:
        translate(
            "enter the green room via the non yellow room", ["green_room", "yellow_room"], embeddings=False
        )
    assert "non" in ei.value.unused
