"""How ltlplan's phases grow with the input: time and peak memory, with fitted exponents.

Cases (each measured in a fresh subprocess, so its peak resident memory is its own):

* decompose  - random maps with N rectangles (N = 250 ... 10,000) and 20 goal regions
* dfa        - coverage F g1 & ... & F gn (2^n states) and sequencing F(g1 & F(g2 ...)) over
               the letters of a map (the empty letter and one per goal)
* search     - transition system x DFA product on the 1,000- and 10,000-rectangle maps with
               coverage DFAs of 2^n states (millions of product states): BFS and Dijkstra,
               product edges examined per second
* plan       - the whole plan call for sequencing over k of the 20 goals on growing maps

    python benchmarks/scale.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import math
import random
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve()


def random_map(n: int, seed: int = 1, goals: int = 20) -> dict:
    """N random rectangles (0.2 .. 1.5 m sides) on a square whose area grows with N."""
    size = 100.0 * math.sqrt(n / 1000.0)
    rng = random.Random(seed)
    centres = [(rng.uniform(3, size - 3), rng.uniform(3, size - 3)) for _ in range(goals)]
    keep = [(x - 1, y - 1, x + 1, y + 1) for x, y in centres] + [(0, 0, 3, 3)]
    obstacles = []
    while len(obstacles) < n:
        w, h = rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5)
        x, y = rng.uniform(0, size - w), rng.uniform(0, size - h)
        r = (x, y, x + w, y + h)
        if any(r[0] < k[2] and k[0] < r[2] and r[1] < k[3] and k[1] < r[3] for k in keep):
            continue
        obstacles.append({"rect": [round(v, 4) for v in r]})
    regions = [
        {"name": f"g{i}", "rect": [x - 0.5, y - 0.5, x + 0.5, y + 0.5]} for i, (x, y) in enumerate(centres)
    ]
    return {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, size, size]},
        "start": [1.5, 1.5],
        "regions": regions,
        "obstacles": obstacles,
    }


def coverage(n: int) -> str:
    return " & ".join(f"F g{i}" for i in range(n))


def sequencing(n: int) -> str:
    f = f"g{n - 1}"
    for i in range(n - 2, -1, -1):
        f = f"g{i} & F({f})"
    return f"F({f})"


def peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def case_decompose(n: int) -> dict:
    import ltlplan
    from ltlplan import _core

    data = random_map(n)
    base = peak_mb()
    t0 = time.perf_counter()
    m = ltlplan.Map.from_dict(data)
    d = _core.decompose(m.core, True)
    dt = time.perf_counter() - t0
    return {
        "size": n,
        "seconds": dt,
        "cells": d.num_cells,
        "edges": len(d.edges),
        "peak_mb": peak_mb() - base,
    }


def case_dfa(family: str, n: int) -> dict:
    from ltlplan import ltl

    letters = [set()] + [{f"g{i}"} for i in range(n)]
    text = coverage(n) if family == "coverage" else sequencing(n)
    ltl.to_dfa("F g0 & G !g1", letters=letters[:3])  # warm up: one-time setup is not the case
    base = peak_mb()
    t0 = time.perf_counter()
    dfa = ltl.to_dfa(text, letters=letters)
    return {
        "size": n,
        "seconds": time.perf_counter() - t0,
        "states": dfa.num_states,
        "peak_mb": peak_mb() - base,
    }


def case_search(n_rects: int, n_goals: int, algorithm: str) -> dict:
    import ltlplan
    from ltlplan import _core, ltl
    from ltlplan.automaton import core_dfa

    m = ltlplan.Map.from_dict(random_map(n_rects))
    d = m.decompose()
    dfa = ltl.to_dfa(coverage(n_goals), letters=[set(x) for x in d.letters()])
    core = core_dfa(dfa)
    base = peak_mb()
    t0 = time.perf_counter()
    r = _core.search_product(d, core, algorithm)
    dt = time.perf_counter() - t0
    return {
        "size": d.num_cells * dfa.num_states,
        "seconds": dt,
        "status": r.status,
        "cells": d.num_cells,
        "dfa_states": dfa.num_states,
        "expanded": r.expanded,
        "generated": r.generated,
        "edges_per_s": r.generated / dt,
        "peak_mb": peak_mb() - base,
    }


def case_plan(n_rects: int, k: int) -> dict:
    import ltlplan

    m = ltlplan.Map.from_dict(random_map(n_rects))
    base = peak_mb()
    t0 = time.perf_counter()
    r = ltlplan.plan(m, sequencing(k), planner="rrtconnect", seed=1, clearance=0.0)
    dt = time.perf_counter() - t0
    return {
        "size": n_rects,
        "seconds": dt,
        "status": r.status.value,
        "goals": k,
        "phases": {key: round(v, 4) for key, v in r.timings.items()},
        "peak_mb": peak_mb() - base,
    }


CASES = {"decompose": case_decompose, "dfa": case_dfa, "search": case_search, "plan": case_plan}


def run(case: str, *args) -> dict:
    """Run one case in a fresh interpreter; returns its JSON record."""
    cmd = [sys.executable, str(HERE), "--case", case, *map(str, args)]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    if out.returncode != 0:
        raise RuntimeError(f"{case} {args} failed:\n{out.stderr[-2000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def fit(rows: list[dict], key: str = "seconds") -> float:
    """Least-squares slope of log(key) against log(size): the growth exponent."""
    pts = [(math.log(r["size"]), math.log(max(r[key], 1e-9))) for r in rows if r[key] > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    num = sum((x - mx) * (y - my) for x, y in pts)
    den = sum((x - mx) ** 2 for x, _ in pts)
    return num / den if den else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes only")
    ap.add_argument("--case", help=argparse.SUPPRESS)
    ap.add_argument("args", nargs="*", help=argparse.SUPPRESS)
    ap.add_argument("--json", help="write every record")
    a = ap.parse_args()
    if a.case:
        fn = CASES[a.case]
        args = [int(x) if x.isdigit() else x for x in a.args]
        print(json.dumps(fn(*args)))
        return
    sizes = [250, 500, 1000, 2000] if a.quick else [250, 500, 1000, 2000, 4000, 10000]
    records: dict[str, list[dict]] = {}
    print("decomposition (random rectangles, 20 goals)")
    print(f"{'rects':>8} {'cells':>8} {'edges':>8} {'seconds':>9} {'peak MB':>8}")
    rows = [run("decompose", n) for n in sizes]
    for r in rows:
        print(f"{r['size']:>8} {r['cells']:>8} {r['edges']:>8} {r['seconds']:>9.4f} {r['peak_mb']:>8.1f}")
    print(f"  time ~ rects^{fit(rows):.2f}, cells ~ rects^{fit(rows, 'cells'):.2f}")
    records["decompose"] = rows
    for family, ns in (
        ("coverage", [4, 6, 8, 10] if a.quick else [4, 6, 8, 10, 12]),
        ("sequencing", [8, 16, 32] if a.quick else [8, 16, 32, 64]),
    ):
        print(f"DFA construction, {family}")
        print(f"{'n':>8} {'states':>8} {'seconds':>9} {'peak MB':>8}")
        rows = [run("dfa", family, n) for n in ns]
        for r in rows:
            print(f"{r['size']:>8} {r['states']:>8} {r['seconds']:>9.4f} {r['peak_mb']:>8.1f}")
        for r in rows:
            r["size"] = r["states"]
        print(f"  time ~ states^{fit(rows):.2f}")
        records[f"dfa_{family}"] = rows
    print("product search (coverage DFAs on random maps)")
    print(
        f"{'rects':>8} {'cells':>8} {'DFA':>6} {'product':>10} {'alg':>9} {'generated':>10} {'seconds':>9} "
        f"{'Medges/s':>9} {'peak MB':>8}"
    )
    for algorithm in ("bfs", "dijkstra"):
        rows = []
        for n_rects, goals in (
            [(1000, 4), (1000, 6), (1000, 8)]
            if a.quick
            else [(1000, 4), (1000, 6), (1000, 8), (1000, 10), (10000, 6), (10000, 8)]
        ):
            r = run("search", n_rects, goals, algorithm)
            r["rects"] = n_rects
            rows.append(r)
            print(
                f"{n_rects:>8} {r['cells']:>8} {r['dfa_states']:>6} {r['size']:>10} {algorithm:>9} "
                f"{r['generated']:>10} {r['seconds']:>9.4f} {r['edges_per_s'] / 1e6:>9.2f} "
                f"{r['peak_mb']:>8.1f}"
            )
        for r in rows:
            r["size"] = r["generated"]
        print(f"  {algorithm}: time ~ edges^{fit(rows):.2f}")
        records[f"search_{algorithm}"] = rows
    print("whole plan call: sequencing over 5 goals (rrtconnect)")
    print(f"{'rects':>8} {'seconds':>9} {'peak MB':>8}  phases")
    rows = [run("plan", n, 5) for n in sizes]
    for r in rows:
        print(f"{r['size']:>8} {r['seconds']:>9.3f} {r['peak_mb']:>8.1f}  {r['phases']}")
    print(f"  time ~ rects^{fit(rows):.2f}")
    records["plan"] = rows
    if a.json:
        Path(a.json).write_text(json.dumps(records, indent=1))


if __name__ == "__main__":
    main()
