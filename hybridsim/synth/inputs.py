"""Reading the design tools' input files (YAML, with CSV coefficient tables).

Every problem is reported as an :class:`~hybridsim.errors.InputError` (or
:class:`~hybridsim.errors.TableError`) naming the file, the line and what was
expected.  The file formats are described in ``runtapes/synth/*.yaml`` and in
the docstrings of :func:`load_gain_problem`, :func:`load_output_feedback_problem`
and :func:`load_phase_plane_problem`.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import HybridsimError, InputError, TableError
from ..yamlio import Node, Seq, load_yaml, read_input_text
from .gain_schedule import (DEFAULT_LATERAL_FIXED, LATERAL_COEFFICIENTS, LATERAL_EFFECTOR,
                            LATERAL_GAINS, LATERAL_REQUESTED, LONGITUDINAL_COEFFICIENTS,
                            LONGITUDINAL_EFFECTOR, LONGITUDINAL_REQUESTED, AxisTables)
from .output_feedback import ArmijoSettings, OutputFeedbackPlant
from .phase_plane import PhasePlaneDesign
from .weight_grid import ScoreRun, WeightElement
from .weights import wang_surgenor_weights

_NUMBER = (int, float)


def _resolve(base: Path, value: str) -> Path:
    p = Path(value)
    return p if p.is_absolute() else base / p


def _kind(doc: Node, expected: str) -> None:
    kind = doc.get_typed("kind", str, "a string")
    if kind is not None and kind != expected:
        raise doc.error("kind", f"kind is '{kind}'", f"kind: {expected}")


#: Most steps of a design tool's own simulation (phase plane, weight grid).
MAX_SIMULATION_STEPS = 1e8


def _number(node: Node, key: str, default: float | None = None, *, positive: bool = False,
            nonnegative: bool = False) -> float:
    if default is None and key not in node:
        node.need(key, float, "a number")
    raw = node.get(key, default)
    value = _as_float(raw)
    if value is None:
        raise node.error(key, f"'{key}' is {raw!r}", "a number")
    if not np.isfinite(value) or (positive and value <= 0) or (nonnegative and value < 0):
        raise node.error(key, f"'{key}' is {value}",
                         "a number > 0" if positive else "a number >= 0" if nonnegative
                         else "a finite number")
    return value


def _as_float(value: Any) -> float | None:
    """A YAML number, or a string YAML 1.1 leaves unparsed such as ``1.41e7``."""
    if isinstance(value, bool):
        return None
    if isinstance(value, _NUMBER):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return None
    return None


def _number_list(node: Node, key: str, *, required: bool = True) -> list[float]:
    value = node.need(key, list, "a list of numbers") if required else \
        node.get_typed(key, list, "a list of numbers", [])
    out = []
    for i, v in enumerate(value):
        number = _as_float(v)
        if number is None or not np.isfinite(number):
            line = value.line_of(i) if isinstance(value, Seq) else node.line_of(key)
            raise InputError(f"item {i + 1} of '{key}' is {v!r}", file=node.file,
                             place=f"line {line}", expected="a number")
        out.append(number)
    return out


def _matrix(node: Node, key: str, rows: int | None = None, cols: int | None = None,
            required: bool = True) -> np.ndarray | None:
    """A matrix written as a list of rows."""
    if key not in node:
        if required:
            raise node.error(None, f"missing key '{key}'", "a matrix: a list of rows")
        return None
    value = node[key]
    if not isinstance(value, list) or not value:
        raise node.error(key, f"'{key}' is not a list of rows", "a matrix: a list of rows")
    data = []
    for i, row in enumerate(value):
        line = value.line_of(i) if isinstance(value, Seq) else node.line_of(key)
        if not isinstance(row, list):
            row = [row]
        numbers = [_as_float(v) for v in row]
        if any(v is None or not np.isfinite(v) for v in numbers):
            raise InputError(f"row {i + 1} of '{key}' is {row!r}", file=node.file,
                             place=f"line {line}", expected="a list of numbers")
        data.append(numbers)
    widths = {len(r) for r in data}
    if len(widths) != 1:
        raise node.error(key, f"rows of '{key}' have different lengths {sorted(widths)}",
                         "rows of equal length")
    M = np.array(data)
    if (rows is not None and M.shape[0] != rows) or (cols is not None and M.shape[1] != cols):
        raise node.error(key, f"'{key}' is {M.shape[0]}x{M.shape[1]}",
                         f"{rows if rows is not None else M.shape[0]}x"
                         f"{cols if cols is not None else M.shape[1]}")
    return M


def _names(node: Node, key: str) -> list[str]:
    value = node.need(key, list, "a list of names")
    if not value or any(not isinstance(v, str) for v in value) or len(set(value)) != len(value):
        raise node.error(key, f"'{key}' is {value!r}", "a non-empty list of distinct names")
    return list(value)


def _section(node: Node, key: str, required: bool = False) -> Node | None:
    if required:
        return node.need(key, Node, "a mapping")
    return node.get_typed(key, Node, "a mapping")


# ------------------------------------------------------------------ coefficient tables

def read_table_csv(path: Path) -> dict[str, np.ndarray]:
    """A CSV table with a header row; every cell must be a number."""
    text = read_input_text(path, "coefficient table", TableError)
    rows = list(csv.reader(text.splitlines()))
    rows = [(i + 1, r) for i, r in enumerate(rows) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise TableError("the table is empty", file=str(path), expected="a header row and data rows")
    header_line, header = rows[0]
    header = [h.strip() for h in header]
    if len(set(header)) != len(header) or any(not h for h in header):
        raise TableError("duplicate or empty column names", file=str(path),
                         place=f"line {header_line}", expected="distinct column names")
    columns: dict[str, list[float]] = {h: [] for h in header}
    for line, row in rows[1:]:
        if len(row) != len(header):
            raise TableError(f"{len(row)} cells for {len(header)} columns", file=str(path),
                             place=f"line {line}", expected="one value per column (no gaps)")
        for h, cell in zip(header, row):
            try:
                value = float(cell)
            except ValueError:
                raise TableError(f"cell '{cell.strip()}' is not a number", file=str(path),
                                 place=f"line {line}, column '{h}'", expected="a number") from None
            if not np.isfinite(value):
                raise TableError(f"cell '{cell.strip()}' is not finite", file=str(path),
                                 place=f"line {line}, column '{h}'", expected="a finite number")
            columns[h].append(value)
    return {h: np.array(v) for h, v in columns.items()}


def _table(doc: Node, base: Path) -> tuple[np.ndarray, dict[str, np.ndarray], str]:
    """The coefficient table: ``table:`` a CSV path or a mapping of column lists."""
    value = doc.need("table", (str, Node), "a CSV file name or a mapping of columns")
    if isinstance(value, str):
        path = _resolve(base, value)
        columns = read_table_csv(path)
        source = str(path)
    else:
        columns = {}
        for name in value:
            columns[str(name)] = np.array(_number_list(value, name))
        source = doc.file or "table"
    time_name = "t" if "t" in columns else "time" if "time" in columns else None
    if time_name is None:
        raise doc.error("table", "the coefficient table has no time column",
                        "a column named 't' (or 'time')")
    time = columns.pop(time_name)
    lengths = {n: len(c) for n, c in columns.items()}
    bad = [n for n, length in lengths.items() if length != len(time)]
    if bad:
        raise TableError(f"column '{bad[0]}' has {lengths[bad[0]]} values for {len(time)} times",
                         file=source, place=f"column '{bad[0]}'", expected="no gaps")
    if len(time) < 1 or np.any(np.diff(time) <= 0):
        raise TableError("table times are not strictly increasing", file=source,
                         place=f"column '{time_name}'", expected="increasing times")
    return time, columns, source


def _column(spec: Node, role: str, columns: dict[str, np.ndarray], n: int,
            default_column: str | None) -> np.ndarray:
    """A role's values: a column name or a constant number (default: the column named like the role)."""
    if role in spec:
        value = spec[role]
        if isinstance(value, bool):
            raise spec.error(role, f"'{role}' is {value!r}", "a column name or a number")
        if isinstance(value, _NUMBER):
            if not np.isfinite(value):
                raise spec.error(role, f"'{role}' is {value}", "a finite number or a column name")
            return np.full(n, float(value))
        if isinstance(value, str):
            if value not in columns:
                raise spec.error(role, f"'{role}' names unknown column '{value}'",
                                 "one of " + ", ".join(sorted(columns)))
            return columns[value]
        raise spec.error(role, f"'{role}' is {value!r}", "a column name or a number")
    if default_column is not None and default_column in columns:
        return columns[default_column]
    raise spec.error(None, f"no value for '{role}'",
                     f"'{role}: <column or number>' or a table column '{role}'")


def _axis(doc: Node, key: str, columns: dict[str, np.ndarray], n: int,
          coefficient_roles: tuple[str, ...], effector_roles: tuple[str, ...],
          requested_roles: tuple[str, ...], lateral: bool) -> AxisTables | None:
    section = _section(doc, key)
    if section is None:
        return None
    allowed = {"requested", "coefficients", "effectors", "side_conditions"} if lateral else \
        {"requested", "coefficients", "effectors"}
    section.unknown_keys(allowed, f"the {key} section")
    coeff_spec = _section(section, "coefficients") or _empty(section)
    coeff_spec.unknown_keys(set(coefficient_roles), f"{key} coefficients")
    coefficients = {r: _column(coeff_spec, r, columns, n, r) for r in coefficient_roles}
    req_spec = _section(section, "requested", required=True)
    req_spec.unknown_keys(set(requested_roles), f"{key} requested characteristics")
    requested = {r: _column(req_spec, r, columns, n, None) for r in requested_roles}
    for r in requested_roles:
        if r.startswith("omega") and np.any(requested[r] <= 0):
            raise req_spec.error(r, f"requested {r} must be > 0", "a frequency > 0")
    eff_section = _section(section, "effectors", required=True)
    effectors = {}
    for name in eff_section:
        spec = eff_section.get_typed(name, Node, "a mapping of effectiveness columns")
        spec.unknown_keys(set(effector_roles), f"{key} effector set '{name}'")
        effectors[str(name)] = {r: _column(spec, r, columns, n, None) for r in effector_roles}
    if not effectors:
        raise section.error("effectors", "no effector set", "e.g. 'aero:' and 'aps:'")
    fixed: dict[str, dict[str, float]] = {}
    if lateral:
        side = _section(section, "side_conditions") or _empty(section)
        for name in side:
            if str(name) not in effectors:
                raise side.error(name, f"side conditions for unknown effector set '{name}'",
                                 "one of " + ", ".join(effectors))
            spec = side.get_typed(name, Node, "a mapping gain: value")
            spec.unknown_keys(set(LATERAL_GAINS), f"side conditions of '{name}'")
            fixed[str(name)] = {g: _number(spec, g) for g in spec}
        for name in effectors:
            fixed.setdefault(name, dict(DEFAULT_LATERAL_FIXED))
    return AxisTables(coefficients=coefficients, effectors=effectors, requested=requested,
                      fixed=fixed)


def _empty(parent: Node) -> Node:
    node = Node()
    node.file, node.line, node.key_lines = parent.file, parent.line, {}
    return node


@dataclass
class GainProblem:
    """A parsed ``kind: gain_synthesis`` file."""

    time: np.ndarray
    longitudinal: AxisTables | None
    lateral: AxisTables | None
    outputs: dict[str, Path]
    source: str


def load_gain_problem(path: str | Path) -> GainProblem:
    """Read a gain-synthesis file (``kind: gain_synthesis``).

    Keys: ``table`` (CSV path or mapping of columns with ``t``), ``longitudinal``
    and/or ``lateral`` sections with ``requested`` (numbers or columns),
    optional ``coefficients`` (role -> column or number; default: the column
    named like the role), ``effectors`` (set name -> role -> column or number),
    for ``lateral`` optional ``side_conditions`` (set -> two fixed gains), and
    ``output`` (``tape``, ``csv``, ``plot`` paths, relative to the file).
    """
    path = Path(path)
    doc = load_yaml(path, "gain-synthesis file")
    doc.unknown_keys({"kind", "title", "table", "longitudinal", "lateral", "output"},
                     "a gain-synthesis file")
    _kind(doc, "gain_synthesis")
    time, columns, source = _table(doc, path.parent)
    n = time.size
    longitudinal = _axis(doc, "longitudinal", columns, n, LONGITUDINAL_COEFFICIENTS,
                         LONGITUDINAL_EFFECTOR, LONGITUDINAL_REQUESTED, lateral=False)
    lateral = _axis(doc, "lateral", columns, n, LATERAL_COEFFICIENTS, LATERAL_EFFECTOR,
                    LATERAL_REQUESTED, lateral=True)
    if longitudinal is None and lateral is None:
        raise doc.error(None, "nothing to synthesise", "a 'longitudinal' or 'lateral' section")
    return GainProblem(time, longitudinal, lateral, _outputs(doc, path.parent,
                                                             {"tape", "csv", "plot"}), source)


def _outputs(doc: Node, base: Path, allowed: set[str]) -> dict[str, Path]:
    out = _section(doc, "output") or _empty(doc)
    out.unknown_keys(allowed, "the output section")
    return {k: _resolve(base, out.get_typed(k, str, "a file name")) for k in out}


# ------------------------------------------------------------------ output feedback

@dataclass
class OutputFeedbackProblem:
    """A parsed ``kind: output_feedback`` file."""

    plant: OutputFeedbackPlant
    K_y0: np.ndarray
    settings: ArmijoSettings
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    grid_axes: list[WeightElement] = field(default_factory=list)
    grid_run: ScoreRun | None = None
    files: dict[str, Path] = field(default_factory=dict)
    weights_note: str = ""
    linear: Any = None            # the LinearModel when the plant came from an operating point
    flight_test: Any = None       # a FlightTest when grid points are flown nonlinearly


def load_output_feedback_problem(path: str | Path) -> OutputFeedbackProblem:
    """Read an output-feedback file (``kind: output_feedback``).

    Keys: ``states``, ``inputs``, ``outputs`` (names); ``A``, ``B`` and
    optionally ``C`` (default: the outputs select the states of the same
    name); ``weights`` with either ``Q_y``/``R`` matrices or Wang & Surgenor
    ``max_outputs``/``max_inputs`` (and ``reference``); ``K_y0``; ``armijo``
    (``step``, ``grow``, ``shrink``, ``sigma``, ``eps``, ``max_iter``; ``polish``,
    ``polish_from``, ``max_newton`` for the Newton polish on dJ/dK_y = 0); optional
    ``grid`` (``axes``: name, ``output`` or ``input``, ``values``; ``run``:
    ``x0`` by state, ``score`` by state with weight, ``t_end``, ``dt``);
    ``output`` (``result``, ``plot``).
    """
    path = Path(path)
    doc = load_yaml(path, "output-feedback file")
    doc.unknown_keys({"kind", "title", "states", "inputs", "outputs", "A", "B", "C", "weights",
                      "K_y0", "armijo", "grid", "output", "plant"}, "an output-feedback file")
    _kind(doc, "output_feedback")
    linear = None
    if "plant" in doc:
        linear = _linearised_plant(doc, path)
        states, inputs, outputs = linear.states, linear.inputs, linear.outputs
        A, B, C = linear.A, linear.B, linear.C
        n, m, p = len(states), len(inputs), len(outputs)
    else:
        states, inputs, outputs = _names(doc, "states"), _names(doc, "inputs"), _names(doc, "outputs")
        n, m, p = len(states), len(inputs), len(outputs)
        A = _matrix(doc, "A", n, n)
        B = _matrix(doc, "B", n, m)
        C = _matrix(doc, "C", p, n, required=False)
    if C is None:
        missing = [o for o in outputs if o not in states]
        if missing:
            raise doc.error("outputs", f"output '{missing[0]}' is not a state and no C is given",
                            "outputs named like states, or a matrix C")
        C = np.zeros((p, n))
        for i, o in enumerate(outputs):
            C[i, states.index(o)] = 1.0
    weights = _section(doc, "weights", required=True)
    weights.unknown_keys({"Q_y", "R", "max_outputs", "max_inputs", "reference"}, "weights")
    if "Q_y" in weights or "R" in weights:
        Q_y, R = _matrix(weights, "Q_y", p, p), _matrix(weights, "R", m, m)
        note = "Q_y and R as given"
    else:
        max_out = weights.need("max_outputs", Node, "a mapping output: maximum deviation")
        max_in = weights.need("max_inputs", Node, "a mapping input: maximum deflection")
        for key, names, node in (("max_outputs", outputs, max_out), ("max_inputs", inputs, max_in)):
            node.unknown_keys(set(names), key)
        reference = weights.get_typed("reference", str, "an output name")
        if reference is not None and reference not in max_out:
            raise weights.error("reference", f"reference '{reference}' has no maximum",
                                "an output listed in max_outputs")
        Q_y, R = wang_surgenor_weights(outputs, {k: _number(max_out, k, positive=True)
                                                 for k in max_out},
                                       inputs, {k: _number(max_in, k, positive=True)
                                                for k in max_in}, reference)
        note = "Wang & Surgenor weights from maximum deviations" + \
            (f" (reference '{reference}')" if reference else "")
    try:
        plant = OutputFeedbackPlant(A, B, C, Q_y, R)
    except HybridsimError as exc:
        raise exc.located(str(path), weights.where()) from None
    K_y0 = _matrix(doc, "K_y0", m, p)
    arm = _section(doc, "armijo") or _empty(doc)
    arm.unknown_keys({"step", "grow", "shrink", "sigma", "eps", "max_iter", "polish", "polish_from",
                      "max_newton"}, "armijo")
    try:
        settings = ArmijoSettings(step=_number(arm, "step", 1.0), grow=_number(arm, "grow", 1.5),
                                  shrink=_number(arm, "shrink", 0.5),
                                  sigma=_number(arm, "sigma", 0.5), eps=_number(arm, "eps", 1e-6),
                                  max_iter=int(arm.get_typed("max_iter", int, "an integer", 20000)),
                                  polish=bool(arm.get_typed("polish", bool, "true or false", True)),
                                  polish_from=_number(arm, "polish_from", 1e-6, positive=True),
                                  max_newton=int(arm.get_typed("max_newton", int, "an integer", 50)))
    except HybridsimError as exc:
        raise exc.located(str(path), arm.where()) from None
    problem = OutputFeedbackProblem(plant, K_y0, settings, states, inputs, outputs,
                                    files=_outputs(doc, path.parent, {"result", "grid_result", "plot"}),
                                    weights_note=note)
    problem.linear = linear
    grid = _section(doc, "grid")
    if grid is not None:
        problem.grid_axes, problem.grid_run, problem.flight_test = _grid(grid, states, inputs, outputs,
                                                                         linear)
    return problem


def _linearised_plant(doc: Node, path: Path):
    """``plant: {operating_point: FILE, states: [...], inputs: [...]}``: trim and linearise
    FILE (:mod:`hybridsim.synth.operating_point`) and keep the named states and inputs."""
    from .linearize import linearize
    from .operating_point import load_operating_point
    from .trim import trim
    node = doc.need("plant", Node, "a mapping operating_point, states, inputs")
    node.unknown_keys({"operating_point", "states", "inputs", "set"}, "the plant section")
    op = _resolve(path.parent, node.need("operating_point", str, "an operating-point file"))
    if not op.exists():
        raise node.error("operating_point", f"operating-point file '{op.name}' not found",
                         "a path relative to this file")
    sets = node.get_typed("set", Node, "a mapping constant: number", Node())
    point = load_operating_point(op, {k: _number(sets, k) for k in sets})
    trimmed = trim(point)
    lin = linearize(point, trimmed)
    keep_states = _names(node, "states") if "states" in node else lin.states
    keep_inputs = _names(node, "inputs") if "inputs" in node else lin.inputs
    for key, names, pool in (("states", keep_states, lin.states), ("inputs", keep_inputs, lin.inputs)):
        bad = [x for x in names if x not in pool]
        if bad:
            raise node.error(key, f"'{bad[0]}' is not in the linear model's {key}", "one of " + ", ".join(pool))
    si = [lin.states.index(s) for s in keep_states]
    ii = [lin.inputs.index(u) for u in keep_inputs]
    lin.A, lin.B, lin.C = lin.A[np.ix_(si, si)], lin.B[np.ix_(si, ii)], lin.C[:, si]
    lin.D = lin.D[:, ii]
    lin.states, lin.inputs = keep_states, keep_inputs
    lin.point_spec, lin.trimmed = point, trimmed
    return lin


def _grid(grid: Node, states: list[str], inputs: list[str],
          outputs: list[str], linear=None) -> tuple[list[WeightElement], ScoreRun | None, Any]:
    grid.unknown_keys({"axes", "run", "flight_test"}, "grid")
    axes_value = grid.need("axes", list, "a list of weight axes")
    axes = []
    for i, item in enumerate(axes_value):
        if not isinstance(item, Node):
            raise InputError(f"grid axis {i + 1} is {item!r}", file=grid.file,
                             place=f"line {axes_value.line_of(i)}",
                             expected="a mapping {name, output|input, values}")
        item.unknown_keys({"name", "output", "input", "values"}, "a grid axis")
        if ("output" in item) == ("input" in item):
            raise item.error(None, "a grid axis needs exactly one of 'output' and 'input'",
                             "output: <name> (a Q_y element) or input: <name> (an R element)")
        if "output" in item:
            target = item.need("output", str)
            if target not in outputs:
                raise item.error("output", f"unknown output '{target}'", "one of " + ", ".join(outputs))
            matrix, index = "Q_y", outputs.index(target)
        else:
            target = item.need("input", str)
            if target not in inputs:
                raise item.error("input", f"unknown input '{target}'", "one of " + ", ".join(inputs))
            matrix, index = "R", inputs.index(target)
        values = _number_list(item, "values")
        if not values or any(v < 0 for v in values) or (matrix == "R" and any(v <= 0 for v in values)):
            raise item.error("values", f"weights {values}",
                             "a non-empty list of weights >= 0 (> 0 for inputs)")
        name = item.get_typed("name", str, "a string", f"{'q' if matrix == 'Q_y' else 'r'}[{target}]")
        axes.append(WeightElement(name, matrix, index, tuple(values)))
    if "flight_test" in grid:
        if "run" in grid:
            raise grid.error("run", "a grid has either 'run' (linear) or 'flight_test' (nonlinear)",
                             "one of the two")
        return axes, None, _flight_test(grid.need("flight_test", Node, "a mapping"), inputs, outputs, linear)
    run = grid.need("run", Node, "a mapping x0, score, t_end, dt")
    run.unknown_keys({"x0", "score", "t_end", "dt", "authority"}, "the grid run")
    x0_spec = run.need("x0", Node, "a mapping state: initial value")
    x0_spec.unknown_keys(set(states), "x0")
    x0 = np.zeros(len(states))
    for k in x0_spec:
        x0[states.index(k)] = _number(x0_spec, k)
    score_spec = run.need("score", Node, "a mapping state: weight of |state| in Eq. 56")
    score_spec.unknown_keys(set(states), "score")
    if not score_spec:
        raise run.error("score", "no scored state", "at least one state")
    C_z = np.zeros((len(score_spec), len(states)))
    w = np.empty(len(score_spec))
    for i, k in enumerate(score_spec):
        C_z[i, states.index(k)] = 1.0
        w[i] = _number(score_spec, k, nonnegative=True)
    t_end = _number(run, "t_end", positive=True)
    dt = _number(run, "dt", positive=True)
    if dt > t_end:
        raise run.error("dt", f"dt {dt} is longer than t_end {t_end}", "dt <= t_end")
    anode = run.get_typed("authority", Node, "a mapping input: maximum |deflection|", Node())
    anode.unknown_keys(set(inputs), "authority")
    authority = {k: _number(anode, k, positive=True) for k in anode}
    return axes, ScoreRun(x0=x0, C_z=C_z, t_end=t_end, dt=dt, weights=w,
                          authority={inputs.index(k): v for k, v in authority.items()}), None


def _flight_test(node: Node, inputs: list[str], outputs: list[str], linear):
    """``flight_test: {gains, set, t_end, score, limits}``: fly each K_y in the nonlinear problem."""
    from ..tape.expressions import parse
    from .flight_test import FlightTest, Limit
    if linear is None:
        raise node.error(None, "a flight test needs the plant from an operating point",
                         "plant: {operating_point: FILE}")
    node.unknown_keys({"gains", "set", "t_end", "score", "limits", "samples", "rtol", "turbulence",
                       "criterion"},
                      "the flight test")
    point, trimmed = linear.point_spec, linear.trimmed
    prob = point.model.problem
    gnode = node.need("gains", Node, "a mapping controller input: [gain constant per output]")
    gains = {}
    for inp in inputs:
        names = gnode.get(inp)
        if not isinstance(names, list) or len(names) != len(outputs) or \
                any(n not in prob.constants for n in names):
            raise gnode.error(inp if inp in gnode else None, f"gain constants of input '{inp}': {names!r}",
                              f"a list of {len(outputs)} constants of the problem (one per output)")
        gains[inp] = [str(n) for n in names]
    snode = node.get_typed("set", Node, "a mapping constant: number", Node())
    consts = {k: v for k, v in trimmed.values.items() if k in prob.constants}
    for k in snode:
        if k not in prob.constants:
            raise snode.error(k, f"'{k}' is not a constant of the problem", "a constant")
        consts[k] = _number(snode, k)
    known = prob.known_names()
    sc = node.need("score", Node, "a mapping expression: weight (seed Eq. 56)")
    if not sc:
        raise node.error("score", "no score expression", "at least one expression: weight")
    score = {str(k): (parse(k, known=known, tables=prob.functions, file=node.file, place=sc.where(k),
                            what="score expression"), _number(sc, k, nonnegative=True)) for k in sc}
    limits = []
    lnode = node.get_typed("limits", Node, "a mapping state: {authority, rate}", Node())
    for k, spec in lnode.items():
        if k not in prob.states or not isinstance(spec, Node):
            raise lnode.error(k, f"limit on {k!r}: {spec!r}", "a state: {authority: number, rate: number}")
        spec.unknown_keys({"authority", "rate"}, f"the limits of '{k}'")
        limits.append(Limit(k, _number(spec, "authority", positive=True),
                            _number(spec, "rate", positive=True) if "rate" in spec else None))
    ics = {s: float(trimmed.x[point.model.index(s)]) for s in point.model.names}
    samples = node.get_typed("samples", int, "an integer", 1201)
    if not 11 <= samples <= 200001:
        raise node.error("samples", f"samples is {samples}", "11 to 200001")
    turb = None
    tnode = node.get_typed("turbulence", Node, "a mapping inputs, levels, tau, seed, set, position, t_end")
    if tnode is not None:
        turb = _turbulence(tnode, prob, known)
    return FlightTest(prob, ics, consts, gains, list(inputs), score, limits,
                      _number(node, "t_end", positive=True), samples=samples,
                      rtol=_number(node, "rtol", 1e-6, positive=True),
                      traces=tuple(prob.states), turbulence=turb, criterion=_criterion(node))


def _criterion(node: Node) -> str:
    value = node.get_typed("criterion", str, "absolute or energy", "absolute")
    if value not in ("absolute", "energy"):
        raise node.error("criterion", f"criterion {value!r}",
                         "absolute (seed Eq. 56: integrated |errors|) or energy (Eq. 25: integrated squares)")
    return value


def _turbulence(node: Node, prob, known: set[str]):
    """``turbulence:`` of a flight test: position hold in seeded gusts (seed Fig. 13)."""
    from ..tape.expressions import parse
    from .flight_test import Turbulence
    node.unknown_keys({"inputs", "levels", "tau", "seed", "set", "position", "t_end"}, "the turbulence section")
    names = _names(node, "inputs")
    bad = [n for n in names if n not in prob.inputs]
    if bad:
        raise node.error("inputs", f"'{bad[0]}' is not an input of the problem", "inputs of the problem (gusts)")
    lnode = node.need("levels", Node, "a mapping level: gust standard deviation")
    if not lnode:
        raise node.error("levels", "no turbulence level", "at least one level: sigma")
    levels = {str(k): _number(lnode, k, positive=True) for k in lnode}
    if any(v > 1e3 for v in levels.values()):
        raise node.error("levels", f"gust levels {levels}", "standard deviations below 1000")
    snode = node.get_typed("set", Node, "a mapping constant: number", Node())
    consts = {}
    for k in snode:
        if k not in prob.constants:
            raise snode.error(k, f"'{k}' is not a constant of the problem", "a constant")
        consts[k] = _number(snode, k)
    pnode = node.need("position", list, "a list of two expressions (load position errors)")
    if len(pnode) != 2:
        raise node.error("position", f"{len(pnode)} position expressions", "two (north, east)")
    position = tuple((str(v), parse(v, known=known, tables=prob.functions, file=node.file,
                                    place=node.where("position"), what="position expression"))
                     for v in pnode)
    seed = node.get_typed("seed", int, "an integer", 1)
    return Turbulence(tuple(names), levels, _number(node, "tau", 2.0, positive=True), seed, consts,
                      position, _number(node, "t_end", 60.0, positive=True))


# ------------------------------------------------------------------ phase plane

@dataclass
class PhasePlaneProblem:
    """A parsed ``kind: phase_plane`` file."""

    design: PhasePlaneDesign
    e1_0: float
    e2_0: float
    t_end: float
    dt: float
    error_max: float
    rate_max: float
    dfg_segments: int
    inertia: float | None
    files: dict[str, Path]
    title: str


def load_phase_plane_problem(path: str | Path) -> PhasePlaneProblem:
    """Read a phase-plane file (``kind: phase_plane``).

    Keys: ``accelerations`` [rad/s^2] or ``torques`` with ``inertia``;
    ``rate_breaks``; ``dead_band``, ``hysteresis``, ``rate_dead_band`` [rad,
    rad/s]; ``delay`` [s]; ``compensate``; ``switching`` (parabola | line);
    ``quantum`` [error step, rate step]; ``sample`` [s]; ``initial`` (``error``,
    ``rate``); ``run`` (``t_end``, ``dt``); ``scaling`` (``error_max``,
    ``rate_max``, ``dfg_segments``); ``output`` (``settings``, ``plot``).
    """
    path = Path(path)
    doc = load_yaml(path, "phase-plane file")
    doc.unknown_keys({"kind", "title", "accelerations", "torques", "inertia", "rate_breaks",
                      "dead_band", "hysteresis", "rate_dead_band", "delay", "compensate",
                      "switching", "quantum", "sample", "initial", "run", "scaling", "output"},
                     "a phase-plane file")
    _kind(doc, "phase_plane")
    inertia = None
    if "accelerations" in doc and "torques" in doc:
        raise doc.error("torques", "both 'accelerations' and 'torques' are given", "one of them")
    if "torques" in doc:
        inertia = _number(doc, "inertia", positive=True)
        levels = [tq / inertia for tq in _number_list(doc, "torques")]
    elif "accelerations" in doc:
        levels = _number_list(doc, "accelerations")
        if "inertia" in doc:
            inertia = _number(doc, "inertia", positive=True)
    else:
        raise doc.error(None, "no jet levels", "'accelerations: [a1, ...]' or 'torques:' with 'inertia:'")
    initial = _section(doc, "initial", required=True)
    initial.unknown_keys({"error", "rate"}, "initial")
    e1_0, e2_0 = _number(initial, "error"), _number(initial, "rate", 0.0)
    run = _section(doc, "run") or _empty(doc)
    run.unknown_keys({"t_end", "dt"}, "run")
    t_end, dt = _number(run, "t_end", 60.0, positive=True), _number(run, "dt", 0.01, positive=True)
    if t_end / dt > MAX_SIMULATION_STEPS:
        raise run.error("t_end", f"t_end {t_end:g} s is {t_end / dt:.3g} steps of dt {dt:g} s",
                        f"at most {MAX_SIMULATION_STEPS:.0e} steps")
    if dt >= t_end:
        raise run.error("dt", f"dt {dt} is not shorter than t_end {t_end}", "dt < t_end")
    quantum = _number_list(doc, "quantum", required=False) or [0.0, 0.0]
    if len(quantum) != 2:
        raise doc.error("quantum", f"quantum has {len(quantum)} values", "[error step, rate step]")
    compensate = doc.get_typed("compensate", bool, "true or false", True)
    switching = doc.get_typed("switching", str, "parabola or line", "parabola")
    scaling = _section(doc, "scaling") or _empty(doc)
    scaling.unknown_keys({"error_max", "rate_max", "dfg_segments"}, "scaling")
    a_max = max(levels) if levels else 1.0
    error_max = _number(scaling, "error_max", 1.25 * abs(e1_0) or 1.0, positive=True)
    rate_max = _number(scaling, "rate_max", float(np.sqrt(2 * a_max * error_max)) if levels else 1.0,
                       positive=True)
    segments = scaling.get_typed("dfg_segments", int, "an integer >= 1", 8)
    if segments < 1:
        raise scaling.error("dfg_segments", f"dfg_segments is {segments}", "an integer >= 1")
    try:
        design = PhasePlaneDesign(levels=tuple(levels),
                                  rate_breaks=tuple(_number_list(doc, "rate_breaks", required=False)),
                                  dead_band=_number(doc, "dead_band", 0.0, nonnegative=True),
                                  hysteresis=_number(doc, "hysteresis", 0.0, nonnegative=True),
                                  rate_dead_band=_number(doc, "rate_dead_band", 0.0, nonnegative=True),
                                  delay=_number(doc, "delay", 0.0, nonnegative=True),
                                  compensate=compensate, switching=switching,
                                  rate_max=rate_max, quantum=(quantum[0], quantum[1]),
                                  sample=_number(doc, "sample", 0.0, nonnegative=True))
    except HybridsimError as exc:
        raise exc.located(str(path), "line 1") from None
    return PhasePlaneProblem(design, e1_0, e2_0, t_end, dt, error_max, rate_max, segments,
                             inertia, _outputs(doc, path.parent, {"settings", "plot"}),
                             doc.get_typed("title", str, "a string", path.stem))


def as_plain(value: Any) -> Any:
    """numpy containers to plain Python (for YAML/JSON)."""
    if isinstance(value, dict):
        return {str(k): as_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [as_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return as_plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


# ------------------------------------------------------------------ three-axis phase plane

@dataclass
class PhasePlaneAxesProblem:
    """A parsed ``kind: phase_plane_axes`` file."""

    designs: dict[str, PhasePlaneDesign]
    inertia: np.ndarray
    arms: dict[str, float]
    isp: float
    e1_0: dict[str, float]
    t_end: float
    dt: float
    files: dict[str, Path]
    title: str


def _axis_numbers(node: Node, key: str, *, positive: bool = True, nonnegative: bool = False) -> dict[str, float]:
    sub = node.need(key, Node, "a mapping x: …, y: …, z: …")
    sub.unknown_keys({"x", "y", "z"}, f"'{key}'")
    return {a: _number(sub, a, positive=positive, nonnegative=nonnegative) for a in ("x", "y", "z")}


def load_phase_plane_axes_problem(path: str | Path) -> PhasePlaneAxesProblem:
    """Read a three-axis phase-plane file (``kind: phase_plane_axes``).

    Keys: ``inertia`` (``x``, ``y``, ``z``, ``xz``); ``torques``, ``arms`` and ``initial``
    per axis (``x``, ``y``, ``z``: roll, pitch, yaw; errors in rad); ``isp`` [s];
    ``dead_band``, ``hysteresis``, ``rate_dead_band``, ``delay``, ``compensate``,
    ``switching``, ``rate_max`` as for one axis (common to the three); ``run``
    (``t_end``, ``dt``); ``output`` (``settings``, ``plot``)."""
    from .phase_plane_axes import inertia_matrix
    path = Path(path)
    doc = load_yaml(path, "phase-plane file")
    doc.unknown_keys({"kind", "title", "inertia", "torques", "arms", "isp", "dead_band", "hysteresis",
                      "rate_dead_band", "delay", "compensate", "switching", "rate_max", "initial", "run",
                      "output"}, "a three-axis phase-plane file")
    _kind(doc, "phase_plane_axes")
    inode = doc.need("inertia", Node, "a mapping x, y, z, xz")
    inode.unknown_keys({"x", "y", "z", "xz"}, "'inertia'")
    ix, iy, iz = (_number(inode, a, positive=True) for a in ("x", "y", "z"))
    ixz = _number(inode, "xz", 0.0)
    try:
        inertia = inertia_matrix(ix, iy, iz, ixz)
    except HybridsimError as exc:
        raise exc.located(str(path), f"line {inode.line_of('xz') if 'xz' in inode else inode.line}") from None
    torques = _axis_numbers(doc, "torques")
    arms = _axis_numbers(doc, "arms")
    initial = _axis_numbers(doc, "initial", positive=False)
    isp = _number(doc, "isp", positive=True)
    run = _section(doc, "run") or _empty(doc)
    run.unknown_keys({"t_end", "dt"}, "run")
    t_end, dt = _number(run, "t_end", 60.0, positive=True), _number(run, "dt", 0.01, positive=True)
    if dt >= t_end:
        raise run.error("dt", f"dt {dt} is not shorter than t_end {t_end}", "dt < t_end")
    switching = doc.get_typed("switching", str, "parabola or line", "parabola")
    designs = {}
    for k, a in enumerate(("x", "y", "z")):
        level = torques[a] / inertia[k, k]
        try:
            designs[a] = PhasePlaneDesign(
                levels=(level,), dead_band=_number(doc, "dead_band", 0.0, nonnegative=True),
                hysteresis=_number(doc, "hysteresis", 0.0, nonnegative=True),
                rate_dead_band=_number(doc, "rate_dead_band", 0.0, nonnegative=True),
                delay=_number(doc, "delay", 0.0, nonnegative=True),
                compensate=doc.get_typed("compensate", bool, "true or false", True), switching=switching,
                rate_max=_number(doc, "rate_max", float(np.sqrt(2 * level * max(abs(initial[a]), 1e-6))),
                                 positive=True))
        except HybridsimError as exc:
            raise exc.located(str(path), "line 1") from None
    return PhasePlaneAxesProblem(designs, inertia, arms, isp, initial, t_end, dt,
                                 _outputs(doc, path.parent, {"settings", "plot"}),
                                 doc.get_typed("title", str, "a string", path.stem))
