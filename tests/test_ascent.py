"""The ascent load-relief study (seed 000 §3, §6.1): trim, the interface-load distribution,
the look-ahead optimisation of the blending ratio over two headwinds, verification.

Heavy pieces are built once per module (the tape build runs the digital simulation).
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from hybridsim.cli import main
from hybridsim.errors import SynthesisError
from hybridsim.synth.trim_history import load_trim_problem, solve_trim
from hybridsim.tape.build import build_tape
from hybridsim.tape.problem import load_problem
from hybridsim.tape.runtape import load_tape

from conftest import ROOT

#: One xdist worker runs the whole module: the built ascent tape is built once, not once per worker.
pytestmark = pytest.mark.xdist_group("ascent")

ASCENT = ROOT / "runtapes" / "ascent"


def _columns(path: Path) -> dict[str, np.ndarray]:
    lines = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    rows = list(csv.reader(lines))
    return {h: np.array([float(r[j]) for r in rows[1:]]) for j, h in enumerate(rows[0])}


# ------------------------------------------------------------------ trim
def test_trim_equations_hold_along_the_trajectory():
    """The committed trim.csv and a fresh solve satisfy both trim equations, evaluated here
    with numpy from the trajectory columns (not through the solver's expressions)."""
    res = solve_trim(load_trim_problem(ASCENT / "trim.yaml"))
    tr = _columns(ASCENT / "trajectory.csv")
    committed = _columns(ASCENT / "trim.csv")
    S, CN0o, xcpo = 600.0, 0.012, -2.0
    for a0, dg0 in ((res.values["alpha0"], res.values["dg0"]), (committed["alpha0"], committed["dg0"])):
        lift = CN0o + tr["CNa"] * a0
        moment = (tr["qbar"] * S * tr["CNa"] * tr["xcp"] * a0 + tr["qbar"] * S * CN0o * (tr["lo"] + xcpo)
                  + tr["Tc"] * tr["lc"] * dg0 + tr["T"] * tr["eT"])
        assert np.max(np.abs(lift)) < 1e-12
        assert np.max(np.abs(moment) / (tr["T"] * tr["eT"])) < 1e-9
    # zero lift: alpha0 = -CN0/CNa; the gimbal balances mostly the thrust-line offset (≈ -eT/lc)
    assert np.allclose(res.values["alpha0"], -CN0o / tr["CNa"], rtol=1e-12)
    assert np.all(np.abs(res.values["dg0"] + tr["eT"] / tr["lc"]) < 0.004)
    assert len(res.time) == len(tr["t"])


def test_trim_newton_on_nonlinear_equations(tmp_path):
    (tmp_path / "tab.csv").write_text("# a comment line\nt,c\n0,1\n1,4\n2,9\n")
    (tmp_path / "trim.yaml").write_text(
        "kind: trim\ntables: {csv: tab.csv}\nunknowns: {x: 1.0, y: 1.0}\n"
        "equations: {e1: \"x**2 - c\", e2: \"x*y - 1\"}\noutput: {csv: out.csv, source: test}\n")
    assert main(["synth", "trim-history", str(tmp_path / "trim.yaml"), "--quiet"]) == 0
    out = _columns(tmp_path / "out.csv")
    assert np.allclose(out["x"], [1.0, 2.0, 3.0], rtol=1e-12)
    assert np.allclose(out["y"], [1.0, 0.5, 1 / 3], rtol=1e-12)
    assert (tmp_path / "out.csv").read_text().splitlines()[3] == "# test"


TRIM_GOOD = "kind: trim\ntables: {csv: tab.csv}\nunknowns: {x: 1.0}\nequations: {e1: \"x - c\"}\n"


@pytest.mark.parametrize("old, new, words", [
    ("unknowns: {x: 1.0}\n", "", ["'unknowns'", "line", "first guess"]),
    ("unknowns: {x: 1.0}", "unknowns: [1.0]", ["unknowns", "mapping"]),
    ("x: 1.0}", "x: .nan}", ["'x' is nan", "finite", "line 3"]),
    ("x: 1.0}", "x: 1.0e999}", ["'x' is inf", "finite", "line 3"]),
    ("x: 1.0}", "x: abc}", ["'x'", "a number"]),
    ("{e1: \"x - c\"}", "{e1: \"x - cc\"}", ["unknown name 'cc'", "line 4"]),
    ("{e1: \"x - c\"}", "{e1: \"x - c\", e2: \"x\"}", ["2 equation(s) for 1 unknown(s)"]),
    ("{e1: \"x - c\"}", "{e1: \"c\"}", ["singular"]),
    ("tab.csv", "missing.csv", ["not found"]),
])
def test_bad_trim_file_gives_one_clear_error(tmp_path, capsys, old, new, words):
    (tmp_path / "tab.csv").write_text("t,c\n0,1\n1,2\n")
    f = tmp_path / "trim.yaml"
    assert old in TRIM_GOOD
    f.write_text(TRIM_GOOD.replace(old, new))
    rc = main(["synth", "trim-history", str(f), "--out", str(tmp_path / "o")])
    err = " ".join(capsys.readouterr().err.split())
    assert rc == 2, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


# ------------------------------------------------------------------ the built tape
@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The ascent problem cut to its first 70 s (max q is near 64 s) to keep the tests fast,
    built into a temporary directory (the data files are read where they are)."""
    d = tmp_path_factory.mktemp("ascent")
    text = (ASCENT / "ascent.yaml").read_text()
    for name in ("trajectory.csv", "trim.csv", "winds.csv"):
        text = text.replace(f"csv: {name}", f"csv: {ASCENT / name}")
    text = text.replace("../../patchboards/ascent/ascent.yaml",
                        str(ROOT / "patchboards" / "ascent" / "ascent.yaml"))
    text = text.replace("length: 100.0", "length: 70.0").replace("output: ../../out/ascent", "output: out")
    assert "length: 70.0" in text and "csv: trajectory.csv" not in text
    (d / "ascent.yaml").write_text(text)
    return build_tape(d / "ascent.yaml", d / "built.yaml")


def _geometry_matrix(l1: float, l4: float, t2: float, h: float) -> np.ndarray:
    """B: support reactions R = (R1x, R1y, R1z, R2z, R3z, R4y) → loads on the orbiter
    (Fx, Fy, Fz, Mx, My, Mz) about its c.g.; body axes x forward, y right, z down; points
    1 (l1, 0, h), 2 (-l4, t2, h), 3 (-l4, -t2, h), 4 (-l4, 0, h).  M = r × F."""
    pts = [(l1, 0, h), (l1, 0, h), (l1, 0, h), (-l4, t2, h), (-l4, -t2, h), (-l4, 0, h)]
    dirs = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, 1), (0, 0, 1), (0, 1, 0)]
    return np.array([np.concatenate([f, np.cross(r, f)]) for r, f in zip(pts, dirs)], dtype=float).T


def test_interface_loads_match_the_A_matrix_and_a_hand_calculation(built):
    p = built.problem
    l1, l4, h = p.constants["l1"], p.constants["l4"], p.constants["hh"]
    A = np.linalg.inv(_geometry_matrix(l1, l4, 3.5, h))
    # hand calculation of the aft rows (pitch plane): R2z = R3z = (l1 Fz + My - h Fx) / (2 (l1 + l4))
    # (a lateral force at the height h below the c.g. rolls the orbiter: h/(2 t2) on F_y)
    assert np.allclose(A[3], [-h / (2 * (l1 + l4)), h / 7.0, l1 / (2 * (l1 + l4)), 1 / 7.0, 1 / (2 * (l1 + l4)), 0])
    # the problem's R rows are the [A] rows: at random states and times
    rng = np.random.default_rng(3)
    t = rng.uniform(40, 80, 8)
    st = {s: rng.uniform(-0.5, 0.5, 8) * p.states[s].max for s in p.states}
    env = p.env(t, st)
    F = np.stack([env["FX1"] * np.ones(8), np.zeros(8), env["FZ1"], np.zeros(8), env["MY1"], np.zeros(8)])
    R = A @ F
    for i, name in ((0, "R1x"), (2, "R1z"), (3, "R2z"), (4, "R3z")):
        assert np.allclose(env[name], R[i], rtol=1e-12, atol=1e-6)
    assert np.allclose(R[1], 0) and np.allclose(R[5], 0)          # R1y = R4y = 0 in the pitch plane
    # on the patch: one instant of a run (wind A, at 60 s), r2z and rr against the hand calculation
    from hybridsim.digital.console import analog_from_tape
    tape = load_tape(built.tape_path)
    con = analog_from_tape(tape, record=["fz1", "my1", "r2z", "rr"])
    ids, table, scale = tape.dac_arrays()
    n = int(round(60.0 / tape.run.interrupt))
    con.run_schedule(n, tape.run.steps_per_interval, ids, table, scale)
    tr = con.trace().as_dict()
    k = -1
    sig = built.scaling.signals
    t_k = con.trace().t[k]
    fz1, my1 = -tr["fz1"][k] * sig["fz1"].scale, -tr["my1"][k] * sig["my1"].scale
    fx1 = float(p.time_env(t_k, hold=tape.run.interrupt)["FX1"])  # the DAC's value over that interval
    hand = (l1 * fz1 + my1 - h * fx1) / (2 * (l1 + l4))
    assert abs(tr["r2z"][k] * sig["r2z"].scale - hand) < 2e-3 * sig["r2z"].scale
    assert abs(tr["rr"][k] * sig["rr"].scale - abs(2 * hand)) < 2e-3 * sig["rr"].scale
    assert abs(hand) > 1e5                                        # a real load, not a trivial zero


# ------------------------------------------------------------------ optimisation and verification
def _coarse(built, tmp_path: Path) -> Path:
    """The built tape with a coarse, fast optimiser setting (grid of 3 slopes, no gradient)."""
    data = yaml.safe_load(built.tape_path.read_text())
    data["optimize"].update({"update": 10.0, "lookahead": 15.0, "gradient": False})
    data["optimize"]["schedules"][0]["grid"] = 3
    data["optimize"]["schedules"][0].update({"slope_low": -0.2, "slope_high": 0.2})
    out = built.tape_path.with_name("coarse.yaml")
    out.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return out


def test_optimised_blending_lowers_J_under_both_winds(built, tmp_path):
    from hybridsim.optimize.schedule import ScheduleOptimizer
    from hybridsim.optimize.spec import load_spec
    tape = load_tape(_coarse(built, tmp_path))
    spec = load_spec(tape)
    assert [c.name for c in spec.conditions] == ["wind A", "wind B"]
    opt = ScheduleOptimizer(tape, spec)
    base_J, base_tr = opt.whole_runs(opt.baseline())
    res = opt.run()
    for b, o in zip(base_J, res.final_J):
        assert o <= b
    assert max(res.final_J) < max(base_J) - 300.0            # kg: a real load relief, worst case
    # the two winds are different conditions (the swapped DAC table drives the run)
    assert abs(base_J[0] - base_J[1]) > 100.0
    # the load penalty term is what falls: peak R_r beyond 4e5 N at 0.00208 kg/N
    rr_b = max(np.max(t.as_dict()["rr"]) for t in base_tr) * 2.5e6
    assert rr_b > 4e5
    ke = res.dac_values[:, 0] / spec.schedules[0].table_scale
    assert ke.min() >= -1e-9 and ke.max() <= 4.0 + 1e-9 and ke.max() > 0.5


def test_optimised_tape_passes_check(built, tmp_path):
    coarse = _coarse(built, tmp_path)
    out = tmp_path / "opt"
    assert main(["optimize", str(coarse), "--out", str(out), "--quiet"]) == 0
    tape_file = out / "coarse_optimised.yaml"
    data = yaml.safe_load(tape_file.read_text())
    assert data["dynamic_check"]["reference"] == "coarse_optimised_check.csv"
    assert main(["check", str(tape_file), "--out", str(tmp_path / "chk")]) == 0
    # the verification reference differs from the baseline's: the schedule is in it
    ref = _columns(out / "coarse_optimised_check.csv")
    base = _columns(built.tape_path.with_name("built_check.csv"))
    assert np.max(np.abs(ref["dei"])) > 0.01 and np.max(np.abs(base["dei"])) < 1e-9


@pytest.mark.parametrize("edit, words", [
    (lambda o: o["conditions"][1]["dacs"].update({"awd": {"csv": "winds_missing.csv", "column": "aw_B"}}),
     ["not found"]),
    (lambda o: o["conditions"][1].update({"dacs": {"th": {"time": [0, 100], "values": [0, 0]}}}),
     ["'th' in condition 'wind B' is not a DAC with a table"]),
    (lambda o: o["conditions"][1].update({"dacs": {"awd": {"time": [0, 50], "values": [0, 0]}}}),
     ["covers t = 0…50"]),
    (lambda o: o["conditions"][1].update({"dacs": {"awd": {"time": [0, 100], "values": [0, float("nan")]}}}),
     ["gap"]),
    (lambda o: o["conditions"][1].update({"dacs": {"awd": 3}}), ["table of 'awd'"]),
    (lambda o: o["schedules"][0].update({"high": 40.0}), ["full scale"]),
    (lambda o: o["schedules"][0].update({"units": "kg"}), ["units 'kg'", "mu or coefficient"]),
    (lambda o: o["schedules"][0].update({"units": 3}), ["'units'", "mu or coefficient"]),
])
def test_bad_optimize_conditions_and_scheduled_tables(built, tmp_path, capsys, edit, words):
    data = yaml.safe_load(built.tape_path.read_text())
    edit(data["optimize"])
    f = built.tape_path.with_name(f"bad_{abs(hash(str(words))) % 10**8}.yaml")
    f.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    rc = main(["optimize", str(f), "--out", str(tmp_path / "o"), "--quiet"])
    err = " ".join(capsys.readouterr().err.split())
    assert rc == 2, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err
