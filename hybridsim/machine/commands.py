"""``hybridsim patch FILE`` (validate a patchboard, show its evaluation order) and
``hybridsim pots TAPE`` (set the pots from a tape and list them)."""
from __future__ import annotations

import argparse

from rich.table import Table

from .patchboard import load_patchboard
from ..report.terminal import console


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("patch", help="validate a patchboard and list its components in evaluation order")
    p.add_argument("patchboard")
    p.set_defaults(func=cmd_patch)
    q = sub.add_parser("pots", help="set the pots from a run tape and list them")
    q.add_argument("tape")
    q.set_defaults(func=cmd_pots)


def cmd_patch(args: argparse.Namespace) -> int:
    patch = load_patchboard(args.patchboard)
    t = Table(title=f"{patch.name}: {len(patch.components)} components, evaluation order",
              title_justify="left")
    for col in ("#", "id", "type", "inputs", "parameters"):
        t.add_column(col)
    for i, cid in enumerate(patch.order):
        c = patch[cid]
        ins = [f"{w.source}×{w.gain:g}" for w in c.inputs] + [f"{k}={w.source}" for k, w in c.ports.items()]
        prm = ", ".join([f"{k}={v:g}" for k, v in c.params.items()]
                        + [f"{k}={v}" for k, v in c.spec.items()]
                        + ([f"table: {len(c.tables['time'])} points"] if "time" in c.tables else []))
        t.add_row(str(i), cid, c.kind, ", ".join(ins), prm)
    console().print(t)
    return 0


def cmd_pots(args: argparse.Namespace) -> int:
    from ..digital.console import analog_from_tape
    from ..report.pot_listing import pot_listing, pot_table
    from ..tape.runtape import load_tape
    tape = load_tape(args.tape)
    console().print(pot_table(pot_listing(tape, analog_from_tape(tape)), f"Pot listing — {tape.name}"))
    return 0
