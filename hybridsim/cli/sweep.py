"""``hybridsim sweep TAPE``: a grid or Monte Carlo over pots, ICs, parameters and DAC scale
factors, as compiled batches on Dask distributed (or this process, ``--local``)."""
from __future__ import annotations

import argparse
import signal
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

from ..report.terminal import cell, console, description_column


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sweep", help="grid or Monte Carlo sweep over pots, ICs, parameters, DAC scales",
                       description="Run the tape many times with pots, ICs, component parameters and DAC "
                                   "scale factors varied (the tape's 'sweep:' section and/or --vary), each "
                                   "chunk of runs one compiled batch, on a Dask LocalCluster (default), an "
                                   "existing Dask scheduler, or this process (--local).  Writes the per-run "
                                   "results (CSV, JSON), the kept traces (NPZ) and a plot.")
    p.add_argument("tape", help="run tape (YAML), with a 'sweep:' section unless --vary is given")
    p.add_argument("--vary", action="append", default=[], metavar="KEY=RANGE",
                   help="vary a quantity (repeatable; replaces the tape's axes): kx=0.1:0.9 (uniform, or a "
                        "5-point grid), kx=0.1:0.9:11, ic.x=0.1,0.2, x.rate=N(10,0.5), dac.d=0.9:1.1")
    p.add_argument("--mode", choices=("grid", "monte_carlo"), help="override the sweep's mode")
    p.add_argument("--runs", type=int, help="Monte Carlo runs (override)")
    p.add_argument("--seed", type=int, help="Monte Carlo seed (override)")
    p.add_argument("--chunk", type=int, metavar="N", help="runs per task (one compiled batch)")
    p.add_argument("--trace", action="append", default=[], metavar="ID",
                   help="keep this recorded signal of every run (NPZ; repeatable)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, metavar="N",
                   help="start a Dask LocalCluster of N single-threaded worker processes (the default, "
                        "N = the cores of this machine)")
    g.add_argument("--scheduler", metavar="ADDRESS", help="use an existing Dask cluster: tcp://HOST:8786")
    g.add_argument("--local", action="store_true", help="run in this process without Dask")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="what-if override of the tape before the sweep (as for run)")
    p.add_argument("--out", help="output directory (default: the tape's output, else ./out/NAME)")
    p.add_argument("--quiet", action="store_true", help="only the one-line result")
    p.set_defaults(func=cmd_sweep)


def cmd_sweep(args: argparse.Namespace) -> int:
    from ..api import default_output_dir, load_tape, sweep
    from ..errors import InputError
    con = console()
    for flag, v in (("--workers", args.workers), ("--chunk", args.chunk), ("--runs", args.runs)):
        if v is not None and not 1 <= v <= 10_000_000:
            raise InputError(f"{flag} {v}", file="the command line", place=flag,
                             expected="a whole number from 1 to 10000000")
    tape = load_tape(args.tape, args.set)
    section = None
    if args.vary or any(v is not None for v in (args.mode, args.runs, args.seed, args.chunk)) or args.trace:
        from ..sweeps.spec import section_with_flags
        flags = {key: (getattr(args, key), f"--{key} {getattr(args, key)}")
                 for key in ("mode", "runs", "seed", "chunk") if getattr(args, key) is not None}
        if args.trace:
            own = tape.sections.get("sweep")
            own = own.get("traces") if isinstance(own, dict) else None
            own = own if isinstance(own, list) else []
            flags["traces"] = (list(dict.fromkeys(list(own) + args.trace)),
                               " ".join(f"--trace {t}" for t in args.trace))
        section = section_with_flags(tape, args.vary, flags)
        if "vary" not in section:
            raise InputError("the tape has no 'sweep:' section and no --vary was given", file=tape.file,
                             place="top level", expected="a 'sweep:' section, or --vary KEY=LOW:HIGH")
    if args.local:
        engine, how = "local", "this process"
    else:
        import importlib.util
        if args.workers is None and args.scheduler is None and importlib.util.find_spec("distributed") is None:
            engine, how = "local", "this process (dask[distributed] is not installed)"
        else:
            engine = "dask"
            how = f"Dask scheduler {args.scheduler}" if args.scheduler else \
                f"a Dask LocalCluster of {args.workers or 'all cores as'} workers"
    outdir = Path(args.out) if args.out else default_output_dir(tape)
    # Ctrl-C: the first one cancels what is left and keeps what finished
    with Progress(description_column(), BarColumn(),
                  TextColumn("{task.completed}/{task.total} runs"), TimeElapsedColumn(),
                  TimeRemainingColumn(), console=con, transient=True, disable=args.quiet) as bar:
        task = bar.add_task(f"sweep {tape.name} on {how}", total=None)

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)
        old = signal.getsignal(signal.SIGINT)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        try:
            res = sweep(tape, section, engine=engine, workers=args.workers, scheduler=args.scheduler,
                        out=outdir, progress=progress)
        finally:
            signal.signal(signal.SIGINT, old)
    line = (f"sweep {res.status}: {int(res.done.sum())} of {res.values.shape[0]} runs "
            f"({res.spec.mode}, {len(res.spec.axes)} quantities) in {res.wall_s:.2f} s, "
            f"{res.runs_per_s:,.1f} runs/s on {how}; files in {outdir}/ "
            f"({', '.join(Path(f).name for f in res.files.values())})")
    if not args.quiet:
        _print_stats(con, res)
    con.print(line, highlight=False)
    return 130 if res.status == "interrupted" else 0


def _print_stats(con: Console, res) -> None:
    from rich.table import Table
    t = Table(title=f"Sweep of {res.tape.name}: results over {int(res.done.sum())} runs", title_justify="left")
    for c in ("result", "min", "mean", "max", "sd"):
        t.add_column(c, justify="left" if c == "result" else "right")
    for k, v in res.columns.items():
        x = v[res.done].astype(float)
        if not x.size:
            continue
        t.add_row(cell(k), f"{x.min():.6g}", f"{x.mean():.6g}", f"{x.max():.6g}", f"{x.std():.3g}")
    con.print(t)
