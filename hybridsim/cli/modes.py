"""``hybridsim modes FILE``: the open-loop eigenvalues of a linear model file, an
operating-point file, a ``synth`` output-feedback input or a problem file (linearised at
its ICs), and a sweep of an operating point's constant."""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.table import Table

from ..errors import InputError
from ..report.files import write_json
from ..synth.inputs import as_plain
from ..synth.linearize import linear_model_of_file
from ..synth.modes import Mode, modes, modes_over, of_class
from ..synth.operating_point import parse_assignments
from .design_args import design_console, file_arguments, g, output_dir


def add_parser(sub: argparse._SubParsersAction) -> None:
    mo = sub.add_parser("modes", help="open-loop eigenvalues, damping, frequency, dominant states",
                        description="Modes of a linear model (linearize's .json/.npz), of an "
                                    "operating-point file, of a synth output-feedback file or of a "
                                    "problem file (linearised at its ICs): no stabilising gain needed.")
    file_arguments(mo, "linear model .json/.npz, operating-point, output-feedback or problem file",
                   constants=True)
    mo.add_argument("--sweep", action="append", metavar="NAME=V1,V2,...",
                    help="repeat for each value of a constant (operating-point files); "
                         "a pole map and, with modes.expected, the frequency error per value")
    mo.set_defaults(func=cmd_modes)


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


def cmd_modes(args: argparse.Namespace) -> int:
    con = design_console(args)
    lin, classes, point = linear_model_of_file(args.file, parse_assignments(args.set))
    ms = modes(lin.A, lin.states, classes)
    outdir = output_dir(args, None if point is None else point.output)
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
    with Progress(transient=True, disable=bool(args.quiet)) as bar:
        task = bar.add_task(f"sweep {name}", total=len(values))
        return modes_over(args.file, parse_assignments(args.set), name, values,
                          progress=lambda: bar.advance(task))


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
        cells = [g(r["value"])]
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
