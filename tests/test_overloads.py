"""Overload lamps: latched per amplifier with the first time and the peak; the tape's
policy decides whether the run goes on, holds or stops."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import console_for

RAMP = [{"id": "ref", "type": "reference", "value": 1.0},
        {"id": "k", "type": "pot", "setting": 0.3, "input": "ref"},
        {"id": "x", "type": "integrator", "ic": 0.0, "inputs": ["k"]},  # x = −0.3 t
        {"id": "y", "type": "inverter", "inputs": ["x"]}]              # y = +0.3 t


def test_overload_latched_with_first_time_and_peak():
    c = console_for(*RAMP, step=0.01, record=["x"])
    assert c.operate(500, final=True) == 0   # flag: the run goes on
    lamps = {o.id: o for o in c.overloads()}
    assert set(lamps) == {"x", "y"}
    # |0.3 t| > 1 first at the step start after t = 3.333 s
    k = np.round(lamps["x"].first_time / 0.01)
    assert 0.3 * (k - 1) * 0.01 <= 1.0 < 0.3 * k * 0.01
    assert lamps["x"].first_time == pytest.approx(3.34, abs=1e-9)
    assert lamps["x"].peak == pytest.approx(0.3 * 5.0, abs=1e-9)
    assert c.time == pytest.approx(5.0)


@pytest.mark.parametrize("policy,mode", [("stop", "HOLD"), ("hold", "HOLD")])
def test_overload_policies_end_the_interval(policy, mode):
    c = console_for(*RAMP, step=0.01, record=["x"], overload_policy=policy)
    assert c.operate(500, final=True) == 1
    assert c.mode == mode
    assert c.time == pytest.approx(3.34)
    assert "overload of 'x' at t = 3.34" in c.stop_reason
    assert c.trace().t[-1] == pytest.approx(3.34)


def test_threshold_is_settable():
    c = console_for(*RAMP, step=0.01, overload_threshold=0.5)
    c.operate(200)
    assert c.overloads()[0].first_time == pytest.approx(1.67)


def test_non_finite_stops_the_run():
    c = console_for({"id": "z", "type": "reference", "value": 0.0},
                    {"id": "one", "type": "reference", "value": 1.0},
                    {"id": "q", "type": "divider", "x": "one", "y": "z"}, step=0.1)
    assert c.operate(10) == 2
    assert c.overloads()[0].id == "q"
