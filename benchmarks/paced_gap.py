"""Paced against unpaced: is the integration of an interval slower when the run is paced?

    python benchmarks/paced_gap.py                       # the reference workload, exact kernel, 10 000x
    python benchmarks/paced_gap.py runtapes/reentry/built/reentry.yaml --time-scale 1000 --runs 2
    python benchmarks/paced_gap.py --kernel fast --processes 8 --md benchmarks/out/PACED_GAP.md

Both ways run the tape interrupt by interrupt through the same compiled frame loop; paced,
it also waits for each deadline (spinning on the wall clock) and hands back to Python on
every overrun.  Two comparisons, each A against B under the same load:

* *in one process*: ``--runs`` paced and unpaced runs taking turns (fresh consoles), so each
  pair is a few tens of ms apart;
* *alternating processes*: ``--processes`` fresh processes per mode, started A, B, A, B …,
  each doing ``--runs`` runs.

Per run: the median integration time of an interval, the median cycle, the overruns, and
for paced runs the median integration of the intervals that follow an overrun (handled in
Python just before) against the others.  Reported: medians over runs, the paired
paced ÷ unpaced ratio of the in-process turns, and the load average.  Writes a Markdown
section (default ``benchmarks/out/PACED_GAP.md``) and, with ``--json``, every run.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from rich.console import Console  # noqa: E402
from rich.progress import Progress  # noqa: E402

from hybridsim.bench.render import publish_section, reproduce_command  # noqa: E402
from hybridsim.digital.measure import interval_times  # noqa: E402

MODES = ("unpaced", "paced")


def _med(rows: list[dict], key: str) -> float | None:
    v = [r[key] for r in rows if r.get(key) is not None]
    return float(np.median(v)) if v else None


def _fmt(x: float | None, unit: str = " µs") -> str:
    return "–" if x is None else f"{x:.1f}{unit}"


def summary(rows: list[dict]) -> dict:
    """Medians over the runs of one mode."""
    return {"runs": len(rows), "analog_us": _med(rows, "analog_us"), "cycle_us": _med(rows, "cycle_us"),
            "analog_us_p25": float(np.percentile([r["analog_us"] for r in rows], 25)) if rows else None,
            "analog_us_p75": float(np.percentile([r["analog_us"] for r in rows], 75)) if rows else None,
            "overruns_per_run": _med(rows, "overruns"),
            "after_overrun_us": _med(rows, "after_overrun_us"), "other_us": _med(rows, "other_us")}


def markdown(doc: dict, command: str) -> str:
    a = doc["args"]
    lines = [
        "## Paced against unpaced: the integration of an interval",
        "",
        f"Measured by `{command}` on {platform.machine()} with {os.cpu_count()} cores, Python "
        f"{platform.python_version()}, load average {doc['load_before']} before and {doc['load_after']} after.  "
        f"Tape `{a['tape']}`, kernel `{doc['kernel']}`, paced at {a['time_scale']:,.0f}×; both modes run "
        "interrupt by interrupt through the compiled frame loop.  *integration* = median over runs of each "
        "run's median interval integration; *after an overrun* = the same over the intervals right after "
        "an overrun (handled in Python), *other* = the rest.",
        "",
        "| comparison | mode | runs | integration (p25–p75) | cycle | overruns per run | after an overrun / other |",
        "|---|---|--:|--:|--:|--:|--:|",
    ]
    for what, key in (("in one process, in turns", "in_process"), ("alternating processes", "processes")):
        for mode in MODES:
            s = doc[key][mode]
            if not s["runs"]:
                continue
            lines.append(f"| {what} | {mode} | {s['runs']} | {_fmt(s['analog_us'])} "
                         f"({_fmt(s['analog_us_p25'], '')}–{_fmt(s['analog_us_p75'])}) | {_fmt(s['cycle_us'])} "
                         f"| {s['overruns_per_run']:g} | {_fmt(s['after_overrun_us'])} / {_fmt(s['other_us'])} |")
    r = doc["paired_ratio"]
    lines += ["", f"Paired paced ÷ unpaced integration, in-process turns: median {r['median']:.3f} "
                  f"(p25 {r['p25']:.3f}, p75 {r['p75']:.3f}, {r['pairs']} pairs)." if r["pairs"] else ""]
    return "\n".join(lines) + "\n"


def _worker(args) -> int:
    rows = interval_times(args.tape, args.worker, time_scale=args.time_scale, runs=args.runs,
                          kernel=args.kernel, realtime=args.realtime)
    print(json.dumps(rows))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tape", nargs="?", default=str(ROOT / "runtapes" / "reentry_ref.yaml"))
    ap.add_argument("--kernel", default="straight", help="kernel kind (default: the exact straight-line one)")
    ap.add_argument("--time-scale", type=float, default=10000.0)
    ap.add_argument("--runs", type=int, default=8, help="runs per mode in one process, and per process")
    ap.add_argument("--processes", type=int, default=6, help="fresh processes per mode (0: none)")
    ap.add_argument("--realtime", action="store_true", help="paced runs with real-time scheduling")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "PACED_GAP.md"))
    ap.add_argument("--json")
    ap.add_argument("--worker", choices=MODES, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.runs < 1 or args.processes < 0 or not args.time_scale > 0:
        ap.error("--runs must be at least 1, --processes at least 0, --time-scale positive")
    if not Path(args.tape).is_file():
        ap.error(f"run tape not found: {args.tape}")
    if args.worker:
        return _worker(args)
    con = Console()
    load = lambda: ", ".join(f"{x:.2f}" for x in os.getloadavg())  # noqa: E731
    doc: dict = {"args": vars(args), "load_before": load()}
    inproc: dict[str, list] = {m: [] for m in MODES}
    procs: dict[str, list] = {m: [] for m in MODES}
    with Progress(console=con, transient=True) as progress:
        task = progress.add_task("in one process", total=args.runs)
        for _ in range(args.runs):
            for mode in MODES:
                inproc[mode] += interval_times(args.tape, mode, time_scale=args.time_scale, runs=1,
                                               kernel=args.kernel, realtime=args.realtime)
            progress.advance(task)
        task = progress.add_task("alternating processes", total=2 * args.processes)
        for _ in range(args.processes):
            for mode in MODES:
                cmd = [sys.executable, __file__, args.tape, "--worker", mode, "--kernel", args.kernel,
                       "--time-scale", repr(args.time_scale), "--runs", str(args.runs)]
                if args.realtime:
                    cmd.append("--realtime")
                out = subprocess.run(cmd, capture_output=True, text=True, check=True)
                procs[mode] += json.loads(out.stdout.strip().splitlines()[-1])
                progress.advance(task)
    doc["load_after"] = load()
    doc["kernel"] = inproc["paced"][0]["kernel"]
    doc["in_process"] = {m: summary(inproc[m]) for m in MODES}
    doc["processes"] = {m: summary(procs[m]) for m in MODES}
    ratios = [p["analog_us"] / u["analog_us"] for p, u in zip(inproc["paced"], inproc["unpaced"])]
    doc["paired_ratio"] = {"pairs": len(ratios), "median": float(np.median(ratios)),
                           "p25": float(np.percentile(ratios, 25)), "p75": float(np.percentile(ratios, 75))}
    doc["runs"] = {"in_process": inproc, "processes": procs}
    md = markdown(doc, reproduce_command("benchmarks/paced_gap.py", argv))
    path = publish_section(md, args.md, args.json, doc)
    con.print(md, highlight=False)
    con.print(f"wrote {path}" + (f" and {args.json}" if args.json else ""), highlight=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
