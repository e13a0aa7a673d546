"""The grammar translator (ltlplan.nl.grammar) on sentences written for these tests, one
group per construction with several phrasings each, checked by LTLf equivalence; and
abstention: leftover words and readings that differ give AmbiguousTaskError."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ltlplan.nl import (
    AmbiguousTaskError,
    TranslationError,
    UnknownReferenceError,
    translate,
)
from ltlplan.nl.grammar import (
    GRAMMAR,
    MAX_DERIVATIONS,
    _derivations,
    _expand_tree,
    _parser,
    lexicon,
    parse_lexicon,
    parse_task,
    prepare,
    terminals,
)
from ltlplan.nl.grounding import region_index
from ltlplan.nl.logic import equivalent, parse
from ltlplan.nl.normalize import tokenize

REGIONS = [
    "g1",
    "g2",
    "g3",
    "kitchen",
    "office",
    "hall",
    "lobby",
    "garden",
    {"name": "dock", "description": "the start area"},
]

CASES: dict[str, list[tuple[str, str]]] = {
    "imperatives and coordination": [
        ("Go to the office first and the garden second.", "F(office & F garden)"),
        ("Head over to the garden.", "F garden"),
        ("visit g3 and the lobby", "F g3 & F lobby"),
        ("go to the hall or the office", "F(hall | office)"),
        ("Go to either g1 or g2.", "F(g1 | g2)"),
        ("go to the office, then to the hall, and finally to g3", "F(office & F(hall & F g3))"),
        ("Walk to g2. After that, go to the lobby.", "F(g2 & F lobby)"),
        ("visit the garden, the hall and g1 in this order", "F(garden & F(hall & F g1))"),
        ("visit the garden and the hall in any order", "F garden & F hall"),
        ("Go to the lobby through the hall.", "F(hall & F lobby)"),
        ("go through g3 to the office", "F(g3 & F office)"),
    ],
    "avoidance and reach-avoid": [
        ("Neither enter the garden nor g3.", "G !garden & G !g3"),
        ("never enter the garden", "G !garden"),
        ("Stay away from the lobby at all times.", "G !lobby"),
        ("Do not go to g1 or g2.", "G !g1 & G !g2"),
        ("go to the office while avoiding the hall", "F office & G !hall"),
        ("reach g3 without passing through g2", "F g3 & G !g2"),
        ("Avoid the kitchen and head to the garden.", "F garden & G !kitchen"),
        ("do not go through the hall to the lobby", "F lobby & G !hall"),
    ],
    "passives and predicates": [
        ("The lobby and the hall are both off limits.", "G !lobby & G !hall"),
        ("The garden has to be visited first and the lobby afterwards.", "F(garden & F lobby)"),
        ("The office must never be left.", "G office"),
        ("Entering the hall is not allowed.", "G !hall"),
        ("Neither g1 nor g3 may be visited.", "G !g1 & G !g3"),
        ("The kitchen must always be avoided.", "G !kitchen"),
        ("The garden should be avoided.", "G !garden"),
        ("g2 is off limits.", "G !g2"),
        ("The hall is forbidden, and the office must be visited.", "F office & G !hall"),
        ("The lobby must never be entered.", "G !lobby"),
        ("Visit g1 and g2. The office has to be visited last.", "F(g1 & F office) & F(g2 & F office)"),
    ],
    "negation scope": [
        ("No visit to the garden is allowed.", "G !garden"),
        ("Do not go anywhere near the hall, but do reach g1.", "F g1 & G !hall"),
        ("Head to the lobby but never to the garden.", "F lobby & G !garden"),
        ("Visit g3, not the hall.", "F g3 & G !hall"),
        ("Not once may you enter the office.", "G !office"),
        ("Go to the office, but not before you have gone to the kitchen.", "(!office U kitchen) & F office"),
        ("Visit g2, but not before g1.", "(!g2 U g1) & F g2"),
        ("do not enter the hall before you have visited the garden", "(!hall U garden) & F hall"),
        ("Visit g3 before you ever enter the office, and go to the office.", "(!office U g3) & F office"),
        ("Never stop visiting the kitchen.", "G F kitchen"),
        ("do not stop visiting g3", "G F g3"),
        (
            "do not visit the garden more than twice",
            "!F(garden & F(!garden & F(garden & F(!garden & F garden))))",
        ),
    ],
    "until and as long as": [
        ("Walk to the garden, keeping out of g2 until you arrive.", "F garden & (!g2 U garden)"),
        ("head to g1, as long as you have been to the hall first", "(!g1 U hall) & F(hall & F g1)"),
        ("Remain in the lobby unless you reach g2.", "lobby W g2"),
        ("avoid the hall until you reach the office", "!hall U office"),
        ("Until you reach the office, avoid the hall.", "!hall U office"),
        ("stay out of g1 as long as you have not visited g2", "!g1 U g2"),
        ("remain in the lobby until you get to g3", "lobby U g3"),
        ("do not leave the garden until the kitchen is reached", "garden U kitchen"),
        ("don't go into the hall until you have been to the office", "(!hall U office) & F hall"),
        ("avoid g1 until you reach g2, then go to g3", "(!g1 U g2) & F(g2 & F g3)"),
        ("Until the garden has been visited, do not enter g3.", "(!g3 U garden) & F g3"),
        ("you are not allowed to enter the hall until you reach g1", "!hall U g1"),
        ("go to g2 and stay out of g1 as long as you have not visited g2", "F g2 & (!g1 U g2)"),
    ],
    "once, after and future avoidance": [
        ("After each visit to g1, avoid the hall forever.", "G(g1 -> G !hall)"),
        ("Following every visit to the lobby, you must never enter g2 again.", "G(lobby -> G !g2)"),
        ("Visit g2; once you have done so, stay away from g3.", "F g2 & G(g2 -> G !g3)"),
        ("Once the hall has been reached, the lobby may not be entered anymore.", "G(hall -> G !lobby)"),
        ("Once the kitchen is visited, the office must be avoided forever.", "G(kitchen -> G !office)"),
        ("once you have been to g1, never go to g2", "G(g1 -> G !g2)"),
        ("never enter the lobby after you have visited the hall", "G(hall -> G !lobby)"),
        ("After visiting the garden, go to the office.", "F(garden & F office)"),
        ("go to g3 after g1", "F(g1 & F g3)"),
        ("go to the office after visiting g1 and then g2", "F(g1 & F(g2 & F office))"),
    ],
    "responses and quantified events": [
        (
            "Enter the hall only directly after g1, and always directly after g1.",
            "G((g1 -> X hall) & (X hall -> g1))",
        ),
        (
            "Every time you are in g3, move straight into the lobby; never enter the lobby otherwise.",
            "G((g3 -> X lobby) & (X lobby -> g3))",
        ),
        (
            "The garden must be entered right after g2 and only right after g2.",
            "G((g2 -> X garden) & (X garden -> g2))",
        ),
        (
            "Right after the office comes g1, and g1 comes only right after the office.",
            "G((office -> X g1) & (X g1 -> office))",
        ),
        ("Every visit to g2 is to be followed straight away by a visit to g3.", "G(g2 -> X g3)"),
        ("Every entry into g2 should eventually be followed by a visit to the hall.", "G(g2 -> F hall)"),
        ("For each visit to the garden, visit the lobby later on.", "G(garden -> F lobby)"),
        ("Every visit to g3 must be followed by visits to g1 and g2.", "G(g3 -> F g1) & G(g3 -> F g2)"),
        ("if you visit the hall, then the office must be visited afterwards", "G(hall -> F office)"),
        ("Whenever you are in the lobby, move to g1 immediately after.", "G(lobby -> X g1)"),
        ("whenever you visit the kitchen, go to the office", "G(kitchen -> F office)"),
        ("go to g2 every time you reach g1", "G(g1 -> F g2)"),
        ("Every visit to the hall must be followed by a visit to the garden.", "G(hall -> F garden)"),
        ("each visit to g1 must be immediately followed by a visit to g2", "G(g1 -> X g2)"),
        ("after each visit to the lobby, go to g3", "G(lobby -> F g3)"),
        ("whenever you reach g1, go to g2 immediately", "G(g1 -> X g2)"),
        ("visit g2 right after g1, and only then", "G((g1 -> X g2) & (X g2 -> g1))"),
    ],
    "staying and patrolling": [
        ("stay in the garden", "G garden"),
        ("go to the office and stay there", "F G office"),
        ("reach g3 and never leave it", "F G g3"),
        ("eventually stay in the lobby forever", "F G lobby"),
        ("go to g1 while staying in the hall", "F g1 & G hall"),
        ("keep visiting g1 and g2", "G F g1 & G F g2"),
        ("patrol the garden", "G F garden"),
        ("visit the lobby infinitely often", "G F lobby"),
    ],
    "counting": [
        (
            "Make at least three visits to the garden.",
            "F(garden & F(!garden & F(garden & F(!garden & F garden))))",
        ),
        ("visit g1 at most twice", "!F(g1 & F(!g1 & F(g1 & F(!g1 & F g1))))"),
        (
            "go to the kitchen no more than twice",
            "!F(kitchen & F(!kitchen & F(kitchen & F(!kitchen & F kitchen))))",
        ),
        ("visit the hall at least 3 times", "F(hall & F(!hall & F(hall & F(!hall & F hall))))"),
        ("visit the hall three or more times", "F(hall & F(!hall & F(hall & F(!hall & F hall))))"),
        ("go to g2 two or fewer times", "!F(g2 & F(!g2 & F(g2 & F(!g2 & F g2))))"),
        ("visit g1 equal or less than twice", "!F(g1 & F(!g1 & F(g1 & F(!g1 & F g1))))"),
        (
            "visit the garden exactly twice",
            "F(garden & F(!garden & F garden)) & !F(garden & F(!garden & F(garden & F(!garden & F garden))))",
        ),
        ("visit the office only once", "F office & !F(office & F(!office & F office))"),
        ("go to the lobby twice", "F(lobby & F(!lobby & F lobby))"),
        ("visit g1 more than once", "F(g1 & F(!g1 & F g1))"),
        ("go to g1 at least once and g2 at most once", "F g1 & !F(g2 & F(!g2 & F g2))"),
    ],
    "strictly ordered": [
        ("visit g1 and g2 in this order, each only once", "(!g2 U g1) & F g2 & (!g1 U (g1 U (!g1 U g2)))"),
        # a count of one in a sequence counts the entries before the next place
        ("Enter the kitchen exactly once and then head to g3.", "F(kitchen & F g3) & (!kitchen U (kitchen U (!kitchen U g3)))"),
        (
            "Stop at the hall a single time, then go on to the garden; do not enter the garden before the hall.",
            "(!garden U hall) & F garden & (!hall U (hall U (!hall U garden)))",
        ),
        (
            "go to g2 only once and after that the lobby, then the office",
            "F(g2 & F(lobby & F office)) & (!g2 U (g2 U (!g2 U lobby)))",
        ),
        (
            "Enter the hall a single time before you go to the garden, and keep out of the garden until the hall.",
            "(!garden U hall) & F garden & (!hall U (hall U (!hall U garden)))",
        ),
        ("visit the lobby exactly once before heading to g1", "F(lobby & F g1) & (!lobby U (lobby U (!lobby U g1)))"),
        # "never return to A on the way to B": no second entry into A before B, read after
        # a sequence that visits A before B
        (
            "Go to the kitchen, then the garden, and never go back to the kitchen before reaching the garden.",
            "F(kitchen & F garden) & (!kitchen U (kitchen U (!kitchen U garden)))",
        ),
        (
            "Reach g3 and then the office. Do not visit the office before g3, and never return to g3 on the way to the office.",
            "(!office U g3) & F office & (!g3 U (g3 U (!g3 U office)))",
        ),
        (
            "visit g1, then g2, then the hall, and do not come back to g2 before you reach the hall",
            "F(g1 & F(g2 & F hall)) & (!g2 U (g2 U (!g2 U hall)))",
        ),
        # "a single time" is a count, "one time" and "once" are plain visits
        ("Pass through the lobby a single time.", "F lobby & !F(lobby & F(!lobby & F lobby))"),
        ("visit the office one time and then the garden", "F(office & F garden)"),
    ],
    "conditions, permissions, unless": [
        ("Go to the lobby; using the hall on the way is allowed.", "F lobby"),
        ("Reach g1 once, then g2; never reach g2 first.", "F(g1 & F g2) & (!g2 U g1)"),
        ("go to the office; on the way, avoid the kitchen", "F office & G !kitchen"),
        ("Visit the lobby, and keep out of g2 before that; afterwards you may enter g2.", "!g2 U lobby"),
        ("Visit g3; if you enter the hall on the way, go to g1 later.", "F g3 & G(hall -> F g1)"),
        (
            "Do not enter the hall unless you have first gone to g2, and visit the hall.",
            "F hall & (!hall W g2)",
        ),
        ("If you are in the lobby, do not leave.", "G(lobby -> G lobby)"),
        ("if you visit the hall, go to the office", "G(hall -> F office)"),
        ("if you enter g1, never go to g2", "G(g1 -> G !g2)"),
        ("Go to g2. Then you may go to g1.", "F g2"),
        ("go to the office; you can visit the garden", "F office"),
        ("visit g3, and you are allowed to go to the hall", "F g3"),
        ("do not go to the office unless you have visited the kitchen", "!office W kitchen"),
    ],
    "coming back": [
        ("Make a round trip to the garden.", "F(garden & F dock)"),
        ("Drive to g3 and back.", "F(g3 & F dock)"),
        ("Go to the hall; when you are done, come back to where you started.", "F(hall & F dock)"),
        ("go to the office and then come back", "F(office & F dock)"),
        ("Visit g1, then return.", "F(g1 & F dock)"),
    ],
    "adverb placement and punctuation": [
        ("Always, you must stay out of the hall.", "G !hall"),
        ("Eventually you should get to the lobby.", "F lobby"),
        ("Go first to the garden, then to g2.", "F(garden & F g2)"),
        ("Head to the office, please.", "F office"),
        ("The lobby, please.", "F lobby"),
        ("Keep out of g3 at all costs.", "G !g3"),
        ("Get to g1 without passing through g2 at any point.", "F g1 & G !g2"),
    ],
    "subjects, pronouns and discourse": [
        ("It must go to the garden.", "F garden"),
        ("Wait in the hall until it gets to the office.", "hall U office"),
        ("Go to the garden. Once you arrive, head to g3.", "F(garden & F g3)"),
        ("Visit g1. Also, visit the kitchen.", "F g1 & F kitchen"),
        ("Go to the lobby. In addition, never enter g2.", "F lobby & G !g2"),
        ("Reach the kitchen and after you are done go to g2.", "F(kitchen & F g2)"),
        ("I do not want you to go into the garden.", "G !garden"),
        ("Make sure that the hall is never entered.", "G !hall"),
        ("Ensure the lobby and g3 both get visited.", "F lobby & F g3"),
    ],
    "anaphora and lists": [
        ("Go to g1 and g2 and keep visiting them.", "G F g1 & G F g2"),
        ("Visit the hall, the lobby and g3, and then keep going back to all of them.", "G F hall & G F lobby & G F g3"),
        ("Go to g1 or g2 or g3.", "F(g1 | g2 | g3)"),
        ("Go to any one of g1, the hall, the lobby.", "F(g1 | hall | lobby)"),
        ("Reach the office as long as you never enter the hall.", "F office & G !hall"),
        ("Go to g2 as long as you avoid g3.", "F g2 & G !g3"),
        ("You may never enter the garden.", "G !garden"),
        ("You can visit the hall at most once.", "!F(hall & F(!hall & F hall))"),
        ("Go to the lobby once and only once.", "F lobby & !F(lobby & F(!lobby & F lobby))"),
        ("A visit to g1 must always be followed by a visit to the office.", "G(g1 -> F office)"),
        ("Visiting the hall must be followed by visiting g2.", "G(hall -> F g2)"),
    ],
    "registers, predicates and ellipsis": [
        ("Can you go to the lobby for me?", "F lobby"),
        ("We need you to get to the hall.", "F hall"),
        ("Your next stop is the garden.", "F garden"),
        ("The office is your final destination.", "F office"),
        ("You should visit g1, and you should then visit g2.", "F(g1 & F g2)"),
        ("When you are done with the kitchen, go to the hall.", "F(kitchen & F hall)"),
        ("From g3, head to the lobby.", "F(g3 & F lobby)"),
        ("Make a stop at the garden.", "F garden"),
        ("Pay a visit to g2, then the office.", "F(g2 & F office)"),
        ("Go and see the lobby.", "F lobby"),
        ("Never enter the hall nor the kitchen.", "G !hall & G !kitchen"),
        ("The hall is off limits, and so is g1.", "G !hall & G !g1"),
        ("On your way to the lobby, stay away from g2.", "F lobby & G !g2"),
        ("You may go to g1 only after you have visited g2.", "!g1 W g2"),
        ("You can enter the hall, but only once the office has been visited.", "!hall W office"),
    ],
    "only then, before that, comes": [
        ("Visit the hall first, and only then go to g1.", "(!g1 U hall) & F g1"),
        ("First g2, and only then the lobby.", "(!lobby U g2) & F lobby"),
        ("Do not enter the office till after the garden.", "(!office U garden) & F office"),
        ("Go to the lobby. Before that, go to the hall.", "F(hall & F lobby)"),
        ("Reach g3; visit the kitchen beforehand.", "F(kitchen & F g3)"),
        ("The office comes after the hall.", "F(hall & F office)"),
        ("The garden comes first, then g2.", "F(garden & F g2)"),
        ("Visit g1, g2 and g3 in exactly this order.", "F(g1 & F(g2 & F g3))"),
        ("Go to the office but skip the hall.", "F office & G !hall"),
    ],
    "informal text and drones": [
        ("go to the hall then go to g1 dont go to the garden", "F(hall & F g1) & G !garden"),
        ("visit g1 and g2 never enter the lobby", "F g1 & F g2 & G !lobby"),
        ("Do not go into the kitchen at all.", "G !kitchen"),
        ("Fly over the hall to the office.", "F(hall & F office)"),
        ("Don't fly over the garden.", "G !garden"),
        ("Land on g3 and stay there.", "F G g3"),
        ("Go to the lobby and end there.", "F G lobby"),
        ("Go to g2. Then to the office.", "F(g2 & F office)"),
        ("Go to the office without visiting the hall first.", "(!hall U office) & F office"),
    ],
    "not before, over the whole clause": [
        ("Go to g1 and stay there, but not before g2.", "(!g1 U g2) & F G g1"),
        ("Reach the office and remain there, but not before you have visited the hall.", "(!office U hall) & F G office"),
    ],
    "inversion, emphasis and motion frames": [
        ("At no point should you enter the kitchen.", "G !kitchen"),
        ("You should not at any point go into g2.", "G !g2"),
        ("It is important that you avoid the hall.", "G !hall"),
        ("It is essential to reach the lobby.", "F lobby"),
        ("Go to g1 and from there to g2.", "F(g1 & F g2)"),
        ("Head for the garden, then make for the office.", "F(garden & F office)"),
        ("Go out to the garden.", "F garden"),
        ("Step onto g3.", "F g3"),
        ("Go ahead to the lobby.", "F lobby"),
    ],
    "stay there until": [
        ("Go to the hall and stay there until you have visited g1.", "F(hall & (hall U g1))"),
        ("Go to g2 and wait there until you reach the lobby, then go to the office.",
         "F(g2 & (g2 U lobby)) & F(lobby & F office)"),
    ],
    "sequences and strict order": [
        ("Go to g2 followed by the hall.", "F(g2 & F hall)"),
        ("Go to the office, g1, then the lobby.", "F(office & F(g1 & F lobby))"),
        ("g1, the kitchen, then the garden.", "F(g1 & F(kitchen & F garden))"),
        ("Go to g3 only once you have been to the hall.", "(!g3 U hall) & F g3"),
        (
            "Go to the hall and then the lobby, entering each only once.",
            "(!lobby U hall) & F lobby & (!hall U (hall U (!hall U lobby)))",
        ),
        (
            "Visit g1, then g2, visiting each of them only once.",
            "(!g2 U g1) & F g2 & (!g1 U (g1 U (!g1 U g2)))",
        ),
        ("Visit the garden three times at most.", "!F(garden & F(!garden & F(garden & F(!garden & F(garden & F(!garden & F garden))))))"),
        ("Head to the office but not through the hall.", "F office & G !hall"),
    ],
    "crowd register: run-on, informal frames, repeated adverbs": [
        ('head on over to the garden', 'F garden'),
        ('go to the office and once you are there go to the lobby', 'F(office & F lobby)'),
        ('visit the kitchen and when you get there head to the garden', 'F(kitchen & F garden)'),
        ('try not to go to g3', 'G !g3'),
        ('under no circumstance enter the lobby', 'G !lobby'),
        ('go to the kitchen and stay put', 'F G kitchen'),
        ('stay put in the office until you reach the hall', 'office U hall'),
        ('hang out in the hall until you reach the kitchen', 'hall U kitchen'),
        ('go to g3 and dont leave it afterwards', 'F G g3'),
        ('the kitchen can be visited at most 3 times', '!(F(kitchen & F(!kitchen & F(kitchen & F(!kitchen & F(kitchen & F(!kitchen & F kitchen)))))))'),
        ('go to the office three times exactly', '(F(office & F(!office & F(office & F(!office & F office))))) & !(F(office & F(!office & F(office & F(!office & F(office & F(!office & F office)))))))'),
        ('visit g1 exactly twice no more no less', '(F(g1 & F(!g1 & F g1))) & !(F(g1 & F(!g1 & F(g1 & F(!g1 & F g1)))))'),
        ('visit the hall at the very least twice', 'F(hall & F(!hall & F hall))'),
        ('whenever you visit the kitchen you have to go to the office after that', 'G(kitchen -> F office)'),
        ('after every time you enter the garden go to the lobby eventually', 'G(garden -> F lobby)'),
        ('whenever you go to the kitchen go to the office right after that', 'G(kitchen -> X office)'),
        ('visit the kitchen then the office, each only once', '(!office U kitchen) & F office & (!kitchen U (kitchen U (!kitchen U office)))'),
        ('go to g1 and g2 in that order only once each', '(!g2 U g1) & F g2 & (!g1 U (g1 U (!g1 U g2)))'),
        ('go to the garden and stay there but not until you have visited the kitchen', '(!garden U kitchen) & F G garden'),
        ('eventually stay in g3 forever but only after visiting g1', '(!g3 U g1) & F G g3'),
        ('every time you see the hall make sure you go to g1 right after', 'G(hall -> X g1)'),
        ('go to the lobby exactly two times no more and no less', '(F(lobby & F(!lobby & F lobby))) & !(F(lobby & F(!lobby & F(lobby & F(!lobby & F lobby)))))'),
        ('keep visiting g1 g2 and g3', 'G F g1 & G F g2 & G F g3'),
        ('reach the garden and remain there', 'F G garden'),
        ('go to the lobby and stay there but not until you have been to the office', '(!lobby U office) & F G lobby'),
        ('visit g2 then g3 each only once in this order', '(!g3 U g2) & F g3 & (!g2 U (g2 U (!g2 U g3)))'),
        ('whenever you visit the kitchen then go to the office', 'G(kitchen -> F office)'),
        ('every time you go to g1 then you must go to g2', 'G(g1 -> F g2)'),
        ('go to the kitchen go to the office', 'F(kitchen & F office)'),
        ('go to the kitchen you have to go to the office after that', 'F(kitchen & F office)'),
        ('go to g1 go to g2 go to g3', 'F(g1 & F(g2 & F g3))'),
        ("go to g2 and then at some point the hall", "F(g2 & F hall)"),
        ("go to the kitchen, not until you have been to g1 though", "(!kitchen U g1) & F kitchen"),
        ("go to g1 stay there", "F G g1"),
        ("Go to the office passing through the hall.", "F(hall & F office)"),
        ("go to the kitchen, passing by g2", "F(g2 & F kitchen)"),
        ("you can only enter the kitchen after visiting the hall", "!kitchen W hall"),
        ("take the hall to the garden", "F(hall & F garden)"),
        ("keep going between the hall and g3", "G F hall & G F g3"),
        ("as soon as you visit the kitchen go straight to the office, every time", "G(kitchen -> X office)"),
        ("go to the hall after you visit the lobby each time", "G(lobby -> F hall)"),
        ("go to the office right after the kitchen, never at any other time", "G((kitchen -> X office) & (X office -> kitchen))"),
        (
            "only go to the garden straight after the hall, and always go there straight after the hall",
            "G((hall -> X garden) & (X garden -> hall))",
        ),
        ("always go to g2 right after you visit g1", "G(g1 -> X g2)"),
        ("avoid the kitchen and the office and the hall", "G !kitchen & G !office & G !hall"),
        ("visit g1 and g2 and g3", "F g1 & F g2 & F g3"),
        ("only go to g2 right after g1", "G(X g2 -> g1)"),
        ("you may only enter the office right after the kitchen", "G(X office -> kitchen)"),
        ("you can only go to the hall immediately after you visit g1", "G(X hall -> g1)"),
        ("visit the kitchen then the office but only once each", "(!office U kitchen) & F office & (!kitchen U (kitchen U (!kitchen U office)))"),
        ("be in the hall the whole time until you make it to the office", "hall U office"),
        ("visit g1 and g2 in a cycle", "G F g1 & G F g2"),
        ("make two visits to the lobby", "F(lobby & F(!lobby & F lobby))"),
        ("first go to g1 and after you have done that go to g2", "F(g1 & F g2)"),
        ("go to the hall but on your way there do not go into the office", "F hall & G !office"),
        ("head to the office keep away from the garden", "F office & G !garden"),
        ("the office may be entered no more than twice", "!(F(office & F(!office & F(office & F(!office & F office)))))"),
        ("go straight to the hall right after you visit g1", "F(g1 & X hall)"),
        ("make sure not to visit the lobby until you have been to the hall", "(!lobby U hall) & F lobby"),
    ],
    "robot registers: task verbs, drone verbs, fillers": [
        # a task on a place is a visit of it
        ("clean the kitchen then return to the dock", "F(kitchen & F dock)"),
        ("vacuum the hall, mop the kitchen and then go to the garden", "F(hall & F(kitchen & F garden))"),
        ("inspect g1 and after that inspect g2", "F(g1 & F g2)"),
        ("keep checking the lobby and the office over and over", "G F lobby & G F office"),
        ("stay out of the garden until you have cleaned the office", "!garden U office"),
        ("whenever you sweep the hall, go to the lobby afterwards", "G(hall -> F lobby)"),
        ("the office must be cleaned", "F office"),
        ("take a picture of g3", "F g3"),
        # a task on a thing is done at the place its preposition names
        ("pick up the box in the kitchen", "F kitchen"),
        ("grab the keys from the office and bring them to the garden", "F(office & F garden)"),
        ("fetch the mail from the lobby and deliver it to g2", "F(lobby & F g2)"),
        ("bring the tray from the kitchen to the hall", "F(kitchen & F hall)"),
        ("take the parcel to the lobby", "F lobby"),
        ("get the broom from the hall and drop it off at the garden", "F(hall & F garden)"),
        ("go to the hall and bring the chair back", "F(hall & F dock)"),
        # ... and without a place, where the robot is: it adds no place
        ("go to the kitchen, pick up a cup, go to the office and then go to the hall",
         "F(kitchen & F(office & F hall))"),
        ("go to the lobby and grab a coffee then go to g1", "F(lobby & F g1)"),
        ("go to the garden, collect the apples and come back", "F(garden & F dock)"),
        # drone verbs
        ("hover over g2", "F g2"),
        ("fly past the hall and go on to the office", "F(hall & F office)"),
        ("head on to the garden", "F garden"),
        ("take off and fly to the lobby", "F lobby"),
        ("the drone should make its way to g1", "F g1"),
        # fillers and sequencing words
        ("hey go to the office thank you", "F office"),
        ("so basically just go to the lobby", "F lobby"),
        ("first go to g1 second go to g2 and third go to g3", "F(g1 & F(g2 & F g3))"),
        ("go to the hall then the lobby then back to the office", "F(hall & F(lobby & F office))"),
        ("when you are done in the kitchen, go to the garden", "F(kitchen & F garden)"),
        ("go to the office and come back here", "F(office & F dock)"),
        # "and also" joins tasks in any order
        ("go to the office and also go to the lobby", "F office & F lobby"),
        # the subject after a fronted clause without a comma
        ("after the robot has been in the hall it must avoid the lobby", "G(hall -> G !lobby)"),
        ("once you reach g1 it should go to g2", "F(g1 & F g2)"),
        # "go" before the verb of a task: the task says the motion
        ("go clean the lobby and then come back", "F(lobby & F dock)"),
        ("go and get the mail from the office", "F office"),
        ("please fly over to the garden", "F garden"),
        ("deliver this to the hall and do not enter g3", "F hall & G !g3"),
        # a relative clause that only describes the place
        ("go to the kitchen where the fridge is", "F kitchen"),
        ("go to the office where the printers are and then go to the lobby", "F(office & F lobby)"),
        # "home" / "base" is the start region
        ("fly up to g1 and then fly back to base", "F(g1 & F dock)"),
        ("go to the garden and come home", "F(garden & F dock)"),
        ("land back at the dock", "F dock"),
        ("go to g1, then g2, then walk back", "F(g1 & F(g2 & F dock))"),
        ("you are not allowed in the garden", "G !garden"),
        ("go to the office but the robot is not permitted into the hall", "F office & G !hall"),
        ("go to the lobby, you can pass through the hall if you need to", "F lobby"),
    ],
    "when: a condition, like if": [
        ("when you visit the kitchen, go to the office", "G(kitchen -> F office)"),
        ("go to the hall when you reach g1", "G(g1 -> F hall)"),
        ("when you reach g2 go to g3 right away", "G(g2 -> X g3)"),
        ("when you are in the lobby, do not leave", "G(lobby -> G lobby)"),
        ("when you have been to the garden, keep away from the hall for good", "G(garden -> G !hall)"),
        # ... but an arrival at the place just named, and "when you are done with A", are
        # that one occasion
        ("go to g1 and when you arrive, go to g2", "F(g1 & F g2)"),
        ("when you are done with the hall, go to the office", "F(hall & F office)"),
        ("visit the garden and when you get there head to the lobby", "F(garden & F lobby)"),
    ],
}

ALL = [(c, t, f) for c, lst in CASES.items() for t, f in lst]


@pytest.mark.parametrize(("construction", "text", "expected"), ALL)
def test_constructions(construction: str, text: str, expected: str) -> None:
    tr = translate(text, REGIONS, embeddings=False)
    assert "read by the grammar" in tr.notes, f"{construction}: {text!r} fell back to {tr.notes}"
    assert equivalent(tr.formula, parse(expected)), (
        f"{construction}: {text!r} gave {tr.ltl}, expected {expected}"
    )


@pytest.mark.parametrize(
    "text",
    [
        "go to g1 and g2 or g3",  # (g1 and g2) or g3? g1 and (g2 or g3)?
        "avoid the hall when going to the office",  # while going there, or after?
        "go to g1 and g2 twice",  # both twice, or g2 twice?
        "never return to g1 on the way to g2",  # no re-entry is not "never enter"
    ],
)
def test_ambiguous_commands_are_refused_with_readings(text: str) -> None:
    with pytest.raises(AmbiguousTaskError) as ei:
        translate(text, REGIONS, embeddings=False)
    assert isinstance(ei.value, ValueError)
    cands = ei.value.candidates
    if cands:
        assert len(cands) >= 2
        formulas = [parse(f) for f, _ in cands]
        assert not equivalent(formulas[0], formulas[1])
        assert all(isinstance(e, str) and e for _, e in cands)


@pytest.mark.parametrize(
    "text",
    [
        "Go to g1, but only after visiting g2, and stay there.",  # "there": g1 or g2?
        "Visit g2 exactly once and then g1 exactly once.",  # the order of counted visits
        "Visit g2 exactly once and then g2 again.",
        "Go to the hall twice and then the lobby once.",
        "Go to g1 then g2, and never return to g2 on the way to g1.",  # g2 is not visited before g1
        "Never go back to the hall before reaching the lobby, and visit the hall and then the lobby.",  # not read fronted
        "Visit the hall twice, then go to the lobby.",
        "Keep visiting them.",  # "them" with no list before it
        "Only move inside the hall to reach g1.",  # "only" restricts nothing the grammar reads
        "Go to g1, then stay in the hall until you reach g2.",  # held from g1 on: not read
        "Go to g1 and then g3, but not before g2.",  # not g1 before g2, or not g3?
    ],
)
def test_unresolved_reference_and_counted_order_are_refused(text: str) -> None:
    with pytest.raises((AmbiguousTaskError, UnknownReferenceError)):
        translate(text, REGIONS, embeddings=False)


@pytest.mark.parametrize(
    "text",
    [
        "go to the office and juggle near the hall",  # "juggle": no reading
        "visit g1 then frobnicate g2",
    ],
)
def test_leftover_words_are_reported(text: str) -> None:
    with pytest.raises(AmbiguousTaskError) as ei:
        translate(text, REGIONS, embeddings=False)
    assert ei.value.unused
    assert any(w in str(ei.value) for w in ei.value.unused)


@pytest.mark.parametrize("text", ["visit the hall; it is off limits", "Go to g1 and never enter g1."])
def test_a_command_no_run_satisfies_is_refused(text: str) -> None:
    from ltlplan.ltl.checks import is_satisfiable

    with pytest.raises(AmbiguousTaskError, match="contradicts itself") as ei:
        translate(text, REGIONS, embeddings=False)
    (f, _e), = ei.value.candidates
    assert not is_satisfiable(parse(f))


def test_zero_counts_and_missing_start_are_refused() -> None:
    with pytest.raises(TranslationError):
        translate("visit g1 zero times", REGIONS, embeddings=False)
    with pytest.raises(TranslationError):
        translate("go to g1 and then come back", ["g1", "g2"], embeddings=False)
    with pytest.raises(TranslationError):
        translate("you may go to g1", REGIONS, embeddings=False)


def test_no_fallback_refuses_what_the_grammar_cannot_read() -> None:
    text = "go to g1 and g2 or g3"
    with pytest.raises(AmbiguousTaskError):
        translate(text, REGIONS, embeddings=False, fallback="never")
    with pytest.raises(ValueError):
        translate("go to g1", REGIONS, embeddings=False, fallback="sometimes")


# -- the lexicon -----------------------------------------------------------------------
def test_lexicon_format_and_longest_match() -> None:
    lex = parse_lexicon("GO = ~go | ~make your way\nGO BACK = ~come back\nDROP = the | please\n")
    assert lex.phrases[("went",)] == ("GO",)
    assert lex.phrases[("making", "your", "way")] == ("GO",)
    assert lex.phrases[("came", "back")] == ("GO", "BACK")
    assert lex.phrases[("the",)] == ()
    with pytest.raises(ValueError):
        parse_lexicon("GO go")
    idx = region_index(REGIONS)
    toks = tokenize("please stay away from the hall, then go back to g1 twice")
    kinds = [t.kind for t in terminals(toks, idx.find_mentions(toks))]
    assert kinds == ["AVOID", "REG", "COMMA", "THEN", "GO", "BACK", "TO", "REG", "NUM", "TIMES"]


def test_lexicon_words_are_built_once_and_are_every_word_of_every_phrase() -> None:
    lex = lexicon()
    assert lexicon() is lex  # read once
    words = lex.words()
    assert lex.words() is words  # the same set on each call, not a rebuilt one
    assert isinstance(words, frozenset)
    assert words == {w for p in lex.phrases for w in p}  # the direct scan
    assert {"went", "making", "your", "way", "came", "back", "the"} <= parse_lexicon(
        "GO = ~go | ~make your way\nGO BACK = ~come back\nDROP = the | please\n"
    ).words()


def test_every_lexicon_terminal_is_a_grammar_terminal() -> None:
    declared = set()
    for line in GRAMMAR.splitlines():
        if line.startswith("%declare"):
            declared.update(line.split()[1:])
    used = {t for terms in lexicon().phrases.values() for t in terms}
    # THERE and THEM (anaphors) and NUMn become REG (lists of REG) and NUM before parsing
    # TASK, FETCH and DELIVER (verbs of tasks) become VISIT / GO or are refused; REL
    # (a relative clause describing a place) is dropped with its clause or refused
    assert {t for t in used if not t.startswith("NUM")} - {"THERE", "THEM", "TASK", "FETCH", "DELIVER", "REL"} <= declared


# -- the derivation cache (fast) against parsing every time (slow oracle) --------------
@pytest.mark.parametrize("text", [t for _, t, _ in ALL[::3]] + ["go to g1 and g2 or g3"])
def test_cached_derivations_match_a_fresh_parse(text: str) -> None:
    from lark.exceptions import LarkError

    idx = region_index(REGIONS)
    toks = tokenize(text)
    terms = prepare(terminals(toks, idx.find_mentions(toks)))
    cached = _derivations(tuple(t.kind for t in terms))
    try:
        fresh = list(_expand_tree(_parser().parse(terms), MAX_DERIVATIONS))
    except LarkError:
        fresh = None
    if fresh is None:
        assert cached is None
    else:
        assert cached is not None and [d.pretty() for d in cached] == [d.pretty() for d in fresh]
    res = parse_task(toks, idx)
    assert res.parsed == (fresh is not None)


# -- robustness: phrase sequences drawn from the lexicon raise only documented errors -----
_PHRASES = [*sorted(" ".join(p) for p in lexicon().phrases)[::7], "g1", "g2", "the kitchen", "dock", ",", "."]


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.lists(st.sampled_from(_PHRASES), min_size=1, max_size=12).map(" ".join))
def test_phrase_sequences_raise_only_documented_errors(text: str) -> None:
    try:
        tr = translate(text, REGIONS, embeddings=False)
    except TranslationError:
        return  # every refusal is one (AmbiguousTaskError, the grounding errors)
    assert tr.formula.propositions <= {r if isinstance(r, str) else r["name"] for r in REGIONS}
    assert parse(tr.ltl) == tr.formula


class _StandInGrounder:
    """An embedding grounder stand-in: ranks by a fixed table (no model)."""

    threshold = 0.45

    def __init__(self, table: dict[str, list[tuple[str, float]]]) -> None:
        self.table = table

    def rank(self, phrase, regions):
        return list(self.table.get(phrase, []))


def test_translation_records_whether_embeddings_took_part(monkeypatch) -> None:
    assert translate("Go to the lobby.", REGIONS, embeddings=False).embeddings == "off"
    tr = translate("Go to the lobby.", REGIONS, embeddings=_StandInGrounder({}))
    assert tr.embeddings == "not needed" and tr.to_dict()["embeddings"] == "not needed"
    g = _StandInGrounder({"cooking room": [("kitchen", 0.8), ("office", 0.2)]})
    tr = translate("Go to the cooking room.", REGIONS, embeddings=g)
    assert tr.ltl == "F kitchen" and tr.embeddings == "used"
    import ltlplan.nl.embeddings as emb_mod

    monkeypatch.setattr(emb_mod, "default_grounder", lambda required=False: None)
    with pytest.raises(UnknownReferenceError):
        translate("Go to the cooking room.", REGIONS, embeddings="auto")
    assert translate("Go to the lobby.", REGIONS, embeddings="auto").embeddings == "not needed"


@pytest.mark.parametrize(
    "text",
    [
        "go around the kitchen the office and the hall forever",  # "go around": not a verb of the grammar
        "visit the garden forever",  # patrol, or reach and stay?
        "go to g1 g2",  # two places, no list word
        "go between the hall and g3",  # between them, or to and fro?
        "go to the hall go to",  # a run-on verb without an object
        "visit the kitchen zero times exactly",
        "go to the kitchen every time",  # every time of what?
        "go to the office right after you go to the kitchen every time",
    ],
)
def test_crowd_phrasings_outside_the_grammar_are_refused(text: str) -> None:
    with pytest.raises(TranslationError):
        translate(text, REGIONS, embeddings=False)


@pytest.mark.parametrize(
    "text",
    [
        "do not clean the kitchen",  # not cleaning it is not staying out of it
        "never pick up the cup in the kitchen",
        "go to the office without cleaning the hall",
        "the office must not be cleaned",
        "pick up the cup",  # no place
        "deliver the box",
        "bring the box over there",  # "there" with no place named before
        "take the bread to",  # no object place
        "go to the kitchen where you must not touch the oven",  # a clause with a negation
        "go to the kitchen which is next to the office",  # a clause with a place
        "go to where the fridge is",  # no place to describe
    ],
)
def test_tasks_on_things_and_negated_tasks_are_refused(text: str) -> None:
    with pytest.raises(TranslationError):
        translate(text, REGIONS, embeddings=False)


def test_task_verbs_are_rewritten_to_visits_before_parsing() -> None:
    idx = region_index(REGIONS)
    for text, kinds in [
        ("pick up the box in the kitchen", ["VISIT", "REG"]),
        ("bring the tray from the kitchen to the hall", ["GO", "FROM", "REG", "TO", "REG"]),
        ("go to the hall, grab a cup, go to g1", ["GO", "TO", "REG", "COMMA", "GO", "TO", "REG"]),
        ("never clean the office", ["NEVER", "TASK", "REG"]),
        ("go clean the hall", ["VISIT", "REG"]),
        ("go to the kitchen where the fridge is", ["GO", "TO", "REG"]),
    ]:
        toks = tokenize(text)
        assert [t.kind for t in prepare(terminals(toks, idx.find_mentions(toks)))] == kinds, text
