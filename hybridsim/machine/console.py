"""The analog console: a patched program on the compiled kernel, with modes,
pots, DAC registers, overload lamps, a recorder, and snapshot/restore.

Modes, as on the machine: **IC** resets every integrator to its initial
condition (and clears sampled memory, the recorder and the overload lamps),
**OP** integrates, **HOLD** freezes everything (no step is taken).  Time is
counted in integration steps ``k``; problem time is exactly ``k·step``, so the
same run split into different intervals gives the same trace.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, PotRangeError
from .kernel import METHODS, Kernel, compile_kernel
from .layout import quantise_dac, quantise_pot
from .patchboard import Patch

OVERLOAD_POLICIES = ("flag", "hold", "stop")
STATUS_TEXT = {0: "completed", 1: "overload", 2: "non-finite value (overload beyond range)"}



#: Largest trace the recorder allocates (times and recorded signals, 8 bytes each).
RECORDER_LIMIT_BYTES = 2 * 1024 ** 3
#: The DAC arguments of a schedule call that loads no DAC (slots, scale, quantum, ramp, table).
_NO_DACS = (np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.int64),
            np.zeros((1, 0)))


def recorder_bytes(n_records: int, n_signals: int) -> int:
    """Memory of a recorded trace: ``n_records`` samples of time plus ``n_signals`` values."""
    return int(n_records) * (int(n_signals) + 1) * 8


def check_recorder_memory(n_records: int, n_signals: int, file: str | None = None,
                          place: str | None = None) -> None:
    """Refuse, before allocating, a trace larger than :data:`RECORDER_LIMIT_BYTES`, with the fix."""
    need = recorder_bytes(n_records, n_signals)
    if need > RECORDER_LIMIT_BYTES:
        raise InputError(f"the run would record {n_records:,} samples of {n_signals} signals "
                         f"({need / 2**30:.3g} GiB)", file=file, place=place,
                         expected=f"a trace of at most {RECORDER_LIMIT_BYTES / 2**30:g} GiB: a larger "
                                  "'record_every', fewer signals in 'record', or a shorter run")


@dataclass
class DacSchedule:
    """A table-driven DAC schedule as the kernel loads it: per DAC its register slot, scale,
    quantisation (2^(bits-1)) and ramp flag (empty when none ramps); the table, a row per
    interrupt."""

    slots: np.ndarray
    scale: np.ndarray
    q: np.ndarray
    ramp: np.ndarray
    table: np.ndarray


@dataclass
class MachineState:
    """Everything needed to put the console back exactly where it was."""

    x: np.ndarray
    p: np.ndarray
    m: np.ndarray
    v: np.ndarray
    k: int
    ovl_t: np.ndarray
    ovl_peak: np.ndarray
    n_records: int
    mode: str


@dataclass
class Overload:
    id: str
    first_time: float
    peak: float


@dataclass
class Trace:
    """Recorded signals: ``t`` (problem s) and one column per recorded component id."""

    t: np.ndarray
    names: list[str]
    values: np.ndarray  # (n_samples, n_names)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[:, self.names.index(name)]

    def as_dict(self) -> dict[str, np.ndarray]:
        return {n: self.values[:, j] for j, n in enumerate(self.names)}


class AnalogConsole:
    """A patch set up on the machine.

    Parameters
    ----------
    patch:
        The validated patchboard.
    step:
        Integration step in problem seconds.
    method:
        ``"rk4"`` (default), ``"heun"`` or ``"euler"``.
    time_scale:
        β, problem seconds per machine second; integrator rates act as ``rate/β``.
    record:
        Component ids to record (default: every integrator).
    record_every:
        Record every this many steps.
    overload_threshold, overload_policy:
        |v| above the threshold latches the amplifier's lamp; the policy
        ``flag`` goes on, ``hold`` puts the console in HOLD, ``stop`` ends the run.
    kernel:
        ``"auto"``, ``"straight"`` or ``"table"`` (see :mod:`hybridsim.machine.kernel`).
    """

    def __init__(self, patch: Patch, *, step: float, method: str = "rk4", time_scale: float = 1.0,
                 record: list[str] | None = None, record_every: int = 1,
                 overload_threshold: float = 1.0, overload_policy: str = "flag",
                 kernel: str | Kernel = "auto") -> None:
        if method not in METHODS:
            raise InputError(f"unknown integration method '{method}'", expected="euler, heun or rk4")
        if overload_policy not in OVERLOAD_POLICIES:
            raise InputError(f"unknown overload policy '{overload_policy}'",
                             expected="flag, hold or stop")
        if not step > 0:
            raise InputError(f"step {step!r}", expected="a positive step in problem seconds")
        self.patch = patch
        self.kernel = kernel if isinstance(kernel, Kernel) else compile_kernel(patch, kernel)
        self.layout = self.kernel.layout
        self.step = float(step)
        self.method = method
        self.time_scale = float(time_scale)
        self.record_ids = list(record) if record else [c.id for c in patch.integrators] or \
            [patch.order[0]]
        for rid in self.record_ids:
            if rid not in patch.components:
                raise InputError(f"cannot record unknown component '{rid}'", file=patch.file,
                                 expected="the id of a patched component")
        self.record_every = int(record_every)
        self.threshold = float(overload_threshold)
        self.policy = overload_policy
        self._overrides: dict[str, dict[str, float]] = {}
        self.p = self.layout.build_p(self.step, self.time_scale)
        self._rec_idx = np.array([self.layout.signal[r] for r in self.record_ids], dtype=np.int64)
        self._watch = self.layout.watched()
        self._w = np.zeros(max(self.layout.n_signals, 1))
        self._rec_t = np.zeros(0)
        self._rec_v = np.zeros((0, len(self._rec_idx)))
        self._cnt = np.zeros(2, dtype=np.int64)
        self._done = np.zeros(1, dtype=np.int64)     # operate's intervals-done scratch
        #: wall seconds of the last :meth:`run_schedule`'s compiled call alone (what a benchmark
        #: compares with a C loop timed inside C)
        self.last_call_seconds = 0.0
        self.reset()

    # ------------------------------------------------------------------ modes
    def reset(self) -> None:
        """Mode IC: integrators to their ICs, sampled memory cleared, lamps off, recorder empty."""
        self.x = self.layout.build_x(self.p)
        self.m = self.layout.build_m(self.step)
        self.v = np.zeros(max(self.layout.n_signals, 1))
        self.k = 0
        n = max(self.layout.n_signals, 1)
        self.ovl_t = np.full(n, np.nan)
        self.ovl_peak = np.zeros(n)
        self._cnt[:] = 0
        self.mode = "IC"
        self.stop_reason = ""

    def hold(self) -> None:
        self.mode = "HOLD"

    @property
    def time(self) -> float:
        """Problem time now (exactly ``k·step``)."""
        return self.k * self.step

    # ------------------------------------------------------------------ settings
    def set_pot(self, cid: str, setting: float) -> float:
        """Set a pot (0…1); returns the setting reached at the pot's resolution."""
        c = self._component(cid, "pot")
        if not 0.0 <= setting <= 1.0:
            raise PotRangeError(f"pot '{cid}' setting {setting:g} is outside 0..1",
                                file=self.patch.file, place=self.patch.place(cid),
                                expected="0 ≤ setting ≤ 1")
        # a resolution set on this console (tape params) counts, not only the patch's
        reached = quantise_pot(setting, self._overrides.get(cid, {}).get("resolution", c.params["resolution"]))
        self.p[self.layout.slot(cid, "k")] = reached
        self._overrides.setdefault(cid, {})["setting"] = setting
        return reached

    def set_dac(self, cid: str, value: float) -> float:
        """Write a DAC register (MU, quantised to its bits, clipped at full scale)."""
        c = self._component(cid, "dac")
        q = float(quantise_dac(value, c.params["bits"]))
        self.p[self.layout.slot(cid, "value")] = q
        if c.linear_hold:      # a register written by hand holds until an interrupt ramps it
            self.p[self.layout.slot(cid, "slope")] = 0.0
        return q

    def clear_ramps(self) -> None:
        """Every linear-hold DAC holds its value (no slope) until the next interrupt load."""
        for c in self.patch.of_kind("dac"):
            if c.linear_hold:
                self.p[self.layout.slot(c.id, "slope")] = 0.0

    def set_ic(self, cid: str, value: float) -> None:
        """Set an integrator's IC (takes effect at the next reset)."""
        self._component(cid, "integrator")
        self.p[self.layout.slot(cid, "ic")] = value
        self._overrides.setdefault(cid, {})["ic"] = value

    def set_param(self, cid: str, name: str, value: float) -> None:
        """Set any numeric parameter (limit, dead-band, relay setting …) by name."""
        c = self.patch.components.get(cid)
        if c is None:
            raise InputError(f"unknown component '{cid}'", file=self.patch.file)
        if name == "setting" and c.kind == "pot":
            self.set_pot(cid, value)
            return
        if name == "value" and c.kind == "dac":
            self.set_dac(cid, value)
            return
        if name not in c.params:
            raise InputError(f"{c.kind} '{cid}' has no parameter '{name}'", file=self.patch.file,
                             place=self.patch.place(cid), expected=", ".join(c.params) or "none")
        self._overrides.setdefault(cid, {})[name] = value
        self.p = self.layout.build_p(self.step, self.time_scale, self._merged_overrides())

    @property
    def overrides(self) -> dict[str, dict[str, float]]:
        """The parameter values set on this console (pots, ICs, parameters) by component."""
        return {cid: dict(d) for cid, d in self._overrides.items()}

    def _merged_overrides(self) -> dict[str, dict[str, float]]:
        out: dict[str, dict[str, float]] = {}
        for cid, d in self._overrides.items():
            out[cid] = dict(d)
        # keep DAC registers as they are
        for c in self.patch.of_kind("dac"):
            out.setdefault(c.id, {})["value"] = float(self.p[self.layout.slot(c.id, "value")])
        return out

    def _component(self, cid: str, kind: str):
        c = self.patch.components.get(cid)
        if c is None or c.kind != kind:
            have = ", ".join(x.id for x in self.patch.of_kind(kind)) or "none"
            raise InputError(f"no {kind} '{cid}' on this patch", file=self.patch.file,
                             expected=f"one of: {have}")
        return c

    def pot_setting(self, cid: str) -> float:
        return float(self.p[self.layout.slot(cid, "k")])

    def dac_value(self, cid: str) -> float:
        return float(self.p[self.layout.slot(cid, "value")])

    # ------------------------------------------------------------------ running
    def _ensure_capacity(self, nsteps: int) -> None:
        need = int(self._cnt[0]) + nsteps // self.record_every + 2
        if need > self._rec_t.shape[0]:
            check_recorder_memory(need, len(self._rec_idx))
            cap = max(need, min(2 * self._rec_t.shape[0], need + RECORDER_LIMIT_BYTES // 16 // (1 + len(self._rec_idx))), 64)
            rt = np.zeros(cap)
            rv = np.zeros((cap, len(self._rec_idx)))
            n = int(self._cnt[0])
            rt[:n] = self._rec_t[:n]
            rv[:n] = self._rec_v[:n]
            self._rec_t, self._rec_v = rt, rv

    def reserve(self, nsteps: int) -> None:
        """Make room in the recorder for ``nsteps`` more steps and touch its memory now, so
        that a paced run never grows (copies) the recorder or page-faults inside a frame."""
        self._ensure_capacity(nsteps)
        self._rec_t.fill(0.0)
        self._rec_v.fill(0.0)

    def operate(self, nsteps: int, final: bool = False) -> int:
        """Mode OP for ``nsteps`` steps (from the current state).

        At the end the outputs are evaluated at the new time (``final`` also records
        that sample).  Returns the kernel status (0, or 1 on an overload under
        policy hold/stop, 2 on a non-finite value); the console goes to HOLD on 1/2.
        """
        self.mode = "OP"
        if self._cnt[0] + nsteps // self.record_every + 2 > self._rec_t.shape[0]:
            self._ensure_capacity(nsteps)
        self._cnt[1] = 0
        # One interval of nsteps without DACs through the schedule entry: the kernel's one
        # stepping entry point, so a wiring compiles its run loop once (run_steps, a second
        # entry over the same loop, cost as much again cold).  Once compiled, numba's
        # dispatcher is called directly: this runs once per interrupt.
        run = (self.kernel.module.run_schedule if "run_schedule" in self.kernel.compile_seconds
               else self.kernel.run_schedule)
        st = run(self.x, self.p, self.m, self.v, self._w, self.kernel.prog, self.k, 0, 1,
                 0 if final else -1, nsteps, self.step, METHODS[self.method], *_NO_DACS,
                 self._rec_idx, self.record_every, self._rec_t, self._rec_v, self._cnt, self._watch,
                 self.threshold, self.ovl_t, self.ovl_peak, self.policy != "flag", self._done)
        self.k += int(self._cnt[1])
        if st:
            self.mode = "HOLD"
            self.stop_reason = self._reason(st)
        return int(st)

    def dac_schedule(self, dac_ids: list[str] | None = None, dac_table: np.ndarray | None = None,
                     dac_scale: np.ndarray | None = None, n_intervals: int = 1) -> "DacSchedule":
        """The arrays a table-driven schedule loads at every interrupt (made once per run)."""
        dac_ids = dac_ids or []
        slots = np.array([self.layout.slot(d, "value") for d in dac_ids], dtype=np.int64)
        q = np.array([2.0 ** (self.patch[d].params["bits"] - 1) for d in dac_ids])
        table = (np.zeros((n_intervals, 0)) if dac_table is None
                 else np.ascontiguousarray(dac_table, dtype=float))
        scale = np.ones(len(dac_ids)) if dac_scale is None else np.asarray(dac_scale, dtype=float)
        return DacSchedule(slots, scale, q, self.dac_ramps(dac_ids), table)

    def run_schedule(self, n_intervals: int, steps_per_interval: int, dac_ids: list[str] | None = None,
                     dac_table: np.ndarray | None = None, dac_scale: np.ndarray | None = None,
                     first_interval: int = 0, end_interval: int | None = None) -> int:
        """Run intervals ``first_interval … end_interval-1`` of an ``n_intervals`` run in one
        compiled call (the sample at the end of the run's last interval is recorded).

        At interrupt ``i`` DAC ``dac_ids[j]`` is loaded with ``dac_table[i, j]·dac_scale[j]``
        (quantised, clipped), exactly at the step boundary, and held for the interval.
        """
        end = n_intervals if end_interval is None else end_interval
        d = self.dac_schedule(dac_ids, dac_table, dac_scale, n_intervals)
        self.mode = "OP"
        self._ensure_capacity((end - first_interval) * steps_per_interval)
        self._cnt[1] = 0
        done = np.zeros(1, dtype=np.int64)
        t0 = time.perf_counter()
        st = self.kernel.run_schedule(
            self.x, self.p, self.m, self.v, self._w, self.kernel.prog, self.k, first_interval,
            end, n_intervals - 1, steps_per_interval, self.step, METHODS[self.method], d.slots, d.scale,
            d.q, d.ramp, d.table,
            self._rec_idx, self.record_every, self._rec_t, self._rec_v, self._cnt, self._watch,
            self.threshold, self.ovl_t, self.ovl_peak, self.policy != "flag", done)
        self.last_call_seconds = time.perf_counter() - t0
        self.k += int(self._cnt[1])
        self.intervals_done = int(done[0]) if done[0] else first_interval
        if st:
            self.mode = "HOLD"
            self.stop_reason = self._reason(st)
        return int(st)

    def run_paced(self, d: "DacSchedule", steps_per_interval: int, first_interval: int,
                  end_interval: int, last_interval: int, clock: np.ndarray, log: np.ndarray,
                  done: np.ndarray) -> int:
        """Intervals ``first_interval … end_interval-1`` of a table-driven schedule, each
        started on the wall clock at its deadline, in one compiled call (the frame loop of
        :data:`hybridsim.machine.wallclock.PACED_SOURCE`: what ``clock``, ``log`` and the
        return codes 3–5 mean).  The sample at the end of ``last_interval`` is recorded;
        ``done[0]`` is the next interval.  The recorder must have room (:meth:`reserve`)."""
        self.mode = "OP"
        self._cnt[1] = 0
        st = self.kernel.run_paced(
            self.x, self.p, self.m, self.v, self._w, self.kernel.prog, self.k, first_interval,
            end_interval, last_interval, steps_per_interval, self.step, METHODS[self.method], d.slots,
            d.scale, d.q, d.ramp, d.table, self._rec_idx, self.record_every, self._rec_t,
            self._rec_v, self._cnt, self._watch, self.threshold, self.ovl_t, self.ovl_peak,
            self.policy != "flag", done, clock, log)
        self.k += int(self._cnt[1])
        if st in (1, 2):
            self.mode = "HOLD"
            self.stop_reason = self._reason(st)
        return int(st)

    def dac_ramps(self, dac_ids: list[str]) -> np.ndarray:
        """Per table DAC, 1 for a linear hold (the kernel ramps it to the next row); empty when
        no DAC of the table ramps, so that stairstep schedules do no work for ramps."""
        flags = [1 if self.patch[d].linear_hold else 0 for d in dac_ids]
        return np.array(flags if any(flags) else [], dtype=np.int64)

    def warm_up(self) -> float:
        """Compile (or load from the cache) the kernel's schedule entry without stepping.

        Returns the seconds it took, so that timed runs do not count compilation."""
        t0 = time.perf_counter()
        keep = self.snapshot()
        self.run_schedule(1, 1, first_interval=0, end_interval=0)
        self.restore(keep)
        return time.perf_counter() - t0

    def _reason(self, st: int) -> str:
        lamps = self.overloads()
        first = min(lamps, key=lambda o: o.first_time) if lamps else None
        lamp = f" of '{first.id}' at t = {first.first_time:g} s (peak {first.peak:.3g} MU)" if first else ""
        if st == 2:
            bad = self.non_finite()
            if bad:   # the kernel stops at the step the value became non-finite: that time
                lit = (f"; first overload lamp '{first.id}' at t = {first.first_time:g} s"
                       if first else "")
                return (f"non-finite value of '{bad[0]}' at t = {self.time:g} s" +
                        (f" (also {', '.join(bad[1:4])})" if len(bad) > 1 else "") + lit)
        return STATUS_TEXT.get(st, "stopped") + lamp

    def non_finite(self) -> list[str]:
        """Components whose output is NaN or ±inf now, in evaluation order (the first is the
        one the others computed from)."""
        with np.errstate(invalid="ignore"):
            return [cid for cid in self.patch.order
                    if cid in self.layout.signal and not np.isfinite(self.v[self.layout.signal[cid]])]

    # ------------------------------------------------------------------ reading
    def read(self, cid: str) -> float:
        """Output of ``cid`` at the last evaluation (the last step start)."""
        return float(self.v[self.layout.signal[cid]])

    def signals(self) -> dict[str, float]:
        return {cid: float(self.v[i]) for cid, i in self.layout.signal.items()}

    def evaluate(self) -> dict[str, float]:
        """Evaluate every output at the current state without stepping (static check)."""
        dx = np.zeros(max(self.layout.n_states, 1))
        start = self.kernel.module.start if "start" in self.kernel.compile_seconds else self.kernel.start
        start(self.x, self.p, self.m, self.v, dx, self.k, self.step, self._w, self.kernel.prog)
        self._last_dx = dx
        return self.signals()

    def derivatives(self) -> dict[str, float]:
        """Each integrator's rate of change (MU per problem second) at the current state."""
        self.evaluate()
        return {cid: float(self._last_dx[j]) for cid, j in self.layout.state.items()}

    def overloads(self) -> list[Overload]:
        """Latched overload lamps: id, first time, peak |v| (in order of first time)."""
        out = [Overload(cid, float(self.ovl_t[i]), float(self.ovl_peak[i]))
               for cid, i in self.layout.signal.items() if not np.isnan(self.ovl_t[i])]
        return sorted(out, key=lambda o: (o.first_time, o.id))

    def peaks(self) -> dict[str, float]:
        """Largest |v| seen on every watched amplifier so far."""
        return {cid: float(self.ovl_peak[self.layout.signal[cid]]) for cid in self.patch.order
                if self.patch[cid].type.watched}

    def relay_switches(self) -> dict[str, int]:
        return {c.id: int(self.m[self.layout.mslot(c.id, "switches")])
                for c in self.patch.of_kind("relay")}

    def trace(self) -> Trace:
        n = int(self._cnt[0])
        return Trace(self._rec_t[:n].copy(), list(self.record_ids), self._rec_v[:n].copy())

    # ------------------------------------------------------------------ snapshot
    def snapshot(self) -> MachineState:
        return MachineState(self.x.copy(), self.p.copy(), self.m.copy(), self.v.copy(), self.k,
                            self.ovl_t.copy(), self.ovl_peak.copy(), int(self._cnt[0]), self.mode)

    def restore(self, s: MachineState) -> None:
        self.x[:] = s.x
        self.p[:] = s.p
        self.m[:] = s.m
        self.v[:] = s.v
        self.k = s.k
        self.ovl_t[:] = s.ovl_t
        self.ovl_peak[:] = s.ovl_peak
        self._cnt[0] = s.n_records
        self.mode = s.mode
        self.stop_reason = ""

    # ------------------------------------------------------------------ batch
    def run_batch(self, p_rows: np.ndarray, n_intervals: int, steps_per_interval: int, *,
                  from_state: MachineState | None = None, x_rows: np.ndarray | None = None,
                  m_rows: np.ndarray | None = None, k0: int | None = None,
                  dac_ids: list[str] | None = None, dac_tables: np.ndarray | None = None,
                  dac_scale: np.ndarray | None = None) -> "BatchResult":
        """N fast-time runs in one compiled call, in parallel over the cores.

        Every run starts from ``from_state`` (default: mode IC of this console) — or
        from its own state rows ``x_rows``/``m_rows`` at step ``k0`` (an interrupt
        point) — with its own parameter row ``p_rows[r]``, for ``n_intervals``
        update intervals.  ``dac_tables`` (runs × intervals × DACs, or one table for
        all) gives the DAC rows from that interrupt on.  The console itself is not
        changed.
        """
        base = from_state or self.ic_state()
        p_rows = np.ascontiguousarray(p_rows, dtype=float)
        n = p_rows.shape[0]
        X = np.tile(base.x, (n, 1)) if x_rows is None else np.ascontiguousarray(x_rows, dtype=float)
        M = np.tile(base.m, (n, 1)) if m_rows is None else np.ascontiguousarray(m_rows, dtype=float)
        k_start = base.k if k0 is None else int(k0)
        V = np.tile(base.v, (n, 1))
        W = np.zeros((n, self._w.shape[0]))
        dac_ids = dac_ids or []
        slots = np.array([self.layout.slot(d, "value") for d in dac_ids], dtype=np.int64)
        q = np.array([2.0 ** (self.patch[d].params["bits"] - 1) for d in dac_ids])
        ramp = self.dac_ramps(dac_ids)
        scale = np.ones(len(dac_ids)) if dac_scale is None else np.asarray(dac_scale, dtype=float)
        if dac_tables is None:
            tables = np.zeros((1, n_intervals, 0))
        else:
            tables = np.asarray(dac_tables, dtype=float)
            if tables.ndim == 2:
                tables = tables[None]
            tables = np.ascontiguousarray(tables)
        nrec = n_intervals * steps_per_interval // self.record_every + 2
        check_recorder_memory(n * nrec, len(self._rec_idx))
        REC_T = np.zeros((n, nrec))
        REC_V = np.zeros((n, nrec, len(self._rec_idx)))
        CNT = np.zeros((n, 2), dtype=np.int64)
        OVL_T = np.tile(base.ovl_t, (n, 1))
        OVL_P = np.tile(base.ovl_peak, (n, 1))
        STATUS = np.zeros(n, dtype=np.int64)
        if steps_per_interval and k_start % steps_per_interval:
            raise InputError(f"a batch starts at an interrupt point; step {k_start} is not a multiple "
                             f"of {steps_per_interval} steps", expected="a snapshot taken at an interrupt")
        self.kernel.run_batch(X, p_rows, M, V, W, self.kernel.prog, k_start, n_intervals,
                              steps_per_interval, self.step, METHODS[self.method], slots, scale, q,
                              ramp, tables, self._rec_idx, self.record_every, REC_T, REC_V, CNT, self._watch,
                              self.threshold, OVL_T, OVL_P, self.policy != "flag", STATUS)
        return BatchResult(self, X, M, REC_T, REC_V, CNT, OVL_T, OVL_P, STATUS)

    def ic_state(self) -> MachineState:
        """The state mode IC would give (the console itself is left as it is)."""
        keep = self.snapshot()
        self.reset()
        s = self.snapshot()
        self.restore(keep)
        return s


@dataclass
class BatchResult:
    console: AnalogConsole
    x: np.ndarray
    m: np.ndarray
    rec_t: np.ndarray
    rec_v: np.ndarray
    cnt: np.ndarray
    ovl_t: np.ndarray
    ovl_peak: np.ndarray
    status: np.ndarray

    def trace(self, r: int) -> Trace:
        n = int(self.cnt[r, 0])
        return Trace(self.rec_t[r, :n].copy(), list(self.console.record_ids), self.rec_v[r, :n].copy())

    def relay_switches(self, r: int) -> dict[str, int]:
        L = self.console.layout
        return {c.id: int(self.m[r, L.mslot(c.id, "switches")])
                for c in self.console.patch.of_kind("relay")}
