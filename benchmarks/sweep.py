"""Sweep benchmark: a Monte Carlo of the reference workload (runtapes/reentry_ref.yaml,
395 000 RK4 steps per run) on a Dask LocalCluster of 1 and of 2 single-threaded workers
(and, for comparison, in this process on all cores): runs/s and the speed-up.

    python benchmarks/sweep.py                       # 2 000 runs
    python benchmarks/sweep.py --runs 200 --md benchmarks/SWEEP.md

Every configuration runs the same seeded samples; the script checks that their results
are bit-identical.  The cluster's start is timed apart and not counted in runs/s.
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

import hybridsim as hs  # noqa: E402
from hybridsim.report.files import write_json, write_text  # noqa: E402

TAPE = ROOT / "runtapes" / "reentry_ref.yaml"
#: What varies: the two gain pots ±20 %, the initial angle of attack, one aerodynamic DAC table.
SPEC = {"mode": "monte_carlo", "seed": 2026,
        "vary": [{"pot": "g_alpha", "low": 0.16, "high": 0.24},
                 {"pot": "g_q", "low": 0.04, "high": 0.06},
                 {"ic": "alpha", "mean": 0.1, "sd": 0.01},
                 {"dac": "a_0_0", "low": 0.9, "high": 1.1}]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2000)
    ap.add_argument("--chunk", type=int, default=50)
    ap.add_argument("--md", default=str(ROOT / "benchmarks" / "SWEEP.md"))
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    tape = hs.load_tape(TAPE)
    spec = dict(SPEC, runs=args.runs)
    hs.sweep(tape, dict(spec, runs=2), chunk=2)          # compile/load the kernel in this process
    rows, ref = [], None
    load0 = os.getloadavg()
    for label, kw in (("Dask LocalCluster, 1 worker", {"engine": "dask", "workers": 1}),
                      ("Dask LocalCluster, 2 workers", {"engine": "dask", "workers": 2}),
                      ("this process (numba, 2 threads), --local", {"engine": "local"})):
        t0 = time.perf_counter()
        res = hs.sweep(tape, spec, chunk=args.chunk, **kw)
        wall = time.perf_counter() - t0
        same = None
        if ref is None:
            ref = res
        else:
            same = all(np.array_equal(ref.columns[k], res.columns[k]) for k in ref.columns)
        rows.append({"engine": label, "runs": int(res.done.sum()), "chunks": res.chunks, "wall_s": wall,
                     "cluster_start_s": res.startup_s, "runs_per_s": res.runs_per_s,
                     "bit_identical_to_1_worker": same})
        print(f"{label}: {res.runs_per_s:.1f} runs/s ({wall:.1f} s wall, cluster start {res.startup_s:.1f} s)",
              flush=True)
    speedup = rows[1]["runs_per_s"] / rows[0]["runs_per_s"]
    load1 = os.getloadavg()
    lines = [
        "## Sweep on Dask distributed (`benchmarks/sweep.py`)", "",
        f"{args.runs}-run Monte Carlo of the reference workload (`runtapes/reentry_ref.yaml`, 395 000 RK4 steps "
        f"a run; g_alpha, g_q, IC alpha and DAC a_0_0's scale varied, seed {SPEC['seed']}), {args.chunk} runs per "
        f"task (one compiled batch each).  Measured {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())} on "
        f"{os.cpu_count()} cores ({platform.processor() or platform.machine()}), a machine shared with other "
        f"jobs: load average {load0[0]:.2f} at the start, {load1[0]:.2f} at the end — the figures are noisy.", "",
        "| engine | runs | tasks | wall s | cluster start s | runs/s | bit-identical to 1 worker |",
        "|---|--:|--:|--:|--:|--:|:-:|",
    ]
    for r in rows:
        same = "–" if r["bit_identical_to_1_worker"] is None else ("yes" if r["bit_identical_to_1_worker"] else "**no**")
        lines.append(f"| {r['engine']} | {r['runs']} | {r['chunks']} | {r['wall_s']:.1f} | "
                     f"{r['cluster_start_s']:.1f} | {r['runs_per_s']:.1f} | {same} |")
    lines += ["", f"Speed-up 2 workers ÷ 1 worker: **{speedup:.2f}×** (goal ≥ 1.8×: "
                  f"{'met' if speedup >= 1.8 else 'not met'}).", ""]
    write_text(args.md, "\n".join(lines))
    if args.json:
        write_json(args.json, {"rows": rows, "speedup": speedup, "load": [load0, load1]})
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
