"""Pots and DACs as a user sees them (issue 9, item 5): requested, dialled, relative
error; ``pot_tolerance``; ``resolution: 0``; the DAC LSB against its signal; round scale
factors in ``tape build``."""
from __future__ import annotations

import json

import numpy as np
import pytest

from hybridsim.cli import main
from hybridsim.digital.console import DigitalConsole, analog_from_tape
from hybridsim.tape.pot_listing import pot_listing
from hybridsim.tape import load_tape
from hybridsim.tape.build import build_tape

from conftest import PATCHBOARDS
from conftest_problems import write_osc

TAPE = f"""\
runtape: 1
name: harmonic, omega² = 7/15
patchboard: {PATCHBOARDS / 'harmonic.yaml'}
pots: {{kx: 0.4666666666666667}}
ics: {{x: 0.5, v: 0.0}}
run: {{length: 200.0, step: 0.01, method: rk4, interrupt: 1.0, record: [x, v], record_every: 5}}
"""


def _tape(tmp_path, extra="", text=TAPE):
    f = tmp_path / "t.yaml"
    f.write_text(text + extra)
    return load_tape(f)


def _row(tape, cid="kx"):
    return next(r for r in pot_listing(tape, analog_from_tape(tape)) if r["id"] == cid)


def test_pot_listing_shows_requested_dialled_and_relative_error(tmp_path):
    row = _row(_tape(tmp_path))
    assert row["requested"] == pytest.approx(7 / 15, rel=1e-15)
    assert row["dialled"] == pytest.approx(0.4667, abs=1e-15)
    assert row["error"] == pytest.approx((0.4667 - 7 / 15) / (7 / 15), rel=1e-9)   # 7.1e-5
    assert 7.1e-5 < row["error"] < 7.2e-5
    assert row["flag"] == "ok"                             # below the default pot_tolerance 1e-3


def test_pot_tolerance_flags_rounding(tmp_path):
    row = _row(_tape(tmp_path, "pot_tolerance: 5.0e-5\n"))
    assert row["flag"] == "rounding" and "7.1e-05 off 0.466667" in row["advice"]
    # a low setting rounds worse: 0.01234 → 0.0123 is 3.2e-3 off, beyond the default 1e-3
    row = _row(_tape(tmp_path, text=TAPE.replace("0.4666666666666667", "0.01234")))
    assert row["dialled"] == pytest.approx(0.0123) and row["error"] == pytest.approx(0.04 / 12.34, rel=1e-9)
    assert row["flag"] == "rounding"


def test_resolution_zero_is_listed_exact(tmp_path, capsys):
    tape = _tape(tmp_path, "params: {kx: {resolution: 0.0}}\n")
    row = _row(tape)
    assert row["flag"] == "exact" and row["error"] == 0.0 and row["dialled"] == 7 / 15
    assert main(["pots", str(tmp_path / "t.yaml")]) == 0
    out = capsys.readouterr().out
    assert "0.4666666667" in out and "exact" in out and "0.4667 " not in out


def test_listing_error_bounds_the_trace_error(tmp_path):
    """x = A cos(ω t): a pot dialled at relative error ε moves ω by ε/2, so over T the trace
    is off by at most A·ω·(ε/2)·T — the listing's number tells the user how far off it is."""
    exact = _tape(tmp_path, "params: {kx: {resolution: 0.0}}\n")
    dialled = _tape(tmp_path)
    eps = _row(dialled)["error"]
    a = DigitalConsole(exact).run().trace
    b = DigitalConsole(dialled).run().trace
    diff = float(np.max(np.abs(a["x"] - b["x"])))
    bound = 0.5 * np.sqrt(7 / 15) * (eps / 2) * 200.0
    assert 0.8 * bound < diff <= 1.01 * bound        # 2.44e-3 MU over 200 s (0.24 % FS) for ε = 7.1e-5


def test_dac_listing_shows_lsb_against_its_signal(tmp_path):
    text = TAPE.replace(f"{PATCHBOARDS / 'harmonic.yaml'}", "p.yaml").replace("pots: {kx: 0.4666666666666667}\n", "")
    (tmp_path / "p.yaml").write_text("""\
patchboard: d
components:
  - {id: d, type: dac, bits: 8}
  - {id: e, type: dac, bits: 16}
  - {id: x, type: integrator, inputs: [d, e]}
  - {id: v, type: integrator, inputs: [x]}
""")
    tape = _tape(tmp_path, "dacs:\n  d: {time: [0, 200], values: [0.1, 0.5], scale: 0.1}\n"
                           "  e: {time: [0, 200], values: [0.1, 0.5], scale: 0.1}\n", text=text)
    rows = {r["id"]: r for r in pot_listing(tape, analog_from_tape(tape))}
    d, e = rows["d"], rows["e"]
    assert d["lsb"] == 2.0 ** -7 and e["lsb"] == 2.0 ** -15
    peak = 0.1 * (0.1 + 0.4 * 199 / 200)          # the table at the last update point, t = 199 s, in MU
    assert d["error"] == pytest.approx(2.0 ** -7 / peak) and d["lsb_units"] == pytest.approx(2.0 ** -7 / 0.1)
    assert d["flag"] == "coarse" and "LSB 0.00781 MU is 0.16 of the signal" in d["advice"]
    assert e["flag"] == "ok" and e["error"] == pytest.approx(2.0 ** -15 / peak)


@pytest.mark.parametrize("extra, words", [
    ("pot_tolerance: .nan\n", "'pot_tolerance' is nan"),
    ("pot_tolerance: loose\n", "'pot_tolerance' is 'loose'"),
    ("pot_tolerance: -1.0e-3\n", "positive number"),
    ("pot_tolerance: 1.0e+9\n", "pot_tolerance 1e+09"),
])
def test_bad_pot_tolerance_in_a_tape(tmp_path, capsys, extra, words):
    f = tmp_path / "t.yaml"
    f.write_text(TAPE + extra)
    assert main(["pots", str(f)]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "Traceback" not in err and "t.yaml, line 7" in err and words in err, err


def test_tape_build_picks_round_scales_and_says_when_pots_are_exact(tmp_path):
    """v's maximum is estimated (peak 1.53 × 1.2 = 1.84): rounded up to 2, not 1.9, so the pots
    ω²·X_x·β/(X_v·rate) = 4·1·100/(2·1000) = 0.2 and X_v/X_x… come out exactly settable."""
    p = write_osc(tmp_path, w2=4.0, c=0.4, vmax=1.0, beta=100)
    p.write_text(p.read_text().replace("v: {unit: m/s, ic: 0.0, max: 1.0}", "v: {unit: m/s, ic: 0.0}"))
    res = build_tape(p, tmp_path / "t.yaml")
    assert res.scaling.maxima["v"] == 2.0
    assert all(s.error == 0.0 for s in res.scaling.settings.values() if s.kind == "pot")
    assert res.tape["scaling"]["notes"] == ["every pot is exactly settable at its resolution (3 of 3)"]
    # ω² = 7/15 cannot be made exact by any scale: the build says so, and which pot
    p.write_text(p.read_text().replace("w2: 4.0", "w2: 0.4666666666666667"))
    res = build_tape(p, tmp_path / "t.yaml")
    note = res.tape["scaling"]["notes"][0]
    assert note.startswith("2 of 3 pots exactly settable") and "'kx'" in note and "not round numbers" in note
    kx = next(r for r in res.tape["pot_listing"] if r["id"] == "kx")
    assert kx["error"] == pytest.approx(abs(kx["dialled"] - kx["requested"]) / kx["requested"], rel=1e-12)
    assert kx["error"] > 0


@pytest.mark.parametrize("spec, words", [
    ("scaling: {rates: auto, pot_tolerance: .nan}", "pot_tolerance nan"),
    ("scaling: {rates: auto, pot_tolerance: 2}", "between 0 and 1"),
    ("scaling: {rates: auto, low_setting: fine}", "low_setting 'fine'"),
])
def test_bad_scaling_tolerances(tmp_path, capsys, spec, words):
    p = write_osc(tmp_path)
    p.write_text(p.read_text().replace("scaling: {rates: auto}", spec))
    assert main(["tape", "build", str(p), "-o", str(tmp_path / "t.yaml"), "--quiet"]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "Traceback" not in err and "line 13" in err and words in err, err


def test_built_tape_listing_carries_requested_and_dialled(tmp_path):
    p = write_osc(tmp_path, w2=0.4666666666666667)
    out = tmp_path / "t.yaml"
    assert main(["tape", "build", str(p), "-o", str(out), "--quiet"]) == 0
    assert main(["check", str(out), "--static", "--out", str(tmp_path / "o")]) == 0
    pots = {r["id"]: r for r in json.loads((tmp_path / "o" / "check.json").read_text())["pots"]}
    assert pots["kx"]["requested"] != pots["kx"]["dialled"]
    assert pots["kx"]["dialled"] == pytest.approx(round(pots["kx"]["requested"], 4), abs=1e-15)


def test_tape_build_raises_an_estimated_maximum_to_make_pots_exact(tmp_path, capsys):
    """ω² = 3.085, v estimated (peak ≈ 1.4 × 1.2 → 2): kx = 3.085·1/(2·10) = 0.15425 is not
    settable at four digits; with v's maximum one rung up, 2.5, kx = 0.1234 and every pot is."""
    p = write_osc(tmp_path, w2=3.085, c=0.2, beta=1)
    p.write_text(p.read_text().replace("v: {unit: m/s, ic: 0.0, max: 1.0}", "v: {unit: m/s, ic: 0.0}"))
    res = build_tape(p, tmp_path / "t.yaml")
    sc = res.scaling
    assert sc.maxima["v"] == 2.5 and "raised to 2.5" in sc.maxima_from["v"]
    assert sc.settings["kx"].setting == pytest.approx(0.1234, rel=1e-12)
    assert all(s.error == 0.0 for s in sc.settings.values() if s.kind == "pot")
    assert sc.notes[0].startswith("estimated maxima raised for exactly settable pots: v 2 → 2.5 (2 → 3 of 3")
    # exact_pots: false keeps the first round number, and kx rounds
    p.write_text(p.read_text().replace("scaling: {rates: auto}", "scaling: {rates: auto, exact_pots: false}"))
    sc = build_tape(p, tmp_path / "t.yaml").scaling
    assert sc.maxima["v"] == 2.0 and sc.settings["kx"].setting == pytest.approx(0.15425, rel=1e-12)
    assert sc.settings["kx"].error == pytest.approx(abs(0.1542 - 0.15425) / 0.15425, rel=1e-6) or \
        sc.settings["kx"].error == pytest.approx(abs(0.1543 - 0.15425) / 0.15425, rel=1e-6)
    assert main(["tape", "build", str(p.parent / "problem.yaml"), "-o", str(tmp_path / "u.yaml"), "--quiet"]) == 0
    p.write_text(p.read_text().replace("exact_pots: false", "exact_pots: maybe"))
    capsys.readouterr()
    assert main(["tape", "build", str(p), "-o", str(tmp_path / "u.yaml"), "--quiet"]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert "line 13" in err and "exact_pots 'maybe'" in err and "true or false" in err, err
