"""The digital simulation's settings and the dynamic check's length (issue 9, item 6):
``reference: {method, rtol, atol}`` per problem; an IC exactly on a break point; the
check length honoured exactly or refused; the default interrupt."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hybridsim.tape.digital_sim import simulate
from hybridsim.cli import main
from hybridsim.tape.problem import load_problem
from hybridsim.tape.runtape import default_interrupt

from conftest_problems import write_osc

DB_PATCH = """\
patchboard: dead-band oscillator
components:
  - {id: v, type: integrator, inputs: [kd], represents: "v"}
  - {id: x, type: integrator, inputs: [kv], represents: "x"}
  - {id: negv, type: inverter, inputs: [v]}
  - {id: db, type: deadband, input: x, width: 0.25}
  - {id: kd, type: pot, setting: 0.5, input: db, realises: "k"}
  - {id: kv, type: pot, setting: 0.5, input: negv}
"""

DB_PROBLEM = """\
problem: 1
name: dead-band oscillator
patchboard: patch.yaml
states:
  x: {{unit: m, ic: 0.25, max: 1.0}}
  v: {{unit: m/s, ic: {v0}, max: 1.0}}
constants: {{k: 4.0}}
equations:
  x: "v"
  v: "-k*deadband(x, 0.25)"
time_scale: 1
run: {{length: 4.0, step: 0.001, interrupt: 0.1, method: rk4, record_every: 10}}
dynamic_check: {{tolerance: 0.1}}
"""


def _db(tmp_path, v0=0.5):
    (tmp_path / "patch.yaml").write_text(DB_PATCH)
    p = tmp_path / "problem.yaml"
    p.write_text(DB_PROBLEM.format(v0=v0))
    return p


@pytest.mark.parametrize("v0", [0.5, -0.5])
def test_ic_on_the_dead_band_edge_follows_the_flow(tmp_path, v0):
    """x(0) = d exactly: outside (v0 > 0) x = d + (v0/ω) sin ωt; inside (v0 < 0) x = d + v0 t."""
    ref = simulate(load_problem(_db(tmp_path, v0)), 0.4)
    t = np.array([0.0, 1e-11, 1e-10, 0.01, 0.2, 0.4])
    x = ref.states_at(t)["x"]
    exact = 0.25 + (v0 / 2.0 * np.sin(2.0 * t) if v0 > 0 else v0 * t)
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-9)


def test_dead_band_oscillator_on_its_break_point_passes_its_dynamic_check(tmp_path):
    tape = tmp_path / "t.yaml"
    assert main(["tape", "build", str(_db(tmp_path)), "-o", str(tape), "--quiet"]) == 0
    ref = np.loadtxt(tmp_path / "t_check.csv", delimiter=",", skiprows=1)
    assert ref[0, 1:].tolist() == [0.5, 0.25]                 # the first sample is the IC (v, x)
    assert main(["check", str(tape), "--dynamic", "--out", str(tmp_path / "o")]) == 0
    rep = json.loads((tmp_path / "o" / "check.json").read_text())["dynamic_check"]
    assert max(rep["max_error_percent_fs"].values()) < 0.01


def test_reference_settings_are_used(tmp_path):
    """A loose RK23 reference is measurably worse than the default DOP853 at 1e-10 on the
    damped oscillator's closed form — so the settings reach solve_ivp."""
    p = write_osc(tmp_path, w2=4.0, c=0.4)
    wd = math.sqrt(4.0 - 0.04)

    def err(problem):
        ref = simulate(problem, 6.0)
        t = np.linspace(0, 6, 301)
        exact = 0.8 * np.exp(-0.2 * t) * (np.cos(wd * t) + 0.2 / wd * np.sin(wd * t))
        return float(np.max(np.abs(ref.states_at(t)["x"] - exact)))

    tight = err(load_problem(p))
    p.write_text(p.read_text() + "reference: {method: RK23, rtol: 1.0e-4, atol: 1.0e-6}\n")
    loose_problem = load_problem(p)
    assert loose_problem.reference == {"method": "RK23", "rtol": 1e-4, "atol": 1e-6}
    loose = err(loose_problem)
    assert tight < 1e-8 < 1e-5 < loose < 1e-2


@pytest.mark.parametrize("spec, words", [
    ("reference: {method: Euler}", ["unknown reference method 'Euler'", "DOP853"]),
    ("reference: {rtol: .nan}", ["'rtol' is nan", "positive number"]),
    ("reference: {rtol: fine}", ["'rtol' is 'fine'"]),
    ("reference: {rtol: 1.0e+30}", ["rtol 1e+30 is outside"]),
    ("reference: {atol: -1}", ["'atol' is -1", "positive number"]),
    ("reference: {rtl: 1.0e-9}", ["unknown key 'rtl'"]),
    ("reference: DOP853", ["'reference' is 'DOP853'"]),
])
def test_bad_reference_settings(tmp_path, capsys, spec, words):
    p = write_osc(tmp_path)
    p.write_text(p.read_text() + spec + "\n")
    assert main(["tape", "build", str(p), "-o", str(tmp_path / "t.yaml"), "--quiet"]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "Traceback" not in err and "problem.yaml, line 16" in err, err
    for w in words:
        assert w in err, err


def test_check_length_is_honoured_exactly(tmp_path):
    """A 1.3 s check with 0.1 s interrupts … and 0.5 s interrupts: compared over 1.3 s, not 1.5 s."""
    p = write_osc(tmp_path)
    p.write_text(p.read_text().replace("dynamic_check: {tolerance: 0.1}",
                                       "dynamic_check: {tolerance: 0.1, length: 1.3}")
                 .replace("interrupt: 0.1", "interrupt: 0.5"))
    tape = tmp_path / "t.yaml"
    assert main(["tape", "build", str(p), "-o", str(tape), "--quiet"]) == 0
    ref = np.loadtxt(tmp_path / "t_check.csv", delimiter=",", skiprows=1)
    assert ref[-1, 0] == pytest.approx(1.3, abs=1e-12)
    assert main(["check", str(tape), "--dynamic", "--out", str(tmp_path / "o")]) == 0
    rep = json.loads((tmp_path / "o" / "check.json").read_text())["dynamic_check"]
    assert rep["length_s"] == pytest.approx(1.3)
    assert max(rep["at_time"].values()) <= 1.3 + 1e-12


@pytest.mark.parametrize("length, words", [
    ("1.305", ["length 1.305 s is not a whole number of record samples (0.01 s", "multiple of 0.01 s"]),
    ("60", ["length 60 s is longer than the run (6 s)"]),
    (".nan", ["'length' is nan"]),
    ("ten", ["'length' is 'ten'"]),
])
def test_bad_check_length_is_refused_with_the_reason(tmp_path, capsys, length, words):
    p = write_osc(tmp_path)
    p.write_text(p.read_text().replace("dynamic_check: {tolerance: 0.1}",
                                       f"dynamic_check: {{tolerance: 0.1, length: {length}}}"))
    assert main(["tape", "build", str(p), "-o", str(tmp_path / "t.yaml"), "--quiet"]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "Traceback" not in err and "line 15" in err, err
    for w in words:
        assert w in err, err


@pytest.mark.parametrize("length, step, expected", [
    (150.0, 0.01, 1.0), (10.0, 0.001, 0.1), (6.0, 0.002, 0.05), (2.0, 0.5, 0.5), (0.9, 0.01, 0.01),
    (3.0, 0.003, 0.003 * 10),
])
def test_default_interrupt_is_about_a_hundredth_of_the_run(length, step, expected):
    got = default_interrupt(length, step)
    assert got == pytest.approx(expected, rel=1e-12)
    assert got < length or length / step < 2
    n, k = length / got, got / step
    assert abs(n - round(n)) < 1e-9 and abs(k - round(k)) < 1e-9


def test_problem_without_interrupt_gets_the_default(tmp_path):
    p = write_osc(tmp_path, length=6.0)
    p.write_text(p.read_text().replace(" interrupt: 0.1,", ""))
    tape = tmp_path / "t.yaml"
    assert main(["tape", "build", str(p), "-o", str(tape), "--quiet"]) == 0
    from hybridsim.tape import load_tape
    assert load_tape(tape).run.interrupt == pytest.approx(0.05)


def test_check_refuses_a_hand_edited_length_beyond_the_run(tmp_path, capsys):
    tape = tmp_path / "t.yaml"
    assert main(["tape", "build", str(write_osc(tmp_path)), "-o", str(tape), "--quiet"]) == 0
    text = tape.read_text()
    assert "  length: 6.0\n  tolerance: 0.1" in text
    tape.write_text(text.replace("  length: 6.0\n  tolerance: 0.1", "  length: 60.0\n  tolerance: 0.1"))
    capsys.readouterr()
    assert main(["check", str(tape), "--dynamic", "--out", str(tmp_path / "o")]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "dynamic check length 60 s is outside the run (0 … 6 s)" in err and "Traceback" not in err, err


def test_a_sample_in_the_hair_after_an_event_is_the_segment_end_not_an_extrapolation():
    """A segment ends a hair before its event and the next starts a hair after it; a sample
    in between (a DAC update time exactly on the event) takes the state at the segment's end.
    The solver's polynomial past its last step is not used: a last step that is itself a hair
    made it -1.8e5 deg in the reentry study's saturating tape (the elevon at t = 20 s)."""
    from types import SimpleNamespace
    from hybridsim.tape.digital_sim import Reference

    def wild(t):        # continuous up to t1 = 1 - 1e-9, anything beyond
        t = np.asarray(t, dtype=float)
        return np.atleast_2d(np.where(t <= 1.0 - 1e-9, t, 1e9))

    def after(t):
        return np.atleast_2d(np.asarray(t, dtype=float) + 10.0)
    ref = Reference(problem=SimpleNamespace(states={"x": None}), length=2.0,
                    segments=[(0.0, 1.0 - 1e-9, wild), (1.0 + 1e-9, 2.0, after)])
    x = ref.states_at([0.5, 1.0 - 1e-9, 1.0, 1.5, 2.0])["x"]
    assert np.array_equal(x, [0.5, 1.0 - 1e-9, 1.0 - 1e-9, 11.5, 12.0])
