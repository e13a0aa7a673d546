#!/usr/bin/env python3
"""Time LTLf -> DFA construction (ltlplan.ltl.to_dfa) on task families.

Every family uses the letters a robot map produces: the empty letter plus one
letter ``{gi}`` per region (and ``{a}`` for the avoided region).

Families (n = number of goal regions):

* ``sequencing``   F(g1 & F(g2 & ... F gn))                 n + 1 states
* ``coverage``     F g1 & ... & F gn                         2^n states
* ``disjunctive``  F((g1 | h1) & F((g2 | h2) & ... F(gn | hn)))
* ``avoidance``    sequencing & G !a                         n + 2 states
* ``ordering``     (!g2 U g1) & ... & (!gn U g(n-1)) & F gn  (strict order)

Usage::

    PYTHONPATH=python python benchmarks/ltl_bench.py              # full table
    PYTHONPATH=python python benchmarks/ltl_bench.py --quick      # small sizes
    PYTHONPATH=python python benchmarks/ltl_bench.py -f coverage -r 7

Targets on a 2-core machine with CPython 3.11: sequencing n=64 under 20 ms,
coverage n=12 (4,096 states) under 0.5 s (``--check-targets`` exits 1 when a
measured median misses them).
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path


def _load_ltl() -> types.ModuleType:
    """Import ltlplan.ltl: the installed package, else this checkout's source tree (whose
    compiled core must be built). sys.path is changed only when nothing is installed, so
    importing this file (the tests do) never puts the source tree before the installed package
    for processes started later."""
    try:
        return importlib.import_module("ltlplan.ltl")
    except ImportError:
        root = Path(__file__).resolve().parents[1] / "python"
        if str(root) not in sys.path:
            sys.path.insert(0, str(root))
        return importlib.import_module("ltlplan.ltl")


ltl = _load_ltl()


def sequencing(n: int) -> str:
    text = f"F g{n}"
    for i in range(n - 1, 0, -1):
        text = f"F(g{i} & {text})"
    return text


def coverage(n: int) -> str:
    return " & ".join(f"F g{i}" for i in range(1, n + 1))


def disjunctive(n: int) -> str:
    text = f"F(g{n} | h{n})"
    for i in range(n - 1, 0, -1):
        text = f"F((g{i} | h{i}) & {text})"
    return text


def avoidance(n: int) -> str:
    return f"{sequencing(n)} & G !a"


def ordering(n: int) -> str:
    parts = [f"(!g{i + 1} U g{i})" for i in range(1, n)]
    return " & ".join([*parts, f"F g{n}"])


def region_letters(formula: str) -> list[set[str]]:
    """The map-style alphabet: the empty letter and one letter per region."""
    return [set()] + [{p} for p in sorted(ltl.parse(formula).propositions)]


FAMILIES: dict[str, tuple[Callable[[int], str], list[int], list[int]]] = {
    # name: (builder, full sizes, quick sizes)
    "sequencing": (sequencing, [2, 4, 8, 16, 32, 64], [2, 8]),
    "coverage": (coverage, [2, 4, 6, 8, 10, 12, 14], [2, 4]),
    "disjunctive": (disjunctive, [2, 4, 8, 16, 32], [2, 4]),
    "avoidance": (avoidance, [2, 4, 8, 16, 32, 64], [2, 8]),
    "ordering": (ordering, [2, 4, 8, 16, 32, 64], [2, 8]),
}

TARGETS = {("sequencing", 64): 0.020, ("coverage", 12): 0.5}


def measure(text: str, repeats: int) -> tuple[int, float, float]:
    """Build the DFA ``repeats`` times: (states, first run s, median s)."""
    formula = ltl.parse(text)
    letters = region_letters(text)
    times = []
    states = 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        dfa = ltl.to_dfa(formula, letters)
        times.append(time.perf_counter() - t0)
        states = dfa.num_states
    return states, times[0], statistics.median(times)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "-f",
        "--family",
        action="append",
        choices=sorted(FAMILIES),
        help="family to run (repeatable; default: all)",
    )
    parser.add_argument("-r", "--repeats", type=int, default=5, help="runs per size (default 5)")
    parser.add_argument("--quick", action="store_true", help="small sizes only (smoke test)")
    parser.add_argument("--max-n", type=int, default=None, help="skip sizes above this n")
    parser.add_argument(
        "--check-targets", action="store_true", help="exit 1 if a target (see module docstring) is missed"
    )
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    families = args.family or list(FAMILIES)
    print(f"{'family':<12} {'n':>3} {'states':>7} {'seconds':>10} {'first_s':>10}")
    missed = []
    for name in families:
        build, full, quick = FAMILIES[name]
        for n in quick if args.quick else full:
            if args.max_n is not None and n > args.max_n:
                continue
            states, first, median = measure(build(n), args.repeats)
            print(f"{name:<12} {n:>3} {states:>7} {median:>10.4f} {first:>10.4f}", flush=True)
            target = TARGETS.get((name, n))
            if target is not None and median > target:
                missed.append(f"{name} n={n}: {median:.4f} s > {target} s")
    if missed:
        print("targets missed: " + "; ".join(missed), file=sys.stderr)
        if args.check_targets:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
