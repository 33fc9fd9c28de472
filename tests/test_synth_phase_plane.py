"""Phase-plane switching design (seed 000 §4.2, §6.2): minimum time, limit cycle, fuel."""
import numpy as np
import pytest

from hybridsim.errors import SynthesisError
from hybridsim.synth import phase_plane as pp


@pytest.mark.parametrize("theta0,U", [(1.0, 1.0), (-0.5, 2.0)])
def test_time_optimal_reaches_origin_in_analytic_minimum_time(theta0, U):
    T = 2 * np.sqrt(abs(theta0) / U)
    assert pp.minimum_time(theta0, 0.0, U) == pytest.approx(T, rel=1e-15)
    design = pp.PhasePlaneDesign(levels=(U,))
    dt = 2e-4
    run = pp.simulate(design, theta0, 0.0, t_end=T + 0.5, dt=dt,
                      arrival_tolerance=(1e-3, 1e-3 * U))
    # rest within 1e-3 rad and 1e-3 U of the origin, within 1.5 ms of 2 sqrt(|theta0|/U)
    assert run.arrival_time == pytest.approx(T, abs=1.5e-3)
    # one switch, at half time (bang-bang)
    first_switch = np.flatnonzero(np.diff(run.u) != 0)[0] + 1
    assert run.t[first_switch] == pytest.approx(T / 2, abs=2 * dt)
    assert run.impulse >= U * T - 2 * U * dt


def test_minimum_time_general_state_against_simulation():
    a, e1, e2 = 0.5, 0.3, 0.4                        # moving away: brake, then bang-bang
    T = pp.minimum_time(e1, e2, a)
    assert T == pytest.approx(e2 / a + 2 * np.sqrt(e1 / a + e2 ** 2 / (2 * a * a)))
    run = pp.simulate(pp.PhasePlaneDesign(levels=(a,)), e1, e2, t_end=T + 0.5, dt=2e-4,
                      arrival_tolerance=(2e-4, 2e-4))
    assert run.arrival_time == pytest.approx(T, abs=2e-3)


def test_switching_curve_is_the_parabola_and_level_segments():
    a = 0.01
    d = pp.PhasePlaneDesign(levels=(a,))
    e2 = np.linspace(-0.05, 0.05, 11)
    np.testing.assert_allclose(d.switching_curve(e2), -e2 * np.abs(e2) / (2 * a), atol=1e-15)
    two = pp.PhasePlaneDesign(levels=(a, 4 * a), rate_breaks=(0.02,))
    v = 0.05
    expected = 0.02 ** 2 / (2 * a) + (v ** 2 - 0.02 ** 2) / (2 * 4 * a)
    assert float(two.stopping_distance(v)) == pytest.approx(expected, rel=1e-14)
    assert two.level(0.01) == a and two.level(0.03) == 4 * a


def test_straight_line_slope_is_the_least_squares_fit():
    a, vmax = 0.005, 0.04
    K = pp.straight_line_slope(a, vmax)
    v = np.linspace(0, vmax, 2001)
    K_num = np.sum(v ** 3 / (2 * a)) / np.sum(v * v)
    assert K == pytest.approx(K_num, rel=1e-3)
    assert pp.linearisation_noise(0.01) == pytest.approx(0.01 ** 2 / 12)
    line = pp.PhasePlaneDesign(levels=(a,), switching="line", rate_max=vmax)
    assert line.line_slope == pytest.approx(K, rel=1e-15)
    assert float(line.switching_function(0.01, -0.02)) == pytest.approx(0.01 - K * 0.02)
    run = pp.simulate(pp.PhasePlaneDesign(levels=(a,), switching="line", rate_max=vmax,
                                          dead_band=0.0087, rate_dead_band=1e-4),
                      np.radians(10), t_end=60.0, dt=0.01)
    assert not run.limit_cycle and abs(run.final_error[0]) < 0.0087


def _seed_design(**kw):
    base = dict(levels=(0.005,), dead_band=0.0087, hysteresis=0.0017, rate_dead_band=1e-4,
                delay=0.14)
    base.update(kw)
    return pp.PhasePlaneDesign(**base)


def test_delay_gives_limit_cycle_compensation_removes_it_and_saves_fuel():
    e0 = np.radians(10)
    ideal = pp.simulate(_seed_design(delay=0.0), e0, t_end=90.0, dt=0.01)
    raw = pp.simulate(_seed_design(compensate=False), e0, t_end=90.0, dt=0.01)
    comp = pp.simulate(_seed_design(compensate=True), e0, t_end=90.0, dt=0.01)
    assert not ideal.limit_cycle and ideal.late_pulses == 0
    assert raw.limit_cycle and raw.late_pulses > 10
    assert not comp.limit_cycle and comp.late_pulses == 0
    assert comp.impulse < 0.5 * raw.impulse
    # the compensated loop is the ideal one, one delay later
    assert comp.impulse == pytest.approx(ideal.impulse, rel=1e-9)
    np.testing.assert_allclose(comp.e1[14:], ideal.e1[:-14], atol=1e-9)
    # and it ends at rest inside the dead band
    assert abs(comp.final_error[0]) < 0.0087 and abs(comp.final_error[1]) < 1e-4


def test_dead_band_saves_fuel_against_bang_bang():
    e0 = np.radians(10)
    bang = pp.simulate(pp.PhasePlaneDesign(levels=(0.005,), rate_dead_band=1e-4), e0,
                       t_end=30.0, dt=0.01)
    coast = pp.simulate(_seed_design(delay=0.0, dead_band=0.03, hysteresis=0.0), e0,
                        t_end=30.0, dt=0.01)
    assert coast.impulse < bang.impulse


def test_dfg_breakpoints_lie_on_the_curve():
    d = pp.PhasePlaneDesign(levels=(0.005,))
    dfg = pp.dfg_breakpoints(d, rate_max=0.05, error_max=0.3, segments=8)
    x, y = np.array(dfg["x_MU"]), np.array(dfg["y_MU"])
    np.testing.assert_allclose(y, x * 0.05 * np.abs(x * 0.05) / (2 * 0.005) / 0.3, atol=1e-15)
    h = 0.05 / 8
    assert dfg["max_error_MU"] == pytest.approx(h * h / (8 * 0.005) / 0.3, rel=1e-2)
    settings = pp.patch_settings(_seed_design(compensate=True), 0.2, 0.05)
    assert settings["relay"]["dead_band_MU"] == pytest.approx(0.0087 / 0.2)
    assert settings["delay_compensation"]["enabled"] is True


def test_design_is_checked():
    with pytest.raises(SynthesisError, match="hysteresis"):
        pp.PhasePlaneDesign(levels=(1.0,), dead_band=0.1, hysteresis=0.2)
    with pytest.raises(SynthesisError, match="increasing"):
        pp.PhasePlaneDesign(levels=(2.0, 1.0), rate_breaks=(0.1,))
    with pytest.raises(SynthesisError, match="rate_max"):
        pp.PhasePlaneDesign(levels=(1.0,), switching="line")
