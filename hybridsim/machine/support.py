"""Numba helpers shared by the generated kernels and the table-driven kernel.

Each helper is the one definition of a component's nonlinear or sampled
behaviour in compiled code (the generated straight-line code calls these, and
so does the table interpreter).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_JIT = dict(cache=True, nogil=True, error_model="numpy")


@njit(**_JIT)
def pwl(u, p, o):
    """Diode function generator: piecewise-linear through ``p[o+1 …]``, flat beyond the ends."""
    n = int(p[o])
    xs = o + 1
    ys = o + 1 + n
    if u <= p[xs]:
        return p[ys]
    if u >= p[xs + n - 1]:
        return p[ys + n - 1]
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if p[xs + mid] <= u:
            lo = mid
        else:
            hi = mid
    x0 = p[xs + lo]
    f = (u - x0) / (p[xs + lo + 1] - x0)
    return p[ys + lo] + f * (p[ys + lo + 1] - p[ys + lo])


@njit(**_JIT)
def relay_next(e, s, d, hy, levels):
    """Next state of a relay with dead-band ``d`` and hysteresis ``hy`` from state ``s``.

    Three-level: from 0 to +1 above d, to −1 below −d; from +1 to −1 below −d,
    else to 0 below d − h; from −1 to +1 above d, else to 0 above −(d − h).
    Two-level: to +1 above h, to −1 below −h, else stay (starts from the sign of e).
    """
    if levels < 2.5:
        if e > hy:
            return 1.0
        if e < -hy:
            return -1.0
        if s == 0.0:
            return 1.0 if e >= 0.0 else -1.0
        return s
    if s == 0.0:
        if e > d:
            return 1.0
        if e < -d:
            return -1.0
        return 0.0
    if s > 0.0:
        if e < -d:
            return -1.0
        if e < d - hy:
            return 0.0
        return 1.0
    if e > d:
        return 1.0
    if e > -(d - hy):
        return 0.0
    return -1.0


@njit(**_JIT)
def comparator_next(e, st, hy):
    """Comparator logic with hysteresis; ``st`` < 0 means not yet decided."""
    if st < 0.0:
        return 1.0 if e > 0.0 else 0.0
    if st == 0.0 and e > hy:
        return 1.0
    if st == 1.0 and e < -hy:
        return 0.0
    return st


@njit(**_JIT)
def _splitmix(z):
    z = (z + np.uint64(0x9E3779B97F4A7C15))
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@njit(**_JIT)
def gauss(seed, j):
    """Standard normal sample number ``j`` of generator ``seed`` (counter-based, Box–Muller)."""
    base = np.uint64(int(seed)) * np.uint64(0x100000001B3) + np.uint64(j) * np.uint64(2)
    a = _splitmix(base)
    b = _splitmix(base + np.uint64(1))
    u1 = (float(a >> np.uint64(11)) + 1.0) * (1.0 / 9007199254740992.0)
    u2 = float(b >> np.uint64(11)) * (1.0 / 9007199254740992.0)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@njit(**_JIT)
def noise_index(k, h, interval):
    """Which noise sample is in force at step ``k``."""
    return int(math.floor(k * h / interval + 1e-9))


@njit(**_JIT)
def delay_read(m, p, o, k):
    """Output of a delay at step ``k``: its input ``steps`` steps ago, linearly interpolated."""
    steps = p[o]
    buflen = int(p[o + 2])
    base = int(p[o + 3])
    kd = k - steps
    i0 = int(math.floor(kd + 1e-9))
    if i0 < 0:
        return p[o + 1]
    f = kd - i0
    y0 = m[base + i0 % buflen]
    if f <= 1e-9:
        return y0
    if i0 + 1 > k - 1:
        return y0
    return y0 + f * (m[base + (i0 + 1) % buflen] - y0)


@njit(**_JIT)
def delay_write(m, p, o, k, u):
    """Store a delay's input sampled at step ``k``."""
    buflen = int(p[o + 2])
    base = int(p[o + 3])
    m[base + k % buflen] = u


@njit(**_JIT)
def sample_adcs(v, idx, q, out):
    """ADC trunks: ``v[idx]`` rounded to each converter's step ``1/q`` and clipped to ±1 MU."""
    for j in range(idx.shape[0]):
        c = math.floor(v[idx[j]] * q[j] + 0.5) / q[j]
        if c > 1.0:
            c = 1.0
        elif c < -1.0:
            c = -1.0
        out[j] = c
    return out
