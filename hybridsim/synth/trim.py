"""Trim: the state and controls at which the chosen derivatives vanish (Newton).

The unknowns are states or constants of the problem (controls, attitude
references); the residuals are the derivatives of the chosen states.  Newton's
method (:func:`hybridsim.synth.newton.newton`, the solver of the trim histories too)
with a numerical Jacobian (central differences) and a backtracking line search on the
largest residual; it stops when ``max |residual| <= tolerance``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import HybridsimError
from .newton import NewtonFailure, newton
from .operating_point import OperatingPoint


class TrimError(HybridsimError, ArithmeticError):
    """The trim did not converge (or its Jacobian is singular)."""


@dataclass
class TrimResult:
    """The trimmed point: states, overridden constants, residuals, the iteration record."""

    x: np.ndarray
    values: dict[str, float]
    free: dict[str, float]
    residuals: dict[str, float]
    max_residual: float
    iterations: int
    history: list[float] = field(default_factory=list)
    tolerance: float = 1e-8


def _assign(point: OperatingPoint, z: np.ndarray) -> tuple[np.ndarray, dict[str, float]]:
    x = point.x.copy()
    values = dict(point.values)
    for name, v in zip(point.trim.free, z):
        if name in point.model.names:
            x[point.model.index(name)] = v
        else:
            values[name] = float(v)
    return x, values


def trim(point: OperatingPoint) -> TrimResult:
    """Solve the point's trim section by Newton's method.

    Raises
    ------
    TrimError
        The Jacobian is singular or the residual is above the tolerance after ``max_iter``.
    """
    spec = point.trim
    if spec is None:
        return TrimResult(point.x.copy(), dict(point.values), {}, {}, 0.0, 0, [0.0])
    model = point.model
    idx = [model.index(s) for s in spec.residuals]
    names = list(spec.free)
    z = np.array([spec.free[n] for n in names], float)
    typical = np.array([(model.problem.states[n].max or 1.0) if n in model.names else
                        max(1.0, abs(spec.free[n])) for n in names])

    def residual(zv: np.ndarray) -> np.ndarray:      # (k, 1): the one point
        x, values = _assign(point, zv[:, 0])
        return model.rhs(x, values)[idx][:, None]

    try:
        run = newton(residual, z[:, None], typical=typical, max_iter=spec.max_iter, tolerance=spec.tolerance,
                     line_search=True)
    except NewtonFailure as exc:
        if exc.jacobian is None:
            raise TrimError("the trim residuals are not finite", file=point.file, place="trim",
                            expected="derivatives that are finite at the first guesses") from None
        J = exc.jacobian[0]
        bad = [names[j] for j in range(len(z)) if np.allclose(J[:, j], 0.0)]
        raise TrimError("the trim Jacobian is singular" +
                        (f" (no residual depends on {', '.join(bad)})" if bad else ""),
                        file=point.file, place="trim",
                        expected="free unknowns that the residual derivatives depend on") from None
    z, r, it, history = run.z[:, 0], run.r[:, 0], run.iterations, run.history
    x, values = _assign(point, z)
    res = TrimResult(x, values, dict(zip(names, map(float, z))),
                     dict(zip(spec.residuals, map(float, r))), history[-1], it, history,
                     spec.tolerance)
    if history[-1] > spec.tolerance:
        worst = spec.residuals[int(np.argmax(np.abs(r)))]
        raise TrimError(f"the trim did not converge: max |residual| {history[-1]:.3e} "
                        f"(d{worst}/dt) after {it} Newton steps", file=point.file, place="trim",
                        expected=f"max |residual| <= {spec.tolerance:g} (better first guesses, or "
                                 "unknowns that can cancel the residuals)")
    return res
