"""Automatic patching: every classic auto-patched passes its static and dynamic checks,
the component counts against the hand patches, sign bookkeeping, DFG breakpoints,
machine limits, and one clear error for what cannot be patched."""
from __future__ import annotations

import os

import numpy as np
import pytest

from hybridsim.checks.setup import setup_machine
from hybridsim.cli import main
from hybridsim.digital.console import analog_from_tape
from hybridsim.machine import load_patchboard
from hybridsim.tape.build import build_tape
from hybridsim.tape.runtape import load_tape

from conftest_problems import PROBLEMS, ROOT

CLASSICS = ["harmonic", "damped", "vanderpol", "lorenz", "bouncing_ball", "mathieu"]


def _hand_count(name: str) -> tuple[int, int]:
    """(components, inverters) of the hand-annotated patch, less elements that realise no
    term of the equations (the bouncing ball's floor lamp)."""
    patch = load_patchboard(ROOT / "patchboards" / "scaled" / f"{name}.yaml")
    comps = [c for c in patch.components.values() if not (c.kind == "comparator" and not any(
        w.source == c.id for o in patch.components.values() for w in o.sources()))]
    return len(comps), sum(1 for c in comps if c.kind == "inverter")


def _check(tape_path, tmp_path):
    tape = load_tape(tape_path)
    rep = setup_machine(tape, analog_from_tape(tape), None, out_dir=tmp_path)
    return rep


@pytest.mark.parametrize("name", CLASSICS)
def test_classics_auto_patched_pass_static_and_dynamic_checks(name, tmp_path):
    res = build_tape(PROBLEMS / f"{name}.yaml", tmp_path / f"{name}.yaml", patch="auto")
    # written beside the tape, never over the hand patch the problem names
    assert res.problem.patchboard == tmp_path / f"{name}_patch.yaml"
    assert (tmp_path / f"{name}_patch.yaml").exists()
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed, rep.dynamic.errors
    assert max(rep.dynamic.errors.values()) <= 0.1
    assert all(p["setting"] <= 1.0 for p in rep.pots if p["kind"] == "pot")
    hand, hand_inv = _hand_count(name)
    ap = res.autopatch
    assert ap.total <= 1.1 * hand, (ap.total, hand)
    assert ap.inverters <= hand_inv
    # the count the generator reports is the patch it wrote
    patch = load_patchboard(res.problem.patchboard)
    assert len(patch.components) == ap.total
    assert sum(1 for c in patch.components.values() if c.kind == "inverter") == ap.inverters


def test_rebuild_leaves_the_patch_byte_identical(tmp_path):
    out = tmp_path / "d.yaml"
    build_tape(PROBLEMS / "damped.yaml", out, patch="auto")
    pb = tmp_path / "d_patch.yaml"
    text, stamp = pb.read_bytes(), os.stat(pb).st_mtime_ns
    build_tape(PROBLEMS / "damped.yaml", out, patch="auto")
    assert pb.read_bytes() == text
    assert os.stat(pb).st_mtime_ns == stamp      # not rewritten at all
    assert load_tape(out).sections["autopatch"]["components"] == 6


PROBLEM = """\
problem: 1
name: auto test
patch: auto
{patchboard}
states:
  x: {{ic: {x0}, max: {xmax}}}
  v: {{ic: 0.0, max: {vmax}}}
constants: {{w2: 4.0, c: 0.4}}
{extra}
equations:
  x: "v"
  v: "{vdot}"
time_scale: 10
run: {{length: {length}, step: 0.002, interrupt: 0.1, method: rk4, record_every: 5}}
static_check: {{ics: test, tolerance: 0.001}}
dynamic_check: {{tolerance: 0.1}}
tape: t.yaml
"""


def write_problem(tmp_path, vdot="-w2*x - c*v", extra="", patchboard="", x0=0.8, xmax=1.0, vmax=2.0,
                  length=6.0):
    p = tmp_path / "p.yaml"
    p.write_text(PROBLEM.format(vdot=vdot, extra=extra, patchboard=patchboard, x0=x0, xmax=xmax, vmax=vmax,
                                length=length))
    return p


def test_patch_auto_in_the_file_writes_where_patchboard_says(tmp_path):
    p = write_problem(tmp_path, patchboard="patchboard: boards/osc.yaml")
    assert main(["tape", "build", str(p), "--quiet"]) == 0
    assert (tmp_path / "boards" / "osc.yaml").exists()
    assert main(["check", str(tmp_path / "t.yaml"), "--out", str(tmp_path / "o")]) == 0


def test_pendulum_through_a_dfg_within_the_stated_accuracy(tmp_path):
    p = write_problem(tmp_path, vdot="-w2*sin(x)", x0=2.0, xmax=2.5, vmax=5.0,
                      extra="autopatch: {dfg_accuracy: 1e-4}")
    res = build_tape(p, tmp_path / "t.yaml")
    (dfg,) = res.autopatch.dfgs
    assert dfg["worst_error_mu"] <= 1e-4
    patch = load_patchboard(res.problem.patchboard)
    (f,) = patch.of_kind("dfg")
    xs, ys = np.array(f.tables["x"]), np.array(f.tables["y"])
    # independent of the generator: sin over the DFG's input range, scale from the file
    u = np.linspace(-1, 1, 20001)
    X = 2.5
    F = float(f.notes["scale"])
    sgn = 1.0 if f.notes["represents"].startswith("sin") else -1.0
    inp = patch[f.ports["input"].source]
    isgn = -1.0 if inp.kind == "inverter" or inp.notes.get("represents", "x").startswith("-") else 1.0
    err = np.max(np.abs(np.interp(u, xs, ys) - sgn * np.sin(isgn * u * X) / F))
    assert err <= 1e-4
    assert 8 <= len(xs) <= 200
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed and rep.dynamic.passed, (rep.static.failed_ids, rep.dynamic.errors)


def test_coarser_accuracy_needs_fewer_breakpoints(tmp_path):
    counts = []
    for acc in (1e-3, 1e-5):
        d = tmp_path / str(acc)
        d.mkdir()
        p = write_problem(d, vdot="-w2*sin(x)", x0=2.0, xmax=2.5, vmax=5.0,
                          extra=f"autopatch: {{dfg_accuracy: {acc}}}")
        counts.append(build_tape(p, d / "t.yaml").autopatch.dfgs[0]["breakpoints"])
    # a chord's error falls as the square of its length: 100x finer → about 10x the points
    assert 5 <= counts[1] / counts[0] <= 15, counts


def test_define_is_one_shared_signal_and_the_digital_simulation_uses_it(tmp_path):
    # f = w2*x + c*v used twice: one summer makes it once
    p = write_problem(tmp_path, vdot="-f - 0.1*f*x", extra='define: {f: "w2*x + c*v"}', vmax=2.5)
    res = build_tape(p, tmp_path / "t.yaml")
    patch = load_patchboard(res.problem.patchboard)
    summers = patch.of_kind("summer")
    assert [s.notes["represents"].lstrip("-(").rstrip(")") for s in summers] == ["f"]
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed and rep.dynamic.passed, (rep.static.failed_ids, rep.dynamic.errors)
    # the digital simulation with the define agrees with the same equation written out
    from hybridsim.tape.digital_sim import simulate
    from hybridsim.tape.problem import load_problem
    (tmp_path / "q").mkdir()
    q = write_problem(tmp_path / "q", vdot="-(w2*x + c*v) - 0.1*(w2*x + c*v)*x", vmax=2.5)
    a = simulate(load_problem(p)).states_at(np.linspace(0, 6, 61))
    b = simulate(load_problem(q)).states_at(np.linspace(0, 6, 61))
    assert np.max(np.abs(a["x"] - b["x"])) < 1e-8


def test_define_with_a_relay_keeps_its_hysteresis_in_the_digital_simulation(tmp_path):
    # a relay with hysteresis inside a define: the digital simulation must see the same
    # limit cycle as the relay written in the equation (events, hysteresis state)
    from hybridsim.tape.digital_sim import simulate
    from hybridsim.tape.problem import load_problem
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    pa = write_problem(tmp_path / "a", vdot="-u", extra='define: {u: "relay(x + 0.5*v, 0.05, 0.02, 1)"}')
    pb = write_problem(tmp_path / "b", vdot="-relay(x + 0.5*v, 0.05, 0.02, 1)")
    ra, rb = simulate(load_problem(pa)), simulate(load_problem(pb))
    assert len(ra.events) == len(rb.events) > 4
    t = np.linspace(0, 6, 301)
    assert np.max(np.abs(ra.states_at(t)["x"] - rb.states_at(t)["x"])) < 1e-9


@pytest.mark.parametrize("vdot, extra, words", [
    ("-atan2(x, v)", "", ["equation dv/dt", "term 'atan2(x, v)'", "no element"]),
    ("-x**v", "", ["term 'x ** v'", "exponent that is not a constant"]),
    ("-limit(x, -c*t, 1)", "", ["limit() needs constant limits"]),
    ("-z", 'define: {z: "x - 0.5*z"}', ["define 'z'", "refers to itself", "implicit algebraic equation"]),
    ("-z", 'define: {z: "x - 0.5*y", y: "v"}', ["define 'z'", "'y', defined at or after it"]),
    ("-x*v", "machine: {multipliers: 0}", ["does not fit the machine", "multipliers: needs 1, the machine has 0 "
                                           "(1 short)"]),
    ("-x", "machine: {integrators: 1, pots: 1}", ["integrators: needs 2, the machine has 1 (1 short)",
                                                 "pots: needs 2, the machine has 1 (1 short)"]),
    ("-x", "machine: {multiplers: 3}", ["unknown element pool 'multiplers'", "one of integrators"]),
    ("-x", "machine: {pots: .nan}", ["machine count 'pots' is nan", "whole number from 0 to 100000"]),
    ("-x", "machine: {pots: 1e9}", ["machine count 'pots'", "whole number from 0 to 100000"]),
    ("-x", "machine: {pots: many}", ["machine count 'pots' is 'many'"]),
    ("-x", "machine: [1, 2]", ["'machine' is [1, 2]", "a mapping"]),
    ("-x", "autopatch: {dfg_accuracy: .nan}", ["'dfg_accuracy' is nan", "accuracy in MU"]),
    ("-x", "autopatch: {dfg_accuracy: 5}", ["'dfg_accuracy' is 5"]),
    ("-x", "autopatch: {dac_bits: 12.5}", ["'dac_bits' is 12.5", "whole number of bits"]),
    ("-x", "autopatch: {dfg_acuracy: 1e-3}", ["unknown key 'dfg_acuracy'"]),
    ("-x", "autopatch: {locate: 1}", ["'locate' is 1", "true or false"]),
    ("-q", 'define: [1, 2]', ["'define' is [1, 2]", "mapping"]),
    ("-q", 'define: {q: .nan}', ["define 'q' is nan", "finite number"]),
    ("-q", 'define: {q: 1e999}', ["define 'q' is inf", "finite number"]),
    ("-q", 'define: {q: [x]}', ["define 'q' is ['x']", "an expression"]),
    ("-q", 'define: {q: "x +"}', ["define 'q'", "does not parse"]),
    ("-q", 'define: {x: "v"}', ["define name 'x' is already used"]),
    ("-q", 'define: {q: "xx"}', ["define 'q'", "unknown name 'xx'"]),
])
def test_what_cannot_be_patched_gives_one_clear_error(tmp_path, capsys, vdot, extra, words):
    p = write_problem(tmp_path, vdot=vdot, extra=extra)
    assert main(["tape", "build", str(p), "--quiet"]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "Traceback" not in err
    assert "p.yaml" in err
    for w in words:
        assert w in err, err
    if "machine:" in extra or "define:" in extra or "autopatch:" in extra:
        assert "line 9" in err, err


def test_unknown_patch_mode(tmp_path, capsys):
    p = write_problem(tmp_path)
    p.write_text(p.read_text().replace("patch: auto", "patch: sometimes"))
    assert main(["tape", "build", str(p), "--quiet"]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "patch 'sometimes'" in err and "line 3" in err and "auto" in err


def test_reference_workload_auto_patched_from_its_equations_matches_the_spec(tmp_path):
    """The spec's check figures (reference-workload.md): RK4 h = 1 ms over 395 s, relays
    sampled at the step start — switches (3840, 2117, 506), states within ±0.52 MU."""
    from hybridsim.bench import SPEC_BOUND, SPEC_SWITCHES
    src = PROBLEMS / "reentry_ref.yaml"
    text = src.read_text().replace("csv: ../reentry_ref_tables.csv",
                                   f"csv: {ROOT / 'runtapes' / 'reentry_ref_tables.csv'}")
    text = "\n".join(line for line in text.splitlines() if not line.startswith(("patchboard:", "output:")))
    p = tmp_path / "reentry_ref.yaml"
    p.write_text(text + "\n")
    res = build_tape(p, tmp_path / "ref.yaml")
    assert res.autopatch.counts["dac"] == 43 and res.autopatch.counts["relay"] == 3
    assert res.autopatch.total <= 1.1 * 67          # the hand-made patch (benchmarks/make_reference.py)
    tape = load_tape(res.tape_path)
    assert tape.run.step == 1e-3 and tape.run.method == "rk4"
    rep = setup_machine(tape, analog_from_tape(tape), None, out_dir=tmp_path)
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed, rep.dynamic.errors
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    a.reset()
    a.run_schedule(tape.run.n_intervals, tape.run.steps_per_interval, ids, table, scale)
    patch = load_patchboard(res.problem.patchboard)
    # each relay by the error signal it is fed (its summer says what it represents)
    relays = {patch[c.ports["input"].source].notes["represents"]: c.id for c in patch.of_kind("relay")}
    sw = a.relay_switches()
    got = (sw[relays["theta + q"]], sw[relays["phi + 0.8*p"]], sw[relays["psi + r"]])
    assert got == SPEC_SWITCHES["rk4"]
    tr = a.trace()
    states = np.array([tr[c.id] for c in patch.integrators])
    assert np.abs(states).max() <= SPEC_BOUND


def test_build_time_benchmark_patches_a_synthetic_chain():
    """The harness's build-time figure: the synthetic problem auto-patches and reports
    the patch it timed (n states: n integrators; one product of three per fifth oscillator
    is two multipliers)."""
    from hybridsim.bench import autopatch_build_time
    r = autopatch_build_time(12, reps=1)
    assert r["states"] == 12 and r["wall_s"] > 0 and r["cpu_s"] > 0
    assert r["components"] > 12


def test_forcing_expression_becomes_a_function_source_and_abs_sign_elements(tmp_path):
    # u(t) = 0.5 sin(3t) is an input: a continuous function source (no DAC stairstep, the
    # dynamic check against the continuous digital simulation); |x| and sign(v) on their elements
    p = write_problem(tmp_path, vdot="-w2*x - c*v + u*(1 + 0.2*abs(x)) - 0.05*sign(v)",
                      extra='inputs: {u: "0.5*sin(3*t)"}', vmax=2.5)
    res = build_tape(p, tmp_path / "t.yaml")
    counts = res.autopatch.counts
    assert counts.get("function") == 1 and counts.get("dac", 0) == 0
    assert counts.get("abs") == 1 and counts.get("sign") == 1
    patch = load_patchboard(res.problem.patchboard)
    (fn,) = patch.of_kind("function")
    assert fn.spec["expr"].replace(" ", "") in ("0.5*sin(3*t)", "-(0.5*sin(3*t))")
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed and max(rep.dynamic.errors.values()) <= 0.1, rep.dynamic.errors


def test_switch_comparison_sqrt_and_quotient(tmp_path):
    # a comparator drives a switch, a comparison is a value, a square root of a sum, and a
    # quotient whose numerator is rescaled so that the divider does not overload
    p = write_problem(tmp_path, vdot="-w2*x - switch(x, 0.4, -0.4) + 0.5*(x > 0.5) - 0.3*sqrt(1 + x*x)"
                                     " + 0.1*x/(2 + v)", vmax=2.0, length=3.0)
    res = build_tape(p, tmp_path / "t.yaml")
    c = res.autopatch.counts
    assert (c["switch"], c["comparator"], c["sqrt"], c["divider"]) == (1, 2, 1, 1)
    patch = load_patchboard(res.problem.patchboard)
    (d,) = patch.of_kind("divider")
    num, den = (patch[d.ports[k].source] for k in ("x", "y"))
    # the divider's scale is the quotient of its inputs' scales, and covers the quotient's range
    assert float(d.notes["scale"]) == pytest.approx(float(num.notes["scale"]) / float(den.notes["scale"]))
    from hybridsim.tape.digital_sim import simulate
    from hybridsim.tape.problem import load_problem
    st = simulate(load_problem(p)).states_at(np.linspace(0, 3, 3001))
    assert float(d.notes["scale"]) >= np.max(np.abs(st["x"] / (2 + st["v"])))
    rep = _check(res.tape_path, tmp_path)
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed and max(rep.dynamic.errors.values()) <= 0.1, rep.dynamic.errors


def test_located_relays_beat_step_sampled_ones(tmp_path):
    """autopatch: {locate: true} puts the relay's switching at its instant inside the step:
    against the event-exact digital simulation the error falls well below the sampled one."""
    errs = {}
    for locate in (False, True):
        d = tmp_path / str(locate)
        d.mkdir()
        p = write_problem(d, vdot="-w2*x - relay(x + 0.5*v, 0.05, 0.02, 1)", length=4.0,
                          extra=f"autopatch: {{locate: {str(locate).lower()}}}")
        res = build_tape(p, d / "t.yaml")
        (relay,) = load_patchboard(res.problem.patchboard).of_kind("relay")
        assert relay.locate is locate
        rep = _check(res.tape_path, d)
        assert rep.static.passed
        errs[locate] = max(rep.dynamic.errors.values())
    assert errs[True] < 0.2 * errs[False], errs


def test_optimiser_verification_rebuilds_an_auto_patched_tape_on_its_generated_patch(tmp_path):
    from hybridsim.optimize.verify import verified_tape
    p = write_problem(tmp_path)                     # patch: auto, no patchboard: beside the tape
    res = build_tape(p, tmp_path / "t.yaml")
    tape = load_tape(res.tape_path)
    # the optimiser's parameters: the pots that realise a constant of the problem
    pots = {pid: k for pid, k in tape.pots.items() if tape.patch[pid].notes.get("realises") in ("w2", "c")}
    assert len(pots) == 2
    ver = verified_tape(tape, tmp_path / "verified.yaml", pots)
    assert ver.tape is not None, ver.why_not
    rebuilt = load_tape(ver.tape)
    assert rebuilt.patch.file and os.path.samefile(rebuilt.patch.file, tmp_path / "t_patch.yaml")
    assert rebuilt.pots == pytest.approx(tape.pots)


@pytest.mark.parametrize("v", [1e-06, 1e-05, -3e-05, 1e20, 2.5e-07, 0.001])
def test_written_floats_read_back_as_the_same_numbers(v):
    """YAML 1.1 reads '1e-06' (no point in the mantissa) as a string: the patch writer must
    not write a pot resolution or a scale that way."""
    import yaml
    from hybridsim.tape.autopatch.writer import scalar
    back = yaml.safe_load(scalar(v))
    assert isinstance(back, float) and back == v
