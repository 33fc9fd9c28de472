"""The pot listing (seed 5.3/5.4): every pot and DAC as set on the console, what it
realises, and a flag — one listing for ``tape build``, the setup before a run,
``hybridsim pots`` and ``hybridsim run``.

A tape written by ``hybridsim tape build`` carries the scaling program's listing
(which input it feeds, gain, expression, value, advice); a hand-written tape has
only the patch's notes, and its pots are flagged here when poorly scaled.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from rich.markup import escape
from rich.table import Table
from .terminal import cell

if TYPE_CHECKING:
    from ..machine.console import AnalogConsole
    from ..tape.runtape import RunTape

#: Pot settings below this are poorly scaled (seed 5.3: flagged on the listing).
POOR_SETTING = 0.05


def pot_listing(tape: "RunTape", console: "AnalogConsole") -> list[dict]:
    """Rows for every pot and DAC: id, kind, feeds, gain, expression, value, setting, flag, advice."""
    listing = {r["id"]: r for r in (tape.sections.get("pot_listing") or [])}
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
        if c.kind == "pot":
            asked = console.overrides.get(cid, {}).get("setting", c.params["setting"])
            setting = console.pot_setting(cid)
            flag, advice = info.get("flag"), info.get("advice", "")
            if flag is None:
                flag = "low" if asked < POOR_SETTING else "ok"
                advice = f"poorly scaled (setting below {POOR_SETTING:g})" if flag == "low" else ""
        elif info:
            setting, asked, flag, advice = info.get("setting", float("nan")), None, info.get("flag", "ok"), \
                info.get("advice", "")
        elif cid in tape.dacs:
            d = tape.dacs[cid]
            mu = d.values * d.scale
            setting, asked = float(mu[0]), None
            clips = float(abs(mu).max()) > 1.0
            flag = "clips" if clips else "ok"
            advice = (f"table {mu.min():.4g}…{mu.max():.4g} MU" + (" exceeds full scale: use input gain 10"
                      " and a scale a tenth as large" if clips else "") + f", {int(c.params['bits'])} bits")
        else:
            setting, asked = console.dac_value(cid), None
            flag, advice = "ok", f"{int(c.params['bits'])} bits"
        feeds, gain = fed.get(cid, ("", float("nan")))
        rows.append({"id": cid, "kind": c.kind, "feeds": info.get("feeds", feeds),
                     "gain": info.get("gain", gain),
                     "expression": info.get("expression", str(c.notes.get("realises", c.notes.get("note", "")))),
                     "value": info.get("value", float("nan")), "setting": setting, "requested": asked,
                     "flag": flag, "advice": advice})
    return rows


def _num(x, fmt: str) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def pot_table(rows: list[dict], title: str = "pot listing") -> Table:
    """The listing as a rich table (flags in colour)."""
    tab = Table(title=title, title_justify="left")
    for col in ("id", "kind", "feeds", "gain", "expression", "value", "setting", "flag", "advice"):
        tab.add_column(col, justify="right" if col in ("value", "setting", "gain") else "left")
    for row in rows:
        flag = row["flag"]
        style = "" if flag == "ok" else ("yellow" if flag == "low" else "bold red")
        tab.add_row(row["id"], row["kind"], row.get("feeds", ""), _num(row.get("gain"), "{:g}"),
                    escape(str(row["expression"])), _num(row.get("value"), "{:.6g}"),
                    _num(row.get("setting"), "{:.4f}"), cell(flag, style),
                    escape(str(row.get("advice", ""))))
    return tab
