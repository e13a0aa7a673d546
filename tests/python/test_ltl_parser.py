"""Parser, printer and formula objects of ltlplan.ltl."""

from __future__ import annotations

import copy
import pickle

import pytest
from hypothesis import given, settings
from test_ltl_support import PROPS, formulas, ltl

from ltlplan.ltl import (
    FALSE,
    TRUE,
    And,
    Ap,
    Equiv,
    Finally,
    Globally,
    Implies,
    LtlSyntaxError,
    Next,
    Not,
    Or,
    Release,
    StrongRelease,
    Until,
    WeakNext,
    WeakUntil,
    parse,
    to_spot,
)

a, b, c = Ap("a"), Ap("b"), Ap("c")


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("a | b & c", Or(a, And(b, c))),
        ("a & b | c", Or(And(a, b), c)),
        ("a -> b -> c", Implies(a, Implies(b, c))),
        ("(a -> b) -> c", Implies(Implies(a, b), c)),
        ("a <-> b -> c", Equiv(a, Implies(b, c))),
        ("a | b -> c", Implies(Or(a, b), c)),
        ("a U b U c", Until(a, Until(b, c))),
        ("a U b R c", Until(a, Release(b, c))),
        ("!a U b", Until(Not(a), b)),
        ("F a U b", Until(Finally(a), b)),
        ("a & b U c", And(a, Until(b, c))),
        ("a U b & c", And(Until(a, b), c)),
        ("a W b M c", WeakUntil(a, StrongRelease(b, c))),
        ("a & b & c", And(a, b, c)),
        ("a & (b & c)", And(a, And(b, c))),
        ("G !a", Globally(Not(a))),
        ("!F a", Not(Finally(a))),
        ("X N a", Next(WeakNext(a))),
        ("F(a) & G(b)", And(Finally(a), Globally(b))),
    ],
)
def test_precedence_and_associativity(text: str, expected: ltl.Formula) -> None:
    assert parse(text) is expected


@pytest.mark.parametrize(
    ("text", "canonical"),
    [
        ("a && b || c", "a & b | c"),
        ("a /\\ b \\/ c", "a & b | c"),
        ("~a", "!a"),
        ("[] a", "G a"),
        ("<> a", "F a"),
        ("[]<>a", "G F a"),
        ("a => b", "a -> b"),
        ("a <=> b", "a <-> b"),
        ("a V b", "a R b"),
        ("1 & 0", "true & false"),
        ("true | false", "true | false"),
        ("X[!] a", "X a"),
        ("X [ ! ] a", "X a"),
        ("WX a", "N a"),
        ("GFa", "G F a"),
        ("FGg1", "F G g1"),
        ("XXa", "X X a"),
        ("GF", None),
        ('"blue room" & kitchen', '"blue room" & kitchen'),
        ('"true"', '"true"'),
        ("blue_room", "blue_room"),
        ("roomA", "roomA"),
        ("_x", "_x"),
    ],
)
def test_spellings(text: str, canonical: str | None) -> None:
    if canonical is None:
        with pytest.raises(LtlSyntaxError):
            parse(text)
        return
    assert str(parse(text)) == canonical


def test_next_spelling_strong_and_weak() -> None:
    assert parse("X a") is Next(a)
    assert parse("X[!] a") is Next(a)
    assert parse("N a") is WeakNext(a)
    assert parse("WX a") is WeakNext(a)
    # Spot and Lydia read a bare X as weak next.
    assert parse("X a", dialect="spot") is WeakNext(a)
    assert parse("X[!] a", dialect="spot") is Next(a)
    assert to_spot(Next(a)) == "X[!] a"
    assert to_spot(WeakNext(a)) == "X a"
    with pytest.raises(ValueError, match="dialect"):
        parse("a", dialect="lydia")


def test_quoted_names() -> None:
    f = parse('F "blue room" & G !"a\\"b"')
    assert f.propositions == frozenset({"blue room", 'a"b'})
    assert parse(str(f)) is f


@pytest.mark.parametrize(
    ("text", "column", "expected_words"),
    [
        ("", 1, "expected a formula"),
        ("a &", 4, "after '&'"),
        ("a & & b", 5, "after '&'"),
        ("(a", 3, "expected ')'"),
        ("a)", 2, "no matching '('"),
        ("a b", 3, "expected a binary operator"),
        ("F", 2, "after 'F'"),
        ("a U", 4, "after 'U'"),
        ("(a & )", 6, "got ')'"),
        ("Kitchen", 1, "lowercase"),
        ("F(a | Kitchen)", 7, "lowercase"),
        ("X[2] a", 1, "X[!]"),
        ("2a", 1, "digit"),
        ("5", 1, "only 1 (true) and 0 (false)"),
        ("a $ b", 3, "unexpected character '$'"),
        ('"abc', 1, "unterminated"),
        ('""', 1, "empty"),
        ("[a]", 1, "'[]'"),
        ("G(a -> F b))", 12, "no matching '('"),
    ],
)
def test_syntax_errors_point_at_the_column(text: str, column: int, expected_words: str) -> None:
    with pytest.raises(LtlSyntaxError) as info:
        parse(text)
    err = info.value
    assert isinstance(err, ValueError)
    assert err.column == column
    msg = str(err)
    assert f"column {column}" in msg
    assert expected_words in msg
    lines = msg.splitlines()
    assert lines[-1] == "  " + " " * (column - 1) + "^"
    assert lines[-2] == "  " + text


def test_syntax_error_reports_the_open_paren() -> None:
    with pytest.raises(LtlSyntaxError, match="close the '\\(' at column 2"):
        parse("F(F(a & b)")


@pytest.mark.parametrize(
    ("text", "printed"),
    [
        ("(a & b) | c", "a & b | c"),
        ("a & (b | c)", "a & (b | c)"),
        ("F(a)", "F a"),
        ("F(a & F(b))", "F(a & F b)"),
        ("!(a | b)", "!(a | b)"),
        ("(a U b) U c", "(a U b) U c"),
        ("a U (b U c)", "a U b U c"),
        ("(F a) U b", "F a U b"),
        ("F(a U b)", "F(a U b)"),
        ("(a -> b) -> c", "(a -> b) -> c"),
        ("(a <-> b) <-> c", "(a <-> b) <-> c"),
        ("G(g1 -> G(!us))", "G(g1 -> G !us)"),
    ],
)
def test_printer_uses_minimal_parentheses(text: str, printed: str) -> None:
    f = parse(text)
    assert str(f) == printed
    assert parse(printed) is f


@settings(max_examples=300, deadline=None)
@given(formulas(PROPS, max_leaves=14))
def test_print_parse_round_trip(f: ltl.Formula) -> None:
    assert parse(str(f)) is f
    assert parse(ltl.to_string(f)) == f
    assert parse(to_spot(f), dialect="spot") is f


def test_formulas_are_hash_consed_immutable_and_picklable() -> None:
    f = parse("F(g1 & F g2)")
    g = parse("F ( g1 &&  F(g2) )")
    assert f is g and f == g and hash(f) == hash(g)
    assert {f: 1}[g] == 1
    assert f != parse("F(g2 & F g1)")
    with pytest.raises(AttributeError):
        f.op = 3  # type: ignore[misc]
    assert pickle.loads(pickle.dumps(f)) is f
    assert copy.deepcopy(f) is f
    assert f.propositions == frozenset({"g1", "g2"})
    assert f.kind == "finally" and f.args[0].kind == "and"
    assert TRUE.propositions == frozenset() and FALSE.kind == "false"
    assert (a & b) is And(a, b) and (a | b) is Or(a, b) and ~a is Not(a)
    assert repr(f) == "parse('F(g1 & F g2)')"


def test_constructor_validation() -> None:
    with pytest.raises(ValueError):
        Ap("")
    with pytest.raises(TypeError):
        Not("a")  # type: ignore[arg-type]
    assert And() is TRUE and Or() is FALSE and And(a) is a


def test_deeply_nested_formula_parses_and_prints() -> None:
    n = 300
    text = f"F g{n}"
    for i in range(n - 1, 0, -1):
        text = f"F(g{i} & {text})"
    f = parse(text)
    assert parse(str(f)) is f
    assert len(f.propositions) == n


@pytest.mark.parametrize(
    "make",
    [
        lambda n: "(" * n + "a" + ")" * n,
        lambda n: " U ".join(["a"] * (n + 1)),
        lambda n: " -> ".join(["a"] * (n + 1)),
        lambda n: " <-> ".join(["a"] * (n + 1)),
        lambda n: "F(a & " * n + "b" + ")" * n,
    ],
)
def test_nesting_limit_refuses_deeper_input_with_a_syntax_error(make) -> None:
    from ltlplan.ltl.parser import MAX_NESTING

    f = parse(make(MAX_NESTING))  # at the limit: parses and prints
    assert parse(str(f)) is f
    for n in (MAX_NESTING + 1, 50_000):
        with pytest.raises(LtlSyntaxError, match="nested more than"):
            parse(make(n))
