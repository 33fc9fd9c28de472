"""Each component's behaviour on its own, in machine units."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import console_for


def ramp(rate_k: float = 1.0):
    """An integrator of −(k·ref): output −k·t (a ramp), for driving elements."""
    return [{"id": "ref", "type": "reference", "value": 1.0},
            {"id": "kr", "type": "pot", "setting": rate_k, "input": "ref"},
            {"id": "r", "type": "integrator", "inputs": ["kr"]},
            {"id": "up", "type": "inverter", "inputs": ["r"]}]  # up = +k·t


def test_summer_inverts_and_applies_gains():
    c = console_for({"id": "a", "type": "reference", "value": 0.3},
                    {"id": "b", "type": "reference", "value": -0.02},
                    {"id": "s", "type": "summer", "inputs": [{"from": "a", "gain": 1}, {"from": "b", "gain": 10}]},
                    {"id": "i", "type": "inverter", "inputs": ["s"]})
    out = c.evaluate()
    assert out["s"] == pytest.approx(-(0.3 + 10 * -0.02), abs=1e-15)
    assert out["i"] == pytest.approx(0.3 - 0.2, abs=1e-15)


def test_integrator_inverts_with_rate_and_time_scale():
    c = console_for({"id": "ref", "type": "reference", "value": 0.5},
                    {"id": "x", "type": "integrator", "ic": 0.1, "rate": 10, "inputs": [{"from": "ref", "gain": 10}]},
                    step=0.001, time_scale=100.0, record=["x"])
    c.operate(1000, final=True)
    # x = IC − (rate/β)·∫ 10·0.5 dt = 0.1 − 0.1·5·t
    assert c.read("x") == pytest.approx(0.1 - 0.1 * 5 * 1.0, abs=1e-12)


def test_pot_resolution_four_digits():
    c = console_for({"id": "ref", "type": "reference"}, {"id": "k", "type": "pot", "setting": 0.5, "input": "ref"})
    assert c.set_pot("k", 0.123456) == pytest.approx(0.1235)
    assert c.evaluate()["k"] == pytest.approx(0.1235, abs=1e-15)


def test_dac_bits_and_full_scale():
    c = console_for({"id": "d", "type": "dac", "bits": 8})
    assert c.set_dac("d", 0.3) == pytest.approx(round(0.3 * 128) / 128)
    assert c.set_dac("d", 1.7) == 1.0
    assert c.set_dac("d", -3.0) == -1.0
    assert c.evaluate()["d"] == -1.0


def test_multiplier_divider_sqrt_dfg():
    c = console_for({"id": "a", "type": "reference", "value": 0.6},
                    {"id": "b", "type": "reference", "value": -0.8},
                    {"id": "m", "type": "multiplier", "x": "a", "y": "b"},
                    {"id": "q", "type": "divider", "x": "b", "y": "a"},
                    {"id": "s", "type": "sqrt", "input": "a"},
                    {"id": "z", "type": "sqrt", "input": "b"},
                    {"id": "f", "type": "dfg", "input": "a", "x": [-1, 0, 0.5, 1], "y": [1, 0, 0.25, 1]},
                    {"id": "g", "type": "dfg", "input": "b", "x": [-0.5, 0.5], "y": [0.2, 0.7]})
    out = c.evaluate()
    assert out["m"] == pytest.approx(-0.48, abs=1e-15)
    assert out["q"] == pytest.approx(-0.8 / 0.6, abs=1e-15)
    assert out["s"] == pytest.approx(np.sqrt(0.6), abs=1e-15)
    assert out["z"] == 0.0
    assert out["f"] == pytest.approx(0.25 + (0.6 - 0.5) / 0.5 * 0.75, abs=1e-14)
    assert out["g"] == pytest.approx(0.2)  # flat below the first breakpoint


def test_limiter_and_deadband_on_a_ramp():
    c = console_for(*ramp(), {"id": "lim", "type": "limiter", "input": "up", "low": -0.2, "high": 0.3},
                    {"id": "db", "type": "deadband", "input": "up", "width": 0.25},
                    step=0.01, record=["up", "lim", "db"])
    c.operate(60, final=True)
    tr = c.trace()
    u = tr["up"]
    np.testing.assert_allclose(u, tr.t, atol=1e-12)
    np.testing.assert_allclose(tr["lim"], np.clip(u, -0.2, 0.3), atol=1e-15)
    np.testing.assert_allclose(tr["db"], np.where(u > 0.25, u - 0.25, 0.0), atol=1e-15)


def _sine_driver():
    return [{"id": "v", "type": "integrator", "inputs": ["x"]},
            {"id": "x", "type": "integrator", "ic": 1.0, "inputs": ["nv"]},
            {"id": "nv", "type": "inverter", "inputs": ["v"]}]  # x = cos t


def test_relay_three_level_deadband_and_hysteresis():
    d, hy = 0.5, 0.1
    c = console_for(*_sine_driver(), {"id": "rl", "type": "relay", "input": "x", "deadband": d,
                                      "hysteresis": hy, "magnitude": 0.8},
                    step=0.001, record=["x", "rl"])
    c.operate(int(2 * np.pi / 0.001), final=True)
    tr = c.trace()
    x, r = tr["x"], tr["rl"]
    # state sequence from the rule: on (+) while x ≥ d − h, off until x < −d, then (−) until x > −(d − h)
    expected = np.zeros_like(x)
    s = 0.0
    for i, e in enumerate(x):
        if s == 0:
            s = 1.0 if e > d else (-1.0 if e < -d else 0.0)
        elif s > 0:
            s = -1.0 if e < -d else (0.0 if e < d - hy else 1.0)
        else:
            s = 1.0 if e > d else (0.0 if e > -(d - hy) else -1.0)
        expected[i] = 0.8 * s
    np.testing.assert_array_equal(r, expected)
    # it switches off where cos t = d − h, not at d
    t_off = tr.t[np.argmax(r == 0.0)]
    assert t_off == pytest.approx(np.arccos(d - hy), abs=2e-3)
    # on at t = 0 (x = 1 > d), then +→0, 0→−, −→0, 0→+ over one period
    assert c.relay_switches()["rl"] == 5


def test_relay_two_level_hysteresis():
    c = console_for(*_sine_driver(), {"id": "rl", "type": "relay", "input": "x", "levels": 2, "hysteresis": 0.3},
                    step=0.001, record=["rl"])
    c.operate(int(2 * np.pi / 0.001), final=True)
    tr = c.trace()
    t_neg = tr.t[np.argmax(tr["rl"] < 0)]
    t_pos = tr.t[np.argmax((tr["rl"] > 0) & (tr.t > t_neg))]
    assert t_neg == pytest.approx(np.arccos(-0.3), abs=2e-3)
    assert t_pos == pytest.approx(2 * np.pi - np.arccos(0.3), abs=2e-3)


def test_comparator_drives_switch():
    c = console_for(*ramp(), {"id": "half", "type": "reference", "value": -0.5},
                    {"id": "cmp", "type": "comparator", "inputs": ["up", "half"]},
                    {"id": "a", "type": "reference", "value": 0.7}, {"id": "b", "type": "reference", "value": -0.1},
                    {"id": "sw", "type": "switch", "control": "cmp", "a": "a", "b": "b"},
                    step=0.01, record=["up", "cmp", "sw"])
    c.operate(100, final=True)
    tr = c.trace()
    on = tr["up"] - 0.5 > 0
    np.testing.assert_array_equal(tr["cmp"], on.astype(float))
    np.testing.assert_array_equal(tr["sw"], np.where(on, 0.7, -0.1))


def test_comparator_hysteresis():
    c = console_for(*_sine_driver(), {"id": "cmp", "type": "comparator", "inputs": ["x"], "hysteresis": 0.2},
                    step=0.001, record=["cmp"])
    c.operate(int(2 * np.pi / 0.001), final=True)
    tr = c.trace()
    t_off = tr.t[np.argmax(tr["cmp"] == 0)]
    assert t_off == pytest.approx(np.arccos(-0.2), abs=2e-3)


def test_track_and_hold():
    c = console_for(*ramp(), {"id": "half", "type": "reference", "value": -0.4},
                    {"id": "neg", "type": "summer", "inputs": ["up", "half"]},  # 0.4 − t
                    {"id": "trk", "type": "comparator", "inputs": ["neg"]},     # 1 while t < 0.4
                    {"id": "th", "type": "track_hold", "input": "up", "control": "trk"},
                    step=0.01, record=["up", "trk", "th"])
    c.operate(100, final=True)
    tr = c.trace()
    tracking = tr["trk"] > 0.5
    # neg = −(t − 0.4) > 0 while t < 0.4: tracks, then holds the last tracked sample
    assert tracking[0] and not tracking[-1]
    np.testing.assert_allclose(tr["th"][tracking], tr["up"][tracking], atol=1e-15)
    last = tr["up"][tracking][-1]
    np.testing.assert_array_equal(tr["th"][~tracking], last)
    assert last == pytest.approx(0.4, abs=0.011)


def test_transport_delay_of_a_ramp():
    c = console_for(*ramp(), {"id": "dl", "type": "delay", "input": "up", "time": 0.14},
                    step=0.01, record=["up", "dl"])
    c.operate(100, final=True)
    tr = c.trace()
    expected = np.where(tr.t >= 0.14 - 1e-12, tr.t - 0.14, 0.0)
    np.testing.assert_allclose(tr["dl"], expected, atol=1e-12)


def test_fractional_delay_interpolates():
    c = console_for(*ramp(), {"id": "dl", "type": "delay", "input": "up", "time": 0.135},
                    step=0.01, record=["dl"])
    c.operate(100, final=True)
    tr = c.trace()
    late = tr.t > 0.2
    np.testing.assert_allclose(tr["dl"][late], tr.t[late] - 0.135, atol=1e-12)


def test_noise_is_seeded_and_split_invariant():
    comps = [{"id": "n", "type": "noise", "amplitude": 0.2, "interval": 0.01, "seed": 7}]
    a = console_for(*comps, step=0.01, record=["n"])
    a.operate(20000, final=True)
    b = console_for(*comps, step=0.01, record=["n"])
    for _ in range(8):
        b.operate(2500)
    b.operate(0, final=True)
    ya, yb = a.trace()["n"], b.trace()["n"]
    np.testing.assert_array_equal(ya, yb)
    assert abs(ya.mean()) < 0.2 * 4 / np.sqrt(len(ya))
    assert ya.std() == pytest.approx(0.2, rel=0.03)
    c = console_for({**comps[0], "seed": 8}, step=0.01, record=["n"])
    c.operate(100, final=True)
    assert not np.array_equal(c.trace()["n"], ya[:101])


def test_integrator_hold_port():
    c = console_for({"id": "ref", "type": "reference", "value": 0.5},
                    {"id": "b", "type": "reference", "value": 1.0},
                    {"id": "x", "type": "integrator", "inputs": ["ref"], "hold": "b"}, step=0.1)
    c.operate(10, final=True)
    assert c.read("x") == 0.0
