"""The sling-load study (seed 001): trim, linearisation, modes against Eq. 12, the linear
model against the nonlinear run, the nonlinear flight test with actuator authority."""
from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml

from hybridsim.cli import main
from hybridsim.synth.linearize import linearize, load_linear_model, step_response_check
from hybridsim.synth.modes import modes, of_class
from hybridsim.synth.operating_point import load_operating_point
from hybridsim.synth.trim import trim

STUDY = Path(__file__).resolve().parents[1] / "runtapes" / "sling_load"
HOVER = STUDY / "hover.yaml"
NO_AERO = {"aero_H": 0.0, "aero_L": 0.0}


def _eq12(l_s: float, m_l: float, m_h: float = 16000.0, g: float = 9.81) -> float:
    return math.sqrt(g / l_s * (1.0 + m_l / m_h))


def _pendulum(overrides: dict) -> tuple[list[float], object]:
    point = load_operating_point(HOVER, overrides)
    res = trim(point)
    lin = linearize(point, res)
    ms = modes(lin.A, lin.states, point.classes)
    return [m.natural_frequency for m in of_class(ms, "pendulum")], res


def test_trim_residual_below_1e8_hover_and_forward_flight():
    for ov in ({}, {"V_kt": 60.0, "m_L": 3000.0}, {"V_kt": 100.0, "m_L": 4000.0, "l_S": 15.0}):
        res = trim(load_operating_point(HOVER, ov))
        assert res.max_residual <= 1e-8
    # forward flight: nose down, the load trails behind the hook (container drag)
    assert res.free["th_H"] < -0.05 and res.free["dx"] < -0.5


def test_pendulum_pair_matches_eq12_at_the_reference_case():
    w, _ = _pendulum({**NO_AERO, "m_L": 4000.0, "l_S": 7.0})
    assert len(w) == 2
    for wi in w:
        assert wi == pytest.approx(1.3236, abs=5e-5)


@pytest.mark.parametrize("l_s,m_l,v_kt", [(5.0, 3000.0, 60.0), (30.0, 3000.0, 60.0),
                                          (7.0, 500.0, 60.0), (7.0, 4000.0, 0.0)])
def test_pendulum_pair_matches_eq12_across_the_sweeps(l_s, m_l, v_kt):
    w, _ = _pendulum({**NO_AERO, "l_S": l_s, "m_L": m_l, "V_kt": v_kt})
    assert len(w) == 2
    for wi in w:
        assert abs(wi - _eq12(l_s, m_l)) / _eq12(l_s, m_l) < 0.01


def test_aerodynamics_move_the_pendulum_off_eq12_and_damp_it():
    """With the aerodynamics on, at 60 kt, the pendulum is damped (not the dumb-bell)."""
    point = load_operating_point(HOVER, {"V_kt": 60.0, "m_L": 3000.0})
    lin = linearize(point, trim(point))
    pend = of_class(modes(lin.A, lin.states, point.classes), "pendulum")
    assert all(m.damping > 0.01 for m in pend)


def test_linearisation_matches_the_nonlinear_run_to_one_percent():
    point = load_operating_point(HOVER)
    res = trim(point)
    lin = linearize(point, res)
    assert lin.check < 1e-6
    chk = step_response_check(point, res, lin, "db", 0.2, 8.0, samples=161)
    assert chk["worst"] < 0.01
    assert {"u_H", "th_H", "dx"} <= set(chk["per_state"])


def test_jacobian_of_a_linear_problem_is_its_matrix(tmp_path):
    """A problem with linear equations: A is its coefficient matrix; modes give ω and ζ."""
    (tmp_path / "lin.yaml").write_text(
        "problem: 1\npatch: auto\nstates: {x: {ic: 0.3}, v: {ic: -1.0}}\nconstants: {w: 2.0, z: 0.1}\n"
        "equations: {x: v, v: '-w**2*x - 2*z*w*v'}\nrun: {length: 1, step: 0.01}\n")
    assert main(["modes", str(tmp_path / "lin.yaml"), "--out", str(tmp_path), "--quiet"]) == 0
    doc = json.loads((tmp_path / "lin_modes.json").read_text())
    (m,) = doc["modes"]
    assert m["natural_frequency"] == pytest.approx(2.0, rel=1e-8)
    assert m["damping"] == pytest.approx(0.1, rel=1e-7)


def test_modes_of_a_synth_input_match_numpy(tmp_path):
    src = Path(__file__).resolve().parents[1] / "runtapes" / "synth" / "sling_load_outfb.yaml"
    assert main(["modes", str(src), "--out", str(tmp_path), "--quiet"]) == 0
    doc = json.loads((tmp_path / "sling_load_outfb_modes.json").read_text())
    A = np.array(yaml.safe_load(src.read_text())["A"], float)
    ref = np.linalg.eigvals(A)
    ref = sorted(ref[ref.imag >= 0], key=abs)
    got = sorted((complex(m["real"], m["imag"]) for m in doc["modes"]), key=abs)
    assert np.allclose(got, ref, atol=1e-10)
    # the hand-typed model's pendulum at Eq. 12 (4 t on 7 m under 16 t)
    assert any(abs(abs(g) - _eq12(7.0, 4000.0)) < 1e-3 for g in got)


def test_linearize_command_writes_the_partitioned_model(tmp_path):
    assert main(["linearize", str(HOVER), "--out", str(tmp_path), "--quiet",
                 "--bode", "da:dydot_H", "--bode-vs", "m_L=1"]) == 0
    lin = load_linear_model(tmp_path / "hover_linear.json")
    lin2 = load_linear_model(tmp_path / "hover_linear.npz")
    assert np.array_equal(lin.A, lin2.A) and lin.states == lin2.states
    assert lin.inputs == ["dc", "db", "da", "dp"] and len(lin.outputs) == 8
    assert np.max(np.abs(lin.D)) < 1e-9                    # seed Eq. 11: D = 0
    # the load states are relative to the hook, so B_load != 0 (the seed's absolute load
    # states give B_L = 0, Eq. 9); nothing drives the swivel directly
    assert np.max(np.abs(lin.block("B", "rod"))) < 1e-9
    assert (tmp_path / "hover_bode_da_dydot_H.png").stat().st_size > 1000
    # the load pendulum shows in G_da->ydot_H as a resonance near Eq. 12 (seed Fig. 6)
    w = np.linspace(1.0, 1.6, 601)
    G = np.abs(lin.frequency_response("da", "dydot_H", w))
    assert abs(w[np.argmax(G)] - _eq12(7.0, 4000.0)) < 0.05


def test_state_space_when_python_control_is_installed():
    control = pytest.importorskip("control")
    point = load_operating_point(HOVER)
    ss = linearize(point, trim(point)).state_space()
    assert isinstance(ss, control.StateSpace)


def test_modes_sweep_reports_eq12_errors(tmp_path):
    assert main(["modes", str(HOVER), "--out", str(tmp_path), "--quiet", "--set", "aero_H=0",
                 "--set", "aero_L=0", "--sweep", "l_S=5,30"]) == 0
    doc = json.loads((tmp_path / "hover_modes.json").read_text())
    errors = [e["errors"]["pendulum"] for e in doc["sweeps"]["l_S"]]
    assert len(errors) == 2 and max(errors) < 0.01
    assert (tmp_path / "hover_sweep_l_S.png").stat().st_size > 1000


def test_flight_test_authority_and_pendulum_damping(tmp_path):
    """A short nonlinear positioning: the grid rejects a controller that saturates the cyclic,
    keeps one within authority, and damping on gives a smaller ∫|θ_P| dt than damping off."""
    for name in ("sling_load.yaml", "hover.yaml"):
        shutil.copy(STUDY / name, tmp_path / name)
    doc = yaml.safe_load((STUDY / "positioning_long.yaml").read_text())
    doc["grid"]["axes"] = [{"name": "q77", "output": "theta_P", "values": [0.35]},
                           {"name": "r22", "input": "db", "values": [0.4, 6.5]}]
    doc["grid"]["flight_test"]["t_end"] = 20.0
    doc["grid"]["flight_test"]["samples"] = 201
    doc.pop("output")
    f = tmp_path / "pos.yaml"
    f.write_text(yaml.safe_dump(doc))
    assert main(["synth", "outfb-grid", str(f), "--out", str(tmp_path), "--quiet",
                 "--without", "theta_P,thetadot_P,phi_P,phidot_P"]) == 0
    res = json.loads((tmp_path / "pos_grid.json").read_text())
    low_r, high_r = res["points"]
    assert not low_r["feasible"] and low_r["peaks"]["db_s"] >= 0.995 * 3.0
    assert high_r["feasible"] and high_r["peaks"]["db_s"] < 3.0
    assert res["best"]["weights"]["r22"] == 6.5
    cmp = res["comparison"]
    on, off = cmp["as designed"], cmp["without theta_P, thetadot_P, phi_P, phidot_P"]
    key = "th_P"
    assert on["scores"][key] < 0.7 * off["scores"][key]
    assert on["peaks"]["db_s"] < 3.0 and not on["violations"]


@pytest.mark.parametrize("edit,message", [
    ({"kind": "trim"}, "kind: operating_point"),
    ({"trim": {"free": {"th_H": 0.0}, "residuals": ["u_H", "v_H"]}}, "as many residual states"),
    ({"trim": {"free": {"nope": 0.0}, "residuals": ["u_H"]}}, "neither a state nor a constant"),
    ({"set": {"m_L": ".nan"}}, "finite"),
    ({"set": {"m_L": "heavy"}}, "a number"),
    ({"set": {"not_a_constant": 1.0}}, "is not a constant"),
    ({"problem": "missing.yaml"}, "not found"),
    ({"linearize": {"inputs": {"db": "no_such_input"}}}, "an input or constant"),
    ({"trim": {"free": {"th_H": 0.0}, "residuals": ["u_H"], "max_iter": 10 ** 9}}, "1 to 10000"),
])
def test_bad_operating_point_gives_one_clear_error(tmp_path, capsys, edit, message):
    shutil.copy(STUDY / "sling_load.yaml", tmp_path / "sling_load.yaml")
    doc = yaml.safe_load(HOVER.read_text())
    doc.update(edit)
    text = yaml.safe_dump(doc).replace("'.nan'", ".nan")
    (tmp_path / "op.yaml").write_text(text)
    assert main(["trim", str(tmp_path / "op.yaml"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


@pytest.mark.parametrize("argv,message", [
    (["trim", "HOVER", "--set", "m_L"], "NAME=NUMBER"),
    (["trim", "HOVER", "--set", "m_L=nan"], "finite"),
    (["modes", "HOVER", "--sweep", "l_S=a,b"], "NAME=V1,V2"),
    (["linearize", "HOVER", "--bode", "da"], "INPUT:OUTPUT"),
    (["linearize", "HOVER", "--check-step", "zz=0.1"], "unknown input"),
])
def test_bad_command_line_gives_one_clear_error(tmp_path, capsys, argv, message):
    argv = [str(HOVER) if a == "HOVER" else a for a in argv] + ["--out", str(tmp_path)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_trim_that_cannot_converge_is_reported(tmp_path, capsys):
    shutil.copy(STUDY / "sling_load.yaml", tmp_path / "sling_load.yaml")
    doc = yaml.safe_load(HOVER.read_text())
    doc["trim"]["max_iter"] = 1
    doc["set"]["V_kt"] = 140.0
    (tmp_path / "op.yaml").write_text(yaml.safe_dump(doc))
    assert main(["trim", str(tmp_path / "op.yaml"), "--out", str(tmp_path)]) == 2
    assert "did not converge" in capsys.readouterr().err


def _one_point_design(tmp_path: Path, **flight) -> Path:
    for name in ("sling_load.yaml", "hover.yaml"):
        shutil.copy(STUDY / name, tmp_path / name)
    doc = yaml.safe_load((STUDY / "positioning_long.yaml").read_text())
    doc["grid"]["axes"] = [{"name": "q77", "output": "theta_P", "values": [0.35]},
                           {"name": "r22", "input": "db", "values": [6.5]}]
    doc["grid"]["flight_test"]["t_end"] = 10.0
    doc["grid"]["flight_test"]["samples"] = 101
    doc["grid"]["flight_test"]["turbulence"].update(flight)
    doc.pop("output")
    f = tmp_path / "pos.yaml"
    f.write_text(yaml.safe_dump(doc, sort_keys=False))
    return f


def test_position_hold_in_turbulence_grows_with_the_gust_level(tmp_path):
    f = _one_point_design(tmp_path, levels={"weak": 0.5, "strong": 3.0}, t_end=12.0)
    assert main(["synth", "outfb-grid", str(f), "--out", str(tmp_path), "--quiet", "--turbulence"]) == 0
    tb = json.loads((tmp_path / "pos_grid.json").read_text())["turbulence"]
    key = "x_H + dx - X_trgt"
    assert 0 < tb["weak"][key]["rms"] < tb["strong"][key]["rms"]
    assert tb["weak"][key]["peak"] >= tb["weak"][key]["rms"]
    assert (tmp_path / "pos_turbulence.png").stat().st_size > 1000


def test_gusts_are_seeded_and_have_their_standard_deviation():
    from hybridsim.synth.flight_test import gauss_markov
    t, a = gauss_markov(4000.0, 0.25, 2.0, 2.0, 7)
    _, b = gauss_markov(4000.0, 0.25, 2.0, 2.0, 7)
    assert np.array_equal(a, b)
    assert np.std(a) == pytest.approx(2.0, rel=0.1)
    # lag-one correlation of a Gauss-Markov process: exp(-dt/tau)
    assert np.corrcoef(a[:-1], a[1:])[0, 1] == pytest.approx(math.exp(-0.125), abs=0.02)


@pytest.mark.parametrize("edit,message", [
    ({"levels": {}}, "at least one level"),
    ({"inputs": ["no_gust"]}, "not an input of the problem"),
    ({"levels": {"weak": -1.0}}, "a number > 0"),
    ({"levels": {"weak": 1e9}}, "below 1000"),
    ({"position": ["x_H"]}, "two (north, east)"),
])
def test_bad_turbulence_section_gives_one_clear_error(tmp_path, capsys, edit, message):
    f = _one_point_design(tmp_path, **edit)
    assert main(["synth", "outfb-grid", str(f), "--out", str(tmp_path), "--turbulence"]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_energy_criterion_is_the_integral_of_the_squares(tmp_path):
    """criterion: energy (Eq. 25) scores ∫ z² dt: checked against the traces of the same run."""
    from hybridsim.synth.inputs import load_output_feedback_problem
    f = _one_point_design(tmp_path)
    doc = yaml.safe_load(f.read_text())
    doc["grid"]["flight_test"]["criterion"] = "energy"
    f.write_text(yaml.safe_dump(doc, sort_keys=False))
    ofp = load_output_feedback_problem(f)
    ft = ofp.flight_test
    K = np.array(doc["K_y0"], float)
    r = ft.fly(K)
    key = "th_P"
    z = r.traces[key]
    assert r.scores[key] == pytest.approx(np.trapezoid(z * z, r.t), rel=1e-12)
    doc["grid"]["flight_test"]["criterion"] = "quadratic"
    f.write_text(yaml.safe_dump(doc, sort_keys=False))
    with pytest.raises(Exception, match="absolute"):
        load_output_feedback_problem(f)


def test_reference_states_between_an_event_and_its_restart(tmp_path):
    """A time that falls in the hair between a switching event and the restart after it gets
    the state there, not zeros (the digital simulation's dense output covers it)."""
    from hybridsim.tape.digital_sim import simulate
    from hybridsim.tape.problem import load_problem
    (tmp_path / "p.yaml").write_text(
        "problem: 1\npatch: auto\nstates: {x: {ic: 1.0}}\n"
        "equations: {x: '-limit(x, 0.5, 2.0)'}\nrun: {length: 2, step: 0.01}\n")
    ref = simulate(load_problem(tmp_path / "p.yaml"), 2.0)
    (te,) = [e[0] for e in ref.events]
    assert te == pytest.approx(math.log(2.0), abs=1e-8)       # x = exp(-t) reaches 0.5
    t = np.array([te, te + 5e-11, te + 1e-3])
    x = ref.states_at(t)["x"]
    assert np.all(x > 0.49)


def test_a_term_that_is_identically_zero_does_not_stop_the_build(tmp_path):
    """An input that is 0 (a gust switched off) feeds a summer through a pot: the scaling cannot
    identify its coefficient from the check points, so it is accepted, not a rank fault."""
    from hybridsim.tape.build import build_tape
    (tmp_path / "p.yaml").write_text(
        "problem: 1\npatch: auto\npatchboard: patch.yaml\n"
        "states: {x: {ic: 1.0, max: 1.0}}\ninputs: {g: '0'}\nconstants: {a: 0.5}\n"
        "define: {e: 'x - a*g'}\n"
        "equations: {x: '-e'}\nrun: {length: 2, step: 0.01}\ntime_scale: 1\n")
    res = build_tape(tmp_path / "p.yaml", tmp_path / "tape.yaml")
    assert (tmp_path / "tape.yaml").exists() and (tmp_path / "patch.yaml").exists()
    assert res is not None


@pytest.mark.parametrize("where,edit,message", [
    ("plant", {"operating_point": "nowhere.yaml"}, "not found"),
    ("plant", {"states": ["x_H", "no_state"]}, "is not in the linear model's states"),
    ("plant", {"inputs": ["db", "dq"]}, "is not in the linear model's inputs"),
    ("flight_test", {"gains": {"db": ["K_b1"], "da": ["K_a1"]}}, "one per output"),
    ("flight_test", {"limits": {"db_s": 3.0}}, "authority: number"),
    ("flight_test", {"limits": {"db_s": {"authority": ".nan"}}}, "a number > 0"),
    ("flight_test", {"set": {"not_a_constant": 1.0}}, "is not a constant"),
    ("flight_test", {"score": {}}, "at least one expression"),
    ("flight_test", {"samples": 10 ** 9}, "11 to 200001"),
])
def test_bad_design_file_gives_one_clear_error(tmp_path, capsys, where, edit, message):
    f = _one_point_design(tmp_path)
    doc = yaml.safe_load(f.read_text())
    target = doc["plant"] if where == "plant" else doc["grid"]["flight_test"]
    target.update(edit)
    f.write_text(yaml.safe_dump(doc, sort_keys=False).replace("'.nan'", ".nan"))
    assert main(["synth", "outfb-grid", str(f), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def _analog_case(tmp_path: Path, pot_resolution: str | None = "1.0e-5") -> Path:
    """sling_load_analog.yaml with its outputs in tmp_path and a 1 s dynamic check."""
    text = (STUDY / "sling_load_analog.yaml").read_text()
    text = text.replace("patchboard: ../../patchboards/auto/sling_load_analog.yaml",
                        f"patchboard: {tmp_path / 'patch.yaml'}")
    text = text.replace("tape: built/sling_load_analog.yaml", f"tape: {tmp_path / 'tape.yaml'}")
    text = text.replace("output: ../../out/sling_load_analog", f"output: {tmp_path / 'out'}")
    text = text.replace("dynamic_check: {length: 5,", "dynamic_check: {length: 1,")
    if pot_resolution is None:
        text = text.replace("autopatch: {pot_resolution: 1.0e-5}", "")
    p = tmp_path / "sling_load_analog.yaml"
    p.write_text(text)
    return p


def _analog_checks(tmp_path: Path, problem: Path):
    from hybridsim.checks.setup import setup_machine
    from hybridsim.digital.console import analog_from_tape
    from hybridsim.tape.build import build_tape
    from hybridsim.tape.runtape import load_tape
    res = build_tape(problem, tmp_path / "tape.yaml")
    tape = load_tape(res.tape_path)
    return res, setup_machine(tape, analog_from_tape(tape), None, out_dir=tmp_path / "chk")


def test_analog_check_case_passes_static_and_dynamic_checks(tmp_path):
    res, rep = _analog_checks(tmp_path, _analog_case(tmp_path))
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed, rep.dynamic.errors
    assert max(rep.dynamic.errors.values()) <= 0.5
    # the sling tension the static check expects, from the stand-in's numbers by hand:
    # c_S = EA/l_S, l_0 = l_S - m_L g / c_S, d_S = 2 zeta sqrt(c_S m_red) at the check ICs
    c_s = 5.0e6 / 7.0
    l_0 = 7.0 - 4000.0 * 9.81 / c_s
    d_s = 2 * 0.05 * math.sqrt(c_s * 4000.0 * 16000.0 / 20000.0)
    dx, dy, dz, du, dv, dw = 0.8, -0.6, 7.0, 0.3, 0.25, 0.05
    ls = math.sqrt(dx * dx + dy * dy + dz * dz)
    f_s = c_s * (ls - l_0) + d_s * (dx * du + dy * dv + dz * dw) / ls
    built = yaml.safe_load(res.tape_path.read_text())
    scale = built["scaling"]["signals"]["F_S"]["scale"]
    assert built["static_check"]["expected"]["F_S"]["output"] * scale == pytest.approx(f_s, rel=1e-9)
    assert main(["run", str(res.tape_path), "--out", str(tmp_path / "run"), "--quiet"]) == 0


def test_analog_check_case_with_four_digit_pots_fails_on_the_sling_tension(tmp_path):
    """The reason for 5-digit settings: F_S = c_S*Ls - c_S*l_0 cancels ~30:1, so 1e-4 pot
    rounding exceeds the static check's 1e-3 MU in the sling tension."""
    _, rep = _analog_checks(tmp_path, _analog_case(tmp_path, pot_resolution=None))
    assert not rep.static.passed
    assert "F_S" in rep.static.failed_ids
