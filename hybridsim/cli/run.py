"""``hybridsim run TAPE``: set the machine up from a run tape, run it, report."""
from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

from ..argtypes import number, whole
from . import output_dir


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run a tape: pots, checks, run, reports",
                       description="Set up the analog console from a run tape, run it, and write the "
                                   "trace (.npz, .csv), a JSON summary and a strip chart.")
    p.add_argument("tape", help="run tape (YAML)")
    p.add_argument("--out", help="output directory (default: the tape's 'output', else ./out/NAME)")
    p.add_argument("--kernel", choices=("auto", "straight", "table", "fast"),
                   help="override the tape's kernel (fast: folded coefficients and FMA, not bit-identical)")
    p.add_argument("--quiet", action="store_true",
                   help="print nothing but errors (the summary files still say everything)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="what-if override, repeatable: kx=0.4 (pot), ic.x=0.3, x.rate=10 (parameter), "
                        "run.step=5e-4, pace.time_scale=500, time_scale=100")
    p.add_argument("--json", action="store_true",
                   help="print the run summary as JSON on stdout (everything else goes to stderr)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--paced", dest="pace_mode", action="store_const", const="paced",
                   help="keep wall-clock time at the time scale (the tape's pace.mode by default)")
    g.add_argument("--unpaced", dest="pace_mode", action="store_const", const="unpaced",
                   help="fast-time: as fast as the machine allows")
    p.add_argument("--time-scale", type=number(positive=True, maximum=1e9), metavar="X",
                   help="time scale β to keep when paced (default: pace.time_scale, else the tape's)")
    p.add_argument("--realtime", action="store_true", default=None,
                   help="paced runs: real-time scheduling of the frame loop where the OS permits "
                        "(SCHED_FIFO, mlockall, one CPU; pace.realtime)")
    p.add_argument("--inject-slow", type=number(nonnegative=True, maximum=60_000, unit=" ms"), metavar="MS",
                   help="add a slow digital task of MS milliseconds (forces overruns when paced)")
    p.add_argument("--slow-every", type=whole(minimum=1, maximum=10**9), metavar="N", help="run the injected slow task every N-th interrupt")
    p.set_defaults(func=cmd_run, pace_mode=None)


def cmd_run(args: argparse.Namespace) -> int:
    from ..report.chart_process import ChartProcess
    # first, before rich, numba and the tape: the strip chart's helper imports matplotlib
    # meanwhile (its import and drawing are the longest path of a warm run)
    with ChartProcess.start() or contextlib.nullcontext() as charts:
        return _run(args, charts)


def _run(args: argparse.Namespace, charts) -> int:
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..api import load_tape, run
    from ..errors import CheckFailed
    from ..progress import stage
    from ..report.terminal import console, description_column, live_status, styled
    as_json = getattr(args, "json", False)
    con = console(stderr=True) if as_json else console()
    if args.quiet:
        # --quiet: nothing but errors on the terminal; overruns, time-scale drops, lit lamps and
        # warnings are in the summary files (the JSON summary, the interrupt log)
        import warnings
        warnings.simplefilter("ignore")
    status = contextlib.ExitStack()    # the set-up's stages (kernel compile, checks) until the run starts
    status.enter_context(live_status(f"run {Path(args.tape).name}", quiet=args.quiet))
    stage("reading the tape")
    try:
        tape = load_tape(args.tape, getattr(args, "set", None))
    except BaseException:
        status.close()
        raise
    outdir = output_dir(tape, args.out)
    mode = getattr(args, "pace_mode", None)
    bar: dict = {}

    started: list[bool] = []

    def ready(digital) -> None:   # kernel ready, clock not started: say how the run goes
        status.close()
        paced = digital.pace.paced
        if paced and charts is not None:
            charts.wait_ready()   # its matplotlib import done: nothing runs beside the interrupts
        started.append(True)
        if not args.quiet:
            run_ = tape.run
            interval = run_.interrupt or run_.length
            how = (f"paced at {digital.pace.time_scale:,.6g}× real time, wall budget "
                   f"{interval / digital.pace.time_scale * 1e3:.4g} ms per interrupt" if paced
                   else "unpaced (fast-time)")
            con.print(f"run {tape.name}: {run_.n_intervals} interrupts of {interval:g} s, {how}", highlight=False)
            con.file.flush()
        # a paced run refreshes the bar itself, in the slack before a deadline, never from a thread
        shown = Progress(description_column(), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                         TimeElapsedColumn(), console=con, transient=True, disable=args.quiet,
                         auto_refresh=not paced)
        shown.start()
        bar.update(progress=shown, paced=paced,
                   task=shown.add_task(f"run {tape.name}", total=tape.run.n_intervals))

    def progress(done: int, total: int) -> None:
        bar["progress"].update(bar["task"], completed=done, refresh=bar["paced"])

    def notify(ev) -> None:  # the operator is told at once, on the console
        if args.quiet:
            return
        if ev.kind == "realtime":
            con.print(ev.text)
            return
        con.print(styled((ev.text, "bold red" if ev.kind == "overrun" else "bold yellow")))

    try:
        # the setup as in seed Fig. 5.4-1 (pots listed, static check, ICs, dynamic check) for a
        # tape built by 'hybridsim tape build'; then the run, its files (api.run)
        result = run(tape, unpaced=mode == "unpaced", paced=mode == "paced", kernel=args.kernel,
                     time_scale=getattr(args, "time_scale", None), out=outdir,
                     realtime=getattr(args, "realtime", None),
                     inject_slow_ms=getattr(args, "inject_slow", None),
                     slow_every=getattr(args, "slow_every", None), progress=progress, notify=notify,
                     report_to=None if args.quiet else con, ready=ready, charts=charts)
    except CheckFailed:
        console(stderr=True).print(styled(("setup checks failed: the run is not started", "bold red"),
                                          f" (report in {outdir}/setup.json)"))
        return 1
    except KeyboardInterrupt:
        if started:
            raise
        from ..report.run_report import write_unstarted_summary
        path = write_unstarted_summary(tape, outdir)
        console(stderr=True).print(styled(("interrupted:", "bold red"), " before the run started; "
                                          f"nothing ran, no trace (summary {path})"))
        return 130
    finally:
        status.close()
        if "progress" in bar:
            bar["progress"].stop()
    files = result.files
    if not args.quiet:
        from ..digital.report import print_pace
        from ..report.run_report import print_run
        print_run(result, con, result.pots)
        print_pace(result, con)
    line = (f"{result.status}: {result.reason}; files in {outdir}/ "
            f"({', '.join(Path(f).name for f in files.values())})")
    if not args.quiet:
        con.print(line)
    elif result.status != "completed":
        console(stderr=True).print(styled((f"{result.status}:", "bold red"),
                                          f" {result.reason} (files in {outdir}/)"))
    if as_json:   # the summary exactly as written to its file
        print(Path(files["summary"]).read_text(encoding="utf-8"), end="")
    if result.status == "interrupted":
        return 130
    return 0 if result.status == "completed" else 1
