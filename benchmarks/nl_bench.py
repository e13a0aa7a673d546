"""Latency of the offline English -> LTL translator, with and without embeddings; fuzzing.

Usage::

    PYTHONPATH=python python benchmarks/nl_bench.py [--n 2000] [--repeat 3] [--dev FILE.jsonl]
        [--challenge [FILE.jsonl]] [--town] [--embeddings] [--threads N]
        [--fuzz N] [--fuzz-embeddings N]

Translates synthetic commands (:func:`ltlplan.nl.synth.generate_pairs`, every pattern)
over one fixed map, after one warm-up pass (the region index is built once per map, as
in use), and reports the median, p95 and mean time per command; with ``--dev`` also
the per-command latency over a JSONL file (whose lines each carry their own regions, so
the index cache is exercised as well).  The acceptance target is a median under 10 ms.

``--challenge`` times every command of the challenge set (default
``tests/data/nl_challenge/challenge.jsonl``, each line with its own regions or map): a
first pass (region indices built, word list loaded) and a second, warm pass, refusals
included; with ``--embeddings`` the same with the sentence-embedding model, whose loading
is timed apart.  Few challenge commands need the model, so ``--town --embeddings`` times
commands over an invented town of about a hundred places whose place phrase only the
model can ground ("the sushi place"), each with its phrase new to the cache (target:
median under 30 ms once the model is loaded), and again with every phrase seen before;
``..._cpu`` is the process's CPU time per command (with one torch thread, the wall time
a free core would give: on a busy machine the wall time also counts waits for a core).
``--threads N`` sets the grounder's torch threads for its forward passes (default 1; the
library's default leaves torch's setting alone, which ``0`` does here too).

``--fuzz N`` runs the fuzz strategies of ``tests/python/test_nl_challenge_fuzz.py`` on N
inputs in all, a quarter each (phrase sequences, mutated challenge sentences, commands
over the town, arbitrary text), and reports every input that raised an undocumented
error or got an answer that does not parse; ``--fuzz-embeddings N`` the same with the
embedding model.  The exit status is 1 on any fuzz failure or a median over 10 ms.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python"))

from ltlplan.nl import translate
from ltlplan.nl.evaluate import classify_error, line_regions, load_jsonl
from ltlplan.nl.synth import DEFAULT_REGIONS, generate_pairs


def _stats(times: list[float]) -> dict[str, float]:
    s = sorted(times)
    return {
        "n": len(s),
        "median_ms": statistics.median(s) * 1e3,
        "p95_ms": s[min(len(s) - 1, round(0.95 * (len(s) - 1)))] * 1e3,
        "mean_ms": statistics.fmean(s) * 1e3,
        "max_ms": s[-1] * 1e3,
    }


def bench_fixed_map(n: int, repeat: int, seed: int) -> dict[str, float]:
    regions = list(DEFAULT_REGIONS)
    texts = [p["text"] for p in generate_pairs(n, seed=seed, regions=regions)]
    for t in texts:  # warm-up: region index, speller caches, imports
        with contextlib.suppress(ValueError):
            translate(t, regions, embeddings=False)
    times = []
    refused = 0
    for _ in range(repeat):
        for t in texts:
            t0 = time.perf_counter()
            try:
                translate(t, regions, embeddings=False)
            except ValueError:  # a refusal is timed like an answer
                refused += 1
            times.append(time.perf_counter() - t0)
    return {**_stats(times), "n_refused": refused}


def bench_file(path: str) -> dict[str, float]:
    rows = load_jsonl(path)
    times = []
    for r in rows:
        t0 = time.perf_counter()
        with contextlib.suppress(ValueError):
            translate(r["text"], r.get("props") or [], embeddings=False)
        times.append(time.perf_counter() - t0)
    return _stats(times)


def bench_challenge(path: str, embeddings: bool) -> dict[str, dict[str, float]]:
    """Per-command latency on a challenge file: first pass, then a warm pass."""
    rows = load_jsonl(path)
    base = Path(path).resolve().parent
    regions = [line_regions(r, base) for r in rows]
    out: dict[str, dict[str, float]] = {}
    emb: object = False
    if embeddings:
        from ltlplan.nl.embeddings import default_grounder

        t0 = time.perf_counter()
        emb = default_grounder(required=True)
        emb._encode(["warm up"])  # the first encode initialises the model's kernels
        out["model_load"] = {"n": 1, "median_ms": (time.perf_counter() - t0) * 1e3}
    outcomes: dict[str, int] = {}
    for label in ("first_pass", "warm_pass"):
        times = []
        for r, regs in zip(rows, regions, strict=True):
            t0 = time.perf_counter()
            try:
                translate(r["text"], regs, embeddings=emb)
                kind = "answered"
            except Exception as e:  # timed like any other outcome
                kind = classify_error(e)[0]
            times.append(time.perf_counter() - t0)
            if label == "warm_pass":
                outcomes[kind] = outcomes.get(kind, 0) + 1
        out[label] = _stats(times)
    out["warm_pass"].update({f"n_{k}": v for k, v in sorted(outcomes.items())})
    return out


#: Phrases for places of the town (tests/python/nl_town.py) that no name, alias, kind or
#: fuzzy match gives: only the embedding model can ground them (or refuse them).
TOWN_PARAPHRASES = [
    "sushi place",
    "thai place",
    "vet",
    "urgent care",
    "grocer",
    "noodle shop",
    "pizza place",
    "bookshop",
    "dental office",
    "fitness center",
    "movie theater",
    "playhouse",
    "flower shop",
    "jeweler",
    "watering hole",
    "gas pump",
    "laundry",
    "barber",
    "pet shop",
    "toy shop",
    "furniture shop",
    "gelato place",
    "aquatics center",
    "town council",
    "law court",
    "curry house",
    "taqueria",
    "espresso bar",
    "animal hospital",
    "shopping center",
]
TOWN_TEMPLATES = ["Go to the {x}.", "Visit {p}, then the {x}.", "Avoid the {x} until you reach {p}."]


def bench_town(embeddings: bool, threads: int | None) -> dict[str, dict[str, float]]:
    """Commands over the invented town of ~100 places.  Without embeddings: kinds and
    proper names (lexical grounding).  With: commands whose place phrase only the
    embedding model can ground, timed with the model loaded and the town's region
    matrix encoded, the phrase caches emptied before each command (every phrase new, as in
    use) and again after an untimed pass with them kept (every phrase seen before)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
    from nl_town import PLACES, town

    regions = town()
    out: dict[str, dict[str, float]] = {}
    if not embeddings:
        texts = [t.format(x=k, p=p) for t in TOWN_TEMPLATES for _r, p, k in PLACES]
        for t in texts:
            with contextlib.suppress(ValueError):
                translate(t, regions, embeddings=False)
        times = []
        for t in texts:
            t0 = time.perf_counter()
            with contextlib.suppress(ValueError):
                translate(t, regions, embeddings=False)
            times.append(time.perf_counter() - t0)
        out["town_lexical"] = _stats(times)
        return out
    from ltlplan.nl.embeddings import default_grounder

    t0 = time.perf_counter()
    emb = default_grounder(required=True)
    if threads is not None:
        emb.threads = threads or None  # 0: leave torch's setting alone
    emb._encode(["warm up"])
    out["town_model_load"] = {"n": 1, "median_ms": (time.perf_counter() - t0) * 1e3}
    from ltlplan.nl.grounding import coerce_regions, region_index

    t0 = time.perf_counter()
    emb.region_matrix(coerce_regions(regions))
    out["town_region_matrix"] = {"n": 1, "median_ms": (time.perf_counter() - t0) * 1e3}
    texts = [
        t.format(x=x, p=PLACES[i % len(PLACES)][1])
        for t in TOWN_TEMPLATES
        for i, x in enumerate(TOWN_PARAPHRASES)
    ]
    for t in texts[:5]:  # the command shapes' parses, as a warm pass would have them
        with contextlib.suppress(ValueError):
            translate(t, regions, embeddings=emb)
    model_s = [0.0]
    call_model = emb._call_model

    def timed(texts: list[str]) -> object:  # the model's share of a command's time
        t0 = time.perf_counter()
        try:
            return call_model(texts)
        finally:
            model_s[0] += time.perf_counter() - t0

    emb._call_model = timed  # type: ignore[method-assign]
    for label, clear in (("town_emb_new_phrase", True), ("town_emb_seen_phrase", False)):
        times = []
        rest = []
        used = 0
        calls0 = emb.encode_calls
        index = region_index(regions)
        if not clear:  # every phrase seen before: one untimed pass fills the caches
            for t in texts:
                with contextlib.suppress(ValueError):
                    translate(t, regions, embeddings=emb)
            calls0 = emb.encode_calls
        cpu = []
        for t in texts:
            if clear:  # the phrase new to the embedding and the fuzzy-match caches
                emb._phrases.clear()
                index._fuzzy_cache.clear()
            model_s[0] = 0.0
            c0 = time.process_time()
            t0 = time.perf_counter()
            try:
                tr = translate(t, regions, embeddings=emb)
                used += any(g.method == "embedding" for g in tr.groundings.values())
            except ValueError:
                pass
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            rest.append(times[-1] - model_s[0])
        out[label] = {
            **_stats(times),
            "n_grounded_by_embedding": used,
            "n_encode_calls": emb.encode_calls - calls0,
        }
        r = _stats(rest)
        out[label + "_without_model"] = {k: r[k] for k in ("n", "median_ms", "p95_ms", "mean_ms", "max_ms")}
        # CPU time of this process per command: what the wall time would be on a free core
        # with one thread (on a busy machine the wall time also counts the waits for a core)
        out[label + "_cpu"] = _stats(cpu)
    emb._call_model = call_model  # type: ignore[method-assign]
    return out


def run_fuzz(n: int, embeddings: bool = False) -> dict[str, float]:
    """The fuzz strategies of the tests on ``n`` inputs in all (a quarter each: phrase
    sequences, mutated challenge sentences, town commands, arbitrary text); failures are
    listed.  With ``embeddings`` the packaged sentence-embedding model grounds the phrases
    lexical matching cannot."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
    import test_nl_challenge_fuzz as fz
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    failures: list[str] = []
    counts = {"answered": 0, "refused": 0}
    emb: object = False
    if embeddings:
        from ltlplan.nl.embeddings import default_grounder

        emb = default_grounder(required=True)

    def one(text: str, regions: object) -> None:
        try:
            counts[fz.check(text, regions, embeddings=emb)] += 1
        except AssertionError as e:
            failures.append(str(e))
        except Exception as e:  # raised outside the translator's call (should not happen)
            failures.append(f"{type(e).__name__} on {text!r}: {str(e)[:200]}")

    strategies = (
        fz.phrase_sequences(),
        fz.mutated_sentences(),
        fz.town_commands(),
        st.tuples(st.text(max_size=60), st.sampled_from(fz.REGIONS)),
    )
    per = max(1, n // len(strategies))
    cfg = settings(max_examples=per, deadline=None, suppress_health_check=list(HealthCheck), database=None)
    t0 = time.perf_counter()
    for strat in strategies:
        cfg(given(strat)(lambda case: one(*case)))()
    out = {
        "inputs": sum(counts.values()) + len(failures),
        **counts,
        "failures": len(failures),
        "wall_s": time.perf_counter() - t0,
    }
    for f in failures[:20]:
        print("fuzz failure:", f)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000, help="synthetic commands (default 2000)")
    ap.add_argument("--repeat", type=int, default=3, help="timed passes over them (default 3)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--dev", help="also time every line of this JSONL file (cold index per region set)")
    ap.add_argument(
        "--challenge",
        nargs="?",
        const=str(
            Path(__file__).resolve().parents[1] / "tests" / "data" / "nl_challenge" / "challenge.jsonl"
        ),
        help="time every command of this challenge file (default: the repository's)",
    )
    ap.add_argument(
        "--embeddings", action="store_true", help="with --challenge / --town: also with the embedding model"
    )
    ap.add_argument("--fuzz", type=int, metavar="N", help="run the fuzz strategies on N inputs in all")
    ap.add_argument(
        "--fuzz-embeddings",
        type=int,
        metavar="N",
        help="the fuzz strategies on N inputs with the embedding model",
    )
    ap.add_argument(
        "--town",
        action="store_true",
        help="time commands over a town of ~100 places (--embeddings: phrases only the model grounds)",
    )
    ap.add_argument(
        "--threads",
        type=int,
        default=1,
        help="torch threads for the embedding model's forward passes (default 1; 0: torch's own setting)",
    )
    ap.add_argument("--json", action="store_true", help="print JSON only")
    args = ap.parse_args(argv)
    out: dict[str, dict[str, float]] = {"fixed_map": bench_fixed_map(args.n, args.repeat, args.seed)}
    if args.dev:
        out["file"] = bench_file(args.dev)
    if args.challenge:
        for k, v in bench_challenge(args.challenge, embeddings=False).items():
            out[f"challenge_{k}"] = v
        if args.embeddings:
            for k, v in bench_challenge(args.challenge, embeddings=True).items():
                out[f"challenge_emb_{k}"] = v
    if args.town:
        out.update(bench_town(False, args.threads))
        if args.embeddings:
            out.update(bench_town(True, args.threads))
    if args.fuzz:
        out["fuzz"] = run_fuzz(args.fuzz)
    if args.fuzz_embeddings:
        out["fuzz_embeddings"] = run_fuzz(args.fuzz_embeddings, embeddings=True)
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    for name, s in out.items():
        if name.startswith("fuzz"):
            print(f"{name:>24}: {s}")
            continue
        if "p95_ms" not in s:
            print(f"{name:>24}: {s['median_ms']:.1f} ms")
            continue
        extra = "".join(f", {k[2:]} {v}" for k, v in s.items() if k.startswith("n_"))
        print(
            f"{name:>24}: {s['n']} commands, median {s['median_ms']:.3f} ms, p95 {s['p95_ms']:.3f} ms, "
            f"mean {s['mean_ms']:.3f} ms, max {s['max_ms']:.3f} ms{extra}"
        )
    ok = out["fixed_map"]["median_ms"] < 10.0
    print(f"median under 10 ms: {'yes' if ok else 'NO'}")
    if any(out[k]["failures"] for k in ("fuzz", "fuzz_embeddings") if k in out):
        return 1
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
