"""The fused loop's relay test: a relay calls relay_next only when its input leaves the band
in which it keeps its state (codegen.RELAY_BAND_SOURCE).  The band must be exactly that set,
boundaries, infinities and NaN included, and the kernels' traces stay bit for bit."""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import make_patch
from hybridsim.machine import AnalogConsole, c_emitter, codegen
from hybridsim.machine.support import relay_next


def _relay_band():
    ns = {"njit": lambda **kw: (lambda f: f), "_INNER": {}, "math": math}
    exec(codegen.RELAY_BAND_SOURCE, ns)
    return ns["relay_band"]


@pytest.mark.parametrize("levels", [2.0, 3.0])
@pytest.mark.parametrize("d,hy", [(0.5, 0.1), (0.2, 0.3), (0.0, 0.0), (0.3, 0.0), (0.0, 0.2)])
def test_band_is_exactly_where_relay_next_keeps_the_state(levels, d, hy):
    band = _relay_band()
    edges = [d, -d, hy, -hy, d - hy, -(d - hy), 0.0]
    es = [math.inf, -math.inf, math.nan, 1.0, -1.0, 0.7, -0.7]
    for x in edges:          # each edge, and the doubles on either side of it
        es += [x, np.nextafter(x, math.inf), np.nextafter(x, -math.inf)]
    for s in (-1.0, 0.0, 1.0):
        lo, hi = band(s, d, hy, levels)
        for e in es:
            keeps = relay_next.py_func(float(e), s, d, hy, levels) == s
            inside = lo <= e <= hi
            assert inside <= keeps, (s, e, lo, hi)            # inside: it stays
            assert keeps <= (inside or e != e), (s, e, lo, hi)  # it stays only inside (or NaN)
    assert band(0.5, d, hy, levels) == (math.inf, -math.inf)  # a state it never holds: empty


#: x = cos t drives a three-level relay (d 0.5, h 0.1: five switches a period) and a
#: two-level one (h 0.3: on at once, then −1 at arccos(−0.3) and +1 at 2π − arccos(0.3)),
#: each through a pot into an integrator (a lamp each); the pot after the three-level relay
#: is a DAC row each interval.
RELAYS = [{"id": "v", "type": "integrator", "inputs": ["x"]},
          {"id": "x", "type": "integrator", "ic": 1.0, "inputs": ["nv"]},
          {"id": "nv", "type": "inverter", "inputs": ["v"]},
          {"id": "r3", "type": "relay", "input": "x", "deadband": 0.5, "hysteresis": 0.1,
           "magnitude": 0.8},
          {"id": "r2", "type": "relay", "input": "x", "levels": 2, "hysteresis": 0.3},
          {"id": "u", "type": "dac", "input": "r3", "bits": 16},
          {"id": "k2", "type": "pot", "setting": 0.5, "input": "r2"},
          {"id": "z3", "type": "integrator", "inputs": ["u"]},
          {"id": "z2", "type": "integrator", "inputs": ["k2"]}]


@pytest.mark.skipif(c_emitter.find_compiler() is None, reason="no C compiler")
def test_two_and_three_level_relays_equal_the_table_kernel_and_the_c():
    patch = make_patch(*RELAYS)
    n_int, spi = 8, 1000                                   # h = 1 ms, 8 s: a period and a third
    rows = np.where(np.arange(n_int) % 2 == 0, 1.0, 0.5)[:, None]
    runs = {}
    for kind in ("straight", "table"):
        c = AnalogConsole(patch, step=0.001, record=["x", "r3", "r2", "z3", "z2"], kernel=kind)
        assert c.run_schedule(n_int, spi, ["u"], rows) == 0
        runs[kind] = c
    a, t = runs["straight"], runs["table"]
    sw = a.relay_switches()
    # r3 over 8 s of cos t: on (t = 0), +→0 (x < 0.4), 0→− (x < −0.5), −→0 (x > −0.4, ≈ 4.30 s),
    # 0→+ (x > 0.5, ≈ 5.24 s), +→0 (≈ 7.44 s); r2: on, −1 at ≈ 1.88 s, +1 at ≈ 5.03 s
    assert sw == {"r3": 6, "r2": 3}
    assert sw == t.relay_switches()
    np.testing.assert_array_equal(a.trace().values, t.trace().values)
    np.testing.assert_array_equal(a.ovl_peak, t.ovl_peak)
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, n_int, spi, ["u"], rows)
    np.testing.assert_array_equal(a.trace().values, r.values)
    tr = a.trace()
    t_neg = tr.t[np.argmax(tr["r2"] < 0)]
    assert t_neg == pytest.approx(np.arccos(-0.3), abs=2e-3)
