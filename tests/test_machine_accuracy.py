"""Integration accuracy against analytic solutions, and convergence orders."""
from __future__ import annotations

import numpy as np
import pytest

from hybridsim.digital import DigitalConsole
from hybridsim.machine import AnalogConsole, load_patchboard
from hybridsim.tape import load_tape

from conftest import PATCHBOARDS, RUNTAPES


def _oscillator_error(method: str, h: float) -> float:
    patch = load_patchboard(PATCHBOARDS / "harmonic.yaml")
    c = AnalogConsole(patch, step=h, method=method, record=["x"], record_every=1)
    n = int(round(10.0 / h))
    assert c.operate(n, final=True) == 0
    tr = c.trace()
    return float(np.max(np.abs(tr["x"] - 0.5 * np.cos(tr.t))))


@pytest.mark.parametrize("method,order", [("rk4", 4), ("heun", 2), ("euler", 1)])
def test_convergence_order(method, order):
    h = {"rk4": 0.05, "heun": 0.01, "euler": 0.001}[method]
    e1 = _oscillator_error(method, h)
    e2 = _oscillator_error(method, h / 2)
    ratio = e1 / e2
    # halving the step divides the error by 2**order (16 for RK4, 2 for Euler)
    assert 2 ** order * 0.85 < ratio < 2 ** order * 1.15, (method, ratio)


def test_damped_oscillator_closed_form():
    tape = load_tape(RUNTAPES / "damped.yaml")
    result = DigitalConsole(tape).run()
    assert result.status == "completed"
    zeta, omega = 0.1, 1.0
    wd = omega * np.sqrt(1 - zeta ** 2)
    t = result.trace.t
    x0 = 0.8
    exact = x0 * np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))
    assert np.max(np.abs(result.trace["x"] - exact)) < 1e-7
    assert result.problem_time == pytest.approx(30.0)


def test_time_is_exact_multiple_of_step():
    tape = load_tape(RUNTAPES / "harmonic.yaml")
    tr = DigitalConsole(tape).run().trace
    k = np.round(tr.t / tape.run.step)
    assert np.array_equal(tr.t, k * tape.run.step)
    assert tr.t[-1] == pytest.approx(tape.run.length)


def test_time_scale_and_rate_compensate():
    """Integrator rate ×1000 at β = 1000 gives the problem-time solution of rate ×1 at β = 1."""
    from conftest import make_patch
    comps = [{"id": "v", "type": "integrator", "rate": r, "inputs": ["x"]} for r in (1,)]
    def osc(rate):
        return make_patch(
            {"id": "v", "type": "integrator", "rate": rate, "inputs": ["x"]},
            {"id": "x", "type": "integrator", "rate": rate, "ic": 0.5, "inputs": ["nv"]},
            {"id": "nv", "type": "inverter", "inputs": ["v"]})
    a = AnalogConsole(osc(1), step=0.01, time_scale=1.0, record=["x"])
    b = AnalogConsole(osc(1000), step=0.01, time_scale=1000.0, record=["x"])
    a.operate(500, final=True)
    b.operate(500, final=True)
    np.testing.assert_allclose(a.trace()["x"], b.trace()["x"], rtol=0, atol=1e-14)
    assert comps  # the patch list is used
