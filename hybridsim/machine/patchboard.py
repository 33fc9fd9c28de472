"""Load and validate a patchboard: the wiring of an analog program.

A patchboard file (YAML) lists components; every component has an ``id`` and a
``type`` (see :mod:`hybridsim.machine.components`).  Summing elements take
``inputs:`` — a list of ``{from: ID, gain: 1|10}`` or a bare ``ID`` (gain 1);
other elements name their single inputs by port (``input: ID``, ``x: ID``,
``control: ID`` …).  Numeric parameters are plain keys (``ic: 0.5``,
``setting: 0.25``, ``low: -0.5``).  Free annotations for the scaling program
(``represents``, ``realises``, ``scale``, ``label``, ``unit``, ``note``) are kept
as they are.

Everything is checked before anything runs; each fault is one
:class:`~hybridsim.errors.PatchError` naming the file, the line and what was
expected.
"""
from __future__ import annotations

import copy
import csv
import hashlib
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import PatchError, PotRangeError
from ..yamlio import Node, Seq, load_yaml, read_input_text
from .components import COMPONENT_TYPES, LOCATABLE, MACHINE_GAINS, RATE_SETTINGS, ComponentType

#: Non-numeric settings some types take (kept in ``Component.spec``).
SPEC_KEYS: dict[str, frozenset[str]] = {
    "function": frozenset({"expr", "table", "interpolation"}),
    "dac": frozenset({"hold"}),
    **{k: frozenset({"locate"}) for k in LOCATABLE},
}
DAC_HOLDS = ("stair", "linear")
INTERPOLATIONS = ("linear", "cubic")

#: Keys every component may carry besides its ports and parameters.
ANNOTATION_KEYS = frozenset({"represents", "realises", "scale", "label", "unit", "note"})
_ID = re.compile(r"^[A-Za-z_][A-Za-z0-9_.]*$")


@dataclass
class Wire:
    """One patch cord: a source component's output into an input, with its gain."""

    source: str
    gain: float = 1.0
    line: int = 0


@dataclass
class Component:
    """One patched element with its wiring, parameters and annotations."""

    id: str
    type: ComponentType
    line: int = 0
    inputs: list[Wire] = field(default_factory=list)      # summing junction
    ports: dict[str, Wire] = field(default_factory=dict)  # named single inputs
    params: dict[str, float] = field(default_factory=dict)
    tables: dict[str, list[float]] = field(default_factory=dict)
    notes: dict[str, Any] = field(default_factory=dict)
    spec: dict[str, Any] = field(default_factory=dict)  # expr, interpolation, hold, locate

    @property
    def locate(self) -> bool:
        return bool(self.spec.get("locate", False))

    @property
    def linear_hold(self) -> bool:
        return self.spec.get("hold", "stair") == "linear"

    @property
    def kind(self) -> str:
        return self.type.name

    def sources(self) -> list[Wire]:
        """Every wire into this element (summing inputs, then ports)."""
        return list(self.inputs) + list(self.ports.values())


@dataclass
class Patch:
    """A validated patchboard: components in file order, evaluation order, and origin."""

    name: str
    components: dict[str, Component]
    file: str | None = None
    order: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.order:
            from .ordering import evaluation_order
            self.order = evaluation_order(self)

    def __getitem__(self, cid: str) -> Component:
        return self.components[cid]

    def of_kind(self, *kinds: str) -> list[Component]:
        return [c for c in self.components.values() if c.kind in kinds]

    @property
    def integrators(self) -> list[Component]:
        return self.of_kind("integrator")

    def wiring_key(self) -> str:
        """A hash of what the compiled kernel depends on: types, order, wires and gains.

        Parameters (pots, DACs, ICs, limits, breakpoints) are data, so they are left out.
        """
        desc = [(cid, c.kind, [(w.source, w.gain) for w in c.inputs],
                 sorted((k, w.source, w.gain) for k, w in c.ports.items()),
                 sorted((k, str(v)) for k, v in c.spec.items() if k != "interpolation"))
                for cid, c in ((cid, self.components[cid]) for cid in self.order)]
        return hashlib.sha256(json.dumps(desc).encode()).hexdigest()[:20]

    def copy(self) -> "Patch":
        return copy.deepcopy(self)

    def place(self, cid: str) -> str:
        c = self.components.get(cid)
        return f"line {c.line}, component '{cid}'" if c and c.line else f"component '{cid}'"


def load_patchboard(path: str | Path) -> Patch:
    """Read and validate a patchboard file."""
    data = load_yaml(path, "patchboard")
    return patch_from_mapping(data, str(path))


def patch_from_mapping(data: dict, file: str | None = None) -> Patch:
    """Validate a patchboard given as a mapping (from YAML or built in code)."""
    if not isinstance(data, Node):
        data = _as_node(data, file)
    data.unknown_keys({"patchboard", "name", "description", "components"}, "a patchboard")
    name = data.text("patchboard") or data.text("name") or Path(file or "patch").stem
    data.text("description")
    items = data.need("components", list, "a list of components")
    if not items:
        raise data.error("components", "the patchboard has no components", "at least one component",
                         PatchError)
    components: dict[str, Component] = {}
    for i, item in enumerate(items):
        line = items.line_of(i) if isinstance(items, Seq) else 0
        if not isinstance(item, dict):
            raise PatchError(f"component #{i + 1} is {item!r}", file=file, place=f"line {line}",
                             expected="a mapping with 'id' and 'type'")
        comp = _component(item, file, line)
        if comp.id in components:
            raise PatchError(f"duplicate id '{comp.id}' (first at line {components[comp.id].line})",
                             file=file, place=f"line {comp.line}", expected="unique component ids")
        components[comp.id] = comp
    for comp in components.values():
        for wire in comp.sources():
            if wire.source not in components:
                close = _close_match(wire.source, components)
                raise PatchError(f"component '{comp.id}' is fed from unknown source '{wire.source}'"
                                 + (f" (did you mean '{close}'?)" if close else ""),
                                 file=file, place=f"line {wire.line or comp.line}",
                                 expected="the id of a patched component")
    return Patch(name=name, components=components, file=file)


def _as_node(data: Any, file: str | None) -> Any:
    """Wrap plain dicts/lists (built in code) so the line-aware helpers work."""
    if isinstance(data, dict):
        node = Node({k: _as_node(v, file) for k, v in data.items()})
        node.file, node.line, node.key_lines = file, 0, {}
        return node
    if isinstance(data, list):
        seq = Seq(_as_node(v, file) for v in data)
        seq.file, seq.line, seq.item_lines = file, 0, [0] * len(data)
        return seq
    return data


def _close_match(name: str, known: dict) -> str | None:
    import difflib
    m = difflib.get_close_matches(name, list(known), n=1)
    return m[0] if m else None


def _component(item: Node, file: str | None, line: int) -> Component:
    line = getattr(item, "line", line) or line
    where = f"line {line}"
    if "id" not in item:
        raise PatchError("component without 'id'", file=file, place=where, expected="id: NAME")
    cid = item["id"]
    if not isinstance(cid, str) or not _ID.match(cid):
        raise PatchError(f"component id {cid!r} is not a name", file=file, place=where,
                         expected="letters, digits, '_' or '.', starting with a letter")
    if "type" not in item:
        raise PatchError(f"component '{cid}' has no 'type'", file=file, place=where,
                         expected="type: one of " + ", ".join(COMPONENT_TYPES))
    tname = item["type"]
    ctype = COMPONENT_TYPES.get(tname) if isinstance(tname, str) else None
    if ctype is None:
        close = _close_match(str(tname), COMPONENT_TYPES)
        raise PatchError(f"component '{cid}' has unknown type '{tname}'"
                         + (f" (did you mean '{close}'?)" if close else ""),
                         file=file, place=_line(item, "type", line),
                         expected="one of " + ", ".join(COMPONENT_TYPES))
    comp = Component(id=cid, type=ctype, line=line)
    allowed = ({"id", "type"} | ANNOTATION_KEYS | {p.name for p in ctype.params}
               | set(ctype.ports) | set(ctype.optional_ports) | set(ctype.table_params)
               | SPEC_KEYS.get(ctype.name, frozenset()))
    if ctype.summing:
        allowed.add("inputs")
    for key in item:
        if key not in allowed:
            raise PatchError(f"component '{cid}' ({tname}) has unknown key '{key}'", file=file,
                             place=_line(item, key, line),
                             expected="one of " + ", ".join(sorted(allowed - {"id", "type"})))
    # summing junction
    if ctype.summing:
        raw = item.get("inputs", [])
        if isinstance(raw, (str, dict)):
            raw = [raw]
        if not isinstance(raw, list):
            raise PatchError(f"'inputs' of '{cid}' is {raw!r}", file=file, place=_line(item, "inputs", line),
                             expected="a list of {from: ID, gain: 1|10} or IDs")
        for j, w in enumerate(raw):
            wline = raw.line_of(j) if isinstance(raw, Seq) else line
            comp.inputs.append(_wire(w, cid, file, wline, allow_gain=True))
        n = len(comp.inputs)
        if n < ctype.min_inputs:
            raise PatchError(f"{tname} '{cid}' has no inputs: an unconnected input", file=file,
                             place=where, expected=f"at least {ctype.min_inputs} wire(s) in 'inputs'")
        if ctype.max_inputs is not None and n > ctype.max_inputs:
            raise PatchError(f"{tname} '{cid}' has {n} inputs", file=file, place=where,
                             expected=f"at most {ctype.max_inputs}")
    for port in ctype.ports + ctype.optional_ports:
        if port in item:
            comp.ports[port] = _wire(item[port], cid, file, _lineno(item, port, line), allow_gain=False,
                                     port=port)
        elif port in ctype.ports:
            raise PatchError(f"{tname} '{cid}' has its '{port}' input unconnected", file=file,
                             place=where, expected=f"{port}: ID of the component that feeds it")
    for prm in ctype.params:
        if prm.name in item:
            v = item[prm.name]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise PatchError(f"'{prm.name}' of '{cid}' is {v!r}", file=file,
                                 place=_line(item, prm.name, line), expected="a finite number")
            v = float(v)
        elif prm.default is None:
            raise PatchError(f"{tname} '{cid}' needs '{prm.name}'", file=file, place=where,
                             expected=f"{prm.name}: a number ({prm.doc})")
        else:
            v = float(prm.default)
        check_param(comp, prm.name, v, file, _line(item, prm.name, line))
        comp.params[prm.name] = v
    for tp in ctype.table_params:
        v = item.get(tp)
        if not isinstance(v, list) or len(v) < 2 or not all(
                isinstance(e, (int, float)) and not isinstance(e, bool) and math.isfinite(e) for e in v):
            raise PatchError(f"{tname} '{cid}' needs '{tp}' as a list of at least two numbers",
                             file=file, place=_line(item, tp, line), expected=f"{tp}: [n1, n2, ...]")
        comp.tables[tp] = [float(e) for e in v]
    if comp.tables:
        xs, ys = comp.tables["x"], comp.tables["y"]
        if len(xs) != len(ys):
            raise PatchError(f"dfg '{cid}' has {len(xs)} x but {len(ys)} y breakpoints", file=file,
                             place=where, expected="as many y as x values")
        if any(b <= a for a, b in zip(xs, xs[1:])):
            raise PatchError(f"dfg '{cid}' breakpoints x are not increasing", file=file, place=where,
                             expected="strictly increasing x")
    for key in ANNOTATION_KEYS & set(item):
        v = item[key]
        if key == "scale" and (isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0):
            raise PatchError(f"'scale' of '{cid}' is {v!r}", file=file, place=_line(item, key, line),
                             expected="a positive number (the full scale this output represents)")
        if isinstance(v, (list, dict)) or v is None or (isinstance(v, float) and not math.isfinite(v)):
            raise PatchError(f"'{key}' of '{cid}' is {v!r}", file=file, place=_line(item, key, line),
                             expected="a string or a number (an annotation)")
        comp.notes[key] = v
    _spec(comp, item, file, line)
    return comp


def _spec(comp: Component, item: Node, file: str | None, line: int) -> None:
    """The non-numeric settings: a function's expression/table, a DAC's hold, ``locate``."""
    cid, kind = comp.id, comp.kind
    if "locate" in item:
        v = item["locate"]
        if not isinstance(v, bool):
            raise PatchError(f"'locate' of '{cid}' is {v!r}", file=file, place=_line(item, "locate", line),
                             expected="true or false")
        comp.spec["locate"] = v
    if kind == "dac" and "hold" in item:
        v = item["hold"]
        if v not in DAC_HOLDS:
            raise PatchError(f"'hold' of DAC '{cid}' is {v!r}", file=file, place=_line(item, "hold", line),
                             expected="stair (zero-order hold) or linear (first-order hold)")
        comp.spec["hold"] = v
    if kind == "integrator" and ("load" in comp.ports) != ("load_value" in comp.ports):
        have, need = ("load", "load_value") if "load" in comp.ports else ("load_value", "load")
        raise PatchError(f"integrator '{cid}' has '{have}' but no '{need}'", file=file,
                         place=_line(item, have, line),
                         expected="load: ID of a logic signal and load_value: ID of the value loaded")
    if kind == "function":
        _function_spec(comp, item, file, line)


def _function_spec(comp: Component, item: Node, file: str | None, line: int) -> None:
    from .timefunc import compile_function  # the expression compiler (needs the parsed spec)
    cid = comp.id
    if comp.params.get("scale", 1.0) <= 0.0:
        raise PatchError(f"'scale' of function '{cid}' is {comp.params['scale']:g}", file=file,
                         place=_line(item, "scale", line), expected="scale > 0")
    if "expr" not in item and "table" not in item:
        raise PatchError(f"function '{cid}' has neither 'expr' nor 'table'", file=file, place=f"line {line}",
                         expected="expr: \"<expression of t>\" or table: {time: [...], values: [...]}")
    interp = item.get("interpolation", "linear")
    if interp not in INTERPOLATIONS:
        raise PatchError(f"'interpolation' of function '{cid}' is {interp!r}", file=file,
                         place=_line(item, "interpolation", line), expected="linear or cubic")
    if "interpolation" in item and "table" not in item:
        raise PatchError(f"function '{cid}' has 'interpolation' but no 'table'", file=file,
                         place=_line(item, "interpolation", line), expected="a table: to interpolate")
    if "table" in item:
        comp.spec["interpolation"] = interp
        comp.tables["time"], comp.tables["values"] = _function_table(comp, item, file, line)
    expr = item.get("expr", "table(t)")
    if "expr" in item and (not isinstance(expr, (str, int, float)) or isinstance(expr, bool)):
        raise PatchError(f"'expr' of function '{cid}' is {expr!r}", file=file, place=_line(item, "expr", line),
                         expected="an expression of t, e.g. \"0.5*cos(2*t)\"")
    comp.spec["expr"] = str(expr)
    compile_function(comp, file, _line(item, "expr", line))  # validates now; the kernel compiles later


def _function_table(comp: Component, item: Node, file: str | None, line: int):
    cid = comp.id
    tab = item["table"]
    where = _line(item, "table", line)
    if not isinstance(tab, dict):
        raise PatchError(f"'table' of function '{cid}' is {tab!r}", file=file, place=where,
                         expected="{time: [...], values: [...]} or {csv: PATH, column: NAME, time_column: NAME}")
    inline, from_csv = {"time", "values"}, {"csv", "column", "time_column"}
    extra = set(tab) - inline - from_csv
    if extra or (set(tab) & inline and set(tab) & from_csv):
        bad = sorted(extra or (set(tab) & from_csv))[0]
        raise PatchError(f"table of function '{cid}' has key '{bad}'", file=file, place=where,
                         expected="either time: and values:, or csv:, column: and time_column:")
    if set(tab) & from_csv:
        for key in ("csv", "column", "time_column"):
            if not isinstance(tab.get(key), str) or not tab.get(key):
                raise PatchError(f"table of function '{cid}' needs '{key}'", file=file, place=where,
                                 expected=f"{key}: a " + ("file name (relative to the patchboard)"
                                                          if key == "csv" else "column name"))
        path = Path(tab["csv"])
        if not path.is_absolute() and file:
            path = Path(file).parent / path
        if not path.exists():
            raise PatchError(f"table CSV of function '{cid}' not found: {tab['csv']}", file=file,
                             place=where, expected="an existing CSV file (relative to the patchboard)")
        # the shared reader: a regular file (a FIFO never blocks), at most 32 MiB, UTF-8 without NUL
        text = read_input_text(path, "table CSV", PatchError)
        try:
            rows = [r for r in csv.reader(ln for ln in text.splitlines() if not ln.lstrip().startswith("#")) if r]
        except csv.Error as exc:
            raise PatchError(f"table CSV {tab['csv']} cannot be read: {exc}", file=str(path),
                             expected="comma-separated numbers") from None
        if not rows:
            raise PatchError(f"table CSV {tab['csv']} is empty", file=str(path), place="line 1",
                             expected="a header row and data rows")
        head = [h.strip() for h in rows[0]]
        cols = []
        for key in ("time_column", "column"):
            if tab[key] not in head:
                raise PatchError(f"CSV {tab['csv']} has no column '{tab[key]}'", file=str(path), place="line 1",
                                 expected="one of " + ", ".join(head))
            cols.append(head.index(tab[key]))
        ts, vs = [], []
        for n, r in enumerate(rows[1:], start=2):
            try:
                ts.append(float(r[cols[0]]))
                vs.append(float(r[cols[1]]))
            except (ValueError, IndexError):
                raise PatchError(f"CSV {tab['csv']} row {n} is not numeric in the table's columns",
                                 file=str(path), place=f"data row {n}", expected="numbers") from None
        src_file, src_place = str(path), "the table's columns"
    else:
        ts, vs = tab.get("time"), tab.get("values")
        for key, v in (("time", ts), ("values", vs)):
            if not isinstance(v, list) or not all(isinstance(e, (int, float)) and not isinstance(e, bool)
                                                  for e in v):
                raise PatchError(f"table '{key}' of function '{cid}' is {v!r}", file=file, place=where,
                                 expected=f"{key}: a list of numbers")
        src_file, src_place = file, where
    ts, vs = [float(e) for e in ts], [float(e) for e in vs]
    if len(ts) != len(vs) or len(ts) < 2:
        raise PatchError(f"table of function '{cid}' has {len(ts)} times and {len(vs)} values",
                         file=src_file, place=src_place, expected="as many values as times, at least two")
    if not all(math.isfinite(e) and abs(e) < 1e300 for e in ts + vs):
        raise PatchError(f"table of function '{cid}' has a non-finite entry", file=src_file,
                         place=src_place, expected="finite numbers")
    if any(b <= a for a, b in zip(ts, ts[1:])):
        raise PatchError(f"table times of function '{cid}' are not increasing", file=src_file,
                         place=src_place, expected="strictly increasing times")
    return ts, vs


def check_param(comp: Component, name: str, v: float, file: str | None, where: str,
                params: dict[str, float] | None = None) -> None:
    """The machine's rules for parameter ``name`` = ``v`` of ``comp`` (a pot within 0..1, a rate
    the integrator has, a delay longer than 0, the parameter's own range …), one
    :class:`PatchError` naming ``file`` and ``where`` otherwise.  ``params``: the component's
    other parameters as they will be (a run tape's ``params:`` that sets a limiter's ``low``
    and ``high`` together), else the patch's."""
    ctype = comp.type
    params = comp.params if params is None else params
    prm = next(p for p in ctype.params if p.name == name)
    if comp.kind == "pot" and name == "setting" and not (0.0 <= v <= 1.0):
        hint = ("; a pot above 1 is impossible: put gain 10 on the amplifier input it feeds and "
                f"set the pot to {v / 10:.4f}") if v > 1 else ""
        raise PotRangeError(f"pot '{comp.id}' setting {v:g} is outside 0..1{hint}", file=file,
                            place=where, expected="0 ≤ setting ≤ 1")
    if comp.kind == "integrator" and name == "rate" and v not in RATE_SETTINGS:
        raise PatchError(f"integrator '{comp.id}' rate {v:g} is not a machine setting", file=file,
                         place=where, expected="one of " + ", ".join(f"{r:g}" for r in RATE_SETTINGS))
    if comp.kind == "relay" and name == "levels" and v not in (2.0, 3.0):
        raise PatchError(f"relay '{comp.id}' levels {v:g}", file=file, place=where, expected="2 or 3")
    if comp.kind == "limiter" and name == "high" and v < params.get("low", -1.0):
        raise PatchError(f"limiter '{comp.id}' high {v:g} is below low", file=file, place=where,
                         expected="low ≤ high")
    if comp.kind == "limiter" and name == "low" and v > params.get("high", math.inf):
        raise PatchError(f"limiter '{comp.id}' low {v:g} is above high", file=file, place=where,
                         expected="low ≤ high")
    if comp.kind in ("flipflop", "edge") and name in ("ic", "rising") and v not in (0.0, 1.0):
        raise PatchError(f"{comp.kind} '{comp.id}' {name} {v:g}", file=file, place=where, expected="0 or 1")
    if comp.kind == "monostable" and name == "width" and v <= 0:
        raise PatchError(f"monostable '{comp.id}' width must be positive", file=file, place=where,
                         expected="width > 0 (problem seconds)")
    if comp.kind in ("delay", "noise") and name in ("time", "interval") and v <= 0:
        raise PatchError(f"{comp.kind} '{comp.id}' {name} must be positive", file=file, place=where,
                         expected=f"{name} > 0")
    if prm.low is not None and v < prm.low or prm.high is not None and v > prm.high:
        raise PatchError(f"'{name}' of '{comp.id}' is {v:g}", file=file, place=where,
                         expected=f"{prm.low:g} ≤ {name} ≤ {prm.high:g}" if prm.high is not None
                         else f"{name} ≥ {prm.low:g}")


def _lineno(item: Any, key: str, default: int) -> int:
    return item.line_of(key) if isinstance(item, Node) else default


def _line(item: Any, key: str, default: int) -> str:
    return f"line {_lineno(item, key, default)}"


def _wire(w: Any, cid: str, file: str | None, line: int, allow_gain: bool, port: str = "inputs") -> Wire:
    if isinstance(w, str):
        return Wire(w, 1.0, line)
    if isinstance(w, dict):
        wline = getattr(w, "line", line) or line
        extra = set(w) - {"from", "gain"}
        if extra:
            raise PatchError(f"wire into '{cid}' has unknown key '{sorted(extra)[0]}'", file=file,
                             place=f"line {wline}", expected="from: ID and gain: 1 or 10")
        if "from" not in w or not isinstance(w["from"], str):
            raise PatchError(f"wire into '{cid}' names no source", file=file, place=f"line {wline}",
                             expected="from: ID")
        gain = w.get("gain", 1)
        if isinstance(gain, bool) or not isinstance(gain, (int, float)):
            raise PatchError(f"gain {gain!r} on the wire into '{cid}'", file=file, place=f"line {wline}",
                             expected="1 or 10")
        gain = float(gain)
        if not allow_gain and gain != 1.0:
            raise PatchError(f"the '{port}' input of '{cid}' has no gain setting", file=file,
                             place=f"line {wline}", expected="no 'gain' (only summing inputs have gains)")
        if gain not in MACHINE_GAINS:
            raise PatchError(f"gain {gain:g} on the wire into '{cid}' is not on the machine", file=file,
                             place=f"line {wline}",
                             expected="an input gain of " + " or ".join(f"{g:g}" for g in MACHINE_GAINS)
                             + " (use a pot for other values)")
        return Wire(w["from"], gain, wline)
    raise PatchError(f"wire into '{cid}' is {w!r}", file=file, place=f"line {line}",
                     expected="an ID or {from: ID, gain: 1|10}")
