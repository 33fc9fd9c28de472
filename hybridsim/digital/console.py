"""The digital console: sets the analog console up from a run tape and drives it.

At every data update point (interrupt ``i``, problem time ``i·interrupt``, an
exact integration-step boundary) the digital side

1. samples the ADC trunks (the analog outputs evaluated at the interrupt,
   before any DAC changes; quantised to each ADC's bits),
2. runs its tasks: the next row of every coefficient table, then the tape's
   digital program (:mod:`hybridsim.digital.programs` — control laws, blending
   logic, performance-index bookkeeping, logging) in tape order,
3. transfers every DAC value to the analog side *at once*: the new values are
   collected in a buffer and written into the DAC registers together, exactly
   at the interrupt (double-buffered, so the analog never sees a half-updated
   set and need not be put in HOLD),
4. lets the analog console integrate the interval (one compiled, ``nogil``
   call).

Two ways to run (see :mod:`hybridsim.digital.pacing`):

* **paced** — wall clock kept at the time scale β; every interrupt's cycle
  time is measured against the wall budget ``interrupt/β``; an overrun puts the
  analog in HOLD, tells the operator (``notify`` callback and the event log),
  drops β, and the run goes on.
* **unpaced** (fast-time) — as fast as the machine allows.  A tape without a
  digital program runs several intervals per compiled call
  (:meth:`AnalogConsole.run_schedule`); with a program, interrupt by interrupt.

Determinism: the digital tasks see only problem-time data and the analog steps
only between transfers, so paced and unpaced runs, with or without overruns
and time-scale drops, give bit-identical traces.

Concurrency: the order above is sequential (sample → compute → transfer →
integrate).  With ``pace.overlap: true`` the tasks that write no DAC (logger,
performance index, slow tasks) run in the main thread while a worker thread
integrates the interval — same results, but on this machine the thread
hand-off (~50–100 µs) costs more than a typical interval's integration
(~10 µs), so sequential is the default; ``benchmarks/paced.py`` measures both.

Ctrl-C during a run ends it at the next interrupt; the trace so far and the
report are kept, with the reason.
"""
from __future__ import annotations

import gc
import signal
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..errors import InputError
from ..machine.kernel import Kernel
from ..machine.console import AnalogConsole, Overload, Trace
from ..machine.support import sample_adcs
from ..machine.wallclock import (CLK_BUDGET, CLK_DEADLINE, CLK_DONE, CLK_PACED, CLK_RETURN_BY,
                                 CLK_SPIN, CLK_TIME_SCALE, CLK_WAKE, LOG_ROWS, PACED_OVERRUN,
                                 PACED_SLEEP, now)
from ..tape.runtape import RunTape
from .pacing import (InterruptLog, PaceEvent, PaceSettings, drop_text, overrun_text, pace_settings,
                     sleep_until)
from .programs import DigitalProgram, TaskContext, build_program
from .realtime import RealtimeSection


def analog_from_tape(tape: RunTape, kernel: "str | Kernel | None" = None, *,
                     record: list[str] | None = None,
                     overload_policy: str | None = None,
                     record_every: int | None = None) -> AnalogConsole:
    """An analog console with the tape's patch, pots, ICs and parameters set, in mode IC.

    ``record``, ``record_every`` and ``overload_policy`` replace the tape's for callers that
    need other signals or samples (a check, the optimiser's index) or must not stop on an
    overload (recording reads the machine and never changes it); ``kernel``
    may be an already compiled :class:`~hybridsim.machine.kernel.Kernel` to share."""
    run = tape.run
    console = AnalogConsole(tape.patch, step=run.step, method=run.method, time_scale=tape.time_scale,
                            record=record or run.record, record_every=record_every or run.record_every,
                            overload_threshold=run.overload_threshold,
                            overload_policy=overload_policy or run.overload_policy,
                            kernel=kernel or run.kernel)
    for cid, prm in tape.params.items():
        for name, value in prm.items():
            console.set_param(cid, name, value)
    for pid, k in tape.pots.items():
        console.set_pot(pid, k)
    for iid, ic in tape.ics.items():
        console.set_ic(iid, ic)
    console.reset()
    return console


#: Under overload policy 'flag' a run whose amplifier peaks above this many times full scale
#: is reported as an overload (exit 1), not as completed: a machine saturates near 1.
RUNAWAY_FACTOR = 10.0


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
    interrupts: InterruptLog | None = None
    events: list[PaceEvent] = field(default_factory=list)
    task_arrays: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def achieved_time_scale(self) -> float:
        """Problem seconds per wall second."""
        return self.problem_time / self.wall_seconds if self.wall_seconds > 0 else float("inf")

    @property
    def ns_per_step(self) -> float:
        return 1e9 * self.wall_seconds / self.steps if self.steps else float("nan")

    @property
    def overruns(self) -> list[PaceEvent]:
        return [e for e in self.events if e.kind == "overrun"]

    @property
    def chart_events(self) -> list[tuple[float, str]]:
        """Overruns and time-scale drops, for the strip chart."""
        return [(e.t, e.kind) for e in self.events if e.kind in ("overrun", "time_scale_drop")]

    @property
    def t(self) -> np.ndarray:
        """Problem times of the recorded samples (s)."""
        return self.trace.t

    @property
    def summary(self) -> dict:
        """The run summary: what ``hybridsim run`` writes as ``NAME_summary.json`` (less the
        list of files written)."""
        import os
        tape = self.tape
        return {
            "tape": tape.file, "name": tape.name, "patchboard": os.path.normpath(tape.patch.file),
            "status": self.status, "reason": self.reason,
            "steps": self.steps, "problem_time_s": self.problem_time,
            "wall_time_s": self.wall_seconds, "ns_per_step": self.ns_per_step,
            "achieved_time_scale": self.achieved_time_scale,
            "method": tape.run.method, "step_s": tape.run.step, "interrupt_s": tape.run.interrupt,
            "time_scale": tape.time_scale, "kernel": self.kernel_kind,
            "compile_or_load_s": self.compile_seconds,
            "overloads": [{"id": o.id, "first_time_s": o.first_time, "peak_mu": o.peak}
                          for o in self.overloads],
            "peaks_mu": self.peaks, "relay_switches": self.relay_switches,
            "recorded": self.trace.names, "samples": int(self.trace.t.shape[0]),
            **self.extra,
        }

    def to_pandas(self):
        """The recorded trace as a :class:`pandas.DataFrame` indexed by problem time ``t``
        (one column per recorded signal, MU).  Needs pandas (``pip install pandas``)."""
        from ..errors import MissingDependency
        try:
            import pandas as pd
        except ImportError:
            raise MissingDependency("RunResult.to_pandas() needs pandas, which is not installed",
                                    expected="pip install pandas") from None
        df = pd.DataFrame(self.trace.values, columns=list(self.trace.names),
                          index=pd.Index(self.trace.t, name="t"))
        return df


Notify = Callable[[PaceEvent], None]


@dataclass(frozen=True)
class FrameTiming:
    """What every interrupt loop reads of the tape and the pace settings (made once per run
    by :meth:`DigitalConsole.frame_timing`)."""

    n_int: int          # interrupts (update intervals) of the run
    spi: int            # integration steps per interval
    interval: float     # problem seconds per interval
    paced: bool         # the wall clock kept at β (False: as fast as the machine allows)
    spin: float         # the sleep/spin boundary before a deadline, wall seconds


#: With real-time scheduling, the frame loop spins this long before its clock starts.
REALTIME_SETTLE_S = 0.005
#: Interrupts of the Python loop run (and thrown away) in the warm-up.
REHEARSAL_INTERRUPTS = 12
#: … at most this many integration steps of them.
REHEARSAL_STEPS = 50_000
#: The compiled frame loop hands back to Python after this much wall time (at the next
#: interrupt): how soon Ctrl-C ends a run whose budgets leave no time to sleep.
FRAME_SLICE_S = 0.02


class DigitalConsole:
    """Drives one run tape on an analog console.

    Parameters
    ----------
    tape:
        The loaded run tape.
    kernel:
        Override of the tape's kernel kind.
    pace:
        Pacing settings (default: from the tape's ``pace:`` section).
    mode, time_scale:
        Overrides of the pace mode (``"paced"``/``"unpaced"``) and of β.
    inject_slow_ms, slow_every:
        Add a slow digital task (testing overruns), overriding the tape's
        ``digital.slow_task_ms``/``slow_every``.
    overlap, realtime:
        Overrides of ``pace.overlap`` and ``pace.realtime`` (real-time scheduling of
        a paced run's frame loop: :mod:`hybridsim.digital.realtime`).
    """

    def __init__(self, tape: RunTape, kernel: str | None = None, *, pace: PaceSettings | None = None,
                 mode: str | None = None, time_scale: float | None = None,
                 inject_slow_ms: float | None = None, slow_every: int | None = None,
                 overlap: bool | None = None, realtime: bool | None = None) -> None:
        self.tape = tape
        self.analog = analog_from_tape(tape, kernel)
        self._p0 = self.analog.p.copy()
        self.dac_ids, self.dac_table, self.dac_scale = tape.dac_arrays()
        self.pace = pace or pace_settings(tape, mode, time_scale, overlap, realtime)
        patch = tape.patch
        self.adc_ids = [c.id for c in patch.of_kind("adc")]
        self.all_dacs = [c.id for c in patch.of_kind("dac")]
        ctx = TaskContext(adcs=self.adc_ids, dacs=self.all_dacs, tables=list(self.dac_ids),
                          interrupt=tape.run.interrupt or tape.run.length,
                          n_intervals=tape.run.n_intervals, file=tape.file)
        self.program: DigitalProgram = build_program(tape.sections.get("digital"), ctx,
                                                     inject_slow_ms, slow_every)
        L = self.analog.layout
        self._adc_idx = np.array([L.signal[d] for d in self.adc_ids], dtype=np.int64)
        self._adc_q = np.array([2.0 ** (patch[d].params["bits"] - 1) for d in self.adc_ids])
        # every DAC the digital side may write: table DACs first (in table order), then the rest
        written: set[str] = set()
        for t in self.program.tasks:
            written.update(o for o in t.outputs() if o in patch.components
                           and patch[o].kind == "dac")
        self.xfer_ids = list(self.dac_ids) + [d for d in self.all_dacs if d in written
                                              and d not in self.dac_ids]
        self._written = written
        for d in sorted(written):
            if patch[d].linear_hold and d not in self.dac_ids:
                raise InputError(f"DAC '{d}' has hold: linear but is written by a digital task",
                                 file=tape.file, place=f"DAC '{d}'",
                                 expected="hold: linear only on a DAC fed from a table (the ramp "
                                          "needs the next row); hold: stair for a task's DAC")
        self._ramp = self.analog.dac_ramps(list(self.dac_ids))
        self._xfer_pos = {d: j for j, d in enumerate(self.xfer_ids)}
        self._xfer_slot = np.array([L.slot(d, "value") for d in self.xfer_ids], dtype=np.int64)
        self._xfer_q = np.array([2.0 ** (patch[d].params["bits"] - 1) for d in self.xfer_ids])
        self._ntab = len(self.dac_ids)
        # tasks that write no DAC can run alongside the analog interval (pace.overlap)
        self._after = [t for t in self.program.tasks
                       if not t.writes_dacs and not any(o in self._xfer_pos for o in t.outputs())]
        self._before = [t for t in self.program.tasks if t not in self._after]
        if self.pace.overlap:
            after_out = {o for t in self._after for o in t.outputs()}
            for t in self._before:
                clash = after_out.intersection(t.inputs())
                if clash:
                    raise InputError(f"pace overlap: task '{t.label}' reads '{sorted(clash)[0]}' written "
                                     "by a bookkeeping task", file=tape.file,
                                     expected="overlap: false, or tasks that write DACs reading only ADCs, "
                                              "tables and other DAC tasks")
        self._stop_requested = False
        #: "compiled" (the default: the frame loop in compiled code where no Python task needs
        #: the interval, :attr:`compiled_frames`) or "python" (always the Python loop)
        self.frame_loop = "compiled"
        self._sched = None

    # ------------------------------------------------------------------ entry
    def run(self, progress: Callable[[int, int], None] | None = None,
            chunk_intervals: int | None = None, notify: Notify | None = None, *,
            interrupts: bool = False, stop_after: int | None = None) -> RunResult:
        """A run of the whole tape from mode IC, paced or unpaced as set up.

        ``progress(done, total)`` is called now and then (in a paced run only in the
        slack before a deadline); ``notify(event)`` at once on every overrun and
        time-scale drop.  Ctrl-C ends the run with its trace so far.  ``interrupts``
        runs an unpaced tape interrupt by interrupt even without a digital program
        (for measuring); ``stop_after`` ends the run after that many interrupts.
        """
        # DAC registers back to their values at setup (pots/ICs set on the console are kept)
        self.analog.p[self._xfer_slot] = self._p0[self._xfer_slot]
        self.analog.clear_ramps()
        self.program.reset()
        if not self.pace.paced and not self.program and not interrupts and stop_after is None:
            return self._run_schedule(progress, chunk_intervals)
        return self._run_interrupts(progress, notify, stop_after)

    # ------------------------------------------------------------------ fast path
    def _run_schedule(self, progress, chunk_intervals) -> RunResult:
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
        res = self._result(status, reason, wall)
        res.extra["pace"] = {"mode": "unpaced", "design": "schedule (several intervals per compiled call)",
                             "interrupts": done, "time_scale_requested": None,
                             "achieved_time_scale": res.achieved_time_scale}
        res.extra["quantisation"] = self.quantisation()
        return res

    # ------------------------------------------------------------------ interrupts
    def _sample(self, i: int) -> np.ndarray:
        """The ADC trunks at interrupt ``i`` (quantised); at ``i = 0`` the outputs at IC,
        evaluated without touching the console's memory."""
        a = self.analog
        if not self.adc_ids:
            return np.zeros(0)
        if i == 0:
            v = np.zeros_like(a.v)
            dx = np.zeros(max(a.layout.n_states, 1))
            a.kernel.module.start(a.x.copy(), a.p, a.m.copy(), v, dx, a.k, a.step, a._w.copy(),
                                  a.kernel.prog)
        else:
            v = a.v
        return sample_adcs(v, self._adc_idx, self._adc_q, np.empty(len(self._adc_idx)))

    def prepare(self) -> None:
        """Compile (or load from the cache) every compiled entry a run calls
        (:meth:`_resolve`), so that a run that follows starts at once: nothing compiles
        inside a paced loop.  The rest of the warm-up — each path of an interrupt run once,
        buffers touched — is the run's own (:meth:`_warm`, right before its clock starts,
        on the CPU and with the scheduling it runs with), done once."""
        self._resolve()

    def frame_timing(self, paced: bool | None = None) -> FrameTiming:
        """The loops' settings from the tape and the pace (``paced``: instead of the pace mode)."""
        run = self.tape.run
        return FrameTiming(n_int=run.n_intervals, spi=run.steps_per_interval,
                           interval=run.interrupt or run.length,
                           paced=self.pace.paced if paced is None else paced,
                           spin=self.pace.spin_us * 1e-6)

    @property
    def compiled_frames(self) -> bool:
        """Whether a run goes interrupt by interrupt in compiled code (:meth:`AnalogConsole.run_paced`):
        when no Python task needs the interval — no digital program, only table-driven DACs —
        the sampling, the next table row, the DAC transfer, the integration, the log and the
        wait for the deadline all run in one compiled call for many interrupts.  Otherwise (or
        with ``frame_loop = "python"``) the interrupt loop is Python, one compiled call per
        interval.  Both give the same trace bit for bit."""
        return self.frame_loop == "compiled" and not self.program.tasks and not self.pace.overlap

    def _resolve(self) -> None:
        """Each compiled entry a run calls, called once without stepping (numba's dispatcher
        resolves the types and compiles or loads the machine code; in a fresh process that
        is milliseconds per entry): the schedule entry, the frame loop (an empty range of
        intervals), the DAC transfer (on a copy of the registers), the trunk sampling and
        the wall clock.  The console is left as it was."""
        a = self.analog
        a.warm_up()
        if self.compiled_frames:
            clock = np.zeros(CLK_PACED + 1)
            keep = a.snapshot()
            a.run_paced(self._dac_schedule(), self.tape.run.steps_per_interval, 0, 0, -1, clock,
                        np.zeros((len(LOG_ROWS), 1)), np.zeros(1, dtype=np.int64))
            a.restore(keep)
        slots = self._xfer_slot
        if slots.shape[0]:
            a.kernel.module.load_dacs(a.p.copy(), a.p[slots].copy(), slots, np.ones(slots.shape[0]),
                                      self._xfer_q)
        self._sample(0)
        now()

    def _warm(self, frames: bool | None = None) -> None:
        """Run every path one interrupt touches once, before the clock starts (``frames``:
        the compiled frame loop too; by default when a paced run will use it).

        A fresh process pays for its first call of each compiled helper (numba's
        dispatcher resolves the types and loads the cached machine code: 2–8 ms for
        the DAC transfer alone), for the first use of each task's code and for the
        first touch of new buffers.  Paid inside the first paced interrupt, that
        overran a 1 ms budget in almost every fresh ``hybridsim run``; paid here, the
        first interrupt costs what the thousandth does.  Nothing here changes the
        run: the console is reset, the DAC registers restored, and only tasks marked
        ``rehearsable`` are called (and reset afterwards), so traces and task results
        are the same with or without it."""
        a = self.analog
        self._resolve()
        keep = a.snapshot()
        # one whole interval, thrown away: the stepping code and the recorder are touched
        a.operate(self.tape.run.steps_per_interval, True)
        a.restore(keep)
        if frames is None:
            frames = self.compiled_frames and self.pace.paced
        if frames:
            # the compiled frame loop: one interval unpaced and one paced (spin, clock,
            # overrun return), on the real schedule, thrown away
            sched = self._dac_schedule()
            log = InterruptLog(2)
            clock = np.zeros(CLK_PACED + 1)
            done = np.zeros(1, dtype=np.int64)
            spi = self.tape.run.steps_per_interval
            for paced in (0.0, 1.0):
                clock[CLK_DEADLINE], clock[CLK_BUDGET], clock[CLK_PACED] = now(), 1e-9, paced
                clock[CLK_RETURN_BY] = clock[CLK_DEADLINE] + 1.0
                a.run_paced(sched, spi, 0, 1, 0, clock, log.buffer, done)
                a.restore(keep)
            sleep_until(now(), 0.0, now)
        a.reset()
        a.reserve(self.tape.run.n_intervals * self.tape.run.steps_per_interval)
        slots = self._xfer_slot
        for _ in range(3):
            s = self._sample(0)
            data = {d: float(s[j]) for j, d in enumerate(self.adc_ids)}
            row = dict(zip(self.dac_ids, (self.dac_table[0] * self.dac_scale).tolist())) if self._ntab else {}
            for task in self.program.tasks:
                if task.rehearsable:
                    for name, val in task(0.0, data, row).items():
                        data[name] = val
            if slots.shape[0]:
                p = a.p.copy()
                a.kernel.module.load_dacs(a.p, a.p[slots].copy(), slots, np.ones(slots.shape[0]),
                                          self._xfer_q)
                a.p[:] = p
            sleep_until(time.perf_counter(), 0.0)
        self.program.reset()
        if (not frames and not self.pace.overlap and (self.program.tasks or self.frame_loop == "python")
                and all(t.rehearsable for t in self.program.tasks)):
            self._rehearse()

    def _rehearse(self, n: int = REHEARSAL_INTERRUPTS) -> None:
        """The Python interrupt loop itself, unpaced, for its first ``n`` interrupts, thrown
        away: CPython specialises a function's bytecode only after it has run a few times,
        and the loop's first interrupts ran 2–3× slower than the rest without this.  Only
        when every task is rehearsable (its every effect undone by ``reset()``)."""
        a = self.analog
        run = self.tape.run
        n = min(n, run.n_intervals, max(1, REHEARSAL_STEPS // run.steps_per_interval))
        keep = a.snapshot()
        try:
            self._frames_python(self.frame_timing(paced=False), InterruptLog(n), time.perf_counter(),
                                n, None, lambda i, deadline: None, {"beta": self.pace.time_scale},
                                None)
        finally:
            a.restore(keep)
            self.program.reset()

    def _dac_schedule(self):
        """The tape's DAC tables as the compiled frame loop loads them (made once, in the
        warm-up: nothing is allocated between the clock's start and the first interrupt)."""
        if self._sched is None:
            self._sched = self.analog.dac_schedule(list(self.dac_ids), self.dac_table if self._ntab else None,
                                                   self.dac_scale if self._ntab else None,
                                                   self.tape.run.n_intervals)
        return self._sched

    def _install_sigint(self):
        if threading.current_thread() is not threading.main_thread():
            return None
        self._stop_requested = False

        def handler(signum, frame):
            if self._stop_requested:      # a second Ctrl-C: stop now
                raise KeyboardInterrupt
            self._stop_requested = True
        try:
            return signal.signal(signal.SIGINT, handler)
        except (ValueError, OSError):
            return None

    def _run_interrupts(self, progress, notify: Notify | None, stop_after: int | None = None) -> RunResult:
        a = self.analog
        pace = self.pace
        ft = self.frame_timing()
        n_int, interval, paced = ft.n_int, ft.interval, ft.paced
        compiled = self.compiled_frames
        clock = now if compiled else time.perf_counter   # the compiled loop's clock, or Python's
        old_handler = self._install_sigint()   # Ctrl-C from here on ends the run at an interrupt
        # real-time scheduling first (on its CPU the warm-up below then warms that core's caches)
        rt = RealtimeSection(priority=pace.realtime_priority) if paced and pace.realtime else None
        if rt is not None:
            rt.__enter__()
            if notify:
                notify(PaceEvent("realtime", 0, 0.0, 0.0, text=rt.text()))
        # no garbage-collector pause inside a paced frame (it can take a budget's worth at
        # 10 000×); the loop allocates little, and the collector is back on when it ends.
        # Collected before the warm-up, so that the warm-up's caches are what the loop sees.
        gc_was_on = paced and gc.isenabled()
        if gc_was_on:
            gc.collect()
            gc.disable()
        try:
            self._warm(frames=compiled)
            if rt is not None:
                # hold the CPU a moment first: the tasks the real-time loop displaced move
                # to the other CPUs now, not inside the first frames (measured on the loaded
                # 2-core VM, reference workload at 10 000x: the first 10 interrupts overran
                # 0.020 times per interrupt without this over 70 runs, 0.011 with it over 130)
                settle = clock() + REALTIME_SETTLE_S
                while clock() < settle:
                    pass
        except KeyboardInterrupt:
            self._stop_requested = True
        log = InterruptLog(n_int)
        events: list[PaceEvent] = []
        st_ = {"beta": pace.time_scale, "hold": 0.0, "last_progress": 0.0}
        history = [{"t": 0.0, "interrupt": 0, "time_scale": pace.time_scale}]
        status, reason = "completed", "ran to the end"
        pool = ThreadPoolExecutor(1, thread_name_prefix="analog") if pace.overlap and not compiled else None

        def on_overrun(j: int, t: float, t_irq: float, t_done: float, cycle: float, deadline: float) -> float:
            """Interrupt ``j`` overran: HOLD from the missed deadline, tell the operator, drop β;
            returns the re-anchored deadline (the moment the analog leaves HOLD)."""
            beta = st_["beta"]
            budget = interval / beta
            log.overrun[j] = True
            missed = deadline + budget
            hold = max(0.0, t_done - missed)
            new_beta = pace.dropped(beta, interval, cycle)
            ev = PaceEvent("overrun", j, t, t_irq - start, budget, cycle, hold, beta, new_beta)
            ev.text = overrun_text(ev)
            events.append(ev)
            if notify:
                notify(ev)
            if new_beta < beta:
                dv = PaceEvent("time_scale_drop", j, t, t_irq - start, interval / new_beta,
                               cycle, 0.0, beta, new_beta)
                dv.text = drop_text(dv)
                events.append(dv)
                history.append({"t": a.k * a.step, "interrupt": j + 1, "time_scale": new_beta})
                if notify:
                    notify(dv)
                st_["beta"] = new_beta
            # the analog leaves HOLD now: interrupt j + 1 is due at once
            t_now = clock()
            st_["hold"] += max(0.0, t_now - missed)
            return t_now

        def in_slack(i: int, deadline: float) -> None:
            """Progress, only where it cannot delay an interrupt."""
            if progress and (not paced or deadline - clock() > 0.005):
                t_now = clock()
                if t_now - st_["last_progress"] > 0.1 or i == n_int:
                    progress(i, n_int)
                    st_["last_progress"] = t_now

        loop = self._frames_compiled if compiled else self._frames_python
        if compiled:
            self._dac_schedule()
        start = clock()
        i = 0
        try:
            status, reason, i, deadline = loop(ft, log, start, stop_after, on_overrun, in_slack,
                                               st_, pool)
            if paced and status in ("completed", "stopped"):
                sleep_until(deadline, ft.spin, clock)     # the last interval ends on the wall clock too
        except KeyboardInterrupt:
            i = log.count
            status = "interrupted"
            reason = f"interrupted by the operator (Ctrl-C) at t = {a.k * a.step:g} s (interrupt {i})"
            events.append(PaceEvent("interrupted", i, a.k * a.step, clock() - start, text=reason))
        finally:
            wall = clock() - start
            if rt is not None:
                rt.__exit__(None, None, None)
            if gc_was_on:
                gc.enable()
            if old_handler is not None:
                try:
                    signal.signal(signal.SIGINT, old_handler)
                except (ValueError, OSError):
                    pass
            if pool is not None:
                pool.shutdown(wait=True)
        beta = st_["beta"]
        if progress:
            progress(log.count, n_int)
        if status in ("overload", "error"):
            events.append(PaceEvent("stopped", log.count - 1, a.k * a.step, wall, text=reason))
        res = self._result(status, reason, wall)
        res.interrupts = log
        res.events = events
        stats = log.stats()
        res.extra["pace"] = {
            "mode": pace.mode,
            "design": "overlap (analog in a worker thread)" if pool is not None else
                      "compiled frame loop (sample → table row → transfer → integrate → log → wait, "
                      "many interrupts per compiled call)" if compiled else
                      "sequential (sample → tasks → transfer → integrate)",
            "settings": pace.as_dict(),
            "time_scale_requested": pace.time_scale,
            "time_scale_final": beta,
            "achieved_time_scale": res.achieved_time_scale,
            "budget_first_us": interval / pace.time_scale * 1e6,
            "overruns": len([e for e in events if e.kind == "overrun"]),
            "time_scale_drops": len([e for e in events if e.kind == "time_scale_drop"]),
            "hold_s": st_["hold"],
            "time_scale_history": history,
            "realtime": rt.as_dict() if rt is not None else {"requested": False},
            **stats,
        }
        res.extra["events"] = [e.as_dict() for e in events]
        res.extra["digital"] = {t.label: {"program": getattr(t, "program", type(t).__name__), **t.result()}
                                for t in self.program.tasks}
        res.extra["quantisation"] = self.quantisation()
        for t in self.program.tasks:
            res.task_arrays.update(t.arrays())
        return res

    def _stop_reason(self, st: int) -> str:
        return ((f"overload policy '{self.tape.run.overload_policy}': " if st == 1 else "")
                + self.analog.stop_reason)

    def _frames_compiled(self, ft: FrameTiming, log: InterruptLog, start: float, stop_after: int | None,
                         on_overrun, in_slack, st_: dict, pool) -> tuple[str, str, int, float]:
        """The interrupts in compiled code (:meth:`AnalogConsole.run_paced`), many per call.

        The compiled loop hands back on an overrun (handled here, as in the Python loop),
        before a deadline more than ``spin`` away (slept here: Ctrl-C and progress are
        seen), and after a slice of wall time (:data:`FRAME_SLICE_S`: Ctrl-C ends the run
        within that much of an interrupt).  Returns (status, reason, next interrupt, deadline)."""
        a = self.analog
        n_int, spi, interval, paced, spin = ft.n_int, ft.spi, ft.interval, ft.paced, ft.spin
        end = n_int if stop_after is None else min(n_int, stop_after)
        sched = self._dac_schedule()
        clk = np.zeros(CLK_PACED + 1)
        done = np.zeros(1, dtype=np.int64)
        slice_s = FRAME_SLICE_S if paced else 10 * FRAME_SLICE_S
        deadline = start
        i = 0
        while i < end:
            if self._stop_requested:
                raise KeyboardInterrupt
            clk[CLK_DEADLINE] = deadline
            clk[CLK_BUDGET] = interval / st_["beta"]
            clk[CLK_SPIN] = spin
            clk[CLK_TIME_SCALE] = st_["beta"]
            clk[CLK_PACED] = 1.0 if paced else 0.0
            clk[CLK_RETURN_BY] = now() + slice_s
            st = a.run_paced(sched, spi, i, end, end - 1, clk, log.buffer, done)
            i = int(done[0])
            log.count = i
            deadline = clk[CLK_DEADLINE]
            if st in (1, 2):
                return ("overload" if st == 1 else "error"), self._stop_reason(st), i, deadline
            if st == PACED_OVERRUN:
                j = i - 1
                deadline = on_overrun(j, float(log.t[j]), clk[CLK_WAKE], clk[CLK_DONE],
                                      float(log.cycle[j]), deadline)
                continue
            in_slack(i, deadline)
            if st == PACED_SLEEP:
                rest = deadline - now() - spin
                if rest > 0:
                    time.sleep(rest)
        if stop_after is not None and stop_after < n_int:
            return "stopped", f"stopped after {i} interrupts (as asked)", i, deadline
        return "completed", "ran to the end", i, deadline

    def _frames_python(self, ft: FrameTiming, log: InterruptLog, start: float, stop_after: int | None,
                       on_overrun, in_slack, st_: dict, pool) -> tuple[str, str, int, float]:
        """The interrupts in Python: sample → tasks → transfer → one compiled call per
        interval → log.  Returns (status, reason, next interrupt, deadline)."""
        a = self.analog
        n_int, spi, interval, paced, spin = ft.n_int, ft.spi, ft.interval, ft.paced, ft.spin
        beta = st_["beta"]
        budget = interval / beta
        ids = self.dac_ids
        rows = self.dac_table * self.dac_scale[None, :] if self._ntab else None
        pending = a.p[self._xfer_slot].copy()
        pos = self._xfer_pos
        q = self._xfer_q
        slots = self._xfer_slot
        unit = np.ones(slots.shape[0])
        load_dacs = a.kernel.module.load_dacs   # quantise, clip and write every DAC in one call
        load_ramps = a.kernel.module.load_ramps  # linear-hold DACs: the slope to the next row
        ramp = self._ramp
        ramp_slots = slots[:self._ntab]
        unit_tab = unit[:self._ntab]
        q_tab = q[:self._ntab]
        dt = spi * a.step
        before, after = (self._before, self._after) if pool is not None else (self.program.tasks, [])
        adc_ids = self.adc_ids
        deadline = start
        i = 0

        def analog_interval(n_steps: int, final: bool) -> tuple[int, float]:
            t0 = time.perf_counter()
            st_ = a.operate(n_steps, final)
            return st_, time.perf_counter() - t0

        while i < n_int:
            if self._stop_requested:
                raise KeyboardInterrupt
            if stop_after is not None and i >= stop_after:
                return "stopped", f"stopped after {i} interrupts (as asked)", i, deadline
            wake = sleep_until(deadline, spin) if paced else time.perf_counter()
            t_irq = wake
            t = a.k * a.step
            # 1. sample the trunks at the interrupt
            s = self._sample(i)
            data = {d: float(s[j]) for j, d in enumerate(adc_ids)}
            # 2. the next row of every table, then the digital program
            if rows is not None:
                r = rows[i]
                pending[:self._ntab] = r
                row = dict(zip(ids, r.tolist())) if before or after else {}
            else:
                row = {}
            for task in before:
                for name, val in task(t, data, row).items():
                    data[name] = val
                    j = pos.get(name)
                    if j is not None:
                        pending[j] = val
            # 3. transfer every DAC at once, exactly at the interrupt
            if slots.shape[0]:
                load_dacs(a.p, pending, slots, unit, q)
                if ramp.shape[0]:
                    load_ramps(a.p, rows, i, ramp_slots, unit_tab, q_tab, ramp, a.k * a.step, dt)
            t_dig = time.perf_counter()
            # 4. the analog integrates the interval (bookkeeping alongside, with overlap)
            final = i == n_int - 1 or (stop_after is not None and i == stop_after - 1)
            if pool is not None:
                fut = pool.submit(analog_interval, spi, final)
                for task in after:
                    for name, val in task(t, data, row).items():
                        data[name] = val
                st, t_an = fut.result()
            else:
                st, t_an = analog_interval(spi, final)
            t_done = time.perf_counter()
            cycle = t_done - t_irq
            log.t[i] = t
            log.lateness[i] = wake - deadline if paced else np.nan
            log.digital[i] = t_dig - t_irq if pool is None else cycle - t_an
            log.analog[i] = t_an
            log.cycle[i] = cycle
            log.budget[i] = budget
            log.time_scale[i] = beta
            log.count = i + 1
            i += 1
            if st:
                return ("overload" if st == 1 else "error"), self._stop_reason(st), i, deadline
            if paced and cycle > budget:
                deadline = on_overrun(i - 1, t, t_irq, t_done, cycle, deadline)
                beta = st_["beta"]
                budget = interval / beta
            else:
                deadline = deadline + budget if paced else t_done
            in_slack(i, deadline)
        return "completed", "ran to the end", i, deadline

    def quantisation(self) -> dict:
        """Bits and LSB of every DAC and ADC (what the run's transfers were rounded to)."""
        patch = self.tape.patch
        out = {"dacs": [], "adcs": []}
        for d in self.all_dacs:
            bits = patch[d].params["bits"]
            src = "+".join(w for w, on in (("table", d in self.dac_ids), ("program", d in self._written))
                           if on)
            out["dacs"].append({"id": d, "bits": int(bits), "lsb_mu": 2.0 ** (1 - bits),
                                "driven_by": src or "constant"})
        for d in self.adc_ids:
            bits = patch[d].params["bits"]
            out["adcs"].append({"id": d, "bits": int(bits), "lsb_mu": 2.0 ** (1 - bits)})
        return out

    def _result(self, status: str, reason: str, wall: float) -> RunResult:
        a = self.analog
        if status == "completed":
            runaway = {cid: p for cid, p in a.peaks().items()
                       if not p <= RUNAWAY_FACTOR * self.tape.run.overload_threshold}
            if runaway:   # under 'flag' the run goes on, but such values mean nothing
                cid = max(runaway, key=lambda c: runaway[c] if np.isfinite(runaway[c]) else np.inf)
                status = "overload"
                reason = (f"ran to the end, but '{cid}' ran away to {runaway[cid]:.3g} MU, more than "
                          f"{RUNAWAY_FACTOR:g}× full scale (overload policy 'flag'"
                          + (f"; also {', '.join(c for c in runaway if c != cid)[:80]}" if len(runaway) > 1 else "")
                          + "): the results are not meaningful — rescale, or use policy 'stop'")
        return RunResult(tape=self.tape, trace=a.trace(), status=status, reason=reason, steps=a.k,
                         problem_time=a.time, wall_seconds=wall, overloads=a.overloads(),
                         peaks=a.peaks(), relay_switches=a.relay_switches(),
                         compile_seconds=dict(a.kernel.compile_seconds), kernel_kind=a.kernel.kind)
