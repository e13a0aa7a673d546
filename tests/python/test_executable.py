"""The standalone C++ executable ltlplan-run."""

from __future__ import annotations

import json
import subprocess

from conftest import CHOICE_DFA, SEQUENTIAL_DFA


def run(exe, *args, cwd=None):
    return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=120)


def test_solves_from_a_config_file(ltlplan_run, tmp_path, paper_map_path):
    (tmp_path / "task.dfa.json").write_text(json.dumps(SEQUENTIAL_DFA))
    cfg = {
        "map": str(paper_map_path),
        "dfa": "task.dfa.json",
        "planner": "prm",
        "seed": 3,
        "high_level": "bfs",
    }
    (tmp_path / "config.json").write_text(json.dumps(cfg))
    out = tmp_path / "result.json"
    p = run(ltlplan_run, tmp_path / "config.json", "-o", out)
    assert p.returncode == 0, p.stderr
    result = json.loads(out.read_text())
    assert result["status"] == "solved"
    assert result["path"][0] == [1.0, 1.0]
    assert len(result["stages"]) == 4
    assert result["options"]["planner"] == "prm"
    assert result["decomposition"]["num_cells"] > 0
    assert not list(tmp_path.glob("*.tmp-*"))  # atomic write left no temporary file


def test_stdout_and_unsupported_task(ltlplan_run, tmp_path, paper_map_path):
    cfg = {"map": json.loads(paper_map_path.read_text()), "dfa": CHOICE_DFA, "high_level": "none"}
    (tmp_path / "c.json").write_text(json.dumps(cfg))
    p = run(ltlplan_run, tmp_path / "c.json")
    assert p.returncode == 1
    assert json.loads(p.stdout)["status"] == "unsupported_task"
    assert "choice between regions" in p.stderr


def test_bad_input_exits_2_without_output(ltlplan_run, tmp_path, paper_map_path):
    cases = {
        "notjson.json": "{ not json",
        "nodfa.json": json.dumps({"map": str(paper_map_path)}),
        "badkey.json": json.dumps({"map": str(paper_map_path), "dfa": SEQUENTIAL_DFA, "stepsize": 1}),
        "badmap.json": json.dumps({"map": {"schema_version": 1}, "dfa": SEQUENTIAL_DFA}),
    }
    expect = {
        "notjson.json": "invalid JSON at line 1",
        "nodfa.json": "dfa: is missing",
        "badkey.json": "did you mean 'step_size'",
        "badmap.json": "workspace: is missing",
    }
    for name, text in cases.items():
        (tmp_path / name).write_text(text)
        out = tmp_path / (name + ".out")
        p = run(ltlplan_run, tmp_path / name, "-o", out)
        assert p.returncode == 2, (name, p.stderr)
        assert expect[name] in p.stderr, (name, p.stderr)
        assert not out.exists()
    assert run(ltlplan_run).returncode == 2
    assert run(ltlplan_run, "--help").returncode == 0


def test_io_errors_exit_4_not_bad_input(ltlplan_run, tmp_path, paper_map_path):
    # a file that cannot be read or written is an I/O error (exit status 4), not bad input
    p = run(ltlplan_run, tmp_path / "missing.json", "-o", tmp_path / "out.json")
    assert p.returncode == 4, p.stderr
    assert "I/O error: cannot read file" in p.stderr and "No such file or directory" in p.stderr
    assert not (tmp_path / "out.json").exists()
    cfg = tmp_path / "c.json"
    cfg.write_text(json.dumps({"map": "no_map.json", "dfa": SEQUENTIAL_DFA}))
    p = run(ltlplan_run, cfg)
    assert p.returncode == 4 and "no_map.json" in p.stderr, p.stderr
    cfg.write_text(json.dumps({"map": str(paper_map_path), "dfa": SEQUENTIAL_DFA, "seed": 1}))
    p = run(ltlplan_run, cfg, "-o", tmp_path / "no_such_dir" / "r.json")
    assert p.returncode == 4 and "I/O error: cannot write" in p.stderr, p.stderr
    # a full disk: stdout is /dev/full
    with open("/dev/full", "w") as full:
        p = subprocess.run([ltlplan_run, str(cfg)], stdout=full, stderr=subprocess.PIPE, text=True, timeout=120)
    assert p.returncode == 4 and "I/O error" in p.stderr, p.stderr
