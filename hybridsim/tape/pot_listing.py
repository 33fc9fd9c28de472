"""The pot listing (seed 5.3/5.4): every pot and DAC as set on the console, what it
realises, and a flag — one listing for ``tape build``, the setup before a run,
``hybridsim pots`` and ``hybridsim run``.

For a pot it shows the setting *requested* (by the tape, or computed by the scaling
program), the setting *dialled* (what a servo-set pot of the pot's resolution reaches,
and what the kernel uses) and their relative error; a pot whose error exceeds the
tape's ``pot_tolerance`` (default 1e-3) is flagged ``rounding``; a pot of ``resolution: 0``
is ``exact``.  For a DAC it shows its least significant bit in MU, against the peak of
the signal it carries and, where its table is in engineering units, in those units; a
DAC whose LSB is more than ``pot_tolerance`` of that peak is flagged ``coarse``.

A tape written by ``hybridsim tape build`` carries the scaling program's listing
(which input it feeds, gain, expression, value, advice); a hand-written tape has
only the patch's notes, and its pots are flagged here when poorly scaled.

These are the numbers; :mod:`hybridsim.report.pot_listing` renders them.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING


if TYPE_CHECKING:
    from ..machine.console import AnalogConsole
    from .runtape import RunTape

#: Pot settings below this are poorly scaled (seed 5.3: flagged on the listing).
POOR_SETTING = 0.05
#: Flags of the scaling program that stand whatever the rounding (wiring and range faults).
FAULT_FLAGS = (">1", "sign", "mismatch", "unused", "clip", "clips")


def _param(console: "AnalogConsole", cid: str, name: str) -> float:
    return float(console.overrides.get(cid, {}).get(name, console.patch[cid].params[name]))


def pot_row(cid: str, asked: float, dialled: float, resolution: float, tolerance: float,
            info: dict | None = None) -> dict:
    """Requested, dialled, relative error and flag of one pot."""
    info = info or {}
    error = abs(dialled - asked) / abs(asked) if asked else abs(dialled - asked)
    error = 0.0 if error < 1e-12 else error      # a setting that is a multiple of the step
    flag, advice = info.get("flag"), info.get("advice", "")
    if flag not in FAULT_FLAGS:
        if resolution <= 0:
            flag, advice, error = "exact", "resolution 0: set exactly", 0.0
        elif error > tolerance:
            flag = "rounding"
            advice = (f"dialled {dialled:.{decimals(resolution)}f} is {error:.2g} off {asked:.6g} (relative), "
                      f"beyond pot_tolerance {tolerance:g}: raise the setting (lower gain or rate, "
                      f"smaller scale)")
        elif asked < POOR_SETTING or info.get("flag") == "low":
            flag = "low"
            advice = advice if info.get("flag") == "low" else f"poorly scaled (setting below {POOR_SETTING:g})"
        else:
            flag, advice = "ok", ""
    return {"requested": asked, "dialled": dialled, "setting": dialled, "error": error,
            "resolution": resolution, "flag": flag, "advice": advice}


def dac_row(bits: float, peak_mu: float | None, scale: float | None, tolerance: float,
            info: dict | None = None) -> dict:
    """LSB of one DAC in MU, against its signal's peak and in the table's own units."""
    info = info or {}
    lsb = 2.0 ** (1.0 - bits)
    error = lsb / peak_mu if peak_mu else None
    flag, advice = info.get("flag", "ok"), info.get("advice", "")
    if flag not in FAULT_FLAGS and error is not None:
        if error > tolerance:
            flag = "coarse"
            advice = (f"LSB {lsb:.3g} MU is {error:.2g} of the signal's peak {peak_mu:.4g} MU, beyond "
                      f"pot_tolerance {tolerance:g}: more bits, or a larger scale on the DAC")
        elif flag == "coarse":
            flag, advice = "ok", ""
    return {"lsb": lsb, "error": error, "lsb_units": (lsb / abs(scale)) if scale else None,
            "bits": int(bits), "flag": flag, "advice": advice}


def pot_listing(tape: "RunTape", console: "AnalogConsole") -> list[dict]:
    """Rows for every pot and DAC: id, kind, feeds, gain, expression, value, requested,
    dialled (setting), error, flag, advice; DACs also lsb (MU), lsb_units, bits."""
    listing = {r["id"]: r for r in (tape.sections.get("pot_listing") or [])}
    tol = float(getattr(tape, "pot_tolerance", 1e-3))
    fed: dict[str, tuple[str, float]] = {}   # pot/DAC → (the amplifier it feeds, that input's gain)
    for comp in console.patch.components.values():
        for w in comp.sources():
            fed.setdefault(w.source, (comp.id, w.gain))
    rows = []
    for cid in console.patch.order:
        c = console.patch[cid]
        if c.kind not in ("pot", "dac"):
            continue
        info = listing.get(cid, {})
        row: dict = {"id": cid, "kind": c.kind}
        if c.kind == "pot":
            asked = console.overrides.get(cid, {}).get("setting", c.params["setting"])
            row.update(pot_row(cid, float(asked), console.pot_setting(cid), _param(console, cid, "resolution"),
                               tol, info))
        else:
            bits = _param(console, cid, "bits")
            peak = scale = None
            if cid in tape.dacs:
                d = tape.dacs[cid]
                mu = d.values * d.scale
                peak, scale = float(abs(mu).max()), d.scale
                setting = float(mu[0])
                if not info and peak > 1.0:
                    info = {"flag": "clips", "advice": f"table {mu.min():.4g}…{mu.max():.4g} MU exceeds full "
                                                       f"scale: use input gain 10 and a scale a tenth as large"}
            else:
                setting = info.get("setting", console.dac_value(cid))
            if info and "setting" in info:
                setting = info["setting"]
                peak = peak if peak is not None else abs(float(setting)) or None
            row.update(dac_row(bits, peak, scale, tol, info))
            row.update(requested=None, dialled=None, setting=setting, peak=peak)
        feeds, gain = fed.get(cid, ("", float("nan")))
        row.update(feeds=info.get("feeds", feeds), gain=info.get("gain", gain),
                   expression=info.get("expression", str(c.notes.get("realises", c.notes.get("note", "")))),
                   value=info.get("value", float("nan")))
        rows.append(row)
    return rows


def decimals(resolution: float) -> int:
    """Decimals that show a setting to its resolution."""
    return max(0, int(math.ceil(-math.log10(resolution) - 1e-9))) if resolution > 0 else 10
