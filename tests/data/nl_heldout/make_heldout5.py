"""Write ``heldout5.jsonl``: a fifth held-out set, written after the grammar was widened
for the registers of ``heldout4.jsonl`` (task verbs, drone verbs, fillers) and measured
once; no rule is written from it.

Every sentence below was written by hand for this file in the same registers as
``make_heldout4.py`` (drones, household and warehouse robots, crowd-worker phrasing), over
new scenes, so that its figure says how the widened grammar does on sentences it was not
developed on. The formulas follow the conventions of ``../nl_challenge/README.md``. Run
from the repository root: ``python tests/data/nl_heldout/make_heldout5.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from heldout_common import at_least, at_most, exactly, ordered, strict, unless, write_set  # noqa: E402

HOME = {"name": "home_base", "description": "home base where the robot starts"}
CITY = ["museum", "harbor", "lighthouse", "plaza", "train_station", "hospital", "rooftop"]
CITY_HOME = CITY[:6] + [HOME]
FLAT = ["kitchen", "study", "balcony", "nursery", "pantry", "closet", "charging_dock"]
FLAT_HOME = ["kitchen", "study", "balcony", "nursery", "pantry", HOME]
DEPOT = ["loading_bay", "shelf_a", "shelf_b", "office", "break_area", "cold_room", "exit"]
SCHOOL = ["classroom", "gym", "library", "cafeteria", "playground", "principal_office"]
R = [f"r{i}" for i in range(1, 7)]

# (construction, text, ltl or None for a refusal, regions)
LINES: list[tuple[str, str, str | None, list]] = [
    # visit
    ("visit", "fly over to the lighthouse", "F lighthouse", CITY),
    ("visit", "land on the rooftop please", "F rooftop", CITY),
    ("visit", "hover above the plaza", "F plaza", CITY),
    ("visit", "could you head to the library", "F library", SCHOOL),
    ("visit", "robot, go into the pantry", "F pantry", FLAT),
    ("visit", "you should drive over to the loading bay", "F loading_bay", DEPOT),
    ("visit", "i want the drone to reach the harbor", "F harbor", CITY),
    ("visit", "make your way over to r4", "F r4", R),
    # task verbs
    ("task-verb", "clean the nursery", "F nursery", FLAT),
    ("task-verb", "grab a drink from the pantry", "F pantry", FLAT),
    ("task-verb", "pick up the pallet at the loading bay and take it to shelf b", "F(loading_bay & F shelf_b)",
     DEPOT),
    ("task-verb", "fetch the report from the office", "F office", DEPOT),
    ("task-verb", "bring the ball from the gym to the playground", "F(gym & F playground)", SCHOOL),
    ("task-verb", "inspect the lighthouse and then the harbor", "F(lighthouse & F harbor)", CITY),
    ("task-verb", "sweep the balcony and then go back to the charging dock", "F(balcony & F charging_dock)", FLAT),
    ("task-verb", "deliver the books to the library", "F library", SCHOOL),
    ("task-verb", "go to the cafeteria, pick up the lunch trays, and bring them to the classroom",
     "F(cafeteria & F classroom)", SCHOOL),
    ("task-verb", "take a photo of the museum", "F museum", CITY),
    ("task-verb", "vacuum the study then tidy up the kitchen", "F(study & F kitchen)", FLAT),
    ("task-verb", "collect the boxes from shelf a and drop them at the exit", "F(shelf_a & F exit)", DEPOT),
    # sequence
    ("sequence", "first fly to the museum then to the plaza and finally land on the rooftop",
     "F(museum & F(plaza & F rooftop))", CITY),
    ("sequence", "go to r1 and then r2 and then r5", "F(r1 & F(r2 & F r5))", R),
    ("sequence", "please go to the study, after that head to the balcony", "F(study & F balcony)", FLAT),
    ("sequence", "i want you to go to the gym first and after that the library", "F(gym & F library)", SCHOOL),
    ("sequence", "head to the cold room then the office", "F(cold_room & F office)", DEPOT),
    ("sequence", "fly to the harbor, then the train station, then the hospital",
     "F(harbor & F(train_station & F hospital))", CITY),
    ("sequence", "go to the break area and once you are there go to the exit", "F(break_area & F exit)", DEPOT),
    ("sequence", "visit r3 after visiting r6", "F(r6 & F r3)", R),
    # avoid / reach-avoid
    ("avoid", "never fly over the hospital", "G !hospital", CITY),
    ("avoid", "keep out of the principal office", "G !principal_office", SCHOOL),
    ("avoid", "the cold room is off limits", "G !cold_room", DEPOT),
    ("reach-avoid", "go to the kitchen but stay away from the balcony", "F kitchen & G !balcony", FLAT),
    ("reach-avoid", "fly to the lighthouse without flying over the harbor", "F lighthouse & G !harbor", CITY),
    ("reach-avoid", "go to r2 and make sure you dont go to r3", "F r2 & G !r3", R),
    ("reach-avoid", "clean the classroom and avoid the gym", "F classroom & G !gym", SCHOOL),
    # until / ordered
    ("avoid-until", "stay out of the nursery until you have been to the pantry", "!nursery U pantry", FLAT),
    ("avoid-until", "avoid the exit until you reach the office", "!exit U office", DEPOT),
    ("stay-until", "stay on the rooftop until you go to the plaza", "rooftop U plaza", CITY),
    ("stay-until", "remain in r1 until you reach r4", "r1 U r4", R),
    ("ordered", "do not go to the playground until you have visited the classroom",
     ordered("classroom", "playground"), SCHOOL),
    ("ordered", "land at the harbor but only after you fly over the museum", ordered("museum", "harbor"), CITY),
    ("ordered", "visit shelf b, but not before shelf a", ordered("shelf_a", "shelf_b"), DEPOT),
    ("strictly-ordered", "go to r5 then r6 in that order, each only once", strict("r5", "r6"), R),
    ("strictly-ordered", "visit the study and then the closet in this order, only once each",
     strict("study", "closet"), FLAT),
    # once / after, whenever
    ("future-avoid", "once you have visited the cafeteria, never enter the library", "G(cafeteria -> G !library)",
     SCHOOL),
    ("future-avoid", "after you land at the plaza do not fly over the hospital", "G(plaza -> G !hospital)", CITY),
    ("future-avoid", "after going to r2 you must avoid r6", "G(r2 -> G !r6)", R),
    ("response", "every time you go to the cold room, go to the break area afterwards",
     "G(cold_room -> F break_area)", DEPOT),
    ("response", "whenever you visit the balcony you should go to the kitchen later", "G(balcony -> F kitchen)",
     FLAT),
    ("response", "each time you enter the gym go to the cafeteria after", "G(gym -> F cafeteria)", SCHOOL),
    ("immediate-response", "whenever you reach r3 go to r1 right away", "G(r3 -> X r1)", R),
    ("immediate-response", "every time you fly over the harbor, immediately fly to the lighthouse",
     "G(harbor -> X lighthouse)", CITY),
    # counting
    ("counting", "visit the pantry at most twice", at_most("pantry", 2), FLAT),
    ("counting", "go to the loading bay at least three times", at_least("loading_bay", 3), DEPOT),
    ("counting", "fly over the museum exactly once", exactly("museum", 1), CITY),
    ("counting", "go to r4 no more than once", at_most("r4", 1), R),
    ("counting", "you should visit the library exactly two times", exactly("library", 2), SCHOOL),
    ("counting", "enter the office two or more times", at_least("office", 2), DEPOT),
    # conditionals, permissions, unless
    ("conditional", "if you are in the study, do not leave", "G(study -> G study)", FLAT),
    ("conditional", "if you go to the gym, go to the library afterwards", "G(gym -> F library)", SCHOOL),
    ("conditional", "if you fly over the plaza, never go to the rooftop after that", "G(plaza -> G !rooftop)", CITY),
    ("permission", "go to r2. after that you may go to r5", "F r2", R),
    ("permission", "fly to the museum and feel free to hover over the plaza", "F museum", CITY),
    ("permission", "you may enter the cold room only after you have been to the office",
     unless("cold_room", "office"), DEPOT),
    ("unless", "do not enter the principal office unless you have been to the classroom",
     unless("principal_office", "classroom"), SCHOOL),
    ("unless", "never go to the nursery unless you have visited the kitchen", unless("nursery", "kitchen"), FLAT),
    # stay, patrol, come back
    ("stay", "stay in the classroom", "G classroom", SCHOOL),
    ("reach-stay", "fly to the rooftop and stay there", "F G rooftop", CITY),
    ("reach-stay", "go to the charging dock and remain there", "F G charging_dock", FLAT),
    ("patrol", "keep flying between the harbor and the lighthouse", "G F harbor & G F lighthouse", CITY),
    ("patrol", "patrol shelf a and shelf b", "G F shelf_a & G F shelf_b", DEPOT),
    ("patrol", "keep checking the nursery over and over", "G F nursery", FLAT),
    ("patrol", "never stop visiting r6", "G F r6", R),
    ("come-back", "fly to the harbor and come back", "F(harbor & F home_base)", CITY_HOME),
    ("come-back", "go to the pantry, grab a snack and come back", "F(pantry & F home_base)", FLAT_HOME),
    ("come-back", "check the balcony and then return to where you started", "F(balcony & F home_base)", FLAT_HOME),
    ("come-back", "fly over the plaza then the museum then come back", "F(plaza & F(museum & F home_base))",
     CITY_HOME),
    # crowd phrasing
    ("crowd", "ok go to the gym and then the cafeteria", "F(gym & F cafeteria)", SCHOOL),
    ("crowd", "so first the study then the kitchen", "F(study & F kitchen)", FLAT),
    ("crowd", "go to shelf a then go to shelf b dont go to the cold room", "F(shelf_a & F shelf_b) & G !cold_room",
     DEPOT),
    ("crowd", "please fly to the lighthuose", "F lighthouse", CITY),
    ("crowd", "you have to go to r1 and after that you have to go to r3", "F(r1 & F r3)", R),
    ("crowd", "just go to the library thanks", "F library", SCHOOL),
    ("crowd", "go to the balcony and then the nursery and then the pantry", "F(balcony & F(nursery & F pantry))",
     FLAT),
    ("crowd", "hey robot head over to the exit", "F exit", DEPOT),
    ("crowd", "the drone has to hover over the train station", "F train_station", CITY),
    ("crowd", "go to the playground and also go to the gym", "F playground & F gym", SCHOOL),
    ("crowd", "go to r2 go to r4 and then stay there", "F(r2 & F G r4)", R),
    # refusals
    ("refuse", "fly to the airport", None, CITY),
    ("refuse", "do not clean the kitchen", None, FLAT),
    ("refuse", "visit the gym zero times", None, SCHOOL),
    ("refuse", "go to r1 or r2 and r3", None, R),
    ("refuse", "hover over the plaza for five minutes", None, CITY),
]


def main() -> None:
    write_set(LINES, "h5", Path(__file__).with_name("heldout5.jsonl"))


if __name__ == "__main__":
    main()
