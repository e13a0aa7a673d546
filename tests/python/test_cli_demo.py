"""``ltlplan demo``: both paper simulations, their figures and the results table."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from conftest import CHOICE_LTL, ROOT, SEQUENTIAL_LTL

from ltlplan.cli import main
from ltlplan.demo import DemoReport, DemoRun, default_map_path, run_demo

PNG = b"\x89PNG\r\n\x1a\n"

FIGURES = [
    "map.png",
    "decomposition.png",
    "graph.png",
    "timings.png",
    *(
        f"{kind}_{task}.png"
        for kind in ("dfa", "route", "trees")
        for task in ("sequential_with_safety", "conjunctive_disjunctive")
    ),
    *(
        f"{kind}_{task}_{pl}.png"
        for kind in ("path", "compare")
        for task in ("sequential_with_safety", "conjunctive_disjunctive")
        for pl in ("rrt", "prm")
    ),
]


@pytest.fixture(scope="module")
def demo_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    rc = main(["demo", "--out", str(out), "--trials", "1", "--dpi", "60"])
    return rc, out


def test_demo_exit_status_and_files(demo_out, capsys) -> None:
    rc, out = demo_out
    assert rc == 0
    from PIL import Image

    for name in FIGURES:
        data = (out / name).read_bytes()
        assert data[:8] == PNG and len(data) > 2_000, name
        with Image.open(out / name) as img:
            assert img.mode == "P"  # 256-colour palette by default
            assert img.width >= 250 and img.height >= 100, (name, img.size)
            assert len(img.getcolors(256) or ()) > 8, name  # not blank
    assert sorted(p.name for p in out.glob("*.png")) == sorted(FIGURES)
    # the palette keeps every stage's colour (route lines are drawn in the exact colour)
    from matplotlib.colors import to_rgb

    from ltlplan.plotting import stage_color

    with Image.open(out / "route_sequential_with_safety.png") as img:
        palette = np.array(img.getpalette()[: 3 * 256], dtype=float).reshape(-1, 3)
        used = np.array(sorted({i for _, i in img.getcolors(256)}))
    for k in range(5):
        want = np.array(to_rgb(stage_color(k))) * 255
        assert np.min(np.linalg.norm(palette[used] - want, axis=1)) < 4.0, stage_color(k)
    for name in ("results.md", "results.csv", "results.json"):
        assert (out / name).stat().st_size > 500


def test_demo_table_matches_the_paper(demo_out) -> None:
    _, out = demo_out
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert len(rows) == 2 * 2 * 3  # tasks x planners x high-level
    by = {(r["task"], r["planner"], r["high_level"]): r for r in rows}
    for pl in ("rrt", "prm"):
        for hl in ("dijkstra", "bfs"):
            for task in ("sequential_with_safety", "conjunctive_disjunctive"):
                r = by[(task, pl, hl)]
                assert r["status"] == "solved" and r["solved"] == "1" and r["verified"] == "1"
                assert float(r["median_path_length_m"]) > 5.0
                assert float(r["total_ms"]) > 0.0 and float(r["tracking_ms"]) > 0.0
        seq_base = by[("sequential_with_safety", pl, "none")]
        assert seq_base["status"] == "solved" and seq_base["verified"] == "1"
        choice_base = by[("conjunctive_disjunctive", pl, "none")]
        assert choice_base["status"] == "unsupported_task" and choice_base["solved"] == "0"
        assert "choice" in choice_base["message"] and choice_base["median_path_length_m"] == ""
    # simulation 1 is the sequential task, as in the paper (the file's task order)
    assert by[("sequential_with_safety", "rrt", "dijkstra")]["simulation"] == "1"
    doc = json.loads((out / "results.json").read_text())
    assert doc["reproduced"] is True and doc["trials"] == 1
    assert [t["ltl"] for t in doc["tasks"]] == [SEQUENTIAL_LTL, CHOICE_LTL]
    assert all(t["equivalent"] is True and t["translated"] for t in doc["tasks"])
    assert len(doc["figures"]) == len(FIGURES)
    assert doc["decomposition"]["merged_cells"] == 34 and doc["decomposition"]["grid_cells"] > 34


def test_demo_markdown_and_stdout(demo_out) -> None:
    _, out = demo_out
    md = (out / "results.md").read_text()
    assert "## Simulation 1: `sequential_with_safety`" in md
    assert "## Simulation 2: `conjunctive_disjunctive`" in md
    assert f"translated (`ltlplan.nl.translate`, rules): `{SEQUENTIAL_LTL}` (equivalent" in md
    assert "| 2 | rrt | none (baseline) | unsupported_task | 0/1 | 0/1 | - |" in md
    table = [line for line in md.splitlines() if line.startswith("| 1 ") or line.startswith("| 2 ")]
    assert len(table) == 12
    assert all(line.count("|") == 16 for line in table)


def test_demo_index_links_one_viewer_page_per_run(demo_out) -> None:
    import re

    _, out = demo_out
    index = (out / "index.html").read_text(encoding="utf-8")
    links = re.findall(r'href="(viewer/[^"]+\.html)"', index)
    expected = {
        f"viewer/{task}_{pl}_{hl}.html"
        for task in ("sequential_with_safety", "conjunctive_disjunctive")
        for pl in ("rrt", "prm")
        for hl in ("dijkstra", "bfs", "none")
    }
    assert set(links) == expected and len(links) == 12
    assert sorted(p.name for p in (out / "viewer").glob("*.html")) == sorted(
        x.split("/")[1] for x in expected
    )
    for link in links:
        page = (out / link).read_text(encoding="utf-8")
        assert page.startswith("<!DOCTYPE html>") and "window.ltlplanViewer" in page
        assert "https://" not in page
    # a refused baseline run still gets its page, with its status
    refused = (out / "viewer/conjunctive_disjunctive_rrt_none.html").read_text(encoding="utf-8")
    assert '"status":"unsupported_task"' in refused
    solved = (out / "viewer/sequential_with_safety_rrt_dijkstra.html").read_text(encoding="utf-8")
    assert '"status":"solved"' in solved and '"source":"trajectory"' in solved and '"segments":[' in solved
    assert "Simulation 1: sequential_with_safety" in index and "results.md" in index
    assert 'href="map.png"' in index


def test_demo_progress_and_report(tmp_path) -> None:
    seen: list[tuple[int, int]] = []
    rep = run_demo(
        default_map_path(),
        tmp_path,
        planners=["rrt"],
        high_levels=["bfs", "none"],
        trials=2,
        seed=5,
        figures=False,
        viewer=False,
        progress=lambda d, t: seen.append((d, t)),
    )
    assert isinstance(rep, DemoReport) and rep.reproduced
    assert seen[-1] == (8, 8) and [d for d, _ in seen] == list(range(1, 9))
    assert not list(tmp_path.glob("*.png")) and not (tmp_path / "index.html").exists()
    runs = {(r.task, r.high_level): r for r in rep.runs}
    seq = runs[("sequential_with_safety", "bfs")]
    assert seq.trials == 2 and seq.solved == 2 and seq.verified == 2 and len(seq.path_lengths) == 2
    assert seq.statuses == ["solved", "solved"] and seq.timings["total_s"] > 0
    assert runs[("conjunctive_disjunctive", "none")].status == "unsupported_task"
    summary = rep.summary()
    assert "simulation 1 (sequential_with_safety)" in summary and "reproduced: yes" in summary
    assert "translated: F((g1 | g2) & F(g3 & F g4))" in summary


def test_reproduced_is_false_when_a_hierarchical_run_fails() -> None:
    ok = DemoRun(1, "t", "rrt", "bfs", trials=2, solved=2, verified=2, statuses=["solved"] * 2)
    refused = DemoRun(1, "t", "rrt", "none", trials=2, statuses=["unsupported_task"] * 2)
    failed = DemoRun(1, "t", "prm", "bfs", trials=2, solved=2, verified=1, statuses=["solved"] * 2)
    base = {"map": "m", "out_dir": ROOT, "trials": 2, "seed": 0, "tasks": []}
    assert DemoReport(**base, runs=[ok, refused]).reproduced
    assert not DemoReport(**base, runs=[ok, refused, failed]).reproduced


def test_demo_bad_input(tmp_path, capsys) -> None:
    assert main(["demo", "--out", str(tmp_path), "--map", str(tmp_path / "none.json")]) == 2
    assert "cannot read map file" in capsys.readouterr().err
    nomap = tmp_path / "notasks.json"
    nomap.write_text(
        json.dumps({"schema_version": 1, "workspace": {"rect": [0, 0, 1, 1]}, "start": [0.5, 0.5]})
    )
    assert main(["demo", "--out", str(tmp_path), "--map", str(nomap)]) == 2
    assert "no 'tasks'" in capsys.readouterr().err
    assert main(["demo", "--out", str(tmp_path), "--trials", "0"]) == 2
    assert main(["demo", "--out", str(tmp_path), "--planners", "bogus", "--no-figures", "--trials", "1"]) == 2
