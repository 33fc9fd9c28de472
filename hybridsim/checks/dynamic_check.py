"""The dynamic check (seed 5.4/5.5): the check case run on the hybrid program
(the analog console, DACs as stairsteps at the interrupts) and compared, variable
by variable, with the digital simulation of the unscaled equations stored with
the tape.  Error = largest |hybrid − digital| in % of full scale (1 MU).

With ``time_tolerance: τ`` > 0 (problem seconds) the check is a plot match for
relay/comparator systems (:mod:`hybridsim.checks.tube`): a variable passes when the
machine stays within the tube — [min, max] of the digital reference over
[t − τ, t + τ], widened by the value tolerance — and every observed relay and
comparator switches as often as in the digital simulation, each switching within τ
of its digital twin.  The pointwise error is reported beside the tube error; τ = 0
(the default) is the pointwise check, unchanged."""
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
from .tube import Switching, switch_times, tube_bounds, tube_error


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
    time_tolerance: float = 0.0            # τ [problem s]: 0 = pointwise, > 0 = tube + switching times
    tube_errors: dict[str, float] = field(default_factory=dict)   # % FS outside the tube
    tube_at_time: dict[str, float] = field(default_factory=dict)
    tube: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)   # MU at t
    switchings: dict[str, Switching] = field(default_factory=dict)

    @property
    def deciding(self) -> dict[str, float]:
        """The error each variable is judged by: the tube error with τ > 0, else the pointwise."""
        return self.tube_errors if self.time_tolerance > 0 else self.errors

    @property
    def passed(self) -> bool:
        return (self.status == "completed" and all(e <= self.tolerance for e in self.deciding.values())
                and all(s.passed for s in self.switchings.values()))

    @property
    def failed(self) -> list[str]:
        return ([v for v, e in self.deciding.items() if e > self.tolerance]
                + [f"switching of {k}" for k, s in self.switchings.items() if not s.passed])

    def as_dict(self) -> dict:
        out = {"passed": self.passed, "tolerance_percent_fs": self.tolerance, "status": self.status,
               "length_s": self.length, "time_tolerance_s": self.time_tolerance,
               "max_error_percent_fs": self.errors, "at_time": self.at_time, "failed": self.failed,
               "overloads": self.overloads, "plot": str(self.plot) if self.plot else None}
        if self.time_tolerance > 0:
            out["tube_error_percent_fs"] = self.tube_errors
            out["tube_at_time"] = self.tube_at_time
            out["switchings"] = {k: s.as_dict() for k, s in self.switchings.items()}
        return out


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
    from ..tape.problem import time_tolerance
    tau = time_tolerance(sec, dlen, tape.file)
    observed = reference_switchings(sec, tape, dlen) if tau > 0 else {}
    # the length is honoured exactly: run to the interrupt at or after it, compare up to it
    nint = min(run.n_intervals, max(1, int(np.ceil(dlen / interrupt - 1e-9))))
    stage("dynamic check: setting up the hybrid run")
    # the switchings are seen at every step (the recorder reads the machine, never changes it);
    # the variables are compared at the tape's record samples, the same samples as with τ = 0
    every = run.record_every
    con = analog_from_tape(tape, kernel, record=variables + [c for c in observed if c not in variables],
                           overload_policy="flag", record_every=1 if observed else None)
    ids, table, scale = tape.dac_arrays()
    stage(f"dynamic check: hybrid run of {nint} interval(s), {dlen:g} s of problem time")
    st = con.run_schedule(nint, run.steps_per_interval, ids, table[:nint], scale)
    stage("dynamic check: comparing with the digital reference")
    tr = con.trace()
    inside = tr.t <= dlen * (1 + 1e-12) + 1e-12
    keep = inside & (np.round(tr.t / run.step).astype(np.int64) % every == 0) if observed else inside
    rep = DynamicReport(tolerance=tol, t=tr.t[keep], length=dlen, time_tolerance=tau)
    for cid, digital in observed.items():
        rep.switchings[cid] = Switching(cid, switch_times(tr.t[inside], tr[cid][inside]), digital, tau, dlen)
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
        if tau > 0:
            lower, upper = tube_bounds(t, tref, ref[v], tau, 0.0, dlen)
            terr = tube_error(y, lower, upper)
            j = int(np.argmax(terr)) if len(terr) else 0
            rep.tube_errors[v] = float(terr[j] * 100.0) if len(terr) else 0.0
            rep.tube_at_time[v] = float(t[j]) if len(terr) else 0.0
            rep.tube[v] = (lower - tol / 100.0, upper + tol / 100.0)
    if plot:
        stage("dynamic check: drawing the overlay chart")
        from ..report.plots import strip_chart
        rep.plot = strip_chart(plot, t, rep.hybrid, overlay={v: (t, rep.digital[v]) for v in variables},
                               title=overlay_title(rep, tape.name, tape.sections.get("faults_injected")),
                               bands=rep.tube or None,
                               band_label=f"tube: ±{tau:g} s, ±{tol:g} % FS")
    return rep


def reference_switchings(sec, tape, dlen: float) -> dict[str, np.ndarray]:
    """The digital simulation's switch times of the relays and comparators the tape's check
    observes (``dynamic_check: switchings:``, written by ``hybridsim tape build`` when the
    problem gives a ``time_tolerance``), up to the check's length."""
    sw = sec.get("switchings")
    if sw is None:
        raise InputError("the dynamic check has a time_tolerance but no 'switchings'", file=tape.file,
                         place=sec.where("time_tolerance") if hasattr(sec, "where") else None,
                         expected="the switch times 'hybridsim tape build' writes with a time_tolerance "
                                  "(rebuild the tape)")
    where = sec.where("switchings") if hasattr(sec, "where") else "dynamic_check.switchings"
    if not isinstance(sw, dict):
        raise InputError(f"dynamic_check switchings {sw!r}", file=tape.file, place=where,
                         expected="a mapping of relay/comparator id to its list of switch times")
    from ..tape.build import SWITCHING_KINDS
    out: dict[str, np.ndarray] = {}
    for cid, times in sw.items():
        place = sw.where(cid) if hasattr(sw, "where") else where
        if cid not in tape.patch.components or tape.patch[cid].kind not in SWITCHING_KINDS:
            raise InputError(f"dynamic_check switchings names {cid!r}, not a relay or comparator of the patch",
                             file=tape.file, place=place, expected="relay and comparator ids (rebuild the tape)")
        values = [as_number(x) for x in times] if isinstance(times, list) else None
        if values is None or any(v is None or not math.isfinite(v) or v < 0 for v in values) or \
                any(b < a for a, b in zip(values, values[1:])):
            raise InputError(f"dynamic_check switchings of '{cid}' is {times!r}", file=tape.file, place=place,
                             expected="a list of increasing switch times ≥ 0 [problem s] (rebuild the tape)")
        arr = np.asarray(values, dtype=float)
        out[cid] = arr[arr <= dlen * (1 + 1e-12) + 1e-12]
    return out


def overlay_title(rep: DynamicReport, name: str, faults: list[str] | None = None) -> str:
    """The overlay chart's title: PASS/FAIL, the worst error in % FS, the injected faults."""
    head = f"dynamic check {'PASS' if rep.passed else 'FAIL'}: {name}"
    tube = rep.time_tolerance > 0 and rep.tube_errors
    if rep.errors and not tube:
        worst = max(rep.errors, key=rep.errors.get)
        head += (f" — worst {rep.errors[worst]:.3g} % FS on {worst} at t = {rep.at_time[worst]:.4g} s "
                 f"(tolerance {rep.tolerance:g} %)")
    lines = [head]
    if tube:
        worst = max(rep.tube_errors, key=rep.tube_errors.get)
        point = max(rep.errors, key=rep.errors.get)
        shift = max((s.largest_shift for s in rep.switchings.values()), default=0.0)
        lines.append(f"tube ±{rep.time_tolerance:g} s (shaded): worst {rep.tube_errors[worst]:.3g} % FS outside on "
                     f"{worst} at t = {rep.tube_at_time[worst]:.4g} s (tolerance {rep.tolerance:g} %); "
                     f"largest switching shift {shift:.3g} s")
        lines.append(f"pointwise worst {rep.errors[point]:.3g} % FS on {point} at t = {rep.at_time[point]:.4g} s")
    lines.append("hybrid (solid) vs digital simulation (dashed)")
    if faults:
        lines.append("injected fault: " + "; ".join(faults))
    return "\n".join(lines)


def dynamic_table(rep: DynamicReport, title: str = "dynamic check"):
    from rich.table import Table
    tube = rep.time_tolerance > 0
    tab = Table(title=title + (f" (tube ±{rep.time_tolerance:g} s in time)" if tube else ""),
                title_justify="left")
    cols = ["variable", "max error % FS", "at t [s]"]
    cols += ["tube error % FS", "at t [s]"] if tube else []
    for col in cols + ["tolerance", "result"]:
        tab.add_column(col)
    for v, e in rep.errors.items():
        ok = rep.deciding[v] <= rep.tolerance
        row = [v, f"{e:.4f}", f"{rep.at_time[v]:.4g}"]
        if tube:
            row += [f"{rep.tube_errors[v]:.4f}", f"{rep.tube_at_time[v]:.4g}"]
        tab.add_row(*row, f"{rep.tolerance:g}", cell("pass") if ok else cell("FAIL", "bold red"))
    return tab


def switching_table(rep: DynamicReport, title: str = "switching times (machine vs digital simulation)"):
    """Per observed relay/comparator: switch counts, the largest shift and where, pass/fail."""
    from rich.table import Table
    tab = Table(title=title, title_justify="left")
    for col in ("element", "machine", "digital", "largest shift [s]", "at t [s]", "time tolerance [s]",
                "result"):
        tab.add_column(col)
    for cid, s in rep.switchings.items():
        at = s.at_time
        tab.add_row(cid, str(len(s.hybrid)), str(len(s.digital)), f"{s.largest_shift:.4g}",
                    "-" if at is None else f"{at:.4g}", f"{s.time_tolerance:g}",
                    cell("pass") if s.passed else cell("FAIL: " + s.why(), "bold red"))
    return tab
