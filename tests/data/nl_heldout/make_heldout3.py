"""Write ``heldout3.jsonl``: a third held-out set, commands in the style of crowd-written tasks.

Every sentence below was written by hand for this file in the register of commands typed by
many people for a robot: lower case, little or no punctuation, run-on clauses, informal
frames ("you have to", "make sure you", "you can't ... until ..."), temporal adverbs
anywhere ("at some point", "eventually", "forever", "over and over") and chains with
"then". The lines cover sixteen task patterns (visit, sequence, ordered, strictly ordered,
patrolling, global avoidance, reach-and-stay, stay-until, at most / at least / exactly n
visits, response, immediate response, future avoidance, "b right after a, and only then",
"go to a and stay there, but not before b") and a few refusals, over scenes of 6-8 places.
The formulas follow the conventions of ``../nl_challenge/README.md``. Run from the
repository root: ``python tests/data/nl_heldout/make_heldout3.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

CAMPUS = ["library", "gym", "dorm", "quad", "bookstore", "chemistry_lab", "parking_lot", "chapel"]
ROOMS = ["red_room", "blue_room", "green_room", "yellow_room", "orange_room", "purple_room"]
G = [f"g{i}" for i in range(1, 7)]
TOWN = ["bank", "post_office", "bus_stop", "fountain", "bridge", "church", "gas_station", "market"]
DEPOT = ["dock", "freezer", "forklift_bay", "packing_area", "charging_station", "ramp"]


def at_least(a: str, n: int) -> str:
    f = f"F {a}"
    for _ in range(n - 1):
        f = f"F({a} & F(!{a} & {f}))"
    return f


def at_most(a: str, n: int) -> str:
    return f"!({at_least(a, n + 1)})"


def exactly(a: str, n: int) -> str:
    return f"({at_least(a, n)}) & {at_most(a, n)}"


def ordered(a: str, b: str) -> str:
    """b, but not before a."""
    return f"(!{b} U {a}) & F {b}"


def strict(a: str, b: str) -> str:
    return f"(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))"


def right_after_only(a: str, b: str) -> str:
    return f"G(({a} -> X {b}) & (X {b} -> {a}))"


def stay_not_before(a: str, b: str) -> str:
    """go to a and stay there, but not before b."""
    return f"(!{a} U {b}) & F G {a}"


# (construction, text, ltl or None for a refusal, regions)
LINES: list[tuple[str, str, str | None, list]] = [
    # visit
    ("visit", "you need to go to the library at some point", "F library", CAMPUS),
    ("visit", "head over to the red room", "F red_room", ROOMS),
    ("visit", "eventually make your way to the fountain", "F fountain", TOWN),
    ("visit", "make sure you end up at the gym at some point", "F gym", CAMPUS),
    ("visit", "at some point you have to visit g3", "F g3", G),
    ("visit", "your goal is to reach the dock", "F dock", DEPOT),
    ("visit", "i want the robot to go to the church eventually", "F church", TOWN),
    ("visit", "try to get to the freezer", "F freezer", DEPOT),
    ("visit", "just go to the blue room thats it", "F blue_room", ROOMS),
    ("visit", "move towards the chapel and reach it", "F chapel", CAMPUS),
    # sequence
    ("sequence", "go to the library then the gym then the dorm", "F(library & F(gym & F dorm))", CAMPUS),
    ("sequence", "first head over to the red room and after that go to the blue room",
     "F(red_room & F blue_room)", ROOMS),
    ("sequence", "visit g1 then g4", "F(g1 & F g4)", G),
    ("sequence", "go to the bank first then the post office and then finally the bridge",
     "F(bank & F(post_office & F bridge))", TOWN),
    ("sequence", "you have to go to the dock and then go to the ramp after", "F(dock & F ramp)", DEPOT),
    ("sequence", "make sure you visit the quad and once you are done there go to the chapel",
     "F(quad & F chapel)", CAMPUS),
    ("sequence", "go to the fountain and after you get there go to the church", "F(fountain & F church)", TOWN),
    ("sequence", "hit the freezer then the packing area", "F(freezer & F packing_area)", DEPOT),
    ("sequence", "start by going to the green room then go to the yellow room then end at the purple room",
     "F(green_room & F(yellow_room & F purple_room))", ROOMS),
    ("sequence", "reach g2 and then g5 and then g6", "F(g2 & F(g5 & F g6))", G),
    ("sequence", "eventually go to the market and at some point after that go to the gas station",
     "F(market & F gas_station)", TOWN),
    # ordered
    ("ordered", "you can't go to the gym until you have been to the library", ordered("library", "gym"), CAMPUS),
    ("ordered", "go to the chapel but not before you go to the quad", ordered("quad", "chapel"), CAMPUS),
    ("ordered", "visit the bridge only after you have visited the bank", ordered("bank", "bridge"), TOWN),
    ("ordered", "head to the ramp but only once you have been to the forklift bay",
     ordered("forklift_bay", "ramp"), DEPOT),
    ("ordered", "go to g5 but do not go there until you have gone to g2", ordered("g2", "g5"), G),
    ("ordered", "never go to the dorm until you have visited the bookstore then go to the dorm",
     ordered("bookstore", "dorm"), CAMPUS),
    ("ordered", "do not visit the yellow room until the green room has been visited then visit the yellow room",
     ordered("green_room", "yellow_room"), ROOMS),
    ("ordered", "make sure not to go to the fountain until you have been to the bridge but do go to the fountain",
     ordered("bridge", "fountain"), TOWN),
    ("ordered", "you cant visit the purple room until you visit the orange room", ordered("orange_room", "purple_room"),
     ROOMS),
    ("ordered", "dont enter the freezer before going to the dock and you do have to enter the freezer",
     ordered("dock", "freezer"), DEPOT),
    # strictly ordered
    ("strictly-ordered", "visit g1 then g2 in this order and visit each of them only once", strict("g1", "g2"), G),
    ("strictly-ordered", "visit the quad then the chapel in order going to each only once",
     strict("quad", "chapel"), CAMPUS),
    ("strictly-ordered",
     "go to the dock first and then the ramp, do not go to the ramp before the dock and do not return to the dock "
     "before reaching the ramp", strict("dock", "ramp"), DEPOT),
    ("strictly-ordered", "you must visit the library and the gym in that order only once each",
     strict("library", "gym"), CAMPUS),
    ("strictly-ordered", "visit the green room then the purple room strictly in that order with each visited just once",
     strict("green_room", "purple_room"), ROOMS),
    ("strictly-ordered", "head to the freezer then the packing area, each one only once, in that order",
     strict("freezer", "packing_area"), DEPOT),
    ("strictly-ordered", "go to the fountain and then the market in order only once each",
     strict("fountain", "market"), TOWN),
    ("strictly-ordered", "go to g3 and then g6 in that order and dont visit either of them more than once before the next",
     strict("g3", "g6"), G),
    ("strictly-ordered", "visit the bank and after that the church, each exactly once before the next, in this order",
     strict("bank", "church"), TOWN),
    ("strictly-ordered", "in order, go to the red room then the blue room, visiting each only one time",
     strict("red_room", "blue_room"), ROOMS),
    # patrolling
    ("patrol", "keep going to the library and the gym forever", "G F library & G F gym", CAMPUS),
    ("patrol", "patrol the red room and the blue room", "G F red_room & G F blue_room", ROOMS),
    ("patrol", "visit g2 and g4 over and over again", "G F g2 & G F g4", G),
    ("patrol", "you have to keep visiting the dock and the ramp infinitely often", "G F dock & G F ramp", DEPOT),
    ("patrol", "never stop going back and forth between the bank and the church", "G F bank & G F church", TOWN),
    ("patrol", "go to the fountain repeatedly", "G F fountain", TOWN),
    ("patrol", "keep visiting the quad the dorm and the chapel", "G F quad & G F dorm & G F chapel", CAMPUS),
    ("patrol", "patrol the green room forever", "G F green_room", ROOMS),
    ("patrol", "continuously visit the freezer and the packing area", "G F freezer & G F packing_area", DEPOT),
    ("patrol", "make sure you keep returning to g5 over and over", "G F g5", G),
    ("patrol", "go to the post office and the gas station infinitely many times", "G F post_office & G F gas_station",
     TOWN),
    # global avoidance
    ("avoidance", "never ever go to the gym", "G !gym", CAMPUS),
    ("avoidance", "stay away from the red room at all times", "G !red_room", ROOMS),
    ("avoidance", "you are not allowed to enter g3 ever", "G !g3", G),
    ("avoidance", "make sure you never go into the freezer", "G !freezer", DEPOT),
    ("avoidance", "do not visit the church at any point", "G !church", TOWN),
    ("avoidance", "avoid the bridge the whole time", "G !bridge", TOWN),
    ("avoidance", "you can't go to the chapel", "G !chapel", CAMPUS),
    ("avoidance", "under no circumstance go to the purple room", "G !purple_room", ROOMS),
    ("avoidance", "keep away from the ramp and the dock", "G !ramp & G !dock", DEPOT),
    ("avoidance", "dont ever enter the bookstore", "G !bookstore", CAMPUS),
    # reach and stay
    ("reach-stay", "go to the library and stay there", "F G library", CAMPUS),
    ("reach-stay", "head over to the blue room and remain there forever", "F G blue_room", ROOMS),
    ("reach-stay", "eventually reach g4 and never leave", "F G g4", G),
    ("reach-stay", "end up at the dock and stay there for good", "F G dock", DEPOT),
    ("reach-stay", "make your way to the church and just stay there", "F G church", TOWN),
    ("reach-stay", "go to the fountain and dont leave it after", "F G fountain", TOWN),
    ("reach-stay", "at some point get to the green room and stay in it forever", "F G green_room", ROOMS),
    ("reach-stay", "you need to reach the quad and then remain in the quad", "F G quad", CAMPUS),
    ("reach-stay", "get to g1 and stay put", "F G g1", G),
    ("reach-stay", "go to the market and wait there forever", "F G market", TOWN),
    # stay until
    ("stay-until", "stay in the library until you go to the gym", "library U gym", CAMPUS),
    ("stay-until", "remain in the red room until you reach the blue room", "red_room U blue_room", ROOMS),
    ("stay-until", "wait in g2 until you go to g5", "g2 U g5", G),
    ("stay-until", "keep staying at the dock until you reach the ramp", "dock U ramp", DEPOT),
    ("stay-until", "dont leave the quad until you get to the chapel", "quad U chapel", CAMPUS),
    ("stay-until", "you have to stay inside the green room until you have reached the yellow room",
     "green_room U yellow_room", ROOMS),
    ("stay-until", "hang around the fountain until you go to the bridge", "fountain U bridge", TOWN),
    ("stay-until", "be in the freezer the whole time until you make it to the packing area",
     "freezer U packing_area", DEPOT),
    ("stay-until", "stay at the bank till you get to the post office", "bank U post_office", TOWN),
    ("stay-until", "you must remain at g6 up until you reach g3", "g6 U g3", G),
    # at most
    ("at-most", "go to the gym no more than twice", at_most("gym", 2), CAMPUS),
    ("at-most", "you can visit the red room at most three times", at_most("red_room", 3), ROOMS),
    ("at-most", "dont go to g4 more than 2 times", at_most("g4", 2), G),
    ("at-most", "visit the dock 3 times at most", at_most("dock", 3), DEPOT),
    ("at-most", "you're not allowed to go to the church more than once", at_most("church", 1), TOWN),
    ("at-most", "go to the chapel no more than 4 times", at_most("chapel", 4), CAMPUS),
    ("at-most", "the fountain can be visited at most twice", at_most("fountain", 2), TOWN),
    ("at-most", "never visit the freezer more than three times", at_most("freezer", 3), DEPOT),
    ("at-most", "enter the blue room up to two times", at_most("blue_room", 2), ROOMS),
    ("at-most", "visit the market at most once", at_most("market", 1), TOWN),
    # at least
    ("at-least", "go to the library at least 3 times", at_least("library", 3), CAMPUS),
    ("at-least", "visit the yellow room at least twice", at_least("yellow_room", 2), ROOMS),
    ("at-least", "make sure you visit g1 at least two times", at_least("g1", 2), G),
    ("at-least", "you have to go to the ramp three or more times", at_least("ramp", 3), DEPOT),
    ("at-least", "visit the bridge a minimum of 2 times", at_least("bridge", 2), TOWN),
    ("at-least", "go to the bank no less than 3 times", at_least("bank", 3), TOWN),
    ("at-least", "visit the quad at least once", "F quad", CAMPUS),
    ("at-least", "you need to visit the packing area at least four times", at_least("packing_area", 4), DEPOT),
    ("at-least", "enter the purple room two or more times", at_least("purple_room", 2), ROOMS),
    ("at-least", "go to the post office at the very least twice", at_least("post_office", 2), TOWN),
    # exactly
    ("exactly", "go to the gym exactly twice", exactly("gym", 2), CAMPUS),
    ("exactly", "visit the red room exactly 3 times", exactly("red_room", 3), ROOMS),
    ("exactly", "visit g5 exactly once", exactly("g5", 1), G),
    ("exactly", "go to the dock precisely two times", exactly("dock", 2), DEPOT),
    ("exactly", "visit the church only once", exactly("church", 1), TOWN),
    ("exactly", "you must visit the fountain exactly three times no more no less", exactly("fountain", 3), TOWN),
    ("exactly", "go into the green room two times exactly", exactly("green_room", 2), ROOMS),
    ("exactly", "the chapel should be visited exactly 2 times", exactly("chapel", 2), CAMPUS),
    ("exactly", "make exactly 4 visits to the freezer", exactly("freezer", 4), DEPOT),
    ("exactly", "enter the market exactly one time", exactly("market", 1), TOWN),
    # response
    ("response", "whenever you go to the library go to the gym afterwards", "G(library -> F gym)", CAMPUS),
    ("response", "every time you visit the red room you have to visit the blue room later",
     "G(red_room -> F blue_room)", ROOMS),
    ("response", "if you ever go to g2 then you must go to g6 at some point after", "G(g2 -> F g6)", G),
    ("response", "each time you enter the dock make sure you eventually go to the ramp", "G(dock -> F ramp)", DEPOT),
    ("response", "when you visit the church you should go to the bridge sometime after that",
     "G(church -> F bridge)", TOWN),
    ("response", "any time you go to the quad go to the chapel eventually", "G(quad -> F chapel)", CAMPUS),
    ("response", "every visit to the freezer has to be followed by a visit to the packing area",
     "G(freezer -> F packing_area)", DEPOT),
    ("response", "whenever the green room is visited the yellow room must be visited later on",
     "G(green_room -> F yellow_room)", ROOMS),
    ("response", "after each time you go to the bank, go to the post office at some point",
     "G(bank -> F post_office)", TOWN),
    ("response", "if you go to the fountain you have to go to the market eventually", "G(fountain -> F market)", TOWN),
    # immediate response
    ("immediate-response", "whenever you go to the library go to the gym right after", "G(library -> X gym)", CAMPUS),
    ("immediate-response", "every time you visit the red room immediately go to the blue room",
     "G(red_room -> X blue_room)", ROOMS),
    ("immediate-response", "each time you are at g1 you must go to g3 right away", "G(g1 -> X g3)", G),
    ("immediate-response", "if you enter the dock then go to the ramp immediately after", "G(dock -> X ramp)", DEPOT),
    ("immediate-response", "as soon as you visit the church go straight to the bridge, every time",
     "G(church -> X bridge)", TOWN),
    ("immediate-response", "whenever you reach the quad your very next stop must be the chapel",
     "G(quad -> X chapel)", CAMPUS),
    ("immediate-response", "after every visit to the freezer go directly to the packing area",
     "G(freezer -> X packing_area)", DEPOT),
    ("immediate-response", "any time the green room is visited immediately visit the yellow room",
     "G(green_room -> X yellow_room)", ROOMS),
    ("immediate-response", "when you go to the bank always go to the post office right after that",
     "G(bank -> X post_office)", TOWN),
    ("immediate-response", "whenever you see the fountain go to the market right after", "G(fountain -> X market)",
     TOWN),
    # future avoidance
    ("future-avoidance", "once you go to the library never go to the gym again", "G(library -> G !gym)", CAMPUS),
    ("future-avoidance", "after you visit the red room you can't go to the blue room anymore",
     "G(red_room -> G !blue_room)", ROOMS),
    ("future-avoidance", "if you ever go to g2 then never go to g4 after that", "G(g2 -> G !g4)", G),
    ("future-avoidance", "once you have been to the dock stay away from the ramp for the rest of the time",
     "G(dock -> G !ramp)", DEPOT),
    ("future-avoidance", "after visiting the church you must avoid the bridge forever", "G(church -> G !bridge)",
     TOWN),
    ("future-avoidance", "as soon as you reach the quad the chapel is off limits", "G(quad -> G !chapel)", CAMPUS),
    ("future-avoidance", "when you've gone to the freezer you are not allowed to enter the packing area from then on",
     "G(freezer -> G !packing_area)", DEPOT),
    ("future-avoidance", "visiting the green room means you can never visit the yellow room afterwards",
     "G(green_room -> G !yellow_room)", ROOMS),
    ("future-avoidance", "once the bank has been visited do not go to the post office any more",
     "G(bank -> G !post_office)", TOWN),
    ("future-avoidance", "after going to the fountain never ever go to the market", "G(fountain -> G !market)", TOWN),
    # b right after a, and only then
    ("right-after-only", "go to the gym right after the library and only then", right_after_only("library", "gym"),
     CAMPUS),
    ("right-after-only", "visit the blue room immediately after visiting the red room and never at any other time",
     right_after_only("red_room", "blue_room"), ROOMS),
    ("right-after-only", "you can only go to g5 right after g2 and whenever you go to g2 you must go to g5 right after",
     right_after_only("g2", "g5"), G),
    ("right-after-only",
     "every time you visit the dock go to the ramp immediately after and only go to the ramp directly after the dock",
     right_after_only("dock", "ramp"), DEPOT),
    ("right-after-only", "visit the bridge right after the church and only right after the church",
     right_after_only("church", "bridge"), TOWN),
    ("right-after-only", "the chapel has to be visited right after the quad, and only then",
     right_after_only("quad", "chapel"), CAMPUS),
    ("right-after-only", "go to the packing area immediately after the freezer and at no other time",
     right_after_only("freezer", "packing_area"), DEPOT),
    ("right-after-only",
     "whenever you go to the green room go straight to the yellow room after and dont go to the yellow room otherwise",
     right_after_only("green_room", "yellow_room"), ROOMS),
    ("right-after-only", "go to the post office right after the bank but only then",
     right_after_only("bank", "post_office"), TOWN),
    ("right-after-only", "only go to the market right after you go to the fountain and always do that",
     right_after_only("fountain", "market"), TOWN),
    # go to a and stay there, but not before b
    ("stay-not-before", "go to the library and stay there but not before you go to the gym",
     stay_not_before("library", "gym"), CAMPUS),
    ("stay-not-before", "end up in the blue room forever but only after visiting the red room",
     stay_not_before("blue_room", "red_room"), ROOMS),
    ("stay-not-before", "go to g3 and remain there but dont go to g3 until you have been to g1",
     stay_not_before("g3", "g1"), G),
    ("stay-not-before", "you have to reach the ramp and stay there, but you cannot enter the ramp before the dock",
     stay_not_before("ramp", "dock"), DEPOT),
    ("stay-not-before", "eventually stay at the church forever but not before going to the bridge",
     stay_not_before("church", "bridge"), TOWN),
    ("stay-not-before",
     "once you have visited the quad go to the chapel and stay there and dont go to the chapel before the quad",
     stay_not_before("chapel", "quad"), CAMPUS),
    ("stay-not-before", "go to the packing area and stay there but not until you have been to the freezer",
     stay_not_before("packing_area", "freezer"), DEPOT),
    ("stay-not-before",
     "go to the yellow room and never leave it but visit the green room before you enter the yellow room",
     stay_not_before("yellow_room", "green_room"), ROOMS),
    ("stay-not-before", "make your way to the post office and stay put there but only once you have been to the bank",
     stay_not_before("post_office", "bank"), TOWN),
    ("stay-not-before", "reach the market and stay there, not before the fountain though",
     stay_not_before("market", "fountain"), TOWN),
    # refusals
    ("refuse", "go somewhere nice and then come back", None, CAMPUS),
    ("refuse", "visit the kitchen then the gym", None, CAMPUS),
    ("refuse", "go to the dock or the ramp and the freezer", None, DEPOT),
    ("refuse", "visit the bank zero times", None, TOWN),
]


def main() -> None:
    out = Path(__file__).with_name("heldout3.jsonl")
    counts: dict[str, int] = {}
    rows = []
    for construction, text, ltl, regions in LINES:
        counts[construction] = counts.get(construction, 0) + 1
        row = {"id": f"h3-{construction}-{counts[construction]:03d}", "construction": construction,
               "text": text, "ltl": ltl, "regions": regions}
        if ltl is None:
            row["expect"] = "refuse"
        rows.append(row)
    out.write_text("".join(json.dumps(r, ensure_ascii=False) + "\n" for r in rows), encoding="utf-8")
    print(len(rows), "lines")


if __name__ == "__main__":
    main()
