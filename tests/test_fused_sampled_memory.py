"""The fused straight-line kernel's sampled memory: Lagrange delays are written out in the
loop (delays of one geometry sharing the first one's stencil, RK4's two half-step stages
reading once), their ring buffers kept apart from the fixed slots, and the edge-timed logic
(monostable, edge, integrator load) written out over literal slots, so that the fixed slots
are locals and the lazy overload lamps run on patches with delays and monostables (the rings
saved at an interval's start, restored when the interval is run again, checked).

Every trace, lamp (first time, peak) and stop point must be bit for bit those of the kernels
that share none of that code and check every step: the table kernel and the patch's C
without FMA."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_patch
from hybridsim.machine import AnalogConsole, c_emitter
from hybridsim.machine.codegen import straight_line_source
from hybridsim.machine.layout import Layout

no_cc = pytest.mark.skipif(c_emitter.find_compiler() is None, reason="no C compiler")

H = 0.01


def _delays_patch(t3: float = 0.07, lamp_gain: float = 10.0):
    """x = −0.3 t (a ramp), nx = −x; three Lagrange delays of nx (a and b: one geometry,
    c: ``t3``), a Hermite delay of x, an oscillator y/z driven through all four.  The lamp
    ``g = −lamp_gain·c`` (a pot and an input gain of 10) is reached only through the delay c:
    with the default settings |g| = 3 (t − 0.07) first exceeds 1 at t = 0.4033…, i.e. at the
    step start t = 0.41.  ``t3`` and ``lamp_gain`` are data: one kernel for every variant."""
    return make_patch(
        {"id": "r", "type": "reference", "value": 1.0},
        {"id": "k", "type": "pot", "setting": 0.3, "input": "r"},
        {"id": "x", "type": "integrator", "ic": 0.0, "inputs": ["k"]},
        {"id": "nx", "type": "inverter", "inputs": ["x"]},
        {"id": "a", "type": "delay", "input": "nx", "time": 0.05},
        {"id": "b", "type": "delay", "input": "ny", "time": 0.05, "initial": 0.2},
        {"id": "c", "type": "delay", "input": "nx", "time": t3},
        {"id": "dh", "type": "delay", "input": "x", "time": 0.03},
        {"id": "y", "type": "integrator", "ic": 0.1, "inputs": ["z", "a", "dh"]},
        {"id": "ny", "type": "inverter", "inputs": ["y"]},
        {"id": "kz", "type": "pot", "setting": 0.5, "input": "b"},
        {"id": "z", "type": "integrator", "ic": 0.0, "inputs": ["ny", "kz", "c"]},
        {"id": "kg", "type": "pot", "setting": lamp_gain / 10.0, "input": "c"},
        {"id": "g", "type": "inverter", "inputs": [{"from": "kg", "gain": 10}]})


def _checked_runs(patch, method, n_int, spi, policy="flag"):
    """(status, values, t, ovl_t, ovl_peak) of the table kernel and of the C twin (no FMA)."""
    rec = list(patch.order)
    out = {}
    c = AnalogConsole(patch, step=H, method=method, record=rec, overload_policy=policy, kernel="table")
    st = c.run_schedule(n_int, spi)
    out["table"] = (st, c.trace().values, c.trace().t, c.ovl_t, c.ovl_peak)
    if c_emitter.find_compiler():
        a = AnalogConsole(patch, step=H, method=method, record=rec, overload_policy=policy)
        r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, n_int, spi)
        out["c"] = (r.status, r.values, r.t, r.ovl_t, r.ovl_peak)
    return out


def _straight(patch, method, n_int, spi, policy="flag"):
    c = AnalogConsole(patch, step=H, method=method, record=list(patch.order),
                      overload_policy=policy, kernel="straight")
    st = c.run_schedule(n_int, spi)
    return st, c


def _same_as_checked(st, c, checked):
    for name, (st_r, values, t, ovl_t, peak) in checked.items():
        assert st == st_r, name
        np.testing.assert_array_equal(c.trace().values, values, err_msg=name)
        np.testing.assert_array_equal(c.trace().t, t, err_msg=name)
        np.testing.assert_array_equal(c.ovl_t, ovl_t, err_msg=name)     # NaN == NaN: lamps off alike
        np.testing.assert_array_equal(c.ovl_peak, peak, err_msg=name)


def test_the_fused_loop_writes_the_delays_out_and_runs_lazy_lamps():
    patch = _delays_patch()
    src = straight_line_source(patch, Layout(patch))
    run = src[src.index("def run_schedule("):]   # the fused loop
    assert "lazy = fast and True" in run           # the sampled memory in locals, rings saved
    assert "mring[:] = mb[" in run and "= mring" in run
    # the Lagrange delays' reads are written out (delay_at only where the stencil is short),
    # the Hermite delay's too (its helper only where the samples are not within a ring of k),
    # and its samples' stores
    sa = "s%d" % Layout(patch).signal["a"]
    assert f"{sa}q0 = " in run
    sh = "s%d" % Layout(patch).signal["dh"]
    assert run.count(f"{sh}g = {sh}p - {sh}i") >= 4 and f"mb[{sh}b + {sh}n + {sh}w] = " in run
    assert "delay_write2(" not in run


@pytest.mark.parametrize("method", ["euler", "heun", "rk4"])
def test_delays_of_one_and_of_two_geometries_bit_identical_to_the_checked_kernels(method):
    # no lamp lights (gain 1): the whole run takes the lazy path; 0.05 s, 0.05 s and 0.07 s
    # delays, so b follows a's stencil and c has its own; 20-step intervals are longer than
    # every ring, which wraps inside each interval
    patch = _delays_patch(lamp_gain=1.0)
    st, c = _straight(patch, method, 8, 20)
    assert st == 0 and not c.overloads()
    _same_as_checked(st, c, _checked_runs(patch, method, 8, 20))
    tr = c.trace()
    # the delays delay: a(t) = nx(t − 0.05) = 0.3 (t − 0.05) on the samples past its start
    # (nx is a ramp: the 4-point Lagrange interpolation is exact to rounding)
    t = tr.t
    past = t > 0.05 + 4 * H
    np.testing.assert_allclose(tr["a"][past], 0.3 * (t[past] - 0.05), rtol=0, atol=1e-12)
    np.testing.assert_allclose(tr["c"][t > 0.11], 0.3 * (t[t > 0.11] - 0.07), rtol=0, atol=1e-12)
    assert tr["b"][0] == 0.2                     # its initial value before 0.05 s


@pytest.mark.parametrize("t3", [0.05, 0.0735])
def test_the_third_delay_of_the_same_or_another_length_bit_identical(t3):
    # the same wiring with the third delay's length as data: equal to the first one's (it
    # shares the stencil) or not a whole number of steps (its own)
    patch = _delays_patch(t3=t3, lamp_gain=1.0)
    st, c = _straight(patch, "rk4", 6, 15)
    _same_as_checked(st, c, _checked_runs(patch, "rk4", 6, 15))


@pytest.mark.parametrize("policy", ["flag", "stop"])
def test_lamp_reached_through_a_delay_mid_interval_as_the_checked_kernels(policy):
    # intervals of 25 steps (the 0.07 s ring has 12 samples): the lamp of g, fed only by the
    # delay c, lights at t = 0.41, inside interval 1; the interval is run again from its start
    # with the rings as they were, and the lamp's time and peak are those of a checked run
    patch = _delays_patch()
    st, c = _straight(patch, "rk4", 4, 25, policy)
    lamps = {o.id: o for o in c.overloads()}
    assert set(lamps) == {"g"}
    assert lamps["g"].first_time == pytest.approx(0.41)
    assert st == (1 if policy == "stop" else 0)
    assert c.time == pytest.approx(0.41 if policy == "stop" else 1.0)
    assert c.peaks()["g"] == pytest.approx(3.0 * (c.time - 0.07), abs=1e-12)
    _same_as_checked(st, c, _checked_runs(patch, "rk4", 4, 25, policy))


#: nx = 0.3 t; the comparator fires at the first step start with 0.3 t > 0.2 (t = 0.67), the
#: monostable holds 1 for 0.3 s, y = −10 ∫ mo: |y| passes 1 about 0.1 s after the firing.
MONO = [{"id": "r", "type": "reference", "value": 1.0},
        {"id": "k", "type": "pot", "setting": 0.3, "input": "r"},
        {"id": "x", "type": "integrator", "ic": 0.0, "inputs": ["k"]},
        {"id": "nx", "type": "inverter", "inputs": ["x"]},
        {"id": "r2", "type": "reference", "value": -0.2},
        {"id": "cmp", "type": "comparator", "inputs": ["nx", "r2"]},
        {"id": "mo", "type": "monostable", "input": "cmp", "width": 0.3},
        {"id": "ed", "type": "edge", "input": "mo", "rising": 0},
        {"id": "y", "type": "integrator", "rate": 10, "ic": 0.0, "inputs": ["mo"], "load": "ed",
         "load_value": "r2"}]


@pytest.mark.parametrize("policy", ["flag", "stop"])
def test_lamp_after_a_monostable_fires_mid_interval_as_the_checked_kernels(policy):
    patch = make_patch(*MONO)
    src = straight_line_source(patch, Layout(patch))
    run = src[src.index("def run_schedule("):]   # the fused loop
    assert "lazy = fast and True" in run and "mono_out(" not in run and "load_fire(" not in run
    st, c = _straight(patch, "rk4", 6, 25, policy)
    lamps = {o.id: o for o in c.overloads()}
    assert set(lamps) == {"y"}
    assert 0.76 <= lamps["y"].first_time <= 0.79          # 0.1 s after the firing at 0.67
    tr = c.trace()
    assert tr["mo"].max() == 1.0
    if policy == "flag":
        # the pulse ends 0.3 s after the firing (to a step: 0.97 − 0.67 rounds below 0.3); its
        # falling edge loads y with r2 = -0.2
        on = tr.t[tr["mo"] > 0.5]
        assert on[0] == pytest.approx(0.67) and 0.96 - 1e-9 <= on[-1] <= 0.97 + 1e-9
        assert tr["y"][-1] == -0.2
    _same_as_checked(st, c, _checked_runs(patch, "rk4", 6, 25, policy))
