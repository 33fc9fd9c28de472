"""The lean compiler pipeline and the shared chunks change no bit of any trace.

Every generated function is compiled by :class:`hybridsim.machine.pipeline.KernelCompiler`
(numba's nopython pipeline without SSA reconstruction and the passes the generated source
never needs); the chunked kernel shares one function per chunk between step start and stage.
The fused loop (lean pipeline) must give traces, lamps (first time, peak), stop points,
sampled memory and final state equal bit for bit to the table kernel (numba's own pipeline),
to the chunked kernel and to the patch's C without FMA, for every method and every
component kind; a difference of one ulp fails."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import RELAY_OSCILLATOR_CORE, make_patch, set_chunk_size
from hybridsim.machine import AnalogConsole, c_emitter
from hybridsim.machine.codegen import straight_line_source
from hybridsim.machine.layout import Layout

H = 0.01

#: Every element kind the fused loop writes (no located one: tests/test_fused_located.py has those):
#: an oscillator x/v driven by a relay with hysteresis, through limiter, deadband, switch,
#: track-and-hold, Lagrange and Hermite delays, multiplier, divider, square root, dfg, noise,
#: functions of time, logic (comparators, and/or/not, flip-flop, monostable, edges) and an
#: integrator with hold, reset and load ports; small gains keep it bounded, so every element
#: is live for the whole run.
ALL_KINDS = [
    *(dict(c) for c in RELAY_OSCILLATOR_CORE),
    {"id": "dl2", "type": "delay", "input": "nv", "time": 0.05, "initial": 0.1},
    {"id": "dl3", "type": "delay", "input": "x", "time": 0.07},
    {"id": "dh", "type": "delay", "input": "v", "time": 0.03},
    {"id": "r", "type": "reference", "value": 0.5},
    {"id": "ab", "type": "abs", "input": "x"},
    {"id": "sg", "type": "sign", "input": "v"},
    {"id": "mn", "type": "min", "a": "x", "b": "dl2"},
    {"id": "mx", "type": "max", "a": "v", "b": "dl3"},
    {"id": "sa", "type": "summer", "inputs": ["ab", "r"]},
    {"id": "dv", "type": "divider", "x": "x", "y": "sa"},
    {"id": "sq", "type": "sqrt", "input": "x"},
    {"id": "f", "type": "dfg", "input": "x", "x": [-1, 0, 1], "y": [-0.5, 0.1, 0.9]},
    {"id": "n", "type": "noise", "amplitude": 0.05, "interval": 0.02, "seed": 3},
    {"id": "ft", "type": "function", "scale": 2, "expr": "sin(3*t)"},
    {"id": "ad", "type": "adc", "input": "ft"},
    {"id": "c2", "type": "comparator", "inputs": ["v"]},
    {"id": "an", "type": "and", "a": "cmp", "b": "c2"},
    {"id": "orr", "type": "or", "a": "cmp", "b": "c2"},
    {"id": "nt", "type": "not", "input": "an"},
    {"id": "ff", "type": "flipflop", "set": "an", "reset": "nt"},
    {"id": "mo", "type": "monostable", "input": "orr", "width": 0.15},
    {"id": "ed", "type": "edge", "input": "mo", "rising": 0},
    {"id": "er", "type": "edge", "input": "ff"},
    {"id": "s", "type": "summer", "inputs": ["sw", "th", "m", "f", "n", "dv", "sq", "mn", "mx", "sg", "ad",
                                            "dh", "ff"]},
    {"id": "d", "type": "dac", "input": "s", "value": 0.5, "bits": 12},
    {"id": "hx", "type": "integrator", "inputs": ["th"], "hold": "cmp"},
    {"id": "y", "type": "integrator", "ic": 0.2, "inputs": ["mo", "d"], "load": "ed", "load_value": "r",
     "reset": "er"}]

#: A value that goes infinite: q = 1/db(u), db a deadband of half-width 0.05 (exactly 0.0
#: inside it), u = 0.1 − 0.25 t: from t = 0.2 on q = +inf, first at a stage state (RK4's
#: half step) or a step start; the slopes are infinite there (x + 0·k would be NaN where
#: x + h·k is ±inf), and the run stops at the step start that sees it
BLOWUP = [
    {"id": "r", "type": "reference", "value": 1.0},
    {"id": "k", "type": "pot", "setting": 0.25, "input": "r"},
    {"id": "u", "type": "integrator", "ic": 0.1, "inputs": ["k"]},
    {"id": "db", "type": "deadband", "input": "u", "width": 0.05},
    {"id": "q", "type": "divider", "x": "r", "y": "db"},
    {"id": "kq", "type": "pot", "setting": 0.001, "input": "q"},
    {"id": "z", "type": "integrator", "inputs": ["kq"]},
    {"id": "w", "type": "integrator", "inputs": ["z", "u"]}]


def _run(patch, method, n_int, spi, kind="straight", chunk=None, monkeypatch=None):
    if monkeypatch is not None:
        set_chunk_size(monkeypatch, chunk or 10_000)
    c = AnalogConsole(patch, step=H, method=method, record=list(patch.order), kernel=kind)
    st = c.run_schedule(n_int, spi)
    tr = c.trace()
    return (st, tr.values, tr.t, c.ovl_t.copy(), c.ovl_peak.copy(), c.x.copy(), c.m.copy(),
            c.relay_switches())


def _c_twin(patch, method, n_int, spi):
    a = AnalogConsole(patch, step=H, method=method, record=list(patch.order))
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, n_int, spi)
    return r.status, r.values, r.t, r.ovl_t, r.ovl_peak


def _same(a, b, what):
    assert a[0] == b[0], what
    for i, name in enumerate(("values", "t", "ovl_t", "ovl_peak"), start=1):
        np.testing.assert_array_equal(a[i], b[i], err_msg=f"{what}: {name}")   # NaN == NaN


@pytest.mark.parametrize("method", ["euler", "heun", "rk4"])
def test_every_kind_the_fused_loop_is_bit_identical_to_the_table_kernel_and_c(method, monkeypatch):
    patch = make_patch(*ALL_KINDS)
    n_int, spi = 12, 25
    fused = _run(patch, method, n_int, spi, monkeypatch=monkeypatch)
    table = _run(patch, method, n_int, spi, kind="table")
    # the run exercised the sampled elements (not a trivially constant trace)
    tr = dict(zip(patch.order, fused[1].T))
    assert fused[0] == 0 and sum(fused[7].values()) > 0          # the relay switched
    assert 0.0 < tr["mo"].mean() < 1.0 and 0.0 < tr["cmp"].mean() < 1.0
    assert np.ptp(tr["th"]) > 0.1 and np.ptp(tr["y"]) > 0.0
    _same(fused, table, "table")
    np.testing.assert_array_equal(fused[5], table[5], err_msg="table: final state")
    assert fused[7] == table[7], "table"
    if c_emitter.find_compiler():
        _same(fused, _c_twin(patch, method, n_int, spi), "C without FMA")


@pytest.mark.parametrize("method", ["heun", "rk4"])
def test_a_stage_that_goes_infinite_stops_where_the_table_kernel_stops(method, monkeypatch):
    patch = make_patch(*BLOWUP)
    fused = _run(patch, method, 10, 5, monkeypatch=monkeypatch)
    table = _run(patch, method, 10, 5, kind="table")
    assert fused[0] == 2                                  # a non-finite value stops the run
    # |u| ≤ 0.05 from t = 0.2: the run stops within a step of it
    assert 0.19 - 1e-12 <= fused[2][-1] <= 0.21 + 1e-12
    _same(fused, table, "table")
    np.testing.assert_array_equal(fused[5], table[5], err_msg="table: final state")


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_chunks_shared_between_step_start_and_stage_bit_identical(method, monkeypatch):
    # chunks of 5: the linear chunks are one function for both modes, the others two; each
    # integrator's derivative in the chunk of its last source
    patch = make_patch(*ALL_KINDS)
    src = straight_line_source(patch, Layout(patch), chunk=5)
    assert "def _start_0(" in src and "def _stage_0(" in src and "def _eval_2(" in src
    assert "def _start_2(" not in src and "_eval_2(_data(x), _data(p), _data(m), _data(w), _data(dx), k, h, t)" in src
    assert "def _deriv_" not in src and src.count("dx[") >= 4   # the derivatives in the chunks
    base = _run(patch, method, 6, 25, monkeypatch=monkeypatch)
    for chunk in (5,):
        got = _run(patch, method, 6, 25, chunk=chunk, monkeypatch=monkeypatch)
        _same(base, got, f"chunks of {chunk}")
        np.testing.assert_array_equal(base[6], got[6], err_msg=f"chunks of {chunk}: memory")


def test_a_chunk_shared_by_step_start_and_stage_compiles_once(monkeypatch, tmp_path):
    # the stage passes k as an int64 (not the literal 0, which numba compiles a second
    # variant for): every shared chunk has one compiled signature after a step-start and
    # stage call (the generic loop of a chunked kernel calls both every step).  Compiled
    # here, cold (a kernel loaded from the cache has its callees inside it, no signatures):
    # an empty kernel cache, and chunks of 6, which no other test compiles
    monkeypatch.setenv("HYBRIDSIM_CACHE", str(tmp_path))
    set_chunk_size(monkeypatch, 6)
    patch = make_patch(*ALL_KINDS)
    c = AnalogConsole(patch, step=H, method="rk4", kernel="straight")
    c.operate(3)
    mod = c.kernel.module
    shared = [getattr(mod, n) for n in dir(mod) if n.startswith("_eval_")]
    assert len(shared) >= 2
    assert all(len(f.overloads) == 1 for f in shared)
