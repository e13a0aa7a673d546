"""What the benchmark scripts over the robot-size maps share (``robot_size.py``, ``native_ompl.py``).

* the maps, planners and reference planner;
* the whole task's first-solution time read off a result;
* the run loop: every map, every task of the map, every seed, the planners taking turns per
  seed, each task planned once untimed before its timed runs (the DFA translation and the
  decomposition are cached per task and map, so that no planner's run pays for them);
* the command-line options every such script has, the JSON of saved runs and the table helpers
  (medians in ms, ratios of medians, rows grouped by map and planner).

The scripts import it from their own directory (``python benchmarks/robot_size.py`` puts
``benchmarks/`` on the path).
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from collections import defaultdict
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import ltlplan

ROOT = Path(__file__).resolve().parents[1]
MAPS_DIR = ROOT / "benchmarks" / "maps"
MAPS = ("office", "warehouse", "slots", "maze_robot", "random2000", "random10000")
PLANNERS = ("rrt", "rrtconnect", "prm", "rrtstar", "prmstar")
REFERENCE = "ompl:RRTConnect"


def first_solution_s(res, with_channel: bool = True) -> float:
    """Decomposition + DFA + product search + every stage's ``first_solution_s``.

    A stage's ``first_solution_s`` counts from the stage's beginning, its route-channel path's
    construction (``channel_s``) included. ``with_channel=False`` leaves each stage's
    ``channel_s`` out, as versions before it counted (they have no ``channel_s``, and their
    ``first_solution_s`` left it out; versions without ``first_solution_s`` at all count the
    whole low level)."""
    t = res.timings
    pre = t.get("decomposition_s", 0.0) + t.get("dfa_s", 0.0) + t.get("product_search_s", 0.0)
    stages = list(res.stages)
    if not all(hasattr(s, "first_solution_s") for s in stages):
        return pre + t.get("low_level_s", 0.0)
    if with_channel or not stages or not hasattr(stages[0], "channel_s"):
        return pre + sum(float(s.first_solution_s) for s in stages)
    return pre + sum(max(0.0, float(s.first_solution_s) - float(s.channel_s)) for s in stages)


def fmt_ms(v: Iterable[float], scale: float = 1e3) -> str:
    """The median of ``v`` in ms (``-`` when empty or not finite)."""
    v = list(v)
    if not v:
        return "-"
    x = statistics.median(v)
    if not math.isfinite(x):
        return "-"
    x *= scale
    return f"{x:.3g}" if x < 1000 else f"{x:,.0f}"


def ratio(a: Iterable[float], b: Iterable[float]) -> str:
    """Ratio of medians, median(a) / median(b), to two decimals (``-`` where undefined)."""
    a, b = list(a), list(b)
    if not a or not b:
        return "-"
    ma, mb = statistics.median(a), statistics.median(b)
    if not (math.isfinite(ma) and math.isfinite(mb)) or mb <= 0.0:
        return "-"
    return f"{ma / mb:.2f}"


def by_map_and_planner(rows: Iterable[dict]) -> dict[tuple[str, str], list[dict]]:
    """Rows grouped by (map, planner), in the order the groups first appear."""
    by: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in rows:
        by[(r["map"], r["planner"])].append(r)
    return by


def run_parser(doc: str | None, planners_help: str) -> argparse.ArgumentParser:
    """The command line of a robot-size benchmark script: described by the first paragraph of
    its docstring ``doc``, with :func:`add_run_arguments`."""
    ap = argparse.ArgumentParser(description=(doc or "").split("\n\n")[0])
    add_run_arguments(ap, planners_help)
    return ap


def add_run_arguments(ap: argparse.ArgumentParser, planners_help: str) -> None:
    """The options every robot-size benchmark script has."""
    ap.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    ap.add_argument(
        "--first_seed",
        type=int,
        default=0,
        help="start at this seed: seeds S..S+N-1 (default 0; a long run split in pieces, "
        "their --json files read together with --table)",
    )
    ap.add_argument(
        "--maps", nargs="+", default=list(MAPS), help=f"maps in benchmarks/maps (default {' '.join(MAPS)})"
    )
    ap.add_argument("--planners", nargs="+", default=None, help=planners_help)
    ap.add_argument("--tasks", nargs="+", default=None, help="task names (default: every task of the map)")
    ap.add_argument("--json", type=Path, default=None, help="write every run to this file")
    ap.add_argument(
        "--table", type=Path, nargs="+", default=None, help="print the table of runs saved with --json"
    )


def parse_run_options(
    ap: argparse.ArgumentParser, argv: list[str] | None, table: Callable[[list[dict]], str]
) -> argparse.Namespace | None:
    """The command line of a script with :func:`add_run_arguments`. With ``--table``: prints
    ``table`` of the saved runs and returns None (nothing left to run); else checks ``--seeds``
    and ``--first_seed`` (``ap.error`` on bad values) and returns the options."""
    args = ap.parse_args(argv)
    if args.table:
        print(table(load_runs(args.table)))
        return None
    if args.seeds < 1 or args.first_seed < 0:
        ap.error("--seeds: must be >= 1, --first_seed >= 0")
    return args


def report_runs(rows: list[dict], args: argparse.Namespace, table: Callable[[list[dict]], str]) -> None:
    """The table of the runs on stdout, and the runs in the ``--json`` file where one was given."""
    print(table(rows))
    if args.json is not None:
        save_runs(rows, args.json)


def _clean(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, list):
        return [_clean(x) for x in v]
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    return v


def _restore(v: Any) -> Any:
    if v == "inf" or v == "-inf":
        return float(v)
    if isinstance(v, list):
        return [_restore(x) for x in v]
    if isinstance(v, dict):
        return {k: math.nan if (x is None and k.endswith("_s")) else _restore(x) for k, x in v.items()}
    return v


def save_runs(rows: list[dict], path: Path) -> None:
    """Every run as JSON (infinities as ``"inf"``, NaN as null)."""
    path.write_text(json.dumps([_clean(r) for r in rows], indent=1, default=float))


def load_runs(paths: Iterable[Path]) -> list[dict]:
    """Runs saved by :func:`save_runs` (a null time is NaN again)."""
    return [_restore(r) for p in paths for r in json.loads(Path(p).read_text())]


def check_planners(planners: Iterable[str]) -> None:
    from ltlplan.plan import check_planner

    for p in planners:
        check_planner(p)


def run_all(
    ap: argparse.ArgumentParser,
    args: argparse.Namespace,
    planners: list[str],
    run: Callable[[Any, Any, str, str, int], dict],
    prepare_task: Callable[[Any, str, Any], Any] | None = None,
) -> list[dict]:
    """Every map x task x seed x planner (the planners taking turns per seed).

    Each task is planned once, untimed, before its runs (``planner="rrtconnect"``, seed 0), so
    that the DFA translation and the decomposition, cached per task and map, are paid by no
    planner's run; ``prepare_task(map, ltl, warm_result)`` returns what ``run(map, context,
    ltl, planner, seed)`` is given for the task's runs. Each row gets ``map`` and ``task``.
    """
    rows: list[dict] = []
    for name in args.maps:
        path = MAPS_DIR / f"{name}.json"
        if not path.exists():
            ap.error(f"--maps: no map {path}")
        m = ltlplan.Map.from_json(path)
        names = args.tasks or list(m.tasks)
        for tn in names:
            if tn not in m.tasks:
                ap.error(f"--tasks: map {name} has no task {tn!r} (it has {', '.join(m.tasks)})")
        t_map = time.perf_counter()
        for tn in names:
            ltl = m.tasks[tn]["ltl"]
            warm = ltlplan.plan(m, ltl, planner="rrtconnect", seed=0)
            context = prepare_task(m, ltl, warm) if prepare_task is not None else None
            for seed in range(args.first_seed, args.first_seed + args.seeds):
                for pl in planners:
                    row = run(m, context, ltl, pl, seed)
                    row.update(map=name, task=tn)
                    rows.append(row)
        print(
            f"{name}: {len(names)} tasks x {args.seeds} seeds x {len(planners)} planners "
            f"in {time.perf_counter() - t_map:.1f} s",
            file=sys.stderr,
            flush=True,
        )
    return rows
