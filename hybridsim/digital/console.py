"""The digital console: sets the analog console up from a run tape and drives it.

At every data update point (interrupt) the digital side loads the next row of
every DAC table; the analog side integrates the interval between.  Unpaced
("fast-time") runs go as fast as the machine allows, several intervals per
compiled call, and report the achieved time scale.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..machine.console import AnalogConsole, Overload, Trace
from ..tape.runtape import RunTape


def analog_from_tape(tape: RunTape, kernel: str | None = None) -> AnalogConsole:
    """An analog console with the tape's patch, pots, ICs and parameters set, in mode IC."""
    run = tape.run
    console = AnalogConsole(tape.patch, step=run.step, method=run.method, time_scale=tape.time_scale,
                            record=run.record, record_every=run.record_every,
                            overload_threshold=run.overload_threshold,
                            overload_policy=run.overload_policy, kernel=kernel or run.kernel)
    for cid, prm in tape.params.items():
        for name, value in prm.items():
            console.set_param(cid, name, value)
    for pid, k in tape.pots.items():
        console.set_pot(pid, k)
    for iid, ic in tape.ics.items():
        console.set_ic(iid, ic)
    console.reset()
    return console


@dataclass
class RunResult:
    """What a run produced, and why it ended."""

    tape: RunTape
    trace: Trace
    status: str                     # "completed", "overload", "interrupted", "error"
    reason: str
    steps: int
    problem_time: float
    wall_seconds: float
    overloads: list[Overload]
    peaks: dict[str, float]
    relay_switches: dict[str, int]
    compile_seconds: dict[str, float]
    kernel_kind: str
    extra: dict = field(default_factory=dict)

    @property
    def achieved_time_scale(self) -> float:
        """Problem seconds per wall second."""
        return self.problem_time / self.wall_seconds if self.wall_seconds > 0 else float("inf")

    @property
    def ns_per_step(self) -> float:
        return 1e9 * self.wall_seconds / self.steps if self.steps else float("nan")


class DigitalConsole:
    """Drives one run tape on an analog console."""

    def __init__(self, tape: RunTape, kernel: str | None = None) -> None:
        self.tape = tape
        self.analog = analog_from_tape(tape, kernel)
        self.dac_ids, self.dac_table, self.dac_scale = tape.dac_arrays()

    def run(self, progress: Callable[[int, int], None] | None = None,
            chunk_intervals: int | None = None) -> RunResult:
        """An unpaced run of the whole tape from mode IC.

        ``progress(done, total)`` is called between compiled calls of
        ``chunk_intervals`` intervals.  Ctrl-C ends the run at the next chunk
        boundary with its trace so far.
        """
        a = self.analog
        run = self.tape.run
        n_int, spi = run.n_intervals, run.steps_per_interval
        chunk = chunk_intervals or max(1, min(n_int, (n_int + 99) // 100, max(1, 200_000 // spi)))
        status, reason = "completed", "ran to the end"
        a.warm_up()
        a.reset()
        wall = 0.0
        done = 0
        try:
            while done < n_int:
                end = min(n_int, done + chunk)
                t0 = time.perf_counter()
                st = a.run_schedule(n_int, spi, self.dac_ids, self.dac_table, self.dac_scale,
                                    first_interval=done, end_interval=end)
                wall += time.perf_counter() - t0
                done = a.intervals_done
                if progress:
                    progress(done, n_int)
                if st:
                    status = "overload" if st == 1 else "error"
                    reason = (f"overload policy '{run.overload_policy}': " if st == 1 else "") + a.stop_reason
                    break
        except KeyboardInterrupt:
            status, reason = "interrupted", f"interrupted by the operator (Ctrl-C) at t = {a.time:g} s"
        return self._result(status, reason, wall)

    def _result(self, status: str, reason: str, wall: float) -> RunResult:
        a = self.analog
        return RunResult(tape=self.tape, trace=a.trace(), status=status, reason=reason, steps=a.k,
                         problem_time=a.time, wall_seconds=wall, overloads=a.overloads(),
                         peaks=a.peaks(), relay_switches=a.relay_switches(),
                         compile_seconds=dict(a.kernel.compile_seconds), kernel_kind=a.kernel.kind)
