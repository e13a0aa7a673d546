"""Write the English -> LTLf challenge set: ``challenge.jsonl`` and its maps in ``maps/``.

Usage::

    PYTHONPATH=python python tests/data/nl_challenge/make_challenge.py

Every sentence below was written for this set.  Each construction has its own list of
phrasings (a phrasing is a sentence shape with slots for places and the reference formula
of that shape); each phrasing is filled in with places from a few vocabularies (goal
names, rooms, warehouse aisles, invented city landmarks).  The many-place lines use the
maps written by :func:`write_maps` (20-60 places with proper names and kinds).  The output
is deterministic (seeded); the README states the conventions the formulas follow.
"""

from __future__ import annotations

import json
import random
import re
import sys
from collections.abc import Callable
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "python"))

from ltlplan.ltl import parse  # noqa: E402
from ltlplan.nl.logic import at_least, at_most, exactly  # noqa: E402

# ---------------------------------------------------------------------------------------
# place vocabularies: (proposition, how a sentence names it)
POOLS: dict[str, list[tuple[str, str]]] = {
    "goal": [(f"g{k}", f"g{k}") for k in range(1, 10)],
    "home": [
        ("kitchen", "the kitchen"),
        ("office", "the office"),
        ("lab", "the lab"),
        ("hall", "the hall"),
        ("lobby", "the lobby"),
        ("bedroom", "the bedroom"),
        ("garage", "the garage"),
        ("bathroom", "the bathroom"),
        ("living_room", "the living room"),
        ("dining_room", "the dining room"),
        ("library", "the library"),
        ("pantry", "the pantry"),
        ("balcony", "the balcony"),
        ("workshop", "the workshop"),
        ("server_room", "the server room"),
        ("conference_room", "the conference room"),
    ],
    "warehouse": [(f"aisle_{k}", f"aisle {k}") for k in range(1, 10)]
    + [
        ("loading_dock", "the loading dock"),
        ("packing_station", "the packing station"),
        ("cold_storage", "cold storage"),
        ("charging_bay", "the charging bay"),
        ("shipping_area", "the shipping area"),
        ("returns_desk", "the returns desk"),
    ],
    "city": [
        ("clock_tower", "the clock tower"),
        ("fish_market", "the fish market"),
        ("old_mill", "the old mill"),
        ("city_hall", "city hall"),
        ("botanic_garden", "the botanic garden"),
        ("central_station", "central station"),
        ("opera_house", "the opera house"),
        ("water_tower", "the water tower"),
        ("lighthouse", "the lighthouse"),
        ("harbor_bridge", "the harbor bridge"),
        ("town_square", "the town square"),
        ("stadium", "the stadium"),
    ],
}
POOL_ORDER = ["goal", "home", "warehouse", "city"]

#: start regions for "come back": (name, surface, description)
STARTS = [
    ("start", "the start", "start region where the robot starts"),
    ("home_base", "home base", "home base where the robot starts"),
]

Ltl = str | Callable[..., str]


def cap(s: str) -> str:
    if re.match(r"g\d", s):  # goal names stay lower case ("g3 is off limits")
        return s
    return s[:1].upper() + s[1:]


def cnt(kind: str, name: str, n: int) -> str:
    a = parse(name)
    f = {"least": at_least, "most": at_most, "exactly": exactly}[kind](a, n)
    return str(f)


# ---------------------------------------------------------------------------------------
# phrasings per construction: (text with {a} {b} {c} {d} / {A} {B} capitalised, formula)
P: dict[str, list[tuple[str, Ltl]]] = {}

P["passive"] = [
    ("{A} must be avoided.", "G !{a}"),
    ("{A} must always be avoided.", "G !{a}"),
    ("{A} is off limits.", "G !{a}"),
    ("{A} is forbidden.", "G !{a}"),
    ("{A} is out of bounds for the whole task.", "G !{a}"),
    ("{A} may not be entered.", "G !{a}"),
    ("{A} is a no-go zone.", "G !{a}"),
    ("Entering {a} is not allowed.", "G !{a}"),
    ("Going through {a} is prohibited.", "G !{a}"),
    ("{A} has to be visited.", "F {a}"),
    ("{A} must be reached at some point.", "F {a}"),
    ("{A} should be visited, and {b} must be avoided.", "F {a} & G !{b}"),
    ("{A} is off limits; {b} must be reached.", "F {b} & G !{a}"),
    ("{A} must be visited, but {b} is forbidden.", "F {a} & G !{b}"),
    ("{A} has to be visited first and {b} afterwards.", "F({a} & F {b})"),
    ("Visit {a} and {b}; {c} has to be visited last.", "F({a} & F {c}) & F({b} & F {c})"),
    ("{A} and {b} must both be visited, with {c} visited last.", "F({a} & F {c}) & F({b} & F {c})"),
    ("{A} is to be visited after {b}.", "F({b} & F {a})"),
    ("{A} must be visited repeatedly.", "G F {a}"),
    ("{A} needs to be visited over and over again.", "G F {a}"),
    ("{A} is not to be entered until {b} has been visited.", "(!{a} U {b}) & F {a}"),
    ("{A} is to be avoided until {b} has been reached.", "!{a} U {b}"),
    ("{A} has to be entered and never left afterwards.", "F G {a}"),
    ("{A} must never be left.", "G {a}"),
    ("{A} and {b} are both off limits.", "G !{a} & G !{b}"),
]

P["fronted-clause"] = [
    ("Until you reach {a}, stay in {b}.", "{b} U {a}"),
    ("Until you have visited {a}, you must remain in {b}.", "{b} U {a}"),
    ("Until you reach {a}, avoid {b}.", "!{b} U {a}"),
    ("Until {a} has been visited, do not enter {b}.", "(!{b} U {a}) & F {b}"),
    ("Until you get to {a}, keep out of {b}.", "!{b} U {a}"),
    ("Until you see {a}, keep out of {b} and {c}.", "!({b} | {c}) U {a}"),
    ("Once {a} is visited, {b} must be avoided forever.", "G({a} -> G !{b})"),
    ("Once you have been to {a}, never go to {b} again.", "G({a} -> G !{b})"),
    ("Once {a} has been reached, {b} may not be entered anymore.", "G({a} -> G !{b})"),
    ("Once you have reached {a}, go to {b}.", "F({a} & F {b})"),
    ("After you reach {a}, head to {b}.", "F({a} & F {b})"),
    ("After visiting {a}, go to {b} and then to {c}.", "F({a} & F({b} & F {c}))"),
    ("Having visited {a}, proceed to {b}.", "F({a} & F {b})"),
    ("Once you have visited {a} and {b}, go to {c}.", "F({a} & F {c}) & F({b} & F {c})"),
    ("Whenever you visit {a}, go to {b} afterwards.", "G({a} -> F {b})"),
    ("Whenever {a} is visited, {b} must be visited afterwards.", "G({a} -> F {b})"),
    ("Whenever you are in {a}, move to {b} immediately after.", "G({a} -> X {b})"),
    ("As long as you have not visited {a}, stay out of {b}; and do visit {a}.", "!{b} U {a}"),
    ("Before you reach {a}, stay out of {b}; reach {a} in the end.", "!{b} U {a}"),
    ("Before you enter {b}, visit {a}, and do enter {b}.", "(!{b} U {a}) & F {b}"),
    ("Once you are in {a}, do not leave it.", "G({a} -> G {a})"),
    ("Until the task ends, keep visiting {a}.", "G F {a}"),
]

P["trailing-clause"] = [
    ("Stay in {b} until you reach {a}.", "{b} U {a}"),
    ("Remain in {b} until {a} has been reached.", "{b} U {a}"),
    ("Keep away from {b} until you have visited {a}.", "!{b} U {a}"),
    ("Go to {a}, avoiding {b} until you get there.", "!{b} U {a}"),
    ("Go to {a}, but stay out of {b} until you have been there.", "!{b} U {a}"),
    ("Go to {a}, keeping out of {b} until you arrive.", "!{b} U {a}"),
    ("Go to {a} and stay out of {b} as long as you have not visited {a}.", "!{b} U {a}"),
    ("Visit {a}, and after that never enter {b}.", "F {a} & G({a} -> G !{b})"),
    ("Visit {a}; once you have done so, stay away from {b}.", "F {a} & G({a} -> G !{b})"),
    ("Go to {b} once you have visited {a}.", "F({a} & F {b})"),
    ("Head to {b} after you have reached {a}.", "F({a} & F {b})"),
    ("Go to {b}, but only after you have been to {a}.", "(!{b} U {a}) & F {b}"),
    ("Visit {b}, but not before {a}.", "(!{b} U {a}) & F {b}"),
    ("Go to {a} and stay there.", "F G {a}"),
    ("Go to {a} and remain there until the end.", "F G {a}"),
    ("Visit {a} whenever you have been to {b}.", "G({b} -> F {a})"),
    ("Reach {a} while staying out of {b} the whole time.", "F {a} & G !{b}"),
    ("Go to {a} without ever going through {b}.", "F {a} & G !{b}"),
    ("Patrol {a} for as long as the task runs.", "G F {a}"),
    (
        "Visit {a}, then {b}, and never enter {c} after you have been to {b}.",
        "F({a} & F {b}) & G({b} -> G !{c})",
    ),
    ("Go to {b}, as long as you have been to {a} first.", "(!{b} U {a}) & F {b}"),
    ("Enter {a} and never leave it again.", "F G {a}"),
]

P["negation-scope"] = [
    ("Never stop visiting {a}.", "G F {a}"),
    ("Do not ever stop going to {a}.", "G F {a}"),
    ("Don't stop returning to {a}.", "G F {a}"),
    ("Do not stop patrolling {a} and {b}.", "G F {a} & G F {b}"),
    ("Visit {a} no more than twice.", lambda a, **_: cnt("most", a, 2)),
    ("Do not visit {a} more than once.", lambda a, **_: cnt("most", a, 1)),
    ("Enter {a} not more than three times.", lambda a, **_: cnt("most", a, 3)),
    ("Go to {b}, but not before you have gone to {a}.", "(!{b} U {a}) & F {b}"),
    ("Do not go to {b} before {a}, and make sure you go to {b}.", "(!{b} U {a}) & F {b}"),
    ("Do not visit {b} until you have visited {a}, and then visit {b}.", "(!{b} U {a}) & F {b}"),
    ("Never leave {a}.", "G {a}"),
    ("Do not ever leave {a}.", "G {a}"),
    ("Do not leave {a} until {b} is reached.", "{a} U {b}"),
    ("Never fail to go to {b} after visiting {a}.", "G({a} -> F {b})"),
    ("Do not enter {a}, and do not enter {b} either.", "G !{a} & G !{b}"),
    ("Neither {a} nor {b} may be visited.", "G !{a} & G !{b}"),
    ("Go to {a} but never to {b}.", "F {a} & G !{b}"),
    ("Visit {a}, not {b}.", "F {a} & G !{b}"),
    ("Never go to {a} after you have been to {b}.", "G({b} -> G !{a})"),
    ("Not once may you enter {a}.", "G !{a}"),
    ("At no point enter {a}.", "G !{a}"),
    ("No visit to {a} is allowed.", "G !{a}"),
    ("Do not go anywhere near {a}, but do reach {b}.", "F {b} & G !{a}"),
]

P["quantified-event"] = [
    ("Every visit to {a} must be followed by a visit to {b}.", "G({a} -> F {b})"),
    ("Each visit to {a} has to be followed by a trip to {b}.", "G({a} -> F {b})"),
    ("After every visit to {a}, go to {b}.", "G({a} -> F {b})"),
    ("Every time you go to {a}, go to {b} afterwards.", "G({a} -> F {b})"),
    ("Each time you pass through {a}, visit {b} at some later point.", "G({a} -> F {b})"),
    ("Every entry into {a} should eventually be followed by a visit to {b}.", "G({a} -> F {b})"),
    ("For every visit to {a}, visit {b} later on.", "G({a} -> F {b})"),
    ("After every trip to {a}, come back to {b} eventually.", "G({a} -> F {b})"),
    ("Always go to {b} after you visit {a}.", "G({a} -> F {b})"),
    ("Each arrival at {a} must be followed by an arrival at {b}.", "G({a} -> F {b})"),
    ("Every visit to {a} must be followed by visits to {b} and {c}.", "G({a} -> F {b}) & G({a} -> F {c})"),
    ("Each time you enter {a}, go to {b} right after.", "G({a} -> X {b})"),
    ("Every visit to {a} must be immediately followed by {b}.", "G({a} -> X {b})"),
    ("Each time {a} is visited, {b} must be visited immediately afterwards.", "G({a} -> X {b})"),
    ("Every visit to {a} is to be followed straight away by a visit to {b}.", "G({a} -> X {b})"),
    ("After each visit to {a}, avoid {b} forever.", "G({a} -> G !{b})"),
    ("Any visit to {a} means {b} is off limits from then on.", "G({a} -> G !{b})"),
    ("Following every visit to {a}, you must never enter {b} again.", "G({a} -> G !{b})"),
    ("Go to {c}, and every visit to {a} must be followed by a visit to {b}.", "F {c} & G({a} -> F {b})"),
]

P["right-after"] = [
    ("Go to {b} right after {a}, and only then.", "G(({a} -> X {b}) & (X {b} -> {a}))"),
    (
        "Visit {b} immediately after every visit to {a}, and at no other time.",
        "G(({a} -> X {b}) & (X {b} -> {a}))",
    ),
    (
        "Enter {b} only directly after {a}, and always directly after {a}.",
        "G(({a} -> X {b}) & (X {b} -> {a}))",
    ),
    (
        "Every time you are in {a}, move straight into {b}; never enter {b} otherwise.",
        "G(({a} -> X {b}) & (X {b} -> {a}))",
    ),
    ("{B} must be entered right after {a} and only right after {a}.", "G(({a} -> X {b}) & (X {b} -> {a}))"),
    (
        "Whenever you visit {a}, go to {b} immediately, and go to {b} only when coming straight from {a}.",
        "G(({a} -> X {b}) & (X {b} -> {a}))",
    ),
    (
        "Go straight from {a} to {b} every time, and reach {b} in no other way.",
        "G(({a} -> X {b}) & (X {b} -> {a}))",
    ),
    ("Right after {a} comes {b}, and {b} comes only right after {a}.", "G(({a} -> X {b}) & (X {b} -> {a}))"),
    ("Whenever you reach {a}, go to {b} immediately.", "G({a} -> X {b})"),
    ("If you ever visit {a}, visit {b} right away.", "G({a} -> X {b})"),
    ("Go to {b} immediately after each visit to {a}.", "G({a} -> X {b})"),
]

_N = {
    1: ["once", "one time", "1 time"],
    2: ["twice", "two times", "2 times"],
    3: ["three times", "3 times"],
    4: ["four times", "4 times"],
}
_NN = {1: ["one", "1"], 2: ["two", "2"], 3: ["three", "3"], 4: ["four", "4"]}


def _count_phrasings() -> list[tuple[str, Ltl, int]]:
    out: list[tuple[str, Ltl, int]] = []

    def add(text: str, kind: str, n: int) -> None:
        out.append((text, lambda a, _k=kind, _n=n, **_: cnt(_k, a, _n), n))

    for n in (1, 2, 3, 4):
        for k, times in enumerate(_N[n]):
            num = _NN[n][k % len(_NN[n])]
            if n >= 2:
                add(f"Visit {{a}} at least {times}.", "least", n)
                add(f"Go to {{a}} {num} or more times.", "least", n)
                add(f"Enter {{a}} no fewer than {times}.", "least", n)
                add(f"Make at least {num} visits to {{a}}.", "least", n)
                add(f"{{A}} must be visited at least {times}.", "least", n)
            add(f"Visit {{a}} at most {times}.", "most", n)
            add(f"Go to {{a}} {num} or fewer times.", "most", n)
            add(f"Enter {{a}} no more than {times}.", "most", n)
            add(f"Visit {{a}} a maximum of {times}.", "most", n)
            add(f"Visit {{a}} exactly {times}.", "exactly", n)
            add(f"Go to {{a}} precisely {times}.", "exactly", n)
            if n >= 2:
                add(f"Visit {{a}} a minimum of {times}.", "least", n)
    add("Visit {a} only once.", "exactly", 1)
    add("Enter {a} just once, no more and no less.", "exactly", 1)
    add("Go to {a} exactly once.", "exactly", 1)
    add("Go to {a} at least once.", "least", 1)
    return out


P["counting"] = []  # filled from _count_phrasings() and the combinations below
COUNT_COMBOS: list[tuple[str, Ltl]] = [
    (
        "Visit {a} at least twice and {b} at most once.",
        lambda a, b, **_: f"{cnt('least', a, 2)} & {cnt('most', b, 1)}",
    ),
    ("Go to {a} exactly twice, and avoid {b}.", lambda a, b, **_: f"{cnt('exactly', a, 2)} & G !{b}"),
    (
        "Visit {a} three or more times and {b} exactly once.",
        lambda a, b, **_: f"{cnt('least', a, 3)} & {cnt('exactly', b, 1)}",
    ),
    ("Go to {b}, and enter {a} no more than once.", lambda a, b, **_: f"F {b} & {cnt('most', a, 1)}"),
]

P["coordination"] = [
    ("Visit {a} and {b}.", "F {a} & F {b}"),
    ("Go to {a}, {b} and {c} in any order.", "F {a} & F {b} & F {c}"),
    ("Reach {a}, and also reach {b}.", "F {a} & F {b}"),
    ("Go to {a} as well as {b}.", "F {a} & F {b}"),
    ("Go to {a} or {b}.", "F({a} | {b})"),
    ("Visit either {a} or {b}.", "F({a} | {b})"),
    ("Visit one of {a} and {b}.", "F({a} | {b})"),
    ("Go to {a}, then {b}, then {c}.", "F({a} & F({b} & F {c}))"),
    ("First go to {a}, next {b}, and finally {c}.", "F({a} & F({b} & F {c}))"),
    ("Visit {a}, {b}, {c} and {d}, in that order.", "F({a} & F({b} & F({c} & F {d})))"),
    ("Visit {a} and {b} in this order.", "F({a} & F {b})"),
    ("Visit {a} and then {b}, and avoid {c}.", "F({a} & F {b}) & G !{c}"),
    ("Go to {a} or {b}, and then to {c}.", "F(({a} | {b}) & F {c})"),
    ("Visit {a} and {b} but not {c}.", "F {a} & F {b} & G !{c}"),
    ("Neither enter {a} nor {b}.", "G !{a} & G !{b}"),
    ("Go to {a} and avoid both {b} and {c}.", "F {a} & G !{b} & G !{c}"),
    ("Go to {a}, and stay away from {b} and {c}.", "F {a} & G !{b} & G !{c}"),
    ("Patrol {a} and {b}.", "G F {a} & G F {b}"),
    ("Keep visiting {a}, {b} and {c}.", "G F {a} & G F {b} & G F {c}"),
    ("Go to {a} and {b}, then {c}.", "F({a} & F {c}) & F({b} & F {c})"),
    ("Visit {a} and {b}, and finish at {c}, staying there.", "F({a} & F G {c}) & F({b} & F G {c})"),
]

P["permission"] = [
    ("Go to {a}. Then you may go to {b}.", "F {a}"),
    ("Visit {a}; you may pass through {b} on the way.", "F {a}"),
    ("Go to {a}. You are allowed to go through {b}.", "F {a}"),
    ("Reach {a}. Feel free to cross {b}.", "F {a}"),
    ("Go to {a}; using {b} on the way is allowed.", "F {a}"),
    ("You can visit {b} if you want, but you have to visit {a}.", "F {a}"),
    ("You may go to {b} or {c}, but you must go to {a}.", "F {a}"),
    ("You are permitted to enter {b}. Go to {a}.", "F {a}"),
    ("Head to {a}; you are free to visit {b} as well.", "F {a}"),
    ("Go to {a}. If you like, you may also enter {b}.", "F {a}"),
    ("Visit {a} and then {c}; you may stop at {b} at any time.", "F({a} & F {c})"),
    ("Avoid {b} until you reach {a}; after that you may enter {b}.", "!{b} U {a}"),
    ("Stay out of {b} until {a} is reached; from then on {b} is allowed.", "!{b} U {a}"),
    ("Visit {a}, and keep out of {b} before that; afterwards you may enter {b}.", "!{b} U {a}"),
    ("Never enter {b}, but you may go into {c}, and you must reach {a}.", "F {a} & G !{b}"),
    ("Reach {a} while avoiding {b}; {c} may be used.", "F {a} & G !{b}"),
    ("Go to {a} and then {b}. You may go through {c}.", "F({a} & F {b})"),
]

P["conditional"] = [
    ("If you are in {a}, do not leave.", "G({a} -> G {a})"),
    ("If you are ever in {a}, stay there.", "G({a} -> G {a})"),
    ("If you find yourself in {a}, do not leave it.", "G({a} -> G {a})"),
    ("If you enter {a}, go to {b} afterwards.", "G({a} -> F {b})"),
    ("In case you pass through {a}, go to {b} later.", "G({a} -> F {b})"),
    ("Should you enter {a}, make sure to visit {b} afterwards.", "G({a} -> F {b})"),
    ("If you visit {a}, then {b} must be visited afterwards.", "G({a} -> F {b})"),
    ("If you visit {a}, visit {b} right away.", "G({a} -> X {b})"),
    ("If you ever get to {a}, head to {b} immediately.", "G({a} -> X {b})"),
    ("If you go into {a}, never go to {b} afterwards.", "G({a} -> G !{b})"),
    ("If you reach {a}, you must not enter {b} from then on.", "G({a} -> G !{b})"),
    ("If you have been to {a}, stay out of {b} for the rest of the task.", "G({a} -> G !{b})"),
    ("Go to {c}, and if you are in {a}, go to {b} right after.", "F {c} & G({a} -> X {b})"),
    ("Visit {c}; if you enter {a} on the way, go to {b} later.", "F {c} & G({a} -> F {b})"),
    ("Reach {c}. If you are in {a}, do not leave.", "F {c} & G({a} -> G {a})"),
]

P["unless"] = [
    ("Never enter {b} unless you have already visited {a}.", "(!{b} U {a}) | G !{b}"),
    ("Do not go into {b} unless you have been to {a} first.", "(!{b} U {a}) | G !{b}"),
    ("Stay out of {b} unless {a} has been visited.", "(!{b} U {a}) | G !{b}"),
    ("Keep out of {b} unless you have passed through {a}.", "(!{b} U {a}) | G !{b}"),
    ("{B} is off limits unless you have visited {a}.", "(!{b} U {a}) | G !{b}"),
    ("You may not enter {b} unless you have reached {a} before.", "(!{b} U {a}) | G !{b}"),
    ("Unless you have been to {a}, do not enter {b}.", "(!{b} U {a}) | G !{b}"),
    ("Stay in {a} unless you reach {b}.", "({a} U {b}) | G {a}"),
    ("Remain in {a} unless you get to {b}.", "({a} U {b}) | G {a}"),
    ("Unless {a} has been reached, stay in {b}.", "({b} U {a}) | G {b}"),
    ("Avoid {b} unless you have visited {a}, and go to {c}.", "F {c} & ((!{b} U {a}) | G !{b})"),
    ("Go to {c}, and do not visit {b} unless you have visited {a}.", "F {c} & ((!{b} U {a}) | G !{b})"),
    ("Do not enter {b} unless you have first gone to {a}, and visit {b}.", "(!{b} U {a}) & F {b}"),
]

P["come-back"] = [
    ("Go to {a} and then come back.", "F({a} & F {s})"),
    ("Visit {a}, then return to where you started.", "F({a} & F {s})"),
    ("Drive to {a} and come back afterwards.", "F({a} & F {s})"),
    ("Go to {a} and return.", "F({a} & F {s})"),
    ("Go over to {a} and then head back to your starting point.", "F({a} & F {s})"),
    ("Travel to {a} and back.", "F({a} & F {s})"),
    ("Make a round trip to {a}.", "F({a} & F {s})"),
    ("Go to {a}; when you are done, come back to where you began.", "F({a} & F {s})"),
    ("Go to {a} and {b}, then come back.", "F({a} & F {s}) & F({b} & F {s})"),
    ("Go to {a}, then {b}, and then come back to {st}.", "F({a} & F({b} & F {s}))"),
    ("Visit {a}, avoid {b}, and come back.", "F({a} & F {s}) & G !{b}"),
    ("Go to {a}, then return to {st}.", "F({a} & F {s})"),
]

P["ordering"] = [
    ("Do not visit {b} until you have visited {a}, and do visit {b}.", "(!{b} U {a}) & F {b}"),
    ("Visit {b}, but only after {a}.", "(!{b} U {a}) & F {b}"),
    ("Go to {b} only after you have been to {a}.", "(!{b} U {a}) & F {b}"),
    ("You must reach {b}, but you cannot enter {b} before visiting {a}.", "(!{b} U {a}) & F {b}"),
    ("Get to {b}; {b} must not be entered before {a}.", "(!{b} U {a}) & F {b}"),
    ("Do not enter {b} before {a}; {b} must be visited.", "(!{b} U {a}) & F {b}"),
    ("Visit {a} before you ever set foot in {b}, and go to {b}.", "(!{b} U {a}) & F {b}"),
    (
        "Visit {a} and then {b}; do not enter {b} before {a}, and do not go back to {a} before reaching {b}.",
        "(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))",
    ),
    (
        "First {a}, then {b}, each only once before the next: "
        "no {b} before {a}, and no second visit to {a} before {b}.",
        "(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))",
    ),
    (
        "Reach {a} once, then {b}; never reach {b} first and never return to {a} on the way to {b}.",
        "(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))",
    ),
    (
        "Go to {a} a single time and then to {b}, never visiting {b} before {a}.",
        "(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))",
    ),
    (
        "Visit {a} exactly once before going to {b}, and do not enter {b} until you have been to {a}.",
        "(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))",
    ),
    ("Go to {a} first and {b} second.", "F({a} & F {b})"),
]

# typos: (text, formula); {a_t} is the place's name with two inner letters swapped
P["typo"] = [
    ("Vist {a}.", "F {a}"),
    ("Visti {a} and then {b}.", "F({a} & F {b})"),
    ("Go to {a} adn then {b}.", "F({a} & F {b})"),
    ("Go to {a} and then {b}, and aviod {c}.", "F({a} & F {b}) & G !{c}"),
    ("Nevre enter {a}.", "G !{a}"),
    ("Stay in {b} untill you reach {a}.", "{b} U {a}"),
    ("Viist {a} and {b}.", "F {a} & F {b}"),
    ("Patorl {a}.", "G F {a}"),
    ("Go to {a} and stya there.", "F G {a}"),
    ("Reahc {a} and avodi {b}.", "F {a} & G !{b}"),
    ("Go to {a} thne {b}.", "F({a} & F {b})"),
    ("Go to {a_t}.", "F {a}"),
    ("Visit {a_t}, then {b_t}.", "F({a} & F {b})"),
    ("Never enter {a_t}.", "G !{a}"),
    ("Keep visting {a}.", "G F {a}"),
    ("Go to {a} and remian there.", "F G {a}"),
]
ACCENTED: list[tuple[str, str, list[str]]] = [
    ("Go to the café.", "F cafe", ["cafe", "office", "lobby"]),
    ("Visit the café and then the lobby.", "F(cafe & F lobby)", ["cafe", "office", "lobby"]),
    ("Never enter the café.", "G !cafe", ["cafe", "kitchen"]),
    ("Go to the crêperie, avoiding the kitchen.", "F creperie & G !kitchen", ["creperie", "kitchen", "hall"]),
    ("Visit the Crêperie twice or more.", str(at_least(parse("creperie"), 2)), ["creperie", "hall"]),
    ("Go to the naïve art gallery.", "F naive_art_gallery", ["naive_art_gallery", "cafe"]),
    ("Patrol the café and the hall.", "G F cafe & G F hall", ["cafe", "hall", "office"]),
    ("Go to the résidence and stay there.", "F G residence", ["residence", "garden"]),
    ("Reach the Señora's garden, then the café.", "F(senoras_garden & F cafe)", ["senoras_garden", "cafe"]),
    ("Visit the résumé room.", "F resume_room", ["resume_room", "office"]),
]

# ---------------------------------------------------------------------------------------
# many-place maps: (name, proper name, kind); phrases are the proper name, its first word
# (with and without the suffix) and "the <kind>" when the kind is unique on the map.
MAPS: dict[str, list[tuple[str, str, str]]] = {
    "harbour_city": [
        ("rosas_bakery", "Rosa's Bakery", "bakery"),
        ("marlow", "Marlow Grand Hotel", "hotel"),
        ("juniper_hotel", "Hotel Juniper", "hotel"),
        ("corvo", "Corvo Coffee Roasters", "coffee shop"),
        ("quayside_pharmacy", "Quayside Pharmacy", "pharmacy"),
        ("anchor_pub", "The Anchor Pub", "pub"),
        ("lantern_books", "Lantern Books", "bookstore"),
        ("tidewater_museum", "Tidewater Maritime Museum", "museum"),
        ("gull_point_lighthouse", "Gull Point Lighthouse", "lighthouse"),
        ("pier_nine", "Pier Nine", "pier"),
        ("ferry_terminal", "Harbour Ferry Terminal", "ferry terminal"),
        ("st_brannocks", "St Brannock's Church", "church"),
        ("kestrel_park", "Kestrel Park", "park"),
        ("saltmarsh_school", "Saltmarsh Primary School", "school"),
        ("harbour_police", "Harbour Police Station", "police station"),
        ("fire_station_3", "Fire Station 3", "fire station"),
        ("driftwood_cinema", "Driftwood Cinema", "cinema"),
        ("golden_wok", "Golden Wok", "Chinese restaurant"),
        ("trattoria_vela", "Trattoria Vela", "Italian restaurant"),
        ("el_faro", "El Faro Taqueria", "Mexican restaurant"),
        ("nettle_grocers", "Nettle & Sons Grocers", "grocery store"),
        ("brine_fish_market", "Brine Street Fish Market", "fish market"),
        ("copperfield_bank", "Copperfield Savings Bank", "bank"),
        ("harbour_post_office", "Harbour Post Office", "post office"),
        ("seaglass_gallery", "Seaglass Gallery", "art gallery"),
        ("wharf_gym", "Wharf Street Gym", "gym"),
        ("mariners_hospital", "Mariners' General Hospital", "hospital"),
        ("thistle_laundromat", "Thistle Laundromat", "laundromat"),
        ("orca_aquarium", "Orca Bay Aquarium", "aquarium"),
        ("beacon_library", "Beacon Hill Library", "library"),
        ("cobble_market", "Cobblestone Market Hall", "market hall"),
        ("ridley_garage", "Ridley's Garage", "car repair shop"),
        ("plover_florist", "Plover Florist", "florist"),
        ("hartwell_tower", "Hartwell Tower", "office building"),
        ("dune_boutique", "Dune Boutique", "clothing store"),
        ("kelp_sushi", "Kelp Sushi Bar", "Japanese restaurant"),
        ("harbour_station", "Harbour Road Station", "train station"),
        ("mossgate_cemetery", "Mossgate Cemetery", "cemetery"),
        ("tern_playground", "Tern Lane Playground", "playground"),
        ("windlass_brewery", "Windlass Brewery", "brewery"),
    ],
    "campus": [
        ("hale_library", "Hale Library", "library"),
        ("ostrom_hall", "Ostrom Hall", "dormitory"),
        ("birch_hall", "Birch Hall", "dormitory"),
        ("varga_center", "Varga Science Center", "science building"),
        ("emery_gym", "Emery Gymnasium", "gym"),
        ("quinlan_union", "Quinlan Student Union", "student union"),
        ("pell_auditorium", "Pell Auditorium", "auditorium"),
        ("north_lot", "North Parking Lot", "parking lot"),
        ("south_lot", "South Parking Lot", "parking lot"),
        ("campus_health", "Campus Health Clinic", "clinic"),
        ("reyes_admin", "Reyes Administration Building", "administration building"),
        ("lark_cafe", "Lark Cafe", "cafe"),
        ("greenhouse", "Tillman Greenhouse", "greenhouse"),
        ("observatory", "Mercer Observatory", "observatory"),
        ("arts_annex", "Delacroix Arts Annex", "art studio"),
        ("boathouse", "Crew Boathouse", "boathouse"),
        ("bell_tower", "Aldous Bell Tower", "bell tower"),
        ("main_quad", "Main Quad", "lawn"),
        ("security_office", "Campus Security Office", "security office"),
        ("bookstore", "Campus Bookstore", "bookstore"),
        ("mensa", "Fenwick Dining Commons", "dining hall"),
        ("track", "Osei Track", "running track"),
        ("chapel", "Wren Chapel", "chapel"),
        ("engineering", "Kovacs Engineering Hall", "engineering building"),
        ("visitor_center", "Visitor Center", "information desk"),
    ],
    "mall": [
        ("atrium", "Central Atrium", "atrium"),
        ("food_court", "Food Court", "food court"),
        ("lumen_electronics", "Lumen Electronics", "electronics store"),
        ("pine_shoes", "Pine & Pebble Shoes", "shoe store"),
        ("marigold_toys", "Marigold Toys", "toy store"),
        ("ashby_books", "Ashby Books", "bookstore"),
        ("velvet_fashion", "Velvet Lane Fashion", "clothing store"),
        ("north_fashion", "Northwind Outfitters", "outdoor store"),
        ("cinema_12", "Starline Cinema 12", "cinema"),
        ("fountain", "Mirror Fountain", "fountain"),
        ("restrooms_east", "East Restrooms", "restroom"),
        ("restrooms_west", "West Restrooms", "restroom"),
        ("info_desk", "Information Desk", "information desk"),
        ("garage_entrance", "Parking Garage Entrance", "garage entrance"),
        ("hana_noodles", "Hana Noodle House", "noodle restaurant"),
        ("brasa_grill", "Brasa Grill", "steakhouse"),
        ("optics", "Clearview Optics", "optician"),
        ("pharmacy", "Wellspring Pharmacy", "pharmacy"),
        ("jewellery", "Ortega Jewellers", "jewellery store"),
        ("arcade", "Pixel Arcade", "arcade"),
        ("bank_branch", "Fairmont Bank", "bank"),
        ("phone_repair", "QuickFix Phone Repair", "phone repair shop"),
        ("pet_store", "Whisker Pet Supplies", "pet store"),
        ("tea_house", "Jade Leaf Tea House", "tea shop"),
        ("gym_mall", "Pulse Fitness", "gym"),
        ("kids_play", "Little Harbor Play Area", "play area"),
        ("florist", "Bloom & Twig", "florist"),
        ("stationery", "Inkwell Stationery", "stationery store"),
        ("hair_salon", "Clip Joint Salon", "hair salon"),
        ("supermarket", "Greenbasket Supermarket", "supermarket"),
    ],
    "distribution_center": [(f"aisle_{k}", f"Aisle {k}", "storage aisle") for k in range(1, 49)]
    + [
        ("dock_a", "Dock A", "loading dock"),
        ("dock_b", "Dock B", "loading dock"),
        ("pack_line", "Packing Line", "packing station"),
        ("freezer", "Freezer Room", "cold store"),
        ("charger", "Charging Corner", "charging station"),
        ("returns", "Returns Cage", "returns area"),
        ("foreman_office", "Foreman's Office", "office"),
        ("break_room", "Break Room", "break room"),
        ("hazmat", "Hazmat Store", "hazardous goods store"),
        ("quality_lab", "Quality Lab", "inspection lab"),
    ],
}


# Shapes added with the grammar's general constructions (adverb placement, subject
# pronouns, "them", "followed by", "A, B, then C", predicates, ellipsis, bounded
# permissions); emitted after the lines above so those keep their places.
STRICT_AB = "(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))"
GENERAL: dict[str, list[tuple[str, Ltl]]] = {
    "coordination": [
        ("Go first to {a}, then to {b}.", "F({a} & F {b})"),
        ("{A}, {b}, then {c}.", "F({a} & F({b} & F {c}))"),
        ("Head to {a}, {b}, then {c}.", "F({a} & F({b} & F {c}))"),
        ("Go to {a} followed by {b}.", "F({a} & F {b})"),
        ("Visit {a}. Also, visit {b}.", "F {a} & F {b}"),
        ("Go to {a} or {b} or {c}.", "F({a} | {b} | {c})"),
        ("Go to any one of {a}, {b}, {c}.", "F({a} | {b} | {c})"),
        ("Go to {a} and {b} and keep visiting them.", "G F {a} & G F {b}"),
        ("Your next stop is {a}.", "F {a}"),
        ("Make a stop at {a}, then go to {b}.", "F({a} & F {b})"),
        ("You should visit {a}, and you should then visit {b}.", "F({a} & F {b})"),
        ("It must go to {a}.", "F {a}"),
    ],
    "passive": [
        ("Make sure that {a} is never entered.", "G !{a}"),
        ("Ensure {a} and {b} both get visited.", "F {a} & F {b}"),
        ("{A} is off limits, and so is {b}.", "G !{a} & G !{b}"),
        ("{A} gets visited first, then {b}.", "F({a} & F {b})"),
        ("{A} is your final destination.", "F {a}"),
    ],
    "negation-scope": [
        ("Never enter {a} nor {b}.", "G !{a} & G !{b}"),
        ("I do not want you to go into {a}.", "G !{a}"),
        ("You may never enter {a}.", "G !{a}"),
        ("Head to {a} but not through {b}.", "F {a} & G !{b}"),
    ],
    "trailing-clause": [
        ("Get to {a} without passing through {b} at any point.", "F {a} & G !{b}"),
        ("Reach {a} as long as you never enter {b}.", "F {a} & G !{b}"),
        ("Go to {a} as long as you avoid {b}.", "F {a} & G !{b}"),
        ("Wait in {a} until it gets to {b}.", "{a} U {b}"),
        ("Go to {a} only once you have been to {b}.", "(!{a} U {b}) & F {a}"),
    ],
    "fronted-clause": [
        ("Always, you must stay out of {a}.", "G !{a}"),
        ("Eventually you should get to {a}.", "F {a}"),
        ("Go to {a}. Once you arrive, head to {b}.", "F({a} & F {b})"),
        ("When you are done with {a}, go to {b}.", "F({a} & F {b})"),
        ("From {a}, head to {b}.", "F({a} & F {b})"),
        ("On your way to {a}, stay away from {b}.", "F {a} & G !{b}"),
    ],
    "quantified-event": [
        ("A visit to {a} must always be followed by a visit to {b}.", "G({a} -> F {b})"),
        ("Visiting {a} must be followed by visiting {b}.", "G({a} -> F {b})"),
    ],
    "counting": [
        ("Visit {a} three times at most.", lambda a, **_: at_most_f(a, 3)),
        ("Go to {a} once and only once.", "F {a} & !F({a} & F(!{a} & F {a}))"),
        ("You can visit {a} at most once.", "!F({a} & F(!{a} & F {a}))"),
        ("You may go to {a} no more than twice.", lambda a, **_: at_most_f(a, 2)),
    ],
    "ordering": [
        ("Go to {a} and then {b}, entering each only once.", STRICT_AB),
        ("Visit {a}, then {b}, visiting each of them only once.", STRICT_AB),
    ],
    "permission": [
        ("You may go to {a} only after you have visited {b}.", "!{a} W {b}"),
        ("You can enter {a}, but only once {b} has been visited.", "!{a} W {b}"),
    ],
}
GENERAL_REFUSE: list[tuple[str, list[str] | str]] = [
    ("Go to g1, but only after visiting g2, and stay there.", ["g1", "g2", "g3"]),
    ("Visit g2 exactly once and then g1 exactly once.", ["g1", "g2", "g3"]),
    ("Keep visiting them.", ["g1", "g2"]),
    ("Visit the kitchen; it is off limits.", ["kitchen", "office"]),
    ("Visit the lab twice, then go to the office.", ["lab", "office", "hall"]),
]


GENERAL2: dict[str, list[tuple[str, Ltl]]] = {
    "ordering": [
        ("Visit {a} first, and only then go to {b}.", "(!{b} U {a}) & F {b}"),
        ("First {a}, and only then {b}.", "(!{b} U {a}) & F {b}"),
        ("Do not go to {a} till after {b}.", "(!{a} U {b}) & F {a}"),
        ("Go to {a}. Before that, go to {b}.", "F({b} & F {a})"),
        ("Reach {a}; visit {b} beforehand.", "F({b} & F {a})"),
        ("{A} comes after {b}.", "F({b} & F {a})"),
        ("{A} comes first, then {b}.", "F({a} & F {b})"),
    ],
    "coordination": [
        ("Visit {a}, {b} and {c} in this exact order.", "F({a} & F({b} & F {c}))"),
        ("Go to {a} but skip {b}.", "F {a} & G !{b}"),
    ],
}


GENERAL3: dict[str, list[tuple[str, Ltl]]] = {
    "negation-scope": [
        ("go to {a} then go to {b} dont go to {c}", "F({a} & F {b}) & G !{c}"),
        ("Do not go into {a} at all.", "G !{a}"),
        ("Don't fly over {a}.", "G !{a}"),
        ("Go to {a} without visiting {b} first.", "(!{b} U {a}) & F {a}"),
    ],
    "coordination": [
        ("Land on {a} and stay there.", "F G {a}"),
        ("Go to {a}. Then to {b}.", "F({a} & F {b})"),
        ("Fly over {a} to {b}.", "F({a} & F {b})"),
    ],
}


GENERAL4: dict[str, list[tuple[str, Ltl]]] = {
    "negation-scope": [
        ("At no point should you enter {a}.", "G !{a}"),
        ("You should not at any point go into {a}.", "G !{a}"),
    ],
    "coordination": [
        ("Go to {a} and from there to {b}.", "F({a} & F {b})"),
        ("Head for {a}, then make for {b}.", "F({a} & F {b})"),
        ("It is essential to reach {a}.", "F {a}"),
    ],
    "ordering": [
        ("Go to {a} and stay there, but not before {b}.", "(!{a} U {b}) & F G {a}"),
        ("Reach {a} and remain there, but not before you have visited {b}.", "(!{a} U {b}) & F G {a}"),
    ],
}


# Shapes in the register of crowd-written commands (lower case, no final punctuation, run-on
# clauses, "then" chains, informal modal frames, repeated adverbs), added with the grammar
# constructions they exercise; emitted last, in lower case, so the lines above keep their places.
def _lst(kind: str, a: str, n: int) -> str:
    return cnt(kind, a, n)


GENERAL5: dict[str, list[tuple[str, Ltl]]] = {
    "coordination": [
        ("you gotta get to {a} at some point", "F {a}"),
        ("head on over to {a} and then {b}", "F({a} & F {b})"),
        ("go to {a} then {b} then {c}", "F({a} & F({b} & F {c}))"),
        ("at some point visit {a} and then at some point {b}", "F({a} & F {b})"),
        ("go to {a} and once you are there go to {b}", "F({a} & F {b})"),
        ("visit {a} and when you get there head to {b}", "F({a} & F {b})"),
        ("go to {a} and then go to {b} after", "F({a} & F {b})"),
        ("keep visiting {a} {b} and {c}", "G F {a} & G F {b} & G F {c}"),
        ("go to {a} {b} or {c}", "F({a} | {b} | {c})"),
        ("go to {a} go to {b}", "F({a} & F {b})"),
        ("visit {a} go to {b} then go to {c}", "F({a} & F({b} & F {c}))"),
        ("go to {a} you have to go to {b} after that", "F({a} & F {b})"),
        ("head to {a} keep away from {b}", "F {a} & G !{b}"),
        ("go to {a} go to {b} and stay there", "F({a} & F G {b})"),
        ("keep going between {a} and {b}", "G F {a} & G F {b}"),
        ("cycle between {a} and {b}", "G F {a} & G F {b}"),
        ("first go to {a} and after you have done that go to {b}", "F({a} & F {b})"),
        ("go to {b} passing through {a}", "F({a} & F {b})"),
        ("find {a}", "F {a}"),
        ("visit {a} and {b} and {c}", "F {a} & F {b} & F {c}"),
        ("keep visiting {a} and {b} and {c}", "G F {a} & G F {b} & G F {c}"),
    ],
    "permission": [
        ("you can only enter {b} after visiting {a}", "(!{b} U {a}) | G !{b}"),
        ("you may only go to {b} once you have been to {a}", "(!{b} U {a}) | G !{b}"),
        ("you can only enter {b} right after {a}", "G(X {b} -> {a})"),
    ],
    "fronted-clause": [
        ("whenever you visit {a} then go to {b}", "G({a} -> F {b})"),
        ("if you ever go to {a} then you have to go to {b} at some point", "G({a} -> F {b})"),
    ],
    "negation-scope": [
        ("make sure not to enter {a}", "G !{a}"),
        ("try not to go to {a} at all", "G !{a}"),
        ("under no circumstance enter {a}", "G !{a}"),
        ("go to {a} but make sure you do not go through {b}", "F {a} & G !{b}"),
        ("you should go to {a} but on your way there do not go into {b}", "F {a} & G !{b}"),
    ],
    "ordering": [
        ("make sure not to visit {b} until you have been to {a}", "(!{b} U {a}) & F {b}"),
        ("go to {a} and stay there but not until you have visited {b}", "(!{a} U {b}) & F G {a}"),
        ("eventually stay in {a} forever but only after visiting {b}", "(!{a} U {b}) & F G {a}"),
        ("go to {b}, not until you have been to {a} though", "(!{b} U {a}) & F {b}"),
        ("go to {a} and then {b} in that order only once each", STRICT_AB),
        ("visit {a} then {b} each only once in this order", STRICT_AB),
        ("visit {a} then {b} but only once each", STRICT_AB),
        ("go to {a} and {b} strictly in that order, each only once", STRICT_AB),
    ],
    "trailing-clause": [
        ("stay put in {a} until you reach {b}", "{a} U {b}"),
        ("keep staying in {a} until you get to {b}", "{a} U {b}"),
        ("hang out in {a} until you reach {b}", "{a} U {b}"),
        ("be in {a} the whole time until you make it to {b}", "{a} U {b}"),
        ("go to {a} and stay put", "F G {a}"),
        ("get to {a} and stay put there", "F G {a}"),
        ("go to {a} stay there", "F G {a}"),
    ],
    "counting": [
        ("{a} can be visited at most 3 times", lambda a, **_: _lst("most", a, 3)),
        ("go to {a} three times exactly", lambda a, **_: _lst("exactly", a, 3)),
        ("visit {a} exactly twice no more no less", lambda a, **_: _lst("exactly", a, 2)),
        ("visit {a} twice no more and no less", lambda a, **_: _lst("exactly", a, 2)),
        ("visit {a} at the very least twice", lambda a, **_: _lst("least", a, 2)),
        ("visit {a} twice at the very most", lambda a, **_: _lst("most", a, 2)),
        ("{a} may be entered no more than twice", lambda a, **_: _lst("most", a, 2)),
        ("make two visits to {a}", lambda a, **_: _lst("least", a, 2)),
        ("make at least 3 trips to {a}", lambda a, **_: _lst("least", a, 3)),
    ],
    "quantified-event": [
        ("every single time you go to {a} go to {b} at some point after", "G({a} -> F {b})"),
        ("go to {b} after you visit {a} each time", "G({a} -> F {b})"),
        ("once you get to {a} go to {b} every single time", "G({a} -> F {b})"),
        ("after every time you enter {a} go to {b} eventually", "G({a} -> F {b})"),
        ("each time that you visit {a} you need to visit {b} later", "G({a} -> F {b})"),
    ],
    "right-after": [
        ("whenever you go to {a} go to {b} right after that", "G({a} -> X {b})"),
        ("every time you visit {a} go to {b} straight after", "G({a} -> X {b})"),
        ("each time you enter {a} go directly to {b} after", "G({a} -> X {b})"),
        ("if you ever go to {a} go straight to {b} right after", "G({a} -> X {b})"),
        ("go to {a} and right after that go to {b}", "F({a} & X {b})"),
        ("as soon as you visit {a} go straight to {b}, every time", "G({a} -> X {b})"),
        ("go to {b} right after {a}, never at any other time", "G(({a} -> X {b}) & (X {b} -> {a}))"),
        ("every time you visit {a} go to {b} right after, and only go to {b} right after {a}",
         "G(({a} -> X {b}) & (X {b} -> {a}))"),
        ("only go to {b} straight after {a}, and always go there straight after {a}",
         "G(({a} -> X {b}) & (X {b} -> {a}))"),
    ],
}


def at_most_f(a: str, n: int) -> str:
    f = f"F {a}"
    for _ in range(n):
        f = f"F({a} & F(!{a} & {f}))"
    return f"!{f}"


def write_maps() -> dict[str, list[dict[str, str]]]:
    """Write each many-place map as an ltlplan map file (regions on a grid)."""
    out = {}
    for mname, places in MAPS.items():
        cols = 8
        rows = (len(places) + cols - 1) // cols
        regions = []
        for k, (name, proper, kind) in enumerate(places):
            i, j = k % cols, k // cols
            x, y = 1.0 + 2.0 * i, 1.0 + 2.0 * j
            regions.append(
                {"name": name, "rect": [x, y, x + 1.0, y + 1.0], "description": f"{proper} ({kind})"}
            )
        doc = {
            "schema_version": 1,
            "name": mname,
            "description": f"{len(places)} places with proper names and kinds, for the English challenge set",
            "workspace": {"rect": [0.0, 0.0, 2.0 * cols + 1.0, 2.0 * rows + 1.0]},
            "start": [0.5, 0.5],
            "regions": regions,
        }
        (HERE / "maps" / f"{mname}.json").write_text(json.dumps(doc, indent=1) + "\n")
        out[mname] = regions
    return out


def _kind_counts(places: list[tuple[str, str, str]]) -> dict[str, int]:
    c: dict[str, int] = {}
    for _n, _p, kind in places:
        c[kind] = c.get(kind, 0) + 1
    return c


_SUFFIXES = (
    " Hotel",
    " Coffee Roasters",
    " Pharmacy",
    " Pub",
    " Books",
    " Maritime Museum",
    " Lighthouse",
    " Church",
    " Park",
    " Primary School",
    " Cinema",
    " Taqueria",
    " Grocers",
    " Savings Bank",
    " Gallery",
    " Sushi Bar",
    " Brewery",
    " Florist",
    " Boutique",
    " Library",
    " Hall",
    " Center",
    " Gymnasium",
    " Auditorium",
    " Observatory",
    " Tea House",
    " Noodle House",
    " Grill",
    " Toys",
    " Electronics",
    " Jewellers",
    " Arcade",
    " Supermarket",
    " Stationery",
    " Salon",
)


def place_phrases(places: list[tuple[str, str, str]]) -> dict[str, list[str]]:
    """The ways a sentence may name each place (without a leading article for proper names)."""
    kinds = _kind_counts(places)
    out: dict[str, list[str]] = {}
    for name, proper, kind in places:
        ph = [proper]
        base = proper[4:] if proper.startswith("The ") else proper
        for suf in _SUFFIXES:
            if base.endswith(suf) and len(base) > len(suf) + 2:
                short = base[: -len(suf)]
                if short.lower() not in ("st", "the", "visitor"):
                    ph.append(short)
                break
        if proper.startswith("The "):
            ph.append("the " + base)
        if kinds[kind] == 1:
            ph.append("the " + kind)
        out[name] = ph
    return out


MANY: list[tuple[str, Ltl]] = [
    ("Go to {a}.", "F {a}"),
    ("Take me to {a}.", "F {a}"),
    ("Stop by {a}, then head to {b}.", "F({a} & F {b})"),
    ("Visit {a} and {b} in any order.", "F {a} & F {b}"),
    ("Go to {a} but stay away from {b}.", "F {a} & G !{b}"),
    ("Never go near {a}.", "G !{a}"),
    ("{A} is off limits.", "G !{a}"),
    ("Go to {a} or {b}.", "F({a} | {b})"),
    ("First {a}, then {b}, and finally {c}.", "F({a} & F({b} & F {c}))"),
    ("Every visit to {a} must be followed by a visit to {b}.", "G({a} -> F {b})"),
    ("Keep visiting {a} and {b}.", "G F {a} & G F {b}"),
    ("Go to {b}, but not before you have gone to {a}.", "(!{b} U {a}) & F {b}"),
    ("Avoid {b} until you reach {a}.", "!{b} U {a}"),
    ("Visit {a} at most twice.", lambda a, **_: cnt("most", a, 2)),
    ("Go to {a} and stay there.", "F G {a}"),
    ("Once you have been to {a}, never enter {b}.", "G({a} -> G !{b})"),
]

# lines that must be refused: (text, regions or map name)
REFUSE: list[tuple[str, list[str] | str]] = [
    ("Go somewhere nice.", ["kitchen", "office"]),
    ("Visit the moon base.", ["g1", "g2"]),
    ("Drive to the zoo.", "harbour_city"),
    ("Go to the hotel.", "harbour_city"),
    ("Never enter the hotel.", "harbour_city"),
    ("Visit the restroom.", "mall"),
    ("Go to the parking lot.", "campus"),
    ("Avoid the dormitory.", "campus"),
    ("Go to the loading dock.", "distribution_center"),
    ("Visit the aisle.", "distribution_center"),
    ("Visit g7.", ["g1", "g2", "g3"]),
    ("Go there.", ["g1", "g2"]),
    ("Avoid it.", ["kitchen", "office"]),
    ("Do it again.", ["kitchen", "office"]),
    ("Stay.", ["lab", "hall"]),
    ("Take the package to the shelf.", ["kitchen", "office", "lab"]),
    ("Visit g1 or g2 and g3.", ["g1", "g2", "g3"]),
    ("Go to the kitchen or the office and the lab.", ["kitchen", "office", "lab"]),
    ("Visit g1 at least zero times.", ["g1", "g2"]),
    ("Go to the kitchen at most 0 times.", ["kitchen", "office"]),
    ("Enter aisle 3 zero times or more.", ["aisle_3", "aisle_4"]),
    (
        "Go to the lab.",
        [{"name": "lab_a", "description": "chemistry lab"}, {"name": "lab_b", "description": "biology lab"}],
    ),
    (
        "Visit the big room.",
        [{"name": "r1", "description": "big room"}, {"name": "r2", "description": "big room"}],
    ),
    ("Find the treasure.", ["g1", "g2", "g3"]),
    ("Go to the second floor.", ["kitchen", "office"]),
    ("Pick up the red box and bring it here.", ["kitchen", "office"]),
    ("Go to the car wash.", "mall"),
]


# ---------------------------------------------------------------------------------------
def _swap_typo(word: str, known: frozenset[str]) -> str | None:
    """The word with two inner letters swapped, when that is not an English word."""
    for i in range(1, len(word) - 2):
        t = word[:i] + word[i + 1] + word[i] + word[i + 2 :]
        if t != word and t not in known:
            return t
    return None


def _typo_surface(surface: str, known: frozenset[str]) -> str | None:
    words = surface.split()
    k = max(range(len(words)), key=lambda i: len(words[i]))
    if len(words[k]) < 5 or not words[k].isalpha():
        return None
    t = _swap_typo(words[k], known)
    if t is None:
        return None
    words[k] = t
    return " ".join(words)


def _fill(ltl: Ltl, names: dict[str, str]) -> str:
    if callable(ltl):
        return ltl(**names)
    return ltl.format(**names)


def build() -> list[dict]:
    from spellchecker import SpellChecker  # the typo generator checks its typos are not words

    english = frozenset(SpellChecker().word_frequency.dictionary)
    rng = random.Random(20261216)
    rows: list[dict] = []
    seen: set[str] = set()

    def emit(
        construction: str,
        text: str,
        ltl: str | None,
        regions: list | None = None,
        map_name: str | None = None,
        **extra,
    ) -> None:
        if text in seen:
            return
        seen.add(text)
        row = {
            "id": f"{construction}-{sum(r['construction'] == construction for r in rows) + 1:03d}",
            "construction": construction,
            "text": text,
            "ltl": ltl,
        }
        if map_name is not None:
            row["map"] = f"maps/{map_name}.json"
        else:
            row["regions"] = regions
        row.update(extra)
        rows.append(row)

    def instances(
        construction: str, phrasings: list[tuple[str, Ltl]], per: int, typo: bool = False, lower: bool = False
    ) -> None:
        for k, (text, ltl) in enumerate(phrasings):
            used_pools = [POOL_ORDER[(k + j) % len(POOL_ORDER)] for j in range(per)]
            for pool_name in used_pools:
                pool = POOLS[pool_name]
                picks = rng.sample(pool, 6)
                slots = dict(zip("abcd", picks[:4], strict=True))
                start = STARTS[(k + len(rows)) % len(STARTS)]
                surf = {x: s for x, (_n, s) in slots.items()}
                surf.update({x.upper(): cap(s) for x, s in list(surf.items())})
                surf["st"] = start[1]
                if typo:
                    for x in ("a", "b"):
                        t = _typo_surface(slots[x][1], english)
                        surf[f"{x}_t"] = t if t is not None else ""
                    if ("{a_t}" in text and not surf["a_t"]) or ("{b_t}" in text and not surf["b_t"]):
                        continue
                sentence = text.format(**surf)
                names = {x: n for x, (n, _s) in slots.items()}
                names["s"] = start[0]
                formula = _fill(ltl, names)
                used = [n for x, (n, _s) in slots.items() if "{" + x in text or "{" + x.upper() in text]
                regions: list = list(dict.fromkeys([*used, picks[4][0], picks[5][0]]))
                rng.shuffle(regions)
                if "{s}" in (ltl if isinstance(ltl, str) else ""):
                    regions.append({"name": start[0], "description": start[2]})
                emit(construction, sentence if lower else cap(sentence), formula, regions)

    instances("passive", P["passive"], 3)
    instances("fronted-clause", P["fronted-clause"], 3)
    instances("trailing-clause", P["trailing-clause"], 3)
    instances("negation-scope", P["negation-scope"], 3)
    instances("quantified-event", P["quantified-event"], 3)
    instances("right-after", P["right-after"], 4)
    counting = [(t, f) for t, f, _n in _count_phrasings()]
    instances("counting", counting, 1)
    instances("counting", COUNT_COMBOS, 3)
    instances("coordination", P["coordination"], 3)
    instances("permission", P["permission"], 3)
    instances("conditional", P["conditional"], 4)
    instances("unless", P["unless"], 4)
    instances("come-back", P["come-back"], 4)
    instances("ordering", P["ordering"], 4)
    instances("typo", P["typo"], 3, typo=True)
    for text, ltl, regions in ACCENTED:
        emit("typo", text, ltl, regions)

    # many-place maps
    for mname, places in MAPS.items():
        phrases = place_phrases(places)
        usable = [n for n in phrases if len(phrases[n]) > 0]
        for k, (text, ltl) in enumerate(MANY):
            for rep in range(2 if mname != "distribution_center" else 1):
                picks = rng.sample(usable, 3)
                surf = {}
                for x, n in zip("abc", picks, strict=True):
                    options = phrases[n]
                    surf[x] = options[(k + rep + len(n)) % len(options)]
                    surf[x.upper()] = cap(surf[x])
                sentence = text.format(**surf)
                names = dict(zip("abc", picks, strict=True))
                emit("many-place", cap(sentence), _fill(ltl, names), map_name=mname)

    for text, regs in REFUSE:
        if isinstance(regs, str):
            emit("refuse", text, None, map_name=regs, expect="refuse")
        else:
            emit("refuse", text, None, list(regs), expect="refuse")
    for construction, shapes in GENERAL.items():
        instances(construction, shapes, 3)
    for text, regs in GENERAL_REFUSE:
        emit("refuse", text, None, list(regs), expect="refuse")
    for construction, shapes in GENERAL2.items():
        instances(construction, shapes, 3)
    for construction, shapes in GENERAL3.items():
        instances(construction, shapes, 3)
    for construction, shapes in GENERAL4.items():
        instances(construction, shapes, 3)
    for construction, shapes in GENERAL5.items():
        instances(construction, shapes, 3, lower=True)
    return rows


def main() -> None:
    write_maps()
    rows = build()
    with open(HERE / "challenge.jsonl", "w", encoding="utf-8") as fh:
        for r in rows:
            fh.write(json.dumps(r, ensure_ascii=False) + "\n")
    counts: dict[str, int] = {}
    for r in rows:
        counts[r["construction"]] = counts.get(r["construction"], 0) + 1
    print(f"{len(rows)} lines")
    for k, v in counts.items():
        print(f"  {k:18} {v}")


if __name__ == "__main__":
    main()
