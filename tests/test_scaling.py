import numpy as np
import pytest

from hybridsim.tape.digital_sim import simulate
from hybridsim.errors import ScalingError
from hybridsim.tape.build import build_tape
from hybridsim.tape.problem import load_problem
from hybridsim.tape.scaling import nice_ceil, round_scale, scale_problem

from conftest_problems import PROBLEMS, write_osc


def test_pot_settings_follow_the_scaling_formula(tmp_path):
    # v' = -w2 x - c v with X = 1 m, V = 2 m/s, beta = 100.  Integrator v needs
    # w2·X·β/V = 150 > 100, so rate 1000; integrator x needs V·β/X = 200 -> rate 1000.
    sc = scale_problem(load_problem(write_osc(tmp_path, w2=3.0, c=0.4, vmax=2.0)))
    assert sc.rates["v"] == 1000 and sc.rates["x"] == 1000
    assert sc.settings["kx"].setting == pytest.approx(3.0 * 1.0 * 100 / (2.0 * 1000))
    assert sc.settings["kc"].setting == pytest.approx(0.4 * 2.0 * 100 / (2.0 * 1000))
    assert sc.settings["kv"].setting == pytest.approx(1.0 * 2.0 * 100 / (1.0 * 1000))
    assert not sc.faults


def test_too_large_coefficient_gives_gain_10_advice(tmp_path):
    # rates fixed by the patch (×1), beta = 1: pot for w2 = 5 would be 5 -> impossible
    with pytest.raises(ScalingError) as ei:
        build_tape(write_osc(tmp_path, w2=5.0, beta=1, rates="patch"), tmp_path / "t.yaml")
    sc = ei.value.scaling
    st = sc.settings["kx"]
    assert st.flag == ">1"
    assert "use gain 10 on input 1 of 'v'" in st.advice and "0.5000" in st.advice


def test_low_setting_is_flagged_poorly_scaled(tmp_path):
    sc = scale_problem(load_problem(write_osc(tmp_path, c=0.02)))
    assert sc.settings["kc"].flag == "low"


def test_sign_error_in_wiring_is_reported(tmp_path):
    bad = """\
patchboard: wrong sign
components:
  - {id: v, type: integrator, inputs: [kx, kc], represents: "v"}
  - {id: x, type: integrator, inputs: [kv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: negx, type: inverter, inputs: [x]}
  - {id: kx, type: pot, setting: 0.5, input: negx}
  - {id: kc, type: pot, setting: 0.5, input: v}
  - {id: kv, type: pot, setting: 0.5, input: negv}
"""
    sc = scale_problem(load_problem(write_osc(tmp_path, patch=bad)))
    assert sc.settings["kx"].flag == "sign"
    assert any("kx" in f for f in sc.faults)


def test_estimated_maxima_bound_the_digital_simulation():
    prob = load_problem(PROBLEMS / "vanderpol.yaml")
    ref = simulate(prob)
    sc = scale_problem(prob, reference=ref)
    peaks = ref.maxima()
    for s in ("x", "v"):
        assert prob.states[s].max is None
        assert peaks[s] <= sc.maxima[s]
        # margin 1.2, then up to the next 1, 2, 2.5, 5 × 10ⁿ (at most a factor 2 more)
        assert 1.2 * peaks[s] <= sc.maxima[s] <= 1.2 * peaks[s] * 2.0
        mantissa = sc.maxima[s] / 10 ** np.floor(np.log10(sc.maxima[s]))
        assert min(abs(mantissa - m) for m in (1, 2, 2.5, 5)) < 1e-12
    # the Van der Pol limit cycle: amplitude close to 2, peak velocity about 2.7
    assert 1.99 < peaks["x"] < 2.03 and 2.5 < peaks["v"] < 2.8


def test_digital_simulation_matches_the_analytic_damped_oscillator():
    prob = load_problem(PROBLEMS / "damped.yaml")
    ref = simulate(prob, 10.0)
    t = np.linspace(0, 10, 201)
    w, z = 2.0, 0.1
    wd = w * np.sqrt(1 - z * z)
    x = 0.8 * np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd * np.sin(wd * t))
    assert np.max(np.abs(ref.states_at(t)["x"] - x)) < 1e-8


def test_digital_simulation_handles_switching_with_events():
    # bouncing ball: free fall from 1 m hits the floor at t = sqrt(2/9.81)
    prob = load_problem(PROBLEMS / "bouncing_ball.yaml")
    ref = simulate(prob, 1.0)
    assert ref.events[0][0] == pytest.approx(np.sqrt(2 / 9.81), abs=1e-9)


def test_nice_ceil():
    assert nice_ceil(1.37) == 1.4 and nice_ceil(0.0123) == 0.013 and nice_ceil(96.0) == 96.0


def test_round_scale_is_a_programmers_round_number():
    assert [round_scale(x) for x in (1.37, 0.0123, 96.0, 2.5, 2.51, 1.0, 3.2, 0.0007)] == \
        [2.0, 0.02, 100.0, 2.5, 5.0, 1.0, 5.0, 0.001]


def test_time_scale_100_and_1000_give_the_same_problem_time_trajectory(tmp_path):
    from hybridsim.checks.dynamic_check import dynamic_check
    from hybridsim.tape.runtape import load_tape
    traces = {}
    for beta in (100, 250, 1000):
        res = build_tape(PROBLEMS / "harmonic.yaml", tmp_path / f"h{beta}.yaml", time_scale=beta)
        tape = load_tape(res.tape_path)
        assert tape.time_scale == beta
        rep = dynamic_check(tape)
        assert rep.passed
        traces[beta] = rep
    # x'' = -x, x(0) = 0.8: x = 0.8 cos t, v = -0.8 sin t (both scaled by 1)
    t = traces[100].t
    for beta, rep in traces.items():
        assert np.array_equal(rep.t, t)
        assert np.max(np.abs(rep.hybrid["x"] - 0.8 * np.cos(t))) < 1e-3
        assert np.max(np.abs(rep.hybrid["v"] + 0.8 * np.sin(t))) < 1e-3
    assert np.max(np.abs(traces[100].hybrid["x"] - traces[1000].hybrid["x"])) < 1e-9
    assert np.max(np.abs(traces[100].hybrid["x"] - traces[250].hybrid["x"])) < 1e-3
