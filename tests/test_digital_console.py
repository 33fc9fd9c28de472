"""The digital console: interrupts, stairstep DACs, ADC sampling, digital programs.

Every number here follows from the tapes: DAC registers change exactly at the
interrupt steps and hold between; ADC samples are the analog outputs at the
interrupt, quantised; the programs' outputs follow their laws from the logged
samples; and every way of running (schedule, interrupt loop, paced, overlap)
gives the same trace bit for bit.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hybridsim.digital import DigitalConsole
from hybridsim.digital.programs import PROGRAMS, DigitalTask, register
from hybridsim.errors import HybridsimError
from hybridsim.machine.layout import quantise_dac
from hybridsim.tape.runtape import load_tape

ROOT = Path(__file__).resolve().parent.parent
ATT_PB = ROOT / "patchboards" / "digital_attitude.yaml"

STAIR_PB = """\
patchboard: stairstep
components:
  - {id: d, type: dac, bits: 8}
  - {id: x, type: integrator, ic: 0.0, inputs: [d]}
  - {id: a, type: adc, input: x, bits: 10}
"""


def write_tape(tmp_path: Path, body: str, name: str = "t.yaml") -> Path:
    p = tmp_path / name
    p.write_text(body, encoding="utf-8")
    return p


def stair_tape(tmp_path: Path, extra: str = "") -> Path:
    (tmp_path / "stair_pb.yaml").write_text(STAIR_PB, encoding="utf-8")
    return write_tape(tmp_path, f"""\
runtape: 1
patchboard: stair_pb.yaml
dacs:
  d: {{time: [0, 1, 2, 3, 4], values: [0.1, -0.3, 0.25, 0.7, 0.7]}}
run: {{length: 4.0, step: 0.01, method: rk4, interrupt: 0.5, record: [d, x], record_every: 1}}
{extra}""")


def attitude_tape(tmp_path: Path, length: float = 20.0, interrupt: float = 1.0, extra_tasks: str = "",
                  pace: str = "{mode: unpaced, time_scale: 100}") -> Path:
    return write_tape(tmp_path, f"""\
runtape: 1
patchboard: {ATT_PB}
time_scale: 1000
dacs:
  eff: {{time: [0, 10, 20], values: [0.2, 1.0, 0.4]}}
digital:
  tasks:
    - {{program: pd_control, label: law, measure: adc_th, rate: adc_w, kp: 0.1, kd: 0.7, output: u}}
    - {{program: blend, label: blend, input: u, schedule: eff, low: 0.3, high: 0.7,
       high_output: daero, low_output: djet}}
    - {{program: performance_index, label: index, terms: {{adc_th: 1.0, u: 0.1}}, output: J}}
    - {{program: logger, label: log, signals: [adc_th, adc_w, u, blend.w, J]}}
{extra_tasks}
pace: {pace}
run: {{length: {length}, step: 0.01, interrupt: {interrupt}, record: [th, w, daero, djet, eff],
      record_every: 1}}
""", "att.yaml")


# ---------------------------------------------------------------------------- stairsteps

def test_dac_changes_exactly_at_the_interrupt_step_and_holds(tmp_path):
    tape = load_tape(stair_tape(tmp_path))
    for kw in ({}, {"interrupts": True}):          # compiled schedule, and interrupt by interrupt
        res = DigitalConsole(tape).run(**kw)
        t, d, x = res.trace.t, res.trace["d"], res.trace["x"]
        k = np.rint(t / 0.01).astype(int)
        assert np.array_equal(k, np.arange(401))
        rows = tape.dacs["d"].values                 # resampled: one value per update point
        assert len(rows) == 8
        expect = quantise_dac(rows[np.minimum(k // 50, 7)], 8)
        assert np.array_equal(d, expect)             # new value from the interrupt step on, held between
        # the integrator ramps with the held value: -Σ d_i·0.5 at every interrupt
        ramp = -np.concatenate([[0.0], np.cumsum(quantise_dac(rows, 8) * 0.5)])
        assert np.allclose(x[::50], ramp, atol=1e-12)


def test_interrupt_loop_and_paced_runs_equal_the_compiled_schedule(tmp_path):
    tape = load_tape(stair_tape(tmp_path))
    ref = DigitalConsole(tape).run()
    assert ref.extra["pace"]["design"].startswith("schedule")
    loop = DigitalConsole(tape).run(interrupts=True)
    paced = DigitalConsole(tape, mode="paced", time_scale=400.0).run()
    for r in (loop, paced):
        assert np.array_equal(r.trace.t, ref.trace.t)
        assert np.array_equal(r.trace.values, ref.trace.values)
    assert paced.extra["pace"]["mode"] == "paced"


def test_adc_samples_are_the_quantised_outputs_at_the_interrupt(tmp_path):
    tape = load_tape(stair_tape(tmp_path, "digital: {tasks: [{program: logger, signals: [a]}]}"))
    res = DigitalConsole(tape).run()
    x = res.trace["x"]
    logged = res.task_arrays["logger1.a"]
    assert np.array_equal(res.task_arrays["logger1.t"], np.arange(8) * 0.5)
    assert np.array_equal(logged, quantise_dac(x[:400:50], 10))


# ---------------------------------------------------------------------------- programs

def test_pd_law_blend_and_performance_index_follow_their_laws(tmp_path):
    tape = load_tape(attitude_tape(tmp_path))
    res = DigitalConsole(tape).run()
    assert res.status == "completed"
    A = res.task_arrays
    th, w, u, wt, J = (A[f"log.{n}"] for n in ("adc_th", "adc_w", "u", "blend.w", "J"))
    assert len(th) == 20
    # the PD law from the sampled trunks
    assert np.array_equal(u, np.clip(-(0.1 * th + 0.7 * w), -1, 1))
    # blending weight from the table row of 'eff' at each interrupt
    eff_rows = tape.dacs["eff"].values
    assert np.array_equal(wt, np.clip((eff_rows - 0.3) / (0.7 - 0.3), 0, 1))
    # both DACs take their share of u exactly at the interrupt step, quantised to 16 bits
    rec_aero, rec_jet = res.trace["daero"], res.trace["djet"]
    k = np.arange(20) * 100
    assert np.array_equal(rec_aero[k], quantise_dac(wt * u, 16))
    assert np.array_equal(rec_jet[k], quantise_dac((1 - wt) * u, 16))
    assert np.array_equal(rec_aero[k + 99], rec_aero[k])      # held through the interval
    # the performance index, accumulated at every interrupt
    Jref = np.cumsum((th * th + 0.1 * u * u) * 1.0)
    assert np.allclose(J, Jref, rtol=1e-15, atol=0)
    assert res.extra["digital"]["index"]["value"] == pytest.approx(Jref[-1], rel=1e-15)
    # the loop is closed: the attitude is pulled in from 0.4 MU
    assert abs(res.trace["th"][-1]) < 0.3
    q = {d["id"]: d for d in res.extra["quantisation"]["dacs"]}
    assert q["eff"]["driven_by"] == "table" and q["daero"]["driven_by"] == "program"
    assert q["daero"]["lsb_mu"] == 2.0 ** -15


def test_runs_are_repeatable_and_overlap_gives_the_same_trace(tmp_path):
    tape = load_tape(attitude_tape(tmp_path))
    dc = DigitalConsole(tape)
    a = dc.run()
    b = dc.run()                                            # same console again: reset to IC
    c = DigitalConsole(tape, overlap=True).run()
    d = DigitalConsole(tape, mode="paced", time_scale=2000.0, overlap=True).run()
    assert c.extra["pace"]["design"].startswith("overlap")
    for r in (b, c, d):
        assert np.array_equal(r.trace.values, a.trace.values)
        assert r.extra["digital"]["index"]["value"] == a.extra["digital"]["index"]["value"]


def test_a_registered_program_runs_at_every_interrupt(tmp_path):
    seen = []

    class Probe(DigitalTask):
        program = "probe"
        writes_dacs = False

        def inputs(self):
            return ["a"]

        def __call__(self, t, data, row):
            seen.append((t, data["a"], row["d"]))
            return {}

    register("probe", Probe)
    try:
        tape = load_tape(stair_tape(tmp_path, "digital: {tasks: [{program: probe}]}"))
        DigitalConsole(tape).run()
    finally:
        PROGRAMS.pop("probe")
    assert [s[0] for s in seen] == [i * 0.5 for i in range(8)]
    assert seen[0][1] == 0.0                                   # x at IC
    assert [s[2] for s in seen] == list(load_tape(stair_tape(tmp_path)).dacs["d"].values)


@pytest.mark.parametrize("tasks, message", [
    ("[{program: nonesuch}]", "unknown digital program 'nonesuch'"),
    ("[{program: pd_control, measure: adc_th, output: u, gain: 2}]", "has no parameter 'gain'"),
    ("[{program: pd_control, measure: nowhere, output: u}]", "reads 'nowhere'"),
    ("[{program: performance_index, terms: {u: 1.0}}]", "reads 'u'"),
    ("[{program: blend, input: adc_th, schedule: eff, low: 0.5, high: 0.2, high_output: daero}]",
     "low 0.5 ≥ high 0.2"),
    ("{program: logger}", "'tasks' is not a list"),
])
def test_bad_digital_sections_give_one_clear_error(tmp_path, tasks, message):
    p = write_tape(tmp_path, f"""\
runtape: 1
patchboard: {ATT_PB}
dacs: {{eff: {{time: [0, 5], values: [0.2, 1.0]}}}}
digital:
  tasks: {tasks}
run: {{length: 5.0, step: 0.01, interrupt: 1.0}}
""")
    with pytest.raises(HybridsimError) as err:
        DigitalConsole(load_tape(p))
    assert message in str(err.value)
    assert str(p) in str(err.value)
