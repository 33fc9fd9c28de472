"""``hybridsim run TAPE --set …`` what-ifs and ``--json``: the override reaches the
machine (checked against the closed form of the harmonic oscillator), meets the tape's
own validation, and an error names the ``--set`` it came from."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from hybridsim.cli import main
from hybridsim.tape.overrides import parse_set

ROOT = Path(__file__).resolve().parent.parent
HARMONIC = str(ROOT / "runtapes" / "harmonic.yaml")


def test_overrides_reach_the_machine_closed_form(tmp_path, capsys):
    # x'' = -k x with k = 0.25, x(0) = 0.3: x = 0.3 cos(t/2); step 5 ms, RK4
    code = main(["run", HARMONIC, "--out", str(tmp_path), "--set", "kx=0.25", "--set", "ic.x=0.3",
                 "--set", "run.step=5e-3", "--json"])
    out = capsys.readouterr().out
    assert code == 0
    summary = json.loads(out)                       # stdout holds the JSON summary and nothing else
    assert summary["step_s"] == 5e-3 and summary["steps"] == 4000
    z = np.load(tmp_path / "harmonic_trace.npz")
    assert np.max(np.abs(z["x"] - 0.3 * np.cos(0.5 * z["t"]))) < 1e-6
    assert json.loads((tmp_path / "harmonic_summary.json").read_text()) == summary


def test_later_override_wins_and_a_parameter_override_sets_the_component(tmp_path):
    assert main(["run", HARMONIC, "--out", str(tmp_path), "--quiet", "--set", "kx=0.5",
                 "--set", "kx=1.0", "--set", "x.ic=0.2", "--set", "ic.x=0.2"]) == 0
    z = np.load(tmp_path / "harmonic_trace.npz")
    assert np.max(np.abs(z["x"] - 0.2 * np.cos(z["t"]))) < 1e-6


@pytest.mark.parametrize("override, says", [
    ("kx=4", "--set kx=4"),                  # a pot above 1: the tape's own check, naming the override
    ("nosuch=0.3", "--set nosuch=0.3"),
    ("run.step=abc", "--set run.step=abc"),
    ("foo", "is not an override"),
    ("run.=3", "is not an override"),
    ("a.b.c=1", "names no setting"),
])
def test_a_bad_override_is_one_clear_line(tmp_path, capsys, override, says):
    assert main(["run", HARMONIC, "--out", str(tmp_path), "--set", override]) == 2
    err = capsys.readouterr().err
    assert says in err and len(err.strip().splitlines()) == 1


def test_parse_set_paths():
    assert parse_set("kx=0.4") == (["pots", "kx"], 0.4)
    assert parse_set("pot.kx=1e-3") == (["pots", "kx"], 1e-3)
    assert parse_set("ic.x=-0.3") == (["ics", "x"], -0.3)
    assert parse_set("run.method=euler") == (["run", "method"], "euler")
    assert parse_set("pace.mode=paced") == (["pace", "mode"], "paced")
    assert parse_set("x.rate=10") == (["params", "x", "rate"], 10.0)
    assert parse_set("time_scale=100") == (["time_scale"], 100.0)
    assert math.isnan(parse_set("kx=nan")[1])       # read as a number; the tape's check refuses it
