"""The Python API: import stays light, runs agree with the exact solutions and with the
command line, the console API runs/reads/restores exactly, the README's Python block and
the example run as written."""
from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hybridsim as hs
from hybridsim.errors import HybridsimError, InputError, MissingDependency

ROOT = Path(__file__).resolve().parent.parent
HARMONIC = ROOT / "runtapes" / "harmonic.yaml"
DAMPED = ROOT / "runtapes" / "damped.yaml"


def test_import_hybridsim_is_light_and_the_api_loads_on_use():
    code = ("import sys, hybridsim as hs; light = 'numpy' not in sys.modules; f = hs.run; "
            "print(light, 'numpy' in sys.modules, f.__module__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60).stdout.split()
    assert out == ["True", "False", "hybridsim.api"]   # the API module itself imports nothing heavy


def test_run_with_a_set_agrees_with_the_exact_solution():
    res = hs.run(HARMONIC, unpaced=True, set={"kx": 0.25})    # ω² = 0.25: x = 0.5 cos(t/2)
    assert res.status == "completed" and res.overloads == []
    np.testing.assert_allclose(res.trace["x"], 0.5 * np.cos(0.5 * res.t), atol=1e-8)
    assert res.t[-1] == pytest.approx(20.0)


def test_run_summary_is_what_the_command_line_writes(tmp_path):
    from hybridsim.cli import main
    assert main(["run", str(HARMONIC), "--unpaced", "--quiet", "--out", str(tmp_path)]) == 0
    written = json.loads((tmp_path / "harmonic_summary.json").read_text())
    res = hs.run(HARMONIC, unpaced=True, out=tmp_path / "api")
    mine = res.summary
    for key in ("status", "steps", "peaks_mu", "relay_switches", "samples", "recorded", "overloads"):
        assert mine[key] == written[key]
    assert json.loads((tmp_path / "api" / "harmonic_summary.json").read_text())["steps"] == 2000
    assert {"trace_npz", "summary", "html_report"} <= set(res.files)


def test_to_pandas_or_a_clear_import_error(monkeypatch):
    res = hs.run(HARMONIC, unpaced=True)
    monkeypatch.setitem(sys.modules, "pandas", None)        # as if not installed
    with pytest.raises(MissingDependency) as e:
        res.to_pandas()
    assert isinstance(e.value, ImportError) and "pip install pandas" in str(e.value)


def test_a_tape_object_is_not_changed_by_set():
    tape = hs.load_tape(HARMONIC)
    hs.run(tape, unpaced=True, set={"kx": 0.5})
    assert tape.pots["kx"] == 1.0


def test_console_run_read_snapshot_restore():
    con = hs.Console(HARMONIC)
    span = con.run(1.0)
    assert con.time == pytest.approx(1.0)
    assert con.read("x") == pytest.approx(0.5 * np.cos(1.0), abs=1e-9)
    assert con.states()["v"] == pytest.approx(-0.5 * np.sin(1.0), abs=1e-9)
    assert span.t[0] == 0.0 and span.t[-1] == pytest.approx(1.0) and span["x"][-1] == con.read("x")
    s = con.snapshot()
    a = con.run(2.0)
    con.restore(s)
    b = con.run(2.0)
    assert np.array_equal(a.values, b.values)
    # two spans recorded back to back are the whole run's trace, bit for bit
    con.reset()
    con.run(10.0)
    con.run(10.0)
    whole = hs.run(HARMONIC, unpaced=True).trace
    assert np.array_equal(con.trace().t, whole.t) and np.array_equal(con.trace().values, whole.values)


def test_console_set_state_and_settings():
    con = hs.Console(DAMPED)
    con.set({"kc": 0.0, "ic.x": 0.3})
    con.reset()
    assert con.states()["x"] == 0.3
    con.set_state("x", 0.6)
    con.run(3.14)                           # undamped, ω = 1: x = 0.6 cos t
    assert con.read("x") == pytest.approx(0.6 * np.cos(3.14), abs=1e-7)


@pytest.mark.parametrize("call, says", [
    (lambda c: c.run(0.015), "whole number"),
    (lambda c: c.set_state("nope", 1.0), "no integrator"),
    (lambda c: c.read("nope"), "no component"),
    (lambda c: c.set_pot("kc", 1.5), "outside 0..1"),
])
def test_console_bad_input(call, says):
    with pytest.raises(HybridsimError, match=says):
        call(hs.Console(DAMPED))


def test_run_bad_input():
    with pytest.raises(InputError, match="not a pot"):
        hs.run(HARMONIC, set={"nope": 0.4})
    with pytest.raises(InputError, match="both"):
        hs.run(HARMONIC, paced=True, unpaced=True)
    with pytest.raises(InputError, match="no static-check"):
        hs.run(HARMONIC, checks=True)
    with pytest.raises(InputError, match="checks="):
        hs.run(HARMONIC, checks="yes")


def _copy_tree(tmp_path: Path) -> None:
    for d in ("runtapes", "patchboards"):
        shutil.copytree(ROOT / d, tmp_path / d)


def test_readme_python_section_runs_as_written(tmp_path):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Python"):]
    block = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    _copy_tree(tmp_path)
    r = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].startswith("completed []") and float(lines[0].split()[-1]) == pytest.approx(0.5 * np.cos(10), abs=1e-6)
    assert lines[1] == "check passed: True" and lines[2].endswith("True")


def test_example_finds_the_exact_damping(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "tune_damping.py")], cwd=tmp_path,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    kc = float(re.search(r"kc = ([0-9.]+)", r.stdout).group(1))
    zeta = -np.log(0.2) / np.sqrt(np.pi ** 2 + np.log(0.2) ** 2)
    assert kc == pytest.approx(2 * zeta, abs=5e-4)
    assert list(tmp_path.iterdir()) == []      # it writes nothing


def test_optimize_returns_the_closed_form_damping_optimum(tmp_path):
    res = hs.optimize(ROOT / "runtapes" / "optimize_damping.yaml", out=tmp_path)
    k, x0 = 0.5, 0.8                 # J = x0²(1/(2c) + c/(2k)), least at c = √k
    c = res.optimum["kc"]
    assert c == pytest.approx(np.sqrt(k), abs=2e-3) and res.mode == "constants"
    assert res.J == pytest.approx(x0 ** 2 * (1 / (2 * c) + c / (2 * k)), rel=2e-5)
    assert res.tape_path.exists() and res.files["report"].exists() and "optimum J" in res.text
    run = hs.run(res.load_tape(), unpaced=True, checks=False)
    assert run.status == "completed"


def test_build_and_check_through_the_api(tmp_path):
    built = hs.build(ROOT / "runtapes" / "problems" / "damped.yaml", out=tmp_path / "d.yaml")
    rep = hs.check(built.tape_path, out=tmp_path / "chk")
    assert rep.passed and (tmp_path / "chk" / "check.json").exists()
    bad = hs.check(built.tape_path, dynamic=False, faults=["sign:v:1"])
    assert not bad.passed and bad.faults


def test_hs_optimize_is_callable_whatever_was_imported_first():
    code = ("import hybridsim.optimize.spec, hybridsim as hs; from hybridsim.optimize import spec; "
            "print(callable(hs.optimize), hs.optimize.spec is spec, hs.optimize.__call__.__module__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60).stdout.split()
    assert out == ["True", "True", "hybridsim"]
