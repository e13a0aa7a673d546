"""The ``ltlplan`` command line: every subcommand run in-process through ``main([...])``,
plus the module entry point in a subprocess. Exit statuses: 0 ok, 1 not solved / failed,
2 invalid input (one line on stderr, no traceback)."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import CHOICE_LTL, ROOT, SEQUENTIAL_DFA, SEQUENTIAL_LTL

import ltlplan
from ltlplan import ltl
from ltlplan.cli import main, map_fingerprint

PAPER = str(ROOT / "examples" / "paper.json")
SEQ_TEXT = (
    "Visit g1, g2, g3 and g4 in this order, and once you have reached g1 never enter the unsafe zone us."
)
CHOICE_TEXT = "Go to g1 or g2 first, then to g3, and finally to g4."
PNG = b"\x89PNG\r\n\x1a\n"


def _png_ok(path: Path, min_bytes: int = 10_000) -> None:
    data = path.read_bytes()
    assert data[:8] == PNG, f"{path} is not a PNG"
    assert len(data) >= min_bytes, f"{path} is suspiciously small ({len(data)} bytes)"


def _one_line_error(err: str) -> str:
    lines = [line for line in err.splitlines() if line.strip()]
    assert "Traceback" not in err
    if len(lines) == 3 and lines[2].strip() == "^":  # a formula syntax error: the formula and a caret
        lines = lines[:1]
    assert len(lines) == 1, f"expected one error line, got: {err!r}"
    assert lines[0].startswith(("ltlplan: error: ", "ltlplan plan: error: ", "ltlplan: error"))
    return lines[0]


@pytest.fixture(scope="module")
def seq_plan_json(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("plan") / "seq.json"
    rc = main(["plan", PAPER, "--ltl", SEQUENTIAL_LTL, "--seed", "1", "--verify", "--json", str(out)])
    assert rc == 0
    return out


# ---------------------------------------------------------------------------------------------
# plan


def test_plan_ltl_writes_json_and_plot(tmp_path, capsys, paper_map) -> None:
    js, png = tmp_path / "r.json", tmp_path / "r.png"
    rc = main(
        [
            "plan",
            PAPER,
            "--ltl",
            SEQUENTIAL_LTL,
            "--seed",
            "1",
            "--verify",
            "--plot",
            str(png),
            "--json",
            str(js),
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0
    assert out.splitlines()[0] == f"formula: {SEQUENTIAL_LTL}"
    assert out.splitlines()[1].startswith("reading: visit g1, then g2, then g3, then g4")
    assert "status: solved" in out and "tracking: passed" in out
    doc = json.loads(js.read_text())
    assert doc["status"] == "solved" and doc["formula"] == SEQUENTIAL_LTL
    path = np.array(doc["path"])
    assert path.ndim == 2 and path.shape[1] == 2 and len(path) >= 2
    assert tuple(path[0]) == pytest.approx(paper_map.start)
    assert doc["route"] and all(len(step) == 2 for step in doc["route"])
    assert len(doc["stages"]) == 4
    assert {"decomposition_s", "dfa_s", "product_search_s", "low_level_s", "total_s", "tracking_s"} <= set(
        doc["timings"]
    )
    assert doc["tracking"]["passed"] is True and doc["tracking"]["accepted"] is True
    assert doc["options"]["planner"] == "rrt" and doc["options"]["seed"] == 1
    assert doc["map"]["fingerprint"] == map_fingerprint(paper_map) and doc["merge"] is True
    assert ltl.Dfa.from_dict(doc["dfa"]).num_states == 6
    # the label trace of the stored path satisfies the task
    d = paper_map.decompose()
    trace = ltlplan.label_trace(d, path)
    assert ltl.Dfa.from_dict(doc["dfa"]).accepts(trace)
    _png_ok(png)


def test_plan_english_prints_formula_and_reading_first(tmp_path, capsys) -> None:
    rc = main(["plan", PAPER, "--task", CHOICE_TEXT, "--no-embeddings", "--json", str(tmp_path / "c.json")])
    out = capsys.readouterr().out.splitlines()
    assert rc == 0
    assert out[0] == f"formula: {CHOICE_LTL}"
    assert out[1] == "reading: visit g1 or g2, then g3, then g4"
    assert out.index("status: solved") > 1
    assert json.loads((tmp_path / "c.json").read_text())["formula"] == CHOICE_LTL


@pytest.mark.parametrize("flag", ["--high-level", "--high_level"])
def test_plan_options_dashed_and_snake(tmp_path, flag) -> None:
    js = tmp_path / "r.json"
    rc = main(
        [
            "plan",
            PAPER,
            "--ltl",
            "F(g1 & F g2)",
            "--planner",
            "prm",
            flag,
            "bfs",
            "--seed",
            "3",
            "--no-shorten",
            "--k-neighbors",
            "12",
            "--max_iterations",
            "5000",
            "--json",
            str(js),
        ]
    )
    assert rc == 0
    opts = json.loads(js.read_text())["options"]
    assert opts["planner"] == "prm" and opts["high_level"] == "bfs" and opts["seed"] == 3
    assert opts["shorten"] is False and opts["k_neighbors"] == 12 and opts["max_iterations"] == 5000


def test_plan_tracking_options_and_dfa_task(tmp_path) -> None:
    dfa = tmp_path / "task.dfa.json"
    dfa.write_text(json.dumps(SEQUENTIAL_DFA))
    js = tmp_path / "r.json"
    rc = main(["plan", PAPER, "--dfa", str(dfa), "--verify", "--tracking", "kp=4", "--json", str(js)])
    assert rc == 0
    doc = json.loads(js.read_text())
    assert doc["formula"] is None and doc["tracking"]["options"]["kp"] == 4
    assert doc["dfa"]["transitions"] == SEQUENTIAL_DFA["transitions"]


def test_plan_baseline_cannot_express_choice(tmp_path, capsys) -> None:
    js = tmp_path / "b.json"
    rc = main(["plan", PAPER, "--ltl", CHOICE_LTL, "--high-level", "none", "--json", str(js)])
    out = capsys.readouterr().out
    assert rc == 1
    assert "status: unsupported_task" in out
    doc = json.loads(js.read_text())
    assert doc["status"] == "unsupported_task" and "choice" in doc["message"] and doc["path"] == []


def test_plan_unsatisfiable_exits_1(capsys) -> None:
    rc = main(["plan", PAPER, "--ltl", "F g1 & G !g1"])
    captured = capsys.readouterr()
    assert rc == 1
    assert "status: unsatisfiable" in captured.out
    assert "Traceback" not in captured.err


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["plan", "no/such/map.json", "--ltl", "F g1"], "cannot read map file"),
        (["plan", PAPER, "--ltl", "F g9"], "unknown proposition 'g9'"),
        (["plan", PAPER, "--ltl", "F (g1 &"], "expected a formula"),
        (["plan", PAPER, "--ltl", "F g1", "--planner", "bogus"], "planner"),
        (["plan", PAPER, "--ltl", "F g1", "--tracking", "kp=4"], "add --verify"),
        (["plan", PAPER, "--ltl", "F g1", "--verify", "--tracking", "nope=1"], "unknown option"),
        (["plan", PAPER, "--ltl", "F g1", "--tracking", "kp"], "KEY=VALUE"),
        (["plan", PAPER], "one of the arguments --task --ltl --dfa --task_name/--task-name is required"),
        (["plan", PAPER, "--ltl", "F g1", "--high-level", "warp"], "invalid choice"),
        (["plan", PAPER, "--task", "go to the bakery", "--no-embeddings"], "bakery"),
        (["frobnicate"], "invalid choice"),
        (["plan", PAPER, "--ltl", "F g1", "--plot", "no/such/dir/x.png"], "does not exist"),
        (["plan", PAPER, "--ltl", "F g1", "--plot", "x.docx"], "unknown figure format"),
        (["decompose", PAPER, "--json", "no/such/dir/x.json"], "does not exist"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, needle, capsys) -> None:
    rc = main(argv)
    captured = capsys.readouterr()
    assert rc == 2
    line = _one_line_error(captured.err)
    assert needle in line
    assert "formula:" not in captured.out  # nothing printed before the error


def test_debug_shows_the_traceback() -> None:
    with pytest.raises(ValueError, match="cannot read map file"):
        main(["--debug", "plan", "no/such/map.json", "--ltl", "F g1"])


def test_help_exits_0(capsys) -> None:
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for cmd in (
        "plan",
        "translate",
        "ltl2dfa",
        "decompose",
        "verify",
        "demo",
        "batch",
        "nl-eval",
        "finetune",
    ):
        assert cmd in out


# ---------------------------------------------------------------------------------------------
# translate, ltl2dfa, decompose


def test_translate(capsys) -> None:
    assert main(["translate", SEQ_TEXT, "--map", PAPER, "--no-embeddings"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"formula: {SEQUENTIAL_LTL}"
    assert out[1].startswith("reading: ")
    assert any(line.startswith("groundings: ") and "-> us" in line for line in out)
    assert main(["translate", "go to the bakery", "--map", PAPER, "--no-embeddings"]) == 2


AMBIGUOUS_TEXT = "go to g1 and g2 twice"  # both twice, or only g2 twice?


def test_translate_ambiguous_lists_readings_and_pick_chooses(capsys) -> None:
    from ltlplan import nl

    with pytest.raises(nl.AmbiguousTaskError) as ei:
        nl.translate(AMBIGUOUS_TEXT, ltlplan.Map.from_json(PAPER), embeddings=False)
    cands = ei.value.candidates
    assert len(cands) == 2
    assert main(["translate", AMBIGUOUS_TEXT, "--map", PAPER, "--no-embeddings"]) == 2
    err = _one_line_error(capsys.readouterr().err)
    assert "--pick N" in err and cands[0][0] in err and cands[1][0] in err
    for k, (formula, reading) in enumerate(cands, start=1):
        assert main(["translate", AMBIGUOUS_TEXT, "--map", PAPER, "--no-embeddings", "--pick", str(k)]) == 0
        out = capsys.readouterr().out.splitlines()
        assert out[:2] == [f"formula: {formula}", f"reading: {reading}"]
        assert f"note: reading {k} of 2 chosen with --pick" in out
    assert main(["translate", AMBIGUOUS_TEXT, "--map", PAPER, "--no-embeddings", "--pick", "3"]) == 2
    assert "between 1 and 2" in _one_line_error(capsys.readouterr().err)
    # an unambiguous command takes only --pick 1
    assert main(["translate", SEQ_TEXT, "--map", PAPER, "--no-embeddings", "--pick", "1"]) == 0
    assert capsys.readouterr().out.splitlines()[0] == f"formula: {SEQUENTIAL_LTL}"
    assert main(["translate", SEQ_TEXT, "--map", PAPER, "--no-embeddings", "--pick", "2"]) == 2
    assert "single reading" in _one_line_error(capsys.readouterr().err)


def test_plan_task_pick_plans_the_chosen_reading(capsys) -> None:
    from ltlplan import nl

    with pytest.raises(nl.AmbiguousTaskError) as ei:
        nl.translate(AMBIGUOUS_TEXT, ltlplan.Map.from_json(PAPER), embeddings=False)
    formula = ei.value.candidates[1][0]
    assert main(["plan", PAPER, "--task", AMBIGUOUS_TEXT, "--no-embeddings", "--seed", "3"]) == 2
    assert "--pick N" in _one_line_error(capsys.readouterr().err)
    rc = main(["plan", PAPER, "--task", AMBIGUOUS_TEXT, "--no-embeddings", "--pick", "2", "--seed", "3"])
    out = capsys.readouterr().out.splitlines()
    assert rc == 0
    assert out[0] == f"formula: {formula}"
    assert any(line.startswith("status: solved") for line in out)


def test_translate_prints_translator_notes(capsys) -> None:
    # a misspelt task word is corrected, and the correction is shown under the reading
    assert main(["translate", "Vist g1, then g2.", "--map", PAPER, "--no-embeddings"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "formula: F(g1 & F g2)"
    assert any(line.startswith("note: ") and "vist" in line.lower() for line in out)


def test_ltl2dfa_outputs(tmp_path, capsys, paper_map) -> None:
    js, hoa, dot, png = (tmp_path / n for n in ("t.json", "t.hoa", "t.dot", "t.png"))
    rc = main(
        [
            "ltl2dfa",
            SEQUENTIAL_LTL,
            "--map",
            PAPER,
            "--json",
            str(js),
            "--hoa",
            str(hoa),
            "--dot",
            str(dot),
            "--plot",
            str(png),
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0
    assert "DFA: 6 states, initial 0, accepting [4], trap 5, 6 letters" in out
    dfa = ltl.Dfa.from_json(js.read_text())
    assert dfa.num_states == 6 and dfa.trap == 5
    assert dfa.accepts([{"start"}, {"g1"}, {"g2"}, {"g3"}, {"g4"}])  # "start" is projected away
    assert not dfa.accepts([set(), {"g1"}, {"us"}, {"g2"}, {"g3"}, {"g4"}])
    assert hoa.read_text().startswith("HOA: v1")
    assert ltl.from_hoa(hoa.read_text()).num_states == 6
    assert dot.read_text().startswith("digraph")
    _png_ok(png, 5_000)
    # the stdout form
    assert main(["ltl2dfa", "F g1", "--json", "-"]) == 0
    text = capsys.readouterr().out
    assert json.loads(text[text.index("{") :])["num_states"] == 2
    assert main(["ltl2dfa", "F g9", "--map", PAPER]) == 2
    assert main(["ltl2dfa", "G (a"]) == 2


def test_decompose(tmp_path, capsys, paper_map) -> None:
    js, png = tmp_path / "d.json", tmp_path / "d.png"
    assert main(["decompose", PAPER, "--plot", str(png), "--json", str(js)]) == 0
    out = capsys.readouterr().out
    d = paper_map.decompose()
    assert out.startswith(f"{d.num_cells} cells, {len(d.edges)} directed edges")
    doc = json.loads(js.read_text())
    assert len(doc["cells"]) == d.num_cells and len(doc["edges"]) == len(d.edges)
    assert doc["start_cell"] == d.start_cell
    g1 = [c for c in doc["cells"] if "g1" in c["labels"]]
    assert g1 and all(c["rect"][0] >= 0.5 - 1e-9 and c["rect"][2] <= 1.5 + 1e-9 for c in g1)
    _png_ok(png)
    assert main(["decompose", PAPER, "--no-merge", "--json", str(js)]) == 0
    assert len(json.loads(js.read_text())["cells"]) == paper_map.decompose(merge=False).num_cells
    assert main(["decompose", str(tmp_path / "missing.json")]) == 2


# ---------------------------------------------------------------------------------------------
# verify


def test_verify_passes(seq_plan_json, tmp_path, capsys) -> None:
    js, png = tmp_path / "v.json", tmp_path / "v.png"
    rc = main(["verify", PAPER, str(seq_plan_json), "--json", str(js), "--plot", str(png)])
    out = capsys.readouterr().out
    assert rc == 0
    assert "planned path: collision-free" in out and "tracking PASSED" in out
    assert out.rstrip().endswith("verification PASSED")
    rep = json.loads(js.read_text())
    assert rep["passed"] is True and rep["formula"] == SEQUENTIAL_LTL
    assert rep["planned_path"]["passed"] and rep["tracking"]["accepted"]
    assert "trajectory" not in rep["tracking"]  # arrays only with --arrays
    # the same verdict as plan --verify gave
    stored = json.loads(seq_plan_json.read_text())["tracking"]
    assert rep["tracking"]["max_cross_track_error"] == pytest.approx(stored["max_cross_track_error"])
    _png_ok(png)


def test_verify_against_another_task_fails(seq_plan_json, capsys) -> None:
    # the plan visits g1 before g2; "g2 before g1" is not satisfied
    rc = main(["verify", PAPER, str(seq_plan_json), "--ltl", "!g1 U g2"])
    out = capsys.readouterr().out
    assert rc == 1
    assert "not accepted" in out and out.rstrip().endswith("verification FAILED")


def test_verify_detects_a_path_through_an_obstacle(seq_plan_json, tmp_path, capsys) -> None:
    doc = json.loads(seq_plan_json.read_text())
    # reroute the leg to g2 straight through obstacle o1 [5.8, 0, 6.8, 3]
    doc["path"] = [doc["path"][0], [4.5, 1.0], [7.5, 1.0], [9.0, 4.5], [9.0, 9.0]]
    doc["stages"] = []
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    rc = main(
        ["verify", PAPER, str(bad), "--ltl", "F(g2 & F(g3 & F g4))", "--json", str(tmp_path / "v.json")]
    )
    out = capsys.readouterr().out
    assert rc == 1
    assert "touches obstacle 'o1'" in out
    rep = json.loads((tmp_path / "v.json").read_text())
    assert rep["passed"] is False and rep["tracking"]["collision"]["obstacle"] == "o1"


def test_verify_bad_input(seq_plan_json, tmp_path, capsys, paper_map) -> None:
    doc = json.loads(seq_plan_json.read_text())

    def write(name: str, data) -> str:
        p = tmp_path / name
        p.write_text(json.dumps(data))
        return str(p)

    cases = [
        ([PAPER, str(tmp_path / "missing.json")], "cannot read plan file"),
        ([PAPER, write("nopath.json", {**doc, "path": [], "status": "timeout"})], "no path (status timeout)"),
        ([PAPER, write("notask.json", {**doc, "formula": None, "dfa": None})], "--ltl FORMULA"),
        ([PAPER, write("shape.json", {**doc, "path": [[1, 2, 3]]})], "[x, y]"),
        ([PAPER, write("list.json", [1, 2])], "JSON object"),
        ([PAPER, write("stages.json", {**doc, "stages": [[1, 2]]})], "stages[0]"),
        ([PAPER, write("route.json", {**doc, "route": [1, 2]})], "'route'"),
    ]
    other = paper_map.to_dict()
    other["obstacles"][0]["rect"] = [5.8, 0.0, 6.8, 3.5]
    other_path = write("other_map.json", other)
    cases.append(([other_path, str(seq_plan_json)], "map mismatch"))
    moved = paper_map.to_dict()
    moved["start"] = [1.2, 1.0]
    moved_path = write("moved.json", moved)
    cases.append(([moved_path, str(seq_plan_json), "--any-map"], "the path starts at"))
    broken = tmp_path / "broken.json"
    broken.write_text("{not json")
    cases.append(([PAPER, str(broken)], "invalid JSON"))
    for argv, needle in cases:
        rc = main(["verify", *argv])
        err = capsys.readouterr().err
        assert rc == 2, argv
        assert needle in _one_line_error(err), (argv, err)
    # a changed geometry is verified on request: here o1 has grown into the planned path
    assert main(["verify", other_path, str(seq_plan_json), "--any-map"]) == 1
    assert "touches obstacle 'o1'" in capsys.readouterr().out
    # without a formula the stored DFA table is used
    assert main(["verify", PAPER, write("dfaonly.json", {**doc, "formula": None})]) == 0


# ---------------------------------------------------------------------------------------------
# batch


def test_batch(tmp_path, capsys) -> None:
    pytest.importorskip("ltlplan.batch")
    problems = [
        {"id": "a", "map": PAPER, "ltl": SEQUENTIAL_LTL, "planner": "rrt", "seed": 1},
        {"id": "b", "map": PAPER, "task": CHOICE_TEXT, "planner": "prm", "seed": 2},
        {"id": "c", "map": PAPER, "ltl": CHOICE_LTL, "high_level": "none"},
    ]
    src = tmp_path / "p.jsonl"
    src.write_text("".join(json.dumps(p) + "\n" for p in problems))
    out = tmp_path / "r.jsonl"
    assert main(["batch", str(src), "--out", str(out), "--workers", "1"]) == 0
    printed = capsys.readouterr().out
    assert "3 problems" in printed
    rows = {r["id"]: r for r in map(json.loads, out.read_text().splitlines())}
    assert rows["a"]["status"] == "solved" and len(rows["a"]["path"]) >= 2
    assert rows["b"]["status"] == "solved" and rows["b"]["ltl"] == CHOICE_LTL
    assert rows["c"]["status"] == "unsupported_task"
    # resumable: a rerun finds nothing to do
    assert main(["batch", str(src), "--out", str(out), "--workers", "1"]) == 0
    assert "3 already done" in capsys.readouterr().out
    assert len(out.read_text().splitlines()) == 3
    # a bad problem is an error line and exit status 1; a bad executor is bad input
    src.write_text(json.dumps({"id": "x", "map": PAPER, "ltl": "F nowhere"}) + "\n")
    assert main(["batch", str(src), "--out", str(tmp_path / "x.jsonl"), "--workers", "1"]) == 1
    assert main(["batch", str(src), "--out", str(out), "--executor", "mpi"]) == 2
    assert main(["batch", str(tmp_path / "missing.jsonl"), "--out", str(out)]) == 2


# ---------------------------------------------------------------------------------------------
# nl-eval, finetune


def test_nl_eval(tmp_path, capsys) -> None:
    rows = [
        {"id": "a", "text": "go to g1 then g2", "ltl": "F (g1 & F g2)", "props": ["g1", "g2"]},
        {"id": "b", "construction": "visit", "text": "go to g2", "ltl": "F g2", "props": ["g1", "g2"]},
        {"id": "c", "construction": "visit", "text": "go to g1", "ltl": "F g2", "props": ["g1", "g2"]},
        {"id": "d", "text": "go to the moon", "ltl": None, "expect": "refuse", "props": ["g1", "g2"]},
    ]
    data = tmp_path / "eval.jsonl"
    data.write_text("".join(json.dumps(r) + "\n" for r in rows))
    js = tmp_path / "rep.json"
    assert main(["nl-eval", str(data), "--no-embeddings", "--failures", "0", "--json", str(js)]) == 0
    captured = capsys.readouterr()
    assert "semantic accuracy" in captured.out and "wrong among answered" in captured.out
    assert "[c]" not in captured.out  # no failure printed with --failures 0
    assert "construction" in captured.out and "polarity inversions" in captured.out
    rep = json.loads(js.read_text())
    assert rep["total"] == 4 and rep["semantic_accuracy"] == pytest.approx(3 / 4)
    assert rep["wrong"] == 1 and rep["crashes"] == 0 and rep["per_construction"]["visit"]["n"] == 2
    assert main(["nl-eval", str(tmp_path / "missing.jsonl")]) == 2


def test_finetune_tiny_model(tmp_path, capsys) -> None:
    pytest.importorskip("torch")
    pytest.importorskip("transformers")
    pytest.importorskip("accelerate")
    import tiny_lm

    tok = tiny_lm.tokenizer()
    small = tiny_lm.model(len(tok), hidden=16, intermediate=32, layers=1, heads=2, max_positions=2048)
    base = tmp_path / "base"
    small.save_pretrained(base)
    tok.save_pretrained(base)
    data = tmp_path / "train.jsonl"
    data.write_text(json.dumps({"text": "go to g1", "ltl": "F g1", "props": ["g1"]}) + "\n")
    out = tmp_path / "tuned"
    rc = main(
        [
            "finetune",
            str(data),
            "--model",
            str(base),
            "--out",
            str(out),
            "--max-steps",
            "2",
            "--batch_size",
            "1",
            "--learning-rate",
            "1e-3",
        ]
    )
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert "for 2 steps" in captured.out and "model saved to" in captured.out
    assert (out / "config.json").exists()
    assert main(["finetune", str(tmp_path / "none.jsonl"), "--model", str(base), "--out", str(out)]) == 2


# ---------------------------------------------------------------------------------------------
# the entry point in a subprocess


def _run(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    # the ltlplan this test imported: the source tree in a dev build, site-packages when installed
    env["PYTHONPATH"] = (
        str(Path(ltlplan.__file__).resolve().parents[1]) + os.pathsep + env.get("PYTHONPATH", "")
    )
    env["MPLBACKEND"] = "Agg"
    return subprocess.run(
        [sys.executable, "-m", "ltlplan.cli", *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


def test_module_entry_point(tmp_path) -> None:
    js, png = tmp_path / "r.json", tmp_path / "r.png"
    proc = _run("plan", "examples/paper.json", "--task", SEQ_TEXT, "--plot", str(png), "--json", str(js))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0] == f"formula: {SEQUENTIAL_LTL}"
    assert json.loads(js.read_text())["status"] == "solved"
    _png_ok(png)
    proc = _run("verify", "examples/paper.json", str(js))
    assert proc.returncode == 0 and "verification PASSED" in proc.stdout
    proc = _run("plan", "examples/paper.json", "--ltl", "F nowhere")
    assert proc.returncode == 2
    assert _one_line_error(proc.stderr).startswith("ltlplan: error: unknown proposition 'nowhere'")
    proc = _run("plan")
    assert proc.returncode == 2
    assert "the following arguments are required: map" in _one_line_error(proc.stderr)


# ---------------------------------------------------------------------------------------------
# '-' for stdout, --version, --quiet, stored tasks, progress, the viewer page


def test_dash_outputs_carry_only_the_data(tmp_path, monkeypatch, capsys, seq_plan_json) -> None:
    monkeypatch.chdir(tmp_path)
    # plan --json -: stdout is the result document and nothing else; the messages go to stderr
    assert main(["plan", PAPER, "--ltl", SEQUENTIAL_LTL, "--json", "-"]) == 0
    cap = capsys.readouterr()
    doc = json.load(io.StringIO(cap.out))
    assert doc["status"] == "solved" and doc["formula"] == SEQUENTIAL_LTL
    assert "status: solved" in cap.err and "formula:" in cap.err
    # decompose --json -
    assert main(["decompose", PAPER, "--no-merge", "--json", "-"]) == 0
    cap = capsys.readouterr()
    listing = json.load(io.StringIO(cap.out))
    assert len(listing["cells"]) == ltlplan.Map.from_json(PAPER).decompose(merge=False).num_cells
    assert "directed edges" in cap.err
    # ltl2dfa --json - and --hoa -
    assert main(["ltl2dfa", "F g1", "--json", "-"]) == 0
    cap = capsys.readouterr()
    assert json.load(io.StringIO(cap.out))["num_states"] == 2 and "DFA: 2 states" in cap.err
    assert main(["ltl2dfa", SEQUENTIAL_LTL, "--map", PAPER, "--hoa", "-"]) == 0
    cap = capsys.readouterr()
    assert cap.out.startswith("HOA: v1") and ltl.from_hoa(cap.out).num_states == 6
    # verify --json -
    assert main(["verify", PAPER, str(seq_plan_json), "--json", "-"]) == 0
    cap = capsys.readouterr()
    assert json.load(io.StringIO(cap.out))["passed"] is True and "verification PASSED" in cap.err
    # plan --html -: the page alone
    assert main(["plan", PAPER, "--ltl", "F g2", "--html", "-"]) == 0
    cap = capsys.readouterr()
    assert cap.out.startswith("<!DOCTYPE html>") and cap.out.rstrip().endswith("</html>")
    assert not (tmp_path / "-").exists()  # no file named '-'
    # two outputs cannot share stdout; a figure cannot go there
    assert main(["ltl2dfa", "F g1", "--json", "-", "--hoa", "-"]) == 2
    assert "only one output can be '-'" in _one_line_error(capsys.readouterr().err)
    assert main(["plan", PAPER, "--ltl", "F g2", "--plot", "-"]) == 2
    assert "cannot go to stdout" in _one_line_error(capsys.readouterr().err)


def test_dash_output_in_a_real_pipe(tmp_path) -> None:
    proc = _run("plan", "examples/paper.json", "--ltl", "F g2 & G !us", "--json", "-")
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["status"] == "solved"
    assert "status: solved" in proc.stderr


def test_version_and_quiet(capsys) -> None:
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"ltlplan {ltlplan.__version__}"
    for argv in (["--quiet", "plan", PAPER, "--ltl", "F g2"], ["plan", PAPER, "--ltl", "F g2", "-q"]):
        assert main(argv) == 0
        cap = capsys.readouterr()
        assert cap.out == "" and cap.err == ""
    # quiet keeps the data and the errors
    assert main(["-q", "ltl2dfa", "F g1", "--json", "-"]) == 0
    assert json.loads(capsys.readouterr().out)["num_states"] == 2
    assert main(["-q", "ltl2dfa", "F g1"]) == 0  # no output option: the table on stdout
    assert json.loads(capsys.readouterr().out)["num_states"] == 2
    assert main(["-q", "plan", PAPER, "--ltl", "F nowhere"]) == 2
    assert "unknown proposition" in _one_line_error(capsys.readouterr().err)
    # a failed plan is still exit status 1 when quiet
    assert main(["-q", "plan", PAPER, "--ltl", "F g1 & G !g1"]) == 1
    assert capsys.readouterr().out == ""


def test_task_name_plans_a_stored_task(capsys) -> None:
    m = ltlplan.Map.from_json(PAPER)
    assert main(["plan", PAPER, "--task-name", "sequential_with_safety"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"task sequential_with_safety: {m.tasks['sequential_with_safety']['text']}"
    assert out[1] == f"formula: {ltl.parse(m.tasks['sequential_with_safety']['ltl'])}"
    assert out[2].startswith("reading: ")
    assert any(line.startswith("status: solved") for line in out)
    assert main(["plan", PAPER, "--task_name", "nope"]) == 2
    err = _one_line_error(capsys.readouterr().err)
    assert "no task 'nope'" in err and "conjunctive_disjunctive" in err and "sequential_with_safety" in err
    assert main(["plan", PAPER, "--task-name", "nope", "--ltl", "F g1"]) == 2  # one task only
    capsys.readouterr()


def test_task_name_with_english_only(tmp_path, capsys) -> None:
    doc = json.loads(Path(PAPER).read_text())
    doc["tasks"] = {"spoken": {"text": "Go to g3, then g4, and never enter us."}}
    mp = tmp_path / "m.json"
    mp.write_text(json.dumps(doc))
    assert main(["plan", str(mp), "--task-name", "spoken", "--no-embeddings"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "task spoken: Go to g3, then g4, and never enter us."
    assert out[1].startswith("formula: ") and "g3" in out[1] and "us" in out[1]
    assert out[2].startswith("reading: ")


def test_plan_prints_translator_notes_under_the_reading(capsys) -> None:
    assert main(["plan", PAPER, "--task", "Vist g1, then g2.", "--no-embeddings"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "formula: F(g1 & F g2)" and out[1].startswith("reading: ")
    notes = [k for k, line in enumerate(out) if line.startswith("note: ")]
    assert notes and notes[0] == 2 and any("vist" in out[k].lower() for k in notes)


def test_decompose_prints_a_summary_not_the_listing(tmp_path, capsys, paper_map) -> None:
    assert main(["decompose", PAPER, "--no-merge"]) == 0
    out = capsys.readouterr().out.splitlines()
    d = paper_map.decompose(merge=False)
    assert d.num_cells > 50
    assert len(out) < 10  # a summary, whatever the size
    assert out[0].startswith(f"{d.num_cells} cells")
    assert any(line.startswith("labelled cells: ") and "g1 " in line for line in out)
    assert not any(line.lstrip().startswith("cell ") for line in out)


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_only_on_a_terminal(tmp_path, monkeypatch, capsys) -> None:
    from ltlplan.cli import plan_progress

    assert plan_progress(io.StringIO()) is None
    assert plan_progress(_Terminal()) is not None
    problems = tmp_path / "p.jsonl"
    problems.write_text(json.dumps({"id": "a", "map": PAPER, "ltl": "F g2"}) + "\n")
    # a grid of 900 obstacles: its unmerged decomposition (about 3,000 cells) reports progress
    grid = json.loads(Path(PAPER).read_text())
    grid["obstacles"] = [
        {"name": f"o{i}_{j}", "rect": [0.3 * i + 0.1, 0.3 * j + 0.1, 0.3 * i + 0.2, 0.3 * j + 0.2]}
        for i in range(30)
        for j in range(30)
        if not (0.3 * i + 0.2 > 0.5 and 0.3 * i + 0.1 < 1.5 and 0.3 * j + 0.2 > 0.5 and 0.3 * j + 0.1 < 1.5)
    ]
    grid_map = tmp_path / "grid.json"
    grid_map.write_text(json.dumps(grid))
    for stream, shown in ((_Terminal(), True), (io.StringIO(), False)):
        monkeypatch.setattr(sys, "stderr", stream)
        assert main(["plan", PAPER, "--ltl", SEQUENTIAL_LTL]) == 0
        out = tmp_path / f"r{shown}.jsonl"
        assert main(["batch", str(problems), "--out", str(out), "--workers", "1"]) == 0
        text = stream.getvalue()
        for bar in ("decomposition", "dfa", "planning", "batch"):
            assert (bar in text) is shown, (bar, shown, text)
        before = len(stream.getvalue())
        assert main(["decompose", str(grid_map), "--no-merge", "--json", str(tmp_path / "cells.json")]) == 0
        text = stream.getvalue()[before:]
        if shown:
            assert "decomposition" in text and "listing" in text, text
        else:
            assert text == "", text
    # --quiet: no bars even on a terminal
    stream = _Terminal()
    monkeypatch.setattr(sys, "stderr", stream)
    assert main(["-q", "plan", PAPER, "--ltl", "F g2"]) == 0
    assert stream.getvalue() == ""
    capsys.readouterr()


def test_plot_title_reports_verification(tmp_path) -> None:
    from ltlplan.plotting import plan_title

    ok = ltlplan.plan(ltlplan.Map.from_json(PAPER), "F g3", verify=True)
    assert ok.tracking.passed and "verification passed" in plan_title(ok)
    strict = ltlplan.plan(
        ltlplan.Map.from_json(PAPER), "F g3", verify=True, tracking={"cross_track_limit": 1e-9}
    )
    assert strict.solved and not strict.tracking.passed
    title = plan_title(strict)
    assert "solved but verification FAILED" in title
    assert "verification" not in plan_title(ltlplan.plan(ltlplan.Map.from_json(PAPER), "F g3"))


def test_view_writes_the_page(seq_plan_json, tmp_path, monkeypatch, capsys) -> None:
    page = tmp_path / "p.html"
    assert main(["view", str(seq_plan_json), "--map", PAPER, "-o", str(page)]) == 0
    text = page.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>") and "window.ltlplanViewer" in text
    assert "<script src" not in text and "https://" not in text
    assert f"wrote {page}" in capsys.readouterr().out
    # the result names its map: --map may be left out (resolved from the working folder)
    monkeypatch.chdir(ROOT)
    assert main(["view", str(seq_plan_json), "-o", str(page)]) == 0
    # another map is refused, a non-result is bad input
    other = tmp_path / "other.json"
    doc = json.loads(Path(PAPER).read_text())
    doc["obstacles"] = doc["obstacles"][:-1]
    other.write_text(json.dumps(doc))
    assert main(["view", str(seq_plan_json), "--map", str(other), "-o", str(page)]) == 2
    assert "map mismatch" in _one_line_error(capsys.readouterr().err)
    bad = tmp_path / "bad.json"
    bad.write_text("[1, 2]")
    assert main(["view", str(bad), "--map", PAPER, "-o", str(page)]) == 2
    assert "not a result" in _one_line_error(capsys.readouterr().err)


def test_view_takes_the_task_for_a_result_without_one(seq_plan_json, tmp_path, capsys) -> None:
    # a result without its task and map record, as the standalone executable writes it
    doc = json.loads(seq_plan_json.read_text())
    for key in ("formula", "dfa", "map", "tracking"):
        doc.pop(key)
    bare, page = tmp_path / "bare.json", tmp_path / "bare.html"
    bare.write_text(json.dumps(doc))
    assert main(["view", str(bare), "-o", str(page)]) == 2  # which map?
    assert "--map MAP" in _one_line_error(capsys.readouterr().err)
    assert main(["view", str(bare), "--map", PAPER, "-o", str(page)]) == 0
    assert '"dfa":null' in page.read_text(encoding="utf-8")
    assert main(["view", str(bare), "--map", PAPER, "--ltl", SEQUENTIAL_LTL, "-o", str(page)]) == 0
    assert '"dfa":{"num_states":6' in page.read_text(encoding="utf-8")
    table = tmp_path / "t.dfa.json"
    table.write_text(json.dumps(SEQUENTIAL_DFA))
    assert main(["view", str(bare), "--map", PAPER, "--dfa", str(table), "-o", str(page)]) == 0
    text = page.read_text(encoding="utf-8")
    data = json.loads(text[text.index("const DATA = ") + 13 : text.index(";\n  const NS")])
    assert data["dfa"]["num_states"] == 6
    states = data["frames"]["state"]  # the path animated, the DFA stepped on each cell entered
    assert states[0] == 0 and states[-1] == 4
    assert [q for k, q in enumerate(states) if k == 0 or q != states[k - 1]] == [0, 1, 2, 3, 4]
    capsys.readouterr()
