"""Weight matrices from maximum allowed deviations and deflections (seed 001 Eqs. 47-54).

After Wang & Surgenor (the method is Bryson's rule): each weighted output gets
``q_ii = (y_ref,max / y_i,max)^2`` and each control ``r_jj = (y_ref,max / u_j,max)^2``,
off-diagonal elements zero.  The reference output (the helicopter position in
the seed) then has weight one, and only the *ratios* of the weights matter
(Eqs. 47, 48).  Outputs with no maximum are not weighted (zero diagonal).
An interval of allowed maxima gives an interval of weights (Eqs. 50-54), the
range a weight grid is laid over.
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from ..errors import SynthesisError


def _weight(reference: float, maximum: float, name: str) -> float:
    if not (np.isfinite(maximum) and maximum > 0):
        raise SynthesisError(f"maximum of '{name}' is {maximum}", expected="a number > 0")
    return (reference / maximum) ** 2


def diagonal_weights(names: Sequence[str], maxima: Mapping[str, float | None],
                     reference: float = 1.0) -> np.ndarray:
    """Diagonal weight matrix ``diag((reference / max_i)^2)`` in the order of ``names``.

    Parameters
    ----------
    names:
        Output (or control) names, the order of the matrix rows.
    maxima:
        Maximum allowed deviation for each name; a missing name or ``None`` gives weight 0.
    reference:
        The maximum of the reference quantity, whose weight becomes 1.
    """
    unknown = sorted(set(maxima) - set(names))
    if unknown:
        raise SynthesisError(f"maximum given for unknown name '{unknown[0]}'",
                             expected="one of " + ", ".join(names))
    if not reference > 0:
        raise SynthesisError(f"reference maximum {reference}", expected="a number > 0")
    values = [0.0 if maxima.get(n) is None else _weight(reference, float(maxima[n]), n)
              for n in names]
    return np.diag(values)


def wang_surgenor_weights(outputs: Sequence[str], max_outputs: Mapping[str, float | None],
                          controls: Sequence[str], max_controls: Mapping[str, float],
                          reference: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(Q_y, R)`` from maximum deviations and deflections (seed 001 Eqs. 47, 48).

    ``reference`` names the output whose weight is one (its maximum scales all
    others); without it every weight is ``1/max^2``.
    """
    if reference is None:
        ref = 1.0
    else:
        if max_outputs.get(reference) is None:
            raise SynthesisError(f"reference output '{reference}' has no maximum",
                                 expected="a maximum for the reference output")
        ref = float(max_outputs[reference])
    missing = [c for c in controls if max_controls.get(c) is None]
    if missing:
        raise SynthesisError(f"no maximum deflection for control '{missing[0]}'",
                             expected="a maximum for every control (R must be positive definite)")
    return diagonal_weights(outputs, max_outputs, ref), diagonal_weights(controls, max_controls, ref)


def weight_range(reference: float, maximum_interval: tuple[float, float]) -> tuple[float, float]:
    """The interval of ``(reference/max)^2`` for ``max`` in an interval (seed 001 Eqs. 50-54)."""
    lo, hi = sorted(float(v) for v in maximum_interval)
    return _weight(reference, hi, "interval end"), _weight(reference, lo, "interval start")
