"""The LTL package keeps no unbounded global state and changes no process-wide setting:
the formula intern table holds formulas weakly, and deep formulas are handled without
raising the recursion limit or pausing the garbage collector."""

from __future__ import annotations

import gc
import sys

import pytest

from ltlplan.ltl import (
    And,
    Ap,
    Finally,
    Globally,
    Implies,
    Next,
    Not,
    Until,
    WeakNext,
    holds,
    nnf,
    to_dfa,
    to_string,
)
from ltlplan.ltl.formula import OP_AP, RECURSION_SAFE_HEIGHT, intern_table_size, interned
from ltlplan.ltl.patterns import pattern_warnings


def _sequence(n: int):  # F(g1 & F(g2 & ... F gn))
    f = Finally(Ap(f"g{n}"))
    for i in range(n - 1, 0, -1):
        f = Finally(And(Ap(f"g{i}"), f))
    return f


@pytest.fixture
def no_process_wide_changes(monkeypatch: pytest.MonkeyPatch):
    def refuse(*_args: object) -> None:
        raise AssertionError("the recursion limit or the garbage collector was changed")

    monkeypatch.setattr(sys, "setrecursionlimit", refuse)
    monkeypatch.setattr(gc, "disable", refuse)
    limit = sys.getrecursionlimit()
    yield limit
    assert sys.getrecursionlimit() == limit


def test_intern_table_forgets_formulas_nobody_holds() -> None:
    name = "only_in_this_test_q7"
    f = Globally(Not(Ap(name)))
    assert interned((OP_AP, (), name)) is Ap(name)
    before = intern_table_size()
    del f
    gc.collect()
    assert interned((OP_AP, (), name)) is None
    assert intern_table_size() <= before - 3  # the proposition, its negation and the G


def test_interning_still_identifies_equal_live_formulas() -> None:
    a = And(Ap("x1"), Finally(Ap("x2")))
    b = And(Ap("x1"), Finally(Ap("x2")))
    assert a is b
    gc.collect()
    assert And(Ap("x1"), Finally(Ap("x2"))) is a


def _at_least(n: int, p: str = "a"):  # F(a & X F(a & X ... F a)): a at n distinct steps
    f = Finally(Ap(p))
    for _ in range(n - 1):
        f = Finally(And(Ap(p), Next(f)))
    return f


def test_deep_formula_without_raising_the_recursion_limit(no_process_wide_changes: int) -> None:
    limit = no_process_wide_changes
    n = limit // 2  # three levels per step: deeper than the recursion limit
    f = _at_least(n)
    assert f.height > limit
    assert f.propositions == frozenset({"a"})
    text = to_string(f)
    assert text.startswith("F(a & X F(a & X F(a & ") and text.endswith("F a" + ")" * (n - 1))
    assert nnf(f).propositions == {"a"}
    assert pattern_warnings(f) == []
    dfa = to_dfa(f, letters=[set(), {"a"}], warn=False)
    assert dfa.num_states == n + 1
    assert dfa.accepts([{"a"}] * n)
    assert dfa.accepts([set(), *([{"a"}] * n), set()])
    assert not dfa.accepts([{"a"}] * (n - 1))
    assert not dfa.accepts([{"a"}, set()] * (n // 2))
    # the evaluator on a deep formula (short traces keep it quick)
    g = Globally(Ap("a"))
    for _ in range(n):
        g = Globally(And(Ap("a"), WeakNext(g)))
    assert g.height > limit
    assert holds(g, [{"a"}] * 8)
    assert not holds(g, [{"a"}] * 7 + [set()])
    assert not holds(f, [{"a"}] * 8)


def test_shallow_and_deep_paths_agree_with_the_evaluator() -> None:
    # The same family just below and above the bottom-up threshold: both DFAs match holds.
    for n in (RECURSION_SAFE_HEIGHT // 4, RECURSION_SAFE_HEIGHT // 2 + 5):
        f = _sequence(n)
        letters = [set()] + [{f"g{i}"} for i in range(1, n + 1)]
        dfa = to_dfa(f, letters=letters, warn=False)
        traces = [
            [{f"g{i}"} for i in range(1, n + 1)],
            [{f"g{i}"} for i in range(n, 0, -1)],
            [{f"g{i}"} for i in range(1, n + 1) if i != n // 2],
            [set()] + [{f"g{i}"} for i in range(1, n + 1)] + [{"g1"}],
        ]
        for tr in traces:
            assert dfa.accepts(tr) == holds(f, tr)


DEEP = 10_000  # ten times the default recursion limit


def test_parser_reads_deep_input_without_the_recursion_limit(no_process_wide_changes: int) -> None:
    from ltlplan.ltl import LtlSyntaxError, parse
    from ltlplan.ltl.parser import MAX_NESTING

    # unary chains are not nesting: they parse, however long
    f = parse("F " * DEEP + "a")
    assert f.height == DEEP
    g = f
    for _ in range(DEEP):
        assert g.op == Finally(Ap("a")).op
        g = g.args[0]
    assert g is Ap("a")
    # at the nesting limit: parentheses, right-associative chains and both mixed
    n = MAX_NESTING
    assert parse("(" * n + "a" + ")" * n) is Ap("a")
    chain = parse(" U ".join(["a"] * n + ["b"]))
    assert chain.height == n and chain.args[0] is Ap("a")
    mixed = parse("G(a -> " * (n // 2) + "b" + ")" * (n // 2))
    assert mixed.height == n  # one G and one -> per level
    # deeper: refused with the documented error, naming the limit and the column
    for text in (
        "(" * DEEP + "a" + ")" * DEEP,
        " U ".join(["a"] * DEEP),
        " -> ".join(["a"] * DEEP),
        "F(a & " * DEEP + "b" + ")" * DEEP,
    ):
        with pytest.raises(LtlSyntaxError, match=f"nested more than {MAX_NESTING} levels") as info:
            parse(text)
        assert 1 <= info.value.column <= len(text)
    # errors after deep input are still found where they are
    with pytest.raises(LtlSyntaxError, match=r"expected '\)' to close the '\(' at column 1,") as info:
        parse("(" * 50 + "a" + ")" * 49)
    assert info.value.column == len("(" * 50 + "a" + ")" * 49) + 1


def test_to_english_reads_deep_formulas_without_the_recursion_limit(no_process_wide_changes: int) -> None:
    from ltlplan.ltl import to_english

    # a literal reading of a 10,000-deep formula: one "eventually" per level
    f = Ap("a")
    for _ in range(DEEP):
        f = Finally(f)
    text = to_english(f)
    assert text == "eventually " * DEEP + "a"
    # a visiting sequence as deep: every place in order (not the fallback reading)
    seq = _sequence(DEEP // 2)
    text = to_english(seq)
    assert text.startswith("visit g1, then g2, then g3") and text.endswith(f"then g{DEEP // 2}")
    assert text.count(", then ") == DEEP // 2 - 1
    # nested conditions: each "after" phrase once, the innermost clause last
    g = Globally(Not(Ap("us")))
    for i in range(DEEP // 2):
        g = Globally(Implies(Ap(f"a{i}"), g))
    text = to_english(g)
    assert text.startswith(f"after a{DEEP // 2 - 1}, after a{DEEP // 2 - 2}, ")
    assert text.endswith("after a0, never enter us") and text.count("after ") == DEEP // 2
    # a deep operand inside a literal reading: parenthesised once per binary level
    u = Ap("b")
    for _ in range(DEEP // 2):
        u = Until(Ap("a"), u)
    text = to_english(u)
    assert text.count(" until ") == DEEP // 2 and text.count("(") == text.count(")") == DEEP // 2 - 1
