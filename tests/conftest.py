"""Shared test fixtures: paths, and small patches built in code."""
from __future__ import annotations

from pathlib import Path

import pytest

from hybridsim.machine import AnalogConsole, patch_from_mapping

ROOT = Path(__file__).resolve().parent.parent
RUNTAPES = ROOT / "runtapes"
PATCHBOARDS = ROOT / "patchboards"


def make_patch(*components: dict, name: str = "test"):
    """A validated patch from component mappings."""
    return patch_from_mapping({"patchboard": name, "components": list(components)})


def console_for(*components: dict, step: float = 0.01, **kw) -> AnalogConsole:
    return AnalogConsole(make_patch(*components), step=step, **kw)


@pytest.fixture
def root() -> Path:
    return ROOT
