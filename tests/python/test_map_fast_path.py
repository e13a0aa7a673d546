"""Map.from_dict reads well-formed dicts directly; the general path (dict -> JSON document ->
Map::fromJson) is its oracle: both must accept the same maps with the same result and reject
the same maps with the same message."""

from __future__ import annotations

import copy
import json
import math
import random
from pathlib import Path

import pytest

from ltlplan import _core

ROOT = Path(__file__).resolve().parents[2]


def outcome(data, fast: bool):
    try:
        m = _core.Map.from_dict(data, fast=fast)
    except (ValueError, TypeError) as e:
        return ("error", type(e).__name__, str(e))
    return ("map", m.to_json_text(), tuple(m.warnings))


def corpus() -> list[dict]:
    maps = []
    for pattern in ("examples/*.json", "benchmarks/maps/*.json", "tests/data/**/*.json"):
        for p in sorted(ROOT.glob(pattern)):
            try:
                data = json.loads(p.read_text())
            except (json.JSONDecodeError, UnicodeDecodeError):
                continue
            if isinstance(data, dict) and "workspace" in data:
                maps.append(data)
    return maps


def test_corpus_has_good_and_bad_maps():
    kinds = {outcome(d, True)[0] for d in corpus()}
    assert kinds == {"map", "error"}


@pytest.mark.parametrize("index", range(len(corpus())))
def test_corpus_maps_agree(index):
    data = corpus()[index]
    assert outcome(data, True) == outcome(data, False)


REPLACEMENTS = [
    None,
    True,
    0,
    1,
    -3,
    2**70,
    1.5,
    math.nan,
    math.inf,
    "x",
    "rect",
    "",
    [],
    {},
    [0, 0, 1, 1],
    (0.0, 0.0, 2.0, 2.0),
    [1, 0, 0, 1],
    [0.5, 0.5],
    ["a"],
    {"rect": [0, 0, 1, 1]},
]


def paths(obj, prefix=()):
    """Every (container, key) position in a nested dict/list."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield (*prefix, k)
            yield from paths(v, (*prefix, k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield (*prefix, i)
            yield from paths(v, (*prefix, i))


def mutate(data: dict, rng: random.Random) -> dict:
    d = copy.deepcopy(data)
    path = rng.choice(list(paths(d)))
    parent = d
    for k in path[:-1]:
        parent = parent[k]
    action = rng.random()
    if action < 0.15 and isinstance(parent, dict):
        del parent[path[-1]]
    elif action < 0.25 and isinstance(parent, dict):
        parent["unexpected_" + str(path[-1])] = 1
    else:
        parent[path[-1]] = copy.deepcopy(rng.choice(REPLACEMENTS))
    return d


@pytest.mark.parametrize("base", ["examples/paper.json", "benchmarks/maps/narrow.json"])
def test_mutated_maps_agree(base):
    data = json.loads((ROOT / base).read_text())
    rng = random.Random(7)
    accepted = rejected = 0
    for _ in range(1500):
        d = mutate(data, rng)
        fast, general = outcome(d, True), outcome(d, False)
        assert fast == general, d
        if fast[0] == "map":
            accepted += 1
        else:
            rejected += 1
    # The mutations reach both outcomes often enough to mean something.
    assert accepted > 100 and rejected > 300
