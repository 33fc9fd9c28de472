"""``hybridsim run TAPE``: set the machine up from a run tape, run it, report."""
from __future__ import annotations

import argparse
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

from ..report.run_report import pot_listing, print_run, write_run_outputs
from ..tape.runtape import load_tape
from .console import DigitalConsole


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run a tape: pots, checks, run, reports",
                       description="Set up the analog console from a run tape, run it, and write the "
                                   "trace (.npz, .csv), a JSON summary and a strip chart.")
    p.add_argument("tape", help="run tape (YAML)")
    p.add_argument("--out", help="output directory (default: the tape's 'output', else ./out/NAME)")
    p.add_argument("--kernel", choices=("auto", "straight", "table"), help="override the tape's kernel")
    p.add_argument("--quiet", action="store_true", help="no tables, only the one-line result")
    p.set_defaults(func=cmd_run)


def output_dir(tape, out: str | None) -> Path:
    if out:
        return Path(out)
    if tape.output is not None:
        return tape.output
    return Path("out") / Path(tape.file).stem


def cmd_run(args: argparse.Namespace) -> int:
    con = Console()
    tape = load_tape(args.tape)
    digital = DigitalConsole(tape, kernel=args.kernel)
    pots = pot_listing(digital.analog)
    outdir = output_dir(tape, args.out)
    with Progress(TextColumn("[bold]{task.description}"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                  TimeElapsedColumn(), console=con, transient=True, disable=args.quiet) as bar:
        task = bar.add_task(f"run {tape.name}", total=tape.run.n_intervals)
        result = digital.run(progress=lambda done, total: bar.update(task, completed=done))
    files = write_run_outputs(result, outdir)
    if not args.quiet:
        print_run(result, con, pots)
    con.print(f"{result.status}: {result.reason}; files in {outdir}/ "
              f"({', '.join(Path(f).name for f in files.values())})", highlight=False)
    if result.status == "interrupted":
        return 130
    return 0 if result.status == "completed" else 1
