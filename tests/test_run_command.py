"""`hybridsim run TAPE` end to end: tables, trace files, summary, strip chart, and a run
stopped by Ctrl-C or an overload still leaves its trace and says why."""
from __future__ import annotations

import json

import numpy as np
import pytest

from hybridsim.cli import main
from hybridsim.digital import DigitalConsole
from hybridsim.machine.console import AnalogConsole
from hybridsim.tape import load_tape

from conftest import RUNTAPES


@pytest.mark.parametrize("name", ["harmonic", "damped", "vanderpol", "lorenz", "bouncing_ball", "mathieu"])
def test_example_tapes_run_and_write_their_files(name, tmp_path, capsys):
    rc = main(["run", str(RUNTAPES / f"{name}.yaml"), "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "Pot listing" in out and "Overloads" in out and "Run summary" in out
    summary = json.loads((tmp_path / f"{name}_summary.json").read_text())
    assert summary["status"] == "completed"
    assert summary["overloads"] == []          # the examples are scaled to stay in range
    assert max(summary["peaks_mu"].values()) <= 1.0
    data = np.load(tmp_path / f"{name}_trace.npz")
    csv = np.loadtxt(tmp_path / f"{name}_trace.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(csv[:, 0], data["t"])
    assert data["t"][-1] == pytest.approx(summary["problem_time_s"])
    assert (tmp_path / f"{name}_strip.png").read_bytes()[:4] == b"\x89PNG"


def test_ctrl_c_leaves_trace_and_reason(tmp_path, monkeypatch, capsys):
    real = AnalogConsole.run_schedule
    calls = {"n": 0}

    def interrupted(self, *a, **kw):
        calls["n"] += 1
        if calls["n"] == 4:   # warm-up, then two chunks, then the operator presses Ctrl-C
            raise KeyboardInterrupt
        return real(self, *a, **kw)

    monkeypatch.setattr(AnalogConsole, "run_schedule", interrupted)
    rc = main(["run", str(RUNTAPES / "lorenz.yaml"), "--out", str(tmp_path), "--quiet"])
    assert rc == 130
    summary = json.loads((tmp_path / "lorenz_summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert "Ctrl-C" in summary["reason"]
    data = np.load(tmp_path / "lorenz_trace.npz")
    assert 0 < data["t"][-1] < 20.0
    assert data["t"][-1] == pytest.approx(summary["problem_time_s"], abs=0.011)


def test_overload_stop_policy_reports_why(tmp_path, capsys):
    tape = tmp_path / "t.yaml"
    tape.write_text((RUNTAPES / "harmonic.yaml").read_text()
                    .replace("../patchboards/", str(RUNTAPES.parent / "patchboards") + "/")
                    .replace("ics: {x: 0.5, v: 0.0}", "ics: {x: 1.2, v: 0.0}")
                    .replace("record_every: 5", "record_every: 5\n  overload: {threshold: 1.0, policy: stop}"))
    rc = main(["run", str(tape), "--out", str(tmp_path), "--quiet"])
    assert rc == 1
    summary = json.loads((tmp_path / "t_summary.json").read_text())
    assert summary["status"] == "overload"
    assert "overload of 'x' at t = 0 s" in summary["reason"]
    assert summary["overloads"][0]["id"] == "x"


def test_run_is_deterministic():
    tape = load_tape(RUNTAPES / "bouncing_ball.yaml")
    a = DigitalConsole(tape).run()
    b = DigitalConsole(tape).run()
    np.testing.assert_array_equal(a.trace.values, b.trace.values)


def test_quiet_prints_nothing_but_errors(tmp_path, capsys):
    """--quiet: a lit lamp and paced overruns stay off the terminal; the summary files say it all."""
    tape = tmp_path / "t.yaml"
    tape.write_text((RUNTAPES / "harmonic.yaml").read_text()
                    .replace("../patchboards/", str(RUNTAPES.parent / "patchboards") + "/")
                    .replace("ics: {x: 0.5, v: 0.0}", "ics: {x: 1.2, v: 0.0}"))
    rc = main(["run", str(tape), "--out", str(tmp_path), "--quiet", "--paced", "--time-scale", "1000",
               "--inject-slow", "3"])
    out, err = capsys.readouterr()
    assert rc == 0
    assert out == "" and err == ""
    summary = json.loads((tmp_path / "t_summary.json").read_text())
    assert summary["overloads"][0]["id"] == "x"            # the lamp is in the summary …
    assert summary["pace"]["overruns"] >= 1                # … and so are the overruns
    # an error still reaches the terminal (stderr), once
    tape.write_text(tape.read_text().replace("record_every: 5",
                                             "record_every: 5\n  overload: {threshold: 1.0, policy: stop}"))
    rc = main(["run", str(tape), "--out", str(tmp_path), "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 1 and out == ""
    assert "overload of 'x'" in err
