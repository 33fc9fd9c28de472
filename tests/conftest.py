"""Shared test fixtures: paths, small patches built in code, and the check that a command
refuses bad input the way every command must (one error line, exit 2, no traceback)."""
from __future__ import annotations

from pathlib import Path

import pytest

from hybridsim.machine import AnalogConsole, patch_from_mapping

ROOT = Path(__file__).resolve().parent.parent
RUNTAPES = ROOT / "runtapes"
PATCHBOARDS = ROOT / "patchboards"


#: A small valid patchboard (a harmonic oscillator) that the bad-input tests break one key at a time.
GOOD_PATCH = """\
patchboard: t
components:
  - {id: x, type: integrator, ic: 0.5, inputs: [nv]}
  - {id: v, type: integrator, inputs: [k]}
  - {id: nv, type: inverter, inputs: [v]}
  - {id: k, type: pot, setting: 0.5, input: x}
"""


def error_lines(stderr: str) -> list[str]:
    """The error lines of a command's stderr (``error: ...``)."""
    return [ln for ln in stderr.splitlines() if "error:" in ln]


def cli_error(argv: list[str], capsys) -> str:
    """Run the command line on ``argv``; it must refuse: exit code 2, no traceback, and one
    error line on stderr.  Returns stderr with its whitespace collapsed, for the message checks."""
    from hybridsim.cli import main
    rc = main(argv)
    err = capsys.readouterr().err
    flat = " ".join(err.split())
    assert rc == 2, flat
    assert "Traceback" not in err, err
    assert len(error_lines(err)) == 1, err
    return flat


def make_patch(*components: dict, name: str = "test"):
    """A validated patch from component mappings."""
    return patch_from_mapping({"patchboard": name, "components": list(components)})


def console_for(*components: dict, step: float = 0.01, **kw) -> AnalogConsole:
    return AnalogConsole(make_patch(*components), step=step, **kw)


@pytest.fixture
def root() -> Path:
    return ROOT
