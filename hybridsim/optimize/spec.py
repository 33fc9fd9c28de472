"""The ``optimize:`` section of a run tape: what the optimiser adjusts, what it
minimises, under which conditions, and how it searches (seed 000 Section 2).

::

    optimize:
      parameters:                       # constants over the run …
        - {pot: kc, low: 0.05, high: 0.9, grid: 9}
        - {param: rl.deadband, low: 0.0, high: 0.2, grid: 5}
        - {dac: kq, low: -0.5, high: 0.5, grid: 5}        # a DAC held constant
      schedules:                        # … or piecewise-linear gain schedules (DACs)
        - {dac: kq, initial: 0.2, slope_low: -0.05, slope_high: 0.05, grid: 7,
           low: -1.0, high: 1.0}        # value limits of the polygon, MU
        # the initial guess may be a table (e.g. a 'hybridsim synth gains' schedule, in MU
        # after 'scale'); the optimiser then shapes a polygon *added* to it:
        - {dac: ka, initial: {csv: gains.csv, column: K_alpha, scale: 0.1}, slope_low: -0.01, …}
        # on a tape built from a problem, a DAC that realises a time-varying coefficient may be
        # scheduled (its table is replaced); with units: coefficient, initial/slopes/low/high are
        # in the coefficient's own units (e.g. a blending ratio ke), times the table's scale to MU
        - {dac: ked, units: coefficient, slope_low: -0.4, slope_high: 0.4, low: 0.0, high: 4.0}
      update: 5.0                       # Δt, problem s: slopes fixed for [t_v, t_v+1]
      lookahead: 15.0                   # T, problem s: each candidate scored on [t_v, t_v+T]
      index:                            # J = Σ weight · term, over recorded signals and t
        - {integral: "x**2 + 0.1*v**2"}
        - {peak: "abs(x)", weight: 10}
        - {final: "x**2"}
      conditions:                       # minimax: J is the worst over these
        - {name: nominal}
        - {name: stiff, pots: {kx: 0.9}, ics: {x: 0.7}, params: {...}, dac_scale: {c: 1.2}}
        - {name: wind B, dacs: {aw: {csv: winds.csv, column: aw_B}}}   # another table, same scale
      passes:                           # optional: optimise groups of parameters in turn
        - {name: pitch, parameters: [kpy, kry]}     # (the others held at their present
        - {name: yaw, parameters: [kpz, krz]}       #  values, each group at its optimum
        - {name: roll, parameters: [kpx, krx]}      #  once its pass is done; seed §6.2)
      grid: true                        # systematic grid search first
      gradient: {max_iter: 30, tol: 1.0e-6, step: 1.0e-3}   # then conjugate gradients
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import InputError
import numpy as np

from ..tape.runtape import RunTape
from ..tape.tables import check_table, resample, table_from_spec
from ..yamlio import Node

SECTION_KEYS = {"parameters", "schedules", "update", "lookahead", "index", "conditions", "grid",
                "gradient", "output", "passes"}


@dataclass
class Parameter:
    """One adjustable constant: a pot setting, a DAC value, or a named component parameter."""

    kind: str          # "pot", "dac" or "param"
    id: str
    name: str          # parameter name ("setting" for pots, "value" for DACs)
    low: float
    high: float
    grid: int = 5
    resolution: float = 0.0     # the dial step, in the parameter's units (pot step, DAC LSB)

    @property
    def dial_step(self) -> float:
        """The dial step as a fraction of the range (a component parameter, set digitally:
        1e-6 of its range)."""
        return (self.resolution / (self.high - self.low)) if self.resolution > 0 else 1e-6

    def dialled(self, value: float) -> float:
        """The value the machine is set to: a pot at its resolution, a DAC at its LSB."""
        from ..machine.layout import quantise_dac, quantise_pot
        if self.kind == "pot":
            return float(f"{quantise_pot(value, self.resolution):.12g}")
        if self.kind == "dac":
            return float(quantise_dac(value, 1.0 - np.log2(self.resolution))) if self.resolution else value
        return float(value)

    def on_bound(self, value: float) -> str | None:
        """``"low"`` or ``"high"`` when ``value`` lies within one dial step of that bound."""
        tol = max(self.resolution, 1e-6 * (self.high - self.low))
        if value <= self.low + tol:
            return "low"
        if value >= self.high - tol:
            return "high"
        return None

    @property
    def label(self) -> str:
        return self.id if self.kind in ("pot", "dac") else f"{self.id}.{self.name}"


@dataclass
class Schedule:
    """A piecewise-linear gain schedule fed through a DAC; the optimiser picks slopes."""

    dac: str
    initial: float              # start of the polygon (0 when a guess table is given)
    slope_low: float
    slope_high: float
    grid: int = 5
    low: float = -1.0
    high: float = 1.0
    guess: tuple[np.ndarray, np.ndarray] | None = None   # (t, MU): the initial-guess schedule
    table_scale: float = 1.0    # MU per coefficient unit, when the DAC realises a problem coefficient
    units: str = "mu"           # "coefficient": initial/slopes/limits were given in the coefficient's units

    def guess_at(self, t: np.ndarray) -> np.ndarray:
        """The initial-guess schedule at times ``t`` (zero without a table)."""
        if self.guess is None:
            return np.zeros_like(t, dtype=float)
        return np.interp(t, self.guess[0], self.guess[1])


@dataclass
class IndexTerm:
    kind: str          # integral | peak | final | rms
    expression: str
    weight: float = 1.0
    place: str = ""


@dataclass
class Condition:
    name: str
    pots: dict[str, float] = field(default_factory=dict)
    ics: dict[str, float] = field(default_factory=dict)
    params: dict[str, dict[str, float]] = field(default_factory=dict)
    dac_scale: dict[str, float] = field(default_factory=dict)
    dacs: dict[str, np.ndarray] = field(default_factory=dict)   # replacement tables (table units)


@dataclass
class GradientSettings:
    max_iter: int = 30
    tol: float = 1e-6
    step: float = 1e-3     # finite-difference step, as a fraction of each parameter's range


@dataclass
class Pass:
    """One pass of a sequential optimisation: the parameters it adjusts (indices into
    :attr:`OptimizeSpec.parameters`); every other parameter is held where it is."""

    name: str
    members: list[int]


@dataclass
class OptimizeSpec:
    parameters: list[Parameter]
    schedules: list[Schedule]
    index: list[IndexTerm]
    conditions: list[Condition]
    update: float | None = None
    lookahead: float | None = None
    grid: bool = True
    gradient: GradientSettings | None = field(default_factory=GradientSettings)
    passes: list[Pass] = field(default_factory=list)


def describe_search(spec: OptimizeSpec) -> str:
    """One line saying what the search will do (printed before it starts)."""
    conds = f"{len(spec.conditions)} condition{'s' if len(spec.conditions) != 1 else ''}"
    if spec.schedules:
        return f"{len(spec.schedules)} gain schedule(s), look-ahead over {conds}"
    if spec.passes:
        return (f"{len(spec.parameters)} parameter(s) in {len(spec.passes)} sequential passes "
                f"(grid, then gradient search, per group) over {conds}")
    parts = []
    if spec.grid:
        n = 1
        for p in spec.parameters:
            n *= p.grid
        parts.append(f"grid of {n} points × {conds}")
    if spec.gradient is not None and spec.gradient.max_iter > 0:
        parts.append(f"gradient search (at most {spec.gradient.max_iter} iterations)")
    return f"{len(spec.parameters)} parameter(s); " + ", then ".join(parts or ["one evaluation"])


def load_spec(tape: RunTape) -> OptimizeSpec:
    """Read and check the tape's ``optimize:`` section against its patch."""
    node = tape.sections.get("optimize")
    if node is None:
        raise InputError("the tape has no 'optimize:' section", file=tape.file,
                         expected="optimize: {parameters or schedules, index, …}")
    if not isinstance(node, Node):
        raise InputError("'optimize' is not a mapping", file=tape.file, expected="a mapping")
    node.unknown_keys(SECTION_KEYS, "'optimize'")
    from ..digital.pacing import pace_settings
    pace_settings(tape)     # the tape's pace: is not used here, but garbage in it is refused
    patch = tape.patch
    params: list[Parameter] = []
    for item in node.get_typed("parameters", list, "a list of parameters", []) or []:
        params.append(_parameter(item, tape))
    schedules: list[Schedule] = []
    for item in node.get_typed("schedules", list, "a list of schedules", []) or []:
        if not isinstance(item, Node):
            raise node.error("schedules", f"schedule {item!r}", "a mapping {dac: ID, initial: …}")
        item.unknown_keys({"dac", "initial", "slope_low", "slope_high", "grid", "low", "high", "units"},
                          "a schedule")
        dac = item.need("dac", str, "a DAC id")
        c = patch.components.get(dac)
        if c is None or c.kind != "dac":
            raise item.error("dac", f"'{dac}' is not a DAC of the patch",
                             "one of " + (", ".join(x.id for x in patch.of_kind("dac")) or "none"))
        table_scale = 1.0
        had_table = dac in tape.dacs
        if had_table:
            if not tape.sections.get("problem"):
                raise item.error("dac", f"DAC '{dac}' already carries a coefficient table on this tape",
                                 "a DAC without a table for the gain schedule")
            # a tape built from a problem: the schedule replaces the coefficient's table (its
            # scale, MU per coefficient unit, maps the optimised schedule back to the problem)
            table_scale = tape.dacs.pop(dac).scale
        units = item.get_typed("units", str, "mu or coefficient", "mu")
        if units not in ("mu", "coefficient"):
            raise item.error("units", f"units '{units}'", "mu or coefficient")
        if units == "coefficient" and not had_table:
            raise item.error("units", f"DAC '{dac}' carries no coefficient table on this tape",
                             "units: coefficient only for a DAC that realises a problem coefficient")
        guess = None
        initial = 0.0
        if isinstance(item.get("initial"), dict):
            spec = item["initial"]
            spec.unknown_keys({"time", "values", "csv", "column", "time_column", "scale"},
                              f"the initial guess of '{dac}'")
            t, y, _src, wfile, wplace = table_from_spec(dac, spec, tape.directory, tape.file, {})
            check_table(dac, t, y, 0.0, tape.run.length, wfile, wplace)
            guess = (t, y * spec.number("scale", 1.0))
        else:
            initial = item.number("initial", 0.0)
        s = Schedule(dac, initial, item.number("slope_low"), item.number("slope_high"),
                     item.get_typed("grid", int, "a whole number", 5), item.number("low", -1.0),
                     item.number("high", 1.0), guess, table_scale)
        if not s.slope_low <= s.slope_high or not s.low < s.high or s.grid < 1:
            raise item.error(None, f"schedule of '{dac}' has an empty range",
                             "slope_low ≤ slope_high, low < high, grid ≥ 1")
        if units == "coefficient":     # coefficient units → MU (a negative scale swaps the limits)
            unit = table_scale
            if not np.isfinite(unit) or unit == 0.0:
                raise item.error("dac", f"DAC '{dac}' has scale {unit:g}", "a finite non-zero scale")
            lo_hi = sorted((s.slope_low * unit, s.slope_high * unit))
            v_lo_hi = sorted((s.low * unit, s.high * unit))
            s.initial *= unit
            s.slope_low, s.slope_high = lo_hi
            s.low, s.high = v_lo_hi
            s.units = "coefficient"
            if max(abs(s.low), abs(s.high)) > 1.0 + 1e-12:
                raise item.error("high", f"limits {item.number('low', -1.0):g}…{item.number('high', 1.0):g} of "
                                 f"'{dac}' are {s.low:.4g}…{s.high:.4g} MU at its scale {unit:.6g}",
                                 "limits within the DAC's full scale (±1 MU)")
        schedules.append(s)
    if not params and not schedules:
        raise node.error(None, "nothing to optimise", "'parameters' or 'schedules'")
    if params and schedules:
        raise node.error("schedules", "constant parameters and gain schedules in one pass",
                         "optimise constants and schedules in separate tapes or passes")
    update = lookahead = None
    if schedules:
        update = node.number("update", positive=True, maximum=tape.run.length)
        lookahead = node.number("lookahead", update, positive=True, maximum=1e9)
        step = tape.run.interrupt or tape.run.length
        for key, value in (("update", update), ("lookahead", lookahead)):
            ratio = value / step
            if value <= 0 or abs(ratio - round(ratio)) > 1e-6 * max(1.0, ratio):
                raise node.error(key, f"'{key}' {value:g} s is not a whole number of update intervals "
                                 f"of {step:g} s", "a positive multiple of run.interrupt")
        if lookahead < update:
            raise node.error("lookahead", f"look-ahead {lookahead:g} s is shorter than the update "
                             f"interval {update:g} s", "lookahead ≥ update")
    index = _index(node)
    conditions = _conditions(node, tape)
    grad = node.get("gradient")
    gradient: GradientSettings | None
    if grad is None:
        gradient = GradientSettings()
    elif grad is False:
        gradient = None
    elif isinstance(grad, Node):
        grad.unknown_keys({"max_iter", "tol", "step"}, "'gradient'")
        gradient = GradientSettings(grad.integer("max_iter", 30, minimum=0, maximum=100_000),
                                    grad.number("tol", 1e-6, positive=True),
                                    grad.number("step", 1e-3, positive=True, maximum=1.0))
    else:
        raise node.error("gradient", f"'gradient' is {grad!r}",
                         "a mapping {max_iter, tol, step}, or false")
    grid = node.get_typed("grid", bool, "true or false", True)
    passes = _passes(node, params)
    from .index import PerformanceIndex
    PerformanceIndex.build(index, list(patch.components), tape.file)   # its expressions, checked now
    return OptimizeSpec(params, schedules, index, conditions, update, lookahead, grid, gradient, passes)


def _passes(node: Node, params: list[Parameter]) -> list[Pass]:
    """The ``passes:`` list: each a name and the labels of the parameters it adjusts."""
    items = node.get_typed("passes", list, "a list of passes {name, parameters}", None)
    if items is None:
        return []
    if not params:
        raise node.error("passes", "passes over gain schedules", "passes of constant 'parameters'")
    if not items:
        raise node.error("passes", "the list of passes is empty", "at least one pass")
    labels = [p.label for p in params]
    out = []
    for i, item in enumerate(items):
        if not isinstance(item, Node) or not isinstance(item, dict):
            raise node.error("passes", f"pass {item!r}", "{name: NAME, parameters: [ID, …]}")
        item.unknown_keys({"name", "parameters"}, "a pass")
        name = item.get_typed("name", str, "a name", f"pass {i + 1}")
        members = item.need("parameters", list, "a list of parameter ids")
        if not members:
            raise item.error("parameters", f"pass '{name}' adjusts nothing", "at least one parameter id")
        idx = []
        for m in members:
            if not isinstance(m, str) or m not in labels:
                raise item.error("parameters", f"'{m}' in pass '{name}' is not one of the optimised "
                                 "parameters", "one of " + ", ".join(labels))
            if labels.index(m) in idx:
                raise item.error("parameters", f"'{m}' is named twice in pass '{name}'", "each id once")
            idx.append(labels.index(m))
        out.append(Pass(name, idx))
    return out


def _parameter(item: Node, tape: RunTape) -> Parameter:
    if not isinstance(item, Node):
        raise InputError(f"parameter {item!r}", file=tape.file, expected="{pot: ID, low:, high:}")
    item.unknown_keys({"pot", "dac", "param", "low", "high", "grid"}, "a parameter")
    patch = tape.patch
    kinds = [k for k in ("pot", "dac", "param") if k in item]
    if len(kinds) != 1:
        raise item.error(None, "a parameter names one of pot, dac or param", "pot: ID, dac: ID or param: ID.NAME")
    kind = kinds[0]
    ref = item.need(kind, str, "an id")
    if kind == "param":
        cid, _, name = ref.partition(".")
        c = patch.components.get(cid)
        if c is None or name not in c.params:
            raise item.error("param", f"'{ref}' is not a component parameter of the patch",
                             "ID.NAME, e.g. relay1.deadband")
    else:
        cid, name = ref, ("setting" if kind == "pot" else "value")
        c = patch.components.get(cid)
        if c is None or c.kind != kind:
            raise item.error(kind, f"'{ref}' is not a {kind} of the patch",
                             "one of " + (", ".join(x.id for x in patch.of_kind(kind)) or "none"))
        if kind == "dac" and cid in tape.dacs:
            raise item.error(kind, f"DAC '{cid}' carries a coefficient table on this tape",
                             "a DAC without a table")
    low, high = item.number("low"), item.number("high")
    if not low < high:
        raise item.error("high", f"range {low:g}…{high:g} is empty", "low < high")
    if kind == "pot" and not (0.0 <= low and high <= 1.0):
        raise item.error("high" if high > 1 else "low", f"pot range {low:g}…{high:g} leaves 0…1",
                         "0 ≤ low < high ≤ 1 (a pot above 1 needs gain 10 on its amplifier input)")
    prm = {**c.params, **tape.params.get(cid, {})}
    resolution = (float(prm["resolution"]) if kind == "pot" else
                  2.0 ** (1.0 - float(prm["bits"])) if kind == "dac" else 0.0)
    return Parameter(kind, cid, name, low, high, item.integer("grid", 5, minimum=1, maximum=1000), resolution)


def _index(node: Node) -> list[IndexTerm]:
    items = node.need("index", list, "a list of index terms")
    terms = []
    for i, item in enumerate(items):
        if not isinstance(item, Node):
            raise node.error("index", f"index term {item!r}", "{integral: EXPR} or peak/final/rms")
        item.unknown_keys({"integral", "peak", "final", "rms", "weight"}, "an index term")
        kinds = [k for k in ("integral", "peak", "final", "rms") if k in item]
        if len(kinds) != 1:
            raise item.error(None, "an index term has exactly one of integral, peak, final, rms",
                             "{integral: EXPR, weight: W}")
        expr = item[kinds[0]]
        terms.append(IndexTerm(kinds[0], str(expr), item.number("weight", 1.0), item.where(kinds[0])))
    if not terms:
        raise node.error("index", "the performance index is empty", "at least one term")
    return terms


def _conditions(node: Node, tape: RunTape) -> list[Condition]:
    items = node.get_typed("conditions", list, "a list of conditions", None)
    if items is None:
        return [Condition("nominal")]
    if not items:
        raise node.error("conditions", "'conditions' is an empty list",
                         "at least one condition (or no 'conditions' key for the nominal case)")
    out = []
    patch = tape.patch
    for i, item in enumerate(items):
        if not isinstance(item, Node):
            raise node.error("conditions", f"condition {item!r}", "{name: NAME, pots: {...}, …}")
        item.unknown_keys({"name", "pots", "ics", "params", "dac_scale", "dacs"}, "a condition")
        cond = Condition(item.text("name", f"condition {i + 1}"))
        for key, kind, target in (("pots", "pot", cond.pots), ("ics", "integrator", cond.ics),
                                  ("dac_scale", "dac", cond.dac_scale)):
            sub = item.get_typed(key, dict, "a mapping id: value", {})
            for cid in sub:
                c = patch.components.get(cid)
                if c is None or c.kind != kind:
                    raise sub.error(cid, f"'{cid}' in condition '{cond.name}' is not a {kind}",
                                    f"a {kind} of the patch")
                if key == "dac_scale" and cid not in tape.dacs:
                    raise sub.error(cid, f"DAC '{cid}' has no coefficient table to scale",
                                    "a DAC with a table under 'dacs'")
                target[cid] = (sub.get_typed(cid, float, "a number") if kind != "pot" else
                               sub.number(cid, maximum=1.0, nonnegative=True))
        prm = item.get_typed("params", dict, "a mapping id: {name: value}", {})
        for cid, vals in prm.items():
            c = patch.components.get(cid)
            if c is None or not isinstance(vals, dict) or any(n not in c.params for n in vals):
                raise prm.error(cid, f"bad parameters for '{cid}' in condition '{cond.name}'",
                                "ID: {NAME: value} with names of that component's parameters")
            cond.params[cid] = {n: vals.get_typed(n, float, "a number") for n in vals}
        tabs = item.get_typed("dacs", dict, "a mapping DAC id: {csv: FILE, column: NAME} or {time, values}", {})
        cache: dict = {}
        for cid, spec in tabs.items():
            if cid not in tape.dacs:
                raise tabs.error(cid, f"'{cid}' in condition '{cond.name}' is not a DAC with a table on "
                                 "this tape", "a DAC listed under 'dacs'")
            if not isinstance(spec, Node):
                raise tabs.error(cid, f"table of '{cid}' is {spec!r}", "{csv: FILE, column: NAME} or "
                                 "{time: [...], values: [...]}")
            spec.unknown_keys({"time", "values", "csv", "column", "time_column"}, f"the table of '{cid}'")
            t, y, _src, wfile, wplace = table_from_spec(cid, spec, tape.directory, tape.file, cache)
            cond.dacs[cid] = resample(t, y, tape.update_points(), cid, wfile, wplace)
        out.append(cond)
    return out
