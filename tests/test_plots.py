"""Plot annotations that carry numbers: the engineering axis of a built tape's strip chart
(scale and unit from the tape's scaling record) and the dynamic-check overlay's title."""
from __future__ import annotations

from pathlib import Path

import pytest

from hybridsim.checks.dynamic_check import DynamicReport, overlay_title
from hybridsim.report.run_report import engineering_units
from hybridsim.tape.runtape import load_tape

ROOT = Path(__file__).resolve().parent.parent


def test_engineering_units_come_from_the_tapes_scaling_record():
    tape = load_tape(ROOT / "runtapes" / "problems" / "built" / "damped.yaml")
    sig = tape.sections["scaling"]["signals"]
    eng = engineering_units(tape)
    assert set(eng) == set(sig)
    for sid, (scale, label) in eng.items():
        assert scale == pytest.approx(float(sig[sid]["scale"]))
    assert eng["x"][1] == "x [m]" and eng["v"][1] == "v [m/s]" and eng["negv"][1] == "-(v) [m/s]"
    assert engineering_units(load_tape(ROOT / "runtapes" / "harmonic.yaml")) == {}   # hand tape: MU only


def test_overlay_title_names_the_verdict_the_worst_error_and_the_fault():
    rep = DynamicReport(tolerance=0.1)
    rep.errors, rep.at_time = {"x": 0.05, "v": 0.3}, {"x": 1.0, "v": 2.5}
    title = overlay_title(rep, "damped", ["gain fault on 'v' input 1 = 10"])
    assert title.startswith("dynamic check FAIL: damped") and "worst 0.3 % FS on v at t = 2.5 s" in title
    assert "injected fault: gain fault on 'v' input 1 = 10" in title
    rep.errors["v"] = 0.01
    assert overlay_title(rep, "damped").startswith("dynamic check PASS")
