"""Gain-schedule synthesis (seed 000 §4.3): closed-loop roots equal the requested ones."""
from pathlib import Path

import numpy as np
import pytest
import yaml

from hybridsim.errors import SynthesisError
from hybridsim.synth import gain_schedule as gs
from hybridsim.synth.inputs import load_gain_problem

EXAMPLE = Path(__file__).resolve().parents[1] / "runtapes" / "synth" / "reentry_gains.yaml"

LONG = dict(Z_alpha=-0.3, Z_q=1.0, M_alpha=-2.0, M_q=-0.2)
LONG_EFF = dict(Z_delta=-0.05, M_delta=-3.0)
A0 = np.radians(30)
LAT = dict(Y_beta=-0.05, Y_p=np.sin(A0), Y_r=-np.cos(A0), Y_phi=0.01, L_beta=-4.0, L_p=-0.3,
           L_r=0.2, N_beta=0.8, N_p=-0.02, N_r=-0.1)
LAT_EFF = dict(Y_da=0.0, L_da=2.5, N_da=0.15, Y_dr=0.01, L_dr=0.4, N_dr=-0.9)
KNOWN_LAT = dict(K_beta_a=0.5, K_p_a=0.8, K_phi_a=0.6, K_beta_r=0.0, K_r_r=-1.2, K_phi_r=0.0)


def test_characteristic_polynomial_matches_numpy():
    M = np.random.default_rng(1).normal(size=(4, 4))
    np.testing.assert_allclose(gs.characteristic_polynomial(M), np.poly(M), atol=1e-12)


def test_longitudinal_recovers_known_gains():
    A, B = gs.longitudinal_matrices(LONG, LONG_EFF)
    K = np.array([[-0.7, -0.45]])
    _, c1, c0 = np.poly(A - B @ K)
    omega = float(np.sqrt(c0))
    zeta = float(c1 / (2 * omega))
    g = gs.synthesize_longitudinal(LONG, LONG_EFF, zeta, omega)
    assert g["K_alpha"] == pytest.approx(-0.7, abs=1e-10)
    assert g["K_q"] == pytest.approx(-0.45, abs=1e-10)


@pytest.mark.parametrize("zeta,omega", [(0.7, 2.0), (0.3, 0.8), (1.0, 3.0)])
def test_longitudinal_roots_to_1e6(zeta, omega):
    g = gs.synthesize_longitudinal(LONG, LONG_EFF, zeta, omega)
    A, B = gs.longitudinal_matrices(LONG, LONG_EFF)
    lam = np.linalg.eigvals(A - B @ np.array([[g["K_alpha"], g["K_q"]]]))
    assert gs.match_eigenvalues(lam, gs.short_period_roots(zeta, omega)) < 1e-6


def test_longitudinal_without_authority_is_an_error():
    with pytest.raises(SynthesisError, match="cannot be placed"):
        gs.synthesize_longitudinal(LONG, dict(Z_delta=0.0, M_delta=0.0), 0.7, 2.0)


def test_lateral_recovers_known_gains_among_real_roots():
    A, B = gs.lateral_matrices(LAT, LAT_EFF)
    lam = np.linalg.eigvals(A - B @ gs.lateral_gain_matrix(KNOWN_LAT))
    assert np.sum(np.abs(lam.imag) > 0) == 2          # Dutch roll pair + two real roots
    target = np.real(np.poly(lam))[1:]
    cands = gs.lateral_candidates(A, B, target, gs.DEFAULT_LATERAL_FIXED)
    assert len(cands) >= 2                              # more than one real root: the rule matters
    for c in cands:
        err = gs.match_eigenvalues(np.linalg.eigvals(A - B @ gs.lateral_gain_matrix(c.gains)), lam)
        assert err < 1e-6
        assert c.a2_residual < 1e-8
    chosen = gs.select_lateral(cands, previous=None)
    for name, value in KNOWN_LAT.items():
        assert chosen.gains[name] == pytest.approx(value, abs=1e-8)


def test_lateral_requested_characteristics():
    req = dict(zeta_dr=0.5, omega_dr=1.5, T_spiral=15.0, T_roll=0.5)
    g = gs.synthesize_lateral(LAT, LAT_EFF, **req)
    A, B = gs.lateral_matrices(LAT, LAT_EFF)
    lam = np.linalg.eigvals(A - B @ gs.lateral_gain_matrix(g))
    expected = [complex(-0.75, 1.5 * np.sqrt(0.75)), complex(-0.75, -1.5 * np.sqrt(0.75)),
                -1 / 15.0, -2.0]
    assert gs.match_eigenvalues(lam, np.array(expected)) < 1e-6
    assert g["K_beta_r"] == 0.0 and g["K_phi_r"] == 0.0


def test_lateral_side_conditions_on_the_roll_effector():
    fixed = {"K_beta_a": 0.0, "K_phi_a": 0.1}
    g = gs.synthesize_lateral(LAT, LAT_EFF, 0.4, 1.2, 20.0, 0.7, fixed=fixed)
    A, B = gs.lateral_matrices(LAT, LAT_EFF)
    lam = np.linalg.eigvals(A - B @ gs.lateral_gain_matrix(g))
    assert gs.match_eigenvalues(lam, gs.lateral_requested_roots(0.4, 1.2, 20.0, 0.7)) < 1e-6
    assert g["K_phi_a"] == 0.1


def test_side_conditions_must_fix_two_gains_of_one_surface():
    with pytest.raises(SynthesisError, match="same effector"):
        gs.synthesize_lateral(LAT, LAT_EFF, 0.5, 1.5, 15.0, 0.5,
                              fixed={"K_beta_a": 0.0, "K_r_r": 0.0})


def test_selection_rule_least_residual_then_continuity():
    c = [gs.LateralCandidate({"K": 5.0}, 1e-3),      # spurious: misses the unused A2 equation
         gs.LateralCandidate({"K": 1.0}, 1e-14),
         gs.LateralCandidate({"K": 3.0}, 1e-14)]
    assert gs.select_lateral(c, None).gains["K"] == 1.0
    assert gs.select_lateral(c, {"K": 2.9}).gains["K"] == 3.0
    assert gs.select_lateral(c[:1], {"K": 2.9}).gains["K"] == 5.0
    with pytest.raises(SynthesisError, match="complex"):
        gs.select_lateral([], None)


def test_example_schedule_every_point_and_document(tmp_path):
    problem = load_gain_problem(EXAMPLE)
    sched = gs.synthesize_schedule(problem.time, problem.longitudinal, problem.lateral)
    assert sched.max_eigen_error < 1e-6
    cols = sched.columns
    lon, lat = problem.longitudinal, problem.lateral
    # independent check from the written columns at every table point
    for k in range(problem.time.size):
        for eset, suffix in (("aero", ""), ("aps", "_aps")):
            c = {n: v[k] for n, v in lon.coefficients.items()}
            e = {n: v[k] for n, v in lon.effectors[eset].items()}
            A, B = gs.longitudinal_matrices(c, e)
            K = np.array([[cols["K_alpha" + suffix][k], cols["K_q" + suffix][k]]])
            assert gs.match_eigenvalues(np.linalg.eigvals(A - B @ K),
                                        gs.short_period_roots(0.7, 1.5)) < 1e-6
            c = {n: v[k] for n, v in lat.coefficients.items()}
            e = {n: v[k] for n, v in lat.effectors[eset].items()}
            A, B = gs.lateral_matrices(c, e)
            K = gs.lateral_gain_matrix({g: cols[g + suffix][k] for g in gs.LATERAL_GAINS})
            assert gs.match_eigenvalues(np.linalg.eigvals(A - B @ K),
                                        gs.lateral_requested_roots(0.5, 1.2, 20.0, 0.6)) < 1e-6
    # continuity: no jumps between neighbouring points larger than the gains' range
    for name, col in cols.items():
        span = np.ptp(col)
        assert np.all(np.abs(np.diff(col)) <= 0.5 * span + 1e-12), name
    y, c = tmp_path / "g.yaml", tmp_path / "g.csv"
    gs.write_schedule(sched, y, c)
    doc = yaml.safe_load(y.read_text())
    assert doc["kind"] == "coefficient_tables" and doc["source"] == "synth gains"
    assert doc["time"] == [float(t) for t in problem.time]
    assert doc["columns"]["K_alpha"] == pytest.approx(list(cols["K_alpha"]), rel=1e-15)
    assert doc["requested"]["omega_sp"] == 1.5
    header = c.read_text().splitlines()[0].split(",")
    assert header[:3] == ["t", "K_alpha", "K_q"]
    assert len(c.read_text().splitlines()) == problem.time.size + 1
