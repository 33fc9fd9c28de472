"""Breakpoints of a diode function generator placed for a stated accuracy.

A DFG is a piecewise-linear function of its input in machine units, constant beyond
its end points.  :func:`place_breakpoints` walks the input range from its low end and
makes every segment as long as it can be while the straight line between its end
points stays within ``accuracy`` MU of the function (checked on a fine grid of the
segment; the longest such segment found by bisection on its length), so breakpoints
crowd where the function bends and thin out where it is straight.  The function's known
kinks (``abs``, the points of a ``table``) are always breakpoints, so piecewise-linear
functions come out exact.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

#: points checked inside every segment
_PROBE = np.linspace(0.0, 1.0, 33)[1:-1]
#: segments are made to 95 % of the accuracy, so the error between probes stays within it
_SAFETY = 0.95


def place_breakpoints(f: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, accuracy: float,
                      kinks: tuple = (), max_points: int = 2000) -> tuple[list[float], list[float], float]:
    """Breakpoints ``(x, y, worst error)`` of ``f`` over ``[lo, hi]`` within ``accuracy``.

    ``f`` maps input MU to output MU (vectorised).  Raises ``ValueError`` when ``f`` is
    not finite somewhere on the range or the accuracy needs more than ``max_points``.
    """
    target = accuracy * _SAFETY
    fixed = sorted({lo, hi, *(float(k) for k in kinks if lo < k < hi)})
    x = [fixed[0]]
    for a0, b0 in zip(fixed, fixed[1:]):
        a = a0
        while a < b0:
            if _segment_error(f, a, b0) <= target:
                b = b0
            else:
                good, bad = a, b0
                for _ in range(40):
                    mid = 0.5 * (good + bad)
                    if _segment_error(f, a, mid) <= target:
                        good = mid
                    else:
                        bad = mid
                    if bad - good < 1e-12:
                        break
                b = good if good > a else bad
            x.append(b)
            a = b
            if len(x) > max_points:
                raise ValueError(f"more than {max_points} breakpoints are needed for accuracy {accuracy:g}")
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
