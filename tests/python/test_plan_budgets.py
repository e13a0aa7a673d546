"""Budgets of ltlplan.plan: timeout_s covers the decomposition, and a size guard refuses a
decomposition that would not fit in memory, with the numbers."""

from __future__ import annotations

import importlib
import io
import json
import random
import re
import sys
import time
from pathlib import Path

import pytest

import ltlplan
from ltlplan import _core

plan_module = importlib.import_module("ltlplan.plan")  # the module (ltlplan.plan is also the function)


def _random_map(n: int, seed: int = 3) -> dict:
    rnd = random.Random(seed)
    obstacles = []
    while len(obstacles) < n:
        x, y = rnd.uniform(2, 98), rnd.uniform(2, 98)
        w, h = rnd.uniform(0.1, 1), rnd.uniform(0.1, 1)
        obstacles.append({"name": f"o{len(obstacles)}", "rect": [x, y, x + w, y + h]})
    return {
        "schema_version": 1,
        "workspace": {"rect": [0, 0, 100, 100]},
        "start": [0.5, 0.5],
        "regions": [{"name": "goal", "rect": [99.0, 99.0, 99.8, 99.8]}],
        "obstacles": obstacles,
    }


def test_size_guard_refuses_the_unmerged_grid_with_numbers():
    m = ltlplan.Map.coerce(_random_map(400))
    with pytest.raises(ValueError, match=r"unmerged grid.*max_cells=100000\b") as e:
        ltlplan.plan(m, "F goal", merge=False, max_cells=100000)
    assert "GB" in str(e.value) and "merge=true" in str(e.value)
    assert ltlplan.plan(m, "F goal").solved  # the merged decomposition is small


def test_timeout_covers_the_decomposition():
    m = ltlplan.Map.coerce(_random_map(1500))
    t0 = time.perf_counter()
    res = ltlplan.plan(m, "F goal", merge=False, max_cells=0, timeout_s=0.3)
    # The unmerged grid of 1500 rectangles takes tens of seconds; the budget stops it early.
    assert time.perf_counter() - t0 < 5.0
    assert res.status == "timeout" and not res.solved
    assert re.match(r"timeout_s=0\.3 ran out during the decomposition \(\d+\.\d\d s\): .*slabs", res.message)
    # A result with no route: every field holds, empty.
    assert res.decomposition is None and res.dfa is None
    assert res.path.shape == (0, 2) and res.path_length == 0.0
    assert res.route == [] and res.route_stages == [] and res.stages == [] and res.label_trace() == []
    assert res.counts["iterations"] == 0 and res.counts["product_expanded"] == 0
    assert res.options["timeout_s"] == 0.3 and res.options["planner"] == "rrt"
    assert 0.3 <= res.timings["decomposition_s"] <= res.timings["total_s"] and res.timings["dfa_s"] == 0.0
    d = json.loads(res.to_json())
    assert d["status"] == "timeout" and d["message"] == res.message and d["path"] == [] and d["route"] == []
    # Invalid options are still errors, not a timeout.
    with pytest.raises(ValueError, match="max_iterations"):
        ltlplan.plan(m, "F goal", merge=False, max_cells=0, timeout_s=0.3, max_iterations=-1)
    with pytest.raises(_core.DeadlineExceeded):
        ltlplan.Map.coerce(_random_map(1500)).decompose(merge=False, timeout_s=0.1, max_cells=0)


def test_timeout_in_the_dfa_construction_is_a_status(monkeypatch):
    m = ltlplan.Map.from_json(Path(__file__).resolve().parents[2] / "examples" / "paper.json")
    original = plan_module.resolve_task

    def slow(*args, **kwargs):  # a DFA construction that overruns the budget
        time.sleep(0.6)
        return original(*args, **kwargs)

    monkeypatch.setattr(plan_module, "resolve_task", slow)
    res = ltlplan.plan(m, "F g1", timeout_s=0.5)
    assert res.status == "timeout"
    assert re.match(r"timeout_s=0\.5 ran out during the DFA construction \(\d+\.\d\d s\)$", res.message)
    assert res.decomposition is not None and res.dfa is not None  # both were built, late
    assert res.path.shape == (0, 2) and res.route == [] and res.stages == []
    assert res.timings["dfa_s"] >= 0.6 and res.timings["total_s"] >= 0.6
    monkeypatch.setattr(plan_module, "resolve_task", original)
    assert ltlplan.plan(m, "F g1", timeout_s=0.5).solved


def test_timeout_counts_what_was_spent_before_the_core():
    m = ltlplan.Map.from_json(Path(__file__).resolve().parents[2] / "examples" / "paper.json")
    d = m.decompose()
    dfa = ltlplan.plan(m, "F g1").dfa
    late = _core.plan(d, dfa, {"timeout_s": 1.0}, False, 2.0)
    assert late.status == "timeout" and "before planning began" in late.message
    assert _core.plan(d, dfa, {"timeout_s": 1.0}, False, 0.0).status == "solved"


def test_progress_reports_each_phase_in_order():
    m = ltlplan.Map.coerce(_random_map(300))
    seen: list[tuple[str, float]] = []
    res = ltlplan.plan(
        m, "F goal", merge=False, max_cells=0, progress=lambda phase, share: seen.append((phase, share))
    )
    assert res.solved, res.message
    phases = [p for p, _ in seen]
    assert phases.index("decomposition") < phases.index("dfa") < phases.index("planning")
    dec = [s for p, s in seen if p == "decomposition"]
    assert len(dec) > 3 and dec == sorted(dec) and dec[0] < 0.5 < dec[-1] and dec[-1] == 1.0
    assert [s for p, s in seen if p == "planning"] == [0.0, 1.0]

    # An error raised by the callback stops the decomposition and reaches the caller.
    def stop(share: float) -> None:
        if share > 0.2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        ltlplan.Map.coerce(_random_map(300)).decompose(merge=False, max_cells=0, progress=stop)


def test_cli_plan_reports_a_decomposition_timeout(tmp_path, capsys):
    from ltlplan.cli import EXIT_NOT_SOLVED, main

    path = tmp_path / "big.json"
    path.write_text(json.dumps(_random_map(900)))  # unmerged: about 3.2 million cells, seconds to build
    out, fig = tmp_path / "res.json", tmp_path / "res.png"
    argv = [str(path), "--ltl", "F goal", "--no-merge", "--timeout_s", "0.2", "--json", str(out)]
    code = main(["plan", *argv, "--plot", str(fig)])
    text = capsys.readouterr().out
    assert code == EXIT_NOT_SOLVED
    assert "status: timeout (timeout_s=0.2 ran out during the decomposition" in text
    doc = json.loads(out.read_text())
    assert doc["status"] == "timeout" and doc["path"] == [] and doc["route"] == [] and doc["dfa"] is None
    assert doc["options"]["timeout_s"] == 0.2
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_plan_max_cells_flag(tmp_path, capsys):
    from ltlplan.cli import EXIT_BAD_INPUT, EXIT_NOT_SOLVED, main

    paper = str(Path(__file__).resolve().parents[2] / "examples" / "paper.json")
    # The paper's unmerged grid has 19 x 14 cells: a guard of 10 refuses it, with the numbers.
    assert main(["plan", paper, "--ltl", "F g1", "--no-merge", "--max_cells", "10"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "19 x 14 = 266 cells" in err and "max_cells=10" in err and "Traceback" not in err
    assert main(["plan", paper, "--ltl", "F g1", "--no-merge", "--max-cells", "266"]) == 0
    assert main(["plan", paper, "--ltl", "F g1", "--max_cells", "-3"]) == EXIT_BAD_INPUT
    assert "max_cells: must be an integer >= 0" in capsys.readouterr().err
    # 1500 rectangles unmerged: about 9 million cells, over the default guard; 0 lifts it and
    # the decomposition then runs until the budget stops it.
    path = tmp_path / "big.json"
    path.write_text(json.dumps(_random_map(1500)))
    assert main(["plan", str(path), "--ltl", "F goal", "--no-merge"]) == EXIT_BAD_INPUT
    assert "max_cells=4000000" in capsys.readouterr().err
    code = main(
        ["plan", str(path), "--ltl", "F goal", "--no-merge", "--max_cells", "0", "--timeout_s", "0.2"]
    )
    assert code == EXIT_NOT_SOLVED
    assert "status: timeout (timeout_s=0.2 ran out during the decomposition" in capsys.readouterr().out


class _Terminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_cli_progress_is_shown_on_a_terminal_only(monkeypatch):
    from ltlplan import cli

    assert cli.plan_progress(io.StringIO()) is None  # a pipe or a file: no progress output
    assert isinstance(cli.plan_progress(_Terminal()), cli.PlanProgress)
    monkeypatch.setattr(sys, "stderr", io.StringIO())
    assert cli.plan_progress() is None
    monkeypatch.setattr(sys, "stderr", _Terminal())
    assert isinstance(cli.plan_progress(), cli.PlanProgress)


@pytest.mark.parametrize("verify", [False, True])
def test_cli_plan_reports_each_phase_on_a_terminal(monkeypatch, capsys, verify):
    from ltlplan import cli

    made: list[cli.PlanProgress] = []
    build = cli.progress.plan_progress

    def spy(stream=None):
        progress = build(stream)
        made.append(progress)
        return progress

    terminal = _Terminal()
    monkeypatch.setattr(cli.progress, "plan_progress", spy)
    monkeypatch.setattr(sys, "stderr", terminal)
    paper = str(Path(__file__).resolve().parents[2] / "examples" / "paper.json")
    assert cli.main(["plan", paper, "--ltl", "F(g1 & F g2)", *(["--verify"] if verify else [])]) == 0
    phases = ["decomposition", "dfa", "planning"] + (["tracking"] if verify else [])
    assert len(made) == 1 and made[0] is not None and made[0].phases == phases
    shown = terminal.getvalue()
    at = [shown.find(f"{p}: ") for p in phases]
    assert -1 not in at and at == sorted(at), shown
    assert made[0]._bar is None  # the last bar was closed before the result was printed
    out = capsys.readouterr().out
    assert "status: solved" in out and "decomposition: " not in out


def test_cli_plan_shows_no_progress_in_a_pipe(capsys):
    from ltlplan.cli import main

    paper = str(Path(__file__).resolve().parents[2] / "examples" / "paper.json")
    assert main(["plan", paper, "--ltl", "F g1", "--verify"]) == 0
    captured = capsys.readouterr()
    assert "status: solved" in captured.out
    assert "decomposition" not in captured.err and "planning" not in captured.err
