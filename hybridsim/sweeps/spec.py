"""What a sweep varies: the ``sweep:`` section of a run tape (or ``--vary`` flags).

::

    sweep:
      mode: monte_carlo        # or grid (every combination of the axes' values)
      runs: 2000               # monte_carlo only
      seed: 1                  # the samples are drawn once, in order, from this seed
      chunk: 50                # runs per task (one compiled batch each)
      vary:
        - {pot: k_pitch, low: 0.05, high: 0.2}           # uniform
        - {ic: alpha, mean: 0.1, sd: 0.01}               # normal
        - {param: lim.high, values: [0.5, 0.8, 1.0]}     # grid axis (or low/high/n)
        - {dac: a_0_0, low: 0.9, high: 1.1}              # a DAC table's scale factor
      results: [final, peak]   # per recorded signal; relay switches always
      index: [{integral: x**2}]   # optional: the optimiser's performance-index terms
      traces: [x, alpha]       # recorded signals kept per run (NPZ)

A pot's samples are clipped to 0…1 (a pot cannot be set outside); every other value
is used as drawn.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..machine.patchboard import check_param
from ..tape.runtape import RunTape
from ..yamlio import Node, Seq, as_number

KINDS = ("pot", "ic", "param", "dac")
MODES = ("grid", "monte_carlo")
RESULTS = ("final", "peak", "min", "max")
#: Most runs one sweep may ask for (a grid's product included).
MAX_RUNS = 10_000_000


@dataclass
class Axis:
    """One varied quantity: ``kind`` pot/ic/param/dac, the component, the parameter name."""

    kind: str
    id: str
    name: str
    low: float | None = None
    high: float | None = None
    n: int | None = None
    mean: float | None = None
    sd: float | None = None
    values: list[float] | None = None

    @property
    def label(self) -> str:
        return {"pot": self.id, "ic": f"ic.{self.id}", "dac": f"dac.{self.id}"}.get(
            self.kind, f"{self.id}.{self.name}")

    def grid_values(self) -> np.ndarray:
        if self.values is not None:
            return np.asarray(self.values, dtype=float)
        if self.low is None or self.high is None:
            raise InputError(f"sweep axis '{self.label}' has no values for a grid",
                             expected="values: [...], or low, high and n")
        return np.linspace(self.low, self.high, self.n or 5)

    def draw(self, rng: np.random.Generator, runs: int) -> np.ndarray:
        if self.values is not None:
            return rng.choice(np.asarray(self.values, dtype=float), size=runs)
        if self.mean is not None:
            return rng.normal(self.mean, self.sd, size=runs)
        return rng.uniform(self.low, self.high, size=runs)


@dataclass
class SweepSpec:
    axes: list[Axis]
    mode: str = "monte_carlo"
    runs: int = 100
    seed: int = 0
    chunk: int | None = None
    results: list[str] = field(default_factory=lambda: ["final", "peak"])
    index: list = field(default_factory=list)
    traces: list[str] = field(default_factory=list)

    def samples(self) -> np.ndarray:
        """(runs, axes) values, in run order; the same for every way the sweep is run."""
        if self.mode == "grid":
            grids = [a.grid_values() for a in self.axes]
            mesh = np.meshgrid(*grids, indexing="ij")
            vals = np.stack([m.ravel() for m in mesh], axis=1)
        else:
            rng = np.random.default_rng(self.seed)
            vals = np.stack([a.draw(rng, self.runs) for a in self.axes], axis=1)
        for j, a in enumerate(self.axes):
            if a.kind == "pot":
                vals[:, j] = np.clip(vals[:, j], 0.0, 1.0)
        return vals

    @property
    def n_runs(self) -> int:
        if self.mode == "grid":
            return int(np.prod([a.grid_values().size for a in self.axes]))
        return self.runs


def _num(node: Node, key: str, what: str, *, positive: bool = False) -> float | None:
    if key not in node:
        return None
    v = as_number(node[key])
    if v is None or isinstance(node[key], bool) or not np.isfinite(v) or abs(v) > 1e12:
        raise node.error(key, f"{what}: {key} = {node[key]!r}", "a finite number")
    if positive and not v > 0:
        raise node.error(key, f"{what}: {key} = {node[key]!r}", "a positive number")
    return float(v)


def _axis(item: Any, parent: Node, i: int, tape: RunTape) -> Axis:
    if not isinstance(item, Node):
        raise InputError(f"sweep axis {i + 1} is {item!r}", file=parent.file,
                         place=f"line {parent.line_of('vary') if hasattr(parent, 'line_of') else '?'}",
                         expected="a mapping {pot|ic|param|dac: ID, low, high | mean, sd | values}")
    item.unknown_keys(set(KINDS) | {"low", "high", "n", "mean", "sd", "values"}, "a sweep axis")
    kinds = [k for k in KINDS if k in item]
    if len(kinds) != 1:
        raise item.error(None, "a sweep axis names exactly one of pot, ic, param, dac",
                         "{pot: ID}, {ic: ID}, {param: ID.NAME} or {dac: ID}")
    kind = kinds[0]
    target = item.need(kind, str, "a component id" + (" and parameter, ID.NAME" if kind == "param" else ""))
    patch = tape.patch
    name = {"pot": "setting", "ic": "ic", "dac": "scale"}.get(kind, "")
    cid = target
    if kind == "param":
        cid, _, name = target.partition(".")
        if not name:
            raise item.error(kind, f"param '{target}' names no parameter", "ID.NAME, e.g. lim.high")
        if cid not in patch.components or name not in patch[cid].params:
            raise item.error(kind, f"no parameter '{target}' on this patch", "ID.NAME of a patched component")
    elif kind == "dac":
        if cid not in tape.dacs:
            raise item.error(kind, f"'{cid}' is not a DAC with a table on this tape",
                             "one of: " + (", ".join(tape.dacs) or "none"))
    else:
        want = "pot" if kind == "pot" else "integrator"
        if cid not in patch.components or patch[cid].kind != want:
            have = ", ".join(c.id for c in patch.of_kind(want)) or "none"
            raise item.error(kind, f"no {want} '{cid}' on this patch", f"one of: {have}")
    what = f"sweep axis '{target}'"
    ax = Axis(kind, cid, name, low=_num(item, "low", what), high=_num(item, "high", what),
              mean=_num(item, "mean", what), sd=_num(item, "sd", what, positive=True))
    if "n" in item:
        n = item["n"]
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= 100_000:
            raise item.error("n", f"{what}: n = {n!r}", "a whole number of grid points, 1 to 100000")
        ax.n = n
    if "values" in item:
        vals = item["values"]
        nums = [as_number(v) for v in vals] if isinstance(vals, list) else None
        if not nums or any(v is None or isinstance(o, bool) or not np.isfinite(v) or abs(v) > 1e12
                           for v, o in zip(nums, vals)):
            raise item.error("values", f"{what}: values = {vals!r}", "a non-empty list of finite numbers")
        ax.values = [float(v) for v in nums]
    ranged = ax.low is not None or ax.high is not None
    normal = ax.mean is not None or ax.sd is not None
    if sum([ranged, normal, ax.values is not None]) != 1:
        raise item.error(None, f"{what} needs one of: low and high, mean and sd, values",
                         "{low: A, high: B}, {mean: M, sd: S} or {values: [...]}")
    if ranged and (ax.low is None or ax.high is None or not ax.low <= ax.high):
        raise item.error(None, f"{what}: low {ax.low} and high {ax.high}", "both, with low ≤ high")
    if normal and (ax.mean is None or ax.sd is None):
        raise item.error(None, f"{what}: a normal distribution needs mean and sd", "mean: M, sd: S")
    if kind == "pot" and ranged and not (0.0 <= ax.low and ax.high <= 1.0):
        raise item.error(None, f"{what}: a pot range {ax.low:g}…{ax.high:g} outside 0…1", "0 ≤ low ≤ high ≤ 1")
    if kind == "param":
        _check_param_axis(item, ax, patch[cid], what)
    return ax


def _check_param_axis(item: Node, ax: Axis, comp, what: str) -> None:
    """A parameter axis's values (or its range's ends, or a normal distribution's mean) meet
    the patchboard's rules for the parameter (a delay time > 0, a limiter's low ≤ high …); an
    integrator's rate may take any value > 0 (a sweep of the rate's tolerance, 0.9…1.1)."""
    key = "values" if ax.values is not None else "mean" if ax.mean is not None else "low"
    ends = ax.values if ax.values is not None else [ax.mean] if ax.mean is not None else [ax.low, ax.high]
    for v in ends:
        if comp.kind == "integrator" and ax.name == "rate":
            if not v > 0:
                raise item.error(key, f"{what}: integrator rate {v:g}", "a rate > 0")
            continue
        try:
            check_param(comp, ax.name, v, item.file, item.where(key))
        except InputError as exc:
            exc.message = f"{what}: {exc.message}"
            raise


def load_sweep_spec(tape: RunTape, section: Any = None) -> SweepSpec:
    """The sweep of a tape: ``section`` (a mapping) or the tape's own ``sweep:``."""
    node = section if section is not None else tape.sections.get("sweep")
    if node is None:
        raise InputError("the tape has no 'sweep:' section and no --vary was given", file=tape.file,
                         place="top level", expected="a 'sweep:' section, or --vary KEY=LOW:HIGH")
    if not isinstance(node, Node):
        node = _as_node(node, tape.file)
    node.unknown_keys({"mode", "runs", "seed", "chunk", "vary", "results", "index", "traces"},
                      "the 'sweep' section")
    mode = node.get("mode", "monte_carlo")
    if mode not in MODES:
        raise node.error("mode", f"sweep mode {mode!r}", "grid or monte_carlo")
    spec = SweepSpec(axes=[], mode=mode)
    for key, low, default in (("runs", 1, 100), ("seed", 0, 0), ("chunk", 1, None)):
        v = node.get(key, default)
        high = 2 ** 63 - 1 if key == "seed" else MAX_RUNS
        if v is not None and (isinstance(v, bool) or not isinstance(v, int) or not low <= v <= high):
            raise node.error(key, f"sweep {key} = {v!r}", f"a whole number from {low} to {high}")
        setattr(spec, key, v)
    vary = node.need("vary", list, "a list of axes")
    if not vary:
        raise node.error("vary", "the sweep varies nothing", "at least one axis")
    spec.axes = [_axis(item, node, i, tape) for i, item in enumerate(vary)]
    labels = [a.label for a in spec.axes]
    dup = {x for x in labels if labels.count(x) > 1}
    if dup:
        raise node.error("vary", f"'{sorted(dup)[0]}' is varied twice", "each quantity once")
    if mode == "grid":
        for a in spec.axes:
            if a.mean is not None:
                raise node.error("vary", f"grid axis '{a.label}' has a normal distribution",
                                 "values: [...] or low, high and n on a grid")
    if spec.n_runs > MAX_RUNS:
        raise node.error("vary" if mode == "grid" else "runs", f"{spec.n_runs} runs", f"at most {MAX_RUNS}")
    results = node.get("results", ["final", "peak"])
    if not isinstance(results, list) or any(r not in RESULTS for r in results):
        raise node.error("results", f"results {results!r}", "a list of: " + ", ".join(RESULTS))
    spec.results = list(results)
    traces = node.get("traces", [])
    if not isinstance(traces, list) or any(not isinstance(t, str) for t in traces):
        raise node.error("traces", f"traces {traces!r}", "a list of component ids (recorded for every run)")
    for t in traces:
        if t not in tape.patch.components:
            raise node.error("traces", f"trace '{t}' is not a component of the patch", "recorded signal ids")
    spec.traces = list(traces)
    if "index" in node:
        from ..optimize.spec import _index
        spec.index = _index(node, tape)
    return spec


def _as_node(data: Any, file: str) -> Node:
    """A plain mapping (from Python) as a :class:`Node`, so that errors name the place."""
    def conv(x: Any) -> Any:
        if isinstance(x, dict):
            n = Node()
            n.file, n.line, n.key_lines = file, None, {}
            for k, v in x.items():
                n[k] = conv(v)
            return n
        if isinstance(x, (list, tuple)):
            return [conv(v) for v in x]
        return x
    if not isinstance(data, dict):
        raise InputError(f"sweep spec {data!r}", file=file, expected="a mapping like the 'sweep:' section")
    return conv(data)


def vary_flags(flags: list[str]) -> list[dict]:
    """``--vary`` flags as axes: ``kx=0.1:0.9`` (uniform, or a grid of 5), ``kx=0.1:0.9:11``
    (grid of 11), ``ic.x=0.1,0.2,0.3`` (values), ``x.rate=N(10,0.5)`` (normal), ``dac.d=…``."""
    out = []
    for text in flags:
        key, sep, raw = text.partition("=")
        raw = raw.strip()
        if not sep or not key.strip() or not raw:
            raise InputError(f"--vary {text!r}", file="the command line", place=f"--vary {text}",
                             expected="KEY=LOW:HIGH[:N], KEY=V1,V2,… or KEY=N(MEAN,SD)")
        head, _, rest = key.strip().partition(".")
        if not rest or head == "pot":
            ax: dict = {"pot": rest or head}
        elif head == "ic":
            ax = {"ic": rest}
        elif head == "dac":
            ax = {"dac": rest}
        else:
            ax = {"param": key.strip()}
        try:
            if raw.startswith("N(") and raw.endswith(")"):
                m, s = (float(v) for v in raw[2:-1].split(","))
                ax.update(mean=m, sd=s)
            elif ":" in raw:
                parts = raw.split(":")
                ax.update(low=float(parts[0]), high=float(parts[1]))
                if len(parts) == 3:
                    ax["n"] = int(parts[2])
                elif len(parts) != 2:
                    raise ValueError
            else:
                ax["values"] = [float(v) for v in raw.split(",")]
        except ValueError:
            raise InputError(f"--vary {text!r}: '{raw}' is not a range, list or distribution",
                             file="the command line", place=f"--vary {text}",
                             expected="LOW:HIGH[:N], V1,V2,… or N(MEAN,SD)") from None
        node = Node(ax)
        node.file, node.line, node.key_lines = "the command line", 0, {}
        node.option = f"--vary {text}"    # an error about this axis names the flag
        out.append(node)
    return out


def section_with_flags(tape: RunTape, vary: list[str], flags: dict[str, tuple[Any, str]]) -> Node:
    """The tape's ``sweep:`` section with what the command line gives in place of its own:
    ``vary`` (``--vary`` texts: they replace the tape's axes) and ``flags`` (key → (value, the
    flag as typed), e.g. ``"runs": (50, "--runs 50")``).  An error about a key from the
    command line names its flag, one about the tape's own keys their line."""
    base = tape.sections.get("sweep")
    node = Node(base if isinstance(base, dict) else {})
    node.file = tape.file
    node.line = getattr(base, "line", 1) or 1
    node.key_lines = dict(getattr(base, "key_lines", {}))
    node.set_by = dict(getattr(base, "set_by", {}))
    if vary:
        axes = Seq(vary_flags(vary))
        axes.file, axes.line, axes.item_lines = "the command line", 0, []
        node["vary"] = axes
        node.set_by["vary"] = " ".join(f"--vary {v}" for v in vary)
    for key, (value, text) in flags.items():
        node[key] = value
        node.set_by[key] = text
    return node
