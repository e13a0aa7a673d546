"""The benchmark scripts' shared module (benchmarks/bench_common.py) and the scripts built on it."""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import sys
from pathlib import Path

import pytest

import ltlplan

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_common  # noqa: E402
import native_ompl  # noqa: E402
import robot_size  # noqa: E402

TASK = "sequence"


def _office_small() -> ltlplan.Map:
    return ltlplan.Map.from_json(ROOT / "benchmarks" / "maps" / "office_small.json")


def test_the_scripts_use_the_shared_code():
    for script in (robot_size, native_ompl):
        assert script.first_solution_s is bench_common.first_solution_s
        assert script.fmt_ms is bench_common.fmt_ms
        assert script.run_all is bench_common.run_all
        assert script.parse_run_options is bench_common.parse_run_options
        assert script.report_runs is bench_common.report_runs
        assert script.run_parser is bench_common.run_parser
        for own in ("median_or_dash", "ratio", "clean", "restore"):
            assert getattr(script, own, None) in (None, getattr(bench_common, own, None)), own


def test_first_solution_counts_every_phase_and_stage():
    m = _office_small()
    res = ltlplan.plan(m, m.tasks[TASK]["ltl"], planner="rrtconnect", seed=1)
    assert res.solved, res.message
    t = res.timings
    pre = t.get("decomposition_s", 0.0) + t.get("dfa_s", 0.0) + t["product_search_s"]
    stages = list(res.stages)
    assert bench_common.first_solution_s(res) == pytest.approx(pre + sum(s.first_solution_s for s in stages))
    without = bench_common.first_solution_s(res, with_channel=False)
    assert without == pytest.approx(pre + sum(max(0.0, s.first_solution_s - s.channel_s) for s in stages))
    # The channel path is every stage's first solution: nothing is left once it is taken out.
    assert without == pytest.approx(pre)
    assert bench_common.first_solution_s(res) > without


def test_medians_ratios_and_saved_runs(tmp_path):
    assert bench_common.fmt_ms([0.001, 0.002, 0.004]) == "2"
    assert bench_common.fmt_ms([2.0, 3.0]) == "2,500"
    assert bench_common.fmt_ms([]) == "-"
    assert bench_common.fmt_ms([math.inf, math.inf, 1.0]) == "-"
    assert bench_common.ratio([1.0, 2.0, 3.0], [4.0]) == "0.50"
    assert bench_common.ratio([1.0], [0.0]) == "-"
    assert bench_common.ratio([], [1.0]) == "-"
    rows = [
        {"map": "a", "planner": "x", "t_s": math.inf, "legs": [{"u_s": math.nan}]},
        {"map": "a", "planner": "y", "t_s": 1.5, "legs": []},
        {"map": "a", "planner": "x", "t_s": 2.0, "legs": []},
    ]
    bench_common.save_runs(rows, tmp_path / "runs.json")
    back = bench_common.load_runs([tmp_path / "runs.json"])
    assert back[0]["t_s"] == math.inf and math.isnan(back[0]["legs"][0]["u_s"])
    assert back[1:] == rows[1:]
    groups = bench_common.by_map_and_planner(back)
    assert list(groups) == [("a", "x"), ("a", "y")]
    assert [r["t_s"] for r in groups[("a", "x")]] == [math.inf, 2.0]


def test_run_all_plans_each_task_once_before_its_timed_runs(monkeypatch):
    calls: list[tuple[str, str, int]] = []
    real = ltlplan.plan

    def plan(m, task, planner, seed, **kw):
        calls.append(("warm", planner, seed))
        return real(m, task, planner=planner, seed=seed, **kw)

    monkeypatch.setattr(bench_common.ltlplan, "plan", plan)

    def run(m, context, ltl, planner, seed):
        calls.append(("run", planner, seed))
        assert context == ("prepared", ltl)
        return {"planner": planner, "seed": seed}

    ap = argparse.ArgumentParser()
    bench_common.add_run_arguments(ap, "planners")
    args = ap.parse_args(["--seeds", "2", "--maps", "office_small", "--tasks", "visit", TASK])
    with contextlib.redirect_stderr(io.StringIO()):
        rows = bench_common.run_all(ap, args, ["rrt", "prm"], run, lambda m, ltl, warm: ("prepared", ltl))
    per_task = [("warm", "rrtconnect", 0)] + [("run", p, s) for s in range(2) for p in ("rrt", "prm")]
    assert calls == per_task + per_task
    assert [(r["task"], r["seed"], r["planner"]) for r in rows] == [
        (t, s, p) for t in ("visit", TASK) for s in range(2) for p in ("rrt", "prm")
    ]
    assert {r["map"] for r in rows} == {"office_small"}
    # A piece of a longer run: seeds S..S+N-1.
    calls.clear()
    args = ap.parse_args(["--seeds", "1", "--first_seed", "3", "--maps", "office_small", "--tasks", TASK])
    with contextlib.redirect_stderr(io.StringIO()):
        rows = bench_common.run_all(ap, args, ["rrt"], run, lambda m, ltl, warm: ("prepared", ltl))
    assert calls == [("warm", "rrtconnect", 0), ("run", "rrt", 3)]
    assert [r["seed"] for r in rows] == [3]


def test_robot_size_table_end_to_end(capsys):
    argv = ["--seeds", "1", "--maps", "office_small", "--tasks", TASK, "--planners", "rrt"]
    assert robot_size.main(argv) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("| office_small | rrt |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[2:5] == ["1", "1", "1"]  # runs, planned, verified
    assert float(cells[5]) > 0.0  # first solution, ms


def test_robot_size_rejects_an_unknown_task():
    with pytest.raises(SystemExit), contextlib.redirect_stderr(io.StringIO()):
        robot_size.main(["--seeds", "1", "--maps", "office_small", "--tasks", "nonesuch"])


def test_saved_runs_print_as_a_table_and_bad_seeds_are_refused(tmp_path, capsys):
    rows = [{"map": "a", "planner": "x", "t_s": 1.0}, {"map": "a", "planner": "x", "t_s": 3.0}]

    def table(rs: list[dict]) -> str:
        return "|".join(f"{r['planner']}={r['t_s']}" for r in rs)

    ap = bench_common.run_parser("Runs of a script.\n\nMore text.", "planners")
    assert ap.description == "Runs of a script."
    args = bench_common.parse_run_options(ap, ["--seeds", "2", "--json", str(tmp_path / "runs.json")], table)
    assert args is not None and args.seeds == 2
    bench_common.report_runs(rows, args, table)
    assert capsys.readouterr().out == "x=1.0|x=3.0\n"
    assert bench_common.load_runs([tmp_path / "runs.json"]) == rows
    # --table: the saved runs' table, and nothing left to run.
    assert bench_common.parse_run_options(ap, ["--table", str(tmp_path / "runs.json")], table) is None
    assert capsys.readouterr().out == "x=1.0|x=3.0\n"
    # Without --json, nothing is written.
    args = bench_common.parse_run_options(ap, [], table)
    assert args is not None and args.json is None
    for bad in (["--seeds", "0"], ["--first_seed", "-1"]):
        with pytest.raises(SystemExit), contextlib.redirect_stderr(io.StringIO()):
            bench_common.parse_run_options(ap, bad, table)
