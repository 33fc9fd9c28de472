"""hybridsim sweep: results against the exact solution, seeded and order-independent
samples, bit-identical chunking and Dask cluster, the command line, Ctrl-C, bad input."""
from __future__ import annotations

import csv
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import hybridsim as hs
from hybridsim.cli import main
from hybridsim.errors import InputError

ROOT = Path(__file__).resolve().parent.parent
HARMONIC = ROOT / "runtapes" / "harmonic.yaml"
DAMPED = ROOT / "runtapes" / "damped.yaml"


def test_grid_over_ics_and_pots_matches_the_exact_solution():
    spec = {"mode": "grid", "vary": [{"ic": "x", "values": [0.2, 0.4, 0.6]},
                                     {"pot": "kx", "values": [0.25, 1.0]}], "traces": ["x"]}
    res = hs.sweep(HARMONIC, spec)
    assert res.values.shape == (6, 2) and res.done.all()
    x0, w = res.values[:, 0], np.sqrt(res.values[:, 1])
    np.testing.assert_allclose(res.columns["final.x"], x0 * np.cos(20 * w), atol=1e-7)
    np.testing.assert_allclose(res.columns["final.v"], -x0 * w * np.sin(20 * w), atol=1e-7)
    np.testing.assert_allclose(res.columns["peak.x"], x0, atol=1e-6)
    np.testing.assert_allclose(res.traces[:, :, 0], x0[:, None] * np.cos(w[:, None] * res.t[None, :]), atol=1e-7)


def test_monte_carlo_is_seeded_and_chunking_changes_nothing():
    spec = {"runs": 23, "seed": 7, "vary": [{"pot": "kc", "low": 0.05, "high": 0.5},
                                            {"ic": "x", "mean": 0.6, "sd": 0.05}],
            "index": [{"integral": "x**2"}]}
    one = hs.sweep(DAMPED, spec, chunk=23)
    cut = hs.sweep(DAMPED, spec, chunk=4)
    assert one.chunks == 1 and cut.chunks == 6
    rng = np.random.default_rng(7)
    expect = np.stack([rng.uniform(0.05, 0.5, 23), rng.normal(0.6, 0.05, 23)], axis=1)
    assert np.array_equal(one.values, expect)
    for k in one.columns:
        assert np.array_equal(one.columns[k], cut.columns[k]), k
    # J = ∫x² dt: against the trapezoid of the same run done by hs.run
    r = hs.run(DAMPED, unpaced=True, set={"kc": float(one.values[3, 0]), "ic.x": float(one.values[3, 1])})
    assert one.columns["J"][3] == pytest.approx(np.trapezoid(r.trace["x"] ** 2, r.t), rel=1e-12)


def test_dask_cluster_is_bit_identical_with_one_local_batch():
    pytest.importorskip("distributed")
    spec = {"runs": 12, "seed": 3, "vary": [{"pot": "kc", "low": 0.05, "high": 0.5},
                                            {"dac": "nope", "low": 0.9, "high": 1.1}]}
    with pytest.raises(InputError, match="not a DAC with a table"):
        hs.sweep(DAMPED, spec)
    spec["vary"].pop()
    spec["traces"] = ["x"]
    local = hs.sweep(DAMPED, spec, chunk=12)
    dist = hs.sweep(DAMPED, spec, engine="dask", workers=2, chunk=5)
    assert dist.engine == "dask" and dist.chunks == 3 and dist.done.all()
    for k in local.columns:
        assert np.array_equal(local.columns[k], dist.columns[k]), k
    assert np.array_equal(local.traces, dist.traces)


def test_dac_scale_factors_on_the_reentry_tape_and_relay_switch_counts():
    tape = hs.load_tape(ROOT / "runtapes" / "reentry_ref.yaml", set={"run.length": 20.0})
    spec = {"mode": "grid", "vary": [{"dac": "a_0_0", "values": [1.0, 0.0]}]}
    res = hs.sweep(tape, spec)
    assert any(k.startswith("switches.") for k in res.columns)
    # factor 1 is the tape as it is: the same finals as a plain run
    r = hs.run(tape, unpaced=True)
    for nm in r.trace.names:
        assert res.columns[f"final.{nm}"][0] == r.trace[nm][-1]
    assert res.columns["final.du"][1] != res.columns["final.du"][0]


def test_command_line_writes_the_table_traces_and_summary(tmp_path):
    code = main(["sweep", str(DAMPED), "--vary", "kc=0.1:0.5:3", "--vary", "ic.x=0.5,0.7", "--mode", "grid",
                 "--local", "--trace", "x", "--out", str(tmp_path), "--quiet"])
    assert code == 0
    rows = list(csv.DictReader(open(tmp_path / "damped_sweep.csv")))
    assert len(rows) == 6 and [float(r["kc"]) for r in rows] == pytest.approx([0.1, 0.1, 0.3, 0.3, 0.5, 0.5])
    data = json.loads((tmp_path / "damped_sweep.json").read_text())
    assert data["runs_done"] == 6 and data["status"] == "completed"
    npz = np.load(tmp_path / "damped_sweep_traces.npz")
    assert npz["x"].shape[0] == 6 and npz["x"][1, 0] == 0.7
    assert (tmp_path / "damped_sweep.png").stat().st_size > 0


def test_ctrl_c_keeps_what_finished(tmp_path):
    cmd = [sys.executable, "-m", "hybridsim.cli", "sweep", str(DAMPED), "--vary", "kc=0.05:0.5",
           "--runs", "400000", "--chunk", "20", "--local", "--quiet", "--out", str(tmp_path)]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(8)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    data = json.loads((tmp_path / "damped_sweep.json").read_text())
    assert data["status"] == "interrupted" and data["runs_done"] < 400000
    rows = list(csv.DictReader(open(tmp_path / "damped_sweep.csv")))
    assert len(rows) == data["runs_done"] and data["runs_done"] % 20 == 0


def _descendants(pid: int) -> set[int]:
    import psutil
    try:
        return {c.pid for c in psutil.Process(pid).children(recursive=True)}
    except psutil.NoSuchProcess:
        return set()


def _is_worker(pid: int) -> bool:
    """A worker process of a LocalCluster (started by multiprocessing's spawn)."""
    import psutil
    try:
        return "spawn_main" in " ".join(psutil.Process(pid).cmdline())
    except psutil.Error:
        return False


def test_ctrl_c_during_a_dask_sweep_keeps_what_finished_and_leaves_no_worker(tmp_path):
    """SIGINT to the command line while a 2-worker LocalCluster runs: exit 130, the finished
    chunks written and said, and every process the cluster started gone."""
    pytest.importorskip("distributed")
    psutil = pytest.importorskip("psutil")
    runs = 100000   # ~25 CPU seconds a worker: 2000 tasks of 50 runs
    cmd = [sys.executable, "-m", "hybridsim.cli", "sweep", str(DAMPED), "--vary", "kc=0.05:0.5",
           "--runs", str(runs), "--chunk", "50", "--workers", "2", "--quiet", "--out", str(tmp_path)]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen: set[int] = set()
    t0 = time.monotonic()
    while time.monotonic() - t0 < 120 and p.poll() is None:   # the two worker processes started
        seen |= _descendants(p.pid)
        if sum(_is_worker(q) for q in seen) >= 2:
            break
        time.sleep(0.2)
    workers = {q for q in seen if _is_worker(q)}
    assert len(workers) >= 2

    def busy(q: int) -> float:   # CPU seconds of a worker (its imports take ~2-3 s)
        try:
            c = psutil.Process(q).cpu_times()
            return c.user + c.system
        except psutil.Error:
            return 0.0
    t1 = time.monotonic()        # let chunks finish on the workers: ~4 CPU seconds each of the
    while time.monotonic() - t1 < 60 and min(busy(q) for q in workers) < 4.0:   # ~30 in all
        seen |= _descendants(p.pid)
        time.sleep(0.5)
    assert p.poll() is None, "the sweep ended before it could be interrupted"
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err[-2000:]
    data = json.loads((tmp_path / "damped_sweep.json").read_text())
    done = data["runs_done"]
    assert data["status"] == "interrupted" and 0 < done < runs and done % 50 == 0
    rows = list(csv.DictReader(open(tmp_path / "damped_sweep.csv")))
    assert len(rows) == done
    assert f"sweep interrupted: {done} of {runs} runs" in out
    # no stray worker process: everything the cluster started has ended
    t2 = time.monotonic()
    left = seen
    while time.monotonic() - t2 < 30:
        left = {q for q in seen if psutil.pid_exists(q) and psutil.Process(q).status() != psutil.STATUS_ZOMBIE}
        if not left:
            break
        time.sleep(0.5)
    assert not left, f"{len(left)} of {len(seen)} processes left ({len(workers)} workers seen)"


@pytest.mark.parametrize("spec, says", [
    ({}, "vary"),
    ({"vary": []}, "varies nothing"),
    ({"vary": [{"pot": "kc"}]}, "needs one of"),
    ({"vary": [{"pot": "kc", "low": 0.2, "high": 1.5}]}, "outside 0"),
    ({"vary": [{"pot": "kc", "low": float("nan"), "high": 0.5}]}, "finite"),
    ({"vary": [{"pot": "kc", "low": 0.1, "high": 1e300}]}, "finite"),
    ({"vary": [{"pot": "nope", "low": 0.1, "high": 0.5}]}, "no pot"),
    ({"vary": [{"param": "x.nope", "values": [1]}]}, "no parameter"),
    ({"vary": [{"pot": "kc", "values": [0.1]}], "runs": "many"}, "whole number"),
    ({"vary": [{"pot": "kc", "values": [0.1]}], "runs": 10 ** 9}, "whole number"),
    ({"vary": [{"pot": "kc", "values": [0.1]}], "colour": 1}, "colour"),
    ({"vary": [{"pot": "kc", "low": 0.1, "high": 0.5, "n": 10 ** 6}], "mode": "grid"}, "grid points"),
    ({"vary": [{"pot": "kc", "mean": 0.3, "sd": 0.1}], "mode": "grid"}, "normal"),
    ({"vary": [{"pot": "kc", "values": [0.1]}, {"pot": "kc", "values": [0.2]}]}, "twice"),
    ({"vary": [{"pot": "kc", "values": [0.1]}], "mode": "both"}, "grid or monte_carlo"),
])
def test_bad_sweep_sections(spec, says):
    with pytest.raises(InputError, match=says):
        hs.sweep(DAMPED, spec)


def test_bad_command_lines(capsys):
    assert main(["sweep", str(DAMPED), "--local"]) == 2
    assert "no 'sweep:' section" in capsys.readouterr().err
    assert main(["sweep", str(DAMPED), "--vary", "kc=lots", "--local"]) == 2
    assert "--vary" in capsys.readouterr().err
    assert main(["sweep", str(ROOT / "runtapes" / "digital_attitude.yaml"), "--vary", "ic.x=0:1", "--local"]) == 2


def test_bad_counts_on_the_command_line(capsys):
    for flag in ("--workers", "--chunk", "--runs"):
        assert main(["sweep", str(DAMPED), "--vary", "kc=0.1:0.2", flag, "0"]) == 2
        assert flag in capsys.readouterr().err


def test_a_tapes_sweep_section_from_the_command_line(tmp_path):
    tape = ROOT / "examples" / "sweep_damped.yaml"
    assert main(["sweep", str(tape), "--runs", "30", "--local", "--quiet", "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "sweep_damped_sweep.json").read_text())
    t = data["table"]
    assert data["runs_done"] == 30 and set(t["v.rate"]) <= {0.9, 1.0, 1.1}
    # min.x is the first overshoot's trough: for every run, between -x0 and 0
    assert all(-x0 <= m < 0 for m, x0 in zip(t["min.x"], t["ic.x"]))
    assert all(j > 0 for j in t["J"])
