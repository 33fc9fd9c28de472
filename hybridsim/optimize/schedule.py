"""Piecewise-linear gain schedules with look-ahead (seed 000 §2.2–2.3).

The schedule of each gain is its initial guess (a constant, or a table such as the
gains of ``hybridsim synth gains``) plus a polygon the optimiser shapes.
The run is divided into update intervals [t_v, t_v+1] of length Δt.  At each t_v
the optimiser, starting from the current state of the run, scores candidate
*slopes* of every scheduled gain by fast-time runs over the look-ahead window
[t_v, t_v + T] (grid search, then gradient search), keeps the best slopes for
[t_v, t_v+1], advances the run to t_v+1 with them, and goes on.  The gains are
therefore polygons through their break points — never steps, whose transients
the seed found unacceptable.

Each gain is fed through a DAC: during interrupt interval [t_i, t_i+1) it holds
the polygon's value at the interval's midpoint (a stairstep with no mean lag).
With several adverse conditions the run is carried on under each of them, and a
candidate's score is its worst (minimax).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from ..digital.console import analog_from_tape
from ..machine.console import AnalogConsole
from ..tape.runtape import RunTape
from .evaluate import CandidateEvaluator, condition_overrides
from .search import grid_search, gradient_search
from .spec import OptimizeSpec


@dataclass
class UpdateRecord:
    t: float
    slopes: np.ndarray
    J: float
    grid_J: float
    evaluations: int


@dataclass
class ScheduleResult:
    names: list[str]
    times: np.ndarray              # break points
    values: np.ndarray             # (break points, gains)
    updates: list[UpdateRecord]
    dac_values: np.ndarray         # (n_intervals, gains): what the DACs hold
    final_J: list[float]           # whole-run J under each condition (verification)
    traces: list = field(default_factory=list)
    #: where a Ctrl-C ended the optimisation ('' if none did): the updates optimised so far
    #: stand (the one interrupted with the best candidate scored), the gains are held after it
    interrupted: str = ""


class ScheduleOptimizer:
    """Look-ahead optimisation of the tape's gain schedules."""

    def __init__(self, tape: RunTape, spec: OptimizeSpec) -> None:
        self.tape = tape
        self.spec = spec
        self.ev = CandidateEvaluator(tape, spec)
        run = tape.run
        self.interrupt = run.interrupt or run.length
        self.n_upd = int(round(spec.update / self.interrupt))
        self.n_look = int(round(spec.lookahead / self.interrupt))
        self.sched = spec.schedules
        self.sched_ids = [s.dac for s in self.sched]
        self.all_ids = list(self.ev.dac_ids) + self.sched_ids
        self.scale = np.concatenate([self.ev.dac_scale, np.ones(len(self.sched))])
        base = self.ev.console
        self.runs: list[AnalogConsole] = []
        self.tables: list[np.ndarray] = []
        for cond in spec.conditions:
            c = analog_from_tape(tape, base.kernel, record=base.record_ids)
            c.p[:] = base.layout.build_p(run.step, tape.time_scale,
                                         condition_overrides(self.ev.base_overrides, cond))
            c.reset()
            self.runs.append(c)
            fixed = self.ev.dac_table_for(cond)
            self.tables.append(np.concatenate([fixed, np.zeros((run.n_intervals, len(self.sched)))], axis=1))
        self.lo = np.array([s.slope_low for s in self.sched])
        self.hi = np.array([s.slope_high for s in self.sched])
        self.vlo = np.array([s.low for s in self.sched])
        self.vhi = np.array([s.high for s in self.sched])

    def baseline(self) -> np.ndarray:
        """The DAC values (n_intervals, gains) of the initial schedule: initial guess + initial offset,
        slopes zero (the design the optimiser starts from)."""
        g = np.array([s.initial for s in self.sched], dtype=float)
        return self.polygon(g, np.zeros(len(self.sched)), 0.0, 0, self.tape.run.n_intervals)

    def whole_runs(self, dac_values: np.ndarray) -> tuple[list[float], list]:
        """Whole-run J and trace under every condition with these scheduled DAC values."""
        run = self.tape.run
        base = self.ev.console
        Js, traces = [], []
        for cond in self.spec.conditions:
            c = analog_from_tape(self.tape, base.kernel, record=base.record_ids)
            c.p[:] = base.layout.build_p(run.step, self.tape.time_scale,
                                         condition_overrides(self.ev.base_overrides, cond))
            c.reset()
            table = np.concatenate([self.ev.dac_table_for(cond), dac_values], axis=1)
            c.run_schedule(run.n_intervals, run.steps_per_interval, self.all_ids, table, self.scale)
            tr = c.trace()
            series = {nm: tr.values[:, j][None, :] for j, nm in enumerate(tr.names)}
            Js.append(float(self.ev.index.evaluate(tr.t, series)[0]))
            traces.append(tr)
        return Js, traces

    def polygon(self, g0: np.ndarray, slopes: np.ndarray, t0: float, i0: int, n: int) -> np.ndarray:
        """DAC values (n, gains) for intervals i0 … i0+n-1: initial guess + polygon at each
        interval's midpoint, within the gains' limits."""
        mid = (i0 + np.arange(n) + 0.5) * self.interrupt
        guess = np.stack([s.guess_at(mid) for s in self.sched], axis=1)
        return np.clip(guess + g0[None, :] + (mid - t0)[:, None] * slopes[None, :], self.vlo, self.vhi)

    def gain_at(self, t: float, g: np.ndarray) -> np.ndarray:
        """Each gain (guess + polygon, within its limits) at a break point."""
        guess = np.array([float(s.guess_at(np.array([t]))[0]) for s in self.sched])
        return np.clip(guess + g, self.vlo, self.vhi)

    def _objective(self, v: int, g: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        run = self.tape.run
        n_w = min(self.n_look, run.n_intervals - v)
        t0 = v * self.interrupt
        states = [c.snapshot() for c in self.runs]
        ncond = len(self.runs)
        c0 = self.runs[0]

        def f(U: np.ndarray) -> np.ndarray:
            U = np.atleast_2d(U)
            slopes = self.lo + U * (self.hi - self.lo)
            P, X, M, T = [], [], [], []
            for s in slopes:
                poly = self.polygon(g, s, t0, v, n_w)
                for ci in range(ncond):
                    st = states[ci]
                    tab = self.tables[ci][v:v + n_w].copy()
                    tab[:, len(self.ev.dac_ids):] = poly
                    P.append(st.p)
                    X.append(st.x)
                    M.append(st.m)
                    T.append(tab)
            res = c0.run_batch(np.array(P), n_w, run.steps_per_interval, x_rows=np.array(X),
                               m_rows=np.array(M), k0=states[0].k, dac_ids=self.all_ids,
                               dac_tables=np.array(T), dac_scale=self.scale)
            self.ev.evaluations += len(P)
            J = self.ev._score(res, len(P), t_from=t0)
            return J.reshape(len(slopes), ncond).max(axis=1)
        return f

    def run(self, progress: Callable[[int, int, float], None] | None = None,
            latch: Sequence | None = None) -> ScheduleResult:
        """Optimise update by update.  ``latch``: a held Ctrl-C (a non-empty
        :class:`~hybridsim.report.files.InterruptLatch`) stops the optimisation at the next
        update; a Ctrl-C in an update's grid search ends that update with its best candidate."""
        run = self.tape.run
        g = np.array([s.initial for s in self.sched], dtype=float)   # the polygon (offset) now
        guided = np.array([s.guess is not None for s in self.sched])
        times, values, updates = [0.0], [self.gain_at(0.0, g)], []
        dac_values = np.zeros((run.n_intervals, len(self.sched)))
        grad = self.spec.gradient
        stop = ""
        for v in range(0, run.n_intervals, self.n_upd):
            t0 = v * self.interrupt
            before = self.ev.evaluations
            if not stop and latch:
                stop = f"the look-ahead optimisation, before the update at t = {t0:g} s"
            if stop:      # after a Ctrl-C: the gains are held for the rest of the run
                u = J = grid_J = None
            else:
                f = self._objective(v, g)
                if self.spec.grid:
                    gr = grid_search(f, [s.grid for s in self.sched])
                    u, J = gr.points[gr.best], float(gr.J[gr.best])
                    if gr.interrupted:
                        stop = f"the grid search of the update at t = {t0:g} s ({gr.scored} of {len(gr.J)} points scored)"
                else:
                    u = (0.0 - self.lo) / np.where(self.hi > self.lo, self.hi - self.lo, 1.0)
                    u = np.clip(u, 0, 1)
                    J = float(f(u[None])[0])
                grid_J = J
                if not stop and grad is not None and grad.max_iter > 0:
                    gres = gradient_search(f, u, J, max_iter=grad.max_iter, tol=grad.tol, fd_step=grad.step)
                    u, J = gres.u, gres.J
                    if gres.interrupted or latch:
                        stop = f"the gradient search of the update at t = {t0:g} s"
            slopes = np.zeros(len(self.sched)) if u is None else self.lo + u * (self.hi - self.lo)
            n_adv = min(self.n_upd, run.n_intervals - v)
            poly = self.polygon(g, slopes, t0, v, n_adv)
            dac_values[v:v + n_adv] = poly
            for ci, c in enumerate(self.runs):
                self.tables[ci][v:v + n_adv, len(self.ev.dac_ids):] = poly
                c.run_schedule(run.n_intervals, run.steps_per_interval, self.all_ids, self.tables[ci],
                               self.scale, first_interval=v, end_interval=v + n_adv)
            g = g + slopes * n_adv * self.interrupt
            # without a guess table the polygon is the gain and stays within its limits; with one
            # the polygon is an offset and only the sum is limited
            g = np.where(guided, g, np.clip(g, self.vlo, self.vhi))
            times.append((v + n_adv) * self.interrupt)
            values.append(self.gain_at(times[-1], g))
            if u is not None:
                updates.append(UpdateRecord(t0, slopes, J, grid_J, self.ev.evaluations - before))
            if progress:
                progress(v + n_adv, run.n_intervals, float("nan") if J is None else J)
        final = []
        traces = []
        for c in self.runs:
            tr = c.trace()
            traces.append(tr)
            series = {nm: tr.values[:, j][None, :] for j, nm in enumerate(tr.names)}
            final.append(float(self.ev.index.evaluate(tr.t, series)[0]))
        return ScheduleResult(self.sched_ids, np.array(times), np.array(values), updates, dac_values,
                              final, traces, interrupted=stop)
