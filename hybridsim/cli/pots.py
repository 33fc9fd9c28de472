"""``hybridsim pots TAPE``: set the pots from a run tape and list them."""
from __future__ import annotations

import argparse

from ..report.terminal import console


def add_parser(sub: argparse._SubParsersAction) -> None:
    q = sub.add_parser("pots", help="set the pots from a run tape and list them")
    q.add_argument("tape")
    q.set_defaults(func=cmd_pots)


def cmd_pots(args: argparse.Namespace) -> int:
    from ..digital.console import analog_from_tape
    from ..report.pot_listing import pot_table
    from ..tape.pot_listing import pot_listing
    from ..tape.runtape import load_tape
    tape = load_tape(args.tape)
    console().print(pot_table(pot_listing(tape, analog_from_tape(tape)), f"Pot listing — {tape.name}"))
    return 0
