"""The reentry study (seed 000 §4-§6.2): data preprocessor, synthesised aero gains, delay()."""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from hybridsim.tape.digital_sim import simulate
from hybridsim.cli import main
from hybridsim.errors import ExpressionError, InputError, TableError
from hybridsim.synth.inputs import read_table_csv
from hybridsim.tape.expressions import parse
from hybridsim.tape.preprocess import coefficient_tables, load_vehicle, preprocess
from hybridsim.tape.problem import problem_from_mapping
from hybridsim.yamlio import parse_yaml

STUDY = Path(__file__).resolve().parents[1] / "runtapes" / "reentry"


@pytest.fixture()
def study(tmp_path: Path) -> Path:
    for name in ("vehicle.yaml", "trajectory.csv", "gains.yaml"):
        shutil.copy(STUDY / name, tmp_path / name)
    return tmp_path


# ---------------------------------------------------------------- preprocessor

def test_coefficients_against_their_formulas(study: Path) -> None:
    vd, K, path = preprocess(study / "vehicle.yaml")
    assert path.exists() and len(K["t"]) == 396 and K["t"][1] - K["t"][0] == 1.0
    m, S, b, c = 45000.0, 400.0, 30.0, 25.0
    Ix, Iy, Iz, Ixz = 2.007e6, 1.41e7, 1.33e7, 2.0e5
    traj = read_table_csv(study / "trajectory.csv")
    mach_tab = [1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0]
    # t = 100 s is a trajectory knot (every 5 s): the values are the CSV's own
    row = {k: v[traj["t"] == 100.0][0] for k, v in traj.items()}
    i = 100
    qS, V = row["qbar"] * S, row["V"]
    cma = np.interp(row["mach"], mach_tab, [-0.10, -0.085, -0.065, -0.055, -0.045, -0.040, -0.040])
    assert K["K3"][i] == pytest.approx(qS * c * cma / Iy, rel=1e-9)
    cla = np.interp(row["mach"], mach_tab, [1.60, 1.50, 1.25, 1.05, 0.92, 0.86, 0.84])
    assert K["K1"][i] == pytest.approx(-qS * cla / (m * V), rel=1e-9)
    assert K["K8"][i] == pytest.approx(math.sin(math.radians(row["alpha0"])), rel=1e-12)
    assert K["K10"][i] == pytest.approx(9.80665 * math.cos(math.radians(row["gamma0"])) / V, rel=1e-9)
    # the primed roll damping folds in N_p through I_xz (Eqs. 4.1-13 to 4.1-15)
    clp = np.interp(row["mach"], mach_tab, [-0.70, -0.65, -0.60, -0.55, -0.50, -0.45, -0.45])
    cnp = np.interp(row["mach"], mach_tab, [-0.50, -0.45, -0.40, -0.35, -0.30, -0.25, -0.25])
    Lp = qS * b * b / (2 * V) * clp / Ix
    Np = qS * b * b / (2 * V) * cnp / Iz
    D = 1 - Ixz ** 2 / (Ix * Iz)
    assert K["K13"][i] == pytest.approx((Lp + Ixz / Ix * Np) / D, rel=1e-9)
    assert K["K18"][i] == pytest.approx((Np + Ixz / Iz * Lp) / D, rel=1e-9)
    # pitch jets: 3000 N at 25 m on I_y = 1.41e7 -> 0.3048 deg/s^2 (the seed's ~0.005 rad/s^2)
    assert K["K6"][0] == pytest.approx(math.degrees(3000 * 25 / Iy), rel=1e-12)
    assert K["K6"][0] == pytest.approx(0.304765, abs=1e-6)
    # straight lines between trajectory knots: t = 102 s is 2/5 of the way from 100 to 105
    nxt = {k: v[traj["t"] == 105.0][0] for k, v in traj.items()}
    assert K["qbar"][102] == pytest.approx(0.6 * row["qbar"] + 0.4 * nxt["qbar"], rel=1e-12)
    # the CSV the tape builder and synth read carries the same numbers
    cols = read_table_csv(path)
    assert np.allclose(cols["K3"], K["K3"], rtol=1e-15, atol=0)


def test_problem_file_jet_constants_match_the_preprocessor() -> None:
    """The study's problem file carries the constant jet coefficients the preprocessor gives."""
    from hybridsim.tape.problem import load_problem
    K = coefficient_tables(load_vehicle(STUDY / "vehicle.yaml"))
    prob = load_problem(STUDY / "reentry.yaml")
    for k in ("K6", "K22", "K23", "K24", "K25"):
        assert prob.constants[k] == pytest.approx(float(K[k][0]), rel=2e-6), k


@pytest.mark.parametrize("edit, cls, words", [
    (("I_xz: {value: 2.0e5", "I_xz: {value: 9.0e6"), InputError, "I_xz^2"),
    ((', source: "seed §6.2 hypothetical vehicle (I_y = 1.41e7)"', ""), InputError, "source"),
    (("C_m_q:     [-2.4,", "C_m_q:     [nan,"), TableError, "C_m_q"),
    (("C_m_q:     [-2.4,", "C_m_q:     [1e30,"), TableError, "C_m_q"),
    (("update_interval: 1.0", "update_interval: 0.7"), InputError, "does not divide"),
    (("length: 395.0", "length: 500.0"), TableError, "covers"),
    (("thrust_N: 3000.0, arm_m: 25.0, source: \"chosen (nose", "thrust_N: nan, arm_m: 25.0, source: \"chosen (nose"),
     InputError, "thrust_N"),
])
def test_bad_vehicle_file(study: Path, edit, cls, words) -> None:
    f = study / "vehicle.yaml"
    text = f.read_text()
    assert edit[0] in text
    f.write_text(text.replace(edit[0], edit[1], 1))
    with pytest.raises(cls) as exc:
        load_vehicle(f)
    assert words in str(exc.value) and ("vehicle.yaml" in str(exc.value) or "trajectory.csv" in str(exc.value))


def test_preprocess_command(study: Path, capsys) -> None:
    out = study / "k.csv"
    assert main(["preprocess", str(study / "vehicle.yaml"), "-o", str(out), "--quiet"]) == 0
    assert read_table_csv(out)["K5"].size == 396
    assert main(["preprocess", str(study / "missing.yaml")]) == 2


# ---------------------------------------------------------------- synthesised aero gains

def _closed_loop(K: dict, G: dict, i: int, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Longitudinal and lateral closed loops at point i, with first-order actuators (tau)."""
    long = np.array([[K["K1"][i], 1.0, K["K2"][i]],
                     [K["K3"][i], K["K4"][i], K["K5"][i]],
                     [-G["K_alpha"][i] / tau, -G["K_q"][i] / tau, -1.0 / tau]])
    # states beta, p, r, phi, da, dr; da = -(Kba b + Kpa p + Kpha phi), dr = -(Kbr b + Krr r + Kphr phi)
    A = np.zeros((6, 6))
    A[0, :4] = [K["K7"][i], K["K8"][i], K["K9"][i], K["K10"][i]]
    A[0, 5] = K["K11"][i]
    A[1, :3] = [K["K12"][i], K["K13"][i], K["K14"][i]]
    A[1, 4:] = [K["K15"][i], K["K16"][i]]
    A[2, :3] = [K["K17"][i], K["K18"][i], K["K19"][i]]
    A[2, 4:] = [K["K20"][i], K["K21"][i]]
    A[3, 1] = 1.0
    A[4, :4] = [-G["K_beta_a"][i] / tau, -G["K_p_a"][i] / tau, 0.0, -G["K_phi_a"][i] / tau]
    A[4, 4] = -1.0 / tau
    A[5, :4] = [-G["K_beta_r"][i] / tau, 0.0, -G["K_r_r"][i] / tau, -G["K_phi_r"][i] / tau]
    A[5, 5] = -1.0 / tau
    return np.linalg.eigvals(long), np.linalg.eigvals(A)


def test_synthesised_aero_gains_stable_at_every_table_point(study: Path) -> None:
    """synth gains on the preprocessor's table.  With ideal actuators every point's closed
    loop has the requested short period and a stable lateral loop; with the 0.1 s actuators
    the tape adds (which the synthesis ignores) both loops are stable from 220 s on (early,
    the large rate gains that weak surfaces need are destabilised by the lag; the jets
    carry the vehicle there)."""
    _, K, _ = preprocess(study / "vehicle.yaml")
    assert main(["synth", "gains", str(study / "gains.yaml"), "--out", str(study / "g")]) == 0
    G = read_table_csv(next((study / "g").glob("*.csv")))
    assert G["t"].size == K["t"].size
    worst_long, worst_lat, worst_ideal = -np.inf, -np.inf, -np.inf
    for i in range(K["t"].size):
        lam_long, lam_lat = _closed_loop(K, G, i, tau=0.1)
        if K["t"][i] >= 220.0:
            worst_long = max(worst_long, lam_long.real.max())
            worst_lat = max(worst_lat, lam_lat.real.max())
        _, lam_ideal = _closed_loop(K, G, i, tau=1e-6)
        worst_ideal = max(worst_ideal, np.sort(lam_ideal.real)[-1])
        # ideal actuators: the requested short period (zeta 0.7, omega_sp column)
        Ac = np.array([[K["K1"][i] - K["K2"][i] * G["K_alpha"][i], 1.0 - K["K2"][i] * G["K_q"][i]],
                       [K["K3"][i] - K["K5"][i] * G["K_alpha"][i], K["K4"][i] - K["K5"][i] * G["K_q"][i]]])
        lam = np.linalg.eigvals(Ac)
        w = K["omega_sp"][i]
        assert np.allclose(sorted(lam.imag), [-w * math.sqrt(1 - 0.49), w * math.sqrt(1 - 0.49)], atol=1e-9)
        assert np.allclose(lam.real, -0.7 * w, atol=1e-9)
    assert (worst_long, worst_lat, worst_ideal) < (0, 0, 0) and max(worst_long, worst_lat, worst_ideal) < 0, (worst_long, worst_lat, worst_ideal)


# ---------------------------------------------------------------- delay() in the digital simulation

def _problem(tmp_path: Path, equations: dict, length: float = 3.0):
    pb = tmp_path / "pb.yaml"
    pb.write_text("patchboard: x\ncomponents:\n  - {id: x, type: integrator, inputs: [x]}\n")
    text = ("problem: 1\npatchboard: pb.yaml\nstates: {x: {ic: 0.0}, v: {ic: 0.0}}\n"
            f"equations: {{x: \"{equations['x']}\", v: \"{equations['v']}\"}}\n"
            f"run: {{length: {length}, step: 0.01}}\n")
    f = tmp_path / "p.yaml"
    f.write_text(text)
    return problem_from_mapping(parse_yaml(text, str(f)), str(f))


def test_delayed_step_in_the_digital_simulation(tmp_path: Path) -> None:
    # v' = u(t - 0.5) with u a unit step at t = 1: v = t - 1.5 after 1.5 s, x = (t - 1.5)^2/2
    prob = _problem(tmp_path, {"x": "v", "v": "delay(switch(t - 1, 1, 0), 0.5)"})
    s = simulate(prob).states_at([1.4, 2.0, 3.0])
    assert np.allclose(s["v"], [0.0, 0.5, 1.5], atol=1e-9)
    assert np.allclose(s["x"], [0.0, 0.125, 1.125], atol=1e-9)


def test_delayed_relay_limit_cycle_in_the_digital_simulation(tmp_path: Path) -> None:
    # a bang-bang loop x'' = -sign(x) through a delay T keeps a limit cycle; without the
    # delay and with the rate in the switching line it settles (relay with dead band)
    delayed = _problem(tmp_path, {"x": "v", "v": "delay(relay(-(x + 2*v), 0.05, 0.01, 1), 0.3)"}, 30.0)
    prompt = _problem(tmp_path, {"x": "v", "v": "relay(-(x + 2*v), 0.05, 0.01, 1)"}, 30.0)
    for prob, ic in ((delayed, 1.0), (prompt, 1.0)):
        prob.states["x"].ic = ic
    ref_d, ref_p = simulate(delayed), simulate(prompt)
    late_d = [e for e in ref_d.events if e[0] > 20.0]
    late_p = [e for e in ref_p.events if e[0] > 20.0]
    assert len(late_d) > len(late_p)
    env = ref_p.states_at([30.0])
    assert abs(env["x"][0]) < 0.1


def test_delay_time_must_be_a_number() -> None:
    with pytest.raises(ExpressionError, match="delay time"):
        parse("delay(x, T)", known={"x", "T"})
    with pytest.raises(ExpressionError, match="2 arguments"):
        parse("delay(x)", known={"x"})
    assert parse("delay(x, 0.2)", known={"x"})({"x": 3.0}) == 3.0   # no history: at rest


# ---------------------------------------------------------------- blending logic (Eq. 4.2-24)
def _blending(tmp_path: Path, mixed: int):
    """One pitch axis, rigid body: q' = Ke*aero + Kj*jet, theta' = q, propellant w' = jet^2.
    The aero command dc = Kth*(thc - theta) - Kq*q saturates at dmax on a 5 deg step.
    Single-control-system logic (Fig. 4.2-7a): the surface while |dc| <= dmax, else the
    jets alone (the surface off).  Mixed logic (Fig. 4.2-7b): the surface always, limited
    at dmax, and the jets for the command beyond the limit (|dc| - dmax > d0)."""
    dc = "(Kth*(thc - th) - Kq*q)"
    single_jet = f"relay({dc}, dmax, h, 1)"
    mixed_jet = f"relay({dc}, dmax + d0, h, 1)"
    jet = f"({mixed}*{mixed_jet} + {1 - mixed}*{single_jet})"
    aero = f"limit({dc}, -dmax, dmax)*({mixed} + {1 - mixed}*(1 - {single_jet}*{single_jet}))"
    text = ("problem: 1\npatchboard: pb.yaml\n"
            "states: {th: {ic: 0.0}, q: {ic: 0.0}, w: {ic: 0.0}}\n"
            # Ke*dmax = 0.5 deg/s^2 of surface, Kj = 0.3 deg/s^2 of jets (K6 of the stand-in)
            "constants: {Ke: 0.05, Kj: 0.3, dmax: 10.0, d0: 0.5, h: 0.2, Kth: 4.0, Kq: 6.0, thc: 5.0}\n"
            f"equations: {{th: \"q\", q: \"Ke*{aero} + Kj*{jet}\", w: \"{jet}*{jet}\"}}\n"
            "run: {length: 40.0, step: 0.01}\n")
    (tmp_path / "pb.yaml").write_text("patchboard: x\ncomponents:\n  - {id: x, type: integrator, inputs: [x]}\n")
    f = tmp_path / f"blend{mixed}.yaml"
    f.write_text(text)
    prob = problem_from_mapping(parse_yaml(text, str(f)), str(f))
    return simulate(prob).states_at([20.0, 40.0])


def test_mixed_blending_uses_less_propellant_than_single_on_a_saturating_command(tmp_path: Path) -> None:
    single = _blending(tmp_path, 0)
    mixed = _blending(tmp_path, 1)
    # both logics bring the 5 deg step in (seed 4.2: the same performance) ...
    for s in (single, mixed):
        assert abs(s["th"][-1] - 5.0) < 0.05 and abs(s["q"][-1]) < 0.05
    # ... the mixed logic with the surface still working at its limit: less jet firing time
    # (seed 7.2: mixed operation saves propellant where both systems are effective)
    assert single["w"][-1] > 0.5 and mixed["w"][-1] > 0.0
    assert mixed["w"][-1] < 0.8 * single["w"][-1]
    # no firing after the transient: the saving is not a late limit cycle of either
    assert single["w"][-1] - single["w"][0] < 1e-9 and mixed["w"][-1] - mixed["w"][0] < 1e-9


# ---------------------------------------------------------------- three-axis phase plane
from hybridsim.synth.phase_plane import PhasePlaneDesign, simulate as simulate_axis  # noqa: E402
from hybridsim.synth.phase_plane_axes import inertia_matrix, simulate_axes  # noqa: E402


def _designs(levels: dict, delay: float = 0.0, compensate: bool = False) -> dict:
    return {a: PhasePlaneDesign(levels=(lv,), dead_band=0.0087, hysteresis=0.0017, rate_dead_band=1e-4,
                                delay=delay, compensate=compensate) for a, lv in levels.items()}


def test_uncoupled_axes_are_three_one_axis_phase_planes() -> None:
    I = inertia_matrix(2.007e6, 1.41e7, 1.33e7, 0.0)
    levels = {"x": 0.006, "y": 0.0053, "z": 0.0056}
    e0 = {"x": 0.1, "y": -0.08, "z": 0.05}
    for delay, comp in ((0.0, False), (0.14, False), (0.14, True)):
        ds = _designs(levels, delay, comp)
        run = simulate_axes(ds, I, e0, t_end=40.0, dt=0.01)
        for k, a in enumerate("xyz"):
            one = simulate_axis(ds[a], e0[a], 0.0, 40.0, 0.01)
            assert run.axes[a].pulses == one.pulses
            assert np.allclose(run.axes[a].e1, one.e1, rtol=0, atol=1e-12)
            assert run.axes[a].impulse == pytest.approx(one.impulse * np.diag(I)[k], rel=1e-12)


def test_a_roll_jet_alone_accelerates_yaw_by_ixz_over_iz() -> None:
    # Eqs. 4.1-4/4.1-6: I_x p' - I_xz r' = L, I_z r' - I_xz p' = 0  ->  r'/p' = I_xz/I_z
    I = inertia_matrix(2.007e6, 1.41e7, 1.33e7, 2.0e5)
    ds = _designs({"x": 0.006, "y": 0.0053, "z": 0.0056})
    ds["z"] = PhasePlaneDesign(levels=(0.0056,), dead_band=1.0, rate_dead_band=1.0)   # yaw jets never fire
    run = simulate_axes(ds, I, {"x": 0.1, "y": 0.0, "z": 0.0}, t_end=2.0, dt=0.01)
    assert run.axes["x"].pulses == 1 and run.axes["z"].pulses == 0
    ratio = run.axes["z"].e2[1:] / run.axes["x"].e2[1:]
    assert np.allclose(ratio, 2.0e5 / 1.33e7, rtol=1e-12)
    # the roll rate from L over the effective inertia (I_x I_z - I_xz^2)/I_z
    L = 0.006 * 2.007e6
    assert run.axes["x"].e2[-1] == pytest.approx(-L * 2.0 * 1.33e7 / (2.007e6 * 1.33e7 - 4e10), rel=1e-12)


def test_delay_compensation_removes_the_limit_cycle_and_saves_propellant(tmp_path: Path) -> None:
    import json
    src = (STUDY / "phaseplane_10deg.yaml").read_text().replace("t_end: 90", "t_end: 60")
    f = tmp_path / "pp.yaml"
    f.write_text(src)
    assert main(["synth", "phaseplane", str(f), "--out", str(tmp_path), "--quiet"]) == 0
    runs = json.loads((tmp_path / "pp_phaseplane.json").read_text())["runs"]
    none, unc, comp = (runs[k] for k in ("no delay", "delay 0.14 s, uncompensated", "delay 0.14 s, compensated"))
    for axis in ("roll", "pitch", "yaw"):
        assert unc["axes"][axis]["limit_cycle"] and not comp["axes"][axis]["limit_cycle"]
        assert not none["axes"][axis]["limit_cycle"]
        assert abs(comp["axes"][axis]["final_error_rad"]) < 0.0087
    assert comp["propellant_total"] < 0.3 * unc["propellant_total"]
    assert comp["propellant_total"] == pytest.approx(none["propellant_total"], rel=0.02)
    # propellant = impulse / (arm * Isp), per axis
    assert comp["axes"]["roll"]["propellant"] == pytest.approx(comp["axes"]["roll"]["impulse_torque_s"] / (6 * 290))


@pytest.mark.parametrize("old, new, words", [
    ("xz: 2.0e5}", "xz: 2.0e7}", ["I_xz", "positive definite"]),
    ("torques: {x: 12000.0, y: 75000.0, z: 75000.0}", "torques: {x: 12000.0, y: 75000.0}", ["missing key 'z'"]),
    ("isp: 290.0", "isp: .nan", ["'isp'", "a number"]),
    ("isp: 290.0", "isp: -290.0", ["'isp'"]),
    ("arms: {x: 6.0, y: 25.0, z: 25.0}", "arms: {x: 6.0, y: 25.0, z: 25.0, w: 1.0}", ["unknown key 'w'"]),
    ("kind: phase_plane_axes", "kind: phase_plane_axes\nwhatever: 1", ["unknown key 'whatever'"]),
])
def test_bad_three_axis_phase_plane_files(tmp_path: Path, capsys, old, new, words) -> None:
    src = (STUDY / "phaseplane_10deg.yaml").read_text()
    assert old in src
    f = tmp_path / "pp.yaml"
    f.write_text(src.replace(old, new))
    assert main(["synth", "phaseplane", str(f), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.replace("\n", " ")
    assert "pp.yaml" in err and "line" in err and "Traceback" not in err
    for w in words:
        assert w in err, err


# ---------------------------------------------------------------- the auto-patched tape against the hand patch
def _problem_units(tape, res) -> dict[str, np.ndarray]:
    """Every integrator's trace in the problem's units, by the state it represents."""
    sc = tape.sections["scaling"]["signals"]
    out = {}
    for c in tape.patch.integrators:
        rep = c.notes["represents"]
        sgn, name = (-1.0, rep[1:]) if rep.startswith("-") else (1.0, rep)
        out[name] = sgn * float(sc[c.id]["scale"]) * np.asarray(res.trace[c.id])
    return out


def test_auto_patched_tape_passes_its_checks_and_agrees_with_the_hand_patch():
    """The study's main tape is auto-patched from reentry.yaml; the hand patch of the same
    problem (built/reentry_hand.yaml) is the comparison.  Both pass static and dynamic checks;
    over the dynamic check's 0-50 s their states agree within 0.2 % of full scale, and over the
    whole 395 s the propellant per axis within 1e-6 relative (measured: 14 digits; the two
    patches realise the same coefficients, their jets fire on the same steps)."""
    from hybridsim import api
    from hybridsim.tape.runtape import load_tape
    built = STUDY / "built"
    runs = {}
    for name in ("reentry.yaml", "reentry_hand.yaml"):
        tape = load_tape(built / name)
        tape.run.record = list(tape.patch.components)     # J_hyd reads the surface rates
        res = api.run(tape, unpaced=True, checks=True)
        assert res.setup.static.passed and res.setup.dynamic.passed, name
        runs[name] = (tape, res)
    (ta, ra), (th, rh) = runs["reentry.yaml"], runs["reentry_hand.yaml"]
    assert ta.sections.get("autopatch") and not th.sections.get("autopatch")
    assert np.array_equal(ra.t, rh.t)
    a, h = _problem_units(ta, ra), _problem_units(th, rh)
    assert set(a) == set(h)
    early = ra.t <= 50.0 + 1e-9
    maxima = {s: float(v["max"]) for s, v in ta.sections["scaling"]["maxima"].items()}
    worst = {s: float(np.max(np.abs(a[s][early] - h[s][early]))) / maxima[s] * 100 for s in a}
    assert max(worst.values()) < 0.2, worst
    for w in ("wy", "wx", "wz"):
        assert a[w][-1] > 10.0 and abs(a[w][-1] - h[w][-1]) <= 1e-6 * h[w][-1], (w, a[w][-1], h[w][-1])
    # J_hyd (seed 4.4.3-4.4.4, 340-395 s) on the automatic patch's named surface rates (dedot,
    # drdot) against the hand patch's rate limiters (lde, ldr): two patches, one quantity
    study = _study_script()
    assert study.surface_signals(ta)["elevon_rate"].endswith("*dedot")
    assert study.surface_signals(th)["elevon_rate"].endswith("*lde")
    ja, jh = study.j_hyd(ta, ra.trace), study.j_hyd(th, rh.trace)
    assert ja["J_hyd"] > 50.0
    # measured: 108.292 against 108.310 s (1.7e-4: the peak elevon rate over 340-395 s, a
    # derivative of states that agree to ~1e-4 of full scale); stated tolerance 5e-4 of J_hyd,
    # for the whole and for each part (the rudder's 0.0092 s differs by 6e-6 s)
    for k in ("J_hyd", "elevon_rate", "elevon", "rudder_rate"):
        assert abs(ja[k] - jh[k]) <= 5e-4 * jh["J_hyd"], (k, ja, jh)


def _study_script():
    """runtapes/reentry/study.py as a module (its J_hyd and blending-study helpers)."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("reentry_study_script", STUDY / "study.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_saturating_commands_mixed_blending_saves_propellant_in_every_axis():
    """Seed 7.2 on the study's own tape (reentry_saturating.yaml: pitch 20 deg, bank 30 deg and
    yaw-rate 3 deg/s commands, each surface command 1.4-2x its limit): built with the single and
    with the mixed logic, the same patch; on the console (after static and dynamic checks)
    the mixed logic uses less propellant in each axis, and each axis's propellant is within 2 %
    of the digital simulation of the same logic (stairstep coefficients, as the DACs)."""
    from hybridsim import api
    from hybridsim.tape.problem import load_problem
    from hybridsim.tape.runtape import load_tape
    W, ref, keys = {}, {}, {}
    for logic, name, sets in (("single", "reentry_saturating.yaml", []),
                              ("mixed", "reentry_saturating_mixed.yaml", ["mixed=1"])):
        tape = load_tape(STUDY / "built" / name)
        keys[logic] = (tape.raw.get("patchboard"), tape.patch.wiring_key())
        res = api.run(tape, unpaced=True, checks=True)
        assert res.setup.static.passed and res.setup.dynamic.passed, logic
        sc = tape.sections["scaling"]["signals"]
        W[logic] = {w: float(res.trace[w][-1]) * float(sc[w]["scale"]) for w in ("wy", "wx", "wz")}
        # the APS is off from 240 s: the propellant is final by then.  rtol 1e-7 against a 2 %
        # tolerance (the problem's 1e-10 gives the same propellant to 7 digits, at 1.6x the time)
        prob = load_problem(STUDY / "reentry_saturating.yaml", sets=sets)
        sim = simulate(prob, 241.0, hold=1.0, rtol=1e-7, atol=1e-9)
        ref[logic] = {w: float(v[0]) for w, v in sim.states_at([241.0]).items() if w in W[logic]}
        for w in W[logic]:
            assert W[logic][w] == pytest.approx(ref[logic][w], rel=0.02), (logic, w, W[logic][w], ref[logic][w])
    assert keys["single"] == keys["mixed"]
    for w in ("wy", "wx", "wz"):
        assert W["single"][w] > 5.0 and W["mixed"][w] < 0.8 * W["single"][w], (w, W)


def test_j_hyd_on_a_tape_without_surface_rates_is_one_clear_error():
    from types import SimpleNamespace
    study = _study_script()
    tape = SimpleNamespace(file="t.yaml", sections={"scaling": {"signals": {"de": {"scale": 25.0}}}},
                           patch=SimpleNamespace(components={"de": None}))
    with pytest.raises(InputError) as exc:
        study.hydraulic_terms(tape)
    assert "t.yaml" in str(exc.value) and "elevon rate" in str(exc.value) and "dedot, lde" in str(exc.value)
