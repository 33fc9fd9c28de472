"""LQ optimal output feedback (seed 001): LQR match, monotone J, Armijo rule, weights, grid."""
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp

from hybridsim.errors import SynthesisError
from hybridsim.synth import output_feedback as of
from hybridsim.synth.inputs import load_output_feedback_problem
from hybridsim.synth.weight_grid import (ScoreRun, WeightElement, absolute_error_criterion,
                                         weight_grid)
from hybridsim.synth.weights import diagonal_weights, wang_surgenor_weights, weight_range

EXAMPLE = Path(__file__).resolve().parents[1] / "runtapes" / "synth" / "sling_load_outfb.yaml"

A3 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -2.0, -1.5]])
B3 = np.array([[0.0, 0.3], [0.0, 0.0], [1.0, 0.5]])


def test_state_feedback_equals_riccati_lqr():
    Q = np.diag([2.0, 0.5, 0.1])
    R = np.diag([0.3, 1.0])
    plant = of.OutputFeedbackPlant(A3, B3, np.eye(3), Q, R)
    res = of.optimise_output_feedback(plant, np.zeros((2, 3)), of.ArmijoSettings(eps=1e-8))
    P = scipy.linalg.solve_continuous_are(A3, B3, Q, R)
    K_lqr = np.linalg.solve(R, B3.T @ P)
    np.testing.assert_allclose(res.K_y, K_lqr, atol=2e-6)
    # and the LQR cost: trace of the Riccati P over n
    assert res.J == pytest.approx(np.trace(P) / 3, rel=1e-10)


def test_gradient_matches_finite_differences():
    plant = load_output_feedback_problem(EXAMPLE).plant
    K = np.array([[-0.3, -2.5, -3.0, 2.0]])
    ev = of.evaluate(plant, K)
    h = 1e-6
    fd = np.zeros_like(K)
    for j in range(K.shape[1]):
        Kp, Km = K.copy(), K.copy()
        Kp[0, j] += h
        Km[0, j] -= h
        fd[0, j] = (of.evaluate(plant, Kp).J - of.evaluate(plant, Km).J) / (2 * h)
    np.testing.assert_allclose(ev.gradient, fd, rtol=1e-5, atol=1e-6)


def test_real_output_feedback_decreases_J_monotonically_and_stops_by_eps():
    problem = load_output_feedback_problem(EXAMPLE)
    assert problem.plant.C.shape == (4, 6)                # theta_H, q_H are not fed back
    res = of.optimise_output_feedback(problem.plant, problem.K_y0, problem.settings)
    J = res.J_history()
    assert res.converged and res.reason.startswith("gradient norm below eps")
    assert res.gradient_norm < problem.settings.eps
    assert np.all(np.diff(J) < 0)
    assert J[-1] < 0.5 * J[0]
    # a local minimum: no small perturbation does better
    rng = np.random.default_rng(0)
    for _ in range(10):
        d = rng.normal(size=res.K_y.shape) * 1e-3
        assert of.evaluate(problem.plant, res.K_y + d).J >= res.J - 1e-9
    # output feedback cannot beat full state feedback
    P = scipy.linalg.solve_continuous_are(problem.plant.A, problem.plant.B,
                                          problem.plant.C.T @ problem.plant.Q_y @ problem.plant.C,
                                          problem.plant.R)
    assert res.J >= np.trace(P) / 6 - 1e-9


def test_armijo_step_adapts_as_specified():
    problem = load_output_feedback_problem(EXAMPLE)
    settings = of.ArmijoSettings(step=5.0, grow=2.0, shrink=0.25, eps=1e-3)
    res = of.optimise_output_feedback(problem.plant, problem.K_y0, settings)
    steps = res.history[1:]
    assert steps[0].step == 5.0
    assert any(not s.accepted for s in steps) and any(s.accepted for s in steps)
    for prev, nxt in zip(steps, steps[1:]):
        factor = 2.0 if prev.accepted else 0.25
        assert nxt.step == pytest.approx(prev.step * factor, rel=1e-15)
    # a rejected step keeps K (J unchanged), an accepted one meets Eq. 41
    J = [res.history[0].J]
    for s in steps:
        if not s.accepted:
            assert s.J == J[-1]
        else:
            assert s.J - J[-1] < 0
        J.append(s.J)


def test_unstabilising_start_gain_is_an_error_that_says_so():
    problem = load_output_feedback_problem(EXAMPLE)
    with pytest.raises(SynthesisError, match="does not stabilise"):
        of.optimise_output_feedback(problem.plant, np.zeros((1, 4)))
    with pytest.raises(SynthesisError, match="1x4"):
        of.optimise_output_feedback(problem.plant, np.zeros((4, 1)))


def test_armijo_settings_are_checked():
    with pytest.raises(SynthesisError, match="zeta"):
        of.ArmijoSettings(grow=0.9)
    with pytest.raises(SynthesisError, match="xi"):
        of.ArmijoSettings(shrink=1.0)


def test_wang_surgenor_weights():
    Q, R = wang_surgenor_weights(["x", "v", "phi"], {"x": 2.0, "phi": 0.1}, ["d"], {"d": 4.0},
                                 reference="x")
    np.testing.assert_allclose(np.diag(Q), [1.0, 0.0, 400.0])
    np.testing.assert_allclose(R, [[0.25]])
    np.testing.assert_allclose(diagonal_weights(["a"], {"a": 0.5}), [[4.0]])
    assert weight_range(1.0, (0.5, 2.0)) == pytest.approx((0.25, 4.0))
    with pytest.raises(SynthesisError, match="no maximum deflection"):
        wang_surgenor_weights(["x"], {"x": 1.0}, ["d"], {}, None)


def test_eq56_criterion_matches_an_independent_integration():
    problem = load_output_feedback_problem(EXAMPLE)
    A_cl = problem.plant.closed_loop(problem.K_y0)
    run = problem.grid_run
    exact = absolute_error_criterion(A_cl, ScoreRun(run.x0, run.C_z, run.t_end, 0.01, run.weights))
    sol = solve_ivp(lambda t, x: A_cl @ x,
                    (0, run.t_end), run.x0, rtol=1e-10, atol=1e-12, dense_output=True,
                    max_step=0.01)
    t = np.linspace(0, run.t_end, 40001)
    z = np.abs(run.C_z @ sol.sol(t)).T @ run.weights
    assert exact == pytest.approx(np.trapezoid(z, t), rel=1e-4)


def test_weight_grid_scores_and_best():
    problem = load_output_feedback_problem(EXAMPLE)
    axes = [WeightElement("q_theta_P", "Q_y", 2, (8.2, 131.3)),
            WeightElement("r_delta_b", "R", 0, (0.111,))]
    run = ScoreRun(problem.grid_run.x0, problem.grid_run.C_z, 40.0, 0.1, problem.grid_run.weights)
    grid = weight_grid(problem.plant, problem.K_y0, axes, run, of.ArmijoSettings(eps=1e-3))
    assert [p.weights for p in grid.points] == [{"q_theta_P": 8.2, "r_delta_b": 0.111},
                                               {"q_theta_P": 131.3, "r_delta_b": 0.111}]
    scores = [p.score for p in grid.points]
    assert grid.best.score == min(scores)
    for p in grid.points:
        assert p.result.converged
        assert p.score == pytest.approx(
            absolute_error_criterion(problem.plant.closed_loop(p.result.K_y), run), rel=1e-12)
    # heavier load-angle weight: less sway, so a lower Eq. 56 score in this run
    assert scores[1] < scores[0]


def test_newton_polish_reaches_the_riccati_gain_to_1e_9():
    """C = I: ||dJ/dK|| <= 1e-10·max(1, J) is reached, and K_y equals the scipy Riccati LQR gain
    to 1e-9 relative — steepest descent alone stalls near 1e-7 (J differences drown in rounding)."""
    Q = np.diag([2.0, 0.5, 0.1])
    R = np.diag([0.3, 1.0])
    plant = of.OutputFeedbackPlant(A3, B3, np.eye(3), Q, R)
    P = scipy.linalg.solve_continuous_are(A3, B3, Q, R)
    K_lqr = np.linalg.solve(R, B3.T @ P)
    J_lqr = np.trace(P) / 3
    eps = 1e-10 * max(1.0, J_lqr)
    res = of.optimise_output_feedback(plant, np.zeros((2, 3)), of.ArmijoSettings(eps=eps))
    assert res.converged and "Newton polish" in res.reason and res.newton_steps
    assert res.gradient_norm <= eps
    assert np.linalg.norm(res.K_y - K_lqr) / np.linalg.norm(K_lqr) < 1e-9
    assert res.J == pytest.approx(J_lqr, rel=1e-13)
    # without the polish the same bound is out of reach
    plain = of.optimise_output_feedback(plant, np.zeros((2, 3)), of.ArmijoSettings(eps=eps, polish=False,
                                                                                   max_iter=4000))
    assert not plain.converged and plain.gradient_norm > 10 * eps
    assert np.linalg.norm(plain.K_y - K_lqr) / np.linalg.norm(K_lqr) > 1e-8


def test_hessian_is_the_derivative_of_the_gradient():
    plant = load_output_feedback_problem(EXAMPLE).plant
    K = np.array([[-0.3, -2.5, -3.0, 2.0]])
    ev = of.evaluate(plant, K)
    H = of.hessian(plant, K, ev)
    h = 1e-6
    fd = np.zeros_like(H)
    for j in range(K.size):
        E = np.zeros_like(K)
        E.flat[j] = h
        fd[:, j] = ((of.evaluate(plant, K + E).gradient - of.evaluate(plant, K - E).gradient) / (2 * h)).ravel()
    np.testing.assert_allclose(H, fd, rtol=1e-6, atol=1e-8 * np.max(np.abs(H)))


def test_polish_on_real_output_feedback_meets_a_relative_1e_10_bound():
    problem = load_output_feedback_problem(EXAMPLE)
    loose = of.optimise_output_feedback(problem.plant, problem.K_y0,
                                        of.ArmijoSettings(eps=1e-4, max_iter=50000, polish=False))
    eps = 1e-10 * max(1.0, loose.J)
    tight = of.optimise_output_feedback(problem.plant, problem.K_y0,
                                        of.ArmijoSettings(eps=eps, max_iter=50000))
    assert tight.converged and tight.gradient_norm <= eps
    assert tight.J <= loose.J and tight.J == pytest.approx(loose.J, rel=1e-7)
    # a stationary point: central differences of J agree with the (tiny) analytic gradient
    h = 1e-5
    for j in range(tight.K_y.size):
        E = np.zeros_like(tight.K_y)
        E.flat[j] = h
        d = (of.evaluate(problem.plant, tight.K_y + E).J - of.evaluate(problem.plant, tight.K_y - E).J) / (2 * h)
        assert abs(d) < 1e-6
