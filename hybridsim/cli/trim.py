"""``hybridsim trim SPEC``: solve the operating-point file's trim (Newton) and report the
residual."""
from __future__ import annotations

import argparse
from pathlib import Path

from rich.table import Table

from ..report.files import write_json
from ..synth.inputs import as_plain
from ..synth.operating_point import OperatingPoint, load_operating_point, parse_assignments
from ..synth.trim import TrimResult, trim
from .design_args import OPERATING_POINT, design_console, file_arguments, g, output_dir


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser("trim", help="trim a problem at an operating point (Newton)",
                       description="Solve the operating-point file's trim: the free unknowns at which "
                                   "the chosen derivatives vanish; report the residual.")
    file_arguments(t, OPERATING_POINT, constants=True)
    t.set_defaults(func=cmd_trim)


def _trim_table(point: OperatingPoint, res: TrimResult) -> Table:
    t = Table(title=f"trim: {point.title}")
    for c in ("unknown", "value", "residual state", "d/dt"):
        t.add_column(c, justify="left" if c in ("unknown", "residual state") else "right")
    for (name, value), (rname, r) in zip(res.free.items(), res.residuals.items()):
        t.add_row(name, g(value), rname, f"{r:.2e}")
    return t


def cmd_trim(args: argparse.Namespace) -> int:
    con = design_console(args)
    point = load_operating_point(args.file, parse_assignments(args.set))
    res = trim(point)
    out = output_dir(args, point.output) / f"{Path(args.file).stem}_trim.json"
    write_json(out, as_plain({"title": point.title, "free": res.free, "residuals": res.residuals,
                              "max_residual": res.max_residual, "iterations": res.iterations,
                              "history": res.history, "set": point.settings,
                              "state": dict(zip(point.model.names, res.x))}))
    if point.trim is None:
        con.print("no trim section: the point is used as given")
    else:
        con.print(_trim_table(point, res))
    con.print(str(f"max |residual| {res.max_residual:.3e} after {res.iterations} Newton steps "
                     f"(history {', '.join(f'{h:.1e}' for h in res.history)}); wrote {out}"))
    if args.quiet:
        print(f"trim: max |residual| {res.max_residual:.3e} in {res.iterations} steps")
    return 0
