"""Write the benchmark maps to benchmarks/maps/ (deterministic; rerun to regenerate).

* narrow.json  - 10 x 10, three walls, each crossed by one 0.2 m slot
* clutter.json - 100 x 100, 200 random rectangles
* maze.json    - 20 x 20 maze with long 1 m corridors
Each map has goal regions goal0, goal1, ... and benchmarks/maps/<name>.legs.json lists the
legs: a start point, a goal region and regions to avoid.

    python benchmarks/make_maps.py
"""

from __future__ import annotations

import json
import random
from pathlib import Path

HERE = Path(__file__).resolve().parent / "maps"


def overlaps(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def inside(p, r, pad=0.0) -> bool:
    return r[0] - pad <= p[0] <= r[2] + pad and r[1] - pad <= p[1] <= r[3] + pad


def square(c, h):
    return [round(c[0] - h, 6), round(c[1] - h, 6), round(c[0] + h, 6), round(c[1] + h, 6)]


def write(name: str, m: dict, legs: list[dict]) -> None:
    HERE.mkdir(parents=True, exist_ok=True)
    (HERE / f"{name}.json").write_text(json.dumps(m, indent=1) + "\n")
    (HERE / f"{name}.legs.json").write_text(json.dumps(legs, indent=1) + "\n")
    print(f"wrote {name}: {len(m['obstacles'])} obstacles, {len(m['regions'])} regions, {len(legs)} legs")


def carve_maze(rng: random.Random, n: int) -> set[frozenset[tuple[int, int]]]:
    """The open walls of a perfect maze on an n x n grid of cells, carved by depth-first search
    from cell (0, 0): each a pair of neighbouring cells."""
    visited = [[False] * n for _ in range(n)]
    open_walls: set[frozenset[tuple[int, int]]] = set()
    stack = [(0, 0)]
    visited[0][0] = True
    while stack:
        i, j = stack[-1]
        nbrs = [
            (i + di, j + dj)
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
            if 0 <= i + di < n and 0 <= j + dj < n and not visited[i + di][j + dj]
        ]
        if not nbrs:
            stack.pop()
            continue
        a, b = rng.choice(nbrs)
        open_walls.add(frozenset({(i, j), (a, b)}))
        visited[a][b] = True
        stack.append((a, b))
    return open_walls


def clip_walls(rects: list[list[float]], size: float) -> list[dict]:
    """Wall rectangles clipped to the workspace [0, size]^2, named w0, w1, ... (empty ones dropped)."""
    walls: list[dict] = []
    for r in rects:
        c = [max(r[0], 0.0), max(r[1], 0.0), min(r[2], size), min(r[3], size)]
        if c[0] < c[2] and c[1] < c[3]:
            walls.append({"name": f"w{len(walls)}", "rect": [round(v, 6) for v in c]})
    return walls


def narrow() -> None:
    walls = []
    slots = [(3.0, 7.5), (5.0, 2.5), (7.0, 6.0)]  # wall x, slot centre y
    for k, (x, y) in enumerate(slots):
        walls.append({"name": f"w{k}a", "rect": [x - 0.2, 0.0, x + 0.2, y - 0.1]})
        walls.append({"name": f"w{k}b", "rect": [x - 0.2, y + 0.1, x + 0.2, 10.0]})
    goals = [(9.0, 1.0), (9.0, 9.0), (1.0, 9.0)]
    regions = [{"name": f"goal{i}", "rect": square(g, 0.25)} for i, g in enumerate(goals)]
    m = {
        "schema_version": 1,
        "name": "narrow",
        "workspace": {"rect": [0, 0, 10, 10]},
        "start": [1.0, 1.0],
        "regions": regions,
        "obstacles": walls,
    }
    legs = [
        {"start": [1.0, 1.0], "goal": "goal0"},
        {"start": [1.0, 1.0], "goal": "goal1"},
        {"start": [9.0, 1.0], "goal": "goal2"},
        {"start": [1.0, 5.0], "goal": "goal0"},
    ]
    write("narrow", m, legs)


def clutter(seed: int = 7) -> None:
    rng = random.Random(seed)
    starts = [(3.0, 3.0), (97.0, 97.0), (3.0, 97.0), (97.0, 3.0), (50.0, 50.0)]
    goals = [(95.0, 95.0), (5.0, 5.0), (95.0, 5.0), (5.0, 95.0), (10.0, 50.0), (90.0, 50.0)]
    keep = [square(p, 2.0) for p in starts + goals]
    obstacles = []
    while len(obstacles) < 200:
        w, h = rng.uniform(1.0, 8.0), rng.uniform(1.0, 8.0)
        x, y = rng.uniform(0, 100 - w), rng.uniform(0, 100 - h)
        r = [round(x, 3), round(y, 3), round(x + w, 3), round(y + h, 3)]
        if any(overlaps(r, k) for k in keep):
            continue
        obstacles.append({"name": f"o{len(obstacles)}", "rect": r})
    regions = [{"name": f"goal{i}", "rect": square(g, 0.5)} for i, g in enumerate(goals)]
    m = {
        "schema_version": 1,
        "name": "clutter",
        "workspace": {"rect": [0, 0, 100, 100]},
        "start": list(starts[0]),
        "regions": regions,
        "obstacles": obstacles,
    }
    legs = [{"start": list(starts[i]), "goal": f"goal{i}"} for i in range(5)]
    write("clutter", m, legs)


def maze(seed: int = 3, n: int = 10, cell: float = 2.0, wall: float = 0.5) -> None:
    """A perfect maze on an n x n grid of cells, carved by depth-first search."""
    rng = random.Random(seed)
    open_walls = carve_maze(rng, n)
    size = n * cell
    obstacles = []
    half = wall / 2
    # Wall posts at every grid corner, then the closed walls between cells.
    for i in range(n + 1):
        for j in range(n + 1):
            obstacles.append([i * cell - half, j * cell - half, i * cell + half, j * cell + half])
    for i in range(n):
        for j in range(n + 1):
            # horizontal wall below cell (i, j) / above (i, j-1)
            if 0 < j < n and frozenset({(i, j - 1), (i, j)}) in open_walls:
                continue
            obstacles.append([i * cell + half, j * cell - half, (i + 1) * cell - half, j * cell + half])
    for i in range(n + 1):
        for j in range(n):
            if 0 < i < n and frozenset({(i - 1, j), (i, j)}) in open_walls:
                continue
            obstacles.append([i * cell - half, j * cell + half, i * cell + half, (j + 1) * cell - half])
    clipped = clip_walls(obstacles, size)
    centre = lambda i, j: ((i + 0.5) * cell, (j + 0.5) * cell)  # noqa: E731
    goals = [centre(n - 1, n - 1), centre(0, n - 1), centre(n - 1, 0), centre(n // 2, n // 2)]
    regions = [{"name": f"goal{k}", "rect": square(g, 0.3)} for k, g in enumerate(goals)]
    m = {
        "schema_version": 1,
        "name": "maze",
        "workspace": {"rect": [0, 0, size, size]},
        "start": list(centre(0, 0)),
        "regions": regions,
        "obstacles": clipped,
    }
    legs = [{"start": list(centre(0, 0)), "goal": f"goal{k}"} for k in range(4)]
    legs.append({"start": list(centre(n - 1, n - 1)), "goal": "goal1"})
    write("maze", m, legs)


def paper() -> None:
    """The paper's sequential task as legs: start -> g1, then g1 -> g2 -> g3 -> g4 avoiding us."""
    src = json.loads((HERE.parent.parent / "examples" / "paper.json").read_text())
    centre = {
        r["name"]: [(r["rect"][0] + r["rect"][2]) / 2, (r["rect"][1] + r["rect"][3]) / 2]
        for r in src["regions"]
    }
    legs = [
        {"start": src["start"], "goal": "g1"},
        {"start": centre["g1"], "goal": "g2", "avoid": ["us"]},
        {"start": centre["g2"], "goal": "g3", "avoid": ["us"]},
        {"start": centre["g3"], "goal": "g4", "avoid": ["us"]},
    ]
    (HERE / "paper.legs.json").write_text(json.dumps(legs, indent=1) + "\n")
    print("wrote paper legs (map: examples/paper.json)")


# --------------------------------------------------------------------------------------------
# maps for a robot of real size (robot_size.py); every map carries one task of each kind
# --------------------------------------------------------------------------------------------
def task_map(
    name: str,
    description: str,
    extent: tuple[float, float],
    start: list[float],
    robot_radius: float,
    regions: list[dict],
    obstacles: list[dict],
    tasks: dict[str, tuple[str, str]],
) -> dict:
    """A map of this section: workspace [0, w] x [0, h] for extent (w, h), and its tasks, one of
    each kind, given as kind -> (English text, LTL formula)."""
    return {
        "schema_version": 1,
        "name": name,
        "description": description,
        "workspace": {"rect": [0, 0, extent[0], extent[1]]},
        "start": start,
        "robot_radius": robot_radius,
        "regions": regions,
        "obstacles": obstacles,
        "tasks": {kind: {"text": text, "ltl": ltl} for kind, (text, ltl) in tasks.items()},
    }


def wall_with_doors(axis: str, at: float, lo: float, hi: float, doors, thick: float, name: str) -> list[dict]:
    """A wall along x (axis "x": y = at) or y (axis "y": x = at) from lo to hi, cut by doors
    given as (centre, width)."""
    cuts = sorted((c - w / 2, c + w / 2) for c, w in doors)
    pieces, cur = [], lo
    for a, b in cuts:
        if a > cur:
            pieces.append((cur, a))
        cur = b
    if cur < hi:
        pieces.append((cur, hi))
    out = []
    for k, (a, b) in enumerate(pieces):
        r = [a, at - thick / 2, b, at + thick / 2] if axis == "x" else [at - thick / 2, a, at + thick / 2, b]
        out.append({"name": f"{name}{k}", "rect": [round(v, 6) for v in r]})
    return out


def office(name: str = "office", width: float = 20.0, rooms_per_side: int = 4, seed: int = 11) -> None:
    """An office floor: a 2 m corridor along y in [5, 7] with rooms above and below, 1.2 m doors
    (4 robot radii), furniture, and a wet floor across the lower half of the corridor.

    ``width`` 20 with 4 rooms a side is the full floor (20 x 12 m); 10 with 2 a side is the
    small one the tests use."""
    rng = random.Random(seed)
    radius, thick, door = 0.3, 0.1, 1.2
    height = 12.0
    room_w = width / rooms_per_side
    top_names = ["lab_a", "lab_b", "meeting", "library"][:rooms_per_side]
    bottom_names = ["kitchen", "office", "storage", "charging"][:rooms_per_side]
    if rooms_per_side == 2:
        top_names, bottom_names = ["lab_a", "lab_b"], ["kitchen", "charging"]
    obstacles: list[dict] = []
    doors_top = [((i + 0.5) * room_w + rng.uniform(-0.8, 0.8), door) for i in range(rooms_per_side)]
    doors_bottom = [((i + 0.5) * room_w + rng.uniform(-0.8, 0.8), door) for i in range(rooms_per_side)]
    obstacles += wall_with_doors("x", 7.0 + thick / 2, 0.0, width, doors_top, thick, "wall_top")
    obstacles += wall_with_doors("x", 5.0 - thick / 2, 0.0, width, doors_bottom, thick, "wall_bottom")
    regions: list[dict] = []
    for i in range(1, rooms_per_side):
        x = i * room_w
        # interior walls; the first pair of top rooms has a door between them
        inner = [(9.5, door)] if i == 1 else []
        obstacles += wall_with_doors("y", x, 7.0 + thick, height, inner, thick, f"wall_t{i}_")
        obstacles += wall_with_doors("y", x, 0.0, 5.0 - thick, [], thick, f"wall_b{i}_")
    for i in range(rooms_per_side):
        x0, x1 = i * room_w, (i + 1) * room_w
        lo0 = x0 + (thick / 2 if i > 0 else 0.0)
        hi1 = x1 - (thick / 2 if i < rooms_per_side - 1 else 0.0)
        regions.append({"name": top_names[i], "rect": [round(lo0, 6), 7.0 + thick, round(hi1, 6), height]})
        regions.append({"name": bottom_names[i], "rect": [round(lo0, 6), 0.0, round(hi1, 6), 5.0 - thick]})
        # furniture: a table in the middle of each room (leaving 1 m+ around it) and a
        # cabinet against the outer wall, away from the door
        cx = 0.5 * (x0 + x1) + rng.uniform(-0.5, 0.5)
        tw, th = rng.uniform(1.0, 1.8), rng.uniform(0.6, 1.0)
        obstacles.append(
            {
                "name": f"table_t{i}",
                "rect": [round(cx - tw / 2, 3), 9.3, round(cx + tw / 2, 3), round(9.3 + th, 3)],
            }
        )
        cx = 0.5 * (x0 + x1) + rng.uniform(-0.5, 0.5)
        obstacles.append(
            {
                "name": f"table_b{i}",
                "rect": [round(cx - tw / 2, 3), 2.0, round(cx + tw / 2, 3), round(2.0 + th, 3)],
            }
        )
        obstacles.append(
            {"name": f"cabinet_t{i}", "rect": [round(x0 + 0.3, 3), 11.4, round(x0 + 1.5, 3), 12.0]}
        )
        obstacles.append(
            {"name": f"cabinet_b{i}", "rect": [round(x1 - 1.5, 3), 0.0, round(x1 - 0.3, 3), 0.6]}
        )
    # plants and bins in the corridor, against its walls
    for k in range(rooms_per_side):
        x = (k + 0.92) * room_w - 0.4
        obstacles.append({"name": f"plant{k}", "rect": [round(x, 3), 6.55, round(x + 0.4, 3), 6.95]})
    # the charging dock: in the last bottom room's far corner, away from the cabinet
    xd = width - room_w
    regions.append({"name": "dock", "rect": [round(xd + 0.2, 3), 3.4, round(xd + 1.4, 3), 4.6]})
    # a wet floor across the lower half of the corridor, in front of the second bottom door
    xw = 10.0 if rooms_per_side > 2 else width / 2 + 1.0
    regions.append({"name": "wet_floor", "rect": [round(xw, 3), 5.0, round(xw + 1.5, 3), 6.0]})
    regions.append({"name": "corridor", "rect": [0.0, 5.0, width, 7.0]})
    b = bottom_names
    t = top_names
    tasks = {
        "visit": ("Go to the charging dock.", "F dock"),
        "sequence": (f"Visit {t[0]}, then {t[1]}.", f"F({t[0]} & F {t[1]})"),
        "coverage": (
            f"Visit {t[1]}, {b[0]} and the dock in any order.",
            f"F {t[1]} & F {b[0]} & F dock",
        ),
        "choice": (f"Go to {t[0]} or {b[0]}, then to the dock.", f"F(({t[0]} | {b[0]}) & F dock)"),
        "reach_avoid": ("Go to the dock and never step on the wet floor.", "F dock & G !wet_floor"),
        "avoid_until": (
            f"Do not enter {t[1]} before {t[0]}; then visit {t[1]}.",
            f"(!{t[1]} U {t[0]}) & F {t[1]}",
        ),
        "future_avoidance": (
            f"Visit {t[0]}, then {t[1]}, then the charging dock; never the wet floor.",
            f"F({t[0]} & F({t[1]} & F dock)) & G !wet_floor",
        ),
        "after_avoid": (
            f"Go to {b[0]}, then the dock; once in {b[0]}, never enter the wet floor.",
            f"F({b[0]} & F dock) & G({b[0]} -> G !wet_floor)",
        ),
        "patrol": (
            f"Patrol {t[0]} and {t[1]} twice, then go to the dock.",
            f"F({t[0]} & F({t[1]} & F({t[0]} & F({t[1]} & F dock))))",
        ),
        "response": (
            f"Visit {b[0]}; every time you are in {b[0]}, go to the dock afterwards.",
            f"F {b[0]} & G({b[0]} -> F dock)",
        ),
        "counting": (f"Visit {b[0]} twice.", f"F({b[0]} & F(!{b[0]} & F {b[0]}))"),
    }
    description = f"office floor {width:g} x {height:g} m, robot radius {radius} m, doors {door} m"
    m = task_map(name, description, (width, height), [0.8, 6.5], radius, regions, obstacles, tasks)
    write_map(name, m)


def warehouse(name: str = "warehouse", seed: int = 5) -> None:
    """A warehouse floor (30 x 20 m, robot radius 0.35 m): rows of shelf racks with 1.2 m
    aisles, a loading bay behind a wall with two doors of 1.0 and 1.4 m (2.9 and 4 radii),
    pallets left in the cross aisle and two no-go zones (a forklift lane, a spill)."""
    rng = random.Random(seed)
    radius = 0.35
    W, H = 30.0, 20.0
    obstacles: list[dict] = []
    # the office/loading wall at x = 6 with two doors
    obstacles += wall_with_doors("y", 6.0, 0.0, H, [(5.0, 1.0), (15.0, 1.4)], 0.2, "bay_wall")
    # racks: 6 rows of shelves along x, each 0.8 m deep, 1.2 m aisles, cut by a 2 m cross aisle
    x_left, x_right, cross = 7.5, 28.5, (17.0, 19.0)
    y = 2.0
    racks = 0
    aisle_centres = []
    for row in range(8):
        y0, y1 = y, y + 0.8
        for xa, xb in ((x_left, cross[0]), (cross[1], x_right)):
            obstacles.append({"name": f"rack{racks}", "rect": [xa, round(y0, 3), xb, round(y1, 3)]})
            racks += 1
        aisle_centres.append(y1 + 0.6)
        y = y1 + 1.2 + (0.8 if row % 2 == 1 else 0.0)  # back-to-back pairs have a wider aisle
        if y + 0.8 > H - 1.5:
            break
    # pallets in the cross aisle and the bay
    for k in range(3):
        py = rng.uniform(6.5, 13.0)  # clear of the doors at y = 5 and 15
        obstacles.append(
            {"name": f"pallet{k}", "rect": [2.0 + 1.3 * k, round(py, 3), 3.0 + 1.3 * k, round(py + 1.0, 3)]}
        )
    regions = [
        {"name": "loading_bay", "rect": [0.0, 0.0, 1.5, 4.0]},
        {"name": "packing", "rect": [0.0, 16.0, 2.0, 20.0]},
        {"name": "charger", "rect": [28.6, 18.6, 29.8, 19.8]},
        {
            "name": "pick_a",
            "rect": [10.0, round(aisle_centres[0] - 0.6, 3), 12.0, round(aisle_centres[0] + 0.6, 3)],
        },
        {
            "name": "pick_b",
            "rect": [24.0, round(aisle_centres[3] - 0.6, 3), 26.0, round(aisle_centres[3] + 0.6, 3)],
        },
        {
            "name": "pick_c",
            "rect": [13.0, round(aisle_centres[5] - 0.6, 3), 15.0, round(aisle_centres[5] + 0.6, 3)],
        },
        {"name": "forklift_lane", "rect": [cross[0], 0.0, cross[1], 8.0]},
        {
            "name": "spill",
            "rect": [20.0, round(aisle_centres[2] - 0.6, 3), 22.0, round(aisle_centres[2] + 0.6, 3)],
        },
    ]
    tasks = {
        "visit": ("Go to pick station b.", "F pick_b"),
        "sequence": ("Go to pick a, then pick b, then packing.", "F(pick_a & F(pick_b & F packing))"),
        "coverage": (
            "Visit pick a, pick b and pick c in any order.",
            "F pick_a & F pick_b & F pick_c",
        ),
        "choice": ("Go to pick a or pick c, then to packing.", "F((pick_a | pick_c) & F packing)"),
        "reach_avoid": (
            "Go to the charger, avoiding the forklift lane.",
            "F charger & G !forklift_lane",
        ),
        "avoid_until": (
            "Stay out of packing until you have been to pick c; then go to packing.",
            "(!packing U pick_c) & F packing",
        ),
        "future_avoidance": (
            "Pick a, then pick b, then the charger; never the spill or the forklift lane.",
            "F(pick_a & F(pick_b & F charger)) & G !spill & G !forklift_lane",
        ),
        "after_avoid": (
            "Go to pick b, then the loading bay; after pick b, never cross the forklift lane.",
            "F(pick_b & F loading_bay) & G(pick_b -> G !forklift_lane)",
        ),
        "patrol": (
            "Go between pick a and pick c twice, then to the charger.",
            "F(pick_a & F(pick_c & F(pick_a & F(pick_c & F charger))))",
        ),
        "response": (
            "Visit pick b; whenever you are at pick b, go to packing afterwards.",
            "F pick_b & G(pick_b -> F packing)",
        ),
        "counting": (
            "Visit the loading bay twice.",
            "F(loading_bay & F(!loading_bay & F loading_bay))",
        ),
    }
    description = "warehouse floor 30 x 20 m, robot radius 0.35 m, aisles 1.2 m, doors 1.0 and 1.4 m"
    m = task_map(name, description, (W, H), [3.0, 1.0], radius, regions, obstacles, tasks)
    write_map(name, m)


def slots(name: str = "slots", walls: int = 2, size: float = 10.0) -> None:
    """Walls crossed by 0.2 m slots for a point robot (robot_radius 0)."""
    obstacles: list[dict] = []
    xs = [size * (k + 1) / (walls + 1) for k in range(walls)]
    slot_y = [0.7 * size, 0.25 * size, 0.6 * size][:walls]
    for k, (x, y) in enumerate(zip(xs, slot_y, strict=True)):
        obstacles.append(
            {"name": f"w{k}a", "rect": [round(x - 0.15, 6), 0.0, round(x + 0.15, 6), round(y - 0.1, 6)]}
        )
        obstacles.append(
            {"name": f"w{k}b", "rect": [round(x - 0.15, 6), round(y + 0.1, 6), round(x + 0.15, 6), size]}
        )
    regions = [
        {"name": "a", "rect": [round(size - 1.5, 3), 0.5, round(size - 0.5, 3), 1.5]},
        {
            "name": "b",
            "rect": [round(size - 1.5, 3), round(size - 1.5, 3), round(size - 0.5, 3), round(size - 0.5, 3)],
        },
        {
            "name": "c",
            "rect": [
                round(xs[0] + 0.8, 3),
                round(size / 2 - 0.5, 3),
                round(xs[0] + 1.8, 3),
                round(size / 2 + 0.5, 3),
            ],
        },
        {
            "name": "hazard",
            "rect": [
                round(xs[-1] + 0.5, 3),
                round(size / 2 - 1.0, 3),
                round(xs[-1] + 1.5, 3),
                round(size / 2 + 1.0, 3),
            ],
        },
    ]
    tasks = {
        "visit": ("Go to a.", "F a"),
        "sequence": ("Go to c, then a, then b.", "F(c & F(a & F b))"),
        "coverage": ("Visit a, b and c.", "F a & F b & F c"),
        "choice": ("Go to a or b, then c.", "F((a | b) & F c)"),
        "reach_avoid": ("Go to b, never through the hazard.", "F b & G !hazard"),
        "avoid_until": ("Stay out of a until you have been to b, then go to a.", "(!a U b) & F a"),
        "future_avoidance": (
            "Go to c, then b, then a; never the hazard.",
            "F(c & F(b & F a)) & G !hazard",
        ),
        "after_avoid": (
            "Go to b, then a; after b never the hazard.",
            "F(b & F a) & G(b -> G !hazard)",
        ),
        "patrol": ("Go between a and b twice.", "F(a & F(b & F(a & F b)))"),
        "response": ("Visit c; whenever you are in c, go to a afterwards.", "F c & G(c -> F a)"),
        "counting": ("Visit c twice.", "F(c & F(!c & F c))"),
    }
    description = f"{walls} walls with 0.2 m slots, point robot"
    m = task_map(name, description, (size, size), [1.0, 1.0], 0.0, regions, obstacles, tasks)
    write_map(name, m)


def robot_maze(
    name: str = "maze_robot", seed: int = 4, n: int = 8, cell: float = 1.5, wall: float = 0.2, trap=(3, 2)
) -> None:
    """A perfect maze (depth-first carving) for a robot of radius 0.25 m: corridors 1.3 m
    (5.2 radii), openings between wall posts 1.3 m."""
    rng = random.Random(seed)
    open_walls = carve_maze(rng, n)
    # a few extra openings so that tasks have alternative routes
    for _ in range(n):
        i, j = rng.randrange(n - 1), rng.randrange(n)
        open_walls.add(frozenset({(i, j), (i + 1, j)}))
    size = n * cell
    half = wall / 2
    rects = []
    for i in range(n):
        for j in range(n + 1):
            if 0 < j < n and frozenset({(i, j - 1), (i, j)}) in open_walls:
                continue
            rects.append([i * cell - half, j * cell - half, (i + 1) * cell + half, j * cell + half])
    for i in range(n + 1):
        for j in range(n):
            if 0 < i < n and frozenset({(i - 1, j), (i, j)}) in open_walls:
                continue
            rects.append([i * cell - half, j * cell - half, i * cell + half, (j + 1) * cell + half])
    obstacles = clip_walls(rects, size)

    def room(i: int, j: int, h: float = 0.4) -> list[float]:
        return square(((i + 0.5) * cell, (j + 0.5) * cell), h)

    regions = [
        {"name": "exit", "rect": room(n - 1, n - 1)},
        {"name": "a", "rect": room(0, n - 1)},
        {"name": "b", "rect": room(n - 1, 0)},
        {"name": "c", "rect": room(n // 2, n // 2)},
        {"name": "trap", "rect": room(*trap, 0.5)},
    ]
    tasks = {
        "visit": ("Find the exit.", "F exit"),
        "sequence": ("Go to a, then b, then the exit.", "F(a & F(b & F exit))"),
        "coverage": ("Visit a, b and c.", "F a & F b & F c"),
        "choice": ("Go to a or b, then c.", "F((a | b) & F c)"),
        "reach_avoid": ("Find the exit without entering the trap.", "F exit & G !trap"),
        "avoid_until": (
            "Keep out of the exit until you have been to b; then go to the exit.",
            "(!exit U b) & F exit",
        ),
        "future_avoidance": (
            "Go to c, then b, then the exit; never the trap.",
            "F(c & F(b & F exit)) & G !trap",
        ),
        "after_avoid": ("Go to c, then a; after c never the trap.", "F(c & F a) & G(c -> G !trap)"),
        "patrol": ("Go between a and c twice.", "F(a & F(c & F(a & F c)))"),
        "response": (
            "Visit b; whenever you are in b, go to the exit afterwards.",
            "F b & G(b -> F exit)",
        ),
        "counting": ("Visit c twice.", "F(c & F(!c & F c))"),
    }
    description = f"{n} x {n} maze, {cell} m cells, {wall} m walls, robot radius 0.25 m"
    m = task_map(name, description, (size, size), [0.5 * cell, 0.5 * cell], 0.25, regions, obstacles, tasks)
    write_map(name, m)


def random_field(name: str, count: int, size: float, seed: int, radius: float = 0.0) -> None:
    """``count`` random rectangles (0.2-1.2 m a side, they may overlap) in a size x size
    field; goal regions and the start are kept free."""
    rng = random.Random(seed)
    start = (1.0, 1.0)
    goals = {
        "g1": (size - 1.5, size - 1.5),
        "g2": (1.5, size - 1.5),
        "g3": (size - 1.5, 1.5),
        "g4": (size / 2, size / 2),
    }
    avoid = (size * 0.3, size * 0.6)
    keep = [square(start, 0.8)] + [square(g, 0.8) for g in goals.values()] + [square(avoid, 1.0)]
    obstacles = []
    while len(obstacles) < count:
        w, h = rng.uniform(0.2, 1.2), rng.uniform(0.2, 1.2)
        x, y = rng.uniform(0, size - w), rng.uniform(0, size - h)
        r = [round(x, 3), round(y, 3), round(x + w, 3), round(y + h, 3)]
        if any(overlaps(r, k) for k in keep):
            continue
        obstacles.append({"name": f"o{len(obstacles)}", "rect": r})
    regions = [{"name": g, "rect": square(c, 0.4)} for g, c in goals.items()]
    regions.append({"name": "zone", "rect": square(avoid, 0.8)})
    tasks = {
        "visit": ("Go to g1.", "F g1"),
        "sequence": ("Go to g2, then g1, then g3.", "F(g2 & F(g1 & F g3))"),
        "coverage": ("Visit g1, g2 and g3.", "F g1 & F g2 & F g3"),
        "choice": ("Go to g2 or g3, then g4.", "F((g2 | g3) & F g4)"),
        "reach_avoid": ("Go to g2, never through the zone.", "F g2 & G !zone"),
        "avoid_until": (
            "Stay out of g1 until you have been to g4; then go to g1.",
            "(!g1 U g4) & F g1",
        ),
        "future_avoidance": (
            "Go to g4, then g2, then g1; never the zone.",
            "F(g4 & F(g2 & F g1)) & G !zone",
        ),
        "after_avoid": (
            "Go to g4, then g2; after g4 never the zone.",
            "F(g4 & F g2) & G(g4 -> G !zone)",
        ),
        "patrol": ("Go between g4 and g3 twice.", "F(g4 & F(g3 & F(g4 & F g3)))"),
        "response": (
            "Visit g3; whenever you are in g3, go to g4 afterwards.",
            "F g3 & G(g3 -> F g4)",
        ),
        "counting": ("Visit g4 twice.", "F(g4 & F(!g4 & F g4))"),
    }
    description = f"{count} random rectangles in {size:g} x {size:g} m"
    m = task_map(name, description, (size, size), list(start), radius, regions, obstacles, tasks)
    write_map(name, m, compact=len(obstacles) > 500)


def write_map(name: str, m: dict, compact: bool = False) -> None:
    HERE.mkdir(parents=True, exist_ok=True)
    text = json.dumps(m, separators=(",", ":")) if compact else json.dumps(m, indent=1)
    (HERE / f"{name}.json").write_text(text + "\n")
    print(
        f"wrote {name}: {len(m['obstacles'])} obstacles, {len(m['regions'])} regions, {len(m['tasks'])} tasks"
    )


#: The maps of benchmarks/robot_size.py and the small versions the tests use.
ROBOT_SIZE_MAPS = ("office", "warehouse", "slots", "maze_robot", "random2000", "random10000")
SMALL_MAPS = ("office_small", "slots_small", "maze_small", "random200")


def robot_size_maps() -> None:
    office()
    warehouse()
    slots()
    robot_maze()
    random_field("random2000", 2000, 60.0, seed=21, radius=0.1)
    random_field("random10000", 10000, 130.0, seed=22)
    office("office_small", width=10.0, rooms_per_side=2)
    slots("slots_small", walls=1, size=6.0)
    robot_maze("maze_small", n=4, trap=(0, 1))
    random_field("random200", 200, 20.0, seed=23, radius=0.2)


if __name__ == "__main__":
    narrow()
    clutter()
    maze()
    paper()
    robot_size_maps()
