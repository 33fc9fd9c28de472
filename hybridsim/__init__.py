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

import importlib
import sys
import types
from typing import Any

__version__ = "0.1.0"

#: Names of :mod:`hybridsim.api` offered at the top level.
API = ("load_tape", "run", "build", "check", "sweep", "Console", "OptimizeResult",
       "write_run_files", "to_statespace", "synth_outfb", "synth_gains")

__all__ = ["__version__", "optimize", *API]


class _CallableOptimize(types.ModuleType):
    """The ``hybridsim.optimize`` package, callable as :func:`hybridsim.api.optimize`."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        from .api import optimize
        return optimize(*args, **kwargs)


class _Hybridsim(types.ModuleType):
    """``hybridsim.optimize`` is both a package (the optimiser) and the API's function: the
    attribute is the package made callable, whatever was imported first."""

    @property
    def optimize(self) -> Any:
        mod = importlib.import_module(__name__ + ".optimize")
        if not isinstance(mod, _CallableOptimize):
            mod.__class__ = _CallableOptimize
        return mod

    @optimize.setter
    def optimize(self, value: Any) -> None:   # the import system's binding of the subpackage
        pass


sys.modules[__name__].__class__ = _Hybridsim


def __getattr__(name: str) -> Any:
    if name in API:
        from . import api
        value = getattr(api, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hybridsim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(API) | {"optimize"})
