"""The offline rule translator on sentences written for these tests (every pattern of
issue 8, with paraphrases, typos, filler words and punctuation), checked by LTLf
equivalence."""

from __future__ import annotations

import pytest

from ltlplan.nl import (
    AmbiguousReferenceError,
    AmbiguousTaskError,
    TranslationError,
    UnknownReferenceError,
    translate,
)
from ltlplan.nl.logic import equivalent, parse

REGIONS = [
    "g1",
    "g2",
    "g3",
    "g4",
    {"name": "us", "description": "unsafe zone"},
    "kitchen",
    "office",
    "hall",
    "charging_station",
    "landmark_1",
    "landmark_2",
    "landmark_3",
    "first_floor",
    "second_floor",
    "blue_room",
    "green_room",
    "red_room",
]

PATTERN_CASES = [
    ("Go to the kitchen.", "F kitchen"),
    ("please head over to the office", "F office"),
    ("Robot, make your way to landmark 2!", "F landmark_2"),
    ("reach goal 3", "F g3"),
    ("Visit G1", "F g1"),
    ("the robot should eventually visit the charging station", "F charging_station"),
    ("navigate to landmark three", "F landmark_3"),
    ("Kitchen.", "F kitchen"),
    ("go to g1 then g2", "F(g1 & F g2)"),
    ("Go to the kitchen, after that go to the office.", "F(kitchen & F office)"),
    ("First visit g2, then g3, and finally g1.", "F(g2 & F(g3 & F g1))"),
    ("visit the hall before the office", "F(hall & F office)"),
    ("Once you've been to the kitchen, head to the hall.", "F(kitchen & F hall)"),
    ("go to g4 after visiting g2", "F(g2 & F g4)"),
    ("Go to g1. Then go to g2. Finally go to g3.", "F(g1 & F(g2 & F g3))"),
    ("visit g1, g2 and g3 in that order", "F(g1 & F(g2 & F g3))"),
    ("get to the office via the hall", "F(hall & F office)"),
    ("pass through the hall on the way to the kitchen", "F(hall & F kitchen)"),
    ("travel through g2 to reach g3", "F(g2 & F g3)"),
    ("go from the kitchen to the office and then to the hall", "F(kitchen & F(office & F hall))"),
    ("do not visit g2 before g1", "(!g2 U g1) & F g2"),
    ("don't enter the office before you have been to the kitchen", "(!office U kitchen) & F office"),
    ("never go to g3 before reaching g2", "(!g3 U g2) & F g3"),
    ("go to g1 or g2", "F(g1 | g2)"),
    ("visit either the kitchen or the office", "F(kitchen | office)"),
    ("go to one of g1, g2 and g3", "F(g1 | g2 | g3)"),
    ("visit g1, g2 and g3 in any order", "F g1 & F g2 & F g3"),
    ("visit the kitchen and the office", "F kitchen & F office"),
    ("make sure to visit all of g1, g2, g3 and g4", "F g1 & F g2 & F g3 & F g4"),
    ("never enter the unsafe zone", "G !us"),
    ("avoid g3", "G !g3"),
    ("stay away from the kitchen", "G !kitchen"),
    ("do not go through the hall at any time", "G !hall"),
    ("keep out of the red room", "G !red_room"),
    ("don't ever visit us", "G !us"),
    ("go to g2 without passing g1", "F g2 & G !g1"),
    ("reach the office while avoiding the kitchen", "F office & G !kitchen"),
    ("go to g4 but stay away from us", "F g4 & G !us"),
    ("Avoid the hall and get to the charging station", "F charging_station & G !hall"),
    ("go to the office, never entering the kitchen", "F office & G !kitchen"),
    ("avoid g1 until you reach g2", "!g1 U g2"),
    ("stay out of the kitchen until you have visited the office", "!kitchen U office"),
    ("go to g2. if you reached g2 you may go to g1", "F g2"),
    ("don't go into the hall till you get to landmark 1", "(!hall U landmark_1) & F hall"),
    ("stay on the first floor and go to landmark 1", "F landmark_1 & G first_floor"),
    ("remain in the blue room while you go to landmark 2", "F landmark_2 & G blue_room"),
    ("go to landmark 3 without leaving the second floor", "F landmark_3 & G second_floor"),
    ("always stay in the hall", "G hall"),
    ("stay in the hall until you reach the kitchen", "hall U kitchen"),
    ("remain on the first floor until you get to landmark two", "first_floor U landmark_2"),
    ("go to the kitchen and stay there", "F G kitchen"),
    ("reach g3 and remain there forever", "F G g3"),
    ("eventually stay in the office forever", "F G office"),
    ("go to g2 and never leave it", "F G g2"),
    ("keep visiting g1 and g2", "G F g1 & G F g2"),
    ("patrol the kitchen and the office", "G F kitchen & G F office"),
    ("visit g3 infinitely often", "G F g3"),
    ("repeatedly go to the hall", "G F hall"),
    ("whenever you visit g1, go to g2 afterwards", "G(g1 -> F g2)"),
    ("every time you enter the kitchen, visit the office later", "G(kitchen -> F office)"),
    (
        "if you go to the hall, you must go to the charging station afterwards",
        "G(hall -> F charging_station)",
    ),
    ("whenever you reach g1, go to g2 immediately", "G(g1 -> X g2)"),
    ("each time you enter the kitchen, move to the hall at the next step", "G(kitchen -> X hall)"),
    ("after g1, never g2", "G(g1 -> G !g2)"),
    ("once you have visited the kitchen, never enter the office", "G(kitchen -> G !office)"),
    ("after reaching g3 avoid us", "G(g3 -> G !us)"),
    ("never go to the hall after you have been to the office", "G(office -> G !hall)"),
    ("visit g1 at least twice", "F(g1 & F(!g1 & F g1))"),
    ("go to the kitchen at most once", "!F(kitchen & F(!kitchen & F kitchen))"),
    (
        "visit the office exactly 2 times",
        "F(office & F(!office & F office)) & !F(office & F(!office & F(office & F(!office & F office))))",
    ),
    ("enter g2 no more than 2 times", "!F(g2 & F(!g2 & F(g2 & F(!g2 & F g2))))"),
    ("visit g3 at least 3 times", "F(g3 & F(!g3 & F(g3 & F(!g3 & F g3))))"),
    ("Go to g1 or g2 first, then to g3, and finally to g4.", "F((g1 | g2) & F(g3 & F g4))"),
    (
        "Visit g1, g2, g3 and g4 in this order, and once you have reached g1 never enter the unsafe zone us.",
        "F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)",
    ),
    ("go to g1, then g2, avoiding us", "F(g1 & F g2) & G !us"),
    ("visit the kitchen then the office, but never go through the hall", "F(kitchen & F office) & G !hall"),
    (
        "stay on the second floor, visit landmark 1 and then landmark 2",
        "F(landmark_1 & F landmark_2) & G second_floor",
    ),
    ("avoid us until you reach g1, then go to g2", "(!us U g1) & F(g1 & F g2)"),
    ("GO TO THE KITCHEN!!!", "F kitchen"),
    ("pls go to teh kitchn and then the ofice", "F(kitchen & F office)"),
    ("um, could you, like, go to g1... and then g2?", "F(g1 & F g2)"),
    ("navigte to landmrk 2 whilst avoiding the hall", "F landmark_2 & G !hall"),
    ("go to the kitchen ; then , the office", "F(kitchen & F office)"),
    ("Go To G1 , Then G2", "F(g1 & F g2)"),
]

MORE_CASES = [
    ("Make sure you never set foot in the kitchen.", "G !kitchen"),
    ("Go to g1, but only after you have visited g2", "(!g1 U g2) & F(g2 & F g1)"),
    ("Visit g1 and g2, then g3", "F(g1 & F g3) & F(g2 & F g3)"),
    ("Start at the kitchen, then go to the office", "F(kitchen & F office)"),
    ("The robot must visit g1 before g2 and g3", "F(g1 & F g2 & F g3)"),
    ("Go to the office and then return to the kitchen", "F(office & F kitchen)"),
    ("Go to g2 and wait there", "F G g2"),
    ("Head to g1; avoid us at all times.", "F g1 & G !us"),
    ("Do not go to the kitchen.", "G !kitchen"),
    ("Go anywhere but the kitchen", "G !kitchen"),
    ("Only enter the office after visiting the kitchen", "(!office U kitchen) & F(kitchen & F office)"),
    ("Go to the kitchen twice", "F(kitchen & F(!kitchen & F kitchen))"),
    ("Visit g1 exactly once", "F g1 & !F(g1 & F(!g1 & F g1))"),
    ("Go to g1 and come back to the charging station", "F(g1 & F charging_station)"),
    ("Return to the charging station whenever you visit the kitchen", "G(kitchen -> F charging_station)"),
    ("Whenever g1 is visited, g2 must be visited afterwards", "G(g1 -> F g2)"),
    ("Never visit g1 and g2", "G !g1 & G !g2"),
    ("Do not visit either g1 or g2", "G !g1 & G !g2"),
    ("Visit neither g1 nor g2", "G !g1 & G !g2"),
    ("Go to g1 without ever entering us", "F g1 & G !us"),
    ("Eventually reach the kitchen and stay there forever while avoiding us", "F G kitchen & G !us"),
    ("Keep patrolling between g1 and g2 while never going through us", "G F g1 & G F g2 & G !us"),
    (
        "visit the kitchen, the office and the hall, in any order, then return to the charging station",
        "F(kitchen & F charging_station) & F(office & F charging_station) & F(hall & F charging_station)",
    ),
    ("After visiting g1, visit g2, and after visiting g2, visit g3", "F(g1 & F(g2 & F g3))"),
    ("Go to landmark one. Go to landmark two.", "F(landmark_1 & F landmark_2)"),
    ("go to the green room and the red room in order", "F(green_room & F red_room)"),
    ("Reach g2 but do not pass through g1 on the way", "F g2 & G !g1"),
    ("go to g4 while staying away from g1 and g2", "F g4 & G !g1 & G !g2"),
    ("It is forbidden to enter the kitchen", "G !kitchen"),
    ("Stay inside the office until g1 has been reached", "office U g1"),
    ("keep away from the hall until reaching the kitchen", "!hall U kitchen"),
    ("Go through the kitchen, the hall and the office, in that order.", "F(kitchen & F(hall & F office))"),
    ("go to g1 and then go to g2 and then go to g3", "F(g1 & F(g2 & F g3))"),
    ("first the kitchen then the office", "F(kitchen & F office)"),
    ("kitchen then office", "F(kitchen & F office)"),
    ("I want the robot to go to the kitchen", "F kitchen"),
    ("Visit g1 and g2 but not g3", "F g1 & F g2 & G !g3"),
    ("go to the office; on the way, avoid the kitchen", "F office & G !kitchen"),
    ("go to the office, and make sure you never pass through the kitchen", "F office & G !kitchen"),
    ("move to g2 as soon as you have visited g1", "F(g1 & F g2)"),
    ("Go to g1 while never leaving the first floor", "F g1 & G first_floor"),
    ("Do not leave the first floor", "G first_floor"),
    ("Never exit the blue room", "G blue_room"),
    ("Patrol g1, g2 and g3 forever", "G F g1 & G F g2 & G F g3"),
    ("Keep going back and forth between the kitchen and the office", "G F kitchen & G F office"),
    ("Go to g2 immediately after g1", "F(g1 & X g2)"),
    ("whenever you are in the kitchen, you must be in the hall in the next step", "G(kitchen -> X hall)"),
    ("if you ever visit g1, visit g2 right away", "G(g1 -> X g2)"),
    ("visit g1 then g2, both while staying on the second floor", "F(g1 & F g2) & G second_floor"),
    (
        "first go to the hall, then go to either the kitchen or the office, and finally come back to "
        "the hall",
        "F(hall & F((kitchen | office) & F hall))",
    ),
    (
        "visit landmark 1, landmark 2 and landmark 3 in sequence without ever passing through the red room",
        "F(landmark_1 & F(landmark_2 & F landmark_3)) & G !red_room",
    ),
    ("go to g3 but before that go to g1", "F(g1 & F g3)"),
    ("Before going to the office, visit the kitchen.", "F(kitchen & F office)"),
    ("reach the office. you are not allowed to enter the kitchen until then", "!kitchen U office"),
    ("do not enter g2 unless you have already visited g1", "(!g2 U g1) | G !g2"),
    ("go to g1 at least once and g2 at most twice", "F g1 & !F(g2 & F(!g2 & F(g2 & F(!g2 & F g2))))"),
    ("avoid us. visit g1.", "F g1 & G !us"),
    ("you must not go through us on your way to g2", "F g2 & G !us"),
    (
        "Go to the kitchen and stay there until you reach... no wait, go to the office",
        "F(kitchen & F office)",
    ),
]


def _check(text: str, expected: str) -> None:
    tr = translate(text, REGIONS, embeddings=False)
    assert equivalent(tr.formula, parse(expected)), f"{text!r}: got {tr.ltl}, expected {expected}"


@pytest.mark.parametrize(("text", "expected"), PATTERN_CASES)
def test_patterns(text: str, expected: str) -> None:
    _check(text, expected)


@pytest.mark.parametrize(("text", "expected"), MORE_CASES)
def test_more_phrasings(text: str, expected: str) -> None:
    _check(text, expected)


def test_paper_tasks_on_the_paper_map(paper_map) -> None:
    t1 = translate(
        "Visit g1, g2, g3 and g4 in this order, and once you have reached g1 never enter the unsafe zone us.",
        paper_map,
        embeddings=False,
    )
    assert equivalent(t1.formula, parse("F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)"))
    t2 = translate("Go to g1 or g2 first, then to g3, and finally to g4.", paper_map, embeddings=False)
    assert t2.ltl == "F((g1 | g2) & F(g3 & F g4))"
    for name, task in paper_map.tasks.items():
        got = translate(task["text"], paper_map, embeddings=False)
        assert equivalent(got.formula, parse(task["ltl"])), name


def test_paper_prompt_g4_last() -> None:
    # "Visiting g1, g2, g3, and g4 last": g4 after the others, which come in any order
    # (the partial-order pattern of docs/nl.md)
    tr = translate("Visiting g1, g2, g3, and g4 last.", ["g1", "g2", "g3", "g4"], embeddings=False)
    assert equivalent(tr.formula, parse("F(g1 & F g4) & F(g2 & F g4) & F(g3 & F g4)"))
    # Saying the order is free keeps only "g4 last".
    free = translate(
        "Visit g1, g2 and g3 in any order, and g4 last.", ["g1", "g2", "g3", "g4"], embeddings=False
    )
    assert equivalent(free.formula, parse("F(g1 & F g4) & F(g2 & F g4) & F(g3 & F g4)"))
    # A plain list is coverage in any order.
    cover = translate("Visit g1, g2, g3 and g4.", ["g1", "g2", "g3", "g4"], embeddings=False)
    assert equivalent(cover.formula, parse("F g1 & F g2 & F g3 & F g4"))


def test_translation_fields() -> None:
    tr = translate("Go to the kitchen, then the office, avoiding the unsafe zone.", REGIONS, embeddings=False)
    assert tr.method == "rules"
    assert parse(tr.ltl) is tr.formula
    assert tr.propositions == ["kitchen", "office", "us"]
    assert tr.groundings["unsafe zone"].region == "us"
    assert tr.groundings["unsafe zone"].method == "description"
    assert tr.groundings["kitchen"].score == 1.0
    assert "kitchen" in tr.english and "office" in tr.english
    d = tr.to_dict()
    assert d["ltl"] == tr.ltl and d["groundings"]["office"]["region"] == "office"
    assert tr.latency_s > 0


def test_robust_to_case_punctuation_and_fillers() -> None:
    base = translate("go to g1 then g2 and avoid g3", REGIONS, embeddings=False).formula
    for variant in [
        "GO TO G1, THEN G2 AND AVOID G3!!!",
        "Please, go to g1... then g2; and avoid g3.",
        "um go to g1 then uh g2 and also avoid g3",
        "go  to g1   then   g2 and avoid   g3",
        "Robot: go to goal 1, then goal two, and avoid goal three.",
    ]:
        assert equivalent(translate(variant, REGIONS, embeddings=False).formula, base), variant


def test_typos_are_corrected_and_reported() -> None:
    tr = translate("naviagte to the kichen and then the ofice", REGIONS, embeddings=False)
    assert equivalent(tr.formula, parse("F(kitchen & F office)"))
    assert any("kitchen" in n for n in tr.notes)


def test_ambiguous_reference_raises_with_candidates() -> None:
    with pytest.raises(AmbiguousReferenceError) as ei:
        translate("go to the landmark", REGIONS, embeddings=False)
    assert isinstance(ei.value, ValueError)
    assert {c[0] for c in ei.value.candidates} == {"landmark_1", "landmark_2", "landmark_3"}
    assert "landmark_1" in str(ei.value)


def test_definite_head_noun_refers_back() -> None:
    tr = translate(
        "go to landmark three, and avoid the hall until you have been to the landmark",
        REGIONS,
        embeddings=False,
    )
    assert equivalent(tr.formula, parse("!hall U landmark_3"))


def test_unknown_reference_raises_with_candidates() -> None:
    with pytest.raises(UnknownReferenceError) as ei:
        translate("go to the bakery", REGIONS, embeddings=False)
    assert isinstance(ei.value, ValueError)
    assert ei.value.phrase == "bakery"
    assert ei.value.candidates
    assert "bakery" in str(ei.value)


def test_no_task_raises() -> None:
    with pytest.raises(TranslationError):
        translate("hello there, how are you?", REGIONS, embeddings=False)
    with pytest.raises(TranslationError):
        translate("   ", REGIONS)
    with pytest.raises(ValueError):
        translate("go to g1", REGIONS, method="telepathy")


def test_region_name_typed_verbatim() -> None:
    tr = translate("visit charging_station then landmark_2, never first_floor", REGIONS, embeddings=False)
    assert equivalent(tr.formula, parse("F(charging_station & F landmark_2) & G !first_floor"))


def test_short_names_that_are_words_need_context() -> None:
    # "us" is a region only where a place is expected
    tr = translate("let us go to g1, and do not enter us", REGIONS, embeddings=False)
    assert equivalent(tr.formula, parse("F g1 & G !us"))


# -- inputs that once crashed the translator ---------------------------------------------
@pytest.mark.parametrize(
    "text, ltl",
    [
        ("visit g1 equal or less than twice", "!F(g1 & F(!g1 & F(g1 & F(!g1 & F g1))))"),
        ("go to g2 equal or more than twice", "F(g2 & F(!g2 & F g2))"),
    ],
)
def test_or_more_or_fewer_before_the_number(text: str, ltl: str) -> None:
    assert equivalent(translate(text, REGIONS, embeddings=False).formula, parse(ltl))


def test_zero_counts_are_refused() -> None:
    with pytest.raises(TranslationError):
        translate("visit g1 exactly zero times", REGIONS, embeddings=False)


@pytest.mark.parametrize(
    ("text", "ltl"),
    [
        ("go to g1 first,", "F g1"),
        ("go to g1 first, then the second floor", "F(g1 & F second_floor)"),
        ("go to g1 first and", None),  # cut off: refused
        ("visit g3, then first or", None),
    ],
)
def test_list_cut_off_at_the_end_with_ordinal_names(text: str, ltl: str | None) -> None:
    regions = ["g1", "g3", "first_floor", "second_floor", "third_floor"]
    if ltl is None:
        with pytest.raises(AmbiguousTaskError):
            translate(text, regions, embeddings=False)
    else:
        assert equivalent(translate(text, regions, embeddings=False).formula, parse(ltl))


@pytest.mark.parametrize(
    "text",
    [
        "visit g2 or more or fewer",
        "first, second, and",
        "g1 g2 or or , , first",
        "never never not g1 until until",
    ],
)
def test_broken_commands_raise_only_documented_errors(text: str) -> None:
    regions = ["g1", "g2", "first", "second", "first_floor"]
    with pytest.raises(TranslationError):
        translate(text, regions, embeddings=False)


# -- readings that belonged to one corpus's annotations, not to English --------------------
@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # a permission requires and forbids nothing ...
        ("Go to g2. Then you may go to g1.", "F g2"),
        ("go to the office. if you reached the office you can go to the hall", "F office"),
        # ... but ends a prohibition
        ("avoid the hall until you reach the office; after that you may enter the hall", "!hall U office"),
    ],
)
def test_permissions_neither_require_nor_forbid(text: str, expected: str) -> None:
    assert equivalent(translate(text, REGIONS, embeddings=False).formula, parse(expected))


@pytest.mark.parametrize("text", ["visit all but the kitchen", "go to g1 and them g2"])
def test_corpus_habits_are_refused(text: str) -> None:
    with pytest.raises(TranslationError):
        translate(text, REGIONS, embeddings=False)


def test_floors_are_places_on_the_way() -> None:
    # "only through the first floor" is a waypoint like any other place, not a container
    tr = translate("go to landmark 1 only through the first floor", REGIONS, embeddings=False)
    assert equivalent(tr.formula, parse("F(first_floor & F landmark_1)"))
