"""The machine's own stall floor: how often, and how long, a busy core is taken away.

    python benchmarks/stalls.py                  # 0.5 s each, ordinary and real-time scheduling
    python benchmarks/stalls.py --seconds 2 --md benchmarks/out/STALLS.md

A compiled loop reads the wall clock (the one the paced frame loop uses) as fast as it
can and records every gap between two reads longer than 20 µs: a timer tick, an
interrupt, another process, or — on a virtual machine — the host taking the virtual CPU.
A paced interrupt whose cycle takes ``c`` µs of a ``b`` µs budget overruns when such a
gap longer than ``b - c`` falls inside the cycle, whatever the frame loop does; so this
is the floor under the sustained time scale (``benchmarks/paced.py``).  Real-time
scheduling (SCHED_FIFO, one CPU, mlockall, where permitted: ``hybridsim.digital.realtime``)
removes the other processes, not the host.  Writes a Markdown section (default
``benchmarks/out/STALLS.md``) and, with ``--json``, every gap.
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

from hybridsim.digital.realtime import RealtimeSection  # noqa: E402
from hybridsim.machine.wallclock import wall_clock  # noqa: E402
from hybridsim.bench.render import publish_section, reproduce_command  # noqa: E402

MIN_GAP_S = 20e-6
THRESHOLDS_US = (20, 50, 100, 200, 500, 1000)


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


def markdown(rows: list[dict], command: str) -> str:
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
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=0.5,
                    help="spin this long for each scheduling (real-time: under 0.95 s, or the kernel's "
                         "real-time throttle takes 50 ms of every second)")
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "out" / "STALLS.md"))
    ap.add_argument("--json", help="also write every gap to this JSON file")
    args = ap.parse_args(argv)
    if not 0 < args.seconds <= 60:
        ap.error("--seconds must be above 0 and at most 60")
    rows = [measure(args.seconds, rt) for rt in (False, True)]
    md = markdown(rows, reproduce_command("benchmarks/stalls.py", argv))
    con = Console()
    con.print(md, highlight=False, markup=False)
    publish_section(md, args.md, args.json, {"rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
