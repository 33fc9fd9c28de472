"""What the design tools' commands share (``synth TOOL``, ``trim``, ``linearize``,
``modes``): one input file, ``--out``, ``--quiet`` (``--set`` for the operating-point
tools), and where their files go: ``--out DIR``, else what the input file declares,
else ``./out/<input name>/``."""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Mapping


def file_arguments(p: argparse.ArgumentParser, what: str, *, constants: bool = False) -> None:
    """The input file, ``--set NAME=VALUE`` (with ``constants``), ``--out`` and ``--quiet``."""
    p.add_argument("file", help=what)
    if constants:
        p.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a constant")
    p.add_argument("--out", help="output directory (default: the file's 'output' section, "
                                 "else ./out/NAME)")
    p.add_argument("--quiet", action="store_true", help="no tables, only the one-line result")


def output_dir(args: argparse.Namespace, declared: Path | None = None) -> Path:
    """``--out``, else the directory the input file declares, else ``./out/<input name>``."""
    if args.out:
        return Path(args.out)
    if declared is not None:
        return Path(declared)
    return Path("out") / Path(args.file).stem


def output_file(args: argparse.Namespace, declared: Mapping[str, Path], key: str, name: str) -> Path:
    """``--out``/``name``, else the file the input declares as ``key``, else
    ``./out/<input name>/name``."""
    if args.out:
        return Path(args.out) / name
    if key in declared:
        return Path(declared[key])
    return output_dir(args) / name


def design_console(args: argparse.Namespace):
    """The terminal of a design tool: quiet with ``--quiet`` (the one-line result is printed
    on its own)."""
    from ..report.terminal import console
    return console(quiet=bool(args.quiet))


def g(x: float) -> str:
    """A number in the design tools' tables: six significant digits."""
    return f"{x:.6g}"


#: What ``trim`` and ``linearize`` read.
OPERATING_POINT = "operating-point file (kind: operating_point)"
