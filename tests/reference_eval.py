"""A plain NumPy/Python evaluation of a patch, written from the component table in
hybridsim.machine.components and independent of the code generator and the
table-driven kernel: used to check that the compiled kernels compute the same thing.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import BarycentricInterpolator, CubicHermiteSpline

from hybridsim.expressions import parse


def _relay(e, s, d, hy, levels):
    if levels == 2:
        if e > hy:
            return 1.0
        if e < -hy:
            return -1.0
        return s if s != 0 else (1.0 if e >= 0 else -1.0)
    if s == 0:
        return 1.0 if e > d else (-1.0 if e < -d else 0.0)
    if s > 0:
        return -1.0 if e < -d else (0.0 if e < d - hy else 1.0)
    return 1.0 if e > d else (0.0 if e > -(d - hy) else -1.0)


class ReferenceMachine:
    """Evaluates a patch component by component with Python dicts (slow, obvious)."""

    def __init__(self, patch, step, time_scale=1.0, pots=None, dacs=None):
        self.patch = patch
        self.h = step
        self.beta = time_scale
        self.params = {cid: dict(c.params) for cid, c in patch.components.items()}
        for pid, k in (pots or {}).items():
            self.params[pid]["setting"] = k
        for c in patch.of_kind("pot"):
            r = c.params["resolution"]
            self.params[c.id]["k"] = round(self.params[c.id]["setting"] / r) * r
        for did, v in (dacs or {}).items():
            self.params[did]["value"] = v
        self.state = {c.id: c.params["ic"] for c in patch.integrators}
        self.mem = {}
        self.buffers = {c.id: {} for c in patch.of_kind("delay")}
        self.slopes = {c.id: {} for c in patch.of_kind("delay")}
        self.funcs = {c.id: self._function(c) for c in patch.of_kind("function")}
        self.edges = {}   # id -> [value at the previous sample time, value now, that time]
        self.loaded = {}  # integrator id -> time of its last load

    @staticmethod
    def _function(c):
        """f(t)/scale from the expression text, with the table interpolated by scipy."""
        own = None
        if "time" in c.tables:
            ts, ys = np.array(c.tables["time"]), np.array(c.tables["values"])
            if c.spec.get("interpolation") == "cubic":
                spline = CubicHermiteSpline(ts, ys, np.gradient(ys, ts, edge_order=2))
                own = lambda u: float(spline(min(max(float(u), ts[0]), ts[-1])))  # noqa: E731
            else:
                own = lambda u: float(np.interp(u, ts, ys))  # noqa: E731
        e = parse(c.spec["expr"], known={"t"}, own_table=own)
        return lambda t: float(e({"t": t})) / c.params["scale"]

    def _rising(self, cid, u, t):
        """Edge memory sampled at time t: (value at the previous sample time, value now)."""
        prev, cur, when = self.edges.get(cid, (0.0, 0.0, -math.inf))
        if t > when:
            prev, when = cur, t
        self.edges[cid] = (prev, u, when)
        return prev

    def dac(self, cid, value):
        bits = self.params[cid]["bits"]
        q = 2.0 ** (bits - 1)
        self.params[cid]["value"] = min(1.0, max(-1.0, math.floor(value * q + 0.5) / q))

    def _sum(self, c, out):
        return sum(w.gain * out[w.source] for w in c.inputs)

    def evaluate(self, state, k, start, t=None, again=True):
        t = k * self.h if t is None else t
        out = {}
        comps = self.patch.components
        for cid in self.patch.order:
            c = comps[cid]
            pr = self.params[cid]
            port = {n: out.get(w.source) for n, w in c.ports.items()}
            kind = c.kind
            if kind == "integrator":
                y = state[cid]
            elif kind in ("summer", "inverter"):
                y = -self._sum(c, out)
            elif kind == "pot":
                y = pr["k"] * port["input"]
            elif kind == "dac":
                y = pr["value"] * port["input"] if "input" in port else pr["value"]
            elif kind == "function":
                y = self.funcs[cid](t)
            elif kind == "abs":
                y = abs(port["input"])
            elif kind == "sign":
                y = float(np.sign(port["input"]))
            elif kind in ("min", "max"):
                y = (min if kind == "min" else max)(port["a"], port["b"])
            elif kind in ("and", "or", "not", "flipflop", "monostable", "edge"):
                if start:
                    if kind == "and":
                        val = float(port["a"] > 0.5 and port["b"] > 0.5)
                    elif kind == "or":
                        val = float(port["a"] > 0.5 or port["b"] > 0.5)
                    elif kind == "not":
                        val = float(not port["input"] > 0.5)
                    elif kind == "flipflop":
                        st = self.mem.get(cid, pr["ic"])
                        val = 0.0 if port["reset"] > 0.5 else (1.0 if port["set"] > 0.5 else st)
                    else:
                        u = port["input"]
                        prev = self._rising(cid, u, t)
                        if kind == "edge":
                            val = float(u > 0.5 and prev <= 0.5) if pr["rising"] else float(u <= 0.5 < prev)
                        else:
                            if u > 0.5 and prev <= 0.5:
                                self.mem[cid + ".fire"] = t
                            val = float(t - self.mem.get(cid + ".fire", -math.inf) < pr["width"])
                    self.mem[cid] = val
                y = self.mem[cid]
            elif kind == "adc":
                y = port["input"]
            elif kind == "multiplier":
                y = port["x"] * port["y"]
            elif kind == "divider":
                y = port["x"] / port["y"]
            elif kind == "sqrt":
                y = math.sqrt(port["input"]) if port["input"] > 0 else 0.0
            elif kind == "dfg":
                y = float(np.interp(port["input"], c.tables["x"], c.tables["y"]))
            elif kind == "limiter":
                y = min(max(port["input"], pr["low"]), pr["high"])
            elif kind == "deadband":
                u, d = port["input"], pr["width"]
                y = u - d if u > d else (u + d if u < -d else 0.0)
            elif kind == "comparator":
                if start:
                    e = self._sum(c, out)
                    st = self.mem.get(cid)
                    hy = pr["hysteresis"]
                    if st is None:
                        st = 1.0 if e > 0 else 0.0
                    elif st == 0 and e > hy:
                        st = 1.0
                    elif st == 1 and e < -hy:
                        st = 0.0
                    self.mem[cid] = st
                y = self.mem[cid]
            elif kind == "switch":
                y = port["a"] if port["control"] > 0.5 else port["b"]
            elif kind == "relay":
                if start:
                    self.mem[cid] = _relay(port["input"], self.mem.get(cid, 0.0), pr["deadband"],
                                           pr["hysteresis"], pr["levels"])
                y = pr["magnitude"] * self.mem.get(cid, 0.0)
            elif kind == "track_hold":
                if start and port["control"] > 0.5:
                    self.mem[cid] = port["input"]
                held = self.mem.get(cid, 0.0)
                y = port["input"] if (not start and port["control"] > 0.5) else held
            elif kind == "delay":
                y = self._delay(c, pr, t)
            elif kind == "reference":
                y = pr["value"]
            else:
                raise ValueError(f"the reference evaluator has no model of '{kind}'")
            out[cid] = y
        deriv = {}
        for c in self.patch.integrators:
            d = -(self.params[c.id]["rate"] / self.beta) * self._sum(c, out)
            for ctl in ("hold", "reset"):
                if ctl in c.ports and out[c.ports[ctl].source] > 0.5:
                    d = 0.0
            deriv[c.id] = d
        if start and again:
            changed = False
            for c in self.patch.integrators:
                if "reset" in c.ports and out[c.ports["reset"].source] > 0.5 and state[c.id] != c.params["ic"]:
                    state[c.id] = self.params[c.id]["ic"]
                    changed = True
                if "load" in c.ports:
                    prev = self._rising(c.id + ".load", out[c.ports["load"].source], t)
                    if out[c.ports["load"].source] > 0.5 and prev <= 0.5 and self.loaded.get(c.id) != t:
                        self.loaded[c.id] = t
                        state[c.id] = out[c.ports["load_value"].source]
                        changed = True
            if changed:
                out, deriv = self.evaluate(state, k, False, t)
            for c in self.patch.of_kind("delay"):
                src = c.ports["input"].source
                self.buffers[c.id][k] = out[src]
                self.slopes[c.id][k] = deriv.get(src)
        return out, deriv

    def _delay(self, c, pr, t):
        """The input T ago: Hermite on the stored derivative for an integrator's output, else
        Lagrange through four samples kept inside [0, latest stored]."""
        h = self.h
        pos = t / h - pr["time"] / h
        if pos < -1e-9:
            return pr["initial"]
        buf, der = self.buffers[c.id], self.slopes[c.id]
        last = max(buf)
        i0 = max(int(math.floor(pos + 1e-9)), 0)
        if self.patch[c.ports["input"].source].kind == "integrator":
            i0 = min(i0, last - 1)
            if i0 < 0:
                return buf[0]
            nodes = [i0, i0 + 1]
            spline = CubicHermiteSpline(np.array(nodes) * h, [buf[i] for i in nodes], [der[i] for i in nodes])
            return float(spline(pos * h))
        lo = max(min(i0 - 1, last - 3), 0)
        nodes = list(range(lo, min(lo + 4, last + 1)))
        if len(nodes) == 1:
            return buf[nodes[0]]
        return float(BarycentricInterpolator(nodes, [buf[i] for i in nodes])(pos))

    def run(self, nsteps, record, every=1, method="rk4", dac_rows=None, steps_per_interval=None):
        h = self.h
        t_rec, v_rec = [], []
        for k in range(nsteps + 1):
            if dac_rows is not None and k % steps_per_interval == 0 and k < nsteps:
                for did, row in dac_rows.items():
                    self.dac(did, row[k // steps_per_interval])
            out, d1 = self.evaluate(self.state, k, True)
            if k % every == 0:
                t_rec.append(k * h)
                v_rec.append([out[r] for r in record])
            if k == nsteps:
                break
            x = self.state
            if method == "euler":
                self.state = {i: x[i] + h * d1[i] for i in x}
            elif method == "heun":
                xs = {i: x[i] + h * d1[i] for i in x}
                _, d2 = self.evaluate(xs, k, False, k * h + h)
                self.state = {i: x[i] + 0.5 * h * (d1[i] + d2[i]) for i in x}
            else:
                xs = {i: x[i] + 0.5 * h * d1[i] for i in x}
                _, d2 = self.evaluate(xs, k, False, k * h + 0.5 * h)
                xs = {i: x[i] + 0.5 * h * d2[i] for i in x}
                _, d3 = self.evaluate(xs, k, False, k * h + 0.5 * h)
                xs = {i: x[i] + h * d3[i] for i in x}
                _, d4 = self.evaluate(xs, k, False, k * h + h)
                self.state = {i: x[i] + (h / 6.0) * (((d1[i] + 2 * d2[i]) + 2 * d3[i]) + d4[i]) for i in x}
        return np.array(t_rec), np.array(v_rec)
