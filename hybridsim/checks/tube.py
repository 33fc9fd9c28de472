"""Comparison in time and value for relay/comparator systems: the *tube* and the switching
times (the dynamic check's ``time_tolerance``).

The seed (000 §5.4) asks that the dynamic check "match a plot of the digital simulation
output".  A pointwise comparison is no plot match where a relay switches: a switching
function that grazes its threshold (dE/dt small) turns a state difference as small as the
machine's pot, DAC and step errors into a shift of a whole jet pulse in time, and a shifted
pulse is a large pointwise error for the pulse's length although the two plots lie on each
other.  Regression tools for hybrid (discontinuous) models compare against a tube instead:
the reference curve swept by a rectangle of half-width τ in time and the value tolerance in
value.  Here:

- the **tube** at ``t`` is ``[min, max]`` of the reference over ``[t − τ, t + τ]`` (the
  reference linear between its samples, the window cut to the compared span); the *tube
  error* is how far the machine value lies outside it (0 inside), and the check passes
  where it is within the value tolerance.  With τ = 0 the tube is the reference itself and
  the tube error is the pointwise error, bit for bit;
- the **switching times** of every relay or comparator the check observes, on the machine
  and in the digital simulation, matched in order: a different number of switchings, or a
  matched shift beyond τ, fails (an unpaired switching within τ of the span's end is not
  counted: its twin may lie just past the end).  The tube alone would let a missing or an extra pulse
  through where the band is wide; the switching comparison does not.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tape.digital_sim import switch_times  # noqa: F401  (the one definition, shared)


def tube_bounds(t: np.ndarray, tref: np.ndarray, yref: np.ndarray, tau: float,
                lo_t: float | None = None, hi_t: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper edge of the tube at the times ``t``: the minimum and maximum of the
    reference (``yref`` at ``tref``, linear between samples) over ``[t − tau, t + tau]``
    clipped to ``[lo_t, hi_t]`` (default the reference's span).

    The extremes of a piecewise-linear curve over a window are at its samples inside the
    window or at the window's ends, so both are taken."""
    t = np.asarray(t, dtype=float)
    tref = np.asarray(tref, dtype=float)
    yref = np.asarray(yref, dtype=float)
    lo_t = float(tref[0]) if lo_t is None else lo_t
    hi_t = float(tref[-1]) if hi_t is None else hi_t
    a = np.clip(t - tau, lo_t, hi_t)
    b = np.clip(t + tau, lo_t, hi_t)
    ya, yb = np.interp(a, tref, yref), np.interp(b, tref, yref)
    lower, upper = np.minimum(ya, yb), np.maximum(ya, yb)
    # samples strictly inside (a, b): index ranges [i0, i1)
    i0 = np.searchsorted(tref, a, side="right")
    i1 = np.searchsorted(tref, b, side="left")
    has = i1 > i0
    if np.any(has):
        # reduceat over interleaved (start, stop) pairs; a sentinel keeps every stop < len
        pad = np.append(yref, yref[-1])
        idx = np.empty(2 * int(has.sum()), dtype=np.int64)
        idx[0::2], idx[1::2] = i0[has], i1[has]
        lower[has] = np.minimum(lower[has], np.minimum.reduceat(pad, idx)[0::2])
        upper[has] = np.maximum(upper[has], np.maximum.reduceat(pad, idx)[0::2])
    return lower, upper


def tube_error(y: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """How far ``y`` lies outside ``[lower, upper]`` (0 inside): the tube error in MU."""
    y = np.asarray(y, dtype=float)
    return np.maximum(0.0, np.maximum(y - upper, lower - y))


@dataclass
class Switching:
    """One observed relay or comparator: its switch times on the machine and in the digital
    simulation, matched in order."""

    id: str
    hybrid: np.ndarray
    digital: np.ndarray
    time_tolerance: float
    length: float | None = None     # the compared span [0, length]

    def matched(self) -> tuple[np.ndarray, np.ndarray]:
        """The switchings paired in order.  Where one side has more, the extra ones are
        dropped when they all lie within τ of the end of the span (their twins may fall just
        past it); otherwise both lists are returned whole (and the counts differ)."""
        h, d = self.hybrid, self.digital
        n = min(len(h), len(d))
        if self.length is not None and len(h) != len(d):
            extra = (h if len(h) > n else d)[n:]
            if np.all(extra > self.length - self.time_tolerance):
                return h[:n], d[:n]
        return h, d

    @property
    def count_matches(self) -> bool:
        h, d = self.matched()
        return len(h) == len(d)

    @property
    def shifts(self) -> np.ndarray:
        """Machine minus digital switch time, for the switchings matched in order."""
        h, d = self.matched()
        n = min(len(h), len(d))
        return h[:n] - d[:n]

    @property
    def largest_shift(self) -> float:
        s = self.shifts
        return float(np.max(np.abs(s))) if len(s) else 0.0

    @property
    def at_time(self) -> float | None:
        """The digital switch time of the largest shift (None: no switching)."""
        s = self.shifts
        return float(self.matched()[1][int(np.argmax(np.abs(s)))]) if len(s) else None

    @property
    def passed(self) -> bool:
        return self.count_matches and self.largest_shift <= self.time_tolerance * (1 + 1e-9) + 1e-12

    def why(self) -> str:
        """Why it failed ('' when it passed)."""
        if not self.count_matches:
            return (f"{len(self.hybrid)} switchings on the machine, {len(self.digital)} in the "
                    "digital simulation")
        if not self.passed:
            return (f"switching at t = {self.at_time:.4g} s shifted by {self.largest_shift:.4g} s "
                    f"(time tolerance {self.time_tolerance:g} s)")
        return ""

    def as_dict(self) -> dict:
        return {"passed": self.passed, "hybrid_count": len(self.hybrid), "digital_count": len(self.digital),
                "largest_shift_s": self.largest_shift, "at_time": self.at_time, "why": self.why() or None}
