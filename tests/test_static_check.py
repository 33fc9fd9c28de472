import pytest

from hybridsim.checks.static_check import apply_faults, static_check
from hybridsim.cli import main
from hybridsim.digital.console import analog_from_tape
from hybridsim.tape.build import build_tape
from hybridsim.tape.runtape import load_tape

from conftest_problems import PROBLEMS


@pytest.fixture(scope="module")
def vdp_tape(tmp_path_factory):
    d = tmp_path_factory.mktemp("vdp")
    return build_tape(PROBLEMS / "vanderpol.yaml", d / "vdp.yaml").tape_path


def _check(path, faults=()):
    tape = load_tape(path)
    apply_faults(tape, list(faults))
    return static_check(tape, analog_from_tape(tape))


def test_static_check_passes_and_matches_the_equations(vdp_tape):
    rep = _check(vdp_tape)
    assert rep.passed and not rep.overloads
    tape = load_tape(vdp_tape)
    sec = tape.sections["static_check"]
    # expected derivative of v at the test point, straight from the equations:
    # v' = mu (1 - x²) v - x, in MU/s = v'/V
    x, v = sec["states"]["x"], sec["states"]["v"]
    V = tape.sections["scaling"]["maxima"]["v"]["max"]
    row = next(r for r in rep.rows if r.id == "v" and r.quantity == "derivative")
    assert row.expected == pytest.approx(((1 - x * x) * v - x) / V, rel=1e-9)
    assert abs(row.measured - row.expected) <= row.limit


@pytest.mark.parametrize("fault, culprit", [
    ("gain:v:1=10", "v"),          # wrong input gain on the integrator
    ("sign:x:1", "x"),             # a sign error (extra inversion)
    ("wire:v:3=negv", "v"),        # a miswired input
    ("pot:knl=0.3", "knl"),        # a pot set wrong
    ("wire:x2v:y=x", "x2v"),       # a multiplier port miswired
])
def test_injected_faults_are_caught_and_named(vdp_tape, fault, culprit):
    rep = _check(vdp_tape, [fault])
    assert not rep.passed
    assert culprit in rep.failed_ids


def test_check_cli_with_a_fault_exits_1(vdp_tape, tmp_path, capsys):
    assert main(["check", str(vdp_tape), "--static", "--out", str(tmp_path)]) == 0
    assert main(["check", str(vdp_tape), "--static", "--fault", "gain:v:1=10", "--out", str(tmp_path)]) == 1
    assert (tmp_path / "check.json").exists()


def test_bad_fault_spec_is_an_input_error(vdp_tape, tmp_path):
    assert main(["check", str(vdp_tape), "--fault", "bogus:v", "--out", str(tmp_path)]) == 2
