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
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from rich.table import Table
from .terminal import cell

if TYPE_CHECKING:
    from ..machine.console import AnalogConsole
    from ..tape.runtape import RunTape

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
            advice = (f"dialled {dialled:.{_decimals(resolution)}f} is {error:.2g} off {asked:.6g} (relative), "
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


def _decimals(resolution: float) -> int:
    return max(0, int(math.ceil(-math.log10(resolution) - 1e-9))) if resolution > 0 else 10


def _num(x, fmt: str) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def dac_note(row: dict) -> str:
    """A DAC's resolution against its signal: bits, LSB in MU, of the peak, in table units."""
    lsb = row.get("lsb")
    if lsb is None:
        return ""
    if not lsb > 0:      # a DAC with no bits set: exact values, nothing to say of a resolution
        return "ideal DAC (no quantisation)"
    bits = row.get("bits") or int(round(1.0 - math.log2(lsb)))
    peak = row.get("peak", row.get("setting"))
    note = f"{int(bits)} bits, LSB {lsb:.3g} MU"
    if row.get("error") is not None and peak:
        note += f" = {row['error']:.2g} of the signal's peak {abs(peak):.4g} MU"
    units = row.get("lsb_units")
    if units is not None and abs(units - lsb) > 1e-12 * lsb:
        note += f" = {units:.3g} in the coefficient's units"
    return note


def _dialled(row: dict) -> str:
    if row["kind"] == "dac":
        peak = row.get("peak", row.get("setting"))
        return "" if peak is None else f"peak {abs(peak):.4g}"
    if row.get("dialled") is None:
        return _num(row.get("setting"), "{:.4f}")
    res = row.get("resolution") or 0.0
    return f"{row['dialled']:.10g}" if res <= 0 else f"{row['dialled']:.{_decimals(res)}f}"


def _error(row: dict) -> str:
    if row["kind"] == "pot":
        if row.get("dialled") is None:
            return ""
        if (row.get("resolution") or 0.0) <= 0:
            return "exact"
        return "0" if row.get("error", 0.0) == 0 else f"{row['error']:.2g}"
    return "" if row.get("error") is None else f"LSB {row['error']:.2g}"


def pot_table(rows: list[dict], title: str = "pot listing"):
    """The listing as a rich table (flags in colour): requested, dialled, relative error;
    each row's advice follows the table, one line per row that has any (so the numbers fit
    an 80-column terminal and are never cut)."""
    from rich import box
    from rich.console import Group
    from rich.text import Text
    tab = Table(title=title, title_justify="left", box=box.SIMPLE_HEAD, pad_edge=False)
    for col, right, wrap in (("id", False, False), ("kind", False, False), ("feeds", False, True),
                             ("realises", False, True), ("value", True, False), ("requested", True, False),
                             ("dialled", True, False), ("rel. error", True, False), ("flag", False, False)):
        tab.add_column(col, justify="right" if right else "left", no_wrap=not wrap, overflow="fold")
    notes = []
    for row in rows:
        flag = row["flag"]
        style = "" if flag in ("ok", "exact") else ("yellow" if flag in ("low", "rounding", "coarse")
                                                    else "bold red")
        gain = row.get("gain")
        feeds = str(row.get("feeds", "")) + ("" if gain is None or (isinstance(gain, float) and math.isnan(gain))
                                             or gain == 1 else f" ×{gain:g}")
        tab.add_row(row["id"], row["kind"], feeds, str(row["expression"]), _num(row.get("value"), "{:.6g}"),
                    _num(row.get("requested"), "{:.6g}"), _dialled(row), _error(row),
                    cell(flag, style))
        advice = "; ".join(x for x in (row.get("advice", ""), dac_note(row) if row["kind"] == "dac" else "") if x)
        if advice:
            notes.append(Text.assemble((f"  {row['id']}", "bold"), f" ({flag}): {advice}"))
    return Group(tab, *notes) if notes else tab
