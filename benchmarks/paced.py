"""Paced-run benchmark: the highest time scale each example tape sustains without a
priority-interrupt overrun, and the digital console's per-interrupt overhead.

    python benchmarks/paced.py                 # every tape in runtapes/
    python benchmarks/paced.py runtapes/paced_mathieu.yaml --md benchmarks/PACED.md

Writes a Markdown section (default ``benchmarks/PACED.md``) for the README and,
with ``--json FILE``, every figure as JSON.  Definitions: :mod:`hybridsim.digital.measure`.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rich.console import Console  # noqa: E402
from rich.table import Table  # noqa: E402

from hybridsim.digital.measure import measure_paced  # noqa: E402
from hybridsim.errors import HybridsimError  # noqa: E402
from hybridsim.report.files import write_json, write_text  # noqa: E402


def default_tapes() -> list[Path]:
    """Every run tape in runtapes/ that runs on its own (built and optimiser tapes included)."""
    return sorted(p for p in (ROOT / "runtapes").glob("*.yaml"))


def fmt_ts(v) -> str:
    return "–" if v is None else f"{v:,.0f}×"


def markdown(rows: list[dict], skipped: list[tuple[str, str]], command: str) -> str:
    cpu = os.cpu_count()
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    lines = [
        "## Paced runs: sustained time scale and per-interrupt overhead",
        "",
        f"Measured by `{command}` on {platform.machine()} with {cpu} cores, Python "
        f"{platform.python_version()}, {time.strftime('%Y-%m-%d')}, load average {load}.",
        "",
        "*sustained* = the highest time scale on a 1-2-5 ladder at which two paced runs of the tape had no "
        "overrun at all (every interrupt's cycle within its wall budget interval/β); *limit* = interval / "
        "median cycle time, what the machine could do without the tail; *overhead* = wall time per interrupt "
        "of the interrupt-by-interrupt loop (ADC sampling, next table row, DAC transfer, one compiled call "
        "per interval, the log) beyond the integration itself; *program* = what the tape's digital program "
        "adds; *threaded* = the overhead when the analog interval runs in a worker thread (`pace.overlap`); "
        "*real-time scheduling* = the same ladder with `pace.realtime` (SCHED_FIFO, mlockall, one CPU, where "
        "the OS permits); "
        "*at tape β* = one paced run at the tape's own time scale (its first 2 s of wall time at most).  "
        "Figures are from a shared 2-core VM on which other work ran at the same time "
        "(load average given below); stalls of a few ms from that load are what limit the sustained "
        "time scale of the longer tapes.",
        "",
        "| tape | interrupts × interval | integration / interval | overhead | program | threaded overhead "
        "| limit | sustained (budget) | sustained, real-time scheduling | at tape β: wall, overruns |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        run = r["tape_time_scale_run"]
        lines.append(
            f"| `{Path(r['tape']).name}` | {r['interrupts']} × {r['interval_s']:g} s "
            f"| {r['analog_us_per_interval']:.1f} µs | {r['bare_overhead_us']:.1f} µs | {r['program_us']:.1f} µs "
            f"| {r['overlap_overhead_us']:.1f} µs | {fmt_ts(r['cycle_limit_time_scale'])} "
            f"| {fmt_ts(r['sustained_time_scale'])} ({r['budget_us_at_sustained'] or float('nan'):.0f} µs) "
            f"| {fmt_ts(r['sustained_time_scale_realtime'])} "
            f"| {run['time_scale']:,.0f}×: {run['wall_s']:.3f} s (length/β = {run['expected_wall_s']:.3f} s"
            f"{'' if run['whole_run'] else ', first ' + str(run['interrupts']) + ' interrupts'}), "
            f"{run['overruns']} |")
    if skipped:
        lines += ["", "Not measured: " + "; ".join(f"`{n}` ({why})" for n, why in skipped) + "."]
    lines += [
        "",
        "Design consequence: the digital console runs sequentially (sample → tasks → transfer → integrate). "
        "Handing each interval to a `nogil` worker thread costs more per interrupt than the integration "
        "it would overlap, so `pace.overlap` stays off by default.  The sustained time scale is set by the "
        "tail of the cycle time (occasional scheduler/VM stalls of 0.1–1 ms), not by its median.",
        "",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tapes", nargs="*", help="run tapes (default: every tape in runtapes/)")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "PACED.md"), help="Markdown section to write")
    ap.add_argument("--json", help="also write every figure to this JSON file")
    ap.add_argument("--trials", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    con = Console()
    tapes = [Path(t) for t in args.tapes] or default_tapes()
    rows, skipped = [], []
    for t in tapes:
        try:
            con.print(f"measuring {t.name} …", highlight=False)
            r = measure_paced(t, repeats=args.repeats, trials=args.trials)
        except HybridsimError as exc:
            skipped.append((t.name, str(exc).split(":")[-1].strip()[:80]))
            continue
        r["tape"] = str(Path(r["tape"]).resolve().relative_to(ROOT)) if Path(r["tape"]).resolve().is_relative_to(ROOT) else r["tape"]
        rows.append(r)
    table = Table(title="paced runs")
    for col in ("tape", "interrupts", "integration µs", "overhead µs", "program µs", "threaded µs",
                "limit", "sustained", "sustained RT", "at tape β"):
        table.add_column(col, justify="left" if col == "tape" else "right")
    for r in rows:
        run = r["tape_time_scale_run"]
        table.add_row(Path(r["tape"]).name, str(r["interrupts"]), f"{r['analog_us_per_interval']:.1f}",
                      f"{r['bare_overhead_us']:.1f}", f"{r['program_us']:.1f}", f"{r['overlap_overhead_us']:.1f}",
                      fmt_ts(r["cycle_limit_time_scale"]), fmt_ts(r["sustained_time_scale"]),
                      fmt_ts(r["sustained_time_scale_realtime"]),
                      f"{run['time_scale']:,.0f}×: {run['wall_s']:.3f} s, {run['overruns']} overruns")
    con.print(table)
    cmd = "python benchmarks/paced.py" + ("".join(f" {a}" for a in (argv if argv is not None else sys.argv[1:])))
    md = Path(args.md)
    write_text(md, markdown(rows, skipped, cmd.strip()))
    if args.json:
        write_json(args.json, {"rows": rows, "skipped": skipped})
    con.print(f"wrote {md}" + (f" and {args.json}" if args.json else ""), highlight=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
