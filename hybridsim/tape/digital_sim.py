"""The digital simulation: the problem's *unscaled* equations in physical units,
integrated by scipy (seed Section 5.2 and Appendix H).

It estimates the maxima the user did not give and it is the reference of the
dynamic check.  It shares no code path with the patch, its scaling or its kernel:
it reads only the problem (:mod:`hybridsim.tape.problem`) and evaluates the
equations with the expression evaluator (:mod:`hybridsim.tape.expressions`);
nothing from :mod:`hybridsim.machine` is used.

Discontinuities are handled with **events and mode freezing**: every
discontinuous function in the equations (``abs sign min max limit deadband
relay relay2 switch`` and comparisons) is a *site* whose branch is frozen during
an integration segment, so the right-hand side the integrator sees is smooth.
For each site, event functions watch the switching functions that would take
it out of its present mode (with their crossing direction); when one fires, the
segment ends exactly there (root-found by scipy), the site takes its new mode —
relays from their hysteresis state — and integration restarts from that point.
Segments also end at the knots of time tables and, for a stairstep reference,
at every data update point (where all modes are re-decided).  A ``delay(x, T)``
samples ``x`` at the start of every segment and the segment ends where a sampled
change comes out of the delay (exact for the piecewise-constant jet commands a
valve delay carries).  The integrator is
``DOP853`` with ``rtol = 1e-10`` by default; a problem file may choose another
(``reference: {method, rtol, atol}``).  A switching function exactly on its break
point where modes are decided (an IC on a dead-band edge) takes the branch the flow
goes into.
"""
from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, field
from typing import Callable, Iterator

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import ScalingError
from .expressions import Context, breaks, exits
from .problem import Problem, TimeTable

MAX_EVENTS = 20000


@dataclass
class Reference:
    """The digital solution: dense over [0, length]."""

    problem: Problem
    length: float
    segments: list = field(default_factory=list)   # (t0, t1, OdeSolution)
    events: list = field(default_factory=list)     # (t, site id, kind, new mode)
    nfev: int = 0
    method: str = "DOP853"
    hold: float | None = None
    #: the delays' input histories and delay times (the simulation's, for re-evaluation)
    delay_history: dict = field(default_factory=dict)
    delay_time: dict = field(default_factory=dict)

    def states_at(self, t) -> dict[str, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.zeros((len(self.problem.states), len(t)))
        # a segment covers [its start, the next segment's start): the hair δ stepped past an
        # event (see simulate) belongs to the segment before it, so no sample falls in a gap;
        # a sample in the hair takes the state at the segment's end (the states are continuous
        # across it), never the solver's polynomial extrapolated past its last step - that step
        # may be a hair itself, its polynomial anything a hair beyond it
        for k, (t0, t1, sol) in enumerate(self.segments):
            last = k == len(self.segments) - 1
            t_next = t1 if last else self.segments[k + 1][0]
            # the last segment covers the end of the solution: the integration loop stops within
            # 1e-12·t of it, so its end may fall a hair short of ``length``
            end = max(t1, self.length) + 1e-9 * max(1.0, self.length)
            mask = (t >= t0) & ((t < t_next) | (last & (t <= end)))
            if k == 0:
                mask |= t < t0
            if np.any(mask):
                out[:, mask] = sol(np.minimum(t[mask], t1))
        return {s: out[i] for i, s in enumerate(self.problem.states)}

    def env_at(self, t) -> dict:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return self.problem.env(t, self.states_at(t), self.hold)

    def grid(self, n: int = 4001) -> np.ndarray:
        """A fine grid plus every segment end (maxima are taken over it)."""
        pts = [np.linspace(0.0, self.length, n)]
        for t0, t1, sol in self.segments:
            pts.append(np.asarray(sol.ts))
        return np.unique(np.concatenate(pts))

    def maxima(self, exprs: dict | None = None) -> dict[str, float]:
        """Largest magnitude of every state (and of ``exprs``) over the run."""
        t = self.grid()
        env = self.env_at(t)
        out = {s: float(np.max(np.abs(env[s]))) for s in self.problem.states}
        for name, e in (exprs or {}).items():
            out[name] = float(np.max(np.abs(np.broadcast_to(e(env), t.shape))))
        return out

    def switch_times(self, expr, step: float, length: float | None = None) -> np.ndarray:
        """The times at which the piecewise-constant ``expr`` (a relay's or a comparator's
        output) changes on this solution over [0, ``length``], each moved to the first
        multiple of ``step`` at or after it (where a machine stepping at ``step`` records
        the change: both sides of a comparison quantised alike).

        Such an output can change only where the simulation switched a site (an event), began
        a segment (a table knot, an update point, a delayed change arriving) or started, and
        it is constant in between: it is evaluated once just after each of those instants, in
        order, so that a relay with hysteresis keeps its state from one to the next as the
        element does (a memoryless evaluation would decide inside the hysteresis band from off)."""
        length = self.length if length is None else float(length)
        cand = {0.0} | {float(e[0]) for e in self.events} | {float(seg[0]) for seg in self.segments}
        tc = np.array(sorted(c for c in cand if 0.0 <= c <= length * (1 + 1e-12)))
        te = np.minimum(tc + 1e-9 * np.maximum(1.0, tc), length)
        states = self.states_at(te)
        ctx = Context(phase="decide", delay_history=self.delay_history, delay_time=self.delay_time)
        values = np.empty(len(tc))
        for i, t in enumerate(te):
            ctx.delay_held.clear()        # delayed values from the whole history, at this t
            env = self.problem.env(float(t), {s: float(v[i]) for s, v in states.items()}, self.hold, ctx)
            values[i] = float(expr(env, ctx))
        changed = switch_times(tc, values)
        return np.ceil(changed / step - 1e-9) * step


def switch_times(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The times of the samples at which a piecewise-constant output ``y`` (a relay or
    comparator sampled at ``t``) has changed from the sample before."""
    y = np.asarray(y, dtype=float)
    if len(y) < 2:
        return np.zeros(0)
    return np.asarray(t, dtype=float)[1:][np.diff(y) != 0.0]


#: Who is told how far a digital simulation has got: ``callback(problem_name, t, length)``
#: after every integration segment.  Set for a block of work with :func:`reporting_progress`
#: (the command line shows a progress bar with it); nobody by default.
_progress: ContextVar[Callable[[str, float, float], None] | None] = ContextVar("simulation_progress",
                                                                             default=None)


@contextmanager
def reporting_progress(callback: Callable[[str, float, float], None]) -> Iterator[None]:
    """Within the block, every :func:`simulate` reports ``callback(name, t, length)``."""
    token = _progress.set(callback)
    try:
        yield
    finally:
        _progress.reset(token)


def simulate(problem: Problem, length: float | None = None, *, ics: dict[str, float] | None = None,
             hold: float | None = None, rtol: float | None = None, atol: float | None = None,
             method: str | None = None, max_events: int = MAX_EVENTS) -> Reference:
    """Integrate the problem from its ICs (or ``ics``) over ``length`` problem seconds.

    ``hold``: evaluate coefficients and inputs as stairsteps held over intervals of
    ``hold`` seconds (the way the DACs deliver them) instead of continuously.
    ``method``, ``rtol``, ``atol``: default to the problem's ``reference:`` settings
    (DOP853, 1e-10, 1e-12 unless the problem file says otherwise); ``atol`` is taken
    relative to each state's scale max(1, |IC|, max).
    """
    settings = getattr(problem, "reference", None) or {}
    method = method or settings.get("method", "DOP853")
    rtol = float(rtol if rtol is not None else settings.get("rtol", 1e-10))
    atol = atol if atol is not None else settings.get("atol", 1e-12)
    length = float(length if length is not None else problem.run["length"])
    names = problem.state_names
    y = np.array([float((ics or {}).get(s, problem.states[s].ic)) for s in names])
    scale = np.array([max(1.0, abs(problem.states[s].ic), problem.states[s].max or 0.0) for s in names])
    atol_v = scale * float(atol)
    ref = Reference(problem, length, method=method, hold=hold)
    ctx = Context(phase="decide")
    eqs = [problem.equations[s] for s in names]

    for s, v in zip(names, y):
        if not np.isfinite(v):
            raise ScalingError(f"the initial condition of '{s}' is {v}", file=problem.file,
                               expected="a finite IC")

    def evaluate(t, yv):
        env = problem.env(t, dict(zip(names, yv)), hold, ctx)
        with np.errstate(all="ignore"):
            dy = np.array([float(e(env, ctx)) for e in eqs])
        if not np.all(np.isfinite(dy)):   # stop at once (scipy would shrink its step for ever)
            j = int(np.flatnonzero(~np.isfinite(dy))[0])
            state = ", ".join(f"{s} = {v:.6g}" for s, v in zip(names, yv))
            raise ScalingError(f"the digital simulation: d{names[j]}/dt = '{eqs[j].text}' is "
                               f"{dy[j]} at t = {t:.6g} s ({state})", file=problem.file,
                               place=f"equation of '{names[j]}'",
                               expected="equations that stay finite along the solution")
        return dy

    def follow(t, yv, at=None):
        """Let every site whose switching function is on its exit side at the probe state
        ``at`` (default ``yv``) take its new mode; the state itself is not moved."""
        at = yv if at is None else at
        for _ in range(4):
            evaluate(t, at)
            changed = False
            for other, mode in list(ctx.modes.items()):
                kind_o = ctx.kinds[other]
                b = breaks(kind_o, ctx.args[other])
                for bi, direction, new_o in exits(kind_o, mode, ctx.args[other]):
                    if direction * b[bi] > 0:
                        ctx.modes[other] = new_o
                        ref.events.append((float(t), other, kind_o, new_o))
                        changed = True
                        break
            if not changed:
                break
        evaluate(t, yv)

    def decide(t, yv):
        """Decide every site's mode at (t, y).  A switching function exactly on its break
        point (an IC on a dead-band edge) is decided by where the flow takes it: the modes
        are those of a probe a hair δ along the flow, so the first segment starts in the
        branch the solution actually follows (and no event fires at its very start)."""
        ctx.phase = "decide"
        fv = evaluate(t, yv)
        ctx.phase = "frozen"
        if any(np.any(np.asarray(breaks(ctx.kinds[s_], ctx.args[s_])) == 0.0) for s_ in ctx.modes):
            delta = 1e-10 * max(1.0, abs(t))
            follow(t, yv, yv + delta * fv)

    decide(0.0, y)              # decide every site's mode at the start
    stops = _stops(problem, length, hold)
    cache: dict = {}

    def f(t, yv):
        ref.nfev += 1
        return evaluate(t, yv)

    def site_args(t, yv):
        key = (t, yv.tobytes())
        if key not in cache:
            cache.clear()
            evaluate(t, yv)
            cache[key] = dict(ctx.args)
        return cache[key]

    t0 = 0.0
    n_events = 0
    report = _progress.get()
    for t1 in stops:
        while t0 < t1 - 1e-12 * max(1.0, t1):
            ctx.record_time = t0            # delay() inputs are sampled at segment starts
            evaluate(t0, y)
            ctx.record_time = None
            t_seg = min(t1, ctx.next_delay_change(t0))
            evs, meta = [], []
            for sid, mode in list(ctx.modes.items()):
                kind = ctx.kinds[sid]
                for bi, direction, new in exits(kind, mode, ctx.args[sid]):
                    def ev(t, yv, sid=sid, bi=bi, kind=kind):
                        return float(breaks(kind, site_args(t, yv)[sid])[bi])
                    ev.terminal = True
                    ev.direction = direction
                    evs.append(ev)
                    meta.append((sid, kind, new))
            sol = solve_ivp(f, (t0, t_seg), y, method=method, rtol=rtol, atol=atol_v, events=evs or None,
                            dense_output=True)
            if sol.status < 0:
                raise ScalingError(f"the digital simulation failed at t = {sol.t[-1]:g} s: {sol.message}",
                                   file=problem.file, expected="equations that can be integrated")
            te_all = [(te[0], j) for j, te in enumerate(sol.t_events or []) if len(te)]
            tend = float(sol.t[-1])
            ref.segments.append((t0, tend, sol.sol))
            if report is not None:
                report(problem.name, tend, length)
            y = sol.y[:, -1].copy()
            if sol.status == 1 and te_all:
                te, j = min(te_all)
                sid, kind, new = meta[j]
                y = sol.y_events[j][0].copy()
                ctx.modes[sid] = new
                ref.events.append((float(te), sid, kind, new))
                n_events += 1
                if n_events > max_events:
                    raise ScalingError(f"the digital simulation switched {n_events} times by "
                                       f"t = {te:g} s (a relay or switch chattering without hysteresis)",
                                       file=problem.file, expected="hysteresis on relays in sliding motion")
                # step a hair (δ = 1e-10·max(1, t)) past the root along the flow, so every
                # switching function is clearly on its new side, then let every site that
                # crossed at the same instant follow (error O(δ²), far below the tolerance)
                delta = 1e-10 * max(1.0, abs(te))
                y = y + delta * evaluate(te, y)
                te = te + delta
                follow(te, y)
                t0 = float(te)
            else:
                t0 = tend
                if t0 < t1 - 1e-12 * max(1.0, t1):     # a delayed change arrives: re-decide there
                    decide(t0, y)
        # at a table knot / update point: coefficients may jump, re-decide every mode there
        if t1 < length:
            decide(t1, y)
    ref.delay_history, ref.delay_time = ctx.delay_history, ctx.delay_time
    return ref


def _stops(problem: Problem, length: float, hold: float | None) -> list[float]:
    pts = {length}
    if hold:
        n = int(round(length / hold))
        pts.update(i * hold for i in range(1, n))
    for c in problem.coefficients.values():
        if isinstance(c, TimeTable) and len(c.t) < 20000:
            pts.update(float(x) for x in c.t if 0.0 < x < length)
    return sorted(p for p in pts if p <= length)
