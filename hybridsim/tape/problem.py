"""A problem in engineering units: the start of the pipeline (seed Fig. 5.1-1).

A problem file (YAML)::

    problem: 1
    name: damped oscillator
    patchboard: ../../patchboards/damped.yaml   # the annotated patch (relative to this file)
    states:                                     # state variables: unit, IC, expected max (optional)
      x: {unit: m, ic: 1.0, max: 1.0}
      v: {unit: m/s, ic: 0.0}                   # no max: estimated by the digital simulation
    constants: {k: 4.0, c: 0.4, m: 1.0}         # numbers or expressions in earlier constants
    coefficients:                               # time-varying coefficients over problem time
      q: {time: [0, 5, 10], values: [1, 2, 1]}  # inline table (straight lines between rows)
      r: {csv: r.csv, column: r, time_column: t}
      w: "1 + 0.5*sin(2*t)"                     # or an expression over t and constants
    inputs: {u: "0.2*sin(3*t)"}                 # forcing functions and disturbances (over t)
    define: {f: "k*x + c*v"}                    # intermediate variables, in order (see below)
    functions: {f: {x: [-1, 0, 1], y: [1, 0, 1]}}   # lookup tables for table(f, x)
    equations: {x: "v", v: "-(k/m)*x - (c/m)*v + u"}  # dX/dt for every state
    time_scale: 100                             # β: problem seconds per machine second
    run: {length: 10, step: 0.001, interrupt: 0.01, method: rk4, record_every: 10}
    scaling: {margin: 1.2, low_setting: 0.05, pot_tolerance: 1.0e-3}   # poorly scaled below; rounding flagged above
    static_check: {ics: test, tolerance: 0.001}
    dynamic_check: {length: 10, tolerance: 0.1}  # % of full scale
    reference: {method: DOP853, rtol: 1.0e-10, atol: 1.0e-12}   # the digital simulation (scipy)
    optimize: {...}                             # copied to the tape as it is (hybridsim.optimize.spec)
    output: ../../out/damped
    tape: ../damped_tape.yaml                   # where 'tape build' writes the run tape
    pace: {mode: paced, time_scale: 1000}       # copied into the tape (hybridsim.digital.pacing)
    optimize: {...}                             # copied into the tape (hybridsim.optimize.spec);
                                                # its 'csv:' paths relative to this file

Every name in every expression must be known (``t``, ``pi``, states, constants,
coefficients, inputs, defines); each fault is one error naming file, line and expression.

``define:`` names intermediate variables, each an expression over ``t``, the states,
constants, coefficients, inputs and *earlier* defines (a define that names itself or a
later one is an implicit algebraic equation, an error).  Defines may be used in the
equations, in a patch's ``represents`` and in one another; the digital simulation
evaluates them once per right-hand side (their discontinuities are event sites like
the equations'), and automatic patching makes each one a shared signal.  A define
written ``{expr: EXPR, max: X}`` is a named signal with a given full scale: automatic
patching gives it a summer of its own, named after it, at scale X (a signal the
performance index, a plot or a person reads by name).

``patch: auto`` (or ``hybridsim tape build --patch auto``) generates the annotated
patchboard from the equations (:mod:`hybridsim.tape.autopatch`); ``patchboard:`` is then
where it is written (default: beside the tape, ``<tape-stem>_patch.yaml``), and the
sections ``autopatch:`` (generator options) and ``machine:`` (the console's complement)
apply.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError, TableError
from ..yamlio import Node, load_yaml, read_number
from .expressions import Context, Expr, parse
from .tables import check_table, float_list, table_from_spec

PROBLEM_KEYS = {"problem", "name", "description", "patchboard", "states", "constants", "coefficients",
                "inputs", "functions", "equations", "time_scale", "run", "scaling", "static_check",
                "dynamic_check", "output", "tape", "digital", "reference", "patch", "define", "autopatch",
                "machine", "pace", "optimize", "extends"}
BUILTINS = {"pi": math.pi}
#: scipy ``solve_ivp`` methods the digital simulation may use (``reference: {method}``).
REFERENCE_METHODS = ("DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA")
#: Defaults of ``reference:``; ``atol`` is relative to each state's scale (max(1, |IC|, max)).
REFERENCE_DEFAULTS = {"method": "DOP853", "rtol": 1e-10, "atol": 1e-12}


@dataclass
class State:
    name: str
    unit: str = ""
    ic: float = 0.0
    max: float | None = None
    line: int = 0


@dataclass
class TimeTable:
    """A coefficient tabulated over problem time (straight lines between rows)."""

    name: str
    t: np.ndarray
    y: np.ndarray
    source: str

    def __post_init__(self) -> None:
        self._tl = [float(v) for v in self.t]
        self._yl = [float(v) for v in self.y]

    def __call__(self, t):
        if isinstance(t, float):   # one instant (the digital simulation): no array machinery
            tl, yl = self._tl, self._yl
            if t <= tl[0]:
                return yl[0]
            if t >= tl[-1]:
                return yl[-1]
            i = bisect.bisect_right(tl, t)
            t0, t1 = tl[i - 1], tl[i]
            return yl[i - 1] + (yl[i] - yl[i - 1]) * ((t - t0) / (t1 - t0))
        return np.interp(t, self.t, self.y)


@dataclass
class Problem:
    file: str
    name: str
    patchboard: Path | None
    states: dict[str, State]
    constants: dict[str, float]
    coefficients: dict[str, TimeTable | Expr]
    inputs: dict[str, Expr]
    functions: dict[str, tuple[list[float], list[float]]]
    equations: dict[str, Expr]
    time_scale: float
    run: dict[str, Any]
    scaling: dict[str, Any] = field(default_factory=dict)
    static_check: dict[str, Any] = field(default_factory=dict)
    dynamic_check: dict[str, Any] = field(default_factory=dict)
    output: str | None = None
    tape: Path | None = None
    description: str = ""
    raw: Node | None = None
    reference: dict[str, Any] = field(default_factory=lambda: dict(REFERENCE_DEFAULTS))
    defines: dict[str, Expr] = field(default_factory=dict)
    define_max: dict[str, float] = field(default_factory=dict)   # defines given a full scale
    patch_mode: str = "manual"        # manual | auto
    autopatch: dict[str, Any] = field(default_factory=dict)
    machine: dict[str, Any] = field(default_factory=dict)

    @property
    def directory(self) -> Path:
        return Path(self.file).resolve().parent

    @property
    def state_names(self) -> list[str]:
        return list(self.states)

    def known_names(self) -> set[str]:
        return ({"t"} | set(BUILTINS) | set(self.states) | set(self.constants) | set(self.coefficients)
                | set(self.inputs) | set(self.defines))

    def state_free_defines(self) -> list[str]:
        """Defines that depend on time only (no state, directly or through another define)."""
        free: list[str] = []
        for name, e in self.defines.items():
            if not (e.names & set(self.states)) and all(n in free for n in e.names & set(self.defines)):
                free.append(name)
        return free

    def time_env(self, t, hold: float | None = None, ctx: Context | None = None) -> dict:
        """Constants, coefficients, inputs (and time-only defines) at time ``t``
        (``hold``: stairstep interval)."""
        th = t if hold is None else np.floor(np.asarray(t) / hold + 1e-9) * hold
        env: dict = {"pi": math.pi, "t": t, **self.constants}
        for name, c in self.coefficients.items():
            env[name] = c(th) if isinstance(c, TimeTable) else c({**env, "t": th})
        tenv = {**env, "t": th}
        for name, e in self.inputs.items():
            env[name] = e(tenv)
            tenv[name] = env[name]
        for name in self.state_free_defines():
            env[name] = self.defines[name](env, ctx)
        return env

    def env(self, t, y: dict, hold: float | None = None, ctx: Context | None = None,
            override: dict | None = None) -> dict:
        """Everything an equation may name at ``t`` and states ``y``; defines are evaluated
        in order (with ``ctx`` for their discontinuities, as the digital simulation needs).
        ``override`` replaces some coefficients (before the defines over the states)."""
        env = self.time_env(t, hold, ctx)
        env.update(override or {})
        env.update(y)
        for name, e in self.defines.items():
            if name not in env:
                env[name] = e(env, ctx)
        return env

    def rhs(self, env: dict, ctx: Context | None = None) -> dict[str, Any]:
        return {s: self.equations[s](env, ctx) for s in self.states}


def load_problem(path: str | Path, patch: str | None = None, sets: list[str] | None = None) -> Problem:
    """Read a problem file; ``patch="auto"`` asks for automatic patching whatever the file says;
    ``sets``: ``NAME=VALUE`` overrides of its constants (``tape build --set``)."""
    path = Path(path)
    data = extended_problem(load_yaml(path, "problem file"), path)
    if sets:
        from .overrides import apply_constant_sets
        apply_constant_sets(data, sets)
    return problem_from_mapping(data, str(path), patch)


#: sections of an extended problem merged entry by entry (the others are replaced whole)
MERGED_SECTIONS = ("states", "constants", "coefficients", "inputs", "functions", "define", "equations")


def extended_problem(data: Node, path: Path, _seen: tuple[Path, ...] = ()) -> Node:
    """A problem file with ``extends: BASE`` is BASE with the file's sections on top: a
    variant of a study (another command, another schedule) without a copy of its equations.

    The mapping sections of :data:`MERGED_SECTIONS` are merged entry by entry (the variant's
    entries replace or add to the base's); every other key of the variant replaces the
    base's whole.  BASE lies in the same directory (relative paths mean the same in both);
    an entry taken from it is named in errors by its line in BASE."""
    if "extends" not in data:
        return data
    rel = data.need("extends", str, "the file name of the problem this one extends")
    base_path = (path.parent / rel)
    if Path(rel).name != rel or not base_path.is_file():
        raise data.error("extends", f"'{rel}' is not a problem file beside {path.name}",
                         "the file name of a problem in the same directory")
    me = path.resolve()
    if base_path.resolve() in _seen + (me,):
        raise data.error("extends", f"'{rel}' extends {path.name} again (a cycle)",
                         "a chain of problem files without cycles")
    base = extended_problem(load_yaml(base_path, "problem file"), base_path, _seen + (me,))
    out = Node()
    out.file, out.line = data.file, data.line
    out.key_lines = {}
    out.inherited = {}

    def named(node: Node) -> Node:
        """A base section whose entries say, in errors, that they are the base's."""
        copy = Node()
        copy.file, copy.line, copy.key_lines = node.file, node.line, dict(node.key_lines)
        copy.inherited = {k: (node.where(k) if "extended" in node.where(k) else
                              f"{node.where(k)} of {base_path.name} (extended)") for k in node}
        copy.update(node)
        return copy

    for key in base:
        if key != "extends":
            out[key] = named(base[key]) if isinstance(base[key], Node) else base[key]
            out.key_lines[key] = base.line_of(key)
            out.inherited[key] = f"line {base.line_of(key)} of {base_path.name} (extended)"
    for key in data:
        if key == "extends":
            continue
        old, new = out.get(key), data[key]
        if key in MERGED_SECTIONS and isinstance(old, Node) and isinstance(new, Node):
            merged = Node()
            merged.file, merged.line = new.file, new.line
            merged.key_lines, merged.inherited = {}, {}
            for k, v in old.items():      # (old is a named() copy: its places say where)
                merged[k] = v
                merged.key_lines[k] = old.line_of(k)
                merged.inherited[k] = old.where(k)
            for k, v in new.items():
                merged[k] = v
                merged.key_lines[k] = new.line_of(k)
                merged.inherited.pop(k, None)
            new = merged
        out[key] = new
        out.key_lines[key] = data.line_of(key)
        out.inherited.pop(key, None)
    return out


def problem_from_mapping(data: Node, file: str, patch: str | None = None) -> Problem:
    data = extended_problem(data, Path(file))
    base = Path(file).resolve().parent
    data.unknown_keys(PROBLEM_KEYS, "a problem file")
    if data.get("problem", 1) != 1:
        raise data.error("problem", f"problem format {data.get('problem')!r} is not known", "problem: 1")
    name = data.text("name") or Path(file).stem
    file_mode = data.get_typed("patch", str, "auto or manual", "manual")
    if file_mode not in ("auto", "manual"):
        raise data.error("patch", f"patch {file_mode!r}", "auto (generate the patchboard) or manual")
    mode = patch or file_mode
    if mode == "auto":
        # the generated patch goes where the file says only when the file asks for it, so that
        # '--patch auto' on a hand-patched problem never overwrites the hand patch
        pb = data.get_typed("patchboard", str, "the path to write the generated patchboard to", None) \
            if file_mode == "auto" else None
        pb_path = None if pb is None else (Path(pb) if Path(pb).is_absolute() else base / pb)
    else:
        pb = data.need("patchboard", str, "the path of the annotated patchboard (or patch: auto)")
        pb_path = Path(pb) if Path(pb).is_absolute() else base / pb
        if not pb_path.exists():
            raise data.error("patchboard", f"patchboard '{pb}' not found (looked in {pb_path.parent})",
                             "a path relative to the problem file")
    # states
    snode = data.need("states", dict, "a mapping of state name to {unit, ic, max}")
    if not snode:
        raise data.error("states", "the problem has no states", "at least one state variable")
    states: dict[str, State] = {}
    for sname, spec in snode.items():
        _check_name(sname, snode, "state")
        if spec is None:
            spec = Node()
            spec.file, spec.line, spec.key_lines = file, snode.line_of(sname), {}
        if not isinstance(spec, dict):
            raise snode.error(sname, f"state '{sname}' is {spec!r}", "{unit: U, ic: number, max: number}")
        spec.unknown_keys({"unit", "ic", "max", "label"}, f"state '{sname}'")
        mx = spec.get_typed("max", float, "a positive number", None)
        if mx is not None and not mx > 0:
            raise spec.error("max", f"max of '{sname}' is {mx:g}", "a positive number")
        spec.text("label")      # a description: a string, checked though not used
        states[sname] = State(sname, spec.text("unit"), spec.get_typed("ic", float, "a number", 0.0),
                              mx, snode.line_of(sname))
    taken = set(states) | {"t"} | set(BUILTINS)
    # constants
    constants: dict[str, float] = {}
    cnode = data.get_typed("constants", dict, "a mapping of name to number or expression", Node())
    for cname, v in cnode.items():
        _check_name(cname, cnode, "constant", taken)
        e = parse(v, known=set(constants) | set(BUILTINS), file=file, place=cnode.where(cname),
                  what=f"constant '{cname}'")
        constants[cname] = float(e({**BUILTINS, **constants}))
        taken.add(cname)
    # function tables
    functions: dict[str, tuple[list[float], list[float]]] = {}
    fnode = data.get_typed("functions", dict, "a mapping of name to {x: [...], y: [...]}", Node())
    for fname, spec in fnode.items():
        _check_name(fname, fnode, "function table")
        if not isinstance(spec, dict) or "x" not in spec or "y" not in spec:
            raise fnode.error(fname, f"function table '{fname}' needs x and y lists", "{x: [...], y: [...]}",
                              TableError)
        xs, ys = float_list(spec, "x"), float_list(spec, "y")
        if len(xs) != len(ys) or len(xs) < 2:
            raise spec.error("y", f"function table '{fname}' has {len(xs)} x and {len(ys)} y values",
                             "as many y as x values, at least two", TableError)
        if any(b <= a for a, b in zip(xs, xs[1:])):
            raise spec.error("x", f"function table '{fname}' x values are not increasing",
                             "strictly increasing x", TableError)
        functions[fname] = (xs, ys)
    # run settings (needed to check table coverage)
    run = data.need("run", dict, "a 'run:' section with length and step")
    run.unknown_keys({"length", "step", "method", "interrupt", "record", "record_every", "kernel",
                      "overload"}, "the 'run' section")
    from .runtape import run_settings     # the tape's own reader: the built tape must read back
    length = run_settings(run, None, file).length
    time_scale = data.number("time_scale", 1.0, positive=True)
    # coefficients over time
    coefficients: dict[str, TimeTable | Expr] = {}
    knode = data.get_typed("coefficients", dict, "a mapping of name to a table or expression", Node())
    csv_cache: dict[Path, dict[str, np.ndarray]] = {}
    for kname, spec in knode.items():
        _check_name(kname, knode, "coefficient", taken)
        if isinstance(spec, dict):
            coefficients[kname] = _time_table(kname, spec, base, file, length, csv_cache)
        else:
            coefficients[kname] = parse(spec, known=set(constants) | set(coefficients) | {"t"} | set(BUILTINS),
                                        tables=functions, file=file, place=knode.where(kname),
                                        what=f"coefficient '{kname}'")
        taken.add(kname)
    inputs: dict[str, Expr] = {}
    inode = data.get_typed("inputs", dict, "a mapping of name to an expression over t", Node())
    for iname, spec in inode.items():
        _check_name(iname, inode, "input", taken)
        inputs[iname] = parse(spec, known=set(constants) | set(coefficients) | set(inputs) | {"t"}
                              | set(BUILTINS), tables=functions, file=file, place=inode.where(iname),
                              what=f"input '{iname}'")
        taken.add(iname)
    defines, define_max = _defines(data, file, taken, functions)
    taken |= set(defines)
    enode = data.need("equations", dict, "a mapping of state name to its derivative")
    known = taken
    equations: dict[str, Expr] = {}
    for sname, text in enode.items():
        if sname not in states:
            raise enode.error(sname, f"equation for '{sname}', which is not a state",
                              "one of " + ", ".join(states))
        equations[sname] = parse(text, known=known, tables=functions, file=file, place=enode.where(sname),
                                 what=f"equation d{sname}/dt")
    missing = [s for s in states if s not in equations]
    if missing:
        raise enode.error(None, f"no equation for state '{missing[0]}'", f"{missing[0]}: its derivative")
    sections = {}
    for key in ("scaling", "static_check", "dynamic_check"):
        sections[key] = data.get_typed(key, dict, "a mapping", Node()) or Node()
    tape = data.get_typed("tape", str, "a path", None)
    reference = _reference_settings(data)
    prob = Problem(file=str(file), name=name, patchboard=pb_path, states=states, constants=constants,
                   coefficients=coefficients, inputs=inputs, functions=functions, equations=equations,
                   time_scale=time_scale, run=dict(run), output=data.get_typed("output", str, "a path", None),
                   tape=(base / tape) if tape else None, description=data.text("description"),
                   raw=data, reference=reference, defines=defines, define_max=define_max, patch_mode=mode,
                   autopatch=data.get_typed("autopatch", dict, "a mapping of generator options", Node()) or Node(),
                   machine=data.get_typed("machine", dict, "a mapping of element type to count", Node()) or Node(),
                   **sections)
    return prob


def _defines(data: Node, file: str, taken: set[str], functions: dict) -> tuple[dict[str, Expr], dict[str, float]]:
    """The ``define:`` section: named intermediate variables, each over earlier names, and
    the full scales given for some (``name: {expr: EXPR, max: X}``)."""
    dnode = data.get_typed("define", dict, "a mapping of name to an expression", Node())
    defines: dict[str, Expr] = {}
    maxima: dict[str, float] = {}
    names = list(dnode)
    for i, dname in enumerate(names):
        _check_name(dname, dnode, "define", taken | set(defines))
        spec = dnode[dname]
        if isinstance(spec, dict):
            # a named signal with a given full scale: one element of its own at that scale
            spec.unknown_keys({"expr", "max"}, f"define '{dname}'")
            mx = spec.number("max", positive=True, maximum=1e12)
            maxima[dname] = float(mx)
            spec = spec.need("expr", str, "an expression (a string)")
        if isinstance(spec, bool) or not isinstance(spec, (str, int, float)):
            raise dnode.error(dname, f"define '{dname}' is {spec!r}", "an expression (a string) or a number")
        if isinstance(spec, float) and not math.isfinite(spec):
            raise dnode.error(dname, f"define '{dname}' is {spec!r}", "a finite number or an expression")
        later = set(names[i:])
        e = parse(spec, known=taken | set(defines) | later, tables=functions, file=file,
                  place=dnode.where(dname), what=f"define '{dname}'")
        if e.is_number and not math.isfinite(float(e({}))):
            raise dnode.error(dname, f"define '{dname}' is {float(e({}))!r}", "a finite number or an expression")
        ahead = sorted(e.names & later)
        if ahead:
            what = "itself" if ahead == [dname] else "'" + "', '".join(ahead) + "', defined at or after it"
            raise dnode.error(dname, f"define '{dname}' = '{e.text}' refers to {what}: an implicit "
                              "algebraic equation cannot be patched or simulated",
                              "an expression over t, states, constants, coefficients, inputs and earlier "
                              "defines (solve the equation for the variable)")
        defines[dname] = e
    return defines, maxima


def _reference_settings(data: Node) -> dict[str, Any]:
    return reference_settings(data)


def reference_settings(data: Node, key: str = "reference") -> dict[str, Any]:
    """``reference: {method, rtol, atol}``: how scipy integrates the unscaled equations (also
    read back from a built tape's ``dynamic_check: digital_simulation:``)."""
    out = dict(REFERENCE_DEFAULTS)
    node = data.get_typed(key, dict, "{method: DOP853, rtol: 1e-10, atol: 1e-12}", None)
    if node is None:
        return out
    node.unknown_keys({"method", "rtol", "atol"}, f"'{key}'")
    method = node.get_typed("method", str, "one of " + ", ".join(REFERENCE_METHODS), out["method"])
    if method not in REFERENCE_METHODS:
        raise node.error("method", f"unknown reference method '{method}'", "one of " + ", ".join(REFERENCE_METHODS))
    out["method"] = method
    for key, lo, hi in (("rtol", 1e-14, 1e-2), ("atol", 1e-300, 1.0)):
        v = node.number(key, out[key], positive=True)
        if not lo <= v <= hi:
            raise node.error(key, f"reference {key} {v:g} is outside {lo:g} … {hi:g}",
                             f"a tolerance between {lo:g} and {hi:g}")
        out[key] = v
    return out


def time_tolerance(node: Any, length: float, file: str | None = None) -> float:
    """The dynamic check's ``time_tolerance`` τ [problem s]: 0 (the default) compares point by
    point; τ > 0 compares in a tube of half-width τ in time and checks the switching times
    (:mod:`hybridsim.checks.tube`).  A finite number, 0 ≤ τ < half the check ``length``
    (a wider window would span the whole check and compare nothing in time)."""
    tau = read_number(node, "time_tolerance", 0.0, file=file, nonnegative=True,
                      what="dynamic_check")
    if not tau < 0.5 * length:
        place = node.where("time_tolerance") if hasattr(node, "where") else "dynamic_check.time_tolerance"
        raise InputError(f"dynamic_check time_tolerance {tau:g} s is not below half the check's length "
                         f"({length:g} s)", file=getattr(node, "file", None) or file, place=place,
                         expected=f"a time shift in problem seconds, 0 ≤ τ < {0.5 * length:g} s "
                                  "(a few valve delays or steps, not the run)")
    return tau


def _check_name(name: Any, node: Node, what: str, taken: set[str] | None = None) -> None:
    import re
    if not isinstance(name, str) or not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
        raise node.error(name, f"{what} name {name!r} is not a name", "letters, digits and '_'")
    if name in ("t", "pi") or (taken is not None and name in taken):
        raise node.error(name, f"{what} name '{name}' is already used", "a new name")


def _time_table(name: str, spec: Node, base: Path, file: str, length: float,
                cache: dict) -> TimeTable:
    spec.unknown_keys({"time", "values", "csv", "column", "time_column", "unit"}, f"coefficient '{name}'")
    t, y, source, where, place = table_from_spec(name, spec, base, file, cache, default_column=name)
    check_table(name, t, y, 0.0, length, where, place, min_rows=2)
    return TimeTable(name, t, y, source)
