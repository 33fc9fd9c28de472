"""A plain NumPy/Python evaluation of a patch, written from the component table in
hybridsim.machine.components and independent of the code generator and the
table-driven kernel: used to check that the compiled kernels compute the same thing.
"""
from __future__ import annotations

import math

import numpy as np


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

    def dac(self, cid, value):
        bits = self.params[cid]["bits"]
        q = 2.0 ** (bits - 1)
        self.params[cid]["value"] = min(1.0, max(-1.0, math.floor(value * q + 0.5) / q))

    def _sum(self, c, out):
        return sum(w.gain * out[w.source] for w in c.inputs)

    def evaluate(self, state, k, start):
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
                if start:
                    steps = pr["time"] / self.h
                    kd = k - steps
                    i0 = math.floor(kd + 1e-9)
                    buf = self.buffers[cid]
                    if i0 < 0:
                        val = pr["initial"]
                    else:
                        f = kd - i0
                        val = buf[i0] if f <= 1e-9 else buf[i0] + f * (buf[i0 + 1] - buf[i0])
                    self.mem[cid] = val
                y = self.mem.get(cid, pr["initial"])
            elif kind == "reference":
                y = pr["value"]
            else:
                raise ValueError(f"the reference evaluator has no model of '{kind}'")
            out[cid] = y
        deriv = {}
        for c in self.patch.integrators:
            d = -(self.params[c.id]["rate"] / self.beta) * self._sum(c, out)
            if "hold" in c.ports and out[c.ports["hold"].source] > 0.5:
                d = 0.0
            deriv[c.id] = d
        if start:
            for c in self.patch.of_kind("delay"):
                self.buffers[c.id][k] = out[c.ports["input"].source]
        return out, deriv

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
                _, d2 = self.evaluate(xs, k, False)
                self.state = {i: x[i] + 0.5 * h * (d1[i] + d2[i]) for i in x}
            else:
                xs = {i: x[i] + 0.5 * h * d1[i] for i in x}
                _, d2 = self.evaluate(xs, k, False)
                xs = {i: x[i] + 0.5 * h * d2[i] for i in x}
                _, d3 = self.evaluate(xs, k, False)
                xs = {i: x[i] + h * d3[i] for i in x}
                _, d4 = self.evaluate(xs, k, False)
                self.state = {i: x[i] + (h / 6.0) * (((d1[i] + 2 * d2[i]) + 2 * d3[i]) + d4[i]) for i in x}
        return np.array(t_rec), np.array(v_rec)
