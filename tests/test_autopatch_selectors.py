"""Automatic patching of what the reentry study needs: transport delays, named signals at a
given scale (``define: {e: {expr, max}}``), signals kept at + sign, pots named after their
constant, selectors that change data and not wiring (``autopatch: {adjustable}``,
``tape build --set``), a hand patch for an auto-patched problem (``--patch FILE``), and the
optimum rebuilt at its tape's own time scale."""
from __future__ import annotations

import numpy as np
import pytest

from hybridsim import api
from hybridsim.tape.digital_sim import simulate
from hybridsim.cli import main
from hybridsim.machine import load_patchboard
from hybridsim.report.pot_listing import dac_note
from hybridsim.tape.build import build_tape
from hybridsim.tape.problem import load_problem
from hybridsim.tape.runtape import load_tape

from test_autopatch import _check, write_problem


def test_delayed_relay_loop_through_a_delay_element(tmp_path):
    # x'' = -0.5 relay(x + 2 v) (t - 0.3) - c v: the valve-delay loop of the reentry jets
    vdot = "-0.5*delay(relay(x + 2*v, 0.05, 0.01, 1), 0.3) - c*v"
    p = write_problem(tmp_path, vdot=vdot, length=6.0)
    res = build_tape(p, tmp_path / "t.yaml")
    patch = load_patchboard(res.problem.patchboard)
    (d,) = patch.of_kind("delay")
    assert d.params["time"] == 0.3 and patch[d.ports["input"].source].kind == "relay"
    assert res.autopatch.counts["delay"] == 1
    # the static check's ICs (x 0.5, v -0.4 of full scale) fire the relay: the delay is checked
    # at rest (its line full of the relay's output), as the equations' delay() without history
    tape = load_tape(res.tape_path)
    assert abs(tape.sections["static_check"]["expected"][d.id]["output"]) == 0.5
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed, rep.static.failed_ids
    # against the event-exact digital simulation: relays sampled at the step start (h = 2 ms)
    assert max(rep.dynamic.errors.values()) < 1.0, rep.dynamic.errors
    # the delay matters: without it the loop's response differs
    (tmp_path / "plain").mkdir()
    plain = load_problem(write_problem(tmp_path / "plain", vdot="-0.5*relay(x + 2*v, 0.05, 0.01, 1) - c*v"))
    a = simulate(res.problem).states_at([6.0])["x"][0]
    assert abs(simulate(plain).states_at([6.0])["x"][0] - a) > 0.05


def test_a_relay_feeding_a_delay_switches_to_half_scale(tmp_path):
    # the delay's cubic interpolation overshoots a jump: the relay leaves it headroom
    p = write_problem(tmp_path, vdot="-w2*x - c*v + 0.5*delay(relay(x, 0.1, 0.02, 1), 0.2)")
    res = build_tape(p, tmp_path / "t.yaml")
    patch = load_patchboard(res.problem.patchboard)
    (r,) = patch.of_kind("relay")
    assert abs(r.params["magnitude"]) == 0.5 and float(r.notes["scale"]) == 2.0
    assert _check(res.tape_path, tmp_path).static.passed


def test_scaled_define_positive_sign_and_pots_named_after_their_constant(tmp_path):
    extra = ('define: {e: {expr: "x - 0.5*v", max: 2.0}}\n'
             "autopatch: {positive: [e]}")
    p = write_problem(tmp_path, vdot="-w2*e - c*v", extra=extra)
    res = build_tape(p, tmp_path / "t.yaml")
    patch = load_patchboard(res.problem.patchboard)
    e = patch["e"]
    assert e.kind == "summer" and e.notes["represents"] == "e" and float(e.notes["scale"]) == 2.0
    # w2 and c each realised by one pot: the pot carries the constant's name
    assert patch["w2"].kind == "pot" and patch["w2"].notes["realises"] == "w2"
    assert patch["c"].kind == "pot"
    tape = load_tape(res.tape_path)
    # w2 = 4 on e (2 units per MU) into v (2 per MU) at rate r and beta 10: 4*2*10/(2*r*gain)
    rate = tape.params["v"]["rate"] if "v" in tape.params else None
    gain = next(w.gain for w in patch["v" if "v" in patch.components else "negv"].inputs if w.source == "w2")
    rate = rate or float(res.scaling.rates["v" if "v" in patch.components else "negv"])
    assert tape.pots["w2"] == pytest.approx(4.0 * 2.0 * 10 / (2.0 * rate * gain), rel=1e-12)
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed and rep.dynamic.passed, (rep.static.failed_ids, rep.dynamic.errors)


def test_positive_keeps_a_state_at_plus_sign(tmp_path):
    # w' = jet^2 with the jet also driving v (the reentry's propellant integrators): the
    # cheapest patch makes -w; 'positive' asks for +w (an inverter on the jet)
    ids = {}
    for extra in ("", "autopatch: {positive: [w]}"):
        p = write_problem(tmp_path, extra=extra)
        text = p.read_text().replace("  v: {ic: 0.0, max: 2.0}", "  v: {ic: 0.0, max: 2.0}\n  w: {ic: 0.0, max: 5.0}")
        text = text.replace('  v: "-w2*x - c*v"\n', '  v: "-w2*x - c*v + 0.3*relay(x, 0.1, 0.02, 1)"\n'
                            '  w: "relay(x, 0.1, 0.02, 1)*relay(x, 0.1, 0.02, 1)"\n')
        p.write_text(text)
        res = build_tape(p, tmp_path / "t.yaml")
        patch = load_patchboard(res.problem.patchboard)
        ids[extra] = ({c.id for c in patch.integrators}, res.autopatch.inverters)
        assert _check(res.tape_path, tmp_path).static.passed
    (plain, inv0), (pos, inv1) = ids.values()
    assert "negw" in plain and "w" in pos and "w" not in plain, ids
    assert inv1 == inv0 + 1


# three rigid axes, each with a surface (limited command, first-order actuator, rate limit) and
# jets on a switching line, blended as reentry.yaml does (Eq. 4.2-24): pitch (e), roll (a), yaw
# (r); per-axis selectors blend_e/_a/_r following 'blend', single_* = blend_* (1 - mixed)
AXIS = {"e": dict(x="th", v="q", ic=-5.0, Ke=0.05, Kj=0.3, dmax=10.0, Kx=4.0, Kv=6.0, kr=2.0),
        "a": dict(x="ph", v="p", ic=6.0, Ke=0.08, Kj=0.34, dmax=8.0, Kx=3.0, Kv=5.0, kr=1.8),
        "r": dict(x="ps", v="r", ic=-4.0, Ke=0.04, Kj=0.32, dmax=12.0, Kx=5.0, Kv=7.0, kr=2.2)}


def selector_problem(mixed: float) -> str:
    st, co, de, eq = [], [], [], []
    for k, a in AXIS.items():
        x, v = a["x"], a["v"]
        st += [f"  {x}: {{unit: deg, ic: {a['ic']}, max: 10.0}}", f"  {v}: {{unit: deg/s, ic: 0.0, max: 5.0}}",
               f"  d{k}: {{unit: deg, ic: 0.0, max: 20.0}}", f"  w{k}: {{unit: s, ic: 0.0, max: 50.0}}"]
        co += [f"  Ke{k}: {a['Ke']}", f"  Kj{k}: {a['Kj']}", f"  dmax{k}: {a['dmax']}", f"  Kx{k}: {a['Kx']}",
               f"  Kv{k}: {a['Kv']}", f"  kr{k}: {a['kr']}", f"  blend_{k}: \"blend\"",
               f"  single_{k}: \"blend_{k}*(1 - mixed)\""]
        de += [f"  c{k}: \"-Kx{k}*{x} - Kv{k}*{v}\"", f"  sat{k}: \"relay(c{k}, dmax{k}, hb, 1)**2\"",
               f"  u{k}: {{expr: \"-(kp*{x} + kr{k}*{v})*(1 - blend_{k} + blend_{k}*sat{k})\", max: 50.0}}",
               f"  jet{k}: \"relay(u{k}, db, hj, 1)\""]
        eq += [f"  {x}: \"{v}\"", f"  {v}: \"Ke{k}*d{k} + Kj{k}*jet{k}\"",
               f"  d{k}: \"limit((limit(c{k}, -dmax{k}, dmax{k})*(1 - single_{k}*sat{k}) - d{k})/tau, -rate, rate)\"",
               f"  w{k}: \"jet{k}*jet{k}\""]
    adj = ", ".join(["blend"] + [f"blend_{k}" for k in AXIS] + [f"single_{k}" for k in AXIS])
    return "\n".join([
        "problem: 1", "name: three axes, aero/APS blending", "patch: auto", "patchboard: blend_patch.yaml",
        f"autopatch: {{adjustable: [{adj}], positive: [we, wa, wr]}}", "states:", *st, "constants:",
        "  tau: 0.1", "  rate: 20.0", "  kp: 1.0", "  db: 0.3", "  hj: 0.06", "  hb: 1.0", "  blend: 1.0",
        f"  mixed: {mixed}", *co, "define:", *de, "equations:", *eq, "time_scale: 1",
        "run: {length: 30.0, step: 0.001, interrupt: 0.1, method: rk4, record_every: 10}",
        "static_check: {ics: {th: 2.0, q: -0.5, de: 3.0, ph: -1.0, p: 0.4, da: -2.0, ps: 1.5, r: 0.3, dr: 2.5}, "
        "tolerance: 0.001}",
        "dynamic_check: {length: 30.0, tolerance: 1.0}", "tape: blend.yaml", ""])


def test_blending_selectors_change_data_not_wiring_and_mixed_saves_propellant_per_axis(tmp_path):
    """Eq. 4.2-24 / Fig. 4.2-7 on the analog console, three axes: per axis an error whose
    surface command (Kx * error: 20, 18, 20 deg) exceeds the surface limit (10, 8, 12 deg) 1.7
    to 2.25 times.  Single-control-system logic: the jets alone while the command is beyond the
    limit; mixed: the surface at its limit and the jets.  The selectors are constants (tape
    build --set mixed=1, blend=0, blend_r=0): pots and DAC tables change, the patch and its
    kernel do not."""
    f = tmp_path / "blend.yaml"
    f.write_text(selector_problem(0.0))
    runs, patches, keys = {}, {}, {}
    for mode, sets in (("single", []), ("mixed", ["mixed=1"]), ("off", ["blend=0"]),
                       ("yaw off", ["blend_r=0"])):
        res = build_tape(f, tmp_path / f"{mode.replace(' ', '_')}.yaml", sets=sets)
        patches[mode] = (tmp_path / "blend_patch.yaml").read_text()
        keys[mode] = load_patchboard(tmp_path / "blend_patch.yaml").wiring_key()
        if mode in ("single", "mixed"):
            tape = load_tape(res.tape_path)
            runs[mode] = (tape, api.run(tape, unpaced=True, checks=True))   # static + dynamic check first
            assert runs[mode][1].setup.passed
    assert len(set(patches.values())) == 1 and len(set(keys.values())) == 1
    # the selectors are data: the pots that cut the surfaces off are set in single logic, 0 in mixed
    single_tape, mixed_tape = runs["single"][0], runs["mixed"][0]
    for k in AXIS:
        (cut,) = [c.id for c in single_tape.patch.of_kind("pot") if f"single_{k}" in str(c.notes.get("realises"))]
        assert single_tape.pots[cut] > 0.05 and mixed_tape.pots[cut] == 0.0, k
    # the console against the digital simulation of the same logic (independent code)
    f2 = tmp_path / "blend_m.yaml"
    f2.write_text(selector_problem(1.0))
    ref = {mode: simulate(load_problem(g)).states_at([30.0]) for mode, g in (("single", f), ("mixed", f2))}
    W = {}
    for mode, (tape, run) in runs.items():
        sig = tape.sections["scaling"]["signals"]
        for k, a in AXIS.items():
            x = run.trace[a["x"]] * float(sig[a["x"]]["scale"])
            W[mode, k] = float(run.trace[f"w{k}"][-1]) * float(sig[f"w{k}"]["scale"])   # jet-on seconds
            assert abs(x[-1]) < 0.1, (mode, k, x[-1])            # both logics bring the error in
            assert W[mode, k] == pytest.approx(ref[mode][f"w{k}"][0], rel=0.02), (mode, k)
    # seed §7.2: the mixed logic uses less propellant in every axis (the surface keeps working)
    for k in AXIS:
        assert W["single", k] > 1.0 and W["mixed", k] < 0.8 * W["single", k], W


@pytest.mark.parametrize("args, words", [
    (["--set", "zz=1"], ["--set 'zz=1'", "'zz' is not a constant", "w2"]),
    (["--set", "w2=nan"], ["--set 'w2=nan'", "finite number"]),
    (["--set", "w2=fast"], ["'fast'", "finite number"]),
    (["--set", "w2"], ["--set 'w2'", "NAME=VALUE"]),
    (["--patch", "nosuch.yaml"], ["patchboard 'nosuch.yaml' not found", "auto, manual"]),
])
def test_bad_build_overrides_are_one_clear_error(tmp_path, capsys, args, words):
    p = write_problem(tmp_path)
    assert main(["tape", "build", str(p), "--quiet", *args]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


def test_build_set_changes_the_constant_and_its_pot(tmp_path):
    p = write_problem(tmp_path)
    a = load_tape(build_tape(p, tmp_path / "a.yaml").tape_path)
    b = load_tape(build_tape(p, tmp_path / "b.yaml", sets=["c=0.2"]).tape_path)
    assert b.pots["c"] == pytest.approx(a.pots["c"] / 2, rel=1e-12)
    assert b.pots["w2"] == a.pots["w2"]


def test_hand_patch_of_an_auto_patched_problem(tmp_path):
    from conftest_problems import OSC_PATCH
    p = write_problem(tmp_path, patchboard="patchboard: gen.yaml")
    (tmp_path / "hand.yaml").write_text(OSC_PATCH)
    assert main(["tape", "build", str(p), "--quiet", "--patch", str(tmp_path / "hand.yaml"),
                 "-o", str(tmp_path / "h.yaml")]) == 0
    assert not (tmp_path / "gen.yaml").exists()          # nothing generated
    tape = load_tape(tmp_path / "h.yaml")
    assert set(tape.pots) == {"kx", "kc", "kv"}
    assert main(["check", str(tmp_path / "h.yaml"), "--out", str(tmp_path / "o")]) == 0


@pytest.mark.parametrize("extra, words", [
    ('define: {e: {expr: "x", max: .nan}}', ["'max' is nan", "a positive number"]),
    ('define: {e: {expr: "x", max: 1e999}}', ["'max'"]),
    ('define: {e: {expr: "x", max: -2}}', ["'max'", "positive"]),
    ('define: {e: {expr: "x", max: 1e20}}', ["'max'"]),
    ('define: {e: {max: 2}}', ["missing key 'expr'"]),
    ('define: {e: {expr: "x", max: 2, scale: 1}}', ["unknown key 'scale'"]),
    ('define: {e: {expr: 3, max: 2}}', ["'expr'", "an expression"]),
    ("autopatch: {positive: [zz]}", ["'zz' in 'positive' is not a state"]),
    ("autopatch: {positive: x}", ["'positive' is 'x'", "a list"]),
    ("autopatch: {adjustable: [x]}", ["'x' in 'adjustable' is not a constant"]),
    ("autopatch: {adjustable: .nan}", ["'adjustable' is nan", "a list"]),
])
def test_bad_scaled_defines_and_sign_options(tmp_path, capsys, extra, words):
    p = write_problem(tmp_path, extra=extra)
    assert main(["tape", "build", str(p), "--quiet"]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "Traceback" not in err and "p.yaml" in err and "line 9" in err, err
    for w in words:
        assert w in err, err


def test_optimum_rebuilt_at_the_tapes_own_time_scale(tmp_path):
    """A tape built with --time-scale 100 from a problem at beta = 10: the verification holds
    the tape's integrator rates, so it must rebuild at the tape's beta (at the problem file's
    every integrator input came out 10x off, the 'scaling faults' of the reentry rebuild)."""
    from hybridsim.optimize.verify import verified_tape
    p = write_problem(tmp_path)
    tape = load_tape(build_tape(p, tmp_path / "t.yaml", time_scale=100.0).tape_path)
    assert tape.time_scale == 100.0
    pots = {"w2": tape.pots["w2"] * 0.8, "c": tape.pots["c"]}
    pots = {k: float(f"{v:.4f}") for k, v in pots.items()}
    ver = verified_tape(tape, tmp_path / "verified.yaml", pots)
    assert ver.tape is not None, ver.why_not
    rebuilt = load_tape(ver.tape)
    assert rebuilt.time_scale == 100.0
    assert rebuilt.pots["w2"] == pytest.approx(pots["w2"], abs=1e-12)
    # w2 at the optimum: the pot is proportional to the constant
    assert ver.constants["w2"] == pytest.approx(4.0 * pots["w2"] / tape.pots["w2"], rel=1e-12)


def test_dac_note_of_a_flagged_dac_without_an_lsb():
    # a DAC the scaling flagged (clips) has no LSB worked out: the listing says nothing of it
    # rather than failing on log2(0)
    assert dac_note({"lsb": 0.0, "peak": 1.2}) == ""
    assert "16 bits" in dac_note({"lsb": 2.0 ** -15, "bits": 16, "peak": 0.5, "error": 6e-5})


def test_a_term_zero_at_the_scalings_sample_points_is_identified_at_more_of_them(tmp_path):
    """The scaling program identifies each summing input's coefficient (sign and size) by least
    squares at 64 random states.  A term through a limit detector - a relay that only fires
    within 0.5 % of full scale - can be zero at all 64; its sign was then guessed, and for a DAC
    the guess could be wrong (the reentry saturating tape's aileron cut came out adding to the
    command instead of cancelling it).  Such a term is looked for at 4096 points: the console
    then agrees with the digital simulation from an IC on the relay's live side."""
    (tmp_path / "gate.csv").write_text("t,gate\n0,1\n10,1\n")
    extra = "coefficients: {gate: {csv: gate.csv, column: gate, time_column: t}}"
    p = write_problem(tmp_path, vdot="-w2*x - c*v + gate*relay(x, 0.995, 0.001, 1)*x", extra=extra, x0=0.999)
    res = build_tape(p, tmp_path / "t.yaml")
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed and max(rep.dynamic.errors.values()) < 0.1, rep.dynamic.errors
    # the term is live: without it the first swing differs (the relay adds +x for the time |x| > 0.994)
    ref = simulate(load_problem(p)).states_at([0.3])["v"][0]
    (tmp_path / "plain").mkdir()
    (tmp_path / "plain" / "gate.csv").write_text("t,gate\n0,1\n10,1\n")
    p2 = write_problem(tmp_path / "plain", vdot="-w2*x - c*v", extra=extra, x0=0.999)
    assert abs(simulate(load_problem(p2)).states_at([0.3])["v"][0] - ref) > 1e-3
