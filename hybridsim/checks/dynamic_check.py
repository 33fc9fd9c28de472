"""The dynamic check (seed 5.4/5.5): the check case run on the hybrid program
(the analog console, DACs as stairsteps at the interrupts) and compared, variable
by variable, with the digital simulation of the unscaled equations stored with
the tape.  Error = largest |hybrid − digital| in % of full scale (1 MU)."""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, TableError
from ..progress import stage
from ..yamlio import as_number, read_input_text, read_number
from ..digital.console import analog_from_tape
from ..report.terminal import cell


@dataclass
class DynamicReport:
    tolerance: float                       # % of full scale
    errors: dict[str, float] = field(default_factory=dict)   # % FS per variable
    at_time: dict[str, float] = field(default_factory=dict)
    t: np.ndarray | None = None
    hybrid: dict[str, np.ndarray] = field(default_factory=dict)
    digital: dict[str, np.ndarray] = field(default_factory=dict)
    overloads: list[str] = field(default_factory=list)
    status: str = "completed"
    plot: Path | None = None
    length: float | None = None            # problem seconds compared (exactly the tape's length)

    @property
    def passed(self) -> bool:
        return self.status == "completed" and all(e <= self.tolerance for e in self.errors.values())

    @property
    def failed(self) -> list[str]:
        return [v for v, e in self.errors.items() if e > self.tolerance]

    def as_dict(self) -> dict:
        return {"passed": self.passed, "tolerance_percent_fs": self.tolerance, "status": self.status,
                "length_s": self.length,
                "max_error_percent_fs": self.errors, "at_time": self.at_time, "failed": self.failed,
                "overloads": self.overloads, "plot": str(self.plot) if self.plot else None}


def read_reference(path: Path) -> dict[str, np.ndarray]:
    if not path.exists():
        raise TableError("dynamic-check reference not found", file=str(path),
                         expected="the CSV written by 'hybridsim tape build' (rebuild the tape)")
    rows = [r for r in csv.reader(read_input_text(path, "dynamic-check reference", TableError)
                                  .splitlines()) if r]
    if len(rows) < 2:
        raise TableError("the dynamic-check reference has no data rows", file=str(path),
                         place="line 1", expected="a header row and data rows (rebuild the tape)")
    header = [h.strip() for h in rows[0]]
    data = np.empty((len(rows) - 1, len(header)))
    for i, r in enumerate(rows[1:]):
        values = [as_number(c) for c in r]
        if len(r) != len(header) or any(v is None or not math.isfinite(v) for v in values):
            raise TableError(f"row {i + 1} is not {len(header)} finite numbers", file=str(path),
                             place=f"line {i + 2}", expected="the CSV written by 'hybridsim tape build'")
        data[i] = values
    return {h: data[:, j] for j, h in enumerate(header)}


def dynamic_check(tape, kernel=None, plot: str | Path | None = None) -> DynamicReport:
    sec = tape.sections.get("dynamic_check")
    if not sec:
        raise InputError("the tape has no 'dynamic_check' section", file=tape.file,
                         expected="a tape written by 'hybridsim tape build'")
    if not isinstance(sec, dict):
        raise InputError(f"'dynamic_check' is {sec!r}", file=tape.file,
                         expected="a mapping (rebuild the tape with 'hybridsim tape build')")
    tol = read_number(sec, "tolerance", 0.1, file=tape.file, positive=True)
    variables = sec.get("variables", [])
    if not isinstance(variables, list) or not all(isinstance(v, str) for v in variables):
        raise InputError(f"dynamic_check variables {variables!r}", file=tape.file,
                         place=sec.where("variables") if hasattr(sec, "where") else None,
                         expected="a list of recorded component ids")
    reference = sec.get("reference")
    if not isinstance(reference, str):
        raise InputError(f"dynamic_check reference {reference!r}", file=tape.file,
                         place=sec.where("reference") if hasattr(sec, "where") else None,
                         expected="the name of the reference CSV beside the tape")
    mode = sec.get("coefficients", "continuous")
    if not isinstance(mode, str) or mode not in ("continuous", "stairstep"):
        raise InputError(f"dynamic_check coefficients {mode!r}", file=tape.file,
                         place=sec.where("coefficients") if hasattr(sec, "where") else None,
                         expected="continuous or stairstep (how the reference was computed)")
    if not isinstance(sec.get("digital_simulation", {}), dict):
        raise InputError(f"dynamic_check digital_simulation {sec['digital_simulation']!r}",
                         file=tape.file, expected="a mapping {method, rtol, atol}")
    if hasattr(sec, "get_typed"):   # how the reference was computed: recorded, checked as written
        from ..tape.problem import reference_settings
        reference_settings(sec, "digital_simulation")
    ref = read_reference(tape.directory / reference)
    for v in variables:
        if v not in ref:
            raise TableError(f"column '{v}' missing in the dynamic-check reference",
                             file=str(tape.directory / sec["reference"]), place="line 1 (header)",
                             expected="columns " + ", ".join(ref))
    run = tape.run
    interrupt = run.interrupt or run.length
    dlen = read_number(sec, "length", run.length, file=tape.file, positive=True)
    if not 0.0 < dlen <= run.length * (1 + 1e-12):
        raise InputError(f"dynamic check length {dlen:g} s is outside the run (0 … {run.length:g} s)",
                         file=tape.file, place="dynamic_check.length",
                         expected="a length the DAC tables and the run cover")
    # the length is honoured exactly: run to the interrupt at or after it, compare up to it
    nint = min(run.n_intervals, max(1, int(np.ceil(dlen / interrupt - 1e-9))))
    stage("dynamic check: setting up the hybrid run")
    con = analog_from_tape(tape, kernel, record=variables, overload_policy="flag")
    ids, table, scale = tape.dac_arrays()
    stage(f"dynamic check: hybrid run of {nint} interval(s), {dlen:g} s of problem time")
    st = con.run_schedule(nint, run.steps_per_interval, ids, table[:nint], scale)
    stage("dynamic check: comparing with the digital reference")
    tr = con.trace()
    keep = tr.t <= dlen * (1 + 1e-12) + 1e-12
    rep = DynamicReport(tolerance=tol, t=tr.t[keep], length=dlen)
    rep.overloads = [o.id for o in con.overloads()]
    if st:
        rep.status = con.stop_reason or "stopped"
    tref = ref["t"]
    t = tr.t[keep]
    for v in variables:
        y_ref = np.interp(t, tref, ref[v])
        y = tr[v][keep]
        err = np.abs(y - y_ref)
        j = int(np.argmax(err)) if len(err) else 0
        rep.errors[v] = float(err[j] * 100.0) if len(err) else 0.0
        rep.at_time[v] = float(t[j]) if len(err) else 0.0
        rep.hybrid[v] = y
        rep.digital[v] = y_ref
    if plot:
        stage("dynamic check: drawing the overlay chart")
        from ..report.plots import strip_chart
        rep.plot = strip_chart(plot, t, rep.hybrid, overlay={v: (t, rep.digital[v]) for v in variables},
                               title=overlay_title(rep, tape.name, tape.sections.get("faults_injected")))
    return rep


def overlay_title(rep: DynamicReport, name: str, faults: list[str] | None = None) -> str:
    """The overlay chart's title: PASS/FAIL, the worst error in % FS, the injected faults."""
    head = f"dynamic check {'PASS' if rep.passed else 'FAIL'}: {name}"
    if rep.errors:
        worst = max(rep.errors, key=rep.errors.get)
        head += (f" — worst {rep.errors[worst]:.3g} % FS on {worst} at t = {rep.at_time[worst]:.4g} s "
                 f"(tolerance {rep.tolerance:g} %)")
    lines = [head, "hybrid (solid) vs digital simulation (dashed)"]
    if faults:
        lines.append("injected fault: " + "; ".join(faults))
    return "\n".join(lines)


def dynamic_table(rep: DynamicReport, title: str = "dynamic check"):
    from rich.table import Table
    tab = Table(title=title, title_justify="left")
    for col in ("variable", "max error % FS", "at t [s]", "tolerance", "result"):
        tab.add_column(col)
    for v, e in rep.errors.items():
        ok = e <= rep.tolerance
        tab.add_row(v, f"{e:.4f}", f"{rep.at_time[v]:.4g}", f"{rep.tolerance:g}",
                    cell("pass") if ok else cell("FAIL", "bold red"))
    return tab
