"""``hybridsim linearize SPEC``: trim, then write A, B, C, D (JSON and NPZ; a
``control.StateSpace`` when python-control is installed), optionally check the linear
model against a nonlinear run and draw a frequency response."""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from rich.table import Table

from ..argtypes import number
from ..errors import InputError
from ..report.files import write_json
from ..synth.inputs import as_plain
from ..synth.linearize import step_response_check, trim_and_linearize
from ..synth.operating_point import load_operating_point, parse_assignments
from .design_args import OPERATING_POINT, design_console, file_arguments, g, output_dir


def add_parser(sub: argparse._SubParsersAction) -> None:
    li = sub.add_parser("linearize", help="A, B, C, D about the trim (numerical Jacobians)",
                        description="Trim, then linearise by Richardson-refined central differences "
                                    "(checked against plain central differences); write the model "
                                    "as JSON and NPZ.")
    file_arguments(li, OPERATING_POINT, constants=True)
    li.add_argument("--check-step", metavar="INPUT=AMPLITUDE",
                    help="fly a step of AMPLITUDE on INPUT nonlinearly (digital simulation) and "
                         "compare with the linear model")
    li.add_argument("--check-length", type=number(positive=True, maximum=1e5, unit=" s"), default=10.0,
                    help="length of that run [s]")
    li.add_argument("--bode", metavar="INPUT:OUTPUT", help="plot the frequency response INPUT -> OUTPUT")
    li.add_argument("--bode-vs", action="append", metavar="NAME=VALUE",
                    help="a second curve with this constant set (e.g. m_L=1 for 'load off')")
    li.set_defaults(func=cmd_linearize)


def _largest(M: np.ndarray) -> str:
    """The largest magnitude in a block of the model; "-" for an empty block (a model without
    inputs, outputs or a partition group's states)."""
    return g(float(np.max(np.abs(M)))) if M.size else "-"


def cmd_linearize(args: argparse.Namespace) -> int:
    con = design_console(args)
    sets = parse_assignments(args.set)
    point = load_operating_point(args.file, sets)
    res, lin = trim_and_linearize(point)
    outdir = output_dir(args, point.output)
    stem = Path(args.file).stem
    files = lin.write(outdir / f"{stem}_linear")
    t = Table(title=f"linear model: {point.title} ({len(lin.states)} states, {len(lin.inputs)} inputs, "
                    f"{len(lin.outputs)} outputs)")
    for c in ("block (seed Eqs. 8-10)", "rows x cols", "max |entry|"):
        t.add_column(c, justify="left" if c.startswith("block") else "right")
    groups = list(lin.partition)
    for gi in groups:
        for gj in groups:
            M = lin.block("A", gi, gj)
            t.add_row(str(f"A[{gi} <- {gj}]"), f"{M.shape[0]} x {M.shape[1]}", _largest(M))
        Bg = lin.block("B", gi)
        t.add_row(str(f"B[{gi}]"), f"{Bg.shape[0]} x {Bg.shape[1]}", _largest(Bg))
    t.add_row("C", f"{lin.C.shape[0]} x {lin.C.shape[1]}", _largest(lin.C))
    t.add_row("D", f"{lin.D.shape[0]} x {lin.D.shape[1]}", _largest(lin.D))
    con.print(t)
    ss = lin.state_space()
    con.print(str(f"trim residual {res.max_residual:.3e}; Jacobian check (Richardson vs central "
                     f"differences) {lin.check:.2e} of max |entry|; control.StateSpace: "
                     f"{'built' if ss is not None else 'python-control not installed'}"))
    doc: dict = {"trim_residual": res.max_residual, "jacobian_check": lin.check,
                 "files": [str(f) for f in files]}
    if args.check_step:
        (inp, amp), = parse_assignments([args.check_step], "--check-step").items()
        try:
            chk = step_response_check(point, res, lin, inp, amp, args.check_length)
        except InputError as exc:
            raise exc.located(args.file, f"--check-step {args.check_step}") from None
        plot = outdir / f"{stem}_check_{inp}.png"
        from ..report.plots import xy_plot
        s = chk["worst_state"]
        xy_plot(plot, {f"{s} nonlinear": (chk["t"], chk["nonlinear"][s]),
                       f"{s} linear": (chk["t"], chk["linear"][s])},
                title=f"{inp} step {amp:g}: nonlinear vs linear (worst state)", xlabel="t [s]",
                ylabel=f"deviation of {s}", styles={f"{s} linear": "--"})
        ct = Table(title=f"step {amp:g} on {inp}, {args.check_length:g} s: |nonlinear - linear| / "
                         "max |linear| per state")
        ct.add_column("state")
        ct.add_column("mismatch", justify="right")
        for k, v in sorted(chk["per_state"].items(), key=lambda kv: -kv[1]):
            ct.add_row(k, f"{100 * v:.3f} %")
        con.print(ct)
        con.print(str(f"worst {chk['worst_state']}: {100 * chk['worst']:.3f} % of the input's effect; "
                         f"wrote {plot}"))
        doc["step_check"] = {k: chk[k] for k in ("input", "amplitude", "length", "per_state",
                                                  "worst_state", "worst")}
    if args.bode:
        inp, sep, outp = args.bode.partition(":")
        if not sep:
            raise InputError(f"--bode '{args.bode}'", place="--bode", expected="INPUT:OUTPUT")
        omega = np.logspace(-1, 1.3, 400)
        try:
            curves = {"as given": lin.frequency_response(inp, outp, omega)}
        except InputError as exc:
            raise exc.located(args.file, f"--bode {args.bode}") from None
        for item in args.bode_vs or []:
            extra = parse_assignments([item], "--bode-vs")
            p2 = load_operating_point(args.file, {**sets, **extra})
            curves[item] = trim_and_linearize(p2)[1].frequency_response(inp, outp, omega)
        plot = outdir / f"{stem}_bode_{inp}_{outp}.png"
        from ..synth.plots import bode_plot
        bode_plot(plot, omega, curves, title=f"G {inp} -> {outp}: {point.title}")
        con.print(str(f"wrote {plot}"))
    write_json(outdir / f"{stem}_linearize.json", as_plain(doc))
    con.print(str("wrote " + ", ".join(str(f) for f in files)))
    if args.quiet:
        print(f"linearize: {len(lin.states)} states, trim residual {res.max_residual:.2e}, "
              f"Jacobian check {lin.check:.1e}" +
              (f", step check {100 * doc['step_check']['worst']:.3f} %" if "step_check" in doc else ""))
    return 0
