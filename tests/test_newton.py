"""The one Newton solver under both trims (one operating point; every point of a trajectory
at once): analytic roots, per-point independence, the line search, singular points named."""
from __future__ import annotations

import numpy as np
import pytest

from hybridsim.synth.newton import NewtonFailure, newton


def test_square_roots_at_many_points_at_once():
    a = np.array([2.0, 3.0, 5.0, 1e4])
    run = newton(lambda z: z * z - a, np.ones((1, a.size)), max_iter=40, step_tolerance=1e-13)
    assert np.allclose(run.z[0], np.sqrt(a), rtol=4e-16, atol=0)
    # Newton converges quadratically: the residual history ends in a few steps from 1
    assert run.iterations <= 12


def test_a_point_solved_in_a_batch_equals_it_solved_alone():
    """Every point's equations depend on its own unknowns only: the batch is the points, bit for bit."""
    c = np.array([2.0, 3.0, 8.0])

    def residual(z, c=c):          # a circle of radius sqrt(c) and a line: two coupled equations
        x, y = z
        return np.array([x * x + y * y - c, x - y - 0.1])
    batch = newton(residual, np.ones((2, 3)), max_iter=30, step_tolerance=1e-13)
    for i in range(3):
        one = newton(lambda z, ci=c[i]: residual(z, ci), np.ones((2, 1)), max_iter=30, step_tolerance=1e-13)
        assert np.array_equal(one.z[:, 0], batch.z[:, i])
        assert one.iterations <= batch.iterations
    y = (-0.1 + np.sqrt(0.01 - 2 * (0.01 - c))) / 2          # the root with x, y > 0
    assert np.allclose(batch.z[1], y, rtol=1e-15) and np.allclose(batch.z[0], y + 0.1, rtol=1e-15)


def test_the_line_search_saves_newton_on_arctan():
    """Newton on arctan(z) = 0 diverges from |z0| > 1.39; halving the step until the residual
    falls converges (to 0, within the tolerance)."""
    plain = newton(np.arctan, np.array([[2.0]]), max_iter=4)
    assert abs(plain.z[0, 0]) > 200 and plain.history == sorted(plain.history)     # away, and worse
    damped = newton(np.arctan, np.array([[2.0]]), max_iter=50, tolerance=1e-12, line_search=True)
    assert abs(damped.z[0, 0]) <= 1e-12 and damped.history[-1] <= 1e-12
    assert all(b < a for a, b in zip(damped.history, damped.history[1:]))


def test_a_singular_point_is_named():
    a = np.array([1.0, 2.0, 3.0])

    def residual(z):               # the second point's unknown y does not enter its equations
        x, y = z
        return np.array([x - a, np.where(np.arange(3) == 1, x - 2.0, y - a)])
    with pytest.raises(NewtonFailure) as e:
        newton(residual, np.zeros((2, 3)), max_iter=5)
    assert list(e.value.points) == [1]
    assert np.allclose(e.value.jacobian[1][:, 1], 0.0)
    with pytest.raises(NewtonFailure, match="not finite"), np.errstate(invalid="ignore"):
        newton(lambda z: np.log(z), -np.ones((1, 2)), max_iter=5)
