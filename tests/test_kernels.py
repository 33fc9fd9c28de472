"""The compiled kernels against an independent Python evaluation, against each other,
and the machine-state invariants (snapshot/restore, batch, cache, no recompiles)."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from hybridsim.digital import DigitalConsole
from hybridsim.machine import AnalogConsole, load_patchboard
from hybridsim.machine import kernel as kernel_mod
from hybridsim.tape import load_tape

from conftest import PATCHBOARDS, RELAY_OSCILLATOR_CORE, RUNTAPES, make_patch, set_chunk_size
from reference_eval import ReferenceMachine

EXAMPLES = ["harmonic", "damped", "vanderpol", "lorenz", "bouncing_ball"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_compiled_kernel_matches_python_reference(name):
    patch = load_patchboard(PATCHBOARDS / f"{name}.yaml")
    rec = [c.id for c in patch.integrators] + [cid for cid in patch.order if patch[cid].kind != "integrator"][:3]
    h, n = 0.002, 1500
    c = AnalogConsole(patch, step=h, record=rec)
    c.operate(n, final=True)
    ref = ReferenceMachine(patch, h)
    t, v = ref.run(n, rec)
    tr = c.trace()
    np.testing.assert_array_equal(tr.t, t)
    np.testing.assert_allclose(tr.values, v, rtol=0, atol=1e-12)


def test_dac_schedule_matches_reference_stairstep():
    tape = load_tape(RUNTAPES / "mathieu.yaml")
    res = DigitalConsole(tape).run()
    ref = ReferenceMachine(tape.patch, tape.run.step)
    ids, table, scale = tape.dac_arrays()
    rows = {d: table[:, j] * scale[j] for j, d in enumerate(ids)}
    t, v = ref.run(tape.run.total_steps, tape.run.record or [], every=tape.run.record_every,
                   dac_rows=rows, steps_per_interval=tape.run.steps_per_interval)
    np.testing.assert_allclose(res.trace.values, v, rtol=0, atol=1e-12)
    # the DAC output changes only at interrupt points: cx/x is constant within an interval
    cx = res.trace["cx"] / np.where(res.trace["x"] == 0, 1, res.trace["x"])
    k = np.round(res.trace.t / tape.run.step).astype(int)
    interval = np.minimum(k // tape.run.steps_per_interval, tape.run.n_intervals - 1)
    for i in np.unique(interval)[:50]:
        vals = cx[interval == i]
        assert np.ptp(vals) < 1e-9


def _patch_for_kinds(noise: bool = True):
    """A patch using every memoryless and sampled element, to compare kernels on."""
    comps = [
        *(dict(c) for c in RELAY_OSCILLATOR_CORE),
        {"id": "f", "type": "dfg", "input": "x", "x": [-1, 0, 1], "y": [-0.5, 0.1, 0.9]},
        {"id": "n", "type": "noise", "amplitude": 0.05, "interval": 0.02, "seed": 3},
        {"id": "s", "type": "summer", "inputs": ["sw", "th", "m", "f", "n"]},
        {"id": "d", "type": "dac", "input": "s", "value": 0.5, "bits": 12},
        {"id": "hx", "type": "integrator", "inputs": ["th"], "hold": "cmp"}]
    if not noise:
        comps = [c for c in comps if c["id"] != "n"]
        next(c for c in comps if c["id"] == "s")["inputs"] = ["sw", "th", "m", "f"]
    return make_patch(*comps)


@pytest.mark.parametrize("method", ["euler", "heun", "rk4"])
def test_straight_chunked_and_table_kernels_give_identical_traces(method, monkeypatch):
    patch = _patch_for_kinds()
    rec = list(patch.order)
    traces = {}
    for kind, chunk in (("straight", None), ("table", None), ("straight", 4)):
        if chunk:
            set_chunk_size(monkeypatch, chunk)
        c = AnalogConsole(patch, step=0.005, method=method, record=rec, kernel=kind)
        c.operate(800, final=True)
        traces[(kind, chunk)] = (c.trace().values, c.relay_switches())
    base = traces[("straight", None)]
    for key, (vals, sw) in traces.items():
        np.testing.assert_array_equal(vals, base[0], err_msg=str(key))
        assert sw == base[1]


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_every_element_matches_python_reference(method):
    patch = _patch_for_kinds(noise=False)
    rec = list(patch.order)
    c = AnalogConsole(patch, step=0.005, method=method, record=rec)
    c.operate(800, final=True)
    ref = ReferenceMachine(patch, 0.005)
    ref.dac("d", 0.5)
    t, v = ref.run(800, rec, method=method)
    np.testing.assert_allclose(c.trace().values, v, rtol=0, atol=1e-12)


def test_snapshot_run_restore_run_is_bit_identical():
    patch = _patch_for_kinds()
    c = AnalogConsole(patch, step=0.005, record=list(patch.order))
    c.operate(200)
    snap = c.snapshot()
    c.operate(300, final=True)
    first = c.trace().values.copy()
    sw1 = c.relay_switches()
    c.restore(snap)
    c.operate(300, final=True)
    np.testing.assert_array_equal(c.trace().values, first)
    assert c.relay_switches() == sw1


def test_split_run_equals_one_run():
    tape = load_tape(RUNTAPES / "lorenz.yaml")
    one = DigitalConsole(tape).run(chunk_intervals=tape.run.n_intervals)
    many = DigitalConsole(tape).run(chunk_intervals=7)
    np.testing.assert_array_equal(one.trace.values, many.trace.values)
    np.testing.assert_array_equal(one.trace.t, many.trace.t)


def test_batch_equals_single_runs():
    patch = load_patchboard(PATCHBOARDS / "damped.yaml")
    c = AnalogConsole(patch, step=0.01, record=["x", "v"])
    settings = [0.05, 0.2, 0.5, 0.9]
    rows = []
    for k in settings:
        c.set_pot("kc", k)
        rows.append(c.p.copy())
    batch = c.run_batch(np.array(rows), n_intervals=10, steps_per_interval=100)
    for r, k in enumerate(settings):
        single = AnalogConsole(patch, step=0.01, record=["x", "v"], kernel=c.kernel)
        single.set_pot("kc", k)
        single.reset()
        single.run_schedule(10, 100)
        np.testing.assert_array_equal(batch.trace(r).values, single.trace().values)
    # more damping, smaller late amplitude
    late = [np.abs(batch.trace(r)["x"][-300:]).max() for r in range(len(settings))]
    assert late == sorted(late, reverse=True)


def test_changing_pots_and_dacs_never_recompiles():
    tape = load_tape(RUNTAPES / "mathieu.yaml")
    d = DigitalConsole(tape)
    d.run()
    disp = d.analog.kernel.module.run_schedule
    n_sigs = len(disp.signatures)
    d.analog.set_dac("cx", 0.2)
    d.dac_table *= 0.9
    d.run()
    patch = load_patchboard(PATCHBOARDS / "damped.yaml")
    a = AnalogConsole(patch, step=0.01)
    a.operate(10)
    a.set_pot("kc", 0.7)
    a.set_ic("x", 0.3)
    a.set_param("kx", "resolution", 0.001)
    a.reset()
    a.operate(10)
    assert len(disp.signatures) == n_sigs == 1
    assert len(a.kernel.module.run_schedule.signatures) == 1


def test_compiled_kernels_are_cached_across_processes(tmp_path):
    script = textwrap.dedent(f"""
        import json, sys
        import numpy as np
        from hybridsim.machine import AnalogConsole, load_patchboard
        p = load_patchboard({str(PATCHBOARDS / 'damped.yaml')!r})
        c = AnalogConsole(p, step=0.01)
        c.operate(10)
        c.run_batch(np.tile(c.p, (2, 1)), 2, 5)
        mod = c.kernel.module
        d = mod.run_schedule
        print(json.dumps({{"hits": sum(d.stats.cache_hits.values()), "misses": sum(d.stats.cache_misses.values()),
                          "schedules": len(d.signatures)}}))
    """)
    env = dict(os.environ, HYBRIDSIM_CACHE=str(tmp_path))
    env.pop("NUMBA_CACHE_DIR", None)     # numba's cache under tmp_path too (read below)
    import json
    first = json.loads(subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                                      text=True, check=True).stdout.strip().splitlines()[-1])
    second = json.loads(subprocess.run([sys.executable, "-c", script], env=env, capture_output=True,
                                       text=True, check=True).stdout.strip().splitlines()[-1])
    assert first["misses"] >= 1 and first["hits"] == 0
    # stepping, a schedule and a batch share one compiled run loop (no literal-typed variant)
    assert first["schedules"] == 1, first
    assert second["hits"] >= 1 and second["misses"] == 0
    assert list((tmp_path / "kernels").glob("*.py"))
    # what the disk cache holds of the kernel: the run loop is the schedule entry itself (no
    # inner _run compiled beside it), and unpaced stepping and batches neither compile nor
    # load the paced frame loop
    compiled = {f.name.split(".")[1].rsplit("-", 1)[0]
                for f in (tmp_path / "numba").rglob("hybridsim_kernel_*.nbi")}
    assert {"run_schedule", "run_batch"} <= compiled, compiled
    assert not compiled & {"_run", "run_steps", "run_paced"}, compiled


def test_batch_from_a_snapshot_continues_the_run():
    """Rows started from a mid-run state at an interrupt continue exactly like the run itself."""
    tape = load_tape(RUNTAPES / "mathieu.yaml")
    d = DigitalConsole(tape)
    a = d.analog
    ids, table, scale = tape.dac_arrays()
    a.reset()
    a.run_schedule(tape.run.n_intervals, tape.run.steps_per_interval, ids, table, scale,
                   first_interval=0, end_interval=100)
    snap = a.snapshot()
    n_rest = tape.run.n_intervals - 100
    batch = a.run_batch(np.array([snap.p, snap.p]), n_rest, tape.run.steps_per_interval,
                        x_rows=np.array([snap.x, snap.x]), m_rows=np.array([snap.m, snap.m]),
                        k0=snap.k, dac_ids=ids, dac_tables=table[100:], dac_scale=scale)
    n_before = snap.n_records
    a.run_schedule(tape.run.n_intervals, tape.run.steps_per_interval, ids, table, scale,
                   first_interval=100, end_interval=tape.run.n_intervals)
    whole = a.trace()
    for r in range(2):
        tr = batch.trace(r)
        np.testing.assert_array_equal(tr.t, whole.t[n_before:])
        np.testing.assert_array_equal(tr.values, whole.values[n_before:])


def test_large_patch_picks_the_table_kernel():
    """Above the size threshold 'auto' serves the patch with the one compiled interpreter."""
    n = kernel_mod.TABLE_THRESHOLD + 20
    comps = [{"id": "v", "type": "integrator", "inputs": ["x"]},
             {"id": "x", "type": "integrator", "ic": 0.5, "inputs": ["i0"]},
             {"id": "i0", "type": "inverter", "inputs": ["v"]}]
    for i in range(1, n):            # a long chain of unit pots and an even number of inverters
        src = f"i{i - 1}"             # after i0, so x = −∫(−v) dt as in the harmonic oscillator
        inv = i % 2 == 1
        comps.append({"id": f"i{i}", "type": "inverter" if inv else "pot",
                      **({"inputs": [src]} if inv else {"input": src, "setting": 1.0})})
    assert sum(c["type"] == "inverter" for c in comps[3:]) % 2 == 0
    comps[1]["inputs"] = [f"i{n - 1}"]
    patch = make_patch(*comps)
    c = AnalogConsole(patch, step=0.01, record=["x"])
    assert c.kernel.kind == "table"
    c.operate(300, final=True)
    tr = c.trace()
    np.testing.assert_allclose(tr["x"], 0.5 * np.cos(tr.t), atol=1e-8)
