"""Search over a box, with a *batch* objective ``f(U) -> J`` (one fast-time run per
row of ``U``; all rows of one call run in one compiled, parallel batch).

Seed 000 §2.4: a systematic grid search over the whole box (largely removing the
risk of a local minimum), then a gradient search from the grid minimum
(conjugate gradients, Polak–Ribière, with central-difference gradients and a
line search whose trial steps are evaluated together in one batch).

Coordinates are normalised: every parameter runs over [0, 1].

The line search is refined until its step is below the parameters' *dial
resolution* (``resolution``: a pot's setting step, a DAC's LSB, as a fraction of
each parameter's range): after the batch of halving trial steps, the bracket
around the best one is narrowed, a batch of interior points at a time, until it is
narrower than one dial step in every coordinate — finer than that the machine
cannot be set, coarser leaves J on the table.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

BatchObjective = Callable[[np.ndarray], np.ndarray]


@dataclass
class GridResult:
    axes: list[np.ndarray]      # normalised grid values per parameter
    points: np.ndarray          # (n, d)
    J: np.ndarray               # (n,); NaN where a Ctrl-C came before the point was scored
    interrupted: bool = False   # Ctrl-C ended the grid: only the batches done are scored

    @property
    def best(self) -> int:
        return int(np.nanargmin(np.where(np.isfinite(self.J), self.J, np.inf)))

    @property
    def scored(self) -> int:
        """How many grid points were scored."""
        return int(np.count_nonzero(~np.isnan(self.J)))

    def history(self) -> list[dict]:
        """The points scored, in the order they were, as ``{"u": [...], "J": J}``."""
        return [{"u": p.tolist(), "J": float(j) if np.isfinite(j) else None}
                for p, j in zip(self.points, self.J) if not np.isnan(j)]


@dataclass
class GradientResult:
    u: np.ndarray
    J: float
    iterations: int
    evaluations: int
    history: list[tuple[float, np.ndarray]] = field(default_factory=list)
    stop: str = ""
    last_step: np.ndarray | None = None     # the last accepted step, normalised coordinates
    bracket_dial_steps: float | None = None  # widest final line-search bracket, in dial steps
    interrupted: bool = False                # Ctrl-C ended the search: u, J are the best so far


#: The grid is scored in up to this many batches, so that a Ctrl-C keeps the batches done.
GRID_BATCHES = 8


def grid_search(f: BatchObjective, points_per_axis: list[int], *, batches: int = GRID_BATCHES,
                progress: Callable[[int, int, float], None] | None = None,
                begin: Callable[[], None] | None = None) -> GridResult:
    """Every combination of the grid (``n`` evenly spaced values per axis; 1 → the middle),
    scored in up to ``batches`` batches; ``progress(done, total, best J)`` after each.

    Ctrl-C (SIGINT) during the grid is held until the batch running is scored (a compiled
    batch cannot stop midway anyway); the grid stops there and the result is marked
    ``interrupted``, with the points not reached left at NaN (at least the first batch is
    scored once the grid has begun).  ``begin()`` is called once Ctrl-C is held (so that a
    line it prints marks the point from which a Ctrl-C ends in a result)."""
    from ..report.files import deferred_interrupt
    axes = [np.linspace(0.0, 1.0, n) if n > 1 else np.array([0.5]) for n in points_per_axis]
    pts = np.array(list(itertools.product(*axes)), dtype=float)
    J = np.full(len(pts), np.nan)
    size = max(1, -(-len(pts) // max(1, batches)))
    with deferred_interrupt() as latch:
        if begin:
            begin()
        for start in range(0, len(pts), size):
            J[start:start + size] = np.asarray(f(pts[start:start + size]), dtype=float)
            done = min(start + size, len(pts))
            if progress:
                finite = J[:done][np.isfinite(J[:done])]
                progress(done, len(pts), float(finite.min()) if len(finite) else float("inf"))
            if latch and done < len(pts):
                return GridResult(axes, pts, J, interrupted=True)
    if latch:       # the last batch was running: the grid is whole, the search stops after it
        return GridResult(axes, pts, J, interrupted=True)
    return GridResult(axes, pts, J)


def interruption(grid: GridResult | None = None, gradient: "GradientResult | None" = None,
                 passes=None) -> str:
    """Where a Ctrl-C ended the search, for the report and the tape ('' if none did)."""
    if passes is not None and getattr(passes, "interrupted", ""):
        return passes.interrupted
    if grid is not None and grid.interrupted:
        return f"the grid search ({grid.scored} of {len(grid.J)} points scored)"
    if gradient is not None and gradient.interrupted:
        return "the gradient search"
    return ""


def _gradient(f: BatchObjective, u: np.ndarray, h: float) -> tuple[np.ndarray, int]:
    d = u.shape[0]
    rows = []
    spans = []
    for i in range(d):
        lo, hi = max(0.0, u[i] - h), min(1.0, u[i] + h)
        a, b = u.copy(), u.copy()
        a[i], b[i] = lo, hi
        rows += [a, b]
        spans.append(hi - lo)
    J = np.asarray(f(np.array(rows)), dtype=float)
    g = np.array([(J[2 * i + 1] - J[2 * i]) / spans[i] if spans[i] > 0 else 0.0 for i in range(d)])
    return np.where(np.isfinite(g), g, 0.0), len(rows)


def _refine(f: BatchObjective, u: np.ndarray, dvec: np.ndarray, alphas: np.ndarray, Jt: np.ndarray,
            resolution: np.ndarray, points: int = 4) -> tuple[float, float, int, float]:
    """Narrow the line-search bracket around the best trial until it is below one dial step
    in every coordinate.  Returns (best alpha, its J, runs used, final bracket in dial steps)."""
    order = np.argsort(alphas)
    a_s, J_s = list(alphas[order]), list(Jt[order])
    j = int(np.argmin(J_s))
    best_a, best_J = a_s[j], J_s[j]
    lo = a_s[j - 1] if j > 0 else 0.0
    hi = a_s[j + 1] if j + 1 < len(a_s) else a_s[j]
    per_unit = float(np.max(np.abs(dvec) / resolution))     # dial steps per unit of alpha
    evals = 0
    while (hi - lo) * per_unit > 1.0 and evals < 400:
        inner = np.linspace(lo, hi, points + 2)[1:-1]
        trials = np.clip(u[None, :] + inner[:, None] * dvec[None, :], 0.0, 1.0)
        Ji = np.asarray(f(trials), dtype=float)
        evals += len(trials)
        Ji = np.where(np.isfinite(Ji), Ji, np.inf)
        grid_a = np.concatenate([[lo], inner, [hi]])
        grid_J = np.concatenate([[np.inf], Ji, [np.inf]])
        k = int(np.argmin(grid_J))
        if grid_J[k] < best_J:
            best_a, best_J = float(grid_a[k]), float(grid_J[k])
        k = int(np.argmin(np.abs(grid_a - best_a)))
        lo, hi = float(grid_a[max(k - 1, 0)]), float(grid_a[min(k + 1, len(grid_a) - 1)])
    return best_a, best_J, evals, (hi - lo) * per_unit


def gradient_search(f: BatchObjective, u0: np.ndarray, J0: float | None = None, *, max_iter: int = 30,
                    tol: float = 1e-6, fd_step: float = 1e-3, line_points: int = 10,
                    resolution: np.ndarray | None = None,
                    progress: Callable[[int, float], None] | None = None) -> GradientResult:
    """Projected Polak–Ribière conjugate gradients from ``u0`` inside [0, 1]^d.

    ``resolution``: each coordinate's dial step (normalised); when given, every line search
    is refined to below it, and the search stops once an accepted step is below it."""
    u = np.clip(np.asarray(u0, dtype=float), 0.0, 1.0)
    res = None if resolution is None else np.maximum(np.asarray(resolution, dtype=float), 1e-15)
    last_step = bracket = None
    evals = 0
    if J0 is None:
        J0 = float(f(u[None])[0])
        evals += 1
    J = J0
    history = [(J, u.copy())]
    try:
        u, J, it, evals, stop, last_step, bracket = _iterate(
            f, u, J, history, max_iter, tol, fd_step, line_points, res, progress, evals)
    except KeyboardInterrupt:   # Ctrl-C: the best point accepted so far, its J and the history
        J, u = history[-1]
        return GradientResult(u.copy(), J, len(history) - 1, evals, history,
                              "interrupted by the operator (Ctrl-C)", None, None, interrupted=True)
    return GradientResult(u, J, it, evals, history, stop, last_step, bracket)


def _iterate(f, u, J, history, max_iter, tol, fd_step, line_points, res, progress, evals):
    """The iterations of :func:`gradient_search` (each accepted point appended to ``history``)."""
    g_prev = direction = None
    stop = f"reached {max_iter} iterations"
    last_step = bracket = None
    it = 0
    for it in range(1, max_iter + 1):
        g, n = _gradient(f, u, fd_step)
        evals += n
        # components pushing out of the box at an active bound do not count
        free = ~(((u <= 0.0) & (g > 0)) | ((u >= 1.0) & (g < 0)))
        g = np.where(free, g, 0.0)
        gnorm = float(np.linalg.norm(g))
        if gnorm <= tol:
            stop = f"gradient norm {gnorm:.3g} ≤ {tol:g}"
            break
        if direction is None or g_prev is None:
            direction = -g
        else:
            beta = max(0.0, float(g @ (g - g_prev)) / max(float(g_prev @ g_prev), 1e-300))
            direction = -g + beta * direction
            if float(direction @ g) >= 0:
                direction = -g
        scale = float(np.max(np.abs(direction)))
        dvec = direction / scale
        alphas = 0.5 * 0.5 ** np.arange(line_points)
        trials = np.clip(u[None, :] + alphas[:, None] * dvec[None, :], 0.0, 1.0)
        Jt = np.asarray(f(trials), dtype=float)
        evals += len(trials)
        Jt = np.where(np.isfinite(Jt), Jt, np.inf)
        j = int(np.argmin(Jt))
        if res is not None and np.isfinite(Jt[j]):
            a_best, J_best, n_ref, width = _refine(f, u, dvec, alphas, Jt, res)
            evals += n_ref
            bracket = width if bracket is None else max(bracket, width)
            trials = np.vstack([trials, np.clip(u + a_best * dvec, 0.0, 1.0)[None]])
            Jt = np.append(Jt, J_best)
            j = len(Jt) - 1
        if not Jt[j] < J - tol * (1.0 + abs(J)):
            if direction is not None and not np.allclose(direction, -g):
                direction = None   # restart along steepest descent once before giving up
                g_prev = None
                continue
            stop = f"no decrease along the gradient beyond tol {tol:g}"
            break
        last_step = trials[j] - u
        u = trials[j]
        J = float(Jt[j])
        g_prev = g
        history.append((J, u.copy()))
        if progress:
            progress(it, J)
        if res is not None and np.all(np.abs(last_step) < res):
            stop = "step below the dial resolution"
            break
    return u, J, it, evals, stop, last_step, bracket
