"""Sequential optimisation passes (seed 000 §6.2: "the optimization was performed by
optimizing the pitch feedback gains first, then the yaw gains with pitch fixed, then
the roll gains").

Each pass searches its own group of parameters — grid over the group, then conjugate
gradients from the grid minimum (:mod:`hybridsim.optimize.search`) — with every other
parameter held where it stands: at its starting value until its own pass has run, at
its optimum after.  Every candidate is still a whole fast-time run of the tape.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .search import BatchObjective, GradientResult, gradient_search, grid_search
from .spec import GradientSettings, Parameter, Pass


@dataclass
class PassResult:
    name: str
    members: list[int]
    u_before: np.ndarray        # normalised, all parameters
    u_after: np.ndarray
    J_before: float
    J_grid: float | None
    J_after: float
    runs: int
    gradient: GradientResult | None = None


@dataclass
class PassesResult:
    u: np.ndarray
    J: float
    passes: list[PassResult] = field(default_factory=list)
    interrupted: str = ""       # Ctrl-C ended the passes: where ("grid of pass pitch"); u, J best so far


def start_point(params: list[Parameter], values: list[float]) -> np.ndarray:
    """Normalised coordinates of the starting values, clipped into the box."""
    lo = np.array([p.low for p in params])
    hi = np.array([p.high for p in params])
    return np.clip((np.asarray(values, dtype=float) - lo) / (hi - lo), 0.0, 1.0)


def run_passes(f: BatchObjective, params: list[Parameter], passes: list[Pass], u0: np.ndarray, *,
               grid: bool, gradient: GradientSettings | None, counter: Callable[[], int],
               progress: Callable[[str, int, int, float], None] | None = None) -> PassesResult:
    """Optimise the groups of ``passes`` in turn from ``u0`` (normalised, all parameters).

    ``f`` scores rows of all parameters; ``counter()`` gives the runs made so far (for the
    report); ``progress(pass name, done, total, J)`` is called as a pass proceeds."""
    u = np.asarray(u0, dtype=float).copy()
    J = float(f(u[None])[0])
    out = PassesResult(u, J)
    for ps in passes:
        idx = np.array(ps.members, dtype=int)
        base = u.copy()

        def sub(Us: np.ndarray, base=base, idx=idx) -> np.ndarray:
            Us = np.atleast_2d(Us)
            U = np.repeat(base[None], Us.shape[0], axis=0)
            U[:, idx] = Us
            return f(U)

        runs0 = counter()
        J_before = J
        us, Js = u[idx].copy(), J
        J_grid = None
        gres = None
        if grid:
            g = grid_search(sub, [params[i].grid for i in idx])
            if float(g.J[g.best]) < Js:
                us, Js = g.points[g.best].copy(), float(g.J[g.best])
            J_grid = float(g.J[g.best])
            if g.interrupted:
                out.interrupted = f"the grid search of pass {ps.name}"
            if progress:
                progress(ps.name, 1, 2, Js)
        if not out.interrupted and gradient is not None and gradient.max_iter > 0:
            gres = gradient_search(sub, us, Js, max_iter=gradient.max_iter, tol=gradient.tol,
                                   fd_step=gradient.step,
                                   resolution=np.array([params[i].dial_step for i in idx]))
            us, Js = gres.u, gres.J
            if gres.interrupted:
                out.interrupted = f"the gradient search of pass {ps.name}"
        u_before = u.copy()
        u = u.copy()
        u[idx] = us
        J = float(Js)
        if progress:
            progress(ps.name, 2, 2, J)
        out.passes.append(PassResult(ps.name, list(ps.members), u_before, u.copy(), J_before, J_grid, J,
                                     counter() - runs0, gres))
        if out.interrupted:      # Ctrl-C: the passes stop with the best point so far
            break
    out.u, out.J = u, J
    return out
