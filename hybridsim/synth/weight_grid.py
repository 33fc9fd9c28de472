"""The outer loop of seed 001 Section 5: a grid over weights, each controller flight-tested.

For every combination of the chosen weight elements (e.g. ``q77`` and ``r22``)
the LQ optimal output feedback is computed, the closed loop
``x' = (A - B K_y C) x`` is simulated from a positioning offset ``x0`` and scored
by the criterion of Eq. 56,

    J* = integral_0^T  sum_i  w_i |z_i(t)| dt,

the integrated absolute position offsets and load pendulum angles ``z = C_z x``.
The grid point with the least ``J*`` is the chosen design.  The simulation is
exact for the linear closed loop: ``x_{k+1} = expm(A_cl dt) x_k``, and the
integral is the trapezoidal rule on that grid.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np
import scipy.linalg

from ..errors import SynthesisError
from .output_feedback import (ArmijoSettings, OutputFeedbackPlant, OutputFeedbackResult,
                              optimise_output_feedback)


@dataclass(frozen=True)
class WeightElement:
    """One grid axis: a diagonal element of ``Q_y`` or ``R``."""

    name: str
    matrix: str          # "Q_y" or "R"
    index: int
    values: tuple[float, ...]


@dataclass(frozen=True)
class ScoreRun:
    """The virtual flight test: initial state, horizon, scored outputs (Eq. 56)."""

    x0: np.ndarray
    C_z: np.ndarray
    t_end: float
    dt: float
    weights: np.ndarray | None = None
    authority: dict | None = None     # input index -> max |u| the actuator allows

    def __post_init__(self) -> None:
        if not (self.t_end > 0 and self.dt > 0 and self.dt <= self.t_end):
            raise SynthesisError(f"score run t_end={self.t_end}, dt={self.dt}",
                                 expected="0 < dt <= t_end")


@dataclass
class GridPoint:
    """One weight combination with its controller and scores."""

    weights: dict[str, float]
    result: OutputFeedbackResult
    score: float
    flight: object | None = None      # a FlightResult when the point was flown nonlinearly
    peaks: dict = field(default_factory=dict)        # largest |input| (or actuator state) asked
    violations: list = field(default_factory=list)   # authority / rate limits reached

    @property
    def feasible(self) -> bool:
        return not self.violations


@dataclass
class WeightGridResult:
    """All grid points in grid order and the index of the best (least ``J*``)."""

    names: list[str]
    points: list[GridPoint] = field(default_factory=list)

    @property
    def best_index(self) -> int:
        scores = np.array([p.score for p in self.points])
        return int(np.argmin(scores))

    @property
    def best(self) -> GridPoint:
        return self.points[self.best_index]

    @property
    def best_feasible(self) -> GridPoint | None:
        """The best point, or ``None`` when no point stays within the actuator limits."""
        if not any(p.feasible and np.isfinite(p.score) for p in self.points):
            return None
        return self.best


def simulate_closed_loop(A_cl: np.ndarray, x0: np.ndarray, t_end: float,
                         dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact samples of ``x' = A_cl x`` at multiples of ``dt``: ``(t, X)`` with ``X[k] = x(t_k)``."""
    steps = int(round(t_end / dt))
    phi = scipy.linalg.expm(A_cl * dt)
    X = np.empty((steps + 1, A_cl.shape[0]))
    X[0] = x0
    for k in range(steps):
        X[k + 1] = phi @ X[k]
    return np.arange(steps + 1) * dt, X


def absolute_error_criterion(A_cl: np.ndarray, run: ScoreRun) -> float:
    """Seed 001 Eq. 56: the integral of the weighted sum of ``|C_z x|`` over the run."""
    t, X = simulate_closed_loop(A_cl, np.asarray(run.x0, float), run.t_end, run.dt)
    Z = np.abs(X @ np.asarray(run.C_z, float).T)
    w = np.ones(Z.shape[1]) if run.weights is None else np.asarray(run.weights, float)
    return float(np.trapezoid(Z @ w, t))


def weight_grid(plant: OutputFeedbackPlant, K_y0: np.ndarray, axes: Sequence[WeightElement],
                run: ScoreRun | None, settings: ArmijoSettings = ArmijoSettings(), *,
                flight_test=None, progress=None) -> WeightGridResult:
    """Optimise ``K_y`` for every weight combination and score each by Eq. 56.

    Every grid point starts from the same ``K_y0`` so that the points are
    independent of the order of the search.  With ``flight_test`` (a
    :class:`~hybridsim.synth.flight_test.FlightTest`) each controller is flown in
    the nonlinear problem instead of the linear closed loop; a controller that
    reaches an actuator's authority or rate limit scores ``inf`` (rejected).
    ``progress`` is called after every point.
    """
    if run is None and flight_test is None:
        raise SynthesisError("the weight grid has no score run", expected="a linear run or a flight test")
    if not axes:
        raise SynthesisError("the weight grid has no axes", expected="at least one weight element")
    for ax in axes:
        size = plant.Q_y.shape[0] if ax.matrix == "Q_y" else plant.R.shape[0]
        if ax.matrix not in ("Q_y", "R") or not 0 <= ax.index < size:
            raise SynthesisError(f"weight element '{ax.name}' is {ax.matrix}[{ax.index}]",
                                 expected=f"a diagonal element of Q_y or R (index < {size})")
        if not ax.values or any(not (np.isfinite(v) and v >= 0) for v in ax.values):
            raise SynthesisError(f"weight element '{ax.name}' values {list(ax.values)}",
                                 expected="a non-empty list of numbers >= 0")
    result = WeightGridResult(names=[ax.name for ax in axes])
    for combo in itertools.product(*(ax.values for ax in axes)):
        Q_y, R = plant.Q_y.copy(), plant.R.copy()
        for ax, value in zip(axes, combo):
            target = Q_y if ax.matrix == "Q_y" else R
            target[ax.index, ax.index] = value
        point_plant = OutputFeedbackPlant(plant.A, plant.B, plant.C, Q_y, R)
        fb = optimise_output_feedback(point_plant, K_y0, settings)
        flight = None
        if flight_test is not None:
            flight = flight_test.fly(fb.K_y)
            score = flight.score
            peaks, violations = flight.peaks, flight.violations
        else:
            score = absolute_error_criterion(point_plant.closed_loop(fb.K_y), run)
            peaks, violations = {}, []
            if run.authority:
                t, X = simulate_closed_loop(point_plant.closed_loop(fb.K_y), np.asarray(run.x0, float),
                                            run.t_end, run.dt)
                U = X @ (fb.K_y @ plant.C).T
                for i, limit in run.authority.items():
                    peaks[i] = float(np.max(np.abs(U[:, i])))
                    if peaks[i] > limit:
                        violations.append(f"input {i} asks {peaks[i]:.3g} > authority {limit:g}")
                if violations:
                    score = float("inf")
        result.points.append(GridPoint(dict(zip(result.names, map(float, combo))), fb, score, flight,
                                       peaks, violations))
        if progress is not None:
            progress()
    return result


def is_interior(grid: WeightGridResult, best: GridPoint) -> bool:
    """True when the best point is not on the edge of any grid axis with more than two values."""
    for ax_name in grid.names:
        values = sorted({p.weights[ax_name] for p in grid.points})
        if len(values) > 2 and best.weights[ax_name] in (values[0], values[-1]):
            return False
    return True


def grid_document(grid: WeightGridResult, axes: Sequence[WeightElement], inputs: Sequence[str],
                  start_score: float, flight_test=None) -> dict:
    """The weight grid as the ``synth outfb-grid`` JSON gives it: every point's weights, J,
    score (Eq. 56, or Eq. 25 for a flight test scored by energy), feasibility and peaks, and
    the best feasible point (``None`` when every point was rejected)."""
    best = grid.best_feasible
    peak_name = (lambda k: k if isinstance(k, str) else inputs[k])
    ft = flight_test
    return {"axes": [{"name": a.name, "matrix": a.matrix, "index": a.index, "values": a.values}
                     for a in axes],
            "scored_by": "nonlinear flight test (digital simulation)" if ft else "linear closed loop",
            "points": [{"weights": p.weights, "J": p.result.J, "score_eq56": p.score,
                        "raw_score_eq56": p.flight.raw_score if p.flight is not None else p.score,
                        "feasible": p.feasible, "violations": p.violations,
                        "peaks": {peak_name(k): v for k, v in p.peaks.items()},
                        "converged": p.result.converged, "K_y": p.result.K_y} for p in grid.points],
            "best": None if best is None else {"weights": best.weights, "score_eq56": best.score,
                                               "K_y": best.result.K_y,
                                               "interior": is_interior(grid, best)},
            "start_gain_score_eq56": start_score,
            "criterion": ("Eq. 25 (∫ Σ Δ² dt)" if ft is not None and ft.criterion == "energy"
                          else "Eq. 56 (∫ Σ|Δ| dt)")}
