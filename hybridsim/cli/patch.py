"""``hybridsim patch FILE``: validate a patchboard and list its components in evaluation order."""
from __future__ import annotations

import argparse

from rich.table import Table

from ..machine.patchboard import load_patchboard
from ..report.terminal import console


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("patch", help="validate a patchboard and list its components in evaluation order")
    p.add_argument("patchboard")
    p.set_defaults(func=cmd_patch)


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
