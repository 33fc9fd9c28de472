"""The Python API of hybridsim: what the command line does, as functions.

``import hybridsim as hs`` gives these names lazily (nothing heavy is imported until
one is used)::

    tape = hs.load_tape("runtapes/mathieu.yaml")
    res = hs.run(tape, unpaced=True, set={"kx": 0.4})
    res.trace["x"], res.t, res.overloads, res.summary
    hs.build("runtapes/problems/damped.yaml")          # tape build
    hs.check(tape); hs.optimize(tape); hs.sweep(tape, ...)

and, for run–evaluate–reconfigure loops, :class:`Console` (pots, ICs, DACs and
parameters set by id, runs of an interval, signals read by id, snapshot/restore).

The command line (``hybridsim run``) goes through :func:`run` and
:func:`write_run_files`; errors are the :class:`~hybridsim.errors.HybridsimError`
family, as on the command line.
"""
from __future__ import annotations

import io
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Iterable, Mapping, Sequence

from .errors import CheckFailed, InputError

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from .checks.setup import SetupReport
    from .digital.console import DigitalConsole, RunResult
    from .digital.pacing import PaceEvent
    from .machine.console import AnalogConsole, MachineState, Trace
    from .report.chart_process import ChartProcess
    from .tape.build import BuildResult
    from .tape.runtape import RunTape

__all__ = ["load_tape", "run", "build", "check", "optimize", "sweep", "Console", "OptimizeResult",
           "write_run_files", "overrides_list", "to_statespace", "synth_outfb", "synth_gains"]


# ---------------------------------------------------------------------- tapes
def overrides_list(set: "Mapping[str, Any] | Sequence[str] | None") -> list[str]:
    """What-if overrides as ``--set`` strings: ``{"kx": 0.4, "ic.x": 0.3}`` →
    ``["kx=0.4", "ic.x=0.3"]`` (a list of strings is passed as it is).

    The keys are those of ``hybridsim run --set`` (:mod:`hybridsim.tape.overrides`)."""
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, Mapping):
        out = []
        for k, v in set.items():
            if isinstance(v, bool):
                text = "true" if v else "false"
            elif isinstance(v, float):
                text = repr(v)
            else:
                text = str(v)
            out.append(f"{k}={text}")
        return out
    return [str(s) for s in set]


def load_tape(path: "str | Path", set: "Mapping[str, Any] | Sequence[str] | None" = None) -> "RunTape":
    """Read and check a run tape (and its patchboard).

    Parameters
    ----------
    path : str or Path
        The run tape (YAML).
    set : mapping or list of str, optional
        What-if overrides applied before the checks, as ``hybridsim run --set``:
        ``{"kx": 0.4}`` (a pot), ``{"ic.x": 0.3}``, ``{"x.rate": 10}``, ``{"run.step": 5e-4}``.

    Returns
    -------
    RunTape
    """
    from .tape.runtape import load_tape as _load
    return _load(path, overrides_list(set) or None)


def _tape(tape_or_path: "RunTape | str | Path", set=None) -> "RunTape":
    """A tape object from a tape or a path; overrides are applied to a copy of the tape's
    mapping, so the tape given is not changed."""
    from .tape.runtape import RunTape
    sets = overrides_list(set)
    if not isinstance(tape_or_path, RunTape):
        return load_tape(tape_or_path, sets)
    if not sets:
        return tape_or_path
    import copy
    from .tape.overrides import apply_overrides
    from .tape.runtape import tape_from_mapping
    data = copy.deepcopy(tape_or_path.raw)
    apply_overrides(data, sets)
    return tape_from_mapping(data, tape_or_path.file)


def default_output_dir(tape: "RunTape") -> Path:
    """Where a command writes when not told: the tape's ``output``, else ``./out/NAME``."""
    if tape.output is not None:
        return tape.output
    return Path("out") / Path(tape.file).stem


# ---------------------------------------------------------------------- run
def run(tape_or_path: "RunTape | str | Path", *, unpaced: bool | None = None, paced: bool | None = None,
        time_scale: float | None = None, kernel: str | None = None,
        set: "Mapping[str, Any] | Sequence[str] | None" = None, out: "str | Path | None" = None,
        realtime: bool | None = None, checks: "str | bool" = "auto",
        inject_slow_ms: float | None = None, slow_every: int | None = None,
        progress: Callable[[int, int], None] | None = None,
        notify: "Callable[[PaceEvent], None] | None" = None,
        report_to: Any = None,
        ready: "Callable[[DigitalConsole], None] | None" = None,
        charts: "ChartProcess | None" = None) -> "RunResult":
    """Run a tape on the digital console, as ``hybridsim run`` does.

    Parameters
    ----------
    tape_or_path : RunTape or path
        The tape, or the path of one.
    unpaced, paced : bool, optional
        Fast-time, or wall clock kept at the time scale (default: the tape's ``pace.mode``).
    time_scale : float, optional
        β to keep when paced.
    kernel : {"auto", "straight", "table", "fast"}, optional
        Override of the tape's kernel.
    set : mapping or list of str, optional
        What-if overrides (see :func:`load_tape`).
    out : path, optional
        Write the run's files there (trace .npz/.csv, ``*_summary.json``, strip chart, HTML
        report, pacing files); ``None`` writes nothing.
    realtime : bool, optional
        Paced runs: real-time scheduling where the OS permits.
    checks : {"auto", True, False}
        The setup checks of a built tape (static and dynamic check) before the run:
        ``"auto"`` runs them when the tape carries them, ``True`` requires them,
        ``False`` skips them.  A failed check raises :class:`~hybridsim.errors.CheckFailed`
        (its ``setup`` attribute is the :class:`~hybridsim.checks.setup.SetupReport`).
    inject_slow_ms, slow_every : optional
        A slow digital task (forces overruns when paced).
    progress, notify : callable, optional
        ``progress(done, total)`` now and then; ``notify(event)`` on every overrun and
        time-scale drop.
    report_to : rich.console.Console, optional
        Where the setup checks print their listing (default: silent).
    ready : callable, optional
        ``ready(digital_console)`` once the kernel is compiled/loaded, just before the clock
        starts (the command line says there how the run is paced).
    charts : ChartProcess, optional
        With ``out``: the helper process that draws the strip chart
        (:class:`~hybridsim.report.chart_process.ChartProcess`, started before the tape is
        read so that it imports matplotlib while this process sets up the machine; the same
        file; drawn here if the helper fails).  The caller closes it.

    Returns
    -------
    RunResult
        ``res.trace["x"]``, ``res.t``, ``res.overloads``, ``res.summary``, ``res.to_pandas()``;
        ``res.setup`` is the setup report (or ``None``), ``res.pots`` the pot listing (when
        there is no setup report, which holds its own) and ``res.files`` the files written.

    Ctrl-C during the run ends it at an interrupt (``status == "interrupted"``); from the
    run's end until its files are written it is held back and said in the summary.
    """
    from .digital.console import DigitalConsole
    tape = _tape(tape_or_path, set)
    if unpaced and paced:
        raise InputError("run: both paced and unpaced asked for", expected="one of them")
    mode = "unpaced" if unpaced else "paced" if paced else None
    digital = DigitalConsole(tape, kernel=kernel, mode=mode, time_scale=time_scale,
                             inject_slow_ms=inject_slow_ms, slow_every=slow_every, realtime=realtime)
    setup = None
    has_checks = bool(tape.sections.get("static_check") or tape.sections.get("dynamic_check"))
    if checks is True and not has_checks:
        raise InputError("the tape carries no static-check values and no dynamic-check case",
                         file=tape.file, place="top level",
                         expected="a tape written by 'hybridsim tape build PROBLEM', or checks='auto'")
    if checks not in ("auto", True, False):
        raise InputError(f"checks={checks!r}", expected="'auto', True or False")
    if has_checks and checks is not False:
        setup = _setup(tape, digital.analog, report_to, out_dir=None if out is None else Path(out))
        if not setup.passed:
            err = CheckFailed("setup checks failed: the run is not started", file=tape.file,
                              expected="a tape whose static and dynamic checks pass "
                                       "('hybridsim check' says where they fail)")
            err.setup = setup
            raise err
    pots = None
    if setup is None:
        from .tape.pot_listing import pot_listing
        pots = pot_listing(tape, digital.analog)
    digital.prepare()   # compile/load the kernel before the clock starts
    if ready is not None:
        ready(digital)
    from .report.files import deferred_interrupt
    with deferred_interrupt(holding=False) as late:
        result = digital.run(progress=progress, notify=notify)
        late.holding = True
        result.setup = setup
        result.pots = pots
        result.files = {}
        if out is not None:
            result.files = write_run_files(result, out, pots=pots, setup=setup, interrupted=late,
                                           charts=charts)
    return result


def _setup(tape: "RunTape", console: "AnalogConsole", report_to: Any = None, **kw: Any) -> "SetupReport":
    """The setup of seed Fig. 5.4-1 (:func:`~hybridsim.checks.setup.setup_machine`), its pot
    listing printed first on ``report_to`` (the listing's rendering is the report layer's)."""
    from .checks.setup import setup_machine
    if report_to is not None:
        from .report.pot_listing import pot_table
        from .tape.pot_listing import pot_listing
        report_to.print(pot_table(pot_listing(tape, console), "pots set"))
    return setup_machine(tape, console, report_to, **kw)


def write_run_files(result: "RunResult", outdir: "str | Path", *, pots: list[dict] | None = None,
                    setup: "SetupReport | None" = None, interrupted=None,
                    charts: "ChartProcess | None" = None) -> dict[str, Path]:
    """Every file of a run into ``outdir``: pacing files, trace, summary, strip chart, HTML
    report (the files ``hybridsim run`` leaves).  Returns them by kind.  ``interrupted``: the
    held-back Ctrl-C of :func:`hybridsim.report.files.deferred_interrupt`, said in the summary.
    ``charts``: a :class:`~hybridsim.report.chart_process.ChartProcess` to draw the strip chart."""
    from .digital.report import write_pace_outputs
    from .report.html_report import write_html_report
    from .report.run_report import write_run_outputs
    outdir = Path(outdir)
    pace_files = write_pace_outputs(result, outdir)
    result.extra["pace_files"] = {k: str(v) for k, v in pace_files.items()}
    files = write_run_outputs(result, outdir, interrupted=interrupted, charts=charts)
    files.update(pace_files)
    summary = json.loads(Path(files["summary"]).read_text(encoding="utf-8"))
    images = {label: files[key] for key, label in (("strip_chart", "strip chart of the run"),
                                                   ("cycle_plot", "digital cycle time against its budget"))
              if files.get(key)}
    if setup is not None and setup.files.get("dynamic_plot"):
        images["dynamic check: hybrid against the digital simulation"] = setup.files["dynamic_plot"]
    files["html_report"] = write_html_report(
        outdir / f"{Path(result.tape.file).stem}_report.html", summary, pots=pots,
        setup=setup.as_dict() if setup is not None else None, images=images)
    return files


# ---------------------------------------------------------------------- build, check
def build(problem_path: "str | Path", out: "str | Path | None" = None, *,
          time_scale: float | None = None, patch: str | None = None,
          set: "Sequence[str] | None" = None) -> "BuildResult":
    """Build the run tape of a problem file (``hybridsim tape build``).

    The problem's ``pace:`` section is checked first and the built tape's ``optimize:``
    section against its patch after, so that a bad one is refused now, naming its line,
    rather than when the tape is first run or optimised.

    Parameters
    ----------
    problem_path : path
        The problem file (YAML).
    out : path, optional
        The run tape to write (default: the problem's ``tape``, else ``PROBLEM_tape.yaml``
        beside it).
    time_scale : float, optional
        Override of the problem's β.
    patch : {"auto", "manual"} or path, optional
        Generate the annotated patchboard from the equations, or use the problem's
        (default: what the problem file says), or use the annotated patchboard at that path.
    set : list of str, optional
        ``NAME=VALUE`` overrides of the problem's constants (``tape build --set``).

    Returns
    -------
    BuildResult
        ``tape_path`` (load it with :func:`load_tape`), ``scaling``, ``files``, ``tape``
        (the mapping written).
    """
    from .tape.build import build_tape
    _check_pace(problem_path)
    res = build_tape(problem_path, out, time_scale=time_scale, patch=patch, sets=list(set or []))
    if "optimize" in res.tape:
        _check_optimize(res)
    return res


def _check_optimize(res: "BuildResult") -> None:
    """The built tape's ``optimize:`` section (copied from the problem) against its patch:
    refused naming the problem file's ``optimize:`` line (the built tape's line is in the
    message), and the tape just written is removed, so that no tape is left whose
    optimisation cannot start."""
    from .errors import HybridsimError
    from .optimize.spec import load_spec
    try:
        load_spec(load_tape(res.tape_path))
    except HybridsimError as exc:
        for f in res.files:
            if Path(f).suffix in (".yaml", ".csv") and Path(f).parent == Path(res.tape_path).parent:
                Path(f).unlink(missing_ok=True)
        raw = res.problem.raw
        raise InputError(f"the 'optimize:' section does not fit the built tape: {exc}", file=res.problem.file,
                         place=raw.where("optimize") if raw is not None else None,
                         expected="an optimize: section valid for the tape built from the problem") from None


def _check_pace(problem_file: "str | Path") -> None:
    """A problem's ``pace:`` section, refused naming the problem file's line."""
    from types import SimpleNamespace

    from .digital.pacing import pace_settings
    from .tape.problem import load_problem
    prob = load_problem(problem_file)
    pace = prob.raw.get("pace") if prob.raw is not None else None
    if pace is not None:
        pace_settings(SimpleNamespace(sections={"pace": pace}, file=prob.file, time_scale=prob.time_scale))


def check(tape: "RunTape | str | Path", static: bool = True, dynamic: bool = True,
          faults: Sequence[str] | None = None, out: "str | Path | None" = None,
          kernel: str | None = None, report_to: Any = None) -> "SetupReport":
    """Static and/or dynamic check of a built run tape (``hybridsim check``).

    Parameters
    ----------
    tape : RunTape or path
    static, dynamic : bool
        Which checks to run.
    faults : list of str, optional
        Faults to inject, as ``--fault``: ``gain:ID:N=G``, ``sign:ID:N``, ``wire:ID:N=SRC``,
        ``pot:ID=K``.
    out : path, optional
        Directory for ``check.json``, ``setup.json`` and the dynamic-check plot (``None``: no files).
    kernel : {"auto", "straight", "table", "fast"}, optional
        Override of the tape's kernel.
    report_to : rich.console.Console, optional
        Where the faults injected and the checks' listing are printed (default: silent).

    Returns
    -------
    SetupReport
        ``passed``, ``static``, ``dynamic``, ``pots``, ``as_dict()``; ``faults`` lists the
        faults injected.
    """
    from .checks.static_check import apply_faults
    from .digital.console import analog_from_tape
    tape = _tape(tape)
    if not (tape.sections.get("static_check") or tape.sections.get("dynamic_check")):
        raise InputError("the tape carries no static-check values and no dynamic-check case",
                         file=tape.file, place="top level",
                         expected="a tape written by 'hybridsim tape build PROBLEM' "
                                  "(static_check/dynamic_check sections)")
    injected = apply_faults(tape, list(faults or []))
    if report_to is not None:
        from .report.terminal import styled
        for f in injected:
            report_to.print(styled(("injected:", "yellow"), f" {f}"))
    console = analog_from_tape(tape, kernel=kernel)
    rep = _setup(tape, console, report_to, static=static, dynamic=dynamic,
                        out_dir=None if out is None else Path(out))
    rep.faults = injected
    if out is not None:
        from .report.files import write_json
        data = rep.as_dict()
        data["faults_injected"] = injected
        rep.files["check_json"] = write_json(Path(out) / "check.json", data)
    return rep


# ---------------------------------------------------------------------- optimize
@dataclass
class OptimizeResult:
    """What ``optimize`` found: the JSON report (as written), the optimised tape and the
    files.  ``report["optimum"]``/``["J"]`` for constants; ``["break_points"]``/
    ``["J_whole_run"]`` for schedules."""

    report: dict
    tape_path: Path | None
    files: dict[str, Path] = field(default_factory=dict)
    text: str = ""

    @property
    def mode(self) -> str:
        return self.report["mode"]

    @property
    def optimum(self) -> dict[str, float]:
        """The continuous optimum by parameter (constants), else the break points."""
        return self.report.get("optimum") or self.report.get("break_points", {})

    @property
    def J(self) -> float:
        if "J" in self.report:
            return float(self.report["J"])
        return float(max(self.report["J_whole_run"].values()))

    @property
    def interrupted(self) -> bool:
        """Ctrl-C ended the search: the optimum is the best candidate so far."""
        return bool(self.report.get("interrupted"))

    def load_tape(self) -> "RunTape":
        """The optimised tape, ready to :func:`run`."""
        return load_tape(self.tape_path)


def optimize(tape: "RunTape | str | Path", out: "str | Path | None" = None, *, grid: bool = True,
             gradient: bool = True, report_to: Any = None, quiet: bool = True,
             workers: int | None = None, scheduler: str | None = None) -> OptimizeResult:
    """Optimise the tape's ``optimize:`` parameters or gain schedules (``hybridsim optimize``).

    Parameters
    ----------
    tape : RunTape or path
        A tape with an ``optimize:`` section.
    out : path, optional
        Output directory (default: the tape's ``output``, else ``./out/NAME``).
    grid, gradient : bool
        Skip the grid search / the gradient search with False.
    report_to : rich.console.Console, optional
        Where the study reports (progress bars, tables, the result line); default: a
        buffer, kept as ``text``.
    quiet : bool
        Only the one-line result (no tables, no progress bars).
    workers, scheduler : optional
        Score each batch of candidates on Dask distributed, one task per worker's share of
        the batch, gathered in order (bit-identical with the local run): a LocalCluster of
        ``workers`` single-threaded processes, or the running cluster at ``scheduler``
        (``tcp://HOST:8786``).  Constant parameters only (a gain schedule's look-ahead
        batches start from the state at each update and run here).

    Returns
    -------
    OptimizeResult
        ``interrupted`` when Ctrl-C ended the search (the best candidate so far is written).
    """
    from .optimize.spec import load_spec
    from .optimize.study import optimise_constants, optimise_schedules
    tape = _tape(tape)
    spec = load_spec(tape)
    if not grid:
        spec.grid = False
    if not gradient:
        spec.gradient = None
    outdir = Path(out) if out is not None else default_output_dir(tape)
    buf = None
    con = report_to
    if con is None:
        from .report.terminal import console
        buf = io.StringIO()
        con = console(file=buf, color_system=None)     # not a terminal: plain, whole tables
    if workers is not None or scheduler is not None:
        if spec.schedules:
            raise InputError("gain schedules are optimised in this process (each look-ahead batch starts "
                             "from the state at its update)", file=tape.file, place="optimize: schedules",
                             expected="no --workers/--scheduler for a schedule optimisation")
        if workers is not None and not (isinstance(workers, int) and 1 <= workers <= 4096):
            raise InputError(f"workers={workers!r}", expected="a whole number of worker processes, 1 to 4096")
        from .sweeps.cluster import TaskPool
        with TaskPool(workers, scheduler) as pool:
            optimise_constants(tape, spec, outdir, con, quiet, pool=pool)
    else:
        (optimise_schedules if spec.schedules else optimise_constants)(tape, spec, outdir, con, quiet)
    report_path = outdir / f"{Path(tape.file).stem}_optimize.json"
    report = json.loads(report_path.read_text(encoding="utf-8"))
    files = {k: Path(v) for k, v in report.get("files", {}).items()}
    files["report"] = report_path
    return OptimizeResult(report=report, tape_path=files.get("tape"), files=files,   # no tape: Ctrl-C before the search
                          text="" if buf is None else buf.getvalue().strip())


# ---------------------------------------------------------------------- sweep
def sweep(tape: "RunTape | str | Path", spec: "Mapping[str, Any] | None" = None, *,
          engine: str = "local", workers: int | None = None, scheduler: str | None = None,
          chunk: int | None = None, out: "str | Path | None" = None,
          progress: Callable[[int, int], None] | None = None, set=None):
    """A grid or Monte Carlo sweep over pots, ICs, parameters and DAC scale factors
    (``hybridsim sweep``).

    Parameters
    ----------
    tape : RunTape or path
    spec : mapping, optional
        A ``sweep:`` section (:mod:`hybridsim.sweeps.spec`); default: the tape's own.
    engine : {"local", "dask"}
        This process (all cores in each batch), or Dask distributed: ``scheduler`` (an
        address, ``tcp://HOST:8786``) or a LocalCluster of ``workers`` processes.
    chunk : int, optional
        Runs per task (one compiled batch each).
    out : path, optional
        Write the CSV, JSON, NPZ and plot there (``None``: no files).

    Returns
    -------
    SweepResult
        ``values`` (runs × quantities), ``columns`` (per-run results: ``final.x``,
        ``peak.x``, ``switches.RELAY``, ``J`` …), ``traces``, ``done``, ``status``,
        ``table()``, ``to_pandas()``.
    """
    from .sweeps.engine import run_sweep
    from .sweeps.spec import load_sweep_spec
    tape = _tape(tape, set)
    res = run_sweep(tape, load_sweep_spec(tape, spec), engine=engine, workers=workers,
                    scheduler=scheduler, chunk=chunk, progress=progress)
    if out is not None:
        from .report.sweep_report import write_sweep_outputs
        res.files = write_sweep_outputs(res, out)
    return res


# ---------------------------------------------------------------------- console
class Console:
    """The analog console of a tape, for run–evaluate–reconfigure loops.

    Set pots, ICs, DAC registers and parameters by component id, run an interval, read
    signals, take and restore snapshots — without reaching into the kernel's arrays::

        con = hs.Console("runtapes/harmonic.yaml")
        con.set_ic("x", 0.5); con.reset()
        con.run(1.0)                    # one problem second in mode OP
        con.read("x"), con.time
        s = con.snapshot(); con.run(1.0); con.restore(s)

    DAC tables of the tape are not played here (the registers hold what was set);
    :func:`run` plays the whole tape.

    Parameters
    ----------
    tape : RunTape or path
    set : mapping or list of str, optional
        What-if overrides (see :func:`load_tape`).
    kernel : str, optional
    record : list of str, optional
        Signals to record (default: the tape's).
    """

    def __init__(self, tape: "RunTape | str | Path", *, set=None, kernel: str | None = None,
                 record: list[str] | None = None) -> None:
        from .digital.console import analog_from_tape
        self.tape = _tape(tape, set)
        self.analog: "AnalogConsole" = analog_from_tape(self.tape, kernel, record=record)

    # settings
    def set_pot(self, pot: str, setting: float) -> float:
        """Set a pot (0…1); returns the setting reached at its resolution."""
        return self.analog.set_pot(pot, float(setting))

    def set_ic(self, integrator: str, value: float) -> None:
        """An integrator's IC (MU); it takes effect at the next :meth:`reset`."""
        self.analog.set_ic(integrator, float(value))

    def set_dac(self, dac: str, value: float) -> float:
        """Write a DAC register (MU, quantised to its bits); returns the value loaded."""
        return self.analog.set_dac(dac, float(value))

    def set_param(self, component: str, name: str, value: float) -> None:
        """Any numeric parameter (a limiter's level, a relay's setting, a rate …)."""
        self.analog.set_param(component, name, float(value))

    def set_state(self, integrator: str, value: float) -> None:
        """Put an integrator's output at ``value`` now (MU), without a reset."""
        idx = self.analog.layout.state.get(integrator)
        if idx is None:
            have = ", ".join(self.analog.layout.state) or "none"
            raise InputError(f"no integrator '{integrator}' on this patch", file=self.tape.patch.file,
                             expected=f"one of: {have}")
        self.analog.x[idx] = float(value)
        self.analog.evaluate()

    def set(self, values: Mapping[str, float]) -> None:
        """Several settings at once, keyed as ``--set``: ``"kx"`` or ``"pot.kx"`` (pot),
        ``"ic.x"``, ``"dac.d"``, ``"x.rate"`` (a parameter)."""
        for key, v in values.items():
            head, _, rest = key.partition(".")
            if not rest:
                self.set_pot(head, v)
            elif head in ("pot", "pots"):
                self.set_pot(rest, v)
            elif head in ("ic", "ics"):
                self.set_ic(rest, v)
            elif head == "dac":
                self.set_dac(rest, v)
            else:
                self.set_param(head, rest, v)

    # modes
    def reset(self) -> None:
        """Mode IC: integrators at their ICs, memory, lamps and recorder cleared, t = 0."""
        self.analog.reset()
        self._end_pending = False

    def run(self, duration: float) -> "Trace":
        """Mode OP for ``duration`` problem seconds (a whole number of steps) from where the
        console is; returns what was recorded in that span (the end sample included)."""
        step = self.analog.step
        n = int(round(float(duration) / step))
        if not n >= 0 or abs(n * step - float(duration)) > 1e-9 * max(1.0, abs(float(duration))):
            raise InputError(f"run({duration!r}) is not a whole number of {step:g} s steps",
                             expected=f"a multiple of the step {step:g} s")
        before = int(self.analog._cnt[0])
        self.analog.operate(n, True)
        tr = self.analog.trace()
        # the end sample is recorded again as the next span's first: keep it once
        self._end_pending = int(self.analog._cnt[0]) > before
        if self._end_pending:
            self.analog._cnt[0] -= 1
        from .machine.console import Trace
        return Trace(tr.t[before:], tr.names, tr.values[before:])

    # reading
    @property
    def time(self) -> float:
        """Problem time now (s)."""
        return self.analog.time

    def read(self, component: str) -> float:
        """The output of a component now (MU)."""
        if component not in self.analog.layout.signal:
            raise InputError(f"no component '{component}' on this patch", file=self.tape.patch.file,
                             expected="the id of a patched component")
        return self.analog.read(component)

    def signals(self) -> dict[str, float]:
        """Every output now (MU), by component id."""
        return self.analog.signals()

    def states(self) -> dict[str, float]:
        """Every integrator's output now (MU)."""
        return {cid: float(self.analog.x[j]) for cid, j in self.analog.layout.state.items()}

    def trace(self) -> "Trace":
        """Everything recorded since the last reset (the last span's end sample included)."""
        if not getattr(self, "_end_pending", False):
            return self.analog.trace()
        self.analog._cnt[0] += 1
        try:
            return self.analog.trace()
        finally:
            self.analog._cnt[0] -= 1

    @property
    def overloads(self):
        """Latched overload lamps (id, first time, peak)."""
        return self.analog.overloads()

    def relay_switches(self) -> dict[str, int]:
        return self.analog.relay_switches()

    # snapshots
    def snapshot(self) -> "MachineState":
        """Everything needed to come back here exactly (state, settings, lamps, recorder)."""
        return self.analog.snapshot()

    def restore(self, state: "MachineState") -> None:
        """Back to a :meth:`snapshot` exactly."""
        self.analog.restore(state)
        self._end_pending = False


# ---------------------------------------------------------------------- python-control
def _control():
    from .errors import MissingDependency
    try:
        import control
    except ImportError:
        raise MissingDependency("this needs python-control, which is not installed",
                                expected="pip install 'hybridsim[control]' (or: pip install control)") from None
    return control


def _matrices(sys: Any) -> tuple["np.ndarray", "np.ndarray", "np.ndarray", "np.ndarray"]:
    """(A, B, C, D) of a ``control.StateSpace`` (or anything with A, B, C, D)."""
    import numpy as np
    if not all(hasattr(sys, k) for k in "ABCD"):
        raise InputError(f"a {type(sys).__name__} is not a state-space model",
                         expected="a control.StateSpace (or an object with A, B, C, D)")
    A, B, C, D = (np.atleast_2d(np.asarray(getattr(sys, k), dtype=float)) for k in "ABCD")
    if getattr(sys, "dt", 0) not in (0, None):
        raise InputError(f"a discrete-time model (dt = {sys.dt})", expected="a continuous-time model (dt = 0)")
    return A, B, C, D


def to_statespace(model: Any, inputs: Sequence[str] = (), outputs: Sequence[str] | None = None,
                  *, set=None, eps: float = 1e-6):
    """A linear model as a ``control.StateSpace``.

    ``model`` is one of

    * a linear model of ``hybridsim linearize`` (a :class:`~hybridsim.synth.linearize.LinearModel`,
      or the ``*_linear.json``/``.npz`` it writes): its A, B, C, D and names as they are;
    * a run tape (or its path): the patch at its IC state, states the integrator outputs
      (MU, in patch order), inputs the DAC registers named in ``inputs`` (MU), outputs the
      components named (default: the integrators), time problem time.  For a linear patch
      (summers, integrators, pots, DACs) the model is exact; for a nonlinear one it is the
      linearisation at the IC state by central differences of step ``eps``.
    """
    import numpy as np
    control = _control()
    from .synth.linearize import LinearModel, load_linear_model
    if isinstance(model, (str, Path)) and Path(model).suffix in (".json", ".npz"):
        model = load_linear_model(model)
    if isinstance(model, LinearModel):
        return control.ss(model.A, model.B, model.C, model.D, states=model.states,
                          inputs=model.inputs, outputs=model.outputs)
    tape = model
    con = Console(tape, set=set)
    a = con.analog
    L = a.layout
    states = list(L.state)
    outputs = list(outputs) if outputs is not None else states
    for d in inputs:
        a._component(d, "dac")
    base = a.snapshot()

    def f(x: "np.ndarray", u: "np.ndarray") -> tuple["np.ndarray", "np.ndarray"]:
        a.restore(base)
        for j, d in enumerate(inputs):
            a.p[L.slot(d, "value")] = u[j]
        for j, s in enumerate(states):
            a.x[L.state[s]] = x[j]
        dx = a.derivatives()
        sig = a.signals()
        return np.array([dx[s] for s in states]), np.array([sig[o] for o in outputs])

    x0 = np.array([a.x[L.state[s]] for s in states])
    u0 = np.array([a.dac_value(d) for d in inputs])
    n, m, p = len(states), len(inputs), len(outputs)
    A, B, C, D = np.zeros((n, n)), np.zeros((n, m)), np.zeros((p, n)), np.zeros((p, m))
    for j in range(n):
        e = np.zeros(n)
        e[j] = eps
        (f1, g1), (f0, g0) = f(x0 + e, u0), f(x0 - e, u0)
        A[:, j], C[:, j] = (f1 - f0) / (2 * eps), (g1 - g0) / (2 * eps)
    for j in range(m):
        e = np.zeros(m)
        e[j] = eps
        (f1, g1), (f0, g0) = f(x0, u0 + e), f(x0, u0 - e)
        B[:, j], D[:, j] = (f1 - f0) / (2 * eps), (g1 - g0) / (2 * eps)
    a.restore(base)
    return control.ss(A, B, C, D, states=states, inputs=list(inputs), outputs=outputs)


def synth_outfb(sys: Any, Q_y: "np.ndarray", R: "np.ndarray", K_y0: "np.ndarray", **armijo: Any):
    """LQ optimal output feedback (``synth outfb``) for a ``control.StateSpace`` plant.

    Minimises trace(P)/n over ``K_y`` for ``x' = (A - B K_y C) x`` from the stabilising
    start gain ``K_y0`` (seed 001 Eqs. 26-46); ``armijo`` are the settings of
    :class:`~hybridsim.synth.output_feedback.ArmijoSettings`.  Returns the
    :class:`~hybridsim.synth.output_feedback.OutputFeedbackResult` (``.K_y``)."""
    from .synth.output_feedback import ArmijoSettings, OutputFeedbackPlant, optimise_output_feedback
    A, B, C, D = _matrices(sys)
    if (D != 0).any():
        raise InputError("the plant has a feedthrough D ≠ 0", expected="y = C x (D = 0) for output feedback")
    plant = OutputFeedbackPlant(A, B, C, Q_y, R)
    return optimise_output_feedback(plant, K_y0, ArmijoSettings(**armijo))


def synth_gains(systems: "Any | Sequence[Any]", poles: "Sequence[complex] | Sequence[Sequence[complex]]",
                time: Sequence[float] | None = None, *, tolerance: float | None = None) -> dict:
    """State-feedback gains for requested closed-loop roots (``synth gains``) for one
    ``control.StateSpace`` or a schedule of them (one per table time).

    At every point the gain ``K`` with ``eig(A - B K) = poles`` is found (for one input by
    equating the characteristic-equation coefficients, seed 000 §4.3; several inputs by
    robust pole placement) and verified by the closed-loop eigenvalues.

    Returns
    -------
    dict
        ``time``, ``K`` (points × inputs × states) and ``eigen_error`` (points,), the largest
        distance of an achieved root from its requested one.
    """
    import numpy as np
    from scipy.signal import place_poles

    from .errors import SynthesisError
    from .synth.gain_schedule import EIGENVALUE_TOLERANCE, match_eigenvalues
    tol = EIGENVALUE_TOLERANCE if tolerance is None else tolerance
    many = isinstance(systems, (list, tuple))
    syss = list(systems) if many else [systems]
    pole_sets = [np.asarray(p, dtype=complex) for p in poles] if many and np.ndim(poles[0]) else \
        [np.asarray(poles, dtype=complex)] * len(syss)
    if len(pole_sets) != len(syss):
        raise InputError(f"{len(pole_sets)} pole sets for {len(syss)} models", expected="one pole set per model")
    times = np.arange(len(syss), dtype=float) if time is None else np.asarray(time, dtype=float)
    Ks, errs = [], []
    for k, (sys, req) in enumerate(zip(syss, pole_sets)):
        A, B, _, _ = _matrices(sys)
        n, m = B.shape
        if req.size != n:
            raise InputError(f"{req.size} requested roots for {n} states", expected=f"{n} roots")
        if m == 1:
            # Ackermann: K = e_nᵀ [B AB … A^{n-1}B]⁻¹ φ(A), φ the requested characteristic polynomial
            ctrb = np.hstack([np.linalg.matrix_power(A, i) @ B for i in range(n)])
            if np.linalg.matrix_rank(ctrb) < n:
                raise SynthesisError(f"model {k} (t = {times[k]:g}) is not controllable",
                                     expected="a controllable (A, B)")
            coef = np.real(np.poly(req))
            phi = sum(c * np.linalg.matrix_power(A, n - i) for i, c in enumerate(coef))
            K = np.linalg.solve(ctrb.T, np.eye(n)[:, -1]) @ phi
            K = K[None, :]
        else:
            try:
                K = place_poles(A, B, req).gain_matrix
            except ValueError as exc:
                raise SynthesisError(f"model {k} (t = {times[k]:g}): {exc}",
                                     expected="a controllable (A, B) and admissible roots") from None
        err = match_eigenvalues(np.linalg.eigvals(A - B @ K), req)
        if err > tol * max(1.0, float(np.max(np.abs(req)))):
            raise SynthesisError(f"model {k} (t = {times[k]:g}): closed-loop roots miss the requested "
                                 f"ones by {err:.3g}", expected=f"at most {tol:g}")
        Ks.append(K)
        errs.append(err)
    return {"time": times, "K": np.array(Ks), "eigen_error": np.array(errs)}
