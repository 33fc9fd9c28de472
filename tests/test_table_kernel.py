"""The table-driven kernel on random patches: every element kind it runs, wired at random
(acyclic, so any level structure occurs), gives the straight-line kernel's trace bit for
bit; and its op program groups a patch into few segments."""
from __future__ import annotations

import numpy as np
import pytest

from hybridsim.machine import AnalogConsole, c_emitter
from hybridsim.machine.layout import Layout
from hybridsim.machine.table import SEG, foldable, levels, table_program

from conftest import make_patch

#: Every element kind (cycled through, then drawn at random).
KINDS = ["summer", "pot", "inverter", "multiplier", "limiter", "dac", "comparator", "relay", "adc",
         "divider", "sqrt", "dfg", "deadband", "switch", "track_hold", "delay", "noise", "function",
         "abs", "sign", "min", "max", "and", "or", "not", "flipflop", "monostable", "edge", "reference"]
LOGIC = ("comparator", "and", "or", "not", "flipflop", "monostable", "edge")


def random_patch_spec(seed: int, n: int = 40) -> list[dict]:
    """A random acyclic patch with every element kind (cycled), wired to earlier elements."""
    rng = np.random.default_rng(seed)
    comps = [{"id": f"i{j}", "type": "integrator", "ic": round(float(rng.uniform(-0.5, 0.5)), 3),
              "rate": 10, "inputs": []} for j in range(4)]
    comps += [{"id": "r0", "type": "reference", "value": 0.5}]
    names = [c["id"] for c in comps]
    logic = []

    def pick() -> str:
        return str(rng.choice(names))

    def pickl() -> str:   # a logic signal, once there is one
        return str(rng.choice(logic)) if logic else pick()

    for q in range(n):
        kind = KINDS[q % len(KINDS)] if q < len(KINDS) else str(rng.choice(KINDS))
        cid = f"{kind[:3]}{q}"
        c = {"id": cid, "type": kind}
        if kind == "summer":
            c["inputs"] = [pick() if rng.random() < 0.8 else {"from": pick(), "gain": 10}
                           for _ in range(int(rng.integers(1, 6)))]
        elif kind == "inverter":
            c["inputs"] = [pick()]
        elif kind == "pot":
            c.update(input=pick(), setting=round(float(rng.uniform(0.05, 0.95)), 4))
        elif kind == "dac":
            c.update(value=round(float(rng.uniform(-0.5, 0.5)), 3))
            if rng.random() < 0.7:
                c["input"] = pick()
        elif kind in ("adc", "sqrt", "abs", "sign"):
            c["input"] = pick()
        elif kind in ("multiplier",):
            c.update(x=pick(), y=pick())
        elif kind == "divider":
            den = f"den{q}"
            comps.append({"id": den, "type": "max", "a": "r0", "b": pick()})
            names.append(den)
            c.update(x=pick(), y=den)
        elif kind == "dfg":
            c.update(input=pick(), x=[-1, -0.2, 0.3, 1], y=[-0.4, 0.0, 0.5, 0.7])
        elif kind == "limiter":
            c.update(input=pick(), low=-0.4, high=0.3)
        elif kind == "deadband":
            c.update(input=pick(), width=0.1)
        elif kind == "comparator":
            c.update(inputs=[pick() for _ in range(int(rng.integers(1, 3)))], hysteresis=0.05)
        elif kind == "relay":
            c.update(input=pick(), deadband=0.1, hysteresis=0.02, magnitude=0.5)
        elif kind == "switch":
            c.update(control=pickl(), a=pick(), b=pick())
        elif kind == "track_hold":
            c.update(input=pick(), control=pickl())
        elif kind == "delay":
            c.update(input=pick(), time=0.05)
        elif kind == "noise":
            c.update(amplitude=0.05, interval=0.03, seed=int(rng.integers(1, 99)))
        elif kind == "function":
            c.update(expr="0.3*sin(3*t) + 0.1*t", scale=1)
        elif kind == "reference":
            c.update(value=round(float(rng.uniform(-0.9, 0.9)), 3))
        elif kind in ("min", "max", "and", "or"):
            c.update(a=pick() if kind in ("min", "max") else pickl(), b=pick() if kind in ("min", "max") else pickl())
        elif kind == "not":
            c["input"] = pickl()
        elif kind == "flipflop":
            c.update(set=pickl(), reset=pickl())
        elif kind in ("monostable", "edge"):
            c["input"] = pickl()
            if kind == "monostable":
                c["width"] = 0.07
        comps.append(c)
        names.append(cid)
        if kind in LOGIC:
            logic.append(cid)
    # integrator inputs: small pots on random elements, and damping on themselves
    for j in range(4):
        ins = []
        for q in range(3):
            pid = f"k{j}_{q}"
            comps.append({"id": pid, "type": "pot", "setting": 0.1, "input": pick()})
            ins.append(pid)
        comps[j]["inputs"] = ins + [{"from": f"i{j}", "gain": 1}]
    comps[0]["hold"] = logic[0]
    comps[1]["reset"] = logic[1]
    return comps


def test_table_kernel_matches_straight_line_bit_for_bit_on_a_random_patch():
    seed = 5     # a draw in which every relay and logic element changes state in the run
    patch = make_patch(*random_patch_spec(seed))
    assert {c.kind for c in patch.components.values()} >= set(KINDS) | {"integrator"}
    rec = list(patch.order)
    dacs = [c.id for c in patch.of_kind("dac")]
    rows = np.random.default_rng(seed).uniform(-0.6, 0.6, (4, len(dacs)))
    traces = {}
    for kind, chunk in (("straight", None), ("table", None)):
        for method in ("euler", "rk4"):
            c = AnalogConsole(patch, step=0.01, method=method, record=rec, kernel=kind)
            c.run_schedule(4, 60, dacs, rows, np.ones(len(dacs)))
            traces[(kind, chunk, method)] = (c.trace().values, c.relay_switches(),
                                             c.ovl_t.copy(), c.ovl_peak.copy())
    for (kind, chunk, method), (vals, switches, ovl_t, peak) in traces.items():
        base, base_sw, base_t, base_peak = traces[("straight", None, method)]
        assert vals.shape == (241, len(rec))
        np.testing.assert_array_equal(vals, base, err_msg=f"{kind} {chunk} {method}")
        assert switches == base_sw
        np.testing.assert_array_equal(ovl_t, base_t)      # the same lamps (NaN: off) at the same steps
        np.testing.assert_array_equal(peak, base_peak)
    # the run exercised the sampled elements: relays switched, the logic changed state
    vals = traces[("table", None, "rk4")][0]
    moved = {patch.components[cid].kind for j, cid in enumerate(rec) if np.ptp(vals[:, j]) > 0}
    assert set(LOGIC) | {"relay", "track_hold", "switch", "noise", "delay"} <= moved


def test_levels_order_every_element_after_its_sources():
    patch = make_patch(*random_patch_spec(3, n=60))
    lev = levels(patch)
    for c in patch.components.values():
        if c.type.feedthrough:
            for w in c.sources():
                assert lev[c.id] > lev[w.source], (c.id, w.source)
        else:
            assert lev[c.id] == 0
    seg = table_program(patch, Layout(patch))[0]
    assert seg[0, 1] == 0 and seg[-1, 2] == len(patch.order)
    assert np.all(seg[1:, 1] == seg[:-1, 2])          # the segments cover the rows, in order


def _ring(stages: int):
    comps = []
    for i in range(stages):
        j = (i - 1) % stages
        comps += [{"id": f"v{i}", "type": "integrator", "inputs": [f"kx{i}", f"kc{i}", f"kn{i}"]},
                  {"id": f"x{i}", "type": "integrator", "ic": 0.5 if i == 0 else 0.0, "inputs": [f"n{i}"]},
                  {"id": f"n{i}", "type": "inverter", "inputs": [f"v{i}"]},
                  {"id": f"kx{i}", "type": "pot", "setting": 0.9, "input": f"x{i}"},
                  {"id": f"kc{i}", "type": "pot", "setting": 0.2, "input": f"v{i}"},
                  {"id": f"kn{i}", "type": "pot", "setting": 0.05, "input": f"x{j}"}]
    return make_patch(*comps)


def test_a_ring_of_any_size_is_three_segments():
    """Integrator outputs, then every inverter, then every pot: one loop each, whatever the size;
    in a stage only the inverters have a loop (the pots are read inside the integrators' sums)."""
    for stages in (2, 40):
        patch = _ring(stages)
        prog = table_program(patch, Layout(patch))
        seg, seg_s, srs, pk = prog[0], prog[10], prog[11], prog[12]
        assert [int(s) for s in seg[:, 0]] == [SEG["copy"], SEG["sum1"], SEG["fold"]]
        assert [int(s) for s in seg[:, 2] - seg[:, 1]] == [2 * stages, stages, 3 * stages]
        assert [int(s) for s in seg_s[:, 0]] == [SEG["sum1"]]
        assert int((pk >= 0).sum()) == 3 * stages          # every pot term, folded
        layout = Layout(patch)
        integ = prog[5]
        a = int(integ[integ[:, 0] == layout.signal["v0"]][0, 3])
        assert [int(q) for q in srs[a:a + 3]] == [layout.signal[s] for s in ("x0", "v0", f"x{stages - 1}")]


def test_a_pot_read_with_a_gain_other_than_one_is_not_folded():
    """A stage reads a folded term as one product (gain × setting)·input, exact only while the
    gain is 1; a pot read with gain 10 keeps its row, and the trace stays the straight-line
    kernel's bit for bit (the machine's input gains are 1 and 10)."""
    comps = [{"id": "ref", "type": "reference", "value": 0.7},
             {"id": "x", "type": "integrator", "ic": 0.3,
              "inputs": ["a", {"from": "b", "gain": 10}, "c", "ref"]},
             {"id": "y", "type": "integrator", "ic": -0.2, "inputs": ["a", "d"]},
             {"id": "a", "type": "pot", "setting": 0.37, "input": "y"},
             {"id": "b", "type": "pot", "setting": 0.013, "input": "x"},
             {"id": "c", "type": "pot", "setting": 0.29, "input": "y"},
             {"id": "d", "type": "pot", "setting": 0.61, "input": "x"},
             {"id": "s", "type": "summer", "inputs": [{"from": "c", "gain": 10}, "d"]}]
    patch = make_patch(*comps)
    assert foldable(patch) == {"a", "d"}
    runs = {}
    for kind in ("straight", "table"):
        c = AnalogConsole(patch, step=0.01, method="rk4", record=list(patch.order), kernel=kind)
        c.operate(500, final=True)
        runs[kind] = c.trace().values
    np.testing.assert_array_equal(runs["table"], runs["straight"])
    assert np.ptp(runs["table"][:, list(patch.order).index("x")]) > 0.1   # the states moved


#: Every row operation of the table kernel in one patch (folded and unfolded pots, a folded and
#: a row DAC, a constant DAC, the reference, summers of 1/2/3/5 inputs, a multiplier, an ADC, a
#: limiter, a generic element, integrators of 1/2/3/5 inputs), driven by the ramp
#: x = −0.3·t (a constant input: exact in every method up to rounding), so that the lamps of
#: x and its inverter y light at the first step start with 0.3·t > 1 (t = 3.34 at h = 0.01).
MIX = [{"id": "ref", "type": "reference", "value": 1.0},
       {"id": "k", "type": "pot", "setting": 0.3, "input": "ref"},
       {"id": "x", "type": "integrator", "ic": 0.0, "inputs": ["k"]},
       {"id": "y", "type": "inverter", "inputs": ["x"]},
       {"id": "kg", "type": "pot", "setting": 0.05, "input": "x"},
       {"id": "s2", "type": "summer", "inputs": [{"from": "kg", "gain": 10}, "y"]},
       {"id": "s3", "type": "summer", "inputs": ["x", "y", "ref"]},
       {"id": "s5", "type": "summer", "inputs": ["x", "y", "ref", "s2", "s3"]},
       {"id": "d", "type": "dac", "value": 0.4, "input": "x"},
       {"id": "df", "type": "dac", "value": -0.3, "input": "y"},
       {"id": "dc", "type": "dac", "value": 0.2},
       {"id": "mul", "type": "multiplier", "x": "d", "y": "y"},
       {"id": "a", "type": "adc", "input": "s3"},
       {"id": "lim", "type": "limiter", "input": "s5", "low": -0.4, "high": 0.3},
       {"id": "ab", "type": "abs", "input": "mul"},
       {"id": "kf", "type": "pot", "setting": 0.2, "input": "s2"},
       {"id": "i2", "type": "integrator", "ic": 0.1, "inputs": ["lim", "df"]},
       {"id": "i3", "type": "integrator", "ic": -0.2, "inputs": ["mul", "a", "dc"]},
       {"id": "i5", "type": "integrator", "ic": 0.0, "inputs": ["kf", "s3", "ab", "i2", "i3"]}]


def test_every_row_operation_gives_the_straight_line_trace_and_lamps():
    patch = make_patch(*MIX)
    prog = table_program(patch, Layout(patch))
    assert {int(s) for s in prog[0][:, 0]} == set(SEG.values())   # one patch, every operation
    assert [int(n) for n in prog[14][:, 0]] == [1, 2, 3, 5]      # integrators by inputs
    assert foldable(patch) == {"k", "df", "kf"}
    rec = list(patch.order)
    for method in ("euler", "heun", "rk4"):
        runs = {}
        for kind in ("straight", "table"):
            c = AnalogConsole(patch, step=0.01, method=method, record=rec, kernel=kind)
            c.run_schedule(5, 100)
            runs[kind] = c
        a, t = runs["straight"], runs["table"]
        np.testing.assert_array_equal(t.trace().values, a.trace().values, err_msg=method)
        np.testing.assert_array_equal(t.ovl_t, a.ovl_t)
        np.testing.assert_array_equal(t.ovl_peak, a.ovl_peak)
        if c_emitter.find_compiler() is not None:   # and the patch's C without FMA, bit for bit
            r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(a, 5, 100)
            np.testing.assert_array_equal(t.trace().values, r.values, err_msg=method)
            np.testing.assert_array_equal(t.ovl_t, r.ovl_t)
            np.testing.assert_array_equal(t.ovl_peak, r.ovl_peak)
        lamps = {o.id: o.first_time for o in t.overloads()}
        assert lamps["x"] == pytest.approx(3.34) and lamps["y"] == lamps["x"]
        assert t.peaks()["x"] == pytest.approx(1.5, abs=1e-9)     # 0.3 · 5 s
        moved = np.ptp(t.trace().values, axis=0)
        assert all(moved[rec.index(i)] > 0.01 for i in ("i2", "i3", "i5", "mul", "lim")), method


def test_pot_and_dac_settings_are_data_in_the_table_kernel():
    """A new pot setting or DAC value (folded or in a row) between runs: no recompile, and the
    trace is the straight-line kernel's with the same change."""
    patch = make_patch(*MIX)
    runs = {}
    for kind in ("straight", "table"):
        c = AnalogConsole(patch, step=0.01, method="rk4", record=["i5", "i2", "i3"], kernel=kind)
        c.operate(100)
        module, sigs = c.kernel.module, len(c.kernel.module.run_schedule.signatures)
        c.set_pot("k", 0.1)
        c.set_pot("kf", 0.7)
        c.set_dac("df", 0.5)
        c.set_dac("d", -0.6)
        c.operate(200, final=True)
        assert c.kernel.module is module and len(module.run_schedule.signatures) == sigs
        runs[kind] = c.trace().values
    np.testing.assert_array_equal(runs["table"], runs["straight"])
    # the change took: x's slope after step 100 is 0.1, so x(3 s) = −(0.3 + 0.1·2)
    x = AnalogConsole(patch, step=0.01, method="rk4", record=["x"], kernel="table")
    x.operate(100)
    x.set_pot("k", 0.1)
    x.operate(200, final=True)
    assert x.trace().values[-1, 0] == pytest.approx(-0.5, abs=1e-12)


def test_no_call_of_a_shared_pass_function_passes_an_int_or_bool_literal():
    """numba compiles a function once per literal argument value (``k=0``, ``start=True``, …):
    the table kernel's passes and its generic dispatch must be called with typed values
    (``np.int64(0)``, ``np.bool_(True)`` or variables), so that each compiles once."""
    import ast

    from hybridsim.machine.table import TABLE_LOCATE_SOURCE, TABLE_SOURCE
    shared = {"_generic", "_pass", "_eval", "_start_rest", "_elem"}
    calls = 0
    for source in (TABLE_SOURCE, TABLE_LOCATE_SOURCE):
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) in shared:
                calls += 1
                for arg in node.args:
                    lit = arg.operand if isinstance(arg, ast.UnaryOp) else arg
                    assert not (isinstance(lit, ast.Constant) and isinstance(lit.value, (bool, int))), \
                        f"{node.func.id}(…, {ast.unparse(arg)}, …)"
    assert calls >= 10      # the run loop's two passes, start, stage, probe, event, _start_rest …


#: One-input integrators: one on a pot read with gain 10 (kept in a row), one on a folded pot
#: (gain 1), of rate 1 at time scale 10 (coefficient 0.1) — the sling-load study's form (``dy`` = ∫ 10·negdv).  The derivative is
#: −rate·(gain·input), as codegen writes it; (−rate·gain)·input rounds differently (the table
#: kernel computed that until its one-input integrators kept the term's parentheses).
ONE_INPUT = [{"id": "x", "type": "integrator", "ic": 0.37, "rate": 1,
              "inputs": [{"from": "kx", "gain": 10}]},
             {"id": "kx", "type": "pot", "setting": 0.125, "input": "y"},
             {"id": "y", "type": "integrator", "ic": -0.29, "rate": 1, "inputs": ["ky"]},
             {"id": "ky", "type": "pot", "setting": 0.625, "input": "nx"},
             {"id": "nx", "type": "inverter", "inputs": ["x"]}]


def test_a_one_input_integrator_keeps_the_straight_line_order():
    patch = make_patch(*ONE_INPUT)
    assert foldable(patch) == {"ky"}
    rec = list(patch.order)
    runs = {}
    for kind in ("straight", "table"):
        c = AnalogConsole(patch, step=0.01, method="rk4", record=rec, kernel=kind, time_scale=10.0)
        c.run_schedule(5, 100)
        runs[kind] = c
    a, t = runs["straight"].trace().values, runs["table"].trace().values
    np.testing.assert_array_equal(t, a)
    if c_emitter.find_compiler() is not None:   # and the patch's C without FMA, bit for bit
        r = c_emitter.CKernel(patch, c_emitter.FLAGS_NO_FMA).run_schedule(runs["straight"], 5, 100)
        np.testing.assert_array_equal(t, r.values)
    # the harmonic oscillator x'' = −(0.1·10·0.125)·(0.1·0.625)·x, ω² = 7.8125e-3
    w = np.sqrt(0.1 * 10 * 0.125 * 0.1 * 0.625)
    tt = runs["table"].trace().t
    x = 0.37 * np.cos(w * tt) - 0.1 * 10 * 0.125 * (-0.29) / w * np.sin(w * tt)
    np.testing.assert_allclose(t[:, rec.index("x")], x, atol=1e-9)


def test_the_sling_load_tape_is_bit_identical_in_the_table_kernel(root):
    """The study tape (225 components, function generators, one-input gain-10 integrators):
    its first difference was at step 277, in ``dy``; 300 steps cover it."""
    from hybridsim.digital.console import analog_from_tape
    from hybridsim.tape.runtape import load_tape
    tape = load_tape(root / "runtapes" / "sling_load" / "built" / "sling_load_analog.yaml")
    rec = list(tape.patch.order)
    runs = {}
    for kind in ("straight", "table"):
        c = analog_from_tape(tape, kind, record=rec, record_every=1, overload_policy="flag")
        c.operate(300, final=True)
        runs[kind] = c.trace().values
    np.testing.assert_array_equal(runs["table"], runs["straight"])
    assert np.ptp(runs["table"][:, rec.index("dy")]) > 0   # the sling swings
