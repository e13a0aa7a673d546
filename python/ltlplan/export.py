"""Paths out: a plan's path, or the trajectory the tracker drove, as CSV, JSON or a ROS
``nav_msgs/Path`` message in YAML.

Formats (``format=``; by default from the file's suffix: ``.csv``, ``.json``, ``.yaml``/``.yml``):

``csv``
    A header row, then one row per pose: ``x,y,heading,s`` (metres, radians, arc length in
    metres from the start) and, where the plan was tracked, ``t`` (seconds).
``json``
    ``{"format": "ltlplan.path", "version": 1, "source": "path"|"trajectory", "frame_id",
    "map", "status", "formula", "poses": [{"x", "y", "heading", "s"[, "t"]}, ...]}``.
``nav_path``
    A ``nav_msgs/Path`` (ROS 2 field names) in YAML: ``header`` (``stamp``, ``frame_id``
    from the map's ``frame_id``) and ``poses``, each a ``geometry_msgs/PoseStamped`` with the
    position and the heading as an orientation quaternion about z. Poses with a time ``t``
    carry it as ``header.stamp`` (``stamp_s + t``; ``stamp_s`` defaults to 0), the others
    ``stamp_s``. The text is what ``ros2 topic pub /plan nav_msgs/msg/Path "$(cat plan.yaml)"``
    takes.

``source``: ``"path"`` (the planned path; the heading of a waypoint is the direction of the
segment leaving it, the last one keeps the previous) or ``"trajectory"`` (the poses the tracker
drove, with their times; needs a plan made with ``verify=True``).

Times ``t``: the trajectory's poses carry the simulation time. The planned path's points carry
the time the tracker reached them when the plan was made with ``verify=True`` and the tracker
reached the path's end (``TrackingReport.waypoint_times``; a point between two of the
tracker's waypoints, which are at most ``waypoint_spacing`` apart, gets the time interpolated
by arc length); otherwise the path has no ``t``.

``max_spacing`` (metres): waypoints at most this far apart along the path. The planned path's
corners are kept and longer segments are split evenly; the trajectory's samples are thinned
(a sample is kept when skipping it would leave a gap above ``max_spacing``). ``None``: every
point as it is.
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from ._io import write_text_atomic

FORMATS = ("csv", "json", "nav_path")
SOURCES = ("path", "trajectory")
_SUFFIXES = {".csv": "csv", ".json": "json", ".yaml": "nav_path", ".yml": "nav_path"}


def format_for(path: str | os.PathLike[str], format: str | None = None) -> str:
    """The export format: ``format`` if given (checked), else from the file's suffix."""
    if format is not None:
        if format not in FORMATS:
            raise ValueError(f"format: '{format}' is not one of {', '.join(FORMATS)}")
        return format
    suffix = Path(path).suffix.lower()
    if suffix not in _SUFFIXES:
        raise ValueError(
            f"format: cannot tell the format from the suffix '{suffix}' of {path}; give format= one of "
            f"{', '.join(FORMATS)} (or name the file .csv, .json, .yaml)"
        )
    return _SUFFIXES[suffix]


def _check_spacing(max_spacing: float | None) -> float | None:
    if max_spacing is None:
        return None
    if isinstance(max_spacing, bool) or not isinstance(max_spacing, (int, float)):
        raise ValueError(f"max_spacing: must be a number > 0 (metres) or None, got {max_spacing!r}")
    if not math.isfinite(max_spacing) or max_spacing <= 0:
        raise ValueError(f"max_spacing: must be a finite number > 0 (metres), got {max_spacing!r}")
    return float(max_spacing)


def _arc_length(xy: np.ndarray) -> np.ndarray:
    if len(xy) == 0:
        return np.zeros(0)
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])


def _segment_headings(xy: np.ndarray) -> np.ndarray:
    """Heading of the segment leaving each point; the last point (and any point whose next
    segment has no length) keeps the previous heading."""
    n = len(xy)
    h = np.zeros(n)
    last = 0.0
    for i in range(n):
        j = i + 1
        while j < n and np.allclose(xy[j], xy[i], rtol=0.0, atol=1e-12):
            j += 1
        if j < n:
            last = math.atan2(xy[j, 1] - xy[i, 1], xy[j, 0] - xy[i, 0])
        h[i] = last
    return h


def densify(path: np.ndarray, max_spacing: float) -> np.ndarray:
    """The polyline with its corners kept and every segment longer than ``max_spacing`` split
    into equal pieces no longer than it."""
    pts = [path[0]]
    for a, b in itertools.pairwise(path):
        n = max(1, math.ceil(float(np.linalg.norm(b - a)) / max_spacing - 1e-12))
        for k in range(1, n):
            pts.append(a + (b - a) * (k / n))
        pts.append(b)
    return np.array(pts, dtype=float)


def thin(s: np.ndarray, max_spacing: float) -> np.ndarray:
    """Indices of the samples kept: the first, the last, and each sample whose successor is
    more than ``max_spacing`` (arc length ``s``) past the last kept one."""
    keep = [0]
    n = len(s)
    for i in range(1, n - 1):
        if s[i + 1] - s[keep[-1]] > max_spacing:
            keep.append(i)
    if n > 1:
        keep.append(n - 1)
    return np.array(keep, dtype=int)


def poses(result: Any, source: str = "path", max_spacing: float | None = None) -> dict[str, np.ndarray]:
    """The poses to export: arrays ``x``, ``y``, ``heading``, ``s`` (and ``t`` for the
    trajectory)."""
    max_spacing = _check_spacing(max_spacing)
    if source not in SOURCES:
        raise ValueError(f"source: '{source}' is not one of {', '.join(SOURCES)}")
    if source == "path":
        if not result.solved:
            raise ValueError(f"source: the plan has no path (status {result.status.value}: {result.message})")
        xy = np.asarray(result.path, dtype=float)
        if max_spacing is not None and len(xy) >= 2:
            xy = densify(xy, max_spacing)
        s = _arc_length(xy)
        out = {"x": xy[:, 0], "y": xy[:, 1], "heading": _segment_headings(xy), "s": s}
        t = path_times(result.tracking, s)
        if t is not None:
            out["t"] = t
        return out
    tr = result.tracking
    if tr is None:
        raise ValueError(
            "source: 'trajectory' needs the driven trajectory: plan with verify=True (ltlplan plan --verify)"
        )
    traj = np.asarray(tr.trajectory, dtype=float)
    t = np.asarray(tr.times, dtype=float)
    s = _arc_length(traj[:, :2])
    if max_spacing is not None and len(traj) >= 2:
        keep = thin(s, max_spacing)
        traj, t, s = traj[keep], t[keep], s[keep]
    return {"x": traj[:, 0], "y": traj[:, 1], "heading": traj[:, 2], "s": s, "t": t}


def path_times(tracking: Any, s: np.ndarray) -> np.ndarray | None:
    """The times the tracker reached the points at arc lengths ``s`` along the planned path:
    its waypoints' times (``tracking.waypoint_times``) interpolated by arc length. None without
    a tracking report, or when the tracker did not reach every waypoint."""
    if tracking is None:
        return None
    wp = np.asarray(tracking.waypoints, dtype=float).reshape(-1, 2)
    wt = np.asarray(getattr(tracking, "waypoint_times", ()), dtype=float)
    if len(wp) == 0 or wt.shape != (len(wp),) or not np.all(np.isfinite(wt)):
        return None
    if len(wp) == 1:
        return np.full(len(s), wt[0])
    return np.asarray(np.interp(s, _arc_length(wp), wt), dtype=float)


def _stamp(t: float) -> dict[str, int]:
    ns = round(t * 1e9)
    return {"sec": int(ns // 1_000_000_000), "nanosec": int(ns % 1_000_000_000)}


def nav_path(p: dict[str, np.ndarray], frame_id: str, stamp_s: float = 0.0) -> dict[str, Any]:
    """A ``nav_msgs/Path`` message as a dict (ROS 2 field names)."""
    times = p.get("t")
    out = []
    for i in range(len(p["x"])):
        h = float(p["heading"][i])
        t = stamp_s + (float(times[i]) if times is not None else 0.0)
        out.append(
            {
                "header": {"stamp": _stamp(t), "frame_id": frame_id},
                "pose": {
                    "position": {"x": float(p["x"][i]), "y": float(p["y"][i]), "z": 0.0},
                    "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(h / 2), "w": math.cos(h / 2)},
                },
            }
        )
    return {"header": {"stamp": _stamp(stamp_s), "frame_id": frame_id}, "poses": out}


def export_text(
    result: Any,
    format: str,
    *,
    source: str = "path",
    max_spacing: float | None = None,
    stamp_s: float = 0.0,
) -> str:
    """The exported text of a plan (see the module docstring for the formats)."""
    if format not in FORMATS:
        raise ValueError(f"format: '{format}' is not one of {', '.join(FORMATS)}")
    if not (
        isinstance(stamp_s, (int, float))
        and not isinstance(stamp_s, bool)
        and math.isfinite(stamp_s)
        and stamp_s >= 0
    ):
        raise ValueError(f"stamp_s: must be a finite number >= 0 (seconds), got {stamp_s!r}")
    p = poses(result, source, max_spacing)
    columns = ["x", "y", "heading", "s"] + (["t"] if "t" in p else [])
    frame_id = result.map.frame_id
    if format == "csv":
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(columns)
        for i in range(len(p["x"])):
            w.writerow([repr(float(p[c][i])) for c in columns])
        return buf.getvalue()
    if format == "json":
        doc = {
            "format": "ltlplan.path",
            "version": 1,
            "source": source,
            "frame_id": frame_id,
            "map": result.map.name,
            "status": result.status.value,
            "formula": result.formula,
            "poses": [{c: float(p[c][i]) for c in columns} for i in range(len(p["x"]))],
        }
        return json.dumps(doc, indent=1) + "\n"
    import yaml  # type: ignore[import-untyped]

    return str(
        yaml.safe_dump(nav_path(p, frame_id, float(stamp_s)), sort_keys=False, default_flow_style=None)
    )


def export(
    result: Any,
    path: str | os.PathLike[str],
    format: str | None = None,
    *,
    source: str = "path",
    max_spacing: float | None = None,
    stamp_s: float = 0.0,
) -> Path:
    """Write a plan's path (``source="path"``) or its driven trajectory (``"trajectory"``,
    after ``verify=True``) to ``path`` as ``"csv"``, ``"json"`` or ``"nav_path"`` (a ROS
    ``nav_msgs/Path`` in YAML; the format defaults from the file's suffix, see the module
    docstring); returns the path written. Also ``PlanResult.export``.

    Raises ``ValueError`` naming the argument for a bad format, source or spacing, or when
    there is nothing to export (no path; no trajectory without ``verify=True``)."""
    fmt = format_for(path, format)
    text = export_text(result, fmt, source=source, max_spacing=max_spacing, stamp_s=stamp_s)
    write_text_atomic(path, text)
    return Path(path)


def read_csv(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read an exported CSV back: ``{column: array}``."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    data = np.array([[float(v) for v in r] for r in body], dtype=float).reshape(len(body), len(header))
    return {c: data[:, k] for k, c in enumerate(header)}
