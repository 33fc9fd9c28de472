"""``hybridsim tape build PROBLEM``: scale a problem and write its run tape."""
from __future__ import annotations

import argparse
from pathlib import Path
from ..argtypes import number
from ..errors import ScalingError, numerical_failures_as
from ..report.terminal import console



def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tape", help="run tapes: build one from a problem file")
    tsub = p.add_subparsers(dest="tape_command", metavar="SUBCOMMAND")
    b = tsub.add_parser("build", help="problem → scaling → pot settings → checks → run tape",
                        description="Scale the problem onto its annotated patch, compute pot settings, "
                                    "DAC tables, static-check values and the dynamic-check case, and "
                                    "write the run tape.")
    b.add_argument("problem", help="problem file (YAML)")
    b.add_argument("-o", "--out", help="run tape to write (default: the problem's 'tape', else "
                                       "PROBLEM_tape.yaml next to it)")
    b.add_argument("--time-scale", type=number(positive=True, maximum=1e9), help="override the problem's time scale β")
    b.add_argument("--patch", metavar="auto|manual|PATCHBOARD",
                   help="auto: generate the annotated patchboard from the equations (written to the "
                        "problem's 'patchboard' when it says 'patch: auto', else beside the tape as "
                        "TAPE_patch.yaml); manual: use the problem's patchboard; PATCHBOARD: use that "
                        "annotated patchboard (default: what the problem file says)")
    b.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                   help="build with a constant of the problem set to VALUE (repeatable)")
    b.add_argument("--quiet", action="store_true", help="no tables")
    b.add_argument("--json", action="store_true", help="print the pot listing and scaling as JSON")
    b.set_defaults(func=cmd_build)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


@numerical_failures_as(ScalingError, "the scaling", "problem")
def cmd_build(args: argparse.Namespace) -> int:
    import json
    from ..errors import ScalingError
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
    from ..tape.digital_sim import reporting_progress
    from ..api import build
    con = console(stderr=True) if args.json else console()   # --json: stdout holds the JSON alone
    bar = Progress(TextColumn("{task.description}", markup=False), BarColumn(),
                   TextColumn("{task.percentage:>3.0f}%"), TimeElapsedColumn(), console=console(stderr=True),
                   transient=True, disable=args.quiet)
    tasks: dict[str, object] = {}

    def simulated(name: str, t: float, length: float) -> None:   # every digital simulation reports here
        key = f"digital simulation of {name}: {length:g} s"
        if key not in tasks:
            tasks[key] = bar.add_task(key, total=length)
        bar.update(tasks[key], completed=t)

    try:
        with bar, reporting_progress(simulated):
            res = build(args.problem, args.out, time_scale=args.time_scale, patch=args.patch, set=args.sets)
    except ScalingError as exc:
        sc = getattr(exc, "scaling", None)
        if sc is not None and not args.quiet:
            print_build(sc, con)
        raise
    if args.json:
        keys = ("pot_listing", "scaling", "pots", "ics", "params") + (("autopatch",) if res.autopatch else ())
        print(json.dumps({k: res.tape[k] for k in keys}, indent=2, default=str))
    elif not args.quiet:
        print_build(res.scaling, con)
    if res.autopatch is not None and not args.json:
        from ..report.autopatch_table import autopatch_table
        if not args.quiet:
            con.print(autopatch_table(res.autopatch.summary()))
            for d in res.autopatch.dfgs:
                con.print(f"  DFG {d['id']} = {d['represents']}: {d['breakpoints']} breakpoints, worst error "
                          f"{d['worst_error_mu']:.2g} MU", highlight=False, markup=False)
        con.print(f"patchboard generated: {Path(res.problem.patchboard).resolve()}  ({res.autopatch.total} components, "
                  f"{res.autopatch.inverters} inverter(s))", highlight=False)
    changed = {Path(f) for f in res.changed}
    same = [f.name for f in res.files[1:] if Path(f) not in changed]
    written = [f.name for f in res.files[1:] if Path(f) in changed]
    con.print(f"run tape {'written' if Path(res.tape_path) in changed else 'unchanged'}: {res.tape_path}"
              + (f"  (+ {', '.join(written)})" if written else "")
              + (f"; unchanged, not rewritten: {', '.join(same)}" if same and written else ""), highlight=False)
    return 0


def print_build(sc, con) -> None:
    """The scaling table, the scaled equations, the pot listing, faults and warnings."""
    from rich.table import Table

    from ..report.pot_listing import pot_table
    from ..report.terminal import styled
    from ..tape.build import listing_of
    from ..tape.scaling import scaled_equations
    tab = Table(title="scaling", title_justify="left")
    for col in ("signal", "represents", "scale", "from"):
        tab.add_column(col)
    for s in sc.problem.states:
        tab.add_row(f"state {s}", s, f"{sc.maxima[s]:.6g} {sc.problem.states[s].unit}", sc.maxima_from[s])
    for sid, sig in sc.signals.items():
        if sig.expr is not None:
            rate = f" (rate ×{sc.rates[sid]:g})" if sid in sc.rates else ""
            tab.add_row(sid + rate, sig.expr.text, f"{sig.scale:.6g}", sig.scale_from)
    con.print(tab)
    con.print(styled(("scaled equations", "bold"), " (problem time, β = %g):" % sc.beta))
    for line in scaled_equations(sc):
        con.print("  " + line, highlight=False, markup=False)
    con.print(pot_table(listing_of(sc)))
    for f in sc.faults:
        con.print(styled(("fault:", "bold red"), f" {f}"))
    for w in sc.warnings:
        con.print(styled(("warning:", "yellow"), f" {w}"))
    for n in sc.notes:
        con.print(f"note: {n}")
