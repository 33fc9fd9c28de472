"""Verification (seed Fig. 5.1-1, step 10): the final design re-run in the digital
simulation.  An optimised gain schedule changes what the hybrid program does, so the
dynamic-check reference of the tape it was built from no longer applies; this module
writes the reference of the *optimised* tape: the problem's unscaled equations
(scipy, :mod:`hybridsim.checks.digital_sim`) with every scheduled coefficient
replaced by the schedule the optimiser chose, sampled at the record times and
scaled to MU as the tape build does.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..report.files import write_csv
from ..tape.expressions import parse
from ..tape.problem import TimeTable, load_problem
from .digital_sim import simulate


def stairstep_sample_times(tref: np.ndarray, interrupt: float, run_length: float) -> np.ndarray:
    """The times to evaluate a stairstep reference at: the hybrid records the sample at the end
    of the run with the last interval's DAC values still held (no transfer follows), so there
    the reference reads its coefficients a hair before the end."""
    t = np.array(tref, dtype=float)
    if len(t) and abs(t[-1] - run_length) <= 1e-9 * max(1.0, run_length):
        t[-1] -= 1e-7 * interrupt
    return t


def scheduled_coefficient(tape, dac: str) -> str:
    """The problem coefficient a scheduled DAC realises (from the tape's pot listing)."""
    for row in tape.sections.get("pot_listing") or []:
        if row.get("id") == dac:
            return str(row.get("expression"))
    raise InputError(f"DAC '{dac}' is not in the tape's pot listing", file=tape.file,
                     expected="a tape written by 'hybridsim tape build'")


def verification_reference(tape, schedules: dict[str, np.ndarray], path: str | Path) -> Path:
    """Write the dynamic-check reference for ``tape`` run with ``schedules`` (DAC id → the
    value held over every interrupt interval, in the coefficient's own units)."""
    prob_rel = tape.sections.get("problem")
    dyn = tape.sections.get("dynamic_check")
    scaling = tape.sections.get("scaling")
    if not prob_rel or not dyn or not scaling:
        raise InputError("the tape was not built from a problem", file=tape.file,
                         expected="a tape written by 'hybridsim tape build' (problem, scaling, dynamic_check)")
    problem = load_problem(tape.directory / str(prob_rel))
    interrupt = tape.run.interrupt or tape.run.length
    for dac, values in schedules.items():
        name = scheduled_coefficient(tape, dac)
        if name not in problem.coefficients:
            raise InputError(f"DAC '{dac}' realises '{name}', not a coefficient of the problem",
                             file=tape.file, expected="a schedule on a DAC that realises one coefficient")
        t = np.arange(len(values)) * interrupt
        # the DAC holds each value over its interval: a table with a knot at every interrupt,
        # read at the interval start (stairstep reference) gives exactly those values
        tt = np.append(t, max(float(problem.run["length"]), t[-1] + interrupt))
        problem.coefficients[name] = TimeTable(name, tt, np.append(values, values[-1]), "optimised schedule")
    length = float(dyn.get("length", tape.run.length))
    mode = dyn.get("coefficients", "continuous")
    ref = simulate(problem, length, hold=interrupt if mode == "stairstep" else None)
    every = tape.run.record_every
    nrec = int(round(length / (tape.run.step * every)))
    tref = np.arange(nrec + 1) * tape.run.step * every
    env = ref.env_at(stairstep_sample_times(tref, interrupt, tape.run.length) if mode == "stairstep" else tref)
    cols = []
    variables = list(dyn.get("variables", []))
    for v in variables:
        sig = (scaling.get("signals") or {}).get(v)
        if sig is None:
            raise InputError(f"dynamic-check variable '{v}' has no scaling entry", file=tape.file,
                             expected="a tape written by 'hybridsim tape build'")
        e = parse(str(sig["represents"]), known=problem.known_names(), tables=problem.functions,
                  file=tape.file, what=f"signal '{v}'")
        cols.append(np.broadcast_to(np.asarray(e(env), dtype=float), tref.shape) / float(sig["scale"]))
    return write_csv(path, ["t"] + variables, [tref] + cols)
