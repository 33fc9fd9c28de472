"""The fused straight-line loop on patches with located elements (``locate: true``
comparators and relays): the trial step, the margins at its end and start, the Illinois
search along the Hermite dense output and the event at the switching instant are written out
in ``run_schedule`` over scalar locals.

Every trace, lamp (first time, peak) and switch count must be bit for bit those of the
kernels that share none of that code — the table kernel and the patch's C without FMA (the
generic located loop's twin) — for every method, and the located instants those of the
closed form."""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import PATCHBOARDS, make_patch
from hybridsim.machine import AnalogConsole, c_emitter
from hybridsim.machine.codegen import straight_line_source
from hybridsim.machine.layout import Layout
from hybridsim.yamlio import load_yaml

H = 0.01
METHODS = ["euler", "heun", "rk4"]


def _ball():
    """The bouncing ball of the example patchboard: a located comparator loads the velocity
    integrator with −e·v at each impact (an integrator mode change inside the event)."""
    return make_patch(*[dict(c) for c in load_yaml(PATCHBOARDS / "bouncing_ball_logic.yaml",
                                                   "patchboard")["components"]])


def _jets():
    """Two located elements: x'' = M·relay(−x), a three-level relay (dead band d = 0.1,
    hysteresis 0.05, M = 0.5) from x = 0.3 at rest, and a comparator on v = −x' (hysteresis
    0.02) whose logic output is integrated into z; g = −3·z lights a lamp mid-interval.

    Closed form: the relay is −1 from the start, so v = 0.5 t and x = 0.3 − 0.25 t²; the
    comparator switches to 1 when v = 0.02, at t = 0.04 (z = −(t − 0.04) after); the relay
    switches to 0 when x = 0.05, at t = 1.0 (v = 0.5 then, held in the dead band), and to +1
    when x = −0.1, at t = 1.3 (v = 0.5 − 0.5 (t − 1.3) after); |g| > 1 first at the step start
    t = 0.38 (|z| > 1/3 from t = 0.3733…)."""
    return make_patch(
        {"id": "x", "type": "integrator", "ic": 0.3, "inputs": ["v"]},
        {"id": "v", "type": "integrator", "ic": 0.0, "inputs": ["s"]},
        {"id": "nx", "type": "inverter", "inputs": ["x"]},
        {"id": "s", "type": "relay", "input": "nx", "levels": 3, "deadband": 0.1, "hysteresis": 0.05,
         "magnitude": 0.5, "locate": True},
        {"id": "c", "type": "comparator", "inputs": ["v"], "hysteresis": 0.02, "locate": True},
        {"id": "z", "type": "integrator", "ic": 0.0, "inputs": ["c"]},
        {"id": "kz", "type": "pot", "setting": 0.3, "input": "z"},
        {"id": "g", "type": "inverter", "inputs": [{"from": "kz", "gain": 10}]})


def _runs(patch, method, n_int, spi, step=H):
    """Console (straight kernel) and the checked runs: (status, values, t, ovl_t, ovl_peak,
    the m array) of the table kernel and of the C twin without FMA."""
    rec = list(patch.order)
    c = AnalogConsole(patch, step=step, method=method, record=rec, kernel="straight")
    st = c.run_schedule(n_int, spi)
    checked = {}
    t = AnalogConsole(patch, step=step, method=method, record=rec, kernel="table")
    st_t = t.run_schedule(n_int, spi)
    checked["table"] = (st_t, t.trace().values, t.trace().t, t.ovl_t, t.ovl_peak, t.m)
    if c_emitter.find_compiler():
        a = AnalogConsole(patch, step=step, method=method, record=rec)
        r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, n_int, spi)
        checked["c"] = (r.status, r.values, r.t, r.ovl_t, r.ovl_peak, r.m)
    for name, (st_r, values, tt, ovl_t, peak, m) in checked.items():
        assert st == st_r, name
        np.testing.assert_array_equal(c.trace().values, values, err_msg=name)
        np.testing.assert_array_equal(c.trace().t, tt, err_msg=name)
        np.testing.assert_array_equal(c.ovl_t, ovl_t, err_msg=name)     # NaN == NaN: lamps off alike
        np.testing.assert_array_equal(c.ovl_peak, peak, err_msg=name)
        np.testing.assert_array_equal(c.m, m, err_msg=name)             # switch counts, states
    return c


def test_a_located_patch_runs_the_fused_loop():
    for patch in (_ball(), _jets()):
        src = straight_line_source(patch, Layout(patch))
        run = src[src.index("def run_schedule("):]
        assert "lo_c = lo_b - lo_fb * (lo_b - lo_a) / (lo_fb - lo_fa)" in run   # the search, inline
        assert "run_steps(" not in run and "probe(" not in run and "_advance(" not in run
        assert "lazy = fast and True" in run          # the comparator/relay memory in locals


@pytest.mark.parametrize("method", METHODS)
def test_two_located_elements_bit_identical_and_at_the_closed_form_instants(method):
    c = _runs(_jets(), method, 6, 50)
    tr = c.trace()
    lamps = {o.id: o for o in c.overloads()}
    assert lamps["g"].first_time == pytest.approx(0.38)   # lit inside interval 0: run again, checked
    assert c.relay_switches()["s"] >= 2
    if method == "euler":
        return
    # Heun and RK4 integrate these piecewise quadratics exactly: what is left is where the
    # switchings were located
    at = {round(t, 6): j for j, t in enumerate(tr.t)}
    assert abs(tr["z"][at[0.5]] - (-0.46)) < 1e-9       # comparator at t = 0.04
    assert abs(tr["v"][at[1.2]] - 0.5) < 1e-9           # relay to 0 at t = 1.0
    assert abs(tr["v"][at[1.5]] - 0.4) < 1e-9           # relay to +1 at t = 1.3
    assert abs(tr["x"][at[1.2]] - (0.05 - 0.5 * 0.2)) < 1e-9


def _impacts_closed_form(n: int) -> np.ndarray:
    acc = 10 * 0.5 * 10 * 0.1635       # ym'' in MU/s² (rates, pots of the patch)
    t1 = math.sqrt(2 * 0.8333 / acc)
    return np.array([t1 * (1 + 2 * sum(0.8 ** i for i in range(1, k))) for k in range(1, n + 1)])


@pytest.mark.parametrize("method", METHODS)
def test_bouncing_ball_bit_identical_and_impacts_at_the_closed_form(method):
    c = _runs(_ball(), method, 25, 100, step=1e-3)
    if method == "euler":
        return
    tr = c.trace()
    acc_v = 1.635            # |vm'|, MU/s: in free flight s after an impact at velocity vb,
    got = []                 # vm = vb − a·s and ym/5 = vm·s + a·s²/2
    for j in np.nonzero(np.diff(tr["vm"]) > 0.05)[0][:4]:
        t, y, v = tr.t[j + 1], tr["ym"][j + 1], tr["vm"][j + 1]
        got.append(t - (-v + math.sqrt(v * v + 2 * acc_v * y / 5)) / acc_v)
    exact = _impacts_closed_form(4)
    assert len(got) == 4
    assert np.max(np.abs(np.array(got) - exact) / exact) <= 1e-8


def test_a_borrowed_view_is_the_array_itself_without_a_count():
    """The generic loops (chunked kernels, and the table kernel's located loop run above)
    pass support.borrowed views: they must alias the array (writes land in it)."""
    from numba import njit

    from hybridsim.machine.support import borrowed

    @njit
    def write_through(a):
        b = borrowed(a)
        b[1] = 5.0
        return b.shape[0]

    a = np.zeros(3)
    assert borrowed(a) is a                      # in Python: the array itself
    assert write_through(a) == 3 and a[1] == 5.0
