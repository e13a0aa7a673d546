"""Exact distances from points and segments to axis-aligned rectangles (numpy, vectorised).

The planner's collision rule for a disc robot of radius ``r`` is: the robot's centre, swept
along a motion, stays at a Euclidean distance of at least ``r`` from every obstacle rectangle
(corners round, not the obstacle grown into a bigger rectangle) and at least ``r`` inside the
workspace. This module answers the same question for a driven trajectory without calling the
core: :func:`segment_rect_distance` is the exact segment-to-rectangle distance, and
:class:`RectDistance` finds, for every step of a polyline, the nearest obstacle and its
distance (a uniform-grid broad phase, then the exact test on the candidates).

Only numpy is imported, so the same code measures trajectories of any version of the planner.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "PolylineDistance",
    "RectDistance",
    "boundary_distance",
    "point_rect_distance",
    "segment_rect_distance",
]


def point_rect_distance(points: np.ndarray, rects: np.ndarray) -> np.ndarray:
    """Euclidean distance from each point to each closed rectangle, ``(M, N)`` (0 inside)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    r = np.asarray(rects, dtype=float).reshape(-1, 4)
    dx = np.maximum(np.maximum(r[None, :, 0] - p[:, None, 0], 0.0), p[:, None, 0] - r[None, :, 2])
    dy = np.maximum(np.maximum(r[None, :, 1] - p[:, None, 1], 0.0), p[:, None, 1] - r[None, :, 3])
    out: np.ndarray = np.hypot(dx, dy)
    return out


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from points ``p`` to segments ``[a, b]``, row by row (all ``(P, 2)``)."""
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    t = np.where(dd > 0.0, np.einsum("ij,ij->i", p - a, d) / np.where(dd > 0.0, dd, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    q = a + t[:, None] * d
    out: np.ndarray = np.hypot(p[:, 0] - q[:, 0], p[:, 1] - q[:, 1])
    return out


def segment_rect_distance(
    a: np.ndarray, b: np.ndarray, rects: np.ndarray, *, signed: bool = False
) -> np.ndarray:
    """Exact distance from segment ``[a[i], b[i]]`` to rectangle ``rects[i]``, row by row.

    Where the segment does not meet the closed rectangle (Liang-Barsky clipping), the smallest
    of the distances from the segment's two end points to the rectangle and from the
    rectangle's four corners to the segment (the distance between a segment and a convex
    polygon it does not meet is attained at a vertex of one of them). Where it meets it: 0,
    or with ``signed=True`` minus the deepest penetration, ``-max_t min(x - xmin, xmax - x,
    y - ymin, ymax - y)`` over the part inside (a maximum of four linear functions of ``t``,
    smallest at an end of that part or where two of them cross), so that a point robot
    inside an obstacle has a negative distance too.
    """
    a = np.asarray(a, dtype=float).reshape(-1, 2)
    b = np.asarray(b, dtype=float).reshape(-1, 2)
    r = np.asarray(rects, dtype=float).reshape(-1, 4)
    d = b - a
    t0 = np.zeros(len(a))
    t1 = np.ones(len(a))
    meets = np.ones(len(a), dtype=bool)
    for k in (0, 1):
        lo, hi, ak, dk = r[:, k], r[:, k + 2], a[:, k], d[:, k]
        flat = dk == 0.0
        meets &= ~flat | ((lo <= ak) & (ak <= hi))
        safe = np.where(flat, 1.0, dk)
        ta = (lo - ak) / safe
        tb = (hi - ak) / safe
        t0 = np.where(flat, t0, np.maximum(t0, np.minimum(ta, tb)))
        t1 = np.where(flat, t1, np.minimum(t1, np.maximum(ta, tb)))
    meets &= t0 <= t1
    ends = np.minimum(
        np.hypot(
            np.maximum(np.maximum(r[:, 0] - a[:, 0], 0.0), a[:, 0] - r[:, 2]),
            np.maximum(np.maximum(r[:, 1] - a[:, 1], 0.0), a[:, 1] - r[:, 3]),
        ),
        np.hypot(
            np.maximum(np.maximum(r[:, 0] - b[:, 0], 0.0), b[:, 0] - r[:, 2]),
            np.maximum(np.maximum(r[:, 1] - b[:, 1], 0.0), b[:, 1] - r[:, 3]),
        ),
    )
    corners = [r[:, [0, 1]], r[:, [2, 1]], r[:, [2, 3]], r[:, [0, 3]]]
    dist = ends
    for c in corners:
        dist = np.minimum(dist, _point_segment(c, a, b))
    if not signed or not np.any(meets):
        return np.where(meets, 0.0, dist)
    # inside: -depth(t) = max_i (c_i + s_i t) over t in [t0, t1]
    i = np.flatnonzero(meets)
    ai, di, ri = a[i], d[i], r[i]
    c = np.stack([ri[:, 0] - ai[:, 0], ai[:, 0] - ri[:, 2], ri[:, 1] - ai[:, 1], ai[:, 1] - ri[:, 3]], axis=1)
    sl = np.stack([-di[:, 0], di[:, 0], -di[:, 1], di[:, 1]], axis=1)
    lo, hi = np.maximum(t0[i], 0.0), np.minimum(t1[i], 1.0)
    cand = [lo, hi]
    for p in range(4):
        for q in range(p + 1, 4):
            ds = sl[:, p] - sl[:, q]
            tc = np.where(ds != 0.0, (c[:, q] - c[:, p]) / np.where(ds != 0.0, ds, 1.0), lo)
            cand.append(np.clip(tc, lo, hi))
    ts = np.stack(cand, axis=1)  # (P, 8)
    vals = np.max(c[:, None, :] + sl[:, None, :] * ts[:, :, None], axis=2)
    out = np.where(meets, 0.0, dist)
    out[i] = np.minimum(vals.min(axis=1), 0.0)
    return out


def boundary_distance(a: np.ndarray, b: np.ndarray, bounds: tuple[float, float, float, float]) -> np.ndarray:
    """Signed distance from each segment ``[a[i], b[i]]`` to the workspace boundary: the
    smallest over the segment of the distance to the nearest side, negative where the segment
    leaves the workspace (the minimum of a concave function of the position is at an end)."""
    x0, y0, x1, y1 = bounds

    def inside(p: np.ndarray) -> np.ndarray:
        side: np.ndarray = np.minimum.reduce([p[:, 0] - x0, x1 - p[:, 0], p[:, 1] - y0, y1 - p[:, 1]])
        return side

    out: np.ndarray = np.minimum(
        inside(np.asarray(a, float).reshape(-1, 2)), inside(np.asarray(b, float).reshape(-1, 2))
    )
    return out


@dataclass
class PolylineDistance:
    """Per step of a polyline: the nearest obstacle within the searched reach.

    Attributes
    ----------
    distance
        ``(M - 1,)`` (or ``(1,)`` for a single point) signed distance from each step to the
        nearest obstacle rectangle (negative: the step enters it, by that depth; ``inf`` where
        none lies within ``reach``).
    obstacle
        Index of that rectangle (-1 where none).
    reach
        The distance up to which obstacles were searched.
    """

    distance: np.ndarray
    obstacle: np.ndarray
    reach: float


class RectDistance:
    """Nearest-rectangle queries for polylines: a uniform grid over the rectangles (broad
    phase) and :func:`segment_rect_distance` (signed) on the candidates (exact).

    Parameters
    ----------
    rects
        ``(N, 4)`` rectangles ``[xmin, ymin, xmax, ymax]``.
    cell
        Grid cell size (m); default: about the median rectangle size, at least 0.25 m.
    """

    def __init__(self, rects: np.ndarray, cell: float | None = None) -> None:
        r = np.asarray(rects, dtype=float).reshape(-1, 4)
        if not np.all(np.isfinite(r)):
            raise ValueError("rects: contain NaN or infinity")
        if np.any(r[:, 0] > r[:, 2]) or np.any(r[:, 1] > r[:, 3]):
            raise ValueError("rects: need xmin <= xmax and ymin <= ymax")
        self.rects = r
        if len(r) == 0:
            self.cell = 1.0
            return
        size = float(np.median(np.maximum(r[:, 2] - r[:, 0], r[:, 3] - r[:, 1])))
        self.cell = float(cell) if cell is not None else max(0.25, size)
        if not (self.cell > 0.0 and math.isfinite(self.cell)):
            raise ValueError(f"cell: must be a finite number > 0, got {cell!r}")
        self.origin = r[:, :2].min(axis=0)
        c = self.cell
        lo = np.floor((r[:, :2] - self.origin) / c).astype(np.int64)
        hi = np.floor((r[:, 2:] - self.origin) / c).astype(np.int64)
        self.shape = (int(hi[:, 0].max()) + 1, int(hi[:, 1].max()) + 1)
        # every (grid cell, rectangle) pair the rectangle overlaps, sorted by cell (CSR)
        nx = hi[:, 0] - lo[:, 0] + 1
        ny = hi[:, 1] - lo[:, 1] + 1
        count = nx * ny
        owner = np.repeat(np.arange(len(r)), count)
        k = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
        gx = lo[owner, 0] + k % nx[owner]
        gy = lo[owner, 1] + k // nx[owner]
        key = gx * self.shape[1] + gy
        order = np.argsort(key, kind="stable")
        self._keys = key[order]
        self._owners = owner[order]

    def _candidates(self, boxes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(box index, rectangle index) pairs whose grid cells overlap; duplicates removed."""
        c = self.cell
        nx_g, ny_g = self.shape
        lo = np.floor((boxes[:, :2] - self.origin) / c).astype(np.int64)
        hi = np.floor((boxes[:, 2:] - self.origin) / c).astype(np.int64)
        lo = np.maximum(lo, 0)
        hi[:, 0] = np.minimum(hi[:, 0], nx_g - 1)
        hi[:, 1] = np.minimum(hi[:, 1], ny_g - 1)
        nx = np.maximum(hi[:, 0] - lo[:, 0] + 1, 0)
        ny = np.maximum(hi[:, 1] - lo[:, 1] + 1, 0)
        count = nx * ny
        box = np.repeat(np.arange(len(boxes)), count)
        k = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
        gx = lo[box, 0] + k % np.maximum(nx[box], 1)
        gy = lo[box, 1] + k // np.maximum(nx[box], 1)
        key = gx * ny_g + gy
        start = np.searchsorted(self._keys, key, side="left")
        stop = np.searchsorted(self._keys, key, side="right")
        n = stop - start
        pair_box = np.repeat(box, n)
        j = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
        pair_rect = self._owners[np.repeat(start, n) + j]
        if len(pair_box) == 0:
            return pair_box, pair_rect
        both = np.unique(pair_box * len(self.rects) + pair_rect)
        return both // len(self.rects), both % len(self.rects)

    def polyline(self, points: np.ndarray, reach: float, group: int = 32) -> PolylineDistance:
        """Nearest rectangle to each step ``points[i] -> points[i + 1]`` among those within
        ``reach`` (exact signed distances; ``inf`` / -1 where none is that close)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(p) == 0:
            raise ValueError("points: empty")
        a = p[:-1] if len(p) > 1 else p
        b = p[1:] if len(p) > 1 else p
        m = len(a)
        dist = np.full(m, np.inf)
        which = np.full(m, -1, dtype=np.int64)
        if len(self.rects) == 0:
            return PolylineDistance(dist, which, reach)
        # consecutive steps in groups: one broad-phase box per group
        g = np.arange(m) // group
        n_groups = int(g[-1]) + 1
        lo = np.minimum(a, b)
        hi = np.maximum(a, b)
        glo = np.full((n_groups, 2), np.inf)
        ghi = np.full((n_groups, 2), -np.inf)
        np.minimum.at(glo, g, lo)
        np.maximum.at(ghi, g, hi)
        boxes = np.hstack([glo - reach, ghi + reach])
        cg, cr = self._candidates(boxes)
        if len(cg) == 0:
            return PolylineDistance(dist, which, reach)
        # keep rectangles that really meet the group's box
        r = self.rects[cr]
        bx = boxes[cg]
        keep = (r[:, 0] <= bx[:, 2]) & (bx[:, 0] <= r[:, 2]) & (r[:, 1] <= bx[:, 3]) & (bx[:, 1] <= r[:, 3])
        cg, cr = cg[keep], cr[keep]
        # expand to (step, rectangle) pairs, a block of candidates at a time (bounded memory)
        block = max(1, 1_000_000 // group)
        for c0 in range(0, len(cg), block):
            bg, br = cg[c0 : c0 + block], cr[c0 : c0 + block]
            first = bg * group
            nn = np.minimum(first + group, m) - first
            step = np.repeat(first, nn) + (np.arange(int(nn.sum())) - np.repeat(np.cumsum(nn) - nn, nn))
            rect = np.repeat(br, nn)
            dd = segment_rect_distance(a[step], b[step], self.rects[rect], signed=True)
            # per step, the smallest distance (ties: the lowest rectangle index)
            order = np.lexsort((rect, dd, step))
            step, rect, dd = step[order], rect[order], dd[order]
            head = np.r_[True, step[1:] != step[:-1]]
            s, rr, d0 = step[head], rect[head], dd[head]
            better = (d0 < dist[s]) | ((d0 == dist[s]) & ((which[s] < 0) | (rr < which[s])))
            dist[s[better]] = d0[better]
            which[s[better]] = rr[better]
        far = dist > reach
        dist[far] = np.inf
        which[far] = -1
        return PolylineDistance(dist, which, reach)

    def nearest(self, points: np.ndarray, reach: float = 1.0) -> PolylineDistance:
        """As :meth:`polyline`, doubling ``reach`` until some step has an obstacle within it
        (or the reach covers every rectangle), so the smallest distance is always found."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        if len(self.rects) == 0:
            return self.polyline(p, reach)
        span = float(
            np.max(
                np.maximum(self.rects[:, 2:].max(axis=0), p.max(axis=0))
                - np.minimum(self.rects[:, :2].min(axis=0), p.min(axis=0))
            )
        )
        reach = max(float(reach), 1e-6)
        while True:
            res = self.polyline(p, reach)
            if np.any(res.obstacle >= 0) or reach > 2.0 * span:
                return res
            reach *= 2.0
