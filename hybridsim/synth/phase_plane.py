"""Phase-plane design of reaction-jet (APS) switching for one rigid axis (seed 000 §4.2, §6.2).

In the APS-dominant regime each body axis reduces to ``I theta'' = L`` (Eq.
4.2-18); with the error ``e1 = theta - theta_c`` and its rate ``e2`` the jets give
``e2' = u`` with ``u`` in ``{-a, 0, +a}``, ``a = L/I`` (Eqs. 4.2-19, 4.2-20),
and the trajectories are parabolas (Eq. 4.2-21).

*Switching function.*  ``s = e1 + sign(e2) D(|e2|)`` is the error at which the
axis comes to rest if the braking jets fire now; ``D(v)`` is the stopping
distance from rate ``v``.  With one torque level ``D(v) = v^2/(2a)`` and
``s = 0`` is the minimum-time switching curve, two parabola segments through
the origin (Eqs. 4.2-22, 4.2-23).  With several torque levels ``a1 < a2 < ...``
used above rate breaks ``v1 < v2 < ...`` the curve is pieced from the parabola
of each level through the end of the inner one (the seed's higher-level
segments, Fig. 4.2-4).

*Logic* (Fig. 4.2-1 relay with dead band ``E_d`` and hysteresis ``E_h``):

- ``|s| > E_d`` (outside the dead band; once on, until ``|s| < E_d - E_h``):
  fire ``u = -sign(s) a`` - accelerate towards, or brake, as the curve says;
- inside the dead band, on or past the curve (``s e2 >= 0``) with a rate above
  the rate dead band: brake, ``u = -sign(e2) a`` - ride the curve to rest;
- otherwise coast.

With ``E_d = 0`` this is the time-optimal bang-bang law: from ``(e0, 0)`` the
origin is reached in ``2 sqrt(|e0|/a)``.  With ``E_d > 0`` the axis coasts
between the acceleration and braking arcs and saves fuel.

*Digitised switching.*  A digital APS controller sees ``e1``, ``e2`` in steps
(``quantum``), so its switching line is a staircase; Fig. 4.2-2b approximates it
by a straight line ``e1 + K e2 = 0`` (``switching: line``), with the slope that
fits the parabola best in least squares over ``|e2| <= rate_max``,
``K = 3 rate_max / (8 a)``; the staircase error is treated as noise of mean
square ``step^2/12``.

*Time delay* (§6.2: valves, 0.14 s).  A command takes effect ``tau`` later.
The curve is then crossed late, the braking overshoots, and the axis ends in
a limit cycle that keeps firing.  The compensation evaluates the logic at the
state predicted ``tau`` ahead from the commands already in flight (exact for
the double integrator), which moves the switching curves by the delay; the
limit cycle is gone and fuel is saved.

The simulation is exact per step for the double integrator (constant ``u``
over a step) and deterministic.
"""
from __future__ import annotations


from collections import deque
from dataclasses import dataclass, field, replace
from typing import Mapping, TypeVar

import numpy as np

from ..errors import SynthesisError


@dataclass(frozen=True)
class PhasePlaneDesign:
    """Jet levels, switching zones and delay of one axis.

    Parameters
    ----------
    levels:
        Control accelerations ``L_k / I`` [rad/s^2], increasing.
    rate_breaks:
        Rates [rad/s] above which the next level is used (``len(levels) - 1`` values).
    dead_band:
        ``E_d``: half width of the dead band on the switching function [rad].
    hysteresis:
        ``E_h``: a firing relay turns off only at ``|s| < E_d - E_h`` [rad].
    rate_dead_band:
        Rates below this are not nulled inside the dead band [rad/s].
    delay:
        Pure time delay ``tau`` of the jets [s].
    compensate:
        Evaluate the logic at the state predicted ``tau`` ahead.
    switching:
        ``"parabola"`` (the curve) or ``"line"`` (its straight-line approximation).
    rate_max:
        Rate range of the straight line fit and of the DFG [rad/s].
    quantum:
        ``(error step, rate step)`` of the digitised controller; 0 for none.
    sample:
        Controller period [s]; 0 for every integration step.
    """

    levels: tuple[float, ...]
    rate_breaks: tuple[float, ...] = ()
    dead_band: float = 0.0
    hysteresis: float = 0.0
    rate_dead_band: float = 0.0
    delay: float = 0.0
    compensate: bool = False
    switching: str = "parabola"
    rate_max: float = 0.0
    quantum: tuple[float, float] = (0.0, 0.0)
    sample: float = 0.0

    def __post_init__(self) -> None:
        levels = tuple(float(a) for a in self.levels)
        breaks = tuple(float(v) for v in self.rate_breaks)
        if not levels or any(not (np.isfinite(a) and a > 0) for a in levels):
            raise SynthesisError(f"jet levels {list(levels)}", expected="accelerations > 0")
        if any(b <= a for a, b in zip(levels, levels[1:])):
            raise SynthesisError(f"jet levels {list(levels)} are not increasing",
                                 expected="a1 < a2 < ...")
        if len(breaks) != len(levels) - 1 or any(v <= 0 for v in breaks) or \
                any(b <= a for a, b in zip(breaks, breaks[1:])):
            raise SynthesisError(f"rate breaks {list(breaks)} for {len(levels)} levels",
                                 expected=f"{len(levels) - 1} increasing rates > 0")
        if self.dead_band < 0 or not 0 <= self.hysteresis <= self.dead_band:
            raise SynthesisError(f"dead band {self.dead_band}, hysteresis {self.hysteresis}",
                                 expected="0 <= hysteresis <= dead band")
        if self.delay < 0 or self.rate_dead_band < 0 or self.sample < 0:
            raise SynthesisError("negative delay, rate dead band or sample period",
                                 expected="values >= 0")
        if self.switching not in ("parabola", "line"):
            raise SynthesisError(f"switching '{self.switching}'", expected="parabola or line")
        if self.switching == "line" and not self.rate_max > 0:
            raise SynthesisError("straight-line switching needs rate_max",
                                 expected="rate_max > 0 (the rate range of the fit)")
        if len(self.quantum) != 2 or min(self.quantum) < 0:
            raise SynthesisError(f"quantum {self.quantum}", expected="(error step, rate step) >= 0")
        object.__setattr__(self, "levels", levels)
        object.__setattr__(self, "rate_breaks", breaks)

    # ------------------------------------------------------------------ curves

    def level(self, rate: float) -> float:
        """The control acceleration used at ``|rate|``."""
        k = int(np.searchsorted(self.rate_breaks, abs(rate), side="left"))
        return self.levels[k]

    def stopping_distance(self, rate: float | np.ndarray) -> np.ndarray:
        """``D(|rate|)``: error travelled while braking to rest with the level schedule."""
        v = np.abs(np.asarray(rate, float))
        edges = (0.0,) + self.rate_breaks + (np.inf,)
        D = np.zeros_like(v)
        for a, lo, hi in zip(self.levels, edges[:-1], edges[1:]):
            top = np.minimum(v, hi)
            D += np.where(v > lo, (top ** 2 - lo ** 2) / (2 * a), 0.0)
        return D

    @property
    def line_slope(self) -> float:
        """``K`` of the straight switching line ``e1 + K e2 = 0`` (least squares over the rates)."""
        return straight_line_slope(self.levels[0], self.rate_max) if len(self.levels) == 1 else \
            _fit_slope(self, self.rate_max)

    def switching_function(self, e1: float | np.ndarray, e2: float | np.ndarray) -> np.ndarray:
        """``s``: the error at rest if braking now (or its straight-line approximation)."""
        e1 = np.asarray(e1, float)
        e2 = np.asarray(e2, float)
        if self.switching == "line":
            return e1 + self.line_slope * e2
        return e1 + np.sign(e2) * self.stopping_distance(e2)

    def switching_curve(self, e2: np.ndarray) -> np.ndarray:
        """``e1`` on the switching curve ``s = 0`` for the rates ``e2`` (Eq. 4.2-23)."""
        return np.asarray(self.switching_function(np.zeros_like(np.asarray(e2, float)), e2)) * -1.0


def straight_line_slope(acceleration: float, rate_max: float) -> float:
    """Least-squares slope of ``e1 = -K e2`` to the parabola ``-e2|e2|/(2a)`` on ``|e2| <= rate_max``."""
    return 3.0 * rate_max / (8.0 * acceleration)


def _fit_slope(design: PhasePlaneDesign, rate_max: float) -> float:
    v = np.linspace(0.0, rate_max, 401)
    D = design.stopping_distance(v)
    return float(np.trapezoid(D * v, v) / np.trapezoid(v * v, v))


def linearisation_noise(step: float) -> float:
    """Mean square of the staircase-to-line error for a quantisation step (seed: step^2/12)."""
    return step * step / 12.0


def minimum_time(e1: float, e2: float, acceleration: float) -> float:
    """Analytic minimum time to the origin of ``e'' = u``, ``|u| <= a`` (bang-bang, one switch)."""
    a = float(acceleration)
    s = e1 + e2 * abs(e2) / (2 * a)
    if s > 0:
        return e2 / a + 2.0 * np.sqrt(e1 / a + e2 * e2 / (2 * a * a))
    if s < 0:
        return -e2 / a + 2.0 * np.sqrt(-e1 / a + e2 * e2 / (2 * a * a))
    return abs(e2) / a


# ---------------------------------------------------------------------- simulation

@dataclass
class PhasePlaneRun:
    """A simulated run: samples, firings and the summary numbers."""

    t: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    u: np.ndarray
    dt: float
    impulse: float
    pulses: int
    settle_window: float
    late_pulses: int
    late_signs: int
    arrival_time: float | None
    notes: list[str] = field(default_factory=list)

    @property
    def limit_cycle(self) -> bool:
        """Jets still firing both ways in the final window: a sustained limit cycle."""
        return self.late_pulses >= 2 and self.late_signs == 2

    @property
    def final_error(self) -> tuple[float, float]:
        return float(self.e1[-1]), float(self.e2[-1])


def _quantise(x: float, step: float) -> float:
    return step * np.round(x / step) if step > 0 else x


class _Relay:
    """The switching logic of the module docstring, with its hysteresis memory."""

    def __init__(self, design: PhasePlaneDesign) -> None:
        self.d = design
        self.firing_outside = 0.0    # sign of the 'outside the dead band' command, 0 if off

    def command(self, e1: float, e2: float) -> float:
        d = self.d
        e1 = _quantise(e1, d.quantum[0])
        e2 = _quantise(e2, d.quantum[1])
        s = float(d.switching_function(e1, e2))
        level = d.level(e2)
        threshold = d.dead_band - d.hysteresis if self.firing_outside else d.dead_band
        if abs(s) > threshold:
            self.firing_outside = -float(np.sign(s))
            return self.firing_outside * level
        self.firing_outside = 0.0
        if abs(e2) > d.rate_dead_band and s * e2 >= 0.0 and e2 != 0.0:
            return -float(np.sign(e2)) * level
        return 0.0


class JetController:
    """Switching logic seen through the valve delay, for one axis or several.

    The logic is evaluated every ``sample_steps`` integration steps - at the state predicted
    one delay ahead from the commands already in flight when ``compensate`` (exact for a
    double integrator: ``e1 + tau e2 + sum(a_j dt (tau - t_j))``, ``e2 + sum(a_j dt)``) -
    and its command takes effect ``delay_steps`` steps later.  ``logic(e1, e2)`` gives the
    command (a number, or an array for several axes); ``acceleration`` maps the commands in
    flight (``(delay_steps, ...)``) to the accelerations they give (default: themselves)."""

    def __init__(self, logic, zero, *, delay_steps: int, sample_steps: int, compensate: bool, dt: float,
                 acceleration=None) -> None:
        self.logic = logic
        self.delay_steps = int(delay_steps)
        self.sample_steps = max(1, int(sample_steps))
        self.compensate = bool(compensate) and self.delay_steps > 0
        self.dt = float(dt)
        self.acceleration = acceleration
        self.in_flight: deque = deque([zero] * self.delay_steps)
        self.weights = self.dt * self.dt * (self.delay_steps - np.arange(self.delay_steps) - 0.5)
        self.command = zero

    def predicted(self, e1, e2):
        """The state one delay ahead from ``(e1, e2)`` and the commands in flight."""
        q = np.array(self.in_flight, dtype=float)
        a = q if self.acceleration is None else self.acceleration(q)
        return e1 + self.delay_steps * self.dt * e2 + self.weights @ a, e2 + self.dt * a.sum(axis=0)

    def step(self, k: int, e1, e2):
        """The command that acts over integration step ``k`` (state ``(e1, e2)`` at its start)."""
        if k % self.sample_steps == 0:
            self.command = self.logic(*self.predicted(e1, e2)) if self.compensate else self.logic(e1, e2)
        if self.delay_steps:
            self.in_flight.append(self.command)
            return self.in_flight.popleft()
        return self.command


def firings(u: np.ndarray, t: np.ndarray, dt: float, window_start: float) -> tuple[float, int, int, int]:
    """``(impulse, pulses, late pulses, late signs)`` of the command record ``u`` (sample
    ``n`` repeats ``n - 1``): ``∫|u| dt``, the firings started, those started at or after
    ``window_start``, and how many directions these fired in (2: a limit cycle)."""
    n = u.size - 1
    impulse = float(np.sum(np.abs(u[:n])) * dt)
    starts = np.flatnonzero((u[1:n] != 0) & (u[1:n] != u[:n - 1])) + 1
    if n and u[0] != 0:
        starts = np.concatenate([[0], starts])
    late = starts[t[starts] >= window_start]
    return impulse, int(starts.size), int(late.size), len(set(np.sign(u[late]).tolist()))


#: Largest error [rad] or rate [rad/s] a run may reach: the switching curve squares the rate,
#: and the impulse, the plots and the JSON need finite numbers (beyond this: absurd inputs).
LARGEST_STATE = 1e150


def runaway_run(k: int, dt: float) -> SynthesisError:
    """The refusal of a run whose error or rate is beyond :data:`LARGEST_STATE` or not finite
    at step ``k`` (absurd jet torques, inertias or initial errors: 1e308 N m), instead of a run
    of infinities, a plot that cannot be drawn or a minute spent on one."""
    return SynthesisError(f"the phase-plane run's error or rate exceeds {LARGEST_STATE:g} at t = "
                          f"{k * dt:g} s", expected="jet torques, inertias, initial errors and rates "
                                                    "of a plausible size")


def simulate(design: PhasePlaneDesign, e1_0: float, e2_0: float = 0.0, t_end: float = 60.0,
             dt: float = 1e-3, settle_window: float | None = None,
             arrival_tolerance: tuple[float, float] | None = None) -> PhasePlaneRun:
    """Simulate the axis under the design's logic, delay and compensation.

    Parameters
    ----------
    e1_0, e2_0:
        Initial error [rad] and rate [rad/s].
    t_end, dt:
        Run length and integration step [s]; ``delay`` and ``sample`` are rounded
        to whole steps.
    settle_window:
        Length of the final window in which firings count as a limit cycle
        (default: the last third of the run).
    arrival_tolerance:
        ``(error, rate)`` box around the origin; the first time the state is in
        it is the arrival time (default: a few steps of the largest level).
    """
    if not (t_end > 0 and dt > 0 and dt < t_end):
        raise SynthesisError(f"phase-plane run t_end={t_end}, dt={dt}", expected="0 < dt < t_end")
    n = int(round(t_end / dt))
    d_steps = int(round(design.delay / dt))
    sample_steps = max(1, int(round(design.sample / dt))) if design.sample > 0 else 1
    notes = []
    if d_steps * dt != design.delay and design.delay > 0:
        notes.append(f"delay rounded to {d_steps * dt:g} s ({d_steps} steps)")
    if design.quantum[1] > 0 and design.rate_dead_band < design.quantum[1] / 2:
        notes.append("rate dead band below half a rate step: the digitised controller will "
                     "chatter at rest")
    a_max = design.levels[-1]
    if arrival_tolerance is None:
        arrival_tolerance = (2 * a_max * dt * dt + 1e-12, 2 * a_max * dt + 1e-12)
    control = JetController(_Relay(design).command, 0.0, delay_steps=d_steps, sample_steps=sample_steps,
                            compensate=design.compensate, dt=dt)
    t = np.arange(n + 1) * dt
    E1 = np.empty(n + 1)
    E2 = np.empty(n + 1)
    U = np.zeros(n + 1)
    e1, e2 = float(e1_0), float(e2_0)
    arrival = None
    for k in range(n + 1):
        E1[k], E2[k] = e1, e2
        if not (abs(e1) < LARGEST_STATE and abs(e2) < LARGEST_STATE):
            raise runaway_run(k, dt)
        if arrival is None and abs(e1) <= arrival_tolerance[0] and abs(e2) <= arrival_tolerance[1]:
            arrival = k * dt
        if k == n:
            break
        u = control.step(k, e1, e2)
        U[k] = u
        e1 += e2 * dt + 0.5 * u * dt * dt
        e2 += u * dt
    U[n] = U[n - 1]
    window = t_end / 3.0 if settle_window is None else float(settle_window)
    impulse, pulses, late_pulses, late_signs = firings(U, t, dt, t_end - window)
    return PhasePlaneRun(t=t, e1=E1, e2=E2, u=U, dt=dt, impulse=impulse, pulses=pulses,
                         settle_window=window, late_pulses=late_pulses, late_signs=late_signs,
                         arrival_time=arrival, notes=notes)


# ---------------------------------------------------------------------- patch settings

def dfg_breakpoints(design: PhasePlaneDesign, rate_max: float, error_max: float,
                    segments: int = 8) -> dict:
    """DFG for the curve term ``sign(e2) D(|e2|)`` in machine units, with its worst error.

    ``segments`` equal segments per side on ``|e2| <= rate_max``; input
    ``x = e2/rate_max``, output ``y = sign(e2) D(|e2|) / error_max``.
    """
    if not (rate_max > 0 and error_max > 0 and segments >= 1):
        raise SynthesisError("DFG scaling", expected="rate_max > 0, error_max > 0, segments >= 1")
    v = np.linspace(-rate_max, rate_max, 2 * segments + 1)
    y = np.sign(v) * design.stopping_distance(v) / error_max
    fine = np.linspace(-rate_max, rate_max, 4001)
    exact = np.sign(fine) * design.stopping_distance(fine) / error_max
    approx = np.interp(fine / rate_max, v / rate_max, y)
    return {"x_MU": [float(x) for x in v / rate_max], "y_MU": [float(val) for val in y],
            "max_error_MU": float(np.max(np.abs(approx - exact))),
            "overload": bool(np.max(np.abs(y)) > 1.0)}


def patch_settings(design: PhasePlaneDesign, error_max: float, rate_max: float,
                   segments: int = 8) -> dict:
    """Relay, DFG and compensation settings for an analog patch of the switching logic.

    Machine units: ``e1/error_max``, ``e2/rate_max``, jet command ``u/a_max``.
    The comparator takes ``s/error_max = e1/error_max + DFG(e2/rate_max)``.
    """
    a_max = design.levels[-1]
    settings: dict = {
        "scaling": {"error_max_rad": error_max, "rate_max_rad_s": rate_max,
                    "acceleration_max_rad_s2": a_max},
        "relay": {"dead_band_MU": design.dead_band / error_max,
                  "hysteresis_MU": design.hysteresis / error_max,
                  "rate_dead_band_MU": design.rate_dead_band / rate_max,
                  "levels_MU": [a / a_max for a in design.levels],
                  "rate_breaks_MU": [v / rate_max for v in design.rate_breaks]},
    }
    if design.switching == "line":
        slope_pot = design.line_slope * rate_max / error_max
        settings["switching_line"] = {"slope_s": design.line_slope, "pot": slope_pot,
                                      "pot_over_one": bool(slope_pot > 1.0)}
    else:
        settings["dfg"] = dfg_breakpoints(design, rate_max, error_max, segments)
    if design.quantum[0] > 0 or design.quantum[1] > 0:
        settings["digitised"] = {"error_step": design.quantum[0], "rate_step": design.quantum[1],
                                 "line_noise_mean_square": linearisation_noise(design.quantum[0])}
    if design.delay > 0:
        settings["delay_compensation"] = {
            "delay_s": design.delay, "enabled": design.compensate,
            "method": "logic evaluated at the state predicted one delay ahead from the commands "
                      "in flight: e1 + tau e2 + sum(u_j dt (tau - t_j)), e2 + sum(u_j dt)",
            "lead_pot_e2": design.delay * rate_max / error_max}
    return settings


Axis = TypeVar("Axis")


def delay_cases(designs: Mapping[Axis, PhasePlaneDesign]) -> dict[str, dict[Axis, PhasePlaneDesign]]:
    """The runs of the valve-delay study (seed 6.2, App. E) for one design per axis.

    With a delay: no delay, the delay uncompensated, and (when the design compensates)
    the delay compensated; without one, the design as it is.  The delay of the first
    axis names the cases (the axes of one vehicle share the valves' delay)."""
    first = next(iter(designs.values()))
    if first.delay <= 0:
        return {"design": dict(designs)}
    cases = {"no delay": {a: replace(d, delay=0.0, compensate=False) for a, d in designs.items()},
             f"delay {first.delay:g} s, uncompensated": {a: replace(d, compensate=False)
                                                         for a, d in designs.items()}}
    if first.compensate:
        cases[f"delay {first.delay:g} s, compensated"] = dict(designs)
    return cases


def run_document(r: PhasePlaneRun, inertia: float | None) -> dict:
    """One run's summary numbers, as the phase-plane JSON gives them."""
    return {"impulse_rad_s": r.impulse,
            "propellant_torque_seconds": r.impulse * inertia if inertia else None,
            "pulses": r.pulses, "late_pulses": r.late_pulses,
            "limit_cycle": r.limit_cycle, "arrival_time_s": r.arrival_time,
            "final_error_rad": r.final_error[0], "final_rate_rad_s": r.final_error[1],
            "notes": r.notes}
