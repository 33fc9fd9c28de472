"""Two generated kernels of one tape, A against B: bit for bit the same run, and ns/step in turns.

    python benchmarks/kernel_ab.py --dump new.py                  # this checkout's kernel source
    git stash; python benchmarks/kernel_ab.py --dump old.py; git stash pop   # (or an older checkout)
    python benchmarks/kernel_ab.py old.py new.py                   # reference workload, 8 passes
    python benchmarks/kernel_ab.py old.py new.py old.py --passes 12 --tape runtapes/mathieu.yaml

``--dump`` writes the straight-line kernel source that this checkout's code generator makes
for the tape's patch (``codegen.straight_line_source``, the exact rounding).  Given two or more
sources, each is loaded as the kernel of its own console (the tape's pots, ICs and DAC table)
and the whole tape is run once on each: the trace, final state, memory and every lamp (first
time, peak) must equal the first source's bit for bit.  Then every source integrates the same
10-interval stretches of the run in turns, the order rotated from stretch to stretch
(:func:`hybridsim.bench.paired.paired_rounds`), each timed around its compiled call; reported:
each source's median ns/step and, against the first, the median of the paired ratios with
p25/p75 and the VM's speed states, and the load average before and after.  Giving the first
source twice shows the noise floor.  The sources are loaded into ``$HYBRIDSIM_CACHE``
(default ``~/.cache/hybridsim``), compiled once each.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from hybridsim.bench.paired import paired_rounds  # noqa: E402
from hybridsim.bench.workload import REFERENCE_TAPE  # noqa: E402
from hybridsim.digital.console import analog_from_tape  # noqa: E402
from hybridsim.machine import codegen  # noqa: E402
from hybridsim.machine.kernel import _load_module  # noqa: E402
from hybridsim.machine.layout import Layout  # noqa: E402
from hybridsim.tape.runtape import load_tape  # noqa: E402


def _identical(a, b) -> bool:
    return (np.array_equal(a.trace().values, b.trace().values) and np.array_equal(a.x, b.x)
            and np.array_equal(a.m, b.m) and np.array_equal(a.ovl_t, b.ovl_t, equal_nan=True)
            and np.array_equal(a.ovl_peak, b.ovl_peak, equal_nan=True))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sources", nargs="*", help="kernel sources (the first is the baseline)")
    ap.add_argument("--tape", default=str(ROOT / "runtapes" / REFERENCE_TAPE))
    ap.add_argument("--dump", metavar="FILE", help="write this checkout's kernel source and stop")
    ap.add_argument("--passes", type=int, default=8, help="passes through the run (default 8)")
    args = ap.parse_args(argv)
    tape = load_tape(args.tape)
    if args.dump:
        Path(args.dump).write_text(codegen.straight_line_source(tape.patch, Layout(tape.patch)))
        print(f"wrote {args.dump}")
        return 0
    if len(args.sources) < 2:
        ap.error("give two or more kernel sources (or --dump FILE)")
    run = tape.run
    ids, table, scale = tape.dac_arrays()
    cons = {}
    for n, f in enumerate(args.sources):
        con = analog_from_tape(tape)
        con.kernel.module = _load_module(Path(f).read_text(), f"ab{n}")
        con.kernel.compile_seconds = {}
        con.run_schedule(run.n_intervals, run.steps_per_interval, ids, table, scale)
        cons[f"{n}:{Path(f).name}"] = con
    names = list(cons)
    same = {name: _identical(cons[name], cons[names[0]]) for name in names[1:]}
    for name, ok in same.items():
        print(f"{name}: the whole run bit for bit as {names[0]}: {'yes' if ok else 'NO'}")

    def runner(con):
        def go(i0: int, i1: int) -> float:
            if i0 == 0:
                con.reset()
            con.run_schedule(run.n_intervals, run.steps_per_interval, ids, table, scale,
                             first_interval=i0, end_interval=i1)
            return con.last_call_seconds
        return go
    load0 = os.getloadavg()
    res = paired_rounds({name: runner(c) for name, c in cons.items()},
                        [(name, names[0]) for name in names[1:]], run.n_intervals,
                        run.steps_per_interval, round_intervals=10, passes=args.passes)
    load1 = os.getloadavg()
    print(f"load average {load0[0]:.1f} before, {load1[0]:.1f} after; {res['stretches']} stretches "
          f"x {args.passes} passes")
    for name, ns in res["ns_per_step"].items():
        print(f"{name}: {ns:.2f} ns/step (median)")
    for key, row in res["ratios"].items():
        states = row["states"]
        split = ("; " + ", ".join(f"{lab} state {s['ratio']:.4f} ({s['pairs']} pairs, baseline "
                                  f"{s['baseline_ns_per_step']:.1f} ns/step)" for lab, s in states.items())
                 if states else "; one speed state")
        print(f"{key}: median {row['median']:.4f} (p25-p75 {row['p25']:.4f}-{row['p75']:.4f}, "
              f"{row['pairs']} pairs, {row['disturbed_pairs']} disturbed){split}")
    return 0 if all(same.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
