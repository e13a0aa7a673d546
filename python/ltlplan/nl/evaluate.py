"""Evaluation of a translator on a JSONL file of commands with reference formulas.

Each line is ``{"text", "ltl", "props" or "regions" or "map"}`` with optional ``id``,
``source`` and ``construction``; ``"ltl": null`` with ``"expect": "refuse"`` marks a command
that must be refused.  Every command ends in one of four outcomes:

* **correct**: the answered formula has the reference's LTLf language (product of their
  DFAs over all letters of the propositions involved; :func:`ltlplan.ltl.checks.equivalent`),
  or a command expected to be refused was refused;
* **wrong**: a formula was answered and it is not equivalent (or the command should have
  been refused); a wrong answer is also an **inversion** when the answer and the reference
  share no accepting trace (their conjunction is unsatisfiable: the answer forbids what the
  command asks, or asks what it forbids);
* **refused**: the translator raised one of its documented errors (a ``ValueError``
  subclass of :mod:`ltlplan.nl`: a ``TranslationError`` such as ``AmbiguousTaskError``,
  ``AmbiguousReferenceError``, ``UnknownReferenceError``, or a model endpoint's
  ``EndpointError``);
* **crash**: any other exception, including a documented error raised *from* another
  exception (a defect wrapped as a refusal); recorded with its type and message, and the
  run goes on.

Headline figures: semantic accuracy (correct / all), wrong among answered, refusal rate,
inversions, crashes, latency (median, p95); broken down per construction, per source and
per pattern of the reference formula (:func:`classify_pattern`).

>>> report = evaluate_file("tests/data/nl_challenge/challenge.jsonl")   # doctest: +SKIP
>>> print(report.summary())                                             # doctest: +SKIP
"""

from __future__ import annotations

import json
import os
import statistics
import time
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from .._io import read_jsonl
from ..ltl.checks import is_satisfiable
from ..ltl.formula import OP_AND, OP_AP, OP_F, OP_G, OP_IMPLIES, OP_NOT, OP_OR, OP_U, OP_X, And, Formula
from .logic import LtlSyntaxError, counterexample, parse

__all__ = [
    "OUTCOMES",
    "EvalRecord",
    "EvalReport",
    "classify_error",
    "classify_pattern",
    "evaluate",
    "evaluate_file",
    "line_regions",
    "load_jsonl",
]

#: The outcomes of one command, in table order.
OUTCOMES = ("correct", "wrong", "refused", "crash")


@dataclass
class EvalRecord:
    """One evaluated command.

    ``outcome`` is one of :data:`OUTCOMES`; ``inversion`` is ``True`` for a wrong answer
    that shares no accepting trace with the reference (``None`` when it could not be
    decided or does not apply); ``error`` holds ``"Type: message"`` of a refusal or crash.
    """

    id: str
    source: str
    construction: str
    text: str
    reference: str | None
    prediction: str | None
    error: str | None
    outcome: str
    correct: bool
    exact: bool
    pattern: str
    latency_s: float
    inversion: bool | None = None
    counterexample: list[list[str]] | None = None
    error_type: str | None = None


def _is_place(f: Formula) -> bool:
    if f.op == OP_AP:
        return True
    if f.op in (OP_OR, OP_AND) and all(a.op == OP_AP for a in f.args):
        return True
    return f.op == OP_NOT and f.args[0].op == OP_AP


def _conjunct_kind(f: Formula) -> str:
    op = f.op
    if op == OP_F:
        b = f.args[0]
        if b.op == OP_AP:
            return "visit"
        if b.op == OP_OR and _is_place(b):
            return "choice"
        if b.op == OP_G and _is_place(b.args[0]):
            return "reach-stay"
        if b.op == OP_AND:
            inner = [a for a in b.args if a.op == OP_F]
            places = [a for a in b.args if _is_place(a)]
            if len(inner) == 1 and len(places) == 1:
                if places[0].op == OP_NOT or (
                    inner[0].args[0].op == OP_AND and any(x.op == OP_NOT for x in inner[0].args[0].args)
                ):
                    return "counting"
                return "choice-sequence" if places[0].op == OP_OR else "sequence"
        return "eventually-other"
    if op == OP_G:
        b = f.args[0]
        if b.op == OP_NOT and _is_place(b.args[0]):
            return "avoid"
        if _is_place(b):
            return "stay"
        if b.op == OP_F:
            return "patrol"
        if b.op == OP_IMPLIES:
            rhs = b.args[1]
            if rhs.op == OP_F:
                return "response"
            if rhs.op == OP_X:
                return "immediate-response"
            if rhs.op == OP_G and rhs.args[0].op == OP_NOT:
                return "future-avoidance"
            if rhs.op == OP_G:
                return "conditional-stay"
        if b.op == OP_AND and len(b.args) == 2 and all(a.op == OP_IMPLIES for a in b.args):
            return "right-after-only"
        return "always-other"
    if op == OP_U:
        lhs = f.args[0]
        if lhs.op == OP_NOT:
            return "avoid-until"
        if _is_place(lhs):
            return "stay-until"
        return "until-other"
    if op == OP_OR and len(f.args) == 2 and {a.op for a in f.args} == {OP_U, OP_G}:
        return "unless"
    if op == OP_NOT and f.args[0].op == OP_F:
        return "counting"
    if op == OP_AND and len(f.args) == 2 and all(a.op in (OP_F, OP_NOT) for a in f.args):
        return "counting"
    return "other"


_COMBOS = {
    frozenset({"visit", "avoid"}): "reach-avoid",
    frozenset({"visit", "stay"}): "stay-reach",
    frozenset({"sequence", "avoid"}): "sequence-avoid",
    frozenset({"sequence", "future-avoidance"}): "sequence-future-avoidance",
    frozenset({"avoid-until", "visit"}): "ordered",
    frozenset({"visit"}): "coverage",
}


def classify_pattern(formula: Formula | str | None) -> str:
    """A short name for the task pattern of a (reference) formula (``None``: ``"refuse"``).

    >>> classify_pattern("F b & G !a"), classify_pattern("!a U b"), classify_pattern("F(a & F b)")
    ('reach-avoid', 'avoid-until', 'sequence')
    """
    if formula is None:
        return "refuse"
    f = parse(formula) if isinstance(formula, str) else formula
    parts = list(f.args) if f.op == OP_AND else [f]
    kinds = [_conjunct_kind(p) for p in parts]
    if len(kinds) == 1:
        return kinds[0]
    if sorted(kinds) == ["avoid-until", "avoid-until", "visit"]:
        return "strictly-ordered"
    ks = frozenset(kinds)
    if ks in _COMBOS and (ks != frozenset({"visit"}) or len(kinds) > 1):
        return _COMBOS[ks]
    if ks == frozenset({"sequence"}):
        return "partial-order"
    return "+".join(sorted(ks))


def _documented(e: BaseException) -> bool:
    return isinstance(e, ValueError) and type(e).__module__.startswith("ltlplan.nl")


def classify_error(e: BaseException) -> tuple[str, str]:
    """``("refused" | "crash", type name)`` for an exception a translator raised.

    A refusal is a ``ValueError`` subclass defined in :mod:`ltlplan.nl` that was not raised
    from another kind of exception; anything else is a crash (its type name shows the chain,
    e.g. ``"TranslationError<-KeyError"``).
    """
    name = type(e).__name__
    if not _documented(e):
        return "crash", name
    cause = e.__cause__
    chain = [name]
    while cause is not None:
        chain.append(type(cause).__name__)
        if not _documented(cause):
            return "crash", "<-".join(chain)
        cause = cause.__cause__
    return "refused", name


def _rate(num: int, den: int) -> float:
    return num / den if den else 0.0


def _stats(rs: list[EvalRecord]) -> dict[str, Any]:
    n = len(rs)
    count = {o: sum(r.outcome == o for r in rs) for o in OUTCOMES}
    answered = sum(r.prediction is not None for r in rs)
    expect_formula = sum(r.reference is not None for r in rs)
    return {
        "n": n,
        "semantic_accuracy": _rate(count["correct"], n),
        "exact_match": _rate(sum(r.exact for r in rs), n),
        **count,
        "answered": answered,
        "wrong_among_answered": _rate(count["wrong"], answered),
        "refusal_rate": _rate(
            sum(r.outcome == "refused" and r.reference is not None for r in rs), expect_formula
        ),
        "inversions": sum(bool(r.inversion) for r in rs),
    }


@dataclass
class EvalReport:
    """Results of an evaluation; :meth:`summary` prints tables, :meth:`to_dict` is JSON."""

    records: list[EvalRecord] = field(default_factory=list)
    method: str = "rules"
    path: str | None = None
    wall_s: float = 0.0

    # -- aggregates ---------------------------------------------------------------------------
    @property
    def total(self) -> int:
        return len(self.records)

    def count(self, outcome: str) -> int:
        """How many commands ended in ``outcome`` (one of :data:`OUTCOMES`)."""
        if outcome not in OUTCOMES:
            raise ValueError(f"outcome: expected one of {', '.join(OUTCOMES)}, got {outcome!r}")
        return sum(r.outcome == outcome for r in self.records)

    @property
    def semantic_accuracy(self) -> float:
        return _rate(self.count("correct"), self.total)

    @property
    def exact_match(self) -> float:
        return _rate(sum(r.exact for r in self.records), self.total)

    @property
    def answered(self) -> int:
        """Commands for which a formula was answered."""
        return sum(r.prediction is not None for r in self.records)

    @property
    def wrong_among_answered(self) -> float:
        """Wrong answers among the answered commands (the rate that matters for planning)."""
        return _rate(self.count("wrong"), self.answered)

    @property
    def refusal_rate(self) -> float:
        """Refusals among the commands that expect a formula."""
        expect = [r for r in self.records if r.reference is not None]
        return _rate(sum(r.outcome == "refused" for r in expect), len(expect))

    @property
    def inversions(self) -> list[EvalRecord]:
        return [r for r in self.records if r.inversion]

    @property
    def crashes(self) -> list[EvalRecord]:
        return [r for r in self.records if r.outcome == "crash"]

    @property
    def failures(self) -> list[EvalRecord]:
        return [r for r in self.records if not r.correct]

    def _group(self, key: Callable[[EvalRecord], str]) -> dict[str, dict[str, Any]]:
        groups: dict[str, list[EvalRecord]] = {}
        for r in self.records:
            groups.setdefault(key(r), []).append(r)
        return {k: _stats(groups[k]) for k in sorted(groups, key=lambda k: (-len(groups[k]), k))}

    def per_construction(self) -> dict[str, dict[str, Any]]:
        return self._group(lambda r: r.construction)

    def per_source(self) -> dict[str, dict[str, Any]]:
        return self._group(lambda r: r.source)

    def per_pattern(self) -> dict[str, dict[str, Any]]:
        return self._group(lambda r: r.pattern)

    def latency(self) -> dict[str, float]:
        lat = sorted(r.latency_s for r in self.records)
        if not lat:
            return {"median_ms": 0.0, "p95_ms": 0.0, "mean_ms": 0.0, "max_ms": 0.0}
        p95 = lat[min(len(lat) - 1, round(0.95 * (len(lat) - 1)))]
        return {
            "median_ms": statistics.median(lat) * 1e3,
            "p95_ms": p95 * 1e3,
            "mean_ms": statistics.fmean(lat) * 1e3,
            "max_ms": lat[-1] * 1e3,
        }

    # -- output ----------------------------------------------------------------------------------
    def summary(self, max_failures: int = 15) -> str:
        """A human-readable report: headline figures, tables, crashes, inversions, failures."""
        lines = []
        src = f" on {self.path}" if self.path else ""
        lines.append(f"NL -> LTL evaluation{src} (method={self.method}, {self.total} commands)")
        lines.append(f"  semantic accuracy (LTLf equivalence): {self.semantic_accuracy * 100:6.2f}%")
        lines.append(
            f"  wrong among answered:                 {self.wrong_among_answered * 100:6.2f}%"
            f"  ({self.count('wrong')} of {self.answered} answered)"
        )
        lines.append(
            f"  refusal rate:                         {self.refusal_rate * 100:6.2f}%"
            f"  ({self.count('refused')} refused)"
        )
        lines.append(f"  polarity inversions:                  {len(self.inversions):6d}")
        lines.append(f"  crashes:                              {len(self.crashes):6d}")
        lines.append(f"  exact match:                          {self.exact_match * 100:6.2f}%")
        lat = self.latency()
        lines.append(
            f"  latency: median {lat['median_ms']:.2f} ms, p95 {lat['p95_ms']:.2f} ms, "
            f"max {lat['max_ms']:.2f} ms"
        )

        def table(title: str, groups: dict[str, dict[str, Any]]) -> None:
            lines.append("")
            w = max([len(title)] + [len(k) for k in groups])
            lines.append(
                f"  {title:<{w}}  {'n':>5}  {'accuracy':>8}  {'correct':>7}  {'wrong':>5}  {'refused':>7}"
                f"  {'inverted':>8}  {'crash':>5}  {'wrong/ans':>9}"
            )
            for k, g in groups.items():
                lines.append(
                    f"  {k:<{w}}  {g['n']:>5}  {g['semantic_accuracy'] * 100:7.2f}%  {g['correct']:>7}  "
                    f"{g['wrong']:>5}  {g['refused']:>7}  {g['inversions']:>8}  {g['crash']:>5}  "
                    f"{g['wrong_among_answered'] * 100:8.1f}%"
                )

        if any(r.construction != "-" for r in self.records):
            table("construction", self.per_construction())
        if any(r.source != "-" for r in self.records):
            table("source", self.per_source())
        table("pattern", self.per_pattern())

        def show(r: EvalRecord) -> None:
            got = r.prediction if r.prediction is not None else f"error: {r.error}"
            lines.append(f"    [{r.id}] {r.text}")
            lines.append(f"        reference: {r.reference if r.reference is not None else '(refuse)'}")
            lines.append(f"        answered:  {got}")

        for title, recs in (("crashes", self.crashes), ("inversions", self.inversions)):
            if recs:
                lines.append("")
                lines.append(f"  {title} ({len(recs)}; first {min(max_failures, len(recs))}):")
                for r in recs[:max_failures]:
                    show(r)
        fails = [r for r in self.failures if r.outcome != "crash" and not r.inversion]
        if fails:
            lines.append("")
            lines.append(f"  other failures ({len(fails)}; first {min(max_failures, len(fails))}):")
            for r in fails[:max_failures]:
                show(r)
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """JSON-serialisable results, including every failure."""
        return {
            "path": self.path,
            "method": self.method,
            "total": self.total,
            "semantic_accuracy": self.semantic_accuracy,
            "exact_match": self.exact_match,
            **{o: self.count(o) for o in OUTCOMES},
            "answered": self.answered,
            "wrong_among_answered": self.wrong_among_answered,
            "refusal_rate": self.refusal_rate,
            "inversions": len(self.inversions),
            "crashes": len(self.crashes),
            "latency": self.latency(),
            "wall_s": self.wall_s,
            "per_construction": self.per_construction(),
            "per_source": self.per_source(),
            "per_pattern": self.per_pattern(),
            "failures": [asdict(r) for r in self.failures],
        }


def load_jsonl(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """Read a JSONL file of commands (blank lines skipped).

    Raises
    ------
    ValueError
        For an unreadable file, invalid JSON, a line without ``text`` and ``ltl``, or a
        line with ``"ltl": null`` that is not marked ``"expect": "refuse"``.
    """
    p = Path(path)
    rows = []
    for k, row in read_jsonl(p):
        if not isinstance(row, dict) or "text" not in row or "ltl" not in row:
            raise ValueError(f"{p}:{k}: each line needs 'text' and 'ltl' (and 'props': the region names)")
        if (row["ltl"] is None) != (row.get("expect") == "refuse"):
            raise ValueError(f'{p}:{k}: \'ltl\' is null exactly when the line has "expect": "refuse"')
        rows.append(row)
    return rows


def _map_regions(path: Path) -> list[dict[str, Any]]:
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ValueError(f"map: cannot read '{path}': {e.strerror or e}") from None
    except json.JSONDecodeError as e:
        raise ValueError(f"map: '{path}' is not valid JSON ({e.msg})") from None
    regs = doc.get("regions") if isinstance(doc, dict) else None
    if not isinstance(regs, list) or not all(isinstance(r, dict) and "name" in r for r in regs):
        raise ValueError(f"map: '{path}' has no 'regions' list of objects with a 'name'")
    keep = ("name", "description", "aliases")
    return [{k: r[k] for k in keep if k in r} for r in regs]


def _regions_for(row: dict[str, Any], override: Any, base_dir: Path | None, cache: dict[Path, Any]) -> Any:
    if override is not None:
        return override
    if row.get("regions"):
        return row["regions"]
    if row.get("map"):
        p = Path(str(row["map"]))
        if not p.is_absolute():
            p = (base_dir or Path.cwd()) / p
        if p not in cache:
            cache[p] = _map_regions(p)
        return cache[p]
    props = row.get("props")
    if props:
        return list(props)
    if row["ltl"] is None:
        raise ValueError("a line expected to be refused needs 'regions', 'props' or 'map'")
    return sorted(parse(row["ltl"]).propositions)


def line_regions(row: dict[str, Any], base_dir: str | os.PathLike[str] | None = None) -> Any:
    """The regions a line gives the translator: its ``regions``, its ``map`` (relative to
    ``base_dir``), its ``props``, or the reference formula's propositions."""
    return _regions_for(row, None, Path(base_dir) if base_dir is not None else None, {})


def _score(pred: Formula, ref: Formula) -> tuple[bool, list[list[str]] | None, bool | None, str | None]:
    """(equivalent, counterexample, inversion, comparison error)."""
    try:
        c = counterexample(pred, ref)
    except (ValueError, RecursionError, MemoryError) as e:  # too many propositions, too deep
        return False, None, None, f"comparison failed: {type(e).__name__}: {e}"
    if c is None:
        return True, None, False, None
    try:
        inv = not is_satisfiable(And(pred, ref))
    except (ValueError, RecursionError, MemoryError):
        inv = None
    return False, [sorted(x) for x in c], inv, None


def evaluate(
    rows: Iterable[dict[str, Any]],
    *,
    method: str = "rules",
    limit: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    regions: Any = None,
    translator: Callable[..., Any] | None = None,
    base_dir: str | os.PathLike[str] | None = None,
    **translate_kwargs: Any,
) -> EvalReport:
    """Evaluate a translator on in-memory rows (see :func:`evaluate_file`).

    ``translator(text, regions, method=..., **translate_kwargs)`` must return an object with
    ``.ltl`` (default: :func:`ltlplan.nl.translate`); ``base_dir`` resolves relative ``map``
    paths of the rows.  Exceptions of the translator never end the run (see the module notes).
    """
    from .translation import translate

    tr = translator or translate
    rows = list(rows)
    if limit is not None:
        rows = rows[: max(0, int(limit))]
    base = Path(base_dir) if base_dir is not None else None
    cache: dict[Path, Any] = {}
    report = EvalReport(method=method)
    t_all = time.perf_counter()
    total = len(rows)
    for k, row in enumerate(rows):
        ref_text = row["ltl"]
        ref: Formula | None = None
        if ref_text is not None:
            try:
                ref = parse(str(ref_text))
            except LtlSyntaxError as e:
                raise ValueError(
                    f"line {k + 1}: reference formula {ref_text!r} does not parse: {e.reason}"
                ) from None
        line_regions = _regions_for(row, regions, base, cache)
        pred: str | None = None
        err: str | None = None
        err_type: str | None = None
        outcome = "wrong"
        t0 = time.perf_counter()
        try:
            res = tr(str(row["text"]), line_regions, method=method, **translate_kwargs)
            if res is None or getattr(res, "ltl", None) is None:
                raise TypeError(f"the translator returned {type(res).__name__} without a formula")
            pred = str(res.ltl)
        except Exception as e:  # every exception is a scored outcome
            outcome, err_type = classify_error(e)
            err = f"{err_type}: {e}"
        lat = time.perf_counter() - t0
        correct = exact = False
        cex = None
        inversion: bool | None = None
        if pred is not None:
            try:
                pf = parse(pred)
            except LtlSyntaxError as e:
                pf = None
                err = f"the answer does not parse: {e.reason}"
            except Exception as e:  # e.g. RecursionError on a formula nested too deeply
                pf = None
                err = f"the answer does not parse: {type(e).__name__}: {e}"
            if ref is None:
                outcome = "wrong"  # should have been refused
            elif pf is not None:
                exact = str(pf) == str(ref)
                correct, cex, inversion, cmp_err = _score(pf, ref)
                err = cmp_err or err
                outcome = "correct" if correct else "wrong"
        elif ref is None and outcome == "refused":
            outcome, correct = "correct", True
        report.records.append(
            EvalRecord(
                id=str(row.get("id", k + 1)),
                source=str(row.get("source", "-")),
                construction=str(row.get("construction", "-")),
                text=str(row["text"]),
                reference=str(ref) if ref is not None else None,
                prediction=pred,
                error=err,
                outcome=outcome,
                correct=correct,
                exact=exact,
                pattern=classify_pattern(ref),
                latency_s=lat,
                inversion=inversion,
                counterexample=cex,
                error_type=err_type,
            )
        )
        if progress is not None:
            progress(k + 1, total)
    report.wall_s = time.perf_counter() - t_all
    return report


def evaluate_file(
    path: str | os.PathLike[str],
    *,
    method: str = "rules",
    limit: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    **translate_kwargs: Any,
) -> EvalReport:
    """Evaluate a translator on a JSONL file of commands (see the module notes).

    Parameters
    ----------
    path : path
        The file; optional fields ``id``, ``source`` and ``construction`` label the results;
        ``map`` paths are relative to the file's folder.
    method : {"rules", "llm", "api"}
        Passed to :func:`ltlplan.nl.translate`.
    limit : int, optional
        Evaluate only the first ``limit`` lines.
    progress : callable, optional
        ``progress(done, total)`` after each command (for a progress bar).
    **translate_kwargs
        Passed to :func:`evaluate` (``regions=`` overrides each line's regions,
        ``translator=`` replaces :func:`ltlplan.nl.translate`) and on to the translator.

    Returns
    -------
    EvalReport
    """
    rows = load_jsonl(path)
    translate_kwargs.setdefault("base_dir", Path(path).resolve().parent)
    report = evaluate(rows, method=method, limit=limit, progress=progress, **translate_kwargs)
    report.path = str(path)
    return report
