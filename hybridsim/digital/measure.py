"""Measuring the digital console: per-interrupt overhead and the highest time scale
a tape sustains without overruns.  :func:`measure_paced` is what
``benchmarks/paced.py`` (and the main benchmark harness) call.

Definitions (all wall time, best of ``repeats`` runs):

* ``analog_us_per_interval`` — the tape unpaced through the compiled schedule
  (many intervals per call, DAC rows loaded inside the kernel), per interval:
  the integration alone.
* ``bare_overhead_us`` — the interrupt-by-interrupt loop without the tape's digital
  program, minus the above: what handling one interrupt costs.  Without a program
  that loop is compiled (:attr:`DigitalConsole.compiled_frames`: sample, table row,
  transfer, integration and log of many interrupts in one compiled call).
* ``python_loop_overhead_us`` — the same for the Python interrupt loop (one compiled
  call per interval), which a tape with a digital program runs.
* ``program_us`` — what the tape's digital program adds per interrupt to the Python loop.
* ``overlap_overhead_us`` — the same loop with the analog interval in a worker
  thread (``pace.overlap``), minus the integration alone.
* ``sustained_time_scale`` — the highest β on a 1-2-5 ladder (from the cycle
  time's own limit downwards) at which ``trials`` paced runs (each up to about
  ``trial_wall`` seconds) have no overrun at all; the β floor is set to the
  candidate so a trial never drops.  ``sustained_time_scale_realtime``: the same
  with real-time scheduling (``pace.realtime``; what was granted in ``realtime``).
* ``tape_time_scale_run`` — one full paced run at the tape's own β: wall time,
  overruns, achieved time scale.
"""
from __future__ import annotations

import math
import time
from pathlib import Path

from ..tape.runtape import load_tape
from .console import DigitalConsole
from .pacing import pace_settings
from .programs import DigitalProgram


def _ladder_below(x: float) -> float:
    """The largest 1-2-5 value ≤ x."""
    e = math.floor(math.log10(x))
    for m in (5, 2, 1):
        v = m * 10.0 ** e
        if v <= x * (1 + 1e-12):
            return v
    return 10.0 ** (e - 1) * 5


def _next_down(v: float) -> float:
    e = math.floor(math.log10(v) + 1e-9)
    m = round(v / 10.0 ** e)
    return {5: 2, 2: 1}.get(m, 0.5) * 10.0 ** e


def _best(fn, repeats: int, min_total: float = 0.2, max_repeats: int = 200) -> tuple[float, object]:
    """Fastest of at least ``repeats`` runs, repeated until ``min_total`` s were spent."""
    best, out, spent, n = math.inf, None, 0.0, 0
    while n < repeats or (spent < min_total and n < max_repeats):
        res = fn()
        spent += res.wall_seconds
        n += 1
        if res.wall_seconds < best:
            best, out = res.wall_seconds, res
    return best, out


def _sustained(tape, limit: float, trials: int, trial_wall: float, min_time_scale: float,
               realtime: bool, kernel: str | None = None) -> tuple[float | None, list[dict], dict]:
    """The highest 1-2-5 β at or below ``limit`` at which ``trials`` paced runs had no overrun."""
    run = tape.run
    n_int, interval = run.n_intervals, run.interrupt or run.length
    beta = _ladder_below(limit)
    tried: list[dict] = []
    granted: dict = {}
    while beta >= min_time_scale:
        n_trial = int(min(n_int, max(20, trial_wall * beta / interval)))
        ok = True
        for _ in range(trials):
            dc = DigitalConsole(tape, kernel, mode="paced", time_scale=beta, realtime=realtime)
            dc.pace.min_time_scale = beta          # count overruns, never drop, in a trial
            dc.prepare()
            res = dc.run(stop_after=n_trial)
            granted = res.extra["pace"]["realtime"]
            n_ov = res.extra["pace"]["overruns"]
            tried.append({"time_scale": beta, "interrupts": n_trial, "overruns": n_ov,
                          "cycle_max_us": res.extra["pace"]["cycle_us"]["max"]})
            if n_ov:
                ok = False
                break
        if ok:
            return beta, tried, granted
        beta = _next_down(beta)
    return None, tried, granted


def measure_paced(tape_path: str | Path, *, repeats: int = 3, trials: int = 2, trial_wall: float = 0.5,
                  min_time_scale: float = 1.0, max_wall: float = 2.0, kernel: str | None = None) -> dict:
    """Per-interrupt overhead (µs) and the highest time scale sustained without overruns
    (``kernel``: a kernel kind instead of the tape's)."""
    tape = load_tape(tape_path)
    run = tape.run
    n_int = run.n_intervals
    interval = run.interrupt or run.length
    out: dict = {"tape": str(tape_path), "name": tape.name, "interrupts": n_int, "interval_s": interval,
                 "steps_per_interval": run.steps_per_interval, "tape_time_scale": tape.time_scale}

    bare = DigitalConsole(tape, kernel, mode="unpaced")
    has_program = bool(bare.program)
    bare.program = DigitalProgram([])
    bare._before, bare._after = [], []
    bare.prepare()
    w_sched, _ = _best(lambda: bare.run(chunk_intervals=n_int), repeats)   # one compiled call
    w_bare, _ = _best(lambda: bare.run(interrupts=True), repeats)
    bare.frame_loop = "python"
    bare.prepare()
    w_py, _ = _best(lambda: bare.run(interrupts=True), repeats)
    full = DigitalConsole(tape, kernel, mode="unpaced")
    full.prepare()
    w_full, r_full = _best(lambda: full.run(interrupts=True), repeats)
    over = DigitalConsole(tape, kernel, mode="unpaced", overlap=True)
    over.prepare()
    w_over, _ = _best(lambda: over.run(interrupts=True), repeats)
    per = 1e6 / n_int
    out["kernel"] = bare.analog.kernel.kind
    out["analog_us_per_interval"] = w_sched * per
    out["bare_overhead_us"] = (w_bare - w_sched) * per
    out["python_loop_overhead_us"] = (w_py - w_sched) * per
    out["program_us"] = (w_full - w_py) * per if has_program else 0.0
    out["loop_us_per_interrupt"] = w_full * per
    out["overlap_loop_us_per_interrupt"] = w_over * per
    out["overlap_overhead_us"] = ((w_over - w_sched) * per - out["program_us"] if has_program
                                  else (w_over - w_sched) * per)
    out["unpaced_time_scale"] = run.length / w_full
    cyc = r_full.interrupts.stats()["cycle_us"]
    out["unpaced_cycle_us"] = cyc

    # the highest time scale sustained without an overrun, without and with real-time scheduling
    limit = interval / (cyc["median"] * 1e-6)
    out["cycle_limit_time_scale"] = limit
    for key, realtime in (("", False), ("_realtime", True)):
        sustained, tried, granted = _sustained(tape, limit, trials, trial_wall, min_time_scale, realtime,
                                               kernel)
        out["sustained_time_scale" + key] = sustained
        out["budget_us_at_sustained" + key] = interval / sustained * 1e6 if sustained else None
        out["trials" + key] = tried
        if realtime:
            out["realtime"] = granted

    # one paced run at the tape's own pace (the first max_wall seconds of it at most)
    ps = pace_settings(tape)
    dc = DigitalConsole(tape, kernel, mode="paced", time_scale=ps.time_scale)
    dc.prepare()
    n_run = int(min(n_int, max(1, max_wall * ps.time_scale / interval)))
    res = dc.run(stop_after=n_run if n_run < n_int else None)
    p = res.extra["pace"]
    out["tape_time_scale_run"] = {"time_scale": ps.time_scale, "wall_s": res.wall_seconds,
                                  "interrupts": n_run, "whole_run": n_run == n_int,
                                  "expected_wall_s": n_run * interval / ps.time_scale,
                                  "overruns": p["overruns"], "time_scale_final": p["time_scale_final"],
                                  "achieved_time_scale": res.achieved_time_scale,
                                  "cycle_us": p.get("cycle_us")}
    out["when"] = time.strftime("%Y-%m-%d %H:%M:%S")
    return out


def _stats_us(x) -> dict:
    import numpy as np
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if not x.size:
        return {"p50": None, "p99": None, "max": None}
    return {"p50": float(np.percentile(x, 50) * 1e6), "p99": float(np.percentile(x, 99) * 1e6),
            "max": float(x.max() * 1e6)}


def measure_at_time_scale(tape_path: str | Path, time_scale: float, *, runs: int = 10,
                          kernel: str | None = None, realtime: bool = False,
                          first: int = 10) -> dict:
    """``runs`` whole paced runs of a tape at ``time_scale`` that count overruns but never
    drop β (the floor is β): overruns per run, and cycle p50/p99/max of the first ``first``
    interrupts and of the rest over all runs (µs)."""
    import numpy as np
    tape = load_tape(tape_path)
    overruns, heads, tails, walls, granted, design = [], [], [], [], {}, ""
    for _ in range(runs):
        dc = DigitalConsole(tape, kernel, mode="paced", time_scale=time_scale, realtime=realtime)
        dc.pace.min_time_scale = time_scale
        dc.prepare()
        res = dc.run()
        log = res.interrupts
        c = log.cycle[:log.count]
        overruns.append(int(log.overrun[:log.count].sum()))
        heads.append(c[:first])
        tails.append(c[first:])
        walls.append(res.wall_seconds)
        granted = res.extra["pace"]["realtime"]
        design = res.extra["pace"]["design"]
        kind = res.kernel_kind
    run = tape.run
    return {"tape": str(tape_path), "time_scale": time_scale, "kernel": kind, "realtime": realtime,
            "granted": granted, "design": design, "runs": runs,
            "interval_s": run.interrupt or run.length,
            "budget_us": (run.interrupt or run.length) / time_scale * 1e6,
            "interrupts": run.n_intervals, "overruns_per_run": overruns,
            "clean_runs": sum(1 for n in overruns if n == 0),
            "wall_s": {"min": min(walls), "max": max(walls)},
            "expected_wall_s": run.length / time_scale,
            "first_us": _stats_us(np.concatenate(heads)), "rest_us": _stats_us(np.concatenate(tails)),
            "first": first}


def sustained_time_scale(tape_path: str | Path, *, kernel: str | None = None, realtime: bool = False,
                         trials: int = 2, start: float | None = None,
                         trial_wall: float = math.inf) -> dict:
    """The highest 1-2-5 time scale (from ``start``, default the cycle-time limit, downwards)
    at which ``trials`` paced runs had no overrun: whole runs, or their first ``trial_wall``
    seconds (at least 20 interrupts), as :func:`measure_paced` tries them."""
    tape = load_tape(tape_path)
    run = tape.run
    interval = run.interrupt or run.length
    if start is None:
        dc = DigitalConsole(tape, kernel, mode="unpaced")
        dc.prepare()
        _, res = _best(lambda: dc.run(interrupts=True), 3)
        start = interval / (res.interrupts.stats()["cycle_us"]["median"] * 1e-6)
    beta, tried, granted = _sustained(tape, start, trials, trial_wall, 1.0, realtime, kernel)
    return {"tape": str(tape_path), "kernel": kernel, "realtime": realtime, "trials": trials,
            "sustained_time_scale": beta, "ladder": tried, "granted": granted, "start": start}


def interval_times(tape_path: str | Path, mode: str, *, time_scale: float, runs: int = 3,
                   kernel: str | None = None, realtime: bool = False) -> list[dict]:
    """``runs`` whole runs of a tape interrupt by interrupt, each on a fresh console, ``mode``
    ``"paced"`` (at ``time_scale``, overruns counted, β never dropped) or ``"unpaced"``:
    per run the median integration time of an interval (``analog_us``) and cycle
    (``cycle_us``), the overruns, and the median integration of the intervals that follow
    an overrun (``after_overrun_us``, their count ``n_after``: the console handled the
    overrun in Python just before) and of the others (``other_us``).  What
    ``benchmarks/paced_gap.py`` compares, paced against unpaced."""
    import os

    import numpy as np
    if mode not in ("paced", "unpaced"):
        raise ValueError(f"mode {mode!r}: paced or unpaced")
    tape = load_tape(tape_path)
    out = []
    for _ in range(runs):
        dc = DigitalConsole(tape, kernel, mode=mode, time_scale=time_scale, realtime=realtime)
        dc.pace.min_time_scale = dc.pace.time_scale
        dc.prepare()
        res = dc.run(interrupts=True)
        log = res.interrupts
        n = log.count
        an, ov = log.analog[:n], log.overrun[:n]
        after = np.r_[False, ov[:-1]]
        out.append({"mode": mode, "kernel": res.kernel_kind, "interrupts": n,
                    "analog_us": float(np.median(an) * 1e6),
                    "cycle_us": float(np.median(log.cycle[:n]) * 1e6),
                    "overruns": int(ov.sum()), "n_after": int(after.sum()),
                    "after_overrun_us": float(np.median(an[after]) * 1e6) if after.any() else None,
                    "other_us": float(np.median(an[~after]) * 1e6),
                    "load": os.getloadavg()[0]})
    return out


#: A time scale counts as sustainable on a machine when a run expects at most this many
#: overrun events (a clean run in about 90 % of runs).
CLEAN_EVENTS = 0.1


def stall_overrun_events(gap_lengths_us, seconds: float, cycle_us: float, budget_us: float,
                         interrupts: int) -> float:
    """Expected overrun events of a paced run of ``interrupts`` interrupts, each cycle taking
    ``cycle_us`` of its ``budget_us``, on a machine whose core was taken away for the gaps
    ``gap_lengths_us`` in ``seconds`` of spinning (``benchmarks/stalls.py``), the gaps falling
    at random times (Poisson).

    A gap of length ``g`` makes the interrupt overrun when it falls inside the cycle and
    ``g > spare = budget - cycle``, or when it begins ``w`` before the deadline (in the wait)
    and ``g > spare + w``: so each gap longer than the spare has a window of
    ``cycle + min(g - spare, budget - cycle)`` per interrupt.  An event may be more than one
    overrun (a gap longer than the budget delays the next interrupts too); a run is clean
    with probability ``exp(-events)``."""
    import numpy as np
    g = np.asarray(gap_lengths_us, dtype=float)
    spare = budget_us - cycle_us
    if spare <= 0:
        return math.inf
    g = g[g > spare]
    window = cycle_us + np.minimum(g - spare, spare)
    return float(interrupts * window.sum() * 1e-6 / seconds)


def stall_ceiling(gap_lengths_us, seconds: float, cycle_us: float, interrupts: int,
                  interval_s: float = 1.0, top: float = 1e6) -> dict:
    """The highest 1-2-5 time scale (from ``top`` down) at which a run of ``interrupts``
    interrupts of ``cycle_us`` each expects at most :data:`CLEAN_EVENTS` overrun events on the
    measured stalls (:func:`stall_overrun_events`): the ceiling any kernel of that cycle could
    sustain on the machine.  Returns ``{"time_scale", "ladder": [{time_scale, budget_us,
    events, p_clean}]}``."""
    beta = _ladder_below(min(top, interval_s / (cycle_us * 1e-6)))
    ladder, best = [], None
    while beta >= 1.0 and best is None:
        budget = interval_s / beta * 1e6
        ev = stall_overrun_events(gap_lengths_us, seconds, cycle_us, budget, interrupts)
        ladder.append({"time_scale": beta, "budget_us": budget, "events": ev, "p_clean": math.exp(-ev)})
        if ev <= CLEAN_EVENTS:
            best = beta
        beta = _next_down(beta)
    return {"time_scale": best, "cycle_us": cycle_us, "interrupts": interrupts, "ladder": ladder}
