"""The run tape: one file with all a run needs.

A run tape (YAML) names its patchboard and gives pot settings, ICs, other
parameters, DAC tables, and run settings::

    runtape: 1
    name: Mathieu equation
    patchboard: ../patchboards/mathieu.yaml   # relative to the tape
    time_scale: 1                             # β, problem s per machine s
    pots: {kx: 0.5}                           # pot settings (0..1)
    pot_tolerance: 1.0e-3                     # relative rounding error the pot listing flags
    ics: {x: 0.5}                             # integrator ICs, MU
    params: {lim: {low: -0.5}}                # any other numeric parameter
    dacs:                                     # DAC tables; row i is loaded at interrupt i
      c: {time: [0, 1, 2], values: [0.1, 0.2, 0.1], scale: 1.0}
      d: {csv: tables.csv, column: d_phys, scale: 0.001}
    run:
      length: 20.0          # problem seconds
      step: 0.001           # integration step, problem seconds
      method: rk4           # euler | heun | rk4
      interrupt: 0.1        # data update interval, a whole number of steps (default: see
                            # default_interrupt — about 100 per run, never the whole run)
      record: [x, v]        # component ids (default: every integrator)
      record_every: 10      # steps
      kernel: auto          # auto | straight | table (bit-identical) | fast (folded, FMA)
      overload: {threshold: 1.0, policy: flag}   # flag | hold | stop
    output: ../out/mathieu  # where reports go (relative to the tape)

DAC tables are in the coefficient's own units; ``scale`` (default 1) turns them
into MU at every interrupt.  They are resampled by straight-line interpolation
to one value per data update point ``t_i = i·interrupt``; a table that does not
cover the run is an error.  Other top-level sections (``problem``, ``scaling``,
``static_check``, ``dynamic_check``, ``digital``, ``pace`` …) are kept in
:attr:`RunTape.sections` for the parts that read them.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from ..machine.console import check_recorder_memory
from ..machine.patchboard import Patch, check_param, load_patchboard
from ..yamlio import Node, load_yaml
from .tables import table_from_spec, resample

TAPE_KEYS = {"runtape", "name", "description", "patchboard", "time_scale", "pots", "ics", "params",
             "dacs", "run", "output", "pot_tolerance"}
#: Relative rounding error of a dialled pot, or DAC LSB against its signal, that the pot
#: listing flags when the tape gives no ``pot_tolerance``.
DEFAULT_POT_TOLERANCE = 1e-3
#: Sections other parts of hybridsim read; kept as they are.
EXTRA_SECTIONS = {"problem", "scaling", "static_check", "dynamic_check", "digital", "pace",
                  "check_case", "pot_listing", "built_from", "optimize", "setup", "faults",
                  "autopatch", "sweep"}
#: Most integration steps in one run (10¹¹ steps take days at the kernels' speed).
MAX_STEPS = 1e11
RUN_KEYS = {"length", "step", "method", "interrupt", "record", "record_every", "kernel", "overload"}


def default_interrupt(length: float, step: float) -> float:
    """The data update interval when a tape or problem gives none: about a hundredth of the
    run, a round number (1, 2 or 5 × 10ⁿ s) that is a whole number of steps and divides the
    run — not the whole run, which would make every DAC constant and every check one interval.
    Without such a round number, the largest whole number of steps ≤ 1/100 of the run that
    divides it."""
    n_steps = max(1, int(round(length / step)))
    target = length / 100.0
    best = None
    for e in range(-9, 10):
        for m in (1.0, 2.0, 5.0):
            c = float(f"{m * 10.0 ** e:.12g}")
            if not step * (1 - 1e-9) <= c <= target * (1 + 1e-9):
                continue
            k, n = c / step, length / c
            if abs(k - round(k)) <= 1e-6 * k and abs(n - round(n)) <= 1e-6 * n:
                best = c if best is None else max(best, c)
    if best is not None:
        return best
    kmax = max(1, n_steps // 100)
    k = next(k for k in range(kmax, 0, -1) if n_steps % k == 0)
    return k * step


@dataclass
class DacTable:
    """One DAC's coefficient table: values (own units) at update points, and the MU scale."""

    id: str
    values: np.ndarray      # one value per data update point
    scale: float = 1.0
    source: str = ""


@dataclass
class RunSettings:
    length: float
    step: float
    method: str = "rk4"
    interrupt: float | None = None
    record: list[str] | None = None
    record_every: int = 1
    kernel: str = "auto"
    overload_threshold: float = 1.0
    overload_policy: str = "flag"

    @property
    def steps_per_interval(self) -> int:
        return int(round((self.interrupt or self.length) / self.step))

    @property
    def n_intervals(self) -> int:
        return int(round(self.length / (self.interrupt or self.length)))

    @property
    def total_steps(self) -> int:
        return self.n_intervals * self.steps_per_interval


@dataclass
class RunTape:
    """A loaded, validated run tape."""

    file: str
    name: str
    patch: Patch
    run: RunSettings
    time_scale: float = 1.0
    pots: dict[str, float] = field(default_factory=dict)
    ics: dict[str, float] = field(default_factory=dict)
    params: dict[str, dict[str, float]] = field(default_factory=dict)
    dacs: dict[str, DacTable] = field(default_factory=dict)
    output: Path | None = None
    pot_tolerance: float = DEFAULT_POT_TOLERANCE
    sections: dict[str, Any] = field(default_factory=dict)
    raw: Node | None = None

    @property
    def directory(self) -> Path:
        return Path(self.file).resolve().parent

    def update_points(self) -> np.ndarray:
        return np.arange(self.run.n_intervals) * (self.run.interrupt or self.run.length)

    def dac_arrays(self) -> tuple[list[str], np.ndarray, np.ndarray]:
        """(ids, table[n_intervals, n_dacs], scale[n_dacs]) for the kernel's schedule."""
        ids = list(self.dacs)
        table = np.zeros((self.run.n_intervals, len(ids)))
        for j, d in enumerate(ids):
            table[:, j] = self.dacs[d].values
        scale = np.array([self.dacs[d].scale for d in ids])
        return ids, table, scale


def load_tape(path: str | Path, overrides: list[str] | None = None) -> RunTape:
    """Read and check a run tape and its patchboard; ``overrides`` are ``--set`` what-ifs
    (:mod:`hybridsim.tape.overrides`) applied before the checks."""
    path = Path(path)
    data = load_yaml(path, "run tape")
    if overrides:
        from .overrides import apply_overrides
        apply_overrides(data, overrides)
    return tape_from_mapping(data, str(path))


#: Other files of the project a user may hand to a command that takes a run tape:
#: (a top-level key that only that kind has, what it is, the command that reads it).
OTHER_FILE_KINDS = (
    ("equations", "a problem file", "'hybridsim tape build {file}' builds its run tape"),
    ("components", "a patchboard", "'hybridsim patch {file}' lists it; a run tape names it as its "
                                   "'patchboard:'"),
)
SYNTH_KINDS = {"gain_synthesis": "gains", "output_feedback": "outfb", "phase_plane": "phaseplane",
               "phase_plane_axes": "phaseplane", "trim": "trim-history"}
#: The other design inputs (kind → the commands that read them).
OTHER_KINDS = {"operating_point": ("an operating point", "'hybridsim trim|linearize|modes {file}' read it"),
               "vehicle_data": ("vehicle data", "'hybridsim preprocess {file}' reads it")}


def _not_a_run_tape(data: Node, file: str) -> None:
    """One clear error when ``data`` is another kind of project file, saying which command
    reads it (instead of "unknown section 'states'").  A design input's ``kind:`` is asked
    first (a trim file has equations too, and is no problem file)."""
    if "runtape" in data:
        return
    kind = data.get("kind")
    if isinstance(kind, str) and kind in SYNTH_KINDS:
        tool = SYNTH_KINDS[kind]
        raise data.error("kind", f"this is an input of the design tools ({kind}), not a run tape",
                         f"a run tape ('hybridsim synth {tool} {file}' reads this one)")
    if isinstance(kind, str) and kind in OTHER_KINDS:
        what, fix = OTHER_KINDS[kind]
        raise data.error("kind", f"this is {what} ({kind}), not a run tape",
                         "a run tape (" + fix.format(file=file) + ")")
    for key, what, fix in OTHER_FILE_KINDS:
        if key in data:
            raise data.error(key, f"this is {what}, not a run tape",
                             "a run tape (" + fix.format(file=file) + ")")


def tape_from_mapping(data: Node, file: str) -> RunTape:
    file = str(file)
    base = Path(file).resolve().parent
    _not_a_run_tape(data, file)
    for key in data:
        if key not in TAPE_KEYS and key not in EXTRA_SECTIONS:
            raise data.error(key, f"unknown section '{key}' in the run tape",
                             "one of " + ", ".join(sorted(TAPE_KEYS | EXTRA_SECTIONS)))
    version = data.get("runtape", 1)
    if version != 1:
        raise data.error("runtape", f"run tape format {version!r} is not known", "runtape: 1")
    pb = data.need("patchboard", str, "the path of a patchboard file")
    pb_path = (base / pb) if not Path(pb).is_absolute() else Path(pb)
    if not pb_path.exists():
        raise data.error("patchboard", f"patchboard '{pb}' not found (looked in {pb_path.parent})",
                         "a path relative to the tape")
    patch = load_patchboard(pb_path)
    name = data.text("name") or patch.name
    time_scale = data.number("time_scale", 1.0, positive=True)
    run_node = data.need("run", dict, "a 'run:' section with length and step")
    run_node.unknown_keys(RUN_KEYS, "the 'run' section")
    run = _run_settings(run_node, patch, file)
    tape = RunTape(file=file, name=name, patch=patch, run=run, time_scale=time_scale, raw=data)
    tape.pots = _component_values(data, "pots", patch, ("pot",), file)
    for pid, k in tape.pots.items():
        if not 0.0 <= k <= 1.0:
            from ..errors import PotRangeError
            hint = (f"; above 1 is impossible: use input gain 10 where '{pid}' feeds and set "
                    f"{k / 10:.4f}") if k > 1 else ""
            raise PotRangeError(f"pot '{pid}' setting {k:g} is outside 0..1{hint}", file=file,
                                place=data["pots"].where(pid), expected="0 ≤ setting ≤ 1")
    tape.pot_tolerance = data.number("pot_tolerance", DEFAULT_POT_TOLERANCE, positive=True)
    if not tape.pot_tolerance < 1.0:
        raise data.error("pot_tolerance", f"pot_tolerance {tape.pot_tolerance:g}",
                         "a relative error between 0 and 1 (1e-3: a tenth of a percent)")
    tape.ics = _component_values(data, "ics", patch, ("integrator",), file)
    params = data.get_typed("params", dict, "a mapping of component id to {name: value}", {})
    for cid, vals in params.items():
        if cid not in patch.components:
            raise params.error(cid, f"unknown component '{cid}' in 'params'", "a patched component id")
        if not isinstance(vals, dict):
            raise params.error(cid, f"params of '{cid}' is {vals!r}", "a mapping {name: value}")
        comp = patch.components[cid]
        out = {}
        for pname, pv in vals.items():
            if pname not in comp.params:
                raise vals.error(pname, f"{comp.kind} '{cid}' has no parameter '{pname}'",
                                 ", ".join(comp.params) or "no parameters")
            out[pname] = vals.get_typed(pname, float, "a number")
        merged = {**comp.params, **out}
        for pname, pv in out.items():      # the patchboard's rules: a rate the machine has, …
            check_param(comp, pname, pv, file, vals.where(pname), merged)
        tape.params[cid] = out
    tape.dacs = _dac_tables(data, tape, base)
    if "output" in data:
        tape.output = base / data.need("output", str, "a directory path")
    if "problem" in data:     # the problem file a built tape came from (optimize rebuilds from it)
        data.get_typed("problem", str, "the path of the problem file")
    tape.sections = {k: data[k] for k in data if k in EXTRA_SECTIONS}
    return tape


def run_settings(node: Node, patch: Patch | None, file: str) -> RunSettings:
    """The ``run:`` section read and checked (a problem's, before its patch exists, with
    ``patch=None``: recorded ids must then be names, checked against the patch at build)."""
    return _run_settings(node, patch, file)


def _run_settings(node: Node, patch: Patch | None, file: str) -> RunSettings:
    length = node.number("length", positive=True)
    step = node.number("step", positive=True)
    method = node.get_typed("method", str, "euler, heun or rk4", "rk4")
    if method not in ("euler", "heun", "rk4"):
        raise node.error("method", f"unknown method '{method}'", "euler, heun or rk4")
    if not length / step <= MAX_STEPS:
        raise node.error("length", f"length {length:g} s is {length / step:.3g} steps of {step:g} s",
                         f"at most {MAX_STEPS:.0e} steps in a run")
    interrupt = node.number("interrupt", default_interrupt(length, step), positive=True)
    for what, value in (("interrupt", interrupt), ("length", length)):
        ratio = value / step
        if not ratio <= MAX_STEPS:
            raise node.error(what, f"{what} {value:g} s is {ratio:.3g} steps of {step:g} s",
                             f"at most {MAX_STEPS:.0e} steps in a run")
        if abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio) or round(ratio) < 1:
            raise node.error(what, f"{what} {value:g} s is not a whole number of steps of {step:g} s",
                             "a multiple of the step (interrupt points fall on step boundaries)")
    nint = length / interrupt
    if round(nint) < 1:     # 30 s in intervals of 3e7 s passed the whole-number test below
        raise node.error("interrupt", f"interrupt {interrupt:g} s is longer than the run ({length:g} s)",
                         "an update interval of at most the run's length")
    if abs(nint - round(nint)) > 1e-6 * max(1.0, nint):
        raise node.error("length", f"length {length:g} s is not a whole number of update intervals "
                         f"of {interrupt:g} s", "a multiple of 'interrupt'")
    record = node.get_typed("record", list, "a list of component ids", None)
    if record is not None:
        for i, rid in enumerate(record):
            if patch is None and isinstance(rid, str):
                continue
            if patch is None or rid not in patch.components:
                raise InputError(f"cannot record unknown component '{rid}'", file=file,
                                 place=f"line {record.line_of(i)}", expected="a patched component id")
    every = node.integer("record_every", 1, minimum=1, maximum=10**12)
    kernel = node.get_typed("kernel", str, "auto, straight, table or fast", "auto")
    if kernel not in ("auto", "straight", "table", "fast"):
        raise node.error("kernel", f"unknown kernel '{kernel}'", "auto, straight, table or fast")
    ovl = node.get_typed("overload", dict, "{threshold: MU, policy: flag|hold|stop}", None)
    threshold, policy = 1.0, "flag"
    if ovl is not None:
        ovl.unknown_keys({"threshold", "policy"}, "'overload'")
        threshold = ovl.number("threshold", 1.0, positive=True)
        policy = ovl.get_typed("policy", str, "flag, hold or stop", "flag")
        if policy not in ("flag", "hold", "stop"):
            raise ovl.error("policy", f"unknown overload policy '{policy}'", "flag, hold or stop")
    settings = RunSettings(length=length, step=step, method=method, interrupt=interrupt,
                           record=list(record) if record else None, record_every=every, kernel=kernel,
                           overload_threshold=threshold, overload_policy=policy)
    n_signals = len(record) if record else max(1, len(patch.integrators) if patch is not None else 1)
    check_recorder_memory(settings.total_steps // every + 2, n_signals, file,
                          node.where("record_every" if "record_every" in node else "length"))
    return settings


def _component_values(data: Node, key: str, patch: Patch, kinds: tuple[str, ...],
                      file: str) -> dict[str, float]:
    node = data.get_typed(key, dict, "a mapping of component id to a number", {})
    out = {}
    for cid in node:
        c = patch.components.get(cid)
        if c is None or c.kind not in kinds:
            have = ", ".join(x.id for x in patch.of_kind(*kinds)) or "none"
            raise node.error(cid, f"'{cid}' in '{key}' is not a {'/'.join(kinds)} of the patch",
                             f"one of: {have}")
        out[cid] = node.get_typed(cid, float, "a number")
    return out


def _dac_tables(data: Node, tape: RunTape, base: Path) -> dict[str, DacTable]:
    node = data.get_typed("dacs", dict, "a mapping of DAC id to a table", {})
    points = tape.update_points()
    out: dict[str, DacTable] = {}
    csv_cache: dict = {}
    for did, spec in node.items():
        c = tape.patch.components.get(did)
        if c is None or c.kind != "dac":
            have = ", ".join(x.id for x in tape.patch.of_kind("dac")) or "none"
            raise node.error(did, f"'{did}' in 'dacs' is not a DAC of the patch", f"one of: {have}")
        if not isinstance(spec, dict):
            raise node.error(did, f"table of '{did}' is {spec!r}",
                             "{time: [...], values: [...]} or {csv: FILE, column: NAME}")
        spec.unknown_keys({"time", "values", "csv", "column", "scale", "time_column"}, f"DAC '{did}'")
        scale = spec.get_typed("scale", float, "a number", 1.0)
        t, y, source, wfile, wplace = table_from_spec(did, spec, base, tape.file, csv_cache)
        out[did] = DacTable(did, resample(t, y, points, did, wfile, wplace), scale, source)
    return out
