"""Synthetic (English, LTLf) training pairs from the task-pattern grammar.

Every pattern of the offline translator has a formula builder and many paraphrase
templates (our own text); region names are rendered the way people say them
("blue_room" -> "the blue room", "g1" -> "goal 1", "landmark_2" -> "landmark two").
The pairs train the LLM front end (:mod:`ltlplan.nl.finetune`) and test the rule
translator on sentences it was not written from.

>>> pairs = generate_pairs(3, seed=0)
>>> sorted(pairs[0])
['ltl', 'pattern', 'props', 'text']
"""

from __future__ import annotations

import json
import os
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .grounding import coerce_regions
from .lexicon import WORD_OF_NUMBER, WORD_OF_ORDINAL

__all__ = ["DEFAULT_REGIONS", "PATTERNS", "generate_pairs", "render_region", "write_jsonl"]

DEFAULT_REGIONS: tuple[str, ...] = (
    "kitchen",
    "office",
    "hall",
    "lab",
    "garage",
    "lobby",
    "library",
    "warehouse",
    "dock",
    "g1",
    "g2",
    "g3",
    "g4",
    "g5",
    "landmark_1",
    "landmark_2",
    "landmark_3",
    "blue_room",
    "red_room",
    "green_room",
    "yellow_room",
    "first_floor",
    "second_floor",
    "charging_station",
    "loading_bay",
)



def render_region(name: str, rng: random.Random) -> str:
    """A way a person could name the region ``name`` in a command."""
    parts = name.split("_")
    if len(parts) == 1 and name[:1].isalpha() and name[1:].isdigit():
        n = int(name[1:])
        prefix = {"g": "goal", "r": "room", "l": "landmark", "w": "waypoint"}.get(name[0], name[0])
        return rng.choice([name, name, f"{prefix} {n}", f"{prefix} {WORD_OF_NUMBER.get(n, n)}"])
    if len(parts) == 2 and parts[1].isdigit():
        n = int(parts[1])
        return rng.choice(
            [f"{parts[0]} {n}", f"{parts[0]} {WORD_OF_NUMBER.get(n, n)}", f"the {WORD_OF_ORDINAL.get(n, n)} {parts[0]}"]
        )
    words = " ".join(parts)
    return rng.choice([f"the {words}", f"the {words}", words])


@dataclass(frozen=True)
class Pattern:
    """A task pattern: how many regions it uses, its formula and its paraphrases."""

    name: str
    arity: int
    formula: Callable[[Sequence[str]], str]
    templates: tuple[str, ...]


def _seq(names: Sequence[str]) -> str:
    out = names[-1]
    for n in reversed(names[:-1]):
        out = f"{n} & F {out}" if " " not in out else f"{n} & F({out})"
    return f"F({out})" if len(names) > 1 else f"F {out}"


def _atleast(a: str, n: int) -> str:
    f = f"F {a}"
    for _ in range(n - 1):
        f = f"F({a} & F(!{a} & {f}))"
    return f


PATTERNS: tuple[Pattern, ...] = (
    Pattern(
        "visit",
        1,
        lambda r: f"F {r[0]}",
        (
            "go to {a}",
            "visit {a}",
            "navigate to {a}",
            "head to {a}",
            "reach {a}",
            "make your way to {a}",
            "please move to {a}",
            "get to {a}",
            "travel to {a}",
            "your goal is to reach {a}",
            "drive over to {a}",
            "could you go to {a}?",
            "proceed to {a}.",
            "end up at {a}",
        ),
    ),
    Pattern(
        "sequence",
        2,
        lambda r: _seq(r),
        (
            "go to {a}, then {b}",
            "visit {a} and then {b}",
            "first {a}, then {b}",
            "go to {b} after visiting {a}",
            "reach {b} via {a}",
            "go through {a} to get to {b}",
            "visit {a} before {b}",
            "once you have reached {a}, go to {b}",
            "head to {a}; after that go to {b}",
            "go to {b} by way of {a}",
            "start with {a} and continue to {b}",
            "pass through {a} on your way to {b}",
            "go to {a}. then go to {b}.",
            "travel to {b}, passing through {a} first",
        ),
    ),
    Pattern(
        "sequence3",
        3,
        lambda r: _seq(r),
        (
            "go to {a}, then {b}, and finally {c}",
            "visit {a}, {b} and {c} in this order",
            "first {a}, next {b}, lastly {c}",
            "go to {a} then {b} then {c}",
            "visit {a}; afterwards visit {b}; finally go to {c}",
            "go to {c} after visiting {a} and then {b}",
            "head to {a}, continue to {b} and end at {c}",
        ),
    ),
    Pattern(
        "choice",
        2,
        lambda r: f"F({r[0]} | {r[1]})",
        (
            "go to {a} or {b}",
            "visit either {a} or {b}",
            "reach one of {a} and {b}",
            "go to {a} or to {b}, whichever you like",
            "get to either {a} or {b}",
        ),
    ),
    Pattern(
        "coverage",
        2,
        lambda r: f"F {r[0]} & F {r[1]}",
        (
            "visit {a} and {b} in any order",
            "go to both {a} and {b}",
            "make sure to visit {a} and {b}",
            "visit all of {a} and {b}",
            "reach {a} and {b}, order does not matter",
        ),
    ),
    Pattern(
        "avoid",
        1,
        lambda r: f"G !{r[0]}",
        (
            "never enter {a}",
            "avoid {a}",
            "stay away from {a}",
            "do not go through {a}",
            "keep out of {a} at all times",
            "you must never visit {a}",
            "don't ever go into {a}",
        ),
    ),
    Pattern(
        "reach_avoid",
        2,
        lambda r: f"F {r[1]} & G !{r[0]}",
        (
            "go to {b} without passing {a}",
            "reach {b} while avoiding {a}",
            "go to {b} but stay away from {a}",
            "avoid {a} and go to {b}",
            "get to {b}, never entering {a}",
            "go to {b} and do not go through {a}",
            "navigate to {b} avoiding {a}",
            "make your way to {b} without entering {a}",
        ),
    ),
    Pattern(
        "avoid_until",
        2,
        lambda r: f"!{r[0]} U {r[1]}",
        (
            "avoid {a} until you reach {b}",
            "stay out of {a} until you have visited {b}",
            "keep away from {a} until you have been to {b}",
            "until you reach {b}, avoid {a}",
            "avoid {a} as long as you have not visited {b}",
        ),
    ),
    Pattern(
        "ordered",
        2,
        lambda r: f"(!{r[0]} U {r[1]}) & F {r[0]}",
        (
            "do not enter {a} before {b}",
            "don't visit {a} until you get to {b}",
            "do not go to {a} before visiting {b}",
            "go to {a}, but not before you have been to {b}",
        ),
    ),
    Pattern(
        "stay_reach",
        2,
        lambda r: f"F {r[1]} & G {r[0]}",
        (
            "stay in {a} and go to {b}",
            "go to {b} without leaving {a}",
            "remain in {a} while going to {b}",
            "go to {b} but never leave {a}",
            "while staying inside {a}, reach {b}",
        ),
    ),
    Pattern(
        "stay_until",
        2,
        lambda r: f"{r[0]} U {r[1]}",
        (
            "stay in {a} until you reach {b}",
            "remain in {a} until you get to {b}",
            "do not leave {a} until you reach {b}",
            "keep inside {a} until you arrive at {b}",
        ),
    ),
    Pattern(
        "reach_stay",
        1,
        lambda r: f"F G {r[0]}",
        (
            "go to {a} and stay there",
            "reach {a} and remain there forever",
            "eventually stay in {a} forever",
            "go to {a} and never leave it",
            "get to {a} and stay there until the end",
        ),
    ),
    Pattern(
        "patrol",
        2,
        lambda r: f"G F {r[0]} & G F {r[1]}",
        (
            "keep visiting {a} and {b}",
            "patrol {a} and {b}",
            "visit {a} and {b} infinitely often",
            "repeatedly go to {a} and {b}",
            "keep going back and forth between {a} and {b}",
        ),
    ),
    Pattern(
        "response",
        2,
        lambda r: f"G({r[0]} -> F {r[1]})",
        (
            "whenever you visit {a}, go to {b} afterwards",
            "every time you reach {a}, visit {b} later",
            "if you enter {a}, you must go to {b} afterwards",
            "each time you pass {a}, go to {b} at some point after",
        ),
    ),
    Pattern(
        "immediate_response",
        2,
        lambda r: f"G({r[0]} -> X {r[1]})",
        (
            "whenever you reach {a}, go to {b} immediately",
            "each time you are in {a}, move to {b} at the next step",
            "every time you visit {a}, go to {b} right away",
        ),
    ),
    Pattern(
        "future_avoidance",
        2,
        lambda r: f"G({r[0]} -> G !{r[1]})",
        (
            "after visiting {a}, never enter {b}",
            "once you have been to {a}, avoid {b}",
            "never go to {b} after you have visited {a}",
            "once {a} is reached, stay away from {b}",
        ),
    ),
    Pattern(
        "at_least",
        1,
        lambda r: _atleast(r[0], 2),
        (
            "visit {a} at least twice",
            "go to {a} at least 2 times",
            "enter {a} no fewer than two times",
        ),
    ),
    Pattern(
        "at_most",
        1,
        lambda r: f"!{_atleast(r[0], 2)}",
        (
            "visit {a} at most once",
            "go to {a} no more than once",
            "enter {a} at most one time",
        ),
    ),
    Pattern(
        "sequence_avoid",
        3,
        lambda r: f"{_seq(r[:2])} & G !{r[2]}",
        (
            "go to {a}, then {b}, avoiding {c}",
            "visit {a} and then {b} while never entering {c}",
            "first {a}, then {b}; stay away from {c} the whole time",
        ),
    ),
    Pattern(
        "choice_sequence",
        3,
        lambda r: f"F(({r[0]} | {r[1]}) & F {r[2]})",
        (
            "go to {a} or {b} first, then to {c}",
            "go through {a} or {b} to get to {c}",
            "visit either {a} or {b}, and then {c}",
        ),
    ),
)


def generate_pairs(
    n: int,
    *,
    seed: int = 0,
    regions: Any = None,
    patterns: Sequence[str] | None = None,
) -> list[dict[str, Any]]:
    """``n`` random (text, formula) pairs.

    Parameters
    ----------
    n : int
        Number of pairs.
    seed : int
        Random seed (same seed, same pairs).
    regions : map or list, optional
        Region names to draw from (default :data:`DEFAULT_REGIONS`).
    patterns : list of str, optional
        Restrict to these pattern names (see :data:`PATTERNS`).

    Returns
    -------
    list of dict
        ``{"text", "ltl", "props", "pattern"}``; ``props`` lists the map's regions
        offered to the translator (the formula's plus distractors).
    """
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    names = [r.name for r in coerce_regions(regions)] if regions is not None else list(DEFAULT_REGIONS)
    pats = [p for p in PATTERNS if patterns is None or p.name in patterns]
    if patterns is not None and len(pats) != len(set(patterns)):
        known = ", ".join(p.name for p in PATTERNS)
        raise ValueError(f"patterns: unknown name in {list(patterns)}; known: {known}")
    pats = [p for p in pats if p.arity <= len(names)]
    if not pats:
        raise ValueError("regions: too few regions for any pattern")
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        p = rng.choice(pats)
        chosen = rng.sample(names, p.arity)
        tmpl = rng.choice(p.templates)
        slots = dict(zip("abc"[: len(chosen)], (render_region(c, rng) for c in chosen), strict=True))
        text = tmpl.format(**slots)
        if rng.random() < 0.3:
            text = text[0].upper() + text[1:]
        if rng.random() < 0.3 and not text.endswith((".", "?", "!")):
            text += "."
        distract = rng.sample([x for x in names if x not in chosen], min(2, len(names) - len(chosen)))
        props = sorted(set(chosen) | set(distract))
        out.append({"text": text, "ltl": p.formula(chosen), "props": props, "pattern": p.name})
    return out


def write_jsonl(pairs: Sequence[dict[str, Any]], path: str | os.PathLike[str]) -> None:
    """Write pairs as JSONL (one object a line)."""
    Path(path).write_text("".join(json.dumps(p) + "\n" for p in pairs), encoding="utf-8")
