"""Numba helpers shared by the generated kernels and the table-driven kernel.

Each helper is the one definition of a component's nonlinear or sampled
behaviour in compiled code (the generated straight-line code calls these, and
so does the table interpreter).
"""
from __future__ import annotations

import math

import numpy as np
from numba import carray, njit, types
from numba.extending import intrinsic, overload

_JIT = dict(cache=True, nogil=True, error_model="numpy")

#: The helpers that read and write their array arguments (``p``, ``m``) only element by element
#: with a non-negative index, never by ``.shape``, a slice or a negative index: each of them is
#: compiled for a data pointer as for an array (the same loads, stores and arithmetic), so a
#: generated chunk that hands ``p`` or ``m`` to them can still take it as a pointer
#: (:func:`hybridsim.machine.codegen._pointer_args`).
POINTER_HELPERS = ("pwl", "segment", "ftable", "delay_at", "delay_hermite", "delay_read",
                   "delay_place", "delay_write", "delay_write2", "edge_sample", "edge_out",
                   "mono_out", "load_fire")


@njit(**_JIT)
def segment(u, p, xs, n):
    """Which of the ``n`` ascending breakpoints ``p[xs …]`` ``u`` lies after: ``lo`` with
    ``p[xs+lo] <= u < p[xs+lo+1]`` (bisection); -1 at or before the first, n-1 at or past the
    last.  The search of the DFG and of a function source's table."""
    if u <= p[xs]:
        return -1
    if u >= p[xs + n - 1]:
        return n - 1
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if p[xs + mid] <= u:
            lo = mid
        else:
            hi = mid
    return lo


@njit(**_JIT)
def pwl(u, p, o):
    """Diode function generator: piecewise-linear through ``p[o+1 …]``, flat beyond the ends."""
    n = int(p[o])
    xs = o + 1
    ys = o + 1 + n
    lo = segment(u, p, xs, n)
    if lo < 0:
        return p[ys]
    if lo >= n - 1:
        return p[ys + n - 1]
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
def delay_write2(m, p, o, k, u, du):
    """Store a Hermite delay's input and its derivative sampled at step ``k``."""
    buflen = int(p[o + 2])
    base = int(p[o + 3])
    m[base + k % buflen] = u
    m[base + buflen + k % buflen] = du


@njit(**_JIT)
def delay_place(p, o, t):
    """Where ``t − T`` falls among a delay's step samples: (pos, the step number of t − T as a
    float — below -1e-9 before the delay has started; kav, the last sample stored at t; i0,
    the sample at or before t − T, at least 0).  Shared by both interpolations."""
    r = t / p[o + 4]
    pos = r - p[o]
    kav = int(math.ceil(r - 1e-6)) - 1
    i0 = int(math.floor(pos + 1e-9))
    if i0 < 0:
        i0 = 0
    return pos, kav, i0


@njit(**_JIT)
def delay_hermite(m, p, o, t):
    """A delay of an integrator's output at problem time ``t``: cubic Hermite interpolation
    between the two step samples around ``t − T`` with the integrator's derivatives stored
    beside them.  Interpolation error O(h⁴); a jump in a derivative of the input on a step
    boundary stays outside the interval (so a delay that is a whole number of steps keeps
    the fourth order through the discontinuities a delay equation propagates)."""
    pos, kav, i0 = delay_place(p, o, t)
    if pos < -1e-9:
        return p[o + 1]
    h = p[o + 4]
    buflen = int(p[o + 2])
    base = int(p[o + 3])
    if i0 >= kav:
        i0 = kav - 1
    if i0 < 0:
        return m[base]
    s = pos - i0
    a = base + i0 % buflen
    b = base + (i0 + 1) % buflen
    q = 1.0 - s
    return ((((1.0 + 2.0 * s) * (q * q)) * m[a] + ((s * (q * q)) * h) * m[a + buflen])
            + ((s * s) * (3.0 - 2.0 * s)) * m[b]) + (((s * s) * (s - 1.0)) * h) * m[b + buflen]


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


# --------------------------------------------------------------------------- functions of t
@njit(**_JIT)
def fsign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@njit(**_JIT)
def ipow(x, n):
    """``x**n`` for a small integer ``n`` as the product ((x·x)·x)…"""
    if n == 0:
        return 1.0
    r = x
    for _ in range(n - 1):
        r = r * x
    return r


@njit(**_JIT)
def fstep(t, t0):
    return 1.0 if t >= t0 else 0.0


@njit(**_JIT)
def framp(t, t0):
    return t - t0 if t >= t0 else 0.0


@njit(**_JIT)
def fpulse3(t, start, width):
    u = t - start
    return 1.0 if (u >= 0.0 and u < width) else 0.0


@njit(**_JIT)
def fpulse(t, start, width, period):
    u = t - start
    n = math.floor(u / period)
    r = u - n * period
    return 1.0 if (u >= 0.0 and r < width) else 0.0


@njit(**_JIT)
def fpulses(t, start, width, period):
    """The alternating pulse train: +1, −1, +1 … for ``width`` every ``period`` from ``start``."""
    u = t - start
    n = math.floor(u / period)
    r = u - n * period
    if u >= 0.0 and r < width:
        return 1.0 if n - 2.0 * math.floor(n / 2.0) == 0.0 else -1.0
    return 0.0


@njit(**_JIT)
def ftable(u, p, o):
    """A function source's table at ``u``: ``p[o]`` mode (0 linear, 1 cubic Hermite), ``p[o+1]``
    points, then times, values, slopes; constant beyond the ends."""
    n = int(p[o + 1])
    xs = o + 2
    ys = xs + n
    ds = ys + n
    lo = segment(u, p, xs, n)
    if lo < 0:
        return p[ys]
    if lo >= n - 1:
        return p[ys + n - 1]
    x0 = p[xs + lo]
    hs = p[xs + lo + 1] - x0
    s = (u - x0) / hs
    y0 = p[ys + lo]
    y1 = p[ys + lo + 1]
    if p[o] < 0.5:
        return y0 + s * (y1 - y0)
    q = 1.0 - s
    return ((((1.0 + 2.0 * s) * (q * q)) * y0 + ((s * (q * q)) * hs) * p[ds + lo])
            + ((s * s) * (3.0 - 2.0 * s)) * y1) + (((s * s) * (s - 1.0)) * hs) * p[ds + lo + 1]


# --------------------------------------------------------------------------- logic
@njit(**_JIT)
def logic_and(a, b):
    return 1.0 if (a > 0.5 and b > 0.5) else 0.0


@njit(**_JIT)
def logic_or(a, b):
    return 1.0 if (a > 0.5 or b > 0.5) else 0.0


@njit(**_JIT)
def logic_not(u):
    return 0.0 if u > 0.5 else 1.0


@njit(**_JIT)
def flipflop_next(s, r, st):
    """Set/reset flip-flop: reset wins when both are 1."""
    if r > 0.5:
        return 0.0
    if s > 0.5:
        return 1.0
    return st


@njit(**_JIT)
def edge_sample(m, mo, u, t):
    """Sample a logic input for edge detection at time ``t``: ``m[mo]`` is the value at the
    previous sample time, ``m[mo+1]`` the value now, ``m[mo+2]`` the time of the last sample
    (sampling again at the same time changes nothing: idempotent)."""
    if t > m[mo + 2]:
        m[mo] = m[mo + 1]
        m[mo + 2] = t
    m[mo + 1] = u


@njit(**_JIT)
def edge_out(m, mo, u, t, rising):
    edge_sample(m, mo, u, t)
    if rising > 0.5:
        out = 1.0 if (u > 0.5 and m[mo] <= 0.5) else 0.0
    else:
        out = 1.0 if (u <= 0.5 and m[mo] > 0.5) else 0.0
    m[mo + 3] = out
    return out


@njit(**_JIT)
def mono_out(m, mo, u, t, width):
    """Monostable: 1 for ``width`` from the last rising edge (retriggerable)."""
    edge_sample(m, mo, u, t)
    if u > 0.5 and m[mo] <= 0.5:
        m[mo + 3] = t
    out = 1.0 if t - m[mo + 3] < width else 0.0
    m[mo + 4] = out
    return out


@njit(**_JIT)
def load_fire(m, mo, u, t):
    """1.0 when an integrator's ``load`` rises at ``t`` and it has not loaded at ``t`` yet."""
    edge_sample(m, mo, u, t)
    if u > 0.5 and m[mo] <= 0.5 and m[mo + 3] != t:
        m[mo + 3] = t
        return 1.0
    return 0.0


# --------------------------------------------------------------------------- delay
@njit(**_JIT)
def delay_at(m, p, o, t):
    """A delay's output at problem time ``t`` (any stage time): its input ``T`` ago by
    4-point Lagrange (cubic) interpolation of the samples at the step starts, the stencil
    kept inside the samples stored so far and after the delay's start (one-sided there).
    Interpolation error O(h⁴); before ``T`` has elapsed, ``initial``."""
    pos, kav, i0 = delay_place(p, o, t)
    if pos < -1e-9:
        return p[o + 1]
    buflen = int(p[o + 2])
    base = int(p[o + 3])
    lo = i0 - 1
    if lo > kav - 3:
        lo = kav - 3
    if lo < 0:
        lo = 0
    npt = kav - lo + 1
    if npt > 4:
        npt = 4
    if npt <= 1:
        return m[base + lo % buflen]
    x = pos - lo
    y = 0.0
    for j in range(npt):
        w = 1.0
        for q in range(npt):
            if q != j:
                w = (w * (x - q)) / (j - q)
        y = y + w * m[base + (lo + j) % buflen]
    return y


# --------------------------------------------------------------------------- event location
@njit(**_JIT)
def comparator_margin(e, st, hy):
    """How far a comparator in state ``st`` is past its switching point (> 0: it switches)."""
    if st < 0.0:
        return -1.0
    if st == 0.0:
        return e - hy
    return -(e + hy)


@njit(**_JIT)
def comparator_event(e, st, hy, force):
    """The comparator's state at a located switching instant: it switches there even when
    rounding leaves its input a hair short of the threshold (``force``)."""
    r = comparator_next(e, st, hy)
    if force and r == st and st >= 0.0:
        r = 1.0 - st
    return r


@njit(**_JIT)
def relay_margin(e, s, d, hy, levels):
    """How far a relay in state ``s`` is past its nearest switching point (> 0: it switches)."""
    if levels < 2.5:
        if s > 0.0:
            return -hy - e
        if s < 0.0:
            return e - hy
        return -1.0
    if s == 0.0:
        return max(e - d, -d - e)
    if s > 0.0:
        return max((d - hy) - e, -d - e)
    return max(e - d, e + (d - hy))


@njit(**_JIT)
def relay_event(e, s, d, hy, levels, force):
    r = relay_next(e, s, d, hy, levels)
    if force and r == s:
        if levels < 2.5:
            r = -s if s != 0.0 else r
        elif s == 0.0:
            r = 1.0 if e >= 0.0 else -1.0
        elif s > 0.0:
            r = 0.0 if d - hy > -d else -1.0
        else:
            r = 0.0 if -(d - hy) < d else 1.0
    return r


@njit(**_JIT)
def hermite_state(xa, da, xb, db, hh, th, out):
    """The step's dense output: cubic Hermite through (xa, da) at 0 and (xb, db) at ``hh``."""
    s = th / hh
    q = 1.0 - s
    h00 = (1.0 + 2.0 * s) * (q * q)
    h10 = (s * (q * q)) * hh
    h01 = (s * s) * (3.0 - 2.0 * s)
    h11 = ((s * s) * (s - 1.0)) * hh
    for i in range(xa.shape[0]):
        out[i] = ((h00 * xa[i] + h10 * da[i]) + h01 * xb[i]) + h11 * db[i]


@intrinsic
def _data(typingctx, arr):
    """The data pointer of a C-contiguous array."""
    if not isinstance(arr, types.Array) or arr.layout != "C":
        return None

    def codegen(context, builder, signature, args):
        return context.make_array(signature.args[0])(context, builder, args[0]).data
    return types.CPointer(arr.dtype)(arr), codegen


def borrowed(a):
    """In compiled code, a view of the C-contiguous array ``a`` that carries no reference count
    (no meminfo): passed to a function that is not inlined, it costs none of the two atomic
    operations per array argument that a counted array costs at every call.  Valid while
    ``a`` is alive: only within the call that holds ``a``, never stored or returned.  In
    Python, ``a`` itself."""
    return a


@overload(borrowed)
def _borrowed(a):
    if isinstance(a, types.Array) and a.layout == "C":
        return lambda a: carray(_data(a), a.shape)
    return lambda a: a
