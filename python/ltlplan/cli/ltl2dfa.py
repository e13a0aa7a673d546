"""``ltlplan ltl2dfa``: an LTLf formula's DFA (JSON table, HOA, DOT or a figure)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .. import ltl
from ..map import Map
from .common import EXIT_OK, new_figure, save_figure, say, write_output


def add_parser(sub: Any) -> None:
    """Add ``ltl2dfa`` to the subcommands ``sub``."""
    p = sub.add_parser("ltl2dfa", help="translate an LTLf formula to a DFA")
    p.add_argument("formula")
    p.add_argument("--map", help="build the DFA over this map's letters (and check its propositions)")
    p.add_argument("--json", metavar="FILE", help="write the ltlplan.dfa JSON table ('-' for stdout)")
    p.add_argument("--hoa", metavar="FILE", help="write HOA v1 ('-' for stdout)")
    p.add_argument("--dot", metavar="FILE", help="write graphviz DOT ('-' for stdout)")
    p.add_argument("--plot", metavar="FILE", help="draw the DFA (graphviz when 'dot' is installed)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``ltlplan ltl2dfa``: the DFA table goes to stdout unless an output is given."""
    formula = ltl.parse(args.formula)
    letters = None
    if args.map:
        m = Map.from_json(args.map)
        ltl.check_propositions(formula, m.region_names)
        letters = [set(x) for x in m.decompose().letters()]
    dfa = ltl.to_dfa(formula, letters=letters)
    say(f"formula: {formula}")
    say(f"reading: {ltl.to_english(formula)}")
    say(
        f"DFA: {dfa.num_states} states, initial {dfa.initial}, accepting {sorted(dfa.accepting)}, "
        f"trap {dfa.trap}, {len(dfa.letters)} letters"
    )
    wrote = False
    for name, text in (("json", dfa.to_json), ("hoa", dfa.to_hoa), ("dot", dfa.to_dot)):
        target = getattr(args, name)
        if target:
            write_output(target, text())
            wrote = True
    if args.plot:
        from ..plotting import plot_dfa

        fig, ax = new_figure()
        plot_dfa(ax, dfa)
        save_figure(fig, args.plot)
        say(f"wrote {args.plot}")
        wrote = True
    if not wrote:  # the table is the data: printed even with --quiet
        sys.stdout.write(dfa.to_json().rstrip("\n") + "\n")
    return EXIT_OK
