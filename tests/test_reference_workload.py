"""The benchmark reference workload (../shared/benchmarks/reference-workload.md), built as a
tape of the project's own format, checked against the figures the spec gives — computed there
by other code, so an independent reference for the patch, its scaling and the kernel."""
from __future__ import annotations

import numpy as np
import pytest

from hybridsim import bench
from hybridsim.digital.console import analog_from_tape
from hybridsim.tape.runtape import load_tape

from conftest import ROOT, RUNTAPES

TAPE = RUNTAPES / "reentry_ref.yaml"


def _run(method: str):
    tape = load_tape(TAPE)
    if method == "euler":
        tape.run.method, tape.run.step, tape.run.record_every = "euler", 1e-4, 10000
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    assert a.run_schedule(tape.run.n_intervals, tape.run.steps_per_interval, ids, table, scale) == 0
    return tape, a


def test_tape_is_the_spec():
    tape = load_tape(TAPE)
    assert tape.run.n_intervals == 395 and tape.run.steps_per_interval == 1000
    assert len(tape.patch.of_kind("integrator")) == 10
    assert len(tape.patch.of_kind("dac")) == 43 and len(tape.dacs) == 43
    assert len(tape.patch.of_kind("relay")) == 3 and len(tape.patch.of_kind("limiter")) == 1
    # the tables as loaded from the CSV are the spec's, and every DAC stays within full scale
    _, phys = bench.coefficient_tables()
    ids, table, scale = tape.dac_arrays()
    np.testing.assert_array_equal(table, phys[:395])
    assert np.abs(table * scale).max() <= 1.0


def test_generated_files_are_up_to_date(tmp_path):
    bench.write_reference_files(tmp_path)
    for rel in ("patchboards/reentry_ref.yaml", "runtapes/reentry_ref.yaml", "runtapes/reentry_ref_tables.csv"):
        assert (tmp_path / rel).read_text() == (ROOT / rel).read_text(), rel


def test_rk4_switch_counts_bound_and_limiter():
    _, a = _run("rk4")
    sw = a.relay_switches()
    assert (sw["jet_pitch"], sw["jet_roll"], sw["jet_yaw"]) == bench.SPEC_SWITCHES["rk4"]
    tr = a.trace()
    assert len(tr.t) == 396
    states = np.array([tr[n] for n in bench.STATE_NAMES])
    assert np.abs(states).max() <= bench.SPEC_BOUND
    lim = bench.LIMIT / bench.UMAX[3]
    assert int(np.sum(np.abs(tr["flap"]) >= lim * (1 - 1e-12))) == bench.SPEC_LIMITER_SATURATED
    assert not a.overloads()


def test_euler_switch_counts():
    _, a = _run("euler")
    sw = a.relay_switches()
    assert (sw["jet_pitch"], sw["jet_roll"], sw["jet_yaw"]) == bench.SPEC_SWITCHES["euler"]
    states = np.array([a.trace()[n] for n in bench.STATE_NAMES])
    assert np.abs(states).max() <= bench.SPEC_BOUND


def test_plain_python_loop_agrees_with_the_kernel_for_one_interval():
    tape = load_tape(TAPE)
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    a.run_schedule(2, 1000, ids, table, scale)
    tr = a.trace()
    _, x = bench.python_reference_loop(2)
    got = np.array([tr[n] for n in bench.STATE_NAMES]).T
    # not bit-identical: the patch's DACs quantise to 32 bits (2**-31 MU) and the coefficients
    # above full scale go in as (c/10)·10 on gain-10 inputs; the loop uses c exactly
    np.testing.assert_allclose(got, x, rtol=0, atol=1e-8)


def test_batch_run0_is_the_nominal_run():
    tape = load_tape(TAPE)
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    f = bench.batch_factors(3)
    assert np.all(f[0] == 1.0) and np.all((f[1:] >= 0.5) & (f[1:] <= 1.5))
    rows = []
    for r in range(3):
        for pid, v in bench.reference_pot_settings(f[r]).items():
            a.set_pot(pid, v)
        rows.append(a.p.copy())
    res = a.run_batch(np.array(rows), 5, 1000, dac_ids=ids, dac_tables=table, dac_scale=scale)
    for pid, v in bench.reference_pot_settings().items():
        a.set_pot(pid, v)
    a.reset()
    a.run_schedule(5, 1000, ids, table, scale)
    assert res.relay_switches(0) == a.relay_switches()
    np.testing.assert_array_equal(res.trace(0).values, a.trace().values)
