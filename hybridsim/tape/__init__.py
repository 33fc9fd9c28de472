"""Run tapes: loading, and (see the other modules) building them from problems."""
from .runtape import DacTable, RunSettings, RunTape, load_tape, tape_from_mapping

__all__ = ["DacTable", "RunSettings", "RunTape", "load_tape", "tape_from_mapping"]
