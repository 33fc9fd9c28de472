"""Breakpoints of a diode function generator placed for a stated accuracy.

A DFG is a piecewise-linear function of its input in machine units, constant beyond
its end points.  :func:`place_breakpoints` bisects the input range until straight lines
between breakpoints stay within ``accuracy`` MU of the function everywhere (checked
on a fine grid of each segment), always keeping the function's known kinks (``abs``,
the points of a ``table``) as breakpoints so that piecewise-linear functions come out
exact.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

#: points checked inside every segment
_PROBE = np.linspace(0.0, 1.0, 17)[1:-1]


def place_breakpoints(f: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, accuracy: float,
                      kinks: tuple = (), max_points: int = 2000) -> tuple[list[float], list[float], float]:
    """Breakpoints ``(x, y, worst error)`` of ``f`` over ``[lo, hi]`` within ``accuracy``.

    ``f`` maps input MU to output MU (vectorised).  Raises ``ValueError`` when ``f`` is
    not finite somewhere on the range or the accuracy needs more than ``max_points``.
    """
    xs = sorted({lo, hi, *(float(k) for k in kinks if lo < k < hi)})
    todo = list(zip(xs, xs[1:]))
    done: list[tuple[float, float]] = []
    while todo:
        a, b = todo.pop()
        err = _segment_error(f, a, b)
        if err > accuracy and (b - a) > 1e-9:
            m = 0.5 * (a + b)
            todo += [(a, m), (m, b)]
            if len(done) + len(todo) > max_points:
                raise ValueError(f"more than {max_points} breakpoints are needed for accuracy {accuracy:g}")
        else:
            done.append((a, b))
    x = sorted({p for seg in done for p in seg})
    y = f(np.asarray(x))
    if not np.all(np.isfinite(y)):
        raise ValueError("the function is not finite over the input range")
    worst = max(_segment_error(f, a, b) for a, b in zip(x, x[1:])) if len(x) > 1 else 0.0
    return [float(v) for v in x], [float(v) for v in y], float(worst)


def _segment_error(f, a: float, b: float) -> float:
    u = a + (b - a) * _PROBE
    fa, fb = f(np.array([a, b]))
    fu = f(u)
    if not (np.isfinite(fa) and np.isfinite(fb) and np.all(np.isfinite(fu))):
        return np.inf
    line = fa + (fb - fa) * _PROBE
    return float(np.max(np.abs(fu - line)))
