"""Newton's method for trim equations, at one point or at many independent points at once.

Both trims use it: the trim of one operating point of a dynamic model
(:mod:`hybridsim.synth.trim`) and the trim histories along a trajectory
(:mod:`hybridsim.synth.trim_history`, every table point at once).  The unknowns are a
``(k, n)`` array: ``k`` unknowns at ``n`` points, each point's ``k`` equations depending on
its own unknowns only.  The Jacobian is by central differences, step ``1e-6 · max(|z|,
typical)`` per unknown and point; the Newton step solves every point's ``k × k`` system.

Globalisation and stopping are the caller's: ``line_search`` halves the step (up to 30
times) until the largest residual falls, and gives up when it cannot; ``tolerance`` stops
when the largest residual is at most it; ``step_tolerance`` stops when every step is at
most it relative to ``max(1, |z|)``.  A singular or ill-conditioned Jacobian (condition
number above 1e14), or a residual that is not finite, raises :class:`NewtonFailure`
naming the points, for the caller to turn into its own error.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

#: A Jacobian with a larger condition number does not fix the unknowns.
MAX_CONDITION = 1e14


class NewtonFailure(ArithmeticError):
    """Newton's method cannot go on: ``points`` (indices) have a singular Jacobian
    (``jacobian`` holds them all, ``(n, k, k)``) or a residual that is not finite."""

    def __init__(self, what: str, points: np.ndarray, jacobian: np.ndarray | None = None) -> None:
        super().__init__(what)
        self.what = what
        self.points = points
        self.jacobian = jacobian


@dataclass
class NewtonResult:
    z: np.ndarray                  # (k, n) unknowns
    r: np.ndarray                  # (k, n) residuals at z
    iterations: int                # Newton steps tried
    history: list[float] = field(default_factory=list)   # largest |residual|, at the start and after each step


def jacobian(residual: Callable[[np.ndarray], np.ndarray], z: np.ndarray, typical: np.ndarray) -> np.ndarray:
    """``(n, k, k)``: d residual_i / d z_j at every point, by central differences."""
    k, n = z.shape
    J = np.zeros((n, k, k))
    for j in range(k):
        h = 1e-6 * np.maximum(np.abs(z[j]), typical[j])
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        J[:, :, j] = ((residual(zp) - residual(zm)) / (2 * h)).T
    return J


def newton(residual: Callable[[np.ndarray], np.ndarray], z0: np.ndarray, *, typical: np.ndarray | float = 1.0,
           max_iter: int = 20, tolerance: float | None = None, step_tolerance: float | None = None,
           line_search: bool = False) -> NewtonResult:
    """Solve ``residual(z) = 0`` (``(k, n) -> (k, n)``) from ``z0`` by Newton's method.

    ``typical``: the size of each unknown (a number, ``(k,)`` or ``(k, n)``), the floor of its
    difference step.  See the module docstring for the stopping rules; without a rule met
    the result after ``max_iter`` steps is returned, for the caller to judge."""
    z = np.array(z0, dtype=float)
    k, n = z.shape
    typ = np.asarray(typical, dtype=float)
    typical = np.broadcast_to(typ.reshape(k, -1) if typ.ndim else typ, (k, n))
    r = residual(z)
    history = [float(np.max(np.abs(r)))]
    it = 0
    while it < max_iter:
        if not np.all(np.isfinite(r)):
            raise NewtonFailure("the residual is not finite", np.flatnonzero(~np.all(np.isfinite(r), axis=0)))
        if tolerance is not None and history[-1] <= tolerance:
            break
        it += 1
        J = jacobian(residual, z, typical)
        det = np.linalg.det(J)
        bad = ~np.isfinite(det) | (np.abs(det) < 1e-300)
        step = np.full((n, k), np.nan)
        if not bad.all():
            ok = ~bad
            try:
                step[ok] = np.linalg.solve(J[ok], r.T[ok][:, :, None])[:, :, 0]
            except np.linalg.LinAlgError:
                bad[:] = True
        bad |= ~np.all(np.isfinite(step), axis=1)
        if not bad.all():
            bad[~bad] = np.linalg.cond(J[~bad]) > MAX_CONDITION
        if bad.any():
            raise NewtonFailure("the Jacobian is singular", np.flatnonzero(bad), J)
        step = step.T
        if line_search:
            lam = 1.0
            for _ in range(30):
                z_new = z - lam * step
                r_new = residual(z_new)
                if np.all(np.isfinite(r_new)) and np.max(np.abs(r_new)) < history[-1]:
                    break
                lam *= 0.5
            else:
                break            # no step lowers the residual: the caller judges the result
            z, r = z_new, r_new
        else:
            z = z - step
            r = residual(z)
        history.append(float(np.max(np.abs(r))))
        if step_tolerance is not None and np.all(np.abs(step) <= step_tolerance * np.maximum(1.0, np.abs(z))):
            break
    return NewtonResult(z, r, it, history)
