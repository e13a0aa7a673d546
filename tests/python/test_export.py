"""Paths out: CSV, JSON and nav_msgs/Path YAML of the planned path and the driven trajectory,
read back and compared."""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import ltlplan
from ltlplan.cli import main
from ltlplan.export import densify, path_times, read_csv, thin

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "examples" / "paper.json"
TASK = "F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)"


@pytest.fixture(scope="module")
def result():
    doc = json.loads(PAPER.read_text())
    doc["frame_id"] = "odom"
    res = ltlplan.plan(ltlplan.Map.from_dict(doc), TASK, planner="rrt", seed=3, verify=True)
    assert res.solved and res.tracking is not None
    return res


def _headings(xy: np.ndarray) -> np.ndarray:
    """Independent: direction to the next distinct point; the last keeps the previous."""
    out = []
    for i in range(len(xy)):
        nxt = [p for p in xy[i + 1 :] if np.hypot(*(p - xy[i])) > 1e-12]
        out.append(math.atan2(nxt[0][1] - xy[i][1], nxt[0][0] - xy[i][0]) if nxt else out[-1])
    return np.array(out)


def _arc(xy: np.ndarray) -> np.ndarray:
    s = [0.0]
    for a, b in itertools.pairwise(xy):
        s.append(s[-1] + math.dist(a, b))
    return np.array(s)


def test_csv_round_trip_path(result, tmp_path: Path) -> None:
    f = result.export(tmp_path / "p.csv")
    back = read_csv(f)
    assert list(back) == ["x", "y", "heading", "s", "t"]
    xy = np.asarray(result.path)
    np.testing.assert_array_equal(np.stack([back["x"], back["y"]], axis=1), xy)  # repr floats: exact
    np.testing.assert_allclose(back["heading"], _headings(xy), atol=1e-12)
    np.testing.assert_allclose(back["s"], _arc(xy), atol=1e-9)
    assert back["s"][-1] == pytest.approx(result.path_length)
    _check_path_times(result, xy, back["t"])


def _check_path_times(result, xy: np.ndarray, t: np.ndarray) -> None:
    """Times along the planned path after tracking: from 0 to the arrival, never decreasing, and
    at each time the driven robot is at that point of the path (within the cross-track error
    and one step's travel)."""
    tr = result.tracking
    assert tr.completed
    assert t[0] == 0.0 and t[-1] == pytest.approx(tr.duration_s, abs=1e-9)
    assert np.all(np.diff(t) >= 0.0)
    dt = tr.options.dt
    for p, ti in zip(xy, t, strict=True):
        k = round(ti / dt)
        assert tr.times[k] == pytest.approx(ti, abs=dt)
        near = min(
            np.linalg.norm(tr.trajectory[j, :2] - p) for j in range(max(0, k - 1), min(len(tr.times), k + 2))
        )
        assert (
            near <= tr.max_cross_track_error + max(tr.options.switch_radius, tr.options.goal_tolerance) + 0.01
        )


def test_path_times_are_the_trackers_waypoint_times(result) -> None:
    tr = result.tracking
    wt = np.asarray(tr.waypoint_times)
    assert wt.shape == (len(tr.waypoints),) and wt[0] == 0.0 and np.all(np.diff(wt) >= 0.0)
    assert wt[-1] == tr.duration_s  # the tracker stops on reaching the last waypoint
    # Every waypoint of the tracker is a point of the path: its own time comes back exactly.
    s = _arc(np.asarray(tr.waypoints))
    np.testing.assert_allclose(path_times(tr, s), wt, atol=1e-12)
    # Halfway along arc length between two waypoints: halfway between their times.
    mid = 0.5 * (s[3] + s[4])
    assert path_times(tr, np.array([mid]))[0] == pytest.approx(0.5 * (wt[3] + wt[4]))


def test_untracked_or_unfinished_paths_have_no_times(tmp_path: Path) -> None:
    plain = ltlplan.plan(PAPER, TASK, planner="rrt", seed=3)
    assert list(read_csv(plain.export(tmp_path / "plain.csv"))) == ["x", "y", "heading", "s"]
    # The tracker runs out of time half-way: it did not reach every point, so the path gets none.
    short = ltlplan.plan(PAPER, TASK, planner="rrt", seed=3, verify=True, tracking={"max_time_s": 5.0})
    assert short.tracking is not None and not short.tracking.completed
    assert np.isnan(short.tracking.waypoint_times[-1]) and short.tracking.waypoint_times[0] == 0.0
    assert list(read_csv(short.export(tmp_path / "short.csv"))) == ["x", "y", "heading", "s"]
    doc = json.loads(short.export(tmp_path / "short.json").read_text())
    assert "t" not in doc["poses"][0]
    # The trajectory it drove has its times all the same.
    assert list(read_csv(short.export(tmp_path / "drove.csv", source="trajectory")))[-1] == "t"


def test_csv_round_trip_trajectory(result, tmp_path: Path) -> None:
    f = result.export(tmp_path / "t.csv", source="trajectory")
    back = read_csv(f)
    assert list(back) == ["x", "y", "heading", "s", "t"]
    traj = np.asarray(result.tracking.trajectory)
    np.testing.assert_array_equal(np.stack([back["x"], back["y"], back["heading"]], axis=1), traj)
    np.testing.assert_array_equal(back["t"], np.asarray(result.tracking.times))
    assert back["s"][-1] == pytest.approx(result.tracking.distance_travelled, rel=1e-6)


def test_json_round_trip(result, tmp_path: Path) -> None:
    for source in ("path", "trajectory"):
        doc = json.loads(result.export(tmp_path / f"{source}.json", source=source).read_text())
        assert doc["format"] == "ltlplan.path" and doc["source"] == source
        assert doc["frame_id"] == "odom" and doc["status"] == "solved"
        xy = np.array([[p["x"], p["y"]] for p in doc["poses"]])
        want = np.asarray(result.path if source == "path" else result.tracking.trajectory[:, :2])
        np.testing.assert_array_equal(xy, want)
        t = np.array([p["t"] for p in doc["poses"]])
        if source == "path":
            _check_path_times(result, xy, t)
        else:
            np.testing.assert_array_equal(t, np.asarray(result.tracking.times))


def _yaw(q: dict) -> float:
    return 2.0 * math.atan2(q["z"], q["w"])


def test_nav_path_yaml_field_by_field(result, tmp_path: Path) -> None:
    msg = yaml.safe_load(result.export(tmp_path / "p.yaml").read_text())
    assert set(msg) == {"header", "poses"}
    assert msg["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "odom"}
    xy = np.asarray(result.path)
    assert len(msg["poses"]) == len(xy)
    headings = _headings(xy)
    times = read_csv(result.export(tmp_path / "p.csv"))["t"]
    for k, ps in enumerate(msg["poses"]):
        assert set(ps) == {"header", "pose"}
        assert ps["header"]["frame_id"] == "odom"
        stamp = ps["header"]["stamp"]
        assert stamp["sec"] + 1e-9 * stamp["nanosec"] == pytest.approx(times[k], abs=1e-9)
        assert set(ps["pose"]) == {"position", "orientation"}
        pos, q = ps["pose"]["position"], ps["pose"]["orientation"]
        assert (pos["x"], pos["y"], pos["z"]) == (xy[k, 0], xy[k, 1], 0.0)
        assert q["x"] == 0.0 and q["y"] == 0.0
        assert math.hypot(q["z"], q["w"]) == pytest.approx(1.0)
        assert math.remainder(_yaw(q) - headings[k], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


def test_nav_path_trajectory_stamps(result, tmp_path: Path) -> None:
    msg = yaml.safe_load(
        result.export(tmp_path / "t.yml", source="trajectory", max_spacing=0.25, stamp_s=100.5).read_text()
    )
    times = [p["header"]["stamp"]["sec"] + 1e-9 * p["header"]["stamp"]["nanosec"] for p in msg["poses"]]
    assert msg["header"]["stamp"] == {"sec": 100, "nanosec": 500000000}
    assert times[0] == pytest.approx(100.5 + result.tracking.times[0])
    assert times[-1] == pytest.approx(100.5 + result.tracking.times[-1], abs=1e-6)
    assert all(b > a for a, b in itertools.pairwise(times))
    for p in msg["poses"]:
        assert 0 <= p["header"]["stamp"]["nanosec"] < 1_000_000_000
    xy = np.array([[p["pose"]["position"]["x"], p["pose"]["position"]["y"]] for p in msg["poses"]])
    traj = np.asarray(result.tracking.trajectory)
    # Thinned: kept samples are trajectory samples, the first and last among them.
    assert np.array_equal(xy[0], traj[0, :2]) and np.array_equal(xy[-1], traj[-1, :2])
    assert len(xy) < len(traj)
    steps = np.linalg.norm(np.diff(traj[:, :2], axis=0), axis=1)
    assert np.all(np.linalg.norm(np.diff(xy, axis=0), axis=1) <= 0.25 + 1e-9 + steps.max())


def test_max_spacing_on_the_path(result, tmp_path: Path) -> None:
    back = read_csv(result.export(tmp_path / "p.csv", max_spacing=0.3))
    xy = np.stack([back["x"], back["y"]], axis=1)
    gaps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    assert gaps.max() <= 0.3 + 1e-12
    # The corners are kept, in order, and every new point lies on the original path.
    path = np.asarray(result.path)
    idx = [int(np.argmin(np.linalg.norm(xy - c, axis=1))) for c in path]
    assert idx == sorted(idx)
    assert all(np.linalg.norm(xy[i] - c) < 1e-12 for i, c in zip(idx, path, strict=True))
    assert back["s"][-1] == pytest.approx(result.path_length)
    # The corners keep their times; the points between them get times in between.
    corners = read_csv(result.export(tmp_path / "corners.csv"))["t"]
    np.testing.assert_allclose(back["t"][idx], corners, atol=1e-9)
    assert np.all(np.diff(back["t"]) >= 0.0)


def test_densify_and_thin_oracles() -> None:
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.25]])
    d = densify(pts, 0.3)
    assert len(d) == 1 + 4 + 1  # ceil(1 / 0.3) = 4 pieces, then one
    np.testing.assert_allclose(d[2], [0.5, 0.0])
    s = np.array([0.0, 0.1, 0.2, 0.35, 0.4, 0.9, 1.0])
    # brute force: the greedy rule, written out
    assert thin(s, 0.3).tolist() == [0, 2, 4, 5, 6]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"format": "kml"}, "format: 'kml'"),
        ({"source": "plan"}, "source: 'plan'"),
        ({"max_spacing": 0.0}, "max_spacing"),
        ({"max_spacing": float("nan")}, "max_spacing"),
        ({"stamp_s": -1.0}, "stamp_s"),
    ],
)
def test_bad_arguments(result, tmp_path: Path, kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        result.export(tmp_path / "x.csv", **kwargs)


def test_suffix_decides_the_format(result, tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="format: cannot tell"):
        result.export(tmp_path / "x.txt")
    text = result.export(tmp_path / "x.txt", "nav_path").read_text()
    assert yaml.safe_load(text)["header"]["frame_id"] == "odom"


def test_trajectory_needs_tracking(tmp_path: Path) -> None:
    res = ltlplan.plan(PAPER, TASK, planner="prm", seed=1)
    with pytest.raises(ValueError, match="verify=True"):
        res.export(tmp_path / "t.csv", source="trajectory")


def _plan_paper(*args: str) -> int:
    """``ltlplan plan`` of the paper's task on its map, with more arguments; the exit status."""
    return main(["plan", str(PAPER), "--ltl", TASK, *args])


def test_cli_export(tmp_path: Path, capsys) -> None:
    out = tmp_path / "plan.yaml"
    assert _plan_paper("--seed", "2", "--export", str(out), "--max_spacing", "0.5") == 0
    msg = yaml.safe_load(out.read_text())
    assert msg["header"]["frame_id"] == "map" and len(msg["poses"]) >= 2
    gaps = [
        math.dist(
            (a["pose"]["position"]["x"], a["pose"]["position"]["y"]),
            (b["pose"]["position"]["x"], b["pose"]["position"]["y"]),
        )
        for a, b in itertools.pairwise(msg["poses"])
    ]
    assert max(gaps) <= 0.5 + 1e-12
    csv_out = tmp_path / "traj.txt"
    assert (
        _plan_paper(
            "--verify", "--export", str(csv_out), "--export_format", "csv", "--export_source", "trajectory"
        )
        == 0
    )
    assert list(read_csv(csv_out)) == ["x", "y", "heading", "s", "t"]
    # The planned path after --verify: the time the tracker reached each point.
    tracked = tmp_path / "tracked.csv"
    assert _plan_paper("--seed", "2", "--verify", "--export", str(tracked)) == 0
    back = read_csv(tracked)
    assert list(back) == ["x", "y", "heading", "s", "t"]
    assert back["t"][0] == 0.0 and back["t"][-1] > 0.0 and np.all(np.diff(back["t"]) >= 0.0)
    assert _plan_paper("--export", str(tmp_path / "t.csv"), "--export_source", "trajectory") == 2
    assert "verify=True" in capsys.readouterr().err
