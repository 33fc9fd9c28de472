"""The pot listing rendered (seed 5.3/5.4): the rows of
:func:`hybridsim.tape.pot_listing.pot_listing` as a rich table, flags in colour, each
row's advice and a DAC's resolution after it."""
from __future__ import annotations

import math

from rich.table import Table

from ..tape.pot_listing import decimals
from .terminal import cell


def _num(x, fmt: str) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def dac_note(row: dict) -> str:
    """A DAC's resolution against its signal: bits, LSB in MU, of the peak, in table units."""
    lsb = row.get("lsb")
    if not lsb:      # not worked out: a DAC the scaling flagged (clips, mismatch) before its LSB
        return ""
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
    return f"{row['dialled']:.10g}" if res <= 0 else f"{row['dialled']:.{decimals(res)}f}"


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
