"""The benchmark's equations limit (hybridsim/bench/limit.py): the reference workload written
by hand in C and numba.  It must integrate the same model as the patch — same relay switches,
the same states to rounding — or the ratio against it means nothing."""
from __future__ import annotations

import numpy as np
import pytest

from hybridsim import bench
from hybridsim.bench import limit
from hybridsim.digital.console import analog_from_tape
from hybridsim.machine import c_emitter
from hybridsim.tape.runtape import load_tape

from conftest import RUNTAPES

N = 12   # intervals (12 s of the 395 s workload: 12 000 RK4 steps)
no_cc = pytest.mark.skipif(c_emitter.find_compiler() is None, reason="no C compiler")


@pytest.fixture(scope="module")
def patch_run():
    tape = load_tape(RUNTAPES / "reentry_ref.yaml")
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    assert a.run_schedule(N, tape.run.steps_per_interval, ids, table, scale) == 0
    tr = a.trace()
    sw = a.relay_switches()
    return (np.array([tr[n] for n in bench.STATE_NAMES]).T,
            (sw["jet_pitch"], sw["jet_roll"], sw["jet_yaw"]))


def test_numba_version_is_the_plain_python_loop_bit_for_bit():
    """Two independent hand-written versions of the spec's algorithm, same operation order."""
    _, want = bench.python_reference_loop(2)
    got = limit.equations_rk4(2)
    np.testing.assert_array_equal(got.samples, want)


def test_numba_version_agrees_with_the_patch(patch_run):
    states, switches = patch_run
    got = limit.equations_rk4(N)
    assert got.switches == switches
    assert sum(switches) > 50          # the relays do switch in this span
    # the patch rounds differently (gain-10 inputs with scale/10, -rf*sum): 1e-8 MU allowed,
    # far below what one relay switch a step early or late would change (~1e-4 MU)
    assert np.max(np.abs(got.samples - states)) < 1e-8
    assert np.max(np.abs(got.samples - states)) > 0.0   # and it is not the patch itself


@no_cc
def test_c_without_fma_is_the_numba_version_bit_for_bit():
    got = limit.EquationsC(c_emitter.FLAGS_NO_FMA).run(3)
    np.testing.assert_array_equal(got.samples, limit.equations_rk4(3).samples)
    assert got.steps == 3000 and got.wall_seconds > 0


@no_cc
def test_c_with_fma_agrees_with_the_patch(patch_run):
    states, switches = patch_run
    got = limit.EquationsC(c_emitter.FLAGS_NATIVE).run(N)
    assert got.switches == switches
    assert np.max(np.abs(got.samples - states)) < 1e-8


def test_parameters_are_the_spec_in_machine_units():
    par = limit.parameters()
    # pitch: k = 1 s * XMAX[q]/XMAX[theta] = 1; dead band 0.5 deg / 0.2 rad; roll hysteresis 0.2 deg / 0.5
    assert par[0] == pytest.approx(1.0) and par[1] == pytest.approx(0.8 * 0.2 / 0.5)
    assert par[3] == pytest.approx(0.5 * np.pi / 180 / 0.2) and par[7] == pytest.approx(0.2 * np.pi / 180 / 0.5)
    # limiter: 2.0 alpha + 0.5 q in MU of the flap (UMAX 0.2): gains 2.0 and 0.5, limit 0.05/0.2
    assert tuple(par[9:]) == pytest.approx((2.0, 0.5, 0.25))


@no_cc
def test_harness_times_the_limit_beside_the_patch(tmp_path):
    """The harness's row for the reference tape carries ours ÷ equations limit, and the page
    says it beside ours ÷ the patch's C (no timed assertion: only that the figures are there)."""
    from rich.console import Console

    from hybridsim.bench import compare, harness, render
    from conftest import ROOT
    b = harness._Bench(ROOT, tmp_path, True, Console(file=open(tmp_path / "log", "w")), None)
    b.reps = 1
    row = compare.time_tape(b, RUNTAPES / "reentry_ref.yaml", 2)
    lim = row["equations_limit"]
    for name in ("eq_c", "eq_c_nofma", "eq_numba"):
        assert lim[name]["ratio"] > 0 and lim[name]["same_switches"], lim[name]
        assert lim[name]["max_abs_state_diff_mu"] < 1e-8
    assert lim["c_nofma_bit_identical_to_numba"] is True
    assert lim["fast"]["same_switches"] and 0 < lim["fast"]["max_abs_diff_to_exact_mu"] < 1e-12
    line = render.limit_line(row, lim)
    assert "ours ÷ the patch's C" in line and f"{lim['eq_c']['ratio']:.2f}" in line
    # the paired short rounds: every runner on the same stretches, the three ratios
    pr = lim["paired"]
    assert set(pr["ratios"]) == {"exact/eq_c", "exact/eq_c_nofma", "fast/eq_c"}
    assert all(r["pairs"] == pr["passes"] * pr["stretches"] and r["median"] > 0 for r in pr["ratios"].values())
    assert "short alternating rounds" in render.paired_line(pr)
    targets = {t["key"]: t["measured"] for t in harness.evaluate_targets({"tapes": [row]})}
    assert targets["limit_ratio"] == pr["ratios"]["exact/eq_c"]["median"]
    assert targets["limit_ratio_fast"] == pr["ratios"]["fast/eq_c"]["median"]
