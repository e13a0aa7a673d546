"""The viewer's data (``ltlplan.viewer.view_data``) against the result it is drawn from; the page
itself is tested in a browser in test_viewer_browser.py."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import ROOT, SEQUENTIAL_LTL

import ltlplan
from ltlplan.viewer import plan_document, render_html, view_data

PAPER = str(ROOT / "examples" / "paper.json")


@pytest.fixture(scope="module")
def paper() -> ltlplan.Map:
    return ltlplan.Map.from_json(PAPER)


@pytest.fixture(scope="module")
def verified(paper) -> dict:
    res = ltlplan.plan(paper, SEQUENTIAL_LTL, seed=2, verify=True, record_graph=True)
    assert res.solved and res.tracking.passed
    return json.loads(json.dumps(plan_document(res)))  # as read back from a file


def test_counts_match_the_result(verified, paper) -> None:
    data = view_data(verified, paper)
    d = paper.decompose(merge=True)
    assert data["cells"]["count"] == d.num_cells and len(data["cells"]["rects"]) == 4 * d.num_cells
    labels = [data["cells"]["label_sets"][i] for i in data["cells"]["labels"]]
    assert labels == [sorted(d.label_names(c)) for c in range(d.num_cells)]
    assert [s["cells"] for s in data["stages"]] == verified["stage_cells"]
    assert [s["dfa_state"] for s in data["stages"][:-1]] == [s["dfa_state"] for s in verified["stages"]]
    assert np.allclose(data["path"], verified["path"], atol=1e-4)
    assert np.allclose(data["raw_path"], verified["raw_path"], atol=1e-4)
    assert [t["edges"] for t in data["trees"]] == [len(g["edges"]) for g in verified["graphs"]]
    assert data["verification"] == {"passed": True, "reason": "ok"}
    assert data["notes"] == []
    assert data["dfa"]["num_states"] == verified["dfa"]["num_states"]


def test_tracking_frames_carry_the_recorded_dfa_states(verified, paper) -> None:
    data = view_data(verified, paper, max_frames=300)
    fr, tr = data["frames"], verified["tracking"]
    assert fr["source"] == "trajectory" and len(fr["x"]) <= 301
    assert fr["t"][0] == 0.0 and fr["t"][-1] == pytest.approx(tr["times"][-1], abs=1e-3)
    assert (fr["x"][-1], fr["y"][-1]) == pytest.approx(tuple(tr["trajectory"][-1][:2]), abs=1e-4)
    # slow oracle: the state after the last cell entered at or before each frame's time
    for t, q, c in zip(fr["t"], fr["state"], fr["cell"], strict=True):
        k = sum(1 for e in tr["cell_entry_times"] if e <= t + 1e-9)
        assert q == tr["dfa_states"][k]
        assert c == (tr["cell_trace"][k - 1] if k else -1)
    assert fr["state"][-1] in verified["dfa"]["accepting"]


def test_path_frames_step_the_dfa(paper) -> None:
    res = ltlplan.plan(paper, SEQUENTIAL_LTL, seed=1)
    doc = json.loads(json.dumps(plan_document(res)))
    data = view_data(doc, paper)
    fr = data["frames"]
    assert fr["source"] == "path"
    assert any("no driven trajectory" in n for n in data["notes"])
    assert any("no sampling trees" in n for n in data["notes"])
    assert (fr["x"][0], fr["y"][0]) == pytest.approx(tuple(doc["path"][0]), abs=1e-4)
    assert (fr["x"][-1], fr["y"][-1]) == pytest.approx(tuple(doc["path"][-1]), abs=1e-4)
    # the DFA ends accepting and moves through the states of the route's stages, in order
    assert fr["state"][-1] in doc["dfa"]["accepting"]
    seen = [q for k, q in enumerate(fr["state"]) if k == 0 or q != fr["state"][k - 1]]
    route_states = [q for _, q in doc["route"]]
    assert seen == [q for k, q in enumerate(route_states) if k == 0 or q != route_states[k - 1]]


def test_trees_are_thinned_to_the_budget(verified, paper) -> None:
    full = view_data(verified, paper)
    thin = view_data(verified, paper, max_tree_edges=20)
    assert sum(t["shown"] for t in full["trees"]) == sum(len(g["edges"]) for g in verified["graphs"])
    assert sum(t["shown"] for t in thin["trees"]) <= 20 + len(thin["trees"])
    assert all(t["shown"] >= 1 for t in thin["trees"] if t["edges"])
    assert all(t["segments"] == [] for t in view_data(verified, paper, max_tree_edges=0)["trees"])


def test_missing_parts_are_said(verified, paper) -> None:
    doc = dict(verified)
    for key in ("raw_path", "graphs", "tracking", "dfa"):
        doc.pop(key)
    data = view_data(doc, paper)
    assert any("no path before shortening" in n for n in data["notes"])
    assert data["raw_path"] == [] and data["trees"] == [] and data["verification"] is None
    assert data["dfa"]["num_states"] == verified["dfa"]["num_states"]  # rebuilt from the formula
    page = render_html(data)
    assert page.startswith("<!DOCTYPE html>") and "/*__DATA__*/" not in page


def test_bad_input(verified, paper) -> None:
    with pytest.raises(ValueError, match="result"):
        view_data([1, 2], paper)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="max_frames"):
        view_data(verified, paper, max_frames=-1)
    with pytest.raises(ValueError, match="max_tree_edges"):
        view_data(verified, paper, max_tree_edges=-5)


def test_text_cannot_break_out_of_the_script(verified, paper) -> None:
    data = view_data(verified, paper, title="</script><script>alert(1)</script>")
    page = render_html(data)
    assert page.count("</script>") == 1  # the page's own
    assert "&lt;/script&gt;" in page  # the title, escaped
