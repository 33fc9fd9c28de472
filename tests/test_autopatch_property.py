"""Property: any stable linear system x' = A x + B u(t) with a table-driven input, patched
automatically, agrees with scipy within 0.1 % of full scale (the dynamic check) and passes
its static check.  A handful of examples (one table-driven kernel serves them all, so no
example compiles)."""
from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hybridsim.checks.setup import setup_machine
from hybridsim.digital.console import analog_from_tape
from hybridsim.tape.build import build_tape
from hybridsim.tape.runtape import load_tape


def stable_system(n: int, m: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sparse A with a dominant negative diagonal (stable by Gershgorin), sparse B, ICs."""
    rng = np.random.default_rng(seed)
    A = np.zeros((n, n))
    d = rng.uniform(0.5, 2.0, n)
    for i in range(n):
        A[i, i] = -d[i]
        others = [j for j in range(n) if j != i]
        k = min(len(others), int(rng.integers(0, 3)))
        cols = rng.choice(others, size=k, replace=False) if k else []
        for j in cols:
            A[i, j] = rng.uniform(-1.0, 1.0) * 0.8 * d[i] / max(k, 1)
    B = np.zeros((n, m))
    for j in range(m):
        rows = rng.choice(n, size=int(rng.integers(1, min(n, 3) + 1)), replace=False)
        B[rows, j] = rng.uniform(-2.0, 2.0, len(rows))
    x0 = rng.uniform(-1.0, 1.0, n)
    return A, B, x0


def _num(v: float) -> str:
    return repr(float(v))


def write_linear_problem(path, A, B, x0, seed: int) -> None:
    n, m = B.shape
    rng = np.random.default_rng(seed + 1)
    t = np.linspace(0.0, 3.0, 7)
    lines = ["problem: 1", "name: random linear system", "patch: auto", "states:"]
    lines += [f"  x{i}: {{ic: {_num(x0[i])}}}" for i in range(n)]
    lines.append("coefficients:")
    for j in range(m):
        vals = rng.uniform(-1.0, 1.0, len(t))
        lines.append(f"  u{j}: {{time: [{', '.join(_num(v) for v in t)}], values: [{', '.join(_num(v) for v in vals)}]}}")
    lines.append("equations:")
    for i in range(n):
        terms = [f"{_num(A[i, j])}*x{j}" for j in range(n) if A[i, j] != 0.0]
        terms += [f"{_num(B[i, j])}*u{j}" for j in range(m) if B[i, j] != 0.0]
        lines.append(f"  x{i}: \"{' + '.join(terms)}\"")
    lines += ["time_scale: 10",
              "run: {length: 3.0, step: 0.005, interrupt: 0.05, method: rk4, record_every: 10, kernel: table}",
              "static_check: {ics: test, tolerance: 0.001}",
              "dynamic_check: {tolerance: 0.1, coefficients: stairstep}",
              "tape: t.yaml"]
    path.write_text("\n".join(lines) + "\n")


@settings(max_examples=4, deadline=None, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(n=st.integers(2, 20), m=st.integers(1, 3), seed=st.integers(0, 2**31 - 1))
def test_random_stable_linear_systems_agree_with_scipy(tmp_path_factory, n, m, seed):
    d = tmp_path_factory.mktemp("lin")
    A, B, x0 = stable_system(n, m, seed)
    p = d / "p.yaml"
    write_linear_problem(p, A, B, x0, seed)
    res = build_tape(p)
    ap = res.autopatch
    assert ap.counts["integrator"] == n
    # the input terms of a row are one time-varying coefficient on the reference: one DAC per
    # row of B with an entry; one pot per entry of A unless it is a plain wire
    assert ap.counts.get("dac", 0) == int(np.count_nonzero(np.any(B != 0, axis=1)))
    assert ap.counts.get("pot", 0) <= int(np.count_nonzero(A))
    tape = load_tape(res.tape_path)
    rep = setup_machine(tape, analog_from_tape(tape), None)
    assert rep.static.passed, rep.static.failed_ids
    assert rep.dynamic.passed, rep.dynamic.errors
    assert max(rep.dynamic.errors.values()) <= 0.1
