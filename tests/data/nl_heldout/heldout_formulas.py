"""Reference formulas shared by the held-out set generators (the conventions of
``../nl_challenge/README.md``): counts of separate entries, the ordered and strictly ordered
patterns, "b right after a, and only then", and "unless" as the weak until."""

from __future__ import annotations


def at_least(a: str, n: int) -> str:
    f = f"F {a}"
    for _ in range(n - 1):
        f = f"F({a} & F(!{a} & {f}))"
    return f


def at_most(a: str, n: int) -> str:
    return f"!({at_least(a, n + 1)})"


def exactly(a: str, n: int) -> str:
    return f"({at_least(a, n)}) & {at_most(a, n)}"


def ordered(a: str, b: str) -> str:
    """b, but not before a."""
    return f"(!{b} U {a}) & F {b}"


def strict(a: str, b: str) -> str:
    """a and then b, each only once before the next."""
    return f"(!{b} U {a}) & F {b} & (!{a} U ({a} U (!{a} U {b})))"


def right_after_only(a: str, b: str) -> str:
    return f"G(({a} -> X {b}) & (X {b} -> {a}))"


def stay_not_before(a: str, b: str) -> str:
    """go to a and stay there, but not before b."""
    return f"(!{a} U {b}) & F G {a}"


def unless(b: str, a: str) -> str:
    """do not enter b unless a has been visited: the weak until ``!b W a``."""
    return f"(!{b} U {a}) | G !{b}"
