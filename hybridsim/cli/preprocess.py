"""``hybridsim preprocess VEHICLE``: the data preprocessor on the command line (seed 000 §5.3)."""
from __future__ import annotations

import argparse

from ..report.terminal import console


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("preprocess", help="raw trajectory/aero/inertia data → coefficient tables",
                       description="Reduce a vehicle file (kind: vehicle_data) to the time-varying "
                                   "coefficients K1..K25 of the small-perturbation equations at every "
                                   "data update point (seed 000 §5.3) and write them as a CSV table.")
    p.add_argument("vehicle", help="vehicle file (YAML, kind: vehicle_data)")
    p.add_argument("-o", "--out", help="CSV to write (default: the file's output.csv)")
    p.add_argument("--quiet", action="store_true", help="no table")
    p.set_defaults(func=cmd_preprocess)


def cmd_preprocess(args: argparse.Namespace) -> int:
    from rich.table import Table
    from ..tape.preprocess import K_MEANING, preprocess
    vd, K, path = preprocess(args.vehicle, args.out)
    con = console()
    if not args.quiet:
        mid = len(K["t"]) // 2
        tab = Table(title=f"coefficients of {vd.title} ({len(K['t'])} update points, "
                          f"every {vd.update_interval:g} s)")
        for col in ("K", "meaning", "t = 0", f"t = {K['t'][mid]:g}", f"t = {vd.length:g}", "max |K|"):
            tab.add_column(col, justify="left" if col in ("K", "meaning") else "right")
        for k, what in K_MEANING.items():
            v = K[k]
            tab.add_row(k, what, f"{v[0]:.5g}", f"{v[mid]:.5g}", f"{v[-1]:.5g}", f"{abs(v).max():.5g}")
        con.print(tab)
    con.print(f"coefficient table written: {path}  (stand-in data: see {vd.file})", highlight=False)
    return 0
