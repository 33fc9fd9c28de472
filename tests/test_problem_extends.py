"""A problem file that extends another (``extends: BASE``): the base's sections with the
variant's on top, merged entry by entry in the mapping sections; errors name the file and
line an entry came from."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from hybridsim.tape.digital_sim import simulate
from hybridsim.cli import main
from hybridsim.errors import HybridsimError
from hybridsim.tape.problem import load_problem

from conftest import PATCHBOARDS, RUNTAPES

REENTRY = RUNTAPES / "reentry"


@pytest.fixture()
def damping(tmp_path: Path) -> Path:
    text = (RUNTAPES / "problems" / "optimize_damping.yaml").read_text()
    pb = str((PATCHBOARDS / "scaled" / "damping_opt.yaml").resolve())
    text = text.replace("../../patchboards/scaled/damping_opt.yaml", pb)
    text = text.replace("output: ../../out/optimize_damping\ntape: ../optimize_damping.yaml\n", "")
    (tmp_path / "base.yaml").write_text(text)
    return tmp_path


def test_variant_takes_the_base_and_replaces_entries(damping: Path) -> None:
    (damping / "stiff.yaml").write_text("problem: 1\nextends: base.yaml\nname: stiffer\n"
                                        "constants: {k: 2.0}\nstates: {x: {unit: m, ic: 0.4, max: 1.0}}\n")
    base, var = load_problem(damping / "base.yaml"), load_problem(damping / "stiff.yaml")
    assert var.name == "stiffer" and base.name == "damping optimisation"
    assert var.constants == {"k": 2.0, "c": 0.2} and base.constants == {"k": 0.5, "c": 0.2}
    assert var.states["x"].ic == 0.4 and var.states["v"].ic == 0.0
    assert var.run == base.run and var.patchboard == base.patchboard
    # the variant's own equations: x'' + 0.2 x' + 2 x = 0 from x = 0.4 (closed form)
    ref = simulate(var).states_at([3.0])
    s, wd = 0.1, np.sqrt(2.0 - 0.01)
    x3 = 0.4 * np.exp(-s * 3.0) * (np.cos(wd * 3.0) + s / wd * np.sin(wd * 3.0))
    assert ref["x"][0] == pytest.approx(x3, abs=1e-7)


def test_variant_of_a_variant(damping: Path) -> None:
    (damping / "a.yaml").write_text("problem: 1\nextends: base.yaml\nconstants: {k: 2.0}\n")
    (damping / "b.yaml").write_text("problem: 1\nextends: a.yaml\nconstants: {c: 0.5}\n")
    assert load_problem(damping / "b.yaml").constants == {"k": 2.0, "c": 0.5}


@pytest.mark.parametrize("text, words", [
    ("problem: 1\nextends: nothere.yaml\n", ["nothere.yaml", "same directory", "line 2"]),
    ("problem: 1\nextends: ../base.yaml\n", ["same directory"]),
    ("problem: 1\nextends: [base.yaml]\n", ["extends", "line 2"]),
    ("problem: 1\nextends: v.yaml\n", ["cycle"]),
])
def test_bad_extends(damping: Path, capsys, text: str, words: list[str]) -> None:
    (damping / "v.yaml").write_text(text)
    assert main(["tape", "build", str(damping / "v.yaml"), "-o", str(damping / "t.yaml"), "--quiet"]) == 2
    err = capsys.readouterr().err.replace("\n", " ")
    assert "v.yaml" in err and "Traceback" not in err
    for w in words:
        assert w in err, err


def test_an_error_in_an_inherited_entry_names_the_base_file_and_line(damping: Path) -> None:
    text = (damping / "base.yaml").read_text().replace('v: "-k*x - c*v"', 'v: "-k*x - cc*v"')
    (damping / "base.yaml").write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "cc*v" in s)
    (damping / "v.yaml").write_text("problem: 1\nextends: base.yaml\nconstants: {k: 2.0}\n")
    with pytest.raises(HybridsimError) as exc:
        load_problem(damping / "v.yaml")
    msg = str(exc.value)
    assert "cc" in msg and f"line {line} of base.yaml" in msg


def test_reentry_triangular_wave_variant(tmp_path: Path) -> None:
    """reentry_triangle.yaml is reentry.yaml with the commands of Fig. 6.2-8: rate pulses of
    0.04 deg/s, 50 s wide, alternating - a triangular wave of 2 deg peak."""
    base, tri = load_problem(REENTRY / "reentry.yaml"), load_problem(REENTRY / "reentry_triangle.yaml")
    assert tri.equations.keys() == base.equations.keys()
    assert all(tri.equations[s].text == base.equations[s].text for s in base.equations)
    assert tri.constants == base.constants and tri.run == base.run
    t = np.arange(0.0, 396.0)
    # the attitude command is the integral of the rate pulses: 0.04 deg/s from 5 s, sign
    # alternating every 50 s (pitch), from 30 s (bank)
    for name, start in (("alpha_c", 5.0), ("phi_c", 30.0)):
        rate = np.where(t < start, 0.0, np.where(((t - start) // 50) % 2 == 0, 0.04, -0.04))
        expected = np.concatenate([[0.0], np.cumsum(rate[:-1])])
        assert np.allclose(tri.coefficients[name](t), expected, atol=1e-9)
        assert np.max(tri.coefficients[name](t)) == pytest.approx(2.0, abs=1e-9)
    assert np.allclose(base.coefficients["alpha_c"](t)[[4, 5, 14, 15, 25]], [0, 1, 1, 0, -1])
    for k in ("lat_on", "aps_on", "K5", "K_alpha"):
        assert np.array_equal(tri.coefficients[k](t), base.coefficients[k](t))
