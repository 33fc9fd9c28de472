"""``hybridsim check TAPE``: static and/or dynamic check of a built run tape."""
from __future__ import annotations

import argparse
import re
from pathlib import Path

from ..report.terminal import console as make_console, live_status, styled


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("check", help="static and dynamic check of a run tape",
                       description="Set the pots from the tape and run the static check (every amplifier "
                                   "output and integrator derivative, patch vs equations) and the dynamic "
                                   "check (hybrid run vs digital simulation).  Exit 1 on failure.")
    p.add_argument("tape", help="run tape written by 'hybridsim tape build'")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--static", action="store_true", help="static check only")
    which.add_argument("--dynamic", action="store_true", help="dynamic check only")
    p.add_argument("--fault", action="append", default=[], metavar="SPEC",
                   help="inject a fault: gain:ID:N=G, sign:ID:N, wire:ID:N=SRC, pot:ID=K (repeatable)")
    p.add_argument("--out", help="directory for check.json and dynamic_check.png "
                                 "(default: the tape's output directory)")
    p.add_argument("--json", action="store_true", help="print the JSON report instead of tables")
    p.add_argument("--kernel", choices=("auto", "straight", "table", "fast"),
                   help="override the tape's kernel (fast: folded coefficients and FMA, not bit-identical)")
    p.add_argument("--quiet", action="store_true", help="no tables and no status line: the verdict only")
    p.set_defaults(func=cmd_check)


def faulted_dir_name(specs: list[str]) -> str:
    """The folder (inside the output directory) for a check with injected faults:
    ``gain:v:1=10`` → ``faulted_gain-v-1=10``."""
    slug = re.sub(r"[^A-Za-z0-9=.+-]+", "-", "+".join(specs)).strip("-")
    return "faulted_" + (slug[:80] or "fault")


def cmd_check(args: argparse.Namespace) -> int:
    import json
    from . import output_dir
    from ..api import check, load_tape
    con = make_console()
    from ..progress import stage
    with live_status(f"check {Path(args.tape).name}", quiet=args.quiet):
        stage("reading the tape")
        tape = load_tape(args.tape)
        out = output_dir(tape, args.out)
        if args.fault:   # a faulted check reports beside the good one, never over it
            out = out / faulted_dir_name(args.fault)
        rep = check(tape, static=not args.dynamic, dynamic=not args.static, faults=args.fault, out=out,
                    kernel=args.kernel, report_to=None if args.json or args.quiet else con)
    if args.json:
        data = rep.as_dict()
        data["faults_injected"] = rep.faults
        print(json.dumps(data, indent=2, default=str))
    else:
        con.print(styled(("PASS", "bold green") if rep.passed else ("FAIL", "bold red"),
                         f" — report in {out}/check.json"))
    return 0 if rep.passed else 1
