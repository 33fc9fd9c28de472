"""The chunked straight-line kernel passes a chunk the arrays it only indexes by a literal as
data pointers (``codegen._pointer_args``), and changes no bit of any trace by it.

What could be wrong: an array a helper receives whole, or indexes by an expression, taken for a
pointer (the kernel would not compile, or read the wrong element); a name that only ends like
an argument (``dx`` for ``x``) counted as its use; the pointer path not taken at all (the chunk
compiled with array arguments, or twice); a different trace from the unchunked and table
kernels."""
from __future__ import annotations

import math
import re

import numpy as np

from conftest import make_patch, set_chunk_size
from hybridsim.machine import AnalogConsole
from hybridsim.machine import kernel as kernel_mod
from hybridsim.machine.codegen import _pointer_args, straight_line_source
from hybridsim.machine.layout import Layout
from numba.core import types


def _ring(stages: int) -> list[dict]:
    """A ring of damped oscillators (benchmarks/growth.py's family): linear, no sampled element."""
    comps = []
    for i in range(stages):
        j = (i - 1) % stages
        comps += [
            {"id": f"v{i}", "type": "integrator", "ic": 0.0, "inputs": [f"kx{i}", f"kc{i}", f"kn{i}"]},
            {"id": f"x{i}", "type": "integrator", "ic": round(0.5 * math.cos(i), 4), "inputs": [f"n{i}"]},
            {"id": f"n{i}", "type": "inverter", "inputs": [f"v{i}"]},
            {"id": f"kx{i}", "type": "pot", "setting": 0.9, "input": f"x{i}"},
            {"id": f"kc{i}", "type": "pot", "setting": 0.2, "input": f"v{i}"},
            {"id": f"kn{i}", "type": "pot", "setting": 0.05, "input": f"x{j}"},
        ]
    return comps


def test_only_arrays_indexed_by_a_literal_are_pointers():
    body = ["    s3 = p[4] * x[1]",
            "    a[3] = s3",
            "    s4 = pwl(s3, p, 9)",          # p whole to a pointer-taking helper: a pointer
            "    m[k + 1] = s4",               # m by an expression: an array
            "    dx[0] = s4 + a[2]"]           # dx is not a use of x
    assert _pointer_args(body) == frozenset({"x", "p", "a", "dx"})
    assert _pointer_args(["    s1 = delay_at(m, p, 3, t)", "    s2 = mono_out(m, 7, s1, t, p[2])"]) \
        == frozenset({"x", "p", "m", "a", "dx"})                                    # two in one call
    assert "p" not in _pointer_args(["    s4 = pwl((s3 + s2), p, 9)"])   # not read as an argument list
    assert "p" not in _pointer_args(["    s4 = gauss(p, 9)"])            # not a pointer-taking helper
    assert "m" not in _pointer_args(["    s4 = pwl(s3, p, 9) + m[k]"])
    assert _pointer_args(["    dx[2] = p[0] * x[10]"]) == frozenset({"x", "p", "m", "a", "dx"})
    assert _pointer_args(["    s1 = x[-1]"]) == frozenset({"p", "m", "a", "dx"})   # negative: array
    assert "x" not in _pointer_args(["    hermite_state(x, dx, 0.5)"])


def test_a_patch_with_helpers_passes_them_pointers():
    """Every kind in chunks of 5: the dfg, delay, monostable and edge helpers receive
    ``p`` and ``m`` whole, and every chunk still takes five pointers (the traces of this patch
    chunked, unchunked and table-driven are compared in tests/test_lean_pipeline.py)."""
    from test_lean_pipeline import ALL_KINDS
    patch = make_patch(*ALL_KINDS)
    src = straight_line_source(patch, Layout(patch), chunk=5)
    chunks = src[:src.index("\ndef start(")]
    for helper in ("pwl(", "delay_at(m, p, ", "delay_hermite(m, p, ", "mono_out(m, ", "edge_out(m, "):
        assert helper in chunks, helper
    calls = [ln.strip() for ln in src.splitlines() if re.match(r"    _(eval|start|stage)_\d+\(", ln)]
    assert len(calls) == 16 and all(c.count("_data(") == 5 for c in calls), calls


def test_chunked_ring_compiles_pointer_chunks_once_and_is_bit_identical(monkeypatch, tmp_path):
    patch = make_patch(*_ring(4))                                   # 24 components
    runs = {}

    def run(kind, chunk, method):
        set_chunk_size(monkeypatch, chunk)
        c = AnalogConsole(patch, step=0.01, method=method, record=list(patch.order), kernel=kind)
        st = c.run_schedule(8, 25)
        return st, c.trace().values, c.x.copy(), c

    for method in ("heun", "rk4"):     # the unchunked and table kernels from the suite's cache
        runs[("straight", method)] = run("straight", 10_000, method)
        runs[("table", method)] = run("table", 10_000, method)
    # the chunked kernel cold (one loaded from the cache has no compiled signatures to read)
    monkeypatch.setenv("HYBRIDSIM_CACHE", str(tmp_path))
    for method in ("heun", "rk4"):
        chunked = run("straight", 7, method)
        for kind in ("straight", "table"):
            other = runs[(kind, method)]
            assert other[0] == chunked[0] == 0
            np.testing.assert_array_equal(chunked[1], other[1], err_msg=f"{kind} {method}")
            np.testing.assert_array_equal(chunked[2], other[2], err_msg=f"{kind} {method}")
        assert np.ptp(chunked[1]) > 0.5                             # the ring oscillates
    mod = chunked[3].kernel.module
    chunks = [getattr(mod, n) for n in dir(mod) if n.startswith("_eval_")]
    assert len(chunks) == 4                                         # 24 components in chunks of 7
    ptr = types.CPointer(types.float64)
    for f in chunks:
        assert len(f.overloads) == 1                                # compiled once, for pointers
        (sig,) = f.signatures
        assert sig[:5] == (ptr,) * 5 and sig[5:] == (types.int64, types.float64, types.float64)


def test_sling_load_chunks_take_pointers_and_change_no_bit(monkeypatch):
    """The flagship 225-component patch (14 dfgs: ``pwl(u, p, o)`` in its chunks): every chunk
    takes five pointers, and its trace is the all-arrays chunked kernel's bit for bit."""
    from pathlib import Path

    from hybridsim.api import load_tape
    from hybridsim.digital.console import analog_from_tape
    from hybridsim.machine import codegen
    tape = load_tape(Path(__file__).resolve().parents[1] / "runtapes" / "sling_load" / "built"
                     / "sling_load_analog.yaml")
    patch = tape.patch
    assert not kernel_mod.fused_loop(patch)                          # chunked
    src = straight_line_source(patch, Layout(patch), kernel_mod.CHUNK)
    calls = [ln.strip() for ln in src.splitlines() if ln.startswith("    _eval_") or ln.startswith("    _st")]
    assert len(calls) >= 4 and "pwl(s" in src and ", p, " in src
    assert all(c.count("_data(") == 5 for c in calls), calls

    def run():
        c = analog_from_tape(tape, "straight", record=list(patch.order))
        assert c.run_schedule(40, 25) == 0
        return c.trace().values, c.x.copy()

    ptr = run()
    monkeypatch.setattr(codegen, "_pointer_args", lambda body: frozenset())   # every chunk: arrays
    arr = run()
    np.testing.assert_array_equal(ptr[0], arr[0])
    np.testing.assert_array_equal(ptr[1], arr[1])
    dfg = [n for n, cid in enumerate(patch.order) if patch.components[cid].kind == "dfg"]
    assert len(dfg) == 14 and (np.ptp(ptr[0][:, dfg], axis=0) > 1e-4).sum() >= 10   # pwl exercised
