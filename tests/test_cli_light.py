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
