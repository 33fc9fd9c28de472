"""Command-line numbers that mean something: argparse types that refuse NaN, infinities,
signs and sizes the option cannot take, so that ``--time-scale inf`` or ``--inject-slow -5``
end as argparse's one-line usage error (exit 2), never as a run with garbage."""
from __future__ import annotations

import argparse
import math
from typing import Callable


def number(*, positive: bool = False, nonnegative: bool = False,
           maximum: float | None = None, unit: str = "") -> Callable[[str], float]:
    """An argparse type: a finite float, optionally > 0 / ≥ 0 and at most ``maximum``."""
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{text!r}: expected a finite number")
        if positive and not v > 0:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a number > 0")
        if nonnegative and v < 0:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a number ≥ 0")
        if maximum is not None and v > maximum:
            raise argparse.ArgumentTypeError(f"{text!r}: expected at most {maximum:g}{unit}")
        return v
    parse.__name__ = "number"
    return parse


def whole(*, minimum: int | None = None, maximum: int | None = None) -> Callable[[str], int]:
    """An argparse type: a whole number within ``minimum``..``maximum``."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if (minimum is not None and v < minimum) or (maximum is not None and v > maximum):
            raise argparse.ArgumentTypeError(
                f"{text!r}: expected a whole number in {minimum if minimum is not None else '…'}"
                f"..{maximum if maximum is not None else '…'}")
        return v
    parse.__name__ = "whole number"
    return parse
