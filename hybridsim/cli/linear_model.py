"""``hybridsim trim | linearize | modes``: operating points, linear models and their modes.

- ``trim SPEC`` solves the operating-point file's trim (Newton) and reports the
  residual;
- ``linearize SPEC`` trims, then writes A, B, C, D (JSON and NPZ; a
  ``control.StateSpace`` when python-control is installed), optionally checks the
  linear model against a nonlinear run and draws a frequency response;
- ``modes FILE`` lists the open-loop eigenvalues of a linear model file, an
  operating-point file, a ``synth`` output-feedback input or a problem file
  (linearised at its ICs), and sweeps a constant of an operating point.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.table import Table

from ..errors import InputError
from ..report.files import write_json
from ..report.terminal import console
from ..yamlio import load_yaml
from ..synth.inputs import as_plain
from ..synth.linearize import LinearModel, linearize, load_linear_model, step_response_check
from ..synth.modes import Mode, modes, of_class
from ..synth.operating_point import Model, OperatingPoint, load_operating_point, parse_assignments
from ..synth.trim import TrimResult, trim


def add_parser(sub: argparse._SubParsersAction) -> None:
    t = sub.add_parser("trim", help="trim a problem at an operating point (Newton)",
                       description="Solve the operating-point file's trim: the free unknowns at which "
                                   "the chosen derivatives vanish; report the residual.")
    _common(t)
    t.set_defaults(func=cmd_trim)
    li = sub.add_parser("linearize", help="A, B, C, D about the trim (numerical Jacobians)",
                        description="Trim, then linearise by Richardson-refined central differences "
                                    "(checked against plain central differences); write the model "
                                    "as JSON and NPZ.")
    _common(li)
    li.add_argument("--check-step", metavar="INPUT=AMPLITUDE",
                    help="fly a step of AMPLITUDE on INPUT nonlinearly (digital simulation) and "
                         "compare with the linear model")
    li.add_argument("--check-length", type=float, default=10.0, help="length of that run [s]")
    li.add_argument("--bode", metavar="INPUT:OUTPUT", help="plot the frequency response INPUT -> OUTPUT")
    li.add_argument("--bode-vs", action="append", metavar="NAME=VALUE",
                    help="a second curve with this constant set (e.g. m_L=1 for 'load off')")
    li.set_defaults(func=cmd_linearize)
    mo = sub.add_parser("modes", help="open-loop eigenvalues, damping, frequency, dominant states",
                        description="Modes of a linear model (linearize's .json/.npz), of an "
                                    "operating-point file, of a synth output-feedback file or of a "
                                    "problem file (linearised at its ICs): no stabilising gain needed.")
    _common(mo, "linear model .json/.npz, operating-point, output-feedback or problem file")
    mo.add_argument("--sweep", action="append", metavar="NAME=V1,V2,...",
                    help="repeat for each value of a constant (operating-point files); "
                         "a pole map and, with modes.expected, the frequency error per value")
    mo.set_defaults(func=cmd_modes)


def _common(p: argparse.ArgumentParser, what: str = "operating-point file (kind: operating_point)") -> None:
    p.add_argument("file", help=what)
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a constant")
    p.add_argument("--out", help="output directory (default: the file's 'output', else ./out/NAME)")
    p.add_argument("--quiet", action="store_true", help="only the one-line result")


def _outdir(args, point: OperatingPoint | None) -> Path:
    if args.out:
        return Path(args.out)
    if point is not None and point.output is not None:
        return point.output
    return Path("out") / Path(args.file).stem


def _g(x: float) -> str:
    return f"{x:.6g}"


# ------------------------------------------------------------------ trim

def _trim_table(point: OperatingPoint, res: TrimResult) -> Table:
    t = Table(title=f"trim: {point.title}")
    for c in ("unknown", "value", "residual state", "d/dt"):
        t.add_column(c, justify="left" if c in ("unknown", "residual state") else "right")
    for (name, value), (rname, r) in zip(res.free.items(), res.residuals.items()):
        t.add_row(name, _g(value), rname, f"{r:.2e}")
    return t


def cmd_trim(args: argparse.Namespace) -> int:
    con = console(quiet=bool(args.quiet))
    point = load_operating_point(args.file, parse_assignments(args.set))
    res = trim(point)
    out = _outdir(args, point) / f"{Path(args.file).stem}_trim.json"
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


# ------------------------------------------------------------------ linearize

def _linear_at(point: OperatingPoint) -> tuple[TrimResult, LinearModel]:
    res = trim(point)
    return res, linearize(point, res)


def cmd_linearize(args: argparse.Namespace) -> int:
    con = console(quiet=bool(args.quiet))
    sets = parse_assignments(args.set)
    point = load_operating_point(args.file, sets)
    res, lin = _linear_at(point)
    outdir = _outdir(args, point)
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
            t.add_row(str(f"A[{gi} <- {gj}]"), f"{M.shape[0]} x {M.shape[1]}", _g(float(np.max(np.abs(M)))))
        Bg = lin.block("B", gi)
        t.add_row(str(f"B[{gi}]"), f"{Bg.shape[0]} x {Bg.shape[1]}", _g(float(np.max(np.abs(Bg)))))
    t.add_row("C", f"{lin.C.shape[0]} x {lin.C.shape[1]}", _g(float(np.max(np.abs(lin.C)))))
    t.add_row("D", f"{lin.D.shape[0]} x {lin.D.shape[1]}", _g(float(np.max(np.abs(lin.D)))))
    con.print(t)
    ss = lin.state_space()
    con.print(str(f"trim residual {res.max_residual:.3e}; Jacobian check (Richardson vs central "
                     f"differences) {lin.check:.2e} of max |entry|; control.StateSpace: "
                     f"{'built' if ss is not None else 'python-control not installed'}"))
    doc: dict = {"trim_residual": res.max_residual, "jacobian_check": lin.check,
                 "files": [str(f) for f in files]}
    if args.check_step:
        (inp, amp), = parse_assignments([args.check_step], "--check-step").items()
        chk = step_response_check(point, res, lin, inp, amp, args.check_length)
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
        curves = {"as given": lin.frequency_response(inp, outp, omega)}
        for item in args.bode_vs or []:
            extra = parse_assignments([item], "--bode-vs")
            p2 = load_operating_point(args.file, {**sets, **extra})
            curves[item] = _linear_at(p2)[1].frequency_response(inp, outp, omega)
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


# ------------------------------------------------------------------ modes

def _modes_table(title: str, ms: list[Mode]) -> Table:
    t = Table(title=title)
    for c in ("mode", "Re λ", "Im λ", "ω_n [rad/s]", "ζ", "class", "dominant states (participation)"):
        t.add_column(str(c), justify="right" if c not in ("mode", "class") and not c.startswith("dom")
                     else "left")
    for m in ms:
        t.add_row(m.number, f"{m.eigenvalue.real:.4g}", f"{m.eigenvalue.imag:.4g}" + (" ±" if m.pair else ""),
                  f"{m.natural_frequency:.4g}", "-" if m.damping is None else f"{m.damping:.3f}",
                  m.klass, ", ".join(f"{s} {p:.2f}" for s, p in m.dominant))
    return t


def _linear_source(args) -> tuple[LinearModel, dict, OperatingPoint | None]:
    """The linear model the FILE names, its mode classes, and its operating point (if any)."""
    path = Path(args.file)
    if path.suffix in (".json", ".npz"):
        lin = load_linear_model(path)
        return lin, dict(lin.partition), None
    doc = load_yaml(path, "file")
    if doc.get("kind") == "operating_point":
        point = load_operating_point(path, parse_assignments(args.set))
        lin = _linear_at(point)[1]
        return lin, point.classes or lin.partition, point
    if doc.get("kind") == "output_feedback":
        from ..synth.inputs import load_output_feedback_problem
        ofp = load_output_feedback_problem(path)
        return (LinearModel(ofp.plant.A, ofp.plant.B, ofp.plant.C, np.zeros((len(ofp.outputs), len(ofp.inputs))),
                            ofp.states, ofp.inputs, ofp.outputs, title=path.stem), {}, None)
    if "problem" in doc:
        from ..synth.operating_point import problem_with_constants
        prob = problem_with_constants(path, parse_assignments(args.set))
        model = Model(prob)
        from ..synth.linearize import jacobian
        A, _ = jacobian(lambda x: model.rhs(x), model.x0(), model.scale())
        return LinearModel(A, np.zeros((len(model.names), 0)), np.eye(len(model.names)),
                           np.zeros((len(model.names), 0)), model.names, [], model.names,
                           title=prob.name), {}, None
    raise InputError("not a file 'modes' can read", file=str(path),
                     expected="a linear model (.json/.npz), kind: operating_point, kind: output_feedback, "
                              "or a problem file (problem: 1)")


def cmd_modes(args: argparse.Namespace) -> int:
    con = console(quiet=bool(args.quiet))
    lin, classes, point = _linear_source(args)
    ms = modes(lin.A, lin.states, classes)
    outdir = _outdir(args, point)
    stem = Path(args.file).stem
    con.print(_modes_table(f"open-loop modes: {lin.title}", ms))
    doc: dict = {"title": lin.title, "modes": [m.document() for m in ms]}
    expected = point.expected_values() if point is not None else {}
    for klass, w in expected.items():
        found = of_class(ms, klass)
        errs = [abs(m.natural_frequency - w) / w for m in found]
        con.print(str(f"{klass}: expected ω_n {w:.5g} rad/s; found " +
                         (", ".join(f"{m.natural_frequency:.5g} ({100 * e:.3f} %)" for m, e in zip(found, errs))
                          or "no mode of this class")))
        doc.setdefault("expected", {})[klass] = {"expected": w, "found": [m.natural_frequency for m in found]}
    sweeps = []
    for item in args.sweep or []:
        if point is None:
            raise InputError("--sweep needs an operating-point file", place="--sweep",
                             expected="kind: operating_point")
        name, sep, values = item.partition("=")
        try:
            vals = [float(v) for v in values.split(",")] if sep else []
        except ValueError:
            vals = []
        if not vals or not all(np.isfinite(vals)):
            raise InputError(f"--sweep '{item}'", place="--sweep", expected="NAME=V1,V2,... (numbers)")
        sweeps.append((name.strip(), vals))
    for name, vals in sweeps:
        rows = _sweep(args, name, vals)
        _sweep_report(con, outdir, stem, name, rows, doc)
    out = write_json(outdir / f"{stem}_modes.json", as_plain(doc))
    con.print(str(f"wrote {out}"))
    if args.quiet:
        unstable = [m for m in ms if m.eigenvalue.real > 1e-9]
        print(f"modes: {len(ms)} modes, {len(unstable)} unstable" +
              "".join(f"; {k} expected {w:.5g}" for k, w in expected.items()))
    return 0


def _sweep(args, name: str, values: list[float]) -> list[dict]:
    from rich.progress import Progress
    base = parse_assignments(args.set)
    rows = []
    with Progress(transient=True, disable=bool(args.quiet)) as bar:
        task = bar.add_task(f"sweep {name}", total=len(values))
        for v in values:
            point = load_operating_point(args.file, {**base, name: v})
            lin = _linear_at(point)[1]
            ms = modes(lin.A, lin.states, point.classes or lin.partition)
            rows.append({"value": v, "modes": ms, "expected": point.expected_values()})
            bar.advance(task)
    return rows


def _sweep_report(con: Console, outdir: Path, stem: str, name: str, rows: list[dict], doc: dict) -> None:
    from ..synth.plots import pole_map
    t = Table(title=f"sweep of {name}: classes with an expected frequency")
    t.add_column(name, justify="right")
    klasses = sorted({k for r in rows for k in r["expected"]})
    for k in klasses:
        t.add_column(str(f"{k} expected ω_n"), justify="right")
        t.add_column(str(f"{k} found ω_n"), justify="right")
        t.add_column("max error", justify="right")
    entries = []
    for r in rows:
        cells = [_g(r["value"])]
        entry = {"value": r["value"], "modes": [m.document() for m in r["modes"]], "errors": {}}
        for k in klasses:
            w = r["expected"][k]
            found = of_class(r["modes"], k)
            err = max((abs(m.natural_frequency - w) / w for m in found), default=float("nan"))
            entry["errors"][k] = err
            cells += [f"{w:.5g}", ", ".join(f"{m.natural_frequency:.5g}" for m in found), f"{100 * err:.3f} %"]
        t.add_row(*cells)
        entries.append(entry)
    con.print(t)
    plot = outdir / f"{stem}_sweep_{name}.png"
    pole_map(plot, {f"{name} = {r['value']:g}": np.array([m.eigenvalue for m in r["modes"]]) for r in rows},
             title=f"{stem}: open-loop poles, sweep of {name}")
    con.print(str(f"wrote {plot}"))
    doc.setdefault("sweeps", {})[name] = entries
