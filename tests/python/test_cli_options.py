"""The command line's planning flags and the core's plan options agree: every plan option
(``_core.plan_option_keys()``, the one list) has exactly one flag spelled as its key, and every
planning flag is a plan option or one of the documented command-line-only flags."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import pytest

from ltlplan import _core, default_options
from ltlplan.cli import build_parser
from ltlplan.cli.options import CLI_ONLY_FLAGS, PLANNING_GROUP

ROOT = Path(__file__).resolve().parents[2]


def _subparser(name: str) -> argparse.ArgumentParser:
    parser = build_parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            sub: argparse.ArgumentParser = action.choices[name]
            return sub
    raise AssertionError("no subcommands")


def _planning_actions(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    groups = [g for g in parser._action_groups if g.title == PLANNING_GROUP]
    assert len(groups) == 1, [g.title for g in parser._action_groups]
    return list(groups[0]._group_actions)


def _by_dest(parser: argparse.ArgumentParser) -> dict[str, list[argparse.Action]]:
    out: dict[str, list[argparse.Action]] = {}
    for a in parser._actions:
        out.setdefault(a.dest, []).append(a)
    return out


def _core_accepts(key: str, value: Any) -> bool:
    try:
        _core.timeout_result({key: value}, "")  # the core's option reader, nothing planned
    except ValueError:
        return False
    return True


def test_every_plan_option_has_exactly_one_flag_spelled_as_its_key() -> None:
    plan = _subparser("plan")
    dests = _by_dest(plan)
    keys = _core.plan_option_keys()
    assert len(keys) == len(set(keys)) >= 20
    for key in keys:
        actions = dests.get(key, [])
        assert len(actions) == 1, (key, [a.option_strings for a in actions])
        (action,) = actions
        assert f"--{key}" in action.option_strings, (key, action.option_strings)
        # the only other spellings: the dashed alias and, for on/off options, the --no- forms
        allowed = {f"--{key}", f"--{key.replace('_', '-')}", f"--no-{key}", f"--no-{key.replace('_', '-')}"}
        assert set(action.option_strings) <= allowed, (key, action.option_strings)


def test_every_planning_flag_is_a_plan_option_or_documented_as_cli_only() -> None:
    keys = set(_core.plan_option_keys())
    assert not keys & set(CLI_ONLY_FLAGS), "a plan option listed as command-line only"
    cli_doc = (ROOT / "docs" / "cli.md").read_text()
    for action in _planning_actions(_subparser("plan")):
        assert action.dest in keys or action.dest in CLI_ONLY_FLAGS, (action.dest, action.option_strings)
        if action.dest in CLI_ONLY_FLAGS:
            assert any(f"`{s}" in cli_doc for s in action.option_strings), action.option_strings
    planning = {a.dest for a in _planning_actions(_subparser("plan"))}
    assert planning == keys | set(CLI_ONLY_FLAGS)


@pytest.mark.parametrize("key", _core.plan_option_keys())
def test_flag_values_are_what_the_core_reads(key: str) -> None:
    # The flag's type or choices: every value the flag lets through is one the core's option
    # reader takes; a value of the wrong type is refused by the flag and by the core.
    (action,) = _by_dest(_subparser("plan"))[key]
    default = default_options()[key]
    # a flag with a default of its own has the core's (the others leave the option out)
    assert action.default is None or action.default == default, (key, action.default, default)
    if action.choices is not None:
        for choice in action.choices:
            assert _core_accepts(key, choice), (key, choice)
        assert not _core_accepts(key, "no-such-value")
        if isinstance(default, str):
            assert default in action.choices
    elif isinstance(action, argparse.BooleanOptionalAction):
        assert isinstance(default, bool)
        assert _core_accepts(key, True) and _core_accepts(key, False)
        assert not _core_accepts(key, "yes")
    else:
        kind = action.type or str
        assert kind in (int, float, str), (key, kind)
        if kind is str:
            assert _core_accepts(key, "rrt" if key == "planner" else "x")
        else:
            # the default has the flag's type (None: no default, e.g. visit_depth)
            assert default is None or type(default) is kind or (kind is float and type(default) is int), (
                key,
                default,
                kind,
            )
            assert _core_accepts(key, kind("1"))
            assert not _core_accepts(key, "1")


def test_a_new_plan_option_without_its_own_help_is_noticed() -> None:
    # planner_keys() adds a flag for a key the command line does not know yet; its help would be
    # the generic "planner option": every key has its own.
    for action in _planning_actions(_subparser("plan")):
        assert action.help and not action.help.startswith("planner option"), action.dest
