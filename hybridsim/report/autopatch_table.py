"""The component count of a generated patch against the machine's complement."""
from __future__ import annotations

from rich.table import Table


def autopatch_table(summary: dict) -> Table:
    """Rows per element pool: used, available; the inverters the sign bookkeeping needed."""
    from ..tape.autopatch import POOL_OF
    tab = Table(title=f"automatic patch: {summary['components']} components, {summary['inverters']} inverter(s)",
                title_justify="left")
    for col in ("pool", "element types", "used", "machine has"):
        tab.add_column(col, justify="right" if col in ("used", "machine has") else "left")
    pools: dict[str, list[str]] = {}
    for kind, n in summary["counts"].items():
        pools.setdefault(POOL_OF[kind], []).append(f"{n} {kind}")
    for pool, have in summary["machine"].items():
        if pool in pools:
            used = sum(int(x.split()[0]) for x in pools[pool])
            tab.add_row(pool, ", ".join(pools[pool]), str(used), str(have))
    return tab
