"""What the held-out set generators (``make_heldout*.py``) share: the reference formulas of
the conventions of ``../nl_challenge/README.md`` (counts of separate entries, the ordered
and strictly ordered patterns, "b right after a, and only then", "unless" as the weak
until) and the writer of a set's JSONL file."""

from __future__ import annotations

import json
from pathlib import Path


def at_least(a: str, n: int) -> str:
    f = f"F {a}"
    for _ in range(n - 1):
        f = f"F({a} & F(!{a} & {f}))"
    return f


def at_most(a: str, n: int) -> str:
    return f"!({at_least(a, n + 1)})"


def exactly(a: str, n: int) -> str:
    return f"({at_least(a, n)}) & {at_most(a, n)}"


def avoid_until(b: str, a: str) -> str:
    """b not entered until a (the strong until: a is reached)."""
    return f"(!{b} U {a})"


def ordered(a: str, b: str) -> str:
    """b, but not before a."""
    return f"{avoid_until(b, a)} & F {b}"


def strict(a: str, b: str) -> str:
    """a and then b, each only once before the next."""
    return f"{ordered(a, b)} & (!{a} U ({a} U {avoid_until(a, b)}))"


def right_after_only(a: str, b: str) -> str:
    return f"G(({a} -> X {b}) & (X {b} -> {a}))"


def stay_not_before(a: str, b: str) -> str:
    """go to a and stay there, but not before b."""
    return f"{avoid_until(a, b)} & F G {a}"


def unless(b: str, a: str) -> str:
    """do not enter b unless a has been visited: the weak until ``!b W a``."""
    return f"{avoid_until(b, a)} | G !{b}"


def write_set(lines: list[tuple[str, str, str | None, list]], prefix: str, out: Path) -> None:
    """Write ``(construction, text, ltl or None for a refusal, regions)`` lines as JSONL,
    with ids ``{prefix}-{construction}-{n:03d}``."""
    counts: dict[str, int] = {}
    rows = []
    for construction, text, ltl, regions in lines:
        counts[construction] = counts.get(construction, 0) + 1
        row = {"id": f"{prefix}-{construction}-{counts[construction]:03d}", "construction": construction,
               "text": text, "ltl": ltl, "regions": regions}
        if ltl is None:
            row["expect"] = "refuse"
        rows.append(row)
    out.write_text("".join(json.dumps(r, ensure_ascii=False) + "\n" for r in rows), encoding="utf-8")
    print(len(rows), "lines")
