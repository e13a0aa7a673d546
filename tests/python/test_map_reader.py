"""One map reader: ``Map.from_dict`` converts the dict into a JSON document and hands it to the
C++ reader (``Map::fromJson``). Its oracle is the same map given as JSON text (parsed by the
JSON library, then the same reader): both must accept the same maps with the same result and
reject the same maps with the same message. Values that JSON cannot hold are refused with
their place in the dict."""

from __future__ import annotations

import copy
import json
import math
import random
from pathlib import Path

import numpy as np
import pytest

import ltlplan
from ltlplan import _core

ROOT = Path(__file__).resolve().parents[2]


def outcome(data, text: bool):
    """("map", JSON text, warnings) or ("error", type, message) of reading ``data``."""
    try:
        m = _core.Map.from_json_text(json.dumps(data, allow_nan=False)) if text else _core.Map.from_dict(data)
    except (ValueError, TypeError) as e:
        return ("error", type(e).__name__, str(e))
    return ("map", m.to_json_text(), tuple(m.warnings))


def representable(data) -> bool:
    """Whether JSON text can hold ``data`` (NaN and infinity cannot)."""
    try:
        json.dumps(data, allow_nan=False)
    except ValueError:
        return False
    return True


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
    kinds = {outcome(d, False)[0] for d in corpus()}
    assert kinds == {"map", "error"}


def read_both(data):
    """The dict's outcome, checked against the JSON text's where JSON can hold the data.

    NaN and infinity (which Python's JSON reader accepts but JSON text cannot hold) must be
    refused where the reader takes a number, with the field named first."""
    got = outcome(data, False)
    if representable(data):
        assert got == outcome(data, True), data
    elif got[0] == "error":
        assert "finite" in got[2] or "must be" in got[2], got
        assert got[2].split(":")[0] and " " not in got[2].split(":")[0], got
    return got


@pytest.mark.parametrize("index", range(len(corpus())))
def test_corpus_maps_read_the_same_from_a_dict_and_from_text(index):
    read_both(corpus()[index])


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
def test_mutated_maps_read_the_same_from_a_dict_and_from_text(base):
    data = json.loads((ROOT / base).read_text())
    rng = random.Random(7)
    accepted = rejected = not_json = 0
    for _ in range(1500):
        d = mutate(data, rng)
        got = read_both(d)
        not_json += not representable(d)
        if got[0] == "map":
            accepted += 1
        else:
            rejected += 1
    # The mutations reach both outcomes often enough to mean something.
    assert accepted > 100 and rejected > 300 and not_json > 50


def paper() -> dict:
    return json.loads((ROOT / "examples" / "paper.json").read_text())


def test_tuples_and_numpy_scalars_read_as_json_numbers_and_arrays():
    data = paper()
    plain = _core.Map.from_dict(data).to_json_text()
    converted = copy.deepcopy(data)
    converted["start"] = tuple(np.float64(x) for x in data["start"])
    converted["schema_version"] = np.int64(data["schema_version"])
    converted["obstacles"][0]["rect"] = [np.float64(x) for x in data["obstacles"][0]["rect"]]
    converted["regions"] = tuple(converted["regions"])
    assert _core.Map.from_dict(converted).to_json_text() == plain


@pytest.mark.parametrize(
    ("place", "value", "message"),
    [
        (("obstacles", 1, "rect"), np.array([0.0, 0.0, 1.0, 1.0]), r"^obstacles\[1\]\.rect: ndarray is not a JSON value"),
        (("obstacles", 0, "rect", 2), {1, 2}, r"^obstacles\[0\]\.rect\[2\]: set is not a JSON value"),
        (("tasks",), {"t": {"ltl": object()}}, r"^tasks\.t\.ltl: object is not a JSON value"),
        (("regions", 2), {1: "g"}, r"^regions\[2\]: keys must be strings"),
        (("start",), [math.nan, 1.0], r"^start.*finite"),
        (("obstacles", 0, "rect", 1), math.inf, r"^obstacles\[0\]\.rect.*finite"),
        (("robot_radius",), True, r"^robot_radius: must be a number"),
        (("regions", 0, "rect"), [2.0, 0.0, 1.0, 1.0], r"^regions\[0\]\.rect: xmin"),
    ],
)
def test_errors_name_the_offending_field(place, value, message):
    data = paper()
    parent = data
    for k in place[:-1]:
        parent = parent[k]
    parent[place[-1]] = value
    with pytest.raises(ValueError, match=message):
        _core.Map.from_dict(data)
    with pytest.raises(ValueError, match=message):
        ltlplan.Map.from_dict(data)


def test_a_map_that_is_not_a_dict_is_refused():
    with pytest.raises(ValueError, match="map: must be a JSON object"):
        ltlplan.Map.from_dict([1, 2])  # type: ignore[arg-type]
