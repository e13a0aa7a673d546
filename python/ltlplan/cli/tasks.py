"""The task of a command: English (translated, with ``--pick`` among several readings), an
LTLf formula, a DFA table file or a task stored in the map."""

from __future__ import annotations

import argparse
from typing import Any

from .. import ltl
from ..map import Map
from ..stored import read_json
from .common import CliError, say


def translate(
    args: argparse.Namespace, text: str, regions: Any
) -> tuple[str, str, list[str], dict[str, Any]]:
    """Translate English for the command line: (formula, English reading, translator notes,
    groundings).

    A command with several readings stops with the numbered readings unless ``--pick N``
    chooses one; ``--pick`` on a command with a single reading must be 1.
    """
    from .. import nl

    pick = getattr(args, "pick", None)
    try:
        tr = nl.translate(text, regions, method=args.method, **nl_kwargs(args))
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


def print_translation(formula: str, reading: str, notes: list[str]) -> None:
    say(f"formula: {formula}")
    say(f"reading: {reading}")
    for note in notes:
        say(f"note: {note}")


def nl_kwargs(args: argparse.Namespace) -> dict[str, Any]:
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


def _parsed(text: str, m: Map) -> tuple[ltl.Formula, str]:
    formula = ltl.parse(text)
    ltl.check_propositions(formula, m.region_names)
    return formula, str(formula)


def _print_parsed(formula: ltl.Formula) -> None:
    say(f"formula: {formula}")
    say(f"reading: {ltl.to_english(formula)}")


def _translated(args: argparse.Namespace, text: str, m: Map) -> tuple[str, str]:
    formula, reading, notes, _ = translate(args, text, m)
    print_translation(formula, reading, notes)
    return formula, formula


def resolve_task(args: argparse.Namespace, m: Map) -> tuple[Any, str | None]:
    """The task (formula text, formula or DFA table) and its formula text (``None`` for a
    table); for English input the translation is printed before planning."""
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
            return _translated(args, str(entry["text"]), m)
        formula, formula_text = _parsed(str(text), m)
        if isinstance(entry, dict) and entry.get("text"):
            say(f"task {task_name}: {entry['text']}")
        _print_parsed(formula)
        return formula, formula_text
    if args.task is not None:
        return _translated(args, args.task, m)
    if args.ltl is not None:
        formula, formula_text = _parsed(args.ltl, m)
        _print_parsed(formula)
        return formula, formula_text
    return read_json(args.dfa, "DFA file"), None
