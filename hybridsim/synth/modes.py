"""Open-loop modes of a linear model: eigenvalues, damping, frequency, dominant states.

No stabilising gain is needed: this is the analysis of ``A`` itself (seed 001
Sec. 3, Table 1).  For every eigenvalue ``λ = σ ± jω_d``:

- natural frequency ``ω_n = |λ|``, damping ``ζ = -σ / |λ|`` (undefined at λ = 0);
- participation factors ``p_k = |w_k v_k|`` (right eigenvector ``v``, left ``w``,
  normalised to sum 1): which states take part, independent of their units;
- a class: the state group (pendulum, rigid-body, rod, AFCS ...) with the largest
  share of the participation.

A complex pair is listed once (``Im λ > 0``) and numbered I, II, ... in order of
natural frequency, like Table 1.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np
import scipy.linalg

ZERO = 1e-9


@dataclass
class Mode:
    """One eigenvalue (or complex pair) with its character."""

    number: str
    eigenvalue: complex
    pair: bool
    natural_frequency: float
    damping: float | None
    dominant: list[tuple[str, float]]
    klass: str

    @property
    def damped_frequency(self) -> float:
        return abs(self.eigenvalue.imag)

    def document(self) -> dict:
        return {"mode": self.number, "real": self.eigenvalue.real, "imag": self.eigenvalue.imag,
                "pair": self.pair, "natural_frequency": self.natural_frequency,
                "damping": self.damping, "class": self.klass,
                "dominant": [{"state": s, "participation": p} for s, p in self.dominant]}


def roman(n: int) -> str:
    out = ""
    for value, sym in ((1000, "M"), (900, "CM"), (500, "D"), (400, "CD"), (100, "C"), (90, "XC"),
                       (50, "L"), (40, "XL"), (10, "X"), (9, "IX"), (5, "V"), (4, "IV"), (1, "I")):
        while n >= value:
            out += sym
            n -= value
    return out


def modes(A: np.ndarray, states: Sequence[str], classes: Mapping[str, Sequence[str]] | None = None,
          top: int = 3) -> list[Mode]:
    """The modes of ``A`` (states named), classified by the state groups ``classes``."""
    A = np.asarray(A, float)
    lam, W, V = scipy.linalg.eig(A, left=True, right=True)
    out = []
    for k in range(lam.size):
        l = complex(lam[k])
        if l.imag < -ZERO * max(1.0, abs(l)):
            continue                                     # listed with its conjugate
        v, w = V[:, k], W[:, k]
        p = np.abs(np.conj(w) * v)
        p = p / p.sum() if p.sum() > 0 else p
        order = np.argsort(-p)
        dominant = [(states[i], float(p[i])) for i in order[:top] if p[i] > 0.02]
        klass = "-"
        if classes:
            share = {c: float(sum(p[states.index(s)] for s in members if s in states))
                     for c, members in classes.items()}
            klass = max(share, key=share.get) if max(share.values()) > 0 else "-"
        wn = abs(l)
        zeta = None if wn < ZERO else -l.real / wn
        out.append(Mode("", l, abs(l.imag) > ZERO * max(1.0, wn), wn, zeta, dominant, klass))
    out.sort(key=lambda m: (m.natural_frequency, m.eigenvalue.real))
    for i, m in enumerate(out, 1):
        m.number = roman(i)
    return out


def of_class(ms: Sequence[Mode], klass: str, pairs_only: bool = True) -> list[Mode]:
    return [m for m in ms if m.klass == klass and (m.pair or not pairs_only)]


def modes_over(path, constants: Mapping[str, float] | None, name: str, values: Sequence[float],
               progress=None) -> list[dict]:
    """The modes of an operating-point file for each value of the constant ``name`` (the
    other ``constants`` held): per value ``{"value", "modes", "expected"}``;
    ``progress()`` after each."""
    from .linearize import trim_and_linearize
    from .operating_point import load_operating_point
    rows = []
    for v in values:
        point = load_operating_point(path, {**dict(constants or {}), name: v})
        lin = trim_and_linearize(point)[1]
        rows.append({"value": v, "modes": modes(lin.A, lin.states, point.classes or lin.partition),
                     "expected": point.expected_values()})
        if progress:
            progress()
    return rows

