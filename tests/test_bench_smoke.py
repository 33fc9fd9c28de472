"""Smoke test of the benchmark harness (no timed assertions) and of the C emitter."""
from __future__ import annotations

import json

import numpy as np
import pytest

from hybridsim import bench
from hybridsim.cli import main
from hybridsim.digital.console import analog_from_tape
from hybridsim.machine import c_emitter
from hybridsim.tape.runtape import load_tape

from conftest import ROOT, RUNTAPES


def test_quick_harness_on_a_tiny_tape(tmp_path):
    code = main(["bench", "--quick", "--root", str(ROOT), "--tapes", str(RUNTAPES / "harmonic.yaml"),
                 "--out", str(tmp_path), "--no-reference", "--no-subprocess"])
    assert code == 0
    res = json.loads((tmp_path / "results.json").read_text())
    row = res["tapes"][0]
    assert "error" not in row, row
    assert row["steps"] > 0 and row["ns_per_step"] > 0 and row["time_scale"] > 0
    assert row["python_ns_per_step"] > 0
    assert {t["key"] for t in res["targets"]} == set(bench.TARGETS)
    md = (tmp_path / "RESULTS.md").read_text()
    assert "harmonic.yaml" in md and "## Targets" in md and "Machine:" in md


def test_interpreted_kernel_gives_the_compiled_trace():
    tape = load_tape(RUNTAPES / "lorenz.yaml")
    a = analog_from_tape(tape)
    from hybridsim.machine.kernel import METHODS
    run_steps = bench.interpreted_kernel(tape.patch, a.layout)
    n = 300
    x, m, v = a.x.copy(), a.m.copy(), a.v.copy()
    rec_t = np.zeros(n + 2)
    rec_v = np.zeros((n + 2, len(a._rec_idx)))
    cnt = np.zeros(2, dtype=np.int64)
    run_steps(x, a.p.copy(), m, v, a._w.copy(), a.kernel.prog, 0, n, True, a.step, METHODS[a.method],
              a._rec_idx, a.record_every, rec_t, rec_v, cnt, a._watch, a.threshold, a.ovl_t.copy(),
              a.ovl_peak.copy(), False)
    a.operate(n, final=True)
    np.testing.assert_array_equal(rec_v[:cnt[0]], a.trace().values)


@pytest.mark.skipif(c_emitter.find_compiler() is None, reason="no C compiler")
@pytest.mark.parametrize("name", ["mathieu", "bouncing_ball", "vanderpol"])
def test_c_without_fma_is_bit_identical_to_numba(name):
    tape = load_tape(RUNTAPES / f"{name}.yaml")
    a = analog_from_tape(tape)
    ids, table, scale = tape.dac_arrays()
    n_int, spi = min(tape.run.n_intervals, 50), tape.run.steps_per_interval
    a.run_schedule(n_int, spi, ids, table, scale)
    ck = c_emitter.CKernel(tape.patch, c_emitter.FLAGS_NO_FMA)
    r = ck.run_schedule(a, n_int, spi, ids, table, scale)
    assert r.status == 0
    np.testing.assert_array_equal(r.values, a.trace().values)
    np.testing.assert_array_equal(r.t, a.trace().t)
    assert ck.relay_switches(r) == a.relay_switches()


@pytest.mark.skipif(c_emitter.find_compiler() is None, reason="no C compiler")
def test_c_covers_every_element_kind():
    from test_kernels import _patch_for_kinds
    from hybridsim.machine import AnalogConsole
    patch = _patch_for_kinds()
    a = AnalogConsole(patch, step=0.005, record=list(patch.order))
    a.run_schedule(4, 200)
    r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 4, 200)
    np.testing.assert_array_equal(r.values, a.trace().values)


def test_bench_writes_beside_not_over_the_committed_results(tmp_path, capsys):
    """Without --out, results go to benchmarks/out/ under the root; --publish with --quick
    is refused (a smoke run's figures are never published)."""
    import shutil
    root = tmp_path / "proj"
    (root / "runtapes").mkdir(parents=True)
    (root / "patchboards").mkdir()
    shutil.copy(RUNTAPES / "harmonic.yaml", root / "runtapes")
    shutil.copy(ROOT / "patchboards" / "harmonic.yaml", root / "patchboards")
    (root / "benchmarks").mkdir()
    (root / "benchmarks" / "results.json").write_text("committed")
    code = main(["bench", "--quick", "--root", str(root), "--no-reference", "--no-subprocess"])
    assert code == 0
    assert (root / "benchmarks" / "results.json").read_text() == "committed"
    assert json.loads((root / "benchmarks" / "out" / "results.json").read_text())["quick"] is True
    assert main(["bench", "--quick", "--publish", "--root", str(root)]) == 2
    assert "--publish" in capsys.readouterr().err
