"""Write ``heldout2.jsonl``: a second held-out set of hand-written English commands.

Every sentence below was written by hand for this file, in everyday robot-user English
(polite requests, terse commands, passives, fronted clauses, pronouns, ellipsis, typos),
over scenes of 8-10 places and a town of 25 places named by proper name and kind. The
formulas follow the conventions of ``../nl_challenge/README.md``. Run from the repository
root: ``python tests/data/nl_heldout/make_heldout2.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from heldout_common import at_least, at_most, exactly, strict, right_after_only, write_set  # noqa: E402

HOME = ["kitchen", "bathroom", "garage", "attic", "laundry_room", "nursery", "study", "porch",
        "basement", "living_room"]
HOSP = ["reception", "pharmacy", "radiology", "ward_a", "ward_b", "cafeteria", "icu",
        "waiting_room"]
FARM = ["barn", "silo", "orchard", "pond", "greenhouse", "stable", "chicken_coop", "tool_shed"]
OFFICE = ["mailroom", "copier_room", "break_room", "meeting_room", "server_closet", "front_desk",
          "corridor", "exit"]
G = [f"g{i}" for i in range(1, 9)]
R = [f"r{i}" for i in range(1, 7)]
START = {"name": "home_base", "description": "home base where the robot starts"}
TOWN = [
    {"name": "blue_heron_books", "description": "Blue Heron Books (bookstore)"},
    {"name": "maple_bakery", "description": "Maple Leaf Bakery (bakery)"},
    {"name": "st_jude", "description": "St Jude Medical Center (hospital)"},
    {"name": "central_pharmacy", "description": "Central Pharmacy (pharmacy)"},
    {"name": "riverside_park", "description": "Riverside Park (park)"},
    {"name": "lotus_garden", "description": "Lotus Garden (Thai restaurant)"},
    {"name": "mama_rosa", "description": "Mama Rosa's Pizzeria (pizza restaurant)"},
    {"name": "dragon_palace", "description": "Dragon Palace (Chinese restaurant)"},
    {"name": "union_station", "description": "Union Station (train station)"},
    {"name": "city_museum", "description": "City Museum of Art (art museum)"},
    {"name": "oak_inn", "description": "The Oak Inn (hotel)"},
    {"name": "grand_plaza", "description": "Grand Plaza Hotel (hotel)"},
    {"name": "fire_station_7", "description": "Fire Station 7 (fire station)"},
    {"name": "pine_street_police", "description": "Pine Street Police Station (police station)"},
    {"name": "harvest_market", "description": "Harvest Farmers Market (farmers market)"},
    {"name": "sunrise_cafe", "description": "Sunrise Café (coffee shop)"},
    {"name": "ironworks_gym", "description": "Ironworks Gym (gym)"},
    {"name": "westfield_mall", "description": "Westfield Mall (shopping mall)"},
    {"name": "elm_school", "description": "Elm Street Elementary School (school)"},
    {"name": "first_national", "description": "First National Bank (bank)"},
    {"name": "corner_laundry", "description": "Corner Laundry (laundromat)"},
    {"name": "starlight_cinema", "description": "Starlight Cinema (movie theater)"},
    {"name": "greenway_library", "description": "Greenway Public Library (library)"},
    {"name": "harbor_dental", "description": "Harbor View Dental (dentist)"},
    START,
]


# (construction, text, ltl or None for a refusal, regions)
LINES: list[tuple[str, str, str | None, list]] = [
    # visit
    ("visit", "Could you please pop into the nursery?", "F nursery", HOME),
    ("visit", "I need you to get to the silo.", "F silo", FARM),
    ("visit", "Radiology, please.", "F radiology", HOSP),
    ("visit", "Make your way over to g6.", "F g6", G),
    ("visit", "The mailroom needs to be visited at some point.", "F mailroom", OFFICE),
    ("visit", "Eventually the robot should end up at the porch.", "F porch", HOME),
    ("visit", "Would you mind heading to room 4?", "F r4", R),
    ("visit", "Swing by the greenhouse when you get a chance.", "F greenhouse", FARM),
    # sequence
    ("sequence", "First go to the mailroom, then head to the break room, and finally stop by the meeting room.",
     "F(mailroom & F(break_room & F meeting_room))", OFFICE),
    ("sequence", "Go to the barn. After that, go to the pond.", "F(barn & F pond)", FARM),
    ("sequence", "I want you to visit the pharmacy and, once you are done there, the cafeteria.",
     "F(pharmacy & F cafeteria)", HOSP),
    ("sequence", "Visit g2, g5 and g7, in that order.", "F(g2 & F(g5 & F g7))", G),
    ("sequence", "Head to the attic and afterwards go down to the basement.", "F(attic & F basement)", HOME),
    ("sequence", "Stop at the front desk first, then the copier room, then the exit.",
     "F(front_desk & F(copier_room & F exit))", OFFICE),
    ("sequence", "After you have checked the stable, make sure you go to the tool shed.",
     "F(stable & F tool_shed)", FARM),
    ("sequence", "Go to ward A followed by ward B.", "F(ward_a & F ward_b)", HOSP),
    ("ordered", "Reach room 2 and only then go on to room 5.", "(!r5 U r2) & F r5", R),
    ("sequence", "Get to the kitchen; from there, go to the living room.", "F(kitchen & F living_room)", HOME),
    ("sequence", "The orchard should be visited first and the chicken coop second.",
     "F(orchard & F chicken_coop)", FARM),
    # ordered (not until / not before)
    ("ordered", "Don't go into the nursery until you've been to the kitchen.",
     "(!nursery U kitchen) & F nursery", HOME),
    ("ordered", "Visit the icu, but not before you have stopped at reception.",
     "(!icu U reception) & F icu", HOSP),
    ("ordered", "You must not enter the server closet before visiting the front desk, and you do need to get to the server closet.",
     "(!server_closet U front_desk) & F server_closet", OFFICE),
    ("ordered", "Go to g3 but only after g8.", "(!g3 U g8) & F g3", G),
    ("ordered", "The silo may not be entered until the barn has been visited; the silo must be visited though.",
     "(!silo U barn) & F silo", FARM),
    ("ordered", "Make sure you don't reach room 6 before room 1, and do reach room 6.",
     "(!r6 U r1) & F r6", R),
    ("ordered", "Go to the garage, though not until after you have visited the porch.",
     "(!garage U porch) & F garage", HOME),
    ("ordered", "Only after you have visited radiology may you go to ward B, which you must do.",
     "(!ward_b U radiology) & F ward_b", HOSP),
    # strictly ordered
    ("strictly-ordered", "Visit the barn and then the pond, in that order, going to each only once.",
     strict("barn", "pond"), FARM),
    ("strictly-ordered", "Go to g4 and then g1, strictly in this order, entering each of them only once.",
     strict("g4", "g1"), G),
    ("strictly-ordered", "Visit the study then the attic in order, and visit each of them only once.",
     strict("study", "attic"), HOME),
    ("strictly-ordered", "Go to the mailroom and after that to the exit, visiting each only one time.",
     strict("mailroom", "exit"), OFFICE),
    # coverage
    ("coverage", "Check on the nursery, the study and the attic, in whatever order you like.",
     "F nursery & F study & F attic", HOME),
    ("coverage", "Make sure both the silo and the barn get visited.", "F silo & F barn", FARM),
    ("coverage", "Stop by the pharmacy as well as the cafeteria.", "F pharmacy & F cafeteria", HOSP),
    ("coverage", "Visit g1 and g6; the order does not matter.", "F g1 & F g6", G),
    ("coverage", "I'd like you to go to the break room and also the copier room.",
     "F break_room & F copier_room", OFFICE),
    ("coverage", "Room 3 and room 5 both need a visit.", "F r3 & F r5", R),
    ("coverage", "Go to the greenhouse. Also go to the stable.", "F greenhouse & F stable", FARM),
    ("coverage", "Ensure that the laundry room and the bathroom are both visited.", "F laundry_room & F bathroom", HOME),
    ("coverage", "Visit all of these: the kitchen, the garage, the porch.",
     "F kitchen & F garage & F porch", HOME),
    # choice
    ("choice", "Go to either the pond or the orchard.", "F(pond | orchard)", FARM),
    ("choice", "Head to the pharmacy or the cafeteria, whichever you prefer.", "F(pharmacy | cafeteria)", HOSP),
    ("choice", "Go to one of g2, g3 or g7.", "F(g2 | g3 | g7)", G),
    ("choice", "You can pick: the meeting room or the break room. Just go to one of them.",
     "F(meeting_room | break_room)", OFFICE),
    ("choice", "Visit room 1 or room 4.", "F(r1 | r4)", R),
    ("choice", "Either the attic or the basement needs to be visited.", "F(attic | basement)", HOME),
    # global avoidance
    ("avoidance", "Keep away from the server closet.", "G !server_closet", OFFICE),
    ("avoidance", "The attic is off-limits.", "G !attic", HOME),
    ("avoidance", "Don't ever set foot in the stable.", "G !stable", FARM),
    ("avoidance", "Stay clear of room 3 the whole time.", "G !r3", R),
    ("avoidance", "Radiology must never be entered.", "G !radiology", HOSP),
    ("avoidance", "Do not go into g5 at any time.", "G !g5", G),
    ("avoidance", "Never enter the garage or the basement.", "G !garage & G !basement", HOME),
    ("avoidance", "Going into the icu is forbidden.", "G !icu", HOSP),
    ("avoidance", "Make sure you never pass through the chicken coop.", "G !chicken_coop", FARM),
    # reach-avoid
    ("reach-avoid", "Get to the silo without ever going through the orchard.", "F silo & G !orchard", FARM),
    ("reach-avoid", "Go to the living room but avoid the kitchen.", "F living_room & G !kitchen", HOME),
    ("reach-avoid", "Reach g8 while staying away from g2.", "F g8 & G !g2", G),
    ("reach-avoid", "Please bring this to the mailroom, and do not go near the server closet.",
     "F mailroom & G !server_closet", OFFICE),
    ("reach-avoid", "Head to ward B and keep out of the icu.", "F ward_b & G !icu", HOSP),
    ("reach-avoid", "Avoid room 2 and go to room 6.", "F r6 & G !r2", R),
    ("reach-avoid", "Go to the pond; the barn is off limits.", "F pond & G !barn", FARM),
    ("reach-avoid", "Make sure you reach the exit without entering the corridor.", "F exit & G !corridor", OFFICE),
    # avoid-until
    ("avoid-until", "Stay out of the nursery until you have checked the kitchen.", "!nursery U kitchen", HOME),
    ("avoid-until", "Until you get to reception, keep away from the pharmacy.", "!pharmacy U reception", HOSP),
    ("avoid-until", "Avoid g4 until you reach g7.", "!g4 U g7", G),
    ("avoid-until", "Keep clear of the orchard until you have been to the greenhouse.", "!orchard U greenhouse", FARM),
    ("avoid-until", "Steer clear of the exit until you've been to the front desk.", "!exit U front_desk", OFFICE),
    ("avoid-until", "As long as you have not been to room 1, stay away from room 2.", "!r2 U r1", R),
    # stay-in
    ("stay-in", "Remain inside the greenhouse at all times.", "G greenhouse", FARM),
    ("stay-in", "Do not ever leave the study.", "G study", HOME),
    ("stay-in", "You have to stay in the waiting room the entire time.", "G waiting_room", HOSP),
    ("stay-in", "Always remain in g3.", "G g3", G),
    ("stay-in", "Never step outside the corridor.", "G corridor", OFFICE),
    # stay-until
    ("stay-until", "Wait in the corridor until you can get to the exit.", "corridor U exit", OFFICE),
    ("stay-until", "Stay in room 1 until you reach room 2.", "r1 U r2", R),
    ("stay-until", "Until you reach the pond, remain in the orchard.", "orchard U pond", FARM),
    ("stay-until", "Keep to the living room until you get to the kitchen.", "living_room U kitchen", HOME),
    ("stay-until", "The robot should remain in the waiting room until it reaches radiology.",
     "waiting_room U radiology", HOSP),
    # reach-and-stay
    ("reach-stay", "Go to the porch and wait there.", "F G porch", HOME),
    ("reach-stay", "Eventually end up in the barn and stay there forever.", "F G barn", FARM),
    ("reach-stay", "Make your way to g2 and remain there.", "F G g2", G),
    ("reach-stay", "Get to the front desk and never leave it.", "F G front_desk", OFFICE),
    ("reach-stay", "Head over to ward A and stay put.", "F G ward_a", HOSP),
    ("reach-stay", "Go to room 5 and don't leave.", "F G r5", R),
    # patrolling
    ("patrol", "Keep visiting the barn and the silo.", "G F barn & G F silo", FARM),
    ("patrol", "Patrol ward A and ward B.", "G F ward_a & G F ward_b", HOSP),
    ("patrol", "Visit g1 over and over again.", "G F g1", G),
    ("patrol", "Repeatedly go to the kitchen.", "G F kitchen", HOME),
    ("patrol", "Never stop going to the mailroom.", "G F mailroom", OFFICE),
    ("patrol", "Go to room 3 and room 4 infinitely often.", "G F r3 & G F r4", R),
    ("patrol", "Keep going back to the pond forever.", "G F pond", FARM),
    ("patrol", "Go to g1 and g7 and keep going back to them.", "G F g1 & G F g7", G),
    # response
    ("response", "Whenever you enter the barn, visit the pond afterwards.", "G(barn -> F pond)", FARM),
    ("response", "Each time you go to radiology, go to the pharmacy at some point after.",
     "G(radiology -> F pharmacy)", HOSP),
    ("response", "If you ever go into the garage, make sure you go to the laundry room later.",
     "G(garage -> F laundry_room)", HOME),
    ("response", "Every visit to g3 has to be followed by a visit to g6.", "G(g3 -> F g6)", G),
    ("response", "Any time the copier room is visited, the mailroom must be visited later on.",
     "G(copier_room -> F mailroom)", OFFICE),
    ("response", "After every trip to room 1, go to room 2.", "G(r1 -> F r2)", R),
    ("response", "When you visit the stable, you have to go to the tool shed afterwards.",
     "G(stable -> F tool_shed)", FARM),
    # immediate response
    ("immediate-response", "Every time you pass through reception, go straight to the pharmacy.",
     "G(reception -> X pharmacy)", HOSP),
    ("immediate-response", "Whenever you are in g2, move to g5 immediately.", "G(g2 -> X g5)", G),
    ("immediate-response", "Each visit to the barn must be immediately followed by a visit to the silo.",
     "G(barn -> X silo)", FARM),
    ("immediate-response", "Each time you walk into the kitchen, head to the living room straight away.",
     "G(kitchen -> X living_room)", HOME),
    ("immediate-response", "If you go to the corridor, go to the exit right away.", "G(corridor -> X exit)", OFFICE),
    # future avoidance
    ("future-avoidance", "Once you've visited the attic, you must not go into the basement anymore.",
     "G(attic -> G !basement)", HOME),
    ("future-avoidance", "After you reach g4, never enter g1.", "G(g4 -> G !g1)", G),
    ("future-avoidance", "Once the icu has been visited, the cafeteria must be avoided from then on.",
     "G(icu -> G !cafeteria)", HOSP),
    ("future-avoidance", "When you have been to the pond, keep away from the orchard for good.",
     "G(pond -> G !orchard)", FARM),
    ("future-avoidance", "Never go to room 6 after visiting room 3.", "G(r3 -> G !r6)", R),
    ("future-avoidance", "Do not enter the server closet after you have been in the break room.",
     "G(break_room -> G !server_closet)", OFFICE),
    # right after, and only then
    ("right-after-only", "Go to the pond right after the barn, and only then.", right_after_only("barn", "pond"), FARM),
    ("right-after-only", "Visit g7 immediately after g2 and at no other time.", right_after_only("g2", "g7"), G),
    ("right-after-only", "Always go to the pharmacy directly after radiology, and never go to the pharmacy otherwise.",
     right_after_only("radiology", "pharmacy"), HOSP),
    ("right-after-only", "Enter the porch right after the garage, and only then.", right_after_only("garage", "porch"), HOME),
    # counting
    ("counting", "Visit the kitchen no more than twice.", at_most("kitchen", 2), HOME),
    ("counting", "Go to g3 at least three times.", at_least("g3", 3), G),
    ("counting", "Visit the pond exactly twice.", exactly("pond", 2), FARM),
    ("counting", "Enter the cafeteria at most once.", at_most("cafeteria", 1), HOSP),
    ("counting", "Go to the mailroom two times or more.", at_least("mailroom", 2), OFFICE),
    ("counting", "Go to room 4 just once.", exactly("r4", 1), R),
    ("counting", "The barn should be visited at least twice.", at_least("barn", 2), FARM),
    ("counting", "Don't go to the attic more than once.", at_most("attic", 1), HOME),
    ("counting", "Visit g8 precisely three times.", exactly("g8", 3), G),
    ("counting", "Go to radiology not more than two times.", at_most("radiology", 2), HOSP),
    ("counting", "Stop by the copier room twice.", exactly("copier_room", 2), OFFICE),
    ("counting", "The greenhouse has to be entered no fewer than two times.", at_least("greenhouse", 2), FARM),
    # combinations and discourse
    ("combination", "Go to the kitchen, then the study, and stay away from the nursery the whole time.",
     "F(kitchen & F study) & G !nursery", HOME),
    ("combination", "Visit g1 and then g2, but never go through g3.", "F(g1 & F g2) & G !g3", G),
    ("combination", "First check the barn, then the stable; don't go anywhere near the pond.",
     "F(barn & F stable) & G !pond", FARM),
    ("combination", "Go to ward A and ward B, and whenever you visit ward B, go to the pharmacy afterwards.",
     "F ward_a & F ward_b & G(ward_b -> F pharmacy)", HOSP),
    ("combination", "Visit the mailroom and then the meeting room, and after that stay in the meeting room.",
     "F(mailroom & F G meeting_room)", OFFICE),
    ("combination", "Go to room 1 and room 2 but avoid room 3.", "F r1 & F r2 & G !r3", R),
    ("combination", "Never enter the icu, and keep visiting reception.", "G !icu & G F reception", HOSP),
    ("combination", "Go to the garage and then come back.", "F(garage & F home_base)", HOME + [START]),
    ("combination", "Head to the silo, then return to where you started.", "F(silo & F home_base)", FARM + [START]),
    ("combination", "Go to g6 without passing through g5, and then go to g4.", "F(g6 & F g4) & G !g5", G),
    ("combination", "Reach the exit, but not before the front desk and never through the server closet.",
     "(!exit U front_desk) & F exit & G !server_closet", OFFICE),
    # unless
    ("unless", "Do not go into the nursery unless you have been to the bathroom.",
     "(!nursery U bathroom) | G !nursery", HOME),
    ("unless", "Stay in the orchard unless you reach the pond.", "(orchard U pond) | G orchard", FARM),
    ("unless", "Never enter ward B unless you have visited reception first.", "(!ward_b U reception) | G !ward_b", HOSP),
    # conditional
    ("conditional", "If you are in the study, don't leave.", "G(study -> G study)", HOME),
    ("conditional", "If you enter the barn, go to the stable afterwards.", "G(barn -> F stable)", FARM),
    ("conditional", "Should you visit g2, you must then visit g4.", "G(g2 -> F g4)", G),
    # permission
    ("permission", "Go to the mailroom. After that you may go to the break room.", "F mailroom", OFFICE),
    ("permission", "Visit room 2; you are allowed to go to room 3 as well if you want.", "F r2", R),
    # many places (town map)
    ("many-place", "Take me to the bakery.", "F maple_bakery", TOWN),
    ("many-place", "Could you drop by the Thai restaurant?", "F lotus_garden", TOWN),
    ("many-place", "Go to Blue Heron Books and then to the train station.", "F(blue_heron_books & F union_station)", TOWN),
    ("many-place", "Stop at the pharmacy, but stay away from the hospital.", "F central_pharmacy & G !st_jude", TOWN),
    ("many-place", "Visit the library and the cinema in any order.", "F greenway_library & F starlight_cinema", TOWN),
    ("many-place", "Never go near the fire station.", "G !fire_station_7", TOWN),
    ("many-place", "Go to Mama Rosa's and then come back.", "F(mama_rosa & F home_base)", TOWN),
    ("many-place", "Head to Dragon Palace or Lotus Garden.", "F(dragon_palace | lotus_garden)", TOWN),
    ("many-place", "Visit the farmers market at least twice.", at_least("harvest_market", 2), TOWN),
    ("many-place", "Whenever you go to the bank, go to the police station afterwards.",
     "G(first_national -> F pine_street_police)", TOWN),
    ("many-place", "Go to the coffee shop, then the gym, then the mall.",
     "F(sunrise_cafe & F(ironworks_gym & F westfield_mall))", TOWN),
    ("many-place", "Keep out of the school until you have been to the dentist.", "!elm_school U harbor_dental", TOWN),
    ("many-place", "Go to the Sunrise Cafe and stay there.", "F G sunrise_cafe", TOWN),
    ("many-place", "Please visit the art museum, but not before the park.",
     "(!city_museum U riverside_park) & F city_museum", TOWN),
    ("many-place", "Go to the laundromat and the Oak Inn.", "F corner_laundry & F oak_inn", TOWN),
    # typos
    ("typo", "Plese go to the kitchn.", "F kitchen", HOME),
    ("typo", "Vist the orchrad and then the greenhuose.", "F(orchard & F greenhouse)", FARM),
    ("typo", "Aviod the basment.", "G !basement", HOME),
    ("typo", "Go to the farmacy but avoid radiolgy.", "F pharmacy & G !radiology", HOSP),
    ("typo", "Keep visting g2 and g4.", "G F g2 & G F g4", G),
    ("typo", "Dont enter the server closet untill you have been to the front dest.",
     "(!server_closet U front_desk) & F server_closet", OFFICE),
    ("typo", "Go to the mailrom and stay ther.", "F G mailroom", OFFICE),
    ("typo", "Visit the sillo at most once.", at_most("silo", 1), FARM),
    # refusals
    ("refuse", "Take me to the hotel, please.", None, TOWN),
    ("refuse", "Visit the pond at least zero times.", None, FARM),
    ("refuse", "Go to the kitchen and the study or the attic.", None, HOME),
    ("refuse", "Go to the swimming pool.", None, HOSP),
    ("refuse", "Visit the laundry room or the garage and the porch.", None, HOME),
    ("refuse", "Go to the restaurant.", None, TOWN),
    ("refuse", "Please tidy up.", None, OFFICE),
]


def main() -> None:
    write_set(LINES, "h2", Path(__file__).with_name("heldout2.jsonl"))


if __name__ == "__main__":
    main()
