"""Pacing: keeping the wall clock at the time scale, and the priority-interrupt overrun.

The tape's ``pace:`` section (all keys optional)::

    pace:
      mode: paced            # paced | unpaced (default: unpaced)
      time_scale: 1000       # β to keep, problem s per wall s (default: the tape's time_scale)
      drop_factor: 2         # on an overrun divide β by this (repeatedly, as far as needed) …
      drop_increment: 100    # … or subtract this instead (give one of the two)
      min_time_scale: 1      # β is never dropped below this
      spin_us: 1000          # hybrid sleep: sleep until this long before a deadline, then spin
                             # (on this VM a sleep can wake milliseconds late; spinning the
                             # last millisecond keeps 1 ms budgets).  With realtime: true the
                             # default is 300: a SCHED_FIFO sleeper wakes within ~0.1 ms, and a
                             # loop that never sleeps is throttled by the kernel (50 ms of
                             # every second, sched_rt_runtime_us) once it has spun 0.95 s
      overlap: false         # run the analog interval in a worker thread while the
                             # bookkeeping tasks (those writing no DAC) run
      realtime: false        # run the frame loop with real-time scheduling where the OS
                             # permits: SCHED_FIFO, mlockall, one CPU (hybridsim.digital.realtime)
      realtime_priority: 50  # its SCHED_FIFO priority (1-99)

Paced mode gives every update interval a wall budget ``interrupt/β``.  Interrupt
``i`` is due at wall time ``W_i``; the digital side samples, runs its tasks and
transfers the DACs, the analog console integrates interval ``i``, and the
console sleeps until ``W_{i+1} = W_i + budget``.  The **cycle time** of an
interrupt is the wall time of that work (digital tasks + transfer + analog
interval).  When it exceeds the budget the interrupt is **overrun**: the analog
was in HOLD from the missed deadline until the work was done (it does not step
meanwhile), the operator is told at once, β is dropped by the increment (or as
far as needed) until the cycle fits the new budget, the schedule is re-anchored
at the moment the analog leaves HOLD, and the run goes on.

The integrator rates of the patch (scaled for the tape's ``time_scale``) are
not touched when β drops: the problem-time trace is fixed by the tape, and
pacing only decides *when* in wall time each interval runs.
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..machine.wallclock import LOG_ROWS

#: The sleep/spin boundary of a paced run with real-time scheduling (µs), unless the tape sets one.
REALTIME_SPIN_US = 300.0
PACE_KEYS = {"mode", "time_scale", "drop_factor", "drop_increment", "min_time_scale", "spin_us",
             "overlap", "realtime", "realtime_priority"}
MODES = ("paced", "unpaced")


@dataclass
class PaceSettings:
    mode: str = "unpaced"
    time_scale: float = 1.0
    drop_factor: float | None = 2.0
    drop_increment: float | None = None
    min_time_scale: float = 1.0
    spin_us: float = 1000.0
    overlap: bool = False
    realtime: bool = False
    realtime_priority: int = 50

    @property
    def paced(self) -> bool:
        return self.mode == "paced"

    def dropped(self, beta: float, interval: float, cycle: float) -> float:
        """β after an overrun of ``cycle`` wall seconds: one increment, more if needed."""
        new = beta
        for _ in range(10_000):
            if self.drop_increment:
                new = new - self.drop_increment
            else:
                new = new / (self.drop_factor or 2.0)
            if new <= self.min_time_scale:
                return self.min_time_scale
            if interval / new >= cycle:
                return new
        return max(new, self.min_time_scale)

    def as_dict(self) -> dict:
        return asdict(self)


def pace_settings(tape, mode: str | None = None, time_scale: float | None = None,
                  overlap: bool | None = None, realtime: bool | None = None) -> PaceSettings:
    """Settings from the tape's ``pace:`` section with command-line overrides."""
    node = tape.sections.get("pace")
    s = PaceSettings(time_scale=tape.time_scale)
    if node is not None:
        if not isinstance(node, dict):
            raise InputError(f"'pace' is {node!r}", file=tape.file, expected="a mapping (mode, time_scale …)")
        if hasattr(node, "unknown_keys"):
            node.unknown_keys(PACE_KEYS, "the 'pace' section")
        where = getattr(node, "where", lambda k=None: None)
        if "mode" in node:
            if node["mode"] not in MODES:
                raise InputError(f"pace mode {node['mode']!r}", file=tape.file, place=where("mode"),
                                 expected="paced or unpaced")
            s.mode = node["mode"]
        for key in ("time_scale", "drop_factor", "drop_increment", "min_time_scale", "spin_us"):
            if key in node:
                v = node[key]
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v < math.inf:
                    raise InputError(f"pace {key} is {v!r}", file=tape.file, place=where(key),
                                     expected="a positive number")
                setattr(s, key, float(v))
        if "drop_increment" in node and "drop_factor" in node:
            raise InputError("pace gives both drop_factor and drop_increment", file=tape.file,
                             place=where("drop_increment"), expected="one of the two")
        if "drop_increment" in node:
            s.drop_factor = None
        if "drop_factor" in node and not s.drop_factor > 1:
            raise InputError(f"pace drop_factor {s.drop_factor:g}", file=tape.file,
                             place=where("drop_factor"), expected="a factor above 1")
        if "overlap" in node:
            if not isinstance(node["overlap"], bool):
                raise InputError(f"pace overlap is {node['overlap']!r}", file=tape.file,
                                 place=where("overlap"), expected="true or false")
            s.overlap = node["overlap"]
        if "realtime" in node:
            if not isinstance(node["realtime"], bool):
                raise InputError(f"pace realtime is {node['realtime']!r}", file=tape.file,
                                 place=where("realtime"), expected="true or false")
            s.realtime = node["realtime"]
        if "realtime_priority" in node:
            v = node["realtime_priority"]
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 99:
                raise InputError(f"pace realtime_priority is {v!r}", file=tape.file,
                                 place=where("realtime_priority"), expected="a whole number from 1 to 99")
            s.realtime_priority = v
    if mode is not None:
        s.mode = mode
    if time_scale is not None:
        if not time_scale > 0:
            raise InputError(f"time scale {time_scale:g}", expected="a positive time scale")
        s.time_scale = float(time_scale)
    if overlap is not None:
        s.overlap = overlap
    if realtime is not None:
        s.realtime = realtime
    if s.realtime and (node is None or "spin_us" not in node):
        s.spin_us = REALTIME_SPIN_US
    if s.min_time_scale > s.time_scale:
        s.min_time_scale = s.time_scale
    return s


def sleep_until(deadline: float, spin: float = 1e-3, clock=time.perf_counter) -> float:
    """Hybrid sleep: ``time.sleep`` until ``spin`` s before ``deadline``, then spin.

    Returns the wall time on waking (read from ``clock``, which ``deadline`` is on)."""
    now = clock()
    rest = deadline - now - spin
    if rest > 0:
        time.sleep(rest)
    now = clock()
    while now < deadline:
        now = clock()
    return now


@dataclass
class PaceEvent:
    """One entry of the run's event log."""

    kind: str                  # overrun | time_scale_drop | interrupted | stopped | realtime
    interrupt: int
    t: float                   # problem time of the interrupt, s
    wall: float                # wall seconds since the run started
    budget: float = float("nan")
    cycle: float = float("nan")
    hold: float = 0.0          # wall seconds the analog spent in HOLD
    time_scale_from: float = float("nan")
    time_scale_to: float = float("nan")
    text: str = ""

    def as_dict(self) -> dict:
        return {k: v for k, v in asdict(self).items()
                if not (isinstance(v, float) and v != v)}


def overrun_text(ev: PaceEvent) -> str:
    return (f"OVERRUN at interrupt {ev.interrupt} (t = {ev.t:g} s): digital cycle "
            f"{ev.cycle * 1e3:.3f} ms > budget {ev.budget * 1e3:.3f} ms; analog in HOLD "
            f"{ev.hold * 1e3:.3f} ms")


def drop_text(ev: PaceEvent) -> str:
    return (f"TIME SCALE dropped at t = {ev.t:g} s: {ev.time_scale_from:,.6g}× → "
            f"{ev.time_scale_to:,.6g}× real time (budget per interrupt raised to {ev.budget * 1e3:.3f} ms)")


@dataclass
class InterruptLog:
    """Per-interrupt wall-clock figures of one run (seconds)."""

    n: int
    t: np.ndarray = field(init=False)          # problem time of the interrupt
    lateness: np.ndarray = field(init=False)   # wake-up after the deadline
    digital: np.ndarray = field(init=False)    # sample + tasks + transfer
    analog: np.ndarray = field(init=False)     # the interval's integration
    cycle: np.ndarray = field(init=False)      # everything of this interrupt
    budget: np.ndarray = field(init=False)     # interval / β in force
    time_scale: np.ndarray = field(init=False)
    overrun: np.ndarray = field(init=False)
    count: int = 0

    buffer: np.ndarray = field(init=False)     # the rows above, one (7, n) array

    def __post_init__(self) -> None:
        # one block, written with NaN now (its pages touched before the clock starts), in
        # the row order the compiled frame loop writes (wallclock.LOG_ROWS)
        self.buffer = np.full((len(LOG_ROWS), max(self.n, 1)), np.nan)
        for j, name in enumerate(LOG_ROWS):
            setattr(self, name, self.buffer[j, :self.n])
        self.overrun = np.zeros(self.n, dtype=bool)

    def arrays(self) -> dict[str, np.ndarray]:
        c = self.count
        return {"t": self.t[:c], "lateness_s": self.lateness[:c], "digital_s": self.digital[:c],
                "analog_s": self.analog[:c], "cycle_s": self.cycle[:c], "budget_s": self.budget[:c],
                "time_scale": self.time_scale[:c], "overrun": self.overrun[:c].astype(np.int8)}

    def stats(self) -> dict[str, Any]:
        c = self.count
        out: dict[str, Any] = {"interrupts": c, "overruns": int(self.overrun[:c].sum())}
        for name in ("cycle", "digital", "analog", "lateness"):
            a = getattr(self, name)[:c]
            a = a[np.isfinite(a)]
            if a.size:
                out[name + "_us"] = {"min": float(a.min() * 1e6), "median": float(np.median(a) * 1e6),
                                     "p99": float(np.percentile(a, 99) * 1e6), "max": float(a.max() * 1e6)}
        b = self.budget[:c]
        b = b[np.isfinite(b)]
        if b.size:
            out["budget_us"] = {"first": float(b[0] * 1e6), "min": float(b.min() * 1e6),
                                "last": float(b[-1] * 1e6)}
        return out
