"""The compiled frame loop (a paced run with no Python task: run_paced in the kernel).

Invariants, not timings: the compiled loop gives the same trace, bit for bit, as the
Python interrupt loop and as the unpaced schedule (stairstep and linear-hold DACs, an
overload stop, a stop after N interrupts, Ctrl-C); an overrun is exactly a cycle over
its budget, followed by HOLD, the operator's message, a β drop and a re-anchor; the
warm-up resolves every compiled call; the compiled clock is Python's clock."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from hybridsim.digital import DigitalConsole
from hybridsim.machine.wallclock import now
from hybridsim.tape.runtape import load_tape

ROOT = Path(__file__).resolve().parent.parent
RAMP = ROOT / "runtapes" / "mathieu_ramp.yaml"     # 400 intervals of 50 steps, a linear-hold DAC
STAIR = ROOT / "runtapes" / "mathieu.yaml"         # the same with a stairstep DAC


def tape_copy(tmp_path: Path, src: Path, run_extra: str = "", pace: str = "") -> Path:
    """``src`` in tmp_path (its patch and table by absolute path), with run/pace keys added."""
    text = src.read_text(encoding="utf-8")
    text = text.replace("patchboard: ../", f"patchboard: {ROOT}/")
    text = text.replace("csv: ", f"csv: {ROOT}/runtapes/")
    text = text.replace("output: ../out/", f"output: {tmp_path}/out/")
    if run_extra:
        text = text.replace("record_every: 10}", f"record_every: 10, {run_extra}}}")
    if pace:
        text += f"pace: {pace}\n"
    p = tmp_path / src.name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.mark.parametrize("src", [RAMP, STAIR])
def test_compiled_frames_match_the_python_loop_and_the_unpaced_schedule(src):
    tape = load_tape(src)
    ref = DigitalConsole(tape, mode="unpaced").run()
    dc = DigitalConsole(tape, mode="paced", time_scale=1000)
    assert dc.compiled_frames
    dc.pace.min_time_scale = 1000           # a stall of the machine counts, but drops nothing
    paced = dc.run()
    py = DigitalConsole(tape, mode="paced", time_scale=1000)
    py.pace.min_time_scale = 1000
    py.frame_loop = "python"
    assert not py.compiled_frames
    slow = py.run()
    assert paced.extra["pace"]["design"].startswith("compiled frame loop")
    assert slow.extra["pace"]["design"].startswith("sequential")
    for res in (paced, slow):
        assert res.status == "completed" and res.steps == ref.steps == 20000
        assert np.array_equal(res.trace.t, ref.trace.t)
        assert np.array_equal(res.trace.values, ref.trace.values)
        assert res.peaks == ref.peaks
    a, b = paced.interrupts.arrays(), slow.interrupts.arrays()
    assert paced.interrupts.count == 400
    assert np.array_equal(a["t"], b["t"]) and np.array_equal(a["t"], np.arange(400) * 50 * 0.001)
    assert a["budget_s"][0] == pytest.approx(0.05 / 1000)
    assert np.all(a["cycle_s"] >= a["analog_s"]) and np.all(a["analog_s"] > 0)
    assert np.all(a["lateness_s"] >= 0)           # never woken before its deadline
    # an overrun (if the machine stalled) is exactly a cycle over its budget
    assert np.array_equal(a["overrun"].astype(bool), a["cycle_s"] > a["budget_s"])


def test_unpaced_interrupt_by_interrupt_goes_through_the_compiled_loop_too():
    tape = load_tape(RAMP)
    ref = DigitalConsole(tape, mode="unpaced").run()
    res = DigitalConsole(tape, mode="unpaced").run(interrupts=True)
    assert res.extra["pace"]["design"].startswith("compiled frame loop")
    assert np.array_equal(res.trace.values, ref.trace.values)
    log = res.interrupts.arrays()
    assert res.interrupts.count == 400 and np.all(np.isnan(log["lateness_s"]))
    assert res.extra["pace"]["overruns"] == 0


def test_every_interrupt_over_its_budget_overruns_holds_drops_and_re_anchors():
    """A budget of 1 ns (β = 1e9 on 0.05 s intervals) is overrun by every cycle: each
    one is an overrun event with its HOLD, β drops as far as the cycle needs, and the
    trace is still the unpaced one."""
    tape = load_tape(STAIR)
    ref = DigitalConsole(tape, mode="unpaced").run()
    told = []
    dc = DigitalConsole(tape, mode="paced", time_scale=1e9)
    dc.pace.min_time_scale = 1e9            # never drop: every interrupt overruns
    res = dc.run(notify=told.append)
    assert np.array_equal(res.trace.values, ref.trace.values)
    p = res.extra["pace"]
    assert p["overruns"] == 400 and p["time_scale_drops"] == 0
    assert [e.interrupt for e in res.events] == list(range(400))
    assert all(e.kind == "overrun" and e.cycle > e.budget == pytest.approx(5e-11) for e in res.events)
    assert all(e.hold >= 0 for e in res.events) and p["hold_s"] > 0
    assert len(told) == 400 and told[0].text.startswith("OVERRUN at interrupt 0 (t = 0 s)")
    # each overrun re-anchors: interrupt i+1 is due when interrupt i's HOLD ended, so no
    # interrupt waits for a deadline after an overrun
    assert np.all(res.interrupts.arrays()["overrun"] == 1)

    dropping = DigitalConsole(tape, mode="paced", time_scale=1e9)
    dropping.pace.min_time_scale = 1.0
    res = dropping.run(notify=told.append)
    assert np.array_equal(res.trace.values, ref.trace.values)
    first, drop = res.events[0], res.events[1]
    assert (first.kind, first.interrupt, drop.kind) == ("overrun", 0, "time_scale_drop")
    # dropped by the factor 2 as far as needed: the first budget that fits the cycle
    beta = drop.time_scale_to
    assert 0.05 / beta >= first.cycle > 0.05 / (2 * beta)
    assert np.log2(1e9 / beta) == int(np.log2(1e9 / beta))
    log = res.interrupts.arrays()
    assert log["time_scale"][0] == 1e9 and log["time_scale"][1] == beta
    h = res.extra["pace"]["time_scale_history"][1]
    assert (h["t"], h["interrupt"], h["time_scale"]) == (pytest.approx(0.05), 1, beta)
    assert np.array_equal(log["overrun"].astype(bool), log["cycle_s"] > log["budget_s"])


def test_an_overload_stop_and_a_stop_after_end_where_the_schedule_does(tmp_path):
    tape = load_tape(tape_copy(tmp_path, RAMP, "overload: {threshold: 0.7, policy: stop}"))
    ref = DigitalConsole(tape, mode="unpaced").run()
    assert ref.status == "overload" and 0 < ref.steps < 20000
    res = DigitalConsole(tape, mode="paced", time_scale=1000).run()
    assert res.status == "overload" and res.steps == ref.steps
    assert np.array_equal(res.trace.values, ref.trace.values)
    assert res.overloads == ref.overloads
    assert res.events[-1].kind == "stopped"
    assert res.interrupts.count == ref.steps // 50 + 1

    full = load_tape(RAMP)
    whole = DigitalConsole(full, mode="unpaced").run()
    part = DigitalConsole(full, mode="paced", time_scale=1000).run(stop_after=7)
    assert part.status == "stopped" and part.steps == 350 and part.interrupts.count == 7
    n = part.trace.t.shape[0]
    assert part.trace.t[-1] == pytest.approx(0.35)          # the sample ending interval 6
    assert np.array_equal(part.trace.values, whole.trace.values[:n])


@pytest.mark.parametrize("spin_us", [None, 1e6])
def test_ctrl_c_ends_a_compiled_paced_run_at_an_interrupt_with_its_trace(spin_us):
    """At β = 2 each 25 ms budget is mostly slept (in Python); with a spin boundary of 1 s it
    is all spin (in compiled code, handing back every 20 ms): Ctrl-C ends both.  The key is
    pressed from the progress callback once 3 interrupts are done (the run is under way
    however long its warm-up took)."""
    tape = load_tape(RAMP)
    whole = DigitalConsole(tape, mode="unpaced").run()
    dc = DigitalConsole(tape, mode="paced", time_scale=2.0)
    if spin_us:
        dc.pace.spin_us = spin_us
    pressed = []

    def progress(done, total):
        if done >= 3 and not pressed:
            pressed.append(done)
            os.kill(os.getpid(), signal.SIGINT)

    res = dc.run(progress=progress)
    assert pressed and res.status == "interrupted" and "Ctrl-C" in res.reason
    n = res.interrupts.count
    assert pressed[0] <= n < 400 and res.steps == 50 * n
    assert res.events[-1].kind == "interrupted" and res.events[-1].interrupt == n
    k = res.trace.t.shape[0]
    assert np.array_equal(res.trace.values, whole.trace.values[:k])
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_warm_up_resolves_the_compiled_frame_loop_and_leaves_nothing_behind():
    tape = load_tape(RAMP)
    dc = DigitalConsole(tape, mode="paced", time_scale=1000)
    dc.prepare()
    assert dc.analog.kernel.module.run_paced.signatures
    assert dc.analog.k == 0 and dc.analog.trace().t.shape[0] == 0
    assert np.array_equal(dc.run().trace.values, DigitalConsole(tape, mode="unpaced").run().trace.values)


def test_prepare_resolves_every_compiled_entry_without_stepping(monkeypatch):
    """prepare() only compiles/loads: each entry a paced run calls has its signature, and
    nothing was integrated, recorded or rehearsed (that is the run's own warm-up, once)."""
    from hybridsim.machine.console import AnalogConsole
    tape = load_tape(RAMP)
    dc = DigitalConsole(tape, mode="paced", time_scale=1000)
    a = dc.analog
    x0, p0 = a.x.copy(), a.p.copy()
    stepped = []
    monkeypatch.setattr(AnalogConsole, "operate", lambda self, *args: stepped.append(args))
    rehearsed = []
    monkeypatch.setattr(DigitalConsole, "_rehearse", lambda self, *args: rehearsed.append(args))
    dc.prepare()
    mod = a.kernel.module
    for name in ("run_schedule", "run_paced", "load_dacs"):
        assert getattr(mod, name).signatures, name
    assert stepped == [] and rehearsed == []
    assert a.k == 0 and a.trace().t.shape[0] == 0
    assert np.array_equal(a.x, x0) and np.array_equal(a.p, p0)


@pytest.mark.parametrize("src, pace", [(RAMP, "{mode: paced, time_scale: 1000}"),
                                       (ROOT / "runtapes" / "paced_mathieu.yaml", None)])
def test_a_run_warms_up_once(tmp_path, monkeypatch, src, pace):
    """hybridsim run (api.run: prepare, then the run) does the full warm-up once — in the
    run, after its real-time entry — for the compiled frame loop and the Python loop; the
    trace is still the unpaced one bit for bit."""
    from hybridsim import api
    path = tape_copy(tmp_path, src, pace=pace or "")
    calls = []
    warm = DigitalConsole._warm

    def counted(self, *args, **kw):
        calls.append(self)
        return warm(self, *args, **kw)
    monkeypatch.setattr(DigitalConsole, "_warm", counted)
    res = api.run(path, paced=True, time_scale=1000)
    assert len(calls) == 1
    assert res.status == "completed" and res.extra["pace"]["mode"] == "paced"
    ref = api.run(path, unpaced=True)
    assert np.array_equal(res.trace.values, ref.trace.values)


def test_frame_timing_is_the_tapes_intervals_and_the_pace():
    tape = load_tape(RAMP)                 # 20 s in intervals of 0.05 s, steps of 1 ms
    ft = DigitalConsole(tape, mode="paced", time_scale=1000).frame_timing()
    assert (ft.n_int, ft.spi, ft.interval, ft.paced) == (400, 50, 0.05, True)
    assert ft.spin == pytest.approx(1000e-6)               # the default spin_us: 1000
    assert DigitalConsole(tape, mode="paced", realtime=True).frame_timing().spin == pytest.approx(300e-6)
    assert DigitalConsole(tape, mode="paced").frame_timing(paced=False).paced is False
    assert DigitalConsole(tape, mode="unpaced").frame_timing().paced is False


def test_the_compiled_clock_is_pythons_perf_counter():
    if time.get_clock_info("perf_counter").implementation != "clock_gettime(CLOCK_MONOTONIC)":
        pytest.skip("perf_counter is not CLOCK_MONOTONIC here")
    for _ in range(100):
        t0 = time.perf_counter()
        t = now()
        t1 = time.perf_counter()
        assert t0 <= t <= t1


@pytest.mark.parametrize("src, kernel", [(RAMP, "table"), (ROOT / "runtapes" / "relay_oscillator.yaml", None),
                                         (ROOT / "runtapes" / "relay_oscillator.yaml", "table")])
def test_the_table_kernel_and_located_switching_run_the_same_frames(src, kernel):
    """Every kernel source carries the frame loop: the table-driven kernel (its own
    program for every patch) and the loop that locates switching instants in a step."""
    tape = load_tape(src)
    ref = DigitalConsole(tape, kernel, mode="unpaced").run()
    dc = DigitalConsole(tape, kernel, mode="paced", time_scale=2000)
    dc.pace.min_time_scale = 2000
    assert dc.compiled_frames
    res = dc.run()
    assert res.kernel_kind == (kernel or "straight")
    assert res.status == ref.status == "completed" and res.steps == ref.steps
    assert np.array_equal(res.trace.values, ref.trace.values)
    assert res.relay_switches == ref.relay_switches


def test_interval_times_split_the_intervals_after_an_overrun():
    """Unpaced: no overrun, so no interval follows one.  Paced with a budget no interval can
    meet (β = 10⁹: 50 ns for 50 RK4 steps), every interrupt overruns (β never drops) and
    every interval but the first follows an overrun."""
    from hybridsim.digital.measure import interval_times
    unp, = interval_times(STAIR, "unpaced", time_scale=1000, runs=1)
    assert (unp["interrupts"], unp["overruns"], unp["n_after"], unp["after_overrun_us"]) == (400, 0, 0, None)
    assert 0 < unp["analog_us"] <= unp["cycle_us"]
    hot, = interval_times(STAIR, "paced", time_scale=1e9, runs=1)
    assert (hot["interrupts"], hot["overruns"], hot["n_after"]) == (400, 400, 399)
    assert hot["after_overrun_us"] > 0 and hot["other_us"] > 0
    with pytest.raises(ValueError):
        interval_times(STAIR, "fast", time_scale=1000)


def test_paced_gap_benchmark_writes_its_section(tmp_path):
    md, js = tmp_path / "gap.md", tmp_path / "gap.json"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "paced_gap.py"), str(STAIR), "--time-scale",
                    "1000", "--runs", "1", "--processes", "1", "--md", str(md), "--json", str(js)],
                   check=True, capture_output=True, text=True)
    doc = json.loads(js.read_text())
    for key in ("in_process", "processes"):
        assert doc[key]["unpaced"]["runs"] == doc[key]["paced"]["runs"] == 1
        assert doc[key]["unpaced"]["overruns_per_run"] == 0
    assert doc["paired_ratio"]["pairs"] == 1
    text = md.read_text()
    assert "paced_gap.py" in text and "in one process, in turns" in text and "alternating processes" in text


@pytest.mark.parametrize("script", ["paced_gap.py", "first_interrupt.py"])
def test_paced_benchmarks_reject_a_missing_tape_with_one_error(tmp_path, script):
    """A tape that is not there: one line naming it, exit 2, no traceback (nothing is run)."""
    missing = tmp_path / "no_such_tape.yaml"
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), str(missing),
                        "--md", str(tmp_path / "out.md")], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2
    assert "run tape not found" in r.stderr and str(missing) in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "out.md").exists()
