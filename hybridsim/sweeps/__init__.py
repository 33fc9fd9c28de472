"""Sweeps: a grid or Monte Carlo over pots, ICs, parameters and DAC scale factors, run as
compiled batches on this machine or on Dask distributed (:mod:`~hybridsim.sweeps.engine`),
from a tape's ``sweep:`` section or ``--vary`` flags (:mod:`~hybridsim.sweeps.spec`)."""
from .engine import SweepResult, run_chunk, run_sweep
from .spec import Axis, SweepSpec, load_sweep_spec, vary_flags

__all__ = ["SweepResult", "run_chunk", "run_sweep", "Axis", "SweepSpec", "load_sweep_spec", "vary_flags"]
