"""The paper's two simulations, reproduced: ``ltlplan demo``.

On the paper's map (``examples/paper.json``) every task in the map's ``tasks`` is planned
with each low-level planner (RRT and PRM by default), with the high-level planner (Dijkstra
and BFS routes on the product of the cell graph and the task's DFA) and without it (the
goal-scheduling baseline, ``high_level="none"``). Every solved path is driven by the PID
tracker and the driven trajectory is verified. The English text of each task is translated
by the offline translator and shown next to the map's formula.

* Simulation 1, ``sequential_with_safety``: visit g1, g2, g3, g4 in order and never enter
  ``us`` after g1, ``F(g1 & F(g2 & F(g3 & F g4))) & G(g1 -> G !us)``.
* Simulation 2, ``conjunctive_disjunctive``: g1 or g2, then g3, then g4,
  ``F((g1 | g2) & F(g3 & F g4))``; the baseline cannot express the choice and says so
  (status ``unsupported_task``).

:func:`run_demo` writes the figures and the table (``results.md``, ``results.csv``,
``results.json``) to the output folder, one interactive viewer page per simulation run (the
first seed of each task, planner and route search: ``viewer/<task>_<planner>_<high_level>.html``)
and ``index.html``, which links the pages, the figures and the tables; it returns a
:class:`DemoReport`.
"""

from __future__ import annotations

import csv
import functools
import io
import json
import os
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ._io import write_bytes_atomic, write_text_atomic

__all__ = ["DEFAULT_MAP", "PHASES", "DemoReport", "DemoRun", "DemoTask", "default_map_path", "run_demo"]

PHASES = ("decomposition_s", "dfa_s", "product_search_s", "low_level_s", "shorten_s", "tracking_s", "total_s")
"""Timed phases reported per run (keys of :attr:`ltlplan.PlanResult.timings`)."""

DEFAULT_MAP = "examples/paper.json"


def default_map_path() -> Path:
    """``examples/paper.json`` in the working folder, else in the source tree this package
    lives in."""
    here = Path(DEFAULT_MAP)
    if here.exists():
        return here
    tree = Path(__file__).resolve().parents[2] / DEFAULT_MAP
    return tree if tree.exists() else here


@dataclass
class DemoTask:
    """One simulation: a task from the map, in English and LTL, and its translation."""

    name: str
    text: str
    ltl: str
    translated: str | None
    translation_error: str | None
    equivalent: bool | None
    reading: str
    dfa_states: int
    dfa_ms: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)


@dataclass
class DemoRun:
    """One configuration (task, planner, high-level planner) over ``trials`` seeds.

    Attributes
    ----------
    solved, verified
        Number of trials whose plan was solved / whose driven trajectory passed verification.
    statuses
        Status of each trial.
    message
        The first non-empty message (why a trial was not solved).
    path_lengths
        Length of each solved trial's path (m).
    timings
        Mean seconds per phase over the trials (:data:`PHASES`).
    stages
        Number of stages of the first trial.
    """

    simulation: int
    task: str
    planner: str
    high_level: str
    trials: int
    solved: int = 0
    verified: int = 0
    statuses: list[str] = field(default_factory=list)
    message: str = ""
    path_lengths: list[float] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    stages: int = 0

    @property
    def label(self) -> str:
        return f"{self.planner}/{self.high_level}"

    @property
    def median_length(self) -> float | None:
        return statistics.median(self.path_lengths) if self.path_lengths else None

    @property
    def status(self) -> str:
        """The most common status over the trials."""
        return max(set(self.statuses), key=self.statuses.count) if self.statuses else ""

    def to_dict(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        d["median_length"] = self.median_length
        d["status"] = self.status
        return d


@dataclass
class DemoReport:
    """What :func:`run_demo` did: tasks, runs, and the files written."""

    map: str
    out_dir: Path
    trials: int
    seed: int
    tasks: list[DemoTask]
    runs: list[DemoRun]
    decomposition: dict[str, Any] = field(default_factory=dict)
    files: list[Path] = field(default_factory=list)

    @property
    def reproduced(self) -> bool:
        """Every run with the high-level planner solved and verified all its trials, and every
        baseline run either did too or reported that it cannot express the task."""
        for r in self.runs:
            baseline_refused = r.high_level == "none" and r.status == "unsupported_task"
            if not baseline_refused and (r.solved != r.trials or r.verified != r.trials):
                return False
        return True

    def table_rows(self) -> list[dict[str, Any]]:
        """One flat row per run (the CSV's rows; times in ms)."""
        rows = []
        for r in self.runs:
            row: dict[str, Any] = {
                "simulation": r.simulation,
                "task": r.task,
                "planner": r.planner,
                "high_level": r.high_level,
                "status": r.status,
                "trials": r.trials,
                "solved": r.solved,
                "verified": r.verified,
                "median_path_length_m": None if r.median_length is None else round(r.median_length, 4),
                "stages": r.stages,
            }
            for ph in PHASES:
                row[ph.removesuffix("_s") + "_ms"] = round(r.timings.get(ph, 0.0) * 1e3, 4)
            row["message"] = r.message
            rows.append(row)
        return rows

    def markdown(self) -> str:
        """The tasks and the results table in Markdown."""
        out = [
            f"# ltlplan demo: the paper's simulations on `{self.map}`",
            "",
            f"{self.trials} trial(s) per configuration, seeds {self.seed}..{self.seed + self.trials - 1}; "
            "every solved path is driven by the PID tracker and the driven trajectory verified "
            "(collision-free, label trace accepted by the DFA, goal reached).",
            "",
        ]
        dec = self.decomposition
        if dec:
            out.append(
                f"Decomposition: {dec['merged_cells']} merged cells and {dec['merged_edges']} directed edges "
                f"in {dec['merged_ms']:.3f} ms (the paper's grid: {dec['grid_cells']} cells in "
                f"{dec['grid_ms']:.3f} ms)."
            )
            out.append("")
        for k, t in enumerate(self.tasks, start=1):
            out.append(f"## Simulation {k}: `{t.name}`")
            out.append("")
            out.append(f"* English: {t.text}")
            if t.translated is not None:
                same = (
                    "equivalent to the map's formula"
                    if t.equivalent
                    else "NOT equivalent to the map's formula"
                )
                out.append(f"* translated (`ltlplan.nl.translate`, rules): `{t.translated}` ({same})")
            else:
                out.append(f"* translated: failed ({t.translation_error})")
            out.append(f"* formula (map): `{t.ltl}`")
            out.append(f"* reading: {t.reading}")
            out.append(f"* DFA: {t.dfa_states} states, built in {t.dfa_ms:.2f} ms")
            out.append("")
        header = (
            "| sim | planner | high level | status | success | verified | path length [m] | stages | "
            "decomp. | DFA | product search | low level | shorten | tracking | total [ms] |"
        )
        out.append(header)
        out.append("|" + "---|" * (header.count("|") - 1))
        notes = []
        for r in self.runs:
            hl = "none (baseline)" if r.high_level == "none" else r.high_level
            length = f"{r.median_length:.2f}" if r.median_length is not None else "-"
            phase_s = r.timings
            ms = [f"{phase_s.get(ph, 0.0) * 1e3:.3f}" for ph in PHASES]
            out.append(
                f"| {r.simulation} | {r.planner} | {hl} | {r.status} | {r.solved}/{r.trials} | "
                f"{r.verified}/{r.trials} | {length} | {r.stages} | " + " | ".join(ms) + " |"
            )
            if r.message and r.message not in notes:
                notes.append(r.message)
        out.append("")
        out.append(
            "Path length: median over solved trials. Times: mean over trials, in milliseconds; "
            "`total` covers planning and tracking. `plan()` reuses the map's decomposition and "
            "the task's DFA across calls, so their columns are near zero after the first trial; "
            "the uncached times are given above."
        )
        if notes:
            out.append("")
            out.append("Messages:")
            out.append("")
            out.extend(f"* {n}" for n in notes)
        return "\n".join(out) + "\n"

    def csv(self) -> str:
        rows = self.table_rows()
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=list(rows[0]) if rows else ["simulation"], lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
        return buf.getvalue()

    def to_dict(self) -> dict[str, Any]:
        return {
            "map": self.map,
            "trials": self.trials,
            "seed": self.seed,
            "reproduced": self.reproduced,
            "decomposition": dict(self.decomposition),
            "tasks": [t.to_dict() for t in self.tasks],
            "runs": [r.to_dict() for r in self.runs],
            "figures": [str(p) for p in self.files if p.suffix == ".png"],
        }

    def summary(self) -> str:
        """What the CLI prints: the tasks and the table."""
        lines = []
        for k, t in enumerate(self.tasks, start=1):
            lines.append(f"simulation {k} ({t.name}): {t.text}")
            if t.translated is not None:
                tag = "equivalent" if t.equivalent else "NOT equivalent"
                lines.append(f"  translated: {t.translated}   ({tag} to the map's formula)")
            else:
                lines.append(f"  translated: failed ({t.translation_error})")
            lines.append(f"  formula:    {t.ltl}")
            lines.append(f"  reading:    {t.reading}")
        lines.append("")
        md = self.markdown()
        lines.extend(line for line in md.splitlines() if line.startswith("|"))
        notes = [r for r in self.runs if r.message]
        seen = set()
        for r in notes:
            if r.message not in seen:
                seen.add(r.message)
                lines.append(f"  {r.label} on {r.task}: {r.message}")
        lines.append("")
        lines.append("reproduced: " + ("yes" if self.reproduced else "NO (see the table)"))
        return "\n".join(lines)


def _tasks_in_file_order(m: Any) -> list[tuple[str, Any]]:
    """The map's tasks in the order of its file (the core's copy is sorted by name)."""
    tasks = m.tasks
    if m.source:
        try:
            raw = json.loads(Path(m.source).read_text(encoding="utf-8")).get("tasks") or {}
        except (OSError, ValueError, AttributeError):
            raw = {}
        if isinstance(raw, dict) and set(raw) == set(tasks):
            return [(name, tasks[name]) for name in raw]
    return list(tasks.items())


def _cold_timings(m: Any, formulas: Sequence[str]) -> dict[str, float]:
    """Seconds to decompose the map (grid and merged) and to build each task's DFA, measured
    without the caches :func:`ltlplan.plan` uses across calls."""
    import time

    from . import _core, ltl

    out: dict[str, float] = {}
    for merge, key in ((False, "decomposition_grid_s"), (True, "decomposition_s")):
        t0 = time.perf_counter()
        d = _core.decompose(m.core, merge)
        out[key] = time.perf_counter() - t0
    letters = [set(x) for x in d.letters()]
    for k, f in enumerate(formulas):
        t0 = time.perf_counter()
        ltl.to_dfa(ltl.parse(f), letters=letters)
        out[f"dfa_{k}_s"] = time.perf_counter() - t0
    return out


def _translate(text: str, m: Any, ltl_text: str) -> tuple[str | None, str | None, bool | None]:
    from . import ltl, nl

    try:
        tr = nl.translate(text, m, method="rules", embeddings=False)
    except ValueError as e:
        return None, str(e), None
    try:
        same = bool(ltl.equivalent(ltl.parse(tr.ltl), ltl.parse(ltl_text)))
    except ValueError:
        same = None
    return tr.ltl, None, same


def _fig(ncols: int = 1, size: float = 6.0, height: float | None = None) -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size * ncols, height or size))
    return fig, fig.subplots(1, ncols, squeeze=False)[0]


def _save(fig: Any, path: Path, dpi: int, palette: bool = True) -> Path:
    """Write a figure as PNG; ``palette``: reduced to a 256-colour palette (a third of the
    size, no visible difference for these flat-coloured figures)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    data = buf.getvalue()
    if palette:
        from PIL import Image  # matplotlib depends on Pillow

        img = Image.open(io.BytesIO(data)).convert("RGB")
        # octree keeps small areas of a colour (legend keys, thin lines); median cut merges them
        small = img.quantize(colors=256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE)
        out = io.BytesIO()
        small.save(out, format="PNG", optimize=True)
        data = out.getvalue()
    write_bytes_atomic(path, data)
    return path


def run_demo(
    map: str | os.PathLike[str] | None = None,
    out_dir: str | os.PathLike[str] = "out/demo",
    *,
    planners: Sequence[str] = ("rrt", "prm"),
    high_levels: Sequence[str] = ("dijkstra", "bfs", "none"),
    trials: int = 10,
    seed: int = 0,
    dpi: int = 100,
    figures: bool = True,
    palette: bool = True,
    viewer: bool = True,
    progress: Callable[[int, int], None] | None = None,
) -> DemoReport:
    """Reproduce the paper's simulations and write figures and tables to ``out_dir``.

    Parameters
    ----------
    map
        A map with ``tasks`` (default: :func:`default_map_path`, the paper's map). Each task
        ``{"text", "ltl"}`` is one simulation.
    out_dir
        Output folder (created).
    planners, high_levels
        Low-level planners and route searches to compare; ``"none"`` is the baseline.
    trials
        Seeds per configuration (``seed``, ``seed + 1``, ...); figures show the first.
    dpi
        Resolution of the PNG figures.
    figures
        Write the figures (``False``: only the tables).
    palette
        Store the PNGs with a 256-colour palette (about a third of the size).
    viewer
        Write the viewer pages (:mod:`ltlplan.viewer`) of the first seed of each configuration
        and ``index.html`` linking them.
    progress
        ``progress(done, total)`` after each planning run and each figure.

    Returns
    -------
    DemoReport

    Raises
    ------
    ValueError
        The map cannot be read or has no tasks, or an option is invalid.
    """
    from . import ltl
    from .map import Map
    from .plan import HIGH_LEVEL, check_planner, plan

    if trials < 1:
        raise ValueError(f"trials: must be at least 1, got {trials}")
    if dpi < 20:
        raise ValueError(f"dpi: must be at least 20, got {dpi}")
    for hl in high_levels:
        if hl not in HIGH_LEVEL:
            raise ValueError(f"high_levels: unknown route search '{hl}'; use {', '.join(HIGH_LEVEL)}")
    if not planners or not high_levels:
        raise ValueError("planners and high_levels: give at least one of each")
    for pl in planners:
        check_planner(pl)
    m = Map.coerce(default_map_path() if map is None else map)
    task_specs = [
        (name, spec) for name, spec in _tasks_in_file_order(m) if isinstance(spec, dict) and spec.get("ltl")
    ]
    if not task_specs:
        raise ValueError(f"{m.source or 'map'}: has no 'tasks' with an 'ltl' formula to reproduce")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)

    n_fig_per_task = 3 + 2 * len(planners)
    total = len(task_specs) * len(planners) * len(high_levels) * trials
    total += (3 + len(task_specs) * n_fig_per_task + 1) if figures else 0
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total)

    letters = [set(x) for x in m.decompose().letters()]
    tasks: list[DemoTask] = []
    runs: list[DemoRun] = []
    firsts: dict[tuple[str, str, str], Any] = {}
    for k, (name, spec) in enumerate(task_specs, start=1):
        formula = ltl.parse(spec["ltl"])
        text = str(spec.get("text", ""))
        translated, error, same = (
            _translate(text, m, spec["ltl"]) if text else (None, "no English text", None)
        )
        tasks.append(
            DemoTask(
                name=name,
                text=text,
                ltl=str(formula),
                translated=translated,
                translation_error=error,
                equivalent=same,
                reading=ltl.to_english(formula),
                dfa_states=ltl.to_dfa(formula, letters=letters).num_states,
            )
        )
        for pl in planners:
            for hl in high_levels:
                run = DemoRun(simulation=k, task=name, planner=pl, high_level=hl, trials=trials)
                sums = dict.fromkeys(PHASES, 0.0)
                for i in range(trials):
                    res = plan(
                        m,
                        str(formula),
                        planner=pl,
                        high_level=hl,
                        seed=seed + i,
                        verify=True,
                        record_graph=(i == 0),
                    )
                    run.statuses.append(res.status.value)
                    if res.message and not run.message:
                        run.message = res.message
                    if res.solved:
                        run.solved += 1
                        run.path_lengths.append(res.path_length)
                    if res.tracking is not None and res.tracking.passed:
                        run.verified += 1
                    for ph in PHASES:
                        sums[ph] += float(res.timings.get(ph, 0.0))
                    if i == 0:
                        run.stages = len(res.stages)
                        firsts[(name, pl, hl)] = res
                    tick()
                run.timings = {ph: v / trials for ph, v in sums.items()}
                runs.append(run)

    cold = _cold_timings(m, [t.ltl for t in tasks])
    for k, t in enumerate(tasks):
        t.dfa_ms = cold[f"dfa_{k}_s"] * 1e3
    grid, merged = m.decompose(merge=False), m.decompose(merge=True)
    report = DemoReport(
        map=str(m.source or m.name),
        out_dir=out,
        trials=trials,
        seed=seed,
        tasks=tasks,
        runs=runs,
        decomposition={
            "grid_cells": grid.num_cells,
            "grid_ms": cold["decomposition_grid_s"] * 1e3,
            "merged_cells": merged.num_cells,
            "merged_edges": len(merged.edges),
            "merged_ms": cold["decomposition_s"] * 1e3,
        },
    )
    if figures:
        save = functools.partial(_save, dpi=dpi, palette=palette)
        report.files.extend(_figures(m, report, firsts, planners, high_levels, out, save, tick))
    if viewer:
        report.files.extend(_viewer_pages(m, report, firsts, out))
    report.files.append(out / "results.md")
    write_text_atomic(out / "results.md", report.markdown())
    report.files.append(out / "results.csv")
    write_text_atomic(out / "results.csv", report.csv())
    report.files.append(out / "results.json")
    write_text_atomic(out / "results.json", json.dumps(report.to_dict(), indent=1) + "\n")
    return report


def _esc(text: Any) -> str:
    import html

    return html.escape(str(text), quote=True)


def _viewer_pages(
    m: Any, report: DemoReport, firsts: dict[tuple[str, str, str], Any], out: Path
) -> list[Path]:
    """One viewer page per (task, planner, high level), first seed, and ``index.html``."""
    from .viewer import plan_document, render_html, view_data

    folder = out / "viewer"
    folder.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    rows: dict[str, list[str]] = {}
    by_key = {(r.task, r.planner, r.high_level): r for r in report.runs}
    for (task, pl, hl), res in firsts.items():
        name = f"{task}_{pl}_{hl}.html"
        title = f"{m.name}: {task}, {pl}, {'goal scheduling' if hl == 'none' else hl + ' route'}"
        data = view_data(plan_document(res, m, True), m, title=title)
        write_text_atomic(folder / name, render_html(data))
        files.append(folder / name)
        run = by_key[(task, pl, hl)]
        tr = res.tracking
        verified = "not driven" if tr is None else ("passed" if tr.passed else "FAILED")
        length = f"{res.path_length:.2f} m" if res.solved else "-"
        rows.setdefault(task, []).append(
            f'<tr><td><a href="viewer/{_esc(name)}">{_esc(pl)} / {_esc(hl)}</a></td>'
            f"<td>{_esc(res.status.value)}</td><td>{verified}</td><td>{length}</td>"
            f"<td>{run.solved}/{run.trials} solved, {run.verified}/{run.trials} verified</td>"
            f"<td>{_esc(res.message)}</td></tr>"
        )
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,">',
        f"<title>ltlplan demo: {_esc(m.name)}</title>",
        "<style>body{font:14px/1.45 system-ui,sans-serif;margin:24px;color:#1d2330}"
        "table{border-collapse:collapse;margin:6px 0 18px}td,th{border:1px solid #d5d9e0;padding:3px 8px;"
        "text-align:left}th{background:#f0f2f5}code{background:#f0f2f5;padding:1px 4px}</style>",
        "</head><body>",
        f"<h1>ltlplan demo: {_esc(m.name)}</h1>",
        f"<p>{report.trials} seed(s) per configuration, first seed {report.seed}; each link opens the "
        "interactive viewer of the first seed's plan (map, cells, route by stage, trees, paths, the "
        "driven trajectory and the DFA).</p>",
    ]
    for k, t in enumerate(report.tasks, start=1):
        parts.append(f"<h2>Simulation {k}: {_esc(t.name)}</h2>")
        parts.append(f"<p>{_esc(t.text)}<br><code>{_esc(t.ltl)}</code><br>{_esc(t.reading)}</p>")
        parts.append(
            "<table><tr><th>planner / route search</th><th>status</th><th>verification</th>"
            "<th>path</th><th>all seeds</th><th>message</th></tr>"
        )
        parts.extend(rows.get(t.name, []))
        parts.append("</table>")
    figures = [p for p in report.files if p.suffix == ".png"]
    if figures:
        parts.append("<h2>Figures</h2><ul>")
        parts.extend(f'<li><a href="{_esc(p.name)}">{_esc(p.name)}</a></li>' for p in figures)
        parts.append("</ul>")
    parts.append(
        '<h2>Tables</h2><ul><li><a href="results.md">results.md</a></li>'
        '<li><a href="results.csv">results.csv</a></li><li><a href="results.json">results.json</a></li></ul>'
    )
    parts.append("</body></html>")
    write_text_atomic(out / "index.html", "\n".join(parts) + "\n")
    files.append(out / "index.html")
    return files


def _figures(
    m: Any,
    report: DemoReport,
    firsts: dict[tuple[str, str, str], Any],
    planners: Sequence[str],
    high_levels: Sequence[str],
    out: Path,
    save: Callable[[Any, Path], Path],
    tick: Callable[[], None],
) -> list[Path]:
    from . import plotting
    from .control import plot_cross_track_error, plot_tracking

    files: list[Path] = []

    # the map
    fig, (ax,) = _fig(1, 6.0)
    plotting.plot_map(ax, m, title=f"map '{m.name}': start (red), goals (blue), unsafe (red outline)")
    ax.title.set_fontsize(9)
    files.append(save(fig, out / "map.png"))
    tick()

    # the decomposition: the paper's grid and the merged cells
    fig, axes = _fig(2, 7.5)
    for ax, merge in zip(axes, (False, True), strict=True):
        d = m.decompose(merge=merge)
        plotting.plot_map(ax, m, labels=False)
        plotting.plot_decomposition(ax, d, labels=merge, fontsize=6 if d.num_cells <= 60 else 3.5)
        what = "merged cells (default)" if merge else "grid of all rectangle edges (the paper's, merge=False)"
        ax.set_title(f"{d.num_cells} cells: {what}", fontsize=9)
    files.append(save(fig, out / "decomposition.png"))
    tick()

    # the directed graph
    d = m.decompose()
    fig, (ax,) = _fig(1, 6.5)
    plotting.plot_map(ax, m, labels=False)
    plotting.plot_graph(ax, d, ids=True)
    ax.set_title(f"directed graph: {d.num_cells} cells, {len(d.edges)} directed edges", fontsize=9)
    files.append(save(fig, out / "graph.png"))
    tick()

    for task in report.tasks:
        name = task.name
        hier = [hl for hl in high_levels if hl != "none"]
        first_planner = planners[0]
        # the DFA
        any_res = next(r for (t, _, _), r in firsts.items() if t == name)
        fig, (ax,) = _fig(1, 8.0, 4.5)
        plotting.plot_dfa(ax, any_res.dfa, title=f"DFA of {task.ltl}")
        ax.title.set_fontsize(9)
        files.append(save(fig, out / f"dfa_{name}.png"))
        tick()
        # the high-level routes, one colour per stage
        route_res = [firsts[(name, first_planner, hl)] for hl in hier] or [any_res]
        fig, axes = _fig(len(route_res), 6.0)
        for ax, res in zip(axes, route_res, strict=True):
            plotting.plot_map(ax, m)
            plotting.plot_route(ax, res, line=True)
            hl = res.options.get("high_level")
            cost = f", cost {res.route_cost:.2f}" if res.route_stages else ""
            ax.set_title(
                f"{hl} route: {len(res.route)} cells in {len(res.route_stages)} stages{cost}", fontsize=9
            )
            plotting._legend(ax)
        files.append(save(fig, out / f"route_{name}.png"))
        tick()
        # trees / roadmaps per stage, one panel per planner (first route search)
        tree_hl = hier[0] if hier else high_levels[0]
        fig, axes = _fig(len(planners), 6.0)
        for ax, pl in zip(axes, planners, strict=True):
            res = firsts[(name, pl, tree_hl)]
            plotting.plot_plan(ax, res, trees=True, tracking=False, raw_path=True)
            kind = "roadmaps" if pl.startswith("prm") else "trees"
            ax.set_title(f"{pl} {kind} per stage ({tree_hl} route)", fontsize=9)
        files.append(save(fig, out / f"trees_{name}.png"))
        tick()
        for pl in planners:
            # the final path and the driven trajectory
            res = firsts[(name, pl, tree_hl)]
            fig, axes = _fig(2, 6.0)
            if res.tracking is not None:
                plot_tracking(axes[0], res.tracking, map=m)
                axes[0].set_title(f"{pl}, {tree_hl} route: {axes[0].get_title()}", fontsize=9)
                plot_cross_track_error(axes[1], res.tracking)
                axes[1].set_title("cross-track error of the driven trajectory", fontsize=9)
                axes[1].set_box_aspect(1.0)
            else:
                plotting.plot_plan(axes[0], res)
                plotting.plot_message(axes[1], f"{res.status.value}: {res.message}")
                axes[1].set_axis_off()
            plotting._legend(axes[0], ncol=2)
            files.append(save(fig, out / f"path_{name}_{pl}.png"))
            tick()
            # baseline and hierarchical planners side by side
            results = [firsts[(name, pl, hl)] for hl in high_levels]
            fig, axes = _fig(len(results), 5.5)
            plotting.plot_comparison(list(axes), results)
            files.append(save(fig, out / f"compare_{name}_{pl}.png"))
            tick()

    # time per phase
    fig, (ax,) = _fig(1, 10.0, 4.5)
    rows = []
    for r in report.runs:
        rows.append({"label": f"sim {r.simulation} {r.label}", **r.timings})
    plotting.plot_timings(ax, rows)
    ax.set_title("mean time per phase", fontsize=9)
    files.append(save(fig, out / "timings.png"))
    tick()
    return files
