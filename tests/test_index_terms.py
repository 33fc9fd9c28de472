"""Index terms limited to a time window, time tables in index expressions, and the
hydraulic-weight term of seed 000 §4.4.3–4.4.4 — against the closed-form solution of the
damping example and against numpy on the recorded trace."""
from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from scipy.integrate import quad

from hybridsim.cli import main
from hybridsim.optimize.evaluate import CandidateEvaluator
from hybridsim.optimize.spec import load_spec
from hybridsim.tape import load_tape

from conftest import RUNTAPES

# the damping example: x'' + c x' + k x = 0, x(0) = 0.8, v(0) = 0, k = 0.5, c = kc = 0.2 on the tape
K, C, X0 = 0.5, 0.2, 0.8
SIG = C / 2
WD = np.sqrt(K - SIG ** 2)


def x_exact(t):
    return np.exp(-SIG * t) * X0 * (np.cos(WD * t) + SIG / WD * np.sin(WD * t))


def v_exact(t):
    return -np.exp(-SIG * t) * X0 * (K / WD) * np.sin(WD * t)


HYD = {"hydraulic": "v", "design": 0.1, "sensitivity": [100.0, 0.05], "hinge_moment": "H*abs(x)",
       "window": [5.0, 15.0], "tables": {"H": {"time": [0.0, 40.0], "values": [1000.0, 3000.0]}}}


def _tape(tmp_path, index: list, **opt) -> str:
    data = yaml.safe_load((RUNTAPES / "optimize_damping.yaml").read_text())
    data["patchboard"] = str((RUNTAPES / data["patchboard"]).resolve())
    data["problem"] = str((RUNTAPES / data["problem"]).resolve())
    data["dynamic_check"]["reference"] = str((RUNTAPES / data["dynamic_check"]["reference"]).resolve())
    data.pop("output", None)
    data["optimize"]["index"] = index
    data["optimize"].update(opt)
    path = tmp_path / "hyd.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return str(path)


def _hydraulic_numpy(t, x, v, design=0.1, c0=100.0, c1=0.05, window=(5.0, 15.0)):
    """(c0 + c1*Hm)*(max |v| - design) over the window, Hm = H(t)*|x| at the instant of the
    largest |v|, H from 1000 to 3000 N m over 0..40 s (seed Eqs. 4.4-15 to 4.4-18)."""
    sel = np.flatnonzero((t >= window[0] - 1e-9) & (t <= window[1] + 1e-9))
    i = sel[np.argmax(np.abs(v[sel]))]
    H = 1000.0 + 2000.0 * t[i] / 40.0
    return float((c0 + c1 * H * abs(x[i])) * (abs(v[i]) - design))


def test_window_and_hydraulic_terms_against_the_closed_form_and_numpy(tmp_path):
    tape = load_tape(_tape(tmp_path, [{"integral": "x**2", "window": [5.0, 15.0]},
                                      {"peak": "abs(v)", "window": [10.0, 20.0]},
                                      {"final": "x", "window": [0.0, 7.5]},
                                      {"integral": "H*x**2", "tables": {"H": {"time": [0.0, 40.0],
                                                                              "values": [0.0, 4.0]}}},
                                      HYD]))
    spec = load_spec(tape)
    ev = CandidateEvaluator(tape, spec)
    tr = ev.run_single(spec.conditions[0], np.array([C]))
    d = tr.as_dict()
    t, x, v = tr.t, np.asarray(d["x"]), np.asarray(d["v"])
    got = [v_ for _, v_ in ev.index.breakdown(t, {k: np.asarray(s)[None] for k, s in d.items()})]
    # the machine solves the oscillator (rk4, h = 0.01): its trace is the closed form to 1e-8
    assert np.max(np.abs(x - x_exact(t))) < 1e-7 and np.max(np.abs(v - v_exact(t))) < 1e-7
    # integral over [5, 15] of x^2 (samples every 0.02 s, trapezoid) against quad of the closed form
    assert got[0] == pytest.approx(quad(lambda s: x_exact(s) ** 2, 5.0, 15.0, epsabs=1e-13)[0], rel=1e-5)
    # peak |v| over [10, 20]: the closed form's maximum on a fine grid
    fine = np.linspace(10.0, 20.0, 200001)
    assert got[1] == pytest.approx(np.max(np.abs(v_exact(fine))), rel=1e-4)
    # final of a window = the value at its last sample (7.5 s is a sample)
    assert got[2] == pytest.approx(x_exact(7.5), abs=1e-7)
    # a time table H(t) = t/10 in the integrand
    assert got[3] == pytest.approx(quad(lambda s: s / 10 * x_exact(s) ** 2, 0.0, 40.0, limit=200,
                                        epsabs=1e-13)[0], rel=1e-5)
    # the hydraulic term: numpy on the recorded trace, and the closed form on a fine grid
    assert got[4] == pytest.approx(_hydraulic_numpy(t, x, v), rel=1e-12)
    fine = np.linspace(5.0, 15.0, 500001)
    assert got[4] == pytest.approx(_hydraulic_numpy(fine, x_exact(fine), v_exact(fine)), rel=2e-3)
    # it is a weight *change*: below the design rate it is negative (a system smaller than designed)
    low = _hydraulic_numpy(t, x, v, design=5.0)
    assert low < 0
    assert ev.index.evaluate(t, {k: np.asarray(s)[None] for k, s in d.items()})[0] == pytest.approx(sum(got))


def test_hydraulic_term_in_an_optimisation_from_the_cli(tmp_path):
    """optimize with J = ∫x² + 0.01*hydraulic: the report's hydraulic term is the numpy
    value on the optimised tape's own run (hybridsim run), and J is the sum of the terms."""
    hyd = dict(HYD, weight=0.01)
    path = _tape(tmp_path, [{"integral": "x**2"}, hyd], gradient={"max_iter": 8, "tol": 1e-7, "step": 1e-3})
    assert main(["optimize", path, "--out", str(tmp_path / "o"), "--quiet"]) == 0
    r = json.loads((tmp_path / "o" / "hyd_optimize.json").read_text())
    terms = list(r["J_terms"].items())
    assert terms[1][0].startswith("hydraulic(|v| - 0.1") and "[5…15 s]" in terms[1][0]
    assert sum(v for _, v in terms) == pytest.approx(r["J"], rel=1e-9)
    # the hydraulic penalty pulls the damping above the ∫x² optimum √k (faster decay, lower rates later)
    assert r["optimum"]["kc"] > np.sqrt(K) + 0.01
    assert main(["run", r["files"]["tape"], "--out", str(tmp_path / "run"), "--quiet"]) == 0
    tr = np.load(tmp_path / "run" / "hyd_optimised_trace.npz")
    c = r["optimum_dialled"]["kc"]
    assert tr["x"].shape == tr["t"].shape
    ref = _hydraulic_numpy(tr["t"], tr["x"], tr["v"])
    # the report scores the continuous optimum; the tape carries it dialled to the pot's 1e-4
    assert abs(c - r["optimum"]["kc"]) <= 1e-4
    assert 0.01 * ref == pytest.approx(terms[1][1], rel=5e-3)
    assert np.trapezoid(tr["x"] ** 2, tr["t"]) + 0.01 * ref == pytest.approx(r["J_dialled"], rel=1e-9)


@pytest.mark.parametrize("edit, words", [
    ({"window": [15.0, 5.0]}, "t0 < t1"),
    ({"window": [5.0, 50.0]}, "leaves the run"),
    ({"window": [5.0, float("nan")]}, "finite"),
    ({"window": "late"}, "[t0, t1]"),
    ({"sensitivity": [100.0]}, "[c0, c1]"),
    ({"sensitivity": [100.0, float("nan")]}, "[c0, c1]"),
    ({"sensitivity": [100.0, 1e300]}, "[c0, c1]"),
    ({"sensitivity": None}, "missing key 'sensitivity'"),
    ({"design": "high"}, "'design'"),
    ({"design": float("nan")}, "'design'"),
    ({"hinge_moment": "Hx*abs(x)"}, "Hx"),
    ({"tables": {"H": {"time": [0.0, 20.0], "values": [1.0, 2.0]}}}, "covers"),
    ({"tables": {"H": {"time": [0.0, 40.0], "values": [1.0, float("nan")]}}}, "gap"),
    ({"tables": {"x": {"time": [0.0, 40.0], "values": [1.0, 2.0]}}}, "name of a component"),
    ({"tables": {"H": {"csv": "missing.csv", "column": "H"}}}, "missing.csv"),
])
def test_bad_hydraulic_and_window_keys(tmp_path, capsys, edit, words):
    term = {k: v for k, v in {**HYD, **edit}.items() if v is not None}
    path = _tape(tmp_path, [term])
    assert main(["optimize", path, "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err.replace("\n", " ")
    assert words in err and "Traceback" not in err
    assert "hyd.yaml" in err or "missing.csv" in err


def test_hydraulic_keys_on_another_term_kind_are_refused(tmp_path, capsys):
    path = _tape(tmp_path, [{"integral": "x**2", "design": 1.0}])
    assert main(["optimize", path, "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert "belongs to a hydraulic term" in capsys.readouterr().err
