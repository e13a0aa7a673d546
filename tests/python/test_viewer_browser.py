"""The plan viewer in a real browser: headless Chromium driven by Selenium.

The page is written by ``ltlplan plan --html`` / ``ltlplan view`` and opened from disk. The
tests check that it loads with no console errors, that the SVG holds the numbers of cells,
stages and path points of the result, that the time slider moves the robot and the highlighted
DFA state, that the layer toggles hide and show their layers, and that it copes with a map of
more than 10,000 cells. Screenshots are saved for a person to look at (not compared) under
``$LTLPLAN_ARTIFACTS`` (default ``build/artifacts/viewer``).

Skipped, with the reason, only when Chromium or its driver is not installed (Debian:
``apt-get install chromium chromium-driver``; scripts/setup.sh installs them).
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest
from conftest import ROOT, SEQUENTIAL_LTL

from ltlplan.cli import main

PAPER = str(ROOT / "examples" / "paper.json")


def _find(*names: str) -> str | None:
    for n in names:
        p = shutil.which(n)
        if p:
            return p
    return None


CHROMIUM = _find("chromium", "chromium-browser", "google-chrome")
DRIVER = _find("chromedriver")
if CHROMIUM is None or DRIVER is None:
    pytest.skip(
        "headless browser tests need Chromium and chromedriver "
        "(Debian: apt-get install chromium chromium-driver)",
        allow_module_level=True,
    )

# selenium is a test dependency (pyproject's "test" extra): missing, the tests fail rather than skip
from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402

ARTIFACTS = Path(os.environ.get("LTLPLAN_ARTIFACTS", ROOT / "build" / "artifacts" / "viewer"))


@pytest.fixture(scope="module")
def browser():
    opts = Options()
    opts.binary_location = CHROMIUM
    for a in (
        "--headless=new",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--window-size=1400,900",
    ):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    drv = webdriver.Chrome(options=opts, service=Service(DRIVER))
    drv.set_page_load_timeout(60)
    yield drv
    drv.quit()


def _open(browser, page: Path) -> list[dict]:
    browser.get(page.resolve().as_uri())
    browser.find_element(By.ID, "map")
    return [e for e in browser.get_log("browser") if e.get("level") in ("SEVERE", "WARNING")]


def _shot(browser, name: str) -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    out = ARTIFACTS / name
    assert browser.save_screenshot(str(out))
    assert out.stat().st_size > 20_000  # a drawn page, not a blank one
    return out


def _js(browser, script: str):
    return browser.execute_script(script)


@pytest.fixture(scope="module")
def paper_page(tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("viewer")
    page, js = out / "plan.html", out / "plan.json"
    rc = main(
        [
            "plan",
            PAPER,
            "--ltl",
            SEQUENTIAL_LTL,
            "--verify",
            "--record_graph",
            "--json",
            str(js),
            "--html",
            str(page),
        ]
    )
    assert rc == 0
    return page, json.loads(js.read_text())


def test_page_loads_and_holds_the_result(browser, paper_page) -> None:
    page, doc = paper_page
    text = page.read_text(encoding="utf-8")
    assert "http://" not in text.replace("http://www.w3.org/2000/svg", "")
    assert "https://" not in text  # self-contained: nothing from the network
    errors = _open(browser, page)
    assert errors == [], errors

    from ltlplan.map import Map

    d = Map.from_json(PAPER).decompose(merge=True)
    # cells: one path element, one subpath per cell; IDs as text on a small map
    assert _js(browser, "return document.querySelectorAll('#cells').length") == 1
    assert (
        _js(browser, "return document.getElementById('cells').getAttribute('d').split('M').length - 1")
        == d.num_cells
    )
    assert _js(browser, "return document.querySelectorAll('#layer-ids text').length") == d.num_cells
    # stages: one route path per stage of the route (the accepting one included)
    stages = _js(
        browser, "return [...document.querySelectorAll('.route-stage')].map(e => Number(e.dataset.dfaState))"
    )
    assert len(stages) == len(doc["stage_cells"]) == len(doc["stages"]) + 1
    assert stages[: len(doc["stages"])] == [s["dfa_state"] for s in doc["stages"]]
    # the path after and before shortening, point for point
    n_path = _js(
        browser,
        "return document.getElementById('path-final').getAttribute('points').trim().split(/\\s+/).length",
    )
    assert (
        n_path == len(doc["path"]) == _js(browser, "return document.querySelectorAll('.path-point').length")
    )
    n_raw = _js(
        browser,
        "return document.getElementById('raw-path').getAttribute('points').trim().split(/\\s+/).length",
    )
    assert n_raw == len(doc["raw_path"]) > n_path
    # trees: one per stage, the edge count of each recorded graph
    trees = _js(browser, "return [...document.querySelectorAll('.tree')].map(e => Number(e.dataset.edges))")
    assert trees == [len(g["edges"]) for g in doc["graphs"]] and all(t > 0 for t in trees)
    assert _js(browser, "return document.getElementById('verification').textContent").startswith(
        "verification passed"
    )
    _shot(browser, "paper_start.png")


def test_slider_moves_robot_and_dfa_state(browser, paper_page) -> None:
    page, doc = paper_page
    _open(browser, page)
    slider = browser.find_element(By.ID, "time")
    n = int(slider.get_attribute("max")) + 1
    assert n >= 100

    def state() -> tuple[float, float, list[str], str]:
        robot = browser.find_element(By.ID, "robot")
        current = _js(
            browser, "return [...document.querySelectorAll('.dfa-state.current')].map(e => e.dataset.state)"
        )
        return (
            float(robot.get_attribute("data-x")),
            float(robot.get_attribute("data-y")),
            current,
            robot.get_attribute("transform"),
        )

    x0, y0, q0, tf0 = state()
    sx, sy = doc["tracking"]["trajectory"][0][:2]
    assert abs(x0 - sx) < 1e-3 and abs(y0 - sy) < 1e-3
    states = doc["tracking"]["dfa_states"]
    assert q0 == [str(states[1])]  # the start cell is entered at t = 0
    # drag the slider to the end with the keyboard, as a user would
    slider.click()
    slider.send_keys("\ue010")  # End
    x1, y1, q1, tf1 = state()
    ex, ey = doc["tracking"]["trajectory"][-1][:2]
    assert abs(x1 - ex) < 1e-3 and abs(y1 - ey) < 1e-3
    assert tf1 != tf0
    assert q1 == [str(states[-1])] and q1 != q0
    assert int(q1[0]) in doc["dfa"]["accepting"]
    readout = browser.find_element(By.ID, "readout").text
    assert f"DFA state {states[-1]}" in readout
    # half way: a state between, and the legend row of its stage in bold
    _js(browser, f"window.ltlplanViewer.setFrame({n // 2})")
    _, _, qm, _ = state()
    assert len(qm) == 1
    active = _js(
        browser,
        "return [...document.querySelectorAll('.route-stage.active')].map(e => Number(e.dataset.dfaState))",
    )
    assert active == [int(qm[0])]
    # a click on a DFA state jumps to the first moment the robot is in it
    target = states[len(states) // 2]
    browser.find_element(By.CSS_SELECTOR, f"#dfa-state-{target} circle.outer").click()
    frame = _js(browser, "return window.ltlplanViewer.frame()")
    assert state()[2] == [str(target)]
    assert _js(browser, f"return window.ltlplanViewer.data.frames.state.indexOf({target})") == frame
    # play advances the frame
    _js(browser, "window.ltlplanViewer.setFrame(0)")
    browser.find_element(By.ID, "play").click()
    browser.implicitly_wait(0)
    import time

    time.sleep(0.6)
    browser.find_element(By.ID, "play").click()  # pause
    assert _js(browser, "return window.ltlplanViewer.frame()") > 0
    _js(browser, f"window.ltlplanViewer.setFrame({int(n * 0.55)})")
    _shot(browser, "paper_mid.png")


def test_toggles_hide_and_show_layers(browser, paper_page) -> None:
    page, _ = paper_page
    _open(browser, page)
    for layer in ("cells", "trees", "raw", "path", "trajectory", "route"):
        box = browser.find_element(By.ID, f"toggle-{layer}")
        group = browser.find_element(By.ID, f"layer-{layer}")
        assert box.is_selected() and group.is_displayed(), layer
        box.click()
        assert not box.is_selected() and not group.is_displayed(), layer
        box.click()
        assert group.is_displayed(), layer


def test_tooltip_names_cell_labels_and_clearance(browser, paper_page) -> None:
    page, _ = paper_page
    _open(browser, page)
    from ltlplan.map import Map

    m = Map.from_json(PAPER)
    d = m.decompose(merge=True)
    g1 = m.region("g1").rect
    cx, cy = (g1[0] + g1[2]) / 2, (g1[1] + g1[3]) / 2
    info = _js(browser, f"return window.ltlplanViewer.describe({cx}, {cy})")
    cell = int(d.locate_many(__import__("numpy").array([[cx, cy]]))[0])
    assert info["cell"] == cell
    assert f"cell {cell}" in info["text"] and "g1" in info["text"]
    # the distance to the nearest obstacle, against a slow oracle over every obstacle
    import math

    best = min(
        math.hypot(max(o.rect[0] - cx, 0, cx - o.rect[2]), max(o.rect[1] - cy, 0, cy - o.rect[3]))
        for o in m.obstacles
    )
    assert f": {best:.3f} m" in info["text"]
    # a real hover shows the tooltip
    from selenium.webdriver.common.action_chains import ActionChains

    ActionChains(browser).move_to_element(browser.find_element(By.ID, "cells")).perform()
    tip = browser.find_element(By.ID, "tooltip")
    assert tip.is_displayed() and "x " in tip.text


def test_tooltip_says_whether_the_robot_fits(browser, tmp_path) -> None:
    doc = json.loads(Path(PAPER).read_text())
    doc["robot_radius"] = 0.2
    mp, js, page = tmp_path / "robot.json", tmp_path / "r.json", tmp_path / "r.html"
    mp.write_text(json.dumps(doc))
    assert main(["plan", str(mp), "--ltl", "F g2", "--json", str(js), "--html", str(page)]) == 0
    assert _open(browser, page) == []
    from ltlplan.map import Map

    o = Map.from_json(str(mp)).obstacles[0].rect
    near = _js(browser, f"return window.ltlplanViewer.describe({o[2] + 0.1}, {(o[1] + o[3]) / 2}).text")
    assert "robot (radius 0.200 m) does not fit here" in near
    g2 = Map.from_json(str(mp)).region("g2").rect
    x, y = (g2[0] + g2[2]) / 2, (g2[1] + g2[3]) / 2
    text = _js(browser, f"return window.ltlplanViewer.describe({x}, {y}).text")
    assert "robot (radius 0.200 m) fits, " in text
    radius = float(browser.find_element(By.ID, "robot-disc").get_attribute("r"))
    assert radius == pytest.approx(0.2)  # the disc has the robot's radius


def _lattice_map(path: Path, n: int = 58) -> None:
    obstacles = [
        {"name": f"o{i}_{j}", "rect": [1.3 + i, 1.3 + j, 1.7 + i, 1.7 + j]}
        for i in range(n)
        for j in range(n)
    ]
    path.write_text(
        json.dumps(
            {
                "schema_version": 1,
                "name": "lattice",
                "workspace": {"rect": [0, 0, n + 1.0, n + 1.0]},
                "start": [0.5, 0.5],
                "regions": [
                    {"name": "a", "rect": [n - 0.2, 0.1, n + 0.9, 0.9]},
                    {"name": "b", "rect": [n - 0.2, n - 0.2, n + 0.9, n + 0.9]},
                ],
                "obstacles": obstacles,
            }
        )
    )


def test_ten_thousand_cells(browser, tmp_path) -> None:
    mp, js, page = tmp_path / "lattice.json", tmp_path / "r.json", tmp_path / "big.html"
    _lattice_map(mp)
    rc = main(["plan", str(mp), "--ltl", "F(a & F b)", "--no-merge", "--record_graph", "--json", str(js)])
    assert rc == 0
    assert main(["view", str(js), "--map", str(mp), "-o", str(page), "--max_tree_edges", "50"]) == 0
    doc = json.loads(js.read_text())
    errors = _open(browser, page)
    assert errors == [], errors
    from ltlplan.map import Map

    n_cells = Map.from_json(str(mp)).decompose(merge=False).num_cells
    assert n_cells > 10_000
    assert (
        _js(browser, "return document.getElementById('cells').getAttribute('d').split('M').length - 1")
        == n_cells
    )
    assert (
        _js(browser, "return document.querySelectorAll('#layer-ids text').length") == 0
    )  # no IDs at this size
    assert (
        _js(browser, "return document.querySelectorAll('svg#map *').length") < 500
    )  # one element per layer, not per cell
    shown = _js(browser, "return [...document.querySelectorAll('.tree')].map(e => Number(e.dataset.shown))")
    total = _js(browser, "return [...document.querySelectorAll('.tree')].map(e => Number(e.dataset.edges))")
    assert total == [len(g["edges"]) for g in doc["graphs"]]
    assert sum(shown) <= 50 + len(shown) and sum(shown) < sum(total)  # thinned
    # no driven trajectory: the planned path is animated, and the page says so
    assert "no driven trajectory" in browser.find_element(By.ID, "notes").text
    # the tooltip's cell lookup (a bucket grid) and nearest-obstacle distance against slow oracles
    import numpy as np

    m = Map.from_json(str(mp))
    rng = np.random.default_rng(7)
    pts = rng.uniform([0, 0], [m.workspace[2], m.workspace[3]], size=(300, 2))
    cells = [int(c) for c in m.decompose(merge=False).locate_many(pts)]
    got = _js(browser, f"return {pts.tolist()}.map(p => window.ltlplanViewer.cellAt(p[0], p[1]))")
    assert got == cells
    rects = np.array([o.rect for o in m.obstacles])
    for x, y in pts[:40]:
        dx = np.maximum.reduce([rects[:, 0] - x, np.zeros(len(rects)), x - rects[:, 2]])
        dy = np.maximum.reduce([rects[:, 1] - y, np.zeros(len(rects)), y - rects[:, 3]])
        text = _js(browser, f"return window.ltlplanViewer.describe({x}, {y}).text")
        assert f": {np.hypot(dx, dy).min():.3f} m" in text
    _js(browser, "window.ltlplanViewer.setFrame(1e9)")
    assert "DFA state" in browser.find_element(By.ID, "readout").text
    q = _js(
        browser,
        "return [...document.querySelectorAll('.dfa-state.current')].map(e => Number(e.dataset.state))",
    )
    assert q and q[0] in doc["dfa"]["accepting"]
    _shot(browser, "lattice_10k.png")


def test_demo_index_and_pages_open(browser, tmp_path) -> None:
    from ltlplan.demo import default_map_path, run_demo

    run_demo(
        default_map_path(),
        tmp_path,
        planners=["rrt"],
        high_levels=["dijkstra", "none"],
        trials=1,
        figures=False,
    )
    errors = []
    browser.get((tmp_path / "index.html").resolve().as_uri())
    links = browser.find_elements(By.CSS_SELECTOR, 'a[href^="viewer/"]')
    assert len(links) == 4
    hrefs = [a.get_attribute("href") for a in links]
    for href in hrefs:
        browser.get(href)
        browser.find_element(By.ID, "map")
        errors += [e for e in browser.get_log("browser") if e.get("level") in ("SEVERE", "WARNING")]
        status = browser.find_element(By.ID, "status").text
        if "unsupported_task" in status:
            # nothing to animate: the controls say so, and the page still draws the map and cells
            assert browser.find_element(By.ID, "readout").text == "nothing to animate"
            assert not browser.find_element(By.ID, "play").is_enabled()
            assert "no path" in browser.find_element(By.ID, "notes").text
        else:
            assert status.startswith("status: solved")
            assert browser.find_element(By.ID, "verification").text.startswith("verification passed")
        assert (
            _js(browser, "return document.getElementById('cells').getAttribute('d').split('M').length - 1")
            == 34
        )
    assert errors == [], errors


def test_polygon_regions_are_drawn_as_polygons(browser, tmp_path) -> None:
    """The floor plan's polygon regions are SVG polygons with their vertices, not bounding boxes."""
    page = tmp_path / "floorplan.html"
    floorplan = str(ROOT / "examples" / "floorplan" / "floorplan.json")
    assert main(["plan", floorplan, "--ltl", "F(lab & F(kitchen))", "--verify", "--html", str(page)]) == 0
    errors = _open(browser, page)
    assert errors == [], errors
    points = _js(
        browser,
        "return Array.from(document.querySelectorAll('g.region')).map("
        "g => [g.getAttribute('data-name'), g.querySelector('polygon') ? "
        "g.querySelector('polygon').getAttribute('points').split(' ').length : 0])",
    )
    assert dict(points) == {"home": 0, "lab": 6, "kitchen": 6, "dock": 0, "wet": 8}
    _shot(browser, "floorplan.png")
