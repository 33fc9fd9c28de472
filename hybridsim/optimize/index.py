"""The performance index J: "design goals in the most direct manner with virtually
no mathematical constraints on its functional form" (seed 000 §2.6).

J is a weighted sum of terms over recorded signals (component ids, in MU) and
problem time ``t``:

=========  ==============================================
integral   ∫ expr dt (trapezoid over the recorded samples)
peak       max over time of expr
final      expr at the last sample
rms        √(mean of expr²)
hydraulic  (c0 + c1·Hm(t*))·(|x(t*)| − x_design) at t* where |x| is largest: the weight
           change of a hydraulic system sized for the surface rate or deflection x (seed 000
           §4.4.3–4.4.4, Eqs. 4.4-15 to 4.4-18; see :class:`~hybridsim.optimize.spec.IndexTerm`)
=========  ==============================================

Any term may be limited to a ``window`` [t0, t1] of problem time (the samples with
t0 ≤ t ≤ t1; a window not reached by the samples scored contributes 0).

Expressions are parsed safely (:mod:`hybridsim.tape.expressions`); names must be
patch component ids (they are recorded for the optimiser), ``t``, or the term's own
``tables`` (functions of problem time, interpolated on straight lines at the samples).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..tape.expressions import Expr, parse
from .spec import IndexTerm


@dataclass
class PerformanceIndex:
    terms: list[IndexTerm]
    exprs: list[Expr]
    hinge: list[Expr | None] = field(default_factory=list)    # hydraulic terms: Hm

    @classmethod
    def build(cls, terms: list[IndexTerm], known: list[str], file: str | None = None) -> "PerformanceIndex":
        exprs, hinge = [], []
        for t in terms:
            names = list(known) + ["t"] + list(t.tables)
            exprs.append(parse(t.expression, known=names, file=file, place=t.place,
                               what=f"index term '{t.kind}'"))
            hinge.append(parse(t.hinge_moment, known=names, file=file, place=t.place,
                               what="the hinge moment of a hydraulic term") if t.kind == "hydraulic" else None)
        return cls(terms, exprs, hinge)

    @property
    def names(self) -> list[str]:
        """Signals the index reads (to be recorded)."""
        out: list[str] = []
        for term, e, h in zip(self.terms, self.exprs, self.hinge or [None] * len(self.exprs)):
            for x in (e, h):
                if x is not None:
                    out += [n for n in sorted(x.names) if n != "t" and n not in term.tables and n not in out]
        return out

    def evaluate(self, t: np.ndarray, series: dict[str, np.ndarray]) -> np.ndarray:
        """J for each run: ``series[name]`` has shape (runs, samples), ``t`` (samples,)."""
        runs = next(iter(series.values())).shape[0] if series else 1
        total = np.zeros(runs)
        hinge = self.hinge or [None] * len(self.terms)
        for term, expr, hm in zip(self.terms, self.exprs, hinge):
            tt, env = t, dict(series)
            if term.window is not None:
                t0, t1 = term.window
                eps = 1e-9 * max(1.0, abs(t1))
                sel = (t >= t0 - eps) & (t <= t1 + eps)
                if not sel.any():
                    continue
                tt = t[sel]
                env = {k: v[:, sel] for k, v in series.items()}
            shape = (runs, tt.shape[0])
            env["t"] = np.broadcast_to(tt, shape)
            for name, (tx, ty) in term.tables.items():
                env[name] = np.broadcast_to(np.interp(tt, tx, ty), shape)
            y = np.broadcast_to(np.asarray(expr(env), dtype=float), shape)
            if term.kind == "integral":
                v = np.trapezoid(y, tt, axis=1) if tt.shape[0] > 1 else np.zeros(runs)
            elif term.kind == "peak":
                v = y.max(axis=1)
            elif term.kind == "final":
                v = y[:, -1]
            elif term.kind == "hydraulic":
                # the largest excursion sizes the system; its sensitivity is the one there
                c0, c1 = term.sensitivity
                h = np.broadcast_to(np.asarray(hm(env), dtype=float), shape)
                k = np.argmax(np.abs(y), axis=1)[:, None]
                x_max = np.take_along_axis(np.abs(y), k, axis=1)[:, 0]
                v = (c0 + c1 * np.take_along_axis(h, k, axis=1)[:, 0]) * (x_max - term.design)
            else:
                v = np.sqrt(np.mean(y ** 2, axis=1))
            total += term.weight * v
        return total

    def breakdown(self, t: np.ndarray, series: dict[str, np.ndarray]) -> list[tuple[str, float]]:
        """Each term's weighted contribution for a single run."""
        out = []
        hinge = self.hinge or [None] * len(self.terms)
        for term, expr, hm in zip(self.terms, self.exprs, hinge):
            single = PerformanceIndex([term], [expr], [hm])
            out.append((term.label, float(single.evaluate(t, series)[0])))
        return out
