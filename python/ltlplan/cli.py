"""The ``ltlplan`` command line.

Every subcommand chains library calls; the options are the Python keyword names (snake_case;
the dashed spelling is accepted too). Invalid input prints one line and exits with status 2
(``--debug`` shows the traceback); a task that cannot be planned, or a plan that fails
verification, exits with status 1. See ``docs/cli.md``.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from ._io import write_bytes_atomic, write_text_atomic
from .map import map_fingerprint

EXIT_OK, EXIT_NOT_SOLVED, EXIT_BAD_INPUT = 0, 1, 2


class CliError(ValueError):
    """Bad command-line input; printed without a traceback."""


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (exit status 2) instead of the usage block."""

    def error(self, message: str) -> Any:  # type: ignore[override]
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def _flag(parser: argparse.ArgumentParser, name: str, **kw: Any) -> None:
    """Add --name (snake_case, the library's spelling) with --dashed-name as an alias."""
    flags = [f"--{name}"]
    if "_" in name:
        flags.append(f"--{name.replace('_', '-')}")
    parser.add_argument(*flags, dest=name, **kw)


def _save_figure(fig: Any, path: str | Path) -> None:
    buf = io.BytesIO()
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    fig.savefig(buf, format=fmt, dpi=120, bbox_inches="tight")
    write_bytes_atomic(path, buf.getvalue())


def _new_figure(ncols: int = 1, size: float = 6.0) -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size * ncols, size))
    axes = fig.subplots(1, ncols)
    return fig, axes


class _Messages:
    """Where the command line's messages go: stdout, or stderr when an output is ``-`` (stdout
    then carries the data alone); nowhere with ``--quiet``."""

    to_stderr = False
    quiet = False


def say(*parts: Any) -> None:
    """Print a message (not data): to stdout, to stderr when stdout carries an output written
    to ``-``, nowhere with ``--quiet``."""
    if _Messages.quiet:
        return
    print(*parts, file=sys.stderr if _Messages.to_stderr else sys.stdout)


def _write_output(target: str, text: str, what: str = "") -> None:
    """Write ``text`` to the file ``target``, or to stdout (nothing else on it) for ``-``."""
    if not text.endswith("\n"):
        text += "\n"
    if target == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    write_text_atomic(target, text)
    say(f"wrote {target}" + (f" ({what})" if what else ""))


def _is_terminal(stream: Any) -> bool:
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(callable(isatty) and isatty())
    except ValueError:  # a closed stream
        return False


def _progress(total: int, desc: str, stream: Any = None) -> Any:
    """A tqdm bar on ``stream`` (default stderr) when it is a terminal and ``--quiet`` is off;
    else ``None``."""
    stream = sys.stderr if stream is None else stream
    if _Messages.quiet or not _is_terminal(stream):
        return None
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit="it", file=stream, leave=False)


class _CountBar:
    """``progress(done, total)`` callbacks drawn as one :func:`_progress` bar (created on the
    first call, if stderr is a terminal)."""

    def __init__(self, desc: str, stream: Any = None) -> None:
        self.desc, self.stream = desc, stream
        self.bar: Any = None
        self._started = False

    def __call__(self, done: int, total: int) -> None:
        if not self._started:
            self._started = True
            self.bar = _progress(total, self.desc, self.stream)
        if self.bar is not None:
            self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


# ---------------------------------------------------------------------------------------------
# plan


class PlanProgress:
    """The ``progress(phase, share)`` callback of :func:`ltlplan.plan` as a tqdm display: one
    bar per phase (decomposition, dfa, planning, tracking), in percent, cleared when the next
    phase begins. ``phases`` lists the phases seen, in order."""

    def __init__(self, stream: Any) -> None:
        from tqdm import tqdm  # imported here, not in the first phase's timing

        self._tqdm = tqdm
        self.stream = stream
        self.phases: list[str] = []
        self._bar: Any = None

    def __call__(self, phase: str, share: float) -> None:
        if not self.phases or self.phases[-1] != phase:
            self.close()
            self.phases.append(phase)
            self._bar = self._tqdm(
                total=100,
                desc=phase,
                file=self.stream,
                leave=False,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}",
            )
        done = round(100 * min(max(float(share), 0.0), 1.0))
        if done > self._bar.n:
            self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


def plan_progress(stream: Any = None) -> PlanProgress | None:
    """A :class:`PlanProgress` on ``stream`` (default ``sys.stderr``) when it is a terminal,
    else ``None`` (no progress output in pipes, files and logs)."""
    stream = sys.stderr if stream is None else stream
    if _Messages.quiet or not _is_terminal(stream):
        return None
    return PlanProgress(stream)


# planner options: (type, help); any other key of default_options() is added generically
_PLANNER_FLAGS: dict[str, tuple[Any, str]] = {
    "step_size": (float, "RRT step (m)"),
    "goal_bias": (float, "share of samples drawn in the stage target"),
    "max_iterations": (int, "iterations (RRT) / samples (PRM) per stage"),
    "num_samples": (int, "PRM* samples per improvement round"),
    "k_neighbors": (int, "PRM neighbours per node"),
    "clearance": (float, "preferred distance from forbidden cells and obstacles (m)"),
    "low_level": (("channel", "sampling"), "stage paths: route channel guaranteed, or pure sampling"),
    "corridor": (("route", "safe"), "cells motions may pass through: route cells only, or any safe cell"),
    "timeout_s": (float, "time budget of the whole call (s)"),
    "max_expansions": (int, "product-search budget in expanded states (0: none)"),
    "nearest_neighbors": (("kdtree", "linear"), "nearest-neighbour structure"),
    "record_graph": (bool, "keep the RRT trees / PRM roadmaps (drawn with --plot)"),
    "shorten": (bool, "shorten the path inside the allowed cells (default on)"),
    "shorten_iterations": (int, "random shortcut attempts per stage"),
    "shorten_task": (bool, "shorten the whole task: stage points slide in their goals (default on)"),
    "anytime_iterations": (int, "extra iterations RRT*, PRM* and PRM spend improving a solution"),
    "max_replans": (int, "high-level re-routes after a low-level failure"),
    "portal_step": (float, "spacing of sampled points on portals (m; 0: automatic)"),
    "visit_depth": (
        float,
        "how far inside a region the robot's centre must get to visit it (m; default: robot radius)",
    ),
}
_NOT_FLAGS = ("planner", "high_level", "seed")


def _planner_keys() -> list[str]:
    from .plan import default_options

    defaults = default_options()  # the options this core accepts
    keys = [k for k in _PLANNER_FLAGS if k in defaults]
    keys += [
        k
        for k, v in defaults.items()
        if k not in _PLANNER_FLAGS and k not in _NOT_FLAGS and isinstance(v, (bool, int, float, str))
    ]
    return keys


def _planner_options(args: argparse.Namespace) -> dict[str, Any]:
    return {k: getattr(args, k) for k in _planner_keys() if getattr(args, k, None) is not None}


def _parse_assignments(items: Sequence[str] | None, what: str) -> dict[str, Any]:
    """``["kp=4", "dt=0.02"]`` -> ``{"kp": 4, "dt": 0.02}`` (values read as JSON, else text)."""
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise CliError(f"{what}: expected KEY=VALUE, got '{item}'")
        try:
            value: Any = json.loads(text)
        except json.JSONDecodeError:
            value = text
        out[key.strip().replace("-", "_")] = value
    return out


def _add_planner_flags(p: argparse.ArgumentParser) -> None:
    from .plan import HIGH_LEVEL, PLANNERS, default_options

    _flag(
        p,
        "planner",
        default="rrt",
        help=f"low-level planner: {', '.join(PLANNERS)}, or ompl:NAME with the OMPL backend (default rrt)",
    )
    _flag(
        p,
        "high_level",
        default="dijkstra",
        choices=HIGH_LEVEL,
        help="route search: dijkstra (shortest), bfs (fewest cells, as in the paper), none (goal scheduling)",
    )
    _flag(p, "seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--no-merge", dest="merge", action="store_false", help="use the paper's unmerged grid")
    _flag(
        p,
        "max_cells",
        type=int,
        help="size guard of the decomposition: refuse a larger one, with its size (default 4000000; 0: none)",
    )
    defaults = default_options()
    for key in _planner_keys():
        kind, text = _PLANNER_FLAGS.get(key, (type(defaults.get(key, "")), "planner option"))
        if key in defaults:
            text += f" (default {json.dumps(defaults[key])})"
        if kind is bool:
            names = [f"--{key}"] + ([f"--{key.replace('_', '-')}"] if "_" in key else [])
            p.add_argument(*names, dest=key, action=argparse.BooleanOptionalAction, default=None, help=text)
        elif isinstance(kind, tuple):
            _flag(p, key, choices=kind, help=text)
        else:
            _flag(p, key, type=kind, help=text)
    p.add_argument(
        "--tracking",
        action="append",
        metavar="KEY=VALUE",
        help="tracker option for --verify (repeatable), e.g. --tracking kp=4 --tracking dt=0.02",
    )


def _add_nl_flags(p: argparse.ArgumentParser, pick: bool = False) -> None:
    p.add_argument(
        "--method",
        default="rules",
        choices=("rules", "llm", "api"),
        help="translator: rules (offline, default), llm (local transformers model), api (OpenAI-compatible)",
    )
    p.add_argument("--model", help="model directory or name (llm/api)")
    _flag(p, "base_url", help="OpenAI-compatible endpoint (api)")
    _flag(p, "api_key_env", help="environment variable holding the API key (api)")
    _flag(p, "num_votes", type=int, help="samples per command, voted by DFA equivalence (llm/api)")
    p.add_argument("--device", help="torch device (llm)")
    p.add_argument(
        "--no-embeddings",
        dest="embeddings",
        action="store_false",
        help="ground phrases by name and alias only (no sentence-embedding model)",
    )
    if pick:
        p.add_argument(
            "--pick",
            type=int,
            metavar="N",
            help="when the English task has several readings (they are listed), take reading N (1-based)",
        )


def _translate(
    args: argparse.Namespace, text: str, regions: Any
) -> tuple[str, str, list[str], dict[str, Any]]:
    """Translate English for the command line: (formula, English reading, translator notes,
    groundings).

    A command with several readings stops with the numbered readings unless ``--pick N``
    chooses one; ``--pick`` on a command with a single reading must be 1.
    """
    from . import nl

    pick = getattr(args, "pick", None)
    try:
        tr = nl.translate(text, regions, method=args.method, **_nl_kwargs(args))
    except nl.AmbiguousTaskError as e:
        if pick is None or not e.candidates:
            hint = " (choose one with --pick N)" if e.candidates else ""
            raise CliError(f"{e}{hint}") from None
        if not 1 <= pick <= len(e.candidates):
            raise CliError(f"--pick: must be between 1 and {len(e.candidates)} (the readings: {e})") from None
        formula, reading = e.candidates[pick - 1]
        return formula, reading, [f"reading {pick} of {len(e.candidates)} chosen with --pick"], {}
    if pick is not None and pick != 1:
        raise CliError(f"--pick: the command has a single reading, so only --pick 1 is valid (got {pick})")
    return tr.ltl, tr.english, list(tr.notes), dict(tr.groundings)


def _print_translation(formula: str, reading: str, notes: list[str]) -> None:
    say(f"formula: {formula}")
    say(f"reading: {reading}")
    for note in notes:
        say(f"note: {note}")


def _nl_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    method = getattr(args, "method", "rules")
    kwargs: dict[str, Any] = {}
    if method == "rules":
        if not getattr(args, "embeddings", True):
            kwargs["embeddings"] = False
        return kwargs
    names = {
        "model": "model",
        "base_url": "base_url",
        "api_key_env": "api_key_env",
        "num_votes": "num_samples",
    }
    if method == "llm":
        names["device"] = "device"
    for key, name in names.items():
        value = getattr(args, key, None)
        if value is not None:
            kwargs[name] = value
    return kwargs


def _resolve_task(args: argparse.Namespace, m: Any) -> tuple[Any, str | None]:
    """The task and, for English input, the translation (printed before planning)."""
    task_name = getattr(args, "task_name", None)
    if task_name is not None:
        stored = m.tasks or {}
        if task_name not in stored:
            names = ", ".join(sorted(stored)) or "none"
            raise CliError(f"--task_name: the map has no task '{task_name}' (its tasks: {names})")
        entry = stored[task_name]
        text = entry.get("ltl") if isinstance(entry, dict) else entry
        if isinstance(entry, dict) and not text:
            if not entry.get("text"):
                raise CliError(f"--task_name: task '{task_name}' has neither 'ltl' nor 'text'")
            say(f"task {task_name}: {entry['text']}")
            formula, reading, notes, _ = _translate(args, entry["text"], m)
            _print_translation(formula, reading, notes)
            return formula, formula
        from . import ltl

        formula = ltl.parse(str(text))
        ltl.check_propositions(formula, m.region_names)
        if isinstance(entry, dict) and entry.get("text"):
            say(f"task {task_name}: {entry['text']}")
        say(f"formula: {formula}")
        say(f"reading: {ltl.to_english(formula)}")
        return formula, str(formula)
    if args.task is not None:
        formula, reading, notes, _ = _translate(args, args.task, m)
        _print_translation(formula, reading, notes)
        return formula, formula
    if args.ltl is not None:
        from . import ltl

        formula = ltl.parse(args.ltl)
        ltl.check_propositions(formula, m.region_names)
        say(f"formula: {formula}")
        say(f"reading: {ltl.to_english(formula)}")
        return formula, str(formula)
    try:
        data = json.loads(Path(args.dfa).read_text())
    except OSError as e:
        raise CliError(f"cannot read DFA file '{args.dfa}': {e.strerror or e}") from None
    except json.JSONDecodeError as e:
        raise CliError(f"{args.dfa}: invalid JSON at line {e.lineno}, column {e.colno} ({e.msg})") from None
    return data, None


def _print_result(res: Any) -> None:
    say(f"status: {res.status.value}" + (f" ({res.message})" if res.message else ""))
    d = res.decomposition
    if res.route_stages:
        say(f"route: {len(res.route)} cells in {len(res.route_stages)} stages (cost {res.route_cost:.2f})")
        for k, st in enumerate(res.route_stages):
            cells = ", ".join(
                f"{c}{{{','.join(d.visit_label_names(c))}}}" if d.label_names(c) else str(c) for c in st.cells
            )
            tail = f" -> cell {st.target_cell}" if st.target_cell >= 0 else " (accepting)"
            say(f"  stage {k} (DFA state {st.dfa_state}): {cells}{tail}")
    elif res.stages:
        say(
            "goal schedule: "
            + "; ".join(
                f"{s.goal_region}"
                + (f" avoiding {', '.join(s.excluded_regions)}" if s.excluded_regions else "")
                for s in res.stages
            )
        )
    if res.solved:
        say(f"path: {len(res.path)} points, {res.path_length:.2f} m")
    t = res.timings
    say("timings: " + ", ".join(f"{k} {v * 1e3:.2f} ms" for k, v in t.items()))
    if res.tracking is not None:
        tr = res.tracking
        say(
            f"tracking: {'passed' if tr.passed else 'FAILED'} ({tr.reason}); "
            f"max cross-track {tr.max_cross_track_error:.3f} m, rms {tr.rms_cross_track_error:.3f} m, "
            f"{tr.duration_s:.1f} s"
        )


def _plan_document(res: Any, m: Any, merge: bool) -> dict[str, Any]:
    """The result JSON of ``plan --json``: :meth:`PlanResult.to_dict` plus what ``verify``
    needs to check the plan again (the map's identity, the decomposition, the DFA table) and, with
    ``record_graph``, the trees/roadmaps the viewer draws."""
    from .viewer import plan_document

    return plan_document(res, m, merge)


def cmd_plan(args: argparse.Namespace) -> int:
    from .map import Map
    from .plan import check_planner, plan

    m = Map.from_json(args.map, unknown_is_free=args.unknown_is_free or None)
    check_planner(args.planner)
    tracking = _parse_assignments(args.tracking, "--tracking")
    if tracking and not args.verify:
        raise CliError("--tracking sets options of the tracker: add --verify")
    if tracking:
        from .control import TrackingOptions

        TrackingOptions.from_kwargs(tracking)  # invalid options fail before planning
    task, _ = _resolve_task(args, m)
    progress = plan_progress()
    try:
        res = plan(
            m,
            task,
            planner=args.planner,
            high_level=args.high_level,
            seed=args.seed,
            merge=args.merge,
            max_cells=args.max_cells,
            progress=progress,
            verify=args.verify,
            tracking=tracking or None,
            **_planner_options(args),
        )
    finally:
        if progress is not None:
            progress.close()
    _print_result(res)
    if args.plot:
        from .plotting import plot_plan

        fig, ax = _new_figure(size=7.0)
        plot_plan(ax, res, trees=bool(args.record_graph))
        _save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
    doc = _plan_document(res, m, args.merge) if (args.json or args.html) else None
    if args.json:
        _write_output(args.json, json.dumps(doc, indent=1))
    if args.html:
        from .viewer import render_html, view_data

        data = view_data(doc, m)
        _write_output(args.html, render_html(data), "viewer")
    if args.export and res.solved:
        try:
            res.export(
                args.export, args.export_format, source=args.export_source, max_spacing=args.max_spacing
            )
        except ValueError as e:
            raise CliError(f"--export: {e}") from None
        say(f"wrote {args.export}")
    if not res.solved:
        return EXIT_NOT_SOLVED
    if res.tracking is not None and not res.tracking.passed:
        return EXIT_NOT_SOLVED
    return EXIT_OK


# ---------------------------------------------------------------------------------------------
# decompose, ltl2dfa, translate


def cmd_decompose(args: argparse.Namespace) -> int:
    from .map import Map

    m = Map.from_json(args.map)
    progress = plan_progress()
    try:
        d = m.decompose(
            merge=args.merge,
            max_cells=args.max_cells,
            progress=None if progress is None else (lambda share: progress("decomposition", share)),
        )
    finally:
        if progress is not None:
            progress.close()
    say(f"{d.num_cells} cells, {len(d.edges)} directed edges, free area {d.free_area:.3f} m^2")
    say(f"start cell {d.start_cell}")
    say("regions: " + ", ".join(f"{r.name} ({r.kind or 'no kind'})" for r in m.regions))
    counts: dict[str, int] = {}
    for c in range(d.num_cells):
        for name in d.label_names(c):
            counts[name] = counts.get(name, 0) + 1
    if counts:
        say("labelled cells: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    missing = list(d.regions_without_cells()) if hasattr(d, "regions_without_cells") else []
    if missing:
        say("regions without a free cell: " + ", ".join(str(r) for r in missing))
    if not args.json:
        say("(--json FILE writes every cell and edge; '-' for stdout)")
    if args.plot:
        from .plotting import plot_decomposition, plot_graph, plot_map

        fig, axes = _new_figure(2, size=7.0)
        plot_map(axes[0], m, labels=False)
        plot_decomposition(axes[0], d, labels=True, fontsize=6 if d.num_cells <= 60 else 4)
        axes[0].set_title(f"{d.num_cells} cells ({'merged' if args.merge else 'grid, as in the paper'})")
        plot_map(axes[1], m, labels=False)
        plot_graph(axes[1], d, ids=d.num_cells <= 60)
        axes[1].set_title(f"directed graph: {d.num_cells} nodes, {len(d.edges)} edges")
        _save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
    if args.json:
        bar = _progress(d.num_cells + len(d.edges), "listing")
        cells = []
        for c in d.cells:
            cells.append({"id": c.id, "rect": list(c.rect), "labels": d.label_names(c.id)})
            if bar is not None and len(cells) % 4096 == 0:
                bar.update(4096)
        edges = [{"source": e.source, "target": e.target, "portal": e.portal.tolist()} for e in d.edges]
        if bar is not None:
            bar.close()
        out = {"cells": cells, "edges": edges, "start_cell": d.start_cell, "merged": bool(args.merge)}
        _write_output(args.json, json.dumps(out, indent=1))
    return EXIT_OK


def cmd_ltl2dfa(args: argparse.Namespace) -> int:
    from . import ltl

    formula = ltl.parse(args.formula)
    letters = None
    if args.map:
        from .map import Map

        m = Map.from_json(args.map)
        ltl.check_propositions(formula, m.region_names)
        letters = [set(x) for x in m.decompose().letters()]
    dfa = ltl.to_dfa(formula, letters=letters)
    say(f"formula: {formula}")
    say(f"reading: {ltl.to_english(formula)}")
    say(
        f"DFA: {dfa.num_states} states, initial {dfa.initial}, accepting {sorted(dfa.accepting)}, "
        f"trap {dfa.trap}, {len(dfa.letters)} letters"
    )
    wrote = False
    for flag, text in (("json", dfa.to_json), ("hoa", dfa.to_hoa), ("dot", dfa.to_dot)):
        target = getattr(args, flag)
        if target:
            _write_output(target, text())
            wrote = True
    if args.plot:
        from .plotting import plot_dfa

        fig, ax = _new_figure()
        plot_dfa(ax, dfa)
        _save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
        wrote = True
    if not wrote:  # the table is the data: printed even with --quiet
        sys.stdout.write(dfa.to_json().rstrip("\n") + "\n")
    return EXIT_OK


def cmd_translate(args: argparse.Namespace) -> int:
    from .map import Map

    regions: Any = Map.from_json(args.map)
    formula, reading, notes, groundings = _translate(args, args.text, regions)
    _print_translation(formula, reading, notes)
    if groundings:
        say(
            "groundings: "
            + ", ".join(f"'{k}' -> {g.region} ({g.method}, {g.score:.2f})" for k, g in groundings.items())
        )
    return EXIT_OK


# ---------------------------------------------------------------------------------------------
# nl-eval, finetune


def cmd_nl_eval(args: argparse.Namespace) -> int:
    from .nl import evaluate

    bar = _CountBar("nl-eval")
    try:
        report = evaluate.evaluate_file(
            args.file, method=args.method, limit=args.limit, progress=bar, **_nl_kwargs(args)
        )
    finally:
        bar.close()
    say(report.summary(max_failures=args.failures))
    if args.json:
        _write_output(args.json, json.dumps(report.to_dict(), indent=1))
    return EXIT_OK


def cmd_finetune(args: argparse.Namespace) -> int:
    from .nl import finetune

    bar = _CountBar("finetune")
    progress = bar
    result = finetune.finetune(
        args.data,
        args.model,
        args.out,
        epochs=args.epochs,
        learning_rate=args.learning_rate,
        batch_size=args.batch_size,
        max_steps=args.max_steps,
        seed=args.seed,
        progress=progress,
    )
    bar.close()
    eval_loss = f", eval loss {result.eval_loss:.4f}" if result.eval_loss is not None else ""
    say(
        f"fine-tuned on {result.num_examples} examples for {result.steps} steps "
        f"in {result.train_runtime_s:.1f} s; "
        f"loss {result.first_loss:.4f} -> {result.final_loss:.4f}{eval_loss}"
    )
    say(f"model saved to {result.out_dir}")
    return EXIT_OK


# ---------------------------------------------------------------------------------------------
# verify


def _read_json(path: str, what: str) -> Any:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise CliError(f"cannot read {what} '{path}': {e.strerror or e}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise CliError(f"{path}: invalid JSON at line {e.lineno}, column {e.colno} ({e.msg})") from None


@dataclass
class StoredPlan:
    """A plan read back from ``plan --json``: what :func:`ltlplan.control.track_and_verify`
    reads of a :class:`~ltlplan.PlanResult`."""

    path: np.ndarray
    stages: list[Any]
    route: list[tuple[int, int]]
    decomposition: Any
    dfa: Any
    status: str = "solved"


def load_plan(
    map_obj: Any, doc: Any, *, task: Any = None, any_map: bool = False
) -> tuple[StoredPlan, str | None]:
    """Rebuild a plan from a ``plan --json`` document on a map.

    The DFA is rebuilt from the document's formula over the map's letters (``task``, a formula
    or DFA table, replaces it); a document without a formula uses its stored DFA table.

    Raises
    ------
    ValueError
        The document has no path or no task, the path is malformed, or the plan was made on
        another map (its recorded geometry or the path's start differ; ``any_map=True``
        accepts a changed geometry).
    """
    from .plan import resolve_task

    if not isinstance(doc, dict):
        raise CliError(
            f"plan: expected a JSON object written by 'ltlplan plan --json', got {type(doc).__name__}"
        )
    raw = doc.get("path")
    if not raw:
        status = doc.get("status", "unknown")
        raise CliError(
            f"plan: the file has no path (status {status}); only a solved plan written by "
            "'ltlplan plan --json' can be verified"
        )
    try:
        path = np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        raise CliError("plan: 'path' must be a list of [x, y] points") from None
    if path.ndim != 2 or path.shape[1] != 2 or not np.all(np.isfinite(path)):
        raise CliError(f"plan: 'path' must be a list of finite [x, y] points, got shape {path.shape}")
    info = doc.get("map") if isinstance(doc.get("map"), dict) else {}
    recorded = info.get("fingerprint")
    if recorded and recorded != map_fingerprint(map_obj) and not any_map:
        raise CliError(
            f"map mismatch: the plan was made on map '{info.get('name')}' ({info.get('source')}), whose "
            f"geometry differs from '{map_obj.name}' ({map_obj.source}); pass --any-map to verify it "
            "on this map anyway"
        )
    sx, sy = map_obj.start
    if float(np.hypot(path[0, 0] - sx, path[0, 1] - sy)) > 1e-6:
        raise CliError(
            f"map mismatch: the path starts at ({path[0, 0]:g}, {path[0, 1]:g}) but the map's start is "
            f"({sx:g}, {sy:g}); the plan was made for another map"
        )
    merge = doc.get("merge", (doc.get("options") or {}).get("merge", True))
    visit_depth = (doc.get("options") or {}).get("visit_depth")
    try:
        d = map_obj.decompose(merge=bool(merge), visit_depth=visit_depth)
    except ValueError as e:
        raise CliError(f"plan: options.{e}") from None
    formula = doc.get("formula")
    if task is None:
        task = formula if formula else doc.get("dfa")
    if not task:
        raise CliError(
            "plan: the file has neither a 'formula' nor a 'dfa' table; pass the task with --ltl FORMULA "
            "or --dfa FILE"
        )
    dfa, formula = resolve_task(task, map_obj, d)
    stages = []
    for k, st in enumerate(doc.get("stages") or []):
        try:
            pts = np.asarray(st.get("path") or [], dtype=float).reshape(-1, 2)
        except (AttributeError, TypeError, ValueError):
            raise CliError(
                f"plan: stages[{k}] must be an object whose 'path' is a list of [x, y] points"
            ) from None
        stages.append(SimpleNamespace(index=k, path=pts))
    try:
        route = [(int(c), int(q)) for c, q in (doc.get("route") or [])]
    except (TypeError, ValueError):
        raise CliError("plan: 'route' must be a list of [cell, dfa_state] pairs") from None
    if any(not 0 <= c < d.num_cells for c, _ in route):
        route = []  # cell IDs of another decomposition: informational only, drop them
    return StoredPlan(path=path, stages=stages, route=route, decomposition=d, dfa=dfa), formula


def check_planned_path(plan: StoredPlan) -> tuple[list[str], list[list[str]]]:
    """Failures of the planned path itself (exact collision check, label trace on the DFA)
    and its label trace."""
    d = plan.decomposition
    failures: list[str] = []
    hit = d.first_collision(np.ascontiguousarray(plan.path), 0.0)
    if hit is not None:
        i, o = int(hit[0]), int(hit[1])
        what = f"obstacle '{d.map.obstacles[o].name}'" if o >= 0 else "the workspace boundary"
        failures.append(f"planned path: segment {i} touches {what}")
    from .labels import visit_run

    cells = [int(c) for c in d.trace_polyline(np.ascontiguousarray(plan.path))]
    trace = [list(d.visit_label_names(c)) for c in cells if c >= 0]
    if -1 in cells:
        failures.append("planned path: leaves the free cells")
    elif not visit_run(plan.dfa, trace)[1]:
        failures.append("planned path: its label trace is not accepted by the task's DFA")
    return failures, trace


def _compress_trace(trace: Sequence[Sequence[str]]) -> str:
    out: list[str] = []
    for letter in trace:
        text = "{" + ",".join(letter) + "}"
        if not out or out[-1] != text:
            out.append(text)
    return " ".join(out)


def cmd_verify(args: argparse.Namespace) -> int:
    from .control import track_and_verify
    from .map import Map

    m = Map.from_json(args.map)
    doc = _read_json(args.plan, "plan file")
    task: Any = None
    if args.ltl is not None:
        task = args.ltl
    elif args.dfa is not None:
        task = _read_json(args.dfa, "DFA file")
    stored, formula = load_plan(m, doc, task=task, any_map=args.any_map)
    options: dict[str, Any] = {}
    recorded = doc.get("tracking")
    if isinstance(recorded, dict) and isinstance(recorded.get("options"), dict):
        options.update(recorded["options"])  # verify as the plan was verified
    options.update(_parse_assignments(args.tracking, "--tracking"))
    length = float(np.sum(np.linalg.norm(np.diff(stored.path, axis=0), axis=1)))
    say(f"plan: {len(stored.path)} points, {length:.2f} m" + (f"; task {formula}" if formula else ""))
    path_failures, trace = check_planned_path(stored)
    if path_failures:
        for f in path_failures:
            say(f)
    else:
        say(f"planned path: collision-free, label trace {_compress_trace(trace)} accepted")
    report = track_and_verify(stored, **options)
    say(report.summary())
    for f in report.failures:
        say(f"  - {f}")
    say(f"driven trajectory: label trace {_compress_trace(report.label_trace)}")
    passed = report.passed and not path_failures
    if args.json:
        out = {
            "passed": passed,
            "formula": formula,
            "planned_path": {"passed": not path_failures, "failures": path_failures, "label_trace": trace},
            "tracking": report.to_dict(arrays=args.arrays),
        }
        _write_output(args.json, json.dumps(out, indent=1))
    if args.plot:
        from matplotlib.figure import Figure

        from .control import plot_cross_track_error, plot_tracking

        fig = Figure(figsize=(12, 6))
        axes = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1, 1.2]})
        plot_tracking(axes[0], report, map=m)
        plot_cross_track_error(axes[1], report)
        axes[1].set_title("cross-track error", fontsize=9)
        _save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
    say("verification " + ("PASSED" if passed else "FAILED"))
    return EXIT_OK if passed else EXIT_NOT_SOLVED


# ---------------------------------------------------------------------------------------------
# batch


def cmd_batch(args: argparse.Namespace) -> int:
    from .batch import run_batch

    bar = _CountBar("batch")
    try:
        summary = run_batch(
            args.problems,
            args.out,
            workers=args.workers,
            executor=args.executor,
            include_path=args.path,
            progress=bar,
        )
    finally:
        bar.close()
    say(summary)
    say(f"results in {args.out}")
    return EXIT_OK if summary.errors == 0 and summary.verification_failed == 0 else EXIT_NOT_SOLVED


# ---------------------------------------------------------------------------------------------
# view


def cmd_view(args: argparse.Namespace) -> int:
    from .map import Map
    from .viewer import render_html, view_data

    doc = _read_json(args.result, "result file")
    if not isinstance(doc, dict) or "status" not in doc:
        raise CliError(f"{args.result}: not a result written by 'ltlplan plan --json' (no 'status')")
    info = doc.get("map") if isinstance(doc.get("map"), dict) else {}
    map_path = args.map
    if map_path is None:
        source = info.get("source")
        if not source:
            raise CliError(f"{args.result}: the result does not name its map; pass --map MAP")
        candidates = [Path(source), Path(args.result).resolve().parent / source]
        found = next((c for c in candidates if c.is_file()), None)
        if found is None:
            raise CliError(f"the result's map '{source}' was not found; pass --map MAP")
        map_path = str(found)
    m = Map.from_json(map_path)
    recorded = info.get("fingerprint")
    if recorded and recorded != map_fingerprint(m) and not args.any_map:
        raise CliError(
            f"map mismatch: the result was made on map '{info.get('name')}' ({info.get('source')}), whose "
            f"geometry differs from '{m.name}' ({map_path}); pass --any-map to draw it on this map anyway"
        )
    if args.ltl is not None:  # the task, for a result that does not hold it (e.g. from ltlplan-run)
        doc = {**doc, "formula": args.ltl, "dfa": None}
    elif args.dfa is not None:
        doc = {**doc, "dfa": _read_json(args.dfa, "DFA file")}
    data = view_data(doc, m, max_tree_edges=args.max_tree_edges, max_frames=args.max_frames, title=args.title)
    _write_output(args.out, render_html(data), "viewer")
    for note in data["notes"]:
        say(f"note: {note}")
    return EXIT_OK


# ---------------------------------------------------------------------------------------------
# demo


def cmd_demo(args: argparse.Namespace) -> int:
    from .demo import DEFAULT_MAP, run_demo

    bar = _CountBar("demo")
    progress = bar
    try:
        report = run_demo(
            args.map or DEFAULT_MAP,
            args.out,
            planners=args.planners,
            high_levels=args.high_levels,
            trials=args.trials,
            seed=args.seed,
            dpi=args.dpi,
            figures=args.figures,
            viewer=args.viewer,
            palette=args.palette,
            progress=progress,
        )
    finally:
        bar.close()
    say(report.summary())
    for p in report.files:
        say(f"wrote {p}")
    return EXIT_OK if report.reproduced else EXIT_NOT_SOLVED


# ---------------------------------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    ap = _Parser(
        prog="ltlplan",
        description="Motion planning from LTLf tasks given in English or LTL.",
        epilog="Exit status: 0 success, 1 not solved / verification failed, 2 invalid input. "
        "See docs/cli.md.",
    )
    from . import __version__

    ap.add_argument("--debug", action="store_true", help="show tracebacks")
    ap.add_argument("--version", action="version", version=f"ltlplan {__version__}")
    ap.add_argument(
        "-q", "--quiet", action="store_true", help="no messages and no progress bars (errors and data only)"
    )
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)

    p = sub.add_parser(
        "plan",
        help="plan a path for a task on a map",
        description="Plan a collision-free path whose visited regions satisfy the task.",
        epilog='example: ltlplan plan examples/paper.json --task "Go to g1 or g2 first, then to g3, '
        'and finally to g4." --verify --plot out.png',
        formatter_class=fmt,
    )
    p.add_argument("map", help="map JSON file")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--task", help="the task in English (translated first; the formula is printed)")
    g.add_argument("--ltl", help="the task as an LTLf formula")
    g.add_argument("--dfa", help="the task as a DFA table file (ltlplan.dfa JSON)")
    _flag(
        g, "task_name", metavar="NAME", help='a task stored in the map\'s "tasks" (its LTL, else its English)'
    )
    _add_planner_flags(p)
    _add_nl_flags(p, pick=True)
    p.add_argument("--verify", action="store_true", help="drive the path with the PID tracker and verify it")
    p.add_argument("--plot", metavar="FILE", help="write a figure (PNG/SVG/PDF)")
    p.add_argument(
        "--json",
        metavar="FILE",
        help="write the result JSON (read by 'ltlplan verify' and 'ltlplan view'; '-' for stdout)",
    )
    p.add_argument("--html", metavar="FILE", help="write the interactive viewer page ('-' for stdout)")
    p.add_argument(
        "--unknown_is_free", action="store_true", help="grid maps: unknown pixels are free, not obstacles"
    )
    p.add_argument("--export", metavar="FILE", help="write the path (CSV, JSON, nav_msgs/Path YAML)")
    p.add_argument("--export_format", choices=("csv", "json", "nav_path"), help="default: from FILE's suffix")
    p.add_argument(
        "--export_source",
        choices=("path", "trajectory"),
        default="path",
        help="the planned path (default) or the driven trajectory (needs --verify)",
    )
    p.add_argument("--max_spacing", type=float, metavar="M", help="exported waypoints at most M metres apart")
    p.set_defaults(func=cmd_plan)

    p = sub.add_parser(
        "decompose",
        help="decompose a map into labelled cells",
        description="Print a summary of the cell decomposition; --json writes every cell and edge.",
    )
    p.add_argument("map")
    p.add_argument("--no-merge", dest="merge", action="store_false", help="the paper's unmerged grid")
    _flag(p, "max_cells", type=int, help="refuse a decomposition with more cells (default 4000000; 0: none)")
    p.add_argument("--plot", metavar="FILE", help="write a figure of the cells and the directed graph")
    p.add_argument("--json", metavar="FILE", help="write every cell and edge as JSON ('-' for stdout)")
    p.set_defaults(func=cmd_decompose)

    p = sub.add_parser(
        "view",
        help="write an interactive HTML viewer of a plan",
        description="Write one self-contained HTML page (inline SVG and script, nothing from the network) "
        "showing a result written by 'ltlplan plan --json': map, cells, route by stage, trees, paths, the "
        "driven trajectory with a time slider, and the DFA.",
        epilog="example: ltlplan view result.json -o plan.html",
    )
    p.add_argument("result", help="result JSON written by 'ltlplan plan --json'")
    p.add_argument("--map", help="map JSON file (default: the map the result names)")
    p.add_argument("-o", "--out", required=True, metavar="FILE", help="HTML file to write ('-' for stdout)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--ltl", help="the task, for a result without one (e.g. written by ltlplan-run)")
    g.add_argument("--dfa", help="the task as a DFA table file, for a result without one")
    p.add_argument("--title", help="page title (default: map name and formula)")
    _flag(
        p, "max_tree_edges", type=int, default=20000, help="tree/roadmap edges drawn at most (default 20000)"
    )
    _flag(p, "max_frames", type=int, default=1500, help="animation frames at most (default 1500)")
    _flag(p, "any_map", action="store_true", help="draw the result even if the map's geometry changed")
    p.set_defaults(func=cmd_view)

    p = sub.add_parser("ltl2dfa", help="translate an LTLf formula to a DFA")
    p.add_argument("formula")
    p.add_argument("--map", help="build the DFA over this map's letters (and check its propositions)")
    p.add_argument("--json", metavar="FILE", help="write the ltlplan.dfa JSON table ('-' for stdout)")
    p.add_argument("--hoa", metavar="FILE", help="write HOA v1 ('-' for stdout)")
    p.add_argument("--dot", metavar="FILE", help="write graphviz DOT ('-' for stdout)")
    p.add_argument("--plot", metavar="FILE", help="draw the DFA (graphviz when 'dot' is installed)")
    p.set_defaults(func=cmd_ltl2dfa)

    p = sub.add_parser("translate", help="translate an English task to LTL for a map")
    p.add_argument("text")
    p.add_argument("--map", required=True)
    _add_nl_flags(p, pick=True)
    p.set_defaults(func=cmd_translate)

    p = sub.add_parser(
        "verify",
        help="verify a stored plan: drive it with the PID tracker and check the task",
        description="Read a result written by 'ltlplan plan --json', rebuild the task's DFA over the "
        "map, check the planned path, drive the robot along it and verify the driven trajectory.",
        epilog="exit status: 0 passed, 1 failed, 2 invalid input (missing file, no path or task, "
        "another map)",
    )
    p.add_argument("map", help="map JSON file the plan was made on")
    p.add_argument("plan", help="result JSON written by 'ltlplan plan --json'")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--ltl", help="verify against this formula instead of the plan's")
    g.add_argument("--dfa", help="verify against this DFA table file instead of the plan's task")
    p.add_argument(
        "--tracking", action="append", metavar="KEY=VALUE", help="tracker option (repeatable), e.g. kp=4"
    )
    _flag(p, "any_map", action="store_true", help="verify even if the map's geometry changed since planning")
    p.add_argument("--json", metavar="FILE", help="write the verification report ('-' for stdout)")
    p.add_argument("--arrays", action="store_true", help="include the per-pose arrays in --json")
    p.add_argument("--plot", metavar="FILE", help="draw the driven trajectory and the cross-track error")
    p.set_defaults(func=cmd_verify)

    from .plan import HIGH_LEVEL, PLANNERS

    p = sub.add_parser(
        "demo",
        help="reproduce the paper's two simulations (figures and a table)",
        description="Plan the paper's tasks (the map's 'tasks') with each planner, with and without "
        "the high-level planner, verify every path with the PID tracker, and write figures, a "
        "table (Markdown, CSV, JSON), one viewer page per configuration and index.html to --out.",
    )
    p.add_argument("--map", help="map with 'tasks' (default examples/paper.json)")
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument(
        "--planners",
        nargs="+",
        default=["rrt", "prm"],
        metavar="PLANNER",
        help=f"low-level planners (default rrt prm; any of {', '.join(PLANNERS)})",
    )
    _flag(
        p,
        "high_levels",
        nargs="+",
        default=list(HIGH_LEVEL),
        choices=HIGH_LEVEL,
        metavar="HIGH_LEVEL",
        help="route searches; 'none' is the goal-scheduling baseline (default dijkstra bfs none)",
    )
    p.add_argument("--trials", type=int, default=10, help="seeds per configuration (default 10)")
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument("--dpi", type=int, default=100, help="figure resolution (default 100)")
    p.add_argument("--no-figures", dest="figures", action="store_false", help="write no PNG figures")
    p.add_argument(
        "--no-viewer",
        dest="viewer",
        action="store_false",
        help="write no viewer pages (default: one per configuration, linked from index.html)",
    )
    p.add_argument(
        "--truecolor",
        dest="palette",
        action="store_false",
        help="store full-colour PNGs (default: a 256-colour palette, a third of the size)",
    )
    p.set_defaults(func=cmd_demo)

    p = sub.add_parser(
        "batch",
        help="plan many problems from a JSON Lines file, in parallel and resumable",
        description='Each line of PROBLEMS is one problem: {"id", "map", "ltl" | "task" | '
        '"dfa", and plan() keywords such as "planner", "seed"}. Results are appended to --out '
        "one line per problem; a rerun skips the ids already there.",
    )
    p.add_argument("problems", help="problems file (JSON Lines)")
    p.add_argument("--out", required=True, help="results file (JSON Lines, appended)")
    p.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="parallel workers (default: CPUs)"
    )
    p.add_argument("--executor", default="process", help="process (default), ray or dask")
    p.add_argument("--no-path", dest="path", action="store_false", help="leave the paths out of the results")
    p.set_defaults(func=cmd_batch)

    p = sub.add_parser("nl-eval", help="measure the English translator on a JSONL file")
    p.add_argument("file")
    _add_nl_flags(p)
    p.add_argument("--limit", type=int)
    p.add_argument(
        "--failures", type=int, default=15, metavar="N", help="failures of each kind to print (default 15)"
    )
    p.add_argument("--json", metavar="FILE", help="write the full report ('-' for stdout)")
    p.set_defaults(func=cmd_nl_eval)

    p = sub.add_parser("finetune", help="fine-tune a causal LM on English->LTL pairs")
    p.add_argument("data", help="JSONL with text, ltl, props")
    p.add_argument("--model", required=True, help="base model directory")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--epochs", type=float, default=3.0)
    _flag(p, "learning_rate", type=float, default=5e-5)
    _flag(p, "batch_size", type=int, default=8)
    _flag(p, "max_steps", type=int, default=-1)
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=cmd_finetune)
    for sp in sub.choices.values():  # --quiet after the command name too
        sp.add_argument(
            "-q", "--quiet", action="store_true", default=argparse.SUPPRESS, help=argparse.SUPPRESS
        )
    return ap


_FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp", "pgf")


def _check_outputs(args: argparse.Namespace) -> None:
    """Output files must go to existing folders, figures to a format matplotlib writes;
    checked before any work is done."""
    flags = (
        ("plot", "json", "hoa", "dot", "html", "out")
        if args.command == "view"
        else ("plot", "json", "hoa", "dot", "html")
    )
    to_stdout = [f for f in flags if getattr(args, f, None) == "-"]
    if "plot" in to_stdout:
        raise CliError("--plot -: a figure cannot go to stdout; give a file name (.png, .svg, .pdf)")
    if len(to_stdout) > 1:
        raise CliError("only one output can be '-' (stdout): " + ", ".join(f"--{f} -" for f in to_stdout))
    for flag in flags:
        target = getattr(args, flag, None)
        if not target or target == "-" or not isinstance(target, str):
            continue
        folder = Path(target).parent
        if str(folder) and not folder.is_dir():
            raise CliError(f"--{flag} {target}: the folder '{folder}' does not exist")
        if Path(target).is_dir():
            raise CliError(f"--{flag} {target}: is a folder; give a file name")
        if flag == "plot":
            fmt = Path(target).suffix.lstrip(".").lower()
            if fmt and fmt not in _FIGURE_FORMATS:
                raise CliError(f"--plot {target}: unknown figure format '.{fmt}'; use .png, .svg or .pdf")


def _show_warning(
    message: Any, category: Any, filename: str, lineno: int, file: Any = None, line: Any = None
) -> None:
    print(f"ltlplan: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 not solved / failed, 2 bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, or a usage error (already printed in one line)
        return int(e.code) if isinstance(e.code, int) else EXIT_BAD_INPUT
    func: Callable[[argparse.Namespace], int] = args.func
    _Messages.quiet = bool(getattr(args, "quiet", False))
    _Messages.to_stderr = False
    try:
        _check_outputs(args)
        _Messages.to_stderr = any(getattr(args, f, None) == "-" for f in ("json", "hoa", "dot", "html")) or (
            args.command == "view" and args.out == "-"
        )
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return func(args)
    except KeyboardInterrupt:
        print("ltlplan: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into e.g. head
        return EXIT_OK
    except (ValueError, KeyError, OSError, ImportError, TypeError) as e:
        if args.debug:
            raise
        msg = e.args[0] if isinstance(e, KeyError) and e.args else str(e)
        print(f"ltlplan: error: {msg}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
