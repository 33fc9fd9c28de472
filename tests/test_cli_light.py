"""The top-level ``--version`` and ``--help`` import no command module (and so none of
numpy, numba, scipy, matplotlib): they answer at once.  Checked by what a fresh
interpreter has imported, not by a clock."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

PROBE = """
import contextlib, io, json, sys
from hybridsim.cli import main
out = io.StringIO()
with contextlib.redirect_stdout(out):
    try:
        code = main({argv!r})
    except SystemExit as e:
        code = e.code
heavy = sorted(m for m in ("numpy", "numba", "scipy", "matplotlib", "rich") if m in sys.modules)
print(json.dumps({{"code": code, "out": out.getvalue(), "heavy": heavy}}))
"""


@pytest.mark.parametrize("argv", [["--version"], ["--help"], []])
def test_version_and_help_import_nothing_heavy(argv):
    r = subprocess.run([sys.executable, "-c", PROBE.format(argv=argv)], capture_output=True, text=True,
                       timeout=60)
    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert got["heavy"] == []
    if argv == ["--version"]:
        assert got["code"] == 0 and got["out"].startswith("hybridsim ")
    else:
        assert got["code"] == (0 if argv else 2)
        for cmd in ("run", "check", "tape", "optimize", "synth", "bench"):
            assert f"    {cmd} " in got["out"]


@pytest.mark.parametrize("path, says", [
    ("runtapes/problems/damped.yaml", "hybridsim tape build"),
    ("runtapes/synth/reentry_gains.yaml", "hybridsim synth gains"),
    ("runtapes/synth/sling_load_outfb.yaml", "hybridsim synth outfb"),
    ("runtapes/synth/pitch_jets_phaseplane.yaml", "hybridsim synth phaseplane"),
    ("patchboards/damped.yaml", "hybridsim patch"),
])
def test_a_file_of_another_kind_given_to_run_names_the_command_that_reads_it(path, says, capsys):
    from pathlib import Path
    from hybridsim.cli import main
    root = Path(__file__).resolve().parent.parent
    for cmd in ("run", "pots", "check"):
        assert main([cmd, str(root / path)]) == 2
        err = capsys.readouterr().err
        assert says in err and "not a run tape" in err and len(err.strip().splitlines()) == 1
