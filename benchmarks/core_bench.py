"""Time the core's phases on the paper map: reading maps, decomposition, product search, each planner.

Every row is the median (and interquartile range) of repeated, seeded runs measured in one
process, so rows can be compared as ratios. The "read" rows time ``Map.from_dict`` (a dict
converted to a JSON document, then the C++ map reader) on the map and on the large random
benchmark maps.

    python benchmarks/core_bench.py [--repeats 50] [--map examples/paper.json] [--phases read,plan]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import ltlplan
from ltlplan import _core, ltl
from ltlplan.automaton import core_dfa

ROOT = Path(__file__).resolve().parents[1]
SEQUENTIAL = "F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)"


def measure(fn, repeats: int) -> tuple[float, float, float]:
    times = []
    for i in range(repeats):
        t0 = time.perf_counter()
        fn(i)
        times.append(time.perf_counter() - t0)
    q = statistics.quantiles(times, n=4) if len(times) >= 4 else [min(times), 0, max(times)]
    return statistics.median(times), q[0], q[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--map", default=str(ROOT / "examples" / "paper.json"))
    ap.add_argument("--repeats", type=int, default=50)
    ap.add_argument(
        "--phases",
        default="read,plan",
        help="comma-separated: read (map reading), plan (decomposition, product search, planners)",
    )
    args = ap.parse_args()
    phases = set(args.phases.split(","))
    rows = []
    if "read" in phases:
        for path in (Path(args.map), *(ROOT / "benchmarks" / "maps" / f"random{n}.json" for n in (2000, 10000))):
            data = json.loads(path.read_text())
            rows.append(
                (
                    f"read {path.name} ({len(data.get('obstacles', []))} obstacles, Map.from_dict)",
                    *measure(lambda i, d=data: ltlplan.Map.from_dict(d), args.repeats),
                )
            )
    if "plan" in phases:
        rows += plan_rows(args)
    width = max(len(r[0]) for r in rows)
    print(f"{'phase':<{width}}  {'median ms':>10}  {'q1 ms':>8}  {'q3 ms':>8}")
    for name, med, q1, q3 in rows:
        print(f"{name:<{width}}  {med * 1e3:>10.3f}  {q1 * 1e3:>8.3f}  {q3 * 1e3:>8.3f}")


def plan_rows(args: argparse.Namespace) -> list[tuple[str, float, float, float]]:
    """Decomposition, product search and planner rows on ``args.map``."""
    m = ltlplan.Map.from_json(args.map)
    letters = [set(x) for x in m.decompose().letters()]
    dfa = core_dfa(ltl.to_dfa(SEQUENTIAL, letters=letters))
    task = SEQUENTIAL
    rows: list[tuple[str, float, float, float]] = []
    for merge in (True, False):
        d = _core.decompose(m.core, merge)
        name = "merged" if merge else "grid"
        rows.append(
            (
                f"decompose ({name}, {d.num_cells} cells)",
                *measure(lambda i, mg=merge: _core.decompose(m.core, mg), args.repeats),
            )
        )
        for alg in ("bfs", "dijkstra"):
            rows.append(
                (
                    f"product search {alg} ({name})",
                    *measure(lambda i, a=alg, dd=d: _core.search_product(dd, dfa, a), args.repeats),
                )
            )
    d = m.decompose()
    for planner in ltlplan.PLANNERS:
        for hl in ltlplan.HIGH_LEVEL:
            opts = {"planner": planner, "high_level": hl}
            lengths = []

            def run(i, o=opts, lengths=lengths):
                r = _core.plan(d, dfa, {**o, "seed": i})
                if r.status == "solved":
                    lengths.append(r.path_length)

            med, q1, q3 = measure(run, args.repeats)
            rows.append(
                (
                    f"plan {planner}/{hl} (core)  path {statistics.median(lengths):.2f} m, "
                    f"{len(lengths)}/{args.repeats} solved",
                    med,
                    q1,
                    q3,
                )
            )
    for planner in ltlplan.PLANNERS:
        rows.append(
            (
                f"ltlplan.plan {planner}/dijkstra (whole call)",
                *measure(lambda i, p=planner: ltlplan.plan(m, task, planner=p, seed=i), args.repeats),
            )
        )
    return rows


if __name__ == "__main__":
    main()
