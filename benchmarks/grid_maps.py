"""Occupancy grids of office floors, deterministic, at any size: rooms behind walls with doors,
a corridor across the building, unknown space outside the outer wall and in some rooms, and
single noise pixels (as a SLAM map has them). Used by the grid tests, the grid benchmark and to
write the example grid map:

    python benchmarks/grid_maps.py            # writes examples/grid/office.{pgm,yaml,json}
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

FREE, OCCUPIED, UNKNOWN = 254, 0, 205  # map_saver's grey levels


def office(
    width_px: int,
    height_px: int,
    resolution: float = 0.05,
    room_m: float = 4.0,
    noise: float = 2e-4,
    seed: int = 0,
    rough: float = 0.0,
) -> tuple[np.ndarray, dict]:
    """An office floor: ``(image, map_keys)``.

    ``image``: ``(height_px, width_px)`` uint8, top row first (the PGM's order), map_saver's
    values (254 free, 0 occupied, 205 unknown). ``map_keys``: the map keys other than the grid
    (``start``, ``regions``, ``robot_radius``, ``tasks``) in world coordinates with the origin
    at the lower-left corner. ``noise``: share of inside pixels turned into single occupied
    specks; ``rough``: probability that a free pixel next to a wall is occupied (ragged walls,
    as a SLAM map draws them).
    """
    rng = np.random.default_rng(seed)
    res = resolution
    px = lambda m: max(1, round(m / res))  # noqa: E731
    g = np.full((height_px, width_px), FREE, dtype=np.uint8)  # row 0 = bottom while building
    border = px(0.4)  # unknown band outside the outer wall
    t = px(0.15)  # wall thickness
    door = px(1.0)
    room = px(room_m)
    x0, y0 = border, border
    x1, y1 = width_px - border, height_px - border
    g[:, :x0] = UNKNOWN
    g[:, x1:] = UNKNOWN
    g[:y0, :] = UNKNOWN
    g[y1:, :] = UNKNOWN
    nx = max(1, (x1 - x0) // room)
    ny = max(1, (y1 - y0) // room)
    xs = [x0 + i * room for i in range(nx)] + [x1 - t]
    ys = [y0 + j * room for j in range(ny)] + [y1 - t]
    corridor = ny // 2  # this row of rooms is one long corridor: no walls across it
    for i, x in enumerate(xs):
        for j in range(ny):
            if 0 < i < len(xs) - 1 and j == corridor:
                continue
            lo, hi = ys[j], ys[j + 1] + t
            g[lo:hi, x : x + t] = OCCUPIED
            if 0 < i < len(xs) - 1:  # a door into the next room
                mid = (ys[j] + ys[j + 1]) // 2
                g[mid - door // 2 : mid - door // 2 + door, x : x + t] = FREE
    for j, y in enumerate(ys):
        for i in range(nx):
            lo, hi = xs[i], xs[i + 1] + t
            g[y : y + t, lo:hi] = OCCUPIED
            if 0 < j < len(ys) - 1:
                mid = (xs[i] + xs[i + 1]) // 2
                g[y : y + t, mid - door // 2 : mid - door // 2 + door] = FREE
    # Unknown patches (unmapped furniture) in every fifth room, in the room's far corner.
    patch = px(0.8)
    for i in range(nx):
        for j in range(ny):
            if j != corridor and (i * ny + j) % 5 == 3:
                g[ys[j + 1] - patch : ys[j + 1], xs[i + 1] - patch : xs[i + 1]] = UNKNOWN
    if rough > 0.0:
        wall = g == OCCUPIED
        near = np.zeros_like(wall)
        near[1:, :] |= wall[:-1, :]
        near[:-1, :] |= wall[1:, :]
        near[:, 1:] |= wall[:, :-1]
        near[:, :-1] |= wall[:, 1:]
        near &= g == FREE
        g[near & (rng.random(g.shape) < rough)] = OCCUPIED
    # Noise pixels everywhere inside.
    inside = g[y0:y1, x0:x1]
    speck = rng.random(inside.shape) < noise
    inside[speck] = OCCUPIED

    def centre(i: int, j: int) -> tuple[float, float]:
        return ((xs[i] + xs[i + 1] + t) / 2 * res, (ys[j] + ys[j + 1] + t) / 2 * res)

    def room_rect(i: int, j: int, pad_m: float) -> list[float]:
        return [
            round((xs[i] + t) * res + pad_m, 4),
            round((ys[j] + t) * res + pad_m, 4),
            round(xs[i + 1] * res - pad_m, 4),
            round(ys[j + 1] * res - pad_m, 4),
        ]

    # The start: the middle of the corridor's first room, cleared of noise.
    sx, sy = centre(0, corridor)
    c, r = int(sx / res), int(sy / res)
    clear = px(0.6)
    g[r - clear : r + clear, c - clear : c + clear] = FREE
    far_row = ny - 1 if ny - 1 != corridor else 0
    regions = [
        {
            "name": "office_a",
            "rect": room_rect(nx - 1, far_row, 0.6),
            "kind": "goal",
            "description": "far office",
        },
        {"name": "office_b", "rect": room_rect(nx - 1, 0 if far_row != 0 else ny - 1, 0.6), "kind": "goal"},
        {"name": "lab", "rect": room_rect(0, far_row, 0.6), "kind": "unsafe", "description": "keep out"},
        {
            "name": "corridor",
            "kind": "zone",
            "rect": [
                round((xs[0] + t) * res, 4),
                round((ys[corridor] + t) * res, 4),
                round(xs[-1] * res, 4),
                round(ys[corridor + 1] * res, 4),
            ],
        },
        {
            "name": "home",
            "rect": [round(sx - 0.4, 4), round(sy - 0.4, 4), round(sx + 0.4, 4), round(sy + 0.4, 4)],
            "kind": "start",
        },
    ]
    keys = {
        "start": [round(sx, 4), round(sy, 4)],
        "robot_radius": 0.2,
        "regions": regions,
        "tasks": {
            "patrol": {
                "text": "Visit office_a and office_b, never enter the lab, and come back home.",
                "ltl": "F(office_a) & F(office_b) & G(!lab) & F(office_a & F(home))",
            },
        },
    }
    return np.flipud(g).copy(), keys


def grid_yaml(image: str, resolution: float, origin=(0.0, 0.0)) -> str:
    return (
        f"image: {image}\nmode: trinary\nresolution: {resolution}\norigin: [{origin[0]}, {origin[1]}, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )


def write_grid_map(directory: Path, name: str, image: np.ndarray, keys: dict, resolution: float) -> Path:
    """Write ``name.pgm``, ``name.yaml`` (map_server) and ``name.json`` (the map file that
    references the grid and adds the regions); returns the map file's path."""
    from PIL import Image

    directory.mkdir(parents=True, exist_ok=True)
    Image.fromarray(image).save(directory / f"{name}.pgm")
    (directory / f"{name}.yaml").write_text(grid_yaml(f"{name}.pgm", resolution))
    doc = {"schema_version": 1, "name": name, "grid": f"{name}.yaml", **keys}
    path = directory / f"{name}.json"
    path.write_text(json.dumps(doc, indent=1) + "\n")
    return path


def main() -> None:
    image, keys = office(320, 240, 0.05, room_m=3.6, seed=1)
    path = write_grid_map(ROOT / "examples" / "grid", "office", image, keys, 0.05)
    print(f"wrote {path} and its grid ({image.shape[1]} x {image.shape[0]} pixels)")


if __name__ == "__main__":
    main()
