"""python-control interop: a linear tape as a StateSpace (exact matrices), and the design
tools taking a StateSpace plant (Riccati LQR gain for C = I; requested roots placed)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

control = pytest.importorskip("control")

import hybridsim as hs  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def test_a_linear_tape_is_its_state_space_model():
    sys_ = hs.to_statespace(ROOT / "runtapes" / "damped.yaml", set={"kc": 0.3, "kx": 0.8})
    # states in patch order (v, x): v' = -(kx x + kc v), x' = v
    np.testing.assert_allclose(sys_.A, [[-0.3, -0.8], [1.0, 0.0]], atol=1e-9)
    assert isinstance(sys_, control.StateSpace)
    np.testing.assert_allclose(sorted(np.linalg.eigvals(sys_.A).real),
                               sorted(np.roots([1, 0.3, 0.8]).real), atol=1e-9)


def test_outfb_on_a_statespace_gives_the_lqr_gain_when_c_is_the_identity():
    A = np.array([[0.0, 1.0], [-2.0, -0.5]])
    B = np.array([[0.0], [1.0]])
    plant = control.ss(A, B, np.eye(2), np.zeros((2, 1)))
    Q, R = np.diag([1.0, 0.5]), np.array([[0.2]])
    res = hs.synth_outfb(plant, Q, R, np.array([[0.5, 0.5]]), eps=1e-10)
    K_lqr, _, _ = control.lqr(A, B, Q, R)
    np.testing.assert_allclose(res.K_y, K_lqr, rtol=1e-8)


def test_gains_on_statespace_models_place_the_requested_roots():
    models = [control.ss([[0, 1], [-a, -0.1]], [[0], [1]], np.eye(2), np.zeros((2, 1))) for a in (1.0, 4.0)]
    out = hs.synth_gains(models, [-2.0 + 1j, -2.0 - 1j], time=[0.0, 10.0])
    for sys_, K in zip(models, out["K"]):
        got = np.sort_complex(np.linalg.eigvals(sys_.A - sys_.B @ K))
        np.testing.assert_allclose(got, np.sort_complex(np.array([-2 - 1j, -2 + 1j])), atol=1e-9)
    # x'' + 0.1x' + a x = -k1 x - k2 x' → s² + (0.1+k2)s + (a+k1) = s² + 4s + 5
    np.testing.assert_allclose(out["K"][:, 0, :], [[4.0, 3.9], [1.0, 3.9]], atol=1e-9)
    from hybridsim.errors import InputError
    with pytest.raises(InputError, match="requested roots"):
        hs.synth_gains(models[0], [-1.0])


def test_a_model_written_by_linearize_comes_back_as_a_statespace(tmp_path):
    from hybridsim.synth.linearize import LinearModel
    A = np.array([[-0.5, 1.0], [-2.0, -0.1]])
    lin = LinearModel(A, np.array([[0.0], [1.0]]), np.eye(2), np.zeros((2, 1)), ["a", "b"], ["u"], ["a", "b"])
    lin.write(tmp_path / "m_linear")
    for src in (lin, tmp_path / "m_linear.json", tmp_path / "m_linear.npz"):
        ss = hs.to_statespace(src)
        np.testing.assert_array_equal(ss.A, A)
        assert list(ss.input_labels) == ["u"] and list(ss.state_labels) == ["a", "b"]
