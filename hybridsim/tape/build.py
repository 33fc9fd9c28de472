"""``tape build``: problem → scaling → pot settings → static-check values → check
case → run tape (seed Fig. 5.3-1).

The tape written is an ordinary run tape (see :mod:`hybridsim.tape.runtape`)
with these extra sections, read by :mod:`hybridsim.checks`:

``problem``        the problem file it was built from (relative to the tape)
``scaling``        maxima (and where they came from), every signal's expression and
                   scale, integrator rates, the scaled equations
``pot_listing``    every pot and DAC: expression, value, setting, flag, advice
``static_check``   check ICs (MU), DAC values, tolerance, and for every amplifier the
                   expected output and (integrators) derivative from the equations
``dynamic_check``  length, tolerance (% of full scale), variables, and the digital
                   reference (a CSV next to the tape, in MU at the record times); with a
                   ``time_tolerance`` > 0, the reference's switch times of every relay and
                   comparator (``switchings``)
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..errors import InputError, ScalingError
from ..yamlio import read_number
from ..report.files import write_if_changed, write_table_csv
from .problem import Problem, load_problem
from .runtape import default_interrupt
from .scaling import Scaling, scale_problem, scaled_equations


@dataclass
class BuildResult:
    problem: Problem
    scaling: Scaling
    tape_path: Path
    files: list[Path]
    tape: dict
    autopatch: Any = None          # the generated patch (patch: auto), else None
    changed: list[Path] = field(default_factory=list)   # the files (re)written: the others held these bytes


def _f(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): _f(v) for k, v in x.items()}
    if isinstance(x, (list, tuple, np.ndarray)):
        return [_f(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(f"{float(x):.12g}")
    if isinstance(x, np.integer):
        return int(x)
    return x


def _rel(path: Path, start: Path) -> str:
    return os.path.relpath(Path(path).resolve(), start.resolve())


def default_tape_path(problem: Problem) -> Path:
    if problem.tape is not None:
        return problem.tape
    stem = Path(problem.file).stem
    return Path(problem.file).resolve().parent / f"{stem}_tape.yaml"


def default_patch_path(problem: Problem, tape_path: Path) -> Path:
    """Where a generated patch goes: the problem's ``patchboard:`` (with ``patch: auto``),
    else beside the tape as ``<tape-stem>_patch.yaml``."""
    if problem.patchboard is not None:
        return problem.patchboard
    return tape_path.with_name(tape_path.stem + "_patch.yaml")


def build_tape(problem_path: str | Path, out: str | Path | None = None, *,
               time_scale: float | None = None, allow_faults: bool = False,
               patch: str | None = None, sets: list[str] | None = None) -> BuildResult:
    """Build the run tape of a problem.  Raises :class:`ScalingError` (listing attached as
    ``.scaling``) when the wiring cannot realise the equations or a pot is impossible.

    ``patch="auto"``: generate the annotated patch from the equations first (as the
    problem's own ``patch: auto`` does) and write it (see :func:`default_patch_path`);
    ``"manual"``: the problem's patchboard; any other text: the path of an annotated
    patchboard to use (a hand patch of a problem that is otherwise auto-patched).
    ``sets``: ``NAME=VALUE`` overrides of the problem's constants."""
    given = None
    if patch not in (None, "auto", "manual"):
        given = Path(patch)
        if not given.is_file():
            raise InputError(f"patchboard '{patch}' not found", file="the command line", place=f"--patch {patch}",
                             expected="auto, manual or the path of an annotated patchboard")
    problem = load_problem(problem_path, "auto" if given is not None else patch, sets)
    if given is not None:
        problem.patch_mode, problem.patchboard = "manual", given.resolve()
    if time_scale is not None:
        if not time_scale > 0:
            raise InputError(f"time scale {time_scale!r}", expected="a positive number")
        problem.time_scale = float(time_scale)
    return build_problem_tape(problem, out, allow_faults=allow_faults)


def build_problem_tape(problem: Problem, out: str | Path | None = None, *, patch=None,
                       allow_faults: bool = False, edit=None,
                       header: str = "# Run tape written by 'hybridsim tape build' — rebuild it from the "
                                     "problem file.\n") -> BuildResult:
    """Build the run tape of a loaded problem (``patch``: an annotated patch to use instead of
    loading the problem's; ``edit(tape_dict)``: last changes before the tape is written).
    A problem with ``patch: auto`` (and no ``patch`` given) has its patch generated first."""
    reference = None
    auto = None
    patch_written = False
    if patch is None and problem.patch_mode == "auto":
        from .autopatch import generate_patch, write_patch
        auto = generate_patch(problem)
        reference = auto.reference
        pb_path = default_patch_path(problem, Path(out) if out else default_tape_path(problem))
        patch_written = write_patch(pb_path, auto.text)
        problem.patchboard = pb_path
    sc = scale_problem(problem, patch, reference=reference)
    if sc.faults and not allow_faults:
        err = ScalingError(f"{len(sc.faults)} scaling fault(s): " + "; ".join(sc.faults),
                           file=str(problem.patchboard), expected="a patch that realises the equations")
        err.scaling = sc
        raise err
    tape_path = Path(out) if out else default_tape_path(problem)
    tape_dir = tape_path.resolve().parent
    run = dict(problem.run)
    length = float(run["length"])
    step = float(run["step"])
    interrupt = float(run.get("interrupt") or default_interrupt(length, step))
    every = int(run.get("record_every", 1))
    patch = sc.patch
    ids_record = [c.id for c in patch.integrators]
    run.setdefault("record", ids_record)
    run.setdefault("interrupt", interrupt)
    files: list[Path] = []
    changed: list[Path] = []
    # DAC tables at every update point
    dacs = {}
    dac_settings = [s for s in sc.settings.values() if s.kind == "dac"]
    pts = sc.update_points
    if dac_settings:
        if len(pts) > 400:
            tfile = tape_path.with_name(tape_path.stem + "_tables.csv")
            if write_table_csv(tfile, ["t"] + [s.id for s in dac_settings],
                               [pts] + [s.table for s in dac_settings]):
                changed.append(tfile)
            files.append(tfile)
            for s in dac_settings:
                dacs[s.id] = {"csv": tfile.name, "column": s.id, "scale": s.dac_scale}
        else:
            for s in dac_settings:
                dacs[s.id] = {"time": pts, "values": s.table, "scale": s.dac_scale}
    # static check at the chosen ICs
    stc = problem.static_check
    choice = stc.get("ics", "test")
    if choice == "test":
        states = sc.test_states()
    elif choice == "problem":
        states = {s: st.ic for s, st in problem.states.items()}
    elif isinstance(choice, dict):
        states = {s: st.ic for s, st in problem.states.items()}
        for k, v in choice.items():
            if k not in problem.states:
                raise stc["ics"].error(k, f"'{k}' in static_check ics is not a state",
                                       "one of " + ", ".join(problem.states))
            states[k] = read_number(choice, k, file=problem.file, what="static-check IC")
    else:
        raise stc.error("ics", f"static_check ics {choice!r}", "test, problem, or {state: value}")
    env0 = problem.env(0.0, states)
    check_ics = {c.id: float(sc.signals[c.id].expr(env0)) / sc.signals[c.id].scale
                 for c in patch.integrators}
    expected = sc.expected(states)
    dac0 = {s.id: float(s.table[0] * s.dac_scale) for s in dac_settings}
    # dynamic check: the digital reference at the record times
    dyn = problem.dynamic_check
    dlen = check_length(dyn, length, step * every, problem.file)
    given = dyn.get_typed("variables", list, "a list of amplifier ids", None)
    variables = list(ids_record if given is None else given)
    for v in variables:
        if not isinstance(v, str) or v not in sc.signals or sc.signals[v].expr is None:
            raise InputError(f"dynamic check variable {v!r} is not a represented amplifier of the patch",
                             file=problem.file, place=dyn.where("variables") if given is not None else None,
                             expected="an integrator or amplifier id")
    mode = dyn.get("coefficients", "continuous")
    if mode not in ("continuous", "stairstep"):
        raise dyn.error("coefficients", f"coefficients {mode!r}", "continuous or stairstep")
    from .digital_sim import simulate
    if mode == "stairstep" or dlen > sc.reference.length + 1e-12:
        ref = simulate(problem, dlen, hold=interrupt if mode == "stairstep" else None)
    else:
        ref = sc.reference
    nrec = int(round(dlen / (step * every)))
    tref = np.arange(nrec + 1) * step * every
    envr = ref.env_at(stairstep_sample_times(tref, interrupt, length) if mode == "stairstep" else tref)
    ref_cols = [np.broadcast_to(np.asarray(sc.signals[v].expr(envr), dtype=float), tref.shape)
                / sc.signals[v].scale for v in variables]
    from .problem import time_tolerance
    tau = time_tolerance(dyn, dlen, problem.file)
    switchings = reference_switchings(ref, patch, sc, dlen, step) if tau > 0 else None
    rfile = tape_path.with_name(tape_path.stem + "_check.csv")
    if write_table_csv(rfile, ["t"] + variables, [tref] + ref_cols):
        changed.append(rfile)
    files.append(rfile)
    listing = listing_of(sc)
    tape: dict[str, Any] = {
        "runtape": 1,
        "name": problem.name,
        "description": f"built by 'hybridsim tape build' from {Path(problem.file).name}"
                       + (f": {problem.description.strip()}" if problem.description else ""),
        "patchboard": _rel(problem.patchboard, tape_dir),
        "time_scale": problem.time_scale,
        "pots": {s.id: round(s.setting, 10) for s in sc.settings.values() if s.kind == "pot"},
        "ics": sc.ics,
        "params": {cid: {"rate": r} for cid, r in sc.rates.items()},
        "dacs": dacs,
        "run": run,
    }
    if problem.output:
        tape["output"] = _rel(Path(problem.file).resolve().parent / problem.output, tape_dir)
    tape["problem"] = _rel(Path(problem.file), tape_dir)
    tape["scaling"] = {
        "margin": float(problem.scaling.get("margin", 1.2)),
        "maxima": {s: {"max": sc.maxima[s], "from": sc.maxima_from[s],
                       "unit": problem.states[s].unit} for s in problem.states},
        "signals": {sid: {"represents": sig.expr.text, "scale": sig.scale, "from": sig.scale_from}
                    for sid, sig in sc.signals.items() if sig.expr is not None},
        "rates": sc.rates,
        "equations": scaled_equations(sc),
        "warnings": sc.warnings,
        "notes": sc.notes,
    }
    if auto is not None:
        tape["autopatch"] = {"patchboard": _rel(problem.patchboard, tape_dir), **auto.summary()}
    tape["pot_tolerance"] = sc.pot_tolerance
    tape["pot_listing"] = listing
    tape["static_check"] = {"tolerance": read_number(stc, "tolerance", 1e-3, file=problem.file,
                                                     positive=True), "ics": check_ics,
                            "states": states, "dacs": dac0, "expected": expected}
    tape["dynamic_check"] = {"length": dlen, "tolerance": read_number(dyn, "tolerance", 0.1, file=problem.file,
                                                                      positive=True),
                             "variables": variables, "reference": rfile.name, "coefficients": mode,
                             "digital_simulation": dict(problem.reference)}
    if "time_tolerance" in dyn:
        tape["dynamic_check"]["time_tolerance"] = tau
    if switchings is not None:
        tape["dynamic_check"]["switchings"] = switchings
    for key in ("pace", "optimize"):     # passed on to the parts that read them
        if problem.raw is not None and key in problem.raw:
            tape[key] = _relocated(_plain(problem.raw[key]), Path(problem.file).resolve().parent, tape_dir)
    if edit is not None:
        edit(tape)
    text = header + yaml.safe_dump(_f(tape), sort_keys=False, allow_unicode=True, width=100)
    if write_if_changed(tape_path, text):
        changed.insert(0, tape_path)
    files.insert(0, tape_path)
    if auto is not None:
        files.append(Path(problem.patchboard))
        if patch_written:
            changed.append(Path(problem.patchboard))
    return BuildResult(problem, sc, tape_path, files, tape, auto, changed)


#: Elements whose switching the dynamic check compares in time (``time_tolerance`` > 0).
SWITCHING_KINDS = ("relay", "comparator")


def reference_switchings(ref, patch, sc: Scaling, dlen: float, step: float) -> dict[str, list[float]]:
    """The switch times, in the digital simulation, of every relay and comparator of the patch
    that represents an expression of the problem, over the check, on the machine's step grid
    (both sides of the comparison quantised alike): what the dynamic check matches the
    machine's switchings against."""
    out: dict[str, list[float]] = {}
    for c in patch.of_kind(*SWITCHING_KINDS):
        sig = sc.signals.get(c.id)
        if sig is not None and sig.expr is not None:
            out[c.id] = [round(float(x), 9) for x in ref.switch_times(sig.expr, step, dlen)]
    return out


def stairstep_sample_times(tref: np.ndarray, interrupt: float, run_length: float) -> np.ndarray:
    """The times to evaluate a stairstep reference at: the hybrid records the sample at the end
    of the run with the last interval's DAC values still held (no transfer follows), so there
    the reference reads its coefficients a hair before the end."""
    t = np.array(tref, dtype=float)
    if len(t) and abs(t[-1] - run_length) <= 1e-9 * max(1.0, run_length):
        t[-1] -= 1e-7 * interrupt
    return t


def _plain(node: Any) -> Any:
    if isinstance(node, dict):
        return {str(k): _plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [_plain(v) for v in node]
    return node


def _relocated(node: Any, src: Path, dst: Path) -> Any:
    """Every ``csv:`` path in a copied section, made relative to the tape instead of the problem."""
    if isinstance(node, dict):
        return {k: (_rel(src / v, dst) if k == "csv" and isinstance(v, str) else _relocated(v, src, dst))
                for k, v in node.items()}
    if isinstance(node, list):
        return [_relocated(v, src, dst) for v in node]
    return node


def check_length(dyn, length: float, sample: float, file: str) -> float:
    """The dynamic check's ``length``, honoured exactly: the check compares every recorded
    sample up to it (the hybrid run goes on to the next interrupt, unused).  A length that
    is not a whole number of record samples, or beyond the run, is refused with the reason."""
    if "length" not in dyn:
        return length
    dlen = dyn.number("length", positive=True)
    if dlen > length * (1 + 1e-12):
        raise dyn.error("length", f"dynamic check length {dlen:g} s is longer than the run ({length:g} s): "
                        f"the DAC tables and the hybrid run cover only the run",
                        f"at most run.length = {length:g} s")
    n = dlen / sample
    if abs(n - round(n)) > 1e-6 * max(1.0, n):
        raise dyn.error("length", f"dynamic check length {dlen:g} s is not a whole number of record samples "
                        f"({sample:g} s = step × record_every): the check could not end on a sample",
                        f"a multiple of {sample:g} s")
    return float(round(n) * sample)


def listing_of(sc: Scaling) -> list[dict]:
    """The scaling program's pot listing: a pot's ``setting`` is the value asked for, and
    ``dialled``/``error`` what the servo reaches; a DAC's ``setting`` is its peak in MU and
    ``lsb``/``error`` its least significant bit in MU and against that peak."""
    rows = []
    for s in sc.settings.values():
        row = {"id": s.id, "kind": s.kind, "feeds": s.target, "expression": s.expression, "value": s.value,
               "setting": s.setting, "gain": s.gain, "flag": s.flag, "advice": s.advice}
        if s.kind == "pot":
            row.update(requested=s.setting, dialled=s.dialled, error=s.error, resolution=s.resolution)
        else:
            # a DAC flagged beyond 'ok'/'low' (e.g. one whose table is all zero) has no LSB figure
            row.update(lsb=s.resolution or None, error=s.error if s.resolution else None,
                       lsb_units=s.resolution / abs(s.dac_scale) if s.dac_scale and s.resolution else None)
        rows.append(row)
    return rows
