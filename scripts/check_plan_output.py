"""Check the output of examples/cpp's plan_task against the map and the task, independently of the
planner: the path starts at the map's start, never comes within the robot's radius of an
obstacle, stays in the workspace, and its label trace (the regions holding densely sampled
points, consecutive repeats removed) is accepted by the DFA.

usage: python3 scripts/check_plan_output.py MAP.json TASK.dfa.json OUTPUT.txt
Only the standard library is used.
"""

from __future__ import annotations

import json
import math
import sys


def rect_distance(p: tuple[float, float], r: list[float]) -> float:
    dx = max(r[0] - p[0], 0.0, p[0] - r[2])
    dy = max(r[1] - p[1], 0.0, p[1] - r[3])
    return math.hypot(dx, dy)


def main(map_path: str, dfa_path: str, out_path: str) -> int:
    m = json.load(open(map_path))
    dfa = json.load(open(dfa_path))
    lines = open(out_path).read().splitlines()
    fields = dict(line.split(": ", 1) for line in lines if ": " in line)
    assert fields.get("status") == "solved", f"status: {fields.get('status')}"
    n = int(fields["points"])
    start_at = lines.index(f"points: {n}") + 1
    path = [tuple(map(float, line.split())) for line in lines[start_at : start_at + n]]
    assert len(path) == n >= 2, "too few points"
    start = tuple(m["start"])
    assert math.dist(path[0], start) < 1e-9, f"path starts at {path[0]}, not at the map's start {start}"
    radius = float(m.get("robot_radius", 0.0))
    ws = m["workspace"]["rect"]
    obstacles = [o["rect"] for o in m.get("obstacles", [])]
    regions = [(r["name"], r["rect"]) for r in m.get("regions", [])]
    props = dfa["propositions"]
    letters = {frozenset(x): i for i, x in enumerate(dfa["letters"])}
    length = 0.0
    trace: list[frozenset[str]] = []
    for a, b in zip(path, path[1:]):
        seg = math.dist(a, b)
        length += seg
        steps = max(1, math.ceil(seg / 0.005))
        for k in range(steps + 1):
            t = k / steps
            p = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            assert ws[0] + radius - 1e-9 <= p[0] <= ws[2] - radius + 1e-9, f"{p} leaves the workspace"
            assert ws[1] + radius - 1e-9 <= p[1] <= ws[3] - radius + 1e-9, f"{p} leaves the workspace"
            for o in obstacles:
                assert rect_distance(p, o) > radius - 1e-9, f"{p} is within the robot radius of obstacle {o}"
            letter = frozenset(
                name for name, r in regions if name in props and r[0] <= p[0] <= r[2] and r[1] <= p[1] <= r[3]
            )
            if not trace or trace[-1] != letter:
                trace.append(letter)
    assert abs(length - float(fields["length"])) < 1e-6 * max(1.0, length), "reported length differs"
    q = dfa["initial"]
    for letter in trace:
        assert letter in letters, f"letter {sorted(letter)} is not in the DFA's alphabet"
        q = dfa["transitions"][q][letters[letter]]
    shown = " ".join("{" + ",".join(sorted(x)) + "}" for x in trace if x)
    assert q in dfa["accepting"], f"the DFA rejects the path's label trace: {shown}"
    print(f"check_plan_output: {n} points, {length:.3f} m, accepted label trace {shown}")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
