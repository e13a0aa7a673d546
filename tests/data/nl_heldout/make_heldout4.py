"""Write ``heldout4.jsonl``: a fourth held-out set, robot commands as users type them.

Every sentence below was written by hand for this file, in the registers people use to
command robots: drones ("fly to", "land at", "hover over", "head over to"), household and
cleaning robots ("pick up the mug in the kitchen", "go clean the bedroom then return to the
dock"), and crowd-worker phrasing (lower case, no punctuation, run-on "and then", typos,
filler such as "please", "make sure", "i want you to", "you should", "first ... after that
... finally"). The lines cover the constructions of the conventions (sequences, avoidance
with scope, until, once / after, every time / whenever, counting, conditionals,
permissions, unless, stay, patrol, strict order, "come back") and some refusals, over
scenes of 6-9 places. A task verb whose object is a thing in a place ("pick up the box in
the kitchen", "clean the bathroom") is a visit of that place. The formulas follow the
conventions of ``../nl_challenge/README.md``. Run from the repository root:
``python tests/data/nl_heldout/make_heldout4.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from heldout_common import at_least, at_most, exactly, ordered, strict, unless, write_set  # noqa: E402

HOME = {"name": "home_base", "description": "home base where the robot starts"}
SKY = ["tower", "bridge", "park", "stadium", "river", "warehouse", "helipad", "parking_lot"]
SKY_HOME = SKY[:7] + [HOME]
HOUSE = ["kitchen", "bedroom", "bathroom", "living_room", "garage", "dock", "hallway", "laundry_room"]
HOUSE_HOME = ["kitchen", "bedroom", "bathroom", "living_room", "garage", "hallway", HOME]
OFFICE = ["lobby", "elevator", "conference_room", "break_room", "printer_room", "reception", "server_room"]
FARM = ["barn", "silo", "orchard", "pond", "greenhouse", "field", "stable"]
G = [f"g{i}" for i in range(1, 8)]
HOSP = ["pharmacy", "ward", "lab", "cafeteria", "entrance", "icu", "storage_room"]

# (construction, text, ltl or None for a refusal, regions)
LINES: list[tuple[str, str, str | None, list]] = [
    # drone visits
    ("visit", "fly to the tower", "F tower", SKY),
    ("visit", "land at the helipad", "F helipad", SKY),
    ("visit", "hover over the stadium", "F stadium", SKY),
    ("visit", "please fly over to the park", "F park", SKY),
    ("visit", "drone, head over to the warehouse", "F warehouse", SKY),
    ("visit", "i want you to fly to the bridge", "F bridge", SKY),
    ("visit", "you should land in the parking lot", "F parking_lot", SKY),
    ("visit", "take off and fly to the river", "F river", SKY),
    ("visit", "navigate to the barn please", "F barn", FARM),
    ("visit", "can you go to the greenhouse", "F greenhouse", FARM),
    ("visit", "the robot should make its way to the pond", "F pond", FARM),
    ("visit", "travel to g4", "F g4", G),
    ("visit", "Proceed to the lobby.", "F lobby", OFFICE),
    ("visit", "um go to the break room", "F break_room", OFFICE),
    # household task verbs
    ("task-verb", "pick up the box in the kitchen", "F kitchen", HOUSE),
    ("task-verb", "go clean the bedroom", "F bedroom", HOUSE),
    ("task-verb", "vacuum the living room", "F living_room", HOUSE),
    ("task-verb", "please mop the bathroom floor", "F bathroom", HOUSE),
    ("task-verb", "grab the towels from the laundry room", "F laundry_room", HOUSE),
    ("task-verb", "go clean the bedroom then return to the dock", "F(bedroom & F dock)", HOUSE),
    ("task-verb", "pick up the mug from the kitchen and bring it to the living room",
     "F(kitchen & F living_room)", HOUSE),
    ("task-verb", "get the tools from the garage and take them to the hallway", "F(garage & F hallway)", HOUSE),
    ("task-verb", "collect the eggs in the barn", "F barn", FARM),
    ("task-verb", "water the plants in the greenhouse and then go back to the barn",
     "F(greenhouse & F barn)", FARM),
    ("task-verb", "fetch the medicine from the pharmacy and deliver it to the ward", "F(pharmacy & F ward)", HOSP),
    ("task-verb", "drop off the samples at the lab", "F lab", HOSP),
    ("task-verb", "clean the kitchen, then the bathroom, and then dock", "F(kitchen & F(bathroom & F dock))", HOUSE),
    ("task-verb", "tidy up the living room and after that vacuum the hallway", "F(living_room & F hallway)",
     HOUSE),
    ("task-verb", "check the server room", "F server_room", OFFICE),
    ("task-verb", "inspect the silo then inspect the stable", "F(silo & F stable)", FARM),
    ("task-verb", "take a picture of the bridge", "F bridge", SKY),
    ("task-verb", "deliver the package to the warehouse", "F warehouse", SKY),
    # sequences with filler and adverbial sequencing words
    ("sequence", "first fly to the tower, after that go to the bridge, finally land at the helipad",
     "F(tower & F(bridge & F helipad))", SKY),
    ("sequence", "fly to the park and then the stadium and then the river", "F(park & F(stadium & F river))", SKY),
    ("sequence", "go to the kitchen and then go to the bedroom and then go to the garage",
     "F(kitchen & F(bedroom & F garage))", HOUSE),
    ("sequence", "i want you to go to g1 and then g3", "F(g1 & F g3)", G),
    ("sequence", "you should go to the lobby first and then take the elevator", "F(lobby & F elevator)", OFFICE),
    ("sequence", "please go to the reception and after that to the conference room",
     "F(reception & F conference_room)", OFFICE),
    ("sequence", "head over to the orchard, next go to the pond", "F(orchard & F pond)", FARM),
    ("sequence", "go to the barn. afterwards go to the field.", "F(barn & F field)", FARM),
    ("sequence", "go to the silo followed by the stable and the field in that order",
     "F(silo & F(stable & F field))", FARM),
    ("sequence", "go to the entrance first then the pharmacy then the ward", "F(entrance & F(pharmacy & F ward))",
     HOSP),
    ("sequence", "make sure you go to the cafeteria and then to the lab", "F(cafeteria & F lab)", HOSP),
    ("sequence", "first go to g2 second go to g5 and third go to g7", "F(g2 & F(g5 & F g7))", G),
    ("sequence", "go to the hallway then once you get there go into the bathroom", "F(hallway & F bathroom)", HOUSE),
    ("sequence", "fly over the river before you land at the helipad", "F(river & F helipad)", SKY),
    ("sequence", "go to g6 after you go to g1", "F(g1 & F g6)", G),
    ("sequence", "When you are done in the kitchen, go to the garage.", "F(kitchen & F garage)", HOUSE),
    ("sequence", "go to the greenhouse, then head to the orchard, then to the field, and lastly the barn",
     "F(greenhouse & F(orchard & F(field & F barn)))", FARM),
    ("sequence", "could you please go to the pharmacy and then the icu", "F(pharmacy & F icu)", HOSP),
    ("sequence", "go to the break room then the printer room then back to the lobby",
     "F(break_room & F(printer_room & F lobby))", OFFICE),
    ("sequence", "Visit the stadium, and once that is done, the warehouse.", "F(stadium & F warehouse)", SKY),
    # coverage / choice
    ("coverage", "visit the kitchen, the bedroom and the bathroom in any order",
     "F kitchen & F bedroom & F bathroom", HOUSE),
    ("coverage", "make sure to hit both g2 and g4", "F g2 & F g4", G),
    ("coverage", "go to the lab and the pharmacy, the order does not matter", "F lab & F pharmacy", HOSP),
    ("coverage", "fly over the park as well as the stadium", "F park & F stadium", SKY),
    ("choice", "go to the orchard or the pond", "F(orchard | pond)", FARM),
    ("choice", "land at either the helipad or the parking lot", "F(helipad | parking_lot)", SKY),
    ("choice", "go to one of the break room or the conference room", "F(break_room | conference_room)", OFFICE),
    # avoidance
    ("avoid", "never fly over the river", "G !river", SKY),
    ("avoid", "stay away from the garage", "G !garage", HOUSE),
    ("avoid", "do not go into the server room", "G !server_room", OFFICE),
    ("avoid", "the icu is off limits", "G !icu", HOSP),
    ("avoid", "avoid the pond at all times", "G !pond", FARM),
    ("avoid", "make sure you never enter g3", "G !g3", G),
    ("avoid", "you should not go in the bathroom", "G !bathroom", HOUSE),
    ("avoid", "dont go anywhere near the stadium", "G !stadium", SKY),
    ("reach-avoid", "fly to the tower but stay away from the stadium", "F tower & G !stadium", SKY),
    ("reach-avoid", "go to the bedroom without going through the hallway", "F bedroom & G !hallway", HOUSE),
    ("reach-avoid", "head to the conference room and avoid the break room", "F conference_room & G !break_room",
     OFFICE),
    ("reach-avoid", "go to the field but do not go near the pond", "F field & G !pond", FARM),
    ("reach-avoid", "please go to g5 and make sure you never go to g2", "F g5 & G !g2", G),
    ("reach-avoid", "deliver this to the ward and do not enter the icu", "F ward & G !icu", HOSP),
    ("reach-avoid", "land at the helipad, never flying over the river", "F helipad & G !river", SKY),
    ("reach-avoid", "go to the kitchen then the living room and never go into the garage",
     "F(kitchen & F living_room) & G !garage", HOUSE),
    ("reach-avoid", "avoid the reception and go to the elevator", "F elevator & G !reception", OFFICE),
    ("reach-avoid", "fly to the park while avoiding the bridge and the tower", "F park & G !bridge & G !tower", SKY),
    # until
    ("avoid-until", "stay out of the garage until you have cleaned the kitchen", "!garage U kitchen", HOUSE),
    ("avoid-until", "avoid the river until you reach the bridge", "!river U bridge", SKY),
    ("avoid-until", "keep away from the lab until you have been to the pharmacy", "!lab U pharmacy", HOSP),
    ("avoid-until", "until you get to g4 stay away from g1", "!g1 U g4", G),
    ("stay-until", "stay in the lobby until you have visited the reception", "lobby U reception", OFFICE),
    ("stay-until", "hover over the park until you reach the stadium", "park U stadium", SKY),
    ("stay-until", "remain in the barn until you go to the silo", "barn U silo", FARM),
    ("stay-until", "keep staying in g2 until g6", "g2 U g6", G),
    # ordered
    ("ordered", "do not land at the helipad until you have flown over the bridge",
     ordered("bridge", "helipad"), SKY),
    ("ordered", "go to the bedroom but only after you clean the bathroom", ordered("bathroom", "bedroom"), HOUSE),
    ("ordered", "you cannot go to the icu before you go to the pharmacy and you must go to the icu",
     ordered("pharmacy", "icu"), HOSP),
    ("ordered", "visit g7, but not before visiting g3", ordered("g3", "g7"), G),
    ("ordered", "dont go into the conference room until you have stopped at the reception, then go in",
     ordered("reception", "conference_room"), OFFICE),
    ("ordered", "only go to the orchard after the greenhouse", ordered("greenhouse", "orchard"), FARM),
    # strict order
    ("strictly-ordered", "fly to the tower then the bridge in that order, each only once",
     strict("tower", "bridge"), SKY),
    ("strictly-ordered", "visit the kitchen and the garage in this order and go to each of them only once",
     strict("kitchen", "garage"), HOUSE),
    ("strictly-ordered", "go to g1 and then g2, visiting each one only once", strict("g1", "g2"), G),
    ("strictly-ordered", "visit the barn then the silo, only once each", strict("barn", "silo"), FARM),
    # once / after
    ("future-avoid", "once you have visited the hallway, do not go back into the bedroom",
     "G(hallway -> G !bedroom)", HOUSE),
    ("future-avoid", "after you fly over the bridge never go to the river", "G(bridge -> G !river)", SKY),
    ("future-avoid", "once you reach g3 stay away from g5", "G(g3 -> G !g5)", G),
    ("future-avoid", "after visiting the lab you must never enter the cafeteria", "G(lab -> G !cafeteria)", HOSP),
    ("future-avoid", "after the robot has been in the barn it must avoid the greenhouse",
     "G(barn -> G !greenhouse)", FARM),
    ("future-avoid", "Once the server room has been entered, the lobby must be avoided.",
     "G(server_room -> G !lobby)", OFFICE),
    # every time / whenever
    ("response", "every time you pass the kitchen, check the living room", "G(kitchen -> F living_room)", HOUSE),
    ("response", "whenever you fly over the river, go to the tower afterwards", "G(river -> F tower)", SKY),
    ("response", "whenever you visit g2 you have to go to g6 at some point after", "G(g2 -> F g6)", G),
    ("response", "each time you go to the pond, go to the barn later", "G(pond -> F barn)", FARM),
    ("response", "if you ever go to the lab, you must go to the pharmacy after that", "G(lab -> F pharmacy)", HOSP),
    ("response", "every visit to the break room has to be followed by a visit to the printer room",
     "G(break_room -> F printer_room)", OFFICE),
    ("response", "any time you go into the garage make sure you go to the laundry room afterwards",
     "G(garage -> F laundry_room)", HOUSE),
    ("response", "whenever you reach the stadium, fly to the park", "G(stadium -> F park)", SKY),
    ("immediate-response", "every time you enter the bathroom go straight to the hallway right after",
     "G(bathroom -> X hallway)", HOUSE),
    ("immediate-response", "whenever you land at the helipad, immediately fly to the warehouse",
     "G(helipad -> X warehouse)", SKY),
    ("immediate-response", "each visit to g4 must be immediately followed by a visit to g1", "G(g4 -> X g1)", G),
    ("immediate-response", "as soon as you go to the entrance, go directly to the ward every time",
     "G(entrance -> X ward)", HOSP),
    # counting
    ("counting", "fly over the stadium at most twice", at_most("stadium", 2), SKY),
    ("counting", "go to the kitchen no more than three times", at_most("kitchen", 3), HOUSE),
    ("counting", "visit the barn at least two times", at_least("barn", 2), FARM),
    ("counting", "go to g3 exactly once", exactly("g3", 1), G),
    ("counting", "you should visit the printer room exactly twice", exactly("printer_room", 2), OFFICE),
    ("counting", "enter the lab three or more times", at_least("lab", 3), HOSP),
    ("counting", "land at the helipad only once", exactly("helipad", 1), SKY),
    ("counting", "go to the pond at most once", at_most("pond", 1), FARM),
    ("counting", "do not visit the bathroom more than twice", at_most("bathroom", 2), HOUSE),
    ("counting", "make sure you go to g6 at least 3 times", at_least("g6", 3), G),
    ("counting", "go into the elevator two times at most", at_most("elevator", 2), OFFICE),
    ("counting", "visit the ward four times", at_least("ward", 4), HOSP),
    # conditionals
    ("conditional", "if you are in the bedroom, do not leave", "G(bedroom -> G bedroom)", HOUSE),
    ("conditional", "if you go into the garage then go to the laundry room afterwards",
     "G(garage -> F laundry_room)", HOUSE),
    ("conditional", "if you visit g2, go to g5", "G(g2 -> F g5)", G),
    ("conditional", "if you fly over the river you must go to the bridge later", "G(river -> F bridge)", SKY),
    ("conditional", "if you enter the icu, never go to the cafeteria after that", "G(icu -> G !cafeteria)", HOSP),
    ("conditional", "should you end up in the pond, go to the barn", "G(pond -> F barn)", FARM),
    # permissions
    ("permission", "go to the lobby. you may also visit the break room", "F lobby", OFFICE),
    ("permission", "fly to the tower and feel free to fly over the park", "F tower", SKY),
    ("permission", "go to g1, after that you are allowed to go to g4", "F g1", G),
    ("permission", "clean the kitchen. you can go to the bathroom if you want", "F kitchen", HOUSE),
    ("permission", "avoid the lab until you reach the pharmacy, after that you may go to the lab",
     "!lab U pharmacy", HOSP),
    ("permission", "you may enter the stable only after you have visited the field", unless("stable", "field"), FARM),
    # unless
    ("unless", "do not enter the server room unless you have been to the reception",
     unless("server_room", "reception"), OFFICE),
    ("unless", "never fly over the stadium unless you have visited the tower", unless("stadium", "tower"), SKY),
    ("unless", "stay out of g7 unless you have gone to g2", unless("g7", "g2"), G),
    ("unless", "you must not go into the icu unless you have visited the pharmacy", unless("icu", "pharmacy"),
     HOSP),
    # stay
    ("stay", "stay in the hallway", "G hallway", HOUSE),
    ("stay", "never leave the park", "G park", SKY),
    ("stay", "you must remain in g5", "G g5", G),
    ("reach-stay", "fly to the helipad and stay there", "F G helipad", SKY),
    ("reach-stay", "go to the dock and stay there forever", "F G dock", HOUSE),
    ("reach-stay", "go into the conference room and do not leave", "F G conference_room", OFFICE),
    ("reach-stay", "hover over the warehouse and remain there", "F G warehouse", SKY),
    ("reach-stay", "make your way to the stable and stay put", "F G stable", FARM),
    ("reach-stay", "go to the ward and then stay there", "F G ward", HOSP),
    # patrol
    ("patrol", "keep flying between the tower and the bridge", "G F tower & G F bridge", SKY),
    ("patrol", "patrol the hallway and the kitchen", "G F hallway & G F kitchen", HOUSE),
    ("refuse", "keep circling the stadium", None, SKY),
    ("patrol", "go back and forth between g1 and g2 forever", "G F g1 & G F g2", G),
    ("patrol", "continuously patrol the orchard and the field", "G F orchard & G F field", FARM),
    ("patrol", "keep checking the lab and the ward over and over", "G F lab & G F ward", HOSP),
    ("patrol", "never stop visiting the lobby", "G F lobby", OFFICE),
    ("patrol", "visit the reception and the elevator repeatedly", "G F reception & G F elevator", OFFICE),
    # come back
    ("come-back", "fly to the tower and come back", "F(tower & F home_base)", SKY_HOME),
    ("come-back", "go to the kitchen, grab a soda and come back", "F(kitchen & F home_base)", HOUSE_HOME),
    ("come-back", "fly over the park and then return to where you started", "F(park & F home_base)", SKY_HOME),
    ("come-back", "go clean the bathroom and then come back here", "F(bathroom & F home_base)", HOUSE_HOME),
    ("come-back", "head over to the bridge then the river then come back", "F(bridge & F(river & F home_base))",
     SKY_HOME),
    ("come-back", "pick up the laundry in the bedroom and bring it back", "F(bedroom & F home_base)", HOUSE_HOME),
    # multi-clause coordination
    ("coordination", "go to the kitchen, pick up the cup, go to the bedroom and then go to the hallway",
     "F(kitchen & F(bedroom & F hallway))", HOUSE),
    ("coordination", "fly to the park, hover over the stadium, and land at the helipad",
     "F(park & F(stadium & F helipad))", SKY),
    ("coordination", "go to the lobby, take the elevator, go to the conference room and wait there",
     "F(lobby & F(elevator & F G conference_room))", OFFICE),
    ("coordination", "visit the barn, go to the silo, then head to the pond, and finally go to the field",
     "F(barn & F(silo & F(pond & F field)))", FARM),
    ("coordination", "go to g1 and g2 and then go to g3 but never go to g4", "F g1 & F g2 & F(g1 & F g3) & "
     "F(g2 & F g3) & G !g4", G),
    ("coordination", "vacuum the living room, mop the kitchen and then return to the dock",
     "F(living_room & F(kitchen & F dock))", HOUSE),
    # relative clauses about places
    ("relative", "go to the kitchen where the fridge is", "F kitchen", HOUSE),
    ("relative", "go to the garage where the car is parked and then go to the bedroom", "F(garage & F bedroom)",
     HOUSE),
    ("relative", "go to the lab, which is on the second floor", "F lab", HOSP),
    # crowd phrasing: no punctuation, run-on, fillers, typos
    ("crowd", "ok so first go to the kitchen and then after that go to the bedroom", "F(kitchen & F bedroom)", HOUSE),
    ("crowd", "i need you to go to g3 and then g1 and make sure you dont go to g2",
     "F(g3 & F g1) & G !g2", G),
    ("crowd", "please go to the pharmacy thank you", "F pharmacy", HOSP),
    ("crowd", "go to the brdige then the tower", "F(bridge & F tower)", SKY),
    ("crowd", "the robot has to go to the stable and then it has to go to the barn", "F(stable & F barn)", FARM),
    ("crowd", "so basically just go to the printer room", "F printer_room", OFFICE),
    ("crowd", "you should go to the bedroom and after that you should go to the bathroom",
     "F(bedroom & F bathroom)", HOUSE),
    ("crowd", "fly to the stadum and land at the helipad", "F(stadium & F helipad)", SKY),
    ("crowd", "go to the cafeteria and dont go to the lab at all", "F cafeteria & G !lab", HOSP),
    ("crowd", "go to g2 go to g4 go to g6", "F(g2 & F(g4 & F g6))", G),
    ("crowd", "go into the greenhouse and then go into the orchard please", "F(greenhouse & F orchard)", FARM),
    ("crowd", "Please make sure the robot visits the lobby.", "F lobby", OFFICE),
    ("crowd", "i would like you to go to the ward and then to the lab", "F(ward & F lab)", HOSP),
    ("crowd", "first the kitchen then the garage", "F(kitchen & F garage)", HOUSE),
    ("crowd", "go to the barn first and then the silo and after that the pond", "F(barn & F(silo & F pond))", FARM),
    ("crowd", "your task is to fly over the river", "F river", SKY),
    ("crowd", "the drone needs to land at the parking lot", "F parking_lot", SKY),
    ("crowd", "go strait to the elevator", "F elevator", OFFICE),
    ("crowd", "navigate to g5 and then navigate to g7", "F(g5 & F g7)", G),
    ("crowd", "robot go to the kitchen now", "F kitchen", HOUSE),
    ("crowd", "go to the entrance and wait there", "F G entrance", HOSP),
    ("crowd", "just make sure that you go to the field at some point", "F field", FARM),
    ("crowd", "after you are done with the bathroom go to the laundry room", "F(bathroom & F laundry_room)", HOUSE),
    ("crowd", "go to the reception and then go to the elevator and after that go to the server room",
     "F(reception & F(elevator & F server_room))", OFFICE),
    ("crowd", "hey can you fly to the warehouse and then the stadium", "F(warehouse & F stadium)", SKY),
    ("crowd", "i want the robot to visit g1 but it should avoid g7", "F g1 & G !g7", G),
    ("crowd", "head on to the pond and then come to the barn", "F(pond & F barn)", FARM),
    ("crowd", "kindly proceed to the icu", "F icu", HOSP),
    ("crowd", "go over to the living room and then head to the bedroom", "F(living_room & F bedroom)", HOUSE),
    ("crowd", "you need to visit the conference room and you must not go in the break room",
     "F conference_room & G !break_room", OFFICE),
    ("crowd", "fly to the park after that fly to the bridge", "F(park & F bridge)", SKY),
    ("crowd", "go to the orchard and the greenhouse, avoid the pond", "F orchard & F greenhouse & G !pond", FARM),
    ("crowd", "Go to the ward. Go to the lab. Go to the cafeteria.", "F(ward & F(lab & F cafeteria))", HOSP),
    ("crowd", "visit g3 and after that visit g4 and after that visit g5", "F(g3 & F(g4 & F g5))", G),
    ("crowd", "make sure to go to the garage and also go to the hallway", "F garage & F hallway", HOUSE),
    ("crowd", "go through the hallway to get to the bedroom", "F(hallway & F bedroom)", HOUSE),
    ("crowd", "fly past the bridge and go on to the tower", "F(bridge & F tower)", SKY),
    ("crowd", "move to the silo", "F silo", FARM),
    ("crowd", "walk over to the break room and then walk to the lobby", "F(break_room & F lobby)", OFFICE),
    ("crowd", "drive to the entrance and then drive to the pharmacy", "F(entrance & F pharmacy)", HOSP),
    # refusals
    ("refuse", "fly to the moon", None, SKY),
    ("refuse", "go to the kitchen or the bedroom and the garage", None, HOUSE),
    ("refuse", "visit the barn zero times", None, FARM),
    ("refuse", "hover over the stadium for ten minutes", None, SKY),
    ("refuse", "go wherever you like", None, G),
    ("refuse", "go to the room next to the lobby", None, OFFICE),
]


def main() -> None:
    write_set(LINES, "h4", Path(__file__).with_name("heldout4.jsonl"))


if __name__ == "__main__":
    main()
