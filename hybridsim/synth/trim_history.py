"""Trim histories along a trajectory (`hybridsim synth trim-history`; the trim of one operating
point of a dynamic model is :mod:`hybridsim.synth.trim`): the trim unknowns at every table point from the trim
equations (seed 000 §3.3, Fig. 3.3-3: "trim gimbal angle and angle of attack
computed by simultaneous solution of trim EOM from zero-lift trajectory data").

A trim file (YAML)::

    kind: trim
    name: mated ascent trim
    tables: {csv: trajectory.csv, time_column: t}   # every other column is a name over time
    constants: {S: 600.0, CN0o: 0.012}              # numbers or expressions in earlier constants
    unknowns: {alpha0: 0.0, dg0: 0.0}               # the trim variables and their first guesses
    equations:                                       # residuals the trim makes zero at every point
      lift: "CN0o + CNa*alpha0"
      moment: "qbar*S*CNa*xcp*alpha0 + Tc*lc*dg0 + T*eT"
    tolerance: 1.0e-9                                # on every residual, relative to its scale
    output: {csv: trim.csv, source: "text written into the CSV's comment header"}

The equations are solved simultaneously at every time point by Newton's method
(:func:`hybridsim.synth.newton.newton`, the solver of the one-point trim too: Jacobian by
central differences, every point at once); a point that does not
converge, or a singular Jacobian, is an error naming the time.  The result is a
CSV of ``t`` and the unknowns (with a ``#`` header saying where it came from and
the largest residual), read by problem files as coefficient tables.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import SynthesisError
from ..report.files import write_text
from ..tape.expressions import Expr, parse
from ..tape.tables import read_csv_columns
from ..yamlio import Node, load_yaml
from .newton import NewtonFailure, newton

TRIM_KEYS = {"kind", "name", "description", "tables", "constants", "unknowns", "equations", "tolerance",
             "max_iter", "output"}


@dataclass
class TrimProblem:
    file: str
    name: str
    time: np.ndarray
    columns: dict[str, np.ndarray]
    constants: dict[str, float]
    unknowns: dict[str, float]
    equations: dict[str, Expr]
    tolerance: float = 1e-9
    max_iter: int = 20
    output: Path | None = None
    source: str = ""


@dataclass
class TrimResult:
    time: np.ndarray
    values: dict[str, np.ndarray]          # unknown -> value at every point
    residuals: dict[str, np.ndarray]       # equation -> residual at the solution
    scales: dict[str, np.ndarray]          # equation -> magnitude of its largest term (for relative errors)
    iterations: int = 0
    names: list[str] = field(default_factory=list)

    @property
    def worst_relative(self) -> float:
        return max(float(np.max(np.abs(r) / self.scales[k])) for k, r in self.residuals.items())


def load_trim_problem(path: str | Path) -> TrimProblem:
    path = Path(path)
    doc = load_yaml(path, "trim file")
    file = str(path)
    base = path.resolve().parent
    doc.unknown_keys(TRIM_KEYS, "a trim file")
    kind = doc.get_typed("kind", str, "a string", "trim")
    if kind != "trim":
        raise doc.error("kind", f"kind is '{kind}'", "kind: trim")
    tab = doc.need("tables", dict, "{csv: FILE, time_column: t}")
    tab.unknown_keys({"csv", "time_column"}, "'tables'")
    cols = read_csv_columns(base / tab.need("csv", str, "a CSV file path"), tab, "csv")
    tcol = tab.get_typed("time_column", str, "a column name", "t")
    if tcol not in cols:
        raise tab.error("time_column", f"time column '{tcol}' is not in the table",
                        "one of " + ", ".join(cols))
    time = cols.pop(tcol)
    if len(time) < 1 or np.any(np.diff(time) <= 0):
        raise tab.error("csv", "the table's times are not increasing", "strictly increasing times")
    known = {"pi"} | set(cols)
    constants: dict[str, float] = {}
    cnode = doc.get_typed("constants", dict, "a mapping of name to number or expression", Node())
    for name, v in cnode.items():
        if name in known or name in constants:
            raise cnode.error(name, f"constant '{name}' is already a table column or constant", "a new name")
        e = parse(v, known=set(constants) | {"pi"}, file=file, place=cnode.where(name),
                  what=f"constant '{name}'")
        val = float(e({"pi": math.pi, **constants}))
        if not math.isfinite(val):
            raise cnode.error(name, f"constant '{name}' is {val}", "a finite number")
        constants[name] = val
    known |= set(constants)
    unode = doc.need("unknowns", dict, "a mapping of trim variable to its first guess")
    if not unode:
        raise doc.error("unknowns", "no trim unknowns", "at least one unknown")
    unknowns: dict[str, float] = {}
    for name, v in unode.items():
        if name in known:
            raise unode.error(name, f"unknown '{name}' is already a table column or constant", "a new name")
        g = unode.number(name)
        if not math.isfinite(g):
            raise unode.error(name, f"first guess of '{name}' is {g}", "a finite number")
        unknowns[name] = g
    enode = doc.need("equations", dict, "a mapping of equation name to its residual expression")
    if len(enode) != len(unknowns):
        raise doc.error("equations", f"{len(enode)} equation(s) for {len(unknowns)} unknown(s)",
                        "as many trim equations as unknowns")
    equations = {name: parse(text, known=known | set(unknowns), file=file, place=enode.where(name),
                             what=f"trim equation '{name}'") for name, text in enode.items()}
    tol = doc.number("tolerance", 1e-9, positive=True)
    if not tol < 1:
        raise doc.error("tolerance", f"tolerance {tol:g}", "a relative tolerance below 1")
    max_iter = doc.get_typed("max_iter", int, "a whole number", 20)
    if not 1 <= max_iter <= 1000:
        raise doc.error("max_iter", f"max_iter {max_iter}", "1 … 1000")
    out, source = None, ""
    onode = doc.get_typed("output", dict, "{csv: FILE, source: TEXT}", None)
    if onode is not None:
        onode.unknown_keys({"csv", "source"}, "'output'")
        out = base / onode.need("csv", str, "a CSV file path")
        source = str(onode.get("source", ""))
    return TrimProblem(file, doc.text("name", path.stem) or path.stem, time, cols, constants, unknowns, equations,
                       tol, max_iter, out, source)


def _residuals(p: TrimProblem, u: np.ndarray) -> np.ndarray:
    env = {"pi": math.pi, **p.constants, **p.columns}
    env.update({k: u[i] for i, k in enumerate(p.unknowns)})
    n = len(p.time)
    return np.stack([np.broadcast_to(np.asarray(e(env), dtype=float), (n,)) for e in p.equations.values()])


def solve_trim(p: TrimProblem) -> TrimResult:
    """Newton's method on every table point at once (the equations of one point are independent of
    the others); raises :class:`SynthesisError` naming the first point that fails."""
    names = list(p.unknowns)
    n = len(p.time)
    u0 = np.array([np.full(n, p.unknowns[x]) for x in names], dtype=float)
    try:
        run = newton(lambda u: _residuals(p, u), u0, typical=1.0, max_iter=p.max_iter, step_tolerance=1e-13)
    except NewtonFailure as exc:
        i = int(exc.points[0])
        raise SynthesisError(f"the trim equations are singular or not finite at t = {p.time[i]:g} s",
                             file=p.file, place="equations",
                             expected="equations that fix every unknown at every point") from None
    u, it, r = run.z, run.iterations, run.r
    scales = _scales(p, u)
    rel = np.max(np.abs(r) / scales, axis=0)
    if np.any(rel > p.tolerance):
        i = int(np.argmax(rel))
        raise SynthesisError(f"trim did not converge at t = {p.time[i]:g} s (relative residual "
                             f"{rel[i]:.3g} after {it} Newton steps)", file=p.file, place="equations",
                             expected=f"residuals within tolerance {p.tolerance:g}")
    return TrimResult(p.time, {x: u[i] for i, x in enumerate(names)},
                      {e: r[i] for i, e in enumerate(p.equations)},
                      {e: scales[i] for i, e in enumerate(p.equations)}, it, names)


def _scales(p: TrimProblem, u: np.ndarray) -> np.ndarray:
    """The size of each equation's terms at the solution: |r(u)| summed over unit changes of every
    unknown (so that a relative residual means something when the terms cancel)."""
    base = np.abs(_residuals(p, np.zeros_like(u)))
    lin = np.zeros_like(base)
    for j in range(u.shape[0]):
        e = np.zeros_like(u)
        e[j] = u[j]
        lin += np.abs(_residuals(p, e) - _residuals(p, np.zeros_like(u)))
    return np.maximum(base + lin, 1e-300)


def write_trim(result: TrimResult, p: TrimProblem, path: Path) -> Path:
    """The trim histories as a CSV with a '#' header that says where they came from."""
    head = [f"# Trim histories written by 'hybridsim synth trim-history' from {Path(p.file).name} ({p.name}):",
            "# the trim equations solved simultaneously at every point of the table (Newton's method);",
            f"# largest relative residual {result.worst_relative:.2e}."]
    for line in (p.source or "").strip().splitlines():
        head.append("# " + line)
    rows = [",".join(["t"] + result.names)]
    for i, t in enumerate(result.time):
        rows.append(",".join([f"{t:.10g}"] + [f"{result.values[x][i]:.12g}" for x in result.names]))
    return write_text(path, "\n".join(head + rows) + "\n")

