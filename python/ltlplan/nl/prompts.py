"""Prompts, output extraction, validation and voting shared by the model front ends.

Both the local transformers model (:mod:`ltlplan.nl.llm`) and the hosted endpoint
(:mod:`ltlplan.nl.api`) run the same pipeline (:func:`run_model_pipeline`):

1. build chat messages: a system prompt with the LTLf syntax and the map's region
   names, few-shot examples, then the command (:func:`build_messages`);
2. sample ``num_samples`` answers;
3. extract a formula from each answer (:func:`extract_formula`), parse it with our
   parser and check that it only names regions of the map (:func:`validate_formula`);
4. when no answer is valid, ask again with the errors appended (``retries`` times);
5. vote: group the valid formulas by LTLf equivalence (DFA product) and return a
   member of the largest group (:func:`vote`).
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, cast

from ..ltl.formula import Formula
from .grounding import RegionInfo, coerce_regions
from .logic import LtlSyntaxError, english, equivalent, parse

if TYPE_CHECKING:
    from .result import Translation

__all__ = [
    "FEW_SHOT",
    "SYSTEM_PROMPT",
    "Candidate",
    "build_messages",
    "extract_formula",
    "lift_names",
    "messages_to_text",
    "render_prompt",
    "run_model_pipeline",
    "uses_special_tokens",
    "validate_formula",
    "vote",
]

SYSTEM_PROMPT = """You translate robot navigation commands into LTLf formulas (linear temporal logic on
finite traces).
Syntax (Spot): F (eventually), G (always), X (next), U (until), & (and), | (or), ! (not), -> (implies).
Propositions are region names and must be written exactly as listed. Patterns:
- visit a: F a;  a then b: F(a & F b);  a or b: F(a | b);  a and b in any order: F a & F b
- never a: G !a;  reach b avoiding a: F b & G !a;  no a before b: !a U b
- stay in a while reaching b: F b & G a
- stay in a until b: a U b;  reach a and stay: F G a;  keep visiting a: G F a
- whenever a then later b: G(a -> F b);  whenever a then next b: G(a -> X b);  after a never b: G(a -> G !b)
Answer with one line: LTL: <formula>"""

#: Few-shot examples (our own sentences over generic region names).
FEW_SHOT: list[tuple[str, str, list[str]]] = [
    ("Go to the kitchen, then the office.", "F(kitchen & F office)", ["kitchen", "office", "hall"]),
    ("Reach g2 without passing through us.", "F g2 & G !us", ["g1", "g2", "us"]),
    (
        "Do not enter the hall until you have visited landmark 1.",
        "!hall U landmark_1",
        ["hall", "landmark_1", "landmark_2"],
    ),
    (
        "Stay on the first floor and go to the blue room.",
        "F blue_room & G first_floor",
        ["first_floor", "blue_room", "red_room"],
    ),
    (
        "Visit g1 or g3 first, then g2, and once you reach g2 never go back to g1.",
        "F((g1 | g3) & F g2) & G(g2 -> G !g1)",
        ["g1", "g2", "g3"],
    ),
]


_BARE = re.compile(r"[a-z_][A-Za-z0-9_]*\Z")


def lift_names(names: Sequence[str]) -> dict[str, str]:
    """The proposition names a model sees and writes, mapped to the region names.

    A region name that the LTL parser reads as a bare proposition (``[a-z_][A-Za-z0-9_]*``,
    not ``true``/``false``) is shown as it is, so prompts, few-shot examples and
    fine-tuned models keep the map's own words; any other name (``café``, ``true``) is
    shown as a placeholder ``place_<i>``.  The model's formula is mapped back with
    :func:`lower_formula`.
    """
    bare = [n for n in names if _BARE.match(n) and n not in ("true", "false")]
    used = set(bare)
    out: dict[str, str] = {}
    i = 0
    for n in names:
        if n in used and n in bare:
            out[n] = n
            continue
        while f"place_{i}" in used:
            i += 1
        out[f"place_{i}"] = n
        used.add(f"place_{i}")
    return out


def lower_formula(f: Formula, lifted: dict[str, str]) -> Formula:
    """``f`` with the prompt names of :func:`lift_names` replaced by the region names."""
    if all(k == v for k, v in lifted.items()):
        return f
    from ..ltl.formula import format_name

    text = re.sub(
        r"(?<![A-Za-z0-9_\"])[a-z_][A-Za-z0-9_]*",
        lambda m: format_name(lifted[m.group()]) if m.group() in lifted else m.group(),
        str(f),
    )
    return parse(text)


def _region_line(regions: Sequence[RegionInfo]) -> str:
    shown = {v: k for k, v in lift_names([r.name for r in regions]).items()}
    parts = []
    for r in regions:
        extra = [r.description] if r.description else []
        extra += list(r.aliases)
        name = shown[r.name]
        parts.append(f"{name} ({'; '.join(extra)})" if extra else name)
    return ", ".join(parts)


def build_messages(
    text: str,
    regions: Any,
    examples: Sequence[tuple[str, str, list[str]]] | None = None,
    system: str = SYSTEM_PROMPT,
) -> list[dict[str, str]]:
    """Chat messages for one command: system prompt, few-shot turns, the command.

    Parameters
    ----------
    text : str
        The command.
    regions : map or list
        Anything :func:`~ltlplan.nl.grounding.coerce_regions` accepts.
    examples : list of (text, ltl, region names), optional
        Few-shot examples (default :data:`FEW_SHOT`; ``[]`` for none).
    """
    infos = coerce_regions(regions)
    msgs = [{"role": "system", "content": system}]
    for ex_text, ex_ltl, ex_regions in FEW_SHOT if examples is None else examples:
        msgs.append({"role": "user", "content": f"Regions: {', '.join(ex_regions)}\nCommand: {ex_text}"})
        msgs.append({"role": "assistant", "content": f"LTL: {ex_ltl}"})
    msgs.append({"role": "user", "content": f"Regions: {_region_line(infos)}\nCommand: {text.strip()}"})
    return msgs


def messages_to_text(messages: Sequence[dict[str, str]]) -> str:
    """A plain-text rendering for models without a chat template (ends with ``LTL:``)."""
    return "\n\n".join(m["content"] for m in messages) + "\nLTL:"


def render_prompt(tokenizer: Any, messages: Sequence[dict[str, str]], seq2seq: bool) -> str:
    """The prompt text a model sees, in training and at inference alike: the tokenizer's chat
    template when it has one (causal models), else :func:`messages_to_text`."""
    if getattr(tokenizer, "chat_template", None) and not seq2seq:
        # The tokenizer is untyped here; with tokenize=False its chat template renders to a string.
        text = tokenizer.apply_chat_template(list(messages), tokenize=False, add_generation_prompt=True)
        return cast(str, text)
    return messages_to_text(messages)


def uses_special_tokens(tokenizer: Any, seq2seq: bool) -> bool:
    """Whether the prompt is tokenized with special tokens (a chat template adds its own)."""
    return seq2seq or not getattr(tokenizer, "chat_template", None)


_LTL_LINE = re.compile(r"\b(?:LTLf?|Formula|Answer)\s*(?:\*\*)?\s*[:=]\s*(?:\*\*)?\s*(.+)", re.IGNORECASE)
_CODE = re.compile(r"```(?:[a-zA-Z]*)\n?(.*?)```", re.DOTALL)
_INLINE = re.compile(r"`([^`]+)`")


def _clean(s: str) -> str:
    s = s.strip().strip("`").strip()
    s = s.split("\n")[0].strip()
    s = re.sub(r"^\$+|\$+$", "", s).strip()
    s = s.rstrip(".").strip()
    if len(s) >= 2 and s[0] == s[-1] and s[0] in "\"'":
        s = s[1:-1]
    s = s.replace("\u2227", "&").replace("\u2228", "|").replace("\u00ac", "!").replace("\u2192", "->")
    s = s.replace("\u25c7", "F ").replace("\u25a1", "G ").replace("\u25cb", "X ")
    return s.strip()


def extract_formula(output: str) -> str | None:
    """The formula text in a model's answer, or ``None``.

    Looks for an ``LTL: ...`` line, then a code block or inline code, then the first
    line that parses.
    """
    if not output:
        return None
    cands: list[str] = []
    m = _LTL_LINE.search(output)
    if m:
        cands.append(_clean(m.group(1)))
    for m2 in _CODE.finditer(output):
        cands.append(_clean(m2.group(1)))
    for m3 in _INLINE.finditer(output):
        cands.append(_clean(m3.group(1)))
    cands.extend(_clean(line) for line in output.strip().splitlines() if line.strip())
    for c in cands:
        if not c:
            continue
        try:
            parse(c)
            return c
        except (LtlSyntaxError, ValueError):
            continue
    return cands[0] if cands else None


def validate_formula(text: str, names: Sequence[str]) -> Formula:
    """Parse a formula and check that it names only the map's regions.

    Raises
    ------
    ValueError
        With the parser's message, or naming the unknown propositions.
    """
    f = parse(text)
    unknown = sorted(f.propositions - set(names))
    if unknown:
        raise ValueError(
            f"the formula names {', '.join(unknown)}, which {'is' if len(unknown) == 1 else 'are'} not "
            f"a region of the map (regions: {', '.join(names)})"
        )
    if not f.propositions:
        raise ValueError("the formula names no region")
    return f


def vote(formulas: Sequence[Formula]) -> tuple[Formula, list[list[Formula]]]:
    """Majority vote by LTLf equivalence: the first member of the largest class of
    equivalent formulas (ties go to the class seen first), and the classes."""
    if not formulas:
        raise ValueError("vote() needs at least one formula")
    classes: list[list[Formula]] = []
    for f in formulas:
        for cls in classes:
            if cls[0] is f or equivalent(cls[0], f):
                cls.append(f)
                break
        else:
            classes.append([f])
    best = max(classes, key=lambda c: len(c))  # max keeps the first on ties
    return best[0], classes


@dataclass
class Candidate:
    """One sampled answer."""

    raw: str
    text: str | None
    formula: Formula | None
    error: str | None


Generator = Callable[[list[dict[str, str]], int], list[str]]


def run_model_pipeline(
    text: str,
    regions: Any,
    generate: Generator,
    *,
    method: str,
    num_samples: int = 1,
    retries: int = 2,
    examples: Sequence[tuple[str, str, list[str]]] | None = None,
    system: str | None = None,
) -> Translation:
    """Prompt, sample, extract, validate, retry and vote (see the module docstring).

    ``generate(messages, n)`` returns ``n`` answers.  Returns a
    :class:`~ltlplan.nl.translation.Translation`.

    Raises
    ------
    TranslationError
        When no valid formula came back after the retries.
    """
    from .result import Translation
    from .errors import TranslationError

    if num_samples < 1:
        raise ValueError(f"num_samples must be at least 1, got {num_samples}")
    if retries < 0:
        raise ValueError(f"retries must be >= 0, got {retries}")
    t0 = time.perf_counter()
    infos = coerce_regions(regions)
    lifted = lift_names([r.name for r in infos])
    names = list(lifted)
    messages = build_messages(text, infos, examples, system=system or SYSTEM_PROMPT)
    cands: list[Candidate] = []
    for attempt in range(retries + 1):
        outs = generate(messages, num_samples)
        batch = []
        for raw in outs:
            ftxt = extract_formula(raw)
            if ftxt is None:
                batch.append(Candidate(raw, None, None, "no formula in the answer"))
                continue
            try:
                f = lower_formula(validate_formula(ftxt, names), lifted)
                batch.append(Candidate(raw, ftxt, f, None))
            except (LtlSyntaxError, ValueError) as e:
                reason = e.reason if isinstance(e, LtlSyntaxError) else str(e)
                batch.append(Candidate(raw, ftxt, None, reason))
        cands.extend(batch)
        if any(c.formula is not None for c in batch):
            break
        if attempt < retries:
            bad = batch[0] if batch else Candidate("", None, None, "empty answer")
            messages = [
                *messages,
                {"role": "assistant", "content": bad.raw.strip()[:500] or "(empty)"},
                {
                    "role": "user",
                    "content": f"That answer is not valid: {bad.error}. Use only the region "
                    f"names {', '.join(names)} and the syntax above. Answer with one line: LTL: <formula>",
                },
            ]
    valid = [c.formula for c in cands if c.formula is not None]
    if not valid:
        errs = "; ".join(sorted({c.error or "?" for c in cands}))
        raise TranslationError(
            f"the {method} model gave no valid formula after {retries + 1} attempt(s): {errs}"
        )
    winner, classes = vote(valid)
    notes = []
    if len(classes) > 1:
        notes.append(
            f"{len(valid)} valid samples in {len(classes)} non-equivalent groups; "
            f"the largest has {max(len(c) for c in classes)}"
        )
    return Translation(
        text=text,
        ltl=str(winner),
        formula=winner,
        groundings={},
        english=english(winner),
        method=method,
        latency_s=time.perf_counter() - t0,
        notes=notes,
        candidates=[str(f) for f in valid],
        raw=[c.raw for c in cands],
    )
