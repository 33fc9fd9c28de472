"""``hybridsim optimize TAPE``: the hybrid optimiser between fast-time runs
(:mod:`hybridsim.optimize.study`, through :func:`hybridsim.api.optimize`)."""
from __future__ import annotations

import argparse

from ..argtypes import whole
from ..report.terminal import console


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("optimize", help="optimise pots, parameters or gain schedules by fast-time runs",
                       description="Grid search then gradient search over the tape's 'optimize:' "
                                   "parameters (minimax over its adverse conditions), or look-ahead "
                                   "optimisation of piecewise-linear gain schedules.")
    p.add_argument("tape", help="run tape with an 'optimize:' section")
    p.add_argument("--out", help="output directory (default: the tape's output, else ./out/NAME)")
    p.add_argument("--no-grid", action="store_true", help="skip the grid search")
    p.add_argument("--no-gradient", action="store_true", help="skip the gradient search")
    p.add_argument("--quiet", action="store_true", help="only the one-line result")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--workers", type=whole(minimum=1, maximum=4096), metavar="N",
                   help="score each batch of candidates on a Dask LocalCluster of N single-threaded "
                        "worker processes (bit-identical with the local run; constant parameters)")
    g.add_argument("--scheduler", metavar="ADDRESS",
                   help="score the batches on an existing Dask cluster: tcp://HOST:8786")
    p.set_defaults(func=cmd_optimize)


def cmd_optimize(args: argparse.Namespace) -> int:
    import signal

    from ..api import load_tape, optimize
    from . import output_dir
    tape = load_tape(args.tape)
    # Ctrl-C ends the search with the best candidate so far (on Dask: the batch's tasks cancelled)
    old = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        res = optimize(tape, output_dir(tape, args.out), grid=not args.no_grid, gradient=not args.no_gradient,
                       report_to=console(), quiet=args.quiet, workers=args.workers, scheduler=args.scheduler)
    finally:
        signal.signal(signal.SIGINT, old)
    return 130 if res.interrupted else 0
