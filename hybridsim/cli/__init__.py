"""The ``hybridsim`` command line.  It holds no logic of its own: each command
module (``hybridsim.cli.<command>``) adds its sub-parser, parses its arguments, does its
work through the API (:mod:`hybridsim.api`) or the parts, and prints.  Every :class:`~hybridsim.errors.HybridsimError` ends
as one line on stderr and its exit code (2 for bad input), never a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from pathlib import Path

from ..errors import HybridsimError

#: Sub-command → the module that adds it (only that module is imported to run it,
#: so that a run does not pay for the imports of the design tools).
COMMANDS = {
    "run": "hybridsim.cli.run",
    "check": "hybridsim.cli.check",
    "tape": "hybridsim.cli.tape",
    "preprocess": "hybridsim.cli.preprocess",
    "patch": "hybridsim.cli.patch",
    "pots": "hybridsim.cli.pots",
    "optimize": "hybridsim.cli.optimize",
    "synth": "hybridsim.cli.synth",
    "sweep": "hybridsim.cli.sweep",
    "trim": "hybridsim.cli.trim",
    "linearize": "hybridsim.cli.linearize",
    "modes": "hybridsim.cli.modes",
    "bench": "hybridsim.cli.bench",
}


#: One line per command for the top-level ``--help``, so that it imports no command
#: module (they pull in numpy, numba, scipy, matplotlib: seconds, not milliseconds).
#: A command missing here is listed by importing its module.
SUMMARIES = {
    "run": "run a tape: pots, checks, run, reports",
    "check": "static and dynamic check of a run tape",
    "tape": "run tapes: build one from a problem file",
    "preprocess": "raw trajectory/aero/inertia data → coefficient tables",
    "patch": "validate a patchboard and list its components in evaluation order",
    "pots": "set the pots from a run tape and list them",
    "optimize": "optimise pots, parameters or gain schedules by fast-time runs",
    "synth": "design tools: gain schedules, LQ output feedback, phase plane",
    "sweep": "grid or Monte Carlo sweep over pots, ICs, parameters, DAC scales (Dask distributed)",
    "trim": "trim a problem at an operating point (Newton)",
    "linearize": "A, B, C, D about the trim (numerical Jacobians)",
    "modes": "open-loop eigenvalues, damping, frequency, dominant states",
    "bench": "benchmark harness: speed-ups against scipy, Python, C and the targets",
}


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; with ``only`` just that command's module is imported, with
    ``only=""`` none (the top-level help lists the commands from :data:`SUMMARIES`)."""
    parser = argparse.ArgumentParser(
        prog="hybridsim",
        description="A software hybrid computer: analog console, digital console, run tapes, checks.")
    parser.add_argument("--version", action="version", version="hybridsim " + _version())
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    if only == "":
        for cmd, module in COMMANDS.items():
            if cmd in SUMMARIES:
                sub.add_parser(cmd, help=SUMMARIES[cmd], add_help=False)
            elif importlib.util.find_spec(module) is not None:
                importlib.import_module(module).add_parser(sub)
        return parser
    modules = [COMMANDS[only]] if only in COMMANDS else list(dict.fromkeys(COMMANDS.values()))
    for name in modules:
        if importlib.util.find_spec(name) is None:  # a part not installed in this build
            continue
        importlib.import_module(name).add_parser(sub)
    return parser


def output_dir(tape, out: str | None) -> Path:
    """Where a command writes: ``--out``, else the tape's ``output``, else ``./out/NAME``."""
    from ..api import default_output_dir
    return Path(out) if out else default_output_dir(tape)


def _version() -> str:
    from .. import __version__
    return __version__


def main(argv: list[str] | None = None) -> int:
    """The ``hybridsim`` command: its exit code.  Called as the program (``argv`` is
    ``None``: the arguments are ``sys.argv``) it readies the process's exit when the command
    is done (:func:`exit_soon`); called with a list (tests, scripts) it leaves the process
    as it was."""
    program = argv is None
    try:
        return _main(sys.argv[1:] if program else list(argv))
    finally:
        if program:
            exit_soon()


def exit_soon() -> None:
    """Spare the interpreter's shutdown its search for garbage: every object is moved to the
    permanent generation (:func:`gc.freeze`), which the collections at exit do not walk.

    Those collections walked numba's and LLVM's object graphs (and ran the finalizers of what
    they found) for 0.3–0.6 s of every warm ``hybridsim run``, after its files were written,
    to free memory the operating system frees with the process anyway.  Objects are
    still released by their reference counts (files closed, buffers flushed) and exit
    handlers still run; only cyclic garbage is left to the end of the process."""
    import gc
    gc.freeze()


def _main(argv: list[str]) -> int:
    light = not argv or argv[0] in ("-h", "--help", "--version")
    parser = build_parser("" if light else argv[0])
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        code = args.func(args)
    except HybridsimError as exc:
        from ..report.terminal import console, styled
        console(stderr=True).print(styled(("error:", "bold red"), " ", str(exc)), soft_wrap=True)
        return exc.exit_code
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    return int(code or 0)
