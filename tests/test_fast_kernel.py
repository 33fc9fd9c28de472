"""The ``fast`` kernel: each integrator's input folded into one coefficient per source, with
fused multiply-adds.  It rounds differently from the bit-identical kernels, so it is checked
against them to rounding; its lamps are the same (latched, first time, peak), and a pot or
DAC change is data to it as to them (no recompile)."""
from __future__ import annotations

import numpy as np
import pytest

from hybridsim import bench
from hybridsim.digital.console import analog_from_tape
from hybridsim.machine import AnalogConsole, Layout
from hybridsim.machine.codegen import fold_derivatives
from hybridsim.tape.runtape import load_tape

from conftest import RUNTAPES, make_patch
from test_kernels import _patch_for_kinds

RAMP = [{"id": "ref", "type": "reference", "value": 1.0},
        {"id": "k", "type": "pot", "setting": 0.3, "input": "ref"},
        {"id": "x", "type": "integrator", "ic": 0.0, "inputs": ["k"]},   # x = -0.3 t
        {"id": "y", "type": "inverter", "inputs": ["x"]},
        {"id": "g", "type": "pot", "setting": 0.5, "input": "y"},
        {"id": "z", "type": "integrator", "inputs": [{"from": "g", "gain": 10}, "x"]}]


def _pair(patch, **kw):
    return {kind: AnalogConsole(patch, kernel=kind, **kw) for kind in ("straight", "fast")}


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_fast_kernel_agrees_with_the_exact_one_on_every_element(method):
    patch = _patch_for_kinds()
    cons = _pair(patch, step=0.005, method=method, record=list(patch.order))
    for c in cons.values():
        c.operate(800, final=True)
    a, b = cons["straight"].trace().values, cons["fast"].trace().values
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-12)
    assert cons["fast"].relay_switches() == cons["straight"].relay_switches()
    assert cons["fast"].kernel.kind == "fast"


def test_fast_kernel_on_the_reference_workload():
    tape = load_tape(RUNTAPES / "reentry_ref.yaml")
    ids, table, scale = tape.dac_arrays()
    out = {}
    for kind in ("straight", "fast"):
        a = analog_from_tape(tape, kind)
        assert a.run_schedule(10, 1000, ids, table, scale) == 0
        tr = a.trace()
        out[kind] = (np.array([tr[n] for n in bench.STATE_NAMES]), a.relay_switches(), a.ovl_peak.copy())
    assert out["fast"][1] == out["straight"][1]
    diff = np.abs(out["fast"][0] - out["straight"][0]).max()
    assert 0.0 < diff < 1e-12        # different rounding, the same solution
    np.testing.assert_allclose(out["fast"][2], out["straight"][2], rtol=0, atol=1e-12)


def test_fast_kernel_lamps_latch_the_same_first_time_and_peak():
    patch = make_patch(*RAMP)
    cons = _pair(patch, step=0.01, record=["x", "z"])
    for c in cons.values():
        assert c.operate(500, final=True) == 0
    lamps = {kind: {o.id: o for o in c.overloads()} for kind, c in cons.items()}
    assert set(lamps["fast"]) == set(lamps["straight"]) == {"x", "y", "z"}
    for cid, o in lamps["straight"].items():
        assert lamps["fast"][cid].first_time == o.first_time
        assert lamps["fast"][cid].peak == pytest.approx(o.peak, rel=1e-14)
    assert lamps["fast"]["x"].first_time == pytest.approx(3.34, abs=1e-9)   # |0.3 t| > 1


def test_a_pot_change_is_data_to_the_fast_kernel():
    patch = make_patch(*RAMP)
    cons = _pair(patch, step=0.01, record=["z"])
    fast = cons["fast"]
    fast.operate(100, final=True)
    first = fast.trace().values.copy()
    module, n_sigs = fast.kernel.module, len(fast.kernel.module.run_schedule.signatures)
    for c in cons.values():
        c.set_pot("g", 0.2)
        c.reset()
        c.operate(100, final=True)
    assert fast.kernel.module is module
    assert len(module.run_schedule.signatures) == n_sigs == 1
    assert not np.array_equal(fast.trace().values, first)
    np.testing.assert_allclose(fast.trace().values, cons["straight"].trace().values, rtol=0, atol=1e-13)


def test_folded_derivatives_of_the_reference_patch():
    """43 DAC coefficients, each one product -rf x gain x DAC; pitch row: 4 states, a relay,
    the limiter and the constant reference.  The relays' and the limiter's input summers
    folded too: two state terms each (theta and 10 x k_pitch x q: -1 and -10 k_pitch)."""
    tape = load_tape(RUNTAPES / "reentry_ref.yaml")
    L = Layout(tape.patch)
    folded, lines = fold_derivatives(tape.patch, L)
    assert len(lines) == 43 + 4 * 2
    q = folded["q"]
    assert [b[0] if b else None for b, _ in q] == ["x", "x", "x", "x", "s", "s", None]
    assert all(ln.count("*") in (1, 2) for ln in lines[:43])
    assert set(folded) == {c.id for c in tape.patch.integrators} | {"e_pitch", "e_roll", "e_yaw", "flap_cmd"}
    pitch = dict(zip([b for b, _ in folded["e_pitch"]], [cf for _, cf in folded["e_pitch"]]))
    assert set(pitch) == {("x", L.state["theta"]), ("x", L.state["q"])}
    k = L.poff["k_pitch"]
    assert f"{pitch[('x', L.state['theta'])]} = (-1.0)" in lines
    assert f"{pitch[('x', L.state['q'])]} = (-10.0) * p[{k}]" in lines
    # a summer of more folded terms than inputs keeps its own sum (none here is wider)
    assert all(len(folded[c]) <= len(tape.patch.components[c].inputs)
               for c in ("e_pitch", "e_roll", "e_yaw", "flap_cmd"))


def test_fast_kernel_from_the_command_line(tmp_path, capsys):
    import json

    from hybridsim.cli import main
    assert main(["run", str(RUNTAPES / "harmonic.yaml"), "--set", "run.kernel=fast", "--out",
                 str(tmp_path), "--quiet"]) == 0
    assert json.loads((tmp_path / "harmonic_summary.json").read_text())["kernel"] == "fast"
    capsys.readouterr()
    assert main(["run", str(RUNTAPES / "harmonic.yaml"), "--set", "run.kernel=fastest", "--out",
                 str(tmp_path / "bad"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown kernel 'fastest'" in err[0] and "table or fast" in err[0]
