"""Allocation: from the signal graph and its signs to the elements of the patch — their
scales, input gains, machine-unit parameters, ids and wiring, annotated the way the
scaling program reads a hand-annotated patch (``represents``, ``scale``, ``realises``).

Scales follow the scaling program's rules, so that the patch needs no special case
there: a state's full scale is its maximum (given or estimated), a multiplier's the
product of its inputs' scales, a divider's their quotient, a square root's the root of
its input's, a limiter's its input's; a summer's and a DFG's are estimated (peak over
the digital simulation × margin, rounded up to two digits; a DFG's over its whole input
range).  Where the machine's fixed relations would overload (a quotient larger than its
scale allows, the two inputs of a switch at different scales) a summer rescales the
signal first.  Input gains of 10 go where a pot would otherwise exceed 1 at the lowest
integrator rate that needs no more than gain 10.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import AutopatchError
from ...machine.components import RATE_SETTINGS
from ..expressions import parse
from ..problem import Problem
from ..scaling import coefficient_grid, round_scale, state_maxima
from .breakpoints import place_breakpoints
from .coefficients import Coef
from .graph import Graph, SigNode, _wrap
from .machine import Options
from .signs import REFERENCE, Polarity, assign_signs


@dataclass
class Allocation:
    components: list[dict[str, Any]]
    inverters: int
    dfgs: list[dict[str, Any]] = field(default_factory=list)
    scales: dict[str, float] = field(default_factory=dict)


#: a summer's scale may grow by up to this factor so that one input needs no pot
DIRECT_SPAN = 5.0
#: an input whose setting would be exactly 1 (to this tolerance) is a plain wire
UNITY = 1e-9


def g_value_zero(c: Coef) -> bool:
    return c.is_number and float(c.text) == 0.0


def signed(text: str, p: int) -> str:
    if p > 0:
        return text
    if text.startswith("-") and text[1:].isidentifier():
        return text[1:]
    return "-" + _wrap(text)


def flip(base: str) -> str:
    """The id of the other sign of a signal: ``negx`` ↔ ``x``."""
    return base[3:] if base.startswith("neg") and len(base) > 3 else "neg" + base


class Allocator:
    def __init__(self, problem: Problem, graph: Graph, reference, opts: Options) -> None:
        self.problem = problem
        self.graph = graph
        self.ref = reference
        self.opts = opts
        self.maxima, _ = state_maxima(problem, reference)
        grid = reference.grid()
        self.tgrid = grid
        self.cgrid = coefficient_grid(problem, reference)
        with np.errstate(all="ignore"):
            self.env = reference.env_at(grid)
        self.values: dict[str, np.ndarray] = {}
        self.scale: dict[str, float] = {}
        self.domain: dict[str, tuple[float, float]] = {}
        self.term_kind: dict[tuple[str, int], tuple[str, int]] = {}
        self.term_peak: dict[tuple[str, int], float] = {}
        self.gains: dict[tuple[str, int], int] = {}

    # ------------------------------------------------------------------ values
    def value_of(self, key: str) -> np.ndarray:
        if key not in self.values:
            p = self.problem
            n = self.graph.nodes[key]
            e = parse(n.text, known=p.known_names(), tables=p.functions, what=f"signal '{n.text}'")
            with np.errstate(all="ignore"):
                v = np.broadcast_to(np.asarray(e(self.env), dtype=float), self.tgrid.shape)
            self.values[key] = v
        return self.values[key]

    def peak(self, key: str) -> float:
        v = np.abs(self.value_of(key))
        v = v[np.isfinite(v)]
        return float(v.max()) if v.size else 0.0

    def coef_peak(self, c: Coef) -> float:
        """The largest magnitude of a coefficient over the run; one over adjustable constants
        also with them at 0 and at 1 (its input gain must allow every setting of a selector)."""
        p = self.problem
        e = parse(c.text, known=p.known_names(), tables=p.functions, what="coefficient")
        lifts = [{}]
        if self.adjustable(c):     # a selector's settings 0 and 1 as well as its own
            lifts += [{x: 1.0 for x in self.opts.adjustable}, {x: 0.0 for x in self.opts.adjustable}]
        out = 0.0
        for lift in lifts:
            if not c.varies:
                out = max(out, abs(float(e({**p.time_env(0.0), **lift}))))
                continue
            with np.errstate(all="ignore"):
                v = np.broadcast_to(np.asarray(e({**p.time_env(self.cgrid), **lift}), dtype=float),
                                    self.cgrid.shape)
            out = max(out, float(np.max(np.abs(v))))
        return out

    # ------------------------------------------------------------------ scales
    def scales(self) -> None:
        g = self.graph
        margin = self.opts.margin
        for key in list(g.nodes):
            n = g.nodes[key]
            self.scale[key] = self._scale(n, margin)

    def _scale(self, n: SigNode, margin: float) -> float:
        g = self.graph
        k = n.kind
        if k == "state":
            return self.maxima[n.key]
        if k in REFERENCE or k == "cmp":
            return 1.0
        if k == "mul":
            return self.scale[n.inputs[0]] * self.scale[n.inputs[1]]
        if k == "div":
            a, b = n.inputs
            X = self.scale[a] / self.scale[b]
            pk = self.peak(n.key)
            if pk * margin > X:
                # the quotient would overload: feed the divider a numerator at a larger scale
                new = g.sum_node({(a,): Coef.number(1.0)}, forced_scale=round_scale(pk * margin * self.scale[b]))
                self._move_before(new, n.key)
                self.scale[new] = self._scale(g.nodes[new], margin)
                n.inputs = (new, b)
                X = self.scale[new] / self.scale[b]
            return X
        if k == "sqrt":
            return math.sqrt(self.scale[n.inputs[0]])
        if k in ("limit", "deadband", "max0", "delay"):
            return self.scale[n.inputs[0]]
        if k == "relay":
            m = abs(n.params["magnitude"])
            if m == 0:
                raise AutopatchError(f"{n.where}: '{n.text}' has magnitude 0", file=self.problem.file,
                                     expected="a relay with a non-zero output level")
            # a delay of the relay's steps overshoots them (its cubic interpolation of the samples
            # across a jump): then the relay switches to half of full scale, not to full scale
            if any(d.kind == "delay" and d.inputs[0] == n.key for d in g.nodes.values()):
                return 2.0 * m
            return m
        if k == "switch":
            c, a, b = n.inputs
            X = max(self.scale[a], self.scale[b])
            for i, src in ((1, a), (2, b)):
                if self.scale[src] != X and g.nodes[src].kind != "zero":
                    new = g.sum_node({(src,): Coef.number(1.0)}, forced_scale=X)
                    self._move_before(new, n.key)
                    self.scale[new] = self._scale(g.nodes[new], margin)
                    ins = list(n.inputs)
                    ins[i] = new
                    n.inputs = tuple(ins)
            return X
        if k == "dfg":
            return self._dfg_scale(n)
        if k == "abs":
            return self.scale[n.inputs[0]]
        if k == "sign":
            return 1.0
        if k == "function":
            return round_scale(self.coef_peak(Coef(n.text, varies=True)))
        if k == "sum":
            return self._sum_scale(n, margin)
        raise AssertionError(k)  # pragma: no cover

    def _move_before(self, new: str, before: str) -> None:
        g = self.graph
        items = list(g.nodes.items())
        node = g.nodes[new]
        out = {}
        for key, v in items:
            if key == new:
                continue
            if key == before:
                out[new] = node
            out[key] = v
        g.nodes.clear()
        g.nodes.update(out)

    def _sum_scale(self, n: SigNode, margin: float) -> float:
        j = self.graph.junctions[n.key]
        if n.forced_scale:
            X = n.forced_scale
        else:
            pk = self.peak(n.key)
            bound = sum(self.coef_peak(c) * self.scale[s] for s, c in j.terms)
            X = round_scale(pk * margin) if pk > 1e-12 else round_scale(bound or 1.0)
        need = max((self.coef_peak(c) * self.scale[s] / X for s, c in j.terms), default=0.0)
        if need > 10.0:
            X = round_scale(need * X / 10.0)
        if not n.forced_scale:
            # a scale at which one input comes in on a plain wire (setting exactly 1) saves its
            # pot, if it costs at most a factor DIRECT_SPAN of resolution
            cands = []
            for s, c in j.terms:
                if c.varies or g_value_zero(c) or self.adjustable(c):
                    continue
                Xd = self.coef_peak(c) * self.scale[s]
                if X <= Xd <= DIRECT_SPAN * X and all(
                        self.coef_peak(c2) * self.scale[s2] / Xd <= 10.0 for s2, c2 in j.terms):
                    cands.append(Xd)
            if cands:
                X = min(cands)
        return X

    def _dfg_input(self, n: SigNode):
        """(f in problem units of the input value, its text) for a DFG node."""
        p = self.problem
        e = parse(n.template, known=p.known_names() | {"__u"}, tables=p.functions, what=f"'{n.text}'")
        env0 = p.time_env(0.0)

        def f(v):
            with np.errstate(all="ignore"):
                return np.broadcast_to(np.asarray(e({**env0, "__u": v}), dtype=float), np.shape(v))
        return f

    def _dfg_scale(self, n: SigNode) -> float:
        x = n.inputs[0]
        X = self.scale[x]
        f = self._dfg_input(n)
        u = np.linspace(-1.0, 1.0, 4001)
        fv = f(u * X)
        lo, hi = -1.0, 1.0
        if not np.all(np.isfinite(fv)):
            obs = self.value_of(x) / X
            obs = obs[np.isfinite(obs)]
            span = float(obs.max() - obs.min()) if obs.size else 0.0
            lo = max(-1.0, float(obs.min()) - 0.1 * span - 1e-3)
            hi = min(1.0, float(obs.max()) + 0.1 * span + 1e-3)
            u = np.linspace(lo, hi, 4001)
            fv = f(u * X)
            if not np.all(np.isfinite(fv)):
                raise AutopatchError(f"{n.where}: '{n.text}' is not finite over the range its input takes "
                                     f"({lo * X:.4g} … {hi * X:.4g})", file=self.problem.file,
                                     expected="a function defined over the whole range of its argument")
        self.domain[n.key] = (lo, hi)
        return round_scale(float(np.max(np.abs(fv))) or 1.0)

    # ------------------------------------------------------------------ terms and gains
    def adjustable(self, c: Coef) -> bool:
        """Does the coefficient name one of the problem's adjustable constants
        (``autopatch: {adjustable: [...]}``)?  Its pot is kept at 0 and at a setting of 1."""
        if not self.opts.adjustable:
            return False
        import re
        return bool(set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", c.text)) & set(self.opts.adjustable))

    def sign_of(self, c: Coef) -> int:
        """The sign of a constant coefficient; a coefficient that is 0 because an adjustable
        constant is 0 takes the sign it has with those constants at 1, and one that is 0 because
        they are 1 (``1 - blend``) the sign it has with them all at 0 (so turning a selector
        either way changes a setting, never the wiring)."""
        v = self.graph.value(c)
        if v == 0.0 and self.adjustable(c):
            p = self.problem
            env = dict(p.time_env(0.0))
            e = parse(c.text, known=p.known_names(), tables=p.functions, what="coefficient")
            for lift in ({name: 1.0 for name in self.opts.adjustable if env.get(name) == 0.0},
                         {name: 0.0 for name in self.opts.adjustable}):
                v = float(e({**env, **lift}))
                if v != 0.0:
                    break
        return 1 if v >= 0 else -1

    def magnitude(self, c: Coef) -> Coef:
        """The coefficient a pot realises: ``|c|`` (a pot cannot change sign)."""
        return -c if self.sign_of(c) < 0 else c

    def terms(self) -> None:
        g = self.graph
        for jk, j in g.junctions.items():
            kept = []
            for src, c in j.terms:
                if not c.varies and g.value(c) == 0.0 and not self.adjustable(c):
                    continue
                # a coefficient over an adjustable constant keeps its pot at 0: a what-if, the
                # optimiser or a selector turns it up without new wiring
                kept.append((src, c))
            j.terms = kept
            if not kept:
                raise AutopatchError(f"the terms of '{g.nodes[jk].text}' cancel: nothing to patch",
                                     file=self.problem.file, expected="an equation with a non-zero term")
            for i, (src, c) in enumerate(kept):
                if c.varies:
                    self.term_kind[(jk, i)] = ("dac", 0)
                else:
                    self.term_kind[(jk, i)] = ("pot", self.sign_of(c))
                self.term_peak[(jk, i)] = self.coef_peak(c)
        beta = self.problem.time_scale
        self.rates: dict[str, float] = {}
        for jk, j in g.junctions.items():
            X = self.scale[jk]
            integ = g.nodes[jk].kind == "state"
            need = [self.term_peak[(jk, i)] * self.scale[s] * (beta if integ else 1.0) / X
                    for i, (s, _) in enumerate(j.terms)]
            if integ:
                # the lowest rate at which gain 10 suffices: the largest pot settings, so the
                # pots' resolution costs least accuracy
                top = max(need)
                rate = next((r for r in RATE_SETTINGS if top / 10.0 <= r * (1 + 1e-12)), RATE_SETTINGS[-1])
            else:
                rate = 1.0
            self.rates[jk] = rate
            for i, nd in enumerate(need):
                self.gains[(jk, i)] = 10 if nd > rate * (1 + 1e-12) else 1
                if self.term_kind[(jk, i)][0] == "pot" and abs(nd / (rate * self.gains[(jk, i)]) - 1.0) <= UNITY \
                        and not self.adjustable(j.terms[i][1]):
                    self.term_kind[(jk, i)] = ("wire", self.term_kind[(jk, i)][1])

    # ------------------------------------------------------------------ emission
    def allocate(self) -> Allocation:
        self.scales()
        self.terms()
        fixed = tuple(self.graph.named.get(x, x) for x in self.opts.positive)
        pol = assign_signs(self.graph, self.term_kind, fixed=fixed)
        return self.emit(pol)

    def emit(self, pol: Polarity) -> Allocation:
        g = self.graph
        nodes = g.nodes
        self._pol_nat = pol.nat
        taken: set[str] = set()

        def uniq(base: str) -> str:
            name = base
            i = 2
            while name in taken:
                name = f"{base}_{i}"
                i += 1
            taken.add(name)
            return name

        primary: dict[str, str] = {}
        other: dict[str, str] = {}
        order = list(nodes)
        # ids: states first, so that integrators carry the state names
        for key in sorted(order, key=lambda k: nodes[k].kind != "state"):
            n = nodes[key]
            if n.kind in REFERENCE:
                continue
            nat = pol.nat[key]
            base = n.name
            primary[key] = uniq(base if nat > 0 else flip(base))
            if pol.inverted(key):
                other[key] = uniq(flip(base) if nat > 0 else base)
        refs: dict[int, str] = {}
        zero_id = None
        for key in order:
            if nodes[key].kind == "one":
                for p in sorted(pol.need[key] or set(), reverse=True):
                    refs[p] = uniq("ref" if p > 0 else "negref")
            elif nodes[key].kind == "zero":
                zero_id = uniq("zero")

        def src(key: str, p: int | None) -> str:
            n = nodes[key]
            if n.kind == "one":
                return refs[p if p is not None else next(iter(sorted(refs, reverse=True)))]
            if n.kind == "zero":
                return zero_id
            if p is None or p == pol.nat[key]:
                return primary[key]
            return other[key]

        groups: dict[str, list[dict]] = {k: [] for k in (
            "integrator", "summer", "inverter", "multiplier", "divider", "sqrt", "dfg", "limiter", "deadband",
            "abs", "sign", "relay", "delay", "comparator", "switch", "function", "reference", "pot", "dac")}
        dfg_report: list[dict] = []
        res = self.opts.pot_resolution
        bits = self.opts.dac_bits

        # a pot that alone realises one named constant carries the constant's name (what the
        # optimiser, a --set and the verification of an optimum address it by)
        realised: dict[str, int] = {}
        for jk, j in g.junctions.items():
            for i, (s, c) in enumerate(j.terms):
                if self.term_kind[(jk, i)][0] == "pot":
                    t = self.magnitude(c).text
                    realised[t] = realised.get(t, 0) + 1
        named = {t for t, n in realised.items() if n == 1 and t in self.problem.constants}

        def wires(jk: str, jid: str) -> list:
            out = []
            for i, (s, c) in enumerate(g.junctions[jk].terms):
                sid = src(s, pol.terms[(jk, i)])
                kind = self.term_kind[(jk, i)][0]
                if kind == "wire":      # coefficient exactly the input's gain: no pot
                    gain = self.gains[(jk, i)]
                    out.append(sid if gain == 1 else {"from": sid, "gain": gain})
                    continue
                if kind == "pot":
                    mag = self.magnitude(c)
                    vid = uniq(mag.text if mag.text in named else f"k_{jid}_{sid}")
                    pot = {"id": vid, "type": "pot", "setting": 0.5, "input": sid}
                    if res is not None:
                        pot["resolution"] = res
                    if not (mag.is_number and float(mag.text) == 1.0):
                        pot["realises"] = mag.text
                    groups["pot"].append(pot)
                else:
                    vid = uniq(f"c_{jid}_{sid}")
                    dac = {"id": vid, "type": "dac", "input": sid}
                    if bits is not None:
                        dac["bits"] = bits
                    dac["realises"] = c.text
                    groups["dac"].append(dac)
                gain = self.gains[(jk, i)]
                out.append(vid if gain == 1 else {"from": vid, "gain": gain})
            return out

        for key in order:
            n = nodes[key]
            k = n.kind
            if k in REFERENCE:
                continue
            nat = pol.nat[key]
            cid = primary[key]
            text = signed(n.text, nat)
            X = self.scale[key]
            if k == "state":
                groups["integrator"].append({"id": cid, "type": "integrator", "inputs": wires(key, cid),
                                             "represents": text})
            elif k == "sum":
                groups["summer"].append({"id": cid, "type": "summer", "inputs": wires(key, cid),
                                         "represents": text, "scale": X})
            elif k in ("mul", "div"):
                a, b = n.inputs
                kind = "multiplier" if k == "mul" else "divider"
                groups[kind].append({"id": cid, "type": kind, "x": src(a, pol.ports[(key, 0)]),
                                     "y": src(b, pol.ports[(key, 1)]), "represents": text, "scale": X})
            elif k == "sqrt":
                groups["sqrt"].append({"id": cid, "type": "sqrt", "input": src(n.inputs[0], 1),
                                       "represents": text, "scale": X})
            elif k == "dfg":
                groups["dfg"].append(self._dfg(n, cid, nat, src(n.inputs[0], None), text, dfg_report))
            elif k in ("limit", "max0"):
                x = n.inputs[0]
                q = pol.ports[(key, 0)]
                Xi = self.scale[x]
                if k == "limit":
                    lo, hi = n.params["low"] / Xi, n.params["high"] / Xi
                    low, high = (lo, hi) if q > 0 else (-hi, -lo)
                else:
                    low, high = (0.0, 1.0) if nat > 0 else (-1.0, 0.0)
                groups["limiter"].append({"id": cid, "type": "limiter", "input": src(x, q), "low": _r(low),
                                          "high": _r(high), "represents": text, "scale": X})
            elif k == "deadband":
                x = n.inputs[0]
                groups["deadband"].append({"id": cid, "type": "deadband", "input": src(x, pol.ports[(key, 0)]),
                                           "width": _r(n.params["width"] / self.scale[x]), "represents": text,
                                           "scale": X})
            elif k == "relay":
                x = n.inputs[0]
                q = pol.nat[x] if nodes[x].kind not in REFERENCE else 1
                Xi = self.scale[x]
                m = n.params["magnitude"]
                groups["relay"].append({"id": cid, "type": "relay", "input": src(x, None),
                                        "deadband": _r(n.params["deadband"] / Xi),
                                        "hysteresis": _r(n.params["hysteresis"] / Xi),
                                        "magnitude": _r(nat * q * m / X),
                                        "levels": n.params["levels"], "represents": text, "scale": X})
                if self.opts.locate:
                    groups["relay"][-1]["locate"] = True
            elif k == "delay":
                x = n.inputs[0]
                groups["delay"].append({"id": cid, "type": "delay", "input": src(x, pol.ports[(key, 0)]),
                                        "time": n.params["time"], "represents": text, "scale": X})
            elif k == "abs":
                groups["abs"].append({"id": cid, "type": "abs", "input": src(n.inputs[0], None),
                                      "represents": text, "scale": X})
            elif k == "sign":
                groups["sign"].append({"id": cid, "type": "sign", "input": src(n.inputs[0], pol.ports[(key, 0)]),
                                       "represents": text, "scale": X})
            elif k == "function":
                expr = n.params["expr"] if nat > 0 else f"-({n.params['expr']})"
                fn = {"id": cid, "type": "function", "expr": expr}
                if n.params["table"] is not None:
                    fn["table"] = n.params["table"]
                fn.update({"scale": X, "represents": text})
                groups["function"].append(fn)
            elif k == "cmp":
                groups["comparator"].append({"id": cid, "type": "comparator", "inputs": [src(n.inputs[0], 1)],
                                             "represents": n.text, "scale": 1.0})
                if self.opts.locate:
                    groups["comparator"][-1]["locate"] = True
            elif k == "switch":
                c, a, b = n.inputs
                groups["switch"].append({"id": cid, "type": "switch", "control": src(c, 1),
                                         "a": src(a, nat), "b": src(b, nat), "represents": text, "scale": X})
            if key in other:
                groups["inverter"].append({"id": other[key], "type": "inverter", "inputs": [cid]})
        for p, rid in sorted(refs.items(), reverse=True):
            groups["reference"].append({"id": rid, "type": "reference", "value": float(p),
                                        "represents": "1" if p > 0 else "-1", "scale": 1.0})
        if zero_id:
            groups["reference"].append({"id": zero_id, "type": "reference", "value": 0.0, "represents": "0",
                                        "scale": 1.0})
        comps = [c for kind in groups for c in groups[kind]]
        inverters = len(groups["inverter"])
        return Allocation(comps, inverters, dfg_report, dict(self.scale))

    def _dfg(self, n: SigNode, cid: str, nat: int, sid: str, text: str, report: list) -> dict:
        x = n.inputs[0]
        q = 1 if self.graph.nodes[x].kind in REFERENCE else self._pol_nat[x]
        X, F = self.scale[x], self.scale[n.key]
        f = self._dfg_input(n)
        lo, hi = self.domain[n.key]
        if q < 0:
            lo, hi = -hi, -lo

        def fm(u):
            return nat * f(q * np.asarray(u) * X) / F
        kinks = tuple(q * k / X for k in n.kinks)
        try:
            xs, ys, worst = place_breakpoints(fm, lo, hi, self.opts.dfg_accuracy, kinks)
        except ValueError as exc:
            raise AutopatchError(f"{n.where}: the DFG for '{n.text}': {exc}", file=self.problem.file,
                                 expected="a smooth function or a coarser 'autopatch: dfg_accuracy'") from None
        report.append({"id": cid, "represents": text, "breakpoints": len(xs), "worst_error_mu": worst})
        return {"id": cid, "type": "dfg", "input": sid, "x": [_r(v) for v in xs], "y": [_r(v) for v in ys],
                "represents": text, "scale": F}


def _r(v: float) -> float:
    """Machine-unit parameters to 12 significant digits (far below any resolution)."""
    return float(f"{float(v):.12g}")
