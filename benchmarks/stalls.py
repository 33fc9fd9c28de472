"""The machine's own stall floor: how often, and how long, a busy core is taken away.

    python benchmarks/stalls.py                  # 3 x 0.5 s each, ordinary and real-time scheduling
    python benchmarks/stalls.py --seconds 0.8 --repeats 10 --cycle-us 47 67 98

A compiled loop reads the wall clock (the one the paced frame loop uses) as fast as it
can and records every gap between two reads longer than 20 µs: a timer tick, an
interrupt, another process, or — on a virtual machine — the host taking the virtual CPU.
A paced interrupt whose cycle takes ``c`` µs of a ``b`` µs budget overruns when such a
gap longer than ``b - c`` falls inside the cycle, whatever the frame loop does; so this
is the floor under the sustained time scale (``benchmarks/paced.py``).  Real-time
scheduling (SCHED_FIFO, one CPU, mlockall, where permitted: ``hybridsim.digital.realtime``)
removes the other processes, not the host.  From the gaps, the ceiling: for each cycle of
``--cycle-us`` (the reference workload's interval is 47-78 µs on the ``fast`` kernel, 67-98 µs
on the exact one, in the VM's two speed states), the highest 1-2-5 time scale at which a
run of ``--interrupts`` interrupts expects at most 0.1 overrun events
(:func:`hybridsim.digital.measure.stall_ceiling`): what any kernel of that cycle could
sustain here.  Writes a Markdown section (default ``benchmarks/out/STALLS.md``), a plot of
the gaps per second longer than x (beside it, ``.png``) and, with ``--json``, every gap.
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from numba import njit  # noqa: E402
from rich.console import Console  # noqa: E402

from hybridsim.digital.measure import stall_ceiling  # noqa: E402
from hybridsim.digital.realtime import RealtimeSection  # noqa: E402
from hybridsim.machine.wallclock import wall_clock  # noqa: E402
from hybridsim.bench.render import publish_section, reproduce_command  # noqa: E402

MIN_GAP_S = 20e-6
THRESHOLDS_US = (20, 30, 50, 100, 200, 500, 1000)


@njit(nogil=True, cache=True)
def _gaps(seconds, out):
    """Spin for ``seconds`` reading the clock; (time, length) of every gap > MIN_GAP_S."""
    t0 = wall_clock()
    last = t0
    n = 0
    while last - t0 < seconds:
        t = wall_clock()
        if t - last > 20e-6 and n < out.shape[0]:
            out[n, 0] = t - t0
            out[n, 1] = t - last
            n += 1
        last = t
    return n


def measure(seconds: float, realtime: bool) -> dict:
    out = np.zeros((200_000, 2))
    _gaps(1e-3, out)                       # compiled / loaded before the measurement
    granted: list[str] = []
    if realtime:
        with RealtimeSection() as rt:
            granted = list(rt.granted)
            n = _gaps(seconds, out)
    else:
        n = _gaps(seconds, out)
    g = out[:n]
    lengths = g[:, 1] * 1e6
    return {"realtime": realtime, "granted": granted, "seconds": seconds, "gaps": int(n),
            "per_second_over_us": {str(t): float((lengths > t).sum() / seconds) for t in THRESHOLDS_US},
            "longest_us": float(lengths.max()) if n else 0.0,
            "stalled_fraction": float(g[:, 1].sum() / seconds) if n else 0.0,
            "gap_times_s": g[:, 0].tolist(), "gap_lengths_us": lengths.tolist()}


def measure_repeated(seconds: float, realtime: bool, repeats: int) -> dict:
    """``repeats`` spins of ``seconds``, their gaps pooled (0.2 s apart, so that real-time spins of
    up to 0.8 s stay within the kernel's real-time throttle, 0.95 s of every second)."""
    rows = []
    for _ in range(repeats):
        rows.append(measure(seconds, realtime))
        time.sleep(0.2)    # off the core between spins: a real-time spin stays within the throttle's share
    lengths = [g for r in rows for g in r["gap_lengths_us"]]
    total = seconds * repeats
    arr = np.array(lengths) if lengths else np.zeros(0)
    return {"realtime": realtime, "granted": rows[-1]["granted"], "seconds": total, "repeats": repeats,
            "gaps": len(lengths),
            "per_second_over_us": {str(t): float((arr > t).sum() / total) for t in THRESHOLDS_US},
            "longest_us": float(arr.max()) if arr.size else 0.0,
            "stalled_fraction": float(arr.sum() * 1e-6 / total),
            "longest_per_spin_us": [r["longest_us"] for r in rows],
            "gap_lengths_us": lengths}


def plot_gaps(rows: list[dict], path: Path, cycles_us: list[float]) -> Path:
    """Gaps per second longer than x against x, ordinary and real-time (the stall floor's
    tail; a paced cycle's spare is where its curve is read)."""
    from hybridsim.report.plots import xy_plot
    series = {}
    for r in rows:
        g = np.sort(np.array(r["gap_lengths_us"]))
        label = "real-time" if r["realtime"] else "ordinary"
        keep = g <= 1000.0                  # the budgets that matter: 1000x and above
        if keep.any():
            series[label] = (g[keep], (g.size - np.arange(g.size))[keep] / r["seconds"])
    spares = ", ".join(f"{100 - c:.0f}" for c in cycles_us if c < 100)
    return xy_plot(path, series, step=True, xlabel="gap longer than (µs)", ylabel="gaps per second",
                   title=f"The stall floor; at 10 000x the spare of cycles {', '.join(f'{c:g}' for c in cycles_us)} µs "
                         f"is {spares} µs")


def ceilings(rows: list[dict], cycles_us: list[float], interrupts: int) -> list[dict]:
    """:func:`stall_ceiling` of every cycle on every scheduling's pooled gaps."""
    return [{"realtime": r["realtime"], **stall_ceiling(r["gap_lengths_us"], r["seconds"], c, interrupts)}
            for r in rows for c in cycles_us]


def markdown(rows: list[dict], command: str, ceil: list[dict] | None = None) -> str:
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    lines = ["## The machine's stall floor", "",
             f"Measured by `{command}` on {platform.machine()} with {os.cpu_count()} cores, "
             f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average {load}.  A compiled "
             "loop reads the wall clock without pause; a gap between two reads is time the core was "
             "taken away.  A paced interrupt with cycle c of budget b overruns when a gap longer than "
             "b − c falls inside its cycle.", "",
             "| scheduling | " + " | ".join(f"gaps > {t} µs per s" for t in THRESHOLDS_US)
             + " | longest | time stalled |",
             "|---|" + "--:|" * (len(THRESHOLDS_US) + 2)]
    for r in rows:
        sched = ("real-time: " + (", ".join(r["granted"]) or "nothing granted")) if r["realtime"] else "ordinary"
        lines.append(f"| {sched} | " + " | ".join(f"{r['per_second_over_us'][str(t)]:.0f}" for t in THRESHOLDS_US)
                     + f" | {r['longest_us']:.0f} µs | {100 * r['stalled_fraction']:.1f} % |")
    lines.append("")
    if ceil:
        n = ceil[0]["interrupts"]
        lines += [f"The ceiling these stalls allow a run of {n} interrupts of 1 s (the reference workload): "
                  "the highest 1-2-5 time scale at which a run expects at most 0.1 overrun events (a gap "
                  "longer than the cycle's spare falling in its cycle or in the wait just before it; gaps "
                  "at random times), and the expected events per run at 10 000×:", "",
                  "| scheduling | cycle µs | ceiling | events per run there | at 10 000×: events per run, "
                  "P(clean run) |", "|---|--:|--:|--:|--:|"]
        for c in ceil:
            lad = {row["time_scale"]: row for row in c["ladder"]}
            top = lad.get(10000.0)
            ceiling = "–" if c["time_scale"] is None else f"{c['time_scale']:,.0f}×"
            there = "–" if c["time_scale"] is None else f"{c['ladder'][-1]['events']:.2f}"
            at10k = "–" if top is None else f"{top['events']:.1f}, {100 * top['p_clean']:.0f} %"
            lines.append(f"| {'real-time' if c['realtime'] else 'ordinary'} | {c['cycle_us']:.0f} | "
                         f"{ceiling} | {there} | {at10k} |")
        lines.append("")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=0.5,
                    help="spin this long each time (real-time: at most 0.8 s, or the kernel's real-time "
                         "throttle takes the core for 50 ms, which a paced run of 40 ms never meets)")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "STALLS.md"))
    ap.add_argument("--json", help="also write every gap to this JSON file")
    ap.add_argument("--png", help="the gaps' plot (default: beside --md, .png)")
    ap.add_argument("--repeats", type=int, default=3, help="spins per scheduling, gaps pooled (default 3)")
    ap.add_argument("--cycle-us", type=float, nargs="+", default=[47.0, 67.0, 98.0],
                    help="cycles (µs) to give the ceiling of (default: the reference workload's interval "
                         "on the fast and the exact kernel, 47 67 98)")
    ap.add_argument("--interrupts", type=int, default=395, help="interrupts of a run (default 395)")
    args = ap.parse_args(argv)
    if not 0 < args.seconds <= 60:
        ap.error("--seconds must be above 0 and at most 60")
    if not 1 <= args.repeats <= 1000:
        ap.error("--repeats must be 1 to 1000")
    if not all(0 < c < 1e6 for c in args.cycle_us):
        ap.error("--cycle-us: each cycle above 0 and below 1e6 µs")
    if not 1 <= args.interrupts <= 10**9:
        ap.error("--interrupts must be 1 to 1e9")
    rows = [measure_repeated(args.seconds, rt, args.repeats) for rt in (False, True)]
    ceil = ceilings(rows, args.cycle_us, args.interrupts)
    md = markdown(rows, reproduce_command("benchmarks/stalls.py", argv), ceil)
    con = Console()
    con.print(md, highlight=False, markup=False)
    publish_section(md, args.md, args.json, {"rows": rows, "ceilings": ceil,
                                             "load_average": list(os.getloadavg())})
    png = plot_gaps(rows, Path(args.png) if args.png else Path(args.md).with_suffix(".png"), args.cycle_us)
    con.print(f"wrote {args.md} and {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
