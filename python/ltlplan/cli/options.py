"""The flags several subcommands share: planner options (one flag per key of
:func:`ltlplan.plan.default_options`, the library's spelling), ``KEY=VALUE`` lists (``--tracking``)
and the translator's flags.

The planning flags (the argument group :data:`PLANNING_GROUP`) are one flag per plan option
(``_core.plan_option_keys()``: ``--KEY``, with ``--dashed-key`` as an alias) and the flags of
:data:`CLI_ONLY_FLAGS`, which set no plan option; ``tests/python/test_cli_options.py`` checks
that the two agree."""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from typing import Any

from ..plan import HIGH_LEVEL, PLANNERS, default_options
from .common import CliError, flag

# planner options: (type, help); any other key of default_options() is added generically
PLANNER_FLAGS: dict[str, tuple[Any, str]] = {
    "step_size": (float, "RRT step (m)"),
    "goal_bias": (float, "share of samples drawn in the stage target"),
    "max_iterations": (int, "iterations (RRT) / samples (PRM) per stage"),
    "num_samples": (int, "PRM* samples per improvement round"),
    "k_neighbors": (int, "PRM neighbours per node"),
    "clearance": (float, "preferred distance from forbidden cells and obstacles (m)"),
    "low_level": (("channel", "sampling"), "stage paths: route channel guaranteed, or pure sampling"),
    "corridor": (("route", "safe"), "cells motions may pass through: route cells only, or any safe cell"),
    "timeout_s": (float, "time budget of the whole call (s)"),
    "max_expansions": (int, "product-search budget in expanded states (0: none)"),
    "nearest_neighbors": (("kdtree", "linear"), "nearest-neighbour structure"),
    "record_graph": (bool, "keep the RRT trees / PRM roadmaps (drawn with --plot)"),
    "shorten": (bool, "shorten the path inside the allowed cells (default on)"),
    "shorten_iterations": (int, "random shortcut attempts per stage"),
    "shorten_task": (bool, "shorten the whole task: stage points slide in their goals (default on)"),
    "anytime_iterations": (int, "iterations spent improving after the first solution (RRT*, PRM*; and RRT, RRT-Connect, PRM from the route-channel path)"),
    "max_replans": (int, "high-level re-routes after a low-level failure"),
    "portal_step": (float, "spacing of sampled points on portals (m; 0: automatic)"),
    "visit_depth": (
        float,
        "how far inside a region the robot's centre must get to visit it (m; default: robot radius)",
    ),
}
_NOT_FLAGS = ("planner", "high_level", "seed")  # plan options with flags of their own below

PLANNING_GROUP = "planning"
# The planning flags that are no plan option (dest: what they set instead).
CLI_ONLY_FLAGS: dict[str, str] = {
    "merge": "--no-merge: plan(merge=False), the decomposition's unmerged grid",
    "max_cells": "--max_cells: plan(max_cells=...), the decomposition's size guard",
    "tracking": "--tracking KEY=VALUE: the tracker's options for --verify (plan(tracking=...))",
}


def planner_keys() -> list[str]:
    defaults = default_options()  # the options this core accepts
    keys = [k for k in PLANNER_FLAGS if k in defaults]
    keys += [
        k
        for k, v in defaults.items()
        if k not in PLANNER_FLAGS and k not in _NOT_FLAGS and isinstance(v, (bool, int, float, str))
    ]
    return keys


def planner_options(args: argparse.Namespace) -> dict[str, Any]:
    return {k: getattr(args, k) for k in planner_keys() if getattr(args, k, None) is not None}


def parse_assignments(items: Sequence[str] | None, what: str) -> dict[str, Any]:
    """``["kp=4", "dt=0.02"]`` -> ``{"kp": 4, "dt": 0.02}`` (values read as JSON, else text)."""
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise CliError(f"{what}: expected KEY=VALUE, got '{item}'")
        try:
            value: Any = json.loads(text)
        except json.JSONDecodeError:
            value = text
        out[key.strip().replace("-", "_")] = value
    return out


def add_planner_flags(parser: argparse.ArgumentParser) -> None:
    p = parser.add_argument_group(
        PLANNING_GROUP, "plan options (the library's keys; --dashed-names are aliases) and the decomposition"
    )
    flag(
        p,
        "planner",
        default="rrt",
        help=f"low-level planner: {', '.join(PLANNERS)}, or ompl:NAME with the OMPL backend (default rrt)",
    )
    flag(
        p,
        "high_level",
        default="dijkstra",
        choices=HIGH_LEVEL,
        help="route search: dijkstra (shortest), bfs (fewest cells, as in the paper), none (goal scheduling)",
    )
    flag(p, "seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--no-merge", dest="merge", action="store_false", help="use the paper's unmerged grid")
    flag(
        p,
        "max_cells",
        type=int,
        help="size guard of the decomposition: refuse a larger one, with its size (default 4000000; 0: none)",
    )
    defaults = default_options()
    for key in planner_keys():
        kind, text = PLANNER_FLAGS.get(key, (type(defaults.get(key, "")), "planner option"))
        if key in defaults:
            text += f" (default {json.dumps(defaults[key])})"
        if kind is bool:
            names = [f"--{key}"] + ([f"--{key.replace('_', '-')}"] if "_" in key else [])
            p.add_argument(*names, dest=key, action=argparse.BooleanOptionalAction, default=None, help=text)
        elif isinstance(kind, tuple):
            flag(p, key, choices=kind, help=text)
        else:
            flag(p, key, type=kind, help=text)
    p.add_argument(
        "--tracking",
        action="append",
        metavar="KEY=VALUE",
        help="tracker option for --verify (repeatable), e.g. --tracking kp=4 --tracking dt=0.02",
    )


def add_nl_flags(p: argparse.ArgumentParser, pick: bool = False) -> None:
    p.add_argument(
        "--method",
        default="rules",
        choices=("rules", "llm", "api"),
        help="translator: rules (offline, default), llm (local transformers model), api (OpenAI-compatible)",
    )
    p.add_argument("--model", help="model directory or name (llm/api)")
    flag(p, "base_url", help="OpenAI-compatible endpoint (api)")
    flag(p, "api_key_env", help="environment variable holding the API key (api)")
    flag(p, "num_votes", type=int, help="samples per command, voted by DFA equivalence (llm/api)")
    p.add_argument("--device", help="torch device (llm)")
    p.add_argument(
        "--no-embeddings",
        dest="embeddings",
        action="store_false",
        help="ground phrases by name and alias only (no sentence-embedding model)",
    )
    if pick:
        p.add_argument(
            "--pick",
            type=int,
            metavar="N",
            help="when the English task has several readings (they are listed), take reading N (1-based)",
        )
