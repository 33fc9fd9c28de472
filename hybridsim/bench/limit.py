"""The equations limit: the reference workload written by hand, straight from the spec.

``x' = A(t) x + B(t) u`` in machine units with the 43 coefficients held over each 1 s
interval (the 43 scaled coefficients computed at every interrupt), the three reaction-jet
relays sampled once per step at the step start, the flap limiter in every RK4 stage, RK4 with
``h = 1 ms`` — no patch, no pots, no inverters, no overload lamps.  Written twice, by hand and
in the spec's operation order (each row's A terms in row-major order, then its B terms;
``x += (h/6)*(((k1 + 2 k2) + 2 k3) + k4)``): as straight-line C (:data:`C_SOURCE`, compiled
with ``-O3 -march=native`` and without FMA contraction) and as numba
(:func:`equations_rk4`).  What the patch kernel is measured against: "ours ÷ equations limit"
says what the patch's structure costs, "ours ÷ patch C" what numba costs.

Without FMA the C and the numba version give the same states bit for bit; both agree with
the patch's trace to rounding (the patch scales by gain 10, integrates ``-rf·Σ``).
"""
from __future__ import annotations

import ctypes
import time
from dataclasses import dataclass

import numpy as np

from ..machine import cache as _cache  # noqa: F401  numba's cache under $HYBRIDSIM_CACHE first
from .workload import (DEG, LIMIT, LIMITER_GAINS, RELAYS, UMAX, X0, XMAX, coefficient_scales,
                       coefficient_tables)

#: The hand-written C.  c[0..34] are A's nonzeros in the spec's row-major order, c[35..42]
#: B's; u0..u2 the relays (pitch, roll, yaw), u3 the flap limiter, u4 = 1.
C_SOURCE = r"""
/* The reference workload by hand (benchmark equations limit): x' = A(t) x + B(t) u, RK4. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <time.h>

static inline double relay(double e, double s, double d, double hy) {
    if (s == 0.0) return e > d ? 1.0 : (e < -d ? -1.0 : 0.0);
    if (s > 0.0) return e < -d ? -1.0 : (e < d - hy ? 0.0 : 1.0);
    return e > d ? 1.0 : (e > -(d - hy) ? 0.0 : -1.0);
}

/* the derivatives at x (u0..u2 held, the limiter evaluated here) */
static inline __attribute__((always_inline)) void deriv(const double *x, const double *c, double u0,
        double u1, double u2, double ga, double gq, double lim, double *d) {
    double y = ga * x[1] + gq * x[2];
    double u3 = y > lim ? lim : (y < -lim ? -lim : y);
    d[0] = c[0] * x[0] + c[1] * x[1] + c[2] * x[3] + c[3] * x[9];
    d[1] = c[4] * x[0] + c[5] * x[1] + c[6] * x[2] + c[7] * x[3] + c[8] * x[9];
    d[2] = c[9] * x[0] + c[10] * x[1] + c[11] * x[2] + c[12] * x[5]
         + c[35] * u0 + c[36] * u3 + c[37];                       /* u4 = 1 */
    d[3] = c[13] * x[2] + c[14] * x[6];
    d[4] = c[15] * x[1] + c[16] * x[4] + c[17] * x[5] + c[18] * x[6] + c[19] * x[7];
    d[5] = c[20] * x[2] + c[21] * x[4] + c[22] * x[5] + c[23] * x[6]
         + c[38] * u1 + c[39] * u2 + c[40];                       /* u4 = 1 */
    d[6] = c[24] * x[2] + c[25] * x[4] + c[26] * x[5] + c[27] * x[6]
         + c[41] * u1 + c[42] * u2;
    d[7] = c[28] * x[2] + c[29] * x[5] + c[30] * x[6];
    d[8] = c[31] * x[2] + c[32] * x[6];
    d[9] = c[33] * x[1] + c[34] * x[3];
}

/* n_int intervals of spi steps from x (in MU, updated) and the relays' states s (updated);
   samples[(i+1)*10 + j] = x_j at the end of interval i; sw[r] switch counts (added to);
   par = k[3], d[3], hy[3], ga, gq, lim (MU). */
int eq_rk4(const double *table, const double *scale, long n_int, long spi, double h,
           const double *par, double *x_io, double *s_io, double *samples, long *sw, double *wall) {
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    double c[43], x[10], k1[10], k2[10], k3[10], k4[10], xs[10];
    double s0 = s_io[0], s1 = s_io[1], s2 = s_io[2];
    long n0 = 0, n1 = 0, n2 = 0;
    const double kp = par[0], kr = par[1], ky = par[2], dp = par[3], dr = par[4], dy = par[5];
    const double hp = par[6], hr = par[7], hy = par[8], ga = par[9], gq = par[10], lim = par[11];
    for (int j = 0; j < 10; j++) samples[j] = x[j] = x_io[j];
    for (long i = 0; i < n_int; i++) {
        for (int j = 0; j < 43; j++) c[j] = table[i * 43 + j] * scale[j];
        for (long n = 0; n < spi; n++) {
            double r;
            r = relay(x[3] + kp * x[2], s0, dp, hp);
            if (r != s0) { n0++; s0 = r; }
            r = relay(x[7] + kr * x[5], s1, dr, hr);
            if (r != s1) { n1++; s1 = r; }
            r = relay(x[8] + ky * x[6], s2, dy, hy);
            if (r != s2) { n2++; s2 = r; }
            double u0 = -s0, u1 = -s1, u2 = -s2;
            deriv(x, c, u0, u1, u2, ga, gq, lim, k1);
            for (int j = 0; j < 10; j++) xs[j] = x[j] + 0.5 * h * k1[j];
            deriv(xs, c, u0, u1, u2, ga, gq, lim, k2);
            for (int j = 0; j < 10; j++) xs[j] = x[j] + 0.5 * h * k2[j];
            deriv(xs, c, u0, u1, u2, ga, gq, lim, k3);
            for (int j = 0; j < 10; j++) xs[j] = x[j] + h * k3[j];
            deriv(xs, c, u0, u1, u2, ga, gq, lim, k4);
            for (int j = 0; j < 10; j++) x[j] = x[j] + (h / 6.0) * (((k1[j] + 2.0 * k2[j]) + 2.0 * k3[j]) + k4[j]);
        }
        for (int j = 0; j < 10; j++) samples[(i + 1) * 10 + j] = x[j];
    }
    for (int j = 0; j < 10; j++) x_io[j] = x[j];
    s_io[0] = s0; s_io[1] = s1; s_io[2] = s2;
    sw[0] += n0; sw[1] += n1; sw[2] += n2;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    wall[0] = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    return 0;
}
"""


def _njit(fn):
    from numba import njit
    return njit(cache=True, nogil=True, error_model="numpy")(fn)


def _relay(e, s, d, hy):
    if s == 0.0:
        return 1.0 if e > d else (-1.0 if e < -d else 0.0)
    if s > 0.0:
        return -1.0 if e < -d else (0.0 if e < d - hy else 1.0)
    return 1.0 if e > d else (0.0 if e > -(d - hy) else -1.0)


def _deriv(x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, c, u0, u1, u2, ga, gq, lim):
    y = ga * x1 + gq * x2
    u3 = lim if y > lim else (-lim if y < -lim else y)
    return (c[0] * x0 + c[1] * x1 + c[2] * x3 + c[3] * x9,
            c[4] * x0 + c[5] * x1 + c[6] * x2 + c[7] * x3 + c[8] * x9,
            c[9] * x0 + c[10] * x1 + c[11] * x2 + c[12] * x5 + c[35] * u0 + c[36] * u3 + c[37],
            c[13] * x2 + c[14] * x6,
            c[15] * x1 + c[16] * x4 + c[17] * x5 + c[18] * x6 + c[19] * x7,
            c[20] * x2 + c[21] * x4 + c[22] * x5 + c[23] * x6 + c[38] * u1 + c[39] * u2 + c[40],
            c[24] * x2 + c[25] * x4 + c[26] * x5 + c[27] * x6 + c[41] * u1 + c[42] * u2,
            c[28] * x2 + c[29] * x5 + c[30] * x6,
            c[31] * x2 + c[32] * x6,
            c[33] * x1 + c[34] * x3)


_relay_nb = _njit(_relay)
_deriv_nb = _njit(_deriv)


@_njit
def _equations_rk4(table, scale, n_int, spi, h, par, x, samples, sw):
    x0, x1, x2, x3, x4, x5, x6, x7, x8, x9 = x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    ga, gq, lim = par[9], par[10], par[11]
    c = np.empty(43)
    for j in range(10):
        samples[0, j] = x[j]
    hh = 0.5 * h
    h6 = h / 6.0
    for i in range(n_int):
        for j in range(43):
            c[j] = table[i, j] * scale[j]
        for n in range(spi):
            r = _relay_nb(x3 + par[0] * x2, s0, par[3], par[6])
            if r != s0:
                sw[0] += 1
                s0 = r
            r = _relay_nb(x7 + par[1] * x5, s1, par[4], par[7])
            if r != s1:
                sw[1] += 1
                s1 = r
            r = _relay_nb(x8 + par[2] * x6, s2, par[5], par[8])
            if r != s2:
                sw[2] += 1
                s2 = r
            u0 = -s0
            u1 = -s1
            u2 = -s2
            a0, a1, a2, a3, a4, a5, a6, a7, a8, a9 = _deriv_nb(
                x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, c, u0, u1, u2, ga, gq, lim)
            b0, b1, b2, b3, b4, b5, b6, b7, b8, b9 = _deriv_nb(
                x0 + hh * a0, x1 + hh * a1, x2 + hh * a2, x3 + hh * a3, x4 + hh * a4, x5 + hh * a5,
                x6 + hh * a6, x7 + hh * a7, x8 + hh * a8, x9 + hh * a9, c, u0, u1, u2, ga, gq, lim)
            c0, c1, c2, c3, c4, c5, c6, c7, c8, c9 = _deriv_nb(
                x0 + hh * b0, x1 + hh * b1, x2 + hh * b2, x3 + hh * b3, x4 + hh * b4, x5 + hh * b5,
                x6 + hh * b6, x7 + hh * b7, x8 + hh * b8, x9 + hh * b9, c, u0, u1, u2, ga, gq, lim)
            d0, d1, d2, d3, d4, d5, d6, d7, d8, d9 = _deriv_nb(
                x0 + h * c0, x1 + h * c1, x2 + h * c2, x3 + h * c3, x4 + h * c4, x5 + h * c5,
                x6 + h * c6, x7 + h * c7, x8 + h * c8, x9 + h * c9, c, u0, u1, u2, ga, gq, lim)
            x0 = x0 + h6 * (((a0 + 2.0 * b0) + 2.0 * c0) + d0)
            x1 = x1 + h6 * (((a1 + 2.0 * b1) + 2.0 * c1) + d1)
            x2 = x2 + h6 * (((a2 + 2.0 * b2) + 2.0 * c2) + d2)
            x3 = x3 + h6 * (((a3 + 2.0 * b3) + 2.0 * c3) + d3)
            x4 = x4 + h6 * (((a4 + 2.0 * b4) + 2.0 * c4) + d4)
            x5 = x5 + h6 * (((a5 + 2.0 * b5) + 2.0 * c5) + d5)
            x6 = x6 + h6 * (((a6 + 2.0 * b6) + 2.0 * c6) + d6)
            x7 = x7 + h6 * (((a7 + 2.0 * b7) + 2.0 * c7) + d7)
            x8 = x8 + h6 * (((a8 + 2.0 * b8) + 2.0 * c8) + d8)
            x9 = x9 + h6 * (((a9 + 2.0 * b9) + 2.0 * c9) + d9)
        samples[i + 1, 0] = x0
        samples[i + 1, 1] = x1
        samples[i + 1, 2] = x2
        samples[i + 1, 3] = x3
        samples[i + 1, 4] = x4
        samples[i + 1, 5] = x5
        samples[i + 1, 6] = x6
        samples[i + 1, 7] = x7
        samples[i + 1, 8] = x8
        samples[i + 1, 9] = x9
    x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9] = x0, x1, x2, x3, x4, x5, x6, x7, x8, x9
    return 0


def parameters(factors: np.ndarray | None = None) -> np.ndarray:
    """The relays' rate gains, dead bands and hystereses and the limiter's gains and limit in
    machine units (k[3], d[3], hy[3], ga, gq, lim), optionally with the batch's gain factors."""
    f = np.ones(5) if factors is None else np.asarray(factors, dtype=float)
    k = [r[3] * f[i] * XMAX[r[2]] / XMAX[r[1]] for i, r in enumerate(RELAYS)]
    d = [r[4] * DEG / XMAX[r[1]] for r in RELAYS]
    hy = [r[5] * DEG / XMAX[r[1]] for r in RELAYS]
    ga = LIMITER_GAINS[0] * f[3] * XMAX[1] / UMAX[3]
    gq = LIMITER_GAINS[1] * f[4] * XMAX[2] / UMAX[3]
    return np.array(k + d + hy + [ga, gq, LIMIT / UMAX[3]])


@dataclass
class LimitRun:
    """One run of the equations limit: states at the interval ends (MU), switch counts, time."""

    samples: np.ndarray        # (n_intervals + 1, 10)
    switches: tuple[int, int, int]
    wall_seconds: float
    steps: int

    @property
    def ns_per_step(self) -> float:
        return 1e9 * self.wall_seconds / self.steps


def _inputs(n_intervals: int):
    _, table = coefficient_tables()
    return (np.ascontiguousarray(table[:n_intervals]), np.ascontiguousarray(coefficient_scales()),
            parameters(), np.ascontiguousarray(X0 / XMAX))


def equations_rk4(n_intervals: int, spi: int = 1000, h: float = 1e-3) -> LimitRun:
    """The numba version over ``n_intervals`` intervals (timed around the compiled call)."""
    table, scale, par, x = _inputs(n_intervals)
    samples = np.zeros((n_intervals + 1, 10))
    sw = np.zeros(3, dtype=np.int64)
    t0 = time.perf_counter()
    _equations_rk4(table, scale, n_intervals, spi, h, par, x, samples, sw)
    wall = time.perf_counter() - t0
    return LimitRun(samples, tuple(int(v) for v in sw), wall, n_intervals * spi)


class EquationsC:
    """The hand-written C, compiled with ``flags`` (see :mod:`hybridsim.machine.c_emitter`)."""

    def __init__(self, flags: tuple[str, ...]) -> None:
        from ..machine.c_emitter import compile_shared
        self.flags = tuple(flags)
        self.lib, self.so_path, self.compile_seconds = compile_shared(C_SOURCE, self.flags, stem="eq")
        F = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
        I64 = np.ctypeslib.ndpointer(dtype=np.int64, flags="C_CONTIGUOUS")
        fn = self.lib.eq_rk4
        fn.argtypes = [F, F, ctypes.c_long, ctypes.c_long, ctypes.c_double, F, F, F, F, I64, F]
        fn.restype = ctypes.c_int
        self._fn = fn

    def run(self, n_intervals: int, spi: int = 1000, h: float = 1e-3) -> LimitRun:
        """``n_intervals`` intervals, timed inside C (no ctypes call overhead)."""
        seg = self.segments(n_intervals, spi, h)
        wall = seg.run(0, n_intervals)
        return LimitRun(seg.samples, seg.switches, wall, n_intervals * spi)

    def segments(self, n_intervals: int, spi: int = 1000, h: float = 1e-3) -> "LimitSegments":
        """A run of ``n_intervals`` to be integrated in stretches (:class:`LimitSegments`)."""
        return LimitSegments(self._fn, n_intervals, spi, h)


class LimitSegments:
    """One run of the hand-written C, integrated stretch by stretch (intervals ``i0 … i1-1``,
    the states and relay memories carried from one stretch to the next): what the harness
    times in short rounds alternating with the patch kernel.  :meth:`run` from interval 0
    starts the run again from its initial state."""

    def __init__(self, fn, n_intervals: int, spi: int, h: float) -> None:
        self._fn = fn
        self.table, self.scale, self.par, self._x0 = _inputs(n_intervals)
        self.spi, self.h = spi, h
        self.samples = np.zeros((n_intervals + 1, 10))
        self._sw = np.zeros(3, dtype=np.int64)
        self._wall = np.zeros(1)
        self.x = self._x0.copy()
        self.s = np.zeros(3)

    def run(self, i0: int, i1: int) -> float:
        """Intervals ``i0 … i1-1`` (from the initial state when ``i0 == 0``); the seconds the
        C loop took, timed inside C."""
        if i0 == 0:
            self.x[:] = self._x0
            self.s[:] = 0.0
            self._sw[:] = 0
        out = self.samples[i0:i1 + 1]     # row 0 of the stretch is its start state
        self._fn(self.table[i0:i1], self.scale, i1 - i0, self.spi, self.h, self.par, self.x, self.s,
                 out, self._sw, self._wall)
        return float(self._wall[0])

    @property
    def switches(self) -> tuple[int, int, int]:
        return tuple(int(v) for v in self._sw)
