"""Paced-run benchmark: the highest time scale each example tape sustains without a
priority-interrupt overrun, and the digital console's per-interrupt overhead.

    python benchmarks/paced.py                 # every tape in runtapes/, then the reference workload
    python benchmarks/paced.py runtapes/paced_mathieu.yaml --md benchmarks/PACED.md
    python benchmarks/paced.py --reference-only --reference-runs 20

Writes a Markdown section (default ``benchmarks/PACED.md``) for the README and,
with ``--json FILE``, every figure as JSON.  Definitions: :mod:`hybridsim.digital.measure`.

The reference workload (``--reference``, default ``runtapes/reentry_ref.yaml``) gets its own
table: for each kernel (``--kernels``, default the exact ``straight`` and the ``fast`` one)
and without and with real-time scheduling, the highest 1-2-5 time scale at which
``--trials`` whole paced runs had no overrun, and ``--reference-runs`` whole runs at
``--reference-time-scale`` (default 10 000×, the issue's goal): runs with no overrun, the
overruns, and the cycle p50/p99/max of the first 10 interrupts and of the rest.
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

from hybridsim.digital.measure import (measure_at_time_scale, measure_paced,  # noqa: E402
                                       sustained_time_scale)
from hybridsim.errors import HybridsimError  # noqa: E402
from hybridsim.bench.render import publish_section, reproduce_command  # noqa: E402


def default_tapes() -> list[Path]:
    """Every run tape in runtapes/ that runs on its own (built and optimiser tapes included)."""
    return sorted(p for p in (ROOT / "runtapes").glob("*.yaml"))


def fmt_ts(v) -> str:
    return "–" if v is None else f"{v:,.0f}×"


def fmt_us(d: dict) -> str:
    return "–" if d["p50"] is None else f"{d['p50']:.0f} / {d['p99']:.0f} / {d['max']:.0f} µs"


def reference_markdown(ref: list[dict], load_before: str) -> list[str]:
    """The reference workload's table (one row per kernel and scheduling)."""
    if not ref:
        return []
    r0 = ref[0]["at"]
    lines = [
        "",
        f"### The reference workload paced: `{Path(ref[0]['at']['tape']).name}`",
        "",
        f"{r0['interrupts']} interrupts of {r0['interval_s']:g} s; "
        f"at {r0['time_scale']:,.0f}× each has a wall budget of {r0['budget_us']:.0f} µs "
        f"(the run in {r0['expected_wall_s'] * 1e3:.1f} ms).  *sustained* = the highest 1-2-5 time "
        "scale at which every one of the trials (whole runs) had no overrun; the runs at the "
        "fixed time scale count overruns without dropping β (its floor is set to it); cycle = "
        "wake at the deadline → DACs loaded → interval integrated, per interrupt, over all runs.  "
        f"Load average at the start of this table: {load_before}.",
        "",
        f"| kernel | scheduling | sustained (trials) | at {r0['time_scale']:,.0f}×: runs with 0 overruns "
        "| overruns per run | cycle, first 10: p50 / p99 / max | cycle, the rest: p50 / p99 / max |",
        "|---|---|--:|--:|--:|--:|--:|",
    ]
    for r in ref:
        a, su = r["at"], r["sustained"]
        sched = ("real-time: " + (", ".join(a["granted"].get("granted", [])) or "nothing granted")
                 if a["realtime"] else "ordinary")
        lines.append(f"| `{a['kernel']}` | {sched} | {fmt_ts(su['sustained_time_scale'])} ({su['trials']}) "
                     f"| {a['clean_runs']} of {a['runs']} | {', '.join(map(str, a['overruns_per_run']))} "
                     f"| {fmt_us(a['first_us'])} | {fmt_us(a['rest_us'])} |")
    return lines


def markdown(rows: list[dict], skipped: list[tuple[str, str]], command: str,
             ref: list[dict] | None = None, ref_load: str = "") -> str:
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
        "of the interrupt-by-interrupt loop without the tape's program beyond the integration itself — the "
        "compiled frame loop (sample, next table row, DAC transfer, integration, log and the wait for the "
        "deadline of many interrupts in one compiled call); *Python loop* = the same for the Python "
        "interrupt loop (one compiled call per interval), which a tape with a digital program runs; "
        "*program* = what the tape's digital program adds to the Python loop; "
        "*threaded* = the overhead when the analog interval runs in a worker thread (`pace.overlap`); "
        "*real-time scheduling* = the same ladder with `pace.realtime` (SCHED_FIFO, mlockall, one CPU, where "
        "the OS permits); "
        "*at tape β* = one paced run at the tape's own time scale (its first 2 s of wall time at most).  "
        "Figures are from a shared 2-core VM on which other work ran at the same time "
        "(load average given below); stalls of a few ms from that load are what limit the sustained "
        "time scale of the longer tapes.",
        "",
        "| tape | interrupts × interval | integration / interval | overhead | Python loop | program "
        "| threaded overhead | limit | sustained (budget) | sustained, real-time scheduling "
        "| at tape β: wall, overruns |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        run = r["tape_time_scale_run"]
        lines.append(
            f"| `{Path(r['tape']).name}` | {r['interrupts']} × {r['interval_s']:g} s "
            f"| {r['analog_us_per_interval']:.1f} µs | {r['bare_overhead_us']:.1f} µs "
            f"| {r['python_loop_overhead_us']:.1f} µs | {r['program_us']:.1f} µs "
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
    ]
    if not rows:     # the reference workload alone: the title, the machine, its table
        lines = lines[:3]
    lines += reference_markdown(ref or [], ref_load)
    lines.append("")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("tapes", nargs="*", help="run tapes (default: every tape in runtapes/)")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "PACED.md"), help="Markdown section to write")
    ap.add_argument("--json", help="also write every figure to this JSON file")
    ap.add_argument("--trials", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--reference", default=str(ROOT / "runtapes" / "reentry_ref.yaml"),
                    help="the reference workload's tape (its own table)")
    ap.add_argument("--no-reference", action="store_true", help="leave the reference workload's table out")
    ap.add_argument("--reference-only", action="store_true", help="only the reference workload's table")
    ap.add_argument("--reference-runs", type=int, default=10, help="whole runs at the fixed time scale")
    ap.add_argument("--reference-time-scale", type=float, default=10000.0)
    ap.add_argument("--kernels", default="straight,fast", help="kernel kinds for the reference workload")
    args = ap.parse_args(argv)
    if args.reference_runs < 1 or args.trials < 1:
        ap.error("--reference-runs and --trials must be at least 1")
    con = Console()
    tapes = [] if args.reference_only else ([Path(t) for t in args.tapes] or default_tapes())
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
    if tapes:
        con.print(table)
    ref: list[dict] = []
    ref_load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    if not args.no_reference:
        for kernel in [k.strip() for k in args.kernels.split(",") if k.strip()]:
            for realtime in (False, True):
                con.print(f"reference workload: {kernel} kernel, "
                          f"{'real-time' if realtime else 'ordinary'} scheduling …", highlight=False)
                at = measure_at_time_scale(args.reference, args.reference_time_scale, runs=args.reference_runs,
                                           kernel=kernel, realtime=realtime)
                su = sustained_time_scale(args.reference, kernel=kernel, realtime=realtime, trials=args.trials)
                ref.append({"at": at, "sustained": su})
                con.print(f"  sustained {fmt_ts(su['sustained_time_scale'])}; at "
                          f"{args.reference_time_scale:,.0f}×: {at['clean_runs']} of {at['runs']} runs clean, "
                          f"overruns {at['overruns_per_run']}, cycle first 10 {fmt_us(at['first_us'])}, "
                          f"rest {fmt_us(at['rest_us'])}", highlight=False)
    md = publish_section(markdown(rows, skipped, reproduce_command("benchmarks/paced.py", argv), ref, ref_load),
                         args.md, args.json, {"rows": rows, "skipped": skipped, "reference": ref})
    con.print(f"wrote {md}" + (f" and {args.json}" if args.json else ""), highlight=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
