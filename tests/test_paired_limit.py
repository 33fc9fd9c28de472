"""Ratios against the equations limit in short alternating rounds (hybridsim/bench/paired.py),
the hand-written C integrated in stretches, and the stall floor's ceiling
(hybridsim.digital.measure.stall_ceiling).  No timed assertion: the runners here are fakes
that report chosen times, or the figures checked are states and switch counts."""
from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from hybridsim.bench import limit
from hybridsim.bench.paired import paired_rounds, split_states
from hybridsim.digital.measure import stall_ceiling, stall_overrun_events
from hybridsim.machine import c_emitter

from conftest import ROOT

no_cc = pytest.mark.skipif(c_emitter.find_compiler() is None, reason="no C compiler")


def _fake(ns_per_step, calls: list | None = None, name: str = ""):
    """A runner reporting ``ns_per_step(i0)`` × 1000 steps per interval."""
    def run(i0: int, i1: int) -> float:
        if calls is not None:
            calls.append((name, i0, i1))
        return ns_per_step(i0) * 1e-9 * 1000 * (i1 - i0)
    return run


def test_paired_ratio_is_taken_stretch_by_stretch_in_one_state():
    """The machine halves its speed for the second half of the run: whole-run medians of two
    runners timed a state apart would be off by 2x; the paired ratio is exact, and the split
    finds both states with the baseline's two levels."""
    state = lambda i0: 1.0 if i0 < 50 else 2.0             # noqa: E731
    calls: list = []
    runners = {"ours": _fake(lambda i0: 60.0 * state(i0), calls, "ours"),
               "c": _fake(lambda i0: 50.0 * state(i0), calls, "c")}
    out = paired_rounds(runners, [("ours", "c")], 100, 1000, round_intervals=10, passes=3)
    r = out["ratios"]["ours/c"]
    assert r["median"] == pytest.approx(1.2) and r["p25"] == pytest.approx(1.2) and r["p75"] == pytest.approx(1.2)
    assert r["pairs"] == 30 and out["stretches"] == 10
    st = r["states"]
    assert st["faster"]["pairs"] == st["slower"]["pairs"] == 15
    assert st["faster"]["baseline_ns_per_step"] == pytest.approx(50.0)
    assert st["slower"]["baseline_ns_per_step"] == pytest.approx(100.0)
    assert st["faster"]["ratio"] == st["slower"]["ratio"] == pytest.approx(1.2)
    # every stretch run by both, in turns that rotate; the run restarts at interval 0 each pass
    assert [c for c in calls if c[0] == "ours"][:3] == [("ours", 0, 10), ("ours", 10, 20), ("ours", 20, 30)]
    assert calls[0][0] != calls[2][0]
    assert sum(1 for c in calls if c[1:] == (0, 10)) == 6


def test_split_states_ignores_one_level_and_a_few_disturbed_pairs():
    rng = np.random.default_rng(1)
    one = 45.0 * (1 + 0.02 * rng.standard_normal(60))
    assert split_states(one) is None
    few = one.copy()
    few[:4] *= 7.0                      # four pairs another process took the core from
    assert split_states(few) is None
    two = np.r_[one[:40], 63.0 * (1 + 0.02 * rng.standard_normal(20))]
    slow = split_states(two)
    assert slow is not None and slow.sum() == 20 and not slow[:40].any()


def test_disturbed_pairs_are_left_out_of_the_state_split():
    """One pair's baseline taken off the core (7x): counted as disturbed, not a state."""
    runners = {"ours": _fake(lambda i0: 60.0), "c": _fake(lambda i0: 350.0 if i0 == 30 else 50.0)}
    r = paired_rounds(runners, [("ours", "c")], 100, 1000, round_intervals=10, passes=2)["ratios"]["ours/c"]
    assert r["median"] == pytest.approx(1.2) and r["disturbed_pairs"] == 2 and r["states"] is None


@no_cc
def test_hand_c_in_stretches_is_the_whole_run_bit_for_bit():
    """The relays' memories and the states carry from stretch to stretch (the paired rounds
    integrate the run in pieces), and a stretch from interval 0 starts the run again."""
    eq = limit.EquationsC(c_emitter.FLAGS_NO_FMA)
    whole = eq.run(7)
    seg = eq.segments(7)
    for i0, i1 in ((0, 3), (3, 4), (4, 7)):
        assert seg.run(i0, i1) > 0
    np.testing.assert_array_equal(seg.samples, whole.samples)
    assert seg.switches == whole.switches and sum(whole.switches) > 20
    seg.run(0, 2)                       # again from the start
    np.testing.assert_array_equal(seg.samples[:3], whole.samples[:3])
    assert seg.switches == limit.EquationsC(c_emitter.FLAGS_NO_FMA).run(2).switches


def test_overrun_events_of_one_gap_against_the_spare():
    # 1 s of spinning with one 150 µs gap; cycle 50 µs of a 100 µs budget: spare 50 µs, the
    # gap's window = cycle + min(150 - 50, spare) = 100 µs per interrupt
    assert stall_overrun_events([150.0], 1.0, 50.0, 100.0, 395) == pytest.approx(395 * 100e-6)
    assert stall_overrun_events([40.0, 50.0], 1.0, 50.0, 100.0, 395) == 0.0    # within the spare
    assert stall_overrun_events([60.0], 2.0, 50.0, 100.0, 1000) == pytest.approx(1000 * 60e-6 / 2)
    assert stall_overrun_events([], 1.0, 50.0, 40.0, 10) == math.inf           # no spare at all


def test_stall_ceiling_walks_the_ladder_down_to_a_clean_run():
    one = stall_ceiling([150.0], 1.0, 50.0, 395)
    assert one["time_scale"] == 10000.0                       # 0.0395 events per run
    assert [r["time_scale"] for r in one["ladder"]] == [20000.0, 10000.0]
    assert one["ladder"][0]["events"] == math.inf and one["ladder"][1]["p_clean"] == pytest.approx(math.exp(-0.0395))
    three = stall_ceiling([150.0] * 3, 1.0, 50.0, 395)        # 0.1185 > 0.1 at 10 000x
    assert three["time_scale"] == 5000.0 and three["ladder"][-1]["events"] == 0.0


@pytest.mark.parametrize("args, message", [(["--cycle-us", "0"], "--cycle-us"),
                                           (["--repeats", "0"], "--repeats"),
                                           (["--interrupts", "nan"], "invalid int")])
def test_stalls_script_rejects_bad_options_with_one_error(tmp_path, args, message):
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "stalls.py"), *args, "--md",
                        str(tmp_path / "s.md")], capture_output=True, text=True, cwd=str(tmp_path))
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "s.md").exists()


def test_stalls_script_writes_the_ceiling(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "stalls.py"), "--seconds", "0.05",
                        "--repeats", "1", "--cycle-us", "47", "--md", str(tmp_path / "s.md"), "--json",
                        str(tmp_path / "s.json")], capture_output=True, text=True, cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "s.md").read_text()
    assert "gaps > 30 µs per s" in text and "| ordinary | 47 |" in text and "| real-time | 47 |" in text
    import json
    doc = json.loads((tmp_path / "s.json").read_text())
    assert [c["cycle_us"] for c in doc["ceilings"]] == [47.0, 47.0]
    assert (tmp_path / "s.png").read_bytes()[:4] == b"\x89PNG"


def test_the_sustained_ladder_runs_on_the_fast_kernel_too():
    """The harness's paced ladder on the ``fast`` kernel, ordinary and real-time: the highest
    clean time scale is the ladder's last step, every step above it overran."""
    from hybridsim.bench.paced import fast_ladder
    out = fast_ladder(ROOT / "runtapes" / "paced_mathieu.yaml", quick=True)
    assert out["kernel"] == "fast" and out["realtime"]["requested"] is True
    for key in ("", "_realtime"):
        lad, best = out["ladder" + key], out["highest_clean_time_scale" + key]
        assert lad and all(t["overruns"] > 0 for t in lad[:-1])
        assert (best == lad[-1]["time_scale"] and lad[-1]["overruns"] == 0) or best is None
        assert lad[0]["time_scale"] <= out["start" + key]
