"""The performance index J: "design goals in the most direct manner with virtually
no mathematical constraints on its functional form" (seed 000 §2.6).

J is a weighted sum of terms over recorded signals (component ids, in MU) and
problem time ``t``:

========  ==============================================
integral  ∫ expr dt (trapezoid over the recorded samples)
peak      max over time of expr
final     expr at the last sample
rms       √(mean of expr²)
========  ==============================================

Expressions are parsed safely (:mod:`hybridsim.tape.expressions`); names must be
patch component ids (they are recorded for the optimiser) or ``t``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tape.expressions import Expr, parse
from .spec import IndexTerm


@dataclass
class PerformanceIndex:
    terms: list[IndexTerm]
    exprs: list[Expr]

    @classmethod
    def build(cls, terms: list[IndexTerm], known: list[str], file: str | None = None) -> "PerformanceIndex":
        exprs = [parse(t.expression, known=list(known) + ["t"], file=file, place=t.place,
                       what=f"index term '{t.kind}'") for t in terms]
        return cls(terms, exprs)

    @property
    def names(self) -> list[str]:
        """Signals the index reads (to be recorded)."""
        out: list[str] = []
        for e in self.exprs:
            out += [n for n in sorted(e.names) if n != "t" and n not in out]
        return out

    def evaluate(self, t: np.ndarray, series: dict[str, np.ndarray]) -> np.ndarray:
        """J for each run: ``series[name]`` has shape (runs, samples), ``t`` (samples,)."""
        runs = next(iter(series.values())).shape[0] if series else 1
        env = dict(series)
        env["t"] = np.broadcast_to(t, (runs, t.shape[0]))
        total = np.zeros(runs)
        for term, expr in zip(self.terms, self.exprs):
            y = np.broadcast_to(np.asarray(expr(env), dtype=float), (runs, t.shape[0]))
            if term.kind == "integral":
                v = np.trapezoid(y, t, axis=1) if t.shape[0] > 1 else np.zeros(runs)
            elif term.kind == "peak":
                v = y.max(axis=1)
            elif term.kind == "final":
                v = y[:, -1]
            else:
                v = np.sqrt(np.mean(y ** 2, axis=1))
            total += term.weight * v
        return total

    def breakdown(self, t: np.ndarray, series: dict[str, np.ndarray]) -> list[tuple[str, float]]:
        """Each term's weighted contribution for a single run."""
        out = []
        for term, expr in zip(self.terms, self.exprs):
            single = PerformanceIndex([term], [expr])
            out.append((f"{term.kind}({term.expression})×{term.weight:g}",
                        float(single.evaluate(t, series)[0])))
        return out
