"""Shared test fixtures: paths, small patches built in code, and the check that a command
refuses bad input the way every command must (one error line, exit 2, no traceback).

The suite keeps out of the user's files: it compiles into its own kernel cache under pytest's
temporary directory (cold on every run, so CI measures what a fresh machine pays), keeps
matplotlib's font cache and hypothesis's files there too (and no example database).  The cache is
chosen in :func:`pytest_configure`, before any test module imports hybridsim (and so numba):
``hybridsim.machine`` reads ``$HYBRIDSIM_CACHE`` when it is imported, and every subprocess a
test starts inherits it.  ``HYBRIDSIM_TEST_CACHE=DIR`` names a cache to keep between runs
instead (a warm cache for quick local runs of a few files).  Nothing in this module imports
hybridsim at import time.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
RUNTAPES = ROOT / "runtapes"
PATCHBOARDS = ROOT / "patchboards"

#: Set by the first pytest process (the xdist controller too) to the suite's kernel cache;
#: workers and subprocesses inherit it and so share one cache.
TEST_CACHE_ENV = "HYBRIDSIM_TEST_CACHE"


@pytest.hookimpl(trylast=True)      # after pytest's tmp_path setup
def pytest_configure(config: pytest.Config) -> None:
    """Point hybridsim's kernel cache, numba's cache and matplotlib's config at the suite's
    own directory (pytest's base temporary directory, shared by xdist workers)."""
    base = os.environ.get(TEST_CACHE_ENV)
    if not base:
        base = str(config._tmp_path_factory.getbasetemp() / "hybridsim-cache")
        os.environ[TEST_CACHE_ENV] = base
    cache = Path(base)
    cache.mkdir(parents=True, exist_ok=True)
    os.environ["HYBRIDSIM_CACHE"] = str(cache)
    os.environ["NUMBA_CACHE_DIR"] = str(cache / "numba")
    os.environ["MPLCONFIGDIR"] = str(cache / "matplotlib")
    os.environ["HYPOTHESIS_STORAGE_DIRECTORY"] = str(cache / "hypothesis")
    import sys
    numba_config = sys.modules.get("numba.core.config")
    if numba_config is not None:    # a plugin imported numba first: move its cache too
        numba_config.CACHE_DIR = str(cache / "numba")
    if os.environ.get("PYTEST_XDIST_WORKER"):
        # an xdist worker starts with Ctrl-C ignored, and a subprocess would inherit that: the
        # Ctrl-C tests need Python's own handling, in the worker and in what it starts
        import signal
        if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
            signal.signal(signal.SIGINT, signal.default_int_handler)
    from hypothesis import settings
    settings.register_profile("hybridsim-tests", database=None)
    settings.load_profile("hybridsim-tests")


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


#: An oscillator x/v driven by a relay with hysteresis through a pot, with a limiter, dead band,
#: comparator-driven switch and track-and-hold, a delay and a multiplier on it: the core of
#: the every-kind patches that compare kernels (tests/test_kernels.py, tests/test_lean_pipeline.py).
RELAY_OSCILLATOR_CORE = (
    {"id": "v", "type": "integrator", "inputs": ["x", {"from": "kr", "gain": 10}]},
    {"id": "x", "type": "integrator", "ic": 0.9, "inputs": ["nv"]},
    {"id": "nv", "type": "inverter", "inputs": ["v"]},
    {"id": "rl", "type": "relay", "input": "x", "deadband": 0.2, "hysteresis": 0.05, "magnitude": 0.5},
    {"id": "kr", "type": "pot", "setting": 0.01, "input": "rl"},
    {"id": "lim", "type": "limiter", "input": "v", "low": -0.3, "high": 0.3},
    {"id": "db", "type": "deadband", "input": "lim", "width": 0.1},
    {"id": "cmp", "type": "comparator", "inputs": ["x"], "hysteresis": 0.1},
    {"id": "sw", "type": "switch", "control": "cmp", "a": "db", "b": "lim"},
    {"id": "th", "type": "track_hold", "input": "x", "control": "cmp"},
    {"id": "dl", "type": "delay", "input": "x", "time": 0.05},
    {"id": "m", "type": "multiplier", "x": "x", "y": "dl"},
)


def make_patch(*components: dict, name: str = "test"):
    """A validated patch from component mappings."""
    from hybridsim.machine import patch_from_mapping
    return patch_from_mapping({"patchboard": name, "components": list(components)})


def set_chunk_size(monkeypatch, chunk: int, fused_up_to: int | None = None) -> None:
    """Make the straight-line kernel split patches above ``chunk`` components into chunks of
    ``chunk``: both ``kernel.CHUNK`` and the fused loop's own bound ``kernel.FUSED_UP_TO``
    (``fused_up_to``, default ``chunk``) — a test that set only ``CHUNK`` got the fused loop."""
    from hybridsim.machine import kernel
    monkeypatch.setattr(kernel, "CHUNK", chunk)
    monkeypatch.setattr(kernel, "FUSED_UP_TO", chunk if fused_up_to is None else fused_up_to)


def console_for(*components: dict, step: float = 0.01, **kw):
    from hybridsim.machine import AnalogConsole
    return AnalogConsole(make_patch(*components), step=step, **kw)


@pytest.fixture
def root() -> Path:
    return ROOT
