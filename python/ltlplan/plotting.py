"""Figures in the style of the paper.

Every function draws on a given matplotlib :class:`~matplotlib.axes.Axes` and returns it;
nothing here calls ``plt.show()`` or touches pyplot's global state, so the functions work
headless (Agg) and inside any figure layout::

    from matplotlib.figure import Figure
    from ltlplan import plotting

    fig = Figure(figsize=(6, 6))
    ax = fig.subplots()
    plotting.plot_plan(ax, result, trees=True)
    fig.savefig("plan.png", dpi=120)

Artists carry a ``gid`` naming what they show (``"obstacle:o1"``, ``"region:g1"``,
``"cell:3"``, ``"graph-edge:3-4"``, ``"route:0:3"``, ``"route-line:0"``, ``"tree:1"``,
``"stage-path:2"``, ``"planned-path"``, ``"driven-trajectory"``, ``"dfa-state:2"``...), so
tests and scripts can find them with ``artist.get_gid()``.

Colours follow the paper: obstacles black, goal regions blue, unsafe regions outlined in red,
the start red (a region's style comes from its ``kind``, see :func:`region_kind`); the planned
path is red and the driven trajectory green (dashed). Route stages use :data:`STAGE_COLORS`,
one colour per stage, chosen to differ from those.
"""

from __future__ import annotations

import io
import math
import re
import shutil
import subprocess
import textwrap
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .ltl.export import dot_node, dot_string
from .map import Map

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from . import _core
    from .ltl import Dfa as LtlDfa
    from .plan import PlanResult

STAGE_COLORS = (
    "tab:orange",
    "tab:purple",
    "tab:cyan",
    "tab:olive",
    "tab:brown",
    "tab:pink",
    "gold",
    "slategray",
)
"""One colour per route stage (stage ``k`` uses ``STAGE_COLORS[k % len(STAGE_COLORS)]``)."""

PATH_COLOR = "tab:red"
TRAJECTORY_COLOR = "tab:green"
GOAL_COLOR = "tab:blue"
UNSAFE_COLOR = "red"


def stage_color(k: int) -> str:
    """The colour of route stage ``k``."""
    return STAGE_COLORS[k % len(STAGE_COLORS)]


def _rect_patch(rect: Sequence[float], **kw: Any) -> Any:
    from matplotlib.patches import Rectangle

    x0, y0, x1, y1 = rect
    return Rectangle((x0, y0), x1 - x0, y1 - y0, **kw)


def _polygon_patch(vertices: Sequence[Sequence[float]], **kw: Any) -> Any:
    from matplotlib.patches import Polygon

    return Polygon([tuple(v) for v in vertices], closed=True, **kw)


#: The kind a region without one is drawn as.
DEFAULT_REGION_KIND = "goal"

#: How each kind is drawn: "goal" filled blue, "unsafe" outlined red (dashed), "start" filled
#: light red, "zone" outlined grey (dotted); any other kind (free text) as a goal.
REGION_STYLES: dict[str, dict[str, Any]] = {
    "goal": {"facecolor": GOAL_COLOR, "alpha": 0.35, "edgecolor": GOAL_COLOR, "label_color": "navy"},
    "unsafe": {
        "fill": False,
        "edgecolor": UNSAFE_COLOR,
        "linewidth": 2.0,
        "linestyle": "--",
        "label_color": "darkred",
    },
    "start": {"facecolor": "red", "alpha": 0.25, "edgecolor": "red", "label_color": "navy"},
    "zone": {
        "fill": False, "edgecolor": "dimgray", "linewidth": 1.2, "linestyle": ":", "label_color": "dimgray"
    },
}


def region_kind(region: Any) -> str:
    """The kind a region is drawn as: its ``kind`` from the map, or
    :data:`DEFAULT_REGION_KIND` ("goal") when it has none. Names and descriptions play no part."""
    return getattr(region, "kind", "") or DEFAULT_REGION_KIND


def is_unsafe(region: Any) -> bool:
    """Whether a region is drawn as unsafe (red outline): its kind is ``"unsafe"``."""
    return region_kind(region) == "unsafe"


def _region_style(region: Any) -> dict[str, Any]:
    return REGION_STYLES.get(region_kind(region), REGION_STYLES["goal"])


# ---------------------------------------------------------------------------------------------
# map, cells, graph


def plot_map(ax: Axes, m: Map, *, labels: bool = True, title: str | None = None) -> Axes:
    """The map as in the paper.

    Obstacles are filled black; regions are drawn by kind (:data:`REGION_STYLES`; no kind:
    :data:`DEFAULT_REGION_KIND`): goals blue, unsafe regions red-outlined (dashed), the start
    region light red, zones grey-outlined (dotted); the start point is a red dot; one-way
    zones are hatched green.

    Parameters
    ----------
    ax
        Axes to draw on.
    m
        The map.
    labels
        Write region names at their centres.
    title
        Axes title (none by default).

    Returns
    -------
    Axes
    """
    x0, y0, x1, y1 = m.workspace
    ax.add_patch(_rect_patch(m.workspace, fill=False, edgecolor="black", linewidth=1.5, gid="workspace"))
    for o in m.obstacles:
        if o.polygon is None:  # a polygon obstacle is drawn once, as its outline (below)
            ax.add_patch(_rect_patch(o.rect, facecolor="black", edgecolor="black", gid=f"obstacle:{o.name}"))
    for outline in m.obstacle_outlines:
        ax.add_patch(
            _polygon_patch(
                outline.polygon, facecolor="black", edgecolor="black", gid=f"obstacle:{outline.name}"
            )
        )
    for r in m.regions:
        style = dict(_region_style(r))
        label_color = style.pop("label_color")
        if r.polygon is None:
            ax.add_patch(_rect_patch(r.rect, gid=f"region:{r.name}", **style))
        else:
            ax.add_patch(_polygon_patch(r.polygon, gid=f"region:{r.name}", **style))
        if labels:
            # the label sits in the region's largest rectangle (a polygon's bounding box may
            # hold none of it at its centre)
            box = max(r.pieces or (r.rect,), key=lambda p: (p[2] - p[0]) * (p[3] - p[1]))
            cx, cy = (box[0] + box[2]) / 2, (box[1] + box[3]) / 2
            if box[0] <= m.start[0] <= box[2] and box[1] <= m.start[1] <= box[3]:
                cy = box[3] - 0.2 * (box[3] - box[1])  # above the start marker
            ax.text(
                cx,
                cy,
                r.name,
                ha="center",
                va="center",
                fontsize=9,
                color=label_color,
                gid=f"region-label:{r.name}",
            )
    for z in m.one_way:
        ax.add_patch(
            _rect_patch(
                z.rect, fill=False, edgecolor="tab:green", hatch="//", linewidth=0.8, gid=f"one_way:{z.name}"
            )
        )
    sx, sy = m.start
    ax.plot([sx], [sy], marker="o", color="red", markersize=8, linestyle="none", gid="start")
    pad = 0.01 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if title is not None:
        ax.set_title(title)
    return ax


def plot_decomposition(
    ax: Axes,
    decomposition: _core.Decomposition,
    *,
    ids: bool = True,
    labels: bool = False,
    fontsize: float = 6,
) -> Axes:
    """Cell outlines with their IDs (draw it on top of :func:`plot_map`).

    Each cell is a :class:`~matplotlib.patches.Rectangle` with gid ``"cell:<id>"``; each ID a
    text with gid ``"cell-id:<id>"``. With ``labels=True`` a labelled cell's ID is followed by
    its label, e.g. ``"4 {g1}"`` (draw the map with ``labels=False`` then).
    """
    for c in decomposition.cells:
        ax.add_patch(_rect_patch(c.rect, fill=False, edgecolor="0.55", linewidth=0.6, gid=f"cell:{c.id}"))
        if ids:
            cx, cy = c.center
            x0, y0, x1, y1 = c.rect
            sx, sy = decomposition.map.start
            if x0 <= sx <= x1 and y0 <= sy <= y1 and abs(sy - cy) < 0.2 * (y1 - y0):
                cy = y1 - 0.25 * (y1 - y0)  # keep the ID clear of the start marker
            text = str(c.id)
            names = decomposition.label_names(c.id) if labels else []
            if names:
                text += "\n{" + ",".join(names) + "}"
            ax.text(
                cx,
                cy,
                text,
                ha="center",
                va="center",
                fontsize=fontsize,
                color="0.25",
                gid=f"cell-id:{c.id}",
            )
    return ax


def _shorten(points: np.ndarray, amount: float) -> np.ndarray:
    """Move a polyline's two ends inwards by ``amount`` (at most a third of the end pieces)."""
    p = np.array(points, dtype=float)
    for end, nxt in ((0, 1), (-1, -2)):
        d = p[nxt] - p[end]
        n = float(np.hypot(*d))
        if n > 0:
            p[end] = p[end] + d / n * min(amount, n / 3)
    return p


def plot_graph(
    ax: Axes,
    decomposition: _core.Decomposition,
    *,
    arrows: bool = True,
    ids: bool = False,
    fontsize: float = 6,
    color: str = "tab:gray",
) -> Axes:
    """The directed cell graph: one node per cell (at its centre), one edge per adjacency,
    drawn from centre to centre through the shared portal's midpoint.

    Parameters
    ----------
    arrows
        Draw arrowheads: both ends for cells that can be crossed both ways (gid
        ``"graph-edge:<a>-<b>"`` with ``a < b``), one end for one-way adjacencies (gid
        ``"graph-edge:<a>-><b>"``). ``False`` draws plain lines (a LineCollection with gid
        ``"graph-edges"``).
    ids
        Write each node's cell ID next to it.

    Returns
    -------
    Axes
    """
    from matplotlib.collections import LineCollection
    from matplotlib.patches import FancyArrowPatch
    from matplotlib.path import Path as MplPath

    d = decomposition
    x0, y0, x1, y1 = d.map.workspace
    shrink = 0.012 * max(x1 - x0, y1 - y0)
    plain = []
    for e in d.edges:
        both = d.has_edge(e.target, e.source)
        if both and e.source > e.target:
            continue  # drawn with its reverse
        pts = np.array([d.cell(e.source).center, e.midpoint, d.cell(e.target).center], dtype=float)
        if not arrows:
            plain.append(pts)
            continue
        pts = _shorten(pts, shrink)
        path = MplPath(pts, [MplPath.MOVETO, MplPath.LINETO, MplPath.LINETO])
        sep = "-" if both else "->"
        ax.add_patch(
            FancyArrowPatch(
                path=path,
                arrowstyle="<|-|>" if both else "-|>",
                mutation_scale=6,
                color=color,
                linewidth=0.6,
                gid=f"graph-edge:{e.source}{sep}{e.target}",
            )
        )
    if plain:
        ax.add_collection(LineCollection(plain, colors=color, linewidths=0.6, gid="graph-edges"))
    centers = np.array([c.center for c in d.cells], dtype=float).reshape(-1, 2)
    if len(centers):
        ax.plot(
            centers[:, 0],
            centers[:, 1],
            "o",
            color="0.25",
            markersize=2.5,
            linestyle="none",
            gid="graph-nodes",
        )
    if ids:
        for c in d.cells:
            cx, cy = c.center
            ax.annotate(
                str(c.id),
                (cx, cy),
                textcoords="offset points",
                xytext=(2, 2),
                fontsize=fontsize,
                color="0.2",
                gid=f"node-id:{c.id}",
            )
    return ax


# ---------------------------------------------------------------------------------------------
# DFA


def _as_ltl_dfa(dfa: Any) -> LtlDfa:
    from . import _core
    from .ltl import Dfa

    if isinstance(dfa, Dfa):
        return dfa
    if isinstance(dfa, _core.Dfa):
        return Dfa.from_core(dfa)
    if isinstance(dfa, dict):
        return Dfa.from_dict(dfa)
    raise TypeError(
        f"dfa must be an ltlplan.ltl.Dfa, an ltlplan._core.Dfa or a DFA dict, got {type(dfa).__name__}"
    )


_DOT_NODE = re.compile(r'^\s*(\d+) \[label="((?:[^"\\]|\\.)*)"(.*)\];$')
_DOT_EDGE = re.compile(r'^\s*(\d+) -> (\d+) \[label="((?:[^"\\]|\\.)*)"\];$')


def _dot_unescape(s: str) -> str:
    return s.replace("\\n", "\n").replace('\\"', '"').replace("\\\\", "\\")


def dfa_edge_labels(dfa: Any) -> dict[tuple[int, int], str]:
    """Label of each DFA edge ``(source, target)``: the letters as in
    :meth:`ltlplan.ltl.Dfa.to_dot` (``{g1}``, ``else`` for a state's largest group), ``any``
    when a state has a single successor for every letter."""
    d = _as_ltl_dfa(dfa)
    out: dict[tuple[int, int], str] = {}
    for line in d.to_dot().splitlines():
        mt = _DOT_EDGE.match(line)
        if mt:
            out[(int(mt.group(1)), int(mt.group(2)))] = _dot_unescape(mt.group(3))
    for q in range(d.num_states):
        targets = set(d.transitions[q])
        if len(targets) == 1:
            out[(q, targets.pop())] = "any"
    return out


def dfa_figure_dot(dfa: Any) -> str:
    """Graphviz text for a DFA figure: small numbered states (accepting: double circles, the
    trap grey and labelled "trap"), edges labelled by :func:`dfa_edge_labels`. (The states'
    residual tasks are listed under the figure by :func:`plot_dfa`.)"""
    d = _as_ltl_dfa(dfa)
    lines = [
        "digraph dfa {",
        "  rankdir=LR; forcelabels=true; nodesep=0.4; ranksep=0.6;",
        '  node [shape=circle, fixedsize=true, width=0.45, fontname="Helvetica", fontsize=14];',
        '  edge [fontname="Helvetica", fontsize=11, fontcolor="#1f4e99"];',
        '  __start [shape=point, width=0.06, label=""];',
        f"  __start -> {d.initial};",
    ]
    for q in range(d.num_states):
        lines.append(dot_node(d, q, str(q), *(['xlabel="trap"'] if q == d.trap else [])))
    for (p, q), label in sorted(dfa_edge_labels(d).items()):
        text = "\n".join(textwrap.wrap(label, 24))
        lines.append(f"  {p} -> {q} [label={dot_string(text)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def render_dot(dot: str, *, fmt: str = "png", dpi: int = 110, timeout_s: float = 20.0) -> bytes | None:
    """Render graphviz text with the ``dot`` program; ``None`` when it is not installed or
    fails."""
    exe = shutil.which("dot")
    if exe is None:
        return None
    try:
        proc = subprocess.run(
            [exe, f"-T{fmt}", f"-Gdpi={dpi}"],
            input=dot.encode("utf-8"),
            capture_output=True,
            timeout=timeout_s,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    if proc.returncode != 0 or not proc.stdout:
        return None
    return proc.stdout


def plot_dfa(
    ax: Axes,
    dfa: Any,
    *,
    engine: str = "auto",
    state_formulas: bool = True,
    title: str | None = None,
    fontsize: float = 8,
) -> Axes:
    """Draw a DFA.

    Parameters
    ----------
    ax
        Axes to draw on (its axis lines are turned off).
    dfa
        An :class:`ltlplan.ltl.Dfa`, a core :class:`ltlplan.Dfa` (e.g. ``result.dfa``) or a
        DFA table dict.
    engine
        ``"graphviz"``: render :func:`dfa_figure_dot` with the ``dot`` program and show the
        image (gid ``"dfa-image"``); ``"matplotlib"``: states on a circle (gid
        ``"dfa-state:<q>"``), accepting states as double circles (``"dfa-accepting:<q>"``),
        the trap grey, edges (``"dfa-edge:<p>-><q>"``) labelled by their letters; ``"auto"``
        (default): graphviz when ``dot`` is installed, else matplotlib.
    state_formulas
        List each state's residual task (what is left to do) under the drawing.
    title
        Axes title.

    Returns
    -------
    Axes
    """
    if engine not in ("auto", "graphviz", "matplotlib"):
        raise ValueError(f"engine: must be 'auto', 'graphviz' or 'matplotlib', got {engine!r}")
    d = _as_ltl_dfa(dfa)
    drawn = False
    if engine in ("auto", "graphviz"):
        png = render_dot(dfa_figure_dot(d))
        if png is None and engine == "graphviz":
            raise ValueError("engine='graphviz' needs the graphviz 'dot' program (apt-get install graphviz)")
        if png is not None:
            import matplotlib.image as mpimg

            img = mpimg.imread(io.BytesIO(png), format="png")
            ax.imshow(img, interpolation="antialiased", gid="dfa-image")
            ax.set_aspect("equal")
            drawn = True
    if not drawn:
        _plot_dfa_matplotlib(ax, d, fontsize=fontsize)
    if state_formulas:
        _dfa_legend(ax, d, fontsize=fontsize)
    ax.set_axis_off()
    if title is not None:
        ax.set_title(title)
    return ax


def _dfa_legend(ax: Axes, d: LtlDfa, *, fontsize: float) -> None:
    """The residual task of each state, under the drawing (gid ``"dfa-legend"``)."""
    rows = []
    for q in range(d.num_states):
        tags = [t for t, on in (("initial", q == d.initial), ("accepting", d.is_accepting(q))) if on]
        if q == d.trap:
            tags.append("trap")
        head = f"{q}" + (f" ({', '.join(tags)})" if tags else "")
        formula = d.state_formula(q) or ""
        rows.append(f"{head}: {formula}" if formula else head)
    ax.text(
        0.0,
        -0.02,
        "state: task still to do\n" + "\n".join(rows),
        transform=ax.transAxes,
        ha="left",
        va="top",
        fontsize=fontsize,
        family="monospace",
        gid="dfa-legend",
    )


def _plot_dfa_matplotlib(ax: Axes, d: LtlDfa, *, fontsize: float) -> None:
    from matplotlib.patches import Circle, FancyArrowPatch

    n = d.num_states
    radius = 0.16 if n > 1 else 0.3
    # states on a circle, the initial one on the left, in index order clockwise
    pos = {}
    for q in range(n):
        phi = math.pi - 2 * math.pi * ((q - d.initial) % n) / n
        pos[q] = (math.cos(phi), math.sin(phi)) if n > 1 else (0.0, 0.0)
    for q, (x, y) in pos.items():
        trap = q == d.trap
        ax.add_patch(
            Circle(
                (x, y),
                radius,
                facecolor="lightgray" if trap else "white",
                edgecolor="black",
                linewidth=1.2,
                zorder=3,
                gid=f"dfa-state:{q}",
            )
        )
        if d.is_accepting(q):
            ax.add_patch(
                Circle(
                    (x, y),
                    radius * 0.82,
                    fill=False,
                    edgecolor="black",
                    linewidth=1.0,
                    zorder=4,
                    gid=f"dfa-accepting:{q}",
                )
            )
        ax.text(x, y, str(q), ha="center", va="center", fontsize=fontsize + 2, zorder=5, gid=f"dfa-label:{q}")
        if trap:
            ax.text(x, y - radius * 1.15, "trap", ha="center", va="top", fontsize=fontsize - 1, color="0.3")
    # initial arrow, from above-left (the self-loop points outwards, to the left)
    ix, iy = pos[d.initial]
    ax_, ay_ = math.cos(math.radians(120)), math.sin(math.radians(120))
    ax.add_patch(
        FancyArrowPatch(
            (ix + ax_ * 0.5, iy + ay_ * 0.5),
            (ix + ax_ * radius, iy + ay_ * radius),
            arrowstyle="-|>",
            mutation_scale=12,
            color="black",
            gid="dfa-initial",
        )
    )
    labels = dfa_edge_labels(d)
    for (p, q), label in labels.items():
        label = "\n".join(textwrap.wrap(label, 24))
        if p == q:
            x, y = pos[p]
            nx, ny = (x, y) if (x, y) != (0.0, 0.0) else (0.0, 1.0)
            norm = math.hypot(nx, ny)
            ux, uy = nx / norm, ny / norm
            # a loop outside the circle of states: two points on the state's rim
            tx, ty = -uy, ux
            a = (x + radius * (ux * 0.7 + tx * 0.7), y + radius * (uy * 0.7 + ty * 0.7))
            b = (x + radius * (ux * 0.7 - tx * 0.7), y + radius * (uy * 0.7 - ty * 0.7))
            ax.add_patch(
                FancyArrowPatch(
                    a,
                    b,
                    connectionstyle="arc3,rad=-2.2",
                    arrowstyle="-|>",
                    mutation_scale=10,
                    color="0.2",
                    linewidth=0.9,
                    gid=f"dfa-edge:{p}->{q}",
                )
            )
            ax.text(
                x + ux * radius * 2.3,
                y + uy * radius * 2.3,
                label,
                ha="center",
                va="center",
                fontsize=fontsize - 1,
                color="tab:blue",
                zorder=6,
            )
            continue
        (x0, y0), (x1, y1) = pos[p], pos[q]
        rad = 0.18 if (q, p) in labels else 0.0
        chord = math.hypot(x1 - x0, y1 - y0)
        ux, uy = (x1 - x0) / chord, (y1 - y0) / chord
        ax.add_patch(
            FancyArrowPatch(
                (x0 + ux * radius, y0 + uy * radius),  # from rim to rim
                (x1 - ux * radius, y1 - uy * radius),
                connectionstyle=f"arc3,rad={rad}",
                arrowstyle="-|>",
                mutation_scale=10,
                shrinkA=0,
                shrinkB=0,
                color="0.2",
                linewidth=0.9,
                gid=f"dfa-edge:{p}->{q}",
            )
        )
        mx, my = (x0 + x1) / 2, (y0 + y1) / 2
        # the arc's midpoint is offset by rad * chord length to the right of p -> q
        ox, oy = (y1 - y0) * rad, -(x1 - x0) * rad
        ax.text(
            mx + ox,
            my + oy,
            label,
            ha="center",
            va="center",
            fontsize=fontsize - 1,
            color="tab:blue",
            zorder=6,
            bbox={"boxstyle": "round,pad=0.1", "facecolor": "white", "edgecolor": "none", "alpha": 0.8},
        )
    lim = 1.0 + radius * 4.5
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")


# ---------------------------------------------------------------------------------------------
# route, trees, paths


def _edge_midpoints(decomposition: _core.Decomposition) -> dict[tuple[int, int], tuple[float, float]]:
    return {(e.source, e.target): tuple(e.midpoint) for e in decomposition.edges}  # type: ignore[misc]


def route_polyline(
    decomposition: _core.Decomposition,
    cells: Sequence[int],
    mids: dict[tuple[int, int], tuple[float, float]] | None = None,
) -> np.ndarray:
    """Centre-to-centre polyline through a cell sequence, crossing each pair of consecutive
    cells at their shared portal's midpoint (``(N, 2)``). ``mids``: the portal midpoints when
    the caller draws several routes over one decomposition."""
    if mids is None:
        mids = _edge_midpoints(decomposition)
    pts: list[tuple[float, float]] = []
    prev: int | None = None
    for c in cells:
        if prev is not None and c == prev:
            continue
        if prev is not None and (prev, c) in mids:
            pts.append(mids[(prev, c)])
        pts.append(tuple(decomposition.cell(c).center))  # type: ignore[arg-type]
        prev = c
    return np.array(pts, dtype=float).reshape(-1, 2)


def _strip(rect: Sequence[float], i: int, n: int) -> tuple[float, float, float, float]:
    """Strip ``i`` of ``n`` equal strips of a rectangle, cut across its longer side."""
    x0, y0, x1, y1 = rect
    if n <= 1:
        return (x0, y0, x1, y1)
    if x1 - x0 >= y1 - y0:
        w = (x1 - x0) / n
        return (x0 + i * w, y0, x0 + (i + 1) * w, y1)
    h = (y1 - y0) / n
    return (x0, y0 + i * h, x1, y0 + (i + 1) * h)


def plot_route(
    ax: Axes, result: PlanResult, *, cells: bool = True, line: bool = False, legend: bool = True
) -> Axes:
    """The high-level route, one colour per stage.

    Parameters
    ----------
    cells
        Tint each stage's cells in its colour (gid ``"route:<stage>:<cell>"``); a cell the
        route crosses in several stages is split into one strip per stage, so colours never
        blend.
    line
        Draw the route as a line through cell centres and portal midpoints, one line per
        stage (gid ``"route-line:<stage>"``, labelled ``stage k (q=...)``).
    legend
        Label each stage (its line, or without lines its first cell) for the legend.

    Returns
    -------
    Axes
    """
    d = result.decomposition
    if d is None:  # no decomposition was built (the budget ran out first): no route
        return ax
    mids: dict[tuple[int, int], tuple[float, float]] | None = None  # portal midpoints, built once
    sharing: dict[int, list[int]] = {}  # cell -> stages it belongs to
    for k, stage in enumerate(result.route_stages):
        for c in dict.fromkeys(stage.cells):
            sharing.setdefault(c, []).append(k)
    for k, stage in enumerate(result.route_stages):
        color = stage_color(k)
        label = f"stage {k} (q={stage.dfa_state})"
        if cells:
            for i, c in enumerate(stage.cells):
                ax.add_patch(
                    _rect_patch(
                        _strip(d.cell(c).rect, sharing[c].index(k), len(sharing[c])),
                        facecolor=color,
                        alpha=0.22,
                        edgecolor=color,
                        linewidth=0.8,
                        gid=f"route:{k}:{c}",
                        label=label if legend and not line and i == 0 else None,
                    )
                )
        if line:
            seq = list(stage.cells) + ([stage.target_cell] if stage.target_cell >= 0 else [])
            if mids is None:
                mids = _edge_midpoints(d)
            pts = route_polyline(d, seq, mids)
            ax.plot(
                pts[:, 0],
                pts[:, 1],
                "-o",
                color=color,
                linewidth=2.0,
                markersize=3.5,
                label=label if legend else None,
                gid=f"route-line:{k}",
            )
    return ax


def plot_trees(ax: Axes, result: PlanResult) -> Axes:
    """RRT trees / PRM roadmaps of each stage in the stage's colour (gid ``"tree:<stage>"``);
    plan with ``record_graph=True`` to keep them."""
    from matplotlib.collections import LineCollection

    for k, st in enumerate(result.stages):
        pts = np.asarray(st.graph_points, dtype=float)
        edges = np.asarray(st.graph_edge_index)
        if len(edges) == 0:
            continue
        segs = np.stack([pts[edges[:, 0]], pts[edges[:, 1]]], axis=1)
        width = 0.8 if len(edges) < 400 else 0.35  # RRT trees are sparse, PRM roadmaps dense
        ax.add_collection(
            LineCollection(list(segs), colors=stage_color(k), linewidths=width, alpha=0.6, gid=f"tree:{k}")
        )
    return ax


def plot_path(
    ax: Axes,
    path: np.ndarray,
    *,
    color: str = PATH_COLOR,
    label: str | None = "planned path",
    gid: str = "planned-path",
    **kw: Any,
) -> Axes:
    """A polyline ``(N, 2)`` as one Line2D (gid ``"planned-path"`` unless given)."""
    path = np.asarray(path, dtype=float).reshape(-1, 2)
    if len(path):
        ax.plot(
            path[:, 0],
            path[:, 1],
            color=color,
            linewidth=kw.pop("linewidth", 2.0),
            linestyle=kw.pop("linestyle", "-"),
            label=label,
            gid=gid,
            **kw,
        )
    return ax


def plot_stage_paths(ax: Axes, result: PlanResult, *, linewidth: float = 2.0) -> Axes:
    """Each stage's piece of the path in the stage's colour (gid ``"stage-path:<stage>"``),
    labelled with the stage's goal (route target cell or goal region)."""
    d = result.decomposition
    for k, st in enumerate(result.stages):
        p = np.asarray(st.path, dtype=float).reshape(-1, 2)
        if len(p) == 0:
            continue
        if st.goal_region:
            what = f"to {st.goal_region}"
            if st.excluded_regions:
                what += f", avoid {', '.join(st.excluded_regions)}"
        elif st.target_cell >= 0:
            names = ",".join(d.label_names(st.target_cell)) if d is not None else ""
            what = f"to cell {st.target_cell}" + (f" {{{names}}}" if names else "")
        else:
            what = "final"
        ax.plot(
            p[:, 0],
            p[:, 1],
            color=stage_color(k),
            linewidth=linewidth,
            label=f"stage {k}: {what}",
            gid=f"stage-path:{k}",
        )
    return ax


def plot_message(ax: Axes, text: str, *, width: int = 44) -> Axes:
    """A wrapped message in a box in the middle of the axes (gid ``"status-message"``), e.g.
    why a planner could not solve a task."""
    ax.text(
        0.5,
        0.5,
        "\n".join(textwrap.wrap(text, width)),
        transform=ax.transAxes,
        ha="center",
        va="center",
        fontsize=8.5,
        color="darkred",
        zorder=10,
        bbox={"boxstyle": "round,pad=0.5", "facecolor": "white", "edgecolor": "darkred", "alpha": 0.92},
        gid="status-message",
    )
    return ax


def plan_title(result: PlanResult) -> str:
    """``"rrt, dijkstra route: solved, 26.49 m, 45 ms"`` (``"no high-level planner"`` for the
    baseline). A verified result (``verify=True``) says so: ``"solved, verification passed"`` or
    ``"solved but verification FAILED (reason)"``."""
    opts = result.options
    hl = opts.get("high_level", "")
    hl_text = "no high-level planner" if hl == "none" else f"{hl} route"
    head = f"{opts.get('planner', '')}, {hl_text}: {result.status.value}"
    tracking = getattr(result, "tracking", None)
    if tracking is not None:
        if tracking.passed:
            head += ", verification passed"
        else:
            reason = str(tracking.reason or "")
            reason = reason if len(reason) <= 60 else reason[:57] + "..."
            head += " but verification FAILED" + (f" ({reason})" if reason else "")
    if result.solved:
        head += f", {result.path_length:.2f} m"
    total = result.timings.get("total_s")
    if total is not None:
        ms = total * 1e3
        head += f", {ms:.0f} ms" if ms >= 10 else f", {ms:.1f} ms"
    return head


def plot_plan(
    ax: Axes,
    result: PlanResult,
    *,
    cells: bool = False,
    route: bool = True,
    trees: bool = False,
    stage_paths: bool = False,
    tracking: bool = True,
    raw_path: bool = False,
    title: str | None = None,
    legend: bool = True,
) -> Axes:
    """A plan on its map.

    Draws the map, optionally the cells, the route's cells (one colour per stage), the RRT
    trees / PRM roadmaps, the planned path (red, gid ``"planned-path"``) or its per-stage
    pieces (gid ``"stage-path:<k>"``), and, when the result was verified, the driven
    trajectory (green dashed, gid ``"driven-trajectory"``; drawn by
    :func:`ltlplan.control.plot_tracking`). An unsolved result shows its status and message
    instead of a path.

    Parameters
    ----------
    cells
        Outline every cell (no IDs).
    route
        Tint the route's cells by stage (:func:`plot_route`).
    trees
        Draw the trees / roadmaps (:func:`plot_trees`; needs ``record_graph=True``).
    stage_paths
        Draw the path as its stage pieces, each in its stage's colour (:func:`plot_stage_paths`),
        instead of one red line; the driven trajectory is then a thin dark dashed line (gid
        ``"driven-trajectory"``).
    tracking
        Draw the driven trajectory when ``result.tracking`` is set.
    raw_path
        Also draw the path as the low-level planner found it, before shortening (dotted, gid
        ``"raw-path"``): it follows the tree / roadmap edges.
    title
        Axes title; default :func:`plan_title`.
    legend
        Add a legend under the axes.

    Returns
    -------
    Axes
    """
    plot_map(ax, result.map)
    if cells and result.decomposition is not None:
        plot_decomposition(ax, result.decomposition, ids=False)
    if route and result.route_stages:
        plot_route(ax, result, legend=not stage_paths)
    if trees:
        plot_trees(ax, result)
    if raw_path and result.core is not None and len(result.core.raw_path):
        plot_path(
            ax,
            result.core.raw_path,
            color="0.15",
            label="path before shortening",
            gid="raw-path",
            linewidth=1.1,
            linestyle=":",
        )
    if stage_paths and result.stages:
        plot_stage_paths(ax, result, linewidth=2.4)
        if tracking and result.tracking is not None:
            traj = np.asarray(result.tracking.trajectory, dtype=float)
            plot_path(
                ax,
                traj[:, :2],
                color="0.1",
                label="driven trajectory",
                gid="driven-trajectory",
                linewidth=0.9,
                linestyle="--",
            )
    elif tracking and result.tracking is not None:
        from .control.figures import draw_tracking

        draw_tracking(ax, result.tracking, title="", max_error=False)
    else:
        plot_path(ax, result.path)
    if not result.solved:
        plot_message(ax, f"{result.status.value}: {result.message}")
    ax.set_title(plan_title(result) if title is None else title, fontsize=9)
    if legend:
        _legend(ax, ncol=4)
    return ax


def _legend(ax: Axes, ncol: int = 3) -> None:
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(
            handles,
            labels,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.1),
            ncol=ncol,
            fontsize=7,
            frameon=False,
        )


def plot_comparison(
    axes: Sequence[Axes],
    results: Sequence[PlanResult],
    *,
    titles: Sequence[str] | None = None,
    trees: bool = False,
) -> Sequence[Axes]:
    """Plans side by side, e.g. the goal-scheduling baseline next to the hierarchical planner.

    Each result is drawn with :func:`plot_plan`, its stage pieces in stage colours; titles
    default to :func:`plan_title`.
    """
    if len(axes) != len(results):
        raise ValueError(f"axes: need one Axes per result ({len(results)}), got {len(axes)}")
    for k, (ax, res) in enumerate(zip(axes, results, strict=True)):
        t = titles[k] if titles is not None else None
        plot_plan(ax, res, trees=trees, stage_paths=True, title=t, legend=False)
        _legend(ax, ncol=2)
    return axes


def plot_timings(ax: Axes, rows: Sequence[dict[str, Any]], *, phases: Sequence[str] | None = None) -> Axes:
    """Stacked bars of the time per phase (ms) of several runs.

    ``rows`` are dicts with a ``"label"`` and the phase times in seconds (the keys of
    :attr:`ltlplan.PlanResult.timings`); each phase is a BarContainer with gid
    ``"timing:<phase>"``.
    """
    if phases is None:
        phases = ("decomposition_s", "dfa_s", "product_search_s", "low_level_s", "shorten_s", "tracking_s")
    labels = [str(r["label"]) for r in rows]
    x = np.arange(len(rows))
    bottom = np.zeros(len(rows))
    for k, ph in enumerate(phases):
        vals = np.array([float(r.get(ph) or 0.0) * 1e3 for r in rows])
        bars = ax.bar(x, vals, bottom=bottom, color=f"C{k}", label=ph.removesuffix("_s"), width=0.6)
        for b in bars:
            b.set_gid(f"timing:{ph}")
        bottom += vals
    ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=7)
    ax.set_ylabel("time [ms]")
    ax.legend(fontsize=7)
    return ax
