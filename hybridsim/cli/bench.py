"""``hybridsim bench``: the benchmark harness (:mod:`hybridsim.bench`) — parses, runs, prints."""
from __future__ import annotations

import argparse
from pathlib import Path

from ..bench.harness import run_harness
from ..errors import InputError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="benchmark harness: speed-ups against scipy, Python, C and the targets",
                       description="Time every example tape and the reference workload; write "
                                   "results.json and RESULTS.md.")
    p.add_argument("--quick", action="store_true", help="few repetitions, short runs (a smoke test)")
    p.add_argument("--out", default=None,
                   help="output directory (default: benchmarks/out/, which git ignores)")
    p.add_argument("--publish", action="store_true",
                   help="write into benchmarks/ itself: the committed results.json, RESULTS.md and "
                        "README_SECTION.md (a full run only, not --quick)")
    p.add_argument("--tapes", nargs="*", default=None, help="tapes to time (default: runtapes/*.yaml)")
    p.add_argument("--root", default=".", help="project root with runtapes/ (default: .)")
    p.add_argument("--no-reference", action="store_true", help="skip the reference workload extras")
    p.add_argument("--no-subprocess", action="store_true",
                   help="skip the cold-compile and whole-process measurements")
    p.set_defaults(func=cmd_bench)

def cmd_bench(args: argparse.Namespace) -> int:
    from ..report.terminal import console, styled
    con = console(stderr=True)
    if args.publish and (args.quick or args.out):
        raise InputError("--publish with " + ("--quick" if args.quick else "--out"), file="the command line",
                         place="hybridsim bench", expected="--publish alone: a full run, written into "
                                                           "benchmarks/")
    out = Path(args.out) if args.out else Path(args.root) / "benchmarks" / ("" if args.publish else "out")
    from ..report.files import output_directory
    output_directory(out)     # an unusable --out is said now, not after the whole benchmark
    res = run_harness(args.root, out, quick=args.quick, tapes=args.tapes,
                      reference=not args.no_reference, subprocesses=not args.no_subprocess, console=con)
    for t in res["targets"]:
        mark = {True: ("met", "green"), False: ("missed", "red"), None: ("not measured", "yellow")}[t["met"]]
        v = t["measured"]
        con.print(styled(mark, f"  {t['target']}: {v if v is None else round(v, 3)}"))
    con.print(f"wrote {out / 'results.json'} and {out / 'RESULTS.md'}")
    return 0
