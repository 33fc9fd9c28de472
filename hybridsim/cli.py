"""The ``hybridsim`` command line.  It holds no logic of its own: each command
module (``hybridsim.<part>.commands``) adds its sub-parser and does its work
through the package API.  Every :class:`~hybridsim.errors.HybridsimError` ends
as one line on stderr and its exit code (2 for bad input), never a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys

from .errors import HybridsimError

#: Sub-command → the module that adds it (only that module is imported to run it,
#: so that a run does not pay for the imports of the design tools).
COMMANDS = {
    "run": "hybridsim.digital.commands",
    "check": "hybridsim.checks.commands",
    "tape": "hybridsim.tape.commands",
    "patch": "hybridsim.machine.commands",
    "pots": "hybridsim.machine.commands",
    "optimize": "hybridsim.optimize.commands",
    "synth": "hybridsim.synth.commands",
    "bench": "hybridsim.bench",
}


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser; with ``only`` just that command's module is imported."""
    parser = argparse.ArgumentParser(
        prog="hybridsim",
        description="A software hybrid computer: analog console, digital console, run tapes, checks.")
    parser.add_argument("--version", action="version", version="hybridsim " + _version())
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    modules = [COMMANDS[only]] if only in COMMANDS else list(dict.fromkeys(COMMANDS.values()))
    for name in modules:
        if importlib.util.find_spec(name) is None:  # a part not installed in this build
            continue
        importlib.import_module(name).add_parser(sub)
    return parser


def _version() -> str:
    from . import __version__
    return __version__


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv[0] if argv else None)
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        code = args.func(args)
    except HybridsimError as exc:
        from .report.terminal import console, styled
        console(stderr=True).print(styled(("error:", "bold red"), " ", str(exc)), soft_wrap=True)
        return exc.exit_code
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    return int(code or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
