"""hybridsim — a software hybrid computer.

Analog console (``hybridsim.machine``), digital console (``hybridsim.digital``),
run tapes (``hybridsim.tape``), checks (``hybridsim.checks``), optimiser
(``hybridsim.optimize``), design tools (``hybridsim.synth``), sweeps
(``hybridsim.sweeps``), reports (``hybridsim.report``) and the CLI (``hybridsim.cli``).

The Python API (:mod:`hybridsim.api`) is here, loaded on first use so that
``import hybridsim`` (and ``hybridsim --version``) stays light::

    import hybridsim as hs
    res = hs.run("runtapes/mathieu.yaml", unpaced=True, set={"kx": 0.4})
"""
from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

#: Names of :mod:`hybridsim.api` offered at the top level.
API = ("load_tape", "run", "build", "check", "optimize", "sweep", "Console", "OptimizeResult",
       "write_run_files", "to_statespace", "synth_outfb", "synth_gains")

__all__ = ["__version__", *API]


def __getattr__(name: str) -> Any:
    if name in API:
        from . import api
        value = getattr(api, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hybridsim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(API))
