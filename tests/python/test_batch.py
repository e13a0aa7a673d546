"""Batch planning: parallel, resumable, with process, Ray and Dask executors."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import EXAMPLES

from ltlplan.batch import finished_ids, read_problems, run_batch

TASKS = ["F(g1 & F g2) & G(g1 -> G !us)", "F((g1 | g2) & F g3)", "F g4 & G !us"]


def write_problems(path: Path, n: int) -> list[dict]:
    probs = [
        {
            "id": f"p{i:04d}",
            "map": str(EXAMPLES / "paper.json"),
            "ltl": TASKS[i % 3],
            "planner": ("rrt", "prm", "rrtconnect")[i % 3],
            "seed": i,
            "shorten": i % 2 == 0,
        }
        for i in range(n)
    ]
    path.write_text("".join(json.dumps(p) + "\n" for p in probs))
    return probs


def results(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_runs_every_problem_once_in_parallel(tmp_path):
    probs = write_problems(tmp_path / "p.jsonl", 24)
    out = tmp_path / "r.jsonl"
    done = []
    s = run_batch(tmp_path / "p.jsonl", out, workers=2, progress=lambda k, n: done.append((k, n)))
    rs = results(out)
    assert sorted(r["id"] for r in rs) == [p["id"] for p in probs]
    assert s.solved == 24 and s.skipped == 0 and s.statuses == {"solved": 24}
    assert done[-1] == (24, 24)
    by_id = {r["id"]: r for r in rs}
    assert by_id["p0001"]["options"]["planner"] == "prm"
    assert by_id["p0001"]["options"]["seed"] == 1
    assert len(by_id["p0000"]["path"]) >= 2
    # Same seed, same answer: a serial rerun into another file agrees.
    serial = run_batch(tmp_path / "p.jsonl", tmp_path / "serial.jsonl", workers=1)
    assert serial.solved == 24
    again = {r["id"]: r for r in results(tmp_path / "serial.jsonl")}
    assert all(again[i]["path"] == by_id[i]["path"] for i in by_id)


def test_rerun_skips_finished_ids_and_drops_a_partial_line(tmp_path):
    write_problems(tmp_path / "p.jsonl", 10)
    out = tmp_path / "r.jsonl"
    run_batch(tmp_path / "p.jsonl", out)
    lines = out.read_text().splitlines()
    # Keep 4 whole lines and half of the fifth, as a kill mid-write would leave.
    out.write_text("\n".join(lines[:4]) + "\n" + lines[4][: len(lines[4]) // 2])
    assert len(finished_ids(out)) == 4
    s = run_batch(tmp_path / "p.jsonl", out)
    assert s.skipped == 4 and s.done == 6
    ids = [r["id"] for r in results(out)]
    assert len(ids) == len(set(ids)) == 10


def test_problem_errors_are_results_not_crashes(tmp_path):
    p = tmp_path / "p.jsonl"
    p.write_text(
        json.dumps({"id": "bad-prop", "map": str(EXAMPLES / "paper.json"), "ltl": "F g9"})
        + "\n"
        + json.dumps({"id": "bad-opt", "map": str(EXAMPLES / "paper.json"), "ltl": "F g1", "stepsize": 2})
        + "\n"
        + json.dumps({"id": "english", "map": "paper.json", "task": "go to g2 and avoid us"})
        + "\n"
    )
    # relative map paths resolve against the problems file's folder
    (tmp_path / "paper.json").write_text((EXAMPLES / "paper.json").read_text())
    run_batch(p, tmp_path / "r.jsonl")
    rs = {r["id"]: r for r in results(tmp_path / "r.jsonl")}
    assert rs["bad-prop"]["status"] == "error" and "g9" in rs["bad-prop"]["message"]
    assert rs["bad-opt"]["status"] == "error" and "step_size" in rs["bad-opt"]["message"]
    assert rs["english"]["status"] == "solved" and rs["english"]["ltl"] == "F g2 & G !us"


def test_resume_retries_an_errored_problem(tmp_path):
    p, out = tmp_path / "p.jsonl", tmp_path / "r.jsonl"
    good = {"id": "ok", "map": str(EXAMPLES / "paper.json"), "ltl": "F g2"}
    broken = {"id": "fixme", "map": str(EXAMPLES / "paper.json"), "ltl": "F g9"}
    p.write_text(json.dumps(good) + "\n" + json.dumps(broken) + "\n")
    first = run_batch(p, out)
    assert first.errors == 1 and first.solved == 1
    assert finished_ids(out) == {"ok"}  # an error is not done
    # the problems file is fixed; the rerun solves the errored problem and keeps one line per id
    broken["ltl"] = "F g3"
    p.write_text(json.dumps(good) + "\n" + json.dumps(broken) + "\n")
    second = run_batch(p, out)
    assert second.skipped == 1 and second.retried == 1 and second.solved == 1 and second.errors == 0
    assert "1 errored before and retried" in str(second)
    rs = results(out)
    assert sorted(r["id"] for r in rs) == ["fixme", "ok"]
    assert {r["id"]: r["status"] for r in rs} == {"ok": "solved", "fixme": "solved"}
    # a third run has nothing left to do
    third = run_batch(p, out)
    assert third.done == 0 and third.skipped == 2


def test_verify_writes_the_outcome_per_line(tmp_path):
    p, out = tmp_path / "p.jsonl", tmp_path / "r.jsonl"
    paper = str(EXAMPLES / "paper.json")
    probs = [
        {"id": "verified", "map": paper, "ltl": "F(g1 & F g2) & G(g1 -> G !us)", "verify": True},
        # a cross-track limit no tracker meets: verification fails, the plan is still solved
        {
            "id": "too-strict",
            "map": paper,
            "ltl": "F g3",
            "verify": True,
            "tracking": {"cross_track_limit": 1e-9},
        },
        {"id": "plain", "map": paper, "ltl": "F g2"},
    ]
    p.write_text("".join(json.dumps(x) + "\n" for x in probs))
    s = run_batch(p, out)
    rs = {r["id"]: r for r in results(out)}
    assert rs["verified"]["verified"] is True and rs["verified"]["verification"]["passed"] is True
    assert rs["verified"]["verification"]["reason"] == "ok"
    assert rs["too-strict"]["status"] == "solved"
    assert rs["too-strict"]["verified"] is False
    assert rs["too-strict"]["verification"]["failures"]
    assert rs["plain"]["verified"] is None and "verification" not in rs["plain"]
    assert s.verified == 1 and s.verification_failed == 1
    assert "verification passed 1, failed 1" in str(s)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            '{"id": "a", "map": "m.json", "ltl": "F a"}\n{"id": "a", "map": "m.json", "ltl": "F a"}\n',
            "duplicate problem id 'a'",
        ),
        ('{"id": "a", "map": "m.json", "ltl": "F a"\n', ":1: invalid JSON"),
        ('{"id": "a", "ltl": "F a"}\n', 'has no "map"'),
        (
            '{"id": "a", "map": "m.json", "ltl": "F a", "task": "go to a"}\n',
            'exactly one of "ltl", "task", "dfa"',
        ),
        ("[1, 2]\n", "must be a JSON object"),
    ],
)
def test_bad_problem_files(tmp_path, text, message):
    p = tmp_path / "p.jsonl"
    p.write_text(text)
    with pytest.raises(ValueError, match=None) as info:
        read_problems(p)
    assert message in str(info.value)
    with pytest.raises(ValueError, match="executor"):
        run_batch(p, tmp_path / "r.jsonl", executor="spark")


def test_killed_half_way_then_resumed(tmp_path):
    """1,000 problems with 2 workers; SIGKILL half way; the rerun completes the rest exactly once."""
    n = 1000
    write_problems(tmp_path / "p.jsonl", n)
    out = tmp_path / "r.jsonl"
    code = (
        "import sys; from ltlplan.batch import run_batch; "
        f"run_batch({str(tmp_path / 'p.jsonl')!r}, {str(out)!r}, workers=2, include_path=False)"
    )
    env = dict(os.environ)
    proc = subprocess.Popen([sys.executable, "-c", code], env=env, start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline:
        if out.exists() and out.read_text().count("\n") >= n // 2:
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    first = len(finished_ids(out))
    assert 0 < first < n
    s = run_batch(tmp_path / "p.jsonl", out, workers=2, include_path=False)
    ids = [r["id"] for r in results(out)]
    assert len(ids) == n and len(set(ids)) == n
    assert s.skipped == first and s.done == n - first


def test_ray_executor_on_a_local_instance(tmp_path):
    ray = pytest.importorskip("ray")
    write_problems(tmp_path / "p.jsonl", 12)
    s = run_batch(tmp_path / "p.jsonl", tmp_path / "r.jsonl", workers=2, executor="ray")
    assert s.solved == 12
    assert not ray.is_initialized()  # the instance the batch started was shut down
    assert len({r["id"] for r in results(tmp_path / "r.jsonl")}) == 12


def test_dask_executor_on_a_local_cluster(tmp_path):
    pytest.importorskip("dask.distributed")
    write_problems(tmp_path / "p.jsonl", 8)
    s = run_batch(tmp_path / "p.jsonl", tmp_path / "r.jsonl", workers=2, executor="dask")
    assert s.solved == 8


def test_dask_local_cluster_whose_workers_do_not_start_is_an_error_not_a_hang(tmp_path, monkeypatch):
    distributed = pytest.importorskip("dask.distributed")

    def never(self, n_workers=0, timeout=None):
        raise TimeoutError(f"only 0/{n_workers} workers arrived after {timeout}")

    monkeypatch.setattr(distributed.Client, "wait_for_workers", never)
    write_problems(tmp_path / "p.jsonl", 2)
    with pytest.raises(RuntimeError, match="workers did not start"):
        run_batch(tmp_path / "p.jsonl", tmp_path / "r.jsonl", workers=1, executor="dask")
