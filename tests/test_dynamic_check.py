import numpy as np
import pytest

from hybridsim.checks.dynamic_check import dynamic_check
from hybridsim.checks.static_check import apply_faults
from hybridsim.tape.build import build_tape
from hybridsim.tape.runtape import load_tape

from conftest_problems import PROBLEMS


@pytest.fixture(scope="module")
def mathieu(tmp_path_factory):
    d = tmp_path_factory.mktemp("mathieu")
    return build_tape(PROBLEMS / "mathieu.yaml", d / "m.yaml").tape_path


def test_mathieu_dac_coefficient_dynamic_check_passes(mathieu, tmp_path):
    tape = load_tape(mathieu)
    assert "cx" in tape.dacs
    # the DAC table holds c(t) = 2 - cos 2t at every update point, resampled by straight
    # lines from the 0.01 s CSV table
    pts = tape.update_points()
    csv = np.loadtxt(PROBLEMS / "mathieu_c.csv", delimiter=",", skiprows=1)
    assert np.allclose(tape.dacs["cx"].values, np.interp(pts, csv[:, 0], csv[:, 1]), atol=1e-9)
    assert np.allclose(tape.dacs["cx"].values, 2 - np.cos(2 * pts), atol=1e-4)
    rep = dynamic_check(tape, plot=tmp_path / "dyn.png")
    assert rep.passed, rep.errors
    assert max(rep.errors.values()) < 0.1
    assert (tmp_path / "dyn.png").stat().st_size > 1000


def test_reference_is_the_unscaled_equations(mathieu):
    # the reference of x must satisfy the Mathieu equation: compare with an independent RK4
    tape = load_tape(mathieu)
    rep = dynamic_check(tape)
    h = 1e-4
    x, v = 0.5, 0.0
    f = lambda t, x, v: (v, -(2 - np.cos(2 * t)) * x)
    out = {}
    n = int(round(2.0 / h))
    for k in range(n + 1):
        if k % 1000 == 0:
            out[k // 1000] = x
        t = k * h
        a = f(t, x, v); b = f(t + h / 2, x + h / 2 * a[0], v + h / 2 * a[1])
        c = f(t + h / 2, x + h / 2 * b[0], v + h / 2 * b[1]); d = f(t + h, x + h * c[0], v + h * c[1])
        x += h / 6 * (a[0] + 2 * b[0] + 2 * c[0] + d[0]); v += h / 6 * (a[1] + 2 * b[1] + 2 * c[1] + d[1])
    for j, xv in out.items():
        i = int(np.argmin(np.abs(rep.t - j * 0.1)))
        assert rep.digital["x"][i] == pytest.approx(xv, abs=1e-5)


def test_dynamic_check_fails_when_the_patch_is_wrong(mathieu):
    tape = load_tape(mathieu)
    apply_faults(tape, ["pot:kv=0.9"])
    rep = dynamic_check(tape)
    assert not rep.passed and rep.failed


def test_a_faulted_check_reports_beside_the_good_one(tmp_path):
    """`check --fault` writes into its own folder; the good run's check.json and plot stay."""
    import json
    from pathlib import Path
    from hybridsim.cli import main
    built = Path(__file__).resolve().parent.parent / "runtapes" / "problems" / "built" / "damped.yaml"
    assert main(["check", str(built), "--out", str(tmp_path)]) == 0
    good = (tmp_path / "check.json").read_bytes()
    png = (tmp_path / "dynamic_check.png").read_bytes()
    assert main(["check", str(built), "--out", str(tmp_path), "--fault", "gain:v:1=10"]) == 1
    assert (tmp_path / "check.json").read_bytes() == good
    assert (tmp_path / "dynamic_check.png").read_bytes() == png
    bad = json.loads((tmp_path / "faulted_gain-v-1=10" / "check.json").read_text())
    assert bad["faults_injected"] and not bad["passed"]
