"""Which patches get the fused one-function loop (:func:`hybridsim.machine.kernel.fused_loop`).

Up to ``kernel.CHUNK`` components every patch is one function; above it, up to
``kernel.FUSED_UP_TO``, a patch without located elements is one function too, and a located
one is chunked.  Whichever it gets, the trace is bit for bit the other writing's."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import RELAY_OSCILLATOR_CORE, make_patch, set_chunk_size
from hybridsim.machine import AnalogConsole
from hybridsim.machine import kernel as kernel_mod
from hybridsim.tape.runtape import load_tape


def _chunked(source: str) -> bool:
    return "def _eval_0(" in source or "def _start_0(" in source


def _source(patch, tmp_path, monkeypatch) -> str:
    monkeypatch.setenv("HYBRIDSIM_CACHE", str(tmp_path))   # generated and imported, not compiled
    k = kernel_mod.compile_kernel(patch, "straight")
    return open(k.source_path, encoding="utf-8").read()


@pytest.mark.parametrize("tape, fused", [("reentry/built/reentry_saturating.yaml", True),
                                         ("reentry/built/reentry_saturating_mixed.yaml", True),
                                         ("reentry/built/reentry.yaml", True),
                                         ("sling_load/built/sling_load_analog.yaml", False)])
def test_the_saturating_reentry_tapes_are_one_function_and_the_sling_load_is_chunked(
        tape, fused, root, tmp_path, monkeypatch):
    patch = load_tape(root / "runtapes" / tape).patch
    assert kernel_mod.fused_loop(patch) is fused
    assert _chunked(_source(patch, tmp_path, monkeypatch)) is not fused


def test_a_located_patch_above_chunk_is_chunked(root, tmp_path, monkeypatch):
    patch = load_tape(root / "runtapes" / "reentry/built/reentry_saturating.yaml").patch
    relays = [c for c in patch.components.values() if c.type.name == "relay"]
    assert relays
    relays[0].spec["locate"] = True
    assert not kernel_mod.fused_loop(patch)
    source = _source(patch, tmp_path, monkeypatch)
    assert _chunked(source) and "def probe(" in source


def _run(patch, chunk, fused_up_to, monkeypatch):
    set_chunk_size(monkeypatch, chunk, fused_up_to)
    c = AnalogConsole(patch, step=0.01, method="rk4", record=list(patch.order), kernel="straight")
    c.operate(400, final=True)
    src = open(c.kernel.source_path, encoding="utf-8").read()
    return _chunked(src), c.trace().values, c.relay_switches(), c.ovl_peak.copy(), c.x.copy()


@pytest.mark.parametrize("locate", [False, True])
def test_above_chunk_the_choice_follows_located_elements_and_the_trace_is_the_same(locate, monkeypatch):
    comps = [dict(c) for c in RELAY_OSCILLATOR_CORE]   # 12 components: above chunks of 6
    next(c for c in comps if c["id"] == "rl")["locate"] = locate
    patch = make_patch(*comps)
    chosen = _run(patch, 6, 40, monkeypatch)
    other = _run(patch, 6, 6, monkeypatch) if not locate else _run(patch, 100, 100, monkeypatch)
    assert chosen[0] is locate                 # one function unless located
    assert other[0] is not locate
    assert sum(chosen[2].values()) > 0         # the relay switched
    for a, b in zip(chosen[1:], other[1:]):
        if isinstance(a, dict):
            assert a == b
        else:
            np.testing.assert_array_equal(a, b)
