"""The digital console: drives the analog console from a run tape at interrupts."""
from .console import DigitalConsole, RunResult, analog_from_tape

__all__ = ["DigitalConsole", "RunResult", "analog_from_tape"]
