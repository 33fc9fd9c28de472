"""Digital programs: the tasks the digital side runs at every interrupt.

A task is a Python callable run once per data update point (interrupt) as
``task(t, data, row) -> writes``:

``t``
    problem time of the interrupt (``i·interrupt``, exact multiple of the step);
``data``
    the values the digital side has at this interrupt: every ADC trunk sample
    (by ADC id, MU, quantised to the ADC's bits), then the digital variables
    written by the tasks before this one (by name);
``row``
    this interrupt's row of every coefficient table (by DAC id, MU after the
    table's ``scale``, before DAC quantisation);
``writes``
    a mapping ``name -> value``.  A name that is a DAC id is a DAC write (MU;
    quantised and transferred with all the others at once, exactly at the
    interrupt, overriding that DAC's table row); any other name is a digital
    variable that later tasks (and the report) can read.

Tasks must depend only on problem-time data — their arguments and their own
state — never on wall time: that is what makes a paced run, an unpaced run and
a run with overruns give the same trace.  Tape text is never evaluated: a tape
names one of the built-in programs of :data:`PROGRAMS` and gives its
parameters::

    digital:
      tasks:
        - {program: pd_control, measure: adc_th, rate: adc_w, kp: 0.8, kd: 1.6, output: u}
        - {program: blend, input: u, schedule: qbar, low: 0.2, high: 0.6,
           high_output: dac_aero, low_output: dac_jet}
        - {program: performance_index, terms: {adc_th: 1.0, u: 0.1}, output: J}
        - {program: logger, signals: [adc_th, adc_w, u]}
      slow_task_ms: 0      # inject a slow task of this many ms (testing overruns)
      slow_every: 1        # ... at every N-th interrupt
      slow_start: 0        # ... from this interrupt on

Built-in programs (parameters that name a signal accept an ADC id, a digital
variable of an earlier task or a DAC id whose table row is meant; numeric
gains may also name such a signal, which schedules them):

``pd_control``  sampled-data PID law ``u = −(kp·(m − r) + kd·ṁ + ki·Σ(m − r)Δt)``,
                ``ṁ`` from ``rate`` or a backward difference, clipped at ``limit``.
``blend``       blending logic: weight ``w = clip((s − low)/(high − low), 0, 1)`` of a
                schedule signal ``s``; ``high_output ← w·input``, ``low_output ←
                (1 − w)·input`` (e.g. aerodynamic surfaces vs reaction jets).
``performance_index``  ``J += Σ wᵢ·sᵢ²·Δt`` at every interrupt (rectangle rule);
                optional ``terminal`` weights added at the last interrupt.
``logger``      records the named signals at every interrupt (in the run's files).
``slow``        does nothing for ``ms`` milliseconds of wall time at every
                ``every``-th interrupt (a stand-in for a heavy digital task; it
                writes nothing, so it cannot change the trace).

Python callers can register their own with :func:`register`.
"""
from __future__ import annotations

import abc

import time
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np

from ..errors import InputError
from ..yamlio import read_number

Writes = Mapping[str, float]


@dataclass
class TaskContext:
    """What a program may know when it is built (for checking its names)."""

    adcs: list[str]
    dacs: list[str]
    tables: list[str]
    interrupt: float
    n_intervals: int
    file: str | None = None


class DigitalTask(abc.ABC):
    """Base class of the built-in programs: a subclass implements ``__call__``."""

    program = "task"
    #: Whether this task writes DACs (it must then run before the transfer).
    writes_dacs = True
    #: Whether the console may call the task once before a paced run's clock starts
    #: (to warm its code) and then ``reset()`` it: true only for tasks whose every
    #: effect is undone by ``reset()``.  A task with effects elsewhere keeps the default.
    rehearsable = False

    def __init__(self, label: str, params: dict, ctx: TaskContext) -> None:
        self.label = label
        self.params = params
        self.ctx = ctx

    # names this task reads and writes (checked when the tape is loaded)
    def inputs(self) -> list[str]:
        return []

    def outputs(self) -> list[str]:
        return []

    def reset(self) -> None:
        """Back to the state at mode IC (called before every run)."""

    @abc.abstractmethod
    def __call__(self, t: float, data: Mapping[str, float], row: Mapping[str, float]) -> Writes:
        """The task's work at the interrupt at problem time ``t``: ADC samples and named
        values in ``data``, this interrupt's table row in ``row``; returns DAC writes."""

    def result(self) -> dict:
        """What the report shows of this task (JSON-able)."""
        return {}

    def arrays(self) -> dict[str, np.ndarray]:
        """Arrays for the run's files (per interrupt)."""
        return {}


def _get(data: Mapping[str, float], row: Mapping[str, float], name: str) -> float:
    if name in data:
        return data[name]
    return row[name]


def _value(spec: Any, data: Mapping[str, float], row: Mapping[str, float]) -> float:
    return float(spec) if not isinstance(spec, str) else _get(data, row, spec)


class PDControl(DigitalTask):
    program = "pd_control"
    rehearsable = True
    PARAMS = {"measure", "rate", "reference", "kp", "kd", "ki", "limit", "output", "sign"}

    def __init__(self, label, params, ctx):
        super().__init__(label, params, ctx)
        self.measure = _need_name(params, "measure", ctx)
        self.rate = params.get("rate")
        self.ref = params.get("reference", 0.0)
        self.kp = params.get("kp", 0.0)
        self.kd = params.get("kd", 0.0)
        self.ki = params.get("ki", 0.0)
        self.limit = float(params.get("limit", 1.0))
        self.sign = float(params.get("sign", -1.0))
        self.output = _need_name(params, "output", ctx)
        for key, s in (("rate", self.rate), ("reference", self.ref), ("kp", self.kp), ("kd", self.kd),
                       ("ki", self.ki)):
            if s is not None and (isinstance(s, bool) or not isinstance(s, (str, int, float))):
                raise InputError(f"digital task '{self.label}': '{key}' is {s!r}", file=ctx.file,
                                 place=_place(params, key), expected="a signal name or a number")
        self.reset()

    def inputs(self):
        names = [self.measure]
        for s in (self.rate, self.ref, self.kp, self.kd, self.ki):
            if isinstance(s, str):
                names.append(s)
        return names

    def outputs(self):
        return [self.output]

    def reset(self):
        self.integral = 0.0
        self.prev = None
        self.n = 0
        self.u_max = 0.0

    def __call__(self, t, data, row):
        e = _get(data, row, self.measure) - _value(self.ref, data, row)
        dt = self.ctx.interrupt
        if self.rate is not None:
            de = _get(data, row, self.rate)
        else:
            de = 0.0 if self.prev is None else (e - self.prev) / dt
        self.prev = e
        u = self.sign * (_value(self.kp, data, row) * e + _value(self.kd, data, row) * de +
                         _value(self.ki, data, row) * self.integral)
        self.integral += e * dt
        u = min(max(u, -self.limit), self.limit)
        self.n += 1
        self.u_max = max(self.u_max, abs(u))
        return {self.output: u}

    def result(self):
        return {"output": self.output, "max_abs_output": self.u_max}


class Blend(DigitalTask):
    program = "blend"
    rehearsable = True
    PARAMS = {"input", "schedule", "low", "high", "high_output", "low_output"}

    def __init__(self, label, params, ctx):
        super().__init__(label, params, ctx)
        self.input = _need_name(params, "input", ctx)
        self.schedule = params.get("schedule")
        if self.schedule is None:
            raise _perr(ctx, label, "blend needs 'schedule'", "a signal name or a number 0..1")
        self.low = float(params.get("low", 0.0))
        self.high = float(params.get("high", 1.0))
        if not self.high > self.low:
            raise _perr(ctx, label, f"blend low {self.low:g} ≥ high {self.high:g}", "low < high")
        self.out_hi = params.get("high_output")
        self.out_lo = params.get("low_output")
        if self.out_hi is None and self.out_lo is None:
            raise _perr(ctx, label, "blend writes nothing", "'high_output' and/or 'low_output'")
        self.reset()

    def inputs(self):
        return [self.input] + ([self.schedule] if isinstance(self.schedule, str) else [])

    def outputs(self):
        return [o for o in (self.out_hi, self.out_lo) if o] + [self.label + ".w"]

    def reset(self):
        self.w_first = None
        self.w_last = None

    def __call__(self, t, data, row):
        s = _value(self.schedule, data, row)
        w = min(max((s - self.low) / (self.high - self.low), 0.0), 1.0)
        u = _get(data, row, self.input)
        out = {self.label + ".w": w}
        if self.out_hi:
            out[self.out_hi] = w * u
        if self.out_lo:
            out[self.out_lo] = (1.0 - w) * u
        if self.w_first is None:
            self.w_first = w
        self.w_last = w
        return out

    def result(self):
        return {"weight_first": self.w_first, "weight_last": self.w_last}


class PerformanceIndex(DigitalTask):
    program = "performance_index"
    rehearsable = True
    PARAMS = {"terms", "terminal", "output"}
    writes_dacs = False

    def __init__(self, label, params, ctx):
        super().__init__(label, params, ctx)
        self.terms = {str(k): float(v) for k, v in (params.get("terms") or {}).items()}
        self.terminal = {str(k): float(v) for k, v in (params.get("terminal") or {}).items()}
        if not self.terms and not self.terminal:
            raise _perr(ctx, label, "performance_index has no terms", "terms: {signal: weight}")
        self.output = str(params.get("output", "J"))
        self.last = ctx.n_intervals - 1
        self.reset()

    def inputs(self):
        return list(self.terms) + list(self.terminal)

    def outputs(self):
        return [self.output]

    def reset(self):
        self.J = 0.0
        self.n = 0

    def __call__(self, t, data, row):
        dt = self.ctx.interrupt
        for name, w in self.terms.items():
            s = _get(data, row, name)
            self.J += w * s * s * dt
        if self.n == self.last:
            for name, w in self.terminal.items():
                s = _get(data, row, name)
                self.J += w * s * s
        self.n += 1
        return {self.output: self.J}

    def result(self):
        return {"name": self.output, "value": self.J, "interrupts": self.n}


class Logger(DigitalTask):
    program = "logger"
    rehearsable = True
    PARAMS = {"signals"}
    writes_dacs = False

    def __init__(self, label, params, ctx):
        super().__init__(label, params, ctx)
        sig = params.get("signals")
        self.signals = [str(s) for s in sig] if sig else list(ctx.adcs)
        self.reset()

    def inputs(self):
        return list(self.signals)

    def reset(self):
        self.buf = np.full((self.ctx.n_intervals, len(self.signals)), np.nan)
        self.t = np.full(self.ctx.n_intervals, np.nan)
        self.n = 0

    def __call__(self, t, data, row):
        if self.n < self.buf.shape[0]:
            self.t[self.n] = t
            for j, s in enumerate(self.signals):
                self.buf[self.n, j] = _get(data, row, s)
        self.n += 1
        return {}

    def result(self):
        return {"signals": self.signals, "rows": min(self.n, self.buf.shape[0])}

    def arrays(self):
        n = min(self.n, self.buf.shape[0])
        out = {f"{self.label}.t": self.t[:n].copy()}
        for j, s in enumerate(self.signals):
            out[f"{self.label}.{s}"] = self.buf[:n, j].copy()
        return out


class SlowTask(DigitalTask):
    """A deliberately slow task: spins ``ms`` of wall time at every ``every``-th interrupt."""

    program = "slow"
    PARAMS = {"ms", "every", "start"}
    writes_dacs = False

    def __init__(self, label, params, ctx):
        super().__init__(label, params, ctx)
        self.ms = float(params.get("ms", 0.0))
        self.every = int(params.get("every", 1))
        self.start = int(params.get("start", 0))
        if self.ms < 0 or self.every < 1 or self.start < 0:
            raise _perr(ctx, label, f"slow task ms={self.ms:g} every={self.every} start={self.start}",
                        "ms ≥ 0, every ≥ 1, start ≥ 0")
        self.reset()

    def reset(self):
        self.n = 0
        self.fired: list[int] = []

    def __call__(self, t, data, row):
        i = self.n
        self.n += 1
        if self.ms > 0 and i >= self.start and (i - self.start) % self.every == 0:
            self.fired.append(i)
            end = time.perf_counter() + self.ms * 1e-3
            while time.perf_counter() < end:
                pass
        return {}

    def result(self):
        return {"ms": self.ms, "every": self.every, "start": self.start, "fired": len(self.fired)}


#: The named programs a tape may use.
PROGRAMS: dict[str, type[DigitalTask]] = {c.program: c for c in
                                          (PDControl, Blend, PerformanceIndex, Logger, SlowTask)}


def register(name: str, factory: Callable[[str, dict, TaskContext], DigitalTask]) -> None:
    """Add a program under ``name`` (Python API; tapes can then name it)."""
    PROGRAMS[name] = factory


def _perr(ctx: TaskContext, label: str, message: str, expected: str, place: str | None = None):
    return InputError(f"digital task '{label}': {message}", file=ctx.file,
                      place=place, expected=expected)


def _need_name(params: dict, key: str, ctx: TaskContext) -> str:
    v = params.get(key)
    if not isinstance(v, str):
        raise InputError(f"'{key}' is {v!r}", file=ctx.file,
                         place=_place(params, key), expected="a signal name (an ADC id, a DAC id or a variable)")
    return v


def _place(node: Any, key: str | None = None) -> str | None:
    if hasattr(node, "where"):
        return node.where(key)
    return None


@dataclass
class DigitalProgram:
    """The ordered tasks of one tape, checked against the patch."""

    tasks: list[DigitalTask] = field(default_factory=list)

    @property
    def dac_tasks(self) -> list[DigitalTask]:
        return [t for t in self.tasks if t.writes_dacs]

    @property
    def after_tasks(self) -> list[DigitalTask]:
        return [t for t in self.tasks if not t.writes_dacs]

    def reset(self) -> None:
        for t in self.tasks:
            t.reset()

    def __bool__(self) -> bool:
        return bool(self.tasks)


def build_program(section: Any, ctx: TaskContext, inject_slow_ms: float | None = None,
                  slow_every: int | None = None) -> DigitalProgram:
    """The tasks of a tape's ``digital:`` section (``None``: no section), checked."""
    tasks: list[DigitalTask] = []
    slow_ms, every, start = 0.0, 1, 0
    if section is not None:
        if not isinstance(section, dict):
            raise InputError(f"'digital' is {section!r}", file=ctx.file, place=_place(section),
                             expected="a mapping with 'tasks:' (and slow_task_ms, slow_every)")
        if hasattr(section, "unknown_keys"):
            section.unknown_keys({"tasks", "slow_task_ms", "slow_every", "slow_start"}, "the 'digital' section")
        specs = section.get("tasks") or []
        if not isinstance(specs, list):
            raise InputError("'tasks' is not a list", file=ctx.file, place=_place(section, "tasks"),
                             expected="a list of {program: NAME, ...}")
        for n, spec in enumerate(specs):
            tasks.append(_build_task(spec, n, ctx))
        slow_ms = _number(section, "slow_task_ms", 0.0, ctx, MAX_SLOW_MS)
        every = max(1, int(_number(section, "slow_every", 1, ctx)))
        start = int(_number(section, "slow_start", 0, ctx))
    if inject_slow_ms is not None:
        slow_ms = float(inject_slow_ms)
    if slow_every is not None:
        every = int(slow_every)
    if slow_ms > 0:
        tasks.append(SlowTask("slow", {"ms": slow_ms, "every": every, "start": start}, ctx))
    _check_names(tasks, ctx)
    return DigitalProgram(tasks)


#: Longest slow digital task a tape may ask for (a minute per interrupt).
MAX_SLOW_MS = 60_000.0


def _number(node: Any, key: str, default: float, ctx: TaskContext, maximum: float = 1e9) -> float:
    return read_number(node, key, default, file=ctx.file, nonnegative=True, maximum=maximum)


def _build_task(spec: Any, n: int, ctx: TaskContext) -> DigitalTask:
    if not isinstance(spec, dict) or "program" not in spec:
        raise InputError(f"digital task {n + 1} is {spec!r}", file=ctx.file, place=_place(spec),
                         expected="a mapping {program: NAME, ...parameters}")
    name = spec["program"]
    if name not in PROGRAMS:
        raise InputError(f"unknown digital program '{name}'", file=ctx.file, place=_place(spec, "program"),
                         expected="one of " + ", ".join(sorted(PROGRAMS)))
    factory = PROGRAMS[name]
    params = {k: v for k, v in spec.items() if k not in ("program", "label")}
    allowed = getattr(factory, "PARAMS", None)
    if allowed is not None:
        for k in params:
            if k not in allowed:
                raise InputError(f"digital program '{name}' has no parameter '{k}'", file=ctx.file,
                                 place=_place(spec, k), expected="one of " + ", ".join(sorted(allowed)))
    label = spec.get("label", f"{name}{n + 1}")
    if not isinstance(label, str) or not label:
        raise InputError(f"digital task label {label!r}", file=ctx.file, place=_place(spec, "label"),
                         expected="a name")
    for k, v in params.items():    # every number a task is given is finite (NaN would pass on)
        if isinstance(v, float) and not np.isfinite(v):
            raise InputError(f"digital task '{label}': '{k}' is {v}", file=ctx.file,
                             place=_place(spec, k), expected="a finite number")
    try:
        return factory(label, params, ctx)
    except InputError as exc:
        raise exc.located(ctx.file, _place(spec))
    except (TypeError, ValueError) as exc:
        raise InputError(f"digital task '{label}': {exc}", file=ctx.file, place=_place(spec),
                         expected="numbers for numeric parameters") from None


def _check_names(tasks: list[DigitalTask], ctx: TaskContext) -> None:
    known = set(ctx.adcs) | set(ctx.tables)
    for t in tasks:
        for name in t.inputs():
            if name not in known:
                raise InputError(f"digital task '{t.label}' reads '{name}', which is neither an ADC, a DAC "
                                 f"table nor written by an earlier task", file=ctx.file,
                                 expected="one of " + ", ".join(sorted(known)) if known else "an ADC id")
        for name in t.outputs():
            known.add(name)
