"""The dynamic check's time tolerance (seed 000 §5.4: the check "should match a plot of the
digital simulation output"): a tube comparison in time and value and the switching times of
relays, on a ramp-driven dead-band relay whose switching times are known in closed form.

x' = c from x(0) = x0 drives r = relay(x, d, h, 1); z' = (g r - z)/T follows it.  From r = -1
the relay goes to 0 where x > -(d - h), at t1 = (-(d - h) - x0)/c, and to +1 where x > d, at
t2 = (d - x0)/c.  An IC of x lower by ε on the machine moves both switchings later by
δ = ε/c and z by exactly δ in time (z starts at rest at -g): a pure time shift."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml

from hybridsim.checks.dynamic_check import dynamic_check
from hybridsim.checks.static_check import apply_faults
from hybridsim.checks.tube import tube_bounds, tube_error
from hybridsim.cli import main
from hybridsim.tape.build import build_tape
from hybridsim.tape.runtape import load_tape

from conftest import cli_error

X0, C, D, H = -0.05, 0.01, 0.02, 0.005
T1, T2 = (-(D - H) - X0) / C, (D - X0) / C          # 3.5 s and 7.0 s
EPS = 0.001                                          # IC error on the machine: 0.1 % FS of x
DELTA = EPS / C                                      # = 0.1 s

PROBLEM = f"""\
problem: 1
name: ramp-driven dead-band relay
patch: auto
patchboard: relay_auto.yaml
states:
  x: {{ic: {X0}, max: 1.0}}
  z: {{ic: -1.0, max: 1.2}}
constants: {{c: {C}, d: {D}, h: {H}, g: 1.0, T: 0.5}}
define:
  r: "relay(x, d, h, 1)"
equations:
  x: "c"
  z: "(g*r - z)/T"
time_scale: 1
run: {{length: 10.0, step: 0.001, interrupt: 1.0, record_every: 10}}
dynamic_check: {{tolerance: 0.5{{extra}}}}
"""


def _problem(tmp_path, extra: str = ", time_tolerance: 0.12", name: str = "relay.yaml"):
    p = tmp_path / name
    p.write_text(PROBLEM.replace("{extra}", extra))
    return p


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The relay problem built twice: with time_tolerance 0.12 s and without (pointwise)."""
    d = tmp_path_factory.mktemp("relay")
    tube = build_tape(_problem(d), d / "tube.yaml").tape_path
    point = build_tape(_problem(d, "", "relay_point.yaml"), d / "point.yaml").tape_path
    return tube, point


def _shifted(path, tau: float | None = None):
    """The tape with the machine's x started ε low (every switching δ = ε/c later)."""
    tape = load_tape(path)
    scale = tape.sections["scaling"]["signals"]["x"]["scale"]
    tape.ics["x"] = (X0 - EPS) / scale
    if tau is not None:
        tape.sections["dynamic_check"]["time_tolerance"] = tau
    return tape


def test_reference_switch_times_are_the_closed_form(built):
    """The tape holds the digital simulation's switch times: t1 = 3.5 s, t2 = 7.0 s (on the
    1 ms step grid), and the machine's own switch at the same instants to a step."""
    tape = load_tape(built[0])
    sw = tape.sections["dynamic_check"]["switchings"]
    (rid, times), = sw.items()
    assert tape.patch[rid].kind == "relay"
    assert times == pytest.approx([T1, T2], abs=1.5e-3)
    rep = dynamic_check(tape)
    assert rep.passed, rep.as_dict()
    s = rep.switchings[rid]
    assert s.hybrid == pytest.approx([T1, T2], abs=1.5e-3)
    assert s.largest_shift <= 1.5e-3


def test_a_time_shift_passes_with_tau_at_least_delta_and_fails_below(built):
    # pointwise, the shifted pulse is a large error in z (z moves 2 /s right after a switch)
    rep0 = dynamic_check(_shifted(built[1]))
    assert not rep0.passed and rep0.errors["z"] > 5.0
    assert rep0.errors["x"] == pytest.approx(100 * EPS / load_tape(built[1]).sections["scaling"]
                                             ["signals"]["x"]["scale"], rel=1e-3)
    ok = dynamic_check(_shifted(built[0], 0.12))
    assert ok.passed, ok.as_dict()
    s, = ok.switchings.values()
    assert s.shifts == pytest.approx([DELTA, DELTA], abs=1.5e-3)
    assert ok.tube_errors["z"] < 0.05 and ok.errors["z"] == rep0.errors["z"]
    bad = dynamic_check(_shifted(built[0], 0.08))
    assert not bad.passed
    s, = bad.switchings.values()
    assert not s.passed and s.count_matches and s.largest_shift == pytest.approx(DELTA, abs=1.5e-3)
    # the tube alone fails too: z is outside by its slope x (δ - τ)
    assert bad.tube_errors["z"] > 0.5


def test_tau_zero_is_the_pointwise_check_to_the_bit(built):
    """With τ > 0 the machine is recorded at every step for the switchings and compared at the
    tape's record samples: the pointwise errors are those of the τ = 0 check exactly."""
    a, b = dynamic_check(load_tape(built[0])), dynamic_check(load_tape(built[1]))
    assert b.time_tolerance == 0 and not b.switchings and not b.tube_errors
    assert a.errors == b.errors and a.at_time == b.at_time
    assert np.array_equal(a.t, b.t)
    for v in a.hybrid:
        assert np.array_equal(a.hybrid[v], b.hybrid[v])
    assert "switchings" not in load_tape(built[1]).sections["dynamic_check"]


def test_a_real_error_still_fails_with_the_tube(built):
    """The pot of g/T 1 % low: z settles 1 % low on a flat stretch (0.83 % FS, a tube of any
    width in time holds only the reference's level there)."""
    tape = load_tape(built[0])
    pid = next(c.id for c in tape.patch.of_kind("pot") if c.notes.get("realises") == "g"
               or "g" in str(c.notes.get("realises", "")))
    k = tape.pots[pid]
    apply_faults(tape, [f"pot:{pid}={k * 0.99!r}"])
    rep = dynamic_check(tape)
    assert not rep.passed and "z" in rep.failed
    zscale = tape.sections["scaling"]["signals"]["z"]["scale"]
    assert rep.tube_errors["z"] == pytest.approx(100 * 0.01 / abs(zscale), rel=0.05)
    assert all(s.passed for s in rep.switchings.values())


def test_a_missing_switching_fails_whatever_tau(built):
    """x started 0.04 low reaches d only at 11 s: one switching on the machine, two in the
    digital simulation - fails even with τ = 2.5 s (the unpaired 7.0 s is not within τ of the end)."""
    tape = load_tape(built[0])
    tape.ics["x"] = (X0 - 0.04) / tape.sections["scaling"]["signals"]["x"]["scale"]
    tape.sections["dynamic_check"]["time_tolerance"] = 2.5
    rep = dynamic_check(tape)
    s, = rep.switchings.values()
    assert not rep.passed and not s.count_matches
    assert (len(s.hybrid), len(s.digital)) == (1, 2)
    assert "1 switchings on the machine, 2 in the digital simulation" in s.why()


def test_the_verification_of_an_optimum_keeps_the_tapes_tolerances(built, tmp_path):
    """An optimum rebuilt from the problem is checked with the tape's value and time
    tolerances (here edited on the tape: 0.3 s and 0.4 % against the problem's 0.12 s, 0.5 %)."""
    from hybridsim.optimize.verify import verified_tape
    tape = load_tape(built[0])
    tape.sections["dynamic_check"]["time_tolerance"] = 0.3
    tape.sections["dynamic_check"]["tolerance"] = 0.4
    ver = verified_tape(tape, tmp_path / "opt.yaml", {"c": tape.pots["c"] * 1.01})
    assert ver.tape is not None, ver.why_not
    assert ver.constants["c"] == pytest.approx(C * 1.01, rel=1e-6)
    opt = load_tape(ver.tape)
    dyn = opt.sections["dynamic_check"]
    assert dyn["time_tolerance"] == 0.3 and dyn["tolerance"] == 0.4
    # the reference switchings are the optimum's: x = x0 + 1.01 c t
    (times,) = dyn["switchings"].values()
    assert times == pytest.approx([T1 / 1.01, T2 / 1.01], abs=1.5e-3)
    assert dynamic_check(opt).passed


def test_tube_bounds_against_brute_force():
    """min/max of the piecewise-linear reference over [t - τ, t + τ] ∩ [0, L], against a
    dense evaluation (every sample plus the window ends)."""
    rng = np.random.default_rng(3)
    tref = np.linspace(0.0, 5.0, 51)
    yref = np.sign(np.sin(2.0 * tref)) + 0.1 * rng.standard_normal(51)
    t = np.sort(rng.uniform(0.0, 5.0, 200))
    for tau in (0.0, 0.03, 0.1, 0.37, 1.0):
        lo, hi = tube_bounds(t, tref, yref, tau, 0.0, 5.0)
        for ti, l, u in zip(t, lo, hi):
            a, b = max(0.0, ti - tau), min(5.0, ti + tau)
            pts = np.concatenate([[a, b], tref[(tref > a) & (tref < b)]])
            vals = np.interp(pts, tref, yref)
            assert l == vals.min() and u == vals.max()
        if tau == 0.0:
            assert np.array_equal(lo, np.interp(t, tref, yref)) and np.array_equal(lo, hi)
    y = np.array([0.0, 2.0, -1.0])
    assert list(tube_error(y, np.array([-0.5, 0.0, 0.0]), np.array([0.5, 1.5, 1.0]))) == [0.0, 0.5, 1.0]


def test_check_cli_reports_tube_and_switchings(built, tmp_path, capsys):
    assert main(["check", str(built[0]), "--dynamic", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "tube error % FS" in out and "largest shift [s]" in out
    rep = json.loads((tmp_path / "check.json").read_text())["dynamic_check"]
    assert rep["time_tolerance_s"] == 0.12 and rep["passed"]
    (rid, sw), = rep["switchings"].items()
    assert sw["hybrid_count"] == sw["digital_count"] == 2 and sw["largest_shift_s"] < 2e-3
    assert set(rep["tube_error_percent_fs"]) == {"x", "z"}
    assert (tmp_path / "dynamic_check.png").stat().st_size > 1000


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("value, message, expected", [
    ("abc", "'time_tolerance' is 'abc'", "a number ≥ 0"),
    ("-0.1", "is -0.1", "a number ≥ 0"),
    (".nan", "is nan", "a number ≥ 0"),
    (".inf", "is inf", "a number ≥ 0"),
    ("[1, 2]", "is [1, 2]", "a number ≥ 0"),
    ("1.0e+308", "not below half the check's length (10 s)", "0 ≤ τ < 5 s"),
    ("5.0", "not below half the check's length (10 s)", "0 ≤ τ < 5 s"),
])
def test_bad_time_tolerance_in_the_problem(tmp_path, capsys, value, message, expected):
    p = _problem(tmp_path, f", time_tolerance: {value}")
    flat = cli_error(["tape", "build", str(p), "-o", str(tmp_path / "t.yaml"), "--quiet"], capsys)
    assert message in flat and expected in flat and "relay.yaml" in flat, flat
    assert "line 16" in flat, flat


def test_bad_time_tolerance_and_switchings_on_the_tape(built, tmp_path, capsys):
    """A built tape edited by hand: the check names the tape and the line."""
    data = yaml.safe_load(built[0].read_text())
    for key in ("patchboard", "problem"):
        data[key] = str((built[0].parent / data[key]).resolve())
    data["dynamic_check"]["reference"] = str((built[0].parent / data["dynamic_check"]["reference"]).resolve())
    cases = [(("time_tolerance",), math.nan, "is nan"), (("time_tolerance",), 99.0, "not below half"),
             (("switchings",), None, "no 'switchings'"), (("switchings",), 7, "switchings 7"),
             (("switchings", "rid"), "x", "a list of increasing switch times"),
             (("switchings", "rid"), [7.0, 3.5], "a list of increasing switch times"),
             (("switchings", "nosuch"), [1.0], "not a relay or comparator")]
    rid = next(iter(data["dynamic_check"]["switchings"]))
    for i, (path, value, message) in enumerate(cases):
        d = json.loads(json.dumps(data))
        node = d["dynamic_check"]
        for p in path[:-1]:
            node = node[p]
        key = rid if path[-1] == "rid" else path[-1]
        if value is None:
            del node[key]
        else:
            node[key] = value
        f = tmp_path / f"bad{i}.yaml"
        f.write_text(yaml.safe_dump(d, sort_keys=False))
        flat = cli_error(["check", str(f), "--dynamic", "--out", str(tmp_path / f"o{i}")], capsys)
        assert message in flat and f.name in flat and "line" in flat, (message, flat)


def test_an_unpaired_switching_at_the_end_of_the_span_is_not_a_mismatch():
    """A switching within τ of the check's end may have its twin just past the end."""
    from hybridsim.checks.tube import Switching
    near = Switching("r", np.array([1.0, 9.95]), np.array([1.02]), 0.1, 10.0)
    assert near.passed and near.count_matches and near.largest_shift == pytest.approx(0.02)
    far = Switching("r", np.array([1.0, 9.5]), np.array([1.02]), 0.1, 10.0)
    assert not far.passed and "2 switchings on the machine, 1 in the digital" in far.why()
    late = Switching("r", np.array([1.0, 5.0]), np.array([1.0, 5.15]), 0.1, 10.0)
    assert not late.passed and late.largest_shift == pytest.approx(0.15) and late.at_time == 5.15


def test_the_reference_covers_its_last_instant(tmp_path):
    """The integration loop may stop a hair (≤ 1e-9 relative) short of the length; the sample
    at the length is the last segment's, not zero (the triangle test's reference once read 0
    at t = 30 s: 'a' 21.7 % FS at the check's last sample)."""
    from hybridsim.tape.digital_sim import simulate
    from hybridsim.tape.problem import load_problem
    ref = simulate(load_problem(_problem(tmp_path)), 10.0)
    t0, t1, sol = ref.segments[-1]
    ref.segments[-1] = (t0, 10.0 - 1e-9 * 10.0, sol)
    x = ref.states_at(np.array([10.0]))["x"][0]
    assert x == pytest.approx(X0 + C * 10.0, abs=1e-9) and x != 0.0


def test_the_run_report_page_shows_the_tube_and_the_switchings(built, tmp_path):
    assert main(["run", str(built[0]), "--unpaced", "--out", str(tmp_path), "--quiet"]) == 0
    page, = tmp_path.glob("*_report.html")
    text = page.read_text(encoding="utf-8")
    assert 'id="switchings"' in text and "tube error [% FS]" in text and "±0.12 s" in text
