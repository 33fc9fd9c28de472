"""The straight-line kernel's lazy overload lamps: an interval is first run latching only the
peaks and is run again, checked step by step, when a lamp lights or a value is not finite in
it.  The lamps (first time, peak), the stop point and the trace must be those of the kernels
that check every step: the patch's C without FMA and the table kernel."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import make_patch
from hybridsim.machine import AnalogConsole, c_emitter

no_cc = pytest.mark.skipif(c_emitter.find_compiler() is None, reason="no C compiler")

#: x' = x², x(0) = 0.5: x = 1/(2 − t) crosses 1 at t = 1 and is infinite at t = 2 (RK4 runs
#: on past it to inf, then NaN); y = −x is a second lamp at the same step.
BLOWUP = [{"id": "sq", "type": "multiplier", "x": "x", "y": "x"},
          {"id": "n", "type": "inverter", "inputs": ["sq"]},
          {"id": "x", "type": "integrator", "ic": 0.5, "inputs": ["n"]},
          {"id": "y", "type": "inverter", "inputs": ["x"]}]
#: x = −0.3 t: the lamp of x at t = 3.34 (h = 0.01), that of the inverter y at the same step.
RAMP = [{"id": "ref", "type": "reference", "value": 1.0},
        {"id": "k", "type": "pot", "setting": 0.3, "input": "ref"},
        {"id": "x", "type": "integrator", "ic": 0.0, "inputs": ["k"]},
        {"id": "y", "type": "inverter", "inputs": ["x"]}]


def _runs(components, step, n_int, spi, policy):
    patch = make_patch(*components)
    out = {}
    for kind in ("straight", "table"):
        c = AnalogConsole(patch, step=step, record=["x", "y"], overload_policy=policy, kernel=kind)
        st = c.run_schedule(n_int, spi)
        out[kind] = (st, c)
    return patch, out


def _same(a, b_status, b_values, b_t, b_ovl_t, b_peak, status):
    assert status == b_status
    np.testing.assert_array_equal(a.trace().values, b_values)
    np.testing.assert_array_equal(a.trace().t, b_t)
    np.testing.assert_array_equal(a.ovl_t, b_ovl_t)       # NaN == NaN here: lamps off alike
    np.testing.assert_array_equal(a.ovl_peak, b_peak)


@no_cc
def test_lamp_then_non_finite_mid_interval_match_the_checked_kernels():
    patch, runs = _runs(BLOWUP, 0.03, 10, 25, "flag")
    st, a = runs["straight"]
    assert st == 2                                    # the run ends at the non-finite value
    lamps = {o.id: o for o in a.overloads()}
    assert lamps["x"].first_time == pytest.approx(1.02)   # first step start with 1/(2 − t) > 1
    assert lamps["y"].first_time == lamps["x"].first_time
    assert not np.isfinite(lamps["x"].peak)
    assert 2.0 < a.time < 3.0                         # past the pole, not at an interval's end
    assert round(a.time / 0.03) % 25 != 0
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 10, 25)
    _same(a, r.status, r.values, r.t, r.ovl_t, r.ovl_peak, st)
    st_t, t = runs["table"]
    _same(a, st_t, t.trace().values, t.trace().t, t.ovl_t, t.ovl_peak, st)


@no_cc
@pytest.mark.parametrize("policy", ["flag", "stop"])
def test_lamp_mid_interval_stops_or_goes_on_like_the_checked_kernels(policy):
    patch, runs = _runs(RAMP, 0.01, 6, 100, policy)
    st, a = runs["straight"]
    assert st == (1 if policy == "stop" else 0)
    assert a.overloads()[0].first_time == pytest.approx(3.34)
    assert a.time == pytest.approx(3.34 if policy == "stop" else 6.0)
    assert a.peaks()["x"] == pytest.approx(0.3 * a.time, abs=1e-9)
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 6, 100)
    _same(a, r.status, r.values, r.t, r.ovl_t, r.ovl_peak, st)
    st_t, t = runs["table"]
    _same(a, st_t, t.trace().values, t.trace().t, t.ovl_t, t.ovl_peak, st)


#: u = −0.5 + 0.3 t crosses the dead band |u| < 0.05 over t ∈ (1.5, 1.83): there the dead
#: band's output is exactly 0 and the divider's 0/0 is NaN for a few dozen steps, finite (1)
#: before and after.  The divider feeds nothing, so no state goes non-finite: only the lamp
#: can see it.
TRANSIENT_NAN = [{"id": "ref", "type": "reference", "value": 1.0},
                 {"id": "k", "type": "pot", "setting": 0.3, "input": "ref"},
                 {"id": "x", "type": "integrator", "ic": 0.5, "inputs": ["k"]},
                 {"id": "y", "type": "inverter", "inputs": ["x"]},
                 {"id": "db", "type": "deadband", "width": 0.05, "input": "y"},
                 {"id": "q", "type": "divider", "x": "db", "y": "db"}]


@no_cc
def test_a_transient_non_finite_value_inside_an_interval_is_not_lost():
    patch, runs = _runs(TRANSIENT_NAN, 0.01, 4, 100, "flag")
    st, a = runs["straight"]
    assert st == 2                                    # the checked kernels stop at the NaN
    assert 1.5 <= a.time <= 1.52                      # the first step inside the dead band
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 4, 100)
    _same(a, r.status, r.values, r.t, r.ovl_t, r.ovl_peak, st)
    st_t, t = runs["table"]
    _same(a, st_t, t.trace().values, t.trace().t, t.ovl_t, t.ovl_peak, st)


@no_cc
def test_a_function_of_time_that_is_nan_at_one_step_stops_the_run_like_the_checked_kernels():
    """sin(t − 1.5)/(t − 1.5) is 0/0 at the step start t = 150 · 0.01 = 1.5 exactly (and only
    there), in the middle of the second interval; it feeds nothing."""
    comps = RAMP + [{"id": "f", "type": "function", "expr": "sin(t - 1.5) / (t - 1.5)"}]
    patch, runs = _runs(comps, 0.01, 4, 100, "flag")
    st, a = runs["straight"]
    assert st == 2
    assert a.time == 1.5
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 4, 100)
    _same(a, r.status, r.values, r.t, r.ovl_t, r.ovl_peak, st)
    st_t, t = runs["table"]
    _same(a, st_t, t.trace().values, t.trace().t, t.ovl_t, t.ovl_peak, st)


#: x' = −u·1 with the multiplying DAC u loaded at every interrupt (0.25 for two intervals,
#: 0.875 from t = 2: both exact at 16 bits): x = −0.25 t to −0.5 at t = 2, then
#: x = −0.5 − 0.875 (t − 2), past −1 between the step starts 2.57 and 2.58 (mid-interval) and
#: −2.25 at t = 4.  A relay on x (dead band 0.7) switches once, at t ≈ 2.23, in the interval
#: the lamp lights in (run again, checked, from its start: its switch must not count twice),
#: and drives a second integrator z through a pot.
STAIRSTEP_RAMP = [{"id": "ref", "type": "reference", "value": 1.0},
                  {"id": "u", "type": "dac", "input": "ref", "bits": 16},
                  {"id": "x", "type": "integrator", "ic": 0.0, "inputs": ["u"]},
                  {"id": "y", "type": "inverter", "inputs": ["x"]},
                  {"id": "rl", "type": "relay", "input": "y", "deadband": 0.7, "hysteresis": 0.1,
                   "magnitude": 0.5},
                  {"id": "kr", "type": "pot", "setting": 0.5, "input": "rl"},
                  {"id": "z", "type": "integrator", "ic": 0.0, "inputs": ["kr"]}]
DAC_ROWS = np.array([[0.25], [0.25], [0.875], [0.875]])


def _lamp_at_258(a) -> None:
    lamps = {o.id: o for o in a.overloads()}
    assert set(lamps) == {"x", "y"}
    assert lamps["x"].first_time == lamps["y"].first_time == pytest.approx(2.58)
    assert a.peaks()["x"] == pytest.approx(2.25, abs=1e-9)
    assert a.peaks()["y"] == a.peaks()["x"]
    assert a.relay_switches() == {"rl": 1}
    # the relay at +1 (output 0.5) from the step start 2.23 on, through the pot 0.5: z = −0.25 (t − 2.23)
    assert a.peaks()["z"] == pytest.approx(0.25 * (4.0 - 2.23), abs=0.01)


@no_cc
def test_lamp_after_a_dac_change_at_an_interrupt_matches_the_checked_kernels():
    patch = make_patch(*STAIRSTEP_RAMP)
    out = {}
    for kind in ("straight", "table"):
        c = AnalogConsole(patch, step=0.01, record=["x", "z"], overload_policy="flag", kernel=kind)
        out[kind] = (c.run_schedule(4, 100, ["u"], DAC_ROWS), c)
    st, a = out["straight"]
    assert st == 0
    _lamp_at_258(a)
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 4, 100, ["u"], DAC_ROWS)
    _same(a, r.status, r.values, r.t, r.ovl_t, r.ovl_peak, st)
    st_t, t = out["table"]
    _same(a, st_t, t.trace().values, t.trace().t, t.ovl_t, t.ovl_peak, st)


def test_lamp_after_a_pot_change_at_an_interrupt_matches_the_table_kernel():
    """The same run with the DAC replaced by a pot set at the interrupt at t = 2 (between two
    calls): the lamp mid-interval, its peak, the relay's one switch, bit for bit as the table
    kernel."""
    comps = [dict(c, type="pot", setting=0.25) if c["id"] == "u" else c for c in STAIRSTEP_RAMP]
    for c in comps:
        c.pop("bits", None) if c["id"] == "u" else None
    patch = make_patch(*comps)
    runs = {}
    for kind in ("straight", "table"):
        c = AnalogConsole(patch, step=0.01, record=["x", "z"], overload_policy="flag", kernel=kind)
        assert c.run_schedule(4, 100, end_interval=2) == 0
        assert not c.overloads()
        assert c.set_pot("u", 0.875) == 0.875
        assert c.run_schedule(4, 100, first_interval=2) == 0
        runs[kind] = c
    a, t = runs["straight"], runs["table"]
    _lamp_at_258(a)
    _same(a, 0, t.trace().values, t.trace().t, t.ovl_t, t.ovl_peak, 0)
