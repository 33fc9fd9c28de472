"""The optimiser: grid then gradient search, minimax, look-ahead gain schedules —
checked against closed forms and scipy, and end to end from the CLI."""
from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import minimize

from hybridsim.cli import main
from hybridsim.optimize import ScheduleOptimizer, gradient_search, grid_search, load_spec
from hybridsim.optimize.evaluate import CandidateEvaluator
from hybridsim.optimize.spec import Parameter
from hybridsim.tape import load_tape

from conftest import RUNTAPES


def _tape_copy(tmp_path, name: str, edit, filename: str = "t.yaml"):
    """A copy of an example tape in tmp_path (patchboard and problem by absolute path), its
    ``optimize:`` section changed by ``edit(section)``."""
    import yaml
    data = yaml.safe_load((RUNTAPES / name).read_text())
    data["patchboard"] = str((RUNTAPES / data["patchboard"]).resolve())
    data["problem"] = str((RUNTAPES / data["problem"]).resolve())
    data.pop("output", None)
    data["dynamic_check"]["reference"] = str((RUNTAPES / data["dynamic_check"]["reference"]).resolve())
    edit(data["optimize"])
    (tmp_path / filename).write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return tmp_path / filename


def test_grid_search_covers_the_box():
    f = lambda U: ((U - np.array([0.3, 0.7])) ** 2).sum(axis=1)  # noqa: E731
    g = grid_search(f, [11, 11])
    assert g.points.shape == (121, 2)
    np.testing.assert_allclose(g.points[g.best], [0.3, 0.7], atol=1e-12)


def test_gradient_search_finds_interior_and_bound_minima():
    target = np.array([0.37, 1.4])   # second coordinate's minimum lies outside the box
    A = np.array([[3.0, 1.0], [1.0, 2.0]])
    calls = []

    def f(U):
        calls.append(len(U))
        d = U - target
        return np.einsum("ij,jk,ik->i", d, A, d)
    res = gradient_search(f, np.array([0.9, 0.1]), max_iter=60, tol=1e-10, fd_step=1e-5)
    # constrained minimum: u1 = 1, u0 minimises 3 d0² + 2 d0 d1 with d1 = −0.4 → d0 = 0.4/3
    np.testing.assert_allclose(res.u, [0.37 + 0.4 / 3, 1.0], atol=1e-4)
    Js = [h[0] for h in res.history]
    assert all(b < a for a, b in zip(Js, Js[1:]))   # every accepted step decreases J
    assert sum(calls) == res.evaluations


def test_damping_optimum_matches_closed_form(tmp_path):
    rc = main(["optimize", str(RUNTAPES / "optimize_damping.yaml"), "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    r = json.loads((tmp_path / "optimize_damping_optimize.json").read_text())
    k, x0 = 0.5, 0.8
    c = r["optimum"]["kc"]
    # J(c) = x0²·(1/(2c) + c/(2k)) is least at c = √k
    assert c == pytest.approx(np.sqrt(k), abs=2e-3)
    assert r["J"] == pytest.approx(x0 ** 2 * (1 / (2 * c) + c / (2 * k)), rel=2e-5)
    assert r["J"] <= r["grid"]["best_J"]
    hist = [h["J"] for h in r["gradient"]["history"]]
    assert all(b < a for a, b in zip(hist, hist[1:]))
    for name in ("contour", "index_plot", "strip_chart", "tape"):
        if name in r["files"]:
            assert (tmp_path / r["files"][name].split("/")[-1]).exists()
    # the optimised tape runs as it is and carries the optimum pot
    out = tmp_path / "run"
    assert main(["run", str(tmp_path / "optimize_damping_optimised.yaml"), "--out", str(out), "--quiet"]) == 0
    tr = np.load(out / "optimize_damping_optimised_trace.npz")
    assert np.trapezoid(tr["x"] ** 2, tr["t"]) == pytest.approx(r["J"], rel=1e-9)
    # optimise, then verify (seed 000 §5.5): rebuilt from the problem with c at the optimum,
    # the optimised tape passes its own static and dynamic checks
    assert r["verification"]["rebuilt"] and r["verification"]["constants_at_optimum"] == {"c": 0.7071}
    assert main(["check", str(tmp_path / "optimize_damping_optimised.yaml"), "--out", str(tmp_path / "chk")]) == 0
    chk = json.loads((tmp_path / "chk" / "check.json").read_text())
    assert chk["static_check"]["passed"] and chk["dynamic_check"]["passed"]
    assert max(chk["dynamic_check"]["max_error_percent_fs"].values()) < 0.01


def _lyapunov_J(k1, k2, kp, x0=0.8):
    A = np.array([[0.0, 1.0], [-(kp + k1), -k2]])
    Q = np.array([[1 + 2 * k1 ** 2, 2 * k1 * k2], [2 * k1 * k2, 0.5 + 2 * k2 ** 2]])
    P = solve_continuous_lyapunov(A.T, -Q)
    return float(np.array([x0, 0.0]) @ P @ np.array([x0, 0.0]))


def test_minimax_matches_scipy_reference(tmp_path):
    rc = main(["optimize", str(RUNTAPES / "optimize_minimax.yaml"), "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    r = json.loads((tmp_path / "optimize_minimax_optimize.json").read_text())
    k1, k2 = (round(r["optimum"][n], 4) for n in ("k1", "k2"))   # the pots reach 4 digits
    # the machine's per-condition scores agree with the closed loop's Lyapunov integral
    assert r["J_per_condition"]["soft plant"] == pytest.approx(_lyapunov_J(k1, k2, 0.1), rel=2e-4)
    assert r["J_per_condition"]["stiff plant"] == pytest.approx(_lyapunov_J(k1, k2, 0.6), rel=2e-4)
    worst = lambda z: max(_lyapunov_J(z[0], z[1], 0.1), _lyapunov_J(z[0], z[1], 0.6))  # noqa: E731
    best = min((minimize(worst, z0, method="Nelder-Mead", bounds=[(0, 1), (0.05, 1)],
                         options={"xatol": 1e-7, "fatol": 1e-10}) for z0 in ([0.2, 0.5], [0.8, 0.9])),
               key=lambda m: m.fun)
    assert r["J"] == pytest.approx(best.fun, rel=2e-3)
    assert r["J"] == pytest.approx(max(r["J_per_condition"].values()))
    # minimax balances the two conditions: the optimum of either alone is worse for the other
    only_soft = minimize(lambda z: _lyapunov_J(z[0], z[1], 0.1), [0.5, 0.5], method="Nelder-Mead",
                         bounds=[(0, 1), (0.05, 1)])
    assert worst(only_soft.x) > r["J"] * 1.001
    # the optimised tape carries checks valid at the optimum: K1, K2 are the dialled pots
    assert r["verification"]["constants_at_optimum"] == pytest.approx(
        {"K1": r["optimum_dialled"]["k1"], "K2": r["optimum_dialled"]["k2"]}, rel=1e-12)
    assert main(["check", str(tmp_path / "optimize_minimax_optimised.yaml"), "--out", str(tmp_path / "c")]) == 0


def test_optimised_schedule_tape_passes_its_checks(tmp_path):
    """The scheduled gain becomes the problem's kd(t) table; the dynamic check against the
    stairstep digital simulation passes at the optimum."""
    assert main(["optimize", str(RUNTAPES / "optimize_schedule.yaml"), "--out", str(tmp_path), "--quiet"]) == 0
    r = json.loads((tmp_path / "optimize_schedule_optimize.json").read_text())
    assert r["verification"]["rebuilt"] and r["verification"]["scheduled_coefficients"] == ["kd"]
    opt = load_tape(tmp_path / "optimize_schedule_optimised.yaml")
    sched = np.loadtxt(tmp_path / "optimize_schedule_schedule.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(opt.dacs["ud"].values * opt.dacs["ud"].scale, sched[:, 1], atol=1e-10)
    assert opt.sections["dynamic_check"]["coefficients"] == "stairstep"
    assert main(["check", str(tmp_path / "optimize_schedule_optimised.yaml"), "--out", str(tmp_path / "c")]) == 0


def test_hand_written_tape_optimises_and_says_why_it_carries_no_checks(tmp_path):
    from conftest import PATCHBOARDS
    (tmp_path / "t.yaml").write_text(f"""\
runtape: 1
patchboard: {PATCHBOARDS / 'damped.yaml'}
pots: {{kx: 0.5, kc: 0.2}}
ics: {{x: 0.8, v: 0.0}}
run: {{length: 20.0, step: 0.01, interrupt: 1.0, record: [x, v]}}
optimize:
  parameters: [{{pot: kc, low: 0.05, high: 1.0, grid: 5}}]
  index: [{{integral: "x**2"}}]
  gradient: false
""")
    assert main(["optimize", str(tmp_path / "t.yaml"), "--out", str(tmp_path)]) == 0
    r = json.loads((tmp_path / "t_optimize.json").read_text())
    assert not r["verification"]["rebuilt"] and "not built from a problem" in r["verification"]["why_not"]
    assert load_tape(tmp_path / "t_optimised.yaml").pots["kc"] == r["optimum_dialled"]["kc"]


def test_schedule_beats_the_best_constant_gain():
    tape = load_tape(RUNTAPES / "optimize_schedule.yaml")
    spec = load_spec(tape)
    res = ScheduleOptimizer(tape, spec).run()
    # polygon: continuous through its break points, slopes within their limits
    s = spec.schedules[0]
    for u, (t0, t1), (g0, g1) in zip(res.updates, zip(res.times, res.times[1:]),
                                     zip(res.values[:, 0], res.values[1:, 0])):
        assert s.slope_low - 1e-12 <= u.slopes[0] <= s.slope_high + 1e-12
        assert g1 == pytest.approx(np.clip(g0 + u.slopes[0] * (t1 - t0), s.low, s.high), abs=1e-12)
    # the DAC holds the gain line g_v + s·(t − t_v), kept within its limits, at each interrupt
    # interval's midpoint
    mids = (np.arange(len(res.dac_values)) + 0.5) * tape.run.interrupt
    v = np.minimum(np.searchsorted(res.times, mids, side="right") - 1, len(res.updates) - 1)
    line = res.values[v, 0] + np.array([u.slopes[0] for u in res.updates])[v] * (mids - res.times[v])
    np.testing.assert_allclose(res.dac_values[:, 0], np.clip(line, s.low, s.high), atol=1e-12)
    # versus every constant gain on a fine grid (and the gradient search from its best)
    const_spec = load_spec(tape)
    const_spec.schedules = []
    const_spec.parameters = [Parameter("dac", "ud", "value", 0.0, 1.0, 41)]
    ev = CandidateEvaluator(tape, const_spec)
    g = grid_search(ev, [41])
    best_const = gradient_search(ev, g.points[g.best], float(g.J[g.best]), max_iter=10).J
    assert res.final_J[0] < 0.97 * best_const


def test_schedule_starts_from_a_guess_table(tmp_path):
    """An initial-guess table (e.g. a synthesised gain schedule) is followed exactly when the
    optimiser may not change it (zero slope range), and is the base of the polygon otherwise."""
    (tmp_path / "guess.csv").write_text("t,kd\n0,0.2\n30,0.6\n60,0.1\n")

    def edit(opt):
        opt["schedules"][0].update(initial={"csv": str(tmp_path / "guess.csv"), "column": "kd", "scale": 1.0},
                                   slope_low=0.0, slope_high=0.0, grid=1)
        opt["gradient"] = False
    _tape_copy(tmp_path, "optimize_schedule.yaml", edit)
    tape = load_tape(tmp_path / "t.yaml")
    res = ScheduleOptimizer(tape, load_spec(tape)).run()
    mids = (np.arange(tape.run.n_intervals) + 0.5) * tape.run.interrupt
    np.testing.assert_allclose(res.dac_values[:, 0], np.interp(mids, [0, 30, 60], [0.2, 0.6, 0.1]),
                               atol=1e-12)
    np.testing.assert_allclose(res.values[:, 0], np.interp(res.times, [0, 30, 60], [0.2, 0.6, 0.1]),
                               atol=1e-12)


def test_synthesised_gain_schedule_is_the_optimisers_initial_guess(tmp_path):
    """`hybridsim synth gains` writes a CSV whose columns a schedule takes as its initial guess."""
    assert main(["synth", "gains", str(RUNTAPES / "synth" / "reentry_gains.yaml"), "--out",
                 str(tmp_path), "--quiet"]) == 0
    gains = next(tmp_path.glob("*_gains.csv"))
    cols = np.genfromtxt(gains, delimiter=",", names=True)

    def edit(opt):
        opt["schedules"][0].update(initial={"csv": str(gains), "column": "K_q", "scale": -0.1},
                                   slope_low=-0.01, slope_high=0.01, grid=3)
        opt["gradient"] = False
    _tape_copy(tmp_path, "optimize_schedule.yaml", edit)
    tape = load_tape(tmp_path / "t.yaml")
    res = ScheduleOptimizer(tape, load_spec(tape)).run()
    guess = -0.1 * np.interp(res.times, cols["t"], cols["K_q"])
    offset = res.values[:, 0] - guess
    # the break points are the guess plus a polygon whose slopes stay within ±0.01 per second
    assert np.all(np.abs(np.diff(offset)) <= 0.01 * np.diff(res.times) + 1e-12)
    assert offset[0] == pytest.approx(0.0, abs=1e-12)


def test_line_search_refines_below_the_dial_resolution():
    """A pot-like objective, flat below its 1e-4 dial step: the search ends in the dial cell of
    the true minimum 0.31834 (dialled 0.3183) — the halving trial steps alone stop ~1e-3 away."""
    target = 0.31834

    def f(U):
        return (np.round(U[:, 0] / 1e-4) * 1e-4 - target) ** 2 + 0.0 * U[:, 0]
    res = gradient_search(f, np.array([0.9]), max_iter=30, tol=1e-14, fd_step=1e-3,
                          resolution=np.array([1e-4]))
    assert round(res.u[0], 4) == 0.3183
    assert res.bracket_dial_steps <= 1.0
    coarse = gradient_search(f, np.array([0.9]), max_iter=30, tol=1e-14, fd_step=1e-3)
    assert abs(coarse.u[0] - target) > abs(res.u[0] - target)


def test_damping_optimum_is_dialled_to_the_pot_resolution(tmp_path):
    assert main(["optimize", str(RUNTAPES / "optimize_damping.yaml"), "--out", str(tmp_path), "--quiet"]) == 0
    r = json.loads((tmp_path / "optimize_damping_optimize.json").read_text())
    c = r["optimum"]["kc"]
    assert abs(c - np.sqrt(0.5)) < 6e-5              # within the dial cell of √k = 0.707107
    assert r["optimum_dialled"]["kc"] == 0.7071       # the nearest 4-digit setting to √k
    assert r["dial_step"]["kc"] == 1e-4 and r["on_bound"]["kc"] is None
    assert r["line_search_bracket_dial_steps"] <= 1.0
    assert r["J_dialled"] == pytest.approx(0.8 ** 2 * (1 / (2 * 0.7071) + 0.7071 / (2 * 0.5)), rel=2e-5)
    tape = load_tape(tmp_path / "optimize_damping_optimised.yaml")
    assert tape.pots["kc"] == 0.7071


@pytest.mark.parametrize("low, high, side, at", [(0.05, 0.6, "high", 0.6), (0.8, 1.0, "low", 0.8)])
def test_optimum_on_a_bound_is_reported(tmp_path, capsys, low, high, side, at):
    _tape_copy(tmp_path, "optimize_damping.yaml",
               lambda opt: opt["parameters"][0].update(low=low, high=high, grid=5))
    assert main(["optimize", str(tmp_path / "t.yaml"), "--out", str(tmp_path)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    r = json.loads((tmp_path / "t_optimize.json").read_text())
    assert r["on_bound"]["kc"] == side and r["optimum_dialled"]["kc"] == pytest.approx(at, abs=1e-12)
    assert f"the optimum of kc lies on its {side} bound {at:g}" in out


def test_pot_realising_an_expression_cannot_be_verified_and_says_so(tmp_path):
    """The damped classic's kc realises 2*zeta*omega: the optimum is written, without checks,
    and the report says why."""
    import yaml
    built = RUNTAPES / "problems" / "built"
    data = yaml.safe_load((built / "damped.yaml").read_text())
    for key in ("patchboard", "problem"):
        data[key] = str((built / data[key]).resolve())
    data.pop("output", None)
    data["optimize"] = {"parameters": [{"pot": "kc", "low": 0.01, "high": 0.2, "grid": 3}],
                        "index": [{"integral": "x**2"}], "gradient": False}
    (tmp_path / "t.yaml").write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    assert main(["optimize", str(tmp_path / "t.yaml"), "--out", str(tmp_path), "--quiet"]) == 0
    r = json.loads((tmp_path / "t_optimize.json").read_text())
    assert not r["verification"]["rebuilt"]
    assert "realises '2*zeta*omega', not one constant of the problem" in r["verification"]["why_not"]
    opt = load_tape(tmp_path / "t_optimised.yaml")
    assert opt.pots["kc"] == r["optimum_dialled"]["kc"]
    assert "static_check" not in opt.sections and "dynamic_check" not in opt.sections   # no stale checks
    assert main(["run", str(tmp_path / "t_optimised.yaml"), "--out", str(tmp_path / "run"), "--quiet"]) == 0
