"""Pacing: wall clock at the time scale, priority-interrupt overruns, time-scale drops,
Ctrl-C.  Paced runs here are short (2 s of problem time at 100×).  Overruns are
only asserted where the injected slow task is far above the budget (10 ms
against 1 ms), and the only wall-clock assertion is a lower bound a paced run
cannot beat (it sleeps until every deadline)."""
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
from hybridsim.digital.pacing import PaceSettings, pace_settings, sleep_until
from hybridsim.digital.programs import PROGRAMS, DigitalTask, register
from hybridsim.errors import HybridsimError
from hybridsim.tape.runtape import load_tape

ROOT = Path(__file__).resolve().parent.parent
ATT_PB = ROOT / "patchboards" / "digital_attitude.yaml"
HYBRIDSIM = [sys.executable, "-m", "hybridsim.cli"]


def tape_file(tmp_path: Path, length: float = 2.0, interrupt: float = 0.1,
              pace: str = "{mode: paced, time_scale: 100, drop_factor: 2}", digital_extra: str = "",
              name: str = "pace.yaml") -> Path:
    p = tmp_path / name
    p.write_text(f"""\
runtape: 1
name: pacing test
patchboard: {ATT_PB}
time_scale: 1000
dacs:
  eff: {{time: [0, 400], values: [0.2, 1.0]}}
digital:
  tasks:
    - {{program: pd_control, label: law, measure: adc_th, rate: adc_w, kp: 0.1, kd: 0.7, output: u}}
    - {{program: blend, label: blend, input: u, schedule: eff, low: 0.3, high: 0.7,
       high_output: daero, low_output: djet}}
    - {{program: performance_index, label: index, terms: {{adc_th: 1.0, u: 0.1}}}}
{digital_extra}
pace: {pace}
run: {{length: {length}, step: 0.01, interrupt: {interrupt}, record: [th, w, daero, djet],
      record_every: 1}}
""", encoding="utf-8")
    return p


# ---------------------------------------------------------------------------- settings

def test_time_scale_drop_by_factor_or_increment_as_far_as_needed():
    s = PaceSettings(time_scale=1000, drop_factor=2, min_time_scale=1)
    assert s.dropped(1000, 1.0, 0.0015) == 500          # one step is enough
    assert s.dropped(1000, 1.0, 0.0030) == 250          # as far as needed
    assert s.dropped(1000, 1.0, 0.0005) == 500          # always at least one step
    assert s.dropped(4, 1.0, 10.0) == 1                 # never below the minimum
    inc = PaceSettings(time_scale=1000, drop_factor=None, drop_increment=100, min_time_scale=50)
    assert inc.dropped(1000, 1.0, 0.0012) == 800
    assert inc.dropped(1000, 1.0, 0.0100) == 100
    assert inc.dropped(1000, 1.0, 0.1) == 50


def test_pace_section_and_overrides(tmp_path):
    tape = load_tape(tape_file(tmp_path, pace="{mode: paced, time_scale: 250, drop_increment: 50, "
                                              "min_time_scale: 10}"))
    s = pace_settings(tape)
    assert (s.mode, s.time_scale, s.drop_factor, s.drop_increment, s.min_time_scale) == \
        ("paced", 250, None, 50, 10)
    s = pace_settings(tape, mode="unpaced", time_scale=40)
    assert (s.mode, s.time_scale) == ("unpaced", 40)
    assert s.min_time_scale == 10
    assert pace_settings(tape, time_scale=5).min_time_scale == 5   # the floor follows a lower β


def test_realtime_tightens_the_sleep_spin_boundary_unless_the_tape_sets_it(tmp_path):
    plain = load_tape(tape_file(tmp_path, pace="{mode: paced, time_scale: 100}"))
    assert pace_settings(plain).spin_us == 1000
    assert pace_settings(plain, realtime=True).spin_us == 300           # --realtime
    rt = load_tape(tape_file(tmp_path, pace="{mode: paced, realtime: true}", name="rt.yaml"))
    assert pace_settings(rt).spin_us == 300
    assert pace_settings(rt, realtime=False).spin_us == 1000
    own = load_tape(tape_file(tmp_path, pace="{mode: paced, realtime: true, spin_us: 750}", name="own.yaml"))
    assert pace_settings(own).spin_us == 750


@pytest.mark.parametrize("pace, message", [
    ("{mode: fast}", "pace mode 'fast'"),
    ("{time_scale: -3}", "pace time_scale is -3"),
    ("{drop_factor: 2, drop_increment: 10}", "both drop_factor and drop_increment"),
    ("{drop_factor: 0.5}", "drop_factor 0.5"),
    ("{speed: 3}", "unknown key 'speed'"),
    ("{realtime: yes please}", "pace realtime is"),
    ("{realtime: true, realtime_priority: 150}", "realtime_priority is 150"),
    ("{realtime: true, realtime_priority: 2.5}", "realtime_priority is 2.5"),
])
def test_bad_pace_sections_are_one_clear_error(tmp_path, pace, message):
    p = tape_file(tmp_path, pace=pace)
    with pytest.raises(HybridsimError) as err:
        DigitalConsole(load_tape(p))
    assert message in str(err.value) and str(p) in str(err.value)


def test_realtime_run_reports_what_was_granted_restores_the_scheduler_same_trace(tmp_path):
    """Real-time scheduling is asked for, each request is granted or refused with its
    reason (never an error), everything is undone after the run, and the trace is the
    unpaced one bit for bit."""
    tape = load_tape(tape_file(tmp_path, pace="{mode: paced, time_scale: 100, realtime: true}"))
    before = (os.sched_getscheduler(0), os.sched_getaffinity(0))
    told = []
    rt = DigitalConsole(tape).run(notify=told.append)
    fast = DigitalConsole(tape, mode="unpaced").run()
    assert (os.sched_getscheduler(0), os.sched_getaffinity(0)) == before
    assert np.array_equal(rt.trace.values, fast.trace.values)
    rep = rt.extra["pace"]["realtime"]
    assert rep["requested"] is True
    assert len(rep["granted"]) + len(rep["refused"]) == 3      # FIFO, affinity, mlockall: each said
    lines = [e.text for e in told if e.kind == "realtime"]
    assert len(lines) == 1 and lines[0].startswith("real-time scheduling:")
    assert DigitalConsole(tape, realtime=False).pace.realtime is False     # the override wins


def test_prepare_resolves_every_compiled_call_of_the_interrupt_loop(tmp_path):
    """Before the clock starts every compiled helper the loop calls has been called once
    (numba's dispatcher has its signature): a fresh process's first interrupt pays no
    type resolution or cache load (it overran a 1 ms budget in 17 of 18 fresh runs)."""
    tape = load_tape(tape_file(tmp_path))
    dc = DigitalConsole(tape)
    mod = dc.analog.kernel.module
    dc.prepare()
    dc._warm()
    for name in ("load_dacs", "run_schedule", "start"):
        assert getattr(mod, name).signatures, name
    # and the warm-up leaves nothing behind: the same trace as a console that never warmed
    assert np.array_equal(dc.run().trace.values, DigitalConsole(tape, mode="unpaced").run().trace.values)


def test_sleep_until_never_wakes_early():
    for spin in (0.0, 2e-4, 2e-3):
        d = time.perf_counter() + 0.003
        assert sleep_until(d, spin) >= d


# ---------------------------------------------------------------------------- paced runs

def test_paced_run_keeps_its_deadlines_and_matches_unpaced(tmp_path):
    tape = load_tape(tape_file(tmp_path))
    paced = DigitalConsole(tape).run()
    fast = DigitalConsole(tape, mode="unpaced").run()
    assert paced.status == fast.status == "completed"
    assert np.array_equal(paced.trace.t, fast.trace.t)
    assert np.array_equal(paced.trace.values, fast.trace.values)
    p = paced.extra["pace"]
    assert p["mode"] == "paced" and p["interrupts"] == 20
    assert p["budget_first_us"] == pytest.approx(1000.0)
    # interrupt 19 is not due before 19 budgets have passed (whatever the overruns did)
    assert paced.wall_seconds >= 19 * 0.1 / p["time_scale_requested"]
    log = paced.interrupts.arrays()
    assert np.array_equal(log["t"], np.arange(20) * 10 * 0.01)     # k·step at every interrupt
    assert np.all(log["cycle_s"] >= log["analog_s"])
    for key in ("min", "median", "p99", "max"):
        assert p["cycle_us"][key] > 0


def test_injected_slow_task_overruns_drops_time_scale_tells_operator_same_trace(tmp_path):
    path = tape_file(tmp_path)
    tape = load_tape(path)
    ref = DigitalConsole(tape, mode="unpaced").run()
    told = []
    dc = DigitalConsole(tape, inject_slow_ms=10.0, slow_every=5)   # 10 ms against a 1 ms budget
    res = dc.run(notify=told.append)
    assert res.status == "completed"
    assert np.array_equal(res.trace.values, ref.trace.values)      # bit-identical despite it all
    assert res.extra["digital"]["index"]["value"] == ref.extra["digital"]["index"]["value"]
    ev = res.events
    assert ev[0].kind == "overrun" and ev[0].interrupt == 0 and ev[0].t == 0.0
    assert ev[0].cycle > 0.010 and ev[0].budget == pytest.approx(1e-3)
    assert ev[0].hold > 0.008
    assert ev[1].kind == "time_scale_drop" and ev[1].time_scale_from == 100
    # dropped by the factor 2 as far as needed for a >10 ms cycle: 100 → 6.25 (or lower if
    # the machine also stalled)
    beta = ev[1].time_scale_to
    assert beta <= 6.25 and np.log2(100 / beta) == int(np.log2(100 / beta))
    assert [e.kind for e in told] == [e.kind for e in ev]           # the operator was told each one
    assert "OVERRUN at interrupt 0" in told[0].text and "budget 1.000 ms" in told[0].text
    p = res.extra["pace"]
    assert p["overruns"] >= 1 and p["time_scale_drops"] >= 1
    assert p["time_scale_history"][0] == {"t": 0.0, "interrupt": 0, "time_scale": 100}
    assert p["time_scale_history"][1]["time_scale"] == beta
    assert p["time_scale_final"] <= beta
    log = res.interrupts.arrays()
    assert log["overrun"][0] == 1
    assert log["time_scale"][0] == 100 and log["time_scale"][1] == beta
    assert res.extra["digital"]["slow"]["fired"] == 4               # interrupts 0, 5, 10, 15
    json.dumps(res.extra, allow_nan=True)                           # the report block is JSON


def test_min_time_scale_holds_the_floor_and_overruns_keep_being_counted(tmp_path):
    tape = load_tape(tape_file(tmp_path, pace="{mode: paced, time_scale: 100, min_time_scale: 100}"))
    res = DigitalConsole(tape, inject_slow_ms=5.0, slow_every=10).run()
    assert res.extra["pace"]["overruns"] >= 2                        # interrupts 0 and 10
    assert res.extra["pace"]["time_scale_drops"] == 0
    assert res.extra["pace"]["time_scale_final"] == 100


class _CtrlC(DigitalTask):
    """Presses Ctrl-C (sends SIGINT to this process) at interrupt 5."""

    program = "ctrl_c"
    writes_dacs = False

    def reset(self):
        self.n = 0

    def __call__(self, t, data, row):
        if self.n == 5:
            os.kill(os.getpid(), signal.SIGINT)
        self.n += 1
        return {}


def test_ctrl_c_ends_a_paced_run_at_the_next_interrupt_with_its_trace(tmp_path):
    register("ctrl_c", _CtrlC)
    try:
        tape = load_tape(tape_file(tmp_path, digital_extra="    - {program: ctrl_c}"))
        res = DigitalConsole(tape).run()
    finally:
        PROGRAMS.pop("ctrl_c")
    assert res.status == "interrupted"
    assert "Ctrl-C" in res.reason and "t = 0.6 s" in res.reason
    assert res.steps == 60 and res.interrupts.count == 6
    assert res.trace.t[-1] == pytest.approx(0.59)
    assert res.events[-1].kind == "interrupted"
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler   # handler put back


# ---------------------------------------------------------------------------- the command

def run_cli(*args, **kw):
    return subprocess.run(HYBRIDSIM + list(args), capture_output=True, text=True, cwd=ROOT, **kw)


def test_hybridsim_run_paced_and_with_a_forced_slow_task(tmp_path):
    tape = tape_file(tmp_path, pace="{mode: unpaced}", name="digital_attitude.yaml")
    a = run_cli("run", str(tape), "--out", str(tmp_path / "a"), "--unpaced")
    assert a.returncode == 0, a.stderr
    b = run_cli("run", str(tape), "--out", str(tmp_path / "b"), "--paced", "--time-scale", "100",
                "--inject-slow", "10", "--slow-every", "5")
    assert b.returncode == 0, b.stderr
    assert "OVERRUN at interrupt 0 (t = 0 s)" in b.stdout and "TIME SCALE dropped" in b.stdout
    assert "Interrupts and pacing" in b.stdout and "Event log" in b.stdout
    sa = json.loads((tmp_path / "a" / "digital_attitude_summary.json").read_text())
    sb = json.loads((tmp_path / "b" / "digital_attitude_summary.json").read_text())
    assert sa["pace"]["mode"] == "unpaced" and sb["pace"]["mode"] == "paced"
    assert sb["pace"]["overruns"] >= 1 and sb["events"][0]["kind"] == "overrun"
    assert sb["pace"]["time_scale_history"][0]["time_scale"] == 100
    assert sb["digital"]["slow"]["fired"] == 4
    ta = np.load(tmp_path / "a" / "digital_attitude_trace.npz")
    tb = np.load(tmp_path / "b" / "digital_attitude_trace.npz")
    for k in ta.files:
        assert np.array_equal(ta[k], tb[k]), k
    for f in ("_cycle.png", "_interrupts.csv", "_interrupts.npz", "_strip.png"):
        assert (tmp_path / "b" / f"digital_attitude{f}").stat().st_size > 0


def test_ctrl_c_during_a_paced_command_leaves_trace_report_and_reason(tmp_path):
    tape = ROOT / "runtapes" / "paced_mathieu.yaml"
    out = tmp_path / "o"
    proc = subprocess.Popen(HYBRIDSIM + ["run", str(tape), "--out", str(out), "--time-scale", "20"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        first = proc.stdout.readline()                # "run …: paced at 20× …" just before the loop
        assert "paced at 20" in first
        time.sleep(0.6)
        proc.send_signal(signal.SIGINT)
        rest, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    s = json.loads((out / "paced_mathieu_summary.json").read_text())
    assert s["status"] == "interrupted" and "Ctrl-C" in s["reason"]
    assert 0 < s["problem_time_s"] < 395
    assert s["events"][-1]["kind"] == "interrupted"
    tr = np.load(out / "paced_mathieu_trace.npz")
    assert tr["t"][-1] <= s["problem_time_s"] and len(tr["t"]) > 1
    assert "interrupted" in rest
