"""The analog programmer's kit: function sources, linear-hold DACs, delays at the stage
times, logic and integrator mode control, located switching.  Each claim is checked
against something the kernel does not compute: scipy at rtol 1e-12, closed forms (method
of steps, free fall), the independent Python evaluator, and the other kernels bit for bit.

The accuracy tests run the table-driven kernel (compiled once for every patch, so they add
no compile time); the first tests show that every kernel gives the same trace bit for bit."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from hybridsim.digital import DigitalConsole
from hybridsim.machine import AnalogConsole, c_emitter, load_patchboard
from hybridsim.tape import load_tape
from hybridsim.yamlio import load_yaml

from conftest import PATCHBOARDS, RUNTAPES, make_patch, set_chunk_size
from reference_eval import ReferenceMachine


def _new_kinds_patch(locate: bool = False):
    """Every new element in one patch (a located comparator optionally)."""
    return make_patch(
        {"id": "f", "type": "function", "scale": 2,
         "expr": "0.5*cos(2*t) + 0.1*t**2 - step(t, 1) + ramp(t, 2)*0.2 + pulses(t, 0.5, 0.2, 1)"
                 " + 0.3*pulse(t, 0.25, 0.1, 0.7) + sign(sin(5*t))*0.1 - min(t, 1)*0.1 + limit(t, 0, 0.5)"},
        {"id": "g", "type": "function", "table": {"time": [0, 1, 2, 3.5], "values": [0, 0.5, 0.2, 0.9]},
         "interpolation": "cubic", "expr": "table(t - 0.1) + 0.1*atan(t)**3"},
        {"id": "gl", "type": "function", "table": {"time": [0, 1, 2, 3.5], "values": [0.1, -0.5, 0.2, 0.4]}},
        {"id": "x", "type": "integrator", "rate": 10, "inputs": ["y", "f"], "reset": "rst"},
        {"id": "y", "type": "integrator", "rate": 10, "ic": 0.2, "inputs": ["nx", "gl"]},
        {"id": "nx", "type": "inverter", "inputs": ["x"]},
        {"id": "a", "type": "abs", "input": "x"},
        {"id": "sg", "type": "sign", "input": "y"},
        {"id": "mn", "type": "min", "a": "x", "b": "y"},
        {"id": "mx", "type": "max", "a": "a", "b": "g"},
        {"id": "cmp", "type": "comparator", "inputs": ["y", {"from": "r", "gain": 1}], "locate": locate},
        {"id": "r", "type": "reference", "value": -0.1},
        {"id": "cmp2", "type": "comparator", "inputs": ["x"]},
        {"id": "n", "type": "not", "input": "cmp"},
        {"id": "an", "type": "and", "a": "cmp", "b": "cmp2"},
        {"id": "o", "type": "or", "a": "n", "b": "cmp2"},
        {"id": "ff", "type": "flipflop", "set": "cmp", "reset": "cmp2"},
        {"id": "mo", "type": "monostable", "input": "cmp2", "width": 0.3},
        {"id": "rst", "type": "edge", "input": "mo", "rising": 0},
        {"id": "ed", "type": "edge", "input": "o"},
        {"id": "dl", "type": "delay", "input": "x", "time": 0.123},
        {"id": "dl2", "type": "delay", "input": "mn", "time": 0.2, "initial": 0.1},
        {"id": "v", "type": "integrator", "inputs": ["dl", "dl2", "mx"], "load": "ed", "load_value": "g",
         "hold": "ff"},
        {"id": "d", "type": "dac", "value": 0.3, "hold": "linear", "input": "sg"})


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_new_elements_match_the_python_reference(method):
    patch = _new_kinds_patch()
    rec = list(patch.order)
    c = AnalogConsole(patch, step=0.01, method=method, record=rec)
    c.operate(450, final=True)
    ref = ReferenceMachine(patch, 0.01)
    ref.dac("d", 0.3)
    t, v = ref.run(450, rec, method=method)
    tr = c.trace()
    np.testing.assert_array_equal(tr.t, t)
    np.testing.assert_allclose(tr.values, v, rtol=0, atol=1e-12)
    # the logic did something: loads, resets, holds and the monostable all fired
    for name in ("ed", "rst", "ff", "mo", "an"):
        assert 0 < tr[name].sum() < len(tr.t), name


@pytest.mark.parametrize("locate", [False, True])
def test_kernels_and_c_twin_are_bit_identical_on_the_new_elements(locate, monkeypatch):
    patch = _new_kinds_patch(locate)
    rec = list(patch.order)
    table = np.array([[0.1], [0.5], [-0.3], [0.2], [0.6]])
    traces = {}
    for kind, chunk in (("straight", None), ("table", None)) + ((("straight", 12),) if not locate else ()):
        if chunk:
            set_chunk_size(monkeypatch, chunk)
        c = AnalogConsole(patch, step=0.01, record=rec, kernel=kind)
        c.run_schedule(5, 90, ["d"], table, np.ones(1))
        traces[(kind, chunk)] = c.trace().values
    base = traces[("straight", None)]
    for key, vals in traces.items():
        np.testing.assert_array_equal(vals, base, err_msg=str(key))
    if c_emitter.find_compiler():
        a = AnalogConsole(patch, step=0.01, record=rec)
        run = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 5, 90, ["d"], table, np.ones(1))
        np.testing.assert_array_equal(run.values, base)
    # the linear-hold DAC meets each (quantised) row at its update point and ramps between
    dv = base[:, patch.order.index("d")] / np.where(base[:, patch.order.index("sg")] == 0, 1,
                                                   base[:, patch.order.index("sg")])
    q = 2.0 ** 15
    rows = np.floor(table[:, 0] * q + 0.5) / q
    np.testing.assert_allclose(dv[::90][:5], rows, atol=1e-12)
    np.testing.assert_allclose(dv[45], 0.5 * (rows[0] + rows[1]), atol=1e-12)


def _mathieu_function_error(h: float, T: float = 4.0) -> float:
    patch = load_patchboard(PATCHBOARDS / "mathieu_function.yaml")
    c = AnalogConsole(patch, step=h, record=["x", "v"], kernel="table")
    c.operate(int(round(T / h)), final=True)
    tr = c.trace()
    sol = solve_ivp(lambda t, y: [y[1], -(2 - math.cos(2 * t)) * y[0]], (0, T), [0.5, 0.0],
                    rtol=1e-12, atol=1e-14, dense_output=True)
    return float(np.abs(tr["x"] - sol.sol(tr.t)[0]).max())


def test_function_source_mathieu_converges_at_rk4_order():
    errs = [_mathieu_function_error(h) for h in (0.08, 0.04, 0.02)]
    ratios = [errs[i] / errs[i + 1] for i in range(2)]
    assert errs[-1] < 1e-7
    for r in ratios:
        assert 14.0 <= r <= 18.0, (errs, ratios)


def _method_of_steps(t: float, T: float) -> float:
    """x' = -x(t - T), x = 1 for t <= 0: the closed form on [0, ∞) by the method of steps."""
    return sum((-(t - (n - 1) * T)) ** n / math.factorial(n) for n in range(int(math.floor(t / T)) + 2))


def test_delay_equation_converges_at_least_third_order():
    errs = []
    for h in (0.1, 0.05, 0.025):
        patch = load_patchboard(PATCHBOARDS / "delay_equation.yaml")
        c = AnalogConsole(patch, step=h, record=["x"], kernel="table")
        c.operate(int(round(10.0 / h)), final=True)
        tr = c.trace()
        exact = 0.5 * np.array([_method_of_steps(t, 1.0) for t in tr.t])
        errs.append(float(np.abs(tr["x"] - exact).max()))
    assert errs[0] > 1e-9        # well above rounding: the ratios measure the method
    for a, b in zip(errs, errs[1:]):
        assert a / b >= 8.0, errs


@pytest.mark.parametrize("through", ["integrator", "inverter"])
def test_delay_not_a_multiple_of_the_step_converges_at_least_third_order(through):
    """x' = -x(t - T) + g(t) with g chosen so that x = 0.5·(1 + c·t⁵) (x = 0.5 before 0):
    T = 0.7 is never a whole number of steps; the delay reads an integrator (Hermite) or an
    inverter (4-point Lagrange)."""
    T, cc = 0.7, 0.05
    g = f"-(2.5*{cc}*t**4 + 0.5*(1 + {cc}*(t - {T})**5*step(t, {T})))"
    errs = []
    for h in (0.09, 0.045, 0.0225):
        comps = [{"id": "nf", "type": "function", "expr": g}]
        if through == "integrator":
            comps += [{"id": "x", "type": "integrator", "ic": 0.5, "inputs": ["d", "nf"]},
                      {"id": "d", "type": "delay", "input": "x", "time": T, "initial": 0.5}]
        else:
            comps += [{"id": "x", "type": "integrator", "ic": 0.5, "inputs": ["nd", "nf"]},
                      {"id": "nx", "type": "inverter", "inputs": ["x"]},
                      {"id": "d", "type": "delay", "input": "nx", "time": T, "initial": -0.5},
                      {"id": "nd", "type": "inverter", "inputs": ["d"]}]
        c = AnalogConsole(make_patch(*comps), step=h, record=["x"], kernel="table")
        c.operate(int(round(1.8 / h)), final=True)
        tr = c.trace()
        errs.append(float(np.abs(tr["x"] - 0.5 * (1 + cc * tr.t ** 5)).max()))
    for a, b in zip(errs, errs[1:]):
        assert a / b >= 8.0, errs


# ------------------------------------------------------------------ the bouncing ball
def _ball_patch(locate: bool):
    data = load_yaml(PATCHBOARDS / "bouncing_ball_logic.yaml", "patchboard")
    comps = [dict(c) for c in data["components"]]
    for c in comps:
        if c["id"] == "impact":
            c["locate"] = locate
    return make_patch(*comps)


def _impacts_closed_form(n: int) -> np.ndarray:
    acc = 10 * 0.5 * 10 * 0.1635       # ym'' in MU/s² (rates, pots of the patch)
    t1 = math.sqrt(2 * 0.8333 / acc)
    return np.array([t1 * (1 + 2 * sum(0.8 ** i for i in range(1, k))) for k in range(1, n + 1)])


def _impacts_from_trace(tr, n: int) -> np.ndarray:
    """Each impact time from the first sample (t, ym, vm) after it: in free flight since the
    impact s ago, vm = vb − a·s and ym = 5·(vb·s − a·s²/2) = 5·(vm·s + a·s²/2) (a = 1.635)."""
    acc_v = 1.635            # |vm'|, MU/s
    out = []
    for j in np.nonzero(np.diff(tr["vm"]) > 0.05)[0][:n]:
        t, y, v = tr.t[j + 1], tr["ym"][j + 1], tr["vm"][j + 1]
        # y(s) = 5·(vb·s − acc_v s²/2), v(s) = vb − acc_v s  =>  y/5 = v s + acc_v s²/2
        s = (-v + math.sqrt(v * v + 2 * acc_v * y / 5)) / acc_v
        out.append(t - s)
    return np.array(out)


def test_bouncing_ball_impacts_located_to_1e_8_and_order_h_without():
    exact = _impacts_closed_form(4)
    rel = {}
    for locate in (True, False):
        for h in (2e-3, 1e-3):
            c = AnalogConsole(_ball_patch(locate), step=h, record=["ym", "vm"], kernel="table")
            c.operate(int(round(2.5 / h)), final=True)
            got = _impacts_from_trace(c.trace(), 4)
            assert len(got) == 4
            rel[(locate, h)] = float(np.max(np.abs(got - exact) / exact))
    assert rel[(True, 1e-3)] <= 1e-8 and rel[(True, 2e-3)] <= 1e-8, rel
    # without location the impact is taken at the next step start: late by up to one step
    assert 1e-3 * 0.02 < rel[(False, 1e-3)] < 1e-3 * 2.0 / exact[0], rel
    assert rel[(False, 1e-3)] > 1e4 * rel[(True, 1e-3)]
    # Heun integrates free fall exactly too: the located impacts stay at rounding level
    c = AnalogConsole(_ball_patch(True), step=1e-3, method="heun", record=["ym", "vm"], kernel="table")
    c.operate(2500, final=True)
    assert np.max(np.abs(_impacts_from_trace(c.trace(), 4) - exact) / exact) <= 1e-8


def test_relay_oscillator_period_converges_with_the_step():
    """Limit cycle of x' = −M·s, s a two-level relay with hysteresis h on x: period 4h/M."""
    exact = 4 * 0.5 / 0.3
    err = {}
    for locate in (True, False):
        for h in (0.04, 0.02, 0.01):
            data = load_yaml(PATCHBOARDS / "relay_oscillator.yaml", "patchboard")
            comps = [dict(c) for c in data["components"]]
            comps[1]["locate"] = locate
            c = AnalogConsole(make_patch(*comps), step=h, record=["x"], kernel="table")
            c.operate(int(round(40 / h)), final=True)
            tr = c.trace()
            x = tr["x"]
            # upward zero crossings (x is linear between samples away from a switch)
            i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
            tz = tr.t[i] - x[i] * (tr.t[i + 1] - tr.t[i]) / (x[i + 1] - x[i])
            err[(locate, h)] = float(np.abs(np.diff(tz[1:]) - exact).max())
    for h in (0.04, 0.02, 0.01):
        assert err[(True, h)] < 1e-9, err
    assert err[(False, 0.01)] < err[(False, 0.04)]
    assert err[(False, 0.04)] > 1e-3


# ------------------------------------------------------------------ DAC, determinism, compiles
def test_linear_hold_dac_is_far_closer_than_the_stairstep():
    errs = {}
    for name in ("mathieu", "mathieu_ramp"):
        tape = load_tape(RUNTAPES / f"{name}.yaml")
        dc = DigitalConsole(tape, kernel="table")
        res = dc.run()
        tr = res.trace
        np.testing.assert_array_equal(dc.run().trace.values, tr.values)   # no ramp left over
        sol = solve_ivp(lambda t, y: [y[1], -(2 - math.cos(2 * t)) * y[0]], (0, 20), [0.5, 0.0],
                        rtol=1e-12, atol=1e-14, dense_output=True)
        errs[name] = float(np.abs(tr["x"] - sol.sol(tr.t)[0]).max())
    assert errs["mathieu_ramp"] < errs["mathieu"] / 10, errs   # measured: 7.3e-4 against 1.0e-2


def test_paced_equals_unpaced_with_the_new_elements(tmp_path):
    tape_text = (RUNTAPES / "mathieu_ramp.yaml").read_text(encoding="utf-8")
    pb = (PATCHBOARDS / "mathieu_ramp.yaml").read_text(encoding="utf-8")
    pb += ("  - {id: f, type: function, expr: \"0.1*pulses(t, 0.3, 0.2, 0.9)\"}\n"
           "  - {id: hit, type: comparator, inputs: [x], locate: true}\n"
           "  - {id: m1, type: monostable, input: hit, width: 0.15}\n"
           "  - {id: w, type: integrator, inputs: [f, xd], reset: m1}\n"
           "  - {id: xd, type: delay, input: x, time: 0.0335}\n")
    (tmp_path / "pb.yaml").write_text(pb, encoding="utf-8")
    (tmp_path / "mathieu_coef.csv").write_text((RUNTAPES / "mathieu_coef.csv").read_text(), encoding="utf-8")
    tape_text = tape_text.replace("../patchboards/mathieu_ramp.yaml", "pb.yaml").replace(
        "length: 20.0", "length: 1.0").replace("record: [x, v, cx]", "record: [x, v, cx, w, m1]")
    tape_text += "pace: {mode: paced, time_scale: 10}\n"
    (tmp_path / "t.yaml").write_text(tape_text, encoding="utf-8")
    tape = load_tape(tmp_path / "t.yaml")
    paced = DigitalConsole(tape, "table", mode="paced").run()
    unpaced = DigitalConsole(tape, "table", mode="unpaced").run()
    assert paced.status == unpaced.status == "completed"
    np.testing.assert_array_equal(paced.trace.values, unpaced.trace.values)
    assert paced.trace["m1"].max() == 1.0 and np.ptp(paced.trace["w"]) > 0


def test_changing_scale_width_and_table_values_never_recompiles():
    patch = _new_kinds_patch(locate=True)
    c = AnalogConsole(patch, step=0.01, record=["f", "mo"])
    c.operate(50)
    n = len(c.kernel.module.run_schedule.signatures)
    before = c.read("f")
    c.set_param("f", "scale", 4.0)
    c.set_param("mo", "width", 0.1)
    c.set_param("cmp", "hysteresis", 0.05)
    c.reset()
    c.operate(50)
    patch2 = _new_kinds_patch(locate=True)
    patch2["g"].tables["values"] = [0.3, 0.1, 0.0, 0.2]   # a table is data too
    c2 = AnalogConsole(patch2, step=0.01)
    c2.operate(5)
    assert c2.kernel.module is c.kernel.module
    assert len(c.kernel.module.run_schedule.signatures) == n == 1
    assert c.read("f") != before


def test_function_table_from_a_csv_beside_the_patchboard(tmp_path):
    (tmp_path / "tab.csv").write_text("# source: chosen\ntime,u\n0,0\n1,0.5\n2,-0.5\n", encoding="utf-8")
    (tmp_path / "pb.yaml").write_text(
        "patchboard: csv\ncomponents:\n"
        "  - {id: u, type: function, table: {csv: tab.csv, column: u, time_column: time}, scale: 0.5}\n",
        encoding="utf-8")
    c = AnalogConsole(load_patchboard(tmp_path / "pb.yaml"), step=0.25, record=["u"], kernel="table")
    c.operate(12, final=True)
    np.testing.assert_allclose(c.trace()["u"], np.interp(np.arange(13) * 0.25, [0, 1, 2], [0, 1, -1]),
                               atol=1e-15)


def test_integrator_load_and_reset_ports():
    c = AnalogConsole(make_patch(
        {"id": "one", "type": "reference", "value": 1.0},
        {"id": "k", "type": "pot", "setting": 0.1, "input": "one"},
        {"id": "x", "type": "integrator", "ic": 0.3, "inputs": ["k"], "reset": "late"},
        {"id": "flate", "type": "function", "expr": "pulse(t, 0.5, 0.2)"},
        {"id": "half", "type": "reference", "value": -0.5},
        {"id": "late", "type": "comparator", "inputs": ["flate", "half"]},
        {"id": "ftrig", "type": "function", "expr": "step(t, 1.0)"},
        {"id": "trig", "type": "comparator", "inputs": ["ftrig", "half"]},
        {"id": "lv", "type": "reference", "value": 0.77},
        {"id": "y", "type": "integrator", "inputs": ["k"], "load": "trig", "load_value": "lv"}),
        step=0.01, record=["x", "y"], kernel="table")
    c.operate(150, final=True)
    tr = c.trace()
    t = tr.t
    # x ramps down at 0.1/s, sits at its IC while reset is 1 (0.5 ≤ t < 0.7), then ramps again
    expect_x = np.where(t < 0.5 - 1e-9, 0.3 - 0.1 * t, np.where(t < 0.7 - 1e-9, 0.3, 0.3 - 0.1 * (t - 0.7)))
    np.testing.assert_allclose(tr["x"], expect_x, atol=1e-12)
    # y is loaded with 0.77 once, at the rising edge t = 1, and integrates on from there
    expect_y = np.where(t < 1.0 - 1e-9, -0.1 * t, 0.77 - 0.1 * (t - 1.0))
    np.testing.assert_allclose(tr["y"], expect_y, atol=1e-12)


def test_static_check_has_a_rule_for_functions_abs_sign_min_max(tmp_path):
    """Every new memoryless element's output is computed from the equations (its input's
    expression) and compared with the patch; a miswired abs or min is flagged."""
    from hybridsim.checks.static_check import apply_faults, static_check
    from hybridsim.digital.console import analog_from_tape
    from hybridsim.tape.build import build_tape
    pb = (PATCHBOARDS / "scaled" / "harmonic.yaml").read_text(encoding="utf-8")
    pb += ("  - {id: f, type: function, expr: \"0.5*cos(2*t) + 0.25\", scale: 2}\n"
           "  - {id: ax, type: abs, input: negv}\n"
           "  - {id: sx, type: sign, input: negv}\n"
           "  - {id: mx, type: max, a: x, b: negv}\n"
           "  - {id: mn, type: min, a: x, b: negv}\n")
    (tmp_path / "pb.yaml").write_text(pb, encoding="utf-8")
    prob = (RUNTAPES / "problems" / "harmonic.yaml").read_text(encoding="utf-8")
    prob = prob.replace("../../patchboards/scaled/harmonic.yaml", "pb.yaml").replace(
        "tape: built/harmonic.yaml", "tape: t.yaml").replace("output: ../../out/harmonic_problem", "")
    (tmp_path / "prob.yaml").write_text(prob, encoding="utf-8")
    path = build_tape(tmp_path / "prob.yaml", tmp_path / "t.yaml").tape_path
    tape = load_tape(path)
    rep = static_check(tape, analog_from_tape(tape, "table"))
    rows = {r.id: r for r in rep.rows if r.quantity == "output"}
    assert rep.passed
    x, v = tape.sections["static_check"]["states"]["x"], tape.sections["static_check"]["states"]["v"]
    X = tape.sections["scaling"]["maxima"]["x"]["max"]
    V = tape.sections["scaling"]["maxima"]["v"]["max"]
    assert rows["f"].expected == pytest.approx((0.5 + 0.25) / 2, abs=1e-12)     # t = 0
    assert rows["ax"].expected == pytest.approx(abs(v) / V, abs=1e-12)
    assert rows["sx"].expected == np.sign(-v)
    assert rows["mx"].expected == pytest.approx(max(x / X, -v / V), abs=1e-12)
    for fault, culprit in (("wire:ax:input=x", "ax"), ("wire:mn:b=v", "mn")):
        tape = load_tape(path)
        apply_faults(tape, [fault])
        rep = static_check(tape, analog_from_tape(tape, "table"))
        assert rep.failed_ids == [culprit], fault


@pytest.mark.parametrize("name", ["bouncing_ball_logic", "delay_equation", "mathieu_function",
                                  "mathieu_ramp", "relay_oscillator"])
def test_example_tapes_of_the_kit_run_from_the_cli(name, tmp_path, capsys):
    import json

    from hybridsim.cli import main
    rc = main(["run", str(RUNTAPES / f"{name}.yaml"), "--out", str(tmp_path), "--kernel", "table", "--quiet"])
    assert rc == 0, capsys.readouterr()
    summary = json.loads((tmp_path / f"{name}_summary.json").read_text())
    assert summary["status"] == "completed" and summary["overloads"] == []
    assert max(summary["peaks_mu"].values()) <= 1.0
    assert (tmp_path / f"{name}_strip.png").read_bytes()[:4] == b"\x89PNG"
