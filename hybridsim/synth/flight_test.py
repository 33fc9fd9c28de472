"""The virtual flight test of seed 001 Sec. 5: a controller flown in the NONLINEAR problem.

The gain matrix ``K_y`` is written into the problem's gain constants, the
problem starts at its trim and flies (the digital simulation,
:mod:`hybridsim.tape.digital_sim`) with the ``set`` constants (e.g. a 20 m
target offset).  The run is scored by seed Eq. 56,

    J* = ∫ Σ_i w_i |z_i(t)| dt,

over score expressions ``z_i`` (position offsets, pendulum angles) — or, with
``criterion = "energy"``, by the quadratic "system energy" alternative the seed
names as Eq. 25 (its formula is not in the OCR; taken here as ``∫ Σ w_i z_i² dt``,
the quadratic form of the LQ index over the same outputs) — and every
limited state (the AFCS series actuators) is checked against its authority and
rate limit: a controller that drives an actuator into its authority or rate
limit is *rejected* (``J* = inf``) and reported with the largest value it asked.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping

import numpy as np

from ..tape.digital_sim import simulate
from ..errors import SynthesisError
from ..tape.expressions import Expr
from ..tape.problem import Problem, TimeTable

#: a state counts as "at its limit" above this fraction of the limit
AT_LIMIT = 0.995
#: a rate limit touched for at most this long in all [s] (the first instants of a step
#: command) is reported, not rejected (chosen)
RATE_TIME = 2.0


@dataclass(frozen=True)
class Limit:
    """Authority (max |state|) and rate limit (max |d state/dt|) of an actuator state."""

    state: str
    authority: float
    rate: float | None = None


@dataclass
class FlightResult:
    score: float
    raw_score: float
    feasible: bool
    peaks: dict[str, float]
    peak_rates: dict[str, float]
    violations: list[str]
    t: np.ndarray
    traces: dict[str, np.ndarray] = field(default_factory=dict)
    scores: dict[str, float] = field(default_factory=dict)


def gauss_markov(length: float, dt: float, sigma: float, tau: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A seeded first-order Gauss-Markov gust ``u' = -u/tau + w`` sampled every ``dt``: standard
    deviation ``sigma``, correlation time ``tau`` (exact discretisation), starting from 0."""
    rng = np.random.default_rng(seed)
    n = int(round(length / dt)) + 1
    a = np.exp(-dt / tau)
    b = sigma * np.sqrt(1.0 - a * a)
    x = np.zeros(n)
    e = rng.standard_normal(n)
    for k in range(1, n):
        x[k] = a * x[k - 1] + b * e[k]
    return np.arange(n) * dt, x


@dataclass(frozen=True)
class Turbulence:
    """Position hold in turbulence (seed Fig. 13): gust inputs, levels, what is measured."""

    inputs: tuple[str, ...]
    levels: dict
    tau: float
    seed: int
    constants: dict
    position: tuple                       # two (name, Expr): the load position errors
    t_end: float
    dt: float = 0.25


@dataclass
class FlightTest:
    """A positioning run of the nonlinear problem with the controller's gains set."""

    problem: Problem
    ics: Mapping[str, float]
    constants: Mapping[str, float]
    gains: Mapping[str, list[str]]          # controller input -> gain constant per output
    inputs: list[str]                       # rows of K_y (controller inputs)
    score: Mapping[str, tuple[Expr, float]]
    limits: list[Limit]
    t_end: float
    samples: int = 1201
    rtol: float = 1e-6
    traces: tuple[str, ...] = ()
    turbulence: Turbulence | None = None
    criterion: str = "absolute"

    def __post_init__(self) -> None:
        if not self.t_end > 0:
            raise SynthesisError(f"flight test length {self.t_end}", expected="a length > 0")
        if self.criterion not in ("absolute", "energy"):
            raise SynthesisError(f"criterion {self.criterion!r}",
                                 expected="absolute (seed Eq. 56) or energy (Eq. 25)")
        for inp in self.inputs:
            if inp not in self.gains:
                raise SynthesisError(f"no gain constants for controller input '{inp}'",
                                     expected="flight_test.gains: {input: [constant per output]}")

    def problem_with(self, K_y: np.ndarray) -> Problem:
        consts = dict(self.problem.constants)
        consts.update(self.constants)
        for i, inp in enumerate(self.inputs):
            names = self.gains[inp]
            if len(names) != K_y.shape[1]:
                raise SynthesisError(f"{len(names)} gain constants for input '{inp}' and "
                                     f"{K_y.shape[1]} outputs", expected="one constant per output")
            for name, k in zip(names, K_y[i]):
                consts[name] = float(k)
        states = {s: replace(st, ic=float(self.ics.get(s, st.ic))) for s, st in self.problem.states.items()}
        return replace(self.problem, constants=consts, states=states)

    def hold(self, K_y: np.ndarray) -> dict[str, dict]:
        """Position hold with ``K_y`` in every turbulence level: RMS and peak of the load
        position errors, and their traces (seed Fig. 13)."""
        tb = self.turbulence
        if tb is None:
            raise SynthesisError("the flight test has no turbulence section",
                                 expected="flight_test.turbulence: {inputs, levels, ...}")
        base = self.problem_with(np.atleast_2d(K_y))
        out = {}
        for level, sigma in tb.levels.items():
            coeffs = dict(base.coefficients)
            inputs = {k: v for k, v in base.inputs.items() if k not in tb.inputs}
            for i, name in enumerate(tb.inputs):
                t, u = gauss_markov(tb.t_end, tb.dt, sigma, tb.tau, tb.seed + 97 * i)
                coeffs[name] = TimeTable(name, t, u, f"Gauss-Markov sigma {sigma:g}, seed {tb.seed + 97 * i}")
            prob = replace(base, coefficients=coeffs, inputs=inputs,
                           constants={**base.constants, **tb.constants})
            ref = simulate(prob, tb.t_end, rtol=self.rtol, atol=1e-9)
            t = np.linspace(0.0, tb.t_end, self.samples)
            env = ref.env_at(t)
            res = {"sigma": sigma, "t": t}
            for name, expr in tb.position:
                z = np.broadcast_to(np.asarray(expr(env), float), t.shape)
                res[name] = {"rms": float(np.sqrt(np.mean(z ** 2))), "peak": float(np.max(np.abs(z))),
                             "trace": z.copy()}
            res["peaks"] = {lim.state: float(np.max(np.abs(env[lim.state]))) for lim in self.limits}
            out[level] = res
        return out

    def fly(self, K_y: np.ndarray) -> FlightResult:
        """Fly ``K_y``; score by Eq. 56; check authority and rate of every limited state."""
        prob = self.problem_with(np.atleast_2d(K_y))
        ref = simulate(prob, self.t_end, rtol=self.rtol, atol=1e-9)
        t = np.linspace(0.0, self.t_end, self.samples)
        env = ref.env_at(t)
        scores = {}
        total = 0.0
        for name, (expr, w) in self.score.items():
            z = np.broadcast_to(np.asarray(expr(env), float), t.shape)
            integrand = z * z if self.criterion == "energy" else np.abs(z)
            scores[name] = float(np.trapezoid(integrand, t))
            total += w * scores[name]
        peaks, rates, violations = {}, {}, []
        for lim in self.limits:
            x = env[lim.state]
            peaks[lim.state] = float(np.max(np.abs(x)))
            if peaks[lim.state] >= AT_LIMIT * lim.authority:
                violations.append(f"{lim.state} at its authority {lim.authority:g}")
            if lim.rate is not None:
                rate = np.asarray(prob.equations[lim.state](env), float)
                rates[lim.state] = float(np.max(np.abs(rate)))
                at = float(np.mean(np.abs(rate) >= AT_LIMIT * lim.rate)) * self.t_end
                if at > RATE_TIME:
                    violations.append(f"{lim.state} at its rate limit {lim.rate:g}/s for "
                                      f"{at:.1f} s")
        feasible = not violations
        traces = {s: np.asarray(env[s], float) for s in self.traces}
        for name, (expr, _) in self.score.items():
            traces[name] = np.broadcast_to(np.asarray(expr(env), float), t.shape).copy()
        return FlightResult(total if feasible else float("inf"), total, feasible, peaks, rates,
                            violations, t, traces, scores)

    def fly_without(self, K_y: np.ndarray, outputs: list[str], zeroed: list[str]) -> dict[str, FlightResult]:
        """Fly ``K_y`` as designed and with the gains of the outputs ``zeroed`` set to zero
        (seed Fig. 12: integrated pendulum damping on and off); keyed by a label."""
        K_off = K_y.copy()
        for n in zeroed:
            K_off[:, outputs.index(n)] = 0.0
        return {"as designed": self.fly(K_y), f"without {', '.join(zeroed)}": self.fly(K_off)}

    def compared_channels(self, runs: Mapping[str, FlightResult]) -> dict[str, dict[str, np.ndarray]]:
        """The scored and limited channels of several flights, per channel then per flight."""
        limited = [lim.state for lim in self.limits]
        channels: dict[str, dict[str, np.ndarray]] = {}
        for label, r in runs.items():
            for name, trace in r.traces.items():
                if name in r.scores or name in limited:
                    channels.setdefault(name, {})[label] = trace
        return channels


def flights_document(runs: Mapping[str, FlightResult]) -> dict:
    """Scores, peaks, peak rates and limit violations of labelled flights (for the JSON)."""
    return {label: {"scores": r.scores, "peaks": r.peaks, "peak_rates": r.peak_rates,
                    "violations": r.violations} for label, r in runs.items()}


def hold_document(hold: Mapping[str, dict], position: tuple[str, str]) -> dict:
    """:meth:`FlightTest.hold`'s result without its traces: σ, RMS and peak of the load
    position errors (north, east) and the actuator peaks per turbulence level."""
    nx, ny = position
    return {level: {"sigma": r["sigma"], nx: {k: r[nx][k] for k in ("rms", "peak")},
                    ny: {k: r[ny][k] for k in ("rms", "peak")}, "peaks": r["peaks"]}
            for level, r in hold.items()}
