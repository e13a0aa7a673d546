"""Occupancy grid maps: the map_server reader, Map.from_grid, exact obstacles, planning with
every planner on generated office floors (rooms, corridors, noise pixels, unknown space)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import load_script
from PIL import Image

import ltlplan
from ltlplan.plotting import region_kind

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "grid" / "office.json"


GM = load_script(ROOT / "benchmarks" / "grid_maps.py")


def _blocked(image: np.ndarray, unknown_is_free: bool = False) -> np.ndarray:
    """Blocked pixels of a map_saver image (top row first), rows flipped to bottom-first."""
    b = (image == GM.OCCUPIED) | ((image == GM.UNKNOWN) & (not unknown_is_free))
    return np.flipud(b)


def _raster(m: ltlplan.Map, shape: tuple[int, int], res: float) -> np.ndarray:
    """Pixels whose centre lies inside some obstacle rectangle (row 0 at the bottom)."""
    out = np.zeros(shape, dtype=int)
    for o in m.obstacles:
        x0, y0, x1, y1 = o.rect
        c0, c1 = round(x0 / res), round(x1 / res)
        r0, r1 = round(y0 / res), round(y1 / res)
        assert math.isclose(c0 * res, x0, abs_tol=1e-9) and math.isclose(r1 * res, y1, abs_tol=1e-9)
        out[r0:r1, c0:c1] += 1
    return out


def test_example_grid_map_loads_and_matches_its_image() -> None:
    m = ltlplan.Map.from_json(EXAMPLE)
    image = np.array(Image.open(EXAMPLE.with_suffix(".pgm")))
    res = 0.05
    assert m.workspace == pytest.approx((0.0, 0.0, image.shape[1] * res, image.shape[0] * res))
    # The obstacles cover exactly the blocked pixels, each once.
    assert np.array_equal(_raster(m, image.shape, res), _blocked(image).astype(int))
    assert {r.name: r.kind for r in m.regions}["lab"] == "unsafe"
    assert m.frame_id == "map"


def test_example_regenerates_byte_for_byte(tmp_path: Path) -> None:
    image, keys = GM.office(320, 240, 0.05, room_m=3.6, seed=1)
    path = GM.write_grid_map(tmp_path, "office", image, keys, 0.05)
    for suffix in (".pgm", ".yaml", ".json"):
        assert (tmp_path / f"office{suffix}").read_bytes() == EXAMPLE.with_suffix(suffix).read_bytes(), suffix
    assert path.name == "office.json"


def test_from_grid_is_the_file_reader() -> None:
    image = np.array(Image.open(EXAMPLE.with_suffix(".pgm")))
    doc = json.loads(EXAMPLE.read_text())
    from_file = ltlplan.Map.from_json(EXAMPLE)
    occ = np.where(image == GM.OCCUPIED, 100, np.where(image == GM.FREE, 0, -1))
    keys = {k: v for k, v in doc.items() if k not in ("schema_version", "grid", "name")}
    from_array = ltlplan.Map.from_grid(
        np.flipud(occ), resolution=0.05, origin=(0.0, 0.0, 0.0), name="office", **keys
    )
    assert [o.rect for o in from_array.obstacles] == [o.rect for o in from_file.obstacles]
    assert from_array.regions == from_file.regions
    # A bool array: True occupied (no unknown pixels: fewer blocked pixels).
    as_bool = ltlplan.Map.from_grid(np.flipud(image == GM.OCCUPIED), resolution=0.05, **keys)
    assert np.array_equal(_raster(as_bool, image.shape, 0.05), np.flipud(image == GM.OCCUPIED).astype(int))
    free_unknown = ltlplan.Map.from_grid(np.flipud(occ), resolution=0.05, unknown_is_free=True, **keys)
    assert np.array_equal(_raster(free_unknown, image.shape, 0.05), _blocked(image, True).astype(int))


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"origin": (0.0, 0.0, 0.5)}, "origin[2]"),
        ({"resolution": 0.0}, "grid.resolution"),
        ({"occupied_thresh": 0.1}, "grid.free_thresh"),
        ({"frame_id": ""}, "frame_id"),
    ],
)
def test_from_grid_bad_arguments(kwargs, field) -> None:
    args = {"resolution": 0.1, "start": [0.5, 0.5], **kwargs}
    with pytest.raises(ValueError, match=field.replace("[", r"\[").replace("]", r"\]")):
        ltlplan.Map.from_grid(np.zeros((10, 10), dtype=bool), **args)


def test_from_grid_bad_arrays() -> None:
    with pytest.raises(ValueError, match="grid: values must be"):
        ltlplan.Map.from_grid(np.full((4, 4), 120), resolution=0.1, start=[0.2, 0.2])
    with pytest.raises(ValueError, match="grid: must be a bool or integer"):
        ltlplan.Map.from_grid(np.zeros((4, 4)), resolution=0.1, start=[0.2, 0.2])
    with pytest.raises(ValueError, match="2-D"):
        ltlplan.Map.from_grid(np.zeros(4, dtype=bool), resolution=0.1, start=[0.2, 0.2])
    with pytest.raises(ValueError, match="start"):
        ltlplan.Map.from_grid(np.ones((4, 4), dtype=bool), resolution=0.1, start=[0.2, 0.2])


def _write(tmp_path: Path, yaml_text: str, image: np.ndarray | None = None, regions=None) -> Path:
    if image is not None:
        Image.fromarray(image).save(tmp_path / "g.pgm")
    (tmp_path / "g.yaml").write_text(yaml_text)
    doc = {"schema_version": 1, "grid": "g.yaml", "start": [0.5, 0.5], "regions": regions or []}
    (tmp_path / "m.json").write_text(json.dumps(doc))
    return tmp_path / "m.json"


@pytest.mark.parametrize(
    ("yaml_text", "field"),
    [
        ("resolution: 0.1\norigin: [0, 0, 0]\n", "grid.image: is missing"),
        (
            "image: g.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.1\nfree_thresh: 0.3\n",
            "grid.free_thresh",
        ),
        ("image: g.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: -0.3\n", "grid.free_thresh"),
        ("image: g.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: binary\n", "grid.mode: is 'binary'"),
        ("image: g.pgm\nresolution: 0.1\norigin: [0, 0, 1.57]\n", r"grid.origin\[2\]"),
        ("image: g.pgm\nresolution: zero\norigin: [0, 0, 0]\n", "grid.resolution: must be a number"),
        ("image: g.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 2\n", "grid.negate"),
    ],
)
def test_bad_grid_files_name_the_field(tmp_path: Path, yaml_text: str, field: str) -> None:
    path = _write(tmp_path, yaml_text, np.full((10, 10), 254, dtype=np.uint8))
    with pytest.raises(ValueError, match=field):
        ltlplan.Map.from_json(path)


def test_a_missing_grid_image_is_an_io_error_naming_the_field(tmp_path: Path) -> None:
    # a file the map names that cannot be read is an I/O error (OSError), not bad input
    path = _write(
        tmp_path, "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", np.zeros((4, 4), np.uint8)
    )
    with pytest.raises(OSError, match=r"grid\.image: cannot read") as e:
        ltlplan.Map.from_json(path)
    assert not isinstance(e.value, ValueError) and "No such file" in str(e.value)


def test_grid_path_is_relative_to_the_map_file(tmp_path: Path, monkeypatch) -> None:
    sub = tmp_path / "maps"
    sub.mkdir()
    path = _write(
        sub, "image: g.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", np.full((10, 10), 254, dtype=np.uint8)
    )
    monkeypatch.chdir(tmp_path)
    m = ltlplan.Map.from_json(Path("maps") / path.name)
    assert m.workspace == pytest.approx((0.0, 0.0, 1.0, 1.0))
    # from_dict reads relative to base_dir.
    doc = json.loads(path.read_text())
    assert ltlplan.Map.from_dict(doc, base_dir=sub).workspace == m.workspace
    with pytest.raises(OSError, match="grid: cannot read"):
        ltlplan.Map.from_dict(doc)


def _disc_free_brute(blocked: np.ndarray, res: float, p: np.ndarray, radius: float) -> bool:
    """Brute-force Euclidean distance from p to the union of the blocked pixel squares > radius."""
    rows, cols = np.nonzero(blocked)
    x0, y0 = cols * res, rows * res
    dx = np.maximum(np.maximum(x0 - p[0], 0.0), p[0] - (x0 + res))
    dy = np.maximum(np.maximum(y0 - p[1], 0.0), p[1] - (y0 + res))
    return bool(np.all(np.hypot(dx, dy) > radius)) if len(rows) else True


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_collision_check_is_the_euclidean_inflation(seed: int) -> None:
    """The exact disc check against the merged rectangles is the grid inflated by a Euclidean
    distance transform (round corners), at pixel centres and at random points."""
    rng = np.random.default_rng(seed)
    blocked = rng.random((24, 30)) < 0.08
    blocked[10:14, 5:20] = True
    res, radius = 0.1, 0.17
    blocked[0:3, 0:3] = False
    m = ltlplan.Map.from_grid(blocked, resolution=res, start=[0.05, 0.05], robot_radius=0.0)
    dec = m.decompose()
    pts = np.concatenate(
        [
            np.stack(np.meshgrid((np.arange(30) + 0.5) * res, (np.arange(24) + 0.5) * res), axis=-1).reshape(
                -1, 2
            ),
            rng.uniform([0.0, 0.0], [3.0, 2.4], size=(400, 2)),
        ]
    )
    square_rejects = 0
    for p in pts:
        want = _disc_free_brute(blocked, res, p, radius)
        assert dec.segment_valid(tuple(p), tuple(p), radius) == want, p
        # Square inflation (the rectangle grown by the radius) rejects some of these: corners.
        in_square = any(
            o.rect[0] - radius <= p[0] <= o.rect[2] + radius
            and o.rect[1] - radius <= p[1] <= o.rect[3] + radius
            for o in m.obstacles
        )
        square_rejects += int(in_square and want)
    assert square_rejects > 0


def _office_map(width: int, height: int, seed: int, **over) -> ltlplan.Map:
    image, keys = GM.office(width, height, 0.05, room_m=3.6, seed=seed, **over)
    occ = np.where(image == GM.OCCUPIED, 100, np.where(image == GM.FREE, 0, -1))
    return ltlplan.Map.from_grid(np.flipud(occ), resolution=0.05, **keys), keys


@pytest.mark.parametrize("planner", ltlplan.PLANNERS)
@pytest.mark.parametrize(("size", "seed"), [((320, 240), 1), ((400, 300), 4)])
def test_office_floors_plan_and_verify_with_every_planner(planner: str, size, seed: int) -> None:
    m, keys = _office_map(*size, seed=seed, noise=5e-4)
    # noise pixels: single-pixel obstacles inside the rooms; unknown space: the outer band
    assert sum(1 for o in m.obstacles if abs((o.rect[2] - o.rect[0]) - 0.05) < 1e-9) > 5
    task = keys["tasks"]["patrol"]["ltl"]
    res = ltlplan.plan(m, task, planner=planner, seed=seed, verify=True)
    assert res.solved, res.message
    assert res.tracking is not None and res.tracking.passed, res.tracking.reason
    trace = res.label_trace()
    assert any("office_a" in letter for letter in trace) and any("office_b" in letter for letter in trace)
    assert not any("lab" in letter for letter in trace)
    assert "lab" not in set().union(*res.tracking.label_trace)
    # Every segment keeps the robot's disc clear of the blocked pixels (a second, independent check).
    d = res.decomposition
    assert d.first_collision(res.path, 0.0) is None


def test_region_kinds_read_from_a_dict_and_from_text() -> None:
    doc = json.loads((ROOT / "examples" / "paper.json").read_text())
    from_dict = ltlplan.Map.from_dict(doc)
    from_text = ltlplan.Map(ltlplan._core.Map.from_json_text(json.dumps(doc)))
    assert (
        [r.kind for r in from_dict.regions]
        == [r.kind for r in from_text.regions]
        == ["start", "goal", "goal", "goal", "goal", "unsafe"]
    )
    assert region_kind(from_dict.region("us")) == "unsafe"
    doc["regions"][1].pop("kind")
    assert region_kind(ltlplan.Map.from_dict(doc).region("g1")) == "goal"  # the documented default
    doc["regions"][1]["kind"] = "charging dock"  # free text
    assert ltlplan.Map.from_dict(doc).region("g1").kind == "charging dock"
    doc["regions"][1]["kind"] = ""
    with pytest.raises(ValueError, match=r"regions\[1\].kind"):
        ltlplan._core.Map.from_dict(doc)
    with pytest.raises(ValueError, match=r"regions\[1\].kind"):
        ltlplan._core.Map.from_json_text(json.dumps(doc))
    doc["regions"][1]["kind"] = "goal"
    doc["frame_id"] = "odom"
    assert ltlplan.Map.from_dict(doc).frame_id == "odom"
    assert ltlplan.Map.from_dict(ltlplan.Map.from_dict(doc).to_dict()).frame_id == "odom"


def test_plot_styles_regions_by_kind_not_name() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ltlplan.plotting import plot_map

    doc = json.loads((ROOT / "examples" / "paper.json").read_text())
    doc["regions"][1]["kind"] = "unsafe"  # g1 drawn as unsafe
    doc["regions"][5]["kind"] = "goal"  # 'us' (description "unsafe zone") drawn as a goal
    fig, ax = plt.subplots()
    plot_map(ax, ltlplan.Map.from_dict(doc))
    patches = {p.get_gid(): p for p in ax.patches}
    assert not patches["region:g1"].get_fill() and patches["region:g1"].get_linestyle() == "--"
    assert patches["region:us"].get_fill()
    plt.close(fig)


def test_ltlplan_run_reads_grid_maps(ltlplan_run, tmp_path: Path) -> None:
    import shutil
    import subprocess

    from ltlplan.cli import main

    for suffix in (".pgm", ".yaml", ".json"):
        shutil.copy(EXAMPLE.with_suffix(suffix), tmp_path / f"office{suffix}")
    m = ltlplan.Map.from_json(EXAMPLE)
    task = m.tasks["patrol"]["ltl"]
    assert main(["ltl2dfa", task, "--map", str(EXAMPLE), "--json", str(tmp_path / "task.dfa.json")]) == 0
    (tmp_path / "cfg.json").write_text(json.dumps({"map": "office.json", "dfa": "task.dfa.json", "seed": 2}))
    out = tmp_path / "result.json"
    exe = str(Path(ltlplan_run).resolve()) if "/" in ltlplan_run else ltlplan_run
    p = subprocess.run(
        [exe, str(tmp_path / "cfg.json"), "-o", str(out)],
        capture_output=True,
        text=True,
        cwd="/",
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    result = json.loads(out.read_text())
    assert result["status"] == "solved"
    path = np.array(result["path"])
    assert tuple(path[0]) == m.start
    assert m.decompose().first_collision(path, 0.0) is None


def test_cli_unknown_is_free(capsys) -> None:
    from ltlplan.cli import main

    task = "F office_a"
    assert main(["plan", str(EXAMPLE), "--ltl", task, "--seed", "1"]) == 0
    assert main(["plan", str(EXAMPLE), "--ltl", task, "--seed", "1", "--unknown_is_free"]) == 0
    strict = ltlplan.Map.from_json(EXAMPLE)
    opened = ltlplan.Map.from_json(EXAMPLE, unknown_is_free=True)
    assert len(opened.obstacles) < len(strict.obstacles)
    assert main(["plan", str(ROOT / "examples" / "paper.json"), "--ltl", "F g1", "--unknown_is_free"]) == 2
    assert "unknown_is_free: applies to grid maps only" in capsys.readouterr().err


def test_cli_decompose_lists_region_kinds(capsys) -> None:
    from ltlplan.cli import main

    assert main(["decompose", str(EXAMPLE)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "regions: office_a (goal), office_b (goal), lab (unsafe), corridor (zone), home (start)" in lines
