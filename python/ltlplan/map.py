"""The map model: a validated workspace with regions, obstacles and a start.

The C++ core parses and validates the JSON and reads occupancy grids (one implementation for
Python, the CLI and the standalone executable); this module reads files, finds non-finite
numbers with the field that holds them, and gives Python-friendly views of the result.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

from . import _core

Rect = tuple[float, float, float, float]


class MapWarning(UserWarning):
    """A map is valid but probably not what its author meant (e.g. a region under obstacles)."""


@dataclass(frozen=True)
class RegionSpec:
    """A named region: its name is an LTL proposition.

    ``target`` (optional): the point a visit must reach, within ``target_tolerance`` (m);
    ``target_heading`` (optional, rad): the heading the robot must have there, within
    ``heading_tolerance`` (rad).
    """

    name: str
    rect: Rect
    description: str = ""
    aliases: tuple[str, ...] = field(default_factory=tuple)
    target: tuple[float, float] | None = None
    target_tolerance: float = 0.1
    target_heading: float | None = None
    heading_tolerance: float = 0.1
    #: What the region is for: "goal", "unsafe", "zone", "start" or free text; "" when not given.
    kind: str = ""
    #: A polygon region's vertices (counter-clockwise), else None; ``rect`` is then its
    #: bounding box.
    polygon: tuple[tuple[float, float], ...] | None = None
    #: The rectangles (disjoint interiors) whose union is the region: ``(rect,)`` for a
    #: rectangle region, the exact cover of a rectilinear polygon region, the outer cover (at the
    #: map's ``polygon_resolution``) of a polygon with slanted edges.
    pieces: tuple[Rect, ...] = ()


@dataclass(frozen=True)
class ObstacleSpec:
    """One obstacle rectangle. A polygon obstacle is the rectangles of its cover (exact for a
    rectilinear polygon, the outer cover at ``polygon_resolution`` for one with slanted edges),
    each with the polygon's name and its outline in ``polygon`` (see :attr:`Map.obstacle_outlines`)."""

    name: str
    rect: Rect
    polygon: tuple[tuple[float, float], ...] | None = None


@dataclass(frozen=True)
class ObstacleOutline:
    """A polygon obstacle as the map gives it: its name and counter-clockwise vertices."""

    name: str
    polygon: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class OneWaySpec:
    name: str
    rect: Rect
    direction: str


class Map:
    """A validated map. Build it with :meth:`from_json` or :meth:`from_dict`.

    Rectangles are ``(xmin, ymin, xmax, ymax)`` in metres; points ``(x, y)``.
    """

    def __init__(self, core: _core.Map, source: str | None = None) -> None:
        self._core = core
        self.source = source
        self._decompositions: dict[tuple[bool, float | None], _core.Decomposition] = {}
        for w in core.warnings:
            warnings.warn(w, MapWarning, stacklevel=3)

    # construction -------------------------------------------------------------------------
    @classmethod
    def from_dict(
        cls, data: dict[str, Any], source: str | None = None, base_dir: str | os.PathLike[str] | None = None
    ) -> Map:
        """Validate a map given as a dict with the JSON format's keys.

        ``base_dir``: the directory a relative ``"grid"`` path is read from (default: the
        current directory; :meth:`from_json` passes the map file's directory).

        Raises
        ------
        ValueError
            With the offending field and how to fix it.
        """
        if not isinstance(data, dict):
            raise ValueError("map: must be a JSON object (a dict), got " + type(data).__name__)
        return cls(_core.Map.from_dict(data, "" if base_dir is None else os.fspath(base_dir)), source)

    @classmethod
    def from_grid(
        cls,
        grid: Any,
        *,
        resolution: float,
        origin: tuple[float, ...] = (0.0, 0.0),
        start: tuple[float, float],
        regions: list[dict[str, Any]] | None = None,
        obstacles: list[dict[str, Any]] | None = None,
        robot_radius: float = 0.0,
        unknown_is_free: bool = False,
        frame_id: str = "map",
        name: str | None = None,
        occupied_thresh: float = 0.65,
        free_thresh: float = 0.196,
        **keys: Any,
    ) -> Map:
        """A map from an occupancy grid held in a numpy array, read by the same C++ code as a
        map file's ``"grid"``.

        ``grid``: a 2-D array, ``grid[row, col]`` with row 0 at the bottom (``y = origin[1]``),
        as in ``nav_msgs/OccupancyGrid`` (an image read top row first needs ``np.flipud``).
        A bool array marks occupied pixels True; an integer array holds occupancies in percent
        (0..100) or -1 for unknown, classified with ``occupied_thresh`` / ``free_thresh``.
        ``resolution``: metres per pixel; ``origin``: ``(x, y)`` or ``(x, y, yaw)`` of the
        lower-left corner, yaw 0. The workspace is the grid's extent; blocked pixels (occupied,
        and unknown unless ``unknown_is_free``) become obstacle rectangles. ``regions``,
        ``obstacles``, ``start`` and the other keys (``**keys``: ``one_way``, ``tasks``,
        ``description``) are those of the map format, in world coordinates.
        """
        import numpy as np

        a = np.asarray(grid)
        if a.dtype == np.bool_:
            values = np.where(a, 100, 0).astype(np.int32)
        elif np.issubdtype(a.dtype, np.integer):
            lo, hi = (int(a.min()), int(a.max())) if a.size else (0, 0)
            if lo < -1 or hi > 100:
                raise ValueError(f"grid: values must be -1 (unknown) or occupancies 0..100, got {lo}..{hi}")
            values = a.astype(np.int32)
        else:
            raise ValueError(f"grid: must be a bool or integer array, got dtype {a.dtype}")
        data: dict[str, Any] = {"schema_version": 1, "start": list(start), **keys}
        if regions is not None:
            data["regions"] = list(regions)
        if obstacles is not None:
            data["obstacles"] = list(obstacles)
        if robot_radius:
            data["robot_radius"] = robot_radius
        if unknown_is_free:
            data["unknown_is_free"] = True
        if frame_id != "map":
            data["frame_id"] = frame_id
        if name is not None:
            data["name"] = name
        try:
            org = [float(v) for v in origin]
        except (TypeError, ValueError):
            raise ValueError(f"origin: must be (x, y) or (x, y, yaw), got {origin!r}") from None
        return cls(
            _core.Map.from_grid(
                values, float(resolution), org, data, float(occupied_thresh), float(free_thresh)
            )
        )

    @classmethod
    def from_json(
        cls,
        path: str | os.PathLike[str],
        *,
        unknown_is_free: bool | None = None,
        polygon_resolution: float | None = None,
    ) -> Map:
        """Load and validate a map file. ``unknown_is_free``: for a grid map, overrides the
        file's ``"unknown_is_free"`` (unknown pixels free instead of obstacles).
        ``polygon_resolution`` (m): overrides the file's ``"polygon_resolution"``, how far the
        rectangle covers of polygons with slanted edges may stray from them."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as e:
            raise ValueError(f"cannot read map file '{p}': {e.strerror or e}") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise ValueError(f"{p}: invalid JSON at line {e.lineno}, column {e.colno} ({e.msg})") from None
        if unknown_is_free is not None and isinstance(data, dict):
            data["unknown_is_free"] = bool(unknown_is_free)
        if polygon_resolution is not None and isinstance(data, dict):
            data["polygon_resolution"] = polygon_resolution
        try:
            return cls.from_dict(data, source=str(p), base_dir=p.parent)
        except ValueError as e:
            raise ValueError(f"{p}: {e}") from None

    @classmethod
    def coerce(cls, obj: Map | dict[str, Any] | str | os.PathLike[str]) -> Map:
        """A Map from a Map, a dict, or a path."""
        if isinstance(obj, Map):
            return obj
        if isinstance(obj, dict):
            return cls.from_dict(obj)
        if isinstance(obj, (str, os.PathLike)):
            return cls.from_json(obj)
        raise TypeError(f"expected a Map, a dict or a path, got {type(obj).__name__}")

    def to_dict(self) -> dict[str, Any]:
        # json.loads is typed Any; the core writes a JSON object here.
        return cast("dict[str, Any]", json.loads(self._core.to_json_text()))

    def save(self, path: str | os.PathLike[str]) -> None:
        from ._io import write_text_atomic

        write_text_atomic(path, json.dumps(self.to_dict(), indent=1) + "\n")

    # views --------------------------------------------------------------------------------
    @property
    def core(self) -> _core.Map:
        return self._core

    @property
    def name(self) -> str:
        return self._core.name

    @property
    def workspace(self) -> Rect:
        return tuple(self._core.workspace)  # type: ignore[return-value]

    @property
    def start(self) -> tuple[float, float]:
        return tuple(self._core.start)  # type: ignore[return-value]

    @property
    def robot_radius(self) -> float:
        return self._core.robot_radius

    @property
    def regions(self) -> tuple[RegionSpec, ...]:
        return tuple(
            RegionSpec(
                r.name,
                tuple(r.rect),  # type: ignore[arg-type]
                r.description,
                tuple(r.aliases),
                r.target,
                float(r.target_tolerance),
                r.target_heading,
                float(r.heading_tolerance),
                r.kind,
                None if r.polygon is None else tuple(r.polygon),
                tuple(tuple(p) for p in r.pieces),  # type: ignore[misc]
            )
            for r in self._core.regions
        )

    @property
    def region_names(self) -> list[str]:
        return list(self._core.region_names())

    def region(self, name: str) -> RegionSpec:
        for r in self.regions:
            if r.name == name:
                return r
        raise KeyError(f"no region named '{name}' (regions: {', '.join(self.region_names)})")

    @property
    def obstacles(self) -> tuple[ObstacleSpec, ...]:
        """The obstacle rectangles (what collision checks use); a polygon obstacle's pieces
        carry its outline."""
        outlines = [o.polygon for o in self.obstacle_outlines]
        return tuple(
            ObstacleSpec(o.name, tuple(o.rect), None if o.outline < 0 else outlines[o.outline])  # type: ignore[arg-type]
            for o in self._core.obstacles
        )

    @property
    def obstacle_outlines(self) -> tuple[ObstacleOutline, ...]:
        """The polygon obstacles as the map gives them (vertices counter-clockwise)."""
        return tuple(
            ObstacleOutline(o.name, tuple(tuple(p) for p in o.vertices))  # type: ignore[misc]
            for o in self._core.obstacle_outlines
        )

    @property
    def one_way(self) -> tuple[OneWaySpec, ...]:
        return tuple(OneWaySpec(z.name, tuple(z.rect), z.direction) for z in self._core.one_way)  # type: ignore[arg-type]

    @property
    def tasks(self) -> dict[str, Any]:
        """Example tasks shipped with the map: ``{name: {"text": ..., "ltl": ...}}``."""
        # json.loads is typed Any; the core writes a JSON object here.
        return cast("dict[str, Any]", json.loads(self._core.tasks_json))

    @property
    def frame_id(self) -> str:
        """The frame of the map's coordinates (default "map"), written into exported paths."""
        return self._core.frame_id

    @property
    def warnings(self) -> list[str]:
        return list(self._core.warnings)

    # decomposition ------------------------------------------------------------------------
    def decompose(
        self,
        merge: bool = True,
        *,
        timeout_s: float | None = None,
        max_cells: int | None = None,
        progress: Callable[[float], object] | None = None,
        visit_depth: float | None = None,
    ) -> _core.Decomposition:
        """Rectangular cell decomposition of the free space (cached per ``merge`` and ``visit_depth``).

        ``merge=False`` gives the paper's grid (every edge of every rectangle cuts the whole
        map); ``merge=True`` merges neighbouring cells with equal labels. ``timeout_s``: raise
        ``TimeoutError`` (``_core.DeadlineExceeded``) when building takes longer. ``max_cells``
        (default 4,000,000; 0 = no limit): refuse a larger decomposition with a ``ValueError``
        that gives the cell count and the memory it would take. ``progress``: called with the
        share done (0 to 1) while building (not when the cached decomposition is returned).
        ``visit_depth``: how far (m) inside a region the robot's centre must get for the region
        to count as visited (``None``: the robot's radius); cells are split at the edges of the
        regions' visit areas (see docs/map_format.md, "Visiting a region").
        """
        merge = bool(merge)
        if max_cells is not None and (
            isinstance(max_cells, bool) or not isinstance(max_cells, int) or max_cells < 0
        ):
            raise ValueError(f"max_cells: must be an integer >= 0 (0 = no limit), got {max_cells!r}")
        if visit_depth is not None and (
            isinstance(visit_depth, bool)
            or not isinstance(visit_depth, (int, float))
            or not math.isfinite(visit_depth)
            or visit_depth < 0
        ):
            raise ValueError(
                "visit_depth: must be a finite number >= 0 (metres) or None for the robot's radius, "
                f"got {visit_depth!r}"
            )
        key = (merge, None if visit_depth is None else float(visit_depth))
        if key not in self._decompositions:
            self._decompositions[key] = _core.decompose(
                self._core,
                merge,
                0.0 if timeout_s is None else float(timeout_s),
                _core.DEFAULT_MAX_CELLS if max_cells is None else int(max_cells),
                progress,
                None if visit_depth is None else float(visit_depth),
            )
        return self._decompositions[key]

    def __repr__(self) -> str:
        return (
            f"Map(name={self.name!r}, workspace={self.workspace}, regions={self.region_names}, "
            f"obstacles={len(self.obstacles)})"
        )


def map_fingerprint(m: Any) -> str:
    """SHA-256 of a map's geometry (workspace, start, robot radius, regions, obstacles, one-way
    zones); names, notes and example tasks do not count."""
    geometry = {
        "workspace": list(m.workspace),
        "start": list(m.start),
        "robot_radius": m.robot_radius,
        "regions": [
            [r.name, list(r.rect)] + ([] if r.polygon is None else [[list(p) for p in r.polygon]])
            for r in m.regions
        ],
        "obstacles": [list(o.rect) for o in m.obstacles],
        "one_way": [[list(z.rect), z.direction] for z in m.one_way],
    }
    return hashlib.sha256(json.dumps(geometry, sort_keys=True).encode()).hexdigest()
