"""A synthetic problem of any size, to time automatic patching (``hybridsim bench``).

``chain_problem(n)`` writes an ``n``-state problem (``n`` even): ``n/2`` damped oscillators
in a chain, each coupled to its neighbours by springs, every fifth one with a product
term, a few with a sine through a DFG or a limited coupling, and a table-driven force on
the first — the mix of elements a large study patch has.  Every number is chosen, not
taken from any vehicle.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def chain_problem(directory: str | Path, n: int = 100, seed: int = 7) -> Path:
    """Write the problem file (and return its path) into ``directory``."""
    if n < 2 or n % 2:
        raise ValueError("n must be an even number of states, at least 2")
    rng = np.random.default_rng(seed)
    k = n // 2
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    lines = ["problem: 1", f"name: chain of {k} oscillators ({n} states)", "patch: auto", "states:"]
    for i in range(k):
        lines.append(f"  x{i}: {{ic: {rng.uniform(-0.5, 0.5):.4f}, max: 1.0}}")
        lines.append(f"  v{i}: {{ic: 0.0, max: 2.0}}")
    lines.append("constants: {ks: 0.3, mu: 0.2}")
    t = np.linspace(0.0, 10.0, 21)
    lines.append("coefficients:")
    lines.append(f"  f: {{time: [{', '.join(f'{v:g}' for v in t)}], "
                 f"values: [{', '.join(f'{v:.3f}' for v in rng.uniform(-0.5, 0.5, len(t)))}]}}")
    lines.append("equations:")
    for i in range(k):
        w2, c = rng.uniform(0.5, 2.0), rng.uniform(0.1, 0.4)
        terms = [f"-{w2:.3f}*x{i}", f"-{c:.3f}*v{i}"]
        if i > 0:
            terms.append(f"ks*(x{i - 1} - x{i})")
        if i < k - 1:
            terms.append(f"ks*(x{i + 1} - x{i})")
        if i % 5 == 1:
            terms.append(f"-mu*x{i}*x{i}*v{i}")
        if i % 12 == 3:
            terms.append(f"-0.1*sin(x{i})")
        if i % 10 == 7:
            terms.append(f"limit(x{i - 1}, -0.2, 0.2)")
        if i == 0:
            terms.append("f")
        lines.append(f"  x{i}: \"v{i}\"")
        lines.append(f"  v{i}: \"{' + '.join(terms).replace('+ -', '- ')}\"")
    lines += ["time_scale: 10",
              "run: {length: 10.0, step: 0.01, interrupt: 0.1, method: rk4, record_every: 10}",
              "static_check: {ics: test, tolerance: 0.001}",
              "dynamic_check: {length: 2.0, tolerance: 0.1, coefficients: stairstep}",
              "tape: built.yaml"]
    path = d / f"chain{n}.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
